"""Shared helpers of the Python tests: random contacts and row-set comparison."""
import numpy as np
import pytest
from scipy.spatial import ConvexHull

import dynbal


def unit_rows(M):
    M = np.atleast_2d(np.asarray(M, dtype=float))
    return M / np.linalg.norm(M, axis=1, keepdims=True)


def assert_same_rows(A, B, tol=1e-9):
    """A and B hold the same rows as sets, up to order and positive scale."""
    A, B = unit_rows(A), unit_rows(B)
    assert A.shape == B.shape, f"{A.shape[0]} rows against {B.shape[0]}"
    # distance of every row of A to every row of B; each must have a partner both ways
    D = np.abs(A[:, None, :] - B[None, :, :]).max(axis=2)
    assert D.min(axis=1).max() < tol, f"a row of A has no partner in B ({D.min(axis=1).max():.3g})"
    assert D.min(axis=0).max() < tol, f"a row of B has no partner in A ({D.min(axis=0).max():.3g})"


def random_polygon(rng, npoints=None):
    """Convex hull of random points in a foot-sized box; a few interior points included."""
    while True:
        k = npoints or int(rng.integers(3, 9))
        pts = rng.uniform([-0.15, -0.07], [0.15, 0.07], size=(k, 2))
        hull = ConvexHull(pts)
        if hull.volume > 1e-3:  # avoid slivers: a real sole, not a near-line
            return pts, pts[hull.vertices]


def random_cone(rng, mu=None):
    m = int(rng.integers(3, 9))
    mu = float(rng.uniform(0.2, 1.2)) if mu is None else mu
    return dynbal.FrictionCone(mu=mu, faces=m, phase=float(rng.uniform(0, 2 * np.pi)))


def random_contact(rng, kind):
    cone = random_cone(rng)
    ref = rng.uniform(-0.1, 0.1, size=3)
    if kind == "surface":
        pts, _ = random_polygon(rng)
        return dynbal.SurfaceContact(vertices=pts, cone=cone, reference=ref)
    if kind == "line":
        pts = rng.uniform(-0.15, 0.15, size=(2, 2))
        return dynbal.LineContact(points=pts, cone=cone, reference=ref)
    return dynbal.PointContact(cone=cone, location=rng.uniform(-0.1, 0.1, 2), reference=ref)


@pytest.fixture
def rng():
    return np.random.default_rng(20260214)
