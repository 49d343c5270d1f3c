"""The multibody the plant simulates: the model file (`robot_model/hrp4c.urdf`) with what the
plant description (`plant_description.py`) adds to it, written as a URDF for PyBullet.

The model file stays the one source of the robot's figures; this module only adds:
- the foot bush (compliant profile): below each F/T sensor frame `*_SOLE_LINK` (the model file's
  sole frame, 0.093 m below the ankle-roll joint) a prismatic joint along z and two hinges, roll
  then pitch, all at the sole origin, then the sole plate `*_SOLE_PLATE` that touches the
  ground. The plate's mass is moved from the ankle-roll link, whose centre of mass moves so that
  the foot's total mass and centre of mass stay the model file's. The F/T sensor stays on the
  fixed joint `*_ANKLE_FT` above the bush.
- the sole's contact shape: spheres on a grid spanning the sole polygon, or the model file's box;
- payloads: a box of the given mass fixed to a named link (a load the controller is not told of);
- locked joints: a servo joint that the run never moves (`Physics.lockable_joints`, held still
  by the pattern) becomes a fixed joint at its held angle (its origin turned about its axis by
  the angle), so that PyBullet spends no motor constraint on it.

The bush joints are not servo joints: they are not among the model's 42 joints and the plant
drives them with the bush's spring-damper torques (`foot_compliance.py`).
"""
from __future__ import annotations

import math
import os
import tempfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field

import numpy as np

from robot_model import URDF_PATH, load_model
from robot_model.rotations import rot_axis

from .plant_description import PlantDescription
from .rotations import matrix_from_rpy, rpy_from_matrix

SIDES = ("R", "L")
FT_SENSOR_LINK = {"R": "R_SOLE_LINK", "L": "L_SOLE_LINK"}     # the model file's sole frames
FT_JOINT = {"R": "R_ANKLE_FT", "L": "L_ANKLE_FT"}
ANKLE_LINK = {"R": "R_ANKLE_R_LINK", "L": "L_ANKLE_R_LINK"}
BUSH_AXES = (("Z", "prismatic", (0, 0, 1)), ("ROLL", "revolute", (1, 0, 0)),
             ("PITCH", "revolute", (0, 1, 0)))
HINGE_LINK_MASS = 0.01   # kg, the two links between the bush's joints (like the model's sensor links)


@dataclass(frozen=True)
class Payload:
    """A load fixed to `link` (a URDF link name): `mass` kg, its centre `offset` m in the
    link's frame from the link's centre of mass (default: at the link's centre of mass)."""
    link: str
    mass: float
    offset: tuple = (0.0, 0.0, 0.0)

    def __post_init__(self):
        if not self.mass > 0:
            raise ValueError(f"payload on {self.link}: the mass must be positive")


@dataclass
class PlantModel:
    """Names the plant needs, and the URDF text."""
    urdf: str
    joint_names: tuple                     # the model's 42 servo joints, in model order
    bush_joints: dict = field(default_factory=dict)   # side -> (z, roll, pitch) joint names
    ft_joint: dict = field(default_factory=lambda: dict(FT_JOINT))
    ft_link: dict = field(default_factory=lambda: dict(FT_SENSOR_LINK))
    contact_link: dict = field(default_factory=dict)  # side -> link that touches the ground
    payload_links: tuple = ()
    locked: dict = field(default_factory=dict)        # joint name -> the angle it is fixed at

    def write(self) -> str:
        """The URDF in a temporary file (the caller deletes it once loaded)."""
        fd, path = tempfile.mkstemp(prefix="hrp4c_plant_", suffix=".urdf")
        with os.fdopen(fd, "w") as f:
            f.write(self.urdf)
        return path


def _fmt(v) -> str:
    return " ".join(repr(float(x)) for x in np.atleast_1d(v))


def _inertial(link_el, mass, com, inertia):
    for old in link_el.findall("inertial"):
        link_el.remove(old)
    el = ET.Element("inertial")
    ET.SubElement(el, "origin", xyz=_fmt(com), rpy="0 0 0")
    ET.SubElement(el, "mass", value=repr(float(mass)))
    I = np.asarray(inertia, float)
    ET.SubElement(el, "inertia", ixx=repr(float(I[0, 0])), ixy=repr(float(I[0, 1])),
                  ixz=repr(float(I[0, 2])), iyy=repr(float(I[1, 1])), iyz=repr(float(I[1, 2])),
                  izz=repr(float(I[2, 2])))
    link_el.insert(0, el)


def _box_inertia(mass, size) -> np.ndarray:
    a, b, c = size
    return np.diag([mass * (b * b + c * c), mass * (a * a + c * c), mass * (a * a + b * b)]) / 12.0


def _joint(root, name, kind, parent, child, xyz=(0, 0, 0), axis=None, limits=None):
    j = ET.SubElement(root, "joint", name=name, type=kind)
    ET.SubElement(j, "parent", link=parent)
    ET.SubElement(j, "child", link=child)
    ET.SubElement(j, "origin", xyz=_fmt(xyz), rpy="0 0 0")
    if axis is not None:
        ET.SubElement(j, "axis", xyz=_fmt(axis))
    if limits is not None:
        lo, hi = limits
        ET.SubElement(j, "limit", lower=repr(lo), upper=repr(hi), effort="1e6", velocity="100")
    return j


def _sole_box(link_el):
    col = link_el.find("collision")
    xyz = np.array([float(v) for v in col.find("origin").get("xyz").split()])
    size = np.array([float(v) for v in col.find("geometry/box").get("size").split()])
    return col, xyz, size


def sole_contact_points(centre, size, grid) -> np.ndarray:
    """(n, 2) x, y of a grid spanning the sole box's bottom face, corners included."""
    xs = np.linspace(centre[0] - size[0] / 2, centre[0] + size[0] / 2, grid[0])
    ys = np.linspace(centre[1] - size[1] / 2, centre[1] + size[1] / 2, grid[1])
    return np.array([(x, y) for x in xs for y in ys])


def _add_spheres(link_el, centre, size, sole):
    """Collision spheres whose bottoms lie in the sole plane (the box's bottom face)."""
    bottom = centre[2] - size[2] / 2
    for x, y in sole_contact_points(centre, size, sole.grid):
        c = ET.SubElement(link_el, "collision")
        ET.SubElement(c, "origin", xyz=_fmt((x, y, bottom + sole.radius)), rpy="0 0 0")
        ET.SubElement(ET.SubElement(c, "geometry"), "sphere", radius=repr(sole.radius))


def _lock(joint_el, angle: float) -> None:
    """A revolute joint element made fixed at `angle`: its origin turned about its axis."""
    origin = joint_el.find("origin")
    rpy = [float(v) for v in origin.get("rpy", "0 0 0").split()]
    axis = np.array([float(v) for v in joint_el.find("axis").get("xyz").split()])
    # The joint's rotation as the FMU's kinematics has it (robot_model.rotations).
    R = matrix_from_rpy(rpy) @ np.array(rot_axis(axis / np.linalg.norm(axis), angle))
    origin.set("rpy", _fmt(rpy_from_matrix(R)))
    joint_el.set("type", "fixed")
    for tag in ("axis", "limit", "dynamics"):
        for el in joint_el.findall(tag):
            joint_el.remove(el)


def build_plant_model(description: PlantDescription, payloads=(), model_path=URDF_PATH,
                      physics_dt: float | None = None, locked: dict | None = None) -> PlantModel:
    """locked: {joint name: angle}, servo joints to fix at these angles (each must be a
    revolute joint of the model and in `description.physics.lockable_joints`)."""
    model = load_model(model_path)
    tree = ET.parse(str(model_path))
    root = tree.getroot()
    links = {el.get("name"): el for el in root.findall("link")}
    dt = description.physics.dt if physics_dt is None else physics_dt
    out = PlantModel(urdf="", joint_names=model.joint_names)
    sole = description.sole
    joint_els = {el.get("name"): el for el in root.findall("joint")}
    for name, angle in (locked or {}).items():
        if name not in description.physics.lockable_joints:
            raise ValueError(f"joint {name!r} may not be locked (Physics.lockable_joints)")
        el = joint_els.get(name)
        if el is None or el.get("type") != "revolute":
            raise ValueError(f"locked joint {name!r}: not a revolute joint of {model_path}")
        if not math.isfinite(angle):
            raise ValueError(f"locked joint {name!r}: angle {angle!r} is not finite")
        _lock(el, float(angle))
        out.locked[name] = float(angle)

    for side in SIDES:
        sensor = links[FT_SENSOR_LINK[side]]
        col, centre, size = _sole_box(sensor)
        bush = description.bush
        if bush is None:
            contact = sensor
            if sole.shape == "spheres":
                sensor.remove(col)
                _add_spheres(sensor, centre, size, sole)
            out.contact_link[side] = FT_SENSOR_LINK[side]
            continue
        # The plate takes the collision and the visual; the sensor link keeps its inertial.
        sensor.remove(col)
        visual = sensor.find("visual")
        if visual is not None:
            sensor.remove(visual)
        ankle = model.links[ANKLE_LINK[side]]
        moved = bush.plate_mass + 2 * HINGE_LINK_MASS
        if not moved < ankle.mass:
            raise ValueError(f"plate mass {bush.plate_mass} kg exceeds the foot's {ankle.mass} kg")
        # The plate's centre (the sole box centre) in the ankle-roll link's frame.
        ft = model.joints[FT_JOINT[side]]
        plate_com_in_ankle = ft.origin_xyz + centre
        hinge_in_ankle = ft.origin_xyz
        m_a = ankle.mass - moved
        com_a = (ankle.mass * ankle.com - bush.plate_mass * plate_com_in_ankle
                 - 2 * HINGE_LINK_MASS * hinge_in_ankle) / m_a
        _inertial(links[ANKLE_LINK[side]], m_a, com_a, ankle.inertia)

        parent = FT_SENSOR_LINK[side]
        names = []
        arm_roll, arm_pitch = bush.armature(dt)
        for axis_name, kind, axis in BUSH_AXES:
            joint_name = f"{side}_BUSH_{axis_name}"
            child = f"{side}_SOLE_PLATE" if axis_name == "PITCH" else f"{joint_name}_LINK"
            link_el = ET.SubElement(root, "link", name=child)
            if axis_name == "PITCH":
                I = _box_inertia(bush.plate_mass, size) + np.diag([arm_roll, arm_pitch, 0.0])
                _inertial(link_el, bush.plate_mass, centre, I)
                if visual is not None:
                    link_el.append(visual)
                if sole.shape == "spheres":
                    _add_spheres(link_el, centre, size, sole)
                else:
                    link_el.append(col)
            else:
                _inertial(link_el, HINGE_LINK_MASS, (0, 0, 0), np.eye(3) * 1e-6)
            travel = bush.vertical_travel if kind == "prismatic" else bush.angle_travel
            _joint(root, joint_name, kind, parent, child, axis=axis, limits=(-travel, travel))
            names.append(joint_name)
            parent = child
        out.bush_joints[side] = tuple(names)
        out.contact_link[side] = f"{side}_SOLE_PLATE"

    for i, pl in enumerate(payloads):
        if pl.link not in model.links:
            raise ValueError(f"payload: the model has no link {pl.link!r}")
        name = f"PAYLOAD_{i}"
        link_el = ET.SubElement(root, "link", name=name)
        side = 0.1   # m, a 10 cm cube
        _inertial(link_el, pl.mass, (0, 0, 0), _box_inertia(pl.mass, (side, side, side)))
        vis = ET.SubElement(link_el, "visual")
        ET.SubElement(vis, "origin", xyz="0 0 0", rpy="0 0 0")
        ET.SubElement(ET.SubElement(vis, "geometry"), "box", size=_fmt((side, side, side)))
        _joint(root, f"{name}_FIX", "fixed", pl.link, name,
               xyz=np.asarray(model.links[pl.link].com) + np.asarray(pl.offset, float))
        out.payload_links += (name,)

    out.urdf = ET.tostring(root, encoding="unicode")
    return out
