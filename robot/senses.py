"""The senses: camera + blob vision + range ring + inner state, gathered into a Percept.

The render and the vision are skipped when the frustum test of `robot.frustum` proves that
no resource can appear in the image; the views are then the blob vision's result for an
image with nothing coloured in it (`BlobDetector.empty`), so the Percept is the same bit
for bit. ``Senses.frustum_skip`` (a class default, or per instance) turns the skip off.
When the robot has not moved since the last perceive (the same pose and camera pose, bit for
bit: the kinematic drive stands still while it sleeps, reloads or stalls), the last views and
ranges are the answer: the arena's other bodies never move, so the render, the vision and the
rays would give them again. ``Senses.still_reuse`` turns that off.
The robot's own links are kept out of the render when the camera cannot see them
(`robot.frustum.body_out_of_view`, checked once: the camera is fixed to the robot).
``last_image`` is still the camera image of the last perceive: a skipped one is rendered
when it is first asked for (frame dumps), from the camera pose of that perceive.
"""

from __future__ import annotations

import numpy as np

from .body_params import CameraParams, SensesParams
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
    #: reuse the last views and ranges when the robot has not moved (same Percept either way)
    still_reuse: bool = True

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
        self.robot_hidden = not world.gui and body_out_of_view(
            self.frustum, *world.robot.camera_pose(), world.robot_links()
        )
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
        self.still_reused = 0  # perceives that reused the last one's views and ranges
        self._last_camera_pose = None
        self._last_rays: tuple | None = None  # (ranges, sfl, sfr) of the last perceive

    @property
    def last_image(self) -> np.ndarray | None:
        """The camera image of the last perceive (rendered now if that perceive skipped it)."""
        if self._image is None and self._image_pose is not None:
            self._image = self.camera.render(*self._image_pose)
            self._image_pose = None
        return self._image

    def still(self, position, orientation, width: int, height: int) -> np.ndarray:
        """A camera image of another size (a figure's still, `scenarios.render`), with the
        robot's links drawn if a frustum of that shape could see them (a taller image sees
        farther down)."""
        if not self.robot_hidden:
            return self.camera.render(position, orientation, width, height)
        cam = self.params.camera
        shape = CameraParams(width, height, cam.hfov_deg, cam.near, cam.far)  # as Camera.render makes it
        try:
            unseen = body_out_of_view(ViewFrustum(shape), position, orientation, self.world.robot_links())
        except ValueError:  # a field too wide for the frustum test: it may see anything
            unseen = False
        if unseen:
            return self.camera.render(position, orientation, width, height)
        self.world.show_robot()
        try:
            return self.camera.render(position, orientation, width, height)
        finally:
            self.world.hide_robot()

    def perceive(self, metabolism: Metabolism) -> Percept:
        robot = self.world.robot
        camera_pose = robot.camera_pose()
        pose = robot.pose()
        if self.still_reuse and pose == self.last_pose and camera_pose == self._last_camera_pose:
            # Not moved, bit for bit, and nothing else in the world moves: the same image and rays
            views, (ranges, sfl, sfr) = self.last_views, self._last_rays
            self.still_reused += 1
        else:
            if self.frustum_skip and not self.frustum.may_see(*camera_pose, self._boxes):
                self._image, self._image_pose = None, camera_pose
                self.last_views = views = dict(self._nothing)
                self.renders_skipped += 1
            else:
                self._image, self._image_pose = self.camera.render(*camera_pose), None
                self.last_views = views = self.detector.detect(self._image)
            self.last_pose = x, y, yaw = pose
            self._last_camera_pose = camera_pose
            reading = self.rays.read(x, y, yaw)
            sfl, sfr = self.rays.front(reading)
            ranges = tuple(reading.tolist())
            self._last_rays = ranges, sfl, sfr
        return Percept(
            E=metabolism.E,
            Ep=metabolism.Ep,
            views={name: view.summary() for name, view in views.items()},
            sfl=sfl,
            sfr=sfr,
            ranges=ranges,
            max_range=self.rays.params.max_range,
            time_s=self.world.time_s,
        )
