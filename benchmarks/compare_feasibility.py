#!/usr/bin/env python3
"""Motion feasibility: dynbal's margin LP against the double-description route, same run.

The double-description route (as in the paper's comparison, ~4.5 ms there) recomputes the
gravito-inertial wrench cone of the stance for the current CoM with pycddlib: the Minkowski sum of
the contacts' wrench cones expressed at the CoM is the cone spanned by all their generators
(dynbal.wrench_generators, moved to the world frame and to moments about the CoM); cdd turns
those generators into inequalities, and the demanded wrench [m (a - g); dL/dt] is tested against
them. dynbal solves its margin LP on a preallocated MotionChecker and through the one-shot
dynbal.check_motion. Verdicts must agree.

The checker is timed on two demand sequences around each row's acceleration: per tick (the CoM
acceleration drifts by up to 0.01 m/s^2 and the CoM by up to 1 mm from one call to the next, as
between control ticks; the checker keeps its last active set), and random (every call an
unrelated demand: acceleration +-1 m/s^2 per axis, CoM +-3 cm, angular momentum rate +-2 N m).
The double-description route does not depend on the demand's history; the ratio is taken per
tick, the use the checker is made for, and the random column shows the worst case.

Times are medians of per-call times through Python (dynbal's include the pybind11 call, about
1-3 us; benchmarks/bench_feasibility.cpp has the C++-only numbers).

    PYTHONPATH=build/dev/python python benchmarks/compare_feasibility.py [--repeats 15]
"""
import argparse
import math
import statistics
import sys
import timeit

import cdd
import numpy as np

import dynbal
from dynbal import feet


