"""The whole-body controller against answers it did not compute.

On random ticks of the humanoid (q near a standing pose, random v, random targets, 2-4 contacts
with hands as point contacts, targets that saturate the torque limits):
- lexicographic optimality: every level's residual equals the one an independent cascade of
  QPs (quadprog, on numpy null spaces) finds on hierarchy()'s matrices, level by level;
- physics, by Pinocchio on the same URDF: H q̈ + h0 = Sᵀτ + J̄ᵀF_ext and zero acceleration of
  every contact, F_ext inside the composite DBM of a dynbal.Stance built here from Pinocchio's
  frame placements, |τ| within the limits whenever level 1 is satisfied.
"""
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import dynbal
from dynbal.standing import FEET, HANDS, standing_configuration

quadprog = pytest.importorskip("quadprog")
pin = pytest.importorskip("pinocchio")

#: Residuals agree to this, relative to max(1, residual). It is the cascade's own accuracy: the
#: rows it holds are widened by HOLD_MARGINS (quadprog needs some room on the degenerate vertices
#: these problems have), and on such ticks the next level's optimum moves by up to 22 per 1e-9 of
#: widening on a residual of 2e4, i.e. 1e-5 relative at 1e-11.
RESIDUAL_RTOL = 1e-5
#: Below a level where the controller and the independent cascade differ by more than this
#: (relative to max(1, residual)), their lower levels are not compared: a lexicographic problem
#: can be ill-conditioned there (seen: a CoM level 6e-8 apart, the next level 4 % apart, each
#: answer optimal below its own CoM answer, as the conditioned cascade confirms).
TIE_RTOL = 1e-8
#: Level 0 (the physics) holds to this, relative to max(1, the size of its terms).
PHYSICS_TOL = 1e-8
#: The cascade widens the inequalities it holds by the first of these (relative to 1 + |C x|;
#: besides their optimal slack) with which quadprog finds every level feasible, so that rounding
#: in its own earlier answers never makes a later QP infeasible.
HOLD_MARGINS = (1e-11, 1e-10, 1e-9)
#: The cascade's proximal-point weights (relative to |M|^2: the first, divided by 10 at every
#: iteration down to the floor) and its cap on iterations.
PROXIMAL_WEIGHT, PROXIMAL_FLOOR, PROXIMAL_ITERATIONS = 1e-3, 1e-9, 500

CONTACT_SETS = [FEET, (FEET[0], HANDS[1]), FEET + (HANDS[0],), FEET + HANDS]


# ---- random ticks ----------------------------------------------------------------------------

def random_state(model, rng, q0):
    q = q0.copy()
    q[:3] += rng.normal(scale=0.02, size=3)
    q[3:7] = Rotation.from_rotvec(rng.normal(scale=0.05, size=3)).as_quat()  # x y z w, as dynbal's
    q[7:] += rng.normal(scale=0.05, size=model.nq - 7)
    q[7:] = np.clip(q[7:], model.lower_position_limit[7:], model.upper_position_limit[7:])
    return q, rng.normal(scale=0.3, size=model.nv)


