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


def _block_on_slope(angle, mu, seconds):
    """A 10 kg box on a plane tilted by `angle` about y, with the scenarios' contact settings (mjcf's
    SOLREF, SOLIMP, IMPRATIO, NOSLIP, elliptic cone, condim 3): its displacement along the slope."""
    xml = f"""
    <mujoco>
      <compiler angle="radian"/>
      <option timestep="{mjcf.TIMESTEP}" integrator="implicitfast" cone="elliptic" impratio="{mjcf.IMPRATIO}"
              noslip_iterations="{mjcf.NOSLIP}"/>
      <worldbody>
        <geom type="plane" size="5 5 0.1" euler="0 {angle} 0" friction="{mu} 0 0" condim="3"
              solref="{mjcf.SOLREF[0]} {mjcf.SOLREF[1]}" solimp="{' '.join(map(str, mjcf.SOLIMP))}" priority="1"/>
        <body euler="0 {angle} 0" pos="{0.05 * np.sin(angle)} 0 {0.05 * np.cos(angle)}">
          <freejoint/>
          <geom type="box" size="0.1 0.1 0.05" mass="10" friction="{mu} 0 0" condim="3"
                solref="{mjcf.SOLREF[0]} {mjcf.SOLREF[1]}" solimp="{' '.join(map(str, mjcf.SOLIMP))}"/>
        </body>
      </worldbody>
    </mujoco>"""
    m = mujoco.MjModel.from_xml_string(xml)
    d = mujoco.MjData(m)
    for _ in range(200):  # settle on the plane
        mujoco.mj_step(m, d)
    down = np.array([np.cos(angle), 0.0, -np.sin(angle)])  # the plane's x axis, downhill for angle > 0
    start = d.qpos[:3].copy()
    for _ in range(int(round(seconds / m.opt.timestep))):
        mujoco.mj_step(m, d)
    return float((d.qpos[:3] - start) @ down)


def test_noslip_keeps_coulomb_friction(monkeypatch):
    """The scenarios' noslip post-processing removes the soft contacts' creep but not real sliding. A box
    on a 35 degree slope with mu = 0.8 (tan 35 = 0.70 < mu) holds: it creeps 46 um in 2 s without noslip,
    under 1 um with it. On a 45 degree slope (tan 45 = 1 > mu) it slides, at least as far as Coulomb's
    acceleration g (sin 45 - mu cos 45) = 1.39 m/s^2 takes it (0.173 m in 0.5 s; measured 0.31 m: MuJoCo's
    soft contact grips like mu = 0.64 while sliding, so it judges a slide more harshly, not less)."""
    assert mjcf.NOSLIP > 0
    held = _block_on_slope(np.radians(35), 0.8, 2.0)
    assert abs(held) < 1e-5
    slid = _block_on_slope(np.radians(45), 0.8, 0.5)
    coulomb = 0.5 * 9.81 * (np.sin(np.radians(45)) - 0.8 * np.cos(np.radians(45))) * 0.5**2
    assert coulomb <= slid <= 2.5 * coulomb
    monkeypatch.setattr(mjcf, "NOSLIP", 0)
    assert abs(_block_on_slope(np.radians(35), 0.8, 2.0)) > 10 * abs(held)  # the creep noslip removes
    assert _block_on_slope(np.radians(45), 0.8, 0.5) == pytest.approx(slid, rel=1e-3)
