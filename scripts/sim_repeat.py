"""Is a closed loop repeatable? Runs one and saves its log, or compares two saved logs bit for bit.

    PYTHONPATH=build/release/python .venv/bin/python scripts/sim_repeat.py run ramp [STEPS] OUT.npz
    PYTHONPATH=build/release/python .venv/bin/python scripts/sim_repeat.py run standing OUT.npz
    .venv/bin/python scripts/sim_repeat.py compare A.npz B.npz

`run ramp` is `dynbal scenario ramp` (all steps, or the first STEPS) without its figures; the log holds time,
qpos, qvel, tau, the planned postures and the library identity (dynbal.sim.loop.library_identity: two logs
are comparable only when it is the same). `compare` prints, per array, the first row where the logs differ.
"""

import sys
import time

import numpy as np

from dynbal.sim import loop as simloop


def run_standing():
    loop = simloop.standing_loop()
    mo = simloop.Motions(loop)
    mo.hold(0.1)
    right = loop.site_placement("right_sole")
    c = np.array(loop.com.target)
    mo.move_com(np.array([right[0, 3], right[1, 3], c[2]]), 0.5)
    return loop.recorder.arrays(), {}


def run_ramp(steps):
    from dynbal.sim import scenario

    scn = scenario.Scenario("ramp")
    scn.run(max_steps=steps)
    print("error:", scn.error or "none")
    return scn.loop.recorder.arrays(), {"plan_q": np.array([np.asarray(s.q) for s in scn.plan.steps])}


def compare(a_path, b_path):
    a, b = np.load(a_path), np.load(b_path)
    same = True
    for k in a.files:
        x, y = a[k], b[k]
        if k == "library":
            print(f"library: {'same' if np.array_equal(x, y) else 'DIFFERENT builds'}")
            same &= bool(np.array_equal(x, y))
            continue
        n = min(len(x), len(y))
        note = "" if x.shape == y.shape else f" (shapes {x.shape} and {y.shape}; the first {n} rows compared)"
        x, y = x[:n], y[:n]
        diff = (x != y) & ~(np.isnan(x) & np.isnan(y)) if x.dtype.kind == "f" else x != y
        rows = np.flatnonzero(diff.reshape(n, -1).any(axis=1)) if n else []
        if len(rows):
            i = rows[0]
            print(f"{k}: first different row {i} of {n} (|diff| there {np.nanmax(np.abs(x[i] - y[i])):.3e}){note}")
        else:
            print(f"{k}: bit-identical, {n} rows{note}")
        same &= not len(rows) and not note
    return 0 if same else 1


def main(argv):
    if len(argv) >= 3 and argv[0] == "compare":
        return compare(argv[1], argv[2])
    if len(argv) >= 3 and argv[0] == "run" and argv[1] in ("ramp", "standing"):
        start = time.time()
        if argv[1] == "ramp":
            steps = int(argv[2]) if len(argv) > 3 else None
            a, extra = run_ramp(steps)
        else:
            a, extra = run_standing()
        ident = getattr(simloop, "library_identity", dict)()  # an older dynbal has none
        log = {k: a[k] for k in ("time", "qpos", "qvel", "tau")}
        log["library"] = np.array([f"{k} {v}" for k, v in sorted(ident.items())])
        np.savez(argv[-1], **log, **extra)
        print(f"{argv[1]}: {len(a['time'])} ticks, {time.time() - start:.1f} s; library {ident}")
        return 0
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
