"""Geometry of dynbal checked against independent oracles.

Oracles: closed forms (pyramid fractions, Caron-Pham-Nakamura's rectangle cone), pycddlib's
double description, scipy's NNLS and LP solvers, and the paper's Table 1.
"""
import math

import cdd
import numpy as np
import pytest
from scipy.optimize import linprog, nnls

import dynbal
from dynbal import feet

from conftest import assert_same_rows, random_contact, unit_rows

BACKENDS = ["qhull", "cgal"]
TABLE1_RECT = {4: (16, 32), 6: (54, 50), 8: (80, 132), 10: (178, 186), 12: (240, 328)}


def cone_residual(G, w):
    """Distance from w to the cone spanned by the columns of G (0 inside)."""
    return nnls(G, w)[1]


# ----------------------------------------------------------------------------- pyramid

@pytest.mark.parametrize("m", [3, 4, 5, 8, 12])
@pytest.mark.parametrize("orientation", ["A", "B"])
def test_span_form_edges_follow_eq6(m, orientation):
    mu = 0.7
    U = dynbal.FrictionCone(mu=mu, faces=m, orientation=orientation).span_form()
    shift = 0.5 if orientation == "A" else 1.0  # eq. 6 puts edge i at 2 pi (i - 1/2) / m
    t = 2 * np.pi * (np.arange(1, m + 1) - shift) / m
    expected = np.vstack([mu * np.cos(t), mu * np.sin(t), np.ones(m)])
    assert U.shape == (3, m)
    np.testing.assert_allclose(U, expected, atol=1e-12)


@pytest.mark.parametrize("m", [3, 4, 6, 7, 12])
def test_face_and_span_forms_are_one_pyramid(m, rng):
    cone = dynbal.FrictionCone(mu=0.6, faces=m, phase=0.37)
    U, S = cone.span_form(), cone.face_form()
    assert S.shape == (m, 3)
    np.testing.assert_allclose(np.linalg.norm(S, axis=1), 1.0, atol=1e-12)
    SU = S @ U
    assert SU.min() > -1e-12, "an edge is outside a face"
    on = np.abs(SU) < 1e-12
    assert (on.sum(axis=0) == 2).all(), "each edge lies on exactly two faces"
    assert (on.sum(axis=1) == 2).all(), "each face holds exactly two edges"

    # random forces: face form says inside exactly when edges combine to it (NNLS)
    f = np.column_stack([rng.uniform(-1, 1, (400, 2)), rng.uniform(0.2, 1.5, 400)])
    seen = {True: 0, False: 0}
    for F in f:
        face = (S @ F).min()
        if abs(face) < 1e-6:
            continue  # too close to the surface to call
        inside = face > 0
        assert (cone_residual(U, F) < 1e-9) == inside
        seen[inside] += 1
    assert seen[True] > 20 and seen[False] > 20


@pytest.mark.parametrize("m", range(3, 13))
def test_fractions_closed_form(m):
    for orientation in "AB":
        cone = dynbal.FrictionCone(mu=0.8, faces=m, orientation=orientation)
        # inscribed regular m-gon against the circle, section by section
        assert cone.volume_fraction == pytest.approx(m * math.sin(2 * math.pi / m) / (2 * math.pi), abs=1e-12)
        # the worst tangential direction is the middle of a face
        assert cone.force_fraction == pytest.approx(math.cos(math.pi / m), abs=1e-12)


@pytest.mark.parametrize("m, vol, force", [(4, 63.7, 70.7), (6, 82.7, 86.6), (8, 90.0, 92.4),
                                           (12, 95.5, 96.6)])
def test_fractions_match_table1(m, vol, force):
    # m = 10 is left out: the paper prints 93.6 % where the exact value is 93.549 %
    cone = dynbal.FrictionCone(mu=0.5, faces=m)
    assert round(100 * cone.volume_fraction, 1) == vol
    assert round(100 * cone.force_fraction, 1) == force


# ----------------------------------------------------------------------------- Table 1

@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("m", sorted(TABLE1_RECT))
def test_rectangle_rows_match_table1(backend, m):
    for orientation, expected in zip("AB", TABLE1_RECT[m]):
        cone = dynbal.FrictionCone(mu=0.5, faces=m, orientation=orientation)
        d = dynbal.balance_matrix(dynbal.SurfaceContact(feet.RECTANGLE, cone), backend=backend)
        assert d.Z.shape == (expected, 6)
        assert d.E.shape == (0, 6)
        np.testing.assert_allclose(np.linalg.norm(d.Z, axis=1), 1.0, atol=1e-12)