def random_tasks(model, rng, contacts):
    """The benchmark's levels with random targets and gains, torque limits tight enough that
    the CoM and hand targets often saturate them, joint limits, and a level shared by two frame
    tasks."""
    data = model.data()
    q0 = standing_configuration(model)
    free_hands = [h for h in HANDS if h not in contacts]
    limit = rng.uniform(0.2, 1.0) * model.effort_limit[6:]
    levels = [dynbal.TorqueLimits(limit=limit), dynbal.ContactStability(),
              dynbal.ComTask(acceleration=rng.normal(scale=1.0, size=3),
                             target=dynbal.compute_center_of_mass(model, data, q0) + rng.uniform(-0.03, 0.03, 3),
                             velocity=rng.normal(scale=0.1, size=3), kp=rng.uniform(0, 100), kd=rng.uniform(0, 20))]
    frame_level = [dynbal.FrameTask(hand, acceleration=rng.normal(scale=5.0, size=3), mask="linear",
                                    target=(np.eye(3), rng.uniform(-0.5, 0.5, 3)), kp=rng.uniform(0, 50), kd=5.0)
                   for hand in free_hands[:1]]
    frame_level.append(dynbal.FrameTask("head", mask="angular", acceleration=rng.normal(size=3),
                                        target=(Rotation.random(random_state=rng).as_matrix(), np.zeros(3)),
                                        kp=rng.uniform(0, 20), kd=3.0))
    levels.append(frame_level)
    levels.append(dynbal.OrientationTask("pelvis",
                                         target=Rotation.from_rotvec(rng.normal(scale=0.2, size=3)).as_matrix(),
                                         velocity=rng.normal(scale=0.5, size=3), kp=rng.uniform(0, 100),
                                         kd=rng.uniform(0, 20)))
    levels.append(dynbal.PostureTask(target=random_state(model, rng, q0)[0], kp=rng.uniform(0, 50),
                                     kd=rng.uniform(0, 14)))
    # Joint limits bound the accelerations: without them, the exact optimum of a CoM target the
    # feet cannot give is reached by flapping the light toes at 1e5 rad/s^2.
    levels.insert(2, dynbal.JointLimits(horizon=rng.uniform(0.02, 0.2)))
    # Last, one contact's wrench at a random value (often out of reach: met in least squares).
    held = contacts[int(rng.integers(len(contacts)))]
    levels.append(dynbal.ContactWrenchTask(held, wrench=rng.normal(scale=50.0, size=6 if held in FEET else 3)))
    return levels


def random_controller(model, rng, contacts):
    ctrl = dynbal.WholeBodyController(model)
    for name in contacts:
        cone = dynbal.FrictionCone(mu=rng.uniform(0.3, 1.0), faces=int(rng.integers(4, 9)))
        if name in FEET:
            ctrl.add_contact(name, dynbal.SurfaceContact(vertices=model.contact_site(name).vertices, cone=cone))
        else:  # a hand on a support whose normal leans at random
            ctrl.add_contact(name, dynbal.PointContact(cone=cone),
                             surface_rotation=Rotation.from_rotvec(rng.normal(scale=0.5, size=3)).as_matrix())
    ctrl.set_tasks(random_tasks(model, rng, contacts))
    return ctrl


def ticks(model, seed, count):
    """(ctrl, q, v, out) of `count` consecutive ticks (warm) on one random controller per
    contact set."""
    rng = np.random.default_rng(seed)
    q0 = standing_configuration(model)
    for contacts in CONTACT_SETS:
        ctrl = random_controller(model, rng, contacts)
        for _ in range(count):
            q, v = random_state(model, rng, q0)
            yield contacts, ctrl, q, v, ctrl.compute(q, v)


@pytest.fixture(scope="module")
def model():
    return dynbal.Model.humanoid()


# ---- the independent cascade -----------------------------------------------------------------

def residual(level, x):
    """|A x - b|^2 + |max(0, C x - upper)|^2 + |max(0, lower - C x)|^2."""
    c = level.C @ x
    return float(np.sum((level.A @ x - level.b) ** 2) + np.sum(np.maximum(0.0, c - level.upper) ** 2)
                 + np.sum(np.maximum(0.0, level.lower - c) ** 2))


def one_sided(C, lower, upper):
    """Rows G, h with G z >= h for the finite sides of lower <= C z <= upper."""
    lo, up = np.isfinite(lower), np.isfinite(upper)
    return np.vstack([C[lo], -C[up]]), np.concatenate([lower[lo], -upper[up]])


