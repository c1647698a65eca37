"""Posture solves on the stances of section 5: dynbal's PostureGenerator (Ipopt, C++) against
scipy's SLSQP on the same problem, in the same run.

    PYTHONPATH=build/release/python .venv/bin/python benchmarks/compare_planning.py --repeats 3

The peer states the problem of include/dbm/planning/posture_generator.hpp with Pinocchio (an
independent implementation of the kinematics and dynamics): the same variables (base position, a
rotation vector about the start's base orientation, joint angles, F_ext / W), the same objective,
the same constraints (placements with log3 orientation residuals, Newton-Euler balance about the
world origin, Ebar F = 0, Zbar F >= min_margin / W, |g - Jbar'F| <= effort, joint limits as
bounds). Its derivatives are analytic (Pinocchio's frame and CoM Jacobians, Jlog3) except the
torque rows', which take forward differences of Pinocchio's g(q) - Jbar'F (documented here as the
peer's choice). Both solvers start from the same posture: "cold", the reference turned and moved
onto the targets; "warm", the posture dynbal found for the previous stance (as along a plan). A
solve counts as a success only when its answer passes the same checks (placements 1e-6 m and
rad, balance 1e-6 W, Zbar F >= -1e-6 W, torques within (1 + 1e-6) effort). Medians of --repeats
runs of the process's CPU time (both solvers run single-threaded in this process, so a shared,
loaded machine inflates CPU time far less than wall time), with Ipopt's / SLSQP's iterations.
"""
import argparse
import math
import statistics
import time

import numpy as np
import pinocchio as pin
from scipy.optimize import minimize

import dynbal
from dynbal.robots import humanoid_urdf_path


def skew(a):
    return np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])


def right_jacobian(w):
    t = np.linalg.norm(w)
    K = skew(w)
    if t < 1e-4:
        a, b = 0.5 - t * t / 24, 1 / 6 - t * t / 120
    else:
        a, b = (1 - math.cos(t)) / t**2, (t - math.sin(t)) / t**3
    return np.eye(3) - a * K + b * K @ K


def vee_skew(M):
    return 0.5 * np.array([M[2, 1] - M[1, 2], M[0, 2] - M[2, 0], M[1, 0] - M[0, 1]])


