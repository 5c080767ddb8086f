"""The kinematic, Stage-like drive (robot/kinematic.py): exact arcs, stalls at walls and
obstacles, no tunnelling, the same links for the camera and the rays, determinism, and the
wheeled drive's fingerprints untouched."""

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robot.body import Body
from robot.body_params import BodyParams, DriveParams
from robot.bullet import pb
from robot.kinematic import KinematicDrive, arc
from robot.scenario_files import load_scenario
from robot.scenario_schema import scenario_from_dict
from scenarios import LAYOUTS
from scenarios.cycle.settings import resolve
from scenarios.store.fingerprint import plain

KINEMATIC = BodyParams(drive=DriveParams(model="kinematic"))
#: acceleration limits that never bind within one 20 ms step (the command is taken at once)
INSTANT = BodyParams(drive=DriveParams(model="kinematic", max_accel=100.0, max_turn_accel=1000.0))


def make(position=(0.0, 0.0), yaw_deg=0.0, obstacles=(), body=KINEMATIC, size=15.0):
    data = {
        "name": "test",
        "arena": {"size": size},
        "resources": {"placed": [{"type": "E", "position": [5.0, 5.0]}]},
        "robot": {"position": list(position), "yaw_deg": yaw_deg},
        "obstacles": [dict(o) for o in obstacles],
    }
    scenario = scenario_from_dict(data, source="test.yaml")
    return Body(scenario, scenario.layout(np.random.default_rng(0)), body)


@pytest.fixture
def bodies():
    made = []

    def factory(**kw):
        made.append(make(**kw))
        return made[-1]

    yield factory
    for b in made:
        b.close()


def drive(body, v, omega, cycles):
    body.drive(v, omega)
    poses = []
    for _ in range(cycles):
        body.world.step()
        poses.append(body.robot.pose())
    return poses


def nearest(body, other) -> float:
    """The signed distance between the robot's collision shapes and ``other`` (m; < 0: overlap)."""
    points = pb.getClosestPoints(body.robot.body, other, 1.0, physicsClientId=body.world.client)
    return min((p[8] for p in points), default=1.0)


def test_five_metres_straight_without_heading_drift(bodies):
    body = bodies(position=(-6.0, 0.3), yaw_deg=0.0)
    while body.robot.pose()[0] < -1.0:
        drive(body, 0.4, 0.0, 1)
        assert body.world.time_s < 30.0
    x, y, yaw = body.robot.pose()
    assert yaw == 0.0 and y == 0.3  # exactly: no drift at all
    dt, step = 0.02, 2.75 * 0.02  # the speed grows by max_accel * dt a physics step until it is 0.4
    lag = dt * sum(0.4 - k * step for k in range(1, 8))  # what the ramp's 7 steps below 0.4 lose
    assert x == pytest.approx(-6.0 + 0.4 * body.world.time_s - lag, abs=1e-9)


@pytest.mark.parametrize(
    "v, omega, yaw_deg", [(0.4, 0.3, 0.0), (0.3, -1.2, 75.0), (0.1, 2.0, -140.0), (0.0, 1.5, 10.0), (-0.2, 0.4, 180.0)]
)
def test_arcs_match_the_closed_form(bodies, v, omega, yaw_deg):
    body = bodies(position=(0.0, 0.0), yaw_deg=yaw_deg, body=INSTANT)
    theta0 = math.radians(yaw_deg)
    for k, (x, y, yaw) in enumerate(drive(body, v, omega, 30), start=1):
        t = k * 0.1
        if omega == 0.0:
            want = (v * t * math.cos(theta0), v * t * math.sin(theta0))
        else:
            want = (
                (v / omega) * (math.sin(theta0 + omega * t) - math.sin(theta0)),
                -(v / omega) * (math.cos(theta0 + omega * t) - math.cos(theta0)),
            )
        assert x == pytest.approx(want[0], abs=1e-9) and y == pytest.approx(want[1], abs=1e-9)
        assert math.remainder(yaw - theta0 - omega * t, math.tau) == pytest.approx(0.0, abs=1e-9)


