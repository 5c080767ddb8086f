"""The differential-drive robot: loads the URDF and turns (v, omega) into wheel speeds.

Kinematics of a differential drive with wheel radius r and track b:
``v_left = v - omega * b / 2``, ``v_right = v + omega * b / 2`` (m/s at the tyre),
each wheel joint driven by Bullet's velocity motor at ``v_wheel / r`` rad/s with a
bounded torque. The Pioneer 2-DX's wheel and track are in ``urdf/pioneer.urdf``.
This is ``body.drive.model: dynamic``; `robot.kinematic` is the Stage-like one.
"""

from __future__ import annotations

import math

from urdf import PIONEER_URDF

from .body_params import DriveParams
from .bullet import pb

LEFT_WHEEL, RIGHT_WHEEL, CASTOR, CAMERA_LINK = 0, 1, 2, 3


def wheel_speeds(v: float, omega: float, params: DriveParams) -> tuple[float, float]:
    """(left, right) tyre speeds (m/s) of the command (v, omega), both scaled down so that
    the faster is at most ``params.max_speed`` (the curvature kept)."""
    half = omega * params.track / 2.0
    left, right = v - half, v + half
    peak = max(abs(left), abs(right))
    if peak > params.max_speed:  # the left / right ratio (the curvature) kept
        left, right = left * params.max_speed / peak, right * params.max_speed / peak
    return left, right


def axle_pose(client: int, body: int, com_offset) -> tuple[float, float, float]:
    """(x, y, yaw) of the URDF base's link frame (the axle midpoint) of ``body``: PyBullet
    reports the base's centre of mass, ``com_offset`` away in the link frame."""
    pos, orn = pb.getBasePositionAndOrientation(body, physicsClientId=client)
    yaw = pb.getEulerFromQuaternion(orn)[2]
    ox, oy = com_offset[0], com_offset[1]
    c, s = math.cos(yaw), math.sin(yaw)
    return pos[0] - (c * ox - s * oy), pos[1] - (s * ox + c * oy), yaw


class DifferentialDrive:
    """The robot body in one PyBullet client (never the implicit default client)."""

    def __init__(self, client: int, position: tuple[float, float], yaw: float, params: DriveParams | None = None):
        self.client = client
        self.params = p = params or DriveParams()
        orn = pb.getQuaternionFromEuler((0.0, 0.0, yaw))
        self.body = pb.loadURDF(
            str(PIONEER_URDF),
            (position[0], position[1], p.wheel_radius),
            orn,
            flags=pb.URDF_USE_INERTIA_FROM_FILE,
            physicsClientId=client,
        )
        for wheel in (LEFT_WHEEL, RIGHT_WHEEL):
            pb.changeDynamics(self.body, wheel, lateralFriction=p.tyre_friction, physicsClientId=client)
        pb.changeDynamics(
            self.body,
            CASTOR,
            lateralFriction=p.castor_friction,
            rollingFriction=0.0,
            spinningFriction=0.0,
            physicsClientId=client,
        )
        # PyBullet reports the base's centre of mass; keep the offset to recover the link frame.
        self._com_offset = pb.getDynamicsInfo(self.body, -1, physicsClientId=client)[3]
        self.command = (0.0, 0.0)
        self.drawn = True  # whether anything draws the links (the GUI, a camera that sees them)
        self.set_velocity(0.0, 0.0)

    def set_velocity(self, v: float, omega: float) -> None:
        """Command a forward speed ``v`` (m/s) and a turn rate ``omega`` (rad/s, left positive)."""
        p = self.params
        left, right = wheel_speeds(v, omega, p)
        self.command = (v, omega)
        pb.setJointMotorControlArray(
            self.body,
            (LEFT_WHEEL, RIGHT_WHEEL),
            pb.VELOCITY_CONTROL,
            targetVelocities=(left / p.wheel_radius, right / p.wheel_radius),
            forces=(p.max_wheel_torque, p.max_wheel_torque),
            physicsClientId=self.client,
        )

    def advance(self, steps: int, dt: float) -> None:
        """``steps`` physics steps (Bullet's, of its fixed ``dt``: the only moving body is this one)."""
        for _ in range(steps):
            pb.stepSimulation(physicsClientId=self.client)

    def pose(self) -> tuple[float, float, float]:
        """(x, y, yaw) of the axle midpoint, in the world frame."""
        return axle_pose(self.client, self.body, self._com_offset)

    def velocity(self) -> tuple[float, float]:
        """(forward speed m/s, turn rate rad/s) of the body."""
        lin, ang = pb.getBaseVelocity(self.body, physicsClientId=self.client)
        yaw = self.pose()[2]
        return lin[0] * math.cos(yaw) + lin[1] * math.sin(yaw), ang[2]

    def camera_pose(self) -> tuple[tuple[float, float, float], tuple[float, float, float, float]]:
        """World position and orientation of the camera mount (optical axis along its +x)."""
        state = pb.getLinkState(self.body, CAMERA_LINK, computeForwardKinematics=True, physicsClientId=self.client)
        return state[4], state[5]
