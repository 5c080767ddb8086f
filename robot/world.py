"""The world: one PyBullet client holding the arena, the resources and the robot.

Built from a :class:`~robot.scenario.Scenario` and a resolved
:class:`~robot.scenario.Layout`. Every PyBullet call names this world's client id, so
several worlds can live in one process (tests and sweeps rely on it). Headless
(``DIRECT``) by default; ``gui=True`` opens Bullet's window for people at a screen
(only one GUI client per process is possible; that is Bullet's limit). Where that window
cannot open (no display, `robot.display`) it is a RuntimeError before PyBullet is asked, which
would end the interpreter; and a world that fails while being built frees its client.

- Floor: an infinite collision plane whose only visual is a 2 cm box hidden under it.
  A body without a visual shape is drawn from its collision shape, and an infinite
  plane costs TinyRenderer about 0.12 ms per 80 x 16 frame (the textured
  ``plane.urdf`` far more); hidden, the camera never rasterises the floor and the
  colour thresholding sees a clean background.
- Walls and obstacles: static grey boxes with collision shapes (the rays see them).
  The walls are drawn for the camera only when ``render_walls`` is set (and in the
  GUI): they fill a band across every frame and cost TinyRenderer about 40 % of the
  frame, yet the colour vision ignores grey and a boundary wall can never hide a
  resource (all resources are inside it). Obstacles, which can hide one, are drawn.
- The robot: the URDF, moved by its drive model (``body.drive.model``): Bullet's physics
  on its wheels (`robot.drive`, the default) or Stage's kinematic position model
  (`robot.kinematic`), which never steps the simulation.
- The robot's own links are left out of the offscreen render when the camera provably
  cannot see any of them (`robot.senses`): TinyRenderer then skips them, the same image for
  about 40 us less a frame (its cylinder and sphere meshes were a third of the render).
- Resources: visual-only coloured boxes (no collision shape: rays and wheels pass
  through them, "as if suspended" in Girard et al. 2008).
- The client: a world opens its own and frees it at `close`, or is built in one it is given
  (``client``, from `open_client`), which it empties first (``resetSimulation``) and leaves open
  for its owner: a Gymnasium environment builds each episode's world in the same client, the
  same trajectory (tests/test_world_client.py) without opening one per episode (about 15 ms of the 18 ms
  an episode's world took to build here).
"""

from __future__ import annotations

import math

from .bullet import pb
from .clocks import Clocks
from .display import display_problem
from .drive import DifferentialDrive, DriveParams
from .kinematic import KinematicDrive
from .scenario import RESOURCE_COLOURS, Layout, Scenario

WALL_RGBA = (0.6, 0.6, 0.6, 1.0)
OBSTACLE_RGBA = (0.45, 0.4, 0.35, 1.0)


def open_client(gui: bool = False) -> int:
    """A new PyBullet client (headless, or Bullet's window with ``gui``) for one or more
    worlds built one after another (`World`'s ``client``); its owner disconnects it."""
    if gui and (problem := display_problem()) is not None:  # PyBullet would end the interpreter
        raise RuntimeError(f"PyBullet's window cannot open: {problem}")
    client = pb.connect(pb.GUI if gui else pb.DIRECT)
    if client < 0:
        raise RuntimeError("PyBullet could not open a client (a GUI needs a display)")
    return client


