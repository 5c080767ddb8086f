"""The frustum skip of the render and the vision (robot/frustum.py, robot/senses.py): a
skipped cycle gives exactly what a render and the blob vision would have given."""

from __future__ import annotations

import math

import numpy as np
import pybullet as pb
import pytest

from robot.body import Body, BodyParams
from robot.camera import CameraParams
from robot.frustum import MARGIN_DEG, MARGIN_M, ViewFrustum, resource_boxes
from robot.scenario_files import load_scenario
from robot.scenario_schema import scenario_from_dict
from robot.senses import Senses
from robot.vision import BlobDetector
from scenarios import LAYOUTS
from scenarios.cycle.trial import TrialConfig, run_trial
from scenarios.store.recorder import load_recording


def random_world(rng: np.random.Generator) -> tuple[Body, list[tuple[float, float]]]:
    """1 to 7 resources of both colours, 3 obstacles, walls drawn for the camera."""
    n = int(rng.integers(1, 8))
    placed: list[tuple[float, float]] = []
    while len(placed) < n:
        p = tuple(float(v) for v in rng.uniform(-6.0, 6.0, 2))
        if all(math.dist(p, q) > 0.6 for q in placed):
            placed.append(p)
    obstacles = []
    while len(obstacles) < 3:
        o = tuple(float(v) for v in rng.uniform(-6.0, 6.0, 2))
        if all(math.dist(o, q) > 1.5 for q in placed):
            obstacles.append(
                {
                    "position": list(o),
                    "size": [1.2, 0.3],
                    "height": float(rng.uniform(0.3, 1.0)),
                    "yaw_deg": float(rng.uniform(0.0, 180.0)),
                }
            )
    data = {
        "name": "frustum",
        "arena": {"size": 15.0},
        "obstacles": obstacles,
        "resources": {"placed": [{"type": ("E", "Ep")[i % 2], "position": list(p)} for i, p in enumerate(placed)]},
        "robot": {"position": [7.0, 7.0], "yaw_deg": 0.0},
    }
    scenario = scenario_from_dict(data, source="frustum.yaml")
    return Body(scenario, scenario.layout(np.random.default_rng(0)), BodyParams(render_walls=True)), placed


def random_pose(rng: np.random.Generator, around: list[tuple[float, float]]):
    """A camera pose within 4 m of a resource (so boxes often straddle the frustum's
    planes), 0.2 to 0.7 m high, tilted a few degrees, any heading."""
    cx, cy = around[int(rng.integers(len(around)))]
    d, a = rng.uniform(0.0, 4.0), rng.uniform(-math.pi, math.pi)
    position = (cx + d * math.cos(a), cy + d * math.sin(a), float(rng.uniform(0.2, 0.7)))
    q = pb.getQuaternionFromEuler((rng.normal(0.0, 0.1), rng.normal(0.0, 0.1), rng.uniform(-math.pi, math.pi)))
    return position, q


def violations(frustum: ViewFrustum | None, margin_m: float, seed: int, worlds: int, poses: int) -> dict[str, int]:
    """Counts over random worlds and poses: skips, skips whose real render + vision was not
    the empty result (must be 0), and renders with something seen."""
    rng = np.random.default_rng(seed)
    out = {"skipped": 0, "wrong": 0, "seen": 0, "drawn_while_skipped": 0}
    for _ in range(worlds):
        body, placed = random_world(rng)
        with body:
            senses = body.senses
            f = frustum or senses.frustum
            spec = body.scenario.resources
            boxes = resource_boxes([r.position for r in body.layout.resources], spec.size, spec.height, margin_m)
            for _ in range(poses):
                position, q = random_pose(rng, placed)
                image = senses.camera.render(position, q)
                views = senses.detector.detect(image)
                out["seen"] += any(v.seen for v in views.values())
                if not f.may_see(position, q, boxes):
                    out["skipped"] += 1
                    out["wrong"] += views != senses.detector.empty()
                    # walls and obstacles were in view: the image is not just the background
                    out["drawn_while_skipped"] += bool((image != image[0, 0]).any())
    return out


