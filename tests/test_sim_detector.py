"""The people sim_bot draws look like people to the real COCO detector of detectnet (NanoDet, the
model the workshop ships), at the distances the scenarios use, and the arm gesture widens the
detected box as the follow-me activation expects."""
import math

import pytest

from detectnet.detector import Detector
from sim_bot.kinematics import make_model
from sim_bot.renderer import Renderer
from sim_bot.sim import Simulation
from sim_bot.world import load_world

PERSON_ID = 1


@pytest.fixture(scope="module")
def detector():
    return Detector.create("nanodet", threads=2)


def _best_person(detector, img):
    people = [d for d in detector.detect(img, threshold=0.3) if d.class_id == PERSON_ID]
    return max(people, key=lambda d: d.score) if people else None


def _view(world_name, distance_m, lateral_m=0.0, width_scale=1.0):
    """Frame of the world's first target seen from distance_m straight in front of it."""
    world = load_world(world_name)
    target = world.targets[0]
    pose = (target.x0 - distance_m, target.y0 - lateral_m, 0.0)
    return Renderer(world).render(pose, [(target, target.x0, target.y0, width_scale)])


@pytest.mark.parametrize("world_name, distance_m, lateral_m", [
    ("room_person", 2.7, 0.6),          # the start pose of room_person
    ("room_person", 1.6, 0.0),
    ("room_person", 3.5, 0.0),
    ("face_close", 0.7, 0.0),           # the start pose of face_close
    ("room_obstacles_walk", 2.6, 0.0),  # the start pose of room_obstacles_walk
    ("line_track_person", 1.2, 0.0),
])
def test_the_real_detector_finds_the_person(detector, world_name, distance_m, lateral_m):
    person = _best_person(detector, _view(world_name, distance_m, lateral_m))
    assert person is not None, "%s at %.1f m: no person" % (world_name, distance_m)
    assert person.score > 0.5
    # The box is where the billboard is: its centre inside the billboard's image span.
    world = load_world(world_name)
    target = world.targets[0]
    r = Renderer(world)
    pose = (target.x0 - distance_m, target.y0 - lateral_m, 0.0)
    pix, _ = r.camera.project(pose, r.billboard_quad(pose, target, target.x0, target.y0))
    assert pix[:, 0].min() - 5 <= person.center_x_px <= pix[:, 0].max() + 5


def test_no_person_is_found_in_the_empty_room(detector):
    world = load_world("empty_room")
    img = Renderer(world).render(world.start_pose)
    assert _best_person(detector, img) is None


def test_the_arm_gesture_widens_the_detected_box(detector):
    rest = _best_person(detector, _view("room_obstacles_walk", 2.6))
    wide = _best_person(detector, _view("room_obstacles_walk", 2.6, width_scale=1.6))
    assert rest is not None and wide is not None
    assert wide.width_px / rest.width_px > 1.3
    assert abs(wide.height_px / rest.height_px - 1.0) < 0.15


def test_the_gesture_service_state_drives_the_billboard_width():
    world = load_world("room_obstacles_walk")
    sim = Simulation(world, make_model("mecanum"))
    assert sim.gesture() == "person"
    scales = []
    for _ in range(400):
        sim.step(0.01)
        scales.append(sim.gesture_width_scale("person"))
    assert max(scales) == pytest.approx(1.6, abs=0.01) and scales[-1] == 1.0
    assert math.isclose(min(scales[:50]), 1.0, abs_tol=0.01)