class PinocchioPostureProblem:
    """The posture NLP of dynbal, written with Pinocchio, for scipy.optimize (SLSQP)."""

    def __init__(self, model, pmodel, targets, reference, q_start, options):
        self.model, self.pmodel, self.pdata = model, pmodel, pmodel.createData()
        self.targets = targets
        self.nv = model.nv
        self.stance = dynbal.make_stance(targets)
        self.Z, self.E = self.stance.composite_matrix()
        self.G0 = self.stance.contact_matrix(np.zeros(3))
        self.w = self.stance.wrench_size
        self.W = model.total_mass * np.linalg.norm(model.gravity)
        self.ghat = np.asarray(model.gravity) / np.linalg.norm(model.gravity)
        self.o = options
        self.effort = np.asarray(model.effort_limit)
        self.torque_cols = [c for c in range(6, self.nv) if math.isfinite(self.effort[c])]
        # Our q/v order against Pinocchio's.
        self.q_map, self.v_perm = [], []
        for name in model.joint_names[1:]:
            joint = pmodel.joints[pmodel.getJointId(name)]
            self.q_map.append((model.joint_q_index(name), joint.idx_q))
        for name in model.joint_names:
            joint = pmodel.joints[pmodel.getJointId(name)]
            self.v_perm += range(joint.idx_v, joint.idx_v + joint.nv)
        self.v_perm = np.array(self.v_perm)
        self.frames = [pmodel.getFrameId(model.contact_site(t.site).frame) for t in targets]
        self.R0 = pin.Quaternion(q_start[6], *q_start[3:6]).toRotationMatrix()
        self.R_ref = pin.Quaternion(reference[6], *reference[3:6]).toRotationMatrix()
        self.theta_ref = reference[7:]
        self.layout = self.stance.layout

    # ---- variables ----
    def pin_q(self, x):
        R = self.R0 @ pin.exp3(x[3:6])
        q = np.zeros(self.pmodel.nq)
        q[:3] = x[:3]
        q[3:7] = pin.Quaternion(R).coeffs()
        for ours, theirs in self.q_map:
            q[theirs] = x[ours - 1]
        return q, R

    def start(self, q):
        x = np.zeros(self.nv + self.w)
        x[:3] = q[:3]
        x[6:self.nv] = q[7:]
        com = dynbal.compute_center_of_mass(self.model, self.model.data(), q)
        check = dynbal.check_motion(self.stance, mass=self.model.total_mass, com=com)
        if check.feasible:
            x[self.nv:] = check.wrenches / self.W
        return x

    def to_x(self, J, R, w):
        """Columns along our velocity -> along x (base: v_lin = R' dp, v_ang = Jr dw)."""
        J = J.copy()
        J[:, :3] = J[:, :3] @ R.T
        J[:, 3:6] = J[:, 3:6] @ right_jacobian(w)
        return J

    # ---- evaluations ----
    def kinematics(self, x):
        q, R = self.pin_q(x)
        pin.forwardKinematics(self.pmodel, self.pdata, q)
        pin.updateFramePlacements(self.pmodel, self.pdata)
        return q, R

    def objective(self, x):
        R = self.R0 @ pin.exp3(x[3:6])
        M = self.R_ref.T @ R
        return (0.5 * self.o.joint_weight * np.sum((x[6:self.nv] - self.theta_ref) ** 2)
                + 0.5 * self.o.base_orientation_weight * (3 - np.trace(M))
                + 0.5 * self.o.force_weight * np.sum(x[self.nv:] ** 2))

    def gradient(self, x):
        R = self.R0 @ pin.exp3(x[3:6])
        g = np.zeros_like(x)
        g[3:6] = right_jacobian(x[3:6]).T @ (self.o.base_orientation_weight * vee_skew(self.R_ref.T @ R))
        g[6:self.nv] = self.o.joint_weight * (x[6:self.nv] - self.theta_ref)
        g[self.nv:] = self.o.force_weight * x[self.nv:]
        return g

    def wrench_points(self, q):
        """Per target: the frame's placement and the point its wrench acts at."""
        out = []
        for t, frame in zip(self.targets, self.frames):
            M = self.pdata.oMf[frame]
            local = np.r_[t.contact.vertices[0], 0.0] if t.contact.kind == "point" else np.asarray(t.contact.reference)
            out.append((M, M.translation + M.rotation @ local))
        return out

    def torques(self, x):
        q, _ = self.kinematics(x)
        tau = pin.computeGeneralizedGravity(self.pmodel, self.pdata, q)[self.v_perm]
        F = self.W * x[self.nv:]
        for (_name, offset, size), (M, point), frame in zip(self.layout, self.wrench_points(q), self.frames):
            J = pin.getFrameJacobian(self.pmodel, self.pdata, frame, pin.LOCAL_WORLD_ALIGNED)[:, self.v_perm]
            J[:3] -= skew(point - M.translation) @ J[3:]
            tau -= J[:size].T @ F[offset:offset + size]
        return tau

    def equalities(self, x):
        q, R = self.kinematics(x)
        rows = []
        for t, (M, point) in zip(self.targets, self.wrench_points(q)):
            if t.contact.kind == "point":
                rows.append(point - t.reference_point())
            else:
                rows.append(M.translation - t.position)
                rows.append(pin.log3(t.rotation.T @ M.rotation))
        com = pin.centerOfMass(self.pmodel, self.pdata, q)
        f = x[self.nv:]
        balance = self.G0 @ f
        balance[:3] += self.ghat
        balance[3:] += np.cross(com, self.ghat)
        rows.append(balance)
        rows.append(self.E @ f)
        return np.concatenate(rows)

    def equality_jacobian(self, x):
        q, R = self.kinematics(x)
        pin.computeJointJacobians(self.pmodel, self.pdata, q)
        blocks = []
        for t, frame, (M, point) in zip(self.targets, self.frames, self.wrench_points(q)):
            J = pin.getFrameJacobian(self.pmodel, self.pdata, frame, pin.LOCAL_WORLD_ALIGNED)[:, self.v_perm]
            if t.contact.kind == "point":
                lin = J[:3] - skew(point - M.translation) @ J[3:]
                blocks.append(np.hstack([self.to_x(lin, R, x[3:6]), np.zeros((3, self.w))]))
            else:
                ang = pin.Jlog3(t.rotation.T @ M.rotation) @ M.rotation.T @ J[3:]
                blocks.append(np.hstack([self.to_x(J[:3], R, x[3:6]), np.zeros((3, self.w))]))
                blocks.append(np.hstack([self.to_x(ang, R, x[3:6]), np.zeros((3, self.w))]))
        Jc = pin.jacobianCenterOfMass(self.pmodel, self.pdata, q)[:, self.v_perm]
        balance = np.zeros((6, self.nv + self.w))
        balance[:, self.nv:] = self.G0
        balance[3:, :self.nv] = self.to_x(-skew(self.ghat) @ Jc, R, x[3:6])
        blocks.append(balance)
        blocks.append(np.hstack([np.zeros((self.E.shape[0], self.nv)), self.E]))
        return np.vstack(blocks)

    def inequalities(self, x):
        tau = self.torques(x)[self.torque_cols] / self.effort[self.torque_cols]
        return np.concatenate([self.Z @ x[self.nv:] - self.o.min_margin / self.W, 1 - tau, 1 + tau])

    def inequality_jacobian(self, x):
        # Torque rows: forward differences of Pinocchio's g(q) - Jbar'F along the configuration
        # variables; exactly linear in F (-Jbar').
        n = self.nv + self.w
        base = self.torques(x)
        dtau = np.zeros((self.nv, n))
        for i in range(self.nv):
            h = 1e-7 * (1 + abs(x[i]))
            xi = x.copy()
            xi[i] += h
            dtau[:, i] = (self.torques(xi) - base) / h
        q, _ = self.kinematics(x)
        pin.computeJointJacobians(self.pmodel, self.pdata, q)
        for (_name, offset, size), (M, point), frame in zip(self.layout, self.wrench_points(q), self.frames):
            J = pin.getFrameJacobian(self.pmodel, self.pdata, frame, pin.LOCAL_WORLD_ALIGNED)[:, self.v_perm]
            J[:3] -= skew(point - M.translation) @ J[3:]
            dtau[:, self.nv + offset:self.nv + offset + size] = -self.W * J[:size].T
        scaled = dtau[self.torque_cols] / self.effort[self.torque_cols, None]
        Zrows = np.hstack([np.zeros((self.Z.shape[0], self.nv)), self.Z])
        return np.vstack([Zrows, -scaled, scaled])

    def bounds(self):
        lo, hi = self.model.lower_position_limit[7:], self.model.upper_position_limit[7:]
        b = [(None, None)] * 3 + [(-3.0, 3.0)] * 3 + [(float(l) if math.isfinite(l) else None,
                                                      float(h) if math.isfinite(h) else None) for l, h in zip(lo, hi)]
        return b + [(None, None)] * self.w

    # ---- the same checks as dynbal's ----
    def verified(self, x):
        q, R = self.kinematics(x)
        for t, (M, point) in zip(self.targets, self.wrench_points(q)):
            if t.contact.kind == "point":
                if np.linalg.norm(point - t.reference_point()) > 1e-6:
                    return False
            elif (np.linalg.norm(M.translation - t.position) > 1e-6
                  or np.linalg.norm(pin.log3(t.rotation.T @ M.rotation)) > 1e-6):
                return False
        F = self.W * x[self.nv:]
        com = pin.centerOfMass(self.pmodel, self.pdata, q)
        residual = self.stance.contact_matrix(com) @ F
        residual[:3] += self.model.total_mass * np.asarray(self.model.gravity)
        tau = self.torques(x)
        lo, hi = self.model.lower_position_limit[7:], self.model.upper_position_limit[7:]
        theta = x[6:self.nv]
        return (np.abs(residual).max() <= 1e-6 * self.W and (self.Z @ F).min() >= -1e-6 * self.W
                and (self.E.shape[0] == 0 or np.abs(self.E @ F).max() <= 1e-6 * self.W)
                and np.all(np.abs(tau[6:]) <= (1 + 1e-6) * self.effort[6:])
                and np.all(theta >= lo - 1e-9) and np.all(theta <= hi + 1e-9))


