"""The MuJoCo model of a dynbal ``Model`` (its URDF) and of a scene's surfaces, built with ``mujoco.MjSpec``.

Robot
-----
``MjModel.from_xml_path`` rejects the humanoid's URDF (its massless chain links: MuJoCo wants mass in
every moving body), so the bodies are built directly from the URDF: each chain of massless links
joined by revolute joints with identity origins (hip yaw -> roll -> pitch, shoulder pitch -> roll ->
yaw, elbow -> forearm yaw, ankle pitch -> roll) becomes one MuJoCo body carrying several hinges, in
the chain's order (MuJoCo applies a body's joints in sequence, each axis moved by the ones before,
which is exactly the chain). The pelvis carries a free joint named ``root_joint``. Inertials are the
URDF's (no inertia from geoms), joints have the URDF's ranges, no damping, armature or friction loss,
so that MuJoCo's mass matrix and bias forces are dynbal's (tests/python/test_sim_model.py, to 1e-8).
Every actuated joint has a torque motor of the same name (gear 1) whose control range is the URDF's
effort limit. Every frame of the project's model that lies on a MuJoCo body -- the link frames of
the bodies and the frames fixed to them (left_sole, right_sole, left_hand_contact,
right_hand_contact, pelvis, ...) -- is a site of the same name.

Contact geometry
----------------
- Soles: the 5-sided polygon of each sole (``Model.contact_site``) is a thin prism mesh for display
  (``<name>_prism``, no collision) and, for collision, one sphere of radius ``SOLE_SPHERE`` at each
  vertex, its lowest point on the vertex (``<name>_v0`` ...). Measured: MuJoCo's plane-mesh and
  box-mesh collisions of the pentagonal prism return at most 4 contact points (one vertex dropped,
  which moves the support polygon's edge by up to 7 mm), while sphere-plane and sphere-box are
  analytic, one point each: the contact forces then act at the polygon's vertices, which is the
  model the DBM is computed from.
- Hands: a sphere of radius ``HAND_SPHERE`` (2 mm) centred on the hand contact point: a point contact's
  frame need not have its z along the surface normal (the controller takes the normal from the
  surface), so the sphere cannot be offset along it; it starts 2 mm deep in its support, which the
  soft contact absorbs in a few milliseconds, and the contact acts within 2 mm of the point.
- Scene surfaces: each ``dynbal.World`` surface is a box ``SURFACE_THICKNESS`` thick whose top face
  is the surface polygon (rectangles; a surface lying inside another one of the same plane, the
  μ = 0.2 "patch" inside the ledge, is cut out of it so that a contact on the strip touches only the
  strip). Surfaces have ``priority`` 1 and the robot's geoms 0, so a contact takes the surface's
  friction (MuJoCo otherwise takes the larger of the two). The robot does not collide with itself,
  and only its sole and hand spheres collide with the world.

Contact settings and why
------------------------
- ``timestep`` 1 ms (``TIMESTEP``), integrator ``implicitfast`` (MuJoCo's recommended default; there is
  no damping, so it is semi-implicit Euler on the rigid body).
- ``condim`` 3 (normal force and two-dimensional friction, no torsional or rolling friction): the
  controller models the soles as point forces at the polygon's vertices and the hands as points,
  and yaw moments come from the vertices' tangential forces, as in the DBM.
- ``cone`` elliptic: the Coulomb cone itself, which the controller's 8-faced pyramids are inscribed
  in (a pyramidal MuJoCo cone would be a second approximation). ``impratio`` 10 makes the friction
  dimensions stiffer than the normal one: MuJoCo's soft contacts let a loaded contact creep. Measured
  standing 3 s at the slope's start (45 degrees, hands on the ledge): impratio 1 -> soles slid 8.7 and
  12.3 mm, hands 27 and 21 mm; impratio 10 -> soles 0.8 and 1.5 mm, hands 3.6 and 3.2 mm (the creep
  that remains, some 0.3-0.5 mm/s on the slope, is what the scenario's slides mostly are).
- ``solref`` (0.005, 1): a critically damped contact with a 5 ms time constant (5 steps, above
  MuJoCo's advice of at least 2 steps), stiffer than the default 20 ms: the soles sink by 0.06 mm
  under the body's weight on flat ground. ``solimp`` (0.95, 0.99, 0.001): impedance close to 1 within
  1 mm of penetration.
- ``noslip_iterations`` 10 (``NOSLIP``; ``SimModel(..., noslip=n)`` sets another): MuJoCo's noslip
  post-processing, which removes the drift its soft contacts give a loaded contact (the creep above) and
  keeps the elliptic Coulomb cone, so a contact that needs more friction than it has still slides
  (``tests/python/test_sim_model.py`` checks both on a block on a slope). Measured on the 30-step slope:
  the largest sole slide 5.68 mm without (a 12 s stance creeping 0.4 mm/s), 2.04 mm with it.
"""

