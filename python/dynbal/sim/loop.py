"""The closed loop in MuJoCo: every control tick reads (q, v) from MuJoCo's state, runs
``WholeBodyController.compute`` and applies its torques as the motors' controls for the next
``substeps`` MuJoCo steps; and the measurements taken from MuJoCo (not from the controller's belief).

Measurements per tick (``Recorder``): time, qpos, qvel, the commanded τ, per contact site (soles and
hand points) the wrench MuJoCo's contacts exert on the robot (world frame, about the controller's
reference point of that contact -- the ``Stance`` layout: [F; M] for surfaces and lines, F for
points) and the controller's wrench; per sole the CoP (sole frame, from the normal components of
MuJoCo's contact forces at the contact points) and its signed distance to the sole polygon's edges
(positive inside); the composite DBM's violation by MuJoCo's wrenches; the controller's tick time.
"""

import math
import time

import mujoco
import numpy as np

from .. import _dynbal as core
from .. import standing
from .mjcf import SimModel

#: Gains of the swing foot's frame task (critically damped).
SWING_GAINS = (400.0, 40.0)


def min_jerk(s):
    """Minimum-jerk profile on [0, 1]: (value, d/ds, d2/ds2)."""
    s = min(max(s, 0.0), 1.0)
    return (10 * s**3 - 15 * s**4 + 6 * s**5, 30 * s**2 - 60 * s**3 + 30 * s**4, 60 * s - 180 * s**2 + 120 * s**3)


class MinJerk:
    """x(t) from a to b over [t0, t0 + T] with zero velocity and acceleration at both ends."""

    def __init__(self, a, b, t0, duration):
        self.a, self.b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        self.t0, self.T = float(t0), float(duration)

    def __call__(self, t):
        s, ds, dds = min_jerk((t - self.t0) / self.T)
        d = self.b - self.a
        return self.a + s * d, ds / self.T * d, dds / self.T**2 * d


def polygon_edge_distance(vertices, point):
    """Signed distance of a 2-D point to the edges of a counter-clockwise convex polygon (> 0 inside)."""
    v = np.asarray(vertices)
    best = math.inf
    for i in range(len(v)):
        a, b = v[i], v[(i + 1) % len(v)]
        e = b - a
        n = np.array([-e[1], e[0]]) / np.linalg.norm(e)  # inward normal of a CCW polygon
        best = min(best, float(n @ (point - a)))
    return best