def level_qp(M, c, D, lower, upper, held_G, held_h):
    """min |M y - c|^2 + |w|^2 s.t. lower - w <= D y <= upper + w, w >= 0, held_G y >= held_h,
    by quadprog, which needs a positive definite objective: proximal-point iterations
    y_{j+1} = argmin f(y) + rho |y - y_j|^2 from y_0 = 0 (the levels above's optimum), which
    converge to a minimiser of f itself (a fixed regularisation would bias the answer wherever
    the optimal set lies far from y = 0). Returns y and the slacks w."""
    r, k = M.shape[1], D.shape[0]
    if r + k == 0:  # nothing left to choose
        return np.zeros(0), np.zeros(0)
    scale = max(1.0, np.linalg.norm(M, 2) ** 2 if M.size else 1.0)
    G = np.zeros((r + k, r + k))
    G[r:, r:] = 2.0 * np.eye(k)
    a0 = np.concatenate([2.0 * M.T @ c, np.zeros(k)])
    lo, up = np.isfinite(lower), np.isfinite(upper)
    eye = np.eye(k)
    Cq = np.vstack([np.hstack([D[lo], eye[lo]]), np.hstack([-D[up], eye[up]]), np.hstack([np.zeros((k, r)), eye]),
                    np.hstack([held_G, np.zeros((held_G.shape[0], k))])])
    bq = np.concatenate([lower[lo], -upper[up], np.zeros(k), held_h])
    y = np.zeros(r)
    for j in range(PROXIMAL_ITERATIONS):
        rho = scale * max(PROXIMAL_WEIGHT * 0.1 ** j, PROXIMAL_FLOOR)  # large steps once near
        G[:r, :r] = 2.0 * (M.T @ M) + 2.0 * rho * np.eye(r)
        a = a0.copy()
        a[:r] += 2.0 * rho * y
        z = quadprog.solve_qp(G, a, Cq.T, bq, 0)[0] if Cq.shape[0] else np.linalg.solve(G, a)
        step = np.abs(z[:r] - y).max(initial=0.0)
        y = z[:r]
        if step <= 1e-11 * (1.0 + np.abs(y).max(initial=0.0)):
            break
    return y, np.maximum(z[r:], 0.0)


def cascade(levels, along=None, margin=HOLD_MARGINS[0]):
    """Each task level's optimal residual, level by level, and the final point. x = x_p + N y with
    N an orthonormal basis of everything the levels above leave free (level 0's and every
    equality level's A x, by SVD), their inequalities held widened by their slacks.

    Without `along`, each level is held at the cascade's own optimum (a fully independent
    answer). With along=x (the controller's answer), each level is held at x's own values
    instead: the residuals are then each level's optimum among the points that keep every level
    above exactly as x does, and x is lexicographically optimal exactly when it reaches every
    one of them (by induction from level 1, whose problem is the same in both)."""
    A0, b0 = levels[0].A, levels[0].b
    U, s, Vt = np.linalg.svd(A0)
    rank = int(np.sum(s > 1e-12 * s[0]))
    xp = Vt[:rank].T @ ((U[:, :rank].T @ b0) / s[:rank]) if along is None else np.asarray(along, float)
    N = Vt[rank:].T
    held_C, held_lo, held_up = np.zeros((0, A0.shape[1])), np.zeros(0), np.zeros(0)
    out = []
    for level in levels[1:]:
        M, c = level.A @ N, level.b - level.A @ xp
        Cx = level.C @ xp
        G, h = one_sided(held_C @ N, held_lo - held_C @ xp, held_up - held_C @ xp)
        try:
            y, w = level_qp(M, c, level.C @ N, level.lower - Cx, level.upper - Cx, G, h)
        except ValueError as error:  # quadprog: "constraints are inconsistent"
            raise ValueError(f"cascade, level {level.name}: {error}") from error
        out.append(float(np.sum((M @ y - c) ** 2) + np.sum(w ** 2)))
        if along is not None:  # hold the level as x has it: x's own slacks
            y = np.zeros_like(y)
            w = np.maximum(0.0, np.maximum(Cx - level.upper, level.lower - Cx))
        # hold this level's optimum: its inequalities widened by their slacks ...
        widen = margin * (1.0 + np.abs(level.C @ (xp + N @ y)))
        held_C = np.vstack([held_C, level.C])
        held_lo = np.concatenate([held_lo, level.lower - w - widen])
        held_up = np.concatenate([held_up, level.upper + w + widen])
        # ... and its A x, by moving to the optimum and keeping only the directions A does not see
        xp = xp + N @ y
        # the optimum itself stays feasible for every later QP, whatever the solvers' rounding
        at = held_C @ xp
        held_lo = np.minimum(held_lo, at - margin * (1.0 + np.abs(at)))
        held_up = np.maximum(held_up, at + margin * (1.0 + np.abs(at)))
        if M.size:
            _, sm, Vm = np.linalg.svd(M)
            rank = int(np.sum(sm > 1e-9 * max(1.0, sm[0])))
            N = N @ Vm[rank:].T
    return out, xp


