#!/usr/bin/env python3
"""Batch calls for planners: throughput of dynbal.check_motion_batch and dynbal.balance_matrices
against a Python loop of the single calls and against pycddlib's route, same run.

Feasibility: N random demands (CoM +-5 cm around the stance's, acceleration +-1 m/s^2 per axis,
angular momentum rate +-2 N m) on each stance of benchmarks/compare_feasibility.py, answered by
check_motion_batch (1 worker and all cores, every demand cold; and all cores warm-started along
each worker's chunk), by a Python loop over one MotionChecker (warm starts from the previous
demand) and by the double-description route (the gravito-inertial
wrench cone of the stance at each demand's CoM by pycddlib, then the membership test; run on the
first demands only, it takes milliseconds each). Verdicts must agree with the batch's.

DBMs: random surface contacts (4-8 corners, 4-8 faces), by balance_matrices (1 worker and all
cores), by a Python loop of balance_matrix and by pycddlib's H-representation of each contact's
generators (the paper's route). Row counts must agree.

Throughput is demands (contacts) per second, the best of --repeats runs.

    PYTHONPATH=build/release/python python benchmarks/compare_batch.py [--demands 20000] [--repeats 3]
"""
import argparse
import os
import sys
import time

import cdd
import numpy as np
from compare_feasibility import dd_feasible, feet_and_hands, sloped_feet, two_feet

import dynbal


def best_seconds(fn, repeats):
    best = np.inf
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - start)
    return best


def random_surfaces(rng, count):
    out = []
    while len(out) < count:
        pts = rng.uniform([-0.12, -0.06], [0.12, 0.06], size=(int(rng.integers(4, 9)), 2))
        try:
            out.append(dynbal.SurfaceContact(pts, dynbal.FrictionCone(float(rng.uniform(0.3, 1.0)),
                                                                      int(rng.integers(4, 9)))))
        except ValueError:  # collinear draw
            pass
    return out


def cdd_rows(contact):
    G = dynbal.wrench_generators(contact)
    mat = cdd.matrix_from_array([[0.0, *g] for g in G.T], rep_type=cdd.RepType.GENERATOR)
    H = cdd.copy_inequalities(cdd.polyhedron_from_matrix(mat))
    return len(H.array) - len(H.lin_set)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--demands", type=int, default=20000)
    ap.add_argument("--contacts", type=int, default=400)
    ap.add_argument("--cdd", type=int, default=200, help="demands (contacts) timed on the pycddlib route")
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args(argv)
    rng = np.random.default_rng(7)
    mass, g = 70.0, np.array([0, 0, -9.81])
    cores = os.cpu_count()
    print(f"{cores} cores; throughput in demands per second, best of {args.repeats}\n")
    print("| stance | feasible | batch, 1 worker | batch, all cores | warm batch, all cores "
          "| Python loop of MotionChecker.check | cdd GIWC per demand | cold (all) / loop | warm (all) / loop "
          "| cold (all) / cdd |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for label, build in (("2 feet (flat)", two_feet), ("2 feet (30/45 deg slopes)", sloped_feet),
                         ("2 feet + 2 hands", feet_and_hands)):
        st, placed, com = build()
        n = args.demands
        coms = com + rng.uniform(-0.05, 0.05, size=(n, 3))
        accs = rng.uniform(-1.0, 1.0, size=(n, 3))
        ldots = rng.uniform(-2.0, 2.0, size=(n, 3))
        batch = dynbal.check_motion_batch(st, mass, coms, accs, ldots)
        t1 = best_seconds(lambda: dynbal.check_motion_batch(st, mass, coms, accs, ldots, threads=1), args.repeats)
        tall = best_seconds(lambda: dynbal.check_motion_batch(st, mass, coms, accs, ldots, threads=0), args.repeats)
        twarm = best_seconds(lambda: dynbal.check_motion_batch(st, mass, coms, accs, ldots, warm_start=True),
                             args.repeats)
        checker = dynbal.MotionChecker(st)

        def loop():
            for i in range(n):
                checker.check(mass=mass, com=coms[i], com_acc=accs[i], angmom_rate=ldots[i])

        tloop = best_seconds(loop, args.repeats)
        k = min(args.cdd, n)
        start = time.perf_counter()
        verdicts = [dd_feasible(placed, coms[i], np.concatenate([mass * (accs[i] - g), ldots[i]]))[0] for i in range(k)]
        tcdd = (time.perf_counter() - start) / k
        disagree = int(np.sum(np.array(verdicts) != batch.feasible[:k]))
        if disagree:
            print(f"warning: {label}: {disagree} of {k} verdicts differ from cdd's", file=sys.stderr)
        rate = [n / t1, n / tall, n / twarm, n / tloop, 1 / tcdd]
        print(f"| {label} | {batch.feasible.mean():.0%} | {rate[0]:,.0f} | {rate[1]:,.0f} | {rate[2]:,.0f} "
              f"| {rate[3]:,.0f} | {rate[4]:,.0f} | {rate[1] / rate[3]:.1f}x | {rate[2] / rate[3]:.1f}x "
              f"| {rate[1] / rate[4]:,.0f}x |", flush=True)

    contacts = random_surfaces(rng, args.contacts)
    dbms = dynbal.balance_matrices(contacts)
    t1 = best_seconds(lambda: dynbal.balance_matrices(contacts, threads=1), args.repeats)
    tall = best_seconds(lambda: dynbal.balance_matrices(contacts, threads=0), args.repeats)
    tloop = best_seconds(lambda: [dynbal.balance_matrix(c) for c in contacts], args.repeats)
    k = min(args.cdd, len(contacts))
    start = time.perf_counter()
    rows = [cdd_rows(c) for c in contacts[:k]]
    tcdd = (time.perf_counter() - start) / k
    if rows != [b.Z.shape[0] for b in dbms[:k]]:
        print("warning: DBM row counts differ from cdd's", file=sys.stderr)
    n = len(contacts)
    rate = [n / t1, n / tall, n / tloop, 1 / tcdd]
    print("\n| DBMs of random surface contacts | balance_matrices, 1 worker | all cores | loop of balance_matrix "
          "| cdd H-representation | all / loop | all / cdd |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    print(f"| {n} contacts | {rate[0]:,.0f} | {rate[1]:,.0f} | {rate[2]:,.0f} | {rate[3]:,.0f} "
          f"| {rate[1] / rate[2]:.1f}x | {rate[1] / rate[3]:.1f}x |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
