"""Robot descriptions (data, not code): the paths of the shipped URDF files."""

from pathlib import Path

URDF_DIR = Path(__file__).resolve().parent
PIONEER_URDF = URDF_DIR / "pioneer.urdf"
