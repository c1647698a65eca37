"""dynbal.QPSolver against daqp, proxsuite and quadprog on the dense Maros-Meszaros problems.

The test set is qpbenchmark's "maros_meszaros_dense" subset (https://github.com/qpsolvers/
maros_meszaros_qpbenchmark): the Maros-Meszaros problems with n <= 1000 variables and at most
1000 constraints, counted as qpbenchmark counts them (equalities, plus one row per finite side of
each two-sided inequality, plus n for the bounds). It is a public, widely used set of hard dense
QPs (semi-definite and LP-like ones included), and the one whose published results daqp,
proxsuite and quadprog are usually compared on.

Each .mat file holds P, q, r, A, l, u, n, m for  min 1/2 x'Px + q'x + r  s.t.  l <= A x <= u,
where A's last n rows are the identity (the bounds) and 1e20 means infinity. It is converted to
dynbal's form: rows with l == u (to 1e-10) become equalities A x = b, the others two-sided
inequalities lower <= C x <= upper, and the last n rows the bounds lb <= x <= ub.

Every solver runs on every problem in the same run, one after the other. Reported per solver:
  * solved: the solver reports success and its x is feasible (largest violation <= 1e-6 per unit
    row norm, relative to 1 + |bound|);
  * wrong: reported success but the objective exceeds the reference by more than
    1e-5 (1 + |f_ref|), or x is infeasible. The reference is the lowest objective among the
    answers of all four solvers that are feasible to 1e-6 (no feasible point lies below the
    optimum; proxsuite runs at eps_abs = 1e-9, eps_rel = 0, and is still 1.6e-5 above the
    published optimum on QPTEST, so no single solver serves);
  * the shifted geometric mean of time (shift 1 ms) of construction + solve and of solve alone,
    over all problems, an unsolved one counted at the time limit (qpbenchmark's convention), and
    over the problems that every solver solved.
Times: dynbal: constructing QPSolver (wall) + QPResult.solve_time, and solve_time alone;
daqp: info setup_time + solve_time, and solve_time; proxsuite: info setup_time + solve_time, and
solve_time; quadprog: wall time of solve_qp for both (it has no separate setup). quadprog needs a
positive definite P and fails on the semi-definite problems.

The data are read from --data DIR (default: ~/.cache/dbm/maros_meszaros); files missing there are
downloaded from the repository above.

Usage: PYTHONPATH=<build>/python python benchmarks/compare_qp_maros.py [--data DIR] [--only NAME,...]
"""

import argparse
import math
import os
import sys
import time
import urllib.request

import numpy as np
import scipy.io as spio
import scipy.sparse as spa

import dynbal

URL = "https://raw.githubusercontent.com/qpsolvers/maros_meszaros_qpbenchmark/main/data/{}.mat"
# The 138 problems of the set (the files of the repository's data/ directory).
NAMES = (
    "AUG2D AUG2DC AUG2DCQP AUG2DQP AUG3D AUG3DC AUG3DCQP AUG3DQP BOYD1 BOYD2 CONT-050 CONT-100 "
    "CONT-101 CONT-200 CONT-201 CONT-300 CVXQP1_L CVXQP1_M CVXQP1_S CVXQP2_L CVXQP2_M CVXQP2_S "
    "CVXQP3_L CVXQP3_M CVXQP3_S DPKLO1 DTOC3 DUAL1 DUAL2 DUAL3 DUAL4 DUALC1 DUALC2 DUALC5 DUALC8 "
    "EXDATA GENHS28 GOULDQP2 GOULDQP3 HS118 HS21 HS268 HS35 HS35MOD HS51 HS52 HS53 HS76 HUES-MOD "
    "HUESTIS KSIP LASER LISWET1 LISWET10 LISWET11 LISWET12 LISWET2 LISWET3 LISWET4 LISWET5 "
    "LISWET6 LISWET7 LISWET8 LISWET9 MOSARQP1 MOSARQP2 POWELL20 PRIMAL1 PRIMAL2 PRIMAL3 PRIMAL4 "
    "PRIMALC1 PRIMALC2 PRIMALC5 PRIMALC8 Q25FV47 QADLITTL QAFIRO QBANDM QBEACONF QBORE3D QBRANDY "
    "QCAPRI QE226 QETAMACR QFFFFF80 QFORPLAN QGFRDXPN QGROW15 QGROW22 QGROW7 QISRAEL QPCBLEND "
    "QPCBOEI1 QPCBOEI2 QPCSTAIR QPILOTNO QPTEST QRECIPE QSC205 QSCAGR25 QSCAGR7 QSCFXM1 QSCFXM2 "
    "QSCFXM3 QSCORPIO QSCRS8 QSCSD1 QSCSD6 QSCSD8 QSCTAP1 QSCTAP2 QSCTAP3 QSEBA QSHARE1B QSHARE2B "
    "QSHELL QSHIP04L QSHIP04S QSHIP08L QSHIP08S QSHIP12L QSHIP12S QSIERRA QSTAIR QSTANDAT S268 "
    "STADAT1 STADAT2 STADAT3 STCQP1 STCQP2 TAME UBH1 VALUES YAO ZECEVIC2"
).split()
TIME_LIMIT = 10.0  # seconds; an unsolved problem counts this much in the penalised means
SHIFT = 1e-3  # seconds, of the shifted geometric means
FEAS_TOL = 1e-6
OBJ_TOL = 1e-5


