"""dynbal's rigid-body dynamics against Pinocchio, on the built-in humanoid and on real robots
from example-robot-data, plus the Python API's contract (shapes, names, errors)."""
import importlib.metadata
import math
import os

import numpy as np
import pytest

import dynbal
from dynbal.robots import humanoid_urdf_path

pin = pytest.importorskip("pinocchio")

TOL = 1e-9
CONTACT_FRAMES = ["left_sole", "right_sole", "left_hand_contact", "right_hand_contact"]
REAL_ROBOTS = {
    "talos": "talos_data/robots/talos_reduced.urdf",
    "romeo": "romeo_description/urdf/romeo.urdf",
    "icub": "icub_description/robots/icub_reduced.urdf",
    "g1": "g1_description/urdf/g1_29dof_rev_1_0.urdf",
}


def example_robot_data_urdf(subpath):
    """Path of a URDF shipped by the example-robot-data package, or None."""
    candidates = []
    try:  # older releases ship a Python module
        import example_robot_data

        candidates.append(os.path.join(example_robot_data.getModelPath(subpath), subpath))
    except Exception:
        pass
    try:  # the PyPI (cmeel) wheel ships only the data
        dist = importlib.metadata.distribution("example-robot-data")
        candidates.append(str(dist.locate_file(os.path.join("cmeel.prefix/share/example-robot-data/robots", subpath))))
    except importlib.metadata.PackageNotFoundError:
        pass
    return next((c for c in candidates if os.path.isfile(c)), None)


def close(ours, theirs, what=""):
    ours, theirs = np.asarray(ours), np.asarray(theirs)
    assert ours.shape == theirs.shape, what
    scale = max(1.0, float(np.abs(theirs).max(initial=0.0)))
    err = float(np.abs(ours - theirs).max(initial=0.0))
    assert err <= TOL * scale, f"{what}: max error {err:.3g} (scale {scale:.3g})"


class Pair:
    """A robot loaded in both libraries, with the maps between their q/v orderings."""

    def __init__(self, path, floating_base=True):
        self.model = dynbal.Model.from_urdf(path, floating_base=floating_base)
        self.data = self.model.data()
        self.pmodel = (pin.buildModelFromUrdf(path, pin.JointModelFreeFlyer()) if floating_base
                       else pin.buildModelFromUrdf(path))
        self.pdata = self.pmodel.createData()
        self.v_map, self.continuous = [], []  # our v index -> Pinocchio's; our continuous joints
        for name in self.model.joint_names:
            joint = self.pmodel.joints[self.pmodel.getJointId(name)]
            self.v_map += range(joint.idx_v, joint.idx_v + joint.nv)
            if joint.nq == 2 and joint.nv == 1:  # Pinocchio stores (cos, sin) for continuous joints
                self.continuous.append((self.model.joint_q_index(name), joint.idx_q))
        self.v_map = np.array(self.v_map)

    def pin_q(self, q):
        out = np.zeros(self.pmodel.nq)
        for name in self.model.joint_names:
            joint = self.pmodel.joints[self.pmodel.getJointId(name)]
            ours = self.model.joint_q_index(name)
            if joint.nq == 2 and joint.nv == 1:
                out[joint.idx_q:joint.idx_q + 2] = math.cos(q[ours]), math.sin(q[ours])
            else:
                n = joint.nq
                out[joint.idx_q:joint.idx_q + n] = q[ours:ours + n]
        return out

    def pin_v(self, v):
        out = np.zeros(self.pmodel.nv)
        out[self.v_map] = v
        return out

    def cols(self, m):
        return m[:, self.v_map]


@pytest.fixture(scope="module", params=["humanoid", *REAL_ROBOTS])
def pair(request):
    if request.param == "humanoid":
        return Pair(humanoid_urdf_path())
    path = example_robot_data_urdf(REAL_ROBOTS[request.param])
    if path is None:
        pytest.skip(f"example-robot-data does not ship {REAL_ROBOTS[request.param]}")
    return Pair(path)


def states(pair, count=3):
    rng = np.random.default_rng(123)
    for seed in range(count):
        q = pair.model.random_configuration(seed)
        yield q, rng.normal(size=pair.model.nv), rng.normal(size=pair.model.nv)


