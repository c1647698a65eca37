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
    assert inf.status == "infeasible"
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
