"""``dynbal scenario slope|ramp``: a scenario of the paper's section 5 run in MuJoCo with the
WholeBodyController in the loop, following the contact planner's steps (dynbal.scenes).

For each planned step of a limb: the CoM and the posture move (minimum jerk) to the step's
posture, the CoM shifted by ``MotionChecker.com_offset`` so that the stance *without* the limb
holds it (with the controller's shrunk soles), plus COM_MARGIN, over a time long enough for the CoP it asks
for (COP_EXCURSION); the limb's contact is unloaded (dynbal.sim.loop.UNLOAD_TIME) and removed, a
FrameTask carries it along a minimum-jerk swing (lift along the surface normal, move, place 1 cm
above the surface, then along the normal at 5 cm/s: dynbal.sim.loop.APPROACH, LAND_SPEED) and its
contact is added when MuJoCo reports touch (a hand's after HAND_DWELL). A planned lift (the ramp's
single supports) removes the contact and holds the limb 5 cm off its surface. Phases are logged with
their contacts; a phase that fails (no touch, a fall, a non-finite torque) ends the run with ``completed: false``.

Outputs (``write_outputs``): summary.json, model.xml, log.npz, com_cop.png, torques.png, frames.png and
animation.gif (headless rendering), report.html (see LOG_KEYS for log.npz's keys).
"""

import base64
import html
import json
import os
import sys
import time

import numpy as np

from .. import _dynbal as core
from .. import scenes
from .loop import UNLOAD_TIME, ClosedLoop, Motions, library_identity, shrink_polygon

SCENARIOS = ("slope", "ramp")
#: Ticks right after a limb touches down or a contact is added (the landing impact: a sole bounces for some
#: 40 ms, and a hand's impact shakes the soles) are left out of the CoP and DBM measurements (seconds).
LANDING = 0.05
#: A sole's CoP is also reported over the ticks where it carries at least this normal force (N): the CoP of a
#: sole being unloaded before its lift (a few newtons) sits anywhere.
LOADED = 50.0
#: The CoM target of a step is moved this far (m) beyond the smallest shift that lets the stance without the
#: stepping limb hold it.
COM_MARGIN = 0.03
#: A CoM shift lasts at least the run's move_time, and long enough that the CoP it asks for stays within this
#: distance (m) of the CoM's ground projection: a minimum-jerk shift by d in time T peaks at an acceleration of
#: 5.77 d / T^2, which moves the CoP by z / g times that (the linear inverted pendulum, z the CoM's height above
#: the lowest sole), so T = sqrt(5.77 d z / (g COP_EXCURSION)). Half of COM_MARGIN: the shift then never asks for a
#: CoP outside the support that the CoM target keeps COM_MARGIN inside of.
COP_EXCURSION = COM_MARGIN / 2
#: A hand rests this long (s) on its surface after touching before its contact is added.
HAND_DWELL = 0.1
#: Durations (s) of a foot's and a hand's swing (lift, move, place; then the slow landing, see
#: dynbal.sim.loop.APPROACH): the reaction of a hand's placement shakes the lightly loaded soles.
SWING_TIME, HAND_SWING_TIME = 1.2, 1.2
#: How far (m) a hand's and a foot's swing lifts it off its surface (along the normal) before it moves.
HAND_HEIGHT, FOOT_HEIGHT = 0.03, 0.05
#: A run stops (after a step) with "the robot fell" when the pelvis is below this height (m); summary's fell_at_s
#: is the first time the pelvis is FALLEN_DROP (m) below its start height.
FALLEN_HEIGHT, FALLEN_DROP = 0.3, 0.25
#: Keys of log.npz.
LOG_KEYS = {
    "time": "(T,) simulated time of each control tick, s",
    "qpos": "(T, nq) MuJoCo's qpos (free joint: position, quaternion w x y z; then the hinges)",
    "qvel": "(T, nv) MuJoCo's qvel (free joint: world linear velocity, body angular velocity; then the hinges)",
    "joint_names": "(nq - 7,) hinge names in qpos order (after the free joint)",
    "tau": "(T, nv - 6) commanded torques, in dynbal's torque order (= joint_names' order here)",
    "tick": "(T,) wall time of WholeBodyController.compute, s",
    "contact_names": "(K,) contact sites (soles, hand points)",
    "active": "(T, K) whether each contact is in the controller's stance",
    "wrench_sim/<site>": "(T, 6) MuJoCo's contact wrench on the robot, world frame, about the controller's "
    "reference point ([F; M]; points: M about the site)",
    "wrench_ctrl/<site>": "(T, 6) the controller's wrench in the same layout (NaN when not in contact; points: M = 0)",
    "cop/<sole>": "(T, 2) CoP in the sole frame from MuJoCo's contact forces (NaN under 1 N)",
    "edge/<sole>": "(T,) signed distance of that CoP to the sole polygon's edges, m (> 0 inside)",
    "site_pos/<site>": "(T, 3) the site's world position (MuJoCo)",
    "site_normal/<site>": "(T, 3) the site's z axis in the world (MuJoCo)",
    "cop_world/<sole>": "(T, 3) the same CoP in the world frame",
    "dbm_violation": "(T,) violation of the composite DBM by MuJoCo's measured wrenches, N",
    "com": "(T, 3) centre of mass (dynbal, from MuJoCo's state)",
}