@settings(max_examples=200, deadline=None)
@given(st.floats(-2, 2), st.floats(-10, 10), st.floats(-math.pi, math.pi), st.floats(1e-4, 0.5))
def test_one_arc_is_two_half_arcs(v, omega, theta, dt):
    whole = arc(0.0, 0.0, theta, v, omega, dt)
    half = arc(*arc(0.0, 0.0, theta, v, omega, dt / 2), v, omega, dt / 2)
    assert whole == pytest.approx(half, abs=1e-12)


@settings(max_examples=25, deadline=None)
@given(st.lists(st.tuples(st.floats(-1.5, 1.5), st.floats(-8, 8)), min_size=1, max_size=6))
def test_speed_and_acceleration_limits(commands):
    body = make(position=(0.0, 0.0))
    try:
        p = body.params.drive
        dt = body.world.clocks.physics_dt
        v0, w0 = body.robot.velocity()
        for v, omega in commands:
            body.drive(v, omega)
            for _ in range(5):
                body.world.step(1)
                v1, w1 = body.robot.velocity()
                # the faster tyre within max_speed, as the wheeled drive's motors
                tyre = max(abs(v1 - w1 * p.track / 2), abs(v1 + w1 * p.track / 2))
                assert tyre <= p.max_speed + 1e-9
                # the acceleration limits hold, unless the tyre limit (the motors) cut the ramp
                assert tyre >= p.max_speed - 1e-9 or (
                    abs(v1 - v0) <= p.max_accel * dt + 1e-12 and abs(w1 - w0) <= p.max_turn_accel * dt + 1e-12
                )
                v0, w0 = v1, w1
    finally:
        body.close()


def test_the_command_is_reached(bodies):
    body = bodies()
    drive(body, 0.3, -0.8, 10)
    assert body.robot.velocity() == (0.3, -0.8)


def test_a_stall_at_a_wall(bodies):
    body = bodies(position=(6.0, 0.0), yaw_deg=0.0)
    wall = body.world.walls[0]  # +x
    stalled = []
    for _ in range(40):
        drive(body, 0.4, 0.0, 1)
        stalled.append(body.stalled)
        assert nearest(body, wall) >= 0.0  # never an overlap
    assert any(stalled) and stalled[-1]
    x, y, yaw = body.robot.pose()
    assert (x, y, yaw) == drive(body, 0.4, 0.0, 3)[-1]  # pressed against it, the pose stays
    assert body.robot.velocity() == (0.0, 0.0)  # a refused move drops the velocity to zero (Stage)
    assert 0.0 <= nearest(body, wall) < 0.01  # it came to within a centimetre
    # a command away from the wall is taken at once
    drive(body, -0.2, 0.0, 3)
    assert not body.stalled and body.robot.pose()[0] < x


def test_a_stall_at_an_obstacles_corner(bodies):
    # a box turned 45 degrees, its corner in the robot's path half a body-width off its axis
    obstacle = {"position": [2.0, 0.45], "size": [0.6, 0.6], "yaw_deg": 45.0}
    body = bodies(position=(0.0, 0.0), yaw_deg=0.0, obstacles=[obstacle])
    block = body.world.obstacles[0]
    for _ in range(60):
        drive(body, 0.4, 0.0, 1)
        assert nearest(body, block) >= 0.0
    assert body.stalled and body.robot.pose()[0] < 2.0 and nearest(body, block) < 0.01
    # turning on the spot into the corner is refused as well, and away from it allowed
    yaw = body.robot.pose()[2]
    drive(body, 0.0, 1.0, 5)
    assert nearest(body, block) >= 0.0
    drive(body, 0.0, -1.0, 5)
    assert body.robot.pose()[2] < yaw


@pytest.mark.parametrize("thickness", [0.01, 0.05])
def test_no_tunnelling_at_the_top_speed(bodies, thickness):
    fast = BodyParams(drive=DriveParams(model="kinematic", max_speed=5.0, max_accel=100.0))
    wall = {"position": [0.0, 0.0], "size": [thickness, 4.0], "yaw_deg": 0.0}
    body = bodies(position=(-3.0, 0.0), yaw_deg=0.0, obstacles=[wall], body=fast)
    block = body.world.obstacles[0]
    for _ in range(30):  # 5 m/s, 10 cm a physics step: far more than the thin wall
        drive(body, 5.0, 0.0, 1)
        assert nearest(body, block) >= 0.0
    assert body.robot.pose()[0] < 0.0 and body.stalled


