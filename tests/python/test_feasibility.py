"""Motion feasibility (paper section 3) against scipy's HiGHS, plus the documented stances.

The margin program is   max t  s.t.  G_C F = [m (a - g); dL/dt],  Ebar F = 0,  Zbar F >= t,
t <= max(1, |m (a - g)|);  LP 19 (feasibility) holds exactly when t* >= 0.
"""
import math

import numpy as np
import pytest
from scipy.optimize import linprog

import dynbal
from dynbal import feet

from conftest import random_contact

G0 = np.array([0.0, 0.0, -9.81])


def rot(axis, angle):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K


def demand(mass, acc, ldot, g=G0):
    return np.concatenate([mass * (np.asarray(acc) - g), ldot])


def highs_margin(st, mass, com, acc, ldot):
    """Reference margin by HiGHS: (t*, F) or (None, None) when the equalities cannot hold."""
    cm = st.composite_matrix()
    Z, E = cm.Z, cm.E
    G = st.contact_matrix(com)
    w = st.wrench_size
    W = demand(mass, acc, ldot)
    cap = max(1.0, np.linalg.norm(W[:3]))
    c = np.zeros(w + 1)
    c[-1] = -1
    Aeq = np.vstack([np.hstack([G, np.zeros((6, 1))]), np.hstack([E, np.zeros((E.shape[0], 1))])])
    beq = np.concatenate([W, np.zeros(E.shape[0])])
    Aub = np.hstack([-Z, np.ones((Z.shape[0], 1))])
    r = linprog(c, A_ub=Aub, b_ub=np.zeros(Z.shape[0]), A_eq=Aeq, b_eq=beq,
                bounds=[(None, None)] * w + [(None, cap)], method="highs")
    if r.status == 2:
        return None, None
    assert r.status == 0, r.message
    return -r.fun, r.x[:w]


def highs_lp19(st, mass, com, acc, ldot):
    """LP 19 itself: is there F with G_C F = W, Ebar F = 0, Zbar F >= 0?"""
    cm = st.composite_matrix()
    G = st.contact_matrix(com)
    w = st.wrench_size
    r = linprog(np.zeros(w), A_ub=-cm.Z, b_ub=np.zeros(cm.Z.shape[0]),
                A_eq=np.vstack([G, cm.E]), b_eq=np.concatenate([demand(mass, acc, ldot), np.zeros(cm.E.shape[0])]),
                bounds=[(None, None)] * w, method="highs")
    assert r.status in (0, 2), r.message
    return r.status == 0


def random_stance(rng):
    st = dynbal.Stance()
    k = int(rng.integers(1, 5))
    for i in range(k):
        kind = ("surface", "line", "point")[int(rng.integers(0, 3))]
        contact = random_contact(rng, kind)
        # Normals within 60 degrees of vertical, contacts spread around the origin.
        R = rot(rng.normal(size=3), rng.uniform(0, math.pi / 3))
        p = np.array([rng.uniform(-0.4, 0.4), rng.uniform(-0.4, 0.4), rng.uniform(0, 0.8)])
        st.add(contact, rotation=R, position=p, name=f"c{i}")
    return st


def test_margin_and_lp19_agree_with_highs(rng):
    verdicts = {True: 0, False: 0}
    for trial in range(150):
        st = random_stance(rng)
        mass = float(rng.uniform(20, 100))
        com = np.array([rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), rng.uniform(0.5, 1.2)])
        acc = rng.normal(size=3) * 2.0
        ldot = rng.normal(size=3) * 5.0
        chk = dynbal.check_motion(st, mass=mass, com=com, com_acc=acc, angmom_rate=ldot)
        ref, _ = highs_margin(st, mass, com, acc, ldot)
        scale = max(1.0, np.linalg.norm(mass * (acc - G0)))
        if ref is None:
            assert not chk.feasible and chk.margin == -math.inf, trial
            assert not highs_lp19(st, mass, com, acc, ldot)
            continue
        assert chk.status == "optimal"
        assert abs(chk.margin - ref) <= 1e-6 * scale, (trial, chk.margin, ref)
        if abs(ref) > 1e-6 * scale:
            assert chk.feasible == (ref > 0), trial
            assert chk.feasible == highs_lp19(st, mass, com, acc, ldot), trial
        verdicts[chk.feasible] += 1
        # The wrenches achieve the margin and the demanded wrench.
        cm = st.composite_matrix()
        F = chk.wrenches
        assert F.shape == (st.wrench_size,)
        assert np.allclose(st.contact_matrix(com) @ F, demand(mass, acc, ldot), atol=1e-6 * scale)
        if cm.E.shape[0]:
            assert np.abs(cm.E @ F).max() <= 1e-6 * scale
        assert (cm.Z @ F).min() >= chk.margin - 1e-6 * scale
    assert verdicts[True] > 10 and verdicts[False] > 10, verdicts