def test_a_skip_is_only_ever_where_a_render_and_the_vision_find_nothing():
    """The proof of exactness: 6 random worlds (resources, obstacles, visible walls) x 400
    poses near the resources, tilted; every skip is checked against a real render."""
    counts = violations(None, MARGIN_M, seed=10, worlds=6, poses=400)
    assert counts["wrong"] == 0, counts
    assert counts["skipped"] > 600 and counts["seen"] > 600, counts  # both cases were exercised
    assert counts["drawn_while_skipped"] > 300, counts  # grey and brown were rendered and not detected


def test_the_proof_catches_a_frustum_narrower_than_the_camera():
    # the same loop with the planes pulled 1 degree inwards and no box margin finds skips
    # where a resource was in fact drawn: the poses do probe the frustum's edges
    narrow = ViewFrustum(CameraParams(), margin_m=0.0, margin_deg=-1.0)
    assert violations(narrow, 0.0, seed=10, worlds=3, poses=400)["wrong"] > 0


def test_planes_follow_the_camera_frame_of_pybullet():
    rng = np.random.default_rng(3)
    f = ViewFrustum(CameraParams(), margin_m=0.0, margin_deg=0.0)
    half_h = math.radians(30.0)
    for _ in range(200):
        q = pb.getQuaternionFromEuler(tuple(rng.uniform(-math.pi, math.pi, 3)))
        p = tuple(rng.uniform(-5.0, 5.0, 3))
        rot = np.array(pb.getMatrixFromQuaternion(q)).reshape(3, 3)
        fwd, left, up = rot[:, 0], rot[:, 1], rot[:, 2]
        left_plane, right_plane, near, far, top, bottom = f.planes(p, q)

        def side(plane, point):
            return np.dot(plane[:3], point) + plane[3]

        ahead = np.array(p) + 2.0 * fwd
        for plane in (left_plane, right_plane, near, far, top, bottom):
            assert side(plane, ahead) < 0.0  # on the optical axis: inside every plane
        edge = np.array(p) + 2.0 * (fwd + math.tan(half_h) * 1.01 * left)  # just past the left edge
        assert side(left_plane, edge) > 0.0 and side(right_plane, edge) < 0.0
        assert side(near, np.array(p) + 0.01 * fwd) > 0.0 and side(far, np.array(p) + 31.0 * fwd) > 0.0
        assert side(top, np.array(p) + 2.0 * (fwd + 0.2 * up)) > 0.0  # vertical half-fov is 6.6 degrees
        assert side(bottom, np.array(p) + 2.0 * (fwd - 0.2 * up)) > 0.0


def test_boxes_behind_beside_and_beyond_the_far_plane_are_outside():
    f = ViewFrustum(CameraParams())
    boxes = resource_boxes([(-2.0, 0.0), (0.0, 1.5), (0.0, -1.5), (40.0, 0.0), (5.0, 0.0)], 0.5, 0.5)
    level = (0.0, 0.0, 0.0, 1.0)
    assert f.outside((0.0, 0.0, 0.32), level, boxes) == [True, True, True, True, False]
    assert not f.may_see((0.0, 0.0, 0.32), level, resource_boxes([(0.0, 1.5), (40.0, 0.0)], 0.5, 0.5))
    assert not f.may_see((0.0, 0.0, 0.32), level, resource_boxes([], 0.5, 0.5))  # nothing to see
    # a box straddling the camera's plane beside it is still outside the left plane
    assert f.outside((0.0, 0.0, 0.32), level, resource_boxes([(0.0, 0.9)], 0.5, 0.5)) == [True]


def test_a_field_of_view_of_almost_180_degrees_is_refused():
    with pytest.raises(ValueError, match="below 90 degrees"):
        ViewFrustum(CameraParams(hfov_deg=170.0), margin_deg=MARGIN_DEG + 10.0)


