"""Property-based tests (hypothesis) of the public functions: random shapes, NaN, inf, huge and
tiny values. Every call returns or raises ValueError/TypeError, never crashes or raises anything
else, and what it returns holds its documented invariants (unit DBM rows, finite torques)."""
import os

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import dynbal
from dynbal.standing import standing_configuration, standing_controller

# Small example counts and no example database: the whole file runs in a few seconds in CI
# (derandomised: the same examples every run; DBM_HYPOTHESIS_EXAMPLES=2000 for a longer, random search).
EXAMPLES = int(os.environ.get("DBM_HYPOTHESIS_EXAMPLES", "60"))
fast = settings(max_examples=EXAMPLES, deadline=None, database=None, derandomize=EXAMPLES <= 60,
                suppress_health_check=[HealthCheck.too_slow])

# Every kind of double: NaN, +-inf, huge (1e308), subnormal (5e-324), zeros and ordinary values.
weird = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, 1e-300, 5e-324, 1e300, -1e300, 1e-9, 1.0, -1.0]),
    st.floats(min_value=-10.0, max_value=10.0),
)
small_shapes = hnp.array_shapes(min_dims=0, max_dims=3, min_side=0, max_side=7)


# Contacts far from their frame's origin or reference point are test_far_reference_point's: here
# the DBMs are computed only of contacts within 10 m, where every drawn shape is a fair hull.
NEAR = 10.0


def arrays(shape=small_shapes, elements=weird):
    return hnp.arrays(np.float64, shape, elements=elements)


def outcome(f, *args, **kwargs):
    """f's result, or None when it rejected the input as documented (ValueError or TypeError)."""
    try:
        return f(*args, **kwargs)
    except (ValueError, TypeError):
        return None


def shaped(shape, extra=None, elements=weird):
    """Arrays of the given shape (mostly weird entries), or of a random shape now and then."""
    exact = arrays(shape, elements)
    return st.one_of(exact, exact, arrays(elements=elements), extra if extra is not None else st.none())


cones = st.builds(
    lambda mu, faces, orientation: outcome(dynbal.FrictionCone, mu, faces, orientation),
    weird,
    st.one_of(st.integers(-3, 40), st.sampled_from([2**31 + 1, -(2**40), 5000])),
    st.sampled_from(["A", "B", "C"]),
)
good_cone = dynbal.FrictionCone(0.7, 6)


@fast
@given(mu=weird, faces=st.integers(-10, 5000), phase=st.one_of(st.none(), weird))
def test_friction_cone(mu, faces, phase):
    cone = outcome(dynbal.FrictionCone, mu, faces, phase=phase)
    if cone is not None:
        assert np.isfinite(cone.face_form()).all()
        assert cone.faces == faces


@fast
@given(
    vertices=shaped((5, 2)),
    points=shaped((2, 2)),
    location=shaped((2,)),
    reference=shaped((3,)),
    cone=cones,
)
def test_contacts_and_balance_matrix(vertices, points, location, reference, cone):
    cone = cone or good_cone
    for make in (
        lambda: dynbal.SurfaceContact(vertices=vertices, cone=cone, reference=reference),
        lambda: dynbal.LineContact(points=points, cone=cone, reference=reference),
        lambda: dynbal.PointContact(cone=cone, location=location, reference=reference),
    ):
        contact = outcome(make)
        if contact is None or max(np.abs(contact.vertices).max(), np.abs(contact.reference).max()) > NEAR:
            continue
        for backend in ("qhull", "cgal"):
            dbm = outcome(dynbal.balance_matrix, contact, backend=backend)
            if dbm is not None:
                assert np.isfinite(dbm.Z).all() and dbm.Z.shape[1] == 6
                np.testing.assert_allclose(np.linalg.norm(dbm.Z, axis=1), 1.0, atol=1e-9)
        outcome(dynbal.balance_matrices, [contact, contact], threads=2)


