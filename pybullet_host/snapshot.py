"""Pictures of the plant: a PNG from a camera that follows the robot, headless or in the GUI.

In DIRECT mode PyBullet renders with its CPU TinyRenderer (no display needed); with the GUI
the OpenGL renderer is used and `gui_follow()` keeps the GUI's own camera on the robot.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pybullet as p


def _target(plant, target):
    if target is not None:
        return [float(v) for v in target]
    pos, _ = plant.body_pose()
    # Look at the pelvis height above the robot's ground point: the whole robot in view.
    return [float(pos[0]), float(pos[1]), float(pos[2]) - 0.05]


def _heading(plant) -> float:
    _, R = plant.body_pose()
    return math.degrees(math.atan2(R[1, 0], R[0, 0]))


def render(plant, *, width: int = 640, height: int = 480, distance: float = 3.2,
           yaw: float = 50.0, pitch: float = -15.0, target=None, fov: float = 45.0,
           follow_heading: bool = False, view: str = "follow") -> np.ndarray:
    """An RGB image (height, width, 3) uint8 of the plant.

    view="follow": a camera `distance` m from `target` (default: the pelvis, so it
    follows the robot) at azimuth `yaw` and elevation `pitch` (degrees, PyBullet's
    convention); with `follow_heading` the azimuth is relative to the pelvis heading.
    view="gui": the GUI's current camera (GUI mode only).
    """
    cid = plant.cid
    if view == "gui":
        if not plant.gui:
            raise ValueError("view='gui' needs a plant created with gui=True")
        cam = p.getDebugVisualizerCamera(physicsClientId=cid)
        width, height, view_m, proj_m = cam[0], cam[1], cam[2], cam[3]
    elif view == "follow":
        az = yaw + (_heading(plant) if follow_heading else 0.0)
        view_m = p.computeViewMatrixFromYawPitchRoll(_target(plant, target), distance, az, pitch,
                                                     0.0, 2, physicsClientId=cid)
        proj_m = p.computeProjectionMatrixFOV(fov, width / height, 0.05, 50.0, physicsClientId=cid)
    else:
        raise ValueError("view must be 'follow' or 'gui'")
    renderer = p.ER_BULLET_HARDWARE_OPENGL if plant.gui else p.ER_TINY_RENDERER
    _, _, rgba, _, _ = p.getCameraImage(width, height, view_m, proj_m, renderer=renderer,
                                        lightDirection=[0.4, -0.5, 1.0], shadow=1,
                                        physicsClientId=cid)
    img = np.reshape(np.asarray(rgba, dtype=np.uint8), (height, width, 4))
    return img[:, :, :3].copy()


def snapshot(plant, path, **kwargs) -> Path:
    """Render (see `render` for the camera arguments) and save a PNG at `path`."""
    import matplotlib.image

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    matplotlib.image.imsave(path, render(plant, **kwargs))
    return path


def gui_follow(plant, *, distance: float = 3.2, yaw: float = 50.0, pitch: float = -15.0) -> None:
    """Point the GUI camera at the robot (call it every few control periods)."""
    if plant.gui:
        p.resetDebugVisualizerCamera(distance, yaw, pitch, _target(plant, None),
                                     physicsClientId=plant.cid)