@pytest.mark.parametrize("colour", [(255, 255, 255), (153, 153, 153), (0, 0, 0), (115, 102, 89)])
def test_the_empty_views_are_what_the_detector_says_of_an_image_without_colour(colour):
    detector = BlobDetector(CameraParams())
    image = np.zeros((16, 80, 3), np.uint8) + np.array(colour, np.uint8)
    assert detector.detect(image) == detector.empty()
    assert list(detector.empty()) == list(detector.bands)


def test_a_skipped_perceive_gives_the_same_percept_and_renders_on_demand(body_factory):
    # E behind, Ep to the left at 90 degrees: nothing in view
    body = body_factory(resources=[("E", (-3.0, 0.0)), ("Ep", (0.0, 3.0))])
    senses = body.senses
    skipped = senses.perceive(body.metabolism)
    assert senses.renders_skipped == 1 and senses._image is None
    image = senses.last_image  # rendered now, from the perceive's camera pose
    assert image is not None and senses.last_image is image
    assert np.array_equal(image, senses.camera.render(*body.robot.camera_pose()))
    senses.frustum_skip = False
    rendered = senses.perceive(body.metabolism)
    assert senses.renders_skipped == 1
    assert rendered == skipped and senses.last_views == senses.detector.empty()


def test_the_skip_can_be_turned_off_per_instance_or_for_all(body_factory, monkeypatch):
    body = body_factory(resources=[("E", (-3.0, 0.0))])
    assert Senses.frustum_skip and body.senses.frustum_skip
    off = Senses(body.world, body.senses.params, frustum_skip=False)
    off.perceive(body.metabolism)
    assert off.renders_skipped == 0 and off._image is not None
    monkeypatch.setattr(Senses, "frustum_skip", False)
    assert not body_factory(resources=[("E", (-3.0, 0.0))]).senses.frustum_skip


PERCEIVE = Senses.perceive


def _trial(tmp_path, name: str, skip: bool, monkeypatch, frames: bool = False):
    monkeypatch.setattr(Senses, "frustum_skip", skip)
    calls = []

    def counting(self, metabolism):
        percept = PERCEIVE(self, metabolism)
        calls.append(self.renders_skipped)
        return percept

    monkeypatch.setattr(Senses, "perceive", counting)
    record = tmp_path / f"{name}.npz"
    cfg = TrialConfig(
        load_scenario(LAYOUTS / "1E1Ep.yaml"),
        seed=3,
        adaptive=True,
        duration_s=60.0,
        record=record,
        frames=tmp_path / name if frames else None,
        frame_every=25,
    )
    result = run_trial(cfg).to_record()
    return result, load_recording(record), calls


def test_a_trial_records_the_same_with_the_skip_on_and_off(tmp_path, monkeypatch):
    on, rec_on, skips_on = _trial(tmp_path, "on", True, monkeypatch, frames=True)
    off, rec_off, skips_off = _trial(tmp_path, "off", False, monkeypatch, frames=True)
    assert skips_off[-1] == 0 and skips_on[-1] > 0.1 * on["cycles"]
    skipped_cycles = np.flatnonzero(np.diff([0, *skips_on]))
    assert any(c % 25 == 0 for c in skipped_cycles)  # some dumped frames were skipped renders
    drop = ("wall_time_s", "wall_rtf")
    assert {k: v for k, v in on.items() if k not in drop} == {k: v for k, v in off.items() if k not in drop}
    assert set(rec_on) == set(rec_off)
    for key, value in rec_on.items():
        if isinstance(value, np.ndarray):
            assert np.array_equal(value, rec_off[key], equal_nan=value.dtype.kind == "f"), key
    # frame dumps still render: the camera frames are the same files, skipped or not
    frames_on = sorted(p.name for p in (tmp_path / "on").iterdir())
    assert frames_on == sorted(p.name for p in (tmp_path / "off").iterdir()) and len(frames_on) > 4
    for name in frames_on:
        assert (tmp_path / "on" / name).read_bytes() == (tmp_path / "off" / name).read_bytes(), name


