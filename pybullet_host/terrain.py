"""Ground surfaces of the PyBullet plant: flat, slope, uneven pavement, a step or board.

Each terrain builds its static bodies in a PyBullet client and answers `height(x, y)`, the
analytic surface height. The plant uses the analytic height only to place the robot and to
report ground truth; the controller never sees it (the robot "knows nothing" of the terrain).

Why boxes and not `GEOM_PLANE`: a sole box on a Bullet plane collects its contact manifold one
point per step and loses points again (measured here: 4 + 2 points, a 250/169 N split standing
symmetric); box-box contact gives all four sole corners every step (207/212 N). Bullet's own
`plane.urdf` uses a box for its collision shape for the same reason.
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass, field

import numpy as np
import pybullet as p

DEFAULT_FRICTION = 0.9

# Visual floor: pybullet_data's checker plane mesh (30 m x 30 m, 0.5 m checks), so that motion
# is visible in snapshots. It ships with the pinned pybullet wheel.
try:
    import pybullet_data

    _PLANE_MESH = os.path.join(pybullet_data.getDataPath(), "plane100.obj")
    if not os.path.exists(_PLANE_MESH):
        _PLANE_MESH = None
except ImportError:  # pragma: no cover - pybullet always ships pybullet_data
    _PLANE_MESH = None

_GROUND_RGBA = (0.72, 0.74, 0.70, 1.0)


def _rotation_z_to(normal: np.ndarray) -> np.ndarray:
    """Quaternion (x, y, z, w) of the smallest rotation taking +z to the unit vector `normal`."""
    n = np.asarray(normal, float) / np.linalg.norm(normal)
    axis = np.cross([0.0, 0.0, 1.0], n)
    s = np.linalg.norm(axis)
    if s < 1e-12:
        return (0.0, 0.0, 0.0, 1.0)
    angle = math.atan2(s, n[2])
    axis /= s
    h = math.sin(angle / 2)
    return (axis[0] * h, axis[1] * h, axis[2] * h, math.cos(angle / 2))


def _static_box(cid: int, half_extents, position, orientation=(0, 0, 0, 1), rgba=_GROUND_RGBA,
                visual=True) -> int:
    col = p.createCollisionShape(p.GEOM_BOX, halfExtents=list(half_extents), physicsClientId=cid)
    vis = -1
    if visual:
        vis = p.createVisualShape(p.GEOM_BOX, halfExtents=list(half_extents), rgbaColor=list(rgba),
                                  physicsClientId=cid)
    return p.createMultiBody(0, col, vis, basePosition=list(position),
                             baseOrientation=list(orientation), physicsClientId=cid)


def _checker_floor(cid: int, position, orientation=(0, 0, 0, 1)) -> int | None:
    """A visual-only checker plane (no collision), slightly above the collision surface."""
    if _PLANE_MESH is None:
        return None
    vis = p.createVisualShape(p.GEOM_MESH, fileName=_PLANE_MESH, physicsClientId=cid)
    return p.createMultiBody(0, -1, vis, basePosition=list(position),
                             baseOrientation=list(orientation), physicsClientId=cid)


def _vertical(x, y) -> np.ndarray:
    shape = np.broadcast(np.asarray(x), np.asarray(y)).shape
    return np.broadcast_to(np.array([0.0, 0.0, 1.0]), shape + (3,)).copy()


class Terrain:
    """Base class: `build()` creates the static bodies, `height()` is the analytic surface."""

    friction: float = DEFAULT_FRICTION
    body_ids: list  # the bodies build() made

    def build(self, cid: int) -> list[int]:
        """Create the bodies in client `cid`; returns the ids of the bodies the robot can touch."""
        raise NotImplementedError

    def height(self, x, y):
        """Surface height (m, world z) at world (x, y); arrays broadcast."""
        raise NotImplementedError

    def normal(self, x, y, eps: float = 1e-4) -> np.ndarray:
        """Upward unit surface normal at (x, y), by central differences of `height`."""
        x = np.asarray(x, float)
        y = np.asarray(y, float)
        hx = (self.height(x + eps, y) - self.height(x - eps, y)) / (2 * eps)
        hy = (self.height(x, y + eps) - self.height(x, y - eps)) / (2 * eps)
        n = np.stack([-hx, -hy, np.ones_like(hx)], axis=-1)
        return n / np.linalg.norm(n, axis=-1, keepdims=True)

    def describe(self) -> dict:
        """Parameters as a plain dict, for trace metadata."""
        return {"kind": type(self).__name__}

    def _set_friction(self, cid: int, ids) -> None:
        for b in ids:
            p.changeDynamics(b, -1, lateralFriction=self.friction, restitution=0.0,
                             physicsClientId=cid)


@dataclass
class Flat(Terrain):
    """Horizontal ground at z = `z` (m): a 30 m x 30 m x 1 m static box."""

    z: float = 0.0
    size: float = 30.0
    friction: float = DEFAULT_FRICTION
    body_ids: list = field(default_factory=list, init=False, repr=False)

    def build(self, cid: int) -> list[int]:
        half = self.size / 2
        ground = _static_box(cid, (half, half, 0.5), (0, 0, self.z - 0.5), visual=_PLANE_MESH is None)
        self._set_friction(cid, [ground])
        self.body_ids = [ground]
        _checker_floor(cid, (0, 0, self.z + 1e-4))
        return self.body_ids

    def height(self, x, y):
        return np.full(np.broadcast(np.asarray(x), np.asarray(y)).shape, self.z, float)

    def normal(self, x, y, eps: float = 1e-4) -> np.ndarray:
        return _vertical(x, y)

    def describe(self) -> dict:
        return {"kind": "flat", "z": self.z}


@dataclass
class Slope(Terrain):
    """A constant slope rising by `angle` (rad) towards the azimuth `direction` (rad, from
    world +x towards +y). With `start` None it passes through the world origin everywhere:
    height(x, y) = tan(angle) * s, s = x cos(direction) + y sin(direction). With `start` (m)
    the ground is flat (z = 0) for s < start and the slope begins at the line s = start, as
    the paper's outdoor walk met its 3 degree slope after some flat ground."""

    angle: float = 0.0
    direction: float = 0.0
    start: float | None = None
    size: float = 30.0
    friction: float = DEFAULT_FRICTION
    body_ids: list = field(default_factory=list, init=False, repr=False)

    def __post_init__(self):
        if not -math.pi / 2 < self.angle < math.pi / 2:
            raise ValueError("slope angle must be in (-pi/2, pi/2)")

    @property
    def surface_normal(self) -> np.ndarray:
        a, d = self.angle, self.direction
        return np.array([-math.sin(a) * math.cos(d), -math.sin(a) * math.sin(d), math.cos(a)])

    def build(self, cid: int) -> list[int]:
        n = self.surface_normal
        half = self.size / 2
        if self.start is None:
            quat = _rotation_z_to(n)
            # Box centre 0.5 m below the surface along the normal: its top face passes through 0.
            box = _static_box(cid, (half, half, 0.5), -0.5 * n, quat, visual=_PLANE_MESH is None)
            self._set_friction(cid, [box])
            self.body_ids = [box]
            _checker_floor(cid, 1e-4 * n, quat)
            return self.body_ids
        a, d = self.angle, self.direction
        along = np.array([math.cos(d), math.sin(d), 0.0])
        hinge = self.start * along
        # Flat ground up to the hinge line, the slope box hinged on it (its x axis uphill).
        flat_top = hinge - half * along
        flat = _static_box(cid, (half, half, 0.5), flat_top - [0.0, 0.0, 0.5],
                           p.getQuaternionFromEuler([0.0, 0.0, d]))
        uphill = np.array([math.cos(a) * math.cos(d), math.cos(a) * math.sin(d), math.sin(a)])
        slope_top = hinge + half * uphill
        slope = _static_box(cid, (half, half, 0.5), slope_top - 0.5 * n,
                            p.getQuaternionFromEuler([0.0, -a, d]))
        self._set_friction(cid, [flat, slope])
        self.body_ids = [flat, slope]
        return self.body_ids

    def _s(self, x, y):
        return np.asarray(x, float) * math.cos(self.direction) + np.asarray(y, float) * math.sin(self.direction)

    def height(self, x, y):
        t = math.tan(self.angle)
        s = self._s(x, y)
        return t * (s if self.start is None else np.maximum(s - self.start, 0.0))

    def normal(self, x, y, eps: float = 1e-4) -> np.ndarray:
        shape = np.broadcast(np.asarray(x), np.asarray(y)).shape
        out = np.broadcast_to(self.surface_normal, shape + (3,)).copy()
        if self.start is not None:
            out[self._s(x, y) < self.start] = (0.0, 0.0, 1.0)
        return out

    def describe(self) -> dict:
        return {"kind": "slope", "angle": self.angle, "direction": self.direction,
                "start": self.start}


