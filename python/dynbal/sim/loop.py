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

import hashlib
import math
import os
import time

import mujoco
import numpy as np

from .. import _dynbal as core
from .. import standing
from .mjcf import SimModel

#: Gains of the swing foot's frame task (critically damped).
SWING_GAINS = (400.0, 40.0)
#: The controller's sole polygons are the soles shrunk by this much (metres): its ContactStability keeps
#: the commanded CoP inside them, so MuJoCo's CoP keeps this distance from the real edges (the
#: controller's lowest-norm wrench distribution otherwise puts CoPs right on the edges, and the soles tip).
SOLE_MARGIN = 0.01
#: Horizon (s) of the JointLimits level right under ContactStability (ClosedLoop's joint_limits; 0: none). Without it, a
#: level that cannot be met exactly (the CoM) leaves the lower levels absurd joint accelerations (thousands
#: of rad/s^2), whose torques shake the robot off its contacts. Measured (the controller of main 3f5e8fe): the
#: slope at mu = 0.2 completes with 0.2 s, falls at step 13 with 0.05 s, at step 6 with 0.5 s and at its start
#: without the level; the ramp runs 4 of its 7 steps with 0.2 s, 2 with 0.05 s.
JOINT_LIMIT_HORIZON = 0.2
#: Where a limb's frame task holds it during a step's dwell (after touch, before its contact is added):
#: "touch" where it touched, "end" its path's end (`overshoot` under the surface), "path" along its path.
DWELL_HOLD = "touch"
#: A limb's contact is unloaded over this time (s) before it is removed: a ContactWrenchTask under the posture
#: level takes its wrench from the controller's last one to zero on a minimum-jerk ramp, so the other contacts take
#: the load over that time. Removing a loaded contact at once makes the tie-break's wrench distribution jump (a
#: 33 N hand on the slope moved 160 N from one sole to the other within a tick and put that sole's CoP on its
#: edge in MuJoCo). 0: removed at once.
UNLOAD_TIME = 0.3
#: A step's swing comes to rest APPROACH (m) above its surface, then goes on along the normal at LAND_SPEED
#: (m/s) until it touches (the landing impact of a minimum-jerk placement at 0.2-0.3 m/s shook the soles).
APPROACH, LAND_SPEED = 0.01, 0.05


def shrink_polygon(vertices, margin):
    """A counter-clockwise convex polygon with every edge moved inward by `margin`."""
    v = np.asarray(vertices, dtype=float)
    n = len(v)
    lines = []
    for i in range(n):
        a, b = v[i], v[(i + 1) % n]
        e = (b - a) / np.linalg.norm(b - a)
        inward = np.array([-e[1], e[0]])
        lines.append((a + margin * inward, e))
    out = []
    for i in range(n):
        (p, d), (r, f) = lines[i - 1], lines[i]
        t = np.linalg.solve(np.column_stack([d, -f]), r - p)[0]
        out.append(p + t * d)
    out = np.array(out)
    if polygon_edge_distance(v, out.mean(axis=0)) <= margin:
        raise ValueError(f"the polygon is too small to shrink by {margin} m")
    return out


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


