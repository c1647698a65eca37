#!/usr/bin/env python3
"""Generate data/robots/humanoid.urdf, the built-in 33-DoF humanoid of dbm.

The robot resembles an adult male of 75 kg and 1.75 m, as in the simulations of the DBM paper
(section 5): a floating base (pelvis + trunk, one rigid body), two 7-DoF legs (hip yaw/roll/pitch,
knee, ankle pitch/roll, toes), two 6-DoF arms (shoulder pitch/roll/yaw, elbow, forearm
pronation, wrist) and a 1-DoF head (yaw): 27 joints, 6 + 27 = 33 DoF.

Source of the numbers: D. A. Winter, Biomechanics and Motor Control of Human Movement, Wiley,
Table 4.1 (segment mass / total mass, centre of mass / segment length from the proximal end,
radius of gyration about the centre of mass / segment length) and Fig. 4.1 (segment lengths as
fractions of body height H, after Drillis and Contini). The values used are listed in SEGMENTS
and LENGTHS below. Where Winter gives nothing we state our own estimate (marked "estimate"):
  * Winter gives one radius of gyration per segment (about a transverse axis); we use it for both
    transverse axes and take the longitudinal inertia of a uniform cylinder of radius RADII[...];
  * the trunk (Winter's "trunk", greater trochanter to glenohumeral joint, 49.7 %) is a uniform
    box of the hip width by TRUNK_DEPTH;
  * the head yaw joint sits at C7-T1, taken NECK_ABOVE_SHOULDER above shoulder height;
  * the toes carry TOE_MASS_FRACTION of Winter's foot mass;
  * joint centres: hips HIP_SEPARATION apart, shoulders SHOULDER_SEPARATION apart.
Joint ranges are typical human ranges of motion (degrees, in JOINTS); effort limits are 130 N m at
knees and ankles as in the paper, smaller plausible values elsewhere.

Axes: x forward, y left, z up; at q = 0 the robot stands upright with the arms hanging and the
pelvis frame midway between the hip joint centres.

Contact sites ride along in <dbm_contact> elements, which urdfdom ignores and dbm reads: a 5-sided
sole polygon in each foot's sole frame (z = 0 on the sole, +z into the foot) and a contact point
at each palm centre (frame z axis along the palm normal, pointing into the hand).

Run:  python3 scripts/make_humanoid_urdf.py  (rewrites data/robots/humanoid.urdf)
"""
import math
import os
import sys

TOTAL_MASS = 75.0  # kg
HEIGHT = 1.75  # m

# Winter, Table 4.1: mass fraction, CoM fraction from the proximal end, radius of gyration fraction.
SEGMENTS = {
    "hand": (0.006, 0.506, 0.297),
    "forearm": (0.016, 0.430, 0.303),
    "upper_arm": (0.028, 0.436, 0.322),
    "foot": (0.0145, 0.50, 0.475),
    "shank": (0.0465, 0.433, 0.302),
    "thigh": (0.100, 0.433, 0.323),
    "head_neck": (0.081, 1.000, 0.495),
    "trunk": (0.497, 0.50, None),
}

# Winter, Fig. 4.1: heights and lengths as fractions of H.
LENGTHS = {
    "shoulder_height": 0.818,
    "hip_height": 0.530,
    "knee_height": 0.285,
    "ankle_height": 0.039,
    "upper_arm": 0.186,
    "forearm": 0.146,
    "hand": 0.108,
    "foot_length": 0.152,
    "foot_width": 0.055,
    "hip_width": 0.191,
    "chin_height": 0.870,
}

# Estimates (not in Winter), see the module docstring.
RADII = {"thigh": 0.075, "shank": 0.050, "upper_arm": 0.045, "forearm": 0.035, "hand": 0.030, "foot": 0.040}
TRUNK_DEPTH = 0.20  # m
NECK_ABOVE_SHOULDER = 0.035  # m
HEAD_LONGITUDINAL_RATIO = 0.7  # longitudinal / transverse inertia of the head
TOE_MASS_FRACTION = 0.1
HIP_SEPARATION = 0.175  # m
SHOULDER_SEPARATION = 0.38  # m
HEEL_BEHIND_ANKLE = 0.05  # m
TOE_JOINT_AHEAD_OF_ANKLE = 0.15  # m (metatarsophalangeal joints)
TOE_JOINT_ABOVE_SOLE = 0.02  # m

