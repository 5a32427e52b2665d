#!/usr/bin/env python3
"""Writes hrp2.urdf: an HRP-2-class humanoid built from published figures only.

Why a script: the link inertias follow from the shapes and masses, the left side mirrors the right,
and the joint ranges come from one table; writing them by hand invites slips. Run it from this
folder (python3 make_hrp2_urdf.py) and commit both the script and its output.

Sources: Kaneko et al., "Humanoid robot HRP-2", ICRA 2004 (height 1.539 m, width 0.621 m, depth
0.355 m, 58 kg with batteries, 30 DoF, ankle 0.105 m above the sole) and the joint range table
restated in docs REFERENCE.md section 9. Link lengths, masses and shapes are plausible guesses that
reproduce those figures; they are NOT the maker's model (which is not public).

Frames: z up, x forward, q = 0 is standing straight with the arms down. Axes: yaw z, roll x,
pitch y. Mirroring in y keeps pitch ranges and negates-and-swaps roll and yaw ranges.
"""
import math

DEG = math.pi / 180.0

# Joint range table, right side, degrees (REFERENCE.md section 9, from Kaneko et al. 2004).
RANGE = {
    "hip_yaw": (-45, 30), "hip_roll": (-35, 20), "hip_pitch": (-125, 42), "knee": (0, 150),
    "ankle_pitch": (-75, 42), "ankle_roll": (-20, 35),
    "chest_yaw": (-45, 45), "chest_pitch": (-5, 60),
    "head_yaw": (-45, 45), "head_pitch": (-30, 45),
    "shoulder_pitch": (-180, 60), "shoulder_roll": (-95, 10), "shoulder_yaw": (-90, 90),
    "elbow": (-135, 0), "wrist_yaw": (-90, 90), "wrist_pitch": (-90, 90), "hand": (-16, 60),
}
# Velocity limits (rad/s) and effort limits (N m): plausible for harmonic-drive joints of this size.
VELOCITY = {"hip_yaw": 4.0, "hip_roll": 4.0, "hip_pitch": 4.0, "knee": 5.0, "ankle_pitch": 5.0,
            "ankle_roll": 5.0, "chest_yaw": 3.0, "chest_pitch": 3.0, "head_yaw": 5.0,
            "head_pitch": 5.0, "shoulder_pitch": 4.0, "shoulder_roll": 4.0, "shoulder_yaw": 5.0,
            "elbow": 5.0, "wrist_yaw": 6.0, "wrist_pitch": 6.0, "hand": 6.0}
EFFORT = {"hip_yaw": 120.0, "hip_roll": 200.0, "hip_pitch": 250.0, "knee": 250.0,
          "ankle_pitch": 200.0, "ankle_roll": 120.0, "chest_yaw": 150.0, "chest_pitch": 200.0,
          "head_yaw": 15.0, "head_pitch": 15.0, "shoulder_pitch": 90.0, "shoulder_roll": 90.0,
          "shoulder_yaw": 60.0, "elbow": 60.0, "wrist_yaw": 25.0, "wrist_pitch": 25.0, "hand": 10.0}
AXIS = {"yaw": (0, 0, 1), "roll": (1, 0, 0), "pitch": (0, 1, 0)}
KIND = {"hip_yaw": "yaw", "hip_roll": "roll", "hip_pitch": "pitch", "knee": "pitch",
        "ankle_pitch": "pitch", "ankle_roll": "roll", "chest_yaw": "yaw", "chest_pitch": "pitch",
        "head_yaw": "yaw", "head_pitch": "pitch", "shoulder_pitch": "pitch",
        "shoulder_roll": "roll", "shoulder_yaw": "yaw", "elbow": "pitch", "wrist_yaw": "yaw",
        "wrist_pitch": "pitch", "hand": "pitch"}