#: The stability level's variants (``Scenario(stability=...)``, ``dynbal scenario --stability``): how the
#: controller's contacts (its ContactStability level, and the CoM shift before each step) are built from the
#: plan's. The plan (the order of the moves) is the same for all; MuJoCo's friction is the scene's.
STABILITY = {
    "dbm": "the DBMs of the plan's contacts: 4-faced type-A pyramids inscribed in the friction cones (scenes.cpp)",
    "dbm8": "DBMs of 8-faced type-A pyramids inscribed in the friction cones (the paper's Table 1 recommendation)",
    "dbm4-outer": "DBMs of 4-faced pyramids circumscribed about the friction cones (mu / cos(pi/4): up to 41% more "
    "tangential force than friction gives, in the diagonal directions)",
    "zmp": "friction ignored (mu = 10, ten times what the scenes' surfaces give): unilateral contacts with the CoP "
    "inside each sole polygon, the flat-ground ZMP / support-polygon check",
}
#: The friction coefficient that stands for "unlimited" in the "zmp" variant: the tangential force never binds in
#: these scenes (the 45-degree slope needs |F_t| / F_n = 1 without the hands). Not larger: with mu = 1e3 the
#: controller loses the ramp's first single support on flat ground (a sole slides 1 m at t = 1.2 s; with mu = 10 and
#: mu = 3 it lifts the foot and fails at the next step, placing it on the ramp), so the nearly horizontal face
#: normals of such a pyramid are a numerical problem of their own.
ZMP_MU = 10.0


def stability_cone(cone, stability):
    """The friction pyramid of a variant of STABILITY for a contact whose planned pyramid is `cone`."""
    if stability not in STABILITY:
        raise ValueError(f"unknown stability variant {stability!r} (choose from {', '.join(STABILITY)})")
    if stability == "dbm":
        return cone
    if stability == "dbm8":
        return core.FrictionCone(mu=cone.mu, faces=8, orientation="A")
    if stability == "dbm4-outer":  # the faces of an inscribed pyramid with 1/cos(pi/4) the edge radius touch the cone
        return core.FrictionCone(mu=cone.mu / np.cos(np.pi / 4), faces=4, phase=cone.phase)
    return core.FrictionCone(mu=ZMP_MU, faces=4, phase=cone.phase)


