"""The whole simulated body in one object: world, senses and metabolism, one client."""

from __future__ import annotations

from .body_params import BodyParams
from .metabolism import Metabolism
from .percept import Percept
from .scenario import Layout, Scenario
from .senses import Senses
from .world import World


class Body:
    """World + senses + metabolism built from a scenario and a resolved layout."""

    def __init__(
        self,
        scenario: Scenario,
        layout: Layout,
        params: BodyParams | None = None,
        gui: bool = False,
        E: float | None = None,
        Ep: float | None = None,
        client: int | None = None,
    ):
        self.params = p = params or BodyParams()
        self.scenario, self.layout = scenario, layout
        self.world = World(
            scenario,
            layout,
            p.clocks,
            p.drive,
            gui=gui,
            solver_iterations=p.solver_iterations,
            render_walls=p.render_walls,
            client=client,
        )
        try:  # the world's client is freed on every failure (a bad start state, the senses)
            self.senses = Senses(self.world, p.senses)
            start = scenario.robot
            self.metabolism = Metabolism(
                scenario.metabolism, start.E if E is None else E, start.Ep if Ep is None else Ep
            )
        except BaseException:
            self.world.close()
            raise

    @property
    def robot(self):
        return self.world.robot

    def perceive(self) -> Percept:
        """What the robot senses now (camera, vision, rays, E and Ep); no time passes."""
        return self.senses.perceive(self.metabolism)

    @property
    def pose(self) -> tuple[float, float, float] | None:
        """(x, y, yaw) at the last `perceive` (what the rays were cast from; None before)."""
        return self.senses.last_pose

    @property
    def image(self):
        """The camera image of the last `perceive` (RGB array; None before)."""
        return self.senses.last_image

    @property
    def stalled(self) -> bool:
        """Whether the last `live` refused a move (a kinematic drive, `robot.kinematic`; never the wheeled one)."""
        return getattr(self.world.robot, "stalled", False)

    @property
    def alive(self) -> bool:
        return self.metabolism.alive

    def drive(self, v: float, omega: float) -> None:
        """Wheel command for the coming decision period: forward speed (m/s), turn rate (rad/s)."""
        self.world.robot.set_velocity(v, omega)

    def live(self, activity) -> None:
        """One decision period: the physics steps, then the metabolism lives it doing ``activity``."""
        self.world.step()
        self.metabolism.step(self.params.clocks.decision_dt, activity)

    def close(self) -> None:
        self.world.close()

    def __enter__(self) -> Body:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