class Linear:
    """x(t) from a to b over [t0, t0 + T] at constant velocity, then at rest at b."""

    def __init__(self, a, b, t0, duration):
        self.a, self.b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        self.t0, self.T = float(t0), float(duration)

    def __call__(self, t):
        s = (t - self.t0) / self.T
        if s >= 1.0:
            return self.b.copy(), np.zeros(3), np.zeros(3)
        s = max(s, 0.0)
        return self.a + s * (self.b - self.a), (self.b - self.a) / self.T, np.zeros(3)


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

    def __init__(
        self,
        model,
        q0,
        world=None,
        *,
        control_period=0.002,
        faces=8,
        settings=None,
        noslip=None,
        sole_margin=SOLE_MARGIN,
        joint_limits=None,
    ):
        self.model = model
        self.joint_limits = JOINT_LIMIT_HORIZON if joint_limits is None else joint_limits
        self.sole_margin = sole_margin
        self.sim = SimModel(model, world) if noslip is None else SimModel(model, world, noslip=noslip)
        self.mj = self.sim.mj
        self.data = mujoco.MjData(self.mj)
        self.sim.to_mujoco(q0, np.zeros(model.nv), self.data)
        mujoco.mj_forward(self.mj, self.data)
        self.valid = (self.data.qpos.copy(), self.data.qvel.copy(), float(self.data.time))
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
        self.unloading = {}  # site -> (ContactWrenchTask, trajectory t -> wrench)
        self.last_output = None  # the controller's answer of the last tick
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
            vertices = np.asarray(self.model.contact_site(site).vertices)
            if len(vertices) > 2:
                contact = core.SurfaceContact(vertices=shrink_polygon(vertices, self.sole_margin), cone=cone)
            else:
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
        self.unloading.pop(site, None)
        self._levels_dirty = True

    def last_wrench(self, site):
        """The controller's wrench of the contact `site` at the last tick (F_ext layout); zero before any tick."""
        for name, offset, size in self.ctrl.layout:
            if name == site:
                if self.last_output is None:
                    return np.zeros(size)
                return np.array(self.last_output.wrenches[offset : offset + size])
        raise ValueError(f"{site!r} is not a contact of the controller")

    def start_unload(self, site, trajectory):
        """A ContactWrenchTask (the last level) holding the contact `site`'s wrench at trajectory(t)."""
        task = core.ContactWrenchTask(site, wrench=trajectory(self.t), name=f"unload_{site}")
        self.unloading[site] = (task, trajectory)
        self._levels_dirty = True

    def start_swing(self, site, trajectory, gains=SWING_GAINS, mask="full"):
        """A FrameTask carrying `site` along trajectory(t) -> (R, p, v, a) (v, a: 6-vectors; mask "linear":
        the position only)."""
        task = core.FrameTask(
            site, target=self.site_placement(site), kp=gains[0], kd=gains[1], mask=mask, name=f"swing_{site}"
        )
        self.swing[site] = (task, trajectory)
        self._levels_dirty = True

    def stop_swing(self, site):
        self.swing.pop(site, None)
        self._levels_dirty = True

    def _set_levels(self):
        levels = [core.TorqueLimits(), core.ContactStability()]
        if self.joint_limits > 0:
            levels.append(core.JointLimits(horizon=self.joint_limits))
        levels.append(self.com)
        if self.swing:
            levels.append([task for task, _ in self.swing.values()])
        levels += [self.trunk, self.posture]
        if self.unloading:
            levels.append([task for task, _ in self.unloading.values()])
        self.ctrl.set_tasks(levels)
        # set_tasks copies the tasks: the targets are moved on the controller's own copies
        self.com, self.trunk, self.posture = (self.ctrl.task(t.name) for t in (self.com, self.trunk, self.posture))
        self.swing = {site: (self.ctrl.task(task.name), path) for site, (task, path) in self.swing.items()}
        self.unloading = {site: (self.ctrl.task(task.name), path) for site, (task, path) in self.unloading.items()}
        self._levels_dirty = False

    # -- state
    def state(self):
        return self.sim.from_mujoco(self.data)

    def last_valid_state(self):
        """(q, v, t) of the last MuJoCo step before any instability (MuJoCo resets its state to the model's
        reference when its accelerations blow up: ``state()`` is then that reset, not where the robot was)."""
        qpos, qvel, t = self.valid
        scratch = mujoco.MjData(self.mj)
        scratch.qpos[:], scratch.qvel[:] = qpos, qvel
        q, v = self.sim.from_mujoco(scratch)
        return q, v, t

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
            if task.mask == "linear":
                vel, acc = vel[:3], acc[:3]
            task.velocity, task.acceleration = vel, acc
        for task, trajectory in self.unloading.values():
            task.wrench = trajectory(self.t)
        q, v = self.state()
        start = time.perf_counter()
        out = self.ctrl.compute(q, v)
        elapsed = time.perf_counter() - start
        tau = np.asarray(out.tau)
        if not np.all(np.isfinite(tau)):
            raise FloatingPointError(f"the controller returned non-finite torques at t = {self.t:.3f} s")
        self.sim.apply_torques(self.data, tau)
        self.recorder.record(self.t, out, elapsed)
        self.last_output = out
        d = self.data
        for _ in range(self.substeps):
            mujoco.mj_step(self.mj, d)
            if d.warning[mujoco.mjtWarning.mjWARN_BADQACC].number:  # MuJoCo reset the state
                raise FloatingPointError(f"MuJoCo's simulation became unstable at t = {self.t:.3f} s")
            self.valid = (d.qpos.copy(), d.qvel.copy(), float(d.time))
        self.t = float(d.time)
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
        self.site_pos, self.site_normal, self.cop_world = {}, {}, {}
        names = list(loop.sim.sole_geoms) + list(loop.sim.hand_geoms)
        self.site_of_geom = {}
        for site in names:
            for g in loop.sim.sole_geoms.get(site, []) + loop.sim.hand_geoms.get(site, []):
                self.site_of_geom[loop.sim.geom_ids[g]] = site
        self.names = names
        self.soles = list(loop.sim.sole_geoms)
        self.site_ids = {name: mujoco.mj_name2id(loop.mj, mujoco.mjtObj.mjOBJ_SITE, name) for name in names}
        self.edges = {}  # per sole: its edges' start points and inward unit normals (CCW polygon)
        for sole in self.soles:
            v = np.asarray(loop.sites[sole].vertices, dtype=float)
            e = np.roll(v, -1, axis=0) - v
            self.edges[sole] = (v, np.stack([-e[:, 1], e[:, 0]], axis=1) / np.linalg.norm(e, axis=1)[:, None])

    def contact_points(self):
        """{site: (points (k, 3), world forces on the robot (k, 3))} from MuJoCo's contacts."""
        loop = self.loop
        d, m = loop.data, loop.mj
        ncon = d.ncon
        found = {name: ([], []) for name in self.names}
        if ncon == 0:
            return {name: (np.zeros((0, 3)), np.zeros((0, 3))) for name in self.names}
        g1, g2 = d.contact.geom1[:ncon], d.contact.geom2[:ncon]
        frames = d.contact.frame[:ncon].reshape(ncon, 3, 3)  # rows: normal (geom1 -> geom2), tangents
        f6 = np.zeros(6)
        for i in range(ncon):
            a, b = int(g1[i]), int(g2[i])
            if a in self.site_of_geom:
                site, sign = self.site_of_geom[a], -1.0
            elif b in self.site_of_geom:
                site, sign = self.site_of_geom[b], 1.0
            else:
                continue
            mujoco.mj_contactForce(m, d, i, f6)
            points, forces = found[site]
            points.append(i)
            forces.append(sign * (frames[i].T @ f6[:3]))
        pos = d.contact.pos[:ncon]
        return {
            name: (pos[idx], np.array(forces)) if idx else (np.zeros((0, 3)), np.zeros((0, 3)))
            for name, (idx, forces) in found.items()
        }

    def record(self, t, out, elapsed):
        """One tick's row. Vectorised per site (points as arrays, site frames read once): the
        record used to take two thirds of a scenario's wall time."""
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
        placements = {name: self._placement(name) for name in self.names}
        for name in self.names:
            R, o = placements[name]
            ref = np.asarray(stance.reference_point(name)) if name in layout else o
            P, Fk = points[name]
            wrench = np.zeros(6)
            if len(P):
                wrench[:3] = Fk.sum(axis=0)
                G = (P - ref).T @ Fk  # sum of the moments (p - ref) x f, from G[a, b] = sum d_a f_b
                wrench[3:] = (G[1, 2] - G[2, 1], G[2, 0] - G[0, 2], G[0, 1] - G[1, 0])
            self.wrench_sim.setdefault(name, []).append(wrench)
            wc = np.full(6, np.nan)
            if name in layout:
                offset, size = layout[name]
                wc[:size] = wrenches[offset : offset + size]
                wc[size:] = 0.0
                measured[offset : offset + size] = wrench[:size]
            self.wrench_ctrl.setdefault(name, []).append(wc)
            self.site_pos.setdefault(name, []).append(o.copy())
            self.site_normal.setdefault(name, []).append(R[:, 2].copy())
        self.dbm_violation.append(standing.dbm_violation(stance, measured) if len(layout) else 0.0)
        for sole in self.soles:
            R, o = placements[sole]
            P, Fk = points[sole]
            cop, edge = np.full(2, np.nan), np.nan
            if len(P):
                n = Fk @ R[:, 2]
                fn = float(n.sum())
                if fn > 1.0:  # newtons: a CoP only where the sole carries weight
                    cop = (n @ ((P - o) @ R))[:2] / fn
                    edge = self._edge_distance(sole, cop)
            self.cop.setdefault(sole, []).append(cop)
            self.cop_world.setdefault(sole, []).append(o + R[:, :2] @ cop)
            self.edge.setdefault(sole, []).append(edge)

    def _placement(self, site):
        """(R, origin) of a site in MuJoCo's current state."""
        d, sid = self.loop.data, self.site_ids[site]
        return d.site_xmat[sid].reshape(3, 3).copy(), d.site_xpos[sid].copy()

    def _edge_distance(self, sole, point):
        """polygon_edge_distance(sole's vertices, point), with the edges' normals computed once."""
        a, n = self.edges[sole]
        return float(np.min(np.einsum("ij,ij->i", point - a, n)))

    def arrays(self):
        a = {k: np.array(v) for k, v in self.rows.items()}
        for name in self.names:
            a[f"wrench_sim/{name}"] = np.array(self.wrench_sim[name])
            a[f"wrench_ctrl/{name}"] = np.array(self.wrench_ctrl[name])
            a[f"site_pos/{name}"] = np.array(self.site_pos[name])
            a[f"site_normal/{name}"] = np.array(self.site_normal[name])
        for sole in self.soles:
            a[f"cop/{sole}"] = np.array(self.cop[sole])
            a[f"edge/{sole}"] = np.array(self.edge[sole])
            a[f"cop_world/{sole}"] = np.array(self.cop_world[sole])
        a["dbm_violation"] = np.array(self.dbm_violation)
        a["active"] = np.array([[name in act for name in self.names] for act in self.active], dtype=bool)
        a["contact_names"] = np.array(self.names)
        return a


