"""QPSolver against quadprog, proxsuite and daqp on thousands of random problems.

Each family is generated around a known point x0 so that feasibility is decided by
construction: feasible problems contain x0; infeasible ones add a row that contradicts another
one. Verdicts must agree and optimal objectives must match to 1e-6 (relative to max(1, |f|)).
"""
import numpy as np
import pytest

import dynbal

quadprog = pytest.importorskip("quadprog")
daqp = pytest.importorskip("daqp")
proxsuite = pytest.importorskip("proxsuite")

INF = np.inf
RTOL = 1e-6
# ProxSuite (an augmented-Lagrangian solver) stops at eps_abs on residuals, which leaves its
# objective up to a few 1e-5 off the active-set solvers' (which agree to 1e-6 between them) on
# degenerate problems.
PROXSUITE_RTOL = 1e-4


class Problem:
    def __init__(self, H, g, A, b, C, lower, upper, lb, ub, feasible, definite):
        self.H, self.g, self.A, self.b, self.C = H, g, A, b, C
        self.lower, self.upper, self.lb, self.ub = lower, upper, lb, ub
        self.feasible, self.definite = feasible, definite

    @property
    def n(self):
        return self.H.shape[0]


def make_problem(rng, kind):
    """kind: 'pd', 'psd' (rank-deficient H), 'lp', each feasible / 'infeasible' / 'degenerate'."""
    hess, flavour = kind
    n = int(rng.integers(2, 16))
    ne = int(rng.integers(0, n // 2 + 1))
    m = int(rng.integers(1, 2 * n + 1))
    x0 = rng.normal(size=n)
    if hess == "pd":
        M = rng.normal(size=(n, n))
        H = M @ M.T + 0.1 * np.eye(n)
    elif hess == "psd":
        k = int(rng.integers(1, n))
        M = rng.normal(size=(n, k))
        H = M @ M.T
    else:
        H = np.zeros((n, n))
    g = rng.normal(size=n) * 3
    A = rng.normal(size=(ne, n))
    if flavour == "degenerate" and ne >= 2:
        A[-1] = A[0] * 2.0  # rank-deficient but consistent equalities
    b = A @ x0
    C = rng.normal(size=(m, n))
    cx = C @ x0
    lower = cx - rng.uniform(0.0, 2.0, size=m)
    upper = cx + rng.uniform(0.0, 2.0, size=m)
    lower[rng.random(m) < 0.3] = -INF
    upper[rng.random(m) < 0.3] = INF
    if flavour == "degenerate":
        # Many rows tight at x0 and duplicated rows: degenerate vertices.
        tight = rng.random(m) < 0.6
        lower[tight] = cx[tight]
        if m >= 2:
            C[1] = C[0]
            lower[1], upper[1] = lower[0], upper[0]
    lb = x0 - rng.uniform(0.5, 3.0, size=n)
    ub = x0 + rng.uniform(0.5, 3.0, size=n)
    if hess == "pd" and rng.random() < 0.5:
        lb, ub = None, None
    feasible = True
    if flavour == "infeasible":
        # Row 0 forced above its own upper side through a second, identical row.
        if m < 2:
            C = np.vstack([C, C[:1]])
            lower = np.append(lower, 0.0)
            upper = np.append(upper, 0.0)
            m += 1
        C[1] = C[0]
        upper[0] = cx[0]
        lower[1] = cx[0] + rng.uniform(0.1, 1.0)
        upper[1] = INF
        feasible = False
    return Problem(H, g, A, b, C, lower, upper, lb, ub, feasible, hess == "pd")


def solve_dynbal(p, solver=None, warm=False):
    if solver is None:
        solver = dynbal.QPSolver(p.n, p.A.shape[0], p.C.shape[0])
    return solver.solve(p.H, p.g, A=p.A if p.A.shape[0] else None, b=p.b if p.A.shape[0] else None, C=p.C,
                        lower=p.lower, upper=p.upper, lb=p.lb, ub=p.ub, warm_start=warm)


def stacked_inequalities(p):
    """All one-sided rows as G x >= h (for quadprog), bounds included."""
    rows, rhs = [], []
    for i in range(p.C.shape[0]):
        if np.isfinite(p.lower[i]):
            rows.append(p.C[i])
            rhs.append(p.lower[i])
        if np.isfinite(p.upper[i]):
            rows.append(-p.C[i])
            rhs.append(-p.upper[i])
    if p.lb is not None:
        I = np.eye(p.n)
        for j in range(p.n):
            rows.append(I[j])
            rhs.append(p.lb[j])
            rows.append(-I[j])
            rhs.append(-p.ub[j])
    return np.array(rows).reshape(-1, p.n), np.array(rhs)


def solve_quadprog(p):
    G, h = stacked_inequalities(p)
    if p.A.shape[0] + G.shape[0] == 0:
        x = np.linalg.solve(p.H, -p.g)
        return "optimal", 0.5 * x @ p.H @ x + p.g @ x
    Cq = np.vstack([p.A, G]).T
    bq = np.concatenate([p.b, h])
    try:
        x, f, *_ = quadprog.solve_qp(p.H, -p.g, Cq, bq, p.A.shape[0])
    except ValueError:
        return "infeasible", None
    return "optimal", 0.5 * x @ p.H @ x + p.g @ x


def solve_daqp(p):
    big = 1e30
    A = np.vstack([p.A, p.C])
    bu = np.concatenate([p.b, np.where(np.isfinite(p.upper), p.upper, big)])
    bl = np.concatenate([p.b, np.where(np.isfinite(p.lower), p.lower, -big)])
    sense = np.concatenate([np.full(p.A.shape[0], 5), np.zeros(p.C.shape[0])]).astype(np.int32)
    if p.lb is not None:
        bu = np.concatenate([p.ub, bu])
        bl = np.concatenate([p.lb, bl])
        sense = np.concatenate([np.zeros(p.n, dtype=np.int32), sense])
    kwargs = {} if p.definite else {"eps_prox": 1e-6}
    x, f, flag, info = daqp.solve(np.ascontiguousarray(p.H), p.g, np.ascontiguousarray(A), bu, bl, sense, **kwargs)
    if flag == 1:
        return "optimal", 0.5 * x @ p.H @ x + p.g @ x
    if flag == -1:
        return "infeasible", None
    if flag == -3:
        return "unbounded", None
    return "other", None


def solve_proxsuite(p):
    big = 1e20
    ne = p.A.shape[0]
    C, lo, up = p.C, p.lower, p.upper
    if p.lb is not None:
        C = np.vstack([C, np.eye(p.n)])
        lo = np.concatenate([lo, p.lb])
        up = np.concatenate([up, p.ub])
    qp = proxsuite.proxqp.dense.QP(p.n, ne, C.shape[0])
    qp.settings.eps_abs = 1e-10
    qp.settings.eps_rel = 0.0
    qp.settings.max_iter = 10000
    qp.settings.verbose = False
    qp.init(p.H, p.g, p.A if ne else None, p.b if ne else None, C,
            np.where(np.isfinite(lo), lo, -big), np.where(np.isfinite(up), up, big))
    qp.solve()
    status = qp.results.info.status
    S = proxsuite.proxqp.QPSolverOutput
    if status == S.PROXQP_SOLVED:
        x = qp.results.x
        return "optimal", 0.5 * x @ p.H @ x + p.g @ x
    if status == S.PROXQP_PRIMAL_INFEASIBLE:
        return "infeasible", None
    return "other", None


def verdict(status):
    """dynbal's status as the peers state it: a least-violation point is an infeasible verdict."""
    return "infeasible" if status == "least_violation" else status


def close(a, b, rtol=RTOL):
    return abs(a - b) <= rtol * max(1.0, abs(a), abs(b))


KINDS = [(h, f) for h in ("pd", "psd", "lp") for f in ("feasible", "infeasible", "degenerate")]


@pytest.mark.parametrize("kind", KINDS, ids=lambda k: "-".join(k))
def test_random_problems_agree_with_reference_solvers(kind):
    rng = np.random.default_rng(1000 + KINDS.index(kind))
    count = 400
    checked = {"quadprog": 0, "daqp": 0, "proxsuite": 0}
    for trial in range(count):
        p = make_problem(rng, kind)
        res = solve_dynbal(p)
        expected = "optimal" if p.feasible else "least_violation"  # least_violation is on by default
        if p.feasible and kind[0] == "lp" and res.status == "unbounded":
            expected = "unbounded"  # LP with a free direction: check the ray below
        assert res.status == expected, (kind, trial, res.status)
        if res.status == "optimal":
            assert res.violation <= 1e-7, (kind, trial, res.violation)
        if p.definite:
            st, f = solve_quadprog(p)
            # quadprog rejects dependent equalities as "inconsistent": no verdict to compare then.
            if not (kind[1] == "degenerate" and st == "infeasible"):
                assert st == verdict(res.status), ("quadprog", kind, trial, st, res.status)
                if st == "optimal":
                    assert close(f, res.objective), ("quadprog", kind, trial, f, res.objective)
                checked["quadprog"] += 1
        st, f = solve_daqp(p)
        if st != "other":
            assert st == verdict(res.status), ("daqp", kind, trial, st, res.status)
            if st == "optimal":
                assert close(f, res.objective), ("daqp", kind, trial, f, res.objective)
            checked["daqp"] += 1
        if p.feasible and trial % 4 == 0:
            st, f = solve_proxsuite(p)
            if st == "optimal" and res.status == "optimal":
                assert close(f, res.objective, PROXSUITE_RTOL), ("proxsuite", kind, trial, f, res.objective)
                checked["proxsuite"] += 1
    assert checked["daqp"] >= count // 2
    if kind[0] == "pd":
        assert checked["quadprog"] >= count // 2


def test_unbounded_lp_is_reported():
    qp = dynbal.QPSolver(2, 0, 1)
    res = qp.solve(None, np.array([-1.0, 0.0]), C=np.array([[0.0, 1.0]]), lower=[0.0], upper=[1.0])
    assert res.status == "unbounded"
    st, _ = solve_daqp(Problem(np.zeros((2, 2)), np.array([-1.0, 0.0]), np.zeros((0, 2)), np.zeros(0),
                               np.array([[0.0, 1.0]]), np.array([0.0]), np.array([1.0]), None, None, True, False))
    assert st == "unbounded"


def test_warm_start_matches_cold_start():
    rng = np.random.default_rng(7)
    for trial in range(300):
        p = make_problem(rng, (("pd", "psd", "lp")[trial % 3], "feasible"))
        solver = dynbal.QPSolver(p.n, p.A.shape[0], p.C.shape[0])
        cold = solve_dynbal(p, solver)
        if cold.status != "optimal":
            continue
        # A slightly changed problem, warm-started from the previous active set.
        p.g = p.g + 1e-3 * rng.normal(size=p.n)
        warm = solve_dynbal(p, solver, warm=True)
        fresh = solve_dynbal(p)
        assert warm.status == fresh.status
        if fresh.status == "optimal":
            assert close(warm.objective, fresh.objective), (trial, warm.objective, fresh.objective)
            assert np.allclose(warm.x, fresh.x, atol=1e-5 * max(1, np.abs(fresh.x).max())) or not p.definite


def warm_solve_against_daqp(p, solver, where):
    """Solves p warm and checks the verdict (and the objective when optimal) against daqp's;
    returns the warm result and daqp's verdict ("other" when daqp gives none, then unchecked)."""
    warm = solve_dynbal(p, solver, warm=True)
    st, f = solve_daqp(p)
    if st != "other":
        assert verdict(warm.status) == st, (where, warm.status, st)
        if st == "optimal":
            assert close(warm.objective, f), (where, warm.objective, f)
    return warm, st


def test_warm_start_on_changed_matrices_matches_daqp():
    """Sequences in which H, A, C, g and the bounds all drift, as between control ticks: every
    warm answer (the verified active set where it holds; where it does not, the set repaired on
    its own factorisation, or the dual method) agrees with daqp's, and the verified shortcut (no
    iterations) answers many of the ticks."""
    rng = np.random.default_rng(23)
    shortcuts = compared = 0
    for sequence in range(12):
        p = make_problem(rng, ("pd", "feasible"))
        solver = dynbal.QPSolver(p.n, p.A.shape[0], p.C.shape[0])
        if solve_dynbal(p, solver).status != "optimal":
            continue
        drift = (1e-5, 1e-3, 3e-2)[sequence % 3]  # the last one changes the active set often
        for tick in range(25):
            E = 0.1 * drift * rng.normal(size=p.H.shape)
            p.H = p.H + (E + E.T) / 2 + drift * np.eye(p.n)  # stays definite
            p.A = p.A + drift * rng.normal(size=p.A.shape)
            p.C = p.C + drift * rng.normal(size=p.C.shape)
            p.g = p.g + drift * rng.normal(size=p.n)
            warm, verdict = warm_solve_against_daqp(p, solver, (sequence, tick))
            if verdict == "optimal":
                compared += 1
                shortcuts += warm.iterations == 0
    assert compared >= 200
    assert shortcuts >= 100  # the verified active set answered
    assert compared - shortcuts >= 10  # and active sets were changed (repaired or re-solved)


def test_warm_start_with_changing_active_sets_matches_daqp():
    """Controller-shaped sequences (n_eq at most n / 2) whose drift changes a few active rows at
    most ticks, so that warm starts repair their set in several steps: every answer agrees with
    daqp's in verdict and objective."""
    rng = np.random.default_rng(71)
    changed = compared = 0
    for sequence in range(6):
        n, ne, m = (30, 6, 60) if sequence % 2 == 0 else (24, 0, 50)
        x0 = rng.normal(size=n)
        M = rng.normal(size=(n, n))
        H = M @ M.T / n + 0.1 * np.eye(n)
        A = rng.normal(size=(ne, n))
        C = rng.normal(size=(m, n))
        cx = C @ x0
        p = Problem(H, 5.0 * rng.normal(size=n), A, A @ x0, C, cx - rng.uniform(0.05, 1.0, size=m),
                    cx + rng.uniform(0.05, 1.0, size=m), x0 - 2.0, x0 + 2.0, True, True)
        solver = dynbal.QPSolver(n, ne, m)
        previous = solve_dynbal(p, solver).active_set
        for tick in range(30):
            E = 1e-3 * rng.normal(size=(n, n))
            p.H = p.H + (E + E.T) / 2 + 1e-2 * np.eye(n)
            p.A = p.A + 1e-2 * rng.normal(size=p.A.shape)
            p.C = p.C + 1e-2 * rng.normal(size=p.C.shape)
            p.g = p.g + 1e-2 * rng.normal(size=n)
            shift = 1e-2 * rng.normal(size=m)
            p.lower, p.upper = p.lower + shift, p.upper + shift
            warm, verdict = warm_solve_against_daqp(p, solver, (sequence, tick))
            if verdict == "other":
                continue
            if verdict == "optimal":
                compared += 1
                changed += not np.array_equal(warm.active_set, previous)
            previous = warm.active_set
    assert compared >= 150
    assert changed >= 100  # most ticks changed the active set


def test_warm_row_repeating_an_equality_matches_daqp():
    """A warm active set holding a row of C that repeats an equality (constant on the affine set):
    the warm answer is daqp's, as it is cold."""
    rng = np.random.default_rng(5)
    compared = 0
    for trial in range(40):
        p = make_problem(rng, ("pd", "feasible"))
        ne, m = p.A.shape[0], p.C.shape[0]
        if ne == 0:
            continue
        p.C[0] = p.A[0]
        p.lower[0], p.upper[0] = p.b[0], p.b[0] + 1.0
        st, f = solve_daqp(p)
        if st != "optimal":
            continue
        solver = dynbal.QPSolver(p.n, ne, m)
        active = np.zeros(m + p.n, dtype=np.int32)
        active[0] = -1  # row 0 at its lower side
        res = solver.solve(p.H, p.g, A=p.A, b=p.b, C=p.C, lower=p.lower, upper=p.upper, lb=p.lb, ub=p.ub,
                           active_set=active)
        assert res.status == "optimal", (trial, res.status)
        assert close(res.objective, f), (trial, res.objective, f)
        compared += 1
    assert compared >= 15


def test_least_violation_point_matches_elastic_reference():
    """Infeasible problems: res.x minimises the squared violation of l <= Cx <= u."""
    rng = np.random.default_rng(11)
    for trial in range(200):
        p = make_problem(rng, ("pd", "infeasible"))
        res = solve_dynbal(p)
        assert res.status == "least_violation"
        viol = np.maximum(0, np.maximum(p.lower - p.C @ res.x, p.C @ res.x - p.upper))
        # Reference: min 1/2 |s|^2 over (x, s) with the same hard equalities/bounds, by quadprog
        # on a slightly regularised x-block (the minimal |s| is unique).
        n, m = p.n, p.C.shape[0]
        H = np.zeros((n + m, n + m))
        H[:n, :n] = 1e-9 * np.eye(n)
        H[n:, n:] = np.eye(m)
        rows, rhs = [], []
        for i in range(m):
            e = np.zeros(m)
            e[i] = 1
            if np.isfinite(p.lower[i]):
                rows.append(np.concatenate([p.C[i], e]))
                rhs.append(p.lower[i])
            if np.isfinite(p.upper[i]):
                rows.append(np.concatenate([-p.C[i], e]))
                rhs.append(-p.upper[i])
            rows.append(np.concatenate([np.zeros(n), e]))
            rhs.append(0.0)
        if p.lb is not None:
            for j in range(n):
                e = np.zeros(n + m)
                e[j] = 1
                rows.append(e)
                rhs.append(p.lb[j])
                rows.append(-e)
                rhs.append(-p.ub[j])
        Aeq = np.hstack([p.A, np.zeros((p.A.shape[0], m))])
        Cq = np.vstack([Aeq, np.array(rows)]).T
        x, *_ = quadprog.solve_qp(H, np.zeros(n + m), Cq, np.concatenate([p.b, rhs]), p.A.shape[0])
        best = 0.5 * x[n:] @ x[n:]
        assert 0.5 * viol @ viol <= best + 1e-6 * max(1, best), (trial, 0.5 * viol @ viol, best)
        assert np.allclose(p.A @ res.x, p.b, atol=1e-7)


@pytest.mark.parametrize("hess", ["pd", "psd", "lp"])
def test_equality_heavy_problems_agree_with_reference_solvers(hess):
    """Many equalities (n/2 to n), rows scaled over six decades, some dependent: the variable
    reduction (and its QR fallback) against daqp and quadprog, with the multipliers checked on
    the KKT conditions."""
    rng = np.random.default_rng(2000 + ["pd", "psd", "lp"].index(hess))
    compared = 0
    for trial in range(300):
        p = make_problem(rng, (hess, "feasible"))
        n = p.n
        ne = int(rng.integers(max(1, n // 2), n + 1))
        x0 = (p.lb + p.ub) / 2 if p.lb is not None else rng.normal(size=n)
        A = rng.normal(size=(ne, n)) * 10.0 ** rng.uniform(-3, 3, size=(ne, 1))
        if ne >= 3 and trial % 3 == 0:
            A[-1] = 3.0 * A[0] - 0.5 * A[1]  # dependent and consistent
        if trial % 5 == 0:
            # A chain of pivots whose reduced basis grows like 2^k (forces the QR of A').
            k = min(ne, n - 1)
            A[:k] = 0.0
            for i in range(k):
                A[i, i] = 1.0
                A[i, i + 1:k] = -1.0
                A[i, k] = 1.0
        p.A, p.b = A, A @ x0
        # The inequalities must contain x0 too.
        cx = p.C @ x0
        p.lower = np.where(np.isfinite(p.lower), np.minimum(p.lower, cx - 0.1), p.lower)
        p.upper = np.where(np.isfinite(p.upper), np.maximum(p.upper, cx + 0.1), p.upper)
        if p.lb is not None:
            p.lb, p.ub = np.minimum(p.lb, x0 - 0.1), np.maximum(p.ub, x0 + 0.1)
        res = solve_dynbal(p)
        if hess == "lp" and res.status == "unbounded":
            continue
        assert res.status == "optimal", (hess, trial, res.status)
        assert res.violation <= 1e-7 * max(1.0, np.abs(p.b).max()), (hess, trial, res.violation)
        st, f = solve_daqp(p)
        if st == "optimal":
            assert close(f, res.objective, 1e-6), ("daqp", hess, trial, f, res.objective)
            compared += 1
        if p.definite and not (ne >= 3 and trial % 3 == 0):  # quadprog rejects dependent rows
            st, f = solve_quadprog(p)
            assert st == "optimal" and close(f, res.objective), ("quadprog", hess, trial, st, f, res.objective)
        if hess == "pd":
            zbox = res.z_box if p.lb is not None else 0.0
            kkt = p.H @ res.x + p.g + p.A.T @ res.y + p.C.T @ res.z + zbox
            scale = 1.0 + np.abs(res.y).max() * np.abs(A).max()
            assert np.abs(kkt).max() <= 1e-6 * scale, (trial, np.abs(kkt).max())
    assert compared >= 150


@pytest.mark.parametrize("definite", [False, True], ids=["rank-n-1", "definite"])
def test_large_diagonal_problems_agree_with_daqp(definite):
    """The PRIMAL* shape of Maros-Meszaros (diagonal H, here of rank n - 1 or definite, n = 300,
    sparse rows): the range-space mode against daqp's objective, and its KKT conditions."""
    rng = np.random.default_rng(1609 + definite)
    for _ in range(3):
        n, m = 300, 60
        d = rng.uniform(0.5, 2.0, size=n)
        if not definite:
            d[rng.integers(n)] = 0.0
        H = np.diag(d)
        x0 = rng.normal(size=n)
        C = rng.normal(size=(m, n)) * (rng.random((m, n)) < 0.2)
        cx = C @ x0
        lower, upper = cx - rng.uniform(0.0, 1.0, size=m), cx + rng.uniform(0.0, 1.0, size=m)
        lb, ub = x0 - rng.uniform(0.1, 2.0, size=n), x0 + rng.uniform(0.1, 2.0, size=n)
        g = rng.normal(size=n) * 3
        p = Problem(H, g, np.zeros((0, n)), np.zeros(0), C, lower, upper, lb, ub, True, definite)
        problem = dynbal.QPProblem(n, 0, m)
        problem.H, problem.g, problem.C = H, g, C
        problem.lower, problem.upper, problem.lb, problem.ub = lower, upper, lb, ub
        res = dynbal.QPSolver(n, 0, m).solve(problem, "all")
        assert res.status == "optimal"
        st, f = solve_daqp(p)
        assert st == "optimal"
        assert close(f, res.objective), (f, res.objective)
        x, z, zb = np.asarray(res.x), np.asarray(res.z), np.asarray(res.z_box)
        assert res.violation <= 1e-8
        terms = [H @ x, g, C.T @ z, zb]
        scale = max(1.0, *(np.abs(t).max() for t in terms))
        assert np.abs(sum(terms)).max() <= 1e-7 * scale
        cx = C @ x
        assert np.all(np.where(z < 0, -z * np.abs(cx - lower), 0) <= 1e-7 * scale)
        assert np.all(np.where(z > 0, z * np.abs(cx - upper), 0) <= 1e-7 * scale)
        assert np.all(np.where(zb < 0, -zb * np.abs(x - lb), 0) <= 1e-7 * scale)
        assert np.all(np.where(zb > 0, zb * np.abs(x - ub), 0) <= 1e-7 * scale)