def fetch(name, data_dir):
    path = os.path.join(data_dir, name + ".mat")
    if not os.path.exists(path) or os.path.getsize(path) == 0:
        os.makedirs(data_dir, exist_ok=True)
        tmp = path + ".part"
        with urllib.request.urlopen(URL.format(name), timeout=60) as r, open(tmp, "wb") as f:
            f.write(r.read())
        os.replace(tmp, path)
    return path


def load(path):
    """The problem in dynbal's form, or None when it is outside the dense subset."""
    d = spio.loadmat(path)
    n = int(np.asarray(d["n"]).flatten()[0])
    m = int(np.asarray(d["m"]).flatten()[0])
    if n > 1000 or m - n > 1000:  # (m - n rows of C: at least that many constraints)
        return None
    P = spa.csc_matrix(d["P"]).astype(float).toarray()
    P = 0.5 * (P + P.T)
    q = np.asarray(d["q"], dtype=float).flatten()
    r = float(np.asarray(d["r"]).flatten()[0]) if "r" in d else 0.0
    A = spa.csr_matrix(d["A"]).astype(float)
    l = np.asarray(d["l"], dtype=float).flatten()
    u = np.asarray(d["u"], dtype=float).flatten()
    l[l < -9e19] = -np.inf
    u[u > 9e19] = np.inf
    rows = A[:-n].toarray()
    lc, uc = l[:-n], u[:-n]
    eq = (uc - lc) < 1e-10
    return dict(
        name=os.path.basename(path)[:-4],
        H=P,
        g=q,
        r=r,
        A=np.ascontiguousarray(rows[eq]),
        b=uc[eq].copy(),
        C=np.ascontiguousarray(rows[~eq]),
        lower=lc[~eq].copy(),
        upper=uc[~eq].copy(),
        lb=l[-n:].copy(),
        ub=u[-n:].copy(),
    )


def qpbenchmark_count(p):
    """Constraints as qpbenchmark counts them (the subset's m)."""
    return p["b"].size + int(np.isfinite(p["lower"]).sum() + np.isfinite(p["upper"]).sum()) + p["g"].size


def objective(p, x):
    return 0.5 * x @ p["H"] @ x + p["g"] @ x + p["r"]


def violation(p, x):
    with np.errstate(invalid="ignore", divide="ignore"):
        return _violation(p, x)


