#!/usr/bin/env python3
"""The whole-body controller's tick against daqp's hierarchical mode on the same levels, same run.

The case is the issue's: the built-in humanoid on both 5-sided soles and two point hands (every
pyramid m-sided, m = 8 by default), six levels (torque limits, contact stability, CoM, one hand
frame task, trunk, posture; dynbal.standing), ticking along a 2 s closed loop at 1 kHz: the CoM
sways sideways by 3 cm at 0.5 Hz and the controller's q̈ is integrated (contacts held).

At every tick, interleaved so that both see the same machine load:
- dynbal: ctrl.compute(q, v), the full tick (dynamics, composite DBM, every level, the solves),
  warm from the previous tick; timed from Python (the call) and by the C++ itself (solve_time);
- daqp: the levels ctrl.hierarchy(q, v) exports (exported and converted untimed), solved by
  daqp.solve in its hierarchical mode (break_points; every row soft, an equality as
  lower = upper, level 0 first). Only that solve is timed, from Python (the call, including
  daqp's workspace setup, which daqp.solve redoes at every call) and by daqp (solve_time,
  without the setup). daqp's answer is checked against the controller's: the gap of each level's
  residual (relative to max(1, residual)) is printed.

    PYTHONPATH=build/release/python python benchmarks/compare_control.py [--faces 8] [--ticks 2000]
"""
import argparse
import sys
import time

import daqp
import numpy as np

import dynbal
from dynbal import standing

BUDGET_MS = 5.0  # one tick of 200 Hz control
BIG = 1e30       # daqp's "no bound"


def residual(level, x):
    c = level.C @ x
    return float(np.sum((level.A @ x - level.b) ** 2) + np.sum(np.maximum(0.0, c - level.upper) ** 2)
                 + np.sum(np.maximum(0.0, level.lower - c) ** 2))


def daqp_problem(levels):
    """A, bupper, blower, sense and break_points of daqp's hierarchical mode for the levels."""
    rows, upper, lower, ends = [], [], [], []
    for level in levels:
        rows += [level.A, level.C]
        upper += [level.b, np.minimum(level.upper, BIG)]
        lower += [level.b, np.maximum(level.lower, -BIG)]
        ends.append(sum(r.shape[0] for r in rows))
    A = np.ascontiguousarray(np.vstack(rows))
    return (A, np.concatenate(upper), np.concatenate(lower), np.zeros(A.shape[0], dtype=np.intc),
            np.array(ends, dtype=np.intc))


def stats(seconds):
    ms = 1e3 * np.asarray(seconds)
    return float(np.median(ms)), float(np.percentile(ms, 99)), float(ms.max())


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--faces", type=int, default=8, help="friction pyramid faces (default 8)")
    parser.add_argument("--ticks", type=int, default=2000, help="ticks at 1 kHz (default 2000)")
    args = parser.parse_args()

    model = dynbal.Model.humanoid()
    data = model.data()
    q = standing.standing_configuration(model)
    v = np.zeros(model.nv)
    ctrl = standing.standing_controller(model, q, faces=args.faces, hands=2)
    center = dynbal.compute_center_of_mass(model, data, q)
    com = ctrl.task("com")
    ctrl.compute(q, v)  # the first tick after setup sizes the workspaces: not counted
    dt = 1e-3
    call, tick, daqp_call, daqp_solve, gaps, failures = [], [], [], [], [], 0
    for k in range(args.ticks):
        com.target, com.velocity, com.acceleration = standing.com_sinusoid(center, k * dt, 0.03, 0.5)
        start = time.perf_counter()
        out = ctrl.compute(q, v)
        call.append(time.perf_counter() - start)
        tick.append(out.solve_time)

        levels = ctrl.hierarchy(q, v)
        A, bu, bl, sense, ends = daqp_problem(levels)
        start = time.perf_counter()
        x, _, flag, info = daqp.solve(None, None, A, bu, bl, sense, break_points=ends)
        daqp_call.append(time.perf_counter() - start)
        daqp_solve.append(info["solve_time"])
        if flag < 0:
            failures += 1
        else:
            gaps.append(max(abs(residual(level, x) - report.residual) / max(1.0, report.residual)
                            for level, report in zip(levels[1:], out.levels)))
        v = v + dt * out.qdd
        q = dynbal.integrate(model, q, dt * v)

    sizes = f"x: {levels[0].A.shape[1]}, rows: " + ", ".join(f"{l.name} {l.A.shape[0]}+{l.C.shape[0]}" for l in levels)
    print(f"## Whole-body controller tick vs daqp's hierarchical mode (m = {args.faces}, {args.ticks} ticks, "
          f"2 soles + 2 point hands, six levels)\n")
    print(f"{sizes}\n")
    print("| | median ms | p99 ms | max ms | median headroom vs 5 ms |")
    print("|---|---:|---:|---:|---:|")
    rows = [("dynbal compute() from Python (full tick)", call), ("dynbal tick, C++ (solve_time)", tick),
            ("daqp.solve from Python (levels only)", daqp_call),
            ("daqp solve_time (levels only, no setup)", daqp_solve)]
    for label, seconds in rows:
        median, p99, worst = stats(seconds)
        print(f"| {label} | {median:.3f} | {p99:.3f} | {worst:.3f} | {BUDGET_MS / median:.0f}x |")
    print(f"\ndaqp / dynbal, medians: {np.median(daqp_call) / np.median(call):.1f}x (both from Python), "
          f"{np.median(daqp_solve) / np.median(tick):.1f}x (each solver's own clock)")
    print(f"daqp vs dynbal level residuals: median gap {np.median(gaps):.2g}, largest {np.max(gaps):.2g} "
          f"(relative to max(1, residual)); daqp failures: {failures}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