def test_can_break_matches_the_stance_without_the_contact(rng):
    for trial in range(40):
        st = random_stance(rng)
        if len(st) < 2:
            continue
        com = np.array([0.0, 0.0, 0.9])
        name = st.names[int(rng.integers(0, len(st)))]
        got = dynbal.can_break(st, name, mass=60.0, com=com, com_acc=[0, 0, 0], angmom_rate=[0, 0, 0])
        ref, _ = highs_margin(st.without(name), 60.0, com, np.zeros(3), np.zeros(3))
        if ref is not None and abs(ref) < 1e-6 * 600:
            continue  # on the boundary
        assert got == (ref is not None and ref > 0), trial


def offset_lp(st, mass, com, acc, ldot, bound, direction):
    """HiGHS on eq. 21 with the box |delta_i| <= bound: min direction'delta over (F, delta);
    returns the minimum, or None when no delta in the box makes the motion feasible."""
    cm = st.composite_matrix()
    Z, E = cm.Z, cm.E
    G = st.contact_matrix(com)
    w = st.wrench_size
    W = demand(mass, acc, ldot)
    f = W[:3]
    cross = np.array([[0, -f[2], f[1]], [f[2], 0, -f[0]], [-f[1], f[0], 0]])
    A = np.vstack([np.hstack([G, np.vstack([np.zeros((3, 3)), cross])]), np.hstack([E, np.zeros((E.shape[0], 3))])])
    b = np.concatenate([W, np.zeros(E.shape[0])])
    c = np.concatenate([np.zeros(w), direction])
    r = linprog(c, A_ub=np.hstack([-Z, np.zeros((Z.shape[0], 3))]), b_ub=np.zeros(Z.shape[0]), A_eq=A, b_eq=b,
                bounds=[(None, None)] * w + [(-bound, bound)] * 3, method="highs")
    if r.status == 2:
        return None
    assert r.status == 0, r.message
    return r.fun


def flat_feet(mu=0.5):
    st = dynbal.Stance()
    foot = dynbal.SurfaceContact(vertices=feet.rectangle(0.22, 0.10), cone=dynbal.FrictionCone(mu=mu, faces=4))
    st.add(foot, rotation=np.eye(3), position=[0, 0.1, 0], name="left_foot")
    st.add(foot, rotation=np.eye(3), position=[0, -0.1, 0], name="right_foot")
    return st


def test_com_offset_is_the_smallest_shift(rng):
    """Verdict by HiGHS (eq. 21 as an LP); minimality by the projection certificate: delta* is
    the point of the convex set S of admissible shifts nearest 0 exactly when
    min over S of delta*' delta equals |delta*|^2 (an LP, again by HiGHS)."""
    st = flat_feet()
    seen = {True: 0, False: 0}
    for trial in range(40):
        com = np.array([rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6), rng.uniform(0.6, 1.0)])
        acc = np.array([rng.uniform(-2, 2), rng.uniform(-2, 2), 0.0])
        bound = 0.3 if trial % 3 == 0 else 10.0
        off = dynbal.com_offset(st, mass=70.0, com=com, com_acc=acc, angmom_rate=[0, 0, 0], bound=bound)
        reachable = offset_lp(st, 70.0, com, acc, np.zeros(3), bound, np.zeros(3)) is not None
        assert off.feasible == reachable, trial
        seen[off.feasible] += 1
        if not off.feasible:
            assert np.all(off.delta == 0)
            continue
        d = off.delta
        assert np.abs(d).max() <= bound + 1e-9
        moved = dynbal.check_motion(st, mass=70.0, com=com + d, com_acc=acc, angmom_rate=[0, 0, 0])
        assert moved.margin >= -1e-6 * 700, trial
        lowest = offset_lp(st, 70.0, com, acc, np.zeros(3), bound, d)
        assert lowest >= d @ d - 1e-7, (trial, lowest, d @ d)
    assert seen[True] > 5 and seen[False] > 2, seen


