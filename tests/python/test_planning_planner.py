"""dynbal's contact planner and the scenes of section 5: the paper's story on the slope (section
5.2), no reordering with mu = 0.8 everywhere, the ramp's phases (section 5.1) statically feasible
with the front edge needed, the plan's JSON, and bad input."""
import json
import math

import numpy as np
import pytest

import dynbal


@pytest.fixture(scope="module")
def model():
    return dynbal.Model.humanoid()


@pytest.fixture(scope="module")
def slope_plans(model):
    return {mu: dynbal.scenes.slope(patch_mu=mu, model=model).plan(model) for mu in (0.2, 0.8)}


def moves(plan, limb, start=0):
    return [i for i, s in enumerate(plan.steps) if s.limb == limb and i >= start]


def assert_steps_sound(model, scene, plan):
    world = scene.world
    targets = {t.site: t for t in plan.start}
    for step in plan.steps:
        assert step.posture.success, step.posture.reason
        assert step.margin_before >= 0.0
        assert world.surface_at(step.target.reference_point()) == step.surface
        assert step.target.contact.cone.mu == world.surface(step.surface).mu
        targets[step.limb] = step.target
        # The posture holds the stance after the step (check_motion at its CoM).
        stance = dynbal.make_stance(list(targets.values()))
        com = dynbal.compute_center_of_mass(model, model.data(), step.q)
        assert dynbal.check_motion(stance, mass=model.total_mass, com=com).feasible


def test_slope_story_with_the_patch(model, slope_plans):
    scene = dynbal.scenes.slope(model=model)
    plan = slope_plans[0.2]
    assert plan.complete, plan.reason
    assert len(plan.steps) == scene.steps == 14
    assert_steps_sound(model, scene, plan)
    # The right hand lands on the patch: the left hand waits until the right hand has left it.
    on = next(i for i, s in enumerate(plan.steps) if s.limb == "right_hand_contact" and s.surface == "patch")
    off = moves(plan, "right_hand_contact", on + 1)[0]
    assert moves(plan, "left_hand_contact", on + 1)[0] > off
    assert plan.steps[off].surface != "patch" and plan.steps[off].reordered
    assert plan.steps[off].reason.startswith("left_hand_contact cannot be lifted")
    assert "right_hand_contact on 'patch' (mu = 0.2)" in plan.steps[off].reason
    # The left hand lands on it: the right foot moves, the left foot waits for the left hand.
    left_on = next(i for i, s in enumerate(plan.steps) if s.limb == "left_hand_contact" and s.surface == "patch")
    left_off = moves(plan, "left_hand_contact", left_on + 1)[0]
    right_foot = moves(plan, "right_sole", left_on + 1)[0]
    assert left_on < right_foot < left_off and not plan.steps[right_foot].reordered
    assert moves(plan, "left_sole", left_on + 1)[0] > left_off
    assert plan.steps[left_off].reordered
    assert plan.steps[left_off].reason.startswith("left_sole cannot be lifted")
    assert sum(s.reordered for s in plan.steps) == 2


def test_slope_without_the_patch_is_never_reordered(model, slope_plans):
    scene = dynbal.scenes.slope(patch_mu=0.8, model=model)
    plan = slope_plans[0.8]
    assert plan.complete, plan.reason
    assert_steps_sound(model, scene, plan)
    assert [s.limb for s in plan.steps] == [scene.cycle[i % 4] for i in range(len(plan.steps))]
    assert not any(s.reordered for s in plan.steps)
    assert all(s.reason == "" for s in plan.steps)


def test_ramp_phases_feasible_and_the_edge_needed(model):
    scene = dynbal.scenes.ramp(model=model)
    assert scene.cycle == [] and len(scene.phases) == 8
    plan = scene.plan(model)
    assert plan.complete, plan.reason
    kinds_seen = set()
    for phase, step in zip(scene.phases, plan.steps):
        assert step.posture.success, (phase.description, step.posture.reason)
        stance = dynbal.make_stance(phase.contacts)
        com = dynbal.compute_center_of_mass(model, model.data(), step.q)
        assert dynbal.check_motion(stance, mass=model.total_mass, com=com).feasible, phase.description
        kinds = {c.site: c.contact.kind for c in phase.contacts}
        kinds_seen.update(kinds.values())
        if kinds.get("left_sole") == "line":
            # The front edge carries what the rest cannot: without it the robot falls.
            assert not dynbal.check_motion(stance.without("left_sole"), mass=model.total_mass, com=com).feasible
    assert kinds_seen == {"point", "line", "surface"}
    assert [s.surface for s in plan.steps] == ["", "ramp", "handlebars", "handlebars", "", "top", "", "top"]
    # one limb per step: the hands one after the other
    assert [s.limb for s in plan.steps[2:4]] == ["left_hand_contact", "right_hand_contact"]
    both = list(scene.phases[:2]) + [dynbal.Phase("both hands", scene.phases[3].contacts)]
    with pytest.raises(ValueError, match="places both left_hand_contact and right_hand_contact"):
        dynbal.plan_phases(model, scene.world, scene.start, both, scene.options)


def test_plan_json(model, slope_plans, tmp_path):
    plan = slope_plans[0.2]
    path = tmp_path / "plan.json"
    assert plan.to_json(str(path)) is None
    data = json.loads(path.read_text())
    assert data == json.loads(plan.to_json())
    assert data["complete"] is True and len(data["steps"]) == len(plan.steps)
    first = data["steps"][0]
    assert first["limb"] == "right_hand_contact" and first["surface"] == "patch"
    np.testing.assert_allclose(first["q"], plan.steps[0].q, rtol=0, atol=0)
    assert first["target"]["mu"] == pytest.approx(0.2)
    assert [s["reordered"] for s in data["steps"]] == [s.reordered for s in plan.steps]


def test_world_and_planner_bad_input(model):
    w = dynbal.World()
    square = [[0, 0], [1, 0], [1, 1], [0, 1]]
    w.add_surface("floor", square, mu=0.8)
    with pytest.raises(ValueError, match="already"):
        w.add_surface("floor", square, mu=0.8)
    with pytest.raises(ValueError, match="convex"):
        w.add_surface("dent", [[0, 0], [1, 0], [0.5, 0.2], [1, 1], [0, 1]], mu=0.8)
    with pytest.raises(ValueError, match="not planar"):
        w.add_surface("bent", [[0, 0, 0], [1, 0, 0], [1, 1, 0.02], [0, 1, 0]], mu=0.8)
    with pytest.raises(ValueError, match="mu of surface 'ice'"):
        w.add_surface("ice", square, mu=-0.1)
    with pytest.raises(ValueError, match="not a rotation"):
        w.add_surface("skew", square, rotation=np.diag([1.0, 1.0, -1.0]), mu=0.5)
    with pytest.raises(ValueError, match="vertices of surface 'nan'"):
        w.add_surface("nan", [[0, 0], [1, np.nan], [1, 1]], mu=0.5)
    assert w.surface_at([0.5, 0.5, 0.0]) == "floor" and w.surface_at([0.5, 0.5, 0.5]) is None

    scene = dynbal.scenes.slope(model=model)
    args = dict(model=model, world=scene.world, start=scene.start, stride=0.15, steps=2, options=scene.options)
    with pytest.raises(ValueError, match="cycle must not be empty"):
        dynbal.plan_contacts(cycle=[], **args)
    with pytest.raises(ValueError, match="'nose'"):
        dynbal.plan_contacts(cycle=["right_hand_contact", "nose"], **args)
    with pytest.raises(ValueError, match="stride"):
        dynbal.plan_contacts(cycle=scene.cycle, **{**args, "stride": math.nan})
    with pytest.raises(ValueError, match="steps"):
        dynbal.plan_contacts(cycle=scene.cycle, **{**args, "steps": -3})
    with pytest.raises(ValueError, match="patch_mu"):
        dynbal.scenes.slope(patch_mu=0.0, model=model)
    with pytest.raises(TypeError, match="no field"):
        dynbal.PlannerOptions(stride=0.1)
    opts = dynbal.PlannerOptions(com_lean=[0.1, math.nan])
    with pytest.raises(ValueError, match="com_lean"):
        dynbal.plan_contacts(cycle=scene.cycle, **{**args, "options": opts})