def test_sizes_and_mass(pair):
    m, pm = pair.model, pair.pmodel
    assert m.nv == pm.nv
    assert m.nq == pm.nq - len(pair.continuous)
    assert dynbal.total_mass(m) == pytest.approx(pin.computeTotalMass(pm), rel=1e-12)


def test_joint_space_dynamics(pair):
    m, d, pm, pd = pair.model, pair.data, pair.pmodel, pair.pdata
    for q, v, a in states(pair):
        pq, pv, pa = pair.pin_q(q), pair.pin_v(v), pair.pin_v(a)
        M = pin.crba(pm, pd, pq)
        M = np.triu(M) + np.triu(M, 1).T
        close(dynbal.crba(m, d, q), M[np.ix_(pair.v_map, pair.v_map)], "H")
        close(dynbal.nonlinear_effects(m, d, q, v), pin.nonLinearEffects(pm, pd, pq, pv)[pair.v_map], "h0")
        close(dynbal.rnea(m, d, q, v, a), pin.rnea(pm, pd, pq, pv, pa)[pair.v_map], "rnea")
        close(dynbal.gravity_torques(m, d, q), pin.computeGeneralizedGravity(pm, pd, pq)[pair.v_map], "g")


def test_frames(pair):
    m, d, pm, pd = pair.model, pair.data, pair.pmodel, pair.pdata
    refs = (("world_aligned", pin.LOCAL_WORLD_ALIGNED), ("local", pin.LOCAL))
    for q, v, _ in states(pair, 2):
        pq, pv = pair.pin_q(q), pair.pin_v(v)
        pin.forwardKinematics(pm, pd, pq, pv, np.zeros(pm.nv))
        pin.updateFramePlacements(pm, pd)
        pin.computeJointJacobians(pm, pd, pq)
        for name in m.frame_names:
            fid = pm.getFrameId(name)
            close(dynbal.compute_frame_placement(m, d, q, name), pd.oMf[fid].homogeneous, f"placement {name}")
            for ours, theirs in refs:
                close(dynbal.compute_frame_jacobian(m, d, q, name, reference=ours),
                      pair.cols(pin.getFrameJacobian(pm, pd, fid, theirs)), f"J {name} {ours}")
                close(dynbal.compute_frame_velocity(m, d, q, v, name, reference=ours),
                      pin.getFrameVelocity(pm, pd, fid, theirs).vector, f"velocity {name} {ours}")
                close(dynbal.compute_frame_acceleration_bias(m, d, q, v, name, reference=ours),
                      pin.getFrameClassicalAcceleration(pm, pd, fid, theirs).vector, f"dJ v {name} {ours}")


@pytest.mark.parametrize("run_pass", ["forward_kinematics", "compute_all_terms"])
def test_get_frame_functions_read_the_pass(pair, run_pass):
    m, d, pm, pd = pair.model, pair.data, pair.pmodel, pair.pdata
    refs = (("world_aligned", pin.LOCAL_WORLD_ALIGNED), ("local", pin.LOCAL))
    for q, v, _ in states(pair, 2):
        pq, pv = pair.pin_q(q), pair.pin_v(v)
        pin.forwardKinematics(pm, pd, pq, pv, np.zeros(pm.nv))
        pin.updateFramePlacements(pm, pd)
        pin.computeJointJacobians(pm, pd, pq)
        getattr(dynbal, run_pass)(m, d, q, v)  # one pass; every frame below is read from it
        for name in m.frame_names:
            fid = pm.getFrameId(name)
            close(dynbal.get_frame_placement(m, d, name), pd.oMf[fid].homogeneous, f"placement {name}")
            for ours, theirs in refs:
                close(dynbal.get_frame_jacobian(m, d, name, reference=ours),
                      pair.cols(pin.getFrameJacobian(pm, pd, fid, theirs)), f"J {name} {ours}")
                close(dynbal.get_frame_velocity(m, d, name, reference=ours),
                      pin.getFrameVelocity(pm, pd, fid, theirs).vector, f"velocity {name} {ours}")
                close(dynbal.get_frame_acceleration_bias(m, d, name, reference=ours),
                      pin.getFrameClassicalAcceleration(pm, pd, fid, theirs).vector, f"dJ v {name} {ours}")