# Geometry (m). Sole at z = 0 when standing straight.
ANKLE_HEIGHT = 0.105      # Kaneko 2004
SHANK = 0.30
THIGH = 0.30
HIP_YAW_TO_ROLL = 0.045   # the hip yaw axis sits above the intersecting roll/pitch axes
HIP_Y = 0.06              # hip yaw joints 0.12 m apart
HIP_Y_OFFSET = 0.035      # lateral offset yaw -> roll: feet centres 0.19 m apart
WAIST_TO_CHEST = 0.11
CHEST_YAW_TO_PITCH = 0.04
CHEST_TO_SHOULDER = (0.0, 0.25, 0.38)
CHEST_TO_NECK = 0.45
NECK_YAW_TO_PITCH = 0.02
UPPER_ARM = 0.25
FOREARM = 0.25
HEIGHT = 1.539            # Kaneko 2004, top of head to sole
WIDTH = 0.621
DEPTH = 0.355
HEAD_BOX_HEIGHT = HEIGHT - (ANKLE_HEIGHT + SHANK + THIGH + HIP_YAW_TO_ROLL + WAIST_TO_CHEST
                            + CHEST_YAW_TO_PITCH + CHEST_TO_NECK + NECK_YAW_TO_PITCH)
UPPER_ARM_RADIUS = WIDTH / 2 - CHEST_TO_SHOULDER[1]   # arms down: the widest point

# (shape, size, centre): box size = (x, y, z); cylinder size = (radius, length) along z.
# Masses (kg) sum to 58.0 exactly; the chest carries the computers and batteries.
LINKS = {
    "WAIST": (9.0, "box", (0.20, 0.26, 0.14), (0.0, 0.0, 0.04)),
    "LEG_LINK0": (0.9, "cylinder", (0.05, 0.045), (0.0, 0.0, -0.0225)),
    "LEG_LINK1": (1.0, "box", (0.10, 0.08, 0.08), (0.0, 0.0, 0.0)),
    "LEG_LINK2": (3.4, "cylinder", (0.06, THIGH), (0.0, 0.0, -THIGH / 2)),
    "LEG_LINK3": (2.1, "cylinder", (0.055, SHANK), (0.0, 0.0, -SHANK / 2)),
    "LEG_LINK4": (0.5, "box", (0.06, 0.06, 0.06), (0.0, 0.0, 0.0)),
    "LEG_LINK5": (1.1, "box", (0.24, 0.136, 0.04), (0.015, 0.0, -ANKLE_HEIGHT + 0.02)),
    "CHEST_LINK0": (0.8, "cylinder", (0.07, CHEST_YAW_TO_PITCH), (0.0, 0.0, CHEST_YAW_TO_PITCH / 2)),
    "CHEST_LINK1": (19.8, "box", (DEPTH, 0.30, 0.42), (DEPTH / 2 - 0.165, 0.0, 0.23)),
    "HEAD_LINK0": (0.3, "cylinder", (0.035, NECK_YAW_TO_PITCH), (0.0, 0.0, NECK_YAW_TO_PITCH / 2)),
    "HEAD_LINK1": (1.9, "box", (0.17, 0.16, HEAD_BOX_HEIGHT), (0.01, 0.0, HEAD_BOX_HEIGHT / 2)),
    "ARM_LINK0": (0.7, "box", (0.10, 0.10, 0.10), (0.0, 0.0, 0.0)),
    "ARM_LINK1": (0.5, "box", (0.08, 0.08, 0.08), (0.0, 0.0, 0.0)),
    "ARM_LINK2": (1.3, "cylinder", (UPPER_ARM_RADIUS, UPPER_ARM), (0.0, 0.0, -UPPER_ARM / 2)),
    "ARM_LINK3": (0.9, "cylinder", (0.05, FOREARM), (0.0, 0.0, -FOREARM / 2)),
    "ARM_LINK4": (0.2, "cylinder", (0.04, 0.02), (0.0, 0.0, 0.0)),
    "ARM_LINK5": (0.4, "box", (0.08, 0.05, 0.14), (0.0, 0.0, -0.07)),
    "HAND_LINK0": (0.1, "box", (0.02, 0.03, 0.08), (0.0, 0.0, -0.04)),
}


def inertia(mass, shape, size):
    """Principal inertia about the shape centre (solid box or cylinder along z)."""
    if shape == "box":
        x, y, z = size
        return (mass * (y * y + z * z) / 12, mass * (x * x + z * z) / 12,
                mass * (x * x + y * y) / 12)
    r, length = size
    side = mass * (3 * r * r + length * length) / 12
    return (side, side, mass * r * r / 2)


