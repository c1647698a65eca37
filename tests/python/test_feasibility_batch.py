"""check_motion_batch and balance_matrices: each entry equals the single call (a fresh
MotionChecker's check, balance_matrix), whatever the thread count; numpy arrays out; bad input
raises ValueError naming the argument. The single calls themselves are checked against HiGHS and
pycddlib in test_feasibility.py and test_geometry.py."""
import numpy as np
import pytest
from test_feasibility import flat_feet, random_stance

import dynbal

from conftest import random_contact


def random_demands(rng, n):
    coms = np.column_stack([rng.uniform(-0.3, 0.3, n), rng.uniform(-0.3, 0.3, n), rng.uniform(0.5, 1.1, n)])
    return coms, rng.normal(scale=3.0, size=(n, 3)), rng.normal(scale=10.0, size=(n, 3))


def test_batch_equals_single_checks(rng):
    for _ in range(6):
        st = random_stance(rng)
        coms, accs, ldots = random_demands(rng, 25)
        mass = float(rng.uniform(20, 90))
        batches = [dynbal.check_motion_batch(st, mass, coms, accs, ldots, threads=t) for t in (1, 2, None)]
        for i in range(len(coms)):
            single = dynbal.MotionChecker(st).check(mass=mass, com=coms[i], com_acc=accs[i], angmom_rate=ldots[i])
            for b in batches:
                assert b.margin[i] == single.margin
                assert b.feasible[i] == single.feasible
                assert b.status[i] == single.status
                np.testing.assert_array_equal(b.wrenches[i], single.wrenches)
        warm = dynbal.check_motion_batch(st, mass, coms, accs, ldots, threads=2, warm_start=True)
        np.testing.assert_array_equal(warm.feasible, batches[0].feasible)
        finite = np.isfinite(batches[0].margin)
        np.testing.assert_allclose(warm.margin[finite], batches[0].margin[finite], rtol=1e-9, atol=1e-9 * mass * 10)
        b = batches[0]
        assert len(b) == 25 and b.feasible.dtype == bool and b.margin.shape == (25,)
        assert b.wrenches.shape == (25, st.wrench_size)


def test_batch_on_flat_feet():
    """Rest is feasible; 6 m/s^2 forward on mu = 0.5 is not (|a| / g = 0.61 > mu); a CoM outside
    the soles is not; the rest wrench holds the weight."""
    st = flat_feet()
    coms = [[0, 0, 0.9], [0, 0, 0.9], [0.5, 0, 0.9]]
    accs = [[0, 0, 0], [6.0, 0, 0], [0, 0, 0]]
    b = dynbal.check_motion_batch(st, 60.0, coms, accs)  # angmom_rates=None: zeros
    np.testing.assert_array_equal(b.feasible, [True, False, False])
    assert b.margin[0] > 0 > b.margin[1]
    assert b.wrenches[0, 2] + b.wrenches[0, 8] == pytest.approx(60 * 9.81, rel=1e-9)
    empty = dynbal.check_motion_batch(st, 60.0, np.zeros((0, 3)))
    assert len(empty) == 0 and empty.wrenches.shape == (0, 12)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"coms": np.zeros((4, 2))}, "coms must be N x 3"),
        ({"coms": np.zeros(3)}, "coms must be N x 3"),
        ({"com_accs": np.zeros((3, 3))}, "com_accs must be 4 x 3"),
        ({"angmom_rates": np.zeros((4, 4))}, "angmom_rates must be 4 x 3"),
        ({"coms": np.full((4, 3), np.nan)}, "coms must be finite"),
        ({"com_accs": np.full((4, 3), np.inf)}, "com_accs must be finite"),
        ({"mass": -1.0}, "mass"),
        ({"mass": np.nan}, "mass"),
        ({"threads": -1}, "threads must be >= 0"),
        ({"gravity": [0, 0, np.nan]}, "gravity"),
        ({"tolerance": 0.0}, "tolerance"),
    ],
)
def test_batch_bad_input(kwargs, message):
    args = {"mass": 60.0, "coms": np.zeros((4, 3)), "com_accs": np.zeros((4, 3)), "angmom_rates": np.zeros((4, 3))}
    args.update(kwargs)
    with pytest.raises(ValueError, match=message):
        dynbal.check_motion_batch(flat_feet(), **args)


def test_batch_bad_types():
    with pytest.raises(TypeError):
        dynbal.check_motion_batch(flat_feet(), 60.0, "not an array")
    with pytest.raises(TypeError):
        dynbal.check_motion_batch(flat_feet(), 60.0, np.zeros((2, 3)), threads=1.5)
    with pytest.raises(ValueError, match="no contacts"):
        dynbal.check_motion_batch(dynbal.Stance(), 60.0, np.zeros((2, 3)))


def test_balance_matrices_equal_single_calls(rng):
    contacts = [random_contact(rng, kind) for kind in ("surface", "line", "point") * 5]
    for backend in ("qhull", "cgal"):
        for threads in (1, 3, None):
            dbms = dynbal.balance_matrices(contacts, backend=backend, threads=threads)
            assert len(dbms) == len(contacts)
            for c, b in zip(contacts, dbms):
                single = dynbal.balance_matrix(c, backend=backend)
                np.testing.assert_array_equal(b.Z, single.Z)
                np.testing.assert_array_equal(b.E, single.E)
    assert dynbal.balance_matrices([]) == []
    with pytest.raises(ValueError, match="threads must be >= 0"):
        dynbal.balance_matrices(contacts, threads=-3)
    with pytest.raises(ValueError, match="backend"):
        dynbal.balance_matrices(contacts, backend="nope")
    with pytest.raises(TypeError):
        dynbal.balance_matrices([contacts[0], "no contact"])