def test_compute_without_q_reads_the_pass(pair):
    m, d, pm, pd = pair.model, pair.data, pair.pmodel, pair.pdata
    for q, v, _ in states(pair, 2):
        pq, pv = pair.pin_q(q), pair.pin_v(v)
        pin.centerOfMass(pm, pd, pq, pv, np.zeros(pm.nv))
        dynbal.forward_kinematics(m, d, q, v)
        close(dynbal.compute_center_of_mass(m, d), pd.com[0], "com")
        close(d.com_velocity, pd.vcom[0], "com velocity")
        close(dynbal.compute_center_of_mass_acceleration_bias(m, d), pd.acom[0], "J̇_C v")
        close(dynbal.compute_center_of_mass_jacobian(m, d), pair.cols(pin.jacobianCenterOfMass(pm, pd, pq)), "J_C")
        close(dynbal.compute_centroidal_momentum_matrix(m, d), pair.cols(pin.computeCentroidalMap(pm, pd, pq)), "A_G")
        pin.computeCentroidalMomentum(pm, pd, pq, pv)
        close(dynbal.compute_centroidal_momentum(m, d), pd.hg.vector, "h_G")
        M = pin.crba(pm, pd, pq)
        M = np.triu(M) + np.triu(M, 1).T
        close(dynbal.compute_inertia_matrix(m, d), M[np.ix_(pair.v_map, pair.v_map)], "H")
        # The pass with v is still there: none of the above ran the kinematics again.
        close(dynbal.get_frame_velocity(m, d, m.frame_names[-1]),
              dynbal.compute_frame_velocity(m, m.data(), q, v, m.frame_names[-1]), "velocity after compute_*")


def test_center_of_mass_and_centroidal(pair):
    m, d, pm, pd = pair.model, pair.data, pair.pmodel, pair.pdata
    for q, v, _ in states(pair):
        pq, pv = pair.pin_q(q), pair.pin_v(v)
        pin.centerOfMass(pm, pd, pq, pv, np.zeros(pm.nv))
        close(dynbal.compute_center_of_mass(m, d, q), pd.com[0], "com")
        close(dynbal.compute_center_of_mass_velocity(m, d, q, v), pd.vcom[0], "com velocity")
        close(dynbal.compute_center_of_mass_acceleration_bias(m, d, q, v), pd.acom[0], "J̇_C v")
        close(dynbal.compute_center_of_mass_jacobian(m, d, q), pair.cols(pin.jacobianCenterOfMass(pm, pd, pq)), "J_C")
        close(dynbal.compute_centroidal_momentum_matrix(m, d, q), pair.cols(pin.computeCentroidalMap(pm, pd, pq)),
              "A_G")
        pin.computeCentroidalMomentum(pm, pd, pq, pv)
        close(dynbal.compute_centroidal_momentum(m, d, q, v), pd.hg.vector, "h_G")


def test_compute_all_terms_matches_pinocchio(pair):
    m, d, pm, pd = pair.model, pair.data, pair.pmodel, pair.pdata
    q, v, _ = next(states(pair))
    pq, pv = pair.pin_q(q), pair.pin_v(v)
    dynbal.compute_all_terms(m, d, q, v)
    pin.computeAllTerms(pm, pd, pq, pv)
    M = np.triu(pd.M) + np.triu(pd.M, 1).T
    close(d.H, M[np.ix_(pair.v_map, pair.v_map)], "H")
    close(d.nle, pd.nle[pair.v_map], "h0")
    close(d.com_jacobian, pair.cols(pd.Jcom), "J_C")
    close(d.com, pd.com[0], "com")


def test_integrate_and_difference(pair):
    if pair.continuous:
        pytest.skip("continuous joints use different coordinates in Pinocchio")
    m, pm = pair.model, pair.pmodel
    for q, v, _ in states(pair, 2):
        q1 = dynbal.integrate(m, q, 0.3 * v)
        close(q1, pin.integrate(pm, pair.pin_q(q), pair.pin_v(0.3 * v)), "integrate")
        close(dynbal.difference(m, q, q1), 0.3 * v, "difference")


