"""Small robot files made for the model-reader tests: a 10-joint biped as URDF or MJCF.

Torso box 0.6 kg; per leg: hip roll (x), hip pitch (y), knee (y), ankle pitch (y), ankle roll
(x), links 0.12 m; feet as boxes (optionally rotated in their link frame), spheres or a mesh.
"""

from __future__ import annotations

from pathlib import Path

LEG = 0.12  # m, thigh and shank
FOOT_DROP = 0.03  # m, ankle axis to sole


def _inertial(mass: float, i: float = 1e-4) -> str:
    return (f'<inertial><origin xyz="0 0 0"/><mass value="{mass}"/>'
            f'<inertia ixx="{i}" iyy="{i}" izz="{i}" ixy="0" ixz="0" iyz="0"/></inertial>')


def _foot_collision(kind: str, mesh: str | None) -> str:
    if kind == "box":
        return ('<collision><origin xyz="0.01 0 -0.02" rpy="0 0 0"/>'
                '<geometry><box size="0.1 0.06 0.02"/></geometry></collision>')
    if kind == "rotated_box":  # the sole is the box's y-z face: long along the link's z
        return ('<collision><origin xyz="0.01 0 -0.02" rpy="0 1.5707963267948966 0"/>'
                '<geometry><box size="0.02 0.06 0.1"/></geometry></collision>')
    if kind == "spheres":
        return "".join(f'<collision><origin xyz="{x} {y} -0.02"/><geometry>'
                       f'<sphere radius="0.01"/></geometry></collision>'
                       for x in (-0.04, 0.06) for y in (-0.025, 0.025))
    if kind == "mesh":
        return (f'<collision><origin xyz="0.01 0 -0.02"/><geometry><mesh filename="{mesh}"/>'
                "</geometry></collision>")
    raise ValueError(kind)


#: The biped's hip joints above the hip pitch: (name, axis), root first.
HIP = (("hip_roll", "1 0 0"),)


def biped_urdf(path: Path, *, foot: str = "box", world: bool = True, shuffle: bool = True,
               mesh: str | None = None, meshdir: str | None = None,
               massless_link: bool = True, hip: tuple[tuple[str, str], ...] = HIP,
               root_drop: float = 0.0, limit: str = 'effort="4" velocity="6"') -> Path:
    """Write the biped URDF to ``path``. ``hip``: the joints before the hip pitch;
    ``root_drop``: the torso link's origin that far below the hips (the same robot);
    ``limit``: the joints' ``<limit>`` attributes besides the range."""
    links = [f'<link name="torso"><inertial><origin xyz="0 0 {root_drop}"/>'
             '<mass value="0.6"/><inertia ixx="2e-3" iyy="2e-3" izz="2e-3" ixy="0" ixz="0" '
             f'iyz="0"/></inertial><collision><origin xyz="0 0 {0.05 + root_drop}"/>'
             '<geometry><box size="0.08 0.12 0.1"/></geometry></collision>'
             '<visual><origin xyz="0 0 0.05"/><geometry><box size="0.5 0.5 0.5"/></geometry>'
             "</visual></link>"]
    joints = []
    for side, y in (("l", 0.04), ("r", -0.04)):
        chain = [(name, axis, f"0 {y} {root_drop}" if k == 0 else "0 0 0")
                 for k, (name, axis) in enumerate(hip)]
        chain += [("hip_pitch", "0 1 0", "0 0 0" if hip else f"0 {y} {root_drop}"),
                  ("knee", "0 1 0", f"0 0 -{LEG}"), ("ankle_pitch", "0 1 0", f"0 0 -{LEG}"),
                  ("ankle_roll", "1 0 0", "0 0 0")]
        parent = "torso"
        for name, axis, xyz in chain:
            child = f"{side}_{name}_link" if name != "ankle_roll" else f"{side}_foot"
            joints.append(f'<joint name="{side}_{name}" type="revolute"><parent link="{parent}"/>'
                          f'<child link="{child}"/><origin xyz="{xyz}"/><axis xyz="{axis}"/>'
                          f'<limit lower="-1.5" upper="1.5" {limit}/></joint>')
            body = _foot_collision(foot, mesh) if child.endswith("foot") else ""
            links.append(f'<link name="{child}">{_inertial(0.15)}{body}</link>')
            parent = child
    if massless_link:  # a sensor frame without inertial, on a fixed joint
        links.append('<link name="imu_frame"/>')
        joints.append('<joint name="imu_mount" type="fixed"><parent link="torso"/>'
                      '<child link="imu_frame"/><origin xyz="0 0 0.02"/></joint>')
    if world:
        links.insert(0, '<link name="world"/>')
        joints.append('<joint name="float" type="floating"><parent link="world"/>'
                      '<child link="torso"/></joint>')
    if shuffle:  # joints before their parent links, children before parents
        joints = joints[::-1]
    block = ""
    if meshdir:
        block = f'<mujoco><compiler meshdir="{meshdir}" discardvisual="false"/></mujoco>'
    path.write_text(f'<robot name="{path.stem}">{block}{"".join(joints)}{"".join(links)}'
                    "</robot>\n")
    return path


def box_stl(path: Path, size=(0.1, 0.06, 0.02)) -> Path:
    """A box mesh (STL) of ``size``, centred at the origin."""
    import trimesh

    trimesh.creation.box(extents=size).export(path)
    return path