def fmt(v):
    return " ".join(f"{x:.6g}" for x in v)


def geometry(shape, size):
    if shape == "box":
        return f'<box size="{fmt(size)}"/>'
    if shape == "sphere":
        return f'<sphere radius="{size[0]:.6g}"/>'
    return f'<cylinder radius="{size[0]:.6g}" length="{size[1]:.6g}"/>'


# Collision proxies that differ from the visual shape: (shape, size, centre, rpy) per element, several
# per link where one box would touch what the real robot does not. A proxy here is a guess at the
# robot's published outline (Kaneko et al. 2004, fig. 1 and the photographs), made so that within the
# joint ranges only contacts the real robot can make are flagged; tests/self_collision_sweep_test.cpp
# sweeps every joint to check it.
#  - Head: the head box's lower front edge would dip into the chest box for any head pitch over
#    18 deg, a contact the real, rounded head does not make: its proxy is the sphere inside the box
#    (at the full 45 deg pitch it clears the chest by 3 mm).
#  - Chest: one 0.42 m box whose lower edge is 2 cm above the chest-pitch axis sinks its front
#    corner 11 cm into the waist at the 60 deg of pitch the joint allows. HRP-2's trunk narrows above
#    the waist joint (the chest unit sits on a slim lower trunk), so the proxy is the chest box from
#    CHEST_BOX_BOTTOM up plus a lower trunk rounded about an axis parallel to the pitch axis. The box
#    bottom is where, at 60 deg of pitch and any chest yaw, its front edge passes outside the waist's
#    top corners (0.164 m from the yaw axis; 2 cm to spare); the round part's lowest point at 60 deg,
#    0.5 * 0.10 - 0.07 = -0.02 m, stays 2 cm above the waist top (0.04 m below the pitch axis).
#  - Forearm: its proxy stops FOREARM_SHORT above the wrist pitch axis. Those last centimetres are the
#    wrist's housing (the wrist yaw link's own proxy), beside which the hand folds at the +-90 deg the
#    wrist pitch allows; a forearm cylinder down to the axis put the folded hand 2 cm inside it.
#  - Upper arm: its proxy tapers (0.0605 m at the shoulder, 0.05 m from mid-arm to the elbow): with
#    the full-width cylinder the elbow rim entered the chest side at the 10 deg inward roll the
#    shoulder allows, which is the roll limit HRP-2 has so that its arms clear the trunk.
CHEST_BOX_BOTTOM = 0.14
CHEST_TOP = LINKS["CHEST_LINK1"][3][2] + LINKS["CHEST_LINK1"][2][2] / 2
UPPER_ARM_TOP = 0.12
FOREARM_SHORT = 0.06
QUARTER = math.pi / 2
COLLISION = {
    "HEAD_LINK1": [("sphere", (0.08,), (0.01, 0.0, HEAD_BOX_HEIGHT / 2), (0, 0, 0))],
    "CHEST_LINK1": [
        ("box", (DEPTH, 0.30, CHEST_TOP - CHEST_BOX_BOTTOM),
         (DEPTH / 2 - 0.165, 0.0, (CHEST_TOP + CHEST_BOX_BOTTOM) / 2), (0, 0, 0)),
        ("cylinder", (0.07, 0.22), (0.0, 0.0, 0.10), (QUARTER, 0, 0)),
    ],
    "ARM_LINK3": [("cylinder", (0.05, FOREARM - FOREARM_SHORT), (0.0, 0.0, -(FOREARM - FOREARM_SHORT) / 2), (0, 0, 0))],
    "ARM_LINK2": [
        ("cylinder", (UPPER_ARM_RADIUS, UPPER_ARM_TOP), (0.0, 0.0, -UPPER_ARM_TOP / 2), (0, 0, 0)),
        ("cylinder", (0.05, UPPER_ARM - UPPER_ARM_TOP), (0.0, 0.0, -(UPPER_ARM + UPPER_ARM_TOP) / 2), (0, 0, 0)),
    ],
}


def collision_xml(key):
    mass, shape, size, centre = LINKS[key]
    out = []
    for c_shape, c_size, c_centre, c_rpy in COLLISION.get(key, [(shape, size, centre, (0, 0, 0))]):
        out.append(f"""    <collision>
      <origin xyz="{fmt(c_centre)}" rpy="{fmt(c_rpy)}"/>
      <geometry>{geometry(c_shape, c_size)}</geometry>
    </collision>
""")
    return "".join(out)