def _violation(p, x):
    worst = 0.0
    if p["b"].size:
        norms = np.maximum(np.linalg.norm(p["A"], axis=1), 1e-300)
        worst = max(worst, np.max(np.abs(p["A"] @ x - p["b"]) / norms / (1 + np.abs(p["b"]))))
    if p["lower"].size:
        cx = p["C"] @ x
        norms = np.maximum(np.linalg.norm(p["C"], axis=1), 1e-300)
        lo = np.where(np.isfinite(p["lower"]), (p["lower"] - cx) / (1 + np.abs(p["lower"])), 0) / norms
        hi = np.where(np.isfinite(p["upper"]), (cx - p["upper"]) / (1 + np.abs(p["upper"])), 0) / norms
        worst = max(worst, np.max(lo), np.max(hi))
    lo = np.where(np.isfinite(p["lb"]), (p["lb"] - x) / (1 + np.abs(p["lb"])), 0)
    hi = np.where(np.isfinite(p["ub"]), (x - p["ub"]) / (1 + np.abs(p["ub"])), 0)
    return max(worst, np.max(lo), np.max(hi))


# Each runner returns (ok, x, total seconds, solve seconds).
def run_dynbal(p):
    n, ne, m = p["g"].size, p["b"].size, p["lower"].size
    s = dynbal.QPSettings()
    s.time_limit = TIME_LIMIT
    problem = dynbal.QPProblem(n, ne, m)
    problem.H, problem.g, problem.A, problem.b = p["H"], p["g"], p["A"], p["b"]
    problem.C, problem.lower, problem.upper, problem.lb, problem.ub = p["C"], p["lower"], p["upper"], p["lb"], p["ub"]
    t0 = time.perf_counter()
    solver = dynbal.QPSolver(n, ne, m, s)
    build = time.perf_counter() - t0
    r = solver.solve(problem, "all")
    return r.status == "optimal", np.asarray(r.x), build + r.solve_time, r.solve_time


def run_daqp(p):
    import daqp

    n = p["g"].size
    A = np.ascontiguousarray(np.vstack([p["A"], p["C"]]))
    big = 1e30  # daqp takes +-1e30 as infinite
    clip = lambda v: np.clip(v, -big, big)  # noqa: E731
    bu = clip(np.concatenate([p["ub"], p["b"], p["upper"]]))
    bl = clip(np.concatenate([p["lb"], p["b"], p["lower"]]))
    sense = np.concatenate([np.zeros(n), np.full(p["b"].size, 5), np.zeros(p["lower"].size)]).astype(np.int32)
    H = np.ascontiguousarray(p["H"])
    x, f, flag, info = daqp.solve(H, np.ascontiguousarray(p["g"]), A, bu, bl, sense)
    return flag == 1, np.asarray(x), info["solve_time"] + info["setup_time"], info["solve_time"]


def run_proxsuite(p, eps=1e-9):
    import proxsuite

    n, ne, m = p["g"].size, p["b"].size, p["lower"].size
    qp = proxsuite.proxqp.dense.QP(n, ne, m, True)
    qp.settings.eps_abs = eps
    qp.settings.eps_rel = 0.0
    qp.settings.verbose = False
    qp.settings.compute_timings = True
    qp.settings.max_iter = 10000
    inf = 1e20
    qp.init(
        p["H"],
        p["g"],
        p["A"] if ne else None,
        p["b"] if ne else None,
        p["C"] if m else None,
        np.clip(p["lower"], -inf, inf) if m else None,
        np.clip(p["upper"], -inf, inf) if m else None,
        np.clip(p["lb"], -inf, inf),
        np.clip(p["ub"], -inf, inf),
    )
    qp.solve()
    info = qp.results.info
    ok = info.status == proxsuite.proxqp.QPSolverOutput.PROXQP_SOLVED
    return ok, np.asarray(qp.results.x), (info.setup_time + info.solve_time) * 1e-6, info.solve_time * 1e-6


def run_quadprog(p):
    import quadprog

    n = p["g"].size
    eye = np.eye(n)
    parts = [p["A"]]
    h = [p["b"]]
    for M, lo, hi in ((p["C"], p["lower"], p["upper"]), (eye, p["lb"], p["ub"])):
        fl, fu = np.isfinite(lo), np.isfinite(hi)
        parts += [M[fl], -M[fu]]
        h += [lo[fl], -hi[fu]]
    G = np.ascontiguousarray(np.vstack(parts).T)
    t0 = time.perf_counter()
    try:
        x, *_ = quadprog.solve_qp(p["H"], -p["g"], G, np.concatenate(h), p["b"].size)
    except ValueError:  # not positive definite, or infeasible
        t = time.perf_counter() - t0
        return False, np.zeros(n), t, t
    t = time.perf_counter() - t0
    return True, np.asarray(x), t, t