def test_flat_double_support():
    st = flat_feet()
    chk = dynbal.check_motion(st, mass=70.0, com=[0, 0, 0.9], com_acc=[0, 0, 0], angmom_rate=[0, 0, 0])
    assert chk.feasible and chk.margin > 0
    assert chk.wrenches.shape == (12,)
    assert not dynbal.check_motion(st, mass=70.0, com=[0, 0, 0.9], com_acc=[6, 0, 0], angmom_rate=[0, 0, 0]).feasible
    # Stepping: either foot can be lifted once the CoM is over the other one.
    assert dynbal.can_break(st, "left_foot", mass=70.0, com=[0, -0.1, 0.9], com_acc=[0, 0, 0], angmom_rate=[0, 0, 0])
    assert not dynbal.can_break(st, "right_foot", mass=70.0, com=[0, -0.1, 0.9], com_acc=[0, 0, 0],
                                angmom_rate=[0, 0, 0])
    # gravity can be given: on the Moon a 6 m/s^2 push is even less feasible, weightless nothing is
    assert not dynbal.check_motion(st, mass=70.0, com=[0, 0, 0.9], com_acc=[6, 0, 0], angmom_rate=[0, 0, 0],
                                   gravity=[0, 0, -1.62]).feasible


def slope_with_ledge(hands=True, right_hand_mu=1.0):
    """Section 5.2 in this geometry: a 45-degree slope rising along +x (the plane z = x) under
    both feet (mu = 0.8 < tan 45, so they slide alone), a horizontal ledge at z = 0.9 m,
    0.45 m ahead, under both hands (point contacts at y = +-0.3 m; left mu = 1.0, right mu =
    right_hand_mu). CoM at (0.15, 0, 0.75)."""
    st = dynbal.Stance()
    foot = dynbal.SurfaceContact(vertices=feet.rectangle(0.22, 0.10), cone=dynbal.FrictionCone(mu=0.8, faces=4))
    R = rot([0, 1, 0], -math.pi / 4)
    st.add(foot, rotation=R, position=[0, 0.1, 0], name="left_foot")
    st.add(foot, rotation=R, position=[0, -0.1, 0], name="right_foot")
    if hands:
        st.add(dynbal.PointContact(cone=dynbal.FrictionCone(mu=1.0, faces=4)), rotation=np.eye(3),
               position=[0.45, 0.3, 0.9], name="left_hand")
        st.add(dynbal.PointContact(cone=dynbal.FrictionCone(mu=right_hand_mu, faces=4)), rotation=np.eye(3),
               position=[0.45, -0.3, 0.9], name="right_hand")
    return st


def test_slope_stance_of_section_5_2():
    kw = dict(mass=70.0, com=[0.15, 0, 0.75], com_acc=[0, 0, 0], angmom_rate=[0, 0, 0])
    assert not dynbal.check_motion(slope_with_ledge(hands=False), **kw).feasible
    assert dynbal.check_motion(slope_with_ledge(), **kw).feasible
    patch = slope_with_ledge(right_hand_mu=0.2)
    assert dynbal.check_motion(patch, **kw).feasible
    assert not dynbal.can_break(patch, "left_hand", **kw)   # the slippery hand alone cannot hold
    assert dynbal.can_break(patch, "right_hand", **kw)      # the good hand alone can
    for name in ("left_hand", "right_hand"):
        ref, _ = highs_margin(patch.without(name), 70.0, np.array(kw["com"]), np.zeros(3), np.zeros(3))
        assert (ref > 0) == dynbal.can_break(patch, name, **kw)


def test_motion_checker_object_reuses_its_workspace():
    st = slope_with_ledge(right_hand_mu=0.2)
    checker = dynbal.MotionChecker(st)
    kw = dict(mass=70.0, com=[0.15, 0, 0.75])
    first = checker.check(**kw)
    for a in np.linspace(0, 0.5, 6):
        again = checker.check(com_acc=[a, 0, 0], **kw)
        fresh = dynbal.check_motion(st, com_acc=[a, 0, 0], angmom_rate=[0, 0, 0], **kw)
        assert again.feasible == fresh.feasible
        assert abs(again.margin - fresh.margin) <= 1e-6 * 700
    assert checker.can_break("right_hand", **kw) and not checker.can_break("left_hand", **kw)
    assert first.feasible