def _controller_contact(target, stability="dbm"):
    """The controller's contact for a planned target: soles shrunk (dynbal.sim.loop.SOLE_MARGIN), the friction
    pyramid that of the variant `stability` (STABILITY)."""
    from .loop import SOLE_MARGIN

    c = target.contact
    cone = stability_cone(c.cone, stability)
    if c.kind == "surface":
        return core.SurfaceContact(vertices=shrink_polygon(c.vertices, SOLE_MARGIN), cone=cone, reference=c.reference)
    if stability == "dbm":
        return c
    if c.kind == "line":
        return core.LineContact(points=c.vertices, cone=cone, reference=c.reference)
    return core.PointContact(cone=cone, location=np.asarray(c.vertices)[0], reference=c.reference)


def _placement(target):
    T = np.eye(4)
    T[:3, :3] = np.asarray(target.rotation)
    T[:3, 3] = np.asarray(target.position)
    return T


class Scenario:
    """One scenario run: scene, plan, closed loop, phases, measurements."""

    def __init__(
        self, name, control_period=0.002, faces=8, progress=None, patch_mu=0.2, scene_steps=None, stability="dbm"
    ):
        """scene_steps: the slope's number of planned steps (the scene's steps; None: its default, 14, some
        0.5 m sideways; 30 steps go some 1.05 m). stability: a variant of STABILITY (the ablation)."""
        if name not in SCENARIOS:
            raise ValueError(f"unknown scenario {name!r} (choose from {', '.join(SCENARIOS)})")
        if stability not in STABILITY:
            raise ValueError(f"unknown stability variant {stability!r} (choose from {', '.join(STABILITY)})")
        self.stability = stability
        self.name = name
        self.model = core.Model.humanoid()
        self.scene = (
            scenes.slope(patch_mu=patch_mu, model=self.model) if name == "slope" else scenes.ramp(model=self.model)
        )
        if scene_steps is not None:
            if name != "slope" or int(scene_steps) < 0:
                raise ValueError(f"scene_steps applies to the slope only and must be >= 0, got {scene_steps!r}")
            self.scene.steps = int(scene_steps)
        self.library = library_identity()  # the build this run uses (see library_identity)
        t = time.perf_counter()
        self.plan = self.scene.plan(self.model)
        self.plan_time = time.perf_counter() - t
        self.loop = ClosedLoop(
            self.model,
            self.plan.start_q,
            self.scene.world,
            control_period=control_period,
            faces=faces,
        )
        self.targets = {}
        for target in self.plan.start:
            self._add(target)
        self.motions = Motions(self.loop, progress=progress)
        self.error = ""
        self.wall = 0.0

    def _add(self, target):
        contact = _controller_contact(target, self.stability)
        rotation = self._surface_rotation(target) if contact.kind == "point" else None
        self.loop.add_contact(target.site, contact, rotation=rotation)
        self.targets[target.site] = target

    def _surface_rotation(self, target, surface=None):
        """A point contact's surface rotation (z: the normal): its surface's, not the hand frame's (a target's
        rotation is where the hand's frame goes, whose z need not be the normal)."""
        world = self.scene.world
        surface = surface or world.surface_at(target.reference_point())
        if not surface:
            raise ValueError(f"no surface under the contact {target.site} at {np.asarray(target.position)}")
        return np.asarray(world.surface(surface).rotation)

    def _stance_without(self, limb):
        targets = [
            core.ContactTarget(t.site, _controller_contact(t, self.stability), t.rotation, t.position)
            for site, t in self.targets.items()
            if site != limb
        ]
        return core.make_stance(targets)

    def _safe_com(self, limb, com):
        """`com` moved by the smallest shift that lets the stance without `limb` hold it, plus COM_MARGIN."""
        stance = self._stance_without(limb)
        res = core.com_offset(stance, mass=self.model.total_mass, com=com)
        if not res.feasible:
            return None
        delta = np.asarray(res.delta)
        n = np.linalg.norm(delta)
        return com + (delta * (1.0 + COM_MARGIN / n) if n > 1e-6 else delta)

    def run(self, max_steps=None, move_time=1.0, swing_time=None, hand_swing_time=None):
        swing_time = SWING_TIME if swing_time is None else swing_time
        hand_swing_time = HAND_SWING_TIME if hand_swing_time is None else hand_swing_time
        loop, mo = self.loop, self.motions
        start = time.perf_counter()
        try:
            mo.hold(0.5, name="start")
            steps = self.plan.steps if max_steps is None else self.plan.steps[:max_steps]
            for i, step in enumerate(steps, 1):
                limb = step.limb
                com_next = np.asarray(core.compute_center_of_mass(self.model, loop.kin, step.q))
                safe = self._safe_com(limb, com_next)  # the stance without the limb (also when it is lifted already)
                if safe is None and limb not in self.targets:  # lifted already: the CoM stays where it is held
                    safe = self._safe_com(limb, np.array(loop.com.target))
                if safe is None:
                    self.error = f"step {i}: no CoM lets the stance without {limb} hold the robot"
                    break
                duration = self._shift_duration(safe, move_time)
                mo.move_com(safe, duration, name=f"step {i}: shift for {limb}", posture=step.q)
                if not step.surface:  # a planned lift
                    T = loop.site_placement(limb)
                    T[:3, 3] += 0.05 * T[:3, 2]
                    phase = mo.step(
                        limb,
                        T,
                        duration=swing_time,
                        height=0.0,
                        name=f"step {i}: lift {limb}",
                        min_touch=10**6,
                        overshoot=-0.05,
                    )
                    phase["ok"], phase["note"] = True, "lifted"
                    self.targets.pop(limb, None)
                    # the lifted limb keeps a frame task where it is
                    hold = loop.site_placement(limb)
                    loop.start_swing(limb, lambda t, h=hold: (h[:3, :3], h[:3, 3], np.zeros(6), np.zeros(6)))
                    continue
                hand = step.target.contact.kind == "point"
                contact = _controller_contact(step.target, self.stability)
                rotation = self._surface_rotation(step.target, step.surface) if hand else None
                self.targets.pop(limb, None)
                phase = mo.step(
                    limb,
                    _placement(step.target),
                    duration=hand_swing_time if hand else swing_time,
                    height=HAND_HEIGHT if hand else FOOT_HEIGHT,
                    name=f"step {i}: {limb} -> {step.surface}",
                    contact=contact,
                    rotation=rotation,
                    mask="linear" if hand else "full",
                    min_touch=1 if hand else None,
                    dwell=HAND_DWELL if hand else 0.0,
                )
                if not phase["ok"]:
                    self.error = f"step {i}: {phase['note']}"
                    break
                self.targets[limb] = step.target
                if self._fallen():
                    self.error = f"step {i}: the robot fell"
                    break
            else:
                mo.hold(0.5, name="end")
        except (FloatingPointError, ValueError, RuntimeError) as exc:
            self.error = f"{type(exc).__name__}: {exc}"
        self.wall = time.perf_counter() - start
        return not self.error

    def _shift_duration(self, com, shortest):
        """How long the CoM takes to move from its current target to `com` (COP_EXCURSION)."""
        start = np.array(self.loop.com.target)
        d = float(np.linalg.norm((com - start)[:2]))
        soles = [self.loop.site_placement(s)[2, 3] for s in self.loop.contacts if s.endswith("sole")]
        z = start[2] - (min(soles) if soles else 0.0)
        g = float(np.linalg.norm(self.model.gravity))
        return max(shortest, float(np.sqrt(5.77 * d * max(z, 0.0) / (g * COP_EXCURSION))))

    def _fallen(self):
        q, _ = self.loop.state()
        return q[2] < FALLEN_HEIGHT or not np.all(np.isfinite(q))

    def _fall_time(self, a):
        """The first recorded time at which the pelvis is FALLEN_DROP below its start height (None: never)."""
        z = a["qpos"][:, 2]
        if not len(z):
            return None
        low = np.flatnonzero(z < z[0] - FALLEN_DROP)
        return float(a["time"][low[0]]) if len(low) else None

    # -- measurements
    def summary(self, requested_steps=None):
        loop = self.loop
        a = loop.recorder.arrays()
        names = list(a["contact_names"])
        t = a["time"]
        lim = np.asarray(self.model.effort_limit)[6:]
        joint_names = [n for n in self.model.joint_names if n in loop.sim.qpos_index]
        joint_names.sort(key=self.model.joint_v_index)
        landing = np.zeros(len(t), dtype=bool)
        act = a["active"]
        added = np.flatnonzero((act[1:] & ~act[:-1]).any(axis=1)) + 1
        for t0 in list(t[added]) + list(self.motions.touches):
            landing |= (t >= t0) & (t < t0 + LANDING)
        slides, margins = [], []
        for k, name in enumerate(names):
            act = a["active"][:, k]
            # stance phases: runs of consecutive active ticks
            edges = np.flatnonzero(np.diff(np.r_[0, act.astype(int), 0]))
            for s, e in zip(edges[::2], edges[1::2]):
                pos, nrm = a[f"site_pos/{name}"][s:e], a[f"site_normal/{name}"][s]
                d = pos - pos[0]
                tangential = d - np.outer(d @ nrm, nrm)
                entry = {
                    "site": name,
                    "start": float(t[s]),
                    "end": float(t[e - 1]),
                    "slide_m": float(np.max(np.linalg.norm(tangential, axis=1))),
                }
                slides.append(entry)
                if name.endswith("sole"):
                    window = (t[s:e] >= t[s] + LANDING) & (t[s:e] > LANDING) & ~landing[s:e]
                    edge = a[f"edge/{name}"][s:e][window]
                    fn = np.einsum("ij,ij->i", a[f"wrench_sim/{name}"][s:e, :3], a[f"site_normal/{name}"][s:e])
                    loaded = a[f"edge/{name}"][s:e][window & (fn >= LOADED)]
                    margins.append(
                        {
                            "site": name,
                            "start": float(t[s]),
                            "end": float(t[e - 1]),
                            "min_cop_edge_distance_m": float(np.nanmin(edge)) if np.any(np.isfinite(edge)) else None,
                            "unloaded_ticks": int(np.sum(~np.isfinite(edge))),
                            "min_cop_edge_distance_loaded_m": float(np.nanmin(loaded))
                            if np.any(np.isfinite(loaded))
                            else None,
                        }
                    )
        ticks_ms = 1e3 * a["tick"]
        steps = [
            {
                "limb": s.limb,
                "surface": s.surface,
                "kind": s.target.contact.kind,
                "reordered": s.reordered,
                "reason": s.reason,
                "margin_before": s.margin_before,
            }
            for s in self.plan.steps
        ]
        sim_time = float(loop.t)
        q, _, valid_t = loop.last_valid_state()  # where the robot was, also after MuJoCo's reset
        out = {
            "scenario": self.name,
            "completed": not self.error and (requested_steps is None or requested_steps >= len(self.plan.steps)),
            "error": self.error,
            "steps_run": sum(
                1 for p in self.motions.phases if p["name"].startswith("step") and "shift" not in p["name"]
            ),
            "steps_planned": len(self.plan.steps),
            "simulated_time_s": sim_time,
            "wall_time_s": self.wall,
            "realtime_factor": sim_time / self.wall if self.wall > 0 else None,
            "timestep_s": float(loop.mj.opt.timestep),
            "control_period_s": float(loop.mj.opt.timestep * loop.substeps),
            "noslip_iterations": int(loop.mj.opt.noslip_iterations),
            "unload_time_s": UNLOAD_TIME,
            "cop_excursion_m": COP_EXCURSION,
            "phases": self.motions.phases,
            "plan_steps": steps,
            "plan_time_s": self.plan_time,
            "library": self.library,
            "library_changed_during_run": library_identity() != self.library,
            "slides": slides,
            "max_slide_m": max((s["slide_m"] for s in slides), default=0.0),
            "max_sole_slide_m": max((s["slide_m"] for s in slides if s["site"].endswith("sole")), default=0.0),
            "cop_margins": margins,
            "min_cop_edge_distance_m": min(
                (m["min_cop_edge_distance_m"] for m in margins if m["min_cop_edge_distance_m"] is not None),
                default=None,
            ),
            "min_cop_edge_distance_loaded_m": min(
                (
                    m["min_cop_edge_distance_loaded_m"]
                    for m in margins
                    if m["min_cop_edge_distance_loaded_m"] is not None
                ),
                default=None,
            ),
            "cop_loaded_threshold_N": LOADED,
            "peak_torque": {n: float(v) for n, v in zip(joint_names, np.max(np.abs(a["tau"]), axis=0))},
            "torque_limits": {n: float(v) for n, v in zip(joint_names, lim)},
            "torque_limit_exceeded_by": float(np.max(np.abs(a["tau"]) - lim)),
            "max_dbm_violation_N": float(np.max(a["dbm_violation"])),
            "max_dbm_violation_outside_landings_N": float(np.max(a["dbm_violation"][~landing], initial=0.0)),
            "tick_ms": {
                "median": float(np.median(ticks_ms)),
                "p99": float(np.percentile(ticks_ms, 99)),
                "max": float(np.max(ticks_ms)),
            },
            "pelvis_final": [float(x) for x in q[:3]],
            "pelvis_final_time_s": valid_t,
            "stability": self.stability,
            "stability_description": STABILITY[self.stability],
            "fell_at_s": self._fall_time(a),
            "landing_window_s": LANDING,
        }
        if self.name == "slope":
            y0 = float(np.asarray(self.plan.start_q)[1])
            out["sideways_travel_m"] = float(y0 - q[1])
        return out

    def log(self):
        a = self.loop.recorder.arrays()
        joint_names = [None] * (self.loop.mj.nq - 7)
        for name, adr in self.loop.sim.qpos_index.items():
            joint_names[adr - 7] = name
        a["joint_names"] = np.array(joint_names)
        coms = []
        for qpos, qvel in zip(a["qpos"], a["qvel"]):
            d = self.loop.data
            saved = d.qpos.copy(), d.qvel.copy()
            d.qpos[:], d.qvel[:] = qpos, qvel
            q, _ = self.loop.sim.from_mujoco(d)
            d.qpos[:], d.qvel[:] = saved
            coms.append(np.asarray(core.compute_center_of_mass(self.model, self.loop.kin, q)))
        a["com"] = np.array(coms)
        return a


