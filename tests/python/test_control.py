"""The Python API of the whole-body controller: the issue's snippet as written, shapes and
layouts, tasks changed in place, and bad input (ValueError/TypeError, nothing half-changed)."""
import threading

import numpy as np
import pytest

import dynbal
from dynbal.standing import FEET, HANDS, standing_configuration, standing_controller


@pytest.fixture(scope="module")
def model():
    return dynbal.Model.humanoid()


@pytest.fixture(scope="module")
def q0(model):
    return standing_configuration(model)


def test_issue_snippet(model, q0):
    ctrl = dynbal.WholeBodyController(model)
    cone = dynbal.FrictionCone(mu=0.8, faces=8)
    sole_l = dynbal.SurfaceContact(vertices=model.contact_site("left_sole").vertices, cone=cone)
    sole_r = dynbal.SurfaceContact(vertices=model.contact_site("right_sole").vertices, cone=cone)
    assert ctrl.add_contact("left_sole", sole_l) == 0
    assert ctrl.add_contact("right_sole", sole_r) == 1
    R = np.array([[1.0, 0, 0], [0, 0, 1], [0, -1, 0]])  # a wall on the right: normal +y
    ctrl.add_contact("right_hand_contact", dynbal.PointContact(cone=dynbal.FrictionCone(mu=0.2, faces=8)),
                     surface_rotation=R)
    assert ctrl.layout == [("left_sole", 0, 6), ("right_sole", 6, 6), ("right_hand_contact", 12, 3)]
    ctrl.remove_contact("right_hand_contact")
    assert not ctrl.has_contact("right_hand_contact") and ctrl.has_contact("left_sole")
    ctrl.set_tasks([
        dynbal.TorqueLimits(),
        dynbal.ContactStability(),
        dynbal.ComTask(acceleration=[0.0, 0.1, 0.0]),
        [dynbal.FrameTask("left_hand_contact", acceleration=[0, 0, 0.5], mask="linear")],
        dynbal.OrientationTask("pelvis", target=np.eye(3), kp=100.0, kd=20.0),
        dynbal.PostureTask(target=model.neutral(), kp=50.0, kd=14.0),
    ])
    v = np.zeros(model.nv)
    out = ctrl.compute(q0, v)
    assert out.tau.shape == (model.nv - 6,) and out.qdd.shape == (model.nv,)
    assert out.wrenches.shape == (12,) and ctrl.wrench_size == 12
    assert (ctrl.acceleration_size, ctrl.torque_size) == (model.nv, model.nv - 6)
    np.testing.assert_array_equal(out.x, np.concatenate([out.qdd, out.tau, out.wrenches]))
    assert [level.name for level in out.levels] == ["torque_limits", "contact_stability", "com", "left_hand_contact",
                                                     "pelvis", "posture"]
    assert all(isinstance(level.residual, float) for level in out.levels)
    assert out.levels[0].satisfied and out.levels[1].satisfied and out.levels[2].satisfied
    assert 0.0 < out.solve_time < 1.0
    # standing still with a small CoM acceleration: the feet carry the weight
    assert out.wrenches[2] + out.wrenches[8] == pytest.approx(model.total_mass * 9.81, rel=0.05)
    np.testing.assert_array_equal(ctrl.output.x, out.x)

    levels = ctrl.hierarchy(q0, v)
    assert len(levels) == 7
    n = model.nv + (model.nv - 6) + 12
    for level in levels:
        assert level.A.shape[1] == level.C.shape[1] == n
        assert level.b.shape == (level.A.shape[0],)
        assert level.lower.shape == level.upper.shape == (level.C.shape[0],)
    assert levels[0].A.shape[0] == model.nv + 12 and levels[0].C.shape == (0, n)
    assert [level.name for level in levels[1:]] == [level.name for level in out.levels]
    torque = levels[1]
    assert torque.A.shape == (0, n) and np.isfinite(torque.upper).all()
    # hierarchy() changes neither the answer nor the warm starts: a second tick is bit for bit the
    # one of a controller that made no hierarchy() call in between
    np.testing.assert_array_equal(ctrl.output.x, out.x)
    twin = dynbal.WholeBodyController(model)
    for name, contact in (("left_sole", sole_l), ("right_sole", sole_r)):
        twin.add_contact(name, contact)
    twin.set_tasks([ctrl.task(name) for name in ("torque_limits", "contact_stability", "com")]
                   + [[ctrl.task("left_hand_contact")], ctrl.task("pelvis"), ctrl.task("posture")])
    np.testing.assert_array_equal(twin.compute(q0, v).x, out.x)
    np.testing.assert_array_equal(twin.compute(q0, v).x, ctrl.compute(q0, v).x)