def library_identity():
    """{file: sha256 (16 hex digits)} of the compiled code the controller runs: the loaded ``_dynbal``
    extension and (Linux) every libdbm shared library mapped into this process.

    A closed loop is bit-for-bit repeatable for one build (``tests/python/test_sim_determinism.py``), but the
    extension loads ``libdbm.so.0`` from its build tree at run time (its RUNPATH): rebuilding that tree changes
    the controller of every later run that uses it, with the extension's own file unchanged. Two runs are
    comparable only when this identity is the same; ``dynbal scenario`` writes it into summary.json."""
    files = [core.__file__]
    try:
        with open("/proc/self/maps") as fh:
            for line in fh:
                parts = line.split(maxsplit=5)
                path = parts[5].strip() if len(parts) == 6 else ""
                if os.path.basename(path).startswith("libdbm.so") and path not in files:
                    files.append(path)  # "... (deleted)": the file loaded was replaced since
    except OSError:  # not Linux: the extension only
        pass
    out = {}
    for path in files:
        try:
            with open(path, "rb") as fh:
                out[path] = hashlib.sha256(fh.read()).hexdigest()[:16]
        except OSError as exc:  # replaced or removed since it was loaded
            out[path] = f"unreadable ({exc.strerror})"
    return out


def standing_loop(model=None, *, control_period=0.002, faces=8, joint_limits=0.0):
    """The standing humanoid (dynbal.standing's pose) on flat ground, both soles in contact. No JointLimits
    level by default: on flat ground it is not needed, and with it (horizon 0.05 s) the stepping test of
    tests/python/test_sim_loop.py drives the neck and forearm joints to 0.97 of their velocity limits and the soles
    lose load for a few ticks (measured; without it these joints stay below 0.3 of their limits)."""
    model = model or core.Model.humanoid()
    q = standing.standing_configuration(model)
    loop = ClosedLoop(model, q, control_period=control_period, faces=faces, joint_limits=joint_limits)
    for foot in standing.FEET:
        loop.add_contact(foot, mu=standing.FOOT_MU)
    return loop


