"""dynbal.QPSolver against daqp, quadprog and proxsuite on the same QPs, in the same run.

Problems have the whole-body controller's size (33-60 variables, 6-40 equalities, 40-300
two-sided inequalities, box bounds) and are built like benchmarks/qp_problems.hpp's: strictly
convex, feasible around a random point with about a third of the rows active.

The like-for-like comparison is a sequence of ticks in which H, A, C, g and the bounds all change
slightly from one problem to the next (as between control ticks, and as bench_qp.cpp's
BM_QPColdNewMatrices / BM_QPWarmNewMatrices). At every tick each solver solves that tick's
problem in turn, dynbal cold and warm (two solvers), daqp, quadprog and (every 8th tick)
proxsuite, so that all see the same machine load; each column is the median over the ticks.
The peers redo everything on every call, and so does dynbal on them (the keyword form of
QPSolver.solve: every part new). Two more dynbal rows use the QPProblem form, which names what
changed: "cold" re-solves one fixed problem (changed="none": it keeps its factorisations of the
matrices), and "warm" re-solves a sequence in which only g and the bounds drift by 1e-3 per tick
(changed=["g", "bounds"], written into the problem in place: a hot start, the factorisation of
the previous active set is kept).

Two timings per solver:
  * wall: the Python call (includes argument conversion; for dynbal that is a numpy -> Eigen
    copy of every matrix and a result copy, ~10-30 us);
  * core: the solver's own C/C++ time where it reports one (dynbal: QPResult.solve_time,
    daqp: info["solve_time"] + setup, proxsuite: info.setup_time + solve_time). quadprog reports
    none, so its wall time is used (its Cython wrapper is thin, but it also copies its inputs).

Usage: PYTHONPATH=<build>/python python benchmarks/compare_qp.py [--repeat 200]
"""
import argparse
import statistics
import time

import numpy as np

import dynbal

SIZES = [(33, 6, 40), (45, 20, 150), (60, 40, 300), (60, 18, 200)]


def make_problem(n, ne, m, seed):
    rng = np.random.default_rng(seed)
    F = rng.normal(size=(n, n))
    H = F @ F.T / n + 0.1 * np.eye(n)
    g = 5.0 * rng.normal(size=n)
    x0 = rng.normal(size=n)
    A = rng.normal(size=(ne, n))
    b = A @ x0
    C = rng.normal(size=(m, n))
    cx = C @ x0
    lower = cx - rng.uniform(0.05, 1.0, size=m)
    upper = cx + rng.uniform(0.05, 1.0, size=m)
    return dict(H=H, g=g, A=A, b=b, C=C, lower=lower, upper=upper, lb=x0 - 2, ub=x0 + 2)


def nudge(p, rng):
    q = dict(p)
    q["g"] = p["g"] + 1e-3 * rng.normal(size=p["g"].size)
    shift = 1e-3 * rng.normal(size=p["lower"].size)
    q["lower"], q["upper"] = p["lower"] + shift, p["upper"] + shift
    return q


def nudge_matrices(p, rng):
    q = nudge(p, rng)
    n = p["g"].size
    E = 1e-4 * rng.normal(size=(n, n))
    q["H"] = p["H"] + (E + E.T) / 2 + 1e-4 * np.eye(n)
    q["A"] = p["A"] + 1e-3 * rng.normal(size=p["A"].shape)
    q["C"] = p["C"] + 1e-3 * rng.normal(size=p["C"].shape)
    return q


def run_dynbal(p, solver, warm=False):
    """The keyword form: every part new."""
    r = solver.solve(p["H"], p["g"], A=p["A"], b=p["b"], C=p["C"], lower=p["lower"], upper=p["upper"],
                     lb=p["lb"], ub=p["ub"], warm_start=warm)
    assert r.status == "optimal", r.status
    return r.objective, r.solve_time


PARTS = ("H", "g", "A", "b", "C", "lower", "upper", "lb", "ub")


def as_problem(p):
    n, ne, m = p["g"].size, p["b"].size, p["lower"].size
    problem = dynbal.QPProblem(n, ne, m)
    for part in PARTS:
        setattr(problem, part, p[part])
    return problem


def run_dynbal_problem(problem, p, solver, changed, warm=False):
    """The QPProblem form: the parts named in changed ("all", "none" or a list) are written into
    problem in place, and the solver is told that only they changed."""
    if changed == "all":
        names = PARTS
    elif changed == "none":
        names = ()
    else:
        bounds = ("lower", "upper", "lb", "ub")
        names = [name for part in changed for name in (bounds if part == "bounds" else (part,))]
    for name in names:
        getattr(problem, name)[...] = p[name]
    r = solver.solve(problem, changed, warm_start=warm)
    assert r.status == "optimal", r.status
    return r.objective, r.solve_time


def run_daqp(p, daqp):
    n = p["g"].size
    A = np.ascontiguousarray(np.vstack([p["A"], p["C"]]))
    bu = np.concatenate([p["ub"], p["b"], p["upper"]])
    bl = np.concatenate([p["lb"], p["b"], p["lower"]])
    sense = np.concatenate([np.zeros(n), np.full(p["b"].size, 5), np.zeros(p["lower"].size)]).astype(np.int32)
    x, f, flag, info = daqp.solve(p["H"], p["g"], A, bu, bl, sense)
    assert flag == 1, flag
    return 0.5 * x @ p["H"] @ x + p["g"] @ x, info["solve_time"] + info["setup_time"]