def test_tasks_keep_their_values(model, q0):
    com = dynbal.ComTask(target=[0.1, 0.2, 0.3], velocity=[1, 2, 3], kp=4.0, kd=5.0, name="c")
    np.testing.assert_array_equal(com.target, [0.1, 0.2, 0.3])
    np.testing.assert_array_equal(com.velocity, [1, 2, 3])
    np.testing.assert_array_equal(com.acceleration, np.zeros(3))
    assert (com.kp, com.kd, com.name) == (4.0, 5.0, "c")
    frame = dynbal.FrameTask("left_hand_contact", mask="angular", target=(np.eye(3), [1, 2, 3]))
    assert frame.name == frame.frame == "left_hand_contact" and frame.mask == "angular"
    np.testing.assert_array_equal(frame.target[:3, 3], [1, 2, 3])
    frame.target = np.diag([1.0, -1.0, -1.0, 1.0])
    np.testing.assert_array_equal(frame.target, np.diag([1.0, -1.0, -1.0, 1.0]))
    assert frame.acceleration.shape == (0,)
    np.testing.assert_array_equal(dynbal.TorqueLimits(limit=30).limit, [30.0])
    assert dynbal.TorqueLimits().limit.shape == (0,)
    assert dynbal.PostureTask().target.shape == (0,)
    assert dynbal.JointLimits(0.1).horizon == 0.1
    assert dynbal.ContactStability().name == "contact_stability"
    assert dynbal.OrientationTask("pelvis", name="trunk").name == "trunk"


def test_task_changes_in_place(model, q0):
    ctrl = standing_controller(model, q0, hands=0)
    v = np.zeros(model.nv)
    com = ctrl.task("com")
    assert isinstance(com, dynbal.ComTask) and ctrl.task("com") is com
    before = ctrl.compute(q0, v).qdd.copy()
    com.acceleration = [0.0, 0.3, 0.0]
    out = ctrl.compute(q0, v)
    J = dynbal.compute_center_of_mass_jacobian(model, model.data(), q0)
    a = J @ out.qdd + dynbal.compute_center_of_mass_acceleration_bias(model, model.data(), q0, v)
    # at the target with zero velocity, the CoM follows the feed-forward exactly
    np.testing.assert_allclose(a, [0.0, 0.3, 0.0], atol=1e-8)
    assert not np.allclose(out.qdd, before)
    # the objects given to set_tasks are copies: changing them changes nothing
    mine = dynbal.ComTask(acceleration=[0, 0, 0.2])
    ctrl.set_tasks([dynbal.TorqueLimits(), dynbal.ContactStability(), mine])
    mine.acceleration = [0.0, 0.0, -5.0]
    out = ctrl.compute(q0, v)
    bias = dynbal.compute_center_of_mass_acceleration_bias(model, model.data(), q0, v)
    np.testing.assert_allclose(J @ out.qdd + bias, [0, 0, 0.2], atol=1e-8)
    # an older task object stays usable (no longer feeds the controller)
    com.kp = 3.0
    assert com.kp == 3.0
    assert ctrl.task("com") is not com


def test_contacts_change_at_the_next_tick(model, q0):
    ctrl = standing_controller(model, q0, hands=0)
    v = np.zeros(model.nv)
    assert ctrl.compute(q0, v).wrenches.shape == (12,)
    ctrl.add_contact(HANDS[0], dynbal.PointContact(cone=dynbal.FrictionCone(0.5, 4)))
    out = ctrl.compute(q0, v)
    assert out.wrenches.shape == (15,) and ctrl.layout[-1] == (HANDS[0], 12, 3)
    ctrl.remove_contact(FEET[1])
    out = ctrl.compute(q0, v)
    assert ctrl.layout == [(FEET[0], 0, 6), (HANDS[0], 6, 3)] and out.wrenches.shape == (9,)
    # a foot replaced by its front edge (toe-off) as a line contact
    ctrl.remove_contact(FEET[0])
    sole = model.contact_site(FEET[0]).vertices
    front = sole[np.argsort(-sole[:, 0])[:2]]
    ctrl.add_contact(FEET[0], dynbal.LineContact(points=front, cone=dynbal.FrictionCone(0.8, 8)))
    assert ctrl.compute(q0, v).wrenches.shape == (9,)
    assert len(ctrl.stance) == 2