# ----------------------------------------------------------------------------- outputs


def _figures(scn, log, out_dir):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 6))
    for target in scn.plan.start + [s.target for s in scn.plan.steps if s.surface]:
        if target.contact.kind == "point":
            continue
        v = np.asarray(target.contact.vertices)
        R, p = np.asarray(target.rotation), np.asarray(target.position)
        w = (R @ np.c_[v, np.zeros(len(v))].T).T + p
        w = np.vstack([w, w[:1]])
        ax.plot(w[:, 0], w[:, 1], color="0.6", lw=0.8)
    ax.plot(log["com"][:, 0], log["com"][:, 1], "k-", lw=1.2, label="CoM")
    for sole, color in (("left_sole", "tab:blue"), ("right_sole", "tab:red")):
        world = _cop_world(scn, log, sole)
        ax.plot(world[:, 0], world[:, 1], ".", ms=1.5, color=color, label=f"CoP {sole}")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"{scn.name}: CoM and CoPs (MuJoCo), footprints of the plan")
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "com_cop.png"), dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(8, 4))
    jn = [n for n in scn.model.joint_names if n in scn.loop.sim.qpos_index]
    jn.sort(key=scn.model.joint_v_index)
    for j in (
        "left_knee",
        "right_knee",
        "left_ankle_pitch",
        "right_ankle_pitch",
        "left_ankle_roll",
        "right_ankle_roll",
    ):
        ax.plot(log["time"], log["tau"][:, jn.index(j)], lw=0.8, label=j)
    ax.axhline(130, color="k", ls="--", lw=0.8)
    ax.axhline(-130, color="k", ls="--", lw=0.8)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("torque (N m)")
    ax.set_title(f"{scn.name}: knee and ankle torques against the ±130 N m limits")
    ax.legend(fontsize=7, ncol=3)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "torques.png"), dpi=110)
    plt.close(fig)


