"""A controller loop in Python: the built-in humanoid stands on flat ground, its right hand
against a wall, and sways its CoM sideways at 0.5 Hz; the controller's accelerations are
integrated at every tick (the simplest simulation: contacts held). Prints the tick times and
the largest contact-wrench violation of the DBMs.

    PYTHONPATH=build/release/python python examples/controller_loop.py [--duration 2]
"""
import argparse
import math
import time

import numpy as np

import dynbal
from dynbal.standing import standing_configuration


def main(duration):
    model = dynbal.Model.humanoid()
    data = model.data()
    q = standing_configuration(model)  # knees slightly bent, soles on the floor z = 0
    v = np.zeros(model.nv)

    ctrl = dynbal.WholeBodyController(model)
    cone = dynbal.FrictionCone(mu=0.8, faces=8)
    for sole in ("left_sole", "right_sole"):
        ctrl.add_contact(sole, dynbal.SurfaceContact(vertices=model.contact_site(sole).vertices, cone=cone))
    wall = np.array([[1.0, 0, 0], [0, 0, 1], [0, -1, 0]])  # its z axis, the wall's normal, is +y
    ctrl.add_contact("right_hand_contact", dynbal.PointContact(cone=dynbal.FrictionCone(mu=0.5, faces=8)),
                     surface_rotation=wall)
    center = dynbal.compute_center_of_mass(model, data, q)
    ctrl.set_tasks([
        dynbal.TorqueLimits(),
        dynbal.ContactStability(),
        dynbal.ComTask(target=center, kp=100.0, kd=20.0),
        dynbal.OrientationTask("pelvis", target=np.eye(3), kp=100.0, kd=20.0),
        dynbal.PostureTask(target=q, kp=50.0, kd=14.0),
    ])
    com = ctrl.task("com")  # the controller's own task: its targets change in place

    dt, w, amplitude = 1e-3, 2 * math.pi * 0.5, 0.03
    ticks, calls, violation = [], [], 0.0
    for k in range(int(round(duration / dt))):
        t = k * dt
        # a sinusoid about center + amplitude (to the left) that starts at rest at center
        com.target = center + [0.0, amplitude * (1.0 - math.cos(w * t)), 0.0]
        com.velocity = [0.0, amplitude * w * math.sin(w * t), 0.0]
        com.acceleration = [0.0, amplitude * w * w * math.cos(w * t), 0.0]
        start = time.perf_counter()
        out = ctrl.compute(q, v)
        calls.append(time.perf_counter() - start)
        ticks.append(out.solve_time)
        Z, E = ctrl.stance.composite_matrix()  # world-frame DBM rows of the contacts as placed
        violation = max(violation, -float(np.min(Z @ out.wrenches)), float(np.max(np.abs(E @ out.wrenches), initial=0)))
        v = v + dt * out.qdd  # semi-implicit Euler
        q = dynbal.integrate(model, q, dt * v)

    ms = 1e3 * np.array(ticks)
    print(f"{len(ticks)} ticks: median {np.median(ms):.3f} ms, p99 {np.percentile(ms, 99):.3f} ms,"
          f" max {ms.max():.3f} ms"
          f" (compute() from Python: median {1e3 * np.median(calls):.3f} ms)")
    print(f"largest DBM violation {max(violation, 0.0):.3g} N; wall force at the end "
          f"{np.linalg.norm(out.wrenches[-3:]):.1f} N; levels: "
          + ", ".join(f"{level.name} {level.residual:.2g}" for level in out.levels))
    return violation


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--duration", type=float, default=2.0, help="seconds simulated (default 2)")
    main(parser.parse_args().duration)