def test_the_same_commands_give_the_same_path():
    paths = []
    for _ in range(2):
        body = make(position=(1.0, -2.0), yaw_deg=30.0, obstacles=[{"position": [3.0, 0.0], "size": [1.0, 1.0]}])
        try:
            path = []
            for k in range(80):
                path += drive(body, 0.5, math.sin(k / 7.0), 1)
            paths.append(path)
        finally:
            body.close()
    assert paths[0] == paths[1]


def test_the_camera_and_the_rays_read_the_moved_links(bodies):
    body = bodies(position=(0.0, 0.0), yaw_deg=0.0)
    drive(body, 0.4, 0.7, 12)
    x, y, yaw = body.robot.pose()
    position, orientation = body.robot.camera_pose()
    c, s = math.cos(yaw), math.sin(yaw)
    assert position == pytest.approx((x + 0.17 * c, y + 0.17 * s, 0.0975 + 0.22), abs=1e-6)  # urdf camera_joint
    assert pb.getEulerFromQuaternion(orientation)[2] == pytest.approx(yaw, abs=1e-6)
    percept = body.perceive()
    assert body.pose == (x, y, yaw)  # the rays were cast from the drive's pose
    assert len(percept.ranges) == 16


def test_the_wheel_joints_turn_with_the_motion(bodies):
    body = bodies()
    body.robot.drawn = True  # as for the GUI
    drive(body, 0.39, 0.0, 10)  # 0.39 m/s after the ramp: the tyres roll
    left = pb.getJointState(body.robot.body, 0, physicsClientId=body.world.client)[0]
    right = pb.getJointState(body.robot.body, 1, physicsClientId=body.world.client)[0]
    distance = body.robot.pose()[0]
    assert left == pytest.approx(distance / 0.0975, rel=1e-9) and right == pytest.approx(left, rel=1e-9)


def test_a_trial_records_its_stalls():
    from scenarios.cycle.trial import TrialConfig, execute

    scenario = load_scenario(LAYOUTS / "kinematic" / "1E1Ep.yaml")
    run = execute(TrialConfig(scenario, seed=1, duration_s=60.0))
    arrays = run.recorder.arrays()
    assert arrays["stalled"].dtype == bool and len(arrays["stalled"]) == run.result.cycles
    assert run.result.stall_share == pytest.approx(arrays["stalled"].mean())
    assert "stalls" in run.result.trace["digests"]
    assert run.result.parameters["body"]["drive"]["model"] == "kinematic"
    wheeled = execute(TrialConfig(load_scenario(LAYOUTS / "1E1Ep.yaml"), seed=1, duration_s=5.0))
    assert "stalled" not in wheeled.recorder.arrays() and wheeled.result.stall_share is None
    assert "stalls" not in wheeled.result.trace["digests"] and "stall_share" not in wheeled.result.to_record()


def test_the_wheeled_drive_keeps_its_plain_data_and_fingerprints():
    shipped = load_scenario(LAYOUTS / "1E1Ep.yaml")
    drive_data = plain(shipped.body)["drive"]
    assert set(drive_data) == {
        "wheel_radius",
        "track",
        "max_wheel_torque",
        "max_speed",
        "tyre_friction",
        "castor_friction",
    }  # as before the kinematic drive existed
    # an inert kinematic value does not change a wheeled trial either
    inert = dataclasses.replace(shipped, body=BodyParams(drive=DriveParams(max_accel=1.0)))
    assert resolve(inert, None, "cbg", 1800.0).content() == resolve(shipped, None, "cbg", 1800.0).content()
    kinematic = load_scenario(LAYOUTS / "kinematic" / "1E1Ep.yaml")
    settings_k = resolve(kinematic, None, "cbg", 1800.0).content()
    assert settings_k["body"]["drive"]["model"] == "kinematic" and settings_k["body"]["drive"]["max_accel"] == 2.75
    assert {k: v for k, v in settings_k.items() if k != "body"} == {
        k: v for k, v in resolve(shipped, None, "cbg", 1800.0).content().items() if k != "body"
    }