class ClosedLoop:
    """A MuJoCo simulation of the humanoid with a WholeBodyController closing the loop.

    ``contacts`` are set with add_contact / remove_contact (the controller's and the record's);
    levels: torque limits, contact stability, CoM, the swing frame tasks, trunk orientation, posture.
    """

    def __init__(self, model, q0, world=None, *, control_period=0.002, faces=8, settings=None, noslip=0):
        self.model = model
        self.sim = SimModel(model, world, noslip=noslip)
        self.mj = self.sim.mj
        self.data = mujoco.MjData(self.mj)
        self.sim.to_mujoco(q0, np.zeros(model.nv), self.data)
        mujoco.mj_forward(self.mj, self.data)
        self.substeps = max(1, int(round(control_period / self.mj.opt.timestep)))
        self.faces = faces
        self.ctrl = core.WholeBodyController(model, settings)
        self.kin = model.data()
        q0 = np.asarray(q0, dtype=float)
        self.com = core.ComTask(
            target=core.compute_center_of_mass(model, self.kin, q0), kp=standing.COM_GAINS[0], kd=standing.COM_GAINS[1]
        )
        self.trunk = core.OrientationTask(
            "pelvis",
            target=core.compute_frame_placement(model, self.kin, q0, "pelvis")[:3, :3],
            kp=standing.TRUNK_GAINS[0],
            kd=standing.TRUNK_GAINS[1],
        )
        self.posture = core.PostureTask(target=q0, kp=standing.POSTURE_GAINS[0], kd=standing.POSTURE_GAINS[1])
        self.swing = {}  # site -> FrameTask
        self.contacts = {}  # site -> (Contact, surface rotation)
        self.sites = {s.name: s for s in model.contact_sites}
        self.t = 0.0
        self.recorder = Recorder(self)
        self._levels_dirty = True

    # -- contacts and tasks
    def add_contact(self, site, contact=None, rotation=None, mu=0.8):
        """Adds a contact on `site` (default: its whole polygon or point, `faces`-sided cone of mu)."""
        if contact is None:
            cone = core.FrictionCone(mu=mu, faces=self.faces)
            contact = core.Contact.from_site(self.model.contact_site(site), cone)
        if contact.kind == "point":
            rotation = np.eye(3) if rotation is None else np.asarray(rotation)
            self.ctrl.add_contact(site, contact, surface_rotation=rotation)
        else:  # a surface or line contact lies in its frame's x-y plane
            self.ctrl.add_contact(site, contact)
        self.contacts[site] = (contact, rotation)
        self.swing.pop(site, None)
        self._levels_dirty = True

    def remove_contact(self, site):
        self.ctrl.remove_contact(site)
        self.contacts.pop(site, None)
        self._levels_dirty = True

    def start_swing(self, site, trajectory, gains=SWING_GAINS):
        """A FrameTask carrying `site` along trajectory(t) -> (R, p, v, a) (v, a: 6-vectors)."""
        task = core.FrameTask(site, target=self.site_placement(site), kp=gains[0], kd=gains[1], name=f"swing_{site}")
        self.swing[site] = (task, trajectory)
        self._levels_dirty = True

    def stop_swing(self, site):
        self.swing.pop(site, None)
        self._levels_dirty = True

    def _set_levels(self):
        levels = [core.TorqueLimits(), core.ContactStability(), self.com]
        if self.swing:
            levels.append([task for task, _ in self.swing.values()])
        levels += [self.trunk, self.posture]
        self.ctrl.set_tasks(levels)
        self._levels_dirty = False

    # -- state
    def state(self):
        return self.sim.from_mujoco(self.data)

    def site_placement(self, site):
        sid = mujoco.mj_name2id(self.mj, mujoco.mjtObj.mjOBJ_SITE, site)
        T = np.eye(4)
        T[:3, :3] = self.data.site_xmat[sid].reshape(3, 3)
        T[:3, 3] = self.data.site_xpos[sid]
        return T

    def touching(self, site):
        """How many of the site's collision geoms (sole vertices, hand sphere) MuJoCo has in contact."""
        geoms = self.sim.sole_geoms.get(site) or self.sim.hand_geoms.get(site)
        ids = {self.sim.geom_ids[g] for g in geoms}
        d = self.data
        return len(
            {
                int(c.geom1) if int(c.geom1) in ids else int(c.geom2)
                for c in d.contact[: d.ncon]
                if int(c.geom1) in ids or int(c.geom2) in ids
            }
        )

    # -- the loop
    def tick(self):
        """One control tick: controller on MuJoCo's state, torques applied for `substeps` steps."""
        if self._levels_dirty:
            self._set_levels()
        for task, trajectory in self.swing.values():
            R, p, vel, acc = trajectory(self.t)
            task.target = (R, p)
            task.velocity, task.acceleration = vel, acc
        q, v = self.state()
        start = time.perf_counter()
        out = self.ctrl.compute(q, v)
        elapsed = time.perf_counter() - start
        tau = np.asarray(out.tau)
        if not np.all(np.isfinite(tau)):
            raise FloatingPointError(f"the controller returned non-finite torques at t = {self.t:.3f} s")
        self.sim.apply_torques(self.data, tau)
        self.recorder.record(self.t, out, elapsed)
        for _ in range(self.substeps):
            mujoco.mj_step(self.mj, self.data)
        self.t = float(self.data.time)
        return out

    def run(self, duration, update=None, until=None):
        """Ticks for `duration` seconds (update(t) before each tick); stops early when until(t) is true.
        Returns the time it ran."""
        start = self.t
        end = self.t + duration - 1e-9
        while self.t < end:
            if update is not None:
                update(self.t)
            self.tick()
            if until is not None and until(self.t):
                break
        return self.t - start


