"""The body's parameter groups, declared with `robot.params` (no PyBullet, no OpenCV here).

`BodyParams` nests the clocks, the drive and the senses (camera, blob vision, range ring);
a scenario's ``body:`` mapping overrides any of them by the same keys (docs/guides/scenario-files.md), e.g. ``body: {drive: {max_speed: 0.8}, senses: {camera: {hfov_deg: 90}}}``. The
modules that use them (`robot.drive`, `robot.camera`, `robot.vision`, `robot.rangefinder`,
`robot.senses`, `robot.body`) import them from here; ``dataclasses.asdict(BodyParams())``
is what every trial records.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .clocks import Clocks
from .on_resource import ON_WIDTH_DEG
from .param_spec import param
from .param_values import ParameterError
from .params import Params

#: The drive models (`DriveParams.model`): the wheeled Bullet multibody, and Stage's kinematic position model.
DRIVE_MODELS = ("dynamic", "kinematic")
#: The values only the kinematic drive reads (left out of the plain data of a dynamic one).
KINEMATIC_ONLY = frozenset({"model", "max_accel", "max_turn_accel"})


@dataclass(frozen=True)
class DriveParams(Params):
    """The drive's model, geometry, motors and friction (the URDF's wheel and track are the Pioneer's).

    ``model``: ``dynamic`` is the URDF as a Bullet multibody rolling on two friction wheels
    and a castor (`robot.drive`); ``kinematic`` is Stage's position model (`robot.kinematic`):
    the commanded (v, omega) moves the body exactly and a move into a wall or obstacle is
    refused. The motors and friction are the dynamic drive's; ``max_accel`` and
    ``max_turn_accel`` the kinematic one's. A dynamic drive's plain data (fingerprints,
    records) leaves out the kinematic values (`KINEMATIC_ONLY`), as before they existed.
    """

    group = "drive"

    model: str = param(
        "dynamic",
        choices=DRIVE_MODELS,
        source="ours",
        doc="dynamic: wheels, friction and a solver (robot/drive.py); kinematic: Stage's position "
        "model, exact arcs and stalls (robot/kinematic.py)",
    )

    wheel_radius: float = param(0.0975, gt=0, le=1, source="pioneer", doc="m, as in urdf/pioneer.urdf")
    track: float = param(0.33, gt=0, le=2, source="pioneer", doc="m, wheel separation")
    max_wheel_torque: float = param(20.0, gt=0, le=1000, source="ours", doc="N m per wheel motor")
    max_speed: float = param(
        1.0, gt=0, le=5, source="pioneer", doc="m/s at the tyre; the Pioneer 2-DX tops at about 1.2 m/s"
    )
    tyre_friction: float = param(1.0, ge=0, le=10, source="ours", doc="lateral friction of the tyres")
    castor_friction: float = param(0.0, ge=0, le=10, source="ours", doc="a swivel castor resists nothing sideways")
    max_accel: float = param(
        2.75,
        gt=0,
        le=100,
        source="measured",
        doc="m/s^2, kinematic drive: the wheeled body's traction-limited response from rest "
        "(0.055 m/s per 20 ms step); Stage has no limit, a Pioneer's firmware 0.3",
    )
    max_turn_accel: float = param(
        26.5,
        gt=0,
        le=1000,
        source="measured",
        doc="rad/s^2, kinematic drive: the wheeled body's response from rest (0.53 rad/s "
        "per 20 ms step); Stage has no limit, a Pioneer's firmware 1.75 (100 deg/s^2)",
    )

    def plain_omitted(self) -> frozenset[str]:
        return KINEMATIC_ONLY if self.model == "dynamic" else frozenset()


@dataclass(frozen=True)
class CameraParams(Params):
    """The image size (px), horizontal field of view (degrees) and clipping planes (m)."""

    group = "camera"

    width: int = param(80, ge=8, le=2000, source="ours", doc="px; 2008's 200 x 40 shape at 0.75 degree per column")
    height: int = param(16, ge=2, le=2000, source="ours", doc="px")
    hfov_deg: float = param(60.0, ge=1, le=170, source="2008", doc="degrees of horizontal field of view")
    near: float = param(0.05, gt=0, le=10, source="ours", doc="m, near clipping plane")
    far: float = param(30.0, gt=0, le=1000, source="ours", doc="m, far clipping plane (beyond the arena's diagonal)")

    def _check(self) -> None:
        if not self.far > self.near:
            raise ParameterError(f"must be > near ({self.near:g} m), got {self.far!r}", "far")

    @property
    def vfov_deg(self) -> float:
        """PyBullet's FOV argument is vertical; derive it from the horizontal one."""
        half_h = math.tan(math.radians(self.hfov_deg) / 2.0)
        return math.degrees(2.0 * math.atan(half_h * self.height / self.width))

    @property
    def focal_px(self) -> float:
        """Focal length in pixels of the pinhole model (columns per unit tangent)."""
        return (self.width / 2.0) / math.tan(math.radians(self.hfov_deg) / 2.0)


@dataclass(frozen=True)
class VisionParams(Params):
    """The field of view is the camera's (`robot.camera.CameraParams.hfov_deg`), not a
    parameter of its own. ``on_width_deg`` is recorded with the parameters but cannot be
    set: it is `robot.on_resource.ON_WIDTH_DEG`, which the approach behaviour reads too."""

    group = "vision"

    on_width_deg: float = param(ON_WIDTH_DEG, source="2008", init=False, doc="degrees: a blob this wide is 'on'")
    min_blob_px: int = param(
        1,
        ge=1,
        le=10_000,
        source="measured",
        doc="smallest blob, px; a 50 cm resource at the far corner is about 2 columns wide",
    )


@dataclass(frozen=True)
class RangeParams(Params):
    """The ring of rays: how many, how far (m) and how high above the floor (m)."""

    group = "rangefinder"

    n_rays: int = param(16, ge=4, le=1024, source="2008", doc="a ring of 16 sonars; a multiple of 4")
    max_range: float = param(5.0, gt=0, le=100, source="2008", doc="m")
    height: float = param(
        0.24, gt=0, le=1, source="ours", doc="m above the floor: above the wheels, inside the body box"
    )

    def _check(self) -> None:
        if self.n_rays % 4:
            raise ParameterError(f"must be a multiple of 4, got {self.n_rays!r}", "n_rays")

    @property
    def angles(self) -> np.ndarray:
        return 2.0 * math.pi * (np.arange(self.n_rays) + 0.5) / self.n_rays


@dataclass(frozen=True)
class SensesParams(Params):
    """The camera, the blob vision and the range ring."""

    group = "senses"

    camera: CameraParams = param(CameraParams, source="ours")
    vision: VisionParams = param(VisionParams, source="ours")
    rays: RangeParams = param(RangeParams, source="ours")


@dataclass(frozen=True)
class BodyParams(Params):
    """Everything of the body a scenario's ``body:`` may override (docs/guides/scenario-files.md)."""

    group = "body"

    clocks: Clocks = param(Clocks, source="ours")
    drive: DriveParams = param(DriveParams, source="ours")
    senses: SensesParams = param(SensesParams, source="ours")
    solver_iterations: int = param(
        30, ge=1, le=1000, source="measured", doc="Bullet's solver iterations (its default 50); docs/speed.md"
    )
    render_walls: bool = param(
        False,
        source="ours",
        doc="draw the walls in the camera image (robot/world.py: a speed choice that hides nothing)",
    )