def _cop_world(scn, log, sole):
    """World CoPs of a sole while it is in contact and loaded."""
    k = list(log["contact_names"]).index(sole)
    cop = log[f"cop_world/{sole}"]
    return cop[log["active"][:, k] & np.isfinite(cop[:, 0])]


_RENDER = r"""
import json, math, os, sys
import numpy as np
import mujoco
out = sys.argv[1]
m = mujoco.MjModel.from_xml_path(os.path.join(out, "model.xml"))
log = np.load(os.path.join(out, "log.npz"))
phases = json.load(open(os.path.join(out, "phases.json")))
r = mujoco.Renderer(m, 360, 480)
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
phases = phases[:12]
cols = min(4, len(phases)); rows = int(math.ceil(len(phases) / cols))
fig, axes = plt.subplots(rows, cols, figsize=(3 * cols, 2.4 * rows), squeeze=False)
for ax in axes.ravel():
    ax.axis("off")
d = mujoco.MjData(m)
cam = mujoco.MjvCamera()
cam.azimuth, cam.elevation, cam.distance = 150, -15, 2.6
for ax, ph in zip(axes.ravel(), phases):
    i = min(int(np.searchsorted(log["time"], ph["end"] - 1e-9)), len(log["time"]) - 1)
    d.qpos[:] = log["qpos"][i]
    mujoco.mj_forward(m, d)
    cam.lookat[:] = d.qpos[:3]
    r.update_scene(d, cam)
    ax.imshow(r.render())
    ax.set_title(ph["name"][:40], fontsize=6)
fig.tight_layout()
fig.savefig(os.path.join(out, "frames.png"), dpi=110)
if sys.argv[2] == "1":  # animation.gif: a frame every ANIMATION_STEP s of simulated time, played at SPEEDUP
    from PIL import Image, ImageDraw
    step, speedup, cap, (h, w) = float(sys.argv[3]), float(sys.argv[4]), int(sys.argv[5]), (240, 320)
    small = mujoco.Renderer(m, h, w)
    t = log["time"]
    times = np.arange(t[0], t[-1] + 1e-9, step)
    if len(times) > cap:
        times = np.linspace(t[0], t[-1], cap)
    images = []
    for tk in times:
        i = min(int(np.searchsorted(t, tk)), len(t) - 1)
        d.qpos[:] = log["qpos"][i]
        mujoco.mj_forward(m, d)
        cam.lookat[:] = d.qpos[:3]
        small.update_scene(d, cam)
        im = Image.fromarray(small.render())
        ImageDraw.Draw(im).text((6, 4), f"t = {t[i]:5.1f} s", fill=(255, 255, 255))
        images.append(im.quantize(colors=128))
    gap = (times[1] - times[0]) if len(times) > 1 else step
    images[0].save(os.path.join(out, "animation.gif"), save_all=True, append_images=images[1:],
                   duration=int(round(1000 * gap / speedup)), loop=0, optimize=True)
"""
#: animation.gif: a frame every ANIMATION_STEP seconds of simulated time (at most ANIMATION_MAX_FRAMES, spread
#: over the run), 320 x 240, played ANIMATION_SPEEDUP times faster than real time.
ANIMATION_STEP, ANIMATION_SPEEDUP, ANIMATION_MAX_FRAMES = 0.4, 4.0, 300


