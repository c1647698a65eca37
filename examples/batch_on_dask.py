"""check_motion_batch on a Dask cluster: N CoM demands split into chunks, one task per chunk.

dynbal's objects (Stance, Contact, FrictionCone, BalanceMatrix) do not pickle, so a task receives
the stance as plain data (STANCE below: lists and floats) and builds it itself, then calls
check_motion_batch on its chunk with one C++ thread (a Dask worker thread is one core). The
gathered results are compared with one local check_motion_batch call over all N demands: with cold
starts (the default) every entry is bit for bit a fresh MotionChecker's check, so they must be equal
exactly. Prints the per-task cost: a few tasks run one at a time give the overhead (submission,
scheduling, argument and result transfer: the round trip minus the time spent in the task), then all
tasks run together for the throughput.

    PYTHONPATH=build/release/python python examples/batch_on_dask.py [--n 100000] [--chunk 5000]
        [--workers 2] [--scheduler tcp://HOST:8786]

Without --scheduler it starts a LocalCluster of --workers processes with one thread each. With
--scheduler every worker needs numpy and the same dynbal (same build, for bit-equal results)
importable; the task function itself is shipped by cloudpickle.
"""
import argparse
import math
import statistics
import sys
import time

import numpy as np

import dynbal

# The slope-and-ledge stance of section 5.2 (tests/python/test_feasibility.py): both feet on a
# 45-degree slope, two hands on a ledge; the slowest of benchmarks/compare_batch.py's stances.
_c, _s = math.cos(-math.pi / 4), math.sin(-math.pi / 4)
_SLOPE = [[_c, 0.0, _s], [0.0, 1.0, 0.0], [-_s, 0.0, _c]]
_EYE = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
_SOLE = [[0.11, 0.05], [-0.11, 0.05], [-0.11, -0.05], [0.11, -0.05]]  # feet.rectangle(0.22, 0.10)
STANCE = [
    {"name": "left_foot", "kind": "surface", "vertices": _SOLE, "mu": 0.8, "faces": 4,
     "rotation": _SLOPE, "position": [0.0, 0.1, 0.0]},
    {"name": "right_foot", "kind": "surface", "vertices": _SOLE, "mu": 0.8, "faces": 4,
     "rotation": _SLOPE, "position": [0.0, -0.1, 0.0]},
    {"name": "left_hand", "kind": "point", "mu": 1.0, "faces": 4, "rotation": _EYE, "position": [0.45, 0.3, 0.9]},
    {"name": "right_hand", "kind": "point", "mu": 0.2, "faces": 4, "rotation": _EYE, "position": [0.45, -0.3, 0.9]},
]
MASS = 60.0


def build_stance(spec):
    """A Stance from plain data: a list of {name, kind ('surface' | 'line' | 'point'), vertices
    (surface: (n, 2); line: (2, 3) points), mu, faces, rotation, position}."""
    st = dynbal.Stance()
    for c in spec:
        cone = dynbal.FrictionCone(mu=c["mu"], faces=c["faces"])
        if c["kind"] == "surface":
            contact = dynbal.SurfaceContact(vertices=c["vertices"], cone=cone)
        elif c["kind"] == "line":
            contact = dynbal.LineContact(points=c["vertices"], cone=cone)
        elif c["kind"] == "point":
            contact = dynbal.PointContact(cone=cone)
        else:
            raise ValueError(f"contact kind must be 'surface', 'line' or 'point', got {c['kind']!r}")
        st.add(contact, rotation=c["rotation"], position=c["position"], name=c["name"])
    return st


def check_chunk(spec, mass, coms, com_accs, angmom_rates, threads=1):
    """One task: build the stance, check the chunk; plain numpy arrays back, and the time spent."""
    start = time.perf_counter()
    st = build_stance(spec)
    built = time.perf_counter()
    b = dynbal.check_motion_batch(st, mass, coms, com_accs, angmom_rates, threads=threads)
    out = {"feasible": b.feasible, "margin": b.margin, "wrenches": b.wrenches, "status": np.array(b.status)}
    done = time.perf_counter()
    out["build_s"], out["check_s"] = built - start, done - built
    return out


def random_demands(rng, n):
    """CoM positions around the stance, accelerations and angular momentum rates: most of them feasible."""
    coms = np.column_stack([rng.uniform(-0.05, 0.35, n), rng.uniform(-0.2, 0.2, n), rng.uniform(0.6, 0.9, n)])
    return coms, rng.normal(scale=2.0, size=(n, 3)), rng.normal(scale=5.0, size=(n, 3))


