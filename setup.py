"""Installs the simulator: robot/, urdf/, selection/, behaviours/, scenarios/ and their data."""

import re
from pathlib import Path

from setuptools import find_packages, setup

VERSION = re.search(
    r'__version__ = "([^"]+)"', (Path(__file__).resolve().parent / "scenarios" / "core" / "version.py").read_text()
).group(1)

setup(
    name="adaptive-motivation-cbg",
    version=VERSION,
    description=(
        "A PyBullet robot whose contracting basal ganglia (CBG) model selects among eight "
        "behaviours with adaptive motivation (Coninx, Guillot & Girard; Girard et al. 2008)"
    ),
    long_description=open("README.md", encoding="utf-8").read(),
    long_description_content_type="text/markdown",
    license="MIT",
    python_requires=">=3.10",
    # every package and subpackage (scenarios.procedures ...), found rather than listed
    packages=find_packages(
        include=[
            "robot",
            "robot.*",
            "urdf",
            "selection",
            "selection.*",
            "behaviours",
            "behaviours.*",
            "scenarios",
            "scenarios.*",
        ]
    ),
    package_data={
        "urdf": ["*.urdf"],
        "selection": ["*.yaml", "presets/*.yaml"],
        "scenarios": ["layouts/*.yaml", "layouts/kinematic/*.yaml", "layouts/tables/*.yaml", "rho/*.json"],
    },
    install_requires=[
        "pybullet>=3.2.5",
        "numpy>=1.24",
        "opencv-python-headless>=4.8",
        "scipy>=1.10",
        "pyyaml>=6.0",
        "numba>=0.58",
        "matplotlib>=3.7",
        "tqdm>=4.60",
    ],
    extras_require={
        "test": [
            "pytest>=7.4",
            "pytest-xdist>=3.5",
            "hypothesis>=6.80",
            "dask[distributed]>=2024.1",
            "SALib>=1.4",
            "gymnasium>=0.29",
            "imageio>=2.30",
            "imageio-ffmpeg>=0.4",
            "optuna>=4.0",
            "mkdocs-material>=9.5",
            "mkdocstrings-python>=1.10",
            "ruff>=0.6",
            "jupytext>=1.16",
            "nbclient>=0.10",
            "ipykernel>=6.29",
            "mkdocs-jupyter>=0.24",
        ],
        "distributed": ["dask[distributed]>=2024.1"],
        "sensitivity": ["SALib>=1.4"],  # python -m scenarios.sensitivity (Morris screening)
        "gym": ["gymnasium>=0.29"],  # scenarios.cycle.gym_env: the survival task as a Gymnasium environment
        # python -m scenarios.rl: Stable-Baselines3 on PyTorch (docs/guides/gym.md: the CPU build)
        # and episode videos through imageio (gymnasium's RecordVideo needs moviepy, which needs
        # pillow < 12, against the pinned 13)
        "rl": ["gymnasium>=0.29", "stable-baselines3>=2.3", "torch>=2.3", "imageio>=2.30", "imageio-ffmpeg>=0.4"],
        "video": ["imageio>=2.30", "imageio-ffmpeg>=0.4"],  # --video (MP4; GIF needs only imageio)
        "fit": ["optuna>=4.0"],  # python -m scenarios.fit (Optuna's TPE, SQLite storage)
        "docs": [
            "mkdocs-material>=9.5",
            "mkdocstrings-python>=1.10",
            "mkdocs-jupyter>=0.24",
        ],  # mkdocs build: the manual in docs/
    },
)