def render_frames(out_dir, animation=True):
    """frames.png (a snapshot at the end of each phase) and, if asked, animation.gif (needs Pillow) by MuJoCo's
    offscreen renderer in a child process (MUJOCO_GL must be set before mujoco is imported): MUJOCO_GL=egl,
    then osmesa. Returns a message."""
    import subprocess

    if animation:
        try:
            import PIL  # noqa: F401
        except ImportError:
            animation = False
    args = [out_dir, "1" if animation else "0", str(ANIMATION_STEP), str(ANIMATION_SPEEDUP), str(ANIMATION_MAX_FRAMES)]
    tried = []
    for backend in ("egl", "osmesa"):
        env = dict(os.environ, MUJOCO_GL=backend)
        try:
            res = subprocess.run(
                [sys.executable, "-c", _RENDER, *args], env=env, capture_output=True, text=True, timeout=600
            )
        except subprocess.TimeoutExpired:
            tried.append(f"{backend}: timed out")
            continue
        if res.returncode == 0 and os.path.exists(os.path.join(out_dir, "frames.png")):
            gif = animation and os.path.exists(os.path.join(out_dir, "animation.gif"))
            return f"frames.png{' and animation.gif' if gif else ''} rendered with MUJOCO_GL={backend}"
        last = (res.stderr.strip().splitlines() or [f"exit code {res.returncode}"])[-1]
        tried.append(f"{backend}: {last[:200]}")
    return "no headless rendering, frames.png skipped (" + "; ".join(tried) + ")"