class Recorder:
    """Per-tick records of a ClosedLoop (see the module docstring); arrays() stacks them."""

    def __init__(self, loop):
        self.loop = loop
        self.rows = {k: [] for k in ("time", "qpos", "qvel", "tau", "tick")}
        self.wrench_sim, self.wrench_ctrl, self.cop, self.edge, self.active = {}, {}, {}, {}, []
        self.dbm_violation = []
        names = list(loop.sim.sole_geoms) + list(loop.sim.hand_geoms)
        self.site_of_geom = {}
        for site in names:
            for g in loop.sim.sole_geoms.get(site, []) + loop.sim.hand_geoms.get(site, []):
                self.site_of_geom[loop.sim.geom_ids[g]] = site
        self.names = names
        self.soles = list(loop.sim.sole_geoms)

    def contact_points(self):
        """{site: [(world point, world force on the robot)]} from MuJoCo's contacts."""
        loop = self.loop
        d, m = loop.data, loop.mj
        out = {name: [] for name in self.names}
        f6 = np.zeros(6)
        for i in range(d.ncon):
            c = d.contact[i]
            g1, g2 = int(c.geom1), int(c.geom2)
            if g1 in self.site_of_geom:
                site, sign = self.site_of_geom[g1], -1.0
            elif g2 in self.site_of_geom:
                site, sign = self.site_of_geom[g2], 1.0
            else:
                continue
            mujoco.mj_contactForce(m, d, i, f6)
            frame = np.asarray(c.frame).reshape(3, 3)  # rows: normal (geom1 -> geom2), tangents
            out[site].append((np.array(c.pos), sign * (frame.T @ f6[:3])))
        return out

    def record(self, t, out, elapsed):
        loop = self.loop
        r = self.rows
        r["time"].append(t)
        r["qpos"].append(loop.data.qpos.copy())
        r["qvel"].append(loop.data.qvel.copy())
        r["tau"].append(np.asarray(out.tau).copy())
        r["tick"].append(elapsed)
        points = self.contact_points()
        stance = loop.ctrl.stance
        layout = {name: (offset, size) for name, offset, size in loop.ctrl.layout}
        wrenches = np.asarray(out.wrenches)
        measured = np.zeros(len(wrenches))
        self.active.append(sorted(layout))
        for name in self.names:
            ws = self.wrench_sim.setdefault(name, [])
            wc = self.wrench_ctrl.setdefault(name, [])
            ref = np.asarray(stance.reference_point(name)) if name in layout else loop.site_placement(name)[:3, 3]
            F, M = np.zeros(3), np.zeros(3)
            for p, f in points[name]:
                F += f
                M += np.cross(p - ref, f)
            ws.append(np.r_[F, M])
            if name in layout:
                offset, size = layout[name]
                wc.append(
                    np.r_[wrenches[offset : offset + size], np.zeros(6 - size)]
                    if size < 6
                    else wrenches[offset : offset + 6].copy()
                )
                measured[offset : offset + size] = np.r_[F, M][:size]
            else:
                wc.append(np.full(6, np.nan))
        self.dbm_violation.append(standing.dbm_violation(stance, measured) if len(layout) else 0.0)
        for sole in self.soles:
            T = loop.site_placement(sole)
            R, o = T[:3, :3], T[:3, 3]
            fn, moment = 0.0, np.zeros(2)
            for p, f in points[sole]:
                n = float(R[:, 2] @ f)
                fn += n
                moment += n * (R.T @ (p - o))[:2]
            if fn > 1.0:  # newtons: a CoP only where the sole carries weight
                cop = moment / fn
                edge = polygon_edge_distance(loop.sites[sole].vertices, cop)
            else:
                cop, edge = np.full(2, np.nan), np.nan
            self.cop.setdefault(sole, []).append(cop)
            self.edge.setdefault(sole, []).append(edge)

    def arrays(self):
        a = {k: np.array(v) for k, v in self.rows.items()}
        for name in self.names:
            a[f"wrench_sim/{name}"] = np.array(self.wrench_sim[name])
            a[f"wrench_ctrl/{name}"] = np.array(self.wrench_ctrl[name])
        for sole in self.soles:
            a[f"cop/{sole}"] = np.array(self.cop[sole])
            a[f"edge/{sole}"] = np.array(self.edge[sole])
        a["dbm_violation"] = np.array(self.dbm_violation)
        a["active"] = np.array([[name in act for name in self.names] for act in self.active], dtype=bool)
        a["contact_names"] = np.array(self.names)
        return a


def standing_loop(model=None, *, control_period=0.002, faces=8):
    """The standing humanoid (dynbal.standing's pose) on flat ground, both soles in contact."""
    model = model or core.Model.humanoid()
    q = standing.standing_configuration(model)
    loop = ClosedLoop(model, q, control_period=control_period, faces=faces)
    for foot in standing.FEET:
        loop.add_contact(foot, mu=standing.FOOT_MU)
    return loop
