"""Stage's position model on the URDF robot: exact arcs, and a move into an obstacle refused.

The robot of the paper ran on Player/Stage, whose position model is kinematic: the
commanded (v, omega) moves the body as given, and a move that would make it collide is
not taken (the robot *stalls*: the pose stays and the velocity drops to zero). This drive
is that model in PyBullet (``body.drive.model: kinematic``). The same URDF links are
loaded as for the wheeled drive (`robot.drive`), and Bullet never steps them: each physics
step the pose is computed here and set on the base, so the camera (`robot.camera`) and the
rays (`robot.rangefinder`) read the links where the model puts them, and the GUI and the
frames draw them there, wheels turned by the distance each tyre rolled.

Per physics step of length dt (`robot.clocks.Clocks.physics_dt`):

1. The goal velocity is the command with the wheeled drive's speed limit (both wheel speeds
   scaled so that the faster is at most ``max_speed``, keeping the curvature).
2. The velocity moves towards the goal by at most ``max_accel * dt`` (m/s) and
   ``max_turn_accel * dt`` (rad/s), is scaled to the speed limit again (a ramp between
   two commands may pass outside it), and is then held for the step (a velocity per
   step, as Stage's position model holds one per update).
3. The pose moves along the exact arc of that constant (v, omega):
   ``theta' = theta + omega dt`` and the axle midpoint by the chord
   ``v dt sinc(omega dt / 2)`` in the direction ``theta + omega dt / 2``, which is the
   closed form of the unicycle's motion (a straight line when omega = 0: no heading drift).
4. The new pose is refused when the robot's collision shapes would overlap any other body
   with a collision shape but the floor (walls and obstacles of any shape, static: their
   bounding boxes are read from Bullet once, when the robot is built), by Bullet's own
   query `pybullet.getClosestPoints` (signed distance < 0) against the bodies whose boxes
   come within the robot's reach. A refused move
   leaves the pose where it was, sets the velocity to zero and marks the decision cycle as
   ``stalled``; the next step tries again from rest. An accepted pose never overlaps, and
   a step moves at most ``max_speed * dt`` (2 cm at 1 m/s), far less than the robot's own
   length, so nothing can be passed through between two checks.

The per-pose queries are made only where they could refuse something: when nothing with a
collision shape comes within reach of any pose of the decision cycle (the boxes above), or nothing is nearer to the robot than the farthest any of its points can move in
the cycle (one distance query per candidate), the cycle's poses are taken as they are: the
result is the same, only cheaper.
"""

from __future__ import annotations

import math

from urdf import PIONEER_URDF

from .body_params import DriveParams
from .bullet import pb
from .drive import CAMERA_LINK, LEFT_WHEEL, RIGHT_WHEEL, axle_pose, wheel_speeds

#: m added around the robot's reach in the bounding-box query (Bullet's boxes carry margins of their own)
QUERY_MARGIN = 0.02


def arc(x: float, y: float, theta: float, v: float, omega: float, dt: float) -> tuple[float, float, float]:
    """The pose after ``dt`` s at constant forward speed ``v`` and turn rate ``omega`` (exact)."""
    half = 0.5 * omega * dt
    sinc = 1.0 - half * half / 6.0 if abs(half) < 1e-4 else math.sin(half) / half  # error < 1e-18 below 1e-4
    chord = v * dt * sinc
    heading = theta + half
    return x + chord * math.cos(heading), y + chord * math.sin(heading), theta + omega * dt


