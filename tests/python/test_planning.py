"""dynbal.PostureGenerator against Pinocchio on the same URDF: the contact frames where the targets
say (1e-6 m, 1e-6 rad), joint limits, torques g(q) - Jbar'F recomputed by Pinocchio and within the
effort limits, and the stance feasible by check_motion with the reported wrenches; success on
random reachable stances, failure on unreachable ones; warm starts; bad input."""
import math

import numpy as np
import pytest

import dynbal
from dynbal.robots import humanoid_urdf_path

pin = pytest.importorskip("pinocchio")

SITES = ["left_sole", "right_sole", "left_hand_contact", "right_hand_contact"]


@pytest.fixture(scope="module")
def model():
    return dynbal.Model.humanoid()


@pytest.fixture(scope="module")
def pinocchio():
    """Pinocchio's model of the same URDF and the map from our q to its q."""
    pmodel = pin.buildModelFromUrdf(humanoid_urdf_path(), pin.JointModelFreeFlyer())
    return pmodel, pmodel.createData()


def pin_q(model, pmodel, q):
    out = np.zeros(pmodel.nq)
    for name in model.joint_names:
        joint = pmodel.joints[pmodel.getJointId(name)]
        ours = model.joint_q_index(name)
        out[joint.idx_q:joint.idx_q + joint.nq] = q[ours:ours + joint.nq]
    return out


def pin_to_ours_v(model, pmodel):
    """Index array: our velocity column j is Pinocchio's column perm[j]."""
    perm = []
    for name in model.joint_names:
        joint = pmodel.joints[pmodel.getJointId(name)]
        perm += range(joint.idx_v, joint.idx_v + joint.nv)
    return np.array(perm)


def cone(mu):
    return dynbal.FrictionCone(mu, 4, "A")


def target_at(model, q, site, mu=0.8):
    """A target on the site where its frame is at configuration q (a reachable placement)."""
    T = dynbal.compute_frame_placement(model, model.data(), q, model.contact_site(site).frame)
    return dynbal.ContactTarget(site, dynbal.Contact.from_site(model.contact_site(site), cone(mu)),
                                rotation=T[:3, :3], position=T[:3, 3])


def random_standing(model, rng):
    """A random standing posture whose own footprints hold it (check_motion margin >= 5 N)."""
    lo, hi = model.lower_position_limit, model.upper_position_limit
    while True:
        q = model.neutral()
        yaw, tilt = rng.uniform(-math.pi, math.pi), rng.uniform(-0.15, 0.15)
        axis = np.array([rng.uniform(-1, 1), rng.uniform(-1, 1), 0.0])
        axis /= max(np.linalg.norm(axis), 1e-9)
        R = (pin.AngleAxis(yaw, np.array([0.0, 0, 1])).matrix() @ pin.AngleAxis(tilt, axis).matrix())
        q[3:7] = pin.Quaternion(R).coeffs()
        for side in ("left", "right"):
            for joint, mid, half in (("hip_yaw", 0, 0.3), ("hip_roll", 0, 0.2), ("hip_pitch", -0.4, 0.5),
                                     ("knee", 0.6, 0.6), ("ankle_pitch", 0, 0.4), ("ankle_roll", 0, 0.2),
                                     ("shoulder_pitch", -0.5, 1.0), ("elbow", -0.8, 0.8)):
                i = model.joint_q_index(f"{side}_{joint}")
                q[i] = np.clip(mid + half * rng.uniform(-1, 1), lo[i], hi[i])
        targets = [target_at(model, q, s) for s in ("left_sole", "right_sole")]
        check = dynbal.check_motion(dynbal.make_stance(targets), mass=model.total_mass,
                                    com=dynbal.compute_center_of_mass(model, model.data(), q))
        if check.feasible and check.margin >= 5.0:
            return q, targets


