"""The Floor Is NOT Lava's control law (workshop.seg_drive_law), SPEC 5.3, with numbers."""
import math

import pytest

from morbot_common.stop_reason import StopReason
from workshop.seg_drive_law import FloorDriveLaw

W, H = 640, 480


def test_floor_straight_ahead_drives_straight_at_0_002_per_px():
    law = FloorDriveLaw()
    linear, angular, reason = law.compute((320.0, 280.0), W, H)
    assert reason is StopReason.DRIVING
    assert linear == pytest.approx(0.002 * 200.0)      # distance 200 px -> 0.4
    assert angular == pytest.approx(0.0)


def test_floor_to_the_left_turns_left_with_0_9_times_the_offset():
    law = FloorDriveLaw()
    linear, angular, _ = law.compute((160.0, 300.0), W, H)
    assert angular == pytest.approx(0.9 * (320.0 - 160.0) / 640.0)   # +0.225: counter-clockwise
    assert linear == pytest.approx(0.002 * math.hypot(160.0, 180.0))
    _, angular_right, _ = law.compute((480.0, 300.0), W, H)
    assert angular_right == pytest.approx(-0.225)


def test_linear_speed_is_clamped_to_one():
    linear, _, _ = FloorDriveLaw().compute((0.0, 0.0), W, H)   # 800 px away -> 1.6 -> 1.0
    assert linear == 1.0


def test_a_centroid_within_80_px_of_the_bottom_centre_stops():
    law = FloorDriveLaw()
    assert law.compute((320.0, 401.0), W, H)[:2] == (0.0, 0.0)      # 79 px
    assert law.compute((370.0, 430.0), W, H)[:2] == (0.0, 0.0)      # hypot(50, 50) = 70.7 px
    linear, _, _ = law.compute((320.0, 399.0), W, H)                # 81 px: drives
    assert linear == pytest.approx(0.162)


def test_no_floor_no_image_size_or_nan_stop():
    law = FloorDriveLaw()
    assert law.compute(None, W, H)[:2] == (0.0, 0.0)
    assert law.compute((320.0, 200.0), 0, 0)[:2] == (0.0, 0.0)
    assert law.compute((320.0, 200.0), 0, 0)[2] is StopReason.NO_IMAGE_SIZE
    assert law.compute((float("nan"), 200.0), W, H)[:2] == (0.0, 0.0)
    assert law.compute((320.0, float("inf")), W, H)[:2] == (0.0, 0.0)


def test_constants_are_parameters():
    law = FloorDriveLaw(safety_distance_px=50, linear_gain=0.001, max_linear=0.3,
                        angular_gain=0.5, max_angular=0.1)
    linear, angular, _ = law.compute((320.0, 420.0), W, H)         # 60 px: beyond 50 -> drives
    assert linear == pytest.approx(0.06)
    linear, angular, _ = law.compute((0.0, 100.0), W, H)
    assert linear == 0.3 and angular == pytest.approx(0.1)         # 0.5 * 0.5 = 0.25 -> 0.1


# --- options: metric distance, turning in place to search -------------------------------------
def test_metric_distance_stops_below_the_safety_distance_and_scales_speed_in_metres():
    law = FloorDriveLaw(use_metric_distance=True, safety_distance_m=0.25, metric_linear_gain=0.5)
    linear, angular, reason = law.compute((320.0, 440.0), W, H, ahead_m=1.2)   # 40 px: pixel rule would stop
    assert reason is StopReason.DRIVING and linear == pytest.approx(0.6) and angular == pytest.approx(0.0)
    linear, angular, reason = law.compute((320.0, 200.0), W, H, ahead_m=0.2)
    assert (linear, angular) == (0.0, 0.0) and reason is StopReason.DEAD_END
    assert "0.20 m" in law.last_detail
    assert law.compute((320.0, 200.0), W, H, ahead_m=None)[:2] == (0.0, 0.0)   # no metres: stop
    # the default stays the pixel rule, whatever ahead_m says
    assert FloorDriveLaw().compute((320.0, 440.0), W, H, ahead_m=3.0)[:2] == (0.0, 0.0)


def test_search_turn_turns_in_place_when_blocked_and_gives_up_after_a_full_turn():
    law = FloorDriveLaw(search_turn=True, search_angular=0.1, search_yaw_rate_radps=1.26)
    full = 2 * math.pi / 1.26                                   # ~4.99 s
    assert law.compute((320.0, 280.0), W, H, now_s=0.0)[0] > 0  # floor: drives
    linear, angular, reason = law.compute(None, W, H, now_s=1.0)
    assert (linear, angular) == (0.0, 0.1) and reason is StopReason.SEARCHING
    linear, angular, _ = law.compute(None, W, H, now_s=1.0 + full - 0.1)
    assert (linear, angular) == (0.0, 0.1)                      # still within one turn
    linear, angular, reason = law.compute(None, W, H, now_s=1.0 + full + 0.1)
    assert (linear, angular) == (0.0, 0.0) and reason is StopReason.GAVE_UP
    assert law.compute(None, W, H, now_s=100.0)[:2] == (0.0, 0.0)   # stays given up
    # floor again: drives, and a new block starts a new search
    assert law.compute((320.0, 280.0), W, H, now_s=101.0)[0] > 0
    assert law.compute((320.0, 430.0), W, H, now_s=102.0)[:2] == (0.0, 0.1)


def test_without_search_turn_a_blocked_robot_just_stops():
    law = FloorDriveLaw()
    for t in (0.0, 1.0, 10.0):
        assert law.compute(None, W, H, now_s=t)[:2] == (0.0, 0.0)
