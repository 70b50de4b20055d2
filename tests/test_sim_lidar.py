"""sim_bot LiDAR: ranges to known walls, boxes and people are exact (1 cm), the angle convention
is the documented one (0 or 180 degrees = straight ahead), and out-of-range readings are inf."""
import math

import numpy as np
import pytest

from sim_bot.lidar import Lidar2D
from sim_bot.world import World, load_world


def _reading(lidar, ranges, scan_angle_deg):
    i = int(round((math.radians(scan_angle_deg) - lidar.angle_min_rad) / lidar.angle_increment_rad))
    return float(ranges[i % lidar.num_readings])


def test_scan_has_360_one_degree_readings_over_the_full_circle():
    lidar = Lidar2D()
    assert lidar.num_readings == 360
    assert lidar.angle_increment_rad == pytest.approx(math.radians(1.0))
    assert lidar.angle_min_rad == pytest.approx(-math.pi)
    assert lidar.angle_max_rad == pytest.approx(math.pi - math.radians(1.0))
    ranges = lidar.scan(load_world("empty_room"), (0.0, 0.0, 0.0))
    assert ranges.shape == (360,) and np.all(np.isfinite(ranges))


def test_ranges_to_the_walls_of_a_known_room_are_exact_to_one_centimetre():
    room = load_world("empty_room")            # walls at x = +-2.5, y = +-2.0
    lidar = Lidar2D()
    pose = (0.5, -0.3, 0.0)
    ranges = lidar.scan(room, pose)
    assert _reading(lidar, ranges, 0) == pytest.approx(2.0, abs=0.01)       # ahead: x = 2.5
    assert _reading(lidar, ranges, 90) == pytest.approx(2.3, abs=0.01)      # left: y = 2.0
    assert _reading(lidar, ranges, -90) == pytest.approx(1.7, abs=0.01)     # right: y = -2.0
    assert _reading(lidar, ranges, -180) == pytest.approx(3.0, abs=0.01)    # behind: x = -2.5
    assert _reading(lidar, ranges, 30) == pytest.approx(2.0 / math.cos(math.radians(30)), abs=0.01)
    # Every reading: the exact distance to the nearest wall along its ray.
    for i, a in enumerate(lidar.scan_angles_rad):
        c, s = math.cos(a), math.sin(a)
        t = min([d for d in ((2.5 - 0.5) / c if c > 1e-9 else math.inf,
                             (-2.5 - 0.5) / c if c < -1e-9 else math.inf,
                             (2.0 + 0.3) / s if s > 1e-9 else math.inf,
                             (-2.0 + 0.3) / s if s < -1e-9 else math.inf)])
        assert ranges[i] == pytest.approx(t, abs=0.01)


def test_the_scan_turns_with_the_robot():
    room = load_world("empty_room")
    lidar = Lidar2D()
    ranges = lidar.scan(room, (0.5, -0.3, math.pi / 2))        # facing north
    assert _reading(lidar, ranges, 0) == pytest.approx(2.3, abs=0.01)
    assert _reading(lidar, ranges, -90) == pytest.approx(2.0, abs=0.01)


def test_front_angle_180_puts_straight_ahead_at_plus_minus_180_degrees():
    room = load_world("empty_room")
    lidar = Lidar2D(front_angle_deg=180.0)
    ranges = lidar.scan(room, (0.5, -0.3, 0.0))
    assert _reading(lidar, ranges, -180) == pytest.approx(2.0, abs=0.01)    # ahead
    assert _reading(lidar, ranges, 0) == pytest.approx(3.0, abs=0.01)       # behind
    # Counter-clockwise as usual: +90 from ahead (scan -90) is the robot's left.
    assert _reading(lidar, ranges, -90) == pytest.approx(2.3, abs=0.01)


def test_people_are_cylinders_and_boxes_are_hit_at_their_faces():
    world = load_world("room_obstacles_walk")          # box 0.4 x 0.4 m centred at (1.5, 0.65)
    lidar = Lidar2D()
    ranges = lidar.scan(world, (1.0, 0.65, 0.0))
    assert _reading(lidar, ranges, 0) == pytest.approx(0.3, abs=0.01)          # box face x = 1.3
    ranges = lidar.scan(world, (2.2, 0.0, math.pi / 2), circles=[(2.2, -1.0, 0.2)])
    assert _reading(lidar, ranges, 180) == pytest.approx(1.0 - 0.2, abs=0.01)  # person surface
    # Just beside the person's edge the ray passes and hits the far wall (y = -2.5).
    assert _reading(lidar, ranges, 180 - 15) > 2.0


def test_too_close_and_too_far_readings_are_inf():
    world = World({"name": "w", "bounds": [-20, -20, 20, 20],
                   "walls": [{"from": [0.1, -1], "to": [0.1, 1]},
                             {"from": [-15, -1], "to": [-15, 1]}]})
    lidar = Lidar2D()
    ranges = lidar.scan(world, (0.0, 0.0, 0.0))
    assert _reading(lidar, ranges, 0) == math.inf          # 0.1 m < range_min 0.15 m
    assert _reading(lidar, ranges, 180) == math.inf        # 15 m > range_max 12 m
    assert _reading(lidar, ranges, 90) == math.inf         # nothing there


def test_noise_is_off_by_default_and_bounded_when_on():
    room = load_world("empty_room")
    clean = Lidar2D().scan(room, (0.0, 0.0, 0.0))
    noisy = Lidar2D(noise_std_m=0.01, seed=3).scan(room, (0.0, 0.0, 0.0))
    assert np.array_equal(clean, Lidar2D().scan(room, (0.0, 0.0, 0.0)))
    err = noisy - clean
    assert 0.005 < float(np.std(err)) < 0.015


def test_a_blind_sector_behind_the_robot_reads_inf_whatever_the_convention():
    room = load_world("empty_room")
    for front in (0.0, 180.0):
        lidar = Lidar2D(front_angle_deg=front, blind_sector_deg=120.0)
        ranges = lidar.scan(room, (0.5, -0.3, 0.0))
        body = np.degrees(np.angle(np.exp(1j * lidar.body_angle_rad(lidar.scan_angles_rad))))
        behind = np.abs(body) > 180.0 - 60.0 + 1e-6
        assert np.all(np.isinf(ranges[behind])) and behind.sum() == 119
        assert np.all(np.isfinite(ranges[~behind]))
        assert _reading(lidar, ranges, front) == pytest.approx(2.0, abs=0.01)   # ahead still seen
