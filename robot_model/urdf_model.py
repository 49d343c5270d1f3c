"""The robot model file (`hrp4c.urdf`) parsed into plain data, and the robot figures derived from it.

Python API
----------
``load_model(path=URDF_PATH) -> RobotModel`` (cached per path; also ``robot_model.load_model``)

``RobotModel`` (frozen dataclass):

- ``name``: the URDF robot name; ``root``: the name of the base link (``"BODY"``).
- ``links``: ``dict[str, Link]`` in file order; ``Link(name, mass, com[3], inertia[3x3])`` with the
  centre of mass and inertia in the link frame (URDF ``<inertial>``).
- ``joints``: ``dict[str, Joint]`` in file order (revolute and fixed);
  ``Joint(name, type, parent, child, origin_xyz[3], origin_rpy[3], axis[3], lower, upper,
  velocity, effort)`` (limits ``None`` for fixed joints).
- ``revolute``: ``tuple[Joint, ...]``, the 42 revolute joints in file order: the order of every
  joint vector of the project. ``joint_names``: their names. ``nj``: 42.
- ``joint_index(name) -> int``: position of a revolute joint in that order.
- ``lower``, ``upper``: ``np.ndarray[42]`` joint limits in that order.
- ``children(link) -> tuple[Joint, ...]``: the joints whose parent is ``link``, in file order.
- ``chain(link) -> tuple[Joint, ...]``: the joints from the root down to ``link``.

Derived figures (attributes, SI units):

- ``mass``: total mass of all links (sole and IMU links included).
- ``hip_distance``: ``|y_L - y_R|`` of the R_HIP_Y / L_HIP_Y joint origins (``w`` of eq. 21).
- ``sole``: ``SolePolygon(x_min, x_max, y_inner, y_outer)``, from the collision box of
  L_SOLE_LINK in its own frame (docs/controller.md §1: left foot ``y in [-y_inner, y_outer]``).
- ``pelvis_height``: height of the BODY origin above the sole origins with all joints at 0.

The parser reads only the subset of URDF this model uses and refuses what it cannot represent
(e.g. a rotated inertial frame), so that the kinematics built from it cannot silently diverge
from what PyBullet loads from the same file.
"""
from __future__ import annotations

import functools
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import URDF_PATH

LEFT_SOLE_LINK = "L_SOLE_LINK"
RIGHT_SOLE_LINK = "R_SOLE_LINK"
HIP_YAW_JOINTS = ("R_HIP_Y", "L_HIP_Y")


@dataclass(frozen=True, eq=False)
class Link:
    name: str
    mass: float
    com: np.ndarray        # (3,) link frame
    inertia: np.ndarray    # (3, 3) about the CoM, link-frame axes


@dataclass(frozen=True, eq=False)
class Joint:
    name: str
    type: str              # "revolute" or "fixed"
    parent: str
    child: str
    origin_xyz: np.ndarray  # (3,) child frame origin in the parent frame (at q = 0)
    origin_rpy: np.ndarray  # (3,) URDF roll-pitch-yaw: R = Rz(y) Ry(p) Rx(r)
    axis: np.ndarray        # (3,) unit vector in the child (joint) frame
    lower: float | None = None
    upper: float | None = None
    velocity: float | None = None
    effort: float | None = None


@dataclass(frozen=True, eq=False)
class SolePolygon:
    x_min: float
    x_max: float
    y_inner: float
    y_outer: float


@dataclass(frozen=True, eq=False)
class RobotModel:
    name: str
    root: str
    links: dict
    joints: dict
    revolute: tuple
    mass: float
    hip_distance: float
    sole: SolePolygon
    pelvis_height: float

    @property
    def nj(self) -> int:
        return len(self.revolute)

    @property
    def joint_names(self) -> tuple:
        return tuple(j.name for j in self.revolute)

    @functools.cached_property
    def _index(self) -> dict:
        return {j.name: i for i, j in enumerate(self.revolute)}

    def joint_index(self, name: str) -> int:
        try:
            return self._index[name]
        except KeyError:
            raise KeyError(f"{name!r} is not a revolute joint of the model") from None

    @property
    def lower(self) -> np.ndarray:
        return np.array([j.lower for j in self.revolute])

    @property
    def upper(self) -> np.ndarray:
        return np.array([j.upper for j in self.revolute])

    def children(self, link: str) -> tuple:
        return tuple(j for j in self.joints.values() if j.parent == link)

    def chain(self, link: str) -> tuple:
        return _chain(self.joints, self.root, link)


def _floats(text: str | None, n: int, default: float = 0.0) -> np.ndarray:
    if text is None:
        return np.full(n, default)
    values = np.array([float(v) for v in text.split()])
    if values.shape != (n,):
        raise ValueError(f"expected {n} numbers, got {text!r}")
    return values


def _origin(element) -> tuple:
    origin = element.find("origin") if element is not None else None
    if origin is None:
        return np.zeros(3), np.zeros(3)
    return _floats(origin.get("xyz"), 3), _floats(origin.get("rpy"), 3)


