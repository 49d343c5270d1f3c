"""The project's HRP-4C model: the model file and the CasADi robot model built from it.

- ``URDF_PATH``: the model file, the one source of robot figures.
- ``load_model()``: the parsed model and its derived figures (see ``robot_model.urdf_model``).

The CasADi functions and their NumPy wrappers live in ``robot_model.kinematics`` (``fk``),
``robot_model.leg_ik`` (``leg_ik_right``, ``leg_ik_left``), ``robot_model.chest_ik``
(``chest_ik``) and ``robot_model.lipm_gains`` (``lipm_gains``); they are imported on demand so
that reading the model does not import CasADi.
"""
from pathlib import Path

URDF_PATH = Path(__file__).resolve().parent / "hrp4c.urdf"


def load_model(path=URDF_PATH):
    """The parsed model file, cached (``robot_model.urdf_model.RobotModel``)."""
    from .urdf_model import load_model as _load_model
    return _load_model(path)