def test_cascade_oracle_on_a_small_hierarchy():
    """The oracle itself, on a problem solved by hand: x in R^2, level 0 none; level 1 x0 <= 1
    (inequality), level 2 x0 = 3 and x1 = 2 (least squares: x0 = 1), level 3 x1 = 5 (x1 fixed
    by level 2: residual 9)."""
    class Level:
        def __init__(self, A=None, b=None, C=None, lower=None, upper=None):
            self.A = np.zeros((0, 2)) if A is None else np.array(A, float)
            self.b = np.zeros(0) if b is None else np.array(b, float)
            self.C = np.zeros((0, 2)) if C is None else np.array(C, float)
            self.lower = np.zeros(0) if lower is None else np.array(lower, float)
            self.upper = np.zeros(0) if upper is None else np.array(upper, float)
    levels = [Level(A=np.zeros((1, 2)), b=[0.0]), Level(C=[[1, 0]], lower=[-np.inf], upper=[1.0]),
              Level(A=np.eye(2), b=[3.0, 2.0]), Level(A=[[0, 1]], b=[5.0])]
    np.testing.assert_allclose(cascade(levels)[0], [0.0, 4.0, 9.0], atol=1e-9)
    # an unsatisfiable inequality level is met with the least violation and then held
    levels[1] = Level(C=[[1, 0], [-1, 0]], lower=[-np.inf, -np.inf], upper=[1.0, -2.0])  # x0 <= 1, x0 >= 2
    np.testing.assert_allclose(cascade(levels)[0], [0.5, 1.5 ** 2, 9.0], atol=1e-7)


# ---- lexicographic optimality ----------------------------------------------------------------

def robust_cascade(levels, along=None):
    """cascade() with the smallest of HOLD_MARGINS that quadprog accepts."""
    for margin in HOLD_MARGINS:
        try:
            return cascade(levels, along, margin)
        except ValueError:
            if margin == HOLD_MARGINS[-1]:
                raise