def slsqp(problem, x0):
    t0 = time.process_time()
    r = minimize(problem.objective, x0, jac=problem.gradient, method="SLSQP", bounds=problem.bounds(),
                 constraints=[{"type": "eq", "fun": problem.equalities, "jac": problem.equality_jacobian},
                              {"type": "ineq", "fun": problem.inequalities, "jac": problem.inequality_jacobian}],
                 options={"maxiter": 500, "ftol": 1e-12})
    return time.process_time() - t0, r.nit, problem.verified(r.x)


def reference_on_targets(model, reference, targets):
    """As dynbal's default start: the reference turned about z to head where the sole targets do,
    moved so that its contact points sit, on average, on the targets'."""
    data = model.data()
    heading, src, dst = np.zeros(2), np.zeros(3), np.zeros(3)
    for t in targets:
        T = dynbal.compute_frame_placement(model, data, reference, model.contact_site(t.site).frame)
        local = np.r_[t.contact.vertices[0], 0.0] if t.contact.kind == "point" else np.asarray(t.contact.reference)
        src += (T[:3, :3] @ local + T[:3, 3]) / len(targets)
        dst += t.reference_point() / len(targets)
        if t.contact.kind != "point":
            a, b = T[:3, 0], t.rotation[:, 0]
            weight = np.linalg.norm(a[:2]) * np.linalg.norm(b[:2])
            if weight > 1e-6:
                turn = math.atan2(b[1], b[0]) - math.atan2(a[1], a[0])
                heading += weight * np.array([math.cos(turn), math.sin(turn)])
    yaw = math.atan2(heading[1], heading[0]) if np.linalg.norm(heading) > 1e-9 else 0.0
    Rz = pin.AngleAxis(yaw, np.array([0.0, 0.0, 1.0])).matrix()
    q = reference.copy()
    q[:3] = Rz @ (reference[:3] - src) + dst
    R = Rz @ pin.Quaternion(reference[6], *reference[3:6]).toRotationMatrix()
    q[3:7] = pin.Quaternion(R).coeffs()
    return q