class World:
    def __init__(
        self,
        scenario: Scenario,
        layout: Layout,
        clocks: Clocks | None = None,
        drive: DriveParams | None = None,
        gui: bool = False,
        solver_iterations: int = 30,
        render_walls: bool = False,
        client: int | None = None,
    ):
        self.scenario, self.layout = scenario, layout
        self.clocks = clocks or Clocks()
        self.gui = gui
        self.client = -1
        self._owns_client = client is None  # a client given is its owner's to disconnect
        self.client = open_client(gui) if client is None else client
        try:
            self._build(scenario, layout, drive, gui, solver_iterations, render_walls)
        except BaseException:  # the client is freed on every failure
            self.close()
            raise

    def _build(
        self,
        scenario: Scenario,
        layout: Layout,
        drive: DriveParams | None,
        gui: bool,
        solver_iterations: int,
        render_walls: bool,
    ) -> None:
        self.time_s = 0.0
        c = self.client
        pb.resetSimulation(physicsClientId=c)
        pb.setGravity(0.0, 0.0, -9.81, physicsClientId=c)
        pb.setTimeStep(self.clocks.physics_dt, physicsClientId=c)
        # Fewer iterations than Bullet's 50 make a step cheaper, but the sequential-impulse
        # solver then favours one wheel: heading drift over 5 m of straight driving was
        # 2.6 deg at 10 iterations, 1.9 at 15, 0.64 at 30, 0.18 at 50 (docs/speed.md).
        pb.setPhysicsEngineParameter(numSolverIterations=solver_iterations, physicsClientId=c)
        if gui:
            pb.configureDebugVisualizer(pb.COV_ENABLE_GUI, 0, physicsClientId=c)
        self._hidden = pb.createVisualShape(
            pb.GEOM_BOX, halfExtents=(0.01, 0.01, 0.01), visualFramePosition=(0.0, 0.0, -1.0), physicsClientId=c
        )
        self.floor = pb.createMultiBody(
            0, pb.createCollisionShape(pb.GEOM_PLANE, physicsClientId=c), self._hidden, physicsClientId=c
        )
        self.walls = self._build_walls(visible=render_walls or gui)
        self.obstacles = [
            self._box(
                o.position,
                (o.size[0] / 2, o.size[1] / 2, o.height / 2),
                math.radians(o.yaw_deg),
                OBSTACLE_RGBA,
                collide=True,
            )
            for o in scenario.obstacles
        ]
        spec = scenario.resources
        self.resources = [
            self._box(
                r.position,
                (spec.size / 2, spec.size / 2, spec.height / 2),
                0.0,
                RESOURCE_COLOURS[r.type],
                collide=False,
            )
            for r in layout.resources
        ]
        if drive is not None and drive.model == "kinematic":
            self.robot = KinematicDrive(c, layout.robot_position, layout.robot_yaw, drive, floor=self.floor)
        else:
            self.robot = DifferentialDrive(c, layout.robot_position, layout.robot_yaw, drive)

    def _box(self, xy, half, yaw, rgba, collide: bool, visible: bool = True) -> int:
        c = self.client
        col = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=half, physicsClientId=c) if collide else -1
        vis = (
            pb.createVisualShape(pb.GEOM_BOX, halfExtents=half, rgbaColor=rgba, physicsClientId=c)
            if visible
            else self._hidden
        )
        return pb.createMultiBody(
            0, col, vis, (xy[0], xy[1], half[2]), pb.getQuaternionFromEuler((0.0, 0.0, yaw)), physicsClientId=c
        )

    def _build_walls(self, visible: bool) -> list[int]:
        a = self.scenario.arena
        h, t = a.half, a.wall_thickness
        long = h + t  # overlap the corners
        specs = [
            ((h + t / 2, 0.0), (t / 2, long, a.wall_height / 2)),
            ((-h - t / 2, 0.0), (t / 2, long, a.wall_height / 2)),
            ((0.0, h + t / 2), (long, t / 2, a.wall_height / 2)),
            ((0.0, -h - t / 2), (long, t / 2, a.wall_height / 2)),
        ]
        return [self._box(xy, half, 0.0, WALL_RGBA, collide=True, visible=visible) for xy, half in specs]

    def robot_links(self) -> list[tuple[tuple[float, ...], tuple[float, ...]]]:
        """The (lower, upper) world corners of the collision box of each of the robot's drawn
        links (in urdf/pioneer.urdf every visual lies inside its link's collision shape)."""
        c, body = self.client, self.robot.body
        drawn = {row[1] for row in pb.getVisualShapeData(body, physicsClientId=c)}
        return [pb.getAABB(body, link, physicsClientId=c) for link in sorted(drawn)]

    def hide_robot(self) -> None:
        """Take the robot's links out of the offscreen render (TinyRenderer skips transparent
        shapes; the rays and collisions do not use visuals). Only without the GUI, whose window
        should show the robot, and only for a robot the camera cannot see (`robot.senses`)."""
        if self.gui:
            raise RuntimeError("the robot stays visible in the GUI")
        c, body = self.client, self.robot.body
        if not hasattr(self, "_robot_colours"):  # link -> its drawn colour, for `show_robot`
            self._robot_colours = {row[1]: row[7] for row in pb.getVisualShapeData(body, physicsClientId=c)}
        for link in self._robot_colours:
            pb.changeVisualShape(body, link, rgbaColor=(0.0, 0.0, 0.0, 0.0), physicsClientId=c)
        self.robot.drawn = False  # a kinematic drive then need not turn the wheel joints

    def show_robot(self) -> None:
        """Draw the robot's links again, in their colours (after `hide_robot`)."""
        c, body = self.client, self.robot.body
        for link, rgba in getattr(self, "_robot_colours", {}).items():
            pb.changeVisualShape(body, link, rgbaColor=rgba, physicsClientId=c)
        self.robot.drawn = True

    def step(self, n: int | None = None) -> None:
        """Advance the physics by ``n`` steps (default: one decision cycle)."""
        n = self.clocks.physics_steps_per_decision if n is None else n
        self.robot.advance(n, self.clocks.physics_dt)
        self.time_s += n * self.clocks.physics_dt

    def close(self) -> None:
        if self.client >= 0 and self._owns_client:
            pb.disconnect(physicsClientId=self.client)
        self.client = -1

    def __enter__(self) -> World:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