@pytest.mark.parametrize("model", ["dynamic", "kinematic"])
def test_the_robot_kept_out_of_the_render_changes_no_image(model):
    """The robot's own links are left out of the offscreen render (robot.frustum.body_out_of_view):
    along a real trial's path, with the robot tilted by the physics, every image is the same as
    with the links drawn."""
    from robot.body_params import DriveParams

    scenario = load_scenario(LAYOUTS / "4E1Ep.yaml")
    params = BodyParams(drive=DriveParams(model=model), render_walls=True)
    hidden = Body(scenario, scenario.layout(np.random.default_rng(3)), params)
    drawn = Body(scenario, scenario.layout(np.random.default_rng(3)), params)
    try:
        assert hidden.senses.robot_hidden
        c = drawn.world.client
        for link in range(-1, pb.getNumJoints(drawn.robot.body, physicsClientId=c)):  # drawn again, opaque
            pb.changeVisualShape(drawn.robot.body, link, rgbaColor=(0.2, 0.2, 0.2, 1.0), physicsClientId=c)
        rng = np.random.default_rng(5)
        for k in range(150):
            if k % 10 == 0:
                v, w = float(rng.uniform(0.0, 0.8)), float(rng.uniform(-2.0, 2.0))
                for body in (hidden, drawn):
                    body.drive(v, w)
            for body in (hidden, drawn):
                body.world.step()
            pose = hidden.robot.camera_pose()
            assert pose == drawn.robot.camera_pose()
            assert np.array_equal(hidden.senses.camera.render(*pose), drawn.senses.camera.render(*pose))
        # a camera 1.5 m ahead looking back at the robot sees the difference: the check above can fail
        back = pb.getQuaternionFromEuler((0.0, 0.0, hidden.robot.pose()[2] + math.pi))
        x, y, yaw = drawn.robot.pose()
        eye = (x + 1.5 * math.cos(yaw), y + 1.5 * math.sin(yaw), 0.3)
        assert not np.array_equal(hidden.senses.camera.render(eye, back), drawn.senses.camera.render(eye, back))
    finally:
        hidden.close()
        drawn.close()


def test_a_camera_that_sees_its_robot_keeps_it_drawn():
    """A camera whose field reaches down over its own body (a tall image, a wide field) keeps the robot."""
    scenario = load_scenario(LAYOUTS / "4E1Ep.yaml")
    wide = BodyParams.from_mapping({"senses": {"camera": {"width": 40, "height": 80, "hfov_deg": 60}}})
    body = Body(scenario, scenario.layout(np.random.default_rng(0)), wide)
    try:
        assert not body.senses.robot_hidden and body.robot.drawn
    finally:
        body.close()


def test_a_still_of_another_shape_draws_the_robot_where_it_can_see_it():
    """Senses.still: a tall still (a field reaching down over the body) shows the robot, as an
    unhidden world's render does; a still of the sensor's shape equals the hidden render. (The
    body reaches only 1 cm ahead of the camera: a near plane of 1 mm lets a camera see it.)"""
    scenario = load_scenario(LAYOUTS / "4E1Ep.yaml")
    near = BodyParams.from_mapping({"senses": {"camera": {"near": 0.001}}})
    body = Body(scenario, scenario.layout(np.random.default_rng(1)), near)
    try:
        assert body.senses.robot_hidden
        pose = body.robot.camera_pose()
        tall = body.senses.still(*pose, width=40, height=400)
        body.world.show_robot()
        assert np.array_equal(tall, body.senses.camera.render(*pose, width=40, height=400))
        drawn_wide = body.senses.camera.render(*pose, width=640, height=128)
        body.world.hide_robot()
        assert not np.array_equal(tall, body.senses.camera.render(*pose, width=40, height=400))  # it shows the robot
        assert np.array_equal(body.senses.still(*pose, width=640, height=128), drawn_wide)
        assert not body.robot.drawn
    finally:
        body.close()