def run(client, n=100000, chunk=5000, probes=5, seed=0, spec=STANCE, mass=MASS, timeout=None):
    """Checks n random demands on the cluster of `client` and locally; returns the gathered arrays,
    the local batch and the timings (seconds). `timeout` (seconds) bounds each wait for results."""
    from distributed import wait

    if n < 1 or chunk < 1:
        raise ValueError(f"n and chunk must be positive, got n={n}, chunk={chunk}")
    rng = np.random.default_rng(seed)
    coms, accs, ldots = random_demands(rng, n)
    bounds = list(range(0, n, chunk)) + [n]
    pieces = [(coms[a:b], accs[a:b], ldots[a:b]) for a, b in zip(bounds[:-1], bounds[1:])]
    slots = sum(client.nthreads().values())

    # Overhead: whole chunks, one task at a time (pure=False: no result reuse between equal tasks).
    client.submit(check_chunk, spec, mass, *pieces[0], pure=False).result(timeout)  # warm up imports
    overheads, builds, checks = [], [], []
    for i in range(probes):
        start = time.perf_counter()
        r = client.submit(check_chunk, spec, mass, *pieces[i % len(pieces)], pure=False).result(timeout)
        overheads.append(time.perf_counter() - start - r["build_s"] - r["check_s"])
        builds.append(r["build_s"])
        checks.append(r["check_s"])
    tiny = []  # the fixed part: a task of one demand
    for _ in range(probes):
        start = time.perf_counter()
        r = client.submit(check_chunk, spec, mass, *(a[:1] for a in pieces[0]), pure=False).result(timeout)
        tiny.append(time.perf_counter() - start - r["build_s"] - r["check_s"])

    # Throughput: every task at once.
    start = time.perf_counter()
    futures = [client.submit(check_chunk, spec, mass, *p, pure=False) for p in pieces]
    submitted = time.perf_counter()
    wait(futures, timeout)
    results = client.gather(futures)
    wall = time.perf_counter() - start

    gathered = {key: np.concatenate([r[key] for r in results]) for key in ("feasible", "margin", "wrenches", "status")}
    local_start = time.perf_counter()
    local = dynbal.check_motion_batch(build_stance(spec), mass, coms, accs, ldots)  # all local cores
    local_s = time.perf_counter() - local_start
    equal = (np.array_equal(gathered["feasible"], local.feasible) and np.array_equal(gathered["margin"], local.margin)
             and np.array_equal(gathered["wrenches"], local.wrenches)
             and gathered["status"].tolist() == list(local.status))
    task_bytes = sum(a.nbytes for a in pieces[0])
    result_bytes = sum(results[0][k].nbytes for k in ("feasible", "margin", "wrenches", "status"))
    return {
        "n": n, "tasks": len(pieces), "chunk": chunk, "slots": slots, "probes": probes, "coms": coms, "com_accs": accs,
        "angmom_rates": ldots, "gathered": gathered, "local": local, "equal": equal,
        "overhead_s": statistics.median(overheads), "tiny_overhead_s": statistics.median(tiny),
        "build_s": statistics.median(builds), "check_s": statistics.median(checks),
        "busy_s": sum(r["build_s"] + r["check_s"] for r in results),
        "submit_s": submitted - start, "wall_s": wall, "local_s": local_s,
        "task_bytes": task_bytes, "result_bytes": result_bytes,
    }


def report(r):
    ms = 1e3
    print(f"{r['n']} demands in {r['tasks']} tasks of {r['chunk']} on {r['slots']} worker threads")
    print(f"per task, one at a time (median of {r['probes']}): {r['build_s'] * ms:.2f} ms rebuilding the stance, "
          f"{r['check_s'] * ms:.1f} ms in check_motion_batch; overhead {r['overhead_s'] * ms:.1f} ms "
          f"(submission, scheduling, {r['task_bytes'] / 1e3:.0f} kB of demands out and "
          f"{r['result_bytes'] / 1e3:.0f} kB of results back; "
          f"{r['tiny_overhead_s'] * ms:.1f} ms for a task of one demand)")
    print(f"all tasks at once: submitted in {r['submit_s'] * ms:.1f} ms, done in {r['wall_s']:.3f} s: "
          f"{r['n'] / r['wall_s']:,.0f} demands/s; worker threads busy "
          f"{100 * r['busy_s'] / (r['wall_s'] * r['slots']):.0f}% of the time")
    print(f"one local check_motion_batch (all cores): {r['local_s']:.3f} s: {r['n'] / r['local_s']:,.0f} demands/s")
    print(f"feasible: {100 * np.mean(r['local'].feasible):.0f}%; "
          f"cluster results equal to the local batch: {r['equal']}")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=100000, help="number of CoM demands")
    parser.add_argument("--chunk", type=int, default=5000, help="demands per task")
    parser.add_argument("--probes", type=int, default=5, help="one-at-a-time tasks timed for the overhead")
    parser.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes (without --scheduler)")
    parser.add_argument("--scheduler", help="address of a running Dask scheduler, e.g. tcp://10.0.0.1:8786")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        sys.exit("this example needs Dask: pip install 'dask[distributed]==2026.11.0'")
    if args.scheduler:
        with Client(args.scheduler) as client:
            r = run(client, args.n, args.chunk, args.probes, args.seed)
    else:
        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True, dashboard_address=None)
        with cluster, Client(cluster) as client:
            r = run(client, args.n, args.chunk, args.probes, args.seed)
    report(r)
    return 0 if r["equal"] else 1


if __name__ == "__main__":
    sys.exit(main())