import math
import xml.etree.ElementTree as ET

import mujoco
import numpy as np

from .. import _dynbal as core
from ..robots import humanoid_urdf_path

TIMESTEP = 1e-3
SOLE_SPHERE = 0.003
HAND_SPHERE = 0.002
SURFACE_THICKNESS = 0.05
SOLREF = (0.005, 1.0)
SOLIMP = (0.95, 0.99, 0.001, 0.5, 2.0)
IMPRATIO = 10.0
#: MuJoCo's noslip iterations (see the module docstring).
NOSLIP = 10
#: Contact dimension of every colliding geom.
CONDIM = 3
#: Friction of the robot's geoms (unused: the surfaces' priority gives their own friction to contacts).
ROBOT_FRICTION = 1.0
#: Collision bits: the robot's geoms touch the world's, neither touches its own kind.
_ROBOT_BITS, _WORLD_BITS = 1, 2
PATCH_RGBA = (0.85, 0.2, 0.15, 1.0)
SURFACE_RGBA = (0.6, 0.62, 0.65, 1.0)


# ----------------------------------------------------------------------------- small geometry


def rpy_matrix(roll, pitch, yaw):
    """URDF's rotation: Rz(yaw) Ry(pitch) Rx(roll)."""
    cr, sr, cp, sp, cy, sy = (
        math.cos(roll),
        math.sin(roll),
        math.cos(pitch),
        math.sin(pitch),
        math.cos(yaw),
        math.sin(yaw),
    )
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def matrix_quat(R):
    """(w, x, y, z) of a rotation matrix (MuJoCo's order)."""
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, np.ascontiguousarray(R, dtype=float).ravel())
    return quat


def _floats(text, n):
    values = [float(s) for s in (text or "").split()] or [0.0] * n
    if len(values) != n:
        raise ValueError(f"URDF: expected {n} numbers, got {text!r}")
    return np.array(values)


def _origin(element):
    origin = element.find("origin")
    if origin is None:
        return np.eye(3), np.zeros(3)
    return rpy_matrix(*_floats(origin.get("rpy"), 3)), _floats(origin.get("xyz"), 3)


# ----------------------------------------------------------------------------- URDF


class _Link:
    def __init__(self, element):
        self.name = element.get("name")
        inertial = element.find("inertial")
        self.mass = 0.0
        if inertial is not None:
            self.mass = float(inertial.find("mass").get("value"))
            R, self.com = _origin(inertial)
            i = inertial.find("inertia")
            xx, xy, xz, yy, yz, zz = (float(i.get(k, "0")) for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"))
            self.inertia = R @ np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]]) @ R.T


class _Joint:
    def __init__(self, element):
        self.name = element.get("name")
        self.type = element.get("type")
        self.parent = element.find("parent").get("link")
        self.child = element.find("child").get("link")
        self.R, self.p = _origin(element)
        axis = element.find("axis")
        self.axis = _floats(axis.get("xyz") if axis is not None else "1 0 0", 3)
        limit = element.find("limit")
        self.lower = float(limit.get("lower", "0")) if limit is not None else 0.0
        self.upper = float(limit.get("upper", "0")) if limit is not None else 0.0
        self.effort = float(limit.get("effort", "inf")) if limit is not None else math.inf

    @property
    def identity_origin(self):
        return np.allclose(self.R, np.eye(3), atol=1e-12) and np.allclose(self.p, 0.0, atol=1e-12)


def _read_urdf(path):
    root = ET.parse(path).getroot()
    links = {e.get("name"): _Link(e) for e in root.findall("link")}
    joints = [_Joint(e) for e in root.findall("joint")]
    return links, joints