def verify_against_pinocchio(model, pinocchio, contacts, sol):
    """Everything the solution claims, recomputed by Pinocchio and dynbal's feasibility module."""
    pmodel, pdata = pinocchio
    assert sol.success, sol.reason
    pq = pin_q(model, pmodel, sol.q)
    pin.forwardKinematics(pmodel, pdata, pq)
    pin.updateFramePlacements(pmodel, pdata)
    perm = pin_to_ours_v(model, pmodel)
    tau = pin.rnea(pmodel, pdata, pq, np.zeros(pmodel.nv), np.zeros(pmodel.nv))[perm]  # g(q)
    stance = dynbal.make_stance(contacts)
    for (_name, offset, size), t in zip(stance.layout, contacts):
        frame = pmodel.getFrameId(model.contact_site(t.site).frame)
        M = pdata.oMf[frame]
        if t.contact.kind == "point":  # its position only: where its point is
            point = M.translation + M.rotation @ np.r_[t.contact.vertices[0], 0.0]
            assert np.linalg.norm(point - t.reference_point()) < 1e-6
        else:  # the whole placement; the wrench's moment is about the frame origin here
            point = M.translation
            assert np.linalg.norm(M.translation - t.position) < 1e-6
            assert np.linalg.norm(pin.log3(t.rotation.T @ M.rotation)) < 1e-6
        # Pinocchio's world-aligned Jacobian, moved to the point the wrench acts at.
        J = pin.computeFrameJacobian(pmodel, pdata, pq, frame, pin.LOCAL_WORLD_ALIGNED)[:, perm]
        J[:3] -= pin.skew(point - M.translation) @ J[3:]
        tau -= J[:size].T @ sol.wrenches[offset:offset + size]
    np.testing.assert_allclose(sol.torques, tau, atol=1e-6 * max(1.0, np.abs(tau).max()))
    effort = model.effort_limit
    assert np.all(np.abs(tau[6:]) <= effort[6:] * (1 + 1e-6))
    lo, hi = model.lower_position_limit[7:], model.upper_position_limit[7:]
    assert np.all(sol.q[7:] >= lo) and np.all(sol.q[7:] <= hi)
    # Balanced inside the composite DBM, as check_motion sees it.
    com = pin.centerOfMass(pmodel, pdata, pq)
    np.testing.assert_allclose(sol.com, com, atol=1e-9)
    Z, E = stance.composite_matrix()
    W = model.total_mass * 9.81
    assert (Z @ sol.wrenches).min() >= -1e-6 * W
    residual = stance.contact_matrix(com) @ sol.wrenches
    residual[:3] += model.total_mass * np.asarray(model.gravity)
    assert np.abs(residual).max() <= 1e-6 * W
    check = dynbal.check_motion(stance, mass=model.total_mass, com=com)
    assert check.feasible
    assert sol.margin == pytest.approx(check.margin, abs=1e-9)


def test_slope_start_stance_against_pinocchio(model, pinocchio):
    scene = dynbal.scenes.slope(model=model)
    gen = dynbal.PostureGenerator(model)
    sol = gen.solve(contacts=scene.start, reference=scene.options.reference)
    verify_against_pinocchio(model, pinocchio, scene.start, sol)
    assert sol.contact_errors.shape == (4, 2)
    assert sol.contact_errors.max() < 1e-6


def test_random_reachable_stances_against_pinocchio(model, pinocchio):
    rng = np.random.default_rng(7)
    gen = dynbal.PostureGenerator(model)
    successes = 0
    for _ in range(30):
        _, targets = random_standing(model, rng)
        sol = gen.solve(contacts=targets)
        if sol.success:
            successes += 1
            verify_against_pinocchio(model, pinocchio, targets, sol)
    assert successes >= 29  # the C++ suite runs 200 cases and asks for >= 99 %


def test_unreachable_requests_fail_honestly(model):
    gen = dynbal.PostureGenerator(model)
    q = crouch(model, 0.4)
    left, right = target_at(model, q, "left_sole"), target_at(model, q, "right_sole")
    far = dynbal.ContactTarget("right_sole", right.contact, rotation=right.rotation,
                               position=right.position + [0.0, -3.0, 0.0])
    sol = gen.solve(contacts=[left, far])
    assert not sol.success
    assert sol.reason
    assert sol.contact_errors[:, 0].max() > 1e-3
    wall = pin.AngleAxis(-math.pi / 2, np.array([0.0, 1, 0])).matrix()
    slippery = [dynbal.ContactTarget(s, dynbal.Contact.from_site(model.contact_site(s), cone(0.2)),
                                     rotation=wall, position=[0.0, y, 0.0])
                for s, y in (("left_sole", 0.1), ("right_sole", -0.1))]
    sol = gen.solve(contacts=slippery)
    assert not sol.success and sol.reason


def crouch(model, knee):
    """Knees bent, soles flat: hip and ankle pitch take half the knee each."""
    q = model.neutral()
    for side in ("left", "right"):
        q[model.joint_q_index(f"{side}_hip_pitch")] = -knee / 2
        q[model.joint_q_index(f"{side}_knee")] = knee
        q[model.joint_q_index(f"{side}_ankle_pitch")] = -knee / 2
    return q


def test_warm_start_and_com_options(model, pinocchio):
    q = crouch(model, 0.5)
    targets = [target_at(model, q, "left_sole"), target_at(model, q, "right_sole")]
    gen = dynbal.PostureGenerator(model)
    first = gen.solve(contacts=targets)
    moved = [targets[0], dynbal.ContactTarget("right_sole", targets[1].contact, rotation=targets[1].rotation,
                                              position=targets[1].position + [0.05, -0.05, 0.0])]
    cold = gen.solve(contacts=moved)
    gen.solve(contacts=targets)
    warm = gen.solve(contacts=moved, q_init=first.q)
    assert cold.success and warm.success
    assert warm.iterations < cold.iterations
    verify_against_pinocchio(model, pinocchio, moved, warm)
    box = np.array([[first.com[0] + 0.02, -np.inf, -np.inf], [np.inf, np.inf, np.inf]])
    boxed = gen.solve(contacts=targets, com=box)
    assert boxed.success and boxed.com[0] >= first.com[0] + 0.02 - 1e-6
    with pytest.raises(ValueError, match="com must be"):
        gen.solve(contacts=targets, com=np.zeros((2, 2)))