def test_every_level_is_lexicographically_optimal(model):
    """Two oracles, both cascades of quadprog solves on hierarchy()'s matrices: conditioned on
    the controller's own answer for the levels above (every level is checked; by induction this
    is lexicographic optimality), and fully independent (compared down to the first level where
    the two answers part by more than TIE_RTOL, below which the problem may be ill-conditioned)."""
    saturated = compared = total = 0
    for _, ctrl, q, v, out in ticks(model, seed=11, count=8):
        levels = ctrl.hierarchy(q, v)
        assert len(levels) == 1 + len(out.levels)
        assert residual(levels[0], out.x) <= PHYSICS_TOL * max(1.0, np.abs(levels[0].b).max()) ** 2
        conditioned, _ = robust_cascade(levels, along=out.x)
        independent, final = robust_cascade(levels)
        assert residual(levels[0], final) <= PHYSICS_TOL * max(1.0, np.abs(levels[0].b).max()) ** 2
        tied = True
        for report, level, best, theirs in zip(out.levels, levels[1:], conditioned, independent):
            assert report.name == level.name
            assert report.residual == pytest.approx(residual(level, out.x), rel=1e-9, abs=1e-12)
            assert report.satisfied == (report.residual <= ctrl.settings.satisfied_tolerance)
            # the cascade's own final point has the residuals it claims
            assert residual(level, final) == pytest.approx(theirs, rel=RESIDUAL_RTOL, abs=RESIDUAL_RTOL)
            assert report.residual == pytest.approx(best, rel=RESIDUAL_RTOL, abs=RESIDUAL_RTOL), \
                f"level {level.name}: {report.residual!r}, the best with the levels above as they are {best!r}"
            total += 1
            if tied:
                compared += 1
                assert report.residual == pytest.approx(theirs, rel=RESIDUAL_RTOL, abs=RESIDUAL_RTOL), \
                    f"level {level.name}: {report.residual!r} against the independent cascade's {theirs!r}"
                tied = abs(report.residual - theirs) <= TIE_RTOL * max(1.0, theirs)
        tau_rows = levels[1]
        saturated += np.any(np.abs(tau_rows.C @ out.x) >= tau_rows.upper - 1e-9)
    assert saturated >= 8, "the random targets should saturate the torque limits on many ticks"
    assert compared >= 0.8 * total, f"only {compared} of {total} levels compared with the independent cascade"


def test_a_lower_level_never_changes_a_higher_one(model):
    rng = np.random.default_rng(5)
    q0 = standing_configuration(model)
    ctrl = random_controller(model, rng, FEET + (HANDS[0],))
    for _ in range(5):
        q, v = random_state(model, rng, q0)
        before = [level.residual for level in ctrl.compute(q, v).levels]
        ctrl.task("posture").target = random_state(model, rng, q0)[0]
        ctrl.task("posture").kp = rng.uniform(0, 100)
        after = ctrl.compute(q, v).levels
        posture = [level.name for level in after].index("posture")  # the wrench task's level follows it
        for b, a in zip(before[:posture], after[:posture]):
            assert a.residual == pytest.approx(b, rel=RESIDUAL_RTOL, abs=RESIDUAL_RTOL), a.name
        # and the posture level did change: its target is another one
        assert after[posture].residual != pytest.approx(before[posture], rel=1e-6)


# ---- physics by Pinocchio --------------------------------------------------------------------

class PinocchioHumanoid:
    """The humanoid in Pinocchio; its q and v are dynbal's (same joint order, quaternion x y z w,
    base velocity in the base frame), which the constructor checks."""

    def __init__(self, model):
        self.model = pin.buildModelFromUrdf(dynbal.humanoid_urdf_path(), pin.JointModelFreeFlyer())
        self.data = self.model.createData()
        assert list(self.model.names)[1:] == model.joint_names
        assert [self.model.joints[i].idx_v for i in range(2, self.model.njoints)] == list(range(6, model.nv))

    def placement(self, frame):
        return self.data.oMf[self.model.getFrameId(frame)]

    def contact_rows(self, q, v, qdd, stance, layout):
        """Jbar (world-aligned, at each contact's reference point) and Jbar qdd + Jbardot v (the
        contact points' classical accelerations, [linear; angular] rows as F_ext's)."""
        pin.forwardKinematics(self.model, self.data, q, v, qdd)
        pin.computeJointJacobians(self.model, self.data, q)
        pin.updateFramePlacements(self.model, self.data)
        rows, accelerations = [], []
        for name, _, size in layout:
            fid = self.model.getFrameId(name)
            J = pin.getFrameJacobian(self.model, self.data, fid, pin.LOCAL_WORLD_ALIGNED)
            a = pin.getFrameClassicalAcceleration(self.model, self.data, fid, pin.LOCAL_WORLD_ALIGNED)
            w = pin.getFrameVelocity(self.model, self.data, fid, pin.LOCAL_WORLD_ALIGNED).angular
            d = stance.reference_point(name) - self.data.oMf[fid].translation  # origin -> reference point
            linear = J[:3] - pin.skew(d) @ J[3:]  # v_ref = v_origin + w x d
            acc = a.linear + np.cross(a.angular, d) + np.cross(w, np.cross(w, d))
            rows.append(linear if size == 3 else np.vstack([linear, J[3:]]))
            accelerations.append(acc if size == 3 else np.concatenate([acc, a.angular]))
        return np.vstack(rows), np.concatenate(accelerations)