def quadprog_data(p):
    n = p["g"].size
    I = np.eye(n)
    G = np.vstack([p["A"], p["C"], -p["C"], I, -I]).T
    h = np.concatenate([p["b"], p["lower"], -p["upper"], p["lb"], -p["ub"]])
    return np.ascontiguousarray(G), h


def run_quadprog(p, quadprog, G, h):
    x, f, *_ = quadprog.solve_qp(p["H"], -p["g"], G, h, p["b"].size)
    return 0.5 * x @ p["H"] @ x + p["g"] @ x, None


def run_proxsuite(p, proxsuite):
    n, ne, m = p["g"].size, p["b"].size, p["lower"].size
    qp = proxsuite.proxqp.dense.QP(n, ne, m, True)
    qp.settings.eps_abs = 1e-9
    qp.settings.verbose = False
    qp.settings.compute_timings = True
    qp.init(p["H"], p["g"], p["A"], p["b"], p["C"], p["lower"], p["upper"], p["lb"], p["ub"])
    qp.solve()
    x = qp.results.x
    return 0.5 * x @ p["H"] @ x + p["g"] @ x, (qp.results.info.setup_time + qp.results.info.solve_time) * 1e-6


def median_pair(samples):
    wall = statistics.median(w for w, _ in samples)
    core = statistics.median(c if c is not None else w for w, c in samples)
    return wall, core


def sample(fn):
    t0 = time.perf_counter()
    out, core = fn()
    return time.perf_counter() - t0, core, out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=200, help="ticks timed per size")
    args = ap.parse_args()
    import daqp
    import proxsuite
    import quadprog

    print(f"{'size (n, n_eq, n_ineq)':24} {'solver':22} {'wall us':>9} {'core us':>9} {'core ratio':>10}  objective")
    for n, ne, m in SIZES:
        p = make_problem(n, ne, m, seed=n + ne + m)
        rows = {}
        solver = dynbal.QPSolver(n, ne, m)
        problem = as_problem(p)
        run_dynbal_problem(problem, p, solver, "all")
        samples = [sample(lambda: run_dynbal_problem(problem, p, solver, "none")) for _ in range(args.repeat)]
        rows["dynbal cold"] = (*median_pair([(w, c) for w, c, _ in samples]), samples[-1][2])
        rng = np.random.default_rng(0)
        seq = [p]
        for _ in range(63):
            seq.append(nudge(seq[-1], rng))
        run_dynbal_problem(problem, seq[0], solver, "all")
        samples = [sample(lambda k=k: run_dynbal_problem(problem, seq[k % 64], solver, ["g", "bounds"], warm=True))
                   for k in range(1, args.repeat + 1)]
        rows["dynbal warm"] = (*median_pair([(w, c) for w, c, _ in samples]), None)

        # The changing sequence, every solver at every tick.
        rng = np.random.default_rng(1)
        seq_m = [p]
        for _ in range(63):
            seq_m.append(nudge_matrices(seq_m[-1], rng))
        cold_solver, warm_solver = dynbal.QPSolver(n, ne, m), dynbal.QPSolver(n, ne, m)
        run_dynbal(seq_m[0], cold_solver)
        run_dynbal(seq_m[0], warm_solver)
        names = ["dynbal cold, new mat.", "dynbal warm, new mat.", "daqp", "quadprog", "proxsuite"]
        ticks = {name: [] for name in names}
        objective = {}
        proxsuite_gap = 0.0
        for k in range(1, args.repeat + 1):
            q = seq_m[k % 64]
            G, h = quadprog_data(q)
            calls = [(names[0], lambda: run_dynbal(q, cold_solver)),
                     (names[1], lambda: run_dynbal(q, warm_solver, warm=True)),
                     (names[2], lambda: run_daqp(q, daqp)),
                     (names[3], lambda: run_quadprog(q, quadprog, G, h))]
            if k % 8 == 0:
                calls.append((names[4], lambda: run_proxsuite(q, proxsuite)))
            for name, fn in calls:
                wall, core, obj = sample(fn)
                ticks[name].append((wall, core))
                objective.setdefault(name, []).append(obj)
            # Every solver reaches the same optimum on this tick.
            ref = objective[names[0]][-1]
            for name in names[1:4]:
                assert abs(objective[name][-1] - ref) <= 1e-6 * max(1.0, abs(ref)), (name, k, objective[name][-1], ref)
            if k % 8 == 0:  # proxsuite (every 8th tick, it is slow) is reported, not asserted
                gap = abs(objective[names[4]][-1] - ref) / max(1.0, abs(ref))
                proxsuite_gap = max(proxsuite_gap, gap)
        for name in names:
            # tick 8's objective, the first tick every solver ran
            rows[name] = (*median_pair(ticks[name]), objective[name][0 if name == names[4] else 7])
        ref = rows["dynbal cold"][1]
        for name, (wall, core, obj) in rows.items():
            objs = "" if obj is None else f"{obj:.9g}"
            print(f"{str((n, ne, m)):24} {name:22} {wall * 1e6:9.1f} {core * 1e6:9.1f} {core / ref:10.2f}  {objs}")
        print(f"(objectives: tick 8's; proxsuite, eps_abs 1e-9, differs from dbm's by at most "
              f"{proxsuite_gap:.1e} relative)")
        print()


if __name__ == "__main__":
    main()
