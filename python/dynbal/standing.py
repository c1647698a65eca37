"""The standing humanoid of the controller's tests, benchmarks and ``dynbal control``.

A slightly crouched pose on flat ground (soles at z = 0), its contacts (5-sided soles and
point hands), the six-level task list of the issue's benchmark (torque limits, contact
stability, CoM, one hand, trunk, posture) and the closed loop: the controller's q̈ integrated
by semi-implicit Euler (v += dt q̈, then q = q ⊕ dt v), which holds the contacts because the
controller makes every contact's acceleration zero. benchmarks/bench_control.cpp and
examples/standing_humanoid.hpp build the same scene in C++.
"""
import math
import time

import numpy as np

from . import _dynbal as core

FEET = ("left_sole", "right_sole")
HANDS = ("left_hand_contact", "right_hand_contact")
#: Friction of the soles on the floor and of the hands on their supports.
FOOT_MU, HAND_MU = 0.8, 0.5
#: PD gains (kp, kd) of the tracking tasks, critically damped (kd = 2 sqrt(kp)) but the posture.
COM_GAINS, HAND_GAINS, TRUNK_GAINS, POSTURE_GAINS = (100.0, 20.0), (100.0, 20.0), (100.0, 20.0), (50.0, 14.0)
#: World rotation whose z axis (the surface normal) is +y: a wall on the robot's right.
RIGHT_WALL = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])


def standing_configuration(model):
    """Knees bent by 0.6 rad (hips and ankles by -0.3, soles flat), soles on the floor z = 0;
    arms forward (shoulders -0.4 rad, elbows -0.8: the hands 0.43 m ahead, 0.97 m high), so that a
    hand on a support or a wall is not at a straight arm's singularity."""
    q = model.neutral()
    for side in ("left", "right"):
        q[model.joint_q_index(f"{side}_hip_pitch")] = -0.3
        q[model.joint_q_index(f"{side}_knee")] = 0.6
        q[model.joint_q_index(f"{side}_ankle_pitch")] = -0.3
        q[model.joint_q_index(f"{side}_shoulder_pitch")] = -0.4
        q[model.joint_q_index(f"{side}_elbow")] = -0.8
    q[2] -= core.compute_frame_placement(model, model.data(), q, FEET[0])[2, 3]
    return q


def standing_controller(model, q, *, faces=8, hands=2, right_hand_on_wall=False, hand_task=True, settings=None):
    """A controller holding both soles (5-sided, `faces`-sided pyramids) and `hands` point hands
    (left first) on a horizontal support (a table: normal +z), with the six levels of the benchmark;
    targets are those of the pose q. right_hand_on_wall puts the right hand on a wall on its
    right (RIGHT_WALL) instead, whatever `hands` says. hand_task=False drops level 4 (the left
    hand's frame task).
    """
    ctrl = core.WholeBodyController(model, settings)
    foot_cone = core.FrictionCone(mu=FOOT_MU, faces=faces)
    for foot in FEET:
        ctrl.add_contact(foot, core.SurfaceContact(vertices=model.contact_site(foot).vertices, cone=foot_cone))
    hand_cone = core.FrictionCone(mu=HAND_MU, faces=faces)
    for hand in HANDS[:hands]:
        if not (right_hand_on_wall and hand == HANDS[1]):
            ctrl.add_contact(hand, core.PointContact(cone=hand_cone), surface_rotation=np.eye(3))
    if right_hand_on_wall:
        ctrl.add_contact(HANDS[1], core.PointContact(cone=hand_cone), surface_rotation=RIGHT_WALL)
    data = model.data()
    levels = [core.TorqueLimits(), core.ContactStability(),
              core.ComTask(target=core.compute_center_of_mass(model, data, q), kp=COM_GAINS[0], kd=COM_GAINS[1])]
    if hand_task:
        placement = core.compute_frame_placement(model, data, q, HANDS[0])
        levels.append([core.FrameTask(HANDS[0], target=placement, kp=HAND_GAINS[0], kd=HAND_GAINS[1])])
    levels.append(core.OrientationTask("pelvis", target=core.compute_frame_placement(model, data, q, "pelvis")[:3, :3],
                                       kp=TRUNK_GAINS[0], kd=TRUNK_GAINS[1]))
    levels.append(core.PostureTask(target=q, kp=POSTURE_GAINS[0], kd=POSTURE_GAINS[1]))
    ctrl.set_tasks(levels)
    return ctrl


def dbm_violation(stance, wrenches):
    """How far F_ext is outside the composite DBM: max(0, -min(Zbar F), max |Ebar F|) (newtons,
    the rows being unit)."""
    Z, E = stance.composite_matrix()
    worst = max(0.0, -float(np.min(Z @ wrenches, initial=0.0)))
    return max(worst, float(np.max(np.abs(E @ wrenches), initial=0.0)))


def com_sinusoid(center, t, amplitude, frequency, axis=1):
    """Target position, velocity and acceleration of a CoM swaying along `axis`:
    c(t) = center + amplitude (1 - cos(2 pi f t)) e, a sinusoid about center + amplitude e that
    starts at rest at center (a sine would ask for a velocity at once)."""
    w = 2.0 * math.pi * frequency
    e = np.zeros(3)
    e[axis] = 1.0
    return (center + amplitude * (1.0 - math.cos(w * t)) * e, amplitude * w * math.sin(w * t) * e,
            amplitude * w * w * math.cos(w * t) * e)


def run_closed_loop(model, ctrl, q, v=None, *, duration=2.0, rate=1000.0, amplitude=0.03, frequency=0.5,
                    check_dbm=True):
    """Ticks the controller along a lateral CoM sinusoid (com_sinusoid, to the left) for
    `duration` seconds at `rate` Hz,
    integrating its q̈; returns a dict of arrays: tick (C++ seconds per tick), call (seconds per
    compute() call from Python), dbm_violation (per tick, when check_dbm), com_error (|c - c_target|,
    metres), and the final q and v."""
    dt = 1.0 / rate
    data = model.data()
    v = np.zeros(model.nv) if v is None else np.array(v, dtype=float)
    q = np.array(q, dtype=float)
    center = core.compute_center_of_mass(model, data, q)
    com = ctrl.task("com")
    ticks = int(round(duration * rate))
    tick, call, violation, error = (np.zeros(ticks) for _ in range(4))
    for k in range(ticks):
        target, velocity, acceleration = com_sinusoid(center, k * dt, amplitude, frequency)
        com.target, com.velocity, com.acceleration = target, velocity, acceleration
        start = time.perf_counter()
        out = ctrl.compute(q, v)
        call[k] = time.perf_counter() - start
        tick[k] = out.solve_time
        if check_dbm:
            violation[k] = dbm_violation(ctrl.stance, out.wrenches)
        error[k] = np.linalg.norm(core.compute_center_of_mass(model, data, q) - target)
        v = v + dt * out.qdd
        q = core.integrate(model, q, dt * v)
    return {"tick": tick, "call": call, "dbm_violation": violation, "com_error": error, "q": q, "v": v}


def tick_statistics(seconds):
    """(median, p99, max) of per-tick times, in milliseconds."""
    ms = 1e3 * np.asarray(seconds)
    return float(np.median(ms)), float(np.percentile(ms, 99)), float(np.max(ms))