def test_physics_against_pinocchio(model):
    robot = PinocchioHumanoid(model)
    rng = np.random.default_rng(17)
    q0 = standing_configuration(model)
    checked_limits = 0
    for contacts in CONTACT_SETS:
        ctrl, contacts_of, rotations = dynbal.WholeBodyController(model), {}, {}
        for name in contacts:
            cone = dynbal.FrictionCone(mu=rng.uniform(0.3, 1.0), faces=int(rng.integers(4, 9)))
            if name in FEET:
                contact = dynbal.SurfaceContact(vertices=model.contact_site(name).vertices, cone=cone,
                                                reference=[rng.uniform(-0.05, 0.05), rng.uniform(-0.03, 0.03), 0.0])
                ctrl.add_contact(name, contact)
            else:
                contact = dynbal.PointContact(cone=cone)
                rotations[name] = Rotation.from_rotvec(rng.normal(scale=0.5, size=3)).as_matrix()
                ctrl.add_contact(name, contact, surface_rotation=rotations[name])
            contacts_of[name] = contact
        ctrl.set_tasks(random_tasks(model, rng, contacts))
        limit = ctrl.task("torque_limits").limit
        for _ in range(6):
            q, v = random_state(model, rng, q0)
            out = ctrl.compute(q, v)
            # the stance as Pinocchio places it: world frame placements, the hands' normals as given
            pin.framesForwardKinematics(robot.model, robot.data, q)
            stance = dynbal.Stance()
            for name, _, _ in ctrl.layout:
                frame = robot.placement(name)
                stance.add(contacts_of[name], rotation=rotations.get(name, frame.rotation),
                           position=frame.translation, name=name)
            assert stance.layout == ctrl.layout
            J, contact_acceleration = robot.contact_rows(q, v, out.qdd, stance, ctrl.layout)
            # H qdd + h0 = S' tau + Jbar' F_ext
            lhs = pin.rnea(robot.model, robot.data, q, v, out.qdd)
            rhs = np.concatenate([np.zeros(6), out.tau]) + J.T @ out.wrenches
            scale = max(1.0, np.abs(lhs).max(), np.abs(J.T @ out.wrenches).max())
            assert np.abs(lhs - rhs).max() <= PHYSICS_TOL * scale
            # Jbar qdd + Jbardot v = 0: no contact point accelerates
            assert np.abs(contact_acceleration).max() <= PHYSICS_TOL * max(1.0, np.abs(out.qdd).max())
            np.testing.assert_array_equal(out.x, np.concatenate([out.qdd, out.tau, out.wrenches]))
            stability = out.levels[1]
            if stability.satisfied:
                Z, E = stance.composite_matrix()
                force_scale = max(1.0, np.abs(out.wrenches).max())
                assert (Z @ out.wrenches).min(initial=0.0) >= -1e-7 * force_scale
                assert np.abs(E @ out.wrenches).max(initial=0.0) <= 1e-7 * force_scale
            if out.levels[0].satisfied:
                checked_limits += 1
                excess = (np.abs(out.tau) - np.broadcast_to(limit, out.tau.shape)).max()
                # rounding relative to the limits themselves (the QPs work on rows scaled to unit norm)
                assert excess <= 1e-8 * float(np.max(limit)), (
                    f"torque limit exceeded by {excess:.3g} N m (level residual {out.levels[0].residual:.3g})")
    assert checked_limits >= 10
