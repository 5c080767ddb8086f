"""What `scenarios.cycle.gym_env.SurvivalEnv.render` draws: in render mode "rgb_array", the overhead
view (`robot.frames.overhead_image`, with the robot's trail) above the camera strip, enlarged to
the same width; in "human", PyBullet's own window, pointed at the robot."""

from __future__ import annotations

from collections.abc import Sequence

import cv2
import numpy as np
import pybullet as pb

from robot.frames import enlarge, overhead_image

from .trial import TrialParts


def follow_robot(parts: TrialParts) -> None:
    """Point PyBullet's window (render mode "human") at the robot, from above and behind."""
    x, y, _ = parts.body.pose or (0.0, 0.0, 0.0)
    pb.resetDebugVisualizerCamera(
        cameraDistance=6.0,
        cameraYaw=0.0,
        cameraPitch=-60.0,
        cameraTargetPosition=[x, y, 0.0],
        physicsClientId=parts.body.world.client,
    )


def overhead_frame(parts: TrialParts, scenario, trail: Sequence[tuple[float, float]], hfov_deg: float) -> np.ndarray:
    """The overhead view of the episode ``parts`` (``trail``: the robot's positions so far)
    above its camera image, enlarged to the same width: one RGB uint8 frame."""
    body = parts.body
    top = overhead_image(scenario, parts.layout, body.pose, trail, hfov_deg=hfov_deg)
    cam = enlarge(body.image, 8)
    width = top.shape[1]
    height = max(1, int(round(cam.shape[0] * width / cam.shape[1])))
    strip = cv2.resize(cam, (width, height), interpolation=cv2.INTER_NEAREST)
    return np.ascontiguousarray(np.vstack([top, strip]))
