"""The senses: camera + blob vision + range ring + inner state, gathered into a Percept.

The render and the vision are skipped when the frustum test of `robot.frustum` proves that
no resource can appear in the image; the views are then the blob vision's result for an
image with nothing coloured in it (`BlobDetector.empty`), so the Percept is the same bit
for bit. ``Senses.frustum_skip`` (a class default, or per instance) turns the skip off.
The robot's own links are kept out of the render when the camera cannot see them
(`robot.frustum.body_out_of_view`, checked once: the camera is fixed to the robot).
``last_image`` is still the camera image of the last perceive: a skipped one is rendered
when it is first asked for (frame dumps), from the camera pose of that perceive.
"""

from __future__ import annotations

import numpy as np

from .body_params import SensesParams
from .camera import Camera
from .frustum import ViewFrustum, body_out_of_view, resource_boxes
from .metabolism import Metabolism
from .percept import Percept
from .rangefinder import RangeRing
from .vision import BlobDetector, ColourView
from .world import World


class Senses:
    #: skip the render and the vision when no resource can be in view (same Percept either way)
    frustum_skip: bool = True

    def __init__(self, world: World, params: SensesParams | None = None, frustum_skip: bool | None = None):
        self.world = world
        self.params = p = params or SensesParams()
        self.camera = Camera(world.client, p.camera)
        self.detector = BlobDetector(p.camera, p.vision)  # the camera's width and field of view
        self.rays = RangeRing(world.client, p.rays)
        if frustum_skip is not None:
            self.frustum_skip = frustum_skip
        self.frustum = ViewFrustum(p.camera)
        # The camera is fixed to the robot: if it cannot see the robot's links now, it never can.
        self.robot_hidden = (not world.gui and body_out_of_view(self.frustum, *world.robot.camera_pose(),
                                                                 world.robot_links()))
        if self.robot_hidden:
            world.hide_robot()
        spec = world.scenario.resources
        self._boxes = resource_boxes([r.position for r in world.layout.resources], spec.size, spec.height)
        self._nothing = self.detector.empty()  # the views of an image without colour (frozen values)
        self.renders_skipped = 0  # perceives whose render and vision were skipped
        self._image: np.ndarray | None = None
        self._image_pose = None  # the camera pose of a skipped render, until it is rendered
        self.last_views: dict[str, ColourView] = {}
        self.last_pose: tuple[float, float, float] | None = None  # (x, y, yaw) the rays were cast from

    @property
    def last_image(self) -> np.ndarray | None:
        """The camera image of the last perceive (rendered now if that perceive skipped it)."""
        if self._image is None and self._image_pose is not None:
            self._image = self.camera.render(*self._image_pose)
            self._image_pose = None
        return self._image

    def perceive(self, metabolism: Metabolism) -> Percept:
        robot = self.world.robot
        camera_pose = robot.camera_pose()
        if self.frustum_skip and not self.frustum.may_see(*camera_pose, self._boxes):
            self._image, self._image_pose = None, camera_pose
            self.last_views = views = dict(self._nothing)
            self.renders_skipped += 1
        else:
            self._image, self._image_pose = self.camera.render(*camera_pose), None
            self.last_views = views = self.detector.detect(self._image)
        self.last_pose = x, y, yaw = robot.pose()
        ranges = self.rays.read(x, y, yaw)
        sfl, sfr = self.rays.front(ranges)
        return Percept(
            E=metabolism.E, Ep=metabolism.Ep, views={name: view.summary() for name, view in views.items()},
            sfl=sfl, sfr=sfr, ranges=tuple(ranges.tolist()), max_range=self.rays.params.max_range,
            time_s=self.world.time_s,
        )