def rot_y(angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def two_feet():
    st = dynbal.Stance()
    foot = dynbal.SurfaceContact(vertices=feet.rectangle(0.22, 0.10), cone=dynbal.FrictionCone(mu=0.5, faces=4))
    placed = []
    for name, y in (("left_foot", 0.1), ("right_foot", -0.1)):
        st.add(foot, rotation=np.eye(3), position=[0, y, 0], name=name)
        placed.append((foot, np.eye(3), np.array([0, y, 0.0])))
    return st, placed, np.array([0, 0, 0.9])


def sloped_feet():
    """Both feet on a 45-degree slope (mu 0.8): a non-coplanar-normal double stance for cdd."""
    st = dynbal.Stance()
    foot = dynbal.SurfaceContact(vertices=feet.rectangle(0.22, 0.10), cone=dynbal.FrictionCone(mu=0.8, faces=4))
    placed = []
    for name, y, angle in (("left_foot", 0.1, -math.pi / 4), ("right_foot", -0.1, -math.pi / 6)):
        R = rot_y(angle)
        st.add(foot, rotation=R, position=[0, y, 0], name=name)
        placed.append((foot, R, np.array([0, y, 0.0])))
    return st, placed, np.array([0.0, 0, 0.9])


def feet_and_hands():
    """The slope-and-ledge stance of tests/python/test_feasibility.py (section 5.2)."""
    st = dynbal.Stance()
    foot = dynbal.SurfaceContact(vertices=feet.rectangle(0.22, 0.10), cone=dynbal.FrictionCone(mu=0.8, faces=4))
    R = rot_y(-math.pi / 4)
    placed = []
    for name, y in (("left_foot", 0.1), ("right_foot", -0.1)):
        st.add(foot, rotation=R, position=[0, y, 0], name=name)
        placed.append((foot, R, np.array([0, y, 0.0])))
    for name, y, mu in (("left_hand", 0.3, 1.0), ("right_hand", -0.3, 0.2)):
        hand = dynbal.PointContact(cone=dynbal.FrictionCone(mu=mu, faces=4))
        st.add(hand, rotation=np.eye(3), position=[0.45, y, 0.9], name=name)
        placed.append((hand, np.eye(3), np.array([0.45, y, 0.9])))
    return st, placed, np.array([0.15, 0, 0.75])


def skew(v):
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def dd_feasible(placed, com, wrench):
    """Gravito-inertial wrench cone by double description, then the membership test."""
    gens = []
    for contact, R, p in placed:
        Gk = dynbal.wrench_generators(contact)  # [u; r x u] about the contact's reference, contact frame
        ref = p + R @ contact.reference
        F = R @ Gk[:3]
        M = R @ Gk[3:] + skew(ref - com) @ F
        gens.append(np.vstack([F, M]))
    G = np.hstack(gens)
    mat = cdd.matrix_from_array([[0.0, *g] for g in G.T], rep_type=cdd.RepType.GENERATOR)
    H = cdd.copy_inequalities(cdd.polyhedron_from_matrix(mat))
    A = np.array(H.array)[:, 1:]
    lin = sorted(H.lin_set)
    values = A @ wrench
    scale = 1e-9 * max(1.0, np.linalg.norm(wrench))
    ineq = np.ones(len(A), bool)
    ineq[lin] = False
    return bool(np.all(values[ineq] >= -scale) and np.all(np.abs(values[lin]) <= scale)), len(A)


def median_seconds(fn, repeats):
    timer = timeit.Timer(fn)
    number, _ = timer.autorange()
    number = max(1, number // 10)
    return statistics.median(t / number for t in timer.repeat(repeats, number))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=15)
    args = ap.parse_args(argv)
    mass, g = 70.0, np.array([0, 0, -9.81])
    print("| stance | accel (m/s^2) | verdict | cone rows (cdd) | checker per tick µs | checker random µs "
          "| check_motion µs | cdd DD µs | DD / checker per tick | DD / checker random |")
    print("|---|---:|:-:|---:|---:|---:|---:|---:|---:|---:|")
    rng = np.random.default_rng(3)
    worst = worst_random = math.inf
    for label, build in (("2 feet (flat)", two_feet), ("2 feet (30/45 deg slopes)", sloped_feet),
                         ("2 feet + 2 hands", feet_and_hands)):
        st, placed, com = build()
        checker = dynbal.MotionChecker(st)
        for ax in (0.0, 0.5, 3.0):
            acc = np.array([ax, 0, 0])
            wrench = np.concatenate([mass * (acc - g), np.zeros(3)])
            ours = checker.check(mass=mass, com=com, com_acc=acc).feasible
            theirs, rows = dd_feasible(placed, com, wrench)
            if ours != theirs:
                print(f"warning: verdicts differ ({label}, a={ax}): dynbal {ours}, cdd {theirs}", file=sys.stderr)
            # Per tick: a random walk of small steps; random: unrelated demands. Cycled in order.
            steps = 256
            drift_acc = acc + np.cumsum(rng.uniform(-0.01, 0.01, size=(steps, 3)), axis=0)
            drift_com = com + np.cumsum(rng.uniform(-1e-3, 1e-3, size=(steps, 3)), axis=0)
            rand_acc = acc + rng.uniform(-1.0, 1.0, size=(steps, 3))
            rand_com = com + rng.uniform(-0.03, 0.03, size=(steps, 3))
            rand_ang = rng.uniform(-2.0, 2.0, size=(steps, 3))
            zero = np.zeros(3)
            tick = [0]

            def per_tick():
                k = tick[0] = (tick[0] + 1) % steps
                return checker.check(mass=mass, com=drift_com[k], com_acc=drift_acc[k], angmom_rate=zero)

            def random_demand():
                k = tick[0] = (tick[0] + 1) % steps
                return checker.check(mass=mass, com=rand_com[k], com_acc=rand_acc[k], angmom_rate=rand_ang[k])

            t_checker = median_seconds(per_tick, args.repeats)
            t_random = median_seconds(random_demand, args.repeats)
            t_once = median_seconds(lambda: dynbal.check_motion(st, mass=mass, com=com, com_acc=acc,
                                                                angmom_rate=[0, 0, 0]), args.repeats)
            t_dd = median_seconds(lambda: dd_feasible(placed, com, wrench), max(3, args.repeats // 3))
            worst = min(worst, t_dd / t_checker)
            worst_random = min(worst_random, t_dd / t_random)
            print(f"| {label} | {ax:g} | {'feasible' if ours else 'infeasible'} | {rows} | {1e6 * t_checker:.1f} "
                  f"| {1e6 * t_random:.1f} | {1e6 * t_once:.1f} | {1e6 * t_dd:.0f} | {t_dd / t_checker:.0f}x "
                  f"| {t_dd / t_random:.0f}x |", flush=True)
    print(f"\nsmallest DD / checker ratio: {worst:.0f}x per tick, {worst_random:.0f}x on random demands")
    return 0


if __name__ == "__main__":
    sys.exit(main())