SOLVERS = [("dynbal", run_dynbal), ("daqp", run_daqp), ("proxsuite", run_proxsuite), ("quadprog", run_quadprog)]


def shifted_geomean(times):
    return math.exp(sum(math.log(t + SHIFT) for t in times) / len(times)) - SHIFT


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--data", default=os.path.expanduser("~/.cache/dbm/maros_meszaros"))
    ap.add_argument("--only", default="", help="comma-separated problem names")
    args = ap.parse_args()
    names = args.only.split(",") if args.only else NAMES
    rows = []
    for name in names:
        try:
            p = load(fetch(name, args.data))
        except (OSError, ValueError) as e:  # no network, or a truncated file
            print(f"{name:10s} skipped: {e}", flush=True)
            continue
        if p is None or qpbenchmark_count(p) > 1000:
            continue
        n = p["g"].size
        out = {}
        for sname, run in SOLVERS:
            ok, x, total, solve = run(p)
            viol = violation(p, x) if ok else math.inf
            out[sname] = dict(
                ok=ok and viol <= FEAS_TOL,
                reported=ok,
                x=x,
                total=total,
                solve=solve,
                viol=viol,
                f=objective(p, x) if ok else math.nan,
            )
        # The reference: the lowest objective among the answers (of any solver) feasible to FEAS_TOL.
        # No feasible point is below the optimum, so an answer above it by more is suboptimal.
        feasible = [o["f"] for o in out.values() if o["ok"]]
        ref = min(feasible) if feasible else None
        line = [f"{name:10s} n={n:4d} ne={p['b'].size:4d} m={p['lower'].size:4d}"]
        for sname, _ in SOLVERS:
            o = out[sname]
            off = ref is not None and abs(o["f"] - ref) > OBJ_TOL * (1 + abs(ref))
            o["wrong"] = o["reported"] and (not o["ok"] or off)
            o["ok"] = o["ok"] and not o["wrong"]
            tag = "ok" if o["ok"] else ("WRONG" if o["wrong"] else "fail")
            gap = (o["f"] - ref) / (1 + abs(ref)) if o["ok"] and ref is not None else math.nan
            line.append(f"{sname}:{tag:5s} {o['total'] * 1e3:9.3f}ms/{o['solve'] * 1e3:9.3f}ms gap {gap:8.1e}")
        print("  ".join(line), flush=True)
        rows.append((name, out))
    print(f"\n{len(rows)} problems (n <= 1000, constraints <= 1000 as qpbenchmark counts them)")
    everyone = [out for _, out in rows if all(out[s]["ok"] for s, _ in SOLVERS if s != "quadprog")]
    print(
        f"shifted geometric means (shift {SHIFT * 1e3:g} ms), ms; 'common' = the {len(everyone)} problems "
        "dynbal, daqp and proxsuite all solved"
    )
    print("| solver | solved | wrong | total, all | solve, all | total, common | solve, common |")
    print("|---|---|---|---|---|---|---|")
    for sname, _ in SOLVERS:
        solved = sum(out[sname]["ok"] for _, out in rows)
        wrong = sum(out[sname]["wrong"] for _, out in rows)
        tot = [out[sname]["total"] if out[sname]["ok"] else TIME_LIMIT for _, out in rows]
        sol = [out[sname]["solve"] if out[sname]["ok"] else TIME_LIMIT for _, out in rows]
        ctot = [out[sname]["total"] for out in everyone] or [0.0]
        csol = [out[sname]["solve"] for out in everyone] or [0.0]
        print(
            f"| {sname} | {solved}/{len(rows)} | {wrong} | {shifted_geomean(tot) * 1e3:.3f} | "
            f"{shifted_geomean(sol) * 1e3:.3f} | {shifted_geomean(ctot) * 1e3:.3f} | "
            f"{shifted_geomean(csol) * 1e3:.3f} |"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