#: MJCF sole geoms: a box, two capsules across the foot (heel and toe) as wide as the box, or
#: the box as the mesh ``sole.stl`` beside the model (:func:`box_stl`), rotated a quarter turn
#: about x in the body with its size turned to match.
MJCF_SOLES = {
    "mesh": '<inertial pos="0.01 0 -0.02" mass="0.06" diaginertia="1e-4 1e-4 1e-4"/>'
            '<geom name="{side}_sole" type="mesh" mesh="sole" pos="0.01 0 -0.02" '
            'euler="90 0 0"/>',
    "box": '<geom name="{side}_sole" type="box" pos="0.01 0 -0.02" size="0.05 0.03 0.01" '
           'density="500"/>',
    "capsules": "".join(f'<geom name="{{side}}_sole{k}" type="capsule" fromto="{x} -0.02 -0.02 '
                        f'{x} 0.02 -0.02" size="0.01" density="500"/>'
                        for k, x in enumerate((-0.035, 0.055)))}


def biped_mjcf(path: Path, *, root_drop: float = 0.0, keyframes: str = "",
               inertia: str = "2e-3 2e-3 2e-3", sole: str = "box",
               knee_pos: str = "0 0 0") -> Path:
    """The biped as MJCF: degrees, a default class, euler and quat orientations, a free joint,
    two hinges in one body (the hip), geoms giving the mass of the feet. ``root_drop``: the
    torso body's origin that far below the hips (the same robot); ``keyframes``: the
    ``<keyframe>`` block's content; ``inertia``: the torso's ``diaginertia``; ``sole``: a key
    of :data:`MJCF_SOLES`; ``knee_pos``: the knee axis' point in the shank body (the shank
    body's origin stays 0.12 m below the hip)."""
    legs = []
    for side, y in (("l", 0.04), ("r", -0.04)):
        legs.append(f"""
      <body name="{side}_thigh" pos="0 {y} {root_drop}">
        <inertial pos="0 0 -0.06" mass="0.3" diaginertia="1e-4 1e-4 1e-4"/>
        <joint name="{side}_hip_roll" axis="1 0 0"/>
        <joint name="{side}_hip_pitch" axis="0 1 0"/>
        <geom type="capsule" fromto="0 0 0 0 0 -0.1" size="0.015" class="visual"/>
        <body name="{side}_shank" pos="0 0 -{LEG}" euler="0 0 0">
          <inertial pos="0 0 -0.06" mass="0.15" diaginertia="1e-4 1e-4 1e-4"/>
          <joint name="{side}_knee" axis="0 1 0" pos="{knee_pos}"/>
          <body name="{side}_ankle" pos="0 0 -{LEG}" quat="1 0 0 0">
            <inertial pos="0 0 0" mass="0.05" diaginertia="1e-5 1e-5 1e-5"/>
            <joint name="{side}_ankle_pitch" axis="0 1 0"/>
            <body name="{side}_foot">
              <joint name="{side}_ankle_roll" axis="1 0 0"/>
              {MJCF_SOLES[sole].format(side=side)}
            </body>
          </body>
        </body>
      </body>""")
    path.write_text(f"""<mujoco model="{path.stem}">
  <compiler angle="degree"/>
  <default>
    <joint range="-80 80" actuatorfrcrange="-4 4"/>
    <default class="visual"><geom contype="0" conaffinity="0" group="2"/></default>
  </default>
  <asset>{'<mesh name="sole" file="sole.stl"/>' if sole == "mesh" else ""}</asset>
  <worldbody>
    <geom name="floor" type="plane" size="1 1 0.1"/>
    <body name="torso" pos="0 0 0.3">
      <freejoint/>
      <inertial pos="0 0 {0.05 + root_drop}" mass="0.6" diaginertia="{inertia}"/>
      <geom name="torso_box" type="box" pos="0 0 {0.05 + root_drop}" size="0.04 0.06 0.05"
            mass="0"/>
      {"".join(legs)}
    </body>
  </worldbody>
  <actuator><motor joint="l_knee" ctrlrange="-1 1"/></actuator>
  <keyframe>{keyframes}</keyframe>
</mujoco>
""")
    return path


def spec_for(model: Path, name: str = "tiny") -> Path:
    """A hand-written robot.toml for the biped (roles are the joint names)."""
    roles = [f"{s}_{j}" for s in "lr" for j in ("hip_roll", "hip_pitch", "knee", "ankle_pitch",
                                               "ankle_roll")]
    feet = ""
    for side in ("left", "right"):
        feet += (f'[[feet]]\nside = "{side}"\nlink = "{side[0]}_foot"\n'
                 'sole_center = [0.01, 0.0, -0.03]\nsole_size = [0.1, 0.06]\n'
                 "sensors = [[0.04, 0.02], [0.04, -0.02], [-0.04, 0.02], [-0.04, -0.02]]\n\n")
    joints = "".join(f'[joints.{r}]\njoint = "{r}"\nkp = 20\nkd = 0.05\ntorque_limit = 4\n\n'
                     for r in roles)
    spec = model.parent / f"{name}.toml"
    spec.write_text(f'name = "{name}"\nmodel = "{model.name}"\ntorso_link = "torso"\n\n'
                    "[fall]\nmin_torso_height_m = 0.1\nmax_tilt_rad = 1.0\n\n"
                    f"{feet}{joints}")
    return spec