def link_xml(name, key, material):
    mass, shape, size, centre = LINKS[key]
    ixx, iyy, izz = inertia(mass, shape, size)
    geo = geometry(shape, size)
    return f"""  <link name="{name}">
    <inertial>
      <origin xyz="{fmt(centre)}" rpy="0 0 0"/>
      <mass value="{mass:.6g}"/>
      <inertia ixx="{ixx:.6g}" ixy="0" ixz="0" iyy="{iyy:.6g}" iyz="0" izz="{izz:.6g}"/>
    </inertial>
    <visual>
      <origin xyz="{fmt(centre)}" rpy="0 0 0"/>
      <geometry>{geo}</geometry>
      <material name="{material}"/>
    </visual>
{collision_xml(key)}  </link>
"""


def frame_xml(name, parent, xyz):
    return f"""  <link name="{name}"/>
  <joint name="{name}_FIXED" type="fixed">
    <parent link="{parent}"/>
    <child link="{name}"/>
    <origin xyz="{fmt(xyz)}" rpy="0 0 0"/>
  </joint>
"""


def joint_xml(name, parent, child, xyz, role, left):
    lo, hi = RANGE[role]
    if left and KIND[role] in ("roll", "yaw"):
        lo, hi = -hi, -lo
    return f"""  <joint name="{name}" type="revolute">
    <parent link="{parent}"/>
    <child link="{child}"/>
    <origin xyz="{fmt(xyz)}" rpy="0 0 0"/>
    <axis xyz="{fmt(AXIS[KIND[role]])}"/>
    <limit lower="{lo * DEG:.6f}" upper="{hi * DEG:.6f}" velocity="{VELOCITY[role]:g}" effort="{EFFORT[role]:g}"/>
  </joint>
"""


def leg(side):
    left = side == "L"
    s = 1.0 if left else -1.0
    p = f"{side}LEG_"
    chain = [
        ("WAIST", (0, s * HIP_Y, 0), "hip_yaw"),
        (p + "LINK0", (0, s * HIP_Y_OFFSET, -HIP_YAW_TO_ROLL), "hip_roll"),
        (p + "LINK1", (0, 0, 0), "hip_pitch"),
        (p + "LINK2", (0, 0, -THIGH), "knee"),
        (p + "LINK3", (0, 0, -SHANK), "ankle_pitch"),
        (p + "LINK4", (0, 0, 0), "ankle_roll"),
    ]
    out = []
    for i, (parent, xyz, role) in enumerate(chain):
        out.append(joint_xml(f"{p}JOINT{i}", parent, f"{p}LINK{i}", xyz, role, left))
        out.append(link_xml(f"{p}LINK{i}", f"LEG_LINK{i}", "grey"))
    out.append(frame_xml(p + "SOLE", p + "LINK5", (0, 0, -ANKLE_HEIGHT)))
    return out


def arm(side):
    left = side == "L"
    s = 1.0 if left else -1.0
    p = f"{side}ARM_"
    sx, sy, sz = CHEST_TO_SHOULDER
    chain = [
        ("CHEST_LINK1", (sx, s * sy, sz), "shoulder_pitch"),
        (p + "LINK0", (0, 0, 0), "shoulder_roll"),
        (p + "LINK1", (0, 0, 0), "shoulder_yaw"),
        (p + "LINK2", (0, 0, -UPPER_ARM), "elbow"),
        (p + "LINK3", (0, 0, -FOREARM), "wrist_yaw"),
        (p + "LINK4", (0, 0, 0), "wrist_pitch"),
    ]
    out = []
    for i, (parent, xyz, role) in enumerate(chain):
        out.append(joint_xml(f"{p}JOINT{i}", parent, f"{p}LINK{i}", xyz, role, left))
        out.append(link_xml(f"{p}LINK{i}", f"ARM_LINK{i}", "white"))
    h = f"{side}HAND_"
    out.append(joint_xml(h + "JOINT0", p + "LINK5", h + "LINK0", (0.04, 0, -0.03), "hand", left))
    out.append(link_xml(h + "LINK0", "HAND_LINK0", "grey"))
    # The wrist frame sits at the wrist pitch axis, where the wrist markers are (HN P_lh, P_rh).
    out.append(frame_xml(p + "WRIST", p + "LINK5", (0, 0, 0)))
    return out


