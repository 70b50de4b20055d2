"""LiDAR sectors (src/workshop/docs/follow_me.md): front |angle| > 160 (180 = ahead), sides
60..160, > 10 points blocks, front distance scales the forward speed."""
import math

import numpy as np
import pytest

from workshop.follow_me.lidar import LidarSectors, forward_speed

STEP = math.radians(1.0)


def scan_with(objects, n=360, background=5.0):
    """A 360-beam scan (angle_min -pi, 1 deg steps, REP 103: 0 = ahead) with ranges set at
    the given bearings: objects = [(from_deg, to_deg, range_m)]."""
    angles = np.degrees(-math.pi + STEP * np.arange(n))
    ranges = np.full(n, background)
    for lo, hi, r in objects:
        ranges[(angles >= lo - 1e-6) & (angles <= hi + 1e-6)] = r
    return ranges


def test_sectors_in_the_simulators_frame():
    sectors = LidarSectors()
    s = sectors.summarize(scan_with([(30, 60, 0.25)]), -math.pi, STEP)
    assert s.left_blocked and not s.right_blocked and not s.front_blocked and s.left_points == 31
    s = sectors.summarize(scan_with([(-100, -70, 0.2)]), -math.pi, STEP)
    assert s.right_blocked and not s.left_blocked
    s = sectors.summarize(scan_with([(-10, 10, 0.4)]), -math.pi, STEP)
    assert s.front_blocked and s.d_front_m == pytest.approx(0.4) and s.front_points == 21


def test_near_side_between_the_blocking_and_the_caution_distance():
    s = LidarSectors(lateral_caution_m=0.45).summarize(scan_with([(40, 80, 0.4)]), -math.pi, STEP)
    assert s.left_near and not s.left_blocked and not s.right_near


def test_ten_points_do_not_block_eleven_do():
    sectors = LidarSectors()
    assert not sectors.summarize(scan_with([(40, 49, 0.2)]), -math.pi, STEP).left_blocked  # 10
    assert sectors.summarize(scan_with([(40, 50, 0.2)]), -math.pi, STEP).left_blocked      # 11


def test_the_120_degrees_behind_are_not_scanned():
    s = LidarSectors().summarize(scan_with([(125, 180, 0.1), (-180, -125, 0.1)]), -math.pi, STEP)
    assert not (s.left_blocked or s.right_blocked or s.front_blocked)


def test_the_thesis_robot_frame_with_180_ahead():
    # Scan 0..360 deg, 180 = straight ahead: |angle| > 160 is the front.
    angles = np.arange(360.0)
    ranges = np.full(360, 5.0)
    ranges[(angles > 165) & (angles < 195)] = 0.3
    ranges[(angles >= 70) & (angles <= 90)] = 0.2
    s = LidarSectors(scan_front_deg=180.0, scan_clockwise=True).summarize(ranges, 0.0, STEP)
    assert s.front_blocked and s.d_front_m == pytest.approx(0.3)
    # clockwise scan: 90 deg is 90 deg clockwise from behind = the robot's left
    assert s.left_blocked and not s.right_blocked


def test_nan_inf_and_out_of_range_readings_are_not_obstacles():
    ranges = scan_with([(-15, 15, float("nan")), (20, 60, 0.0), (-60, -20, float("inf"))])
    s = LidarSectors().summarize(ranges, -math.pi, STEP, range_min_m=0.15, range_max_m=12.0)
    assert not (s.front_blocked or s.left_blocked or s.right_blocked)
    assert s.d_front_m == pytest.approx(5.0)  # the beams at +-16..19 deg still count
    assert LidarSectors().summarize([], -math.pi, STEP) is None
    assert LidarSectors().summarize([1.0] * 10, -math.pi, 0.0) is None
    assert LidarSectors().summarize([1.0] * 10, float("nan"), STEP) is None


@pytest.mark.parametrize("d, expected", [
    (3.0, 0.6), (1.8, 0.6), (1.15, 0.3), (0.5, 0.0), (0.2, 0.0),
    (float("inf"), 0.6), (float("nan"), 0.0)])
def test_forward_speed_scaling(d, expected):
    assert forward_speed(d) == pytest.approx(expected)