# ----------------------------------------------------------------------------- motions


class Motions:
    """Scripted motions of a ClosedLoop, each run to its end (or to touch) and logged as a phase:
    ``phases`` is a list of dicts (name, start, end, contacts, ok, note)."""

    def __init__(self, loop, progress=None):
        self.loop = loop
        self.phases = []
        self.touches = []  # times at which a stepping limb touched down
        self.progress = progress

    def _phase(self, name, start, ok=True, note=""):
        entry = {
            "name": name,
            "start": start,
            "end": self.loop.t,
            "contacts": sorted(self.loop.contacts),
            "ok": bool(ok),
            "note": note,
        }
        self.phases.append(entry)
        if self.progress is not None:
            self.progress(entry)
        return entry

    def hold(self, duration, name="hold"):
        start = self.loop.t
        self.loop.run(duration)
        return self._phase(name, start)

    def unload(self, site, duration):
        """Takes the contact `site`'s wrench from the controller's last one to zero (minimum jerk) over
        `duration` seconds, the contact kept (ClosedLoop.start_unload); the caller then removes it."""
        loop = self.loop
        if duration <= 0:
            return
        start = loop.last_wrench(site)
        path = MinJerk(start, np.zeros_like(start), loop.t, duration)
        loop.start_unload(site, lambda t: path(t)[0])
        loop.run(duration)

    def move_com(self, target, duration, name="move the CoM", posture=None):
        """CoM (and, if given, the posture target) from where they are to `target` on a minimum-jerk path."""
        loop = self.loop
        start = loop.t
        q, v = loop.state()
        com0 = np.asarray(core.compute_center_of_mass(loop.model, loop.kin, q))
        path = MinJerk(np.array(loop.com.target), target, start, duration)  # a copy: the task's array is a view
        del com0
        posture_path = None
        if posture is not None:
            q_start = np.array(loop.posture.target)
            posture_path = (q_start, np.asarray(posture), start, duration)

        def update(t):
            c, dc, ddc = path(t)
            loop.com.target, loop.com.velocity, loop.com.acceleration = c, dc, ddc
            if posture_path is not None:
                qa, qb, t0, T = posture_path
                s = min_jerk((t - t0) / T)[0]
                loop.posture.target = core.integrate(
                    loop.model, qa, s * np.asarray(core.difference(loop.model, qa, qb))
                )

        loop.run(duration, update)
        loop.com.velocity, loop.com.acceleration = np.zeros(3), np.zeros(3)
        return self._phase(name, start)

    def step(
        self,
        site,
        target,
        duration=1.2,
        height=0.06,
        name=None,
        contact=None,
        rotation=None,
        mu=0.8,
        min_touch=None,
        overshoot=0.004,
        approach=APPROACH,
        land_speed=LAND_SPEED,
        settle=0.3,
        mask="full",
        dwell=0.0,
        unload=None,
    ):
        """Lift `site` (its contact removed first), carry it by a FrameTask along a minimum-jerk swing
        (lift along its surface normal by `height`, move over `target` (4x4, the frame's placement on the
        new surface), place), and add its contact when MuJoCo reports touch (`min_touch` of its
        collision geoms, default all). A contact is unloaded over `unload` seconds (default UNLOAD_TIME) before
        it is removed. Returns the phase; ok False when it never touched."""
        loop = self.loop
        name = name or f"{site} step"
        start = loop.t
        if site in loop.contacts:
            self.unload(site, UNLOAD_TIME if unload is None else unload)
            loop.remove_contact(site)
        T0 = loop.site_placement(site)
        n0, n1 = T0[:3, 2], target[:3, 2]
        p0, p1 = T0[:3, 3], target[:3, 3]
        a, b = p0 + height * n0, p1 + height * n1
        end = p1 - overshoot * n1
        t_lift, t_move, t_place = 0.25 * duration, 0.5 * duration, 0.25 * duration
        slow = approach > 0 and overshoot > -approach
        segs = [
            MinJerk(p0, a, start, t_lift),
            MinJerk(a, b, start + t_lift, t_move),
            MinJerk(b, p1 + approach * n1 if slow else end, start + t_lift + t_move, t_place),
        ]
        t_land = (approach + overshoot) / land_speed if slow else 0.0
        if slow:  # the last `approach` above the surface and `overshoot` into it at land_speed
            segs.append(Linear(p1 + approach * n1, end, segs[2].t0 + t_place, t_land))
        R0, R1 = T0[:3, :3], target[:3, :3]
        # rotation: from R0 to R1 during the move segment, about the fixed axis of R1 R0'
        rel = R1 @ R0.T
        angle = math.acos(max(-1.0, min(1.0, (np.trace(rel) - 1) / 2)))
        if angle > 1e-9:
            axis = np.array([rel[2, 1] - rel[1, 2], rel[0, 2] - rel[2, 0], rel[1, 0] - rel[0, 1]]) / (
                2 * math.sin(angle)
            )
        else:
            axis = np.zeros(3)

        def trajectory(t):
            seg = segs[0] if t < segs[1].t0 else segs[1] if t < segs[2].t0 else segs[2]
            if len(segs) > 3 and t >= segs[3].t0:
                seg = segs[3]
            p, dp, ddp = seg(t)
            s, ds, dds = min_jerk((t - segs[1].t0) / segs[1].T)
            th = s * angle
            K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
            R = (np.eye(3) + math.sin(th) * K + (1 - math.cos(th)) * K @ K) @ R0
            w = axis * angle * ds / segs[1].T
            dw = axis * angle * dds / segs[1].T ** 2
            return R, p, np.r_[dp, w], np.r_[ddp, dw]

        loop.start_swing(site, trajectory, mask=mask)
        geoms = loop.sim.sole_geoms.get(site) or loop.sim.hand_geoms.get(site)
        need = len(geoms) if min_touch is None else min_touch
        place_start = segs[2].t0
        touched = loop.run(duration + t_land + 0.5, until=lambda t: t > place_start and loop.touching(site) >= need)
        ok = loop.touching(site) >= need
        del touched
        if ok:
            self.touches.append(loop.t)
        if ok and dwell > 0:  # let the limb come to rest on its surface before its contact is added
            if DWELL_HOLD != "path":  # else the swing goes on along its path (to `overshoot` under the surface)
                T = loop.site_placement(site)
                R, p = T[:3, :3], (T[:3, 3] if DWELL_HOLD == "touch" else end)
                zero = np.zeros(6)
                loop.swing[site] = (loop.swing[site][0], lambda t: (R, p, zero, zero))
            loop.run(dwell)
        loop.stop_swing(site)
        if ok:
            loop.add_contact(site, contact, rotation=rotation, mu=mu)
            loop.run(settle)
        return self._phase(name, start, ok, "" if ok else f"{site} did not touch (touching {loop.touching(site)})")