def test_fixed_base_humanoid():
    pair = Pair(humanoid_urdf_path(), floating_base=False)
    assert pair.model.nq == pair.model.nv == 27
    q = pair.model.random_configuration(4)
    v = np.random.default_rng(4).normal(size=27)
    close(dynbal.nonlinear_effects(pair.model, pair.data, q, v),
          pin.nonLinearEffects(pair.pmodel, pair.pdata, pair.pin_q(q), pair.pin_v(v))[pair.v_map], "h0")
    close(dynbal.crba(pair.model, pair.data, q),
          np.triu(pin.crba(pair.pmodel, pair.pdata, pair.pin_q(q)))[np.ix_(pair.v_map, pair.v_map)]
          + np.triu(pin.crba(pair.pmodel, pair.pdata, pair.pin_q(q)), 1).T[np.ix_(pair.v_map, pair.v_map)], "H")


# ---- the API as the issue writes it -------------------------------------------------------------

@pytest.fixture(scope="module")
def humanoid():
    return dynbal.Model.humanoid()


def test_issue_example(humanoid):
    model = humanoid
    assert os.path.isfile(dynbal.humanoid_urdf_path())
    assert dynbal.humanoid_urdf_path() == dynbal.robots.humanoid_urdf_path()
    data = model.data()
    assert (model.nq, model.nv) == (34, 33)
    assert len(model.joint_names) == 28 and model.joint_names[0] == "root_joint"
    assert model.joint_q_index("left_knee") == model.joint_v_index("left_knee") + 1
    for name in CONTACT_FRAMES:
        assert name in model.frame_names
    q = model.neutral()
    v = np.zeros(model.nv)
    a = np.zeros(model.nv)
    H = dynbal.crba(model, data, q)
    h0 = dynbal.nonlinear_effects(model, data, q, v)
    tau = dynbal.rnea(model, data, q, v, a)
    J = dynbal.compute_frame_jacobian(model, data, q, "left_sole", reference="world_aligned")
    J_local = dynbal.compute_frame_jacobian(model, data, q, "left_sole", reference="local")
    dJv = dynbal.compute_frame_acceleration_bias(model, data, q, v, "left_sole", reference="world_aligned")
    c, Jc = dynbal.compute_center_of_mass(model, data, q), dynbal.compute_center_of_mass_jacobian(model, data, q)
    assert H.shape == (33, 33) and np.allclose(H, H.T)
    assert h0.shape == tau.shape == (33,) and np.allclose(h0, tau)
    assert J.shape == J_local.shape == (6, 33) and dJv.shape == (6,) and np.allclose(dJv, 0)
    assert c.shape == (3,) and Jc.shape == (3, 33)
    assert dynbal.total_mass(model) == pytest.approx(75.0)
    assert model.effort_limit[model.joint_v_index("left_knee")] == pytest.approx(130.0)


def test_get_after_compute_all_terms_equals_the_one_shot_functions(humanoid):
    model, data, other = humanoid, humanoid.data(), humanoid.data()
    q = model.random_configuration(8)
    v = np.random.default_rng(8).normal(size=model.nv)
    dynbal.compute_all_terms(model, data, q, v)
    for name in CONTACT_FRAMES:
        index = model.frame_id(name)
        for reference in ("world_aligned", "local"):
            J = dynbal.get_frame_jacobian(model, data, name, reference=reference)
            assert np.array_equal(J, dynbal.compute_frame_jacobian(model, other, q, name, reference=reference))
            assert np.array_equal(J, dynbal.get_frame_jacobian(model, data, index, reference))
            assert np.array_equal(dynbal.get_frame_acceleration_bias(model, data, name, reference),
                                  dynbal.compute_frame_acceleration_bias(model, other, q, v, name, reference))
            assert np.array_equal(dynbal.get_frame_velocity(model, data, name, reference),
                                  dynbal.compute_frame_velocity(model, other, q, v, name, reference))
        assert np.array_equal(dynbal.get_frame_placement(model, data, name),
                              dynbal.compute_frame_placement(model, other, q, name))
    assert np.array_equal(data.com_jacobian, dynbal.compute_center_of_mass_jacobian(model, other, q))


