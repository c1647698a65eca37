"""The first steps of the section 5.2 slope in MuJoCo with the controller in the loop (dynbal.sim.scenario),
measured from MuJoCo's state: both hands moved along the ledge, no sole slides by 5 mm, the soles'
CoPs (while they carry weight, outside landing impacts) keep 2 mm from the edges, no torque above
its limit. The paper's mu = 0.2 patch: the right hand lands on it, then (the planner's reordering) moves on
to the ledge before the left hand moves. And `dynbal scenario` writes its files."""

import json

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")

from dynbal import cli  # noqa: E402
from dynbal.sim import scenario  # noqa: E402


@pytest.fixture(scope="module")
def run():
    scn = scenario.Scenario("slope", patch_mu=0.2)
    ok = scn.run(max_steps=2)
    return scn, ok, scn.summary(requested_steps=2)


def test_first_steps_complete(run):
    scn, ok, summary = run
    assert ok, scn.error
    assert summary["steps_run"] == 2 and not summary["completed"]  # 2 of 14 planned
    assert [p["ok"] for p in summary["phases"]] == [True] * len(summary["phases"])
    assert summary["phases"][-1]["contacts"] == ["left_hand_contact", "left_sole", "right_hand_contact", "right_sole"]
    # the plan's section 5.2 reordering: the right hand leaves the patch for the ledge before the left hand moves
    assert [p["name"] for p in summary["phases"] if "->" in p["name"]] == [
        "step 1: right_hand_contact -> patch",
        "step 2: right_hand_contact -> ledge",
    ]
    assert summary["plan_steps"][1]["reordered"]


def test_soles_hold_and_torques_within_limits(run):
    summary = run[2]
    for s in summary["slides"]:
        if s["site"].endswith("sole"):
            assert s["slide_m"] < 5e-3, s
    assert summary["min_cop_edge_distance_loaded_m"] >= 2e-3
    assert summary["torque_limit_exceeded_by"] <= 1e-9
    assert summary["max_dbm_violation_outside_landings_N"] < 25.0


def test_cli_writes_the_outputs(tmp_path):
    out = tmp_path / "run"
    code = cli.main(["scenario", "slope", "--steps", "0", "--no-render", "-q", "-o", str(out)])
    assert code == 1  # not completed: 0 of 14 steps asked for
    for name in ("summary.json", "model.xml", "log.npz", "com_cop.png", "torques.png", "report.html"):
        assert (out / name).stat().st_size > 0, name
    summary = json.loads((out / "summary.json").read_text())
    assert summary["scenario"] == "slope" and summary["completed"] is False and summary["steps_run"] == 0
    log = np.load(out / "log.npz")
    assert log["qpos"].shape[1] == 34 and len(log["joint_names"]) == 27
    m = mujoco.MjModel.from_xml_path(str(out / "model.xml"))  # the model is replayable
    assert m.nu == 27 and mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, "left_sole") >= 0
    assert not [p for p in out.iterdir() if p.name.startswith(".partial")]


def test_scene_steps_bad_input():
    with pytest.raises(ValueError, match="scene_steps applies to the slope only.*got 3"):
        scenario.Scenario("ramp", scene_steps=3)
    with pytest.raises(ValueError, match="got -1"):
        scenario.Scenario("slope", scene_steps=-1)


def test_zmp_ablation_slides_and_pelvis_final_is_the_last_valid_state():
    # the flat-ground ZMP check (friction ignored) on the 45-degree slope: the soles slide off within the first
    # shift (the DBM's soles creep < 1 mm there, test_soles_hold_and_torques_within_limits) and MuJoCo blows up
    scn = scenario.Scenario("slope", stability="zmp")
    contact, _ = scn.loop.contacts["left_sole"]
    assert contact.cone.mu == scenario.ZMP_MU and contact.cone.faces == 4
    assert not scn.run(max_steps=1)
    summary = scn.summary(requested_steps=1)
    assert summary["stability"] == "zmp" and "friction ignored" in summary["stability_description"]
    assert summary["max_sole_slide_m"] > 0.05
    # it blows up in MuJoCo (whether the pelvis has dropped FALLEN_DROP by then depends on the controller's rounding)
    assert "unstable" in summary["error"]
    assert summary["fell_at_s"] is None or summary["fell_at_s"] <= summary["pelvis_final_time_s"]
    # MuJoCo reset its state to the model's reference; pelvis_final is where the robot was before that
    log = scn.loop.recorder.arrays()
    reset = scn.loop.data.qpos[:3]
    assert np.allclose(reset, scn.loop.mj.qpos0[:3])
    assert not np.allclose(summary["pelvis_final"], reset, atol=0.05)
    assert summary["pelvis_final_time_s"] >= log["time"][-1]
    assert summary["pelvis_final_time_s"] < log["time"][-1] + 0.0025


def test_stability_variants_build_their_cones():
    cone = scenario.core.FrictionCone(mu=0.8, faces=4)
    assert scenario.stability_cone(cone, "dbm") is cone
    eight = scenario.stability_cone(cone, "dbm8")
    assert eight.faces == 8 and eight.mu == 0.8
    outer = scenario.stability_cone(cone, "dbm4-outer")
    # circumscribed: its faces' inward normals lie at the cone's half-angle (the worst-direction force is mu)
    assert outer.faces == 4 and outer.mu * np.cos(np.pi / 4) == pytest.approx(0.8)
    with pytest.raises(ValueError, match="unknown stability variant 'cop'"):
        scenario.stability_cone(cone, "cop")
    with pytest.raises(ValueError, match="unknown stability variant 'flat'"):
        scenario.Scenario("slope", stability="flat")


def test_cli_writes_an_animation(tmp_path):
    out = tmp_path / "anim"
    code = cli.main(["scenario", "slope", "--steps", "0", "--stability", "dbm8", "-q", "-o", str(out)])
    assert code == 1
    summary = json.loads((out / "summary.json").read_text())
    assert summary["stability"] == "dbm8"
    if "animation.gif" not in summary["rendering"]:
        pytest.skip(f"no headless rendering here: {summary['rendering']}")
    from PIL import Image

    with Image.open(out / "animation.gif") as gif:
        # 1 s simulated (0.5 s start + 0.5 s end), a frame every ANIMATION_STEP s
        assert gif.n_frames == int(summary["simulated_time_s"] // scenario.ANIMATION_STEP) + 1
        assert gif.size == (320, 240)
        assert gif.info["duration"] == round(1000 * scenario.ANIMATION_STEP / scenario.ANIMATION_SPEEDUP)
    assert 'src="animation.gif"' in (out / "report.html").read_text()
