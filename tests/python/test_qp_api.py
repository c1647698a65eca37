"""dynbal.QPSolver's Python surface: argument handling, statuses, errors."""
import numpy as np
import pytest

import dynbal


def test_documented_call_and_result_fields():
    rng = np.random.default_rng(0)
    n, ne, m = 12, 6, 40
    M = rng.normal(size=(n, n))
    H = M @ M.T + np.eye(n)
    g = rng.normal(size=n)
    A = rng.normal(size=(ne, n))
    x0 = rng.normal(size=n)
    b = A @ x0
    C = rng.normal(size=(m, n))
    l, u = C @ x0 - 1, C @ x0 + 1
    qp = dynbal.QPSolver(n=12, n_eq=6, n_ineq=40)
    res = qp.solve(H, g, A=A, b=b, C=C, lower=l, upper=u, lb=None, ub=None)
    assert res.status == "optimal"
    assert res.x.shape == (n,)
    assert np.allclose(A @ res.x, b)
    assert np.isclose(res.objective, 0.5 * res.x @ H @ res.x + g @ res.x)
    assert res.iterations >= 0
    assert res.active_set.shape == (m + n,)
    assert set(np.unique(res.active_set)) <= {-1, 0, 1}
    active = res.active_set[:m]
    assert np.allclose((C @ res.x)[active == -1], l[active == -1])
    assert np.allclose((C @ res.x)[active == 1], u[active == 1])
    # Warm start from the previous active set, and explicitly from an active set / a point.
    warm = qp.solve(H, g, A=A, b=b, C=C, lower=l, upper=u, warm_start=True)
    assert np.isclose(warm.objective, res.objective)
    again = qp.solve(H, g, A=A, b=b, C=C, lower=l, upper=u, active_set=res.active_set)
    assert np.isclose(again.objective, res.objective)
    point = qp.solve(H, g, A=A, b=b, C=C, lower=l, upper=u, x0=res.x)
    assert np.isclose(point.objective, res.objective)


def test_linear_program_and_statuses():
    qp = dynbal.QPSolver(2, 0, 2)
    C = np.array([[1.0, 2.0], [3.0, 1.0]])
    res = qp.solve(None, [-1.0, -1.0], C=C, upper=[4.0, 6.0], lb=[0, 0])
    assert res.status == "optimal" and np.allclose(res.x, [1.6, 1.2])
    assert qp.solve(None, [-1.0, -1.0], C=C, upper=[4.0, np.inf]).status == "unbounded"
    inf = qp.solve(np.eye(2), None, C=C, lower=[1.0, -np.inf], upper=[np.inf, -1.0], lb=[0, 0], ub=[1, 1])
    assert inf.status == "least_violation"
    s = dynbal.QPSettings()
    s.max_iterations = 1
    capped = dynbal.QPSolver(2, 0, 2, settings=s)
    assert capped.solve(None, [-1.0, -1.0], C=C, upper=[4.0, 6.0], lb=[0, 0]).status == "max_iterations"
    s = dynbal.QPSettings()
    s.time_limit = 1e-12
    assert dynbal.QPSolver(2, 0, 2, settings=s).solve(
        None, [-1.0, -1.0], C=C, upper=[4.0, 6.0], lb=[0, 0]).status == "time_limit"


@pytest.mark.parametrize("kwargs, message", [
    (dict(H=np.eye(3)), "H must be 2 x 2"),
    (dict(g=[np.nan, 0.0]), "g must be finite"),
    (dict(H=np.array([[1.0, 0.5], [0.0, 1.0]])), "H must be symmetric"),
    (dict(H=np.diag([1.0, -1.0])), "positive semi-definite"),
    (dict(C=np.ones((1, 2)), lower=[1.0], upper=[0.0]), "lower[0] = 1 exceeds upper[0] = 0"),
    (dict(C=np.ones((1, 2)), lower=[np.nan]), "lower[0] is NaN"),
    (dict(C=np.ones((1, 3))), "C must be any x 2"),
    (dict(C=np.ones((5, 2))), "more than n_ineq"),
    (dict(A=np.ones((1, 2)), b=[1.0, 2.0]), "b must have as many entries"),
    (dict(A=np.ones((1, 2))), "A given without b"),
    (dict(lb=[1.0, 1.0], ub=[0.0, 0.0]), "lb[0] = 1 exceeds ub[0] = 0"),
])
def test_bad_input_raises_value_error(kwargs, message):
    qp = dynbal.QPSolver(2, 1, 2)
    args = dict(H=np.eye(2), g=np.zeros(2))
    args.update(kwargs)
    H, g = args.pop("H"), args.pop("g")
    with pytest.raises(ValueError, match=message.replace("[", r"\[").replace("]", r"\]")):
        qp.solve(H, g, **args)