class KinematicDrive:
    """The robot body in one PyBullet client, moved kinematically (module docstring).

    ``floor``: the body the wheels stand on, which never blocks a move. The same interface
    as `robot.drive.DifferentialDrive`: `set_velocity`, `pose`, `velocity`, `camera_pose`,
    `advance`; and ``stalled``: whether the last `advance` refused a move."""

    def __init__(
        self, client: int, position: tuple[float, float], yaw: float, params: DriveParams | None = None, floor: int = -1
    ):
        self.client = client
        self.params = p = params or DriveParams()
        # loaded facing +x, where the links' bounding boxes give the robot's reach; then placed
        self.body = pb.loadURDF(
            str(PIONEER_URDF),
            (position[0], position[1], p.wheel_radius),
            (0.0, 0.0, 0.0, 1.0),
            flags=pb.URDF_USE_INERTIA_FROM_FILE,
            physicsClientId=client,
        )
        # Bullet places the base by its centre of mass; the pose here is the axle midpoint (the link frame).
        self._com_offset = pb.getDynamicsInfo(self.body, -1, physicsClientId=client)[3]
        self._reach = self._measure_reach()
        # Every other body with a collision shape but the floor can block a move; they are
        # static, so their bounding boxes are read once (a body added later is not seen).
        self._blockers = self._static_boxes(floor)
        self.drawn = True  # whether anything draws the links (the GUI, a camera that sees them)
        self.x, self.y, self.yaw = float(position[0]), float(position[1]), math.remainder(float(yaw), math.tau)
        self.v = self.omega = 0.0  # the velocity held over the last step
        self._goal = (0.0, 0.0)
        self._wheel_angles = [0.0, 0.0]
        self.command = (0.0, 0.0)
        self.stalled = False
        self._place(self.x, self.y, self.yaw)

    def _measure_reach(self) -> float:
        """The farthest any collision shape of the robot reaches from the axle midpoint in the
        floor plane (m), from the links' bounding boxes at the load pose (facing +x)."""
        x0, y0, _ = axle_pose(self.client, self.body, self._com_offset)
        reach = 0.0
        for link in range(-1, pb.getNumJoints(self.body, physicsClientId=self.client)):
            lo, hi = pb.getAABB(self.body, link, physicsClientId=self.client)
            for cx in (lo[0], hi[0]):
                for cy in (lo[1], hi[1]):
                    reach = max(reach, math.hypot(cx - x0, cy - y0))
        return reach

    def _static_boxes(self, floor: int) -> list[tuple[int, float, float, float, float]]:
        """(body, x_min, y_min, x_max, y_max) of every body but the robot and the floor with a collision shape."""
        c = self.client
        boxes = []
        for k in range(pb.getNumBodies(physicsClientId=c)):
            body = pb.getBodyUniqueId(k, physicsClientId=c)
            if body in (self.body, floor):
                continue
            for link in range(-1, pb.getNumJoints(body, physicsClientId=c)):
                if not pb.getCollisionShapeData(body, link, physicsClientId=c):
                    continue  # a resource: visual only
                lo, hi = pb.getAABB(body, link, physicsClientId=c)
                boxes.append((body, lo[0], lo[1], hi[0], hi[1]))
        return boxes

    def _place(self, x: float, y: float, yaw: float) -> None:
        """Put the base's links at the axle pose (x, y, yaw)."""
        ox, oy, oz = self._com_offset
        c, s = math.cos(yaw), math.sin(yaw)
        pb.resetBasePositionAndOrientation(
            self.body,
            (x + c * ox - s * oy, y + s * ox + c * oy, self.params.wheel_radius + oz),
            (0.0, 0.0, math.sin(0.5 * yaw), math.cos(0.5 * yaw)),
            physicsClientId=self.client,
        )

    def set_velocity(self, v: float, omega: float) -> None:
        """Command a forward speed ``v`` (m/s) and a turn rate ``omega`` (rad/s, left positive)."""
        left, right = wheel_speeds(v, omega, self.params)
        track = self.params.track
        self._goal = (0.5 * (left + right), (right - left) / track)
        self.command = (v, omega)

    def pose(self) -> tuple[float, float, float]:
        """(x, y, yaw) of the axle midpoint in the world frame, yaw in [-pi, pi]."""
        return self.x, self.y, self.yaw

    def velocity(self) -> tuple[float, float]:
        """(forward speed m/s, turn rate rad/s) held over the last physics step."""
        return self.v, self.omega

    def camera_pose(self) -> tuple[tuple[float, float, float], tuple[float, float, float, float]]:
        """World position and orientation of the camera mount (optical axis along its +x)."""
        state = pb.getLinkState(self.body, CAMERA_LINK, computeForwardKinematics=True, physicsClientId=self.client)
        return state[4], state[5]

    def advance(self, steps: int, dt: float) -> None:
        """``steps`` physics steps of ``dt`` s (module docstring); ``stalled`` says whether one was refused."""
        p = self.params
        dv, dw = p.max_accel * dt, p.max_turn_accel * dt
        poses = self._free_poses(steps, dt, dv, dw)
        blockers = self._near(poses)
        self.stalled = False
        if blockers:  # no point of the robot moves farther than `sweep` this cycle
            sweep = sum(abs(q[3]) + abs(q[4]) * self._reach for q in poses) * dt
            blockers = {b for b in blockers if self._within(b, sweep)}
        if not blockers:
            self.x, self.y, self.yaw, self.v, self.omega = poses[-1]
            self._roll(poses, dt)
            self._place(self.x, self.y, self.yaw)
            return
        for _ in range(steps):  # something is within reach: every pose is checked before it is taken
            ((x, y, yaw, v, w),) = self._free_poses(1, dt, dv, dw)  # the next step from where it is now
            self._place(x, y, yaw)
            if self._overlaps(blockers):
                self._place(self.x, self.y, self.yaw)
                self.v = self.omega = 0.0
                self.stalled = True
            else:
                self.x, self.y, self.yaw, self.v, self.omega = x, y, yaw, v, w
                self._roll([(x, y, yaw, v, w)], dt)

    def _free_poses(
        self, steps: int, dt: float, dv: float, dw: float
    ) -> list[tuple[float, float, float, float, float]]:
        """The cycle's (x, y, yaw, v, omega) after each step from the present state if nothing
        is in the way (module docstring, steps 1-3): the ramp, `drive.wheel_speeds` and `arc`
        written out in one loop, the same operations in the same order (the same bits; the
        loop runs every cycle)."""
        p = self.params
        gv, gw = self._goal
        track, vmax = p.track, p.max_speed
        sin, cos, remainder, tau = math.sin, math.cos, math.remainder, math.tau
        x, y, yaw, v, w = self.x, self.y, self.yaw, self.v, self.omega
        poses = []
        for _ in range(steps):  # max / min written as comparisons: they return one of their operands
            d = gv - v
            v = v + (d if -dv <= d <= dv else (dv if d > dv else -dv))
            d = gw - w
            w = w + (d if -dw <= d <= dw else (dw if d > dw else -dw))
            half = w * track / 2.0
            left, right = v - half, v + half
            peak = abs(left) if abs(left) >= abs(right) else abs(right)
            if peak > vmax:
                left, right = left * vmax / peak, right * vmax / peak
            v, w = 0.5 * (left + right), (right - left) / track
            half = 0.5 * w * dt
            sinc = 1.0 - half * half / 6.0 if abs(half) < 1e-4 else sin(half) / half
            chord = v * dt * sinc
            heading = yaw + half
            x, y, yaw = x + chord * cos(heading), y + chord * sin(heading), yaw + w * dt
            yaw = remainder(yaw, tau)
            poses.append((x, y, yaw, v, w))
        return poses

    def _near(self, poses: list[tuple[float, ...]]) -> set[int]:
        """The bodies (other than the robot and the floor) whose bounding boxes come within
        reach of the robot at its present pose or any of ``poses``."""
        xs = [self.x, *(q[0] for q in poses)]
        ys = [self.y, *(q[1] for q in poses)]
        r = self._reach + QUERY_MARGIN
        x0, y0, x1, y1 = min(xs) - r, min(ys) - r, max(xs) + r, max(ys) + r
        return {
            body for body, bx0, by0, bx1, by1 in self._blockers if bx0 <= x1 and x0 <= bx1 and by0 <= y1 and y0 <= by1
        }

    def _within(self, other: int, distance: float) -> bool:
        """Whether ``other`` is nearer than ``distance`` to the robot where it is placed now."""
        return any(
            point[8] < distance
            for point in pb.getClosestPoints(self.body, other, distance, physicsClientId=self.client)
        )

    def _overlaps(self, blockers: set[int]) -> bool:
        """Whether the robot, where it is placed now, overlaps any of ``blockers``."""
        for other in blockers:
            for point in pb.getClosestPoints(self.body, other, 0.0, physicsClientId=self.client):
                if point[8] < 0.0:
                    return True
        return False

    def _roll(self, poses: list[tuple[float, ...]], dt: float) -> None:
        """Turn the wheel joints by the distance each tyre rolled in the steps of ``poses``
        ((v -+ omega b / 2) dt each), which is what the GUI and the frames draw."""
        p = self.params
        half, per = 0.5 * p.track, dt / p.wheel_radius
        angles = self._wheel_angles
        for _, _, _, v, w in poses:
            angles[0] += (v - w * half) * per
            angles[1] += (v + w * half) * per
        if not self.drawn:
            return
        # lists: PyBullet 3.2.7 crashes on tuples here
        pb.resetJointStatesMultiDof(
            self.body, [LEFT_WHEEL, RIGHT_WHEEL], [[angles[0]], [angles[1]]], physicsClientId=self.client
        )