def test_far_reference_point():
    """A reference point far from the contact (found by test_contacts_and_balance_matrix: Qhull's
    RuntimeError, or lost rows): the DBM has the near reference's rows, and it holds exactly the
    wrenches that are positive combinations of the contact's generators (eq. 11, about that far
    point). Beyond 1e12 times the contact's extent it is refused with ValueError."""
    rng = np.random.default_rng(3)
    sole = [[0.1, 0.05], [-0.1, 0.05], [-0.1, -0.05], [0.1, -0.05]]
    for r in (1e3, 1e6):
        for contact, rows in (
            (dynbal.SurfaceContact(vertices=sole, cone=good_cone, reference=[r, -r, r]), 54),
            (dynbal.PointContact(cone=good_cone, reference=[r, r, -r]), 6),
            (dynbal.PointContact(cone=good_cone, location=[7e8 * r / 1e6, 7e8]), 6),
        ):
            dbm = dynbal.balance_matrix(contact)
            assert dbm.Z.shape[0] == rows
            np.testing.assert_allclose(dbm.reference, contact.reference)
            G = dynbal.wrench_generators(contact)
            inside = G @ rng.uniform(0.1, 1.0, (G.shape[1], 20))
            # Margins, not contains(): its tolerance is relative to |w|, which the far moments
            # dominate. The rows are unit, so margins shrink like 1 / |reference|, but keep their sign.
            for w in inside.T:  # strictly inside: every generator weighted
                assert dbm.margin(w) > 0.0
                if dbm.E.shape[0]:
                    assert np.abs(dbm.E @ w).max() <= 1e-12 * np.abs(w).max()
            pulled = inside.copy()
            pulled[:3] *= -1.0  # a pull: negative normal force with the same moments
            for w in pulled.T:
                assert dbm.margin(w) < 0.0 or (dbm.E.shape[0] and np.abs(dbm.E @ w).max() > 1e-6)
    with pytest.raises(ValueError, match="too far"):
        dynbal.balance_matrix(dynbal.SurfaceContact(vertices=sole, cone=good_cone, reference=[1e154] * 3))


FOOT = dynbal.SurfaceContact(vertices=[[0.1, 0.05], [-0.1, 0.05], [-0.1, -0.05], [0.1, -0.05]], cone=good_cone)
FOOT_DBM = dynbal.balance_matrix(FOOT)


def flat_stance():
    s = dynbal.Stance()
    s.add(FOOT, position=[0, 0.1, 0], name="left", dbm=FOOT_DBM)
    s.add(FOOT, position=[0, -0.1, 0], name="right", dbm=FOOT_DBM)
    return s


@fast
@given(rotation=shaped((3, 3)), position=shaped((3,)), name=st.one_of(st.none(), st.text(max_size=5)))
def test_stance_add(rotation, position, name):
    s = flat_stance()
    before = len(s)
    index = outcome(s.add, dynbal.PointContact(cone=good_cone), rotation=rotation, position=position, name=name)
    assert len(s) == before + (index is not None)  # a rejected add leaves the stance as it was
    if index is not None:
        Z, E = s.composite_matrix()
        assert np.isfinite(Z).all() and np.isfinite(s.contact_matrix([0, 0, 1])).all()


@fast
@given(mass=weird, com=shaped((3,)), acc=shaped((3,)), ldot=shaped((3,)), gravity=shaped((3,)), bound=weird)
def test_motion_checker(mass, com, acc, ldot, gravity, bound):
    checker = dynbal.MotionChecker(flat_stance())
    kwargs = {"mass": mass, "com": com, "com_acc": acc, "angmom_rate": ldot}
    g = {} if gravity is None else {"gravity": gravity}
    check = outcome(checker.check, **kwargs, **g)
    if check is not None:
        assert not np.isnan(check.margin)
        force = mass * (np.asarray(acc, dtype=float) - np.asarray([0, 0, -9.81] if gravity is None else gravity))
        assert check.feasible == (check.margin >= -1e-9 * max(1.0, np.linalg.norm(force)))
    outcome(checker.can_break, "left", **kwargs, **g)
    outcome(checker.com_offset, **kwargs, bound=bound, **g)
    outcome(dynbal.check_motion, flat_stance(), **kwargs, **g)