def cases(model):
    ramp = dynbal.scenes.ramp(model=model)
    out, before = [], ramp.start
    for i, phase in enumerate(ramp.phases):
        out.append((f"ramp{i + 1}", before, phase.contacts, ramp.options.reference))
        before = phase.contacts
    slope = dynbal.scenes.slope(model=model)
    step = list(slope.start)
    rh = step[3]
    step[3] = dynbal.ContactTarget(rh.site, rh.contact, rotation=rh.rotation,
                                   position=rh.position - [0, slope.stride, 0])
    out.append(("slope_start", slope.start, slope.start, slope.options.reference))
    out.append(("slope_step", slope.start, step, slope.options.reference))
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    model = dynbal.Model.humanoid()
    pmodel = pin.buildModelFromUrdf(humanoid_urdf_path(), pin.JointModelFreeFlyer())
    options = dynbal.PostureOptions()
    print("CPU ms per solve, median of", args.repeats, "(iterations); FAILED: an answer that does not verify")
    print("| stance | dbm cold | SLSQP cold | dbm warm | SLSQP warm |")
    print("|---|---|---|---|---|")
    for name, before, stance, reference in cases(model):
        cold_start = reference_on_targets(model, reference, stance)
        gen = dynbal.PostureGenerator(model, options)
        previous = gen.solve(contacts=before, reference=reference)
        row = {}
        for kind, start in (("cold", cold_start), ("warm", previous.q)):
            ours, peer = [], []
            for _ in range(args.repeats):
                gen.solve(contacts=before, reference=reference, q_init=previous.q)  # as along a plan
                if kind == "cold":
                    gen.solve(contacts=[stance[0]], reference=reference)  # another layout: no multipliers
                t0 = time.process_time()
                sol = gen.solve(contacts=stance, reference=reference, q_init=start)
                ours.append((time.process_time() - t0, sol.iterations, sol.success))
                problem = PinocchioPostureProblem(model, pmodel, stance, reference, start, options)
                peer.append(slsqp(problem, problem.start(start)))
            row[kind] = (ours, peer)

        def cell(runs):
            ms = statistics.median(r[0] for r in runs) * 1e3
            its = statistics.median(r[1] for r in runs)
            ok = all(r[2] for r in runs)
            return f"{ms:.1f} ({its:.0f})" + ("" if ok else " FAILED")

        print(f"| {name} | {cell(row['cold'][0])} | {cell(row['cold'][1])} | {cell(row['warm'][0])} | "
              f"{cell(row['warm'][1])} |", flush=True)


if __name__ == "__main__":
    main()