def trunk_and_head():
    out = [joint_xml("CHEST_JOINT0", "WAIST", "CHEST_LINK0", (0, 0, WAIST_TO_CHEST), "chest_yaw", False),
           link_xml("CHEST_LINK0", "CHEST_LINK0", "white"),
           joint_xml("CHEST_JOINT1", "CHEST_LINK0", "CHEST_LINK1", (0, 0, CHEST_YAW_TO_PITCH),
                     "chest_pitch", False),
           link_xml("CHEST_LINK1", "CHEST_LINK1", "white")]
    head = [joint_xml("HEAD_JOINT0", "CHEST_LINK1", "HEAD_LINK0", (0, 0, CHEST_TO_NECK), "head_yaw", False),
            link_xml("HEAD_LINK0", "HEAD_LINK0", "grey"),
            joint_xml("HEAD_JOINT1", "HEAD_LINK0", "HEAD_LINK1", (0, 0, NECK_YAW_TO_PITCH),
                      "head_pitch", False),
            link_xml("HEAD_LINK1", "HEAD_LINK1", "white"),
            frame_xml("HEAD_CENTER", "HEAD_LINK1", LINKS["HEAD_LINK1"][3]),
            frame_xml("GAZE", "HEAD_LINK1", (0.095, 0, 0.09))]
    return out, head


HEADER = """<?xml version="1.0"?>
<!--
  hrp2.urdf: an HRP-2-CLASS humanoid for mimic, 30 DoF, OpenHRP joint names and order.

  AN APPROXIMATION BUILT FROM PUBLISHED FIGURES, NOT THE MAKER'S MODEL (Kawada/AIST do not publish
  one). Figures matched: height 1.539 m (sole to top of head, standing straight), width 0.621 m
  (arms down), depth 0.355 m, total mass 58 kg, ankle axis 0.105 m above the sole, joint ranges of
  Kaneko et al., "Humanoid robot HRP-2", ICRA 2004. Link lengths, masses, shapes, velocity and
  effort limits are plausible guesses; inertias are those of the solid boxes and cylinders shown.

  Generated by make_hrp2_urdf.py (same folder); edit the script, not this file.
  Root link WAIST is the floating base. q = 0: standing straight, arms down; z up, x forward.
  Fixed frames: RLEG_SOLE, LLEG_SOLE (sole, below the ankle), RARM_WRIST, LARM_WRIST (wrist
  pitch axis), HEAD_CENTER (centre of the head box), GAZE (between the eyes, x forward).
-->
<robot name="hrp2">
  <material name="white"><color rgba="0.9 0.9 0.92 1"/></material>
  <material name="grey"><color rgba="0.35 0.35 0.4 1"/></material>
"""


def main():
    parts = [HEADER, link_xml("WAIST", "WAIST", "grey")]
    # Joint elements in OpenHRP order: right leg, left leg, chest, head, right arm + hand, left arm.
    parts += leg("R") + leg("L")
    trunk, head = trunk_and_head()
    parts += trunk + head + arm("R") + arm("L")
    parts.append("</robot>\n")
    total = LINKS["WAIST"][0] + LINKS["CHEST_LINK0"][0] + LINKS["CHEST_LINK1"][0] \
        + LINKS["HEAD_LINK0"][0] + LINKS["HEAD_LINK1"][0] \
        + 2 * sum(LINKS[f"LEG_LINK{i}"][0] for i in range(6)) \
        + 2 * sum(LINKS[f"ARM_LINK{i}"][0] for i in range(6)) + 2 * LINKS["HAND_LINK0"][0]
    assert abs(total - 58.0) < 1e-9, total
    with open("hrp2.urdf", "w") as f:
        f.write("".join(parts))
    print(f"hrp2.urdf written: mass {total:.3f} kg, head box {HEAD_BOX_HEIGHT:.4f} m tall")


if __name__ == "__main__":
    main()