def test_an_unknown_drive_model_is_refused():
    from robot.errors import ScenarioError

    with pytest.raises(ScenarioError, match=r"body\.drive\.model.*'dynamic', 'kinematic'"):
        scenario_from_dict({"resources": {"random": {"E": 1}}, "body": {"drive": {"model": "stage"}}}, source="x.yaml")


def test_kinematic_robot_in_the_drive_class(bodies):
    assert isinstance(bodies().robot, KinematicDrive)


def test_the_choice_test_answers_the_same_in_both_mirror_images_with_both_drives():
    import json
    import subprocess
    import sys

    answers = {}
    for arena in ("choice", str(LAYOUTS / "kinematic" / "choice.yaml")):
        out = subprocess.run(
            [sys.executable, "-m", "scenarios.choice_test", "--scenario", arena, "--E", "0.4", "--Ep", "0.7", "--json"],
            capture_output=True,
            text=True,
            check=True,
        ).stdout
        cell = json.loads(out)
        assert cell["same_in_mirror"] and cell["chosen"] == cell["mirror"]["chosen"] != "none"
        answers[arena] = cell["chosen"]
    assert len(set(answers.values())) == 1  # and the two bodies choose alike here


def test_the_survival_command_takes_the_drive_model():
    import json
    import subprocess
    import sys

    run = subprocess.run(
        [
            sys.executable,
            "-m",
            "scenarios.survival",
            "--scenario",
            "4E1Ep",
            "--body",
            "kinematic",
            "--duration",
            "5",
            "--json",
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    record = json.loads(run.stdout)
    assert record["parameters"]["body"]["drive"]["model"] == "kinematic" and "stall_share" in record
    bad = subprocess.run(
        [sys.executable, "-m", "scenarios.survival", "--scenario", "4E1Ep", "--body", "wheeled"],
        capture_output=True,
        text=True,
    )
    lines = bad.stderr.splitlines()
    assert bad.returncode == 2 and len(lines) == 1 and "--body" in lines[0] and "'kinematic'" in lines[0]


def test_the_acceleration_defaults_are_the_wheeled_bodys_response(body_factory):  # conftest's: wheeled
    """max_accel and max_turn_accel are "measured": what the wheeled robot does in its first
    physics step from rest (traction-limited), within 15 %."""
    p = DriveParams()
    for v, omega, want_v, want_w in ((0.4, 0.0, p.max_accel * 0.02, 0.0), (0.0, 1.2, 0.0, p.max_turn_accel * 0.02)):
        body = body_factory(position=(0.0, 0.0), yaw_deg=0.0)
        body.world.step(50)  # settled on its wheels
        body.robot.set_velocity(v, omega)
        body.world.step(1)
        got_v, got_w = body.robot.velocity()
        assert got_v == pytest.approx(want_v, rel=0.15, abs=0.01) and got_w == pytest.approx(want_w, rel=0.15, abs=0.02)


def test_an_imposed_drive_reaches_every_trial_map_and_exposure():
    from scenarios.analysis.choice_maps import choice_key
    from scenarios.procedures import choice, choice_grid, exposure
    from scenarios.procedures.sweep import run_one
    from scenarios.procedures.sweep_plan import TrialKey, make_plan

    plain_plan = make_plan(["1E1Ep"], [3], duration=2.0)
    plan = make_plan(["1E1Ep"], [3], duration=2.0, drive="kinematic")
    assert plan.settings["drive"] == "kinematic" and "drive" not in plain_plan.settings
    assert set(plan.fingerprints).isdisjoint(plain_plan.fingerprints)
    assert make_plan(["1E1Ep"], [3], duration=2.0, drive="dynamic").fingerprints == plain_plan.fingerprints
    key = plan.keys[0]
    record = run_one(key)
    assert record["parameters"]["body"]["drive"]["model"] == "kinematic" and "stall_share" in record
    assert TrialKey.of(record) == key  # what scenarios.verify reruns
    assert choice_key(plan.settings) != choice_key(plain_plan.settings)
    assert exposure.fingerprint("1E1Ep", 6, drive="kinematic") != exposure.fingerprint("1E1Ep", 6)
    rho = exposure.rho_for("rho0")
    assert choice_grid.grid_fingerprint(rho, 0.1, 0, "cbg", 60.0, drive="kinematic") != choice_grid.grid_fingerprint(
        rho, 0.1, 0, "cbg", 60.0
    )
    cell = choice.CellSetting(0.4, 0.7, rho, time_limit=1.0, drive="kinematic")
    assert choice.cell_config(cell).settings.body.drive.model == "kinematic" and cell.describe()["drive"] == "kinematic"
    assert "drive" not in choice.CellSetting(0.4, 0.7, rho).describe()


def test_a_bad_body_flag_is_refused_in_every_command():
    import subprocess
    import sys

    for module, extra in (("experiment", ["--out", "/tmp/never-made"]), ("choice_test", ["--E", "0.4", "--Ep", "0.7"])):
        bad = subprocess.run(
            [sys.executable, "-m", f"scenarios.{module}", *extra, "--body", "stage"], capture_output=True, text=True
        )
        lines = bad.stderr.splitlines()
        assert bad.returncode == 2 and len(lines) == 1 and "--body" in lines[0], (module, bad.stderr)


@settings(max_examples=100, deadline=None)
@given(st.floats(-1.2, 1.2), st.floats(-7, 7), st.floats(-1.2, 1.2), st.floats(-7, 7), st.floats(-math.pi, math.pi))
def test_the_written_out_loop_is_the_ramp_and_the_arc(v0, w0, gv, gw, yaw):
    """`KinematicDrive._free_poses` gives the same bits as the module docstring's steps, each
    written plainly here: the ramp (`max` / `min`), `drive.wheel_speeds`, then `arc`."""
    from robot.drive import wheel_speeds

    def _ramp(v, w, goal, dv, dw, p):
        v, w = v + max(-dv, min(dv, goal[0] - v)), w + max(-dw, min(dw, goal[1] - w))
        left, right = wheel_speeds(v, w, p)
        return 0.5 * (left + right), (right - left) / p.track

    robot = object.__new__(KinematicDrive)  # the arithmetic only: no Bullet body needed
    robot.params = p = DriveParams(model="kinematic")
    robot.x, robot.y, robot.yaw, robot.v, robot.omega, robot._goal = 1.0, -2.0, yaw, v0, w0, (gv, gw)
    dt = 0.02
    dv, dw = p.max_accel * dt, p.max_turn_accel * dt
    x, y, th, v, w, want = 1.0, -2.0, yaw, v0, w0, []
    for _ in range(5):
        v, w = _ramp(v, w, (gv, gw), dv, dw, p)
        x, y, th = arc(x, y, th, v, w, dt)
        th = math.remainder(th, math.tau)
        want.append((x, y, th, v, w))
    assert robot._free_poses(5, dt, dv, dw) == want


@pytest.mark.parametrize("layout", ["kinematic/4E1Ep.yaml", "4E1Ep.yaml"])
def test_reusing_a_still_robots_senses_changes_no_recording(layout):
    """Senses.still_reuse: when the robot has not moved, the last views and ranges are reused;
    a trial records the same bits with it off. It fires for the kinematic robot (it stands
    still while it sleeps and reloads), never here for the wheeled one (Bullet keeps it jittering)."""
    from scenarios.cycle.loop import Trial
    from scenarios.cycle.trial import TrialConfig, build

    recordings, reused = {}, {}
    for reuse in (True, False):
        parts = build(TrialConfig(load_scenario(LAYOUTS / layout), seed=1, adaptive=True, duration_s=200.0))
        with parts.body as body:
            body.senses.still_reuse = reuse
            Trial(body, parts.agent, parts.recorder, parts.stops).run()
            recordings[reuse], reused[reuse] = parts.recorder.arrays(), body.senses.still_reused
    assert reused[False] == 0 and (reused[True] > 100 if "kinematic" in layout else reused[True] == 0)
    for key, array in recordings[True].items():
        assert np.array_equal(array, recordings[False][key], equal_nan=True), key