def test_bad_construction():
    with pytest.raises(ValueError, match="n .* must be >= 1"):
        dynbal.QPSolver(0)
    with pytest.raises(ValueError, match="active set must have"):
        dynbal.QPSolver(2, 0, 1).solve(np.eye(2), np.zeros(2), active_set=np.zeros(5, dtype=np.int32))


def test_status_strings_not_run_least_violation_and_infeasible():
    qp = dynbal.QPSolver(2, 0, 2)
    assert qp.result.status == "not_run"
    # x1 + 2 x2 >= 1 and 3 x1 + x2 <= -1 cannot hold on [0, 1]^2. The squared violation
    # (1 - x1 - 2 x2)^2 + (3 x1 + x2 + 1)^2 is least at x = (0, 1/5) (closed form: on x1 = 0 its
    # derivative 10 x2 - 2 vanishes, and it grows with x1 there).
    C = np.array([[1.0, 2.0], [3.0, 1.0]])
    args = dict(C=C, lower=[1.0, -np.inf], upper=[np.inf, -1.0], lb=[0, 0], ub=[1, 1])
    point = qp.solve(np.eye(2), None, **args)
    assert point.status == "least_violation"
    assert np.allclose(point.x, [0.0, 0.2], atol=1e-7)
    assert qp.result.status == "least_violation"
    s = dynbal.QPSettings()
    s.least_violation = False
    assert dynbal.QPSolver(2, 0, 2, settings=s).solve(np.eye(2), None, **args).status == "infeasible"
    # The least-violation workspace is built at the first need, or up front on request; switching
    # least_violation on after construction works either way.
    later = dynbal.QPSolver(2, 0, 2, settings=s)
    later.settings = dynbal.QPSettings()
    reserved = dynbal.QPSolver(2, 0, 2)
    reserved.reserve_least_violation()
    reserved.reserve_least_violation()  # idempotent
    for solver in (later, reserved):
        r = solver.solve(np.eye(2), None, **args)
        assert r.status == "least_violation"
        assert np.allclose(r.x, [0.0, 0.2], atol=1e-7)


def test_problem_form_keeps_what_is_not_named_changed():
    rng = np.random.default_rng(3)
    n, ne, m = 10, 3, 25
    M = rng.normal(size=(n, n))
    x0 = rng.normal(size=n)
    p = dynbal.QPProblem(n, ne, m)
    assert (p.n, p.n_eq, p.n_ineq) == (n, ne, m)
    assert np.all(p.H == 0) and np.all(p.lower == -np.inf) and np.all(p.ub == np.inf)
    p.H = M @ M.T + np.eye(n)
    p.g[:] = rng.normal(size=n)  # the parts are writable views
    p.A = rng.normal(size=(ne, n))
    p.b[:] = p.A @ x0
    p.C = rng.normal(size=(m, n))
    p.lower[:] = p.C @ x0 - 0.5
    p.upper[:] = p.C @ x0 + 0.5
    kw = dict(A=p.A, b=p.b, C=p.C, lower=p.lower, upper=p.upper)
    qp = dynbal.QPSolver(n, ne, m)
    first = qp.solve(p)
    assert first.status == "optimal"
    assert np.isclose(first.objective, dynbal.QPSolver(n, ne, m).solve(p.H, p.g, **kw).objective, rtol=1e-12)
    # g and the bounds move: named, they give the keyword form's (fresh) answer, warm and cold.
    p.g[:] += 1e-2 * rng.normal(size=n)
    p.upper[:] += 1e-2
    fresh = dynbal.QPSolver(n, ne, m).solve(p.H, p.g, **kw)
    warm = qp.solve(p, changed=["g", "bounds"], warm_start=True)
    assert np.allclose(warm.x, fresh.x, atol=1e-9) and np.isclose(warm.objective, fresh.objective)
    assert np.allclose(qp.solve(p, changed="none").x, fresh.x, atol=1e-9)
    # H changes: named, the answer is the fresh one.
    p.H[0, 0] += 1.0
    fresh = dynbal.QPSolver(n, ne, m).solve(p.H, p.g, **kw)
    assert np.allclose(qp.solve(p, changed=("H",)).x, fresh.x, atol=1e-9)


def test_problem_form_errors():
    p = dynbal.QPProblem(2, 0, 1)
    with pytest.raises(ValueError, match="g must be 2, got 3"):
        p.g = np.zeros(3)
    with pytest.raises(ValueError, match="C must be 1 x 2, got 2 x 2"):
        p.C = np.eye(2)
    qp = dynbal.QPSolver(2, 0, 1)
    with pytest.raises(ValueError, match="unknown part 'x'"):
        qp.solve(p, changed=["g", "x"])
    with pytest.raises(TypeError):
        qp.solve(p, changed=[1])
    qp.solve(p)
    # One row fewer without naming C and the bounds: refused.
    with pytest.raises(ValueError, match="QPChange must include C and Bounds"):
        qp.solve(dynbal.QPProblem(2, 0, 0), changed=["g"])
