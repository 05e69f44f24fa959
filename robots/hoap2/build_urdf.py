"""Write ``hoap2.urdf`` from the HOAP-2 fact sheet (a YAML file kept outside the repository).

Run from the repository root::

    python robots/hoap2/build_urdf.py path/to/hoap2_facts.yaml

The URDF is generated, never hand-edited, so every number in it can be traced to the fact sheet
or to one of the gap-filling rules below (also listed in ``robots/hoap2/README.md``):

* Links whose centre of mass or inertia the fact sheet leaves unset (Webots would derive them
  from a 1 mm placeholder box, giving unphysical ~1e-8 kg m^2 inertias): hip-yaw links, hip-pitch
  links, shoulder-pitch links, neck-pan link. Their COM is put at the joint origin (the placeholder
  box centre, as Webots would) and their inertia is that of a solid cube of the same mass with
  the edge given in ``FILLED_CUBE_EDGE_M`` (the size of the servo block housed there).
* The sole force plate (a fixed 0.02 kg solid under each foot) is merged into the foot link:
  masses add, the COM is the mass-weighted mean and the inertias are combined with the parallel
  axis theorem. The right plate has no COM/inertia in the fact sheet: it takes the left one's.
* Collision geometry is the fact sheet's primitive bounding boxes and the head sphere,
  placeholders dropped. Each foot collides only through its sole box (the force plate,
  0.094 x 0.062 x 0.015 m), so the contact footprint is the plate.
* Visual geometry repeats the collision primitives (the meshes are not redistributable).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np
import yaml

FILLED_CUBE_EDGE_M = {
    "lleg_joint_1": 0.03,
    "rleg_joint_1": 0.03,
    "lleg_joint_3": 0.04,
    "rleg_joint_3": 0.04,
    "larm_joint_1": 0.04,
    "rarm_joint_1": 0.04,
    "head_joint_1": 0.02,
}

LINK_NAMES = {
    "torso": "torso",
    "body_joint_1": "waist",
    "lleg_joint_1": "l_hip_yaw_link", "lleg_joint_3": "l_hip_pitch_link",
    "lleg_joint_2": "l_thigh", "lleg_joint_4": "l_shank",
    "lleg_joint_5": "l_ankle_link", "lleg_joint_6": "l_foot",
    "rleg_joint_1": "r_hip_yaw_link", "rleg_joint_3": "r_hip_pitch_link",
    "rleg_joint_2": "r_thigh", "rleg_joint_4": "r_shank",
    "rleg_joint_5": "r_ankle_link", "rleg_joint_6": "r_foot",
    "larm_joint_1": "l_shoulder_link", "larm_joint_2": "l_upper_shoulder",
    "larm_joint_3": "l_upper_arm", "larm_joint_4": "l_forearm", "larm_joint_5": "l_hand",
    "rarm_joint_1": "r_shoulder_link", "rarm_joint_2": "r_upper_shoulder",
    "rarm_joint_3": "r_upper_arm", "rarm_joint_4": "r_forearm", "rarm_joint_5": "r_hand",
    "head_joint_1": "neck", "head_joint_2": "head",
}
TOUCH = {"lleg_joint_6": "left_touch", "rleg_joint_6": "right_touch"}


def inertia_matrix(six: list[float]) -> np.ndarray:
    """Webots' [I11, I22, I33, I12, I13, I23] as a symmetric (3, 3) tensor."""
    ixx, iyy, izz, ixy, ixz, iyz = six
    return np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]], dtype=float)


def axis_angle_matrix(rot: list[float]) -> np.ndarray:
    """Rotation matrix (3, 3) of a Webots axis-angle [x, y, z, angle]."""
    axis = np.asarray(rot[:3], float)
    axis = axis / np.linalg.norm(axis)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    a = rot[3]
    return np.eye(3) + math.sin(a) * k + (1 - math.cos(a)) * k @ k


def cube_inertia(mass: float, edge: float) -> np.ndarray:
    """Inertia (3, 3) of a solid cube about its centre."""
    return np.eye(3) * mass * edge**2 / 6.0


def merge(m1, c1, i1, m2, c2, i2):
    """Combine two rigid masses: total mass, COM (3,), inertia about the new COM (3, 3)."""
    m = m1 + m2
    c = (m1 * c1 + m2 * c2) / m
    out = np.zeros((3, 3))
    for mi, ci, ii in ((m1, c1, i1), (m2, c2, i2)):
        d = ci - c
        out += ii + mi * (np.dot(d, d) * np.eye(3) - np.outer(d, d))
    return m, c, out


def link_inertial(key: str, facts: dict) -> tuple[float, np.ndarray, np.ndarray]:
    """Mass, COM (3,) and inertia (3, 3) of one URDF link, with the gaps filled."""
    link = facts["links"][key]
    mass = float(link["mass"])
    if link.get("centerOfMass") is None:
        com = np.zeros(3)
        inertia = cube_inertia(mass, FILLED_CUBE_EDGE_M[key])
    else:
        com = np.asarray(link["centerOfMass"], float)
        inertia = inertia_matrix(link["inertiaMatrix"])
    if key in TOUCH:
        plate = facts["links"][TOUCH[key]]
        left = facts["links"]["left_touch"]
        rot = axis_angle_matrix(plate["rotation"])
        i_plate = rot @ inertia_matrix(left["inertiaMatrix"]) @ rot.T
        c_plate = np.asarray(plate["translation"], float)
        mass, com, inertia = merge(mass, com, inertia, float(plate["mass"]), c_plate, i_plate)
    check_inertia(key, inertia)
    return mass, com, inertia