def _img(path):
    with open(path, "rb") as fh:
        return "data:image/png;base64," + base64.b64encode(fh.read()).decode()


def write_outputs(scn, summary, out_dir, render=True, animation=True):
    """Writes the run's files into out_dir (which must exist); animation.gif only if render and animation."""
    log = scn.log()
    with open(os.path.join(out_dir, "model.xml"), "w") as fh:
        fh.write(scn.loop.sim.xml())
    np.savez_compressed(os.path.join(out_dir, "log.npz"), **log)
    with open(os.path.join(out_dir, "phases.json"), "w") as fh:
        json.dump(scn.motions.phases, fh, indent=1)
    _figures(scn, log, out_dir)
    summary["rendering"] = render_frames(out_dir, animation) if render else "rendering not asked for (--no-render)"
    summary["log_keys"] = LOG_KEYS
    with open(os.path.join(out_dir, "summary.json"), "w") as fh:
        json.dump(summary, fh, indent=1)
        fh.write("\n")
    images = [f for f in ("frames.png", "com_cop.png", "torques.png") if os.path.exists(os.path.join(out_dir, f))]
    body = "".join(f'<h2>{f}</h2><img src="{_img(os.path.join(out_dir, f))}" style="max-width:100%">' for f in images)
    if os.path.exists(os.path.join(out_dir, "animation.gif")):  # next to the report (not inlined: its size)
        body = (
            f"<h2>animation.gif</h2><p>{ANIMATION_SPEEDUP:g}x real time, a frame every {ANIMATION_STEP:g} s "
            f'(the file next to this report)</p><img src="animation.gif" alt="animation.gif">' + body
        )
    text = json.dumps({k: v for k, v in summary.items() if k != "log_keys"}, indent=1)
    with open(os.path.join(out_dir, "report.html"), "w") as fh:
        fh.write(
            f"<!doctype html><meta charset='utf-8'><title>dynbal scenario {scn.name}</title>"
            f"<h1>dynbal scenario {scn.name}: {'completed' if summary['completed'] else 'NOT completed'}</h1>"
            f"<p>{html.escape(scn.scene.description)}</p>{body}<h2>summary.json</h2>"
            f"<pre>{html.escape(text)}</pre>"
        )


def progress_bar(total):
    """A progress callback for Motions: one line on stderr, redrawn per phase."""
    state = {"done": 0}

    def say(entry):
        if entry["name"].startswith("step") and "shift" not in entry["name"]:
            state["done"] += 1
        width = 30
        filled = int(round(width * state["done"] / max(total, 1)))
        sys.stderr.write(
            f"\r[{'#' * filled}{'.' * (width - filled)}] {state['done']}/{total} "
            f"t={entry['end']:6.2f}s {entry['name'][:40]:<40}"
        )
        sys.stderr.flush()

    return say
