"""Camera + blob vision, and the ring of rays, against known placements."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robot.vision import BlobDetector

CAMERA_X = 0.17  # camera ahead of the axle (urdf/pioneer.urdf)
DEG = math.pi / 180


def test_resource_straight_ahead_is_seen_at_bearing_zero(body_factory):
    body = body_factory(resources=[("E", (3.0, 0.0))])
    p = body.perceive()
    assert p.view("E").seen and not p.view("Ep").seen
    assert abs(p.view("E").bearing) < 1.0 * DEG  # within about a column (0.75 degree)
    expected_width = 2 * math.atan(0.25 / (3.0 - 0.25 - CAMERA_X))
    assert p.view("E").width == pytest.approx(expected_width, abs=1.6 * DEG)
    assert not p.view("E").on and p.view("E").count == 1


def test_resource_behind_is_not_seen(body_factory):
    body = body_factory(resources=[("E", (-3.0, 0.0)), ("Ep", (-2.0, 2.0))])
    p = body.perceive()
    assert not p.view("E").seen and not p.view("Ep").seen and p.view("E").count == 0 and p.view("Ep").count == 0


def test_bearings_are_positive_to_the_left(body_factory):
    body = body_factory(resources=[("Ep", (3.0, 1.0)), ("E", (3.0, -1.0))])
    p = body.perceive()
    expected = math.atan2(1.0, 3.0 - CAMERA_X)
    assert p.view("Ep").bearing == pytest.approx(expected, abs=1.5 * DEG)
    assert p.view("E").bearing == pytest.approx(-expected, abs=1.5 * DEG)


def test_resources_outside_the_60_degree_field_are_not_seen(body_factory):
    body = body_factory(resources=[("E", (2.0, 2.0))])  # at 45 degrees to the left
    assert not body.perceive().view("E").seen


@pytest.mark.parametrize("gap, on", [(0.45, True), (0.55, True), (0.70, False), (1.0, False)])
def test_on_resource_at_45_degrees_of_width(body_factory, gap, on):
    # gap: distance from the camera to the resource's near face; width = 2 atan(0.25 / gap)
    width_deg = math.degrees(2 * math.atan(0.25 / gap))
    body = body_factory(resources=[("Ep", (CAMERA_X + gap + 0.25, 0.0))])
    p = body.perceive()
    assert p.view("Ep").seen
    assert p.view("Ep").on is on, f"width {width_deg:.1f} deg"
    assert math.degrees(p.view("Ep").width) == pytest.approx(width_deg, abs=2.0)


def test_two_resources_of_one_colour_are_two_blobs(body_factory):
    body = body_factory(resources=[("E", (4.0, 1.0)), ("E", (4.0, -1.0))])
    p = body.perceive()
    assert p.view("E").count == 2 and p.view("Ep").count == 0


def test_wall_at_two_metres_reads_two_metres(body_factory):
    # the arena's east wall face is at x = 7.5; the robot stands 2 m from it
    body = body_factory(position=(5.5, 0.0), yaw_deg=-11.25)  # ray 0 points straight at the wall
    p = body.perceive()
    assert p.ranges[0] == pytest.approx(2.0, abs=0.05)
    # SFL and SFR: the nearest rays within 45 degrees on each side of the heading
    assert p.sfl == pytest.approx(2.0, abs=0.05)
    assert p.sfr == pytest.approx(2.0 / math.cos(22.5 * DEG), abs=0.05)
    # the rear rays see nothing within 5 m
    assert p.ranges[7] == p.ranges[8] == p.max_range == 5.0


def test_rays_pass_through_resources_but_not_obstacles(body_factory):
    body = body_factory(
        position=(0.0, 0.0),
        yaw_deg=-11.25,
        resources=[("E", (1.5, -0.3))],
        obstacles=[{"position": [0.0, 2.5], "size": [1.0, 1.0]}],
    )
    p = body.perceive()
    assert p.ranges[0] == 5.0  # through the resource straight ahead
    up = 4  # ray 4 points at 90 degrees from the heading (-11.25 + 101.25 = 90)
    assert p.ranges[up] == pytest.approx(2.0, abs=0.05)  # obstacle face at y = 2.0


def test_wheels_pass_through_resources(body_factory):
    body = body_factory(resources=[("E", (1.0, 0.0))])
    body.robot.set_velocity(0.4, 0.0)
    body.world.step(round(6.0 / body.world.clocks.physics_dt))
    assert body.robot.pose()[0] > 2.0  # drove straight through the visual-only box


def test_several_worlds_live_in_one_process(body_factory):
    a = body_factory(resources=[("E", (3.0, 0.0))])
    b = body_factory(resources=[("Ep", (3.0, 0.0))], position=(1.0, 1.0))
    assert a.world.client != b.world.client
    a.robot.set_velocity(0.4, 0.0)
    a.world.step(25)
    assert b.robot.pose()[:2] == pytest.approx((1.0, 1.0), abs=0.01)
    assert a.perceive().view("E").seen and not a.perceive().view("Ep").seen
    assert b.perceive().view("Ep").seen and not b.perceive().view("E").seen


# --- vision alone, on synthetic images (no PyBullet) --------------------------------------


def _image(width=80, height=16, background=(255, 255, 255)):
    return np.full((height, width, 3), background, dtype=np.uint8)


@pytest.mark.parametrize(
    "rgb, colour",
    [((191, 0, 0), "E"), ((185, 0, 0), "E"), ((150, 10, 20), "E"), ((0, 0, 191), "Ep"), ((20, 20, 153), "Ep")],
)
def test_vision_keys_on_hue_and_saturation(rgb, colour):
    img = _image()
    img[:, 30:50] = rgb
    views = BlobDetector(80).detect(img)
    assert views[colour].seen
    other = "Ep" if colour == "E" else "E"
    assert not views[other].seen
    blob = views[colour].widest
    assert blob.bearing == pytest.approx(0.0, abs=1e-9)  # columns 30..49 are centred


@pytest.mark.parametrize("rgb", [(128, 128, 128), (255, 255, 255), (60, 0, 0), (0, 0, 60), (0, 200, 0)])
def test_vision_ignores_grey_dark_and_other_hues(rgb):
    img = _image(background=rgb)
    views = BlobDetector(80).detect(img)
    assert not views["E"].seen and not views["Ep"].seen


def test_blob_width_uses_the_pinhole_model():
    img = _image()
    img[:, 0:80] = (191, 0, 0)  # the whole image: the full 60 degree field of view
    blob = BlobDetector(80).detect(img)["E"].widest
    assert math.degrees(blob.width) == pytest.approx(60.0, abs=1e-9)
    img = _image()
    img[:, 60:80] = (191, 0, 0)  # the right quarter
    blob = BlobDetector(80).detect(img)["E"].widest
    assert blob.bearing < 0  # right is negative
    edge = math.degrees(math.atan(20 / 40 * math.tan(math.radians(30))))
    assert math.degrees(blob.width) == pytest.approx(30.0 - edge, abs=1e-9)


def _runs_with_numpy(detector, rgb):
    """The blob vision as written before its list loop: NumPy's diff finds the runs of columns."""
    import cv2

    from robot.vision import Blob, ColourView

    views = {}
    for name, mask in detector.masks(rgb).items():
        blobs = []
        if cv2.countNonZero(mask):
            column_pixels = cv2.reduce(mask, 0, cv2.REDUCE_SUM, dtype=cv2.CV_32S)[0] // 255
            present = np.concatenate(([0], (column_pixels > 0).view(np.int8), [0]))
            edges = np.flatnonzero(np.diff(present))
            for x0, x1 in zip(edges[::2], edges[1::2]):
                area = int(column_pixels[x0:x1].sum())
                if area >= detector.params.min_blob_px:
                    left, right = detector._edge_angle[x0], detector._edge_angle[x1]
                    blobs.append(Blob(bearing=0.5 * (left + right), width=left - right, pixels=area))
        views[name] = ColourView(tuple(blobs), any(b.width >= detector._on_width for b in blobs))
    return views


@settings(max_examples=200, deadline=None)
@given(
    st.lists(
        st.tuples(
            st.integers(0, 79),
            st.integers(1, 12),
            st.integers(0, 15),
            st.sampled_from([(185, 0, 0), (0, 0, 185), (200, 30, 20), (120, 120, 120), (30, 40, 190)]),
        ),
        max_size=6,
    ),
    st.integers(1, 4),
)
def test_the_blob_runs_are_those_numpy_finds(stripes, min_px):
    from robot.body_params import VisionParams

    rgb = np.full((16, 80, 3), 255, np.uint8)
    for x, w, row, colour in stripes:
        rgb[row:, x : x + w] = colour
    detector = BlobDetector(80, VisionParams(min_blob_px=min_px))
    assert detector.detect(rgb) == _runs_with_numpy(detector, rgb)