def test_checker_follows_a_changing_demand(rng):
    """One MotionChecker per stance through repeated, drifting and jumping demands (the warm
    paths: the previous active set kept, or the solver restarted from it), and with each
    contact broken: every margin against HiGHS."""
    for trial in range(25):
        st = random_stance(rng)
        checker = dynbal.MotionChecker(st)
        mass = float(rng.uniform(20, 100))
        com = np.array([rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), rng.uniform(0.5, 1.2)])
        acc, ldot = rng.normal(size=3), rng.normal(size=3)
        for step in range(12):
            if step % 4 == 0:
                acc, ldot = rng.normal(size=3) * 2.0, rng.normal(size=3) * 5.0
            elif step % 4 != 2:
                acc = acc + 0.01 * rng.normal(size=3)
                com = com + 0.005 * rng.normal(size=3)
            scale = max(1.0, np.linalg.norm(mass * (acc - G0)))
            chk = checker.check(mass=mass, com=com, com_acc=acc, angmom_rate=ldot)
            ref, _ = highs_margin(st, mass, com, acc, ldot)
            if ref is None:
                assert not chk.feasible and chk.margin == -math.inf, (trial, step)
            else:
                assert abs(chk.margin - ref) <= 1e-6 * scale, (trial, step, chk.margin, ref)
                assert np.allclose(st.contact_matrix(com) @ chk.wrenches, demand(mass, acc, ldot), atol=1e-6 * scale)
            if len(st) > 1 and step % 3 == 1:
                name = st.names[int(rng.integers(0, len(st)))]
                broken = checker.check_without(name, mass=mass, com=com, com_acc=acc, angmom_rate=ldot)
                ref, _ = highs_margin(st.without(name), mass, com, acc, ldot)
                if ref is None:
                    assert broken.margin == -math.inf, (trial, step, name)
                else:
                    assert abs(broken.margin - ref) <= 1e-6 * scale, (trial, step, name, broken.margin, ref)


def test_vector_arguments_accept_any_3_sequence():
    """com, com_acc, angmom_rate and gravity: float64 arrays are read directly, lists and tuples
    of numbers too, anything else numpy converts; all give the same answer."""
    st = flat_feet()
    checker = dynbal.MotionChecker(st)
    ref = checker.check(mass=70.0, com=np.array([0.01, 0.02, 0.9]), com_acc=np.array([0.5, 0.0, 0.0]))
    strided = np.array([0.01, -1.0, 0.02, -1.0, 0.9, -1.0])[::2]
    for com in ([0.01, 0.02, 0.9], (0.01, 0.02, 0.9), strided, strided[::-1][::-1],
                np.array([[0.01], [0.02], [0.9]]), np.array([0.01, 0.02, 0.9], dtype=">f8")):
        for acc in ([0.5, 0, 0], (0.5, 0.0, 0), np.array([0.5, 0, 0], dtype=np.float32), np.array([1, 0, 0]) * 0.5):
            got = checker.check(mass=70.0, com=com, com_acc=acc, angmom_rate=[0, 0, 0], gravity=(0, 0, -9.81))
            assert got.feasible == ref.feasible
            assert abs(got.margin - ref.margin) <= 1e-9 * 700, (com, acc)
    assert dynbal.check_motion(st, mass=70.0, com=[0.01, 0.02, 0.9], com_acc=[0.5, 0, 0]).margin == \
        pytest.approx(ref.margin, abs=1e-6)
    for bad in ([0.0, 0.9], [0, 0, 0.9, 0], np.zeros(4), "abc", None, [0, "x", 1]):
        with pytest.raises(TypeError):
            checker.check(mass=70.0, com=bad)
    with pytest.raises(ValueError, match="com must be finite"):
        checker.check(mass=70.0, com=(0, math.inf, 0.9))
    with pytest.raises(TypeError):
        checker.check(70.0, [0, 0, 0.9])  # keyword-only
    with pytest.raises(TypeError):
        checker.check(mass=70.0, com=[0, 0, 0.9], acc=[0, 0, 0])  # unknown keyword