# Joint ranges (degrees) for the left side; the right side mirrors roll and yaw.
# Signs: pitch > 0 moves a hanging segment backwards (so hip flexion < 0, knee flexion > 0,
# ankle plantar flexion > 0); roll > 0 moves a left limb outwards; yaw about the segment axis.
JOINTS = {
    "hip_yaw": (-45, 45, 150, 8),  # (lower, upper, effort N m, velocity rad/s)
    "hip_roll": (-30, 45, 150, 8),
    "hip_pitch": (-120, 30, 150, 8),
    "knee": (0, 135, 130, 10),
    "ankle_pitch": (-20, 50, 130, 10),
    "ankle_roll": (-35, 20, 130, 10),
    "toe": (-70, 40, 30, 10),
    "shoulder_pitch": (-180, 60, 80, 10),
    "shoulder_roll": (-30, 180, 80, 10),
    "shoulder_yaw": (-70, 90, 60, 10),
    "elbow": (-150, 0, 60, 10),
    "forearm_yaw": (-80, 80, 20, 10),
    "wrist_pitch": (-70, 80, 20, 10),
    "neck_yaw": (-80, 80, 20, 8),
}
AXES = {"yaw": "0 0 1", "roll": "1 0 0", "pitch": "0 1 0", "knee": "0 1 0", "toe": "0 1 0", "elbow": "0 1 0"}


def segment(name, length):
    """(mass, CoM distance from the proximal joint, transverse inertia) of a Winter segment."""
    mass_fraction, com_fraction, gyration_fraction = SEGMENTS[name]
    mass = mass_fraction * TOTAL_MASS
    radius_of_gyration = gyration_fraction * length
    return mass, com_fraction * length, mass * radius_of_gyration ** 2


def fmt(*values):
    return " ".join(f"{v:.6g}" for v in values)


class Urdf:
    def __init__(self):
        self.lines = []

    def link(self, name, mass=None, com=(0, 0, 0), inertia=(0, 0, 0)):
        if mass is None:
            self.lines.append(f'  <link name="{name}"/>')
            return
        ixx, iyy, izz = inertia
        assert ixx + iyy >= izz and iyy + izz >= ixx and ixx + izz >= iyy, name
        self.lines += [
            f'  <link name="{name}">',
            "    <inertial>",
            f'      <origin xyz="{fmt(*com)}" rpy="0 0 0"/>',
            f'      <mass value="{mass:.6g}"/>',
            f'      <inertia ixx="{ixx:.6g}" ixy="0" ixz="0" iyy="{iyy:.6g}" iyz="0" izz="{izz:.6g}"/>',
            "    </inertial>",
            "  </link>",
        ]

    def joint(self, name, kind, parent, child, xyz=(0, 0, 0), rpy=(0, 0, 0), axis=None, limits=None):
        self.lines += [f'  <joint name="{name}" type="{kind}">',
                       f'    <parent link="{parent}"/>', f'    <child link="{child}"/>',
                       f'    <origin xyz="{fmt(*xyz)}" rpy="{fmt(*rpy)}"/>']
        if axis:
            self.lines.append(f'    <axis xyz="{axis}"/>')
        if limits:
            lower, upper, effort, velocity = limits
            self.lines.append(f'    <limit lower="{math.radians(lower):.6g}" upper="{math.radians(upper):.6g}" '
                              f'effort="{effort:.6g}" velocity="{velocity:.6g}"/>')
        self.lines.append("  </joint>")


def limits_for(joint, side):
    lower, upper, effort, velocity = JOINTS[joint]
    mirrored = side == "right" and (joint.endswith("roll") or joint.endswith("yaw"))
    return (-upper, -lower, effort, velocity) if mirrored else (lower, upper, effort, velocity)


def axis_for(joint):
    return AXES[joint.split("_")[-1]] if joint.split("_")[-1] in AXES else AXES[joint]


def chain(urdf, side, parent, joints, origin, last_child):
    """Consecutive joints at one point (a spherical joint as three revolutes), massless links between."""
    current = parent
    for k, joint in enumerate(joints):
        child = last_child if k == len(joints) - 1 else f"{side}_{joint}_link"
        if child != last_child:
            urdf.link(child)
        urdf.joint(f"{side}_{joint}", "revolute", current, child, xyz=origin if k == 0 else (0, 0, 0),
                   axis=axis_for(joint), limits=limits_for(joint, side))
        current = child