def rpy_matrix(rpy) -> np.ndarray:
    """URDF fixed-axis roll-pitch-yaw: Rz(yaw) Ry(pitch) Rx(roll) (NumPy, constant frames)."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    rz = np.array([[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]])
    ry = np.array([[cp, 0.0, sp], [0.0, 1.0, 0.0], [-sp, 0.0, cp]])
    rx = np.array([[1.0, 0.0, 0.0], [0.0, cr, -sr], [0.0, sr, cr]])
    return rz @ ry @ rx


def _parse_link(element) -> Link:
    name = element.get("name")
    inertial = element.find("inertial")
    if inertial is None:
        raise ValueError(f"link {name}: no <inertial> (every link of the model has a mass)")
    com, rpy = _origin(inertial)
    if np.any(rpy != 0.0):
        raise ValueError(f"link {name}: rotated inertial frame is not supported")
    mass = float(inertial.find("mass").get("value"))
    a = inertial.find("inertia").attrib
    ixx, ixy, ixz, iyy, iyz, izz = (float(a[k]) for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"))
    inertia = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    return Link(name, mass, com, inertia)


def _parse_joint(element) -> Joint:
    name, kind = element.get("name"), element.get("type")
    if kind not in ("revolute", "fixed"):
        raise ValueError(f"joint {name}: type {kind!r} is not supported")
    xyz, rpy = _origin(element)
    parent = element.find("parent").get("link")
    child = element.find("child").get("link")
    if kind == "fixed":
        return Joint(name, kind, parent, child, xyz, rpy, np.zeros(3))
    axis_element = element.find("axis")
    axis = _floats(axis_element.get("xyz"), 3) if axis_element is not None else np.array([1.0, 0.0, 0.0])
    norm = np.linalg.norm(axis)
    if norm == 0.0:
        raise ValueError(f"joint {name}: zero axis")
    limit = element.find("limit").attrib
    return Joint(name, kind, parent, child, xyz, rpy, axis / norm,
                 float(limit["lower"]), float(limit["upper"]),
                 float(limit["velocity"]), float(limit["effort"]))


def _sole_polygon(element) -> SolePolygon:
    """docs/controller.md §1: the left sole box spans x in [x_min, x_max], y in [-y_inner, y_outer]."""
    collision = element.find("collision")
    box = collision.find("geometry/box") if collision is not None else None
    if box is None:
        raise ValueError(f"{LEFT_SOLE_LINK}: the sole needs a collision <box>")
    centre, rpy = _origin(collision)
    if np.any(rpy != 0.0):
        raise ValueError(f"{LEFT_SOLE_LINK}: the sole box must be aligned with the sole frame")
    half = _floats(box.get("size"), 3) / 2.0
    return SolePolygon(x_min=float(centre[0] - half[0]), x_max=float(centre[0] + half[0]),
                       y_inner=float(half[1] - centre[1]), y_outer=float(centre[1] + half[1]))


def _chain(joints: dict, root: str, link: str) -> tuple:
    by_child = {j.child: j for j in joints.values()}
    chain = []
    while link != root:
        chain.append(by_child[link])
        link = by_child[link].parent
    return tuple(reversed(chain))


def _height_at_zero(joints: dict, root: str, link: str) -> float:
    """z of `link`'s origin in the root frame with all joints at 0 (joint axes play no part)."""
    rotation, position = np.eye(3), np.zeros(3)
    for joint in _chain(joints, root, link):
        position = position + rotation @ joint.origin_xyz
        rotation = rotation @ rpy_matrix(joint.origin_rpy)
    return float(position[2])


def parse_urdf(path: Path) -> RobotModel:
    root_element = ET.parse(path).getroot()
    links = {}
    for element in root_element.findall("link"):
        link = _parse_link(element)
        links[link.name] = link
    joints = {}
    for element in root_element.findall("joint"):
        joint = _parse_joint(element)
        joints[joint.name] = joint
    children = {j.child for j in joints.values()}
    roots = [name for name in links if name not in children]
    if len(roots) != 1:
        raise ValueError(f"the model must be a tree with one root link, found {roots}")
    root = roots[0]
    for joint in joints.values():
        if joint.parent not in links or joint.child not in links:
            raise ValueError(f"joint {joint.name} refers to an unknown link")

    revolute = tuple(j for j in joints.values() if j.type == "revolute")
    hip_r, hip_l = (joints[name] for name in HIP_YAW_JOINTS)
    if hip_r.parent != root or hip_l.parent != root:
        raise ValueError("the hip yaw joints must hang from the base link")
    sole_elements = {e.get("name"): e for e in root_element.findall("link")}
    z_right = _height_at_zero(joints, root, RIGHT_SOLE_LINK)
    z_left = _height_at_zero(joints, root, LEFT_SOLE_LINK)
    if z_right != z_left:
        raise ValueError("the soles must be level with all joints at 0")
    return RobotModel(
        name=root_element.get("name"),
        root=root,
        links=links,
        joints=joints,
        revolute=revolute,
        mass=float(sum(link.mass for link in links.values())),
        hip_distance=float(abs(hip_l.origin_xyz[1] - hip_r.origin_xyz[1])),
        sole=_sole_polygon(sole_elements[LEFT_SOLE_LINK]),
        pelvis_height=-z_left,
    )


@functools.lru_cache(maxsize=None)
def _load(path: str) -> RobotModel:
    return parse_urdf(Path(path))


def load_model(path=URDF_PATH) -> RobotModel:
    """The parsed model file (cached: every caller shares one RobotModel per path)."""
    return _load(str(Path(path).resolve()))
