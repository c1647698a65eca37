"""The ablation of issue 15: the section 5 scenarios in MuJoCo with the controller's stability level replaced.

Each scenario runs the first planned steps once per variant of dynbal.sim.scenario.STABILITY (the same plan,
the same MuJoCo scene and friction; only the controller's contacts, and the CoM shift before each step, change):

- dbm         the plan's DBMs: 4-faced type-A pyramids inscribed in the friction cones (what `dynbal scenario` runs)
- dbm8        DBMs of 8-faced inscribed pyramids
- dbm4-outer  DBMs of 4-faced pyramids circumscribed about the cones (wider than friction allows)
- zmp         friction ignored (mu = 10): unilateral contacts with the CoP inside the soles, the flat-ground
              ZMP / support-polygon check

and draws, per scenario, each sole's slide (its tangential displacement since its stance began, measured in
MuJoCo) against time, with where the run stopped and why; and writes the numbers as JSON.

    PYTHONPATH=build/release/python python benchmarks/scenario_ablation.py [--slope-steps 5] [--ramp-steps 3]
        [--variants dbm,dbm8,dbm4-outer,zmp] [--scenarios slope,ramp] [-o docs/scenario_ablation.png]
        [--json docs/scenario_ablation.json]

One core, sequential runs (the machine is shared); some 1-2 minutes of wall time with the defaults.
"""

import argparse
import json
import time

import numpy as np

from dynbal.sim import scenario

COLORS = {"dbm": "tab:green", "dbm8": "tab:blue", "dbm4-outer": "tab:orange", "zmp": "tab:red"}


def sole_slide_series(log):
    """(T,) per sole: the tangential displacement (m) of the sole since its current stance began (NaN off
    contact)."""
    names = list(log["contact_names"])
    out = {}
    for sole in ("left_sole", "right_sole"):
        k = names.index(sole)
        act = log["active"][:, k]
        pos, nrm = log[f"site_pos/{sole}"], log[f"site_normal/{sole}"]
        series = np.full(len(act), np.nan)
        edges = np.flatnonzero(np.diff(np.r_[0, act.astype(int), 0]))
        for s, e in zip(edges[::2], edges[1::2]):
            d = pos[s:e] - pos[s]
            n = nrm[s]
            series[s:e] = np.linalg.norm(d - np.outer(d @ n, n), axis=1)
        out[sole] = series
    return out


def run_one(name, stability, steps):
    start = time.perf_counter()
    scn = scenario.Scenario(name, stability=stability)
    scn.run(max_steps=steps)
    summary = scn.summary(requested_steps=steps)
    log = scn.loop.recorder.arrays()
    sole_stances = [s for s in summary["slides"] if s["site"].endswith("sole")]
    hand_stances = [s for s in summary["slides"] if s["site"].endswith("hand_contact")]
    result = {
        "scenario": name,
        "stability": stability,
        "description": summary["stability_description"],
        "steps_requested": steps,
        "steps_run": summary["steps_run"],
        "ok": not summary["error"],
        "error": summary["error"],
        "simulated_time_s": summary["simulated_time_s"],
        "fell_at_s": summary["fell_at_s"],
        "max_sole_slide_m": summary["max_sole_slide_m"],
        "sole_stance_slides_m": [s["slide_m"] for s in sole_stances],
        "max_hand_slide_m": max((s["slide_m"] for s in hand_stances), default=0.0),
        "min_cop_edge_distance_loaded_m": summary["min_cop_edge_distance_loaded_m"],
        "torque_limit_exceeded_by": summary["torque_limit_exceeded_by"],
        "pelvis_final": summary["pelvis_final"],
        "tick_ms_median": summary["tick_ms"]["median"],
        "wall_s": time.perf_counter() - start,
    }
    return result, log["time"], sole_slide_series(log)


def outcome(r):
    if r["ok"]:
        return f"{r['steps_run']}/{r['steps_requested']} steps"
    err = r["error"]
    if "unstable" in err:
        why = "blew up"
    elif "fell" in err:
        why = "fell"
    elif "did not touch" in err:
        why = "limb missed"
    else:
        why = err.split(":")[-1].strip()[:24]
    return f"{r['steps_run']}/{r['steps_requested']} steps, {why} at {r['simulated_time_s']:.1f} s"


def figure(results, series, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = sorted({r["scenario"] for r in results}, key=["slope", "ramp"].index)
    fig, axes = plt.subplots(len(names), 1, figsize=(8, 3.4 * len(names)), squeeze=False)
    for ax, name in zip(axes[:, 0], names):
        for r in results:
            if r["scenario"] != name:
                continue
            t, slides = series[(name, r["stability"])]
            worst = np.fmax(slides["left_sole"], slides["right_sole"])
            color = COLORS.get(r["stability"], "k")
            ax.semilogy(t, np.maximum(worst, 1e-5), color=color, lw=1.1, label=f"{r['stability']}: {outcome(r)}")
            if r["fell_at_s"] is not None:
                ax.axvline(r["fell_at_s"], color=color, ls=":", lw=0.9)
        ax.axhline(5e-3, color="k", ls="--", lw=0.8)
        ax.text(ax.get_xlim()[0], 5.5e-3, " 5 mm goal", fontsize=7, va="bottom")
        ax.set_ylim(1e-4, 3.0)
        ax.set_xlabel("simulated time (s)")
        ax.set_ylabel("sole slide in its stance (m)")
        ax.set_title(f"{name}: the larger sole slide (MuJoCo) per stability level; dotted: the pelvis fell", fontsize=9)
        ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--slope-steps", type=int, default=5)
    p.add_argument("--ramp-steps", type=int, default=3)
    p.add_argument("--variants", default=",".join(scenario.STABILITY))
    p.add_argument("--scenarios", default="slope,ramp")
    p.add_argument("-o", "--output", default="docs/scenario_ablation.png")
    p.add_argument("--json", default="docs/scenario_ablation.json")
    args = p.parse_args(argv)
    variants = args.variants.split(",")
    for v in variants:
        if v not in scenario.STABILITY:
            raise SystemExit(f"unknown variant {v!r} (choose from {', '.join(scenario.STABILITY)})")
    results, series = [], {}
    for name in args.scenarios.split(","):
        if name not in scenario.SCENARIOS:
            raise SystemExit(f"unknown scenario {name!r}")
        steps = args.slope_steps if name == "slope" else args.ramp_steps
        for v in variants:
            r, t, slides = run_one(name, v, steps)
            results.append(r)
            series[(name, v)] = (t, slides)
            print(
                f"{name:5s} {v:10s} {outcome(r):42s} largest sole slide {1e3 * r['max_sole_slide_m']:9.2f} mm, "
                f"hand {1e3 * r['max_hand_slide_m']:9.2f} mm, fell at {r['fell_at_s']}, wall {r['wall_s']:.1f} s",
                flush=True,
            )
    figure(results, series, args.output)
    with open(args.json, "w") as fh:
        json.dump(results, fh, indent=1)
        fh.write("\n")
    print(f"wrote {args.output} and {args.json}")


if __name__ == "__main__":
    main()
