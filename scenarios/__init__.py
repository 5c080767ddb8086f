"""Scenario files (``layouts/``) and the runnable entry points of the simulator."""

from pathlib import Path

LAYOUTS = Path(__file__).resolve().parent / "layouts"