@pytest.mark.parametrize("kwargs, message", [
    (dict(mass=0.0), "mass must be finite and > 0"),
    (dict(mass=-1.0), "mass must be finite and > 0"),
    (dict(mass=math.nan), "mass must be finite and > 0"),
    (dict(com=[0, math.nan, 0.9]), "com must be finite"),
    (dict(com_acc=[math.inf, 0, 0]), "com_acc must be finite"),
    (dict(angmom_rate=[0, 0, math.nan]), "angmom_rate must be finite"),
])
def test_bad_input_raises_value_error(kwargs, message):
    st = flat_feet()
    args = dict(mass=70.0, com=[0, 0, 0.9], com_acc=[0, 0, 0], angmom_rate=[0, 0, 0])
    args.update(kwargs)
    with pytest.raises(ValueError, match=message):
        dynbal.check_motion(st, **args)
    with pytest.raises(ValueError, match=message):
        dynbal.com_offset(st, **args)
    with pytest.raises(ValueError, match=message):
        dynbal.can_break(st, "left_foot", **args)


def test_unknown_contact_and_bad_bound():
    st = flat_feet()
    kw = dict(mass=70.0, com=[0, 0, 0.9], com_acc=[0, 0, 0], angmom_rate=[0, 0, 0])
    with pytest.raises(ValueError, match="no contact named 'right_hand'"):
        dynbal.can_break(st, "right_hand", **kw)
    with pytest.raises(ValueError, match="must be >= 0"):
        dynbal.com_offset(st, bound=-0.1, **kw)
    with pytest.raises(ValueError, match="no contacts"):
        dynbal.check_motion(dynbal.Stance(), **kw)


def slope_step12_stance():
    """The stance of the slope scenario's step 12 without right_sole (dynbal scenario slope, dumped
    from Scenario._safe_com): the left sole on the 45-degree slope and both hands on the ledge, one
    on the mu = 0.2 strip. Its com_offset ended in max_iterations once (issue 16): the proximal
    iterations zigzagged between line-search moves of the centre and never cut their weight."""
    st = dynbal.Stance()
    sole = dynbal.SurfaceContact(
        vertices=[
            [-0.04, -0.01595462562886337],
            [0.13724442216644084, -0.03376769005659068],
            [0.12201935577197989, 0.034897359382428224],
            [0.051021541156838934, 0.0331224140170497],
            [-0.039999999999999994, 0.016647515067661853],
        ],
        cone=dynbal.FrictionCone(mu=0.8, faces=4, phase=math.pi / 4),
    )
    c, s = 0.7071067811865476, 0.7071067811865475
    tilt = np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    st.add(sole, rotation=tilt, position=[0.0, -0.16999999999999998, 0.0], name="left_sole")
    for name, mu, y in (("right_hand_contact", 0.8, -0.77), ("left_hand_contact", 0.2, -0.27999999999999997)):
        hand = dynbal.PointContact(cone=dynbal.FrictionCone(mu=mu, faces=4, phase=math.pi / 4))
        st.add(hand, rotation=np.eye(3), position=[0.63, y, 0.65], name=name)
    return st


def test_com_offset_on_the_slope_stance_that_stalled():
    """Verdict and minimality by HiGHS as in test_com_offset_is_the_smallest_shift: the CoM is not
    admissible as it is (the margin LP at delta = 0 is infeasible), the returned shift is (margin
    >= 0 there, by HiGHS on eq. 21 with the box at |delta|), and no admissible shift is shorter
    (the projection certificate)."""
    st = slope_step12_stance()
    mass, zero = 75.00000000000001, np.zeros(3)
    com = np.array([0.3114126984674457, -0.5455998452152806, 0.8600094887835563])
    off = dynbal.com_offset(st, mass=mass, com=com)
    assert off.status == "optimal" and off.feasible
    d = np.asarray(off.delta)
    assert offset_lp(st, mass, com, zero, zero, 0.0, zero) is None  # a shift is needed
    assert 0.03 < np.linalg.norm(d) < 0.05, d
    lowest = offset_lp(st, mass, com, zero, zero, 10.0, d)
    assert lowest >= d @ d - 1e-7, (lowest, d @ d)
    # d itself is admissible: eq. 21 holds with the box shrunk around d (HiGHS finds a point).
    assert offset_lp(st, mass, com + d, zero, zero, 1e-7, zero) is not None
    moved = dynbal.check_motion(st, mass=mass, com=com + d)
    assert moved.margin >= -1e-6 * mass * 9.81
