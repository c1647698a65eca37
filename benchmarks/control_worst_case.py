"""The controller's worst case, not just its median: C++ tick times over a long randomised run.

    PYTHONPATH=build/release/python .venv/bin/python benchmarks/control_worst_case.py [--ticks 100000]

The humanoid of the controller benchmark (2 soles, m = 8, 2 point hands, six levels) is ticked
along a random walk of states near standing (every joint an Ornstein-Uhlenbeck process of
0.1 rad spread, velocities of 0.5 rad/s spread), with events that a real run meets:
- a hand contact removed and put back every 500 ticks (the contact set and the problem's shape
  change, so warm starts and workspaces are rebuilt at those ticks);
- every 1000 ticks, 100 ticks of a CoM acceleration of 30 m/s^2 sideways, far beyond what the
  torque limits and the contacts allow (the CoM level saturates);
- a new random posture target every 250 ticks.
Each tick's time is ControlOutput.solve_time (the C++ tick: dynamics, contacts, levels, solve),
so Python's own overhead is not in it. Writes a histogram (log counts) and a JSON summary
(median, p99, p99.9, max, ticks over the 5 ms budget of 200 Hz control) to --out.
"""

import argparse
import json
import pathlib
import time

import numpy as np

import dynbal
from dynbal.standing import HANDS, standing_configuration, standing_controller

BUDGET = 5e-3  # 200 Hz control


def run(ticks, seed=17, progress=True):
    model = dynbal.Model.humanoid()
    q0 = standing_configuration(model)
    ctrl = standing_controller(model, q0)
    rng = np.random.default_rng(seed)
    joints = np.arange(7, model.nq)
    lower, upper = model.lower_position_limit[joints], model.upper_position_limit[joints]
    offset = np.zeros(joints.size)
    hand_cone = dynbal.FrictionCone(mu=0.8, faces=8)
    com, posture = ctrl.task("com"), ctrl.task("posture")
    com_target = np.array(com.target)
    seconds = np.zeros(ticks)
    saturated = np.zeros(ticks, dtype=bool)
    unstable = 0
    started = time.perf_counter()
    for k in range(ticks):
        offset += -0.01 * offset + 0.1 * np.sqrt(2 * 0.01) * rng.standard_normal(joints.size)
        q = q0.copy()
        q[joints] = np.clip(q0[joints] + offset, lower, upper)
        v = np.zeros(model.nv)
        v[6:] = 0.5 * rng.standard_normal(model.nv - 6)
        if k % 500 == 0 and k > 0:
            if ctrl.has_contact(HANDS[1]):
                ctrl.remove_contact(HANDS[1])
            else:
                ctrl.add_contact(HANDS[1], dynbal.PointContact(cone=hand_cone), surface_rotation=np.eye(3))
        if k % 250 == 0:
            target = q0.copy()
            target[joints] = np.clip(q0[joints] + 0.2 * rng.uniform(-1, 1, joints.size), lower, upper)
            posture.target = target
        saturated[k] = k % 1000 < 100 and k >= 1000
        com.target = com_target
        com.acceleration = np.array([0.0, 30.0, 0.0]) if saturated[k] else np.zeros(3)
        out = ctrl.compute(q, v)
        seconds[k] = out.solve_time
        unstable += not out.levels[1].satisfied
        if progress and (k + 1) % max(1, ticks // 20) == 0:
            print(f"  {k + 1}/{ticks} ticks, {time.perf_counter() - started:.0f} s", flush=True)
    return seconds, saturated, unstable


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--ticks", type=int, default=100_000)
    parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path("results/control_worst_case"))
    args = parser.parse_args()
    if args.ticks < 1000:
        parser.error(f"--ticks must be >= 1000 (the events need room), got {args.ticks}")
    args.out.mkdir(parents=True, exist_ok=True)
    seconds, saturated, unstable = run(args.ticks)
    us = 1e6 * seconds
    summary = {
        "ticks": int(args.ticks),
        "median_us": float(np.median(us)),
        "p99_us": float(np.percentile(us, 99)),
        "p999_us": float(np.percentile(us, 99.9)),
        "max_us": float(us.max()),
        "max_saturated_us": float(us[saturated].max()) if saturated.any() else None,
        "over_budget_ticks": int((seconds > BUDGET).sum()),
        "budget_us": BUDGET * 1e6,
        "unstable_ticks": int(unstable),
    }
    (args.out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 3.6))
    bins = np.logspace(np.log10(max(us.min(), 1.0)), np.log10(max(us.max(), BUDGET * 1e6) * 1.05), 80)
    ax.hist(us[~saturated], bins=bins, log=True, label="ticks", color="tab:blue", alpha=0.8)
    ax.hist(us[saturated], bins=bins, log=True, label="saturating CoM target", color="tab:orange", alpha=0.8)
    ax.axvline(BUDGET * 1e6, color="k", ls="--", lw=1)
    ax.text(BUDGET * 1e6, ax.get_ylim()[1] * 0.5, " 5 ms (200 Hz)", fontsize=8)
    ax.set_xscale("log")
    ax.set_xlabel("C++ tick time (µs)")
    ax.set_ylabel("ticks")
    ax.set_title(f"{args.ticks} ticks: median {summary['median_us']:.0f} µs, p99 {summary['p99_us']:.0f} µs, "
                 f"max {summary['max_us']:.0f} µs", fontsize=9)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out / "histogram.png", dpi=110)
    print(json.dumps(summary, indent=2))


if __name__ == "__main__":
    main()
