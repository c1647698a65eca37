"""The MuJoCo model generated from the humanoid (dynbal.sim.mjcf) is the project's robot: MuJoCo's
mass matrix and bias forces equal dynbal's crba and nonlinear effects at random states, once the
state conventions are mapped (quaternion order, the free joint's world-frame linear velocity), and
every site sits where dynbal puts the frame of the same name."""

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")

import dynbal  # noqa: E402
from dynbal.sim import mjcf  # noqa: E402


@pytest.fixture(scope="module")
def sim():
    model = dynbal.Model.humanoid()
    return mjcf.SimModel(model)


def _random_state(model, seed):
    rng = np.random.default_rng(seed)
    q = model.random_configuration(seed)
    q[0:3] = rng.uniform(-1, 1, 3)
    quat = rng.normal(size=4)
    q[3:7] = quat / np.linalg.norm(quat)
    v = rng.normal(size=model.nv)
    return q, v


@pytest.mark.parametrize("seed", range(5))
def test_mass_matrix_and_bias_forces_equal_dynbals(sim, seed):
    model = sim.model
    q, v = _random_state(model, seed)
    data = mujoco.MjData(sim.mj)
    sim.to_mujoco(q, v, data)
    mujoco.mj_forward(sim.mj, data)
    M = np.zeros((sim.mj.nv, sim.mj.nv))
    mujoco.mj_fullM(sim.mj, data, M)
    perm = sim.dof_perm()
    M, bias = M[np.ix_(perm, perm)], data.qfrc_bias[perm]
    # v_mj = T v (T = blockdiag(R, I)); qacc_mj = T a + s with s = [R (w x v_lin); 0]; tau = T' tau_mj
    T = sim.velocity_map(q)
    s = np.zeros(model.nv)
    s[0:3] = T[0:3, 0:3] @ np.cross(v[3:6], v[0:3])
    H_expected = T.T @ M @ T
    nle_expected = T.T @ (bias + M @ s)
    d = model.data()
    H = np.array(dynbal.crba(model, d, q))
    H = np.triu(H) + np.triu(H, 1).T  # an upper triangle is enough (Pinocchio's crba fills only that)
    nle = np.array(dynbal.nonlinear_effects(model, d, q, v))
    np.testing.assert_allclose(H, H_expected, atol=1e-8, rtol=0)
    np.testing.assert_allclose(nle, nle_expected, atol=1e-8, rtol=0)


def test_state_round_trip_and_quaternion_order(sim):
    model = sim.model
    q, v = _random_state(model, 7)
    data = mujoco.MjData(sim.mj)
    sim.to_mujoco(q, v, data)
    np.testing.assert_array_equal(data.qpos[3:7], [q[6], q[3], q[4], q[5]])  # MuJoCo: w first
    q2, v2 = sim.from_mujoco(data)
    np.testing.assert_allclose(q2, q, atol=1e-14)
    np.testing.assert_allclose(v2, v, atol=1e-14)


@pytest.mark.parametrize("seed", range(3))
def test_sites_are_dynbals_frames(sim, seed):
    model = sim.model
    q, v = _random_state(model, 10 + seed)
    data = mujoco.MjData(sim.mj)
    sim.to_mujoco(q, v, data)
    mujoco.mj_kinematics(sim.mj, data)
    d = model.data()
    for name in ("pelvis", "left_sole", "right_sole", "left_hand_contact", "right_hand_contact", "head"):
        assert name in sim.sites
    for name in sim.sites:
        sid = mujoco.mj_name2id(sim.mj, mujoco.mjtObj.mjOBJ_SITE, name)
        placement = np.array(dynbal.compute_frame_placement(model, d, q, name))
        np.testing.assert_allclose(data.site_xpos[sid], placement[:3, 3], atol=1e-12, err_msg=name)
        np.testing.assert_allclose(data.site_xmat[sid].reshape(3, 3), placement[:3, :3], atol=1e-12, err_msg=name)


def test_motors_have_the_effort_limits(sim):
    model = sim.model
    limits = np.asarray(model.effort_limit)[6:]
    ranges = sim.mj.actuator_ctrlrange[sim.actuator]
    np.testing.assert_array_equal(ranges[:, 1], limits)
    np.testing.assert_array_equal(ranges[:, 0], -limits)
    assert sim.mj.nu == model.nv - 6
    np.testing.assert_array_equal(sim.mj.actuator_gear[:, 0], 1.0)


def test_the_patch_has_its_own_friction_and_priority():
    model = dynbal.Model.humanoid()
    sim = mjcf.SimModel(model, dynbal.slope_scene(model, 0.2).world)
    mj = sim.mj
    patch = mujoco.mj_name2id(mj, mujoco.mjtObj.mjOBJ_GEOM, "patch")
    assert mj.geom_friction[patch, 0] == pytest.approx(0.2)
    assert mj.geom_priority[patch] > mj.geom_priority[sim.geom_ids["left_hand_contact_sphere"]]
    # the ledge is cut around the patch: no ledge piece overlaps the strip (y in [-0.35, -0.25])
    for name, surface in sim.surface_geoms.items():
        if surface == "ledge":
            gid = mujoco.mj_name2id(mj, mujoco.mjtObj.mjOBJ_GEOM, name)
            y, half = mj.geom_pos[gid, 1], mj.geom_size[gid, 1]
            x, hx = mj.geom_pos[gid, 0], mj.geom_size[gid, 0]
            overlap_y = min(y + half, -0.25) - max(y - half, -0.35)
            overlap_x = min(x + hx, 0.8) - max(x - hx, 0.45)
            assert overlap_y <= 1e-12 or overlap_x <= 1e-12, name


def test_joint_ranges_are_the_urdfs_in_radians(sim):
    model = sim.model
    lower, upper = np.asarray(model.lower_position_limit), np.asarray(model.upper_position_limit)
    for name, adr in sim.qpos_index.items():
        jid = mujoco.mj_name2id(sim.mj, mujoco.mjtObj.mjOBJ_JOINT, name)
        assert sim.mj.jnt_qposadr[jid] == adr
        k = model.joint_q_index(name)
        np.testing.assert_allclose(sim.mj.jnt_range[jid], [lower[k], upper[k]], atol=1e-12, err_msg=name)