def test_threads(model, q0):
    """compute() runs without the GIL: two threads on two controllers, and two on one (its
    calls are serialised), all get the answer of a lone controller's warm ticks (to the rounding
    by which warm ticks at one state differ, ~1e-11 here)."""
    v = np.zeros(model.nv)
    lone = standing_controller(model, q0)
    expected = [lone.compute(q0, v).x.copy() for _ in range(3)][-1]
    ctrls = [standing_controller(model, q0), standing_controller(model, q0)]
    results = [None, None]

    def run(i):
        for _ in range(50):
            results[i] = ctrls[i].compute(q0, v).x
    for shared in (False, True):
        if shared:
            ctrls[1] = ctrls[0]
        threads = [threading.Thread(target=run, args=(i,)) for i in range(2)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        for r in results:
            np.testing.assert_allclose(r, expected, rtol=0, atol=1e-9 * np.abs(expected).max())


def test_time_budget(model, q0):
    """An anytime tick: with its budget spent before the first QP, compute() still solves the
    first equality level (the CoM) with the torque limits and stability above it, and stops;
    the dynamics and the torque limits hold (checked on hierarchy()'s matrices)."""
    ctrl = standing_controller(model, q0)
    v = np.zeros(model.nv)
    full = ctrl.compute(q0, v)
    assert full.levels_solved == 6 and all(level.solved for level in full.levels)
    out = ctrl.compute(q0, v, time_budget=1e-9)
    assert out.levels_solved == 3
    assert [level.solved for level in out.levels] == [True, True, True, False, False, False]
    assert out.levels[0].satisfied and out.levels[1].satisfied
    level0 = ctrl.hierarchy(q0, v)[0]
    np.testing.assert_allclose(level0.A @ out.x, level0.b, atol=1e-8 * max(1.0, np.abs(level0.b).max()))
    assert np.all(np.abs(out.tau) <= model.effort_limit[6:] + 1e-7)
    assert ctrl.compute(q0, v, time_budget=10.0).levels_solved == 6
    for bad in (0.0, -1.0, float("nan")):
        with pytest.raises(ValueError, match="time_budget"):
            ctrl.compute(q0, v, time_budget=bad)


def unchanged_by(make, bad_call, error, match=None):
    """bad_call(ctrl) raises `error` and leaves the controller as it was: its next tick is bit
    for bit that of a twin that never made the call."""
    ctrl, twin = make(), make()
    q, v = standing_configuration(ctrl.model), np.zeros(ctrl.model.nv)
    ctrl.compute(q, v)
    twin.compute(q, v)
    with pytest.raises(error, match=match):
        bad_call(ctrl)
    np.testing.assert_array_equal(ctrl.compute(q, v).x, twin.compute(q, v).x)


# ---- bad input -------------------------------------------------------------------------------

def test_bad_state(model, q0):
    make = lambda: standing_controller(model, q0, hands=0)  # noqa: E731
    v = np.zeros(model.nv)
    bad_q, bad_v = q0.copy(), v.copy()
    bad_q[10], bad_v[3] = np.nan, np.inf
    for call, error, match in [
        (lambda c: c.compute(q0[:-1], v), ValueError, "q"),
        (lambda c: c.compute(q0, np.zeros(model.nv + 1)), ValueError, "v"),
        (lambda c: c.compute(bad_q, v), ValueError, "finite"),
        (lambda c: c.compute(q0, bad_v), ValueError, "finite"),
        (lambda c: c.hierarchy(q0[:5], v), ValueError, "q"),
        (lambda c: c.compute("q", v), TypeError, None),
    ]:
        unchanged_by(make, call, error, match)


def test_bad_contacts(model, q0):
    ctrl = standing_controller(model, q0, hands=0)
    layout = ctrl.layout
    point = dynbal.PointContact(cone=dynbal.FrictionCone(0.5, 4))
    with pytest.raises(ValueError, match="no_such_frame"):
        ctrl.add_contact("no_such_frame", point)
    with pytest.raises(ValueError, match="left_sole"):
        ctrl.add_contact("left_sole", point)  # a duplicate name
    with pytest.raises(ValueError, match="rotation"):
        ctrl.add_contact(HANDS[0], point, surface_rotation=2.0 * np.eye(3))
    with pytest.raises(ValueError, match="rotation"):
        ctrl.add_contact(HANDS[0], point, surface_rotation=np.diag([1.0, 1.0, -1.0]))  # a reflection
    with pytest.raises(ValueError):  # a surface's orientation is its frame's
        ctrl.add_contact(HANDS[0], dynbal.SurfaceContact(vertices=model.contact_site("left_sole").vertices,
                                                         cone=dynbal.FrictionCone(0.5, 4)), surface_rotation=np.eye(3))
    with pytest.raises(ValueError, match=HANDS[1]):
        ctrl.remove_contact(HANDS[1])
    with pytest.raises(TypeError):
        ctrl.add_contact(HANDS[0], "point")
    with pytest.raises(TypeError):
        ctrl.add_contact(HANDS[0], point, surface_rotation=np.eye(2))
    assert ctrl.layout == layout
    ctrl.compute(q0, np.zeros(model.nv))


@pytest.mark.parametrize("levels, match", [
    ([], "empty|level"),
    ([[]], "empty|level"),
    ([dynbal.ComTask(kp=-1.0)], "kp|gain"),
    ([dynbal.ComTask(kd=-0.5)], "kd|gain"),
    ([dynbal.PostureTask(target=np.zeros(5))], "target"),
    ([dynbal.PostureTask(velocity=np.zeros(3))], "velocity"),
    ([dynbal.FrameTask("left_hand_contact", acceleration=np.zeros(4))], "acceleration"),
    ([dynbal.FrameTask("left_hand_contact", mask="linear", acceleration=np.zeros(6))], "acceleration"),
    ([dynbal.FrameTask("no_such_frame")], "no_such_frame"),
    ([dynbal.OrientationTask("no_such_frame")], "no_such_frame"),
    ([dynbal.OrientationTask("pelvis", target=2.0 * np.eye(3))], "rotation"),
    ([dynbal.TorqueLimits(limit=np.ones(3))], "limit"),
    ([dynbal.TorqueLimits(limit=-1.0)], "limit"),
    ([dynbal.JointLimits(horizon=0.0)], "horizon"),
    ([dynbal.ComTask(), dynbal.ComTask()], "com"),  # duplicate names
])
def test_bad_task_lists(model, q0, levels, match):
    # the previous list stays, with its task objects
    unchanged_by(lambda: standing_controller(model, q0, hands=0), lambda c: c.set_tasks(levels), ValueError, match)
    ctrl = standing_controller(model, q0, hands=0)
    with pytest.raises(ValueError):
        ctrl.set_tasks(levels)
    assert isinstance(ctrl.task("com"), dynbal.ComTask)


def test_bad_task_types(model, q0):
    ctrl = standing_controller(model, q0, hands=0)
    with pytest.raises(TypeError, match="entry 1"):
        ctrl.set_tasks([dynbal.TorqueLimits(), 3.0])
    with pytest.raises(TypeError, match="entry 0 item 1"):
        ctrl.set_tasks([[dynbal.ComTask(), [dynbal.PostureTask()]]])  # levels nest one level only
    with pytest.raises(TypeError):
        ctrl.set_tasks(dynbal.ComTask())
    with pytest.raises(TypeError):
        dynbal.ComTask(target=[1.0, 2.0])
    with pytest.raises(ValueError, match="mask"):
        dynbal.FrameTask("pelvis", mask="sideways")
    with pytest.raises(ValueError, match="last row"):
        dynbal.FrameTask("pelvis", target=np.ones((4, 4)))
    assert isinstance(ctrl.task("com"), dynbal.ComTask)


def test_bad_task_names_and_in_place_values(model, q0):
    ctrl = standing_controller(model, q0, hands=0)
    v = np.zeros(model.nv)
    with pytest.raises(ValueError, match="nothing"):
        ctrl.task("nothing")
    twin = standing_controller(model, q0, hands=0)
    ctrl.compute(q0, v)
    twin.compute(q0, v)
    posture = ctrl.task("posture")
    posture.kp = -1.0
    with pytest.raises(ValueError, match="kp|gain"):
        ctrl.compute(q0, v)
    posture.kp = 50.0
    posture.target = np.zeros(3)
    with pytest.raises(ValueError, match="target"):
        ctrl.compute(q0, v)
    posture.target = q0
    np.testing.assert_array_equal(ctrl.compute(q0, v).x, twin.compute(q0, v).x)


def test_no_tasks_yet(model, q0):
    ctrl = dynbal.WholeBodyController(model)
    with pytest.raises(ValueError):
        ctrl.compute(q0, np.zeros(model.nv))


def test_bad_settings(model):
    settings = dynbal.ControllerSettings()
    settings.force_weight = 0.0
    with pytest.raises(ValueError, match="force_weight"):
        dynbal.WholeBodyController(model, settings)
    with pytest.raises(ValueError):
        dynbal.ControllerSettings().hull_backend = "other"