@fast
@given(mass=weird, coms=shaped((4, 3)), accs=shaped((4, 3), st.none()),
       threads=st.one_of(st.none(), st.integers(-2, 3)))
def test_check_motion_batch(mass, coms, accs, threads):
    batch = outcome(dynbal.check_motion_batch, flat_stance(), mass, coms, accs, threads=threads)
    if batch is not None:
        assert batch.margin.shape == (len(batch),) and not np.isnan(batch.margin).any()


qp_entries = weird


def test_qp_tiny_rows():
    """Rows whose squared norm underflows (found by test_qp_solver: status 'optimal' with x = NaN)
    are refused, naming the row; rows of 1e-150 and zero rows are solved."""
    solver = dynbal.QPSolver(2, 2, 1)
    for name in ("A", "C"):
        parts = {"A": np.eye(2), "b": np.zeros(2), "C": np.ones((1, 2)), "upper": np.ones(1)}
        parts[name] = np.full_like(parts[name], 1e-300)
        with pytest.raises(ValueError, match=f"{name}'s row 0 is not zero"):
            solver.solve(np.eye(2), np.zeros(2), **parts)
    result = solver.solve(np.eye(2), -np.ones(2), A=np.array([[1e-150, 0.0], [0.0, 0.0]]), b=np.zeros(2),
                          C=np.zeros((1, 2)), upper=np.ones(1))
    assert result.status == "optimal"
    np.testing.assert_allclose(result.x, [0.0, 1.0], atol=1e-9)


@fast
@given(
    n=st.integers(-1, 6),
    n_eq=st.integers(-1, 3),
    n_ineq=st.integers(-1, 4),
    data=st.data(),
)
def test_qp_solver(n, n_eq, n_ineq, data):
    solver = outcome(dynbal.QPSolver, n, n_eq, n_ineq)
    if solver is None:
        return
    part = {
        "H": (n, n), "g": (n,), "A": (n_eq, n), "b": (n_eq,), "C": (n_ineq, n),
        "lower": (n_ineq,), "upper": (n_ineq,), "lb": (n,), "ub": (n,),
    }
    kwargs = {k: data.draw(shaped(shape, st.none(), qp_entries), label=k) for k, shape in part.items()}
    H, g = kwargs.pop("H"), kwargs.pop("g")
    result = outcome(solver.solve, H, g, **kwargs, warm_start=data.draw(st.booleans()))
    if result is not None and result.status == "optimal":
        assert np.isfinite(result.x).all()


@pytest.fixture(scope="module")
def controller():
    model = dynbal.Model.humanoid()
    q0 = standing_configuration(model)
    return model, q0, standing_controller(model, q0)


@settings(fast, max_examples=max(1, EXAMPLES * 2 // 3))
@given(data=st.data())
def test_controller_compute(controller, data):
    model, q0, ctrl = controller
    q = data.draw(st.one_of(shaped((model.nq,)), st.just(q0 + 0.0)), label="q")
    if isinstance(q, np.ndarray) and q.shape == (model.nq,) and data.draw(st.booleans()):
        q[3:7] = q0[3:7]  # a unit quaternion, so that the rest of q gets a chance
    v = data.draw(shaped((model.nv,)), label="v")
    out = outcome(ctrl.compute, q, v)
    if out is not None:
        assert np.isfinite(out.tau).all() and np.isfinite(out.wrenches).all()
    # Whatever came before, a good tick still gives a finite answer.
    assert np.isfinite(ctrl.compute(q0, np.zeros(model.nv)).tau).all()