@dataclass
class Pavement(Terrain):
    """Uneven pavement: smooth random bumps as a Bullet height field.

    height(x, y) = s * taper(x, y) * sum_k cos(2 pi / wavelength * (x cos th_k + y sin th_k) + ph_k)
    with `n_waves` directions th_k and phases ph_k drawn from `seed`, and s chosen so that the
    largest |height| on the patch is `amplitude` (m): every bump has the same spatial wavelength
    (m), the field is smooth and reproducible from the seed. The patch (`size` m square, centred
    at `center`) tapers to height 0 over `taper` m at its border; a flat floor lies
    `amplitude + 0.01` m below 0 outside the patch only to catch what leaves it.

    Bullet interpolates the height field linearly between grid nodes `resolution` m apart: keep
    resolution well below the wavelength (default wavelength / 20, at most 0.02 m).
    """

    amplitude: float = 0.01
    wavelength: float = 0.5
    seed: int = 0
    size: float = 8.0
    center: tuple = (0.0, 0.0)
    resolution: float | None = None
    n_waves: int = 6
    taper: float = 0.5
    friction: float = DEFAULT_FRICTION
    body_ids: list = field(default_factory=list, init=False, repr=False)

    def __post_init__(self):
        if self.amplitude < 0 or self.wavelength <= 0 or self.size <= 2 * self.taper:
            raise ValueError("need amplitude >= 0, wavelength > 0, size > 2 * taper")
        if self.resolution is None:
            self.resolution = min(self.wavelength / 20.0, 0.02)
        rng = np.random.default_rng(self.seed)
        self._theta = rng.uniform(0.0, math.pi, self.n_waves)
        self._phase = rng.uniform(0.0, 2 * math.pi, self.n_waves)
        # Grid: an odd node count per side so a node sits on the patch centre.
        n = int(round(self.size / self.resolution)) + 1
        self._n = n if n % 2 == 1 else n + 1
        self._step = self.size / (self._n - 1)
        self._coords = (np.arange(self._n) - (self._n - 1) / 2) * self._step
        gx = self._coords[:, None] + self.center[0]
        gy = self._coords[None, :] + self.center[1]
        raw = self._raw(gx, gy)
        peak = np.abs(raw).max()
        self._scale = self.amplitude / peak if peak > 0 else 0.0

    def _raw(self, x, y):
        k = 2 * math.pi / self.wavelength
        x = np.asarray(x, float)[..., None]
        y = np.asarray(y, float)[..., None]
        waves = np.cos(k * (x * np.cos(self._theta) + y * np.sin(self._theta)) + self._phase)
        return waves.sum(axis=-1) * self._taper(x[..., 0], y[..., 0])

    def _taper(self, x, y):
        half = self.size / 2
        def ramp(u):
            d = half - np.abs(u)  # distance inside the border
            s = np.clip(d / self.taper, 0.0, 1.0)
            return s * s * (3 - 2 * s)  # smoothstep: no kink where the taper starts
        return ramp(np.asarray(x) - self.center[0]) * ramp(np.asarray(y) - self.center[1])

    def height(self, x, y):
        return self._scale * self._raw(x, y)

    def grid(self):
        """(xs, ys, heights[ix, iy]) of the height-field nodes, world coordinates."""
        xs = self._coords + self.center[0]
        ys = self._coords + self.center[1]
        return xs, ys, self.height(xs[:, None], ys[None, :])

    def build(self, cid: int) -> list[int]:
        _, _, h = self.grid()
        # PyBullet's height field data is row-major in y: index i + j * rows, i along x.
        data = h.T.reshape(-1).tolist()
        col = p.createCollisionShape(
            p.GEOM_HEIGHTFIELD, meshScale=[self._step, self._step, 1.0],
            heightfieldData=data, numHeightfieldRows=self._n, numHeightfieldColumns=self._n,
            physicsClientId=cid)
        # Bullet centres a height field on the middle of its height range.
        zc = 0.5 * (h.max() + h.min())
        field_id = p.createMultiBody(0, col, basePosition=[self.center[0], self.center[1], zc],
                                     physicsClientId=cid)
        # No texture: the default one is stretched over the whole field.
        p.changeVisualShape(field_id, -1, rgbaColor=list(_GROUND_RGBA), textureUniqueId=-1,
                            physicsClientId=cid)
        floor_z = -(self.amplitude + 0.01)
        floor = _static_box(cid, (15.0, 15.0, 0.5), (self.center[0], self.center[1], floor_z - 0.5))
        self._set_friction(cid, [field_id, floor])
        self.body_ids = [field_id, floor]
        return self.body_ids

    def describe(self) -> dict:
        return {"kind": "pavement", "amplitude": self.amplitude, "wavelength": self.wavelength,
                "seed": self.seed, "size": self.size, "center": list(self.center),
                "resolution": self._step, "n_waves": self.n_waves}