# ----------------------------------------------------------------------------- cdd oracle

def cdd_cone(G):
    """pycddlib's H-representation of the cone spanned by the columns of G: (A, L) with
    A x >= 0 the inequalities and L x = 0 the equalities."""
    mat = cdd.matrix_from_array([[0.0, *g] for g in G.T], rep_type=cdd.RepType.GENERATOR)
    H = cdd.copy_inequalities(cdd.polyhedron_from_matrix(mat))
    rows = np.array(H.array, dtype=float)
    # a row [b, a] means b + a.x >= 0 (or = 0 for rows in lin_set); b is 0 for a cone
    assert np.abs(rows[:, 0]).max() < 1e-9
    lin = sorted(H.lin_set)
    ineq = [i for i in range(len(rows)) if i not in H.lin_set]
    return rows[ineq, 1:], rows[lin, 1:]


def projector(E):
    if len(E) == 0:
        return np.zeros((6, 6))
    Q, _ = np.linalg.qr(np.asarray(E).T)
    return Q @ Q.T


def assert_facets_of(Z, G):
    """Every row of Z defines a facet of the cone spanned by G, independently of any hull
    code: all generators on its side, and the generators on it span a hyperplane of the
    cone's linear hull. Rows are pairwise distinct."""
    dim = np.linalg.matrix_rank(G)
    scale = np.linalg.norm(G, axis=0)
    for z in Z:
        s = z @ G
        assert s.min() > -1e-12 * scale.max()
        assert np.linalg.matrix_rank(G[:, np.abs(s) < 1e-9 * scale]) == dim - 1
    D = np.abs(Z[:, None, :] - Z[None, :, :]).max(axis=2) + 9 * np.eye(len(Z))
    assert D.min() > 1e-6, "two rows describe the same facet"