def test_data_properties_are_read_only_views(humanoid):
    model, data = humanoid, humanoid.data()
    q0, q1 = model.random_configuration(1), model.random_configuration(2)
    v = np.zeros(model.nv)
    dynbal.compute_all_terms(model, data, q0, v)
    H = data.H
    kept = H.copy()
    for name in ("H", "nle", "tau", "com", "com_velocity", "com_acceleration_bias", "com_jacobian",
                 "centroidal_momentum", "centroidal_momentum_matrix"):
        view = getattr(data, name)
        assert not view.flags.writeable, name
        assert np.shares_memory(view, getattr(data, name)), f"{name} is copied"
    with pytest.raises(ValueError, match="read-only"):
        H[0, 0] = 1.0
    assert data.com_jacobian.shape == (3, model.nv) and data.centroidal_momentum_matrix.shape == (6, model.nv)
    dynbal.compute_all_terms(model, data, q1, v)  # a view shows the latest pass; a copy keeps its value
    close(H, dynbal.crba(model, model.data(), q1), "view after the next pass")
    close(kept, dynbal.crba(model, model.data(), q0), "copy")
    del data  # the view keeps its Data alive
    assert np.isfinite(H).all()


def test_old_names_are_deprecated_aliases(humanoid):
    model, data = humanoid, humanoid.data()
    q = model.random_configuration(3)
    v = np.random.default_rng(3).normal(size=model.nv)
    calls = {  # old name: (new name, arguments after model and data)
        "frame_placement": ("compute_frame_placement", (q, "left_sole")),
        "frame_velocity": ("compute_frame_velocity", (q, v, "left_sole")),
        "frame_jacobian": ("compute_frame_jacobian", (q, "left_sole")),
        "frame_acceleration_bias": ("compute_frame_acceleration_bias", (q, v, "left_sole")),
        "com": ("compute_center_of_mass", (q,)),
        "com_velocity": ("compute_center_of_mass_velocity", (q, v)),
        "com_jacobian": ("compute_center_of_mass_jacobian", (q,)),
        "com_acceleration_bias": ("compute_center_of_mass_acceleration_bias", (q, v)),
        "centroidal_momentum": ("compute_centroidal_momentum", (q, v)),
        "centroidal_momentum_matrix": ("compute_centroidal_momentum_matrix", (q,)),
    }
    for old, (new, args) in calls.items():
        with pytest.warns(DeprecationWarning, match=f"use dynbal.{new} "):
            ours = getattr(dynbal, old)(model, data, *args)
        assert np.array_equal(ours, getattr(dynbal, new)(model, data, *args)), old
    with pytest.warns(DeprecationWarning):
        J = dynbal.frame_jacobian(model, data, q, frame="left_sole", reference="local")
    assert np.array_equal(J, dynbal.compute_frame_jacobian(model, data, q, "left_sole", "local"))


def test_get_needs_a_pass(humanoid):
    model, data = humanoid, humanoid.data()
    with pytest.raises(ValueError, match="needs forwardKinematics"):
        dynbal.get_frame_jacobian(model, data, "left_sole")
    with pytest.raises(ValueError, match="needs forwardKinematics"):
        dynbal.compute_center_of_mass(model, data)
    dynbal.forward_kinematics(model, data, model.neutral())
    assert dynbal.get_frame_jacobian(model, data, "left_sole").shape == (6, model.nv)
    with pytest.raises(ValueError, match=r"forwardKinematics\(model, data, q, v\)"):
        dynbal.get_frame_velocity(model, data, "left_sole")
    with pytest.raises(ValueError, match=r"forwardKinematics\(model, data, q, v\)"):
        dynbal.compute_centroidal_momentum(model, data)
    with pytest.raises(ValueError, match="frame index 9999"):
        dynbal.get_frame_placement(model, data, 9999)
    with pytest.raises(ValueError, match="unknown frame 'nose'"):
        dynbal.get_frame_placement(model, data, "nose")
    with pytest.raises(ValueError, match="reference must be"):
        dynbal.get_frame_jacobian(model, data, "left_sole", reference="global")
    with pytest.raises(ValueError, match="another model"):
        other = dynbal.Model.from_urdf(humanoid_urdf_path(), floating_base=False)
        dynbal.get_frame_jacobian(model, other.data(), "left_sole")


def test_contact_sites(humanoid):
    sites = {s.name: s for s in humanoid.contact_sites}
    assert set(sites) == set(CONTACT_FRAMES)
    sole = humanoid.contact_site("left_sole")
    assert sole.frame == "left_sole" and sole.vertices.shape == (5, 2)
    x, y = sole.vertices.T
    assert 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y) > 0.01  # counter-clockwise, > 100 cm²
    assert sites["right_hand_contact"].vertices.shape == (1, 2)


