"""The project's HRP-4C model: the model file and the CasADi robot model built from it."""
from pathlib import Path

URDF_PATH = Path(__file__).resolve().parent / "hrp4c.urdf"