# ----------------------------------------------------------------------------- building


def _add_contact_sphere(body, name, centre, radius, rgba):
    """A colliding sphere of the robot (a hand's point, a sole's corner) at `centre` in the body."""
    g = body.add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[radius, 0, 0], pos=list(centre))
    _robot_geom_defaults(g)
    g.rgba = rgba
    return g


def _robot_geom_defaults(geom):
    geom.contype, geom.conaffinity = _ROBOT_BITS, _WORLD_BITS
    geom.condim = CONDIM
    geom.priority = 0
    geom.friction = [ROBOT_FRICTION, 0.0, 0.0]
    geom.solref, geom.solimp = list(SOLREF), list(SOLIMP)
    geom.group = 2


def _visual_geom(geom, rgba):
    geom.contype = geom.conaffinity = 0
    geom.group = 1
    geom.rgba = list(rgba)


class RobotBuilder:
    """Builds the robot bodies of a dynbal Model into an MjSpec (see the module docstring)."""

    def __init__(self, model, urdf=None):
        self.model = model
        self.links, joints = _read_urdf(urdf or humanoid_urdf_path())
        joint_order = {name: i for i, name in enumerate(model.joint_names)}
        frame_order = {name: i for i, name in enumerate(model.frame_names)}
        self.children = {name: [] for name in self.links}
        for j in joints:
            self.children[j.parent].append(j)
        for name in self.children:  # dynbal's (depth-first) order, so MuJoCo's dofs come in the same order
            self.children[name].sort(key=lambda j: joint_order.get(j.name, 10_000 + frame_order.get(j.name, 0)))
        childs = {j.child for j in joints}
        roots = [name for name in self.links if name not in childs]
        if len(roots) != 1:
            raise ValueError(f"URDF: expected one root link, found {roots}")
        self.root = roots[0]
        self.sites = []  # (site name, body name)
        self.hinges = []  # joint names in MuJoCo's order
        self.sole_geoms = {}  # contact site name -> list of geom names
        self.hand_geoms = {}
        self.effort = {}
        self._spec = None

    def build(self, spec, base_position=(0.0, 0.0, 1.0)):
        body = spec.worldbody.add_body(name=self.root, pos=list(base_position))
        body.add_freejoint(name="root_joint")
        self._inertial(body, self.links[self.root])
        self._site(body, self.root, np.eye(3), np.zeros(3))
        self._grow(spec, body, self.root, np.eye(3), np.zeros(3))
        for name in self.hinges:
            effort = self.effort[name]
            act = spec.add_actuator(name=name, target=name)
            act.trntype = mujoco.mjtTrn.mjTRN_JOINT
            act.gear = [1.0, 0, 0, 0, 0, 0]
            if math.isfinite(effort):
                act.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
                act.ctrlrange = [-effort, effort]
                act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
                act.forcerange = [-effort, effort]
        return body

    # -- internals

    def _inertial(self, body, link):
        if link.mass <= 0.0:
            raise ValueError(f"URDF: link '{link.name}' ends a moving chain but has no mass")
        body.explicitinertial = True
        body.mass = link.mass
        body.ipos = list(link.com)
        body.fullinertia = [
            link.inertia[0, 0],
            link.inertia[1, 1],
            link.inertia[2, 2],
            link.inertia[0, 1],
            link.inertia[0, 2],
            link.inertia[1, 2],
        ]

    def _site(self, body, name, R, p):
        site = body.add_site(name=name, pos=list(p), quat=list(matrix_quat(R)), size=[0.005, 0, 0])
        site.group = 4
        self.sites.append((name, body.name))
        self._contact_geoms(body, name, R, p)

    def _contact_geoms(self, body, frame, R, p):
        for cs in self.model.contact_sites:
            if cs.frame != frame:
                continue
            verts = np.asarray(cs.vertices)
            if len(verts) == 1:  # a point: a small sphere centred on it (its frame's z need not be the normal)
                centre = p + R @ np.array([verts[0, 0], verts[0, 1], 0.0])
                g = _add_contact_sphere(body, f"{cs.name}_sphere", centre, HAND_SPHERE, [0.9, 0.75, 0.2, 1])
                self.hand_geoms[cs.name] = [g.name]
                continue
            names = []
            for k, (x, y) in enumerate(verts):
                centre = p + R @ np.array([x, y, SOLE_SPHERE])
                g = _add_contact_sphere(body, f"{cs.name}_v{k}", centre, SOLE_SPHERE, [0.2, 0.3, 0.8, 1])
                names.append(g.name)
            self.sole_geoms[cs.name] = names
            prism = np.vstack([np.c_[verts, np.zeros(len(verts))], np.c_[verts, np.full(len(verts), 0.01)]])
            self._spec.add_mesh(name=f"{cs.name}_mesh", uservert=prism.ravel().tolist())
            g = body.add_geom(
                name=f"{cs.name}_prism",
                type=mujoco.mjtGeom.mjGEOM_MESH,
                meshname=f"{cs.name}_mesh",
                pos=list(p),
                quat=list(matrix_quat(R)),
            )
            _visual_geom(g, (0.25, 0.35, 0.75, 0.6))

    def _grow(self, spec, body, link, R, p):
        self._spec = spec
        for j in self.children[link]:
            Rj, pj = R @ j.R, p + R @ j.p
            if j.type == "fixed":
                child = self.links[j.child]
                if child.mass > 0.0:
                    raise NotImplementedError(f"URDF: fixed link '{child.name}' with mass is not supported")
                self._site(body, j.name, Rj, pj)
                self._site(body, j.child, Rj, pj)
                self._grow(spec, body, j.child, Rj, pj)
                continue
            if j.type not in ("revolute", "continuous"):
                raise NotImplementedError(f"URDF: joint '{j.name}' of type {j.type} is not supported")
            chain = [j]
            cur = j.child
            while self.links[cur].mass <= 0.0:
                moving = [c for c in self.children[cur] if c.type != "fixed"]
                if len(moving) != 1 or not moving[0].identity_origin:
                    raise NotImplementedError(f"URDF: massless link '{cur}' is not a plain joint chain")
                chain.append(moving[0])
                cur = moving[0].child
            child = body.add_body(name=cur, pos=list(pj), quat=list(matrix_quat(Rj)))
            for c in chain:
                hinge = child.add_joint(name=c.name, type=mujoco.mjtJoint.mjJNT_HINGE, axis=list(c.axis))
                if c.type == "revolute":
                    hinge.limited = mujoco.mjtLimited.mjLIMITED_TRUE
                    hinge.range = [c.lower, c.upper]
                self.hinges.append(c.name)
                self.effort[c.name] = c.effort
                # the massless links of the chain, and their fixed frames, are not represented
            self._inertial(child, self.links[cur])
            self._site(child, cur, np.eye(3), np.zeros(3))
            self._capsule(body, p, pj)
            self._grow(spec, child, cur, np.eye(3), np.zeros(3))
        if self.links[link].mass > 0 and not [c for c in self.children[link] if c.type != "fixed"]:
            self._capsule(body, p, p + R @ (2.0 * self.links[link].com))  # a leaf: to twice its CoM

    @staticmethod
    def _capsule(body, a, b):
        if np.linalg.norm(np.asarray(b) - np.asarray(a)) < 1e-3:
            return
        g = body.add_geom(type=mujoco.mjtGeom.mjGEOM_CAPSULE, fromto=list(a) + list(b), size=[0.03, 0, 0])
        _visual_geom(g, (0.75, 0.75, 0.78, 1.0))
        g.mass = 0.0