@dataclass
class Board(Terrain):
    """A rectangular board or step lying on flat ground at z = 0: its top `thickness` (m) above
    the floor, `size` (length along its x, width along its y, m), centred at `center` (world x,
    y) and turned by `yaw` (rad)."""

    thickness: float = 0.02
    size: tuple = (0.3, 0.3)
    center: tuple = (0.0, 0.0)
    yaw: float = 0.0
    friction: float = DEFAULT_FRICTION
    body_ids: list = field(default_factory=list, init=False, repr=False)

    def build(self, cid: int) -> list[int]:
        floor = Flat(friction=self.friction)
        ids = list(floor.build(cid))
        hx, hy = self.size[0] / 2, self.size[1] / 2
        quat = p.getQuaternionFromEuler([0, 0, self.yaw])
        board = _static_box(cid, (hx, hy, self.thickness / 2),
                            (self.center[0], self.center[1], self.thickness / 2), quat,
                            rgba=(0.55, 0.42, 0.30, 1.0))
        self._set_friction(cid, [board])
        self.body_ids = ids + [board]
        return self.body_ids

    def height(self, x, y):
        x = np.asarray(x, float) - self.center[0]
        y = np.asarray(y, float) - self.center[1]
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        u = c * x + s * y
        v = -s * x + c * y
        inside = (np.abs(u) <= self.size[0] / 2) & (np.abs(v) <= self.size[1] / 2)
        return np.where(inside, self.thickness, 0.0)

    def normal(self, x, y, eps: float = 1e-4) -> np.ndarray:
        # Top and floor are horizontal; differences across the edge would make a wall of it.
        return _vertical(x, y)

    def describe(self) -> dict:
        return {"kind": "board", "thickness": self.thickness, "size": list(self.size),
                "center": list(self.center), "yaw": self.yaw}