def test_posture_bad_input(model):
    gen = dynbal.PostureGenerator(model)
    q = model.neutral()
    t = target_at(model, q, "left_sole")
    with pytest.raises(ValueError, match="contacts must not be empty"):
        gen.solve(contacts=[])
    with pytest.raises(ValueError, match="left_ear"):
        gen.solve(contacts=[dynbal.ContactTarget("left_ear", t.contact)])
    with pytest.raises(ValueError, match="not a rotation"):
        gen.solve(contacts=[dynbal.ContactTarget("left_sole", t.contact, rotation=2 * np.eye(3))])
    with pytest.raises(ValueError, match="position"):
        gen.solve(contacts=[dynbal.ContactTarget("left_sole", t.contact, position=[np.nan, 0, 0])])
    with pytest.raises(ValueError, match="two targets"):
        gen.solve(contacts=[t, t])
    bad = q.copy()
    bad[9] = np.nan
    with pytest.raises(ValueError, match="q_init"):
        gen.solve(contacts=[t], q_init=bad)
    with pytest.raises(ValueError, match="min_margin"):
        dynbal.PostureGenerator(model, dynbal.PostureOptions(min_margin=-1.0))
    with pytest.raises(ValueError, match="hessian"):
        dynbal.PostureOptions(hessian="exact")
    with pytest.raises(TypeError, match="no field"):
        dynbal.PostureOptions(tolerence=1e-6)


def verified_ramp_plan(model, pinocchio, **posture_options):
    """The ramp's eight phases planned with these PostureOptions fields, every posture verified by
    Pinocchio (verify_against_pinocchio)."""
    scene = dynbal.scenes.ramp(model=model)
    options = scene.options
    posture = options.posture
    for key, value in posture_options.items():
        setattr(posture, key, value)
    options.posture = posture
    plan = dynbal.plan_phases(model, scene.world, scene.start, scene.phases, options)
    assert plan.complete, plan.reason
    for phase, step in zip(scene.phases, plan.steps):
        verify_against_pinocchio(model, pinocchio, list(phase.contacts), step.posture)
    return plan


def test_torque_weight_leaves_torque_to_spare(model, pinocchio):
    """The ramp's three-contact stances (one foot on the 45-degree ramp, both hands on the bars) with
    and without the torque cost: without it the plan uses a shoulder's whole effort (measured 1.00
    of it), with torque_weight = 1 at most 64 % of any joint's."""
    def peak_ratio(torque_weight):
        plan = verified_ramp_plan(model, pinocchio, torque_weight=torque_weight)
        return [np.max(np.abs(s.posture.torques[6:]) / model.effort_limit[6:]) for s in plan.steps]
    plain, spared = peak_ratio(0.0), peak_ratio(1.0)
    assert max(plain[4:7]) >= 0.99  # the hands' stances: a joint at its limit
    assert max(spared) <= 0.9
    assert all(s <= p + 1e-9 for s, p in zip(spared[4:7], plain[4:7]))
    with pytest.raises(ValueError, match="torque_weight"):
        dynbal.PostureGenerator(model, dynbal.PostureOptions(torque_weight=-1.0))
    with pytest.raises(ValueError, match="torque_weight"):
        dynbal.PostureGenerator(model, dynbal.PostureOptions(torque_weight=float("nan")))


def test_joint_limit_margin_keeps_joints_inside(model, pinocchio):
    """The ramp plan's postures sit on joint limits (a straight knee, the ankle at its stop on the
    45-degree ramp); with joint_limit_margin = 0.03 every joint of every posture is 0.03 inside
    (to Ipopt's bound tolerance)."""
    lo, hi = model.lower_position_limit[7:], model.upper_position_limit[7:]

    def inside(margin):
        plan = verified_ramp_plan(model, pinocchio, joint_limit_margin=margin)
        return min(np.minimum(s.q[7:] - lo, hi - s.q[7:]).min() for s in plan.steps)
    assert inside(0.0) < 1e-6
    assert inside(0.03) >= 0.03 - 1e-7  # (0.05 leaves no posture for the sixth phase: 1.7 mm short)
    with pytest.raises(ValueError, match="joint_limit_margin"):
        dynbal.PostureGenerator(model, dynbal.PostureOptions(joint_limit_margin=-0.1))