def check_inertia(key: str, inertia: np.ndarray) -> None:
    """Fail loudly on a tensor that is not a physical rigid-body inertia."""
    p = np.linalg.eigvalsh(inertia)
    if p.min() <= 0 or p[0] + p[1] < p[2] * (1 - 1e-9):
        raise SystemExit(f"{key}: inertia violates positivity/triangle inequality: {p}")


def fmt(v) -> str:
    return " ".join(f"{float(x):.9g}" for x in v)


def box_xml(tag: str, size, xyz, name: str) -> str:
    return (
        f'    <{tag} name="{name}">\n      <origin xyz="{fmt(xyz)}" rpy="0 0 0"/>\n'
        f'      <geometry><box size="{fmt(size)}"/></geometry>\n    </{tag}>\n'
    )


def sphere_xml(tag: str, radius, xyz, name: str) -> str:
    return (
        f'    <{tag} name="{name}">\n      <origin xyz="{fmt(xyz)}" rpy="0 0 0"/>\n'
        f'      <geometry><sphere radius="{radius:.9g}"/></geometry>\n    </{tag}>\n'
    )


def geometry_xml(key: str, facts: dict) -> str:
    """Collision and visual primitives of one link."""
    link = facts["links"][key]
    shapes = facts["robot"]["boundingObject"] if key == "torso" else link.get("boundingObject", [])
    if key in TOUCH:
        plate = facts["links"][TOUCH[key]]
        shapes = [{"type": "Box", "size": [0.094, 0.062, 0.015],
                   "translation": plate["translation"]}]
    out = []
    name = LINK_NAMES[key]
    for n, s in enumerate(x for x in shapes if not x.get("placeholder")):
        for tag in ("collision", "visual"):
            gname = f"{name}_{'sole' if key in TOUCH else n}_{tag[0]}"
            if s["type"] == "Box":
                out.append(box_xml(tag, s["size"], s["translation"], gname))
            else:
                out.append(sphere_xml(tag, s["radius"], s["translation"], gname))
    return "".join(out)


def link_xml(key: str, facts: dict) -> str:
    mass, com, i = link_inertial(key, facts)
    return (
        f'  <link name="{LINK_NAMES[key]}">\n    <inertial>\n'
        f'      <origin xyz="{fmt(com)}" rpy="0 0 0"/>\n      <mass value="{mass:.9g}"/>\n'
        f'      <inertia ixx="{i[0, 0]:.9g}" ixy="{i[0, 1]:.9g}" ixz="{i[0, 2]:.9g}" '
        f'iyy="{i[1, 1]:.9g}" iyz="{i[1, 2]:.9g}" izz="{i[2, 2]:.9g}"/>\n    </inertial>\n'
        f"{geometry_xml(key, facts)}  </link>\n"
    )


def joint_xml(j: dict) -> str:
    return (
        f'  <joint name="{j["name"]}" type="revolute">\n'
        f'    <parent link="{LINK_NAMES[j["parent"]]}"/>\n'
        f'    <child link="{LINK_NAMES[j["name"]]}"/>\n'
        f'    <origin xyz="{fmt(j["child_translation"])}" rpy="0 0 0"/>\n'
        f'    <axis xyz="{fmt(j["axis"])}"/>\n'
        f'    <limit lower="{j["minPosition"]:.9g}" upper="{j["maxPosition"]:.9g}" '
        f'effort="{j["maxTorque"]:.9g}" velocity="{j["maxVelocity"]:.9g}"/>\n'
        f'    <dynamics damping="0" friction="0"/>\n  </joint>\n'
    )


def build(facts: dict) -> str:
    """The whole URDF document as text."""
    parts = [
        '<?xml version="1.0"?>\n',
        "<!-- Generated by robots/hoap2/build_urdf.py from the HOAP-2 facts. Do not edit. -->\n",
        f"<robot name={quoteattr('hoap2')}>\n",
        '  <mujoco><compiler discardvisual="false" fusestatic="false" '
        'balanceinertia="false" angle="radian"/></mujoco>\n',
        link_xml("torso", facts),
    ]
    for j in facts["joints"]:
        parts.append(link_xml(j["name"], facts))
        parts.append(joint_xml(j))
    parts.append("</robot>\n")
    return "".join(parts)


def main() -> None:
    src = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("../shared/robots/hoap2_facts.yaml")
    facts = yaml.safe_load(src.read_text())
    out = Path(__file__).with_name("hoap2.urdf")
    out.write_text(build(facts))
    keys = ["torso", *[j["name"] for j in facts["joints"]]]
    total = sum(link_inertial(k, facts)[0] for k in keys)
    print(f"wrote {out} ({total:.5f} kg)")


if __name__ == "__main__":
    main()