def test_add_frame(humanoid):
    model = dynbal.Model.humanoid()
    model.add_frame("toe_tip", "left_sole", translation=[0.2, 0.0, 0.0])
    data = model.data()
    q = model.random_configuration(2)
    T = dynbal.compute_frame_placement(model, data, q, "toe_tip")
    S = dynbal.compute_frame_placement(model, data, q, "left_sole")
    close(T[:3, 3], S[:3, 3] + 0.2 * S[:3, 0], "toe tip")


def test_bad_input_raises(humanoid):
    model, data = humanoid, humanoid.data()
    q = model.neutral()
    with pytest.raises(ValueError, match="q must have size nq = 34, got 3"):
        dynbal.crba(model, data, np.zeros(3))
    with pytest.raises(ValueError, match="finite"):
        dynbal.nonlinear_effects(model, data, q, np.full(model.nv, np.nan))
    bad = q.copy()
    bad[3:7] = [0.5, 0.5, 0.5, 0.6]
    with pytest.raises(ValueError, match="unit norm"):
        dynbal.compute_center_of_mass(model, data, bad)
    with pytest.raises(ValueError, match="unknown frame 'nose'"):
        dynbal.compute_frame_jacobian(model, data, q, "nose")
    with pytest.raises(ValueError, match="reference must be"):
        dynbal.compute_frame_jacobian(model, data, q, "left_sole", reference="global")
    with pytest.raises(ValueError, match="unknown joint"):
        model.joint_q_index("tail")
    with pytest.raises(ValueError, match="another model"):
        other = dynbal.Model.from_urdf(humanoid_urdf_path(), floating_base=False)
        dynbal.crba(model, other.data(), q)
    with pytest.raises(TypeError):
        dynbal.crba(model, data, "not an array")
    with pytest.raises(TypeError):
        dynbal.crba(model, data, np.zeros((34, 2)))


def test_malformed_urdf_raises(tmp_path):
    with pytest.raises(ValueError, match="cannot open URDF file"):
        dynbal.Model.from_urdf(str(tmp_path / "missing.urdf"))
    broken = tmp_path / "broken.urdf"
    broken.write_text('<robot name="r"><link name="a"><inertial><mass value="-2"/>'
                      '<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link></robot>')
    with pytest.raises(ValueError, match="link 'a' has non-positive mass -2"):
        dynbal.Model.from_urdf(str(broken))
    with pytest.raises(ValueError, match="invalid URDF"):
        dynbal.Model.from_urdf_string("<robot name='r'><link name='a'>")


def test_humanoid_urdf_is_what_the_generator_writes(tmp_path):
    script = os.path.join(os.path.dirname(__file__), "..", "..", "scripts", "make_humanoid_urdf.py")
    committed = os.path.join(os.path.dirname(__file__), "..", "..", "data", "robots", "humanoid.urdf")
    if not (os.path.isfile(script) and os.path.isfile(committed)):
        pytest.skip("not run from a source checkout")
    import subprocess
    import sys

    out = tmp_path / "humanoid.urdf"
    subprocess.run([sys.executable, script, str(out)], check=True, capture_output=True)
    with open(committed) as f:
        assert out.read_text() == f.read(), "data/robots/humanoid.urdf is stale: rerun scripts/make_humanoid_urdf.py"


def test_humanoid_looks_human(humanoid):
    model, data = humanoid, humanoid.data()
    q = model.neutral()
    sole = dynbal.compute_frame_placement(model, data, q, "left_sole")[:3, 3]
    head_top = dynbal.compute_frame_placement(model, data, q, "head")[:3, 3]
    com_height = dynbal.compute_center_of_mass(model, data, q)[2] - sole[2]
    assert 0.53 * 1.75 < com_height < 0.60 * 1.75  # adult CoM sits a little above mid-height
    assert 1.3 < head_top[2] - sole[2] < 1.75
    hand = dynbal.compute_frame_placement(model, data, q, "left_hand_contact")[:3, 3]
    assert 0.6 < hand[2] - sole[2] < 0.9  # hanging hands reach mid-thigh
    knee = model.joint_q_index("left_knee")
    assert model.lower_position_limit[knee] == 0.0 and model.upper_position_limit[knee] > 2.0