def _rectangle(vertices):
    """(xmin, xmax, ymin, ymax) of an axis-aligned rectangle given as 4 vertices, else None."""
    v = np.asarray(vertices)
    xs, ys = np.unique(np.round(v[:, 0], 12)), np.unique(np.round(v[:, 1], 12))
    if len(v) == 4 and len(xs) == 2 and len(ys) == 2:
        return xs[0], xs[1], ys[0], ys[1]
    return None


def _subtract(rect, hole):
    """rect minus hole (both (xmin, xmax, ymin, ymax), hole inside rect): up to 4 rectangles."""
    x0, x1, y0, y1 = rect
    h0, h1, k0, k1 = hole
    pieces = [(x0, x1, y0, k0), (x0, x1, k1, y1), (x0, h0, k0, k1), (h1, x1, k0, k1)]
    return [r for r in pieces if r[1] - r[0] > 1e-9 and r[3] - r[2] > 1e-9]


def surface_boxes(world):
    """(name, surface, (xmin, xmax, ymin, ymax)) pieces of a World's surfaces: rectangles lying inside
    another rectangle of the same plane are cut out of it."""
    surfaces = list(world.surfaces)
    rects = {}
    for s in surfaces:
        r = _rectangle(s.vertices)
        if r is None:
            raise NotImplementedError(f"surface '{s.name}': only axis-aligned rectangles are supported")
        rects[s.name] = [r]
    for outer in surfaces:
        for inner in surfaces:
            if inner is outer or not (
                np.allclose(inner.rotation, outer.rotation) and np.allclose(inner.position, outer.position)
            ):
                continue
            h = _rectangle(inner.vertices)
            o = _rectangle(outer.vertices)
            if o[0] <= h[0] and h[1] <= o[1] and o[2] <= h[2] and h[3] <= o[3] and h != o:
                rects[outer.name] = [piece for r in rects[outer.name] for piece in _subtract(r, h)]
    out = []
    for s in surfaces:
        for k, r in enumerate(rects[s.name]):
            out.append((s.name if len(rects[s.name]) == 1 else f"{s.name}_{k}", s, r))
    return out


