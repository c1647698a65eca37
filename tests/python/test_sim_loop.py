"""The controller closing the loop in MuJoCo (dynbal.sim.loop), measured from MuJoCo's state: the
humanoid stands, shifts its CoM over the right foot, steps 15 cm forward with the left foot (its
contact removed, a FrameTask swinging it, the contact added at touch-down) and shifts back; no sole
slides by 5 mm, no CoP comes within 2 mm of a sole's edge (after the 50 ms landing impact) and no
torque exceeds its limit. The CLI's bad input."""

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")

from dynbal import cli  # noqa: E402
from dynbal.sim import loop as simloop  # noqa: E402
from dynbal.sim import scenario  # noqa: E402

SLIDE, EDGE = 5e-3, 2e-3


@pytest.fixture(scope="module")
def stepped():
    loop = simloop.standing_loop(control_period=0.002)
    mo = simloop.Motions(loop)
    mo.hold(0.3)
    right = loop.site_placement("right_sole")
    c = np.array(loop.com.target)
    start = {f: loop.site_placement(f)[:3, 3].copy() for f in ("left_sole", "right_sole")}
    mo.move_com(np.array([right[0, 3] + 0.05, right[1, 3], c[2]]), 1.5, name="CoM over the right foot")
    target = loop.site_placement("left_sole")
    target[0, 3] += 0.15
    step = mo.step("left_sole", target, duration=1.2)
    left = loop.site_placement("left_sole")
    mo.move_com(np.array([(left[0, 3] + right[0, 3]) / 2 + 0.05, (left[1, 3] + right[1, 3]) / 2, c[2]]), 1.5)
    mo.hold(0.3)
    return loop, mo, step, start, target


def test_the_step_lands_where_planned(stepped):
    loop, mo, step, start, target = stepped
    assert step["ok"], step["note"]
    assert all(p["ok"] for p in mo.phases)
    assert loop.touching("left_sole") == 5 and loop.touching("right_sole") == 5
    np.testing.assert_allclose(loop.site_placement("left_sole")[:2, 3], target[:2, 3], atol=5e-3)


def test_no_slide_no_tipping_no_torque_above_limits(stepped):
    loop = stepped[0]
    a = loop.recorder.arrays()
    names = list(a["contact_names"])
    t = a["time"]
    act = a["active"]
    added = np.flatnonzero((act[1:] & ~act[:-1]).any(axis=1)) + 1
    landing = np.zeros(len(t), dtype=bool)
    for i in added:
        landing |= (t >= t[i]) & (t < t[i] + scenario.LANDING)
    # the last UNLOAD_TIME of a contact, whose wrench the controller takes to zero before removing it
    removed = np.flatnonzero((act[:-1] & ~act[1:]).any(axis=1)) + 1
    unloading = np.zeros(len(t), dtype=bool)
    for i in removed:
        unloading |= (t >= t[i] - simloop.UNLOAD_TIME) & (t < t[i])
    assert len(removed) == 1 and unloading.sum() >= 0.9 * simloop.UNLOAD_TIME / 0.002
    for sole in ("left_sole", "right_sole"):
        k = names.index(sole)
        on = act[:, k]
        runs = np.flatnonzero(np.diff(np.r_[0, on.astype(int), 0]))
        for s, e in zip(runs[::2], runs[1::2]):
            pos = a[f"site_pos/{sole}"][s:e]
            n = a[f"site_normal/{sole}"][s]
            d = pos - pos[0]
            slide = np.linalg.norm(d - np.outer(d @ n, n), axis=1).max()
            assert slide < SLIDE, (sole, s, slide)
        measured = on & ~landing & ~unloading & (t > 0.01)
        edge = a[f"edge/{sole}"][measured]
        assert np.all(np.isfinite(edge)), f"{sole} unloaded while in contact"
        assert edge.min() >= EDGE, (sole, edge.min())
        # while it is unloaded, its CoP stays inside as long as it carries a load
        fn = np.einsum("ij,ij->i", a[f"wrench_sim/{sole}"][:, :3], a[f"site_normal/{sole}"])
        loaded = on & unloading & (fn >= scenario.LOADED)
        if loaded.any():
            assert a[f"edge/{sole}"][loaded].min() >= EDGE, (sole, "unloading", a[f"edge/{sole}"][loaded].min())
    limits = np.asarray(loop.model.effort_limit)[6:]
    assert np.all(np.abs(a["tau"]) <= limits * (1 + 1e-9))
    # MuJoCo's contact wrenches stay in the contacts' DBMs outside the landing impacts (newtons)
    assert a["dbm_violation"][~landing & (t > 0.01)].max() < 1.0


def test_measured_wrench_is_the_controllers_when_standing(stepped):
    loop = stepped[0]
    a = loop.recorder.arrays()
    # during the first hold (both feet flat) MuJoCo's sole wrenches are the controller's to a few newtons
    quiet = (a["time"] > 0.1) & (a["time"] < 0.3)
    for sole in ("left_sole", "right_sole"):
        np.testing.assert_allclose(a[f"wrench_sim/{sole}"][quiet], a[f"wrench_ctrl/{sole}"][quiet], atol=5.0)


def test_unknown_scenario(capsys):
    with pytest.raises(ValueError, match="unknown scenario 'stairs'"):
        scenario.Scenario("stairs")
    assert cli.main(["scenario", "stairs"]) == 2
    assert "invalid choice: 'stairs'" in capsys.readouterr().err


def test_unwritable_output(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("")
    assert cli.main(["scenario", "slope", "-o", str(blocker / "out")]) == 2
    err = capsys.readouterr().err
    assert "cannot write to" in err and str(blocker / "out") in err
    assert not (blocker.parent / "out").exists()


def test_bad_steps(capsys):
    assert cli.main(["scenario", "ramp", "--steps", "-1"]) == 2
    assert "--steps must be >= 0" in capsys.readouterr().err


def test_bad_scene_steps(tmp_path, capsys):
    assert cli.main(["scenario", "ramp", "--scene-steps", "20", "-o", str(tmp_path / "a")]) == 2
    assert "--scene-steps applies to the slope scenario only" in capsys.readouterr().err
    assert cli.main(["scenario", "slope", "--scene-steps", "0", "-o", str(tmp_path / "b")]) == 2
    assert "--scene-steps must be at least 1, got 0" in capsys.readouterr().err