def sole_polygon(side):
    """Convex pentagon (counter-clockwise) of the foot print behind the toe joints, sole frame."""
    half_width = 0.5 * LENGTHS["foot_width"] * HEIGHT - 0.003
    left = [(-HEEL_BEHIND_ANKLE, -0.025), (TOE_JOINT_AHEAD_OF_ANKLE, -half_width),
            (TOE_JOINT_AHEAD_OF_ANKLE - 0.02, half_width), (0.05, half_width - 0.002), (-HEEL_BEHIND_ANKLE, 0.025)]
    points = left if side == "left" else [(x, -y) for (x, y) in reversed(left)]
    n = len(points)
    for i in range(n):  # strictly convex, counter-clockwise
        (x0, y0), (x1, y1), (x2, y2) = points[i], points[(i + 1) % n], points[(i + 2) % n]
        assert (x1 - x0) * (y2 - y1) - (y1 - y0) * (x2 - x1) > 1e-6, (side, i)
    return points


def build():
    H, u = HEIGHT, Urdf()
    trunk_length = (LENGTHS["shoulder_height"] - LENGTHS["hip_height"]) * H
    hip_width = LENGTHS["hip_width"] * H
    trunk_mass = SEGMENTS["trunk"][0] * TOTAL_MASS

    def box(a, b):  # principal moment of the trunk as a box with sides a, b across the axis
        return trunk_mass * (a * a + b * b) / 12.0

    u.link("pelvis", trunk_mass, (0, 0, SEGMENTS["trunk"][1] * trunk_length),
           (box(hip_width, trunk_length), box(TRUNK_DEPTH, trunk_length), box(hip_width, TRUNK_DEPTH)))

    # Head: yaw at C7-T1, CoM at the ear canal (Winter: 100 % of C7-T1 -> ear canal).
    neck_z = trunk_length + NECK_ABOVE_SHOULDER
    ear_canal = 0.5 * (LENGTHS["chin_height"] + 1.0) * H - LENGTHS["hip_height"] * H
    head_length = ear_canal - neck_z
    m, c, i = segment("head_neck", head_length)
    u.link("head", m, (0, 0, c), (i, i, HEAD_LONGITUDINAL_RATIO * i))
    u.joint("neck_yaw", "revolute", "pelvis", "head", xyz=(0, 0, neck_z), axis="0 0 1", limits=JOINTS["neck_yaw"])

    thigh = (LENGTHS["hip_height"] - LENGTHS["knee_height"]) * H
    shank = (LENGTHS["knee_height"] - LENGTHS["ankle_height"]) * H
    ankle_height = LENGTHS["ankle_height"] * H
    upper_arm, forearm, hand = LENGTHS["upper_arm"] * H, LENGTHS["forearm"] * H, LENGTHS["hand"] * H
    sites = []
    for side, sign in (("left", 1.0), ("right", -1.0)):
        # Leg.
        m, c, i = segment("thigh", thigh)
        u.link(f"{side}_thigh", m, (0, 0, -c), (i, i, 0.5 * m * RADII["thigh"] ** 2))
        chain(u, side, "pelvis", ["hip_yaw", "hip_roll", "hip_pitch"], (0, sign * HIP_SEPARATION / 2, 0),
              f"{side}_thigh")
        m, c, i = segment("shank", shank)
        u.link(f"{side}_shank", m, (0, 0, -c), (i, i, 0.5 * m * RADII["shank"] ** 2))
        u.joint(f"{side}_knee", "revolute", f"{side}_thigh", f"{side}_shank", xyz=(0, 0, -thigh), axis="0 1 0",
                limits=limits_for("knee", side))
        # Foot: Winter's foot segment runs from the ankle to the head of metatarsal II.
        foot_segment = math.hypot(TOE_JOINT_AHEAD_OF_ANKLE, ankle_height - TOE_JOINT_ABOVE_SOLE)
        m, c, i = segment("foot", foot_segment)
        toe_mass = TOE_MASS_FRACTION * m
        m -= toe_mass
        direction = (TOE_JOINT_AHEAD_OF_ANKLE / foot_segment, -(ankle_height - TOE_JOINT_ABOVE_SOLE) / foot_segment)
        u.link(f"{side}_ankle_pitch_link")
        u.joint(f"{side}_ankle_pitch", "revolute", f"{side}_shank", f"{side}_ankle_pitch_link", xyz=(0, 0, -shank),
                axis="0 1 0", limits=limits_for("ankle_pitch", side))
        u.link(f"{side}_foot", m, (c * direction[0], 0, c * direction[1]),
               (0.5 * m * RADII["foot"] ** 2, (1 - TOE_MASS_FRACTION) * i, (1 - TOE_MASS_FRACTION) * i))
        u.joint(f"{side}_ankle_roll", "revolute", f"{side}_ankle_pitch_link", f"{side}_foot", axis="1 0 0",
                limits=limits_for("ankle_roll", side))
        toe_length = (LENGTHS["foot_length"] * H - HEEL_BEHIND_ANKLE - TOE_JOINT_AHEAD_OF_ANKLE)
        toe_inertia = toe_mass * (toe_length ** 2) / 12.0
        u.link(f"{side}_toes", toe_mass, (0.5 * toe_length, 0, -0.5 * TOE_JOINT_ABOVE_SOLE),
               (toe_inertia, toe_inertia * 0.3, toe_inertia))
        u.joint(f"{side}_toe", "revolute", f"{side}_foot", f"{side}_toes",
                xyz=(TOE_JOINT_AHEAD_OF_ANKLE, 0, -(ankle_height - TOE_JOINT_ABOVE_SOLE)), axis="0 1 0",
                limits=limits_for("toe", side))
        u.link(f"{side}_sole")
        u.joint(f"{side}_sole_joint", "fixed", f"{side}_foot", f"{side}_sole", xyz=(0, 0, -ankle_height))
        sites.append((f"{side}_sole", f"{side}_sole", sole_polygon(side)))

        # Arm.
        m, c, i = segment("upper_arm", upper_arm)
        u.link(f"{side}_upper_arm", m, (0, 0, -c), (i, i, 0.5 * m * RADII["upper_arm"] ** 2))
        chain(u, side, "pelvis", ["shoulder_pitch", "shoulder_roll", "shoulder_yaw"],
              (0, sign * SHOULDER_SEPARATION / 2, trunk_length), f"{side}_upper_arm")
        u.link(f"{side}_elbow_link")
        u.joint(f"{side}_elbow", "revolute", f"{side}_upper_arm", f"{side}_elbow_link", xyz=(0, 0, -upper_arm),
                axis="0 1 0", limits=limits_for("elbow", side))
        m, c, i = segment("forearm", forearm)
        u.link(f"{side}_forearm", m, (0, 0, -c), (i, i, 0.5 * m * RADII["forearm"] ** 2))
        u.joint(f"{side}_forearm_yaw", "revolute", f"{side}_elbow_link", f"{side}_forearm", axis="0 0 1",
                limits=limits_for("forearm_yaw", side))
        m, c, i = segment("hand", hand)
        u.link(f"{side}_hand", m, (0, 0, -c), (i, i, 0.5 * m * RADII["hand"] ** 2))
        u.joint(f"{side}_wrist_pitch", "revolute", f"{side}_forearm", f"{side}_hand", xyz=(0, 0, -forearm),
                axis="0 1 0", limits=limits_for("wrist_pitch", side))
        # Palm centre, on the palm side (palms face the thighs at q = 0); frame z into the hand.
        u.link(f"{side}_hand_contact")
        u.joint(f"{side}_hand_contact_joint", "fixed", f"{side}_hand", f"{side}_hand_contact",
                xyz=(0, -sign * 0.02, -0.4 * hand), rpy=(-sign * math.pi / 2, 0, 0))
        sites.append((f"{side}_hand_contact", f"{side}_hand_contact", [(0.0, 0.0)]))

    header = [
        '<?xml version="1.0"?>',
        "<!-- Generated by scripts/make_humanoid_urdf.py; do not edit by hand. -->",
        "<!-- A 75 kg, 1.75 m adult male after Winter's anthropometric tables: floating base + 27 joints = 33 DoF. -->",
        '<robot name="dbm_humanoid">',
        "  <!-- Contact sites read by dbm (urdfdom ignores them): convex polygons, counter-clockwise, in the x-y plane",
        "       of the named frame (metres; z = 0 is the contact surface, +z points into the robot);"
        " one vertex = point. -->",
    ]
    for name, frame, points in sites:
        vertices = "; ".join(f"{x:.4f} {y:.4f}" for x, y in points)
        header.append(f'  <dbm_contact name="{name}" frame="{frame}" vertices="{vertices}"/>')
    return "\n".join(header + u.lines + ["</robot>", ""])


def main():
    out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "robots", "humanoid.urdf")
    if len(sys.argv) > 1:
        out = sys.argv[1]
    with open(out, "w") as f:
        f.write(build())
    print("wrote", os.path.normpath(out))


if __name__ == "__main__":
    main()