def add_world(spec, world=None, floor=True):
    """The scene's surfaces as boxes (see the module docstring); world None: a flat floor (mu 0.8) at z = 0.
    Returns {geom name: surface name}."""
    geoms = {}
    if world is None:
        w = core.World()
        w.add_surface("floor", [[-5, -5], [5, -5], [5, 5], [-5, 5]], mu=0.8)
        world = w
    for name, s, (x0, x1, y0, y1) in surface_boxes(world):
        R, p = np.asarray(s.rotation), np.asarray(s.position)
        centre = p + R @ np.array([0.5 * (x0 + x1), 0.5 * (y0 + y1), -0.5 * SURFACE_THICKNESS])
        g = spec.worldbody.add_geom(
            name=name,
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[0.5 * (x1 - x0), 0.5 * (y1 - y0), 0.5 * SURFACE_THICKNESS],
            pos=list(centre),
            quat=list(matrix_quat(R)),
        )
        g.contype, g.conaffinity = _WORLD_BITS, _ROBOT_BITS
        g.condim = CONDIM
        g.priority = 1
        g.friction = [s.mu, 0.0, 0.0]
        g.solref, g.solimp = list(SOLREF), list(SOLIMP)
        g.rgba = list(PATCH_RGBA if s.mu < 0.5 else SURFACE_RGBA)
        geoms[name] = s.name
    del floor
    return geoms