@pytest.mark.parametrize("kind, count", [("surface", 40), ("line", 12), ("point", 12)])
def test_dbm_equals_cdd_double_description(kind, count, rng):
    mismatched = 0
    for _ in range(count):
        contact = random_contact(rng, kind)
        d = dynbal.balance_matrix(contact)
        G = dynbal.wrench_generators(contact)
        A, L = cdd_cone(G)
        assert len(d.E) == {"surface": 0, "line": 1, "point": 3}[kind] == len(L)
        # equalities: the same subspace
        P = projector(L)
        np.testing.assert_allclose(projector(d.E), P, atol=1e-9)
        # inequalities are defined up to multiples of the equalities: compare their parts
        # orthogonal to that subspace
        Q = np.eye(6) - P
        Zq, Aq = unit_rows(np.asarray(d.Z) @ Q), unit_rows(A @ Q)
        assert_facets_of(Zq, G)
        # each cdd facet is a DBM row (cdd's floating point is good to about 1e-9 here)
        dist = np.abs(Zq[:, None, :] - Aq[None, :, :]).max(axis=2)
        assert dist.min(axis=0).max() < 1e-8
        # cdd in floating point sometimes loses facets of these nearly degenerate cones
        # (about 1 contact in 150; the rows it misses pass assert_facets_of above, and CGAL's
        # exact predicates find them too), so equal counts are required in most contacts only
        assert len(Zq) >= len(Aq)
        mismatched += len(Zq) != len(Aq)
    assert mismatched <= max(1, count // 10), f"row counts differ in {mismatched} of {count}"


# ----------------------------------------------------------------------------- Theorem 1

@pytest.mark.parametrize("kind", ["surface", "line", "point"])
def test_theorem1_both_ways(kind, rng):
    for _ in range(8):
        contact = random_contact(rng, kind)
        d = dynbal.balance_matrix(contact)
        G = dynbal.wrench_generators(contact)
        Z = np.asarray(d.Z)

        # wrenches made of forces inside the pyramids pass
        for a in rng.exponential(size=(30, G.shape[1])):
            assert d.contains(G @ a)

        # just outside a facet: on the facet, then a step against its normal
        for z in Z:
            on = np.abs(z @ G) < 1e-9 * np.linalg.norm(G, axis=0)
            w = G[:, on] @ rng.uniform(0.5, 1.5, on.sum())
            assert d.contains(w), "a point of the facet must pass"
            out = w - 1e-5 * np.linalg.norm(w) * z
            assert not d.contains(out)
            assert cone_residual(G, out) > 1e-8 * np.linalg.norm(w)

        # random wrenches: passing the DBM <=> rebuilt from vertex forces
        votes = {True: 0, False: 0}
        for a in rng.normal(0.5, 1.0, size=(150, G.shape[1])):
            w = G @ a
            s = max(np.linalg.norm(w), 1e-12)
            margin = min(Z @ w) / s  # G a always meets E w = 0, so Z decides
            if abs(margin) < 1e-6:
                continue
            inside = margin > 0
            assert d.contains(w) == inside
            assert (cone_residual(G, w) < 1e-9 * s) == inside
            votes[inside] += 1
        assert votes[True] > 5 and votes[False] > 5


# ----------------------------------------------------------------------------- CPN 2015

def caron_rows(X, Y, mu):
    """The 16 rows of Caron, Pham, Nakamura (ICRA 2015) on [fx, fy, fz, tx, ty, tz] for a
    2X x 2Y rectangle with a square pyramid of half-aperture mu (|fx|, |fy| <= mu fz)."""
    rows = []
    for s in (1, -1):
        rows += [[-s, 0, mu, 0, 0, 0], [0, -s, mu, 0, 0, 0],
                 [0, 0, Y, -s, 0, 0], [0, 0, X, 0, -s, 0]]
    k = mu * (X + Y)
    for s1 in (1, -1):
        for s2 in (1, -1):
            # tz >= tmin: tz + k fz - s1 (Y fx - mu tx) - s2 (X fy - mu ty) >= 0
            rows.append([-s1 * Y, -s2 * X, k, s1 * mu, s2 * mu, 1])
            # tz <= tmax: k fz - s1 (Y fx + mu tx) - s2 (X fy + mu ty) - tz >= 0
            rows.append([-s1 * Y, -s2 * X, k, -s1 * mu, -s2 * mu, -1])
    return np.array(rows, dtype=float)


@pytest.mark.parametrize("X, Y, mu", [(0.11, 0.05, 0.5), (0.10, 0.07, 0.9), (0.05, 0.12, 0.3)])
@pytest.mark.parametrize("backend", BACKENDS)
def test_rectangle_equals_caron_pham_nakamura(X, Y, mu, backend):
    cone = dynbal.FrictionCone(mu=mu, faces=4, orientation="A")
    rect = dynbal.SurfaceContact([[X, Y], [-X, Y], [-X, -Y], [X, -Y]], cone)
    d = dynbal.balance_matrix(rect, backend=backend)
    assert_same_rows(d.Z, caron_rows(X, Y, mu / math.sqrt(2)), tol=1e-9)


# ----------------------------------------------------------------------------- backends

def test_backends_agree(rng):
    for kind in ["surface"] * 20 + ["line", "point"] * 3:
        contact = random_contact(rng, kind)
        q = dynbal.balance_matrix(contact, backend="qhull")
        c = dynbal.balance_matrix(contact, backend="cgal")
        assert_same_rows(q.Z, c.Z, tol=1e-9)
        np.testing.assert_allclose(projector(q.E), projector(c.E), atol=1e-9)


def test_partial_contacts(rng):
    cone = dynbal.FrictionCone(mu=0.6, faces=6)
    foot = dynbal.SurfaceContact(feet.PENTAGON, cone)
    V = np.asarray(foot.vertices)
    for idx, kind in [([0, 1, 2], "surface"), ([1, 3], "line"), ([4], "point")]:
        part = foot.partial(idx)
        assert part.kind == kind
        np.testing.assert_allclose(np.sort(np.asarray(part.vertices), axis=0),
                                   np.sort(V[idx], axis=0))
        G = dynbal.wrench_generators(part)
        A, L = cdd_cone(G)
        d = dynbal.balance_matrix(part)
        Q = np.eye(6) - projector(L)
        assert_same_rows(np.asarray(d.Z) @ Q, A @ Q)


# ----------------------------------------------------------------------------- stance

def rot(axis, angle):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    K = skew(axis)
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K


def skew(v):
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def two_contacts(location=(0.0, 0.0)):
    cone = dynbal.FrictionCone(mu=0.6, faces=6)
    foot = dynbal.SurfaceContact(feet.PENTAGON, cone, reference=[0.01, -0.02, 0.0])
    hand = dynbal.PointContact(dynbal.FrictionCone(mu=0.4, faces=4), location=list(location))
    R1, p1 = rot([0.1, 0.2, 1], 0.4), np.array([0.1, 0.15, 0.02])
    R2, p2 = rot([1, 0, 0.3], -1.2), np.array([0.4, -0.1, 1.1])
    st = dynbal.Stance()
    st.add(foot, rotation=R1, position=p1, name="foot")
    st.add(hand, rotation=R2, position=p2, name="hand")
    return st, foot, hand, (R1, p1), (R2, p2)


def test_composite_matrix_blocks():
    st, foot, hand, (R1, _), (R2, _) = two_contacts()
    assert st.layout == [("foot", 0, 6), ("hand", 6, 3)]
    assert st.wrench_size == 9 and st.names == ["foot", "hand"]
    Z, E = st.composite_matrix()
    Z1 = np.asarray(dynbal.balance_matrix(foot).Z)
    B1 = np.zeros((6, 6))
    B1[:3, :3] = B1[3:, 3:] = R1.T
    S2 = hand.cone.face_form()  # a point carries its force alone: its pyramid rows
    expected = np.zeros((len(Z1) + len(S2), 9))
    expected[:len(Z1), :6] = Z1 @ B1
    expected[len(Z1):, 6:] = S2 @ R2.T
    assert_same_rows(Z, expected, tol=1e-9)
    assert E.shape == (0, 9)
    without = st.without("hand")
    assert without.names == ["foot"] and without.wrench_size == 6


def world_wrenches(st, foot, hand, frames, rng):
    """Random valid contact wrenches, in contact frames and stacked in the world."""
    (R1, _), (R2, _) = frames
    w = dynbal.wrench_generators(foot) @ rng.exponential(size=dynbal.wrench_generators(foot).shape[1])
    f = hand.cone.span_form() @ rng.exponential(size=hand.cone.faces)
    return np.concatenate([R1 @ w[:3], R1 @ w[3:], R2 @ f])


def test_composite_accepts_valid_world_wrenches(rng):
    st, foot, hand, *frames = two_contacts()
    Z, _ = st.composite_matrix()
    for _ in range(50):
        F = world_wrenches(st, foot, hand, frames, rng)
        assert (Z @ F).min() > -1e-9 * np.linalg.norm(F)


@pytest.mark.parametrize("location", [
    (0.0, 0.0),
    (0.05, 0.02),
])
def test_contact_matrix_sums_moments(location, rng):
    st, foot, hand, (R1, p1), (R2, p2) = two_contacts(location)
    com = np.array([0.2, 0.05, 0.9])
    G = st.contact_matrix(com)
    assert G.shape == (6, 9)
    r1 = p1 + R1 @ np.asarray(foot.reference)              # foot moment taken about this
    r2 = p2 + R2 @ np.array([location[0], location[1], 0.0])  # the hand force acts here
    for _ in range(5):
        F = rng.normal(size=9)
        f1, m1, f2 = F[:3], F[3:6], F[6:]
        total = np.concatenate([f1 + f2, np.cross(r1 - com, f1) + m1 + np.cross(r2 - com, f2)])
        np.testing.assert_allclose(G @ F, total, atol=1e-12)


# ----------------------------------------------------------------------------- yaw torque

def yaw_by_lp(contact, cop, ft, fz):
    """min and max of the normal moment Mz (about the frame origin) over vertex forces inside
    their pyramids summing to (ft, fz) with their centre of pressure at cop."""
    U = contact.cone.span_form()
    V = np.asarray(contact.vertices)
    A_eq, tz = [], []
    for x, y in V:
        r = np.array([x, y, 0.0])
        M = np.cross(r, U.T).T                       # moments of the edges about the origin
        A_eq.append(np.vstack([U, M[:2]]))
        tz.append(M[2])
    A_eq, tz = np.hstack(A_eq), np.concatenate(tz)
    px, py = cop
    b_eq = [ft[0], ft[1], fz, py * fz, -px * fz]   # a force at the CoP has these moments
    out = []
    for sign in (1, -1):
        res = linprog(sign * tz, A_eq=A_eq, b_eq=b_eq, bounds=(0, None), method="highs")
        if res.status == 2:
            return math.nan, math.nan
        assert res.status == 0
        out.append(sign * res.fun)
    return out[0], out[1]


@pytest.mark.parametrize("vertices, m, ft", [(feet.RECTANGLE, 4, (0.0, 0.0)),
                                             (feet.RECTANGLE, 8, (0.5, 0.0)),
                                             (feet.PENTAGON, 6, (0.3, -0.2)),
                                             (feet.PENTAGON, 12, (0.5, 0.5))])
def test_yaw_torque_range_matches_lp(vertices, m, ft, rng):
    contact = dynbal.SurfaceContact(vertices, dynbal.FrictionCone(mu=0.9, faces=m))
    d = dynbal.balance_matrix(contact)
    fz = 1.3
    cops = np.vstack([rng.uniform([-0.13, -0.06], [0.15, 0.07], (12, 2)), [[0.0, 0.0], [0.3, 0.0]]])
    lo, hi = dynbal.yaw_torque_range(d, cops, tangential_force=list(ft), normal_force=fz)
    feasible = 0
    for c, l, h in zip(cops, lo, hi):
        ref_l, ref_h = yaw_by_lp(contact, c, ft, fz)
        if math.isnan(ref_l):
            assert math.isnan(l) and math.isnan(h), f"CoP {c} is impossible"
        else:
            feasible += 1
            assert l == pytest.approx(ref_l, abs=1e-7) and h == pytest.approx(ref_h, abs=1e-7)
    assert feasible >= 3
    assert math.isnan(hi[-1])  # (0.3, 0) is off the sole


# ----------------------------------------------------------------------------- bad input

CONE = dynbal.FrictionCone(mu=0.5, faces=4)


@pytest.mark.parametrize("make", [
    lambda: dynbal.FrictionCone(mu=0.0, faces=4),
    lambda: dynbal.FrictionCone(mu=-0.5, faces=4),
    lambda: dynbal.FrictionCone(mu=math.nan, faces=4),
    lambda: dynbal.FrictionCone(mu=math.inf, faces=4),
    lambda: dynbal.FrictionCone(mu=0.5, faces=2),
    lambda: dynbal.FrictionCone(mu=0.5, faces=4, orientation="C"),
    lambda: dynbal.FrictionCone(mu=0.5, faces=4, phase=math.nan),
    lambda: dynbal.SurfaceContact([[0, 0], [1, 0], [0, math.nan]], CONE),
    lambda: dynbal.SurfaceContact([[0, 0], [1, 0], [0, math.inf]], CONE),
    lambda: dynbal.SurfaceContact([[0, 0], [1, 0]], CONE),
    lambda: dynbal.SurfaceContact([[0, 0], [1, 1], [2, 2], [3, 3]], CONE),
    lambda: dynbal.SurfaceContact([[0.1, 0.1]] * 3, CONE),
    lambda: dynbal.SurfaceContact(feet.RECTANGLE, CONE, reference=[0, math.nan, 0]),
    lambda: dynbal.LineContact([[0.1, 0.2], [0.1, 0.2]], CONE),
    lambda: dynbal.PointContact(CONE, location=[math.nan, 0]),
    lambda: dynbal.balance_matrix(dynbal.SurfaceContact(feet.RECTANGLE, CONE), backend="lrs"),
    lambda: dynbal.Stance(backend="cdd"),
    lambda: dynbal.SurfaceContact(feet.RECTANGLE, CONE).partial([0, 9]),
    lambda: dynbal.SurfaceContact(feet.RECTANGLE, CONE).partial([]),
], ids=lambda f: "")
def test_bad_values_raise_value_error(make):
    with pytest.raises(ValueError):
        make()


@pytest.mark.parametrize("make", [
    lambda: dynbal.SurfaceContact([[0, 0, 0], [1, 0, 0], [0, 1, 0]], CONE),
    lambda: dynbal.SurfaceContact("not points", CONE),
    lambda: dynbal.SurfaceContact(feet.RECTANGLE, None),
    lambda: dynbal.LineContact([[0, 0], [1, 0], [2, 0]], CONE),
    lambda: dynbal.balance_matrix("rectangle"),
    lambda: dynbal.balance_matrix(dynbal.SurfaceContact(feet.RECTANGLE, CONE)).contains([1, 2, 3]),
])
def test_bad_shapes_raise_type_error(make):
    with pytest.raises(TypeError):
        make()


def test_stance_rejects_bad_input():
    foot = dynbal.SurfaceContact(feet.RECTANGLE, CONE)
    st = dynbal.Stance()
    for R in (np.diag([1.0, 1.0, 2.0]), np.diag([1.0, 1.0, -1.0]), np.full((3, 3), math.nan),
              rot([0, 0, 1], 0.3) + 1e-6):
        with pytest.raises(ValueError):
            st.add(foot, rotation=R, position=[0, 0, 0], name="left")
    with pytest.raises(ValueError):
        st.add(foot, rotation=np.eye(3), position=[0, math.nan, 0], name="left")
    with pytest.raises(TypeError):
        st.add(foot, rotation=np.eye(2), position=[0, 0, 0], name="left")
    assert len(st) == 0, "a rejected contact must not be added"
    st.add(foot, rotation=np.eye(3), position=[0, 0, 0], name="left")
    with pytest.raises(ValueError):
        st.add(foot, rotation=np.eye(3), position=[0, 0, 0], name="left")
    with pytest.raises(ValueError):
        st.without("right")
    with pytest.raises(ValueError):
        st.contact_matrix([math.nan, 0, 0])
    d = dynbal.balance_matrix(foot)
    with pytest.raises(ValueError):
        d.contains([0, 0, 1, 0, 0, math.nan])
    with pytest.raises(ValueError):
        dynbal.yaw_torque_range(d, np.zeros((1, 2)), normal_force=-1.0)


def test_set_placement_and_row_range():
    cone = dynbal.FrictionCone(mu=0.6, faces=4)
    foot = dynbal.SurfaceContact(vertices=[[0.1, 0.05], [-0.1, 0.05], [-0.1, -0.05], [0.1, -0.05]], cone=cone)
    hand = dynbal.PointContact(cone=cone)
    s = dynbal.Stance()
    s.add(foot, name="left")
    s.add(hand, position=[0.3, 0.2, 1.0], name="hand")
    s.add(dynbal.LineContact(points=[[0.1, 0.0], [-0.1, 0.0]], cone=cone), name="edge")
    R = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    s.set_placement("hand", R, [0.5, -0.1, 1.2])
    s.set_placement(0, np.eye(3), [0.0, 0.1, 0.0])
    # oracle: a stance built afresh at the new placements
    fresh = dynbal.Stance()
    fresh.add(foot, position=[0.0, 0.1, 0.0], name="left")
    fresh.add(hand, rotation=R, position=[0.5, -0.1, 1.2], name="hand")
    fresh.add(dynbal.LineContact(points=[[0.1, 0.0], [-0.1, 0.0]], cone=cone), name="edge")
    np.testing.assert_array_equal(s.composite_matrix().Z, fresh.composite_matrix().Z)
    np.testing.assert_array_equal(s.contact_matrix([0, 0, 1]), fresh.contact_matrix([0, 0, 1]))
    rows = [s.row_range(name) for name in ("left", "hand", "edge")]
    assert [(r.wrench_offset, r.wrench_size) for r in rows] == [(0, 6), (6, 3), (9, 6)]
    assert [r.inequality_offset for r in rows] == [0, rows[0].inequality_count, rows[0].inequality_count + 4]
    assert rows[1].inequality_count == 4 and rows[2].equality_count == 1 and rows[2].equality_offset == 0
    assert s.row_range(2).inequality_offset == rows[2].inequality_offset
    with pytest.raises(ValueError, match="rotation of contact 'hand'"):
        s.set_placement("hand", 2 * np.eye(3), [0, 0, 0])
    with pytest.raises(ValueError, match="out of range"):
        s.row_range(5)
    with pytest.raises(ValueError, match="knee"):
        s.set_placement("knee", np.eye(3), [0, 0, 0])


def test_contact_from_site():
    model = dynbal.Model.humanoid()
    cone = dynbal.FrictionCone(mu=0.8, faces=4)
    for site in model.contact_sites:
        c = dynbal.Contact.from_site(site, cone)
        n = len(site.vertices)
        assert c.kind == ("point" if n == 1 else "line" if n == 2 else "surface")
        if n >= 3:
            assert len(c.vertices) == n  # the sites are convex: every vertex is a corner