class SimModel:
    """A compiled MuJoCo model of a dynbal Model and a world, with the index maps between the two.

    Attributes: spec, mj (MjModel), model (dynbal), sites, sole_geoms / hand_geoms (contact site ->
    geom names), surface_geoms (geom name -> surface name), qpos_index / dof_index (per dynbal joint
    name, MuJoCo's address), actuator (dynbal torque index -> actuator id)."""

    def __init__(self, model, world=None, *, urdf=None, noslip=NOSLIP, timestep=TIMESTEP):
        self.model = model
        spec = mujoco.MjSpec()
        spec.modelname = model.name
        spec.compiler.inertiafromgeom = mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_FALSE
        spec.compiler.autolimits = True
        spec.compiler.degree = False  # joint ranges in radians, as in the URDF
        opt = spec.option
        opt.timestep = timestep
        opt.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
        opt.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
        opt.impratio = IMPRATIO
        opt.noslip_iterations = int(noslip)
        opt.gravity = list(np.asarray(model.gravity, dtype=float))
        spec.visual.global_.offwidth = 960
        spec.visual.global_.offheight = 720
        self.surface_geoms = add_world(spec, world)
        light = spec.worldbody.add_light(pos=[0, 0, 4], dir=[0, 0, -1])
        light.castshadow = False
        builder = RobotBuilder(model, urdf)
        builder.build(spec)
        self.spec = spec
        self.mj = spec.compile()
        self.sites = [name for name, _ in builder.sites]
        self.sole_geoms, self.hand_geoms = builder.sole_geoms, builder.hand_geoms
        mj = self.mj
        self.qpos_index, self.dof_index = {}, {}
        for name in builder.hinges:
            jid = mujoco.mj_name2id(mj, mujoco.mjtObj.mjOBJ_JOINT, name)
            self.qpos_index[name], self.dof_index[name] = int(mj.jnt_qposadr[jid]), int(mj.jnt_dofadr[jid])
        # dynbal q / v index of every MuJoCo qpos / dof entry (hinges only; the base is converted)
        self.q_perm = np.zeros(model.nq - 7, dtype=int)  # dynbal q[7 + k] = mj qpos[q_perm[k]]
        self.v_perm = np.zeros(model.nv - 6, dtype=int)
        for name in builder.hinges:
            self.q_perm[model.joint_q_index(name) - 7] = self.qpos_index[name]
            self.v_perm[model.joint_v_index(name) - 6] = self.dof_index[name]
        self.actuator = np.array(
            [mujoco.mj_name2id(mj, mujoco.mjtObj.mjOBJ_ACTUATOR, name) for name in self._torque_order()], dtype=int
        )
        self.geom_ids = {
            name: mujoco.mj_name2id(mj, mujoco.mjtObj.mjOBJ_GEOM, name)
            for names in list(self.sole_geoms.values()) + list(self.hand_geoms.values())
            for name in names
        }
        self.surface_ids = {
            mujoco.mj_name2id(mj, mujoco.mjtObj.mjOBJ_GEOM, g): s for g, s in self.surface_geoms.items()
        }

    def _torque_order(self):
        """Actuated joints in the order of dynbal's torque vector (v's joints)."""
        names = [n for n in self.model.joint_names if n in self.qpos_index]
        return sorted(names, key=self.model.joint_v_index)

    def xml(self):
        return self.spec.to_xml()

    # -- state conversion
    def to_mujoco(self, q, v, data):
        """Writes dynbal's (q, v) into MjData's qpos, qvel. dynbal: q = [p, quat (x y z w), joints],
        v = [base linear velocity in the base frame, angular velocity in the base frame, joints];
        MuJoCo's free joint: qpos = [p, quat (w x y z)], qvel = [linear velocity in the world frame,
        angular velocity in the base frame]."""
        q, v = np.asarray(q, dtype=float), np.asarray(v, dtype=float)
        data.qpos[0:3] = q[0:3]
        data.qpos[3:7] = [q[6], q[3], q[4], q[5]]
        data.qpos[self.q_perm] = q[7:]
        R = quat_xyzw_matrix(q[3:7])
        data.qvel[0:3] = R @ v[0:3]
        data.qvel[3:6] = v[3:6]
        data.qvel[self.v_perm] = v[6:]

    def from_mujoco(self, data):
        """(q, v) in dynbal's conventions from MjData (see to_mujoco)."""
        q = np.empty(self.model.nq)
        v = np.empty(self.model.nv)
        q[0:3] = data.qpos[0:3]
        w, x, y, z = data.qpos[3:7]
        n = math.sqrt(w * w + x * x + y * y + z * z)
        q[3:7] = np.array([x, y, z, w]) / n
        q[7:] = data.qpos[self.q_perm]
        R = quat_xyzw_matrix(q[3:7])
        v[0:3] = R.T @ data.qvel[0:3]
        v[3:6] = data.qvel[3:6]
        v[6:] = data.qvel[self.v_perm]
        return q, v

    def velocity_map(self, q):
        """T with v_mujoco (dynbal's dof order) = T v_dynbal: blockdiag(R, I, I)."""
        T = np.eye(self.model.nv)
        T[0:3, 0:3] = quat_xyzw_matrix(np.asarray(q)[3:7])
        return T

    def dof_perm(self):
        """MuJoCo dof index of every dynbal v index."""
        return np.concatenate([np.arange(6), self.v_perm])

    def apply_torques(self, data, tau):
        """tau in dynbal's torque order (v's joints) as the motors' controls."""
        data.ctrl[self.actuator] = tau


def quat_xyzw_matrix(quat):
    x, y, z, w = quat
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )
