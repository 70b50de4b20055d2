"""Look Me In The Eyes control law (workshop.face_control_law) against hand-computed values."""
import math

import pytest

from workshop.face_control_law import (FaceControlLaw, FaceControlParams, YawShiftPredictor,
                                       face_x_px, magnitude_scale, reached_by_dead_reckoning)


def controlling_law(reference_x_px=320.0, **params):
    """A law past its record phase with the given reference (5 s of messages at that x)."""
    law = FaceControlLaw(FaceControlParams(**params))
    for i in range(51):                       # t = 0.0, 0.1, ..., 5.0 s
        assert law.update(i / 10.0, reference_x_px) == 0.0
    assert law.phase == law.CONTROL
    assert law.reference_x_px == pytest.approx(reference_x_px)
    return law


def test_face_x_is_the_mean_of_the_face_keypoints_present():
    names = ["nose", "left_eye", "right_eye", "left_shoulder"]
    assert face_x_px(names, [300.0, 330.0, 270.0, 900.0]) == pytest.approx(300.0)
    # Only two present: divide by two, not three (the original's bug would give 206.7).
    assert face_x_px(["nose", "left_eye"], [300.0, 320.0]) == pytest.approx(310.0)
    assert face_x_px(["left_ear", "neck"], [1.0, 2.0]) is None
    assert face_x_px([], []) is None
    assert face_x_px(["nose", "left_eye"], [float("nan"), 320.0]) == pytest.approx(320.0)
    assert face_x_px(["nose"], [float("inf")]) is None


@pytest.mark.parametrize("movement, expected", [
    (20.0, 0.1), (50.0, 0.25), (-50.0, 0.25), (100.0, 0.5), (400.0, 0.5), (0.0, 0.0)])
def test_magnitude_scale_is_min_of_movement_over_100_times_half_and_half(movement, expected):
    assert magnitude_scale(movement) == pytest.approx(expected)


@pytest.mark.parametrize("current_x, expected_angular_z", [
    (270.0, 0.25 * 0.25),          # movement +50: P 0.005*50 = 0.25, scale 0.25 -> 0.0625
    (370.0, -0.25 * 0.25),         # movement -50 -> -0.0625
    (220.0, 0.5 * 0.5),            # movement +100: P 0.5 (at the clamp), scale 0.5 -> 0.25
    (20.0, 0.5 * 0.5),             # movement +300: P 1.5 clamped to 0.5, scale capped 0.5
    (620.0, -0.5 * 0.5),
    (300.0, 0.1 * 0.1),            # movement +20: P 0.1, scale 0.1 -> 0.01
    (315.0, 0.025 * 0.025),        # movement +5: at the deadzone edge, not inside it
])
def test_control_phase_matches_the_hand_computed_command(current_x, expected_angular_z):
    law = controlling_law(320.0)
    assert law.update(6.0, current_x) == pytest.approx(expected_angular_z)


@pytest.mark.parametrize("current_x", [320.0, 324.9, 315.1])
def test_inside_the_5_px_deadzone_the_robot_stops(current_x):
    law = controlling_law(320.0)
    assert law.update(6.0, current_x) == 0.0


def test_a_face_left_of_the_reference_turns_the_robot_left():
    # Left in the image = smaller x; turning left (counter-clockwise, angular.z > 0) moves it right.
    law = controlling_law(320.0)
    assert law.update(6.0, 250.0) > 0.0
    assert law.update(6.1, 390.0) < 0.0


def test_record_phase_reference_is_the_mean_and_the_robot_stays_still():
    law = FaceControlLaw(FaceControlParams())
    xs = [300.0, 310.0, 320.0, 330.0, 340.0]
    outs = [law.update(1.2 * i, x) for i, x in enumerate(xs)]      # t = 0 .. 4.8 s
    assert outs == [0.0] * 5 and law.phase == law.RECORD
    assert law.update(5.0, None) == 0.0                             # no face: not averaged in
    assert law.phase == law.CONTROL
    assert law.reference_x_px == pytest.approx(320.0)


def test_record_phase_starts_at_the_first_message_not_at_construction():
    law = FaceControlLaw(FaceControlParams(record_s=5.0))
    assert law.phase == law.WAITING
    law.update(100.0, 300.0)                  # posenet's first message arrives at t = 100 s
    law.update(104.9, 300.0)
    assert law.phase == law.RECORD
    law.update(105.0, 300.0)
    assert law.phase == law.CONTROL


def test_record_phase_waits_for_a_face_when_none_was_seen():
    law = FaceControlLaw(FaceControlParams(record_s=5.0))
    for t in (0.0, 2.0, 5.0, 7.0):
        assert law.update(t, None) == 0.0
    assert law.phase == law.RECORD and law.reference_x_px is None
    law.update(8.0, 250.0)
    assert law.phase == law.CONTROL and law.reference_x_px == pytest.approx(250.0)


def test_no_face_in_control_phase_stops_and_resets_the_pid():
    law = controlling_law(320.0, ki=0.001)
    law.update(6.0, 270.0)
    law.update(6.1, 270.0)
    assert law.pid.integral == pytest.approx(50.0 * 0.1)
    assert law.update(6.2, None) == 0.0
    assert law.pid.integral == 0.0


def test_integral_term_with_ki_adds_error_times_dt():
    law = controlling_law(320.0, ki=0.001)
    first = law.update(6.0, 270.0)          # P only on the first PID step: 0.25 * 0.25
    assert first == pytest.approx(0.0625)
    second = law.update(6.2, 270.0)         # I = 0.001 * 50 * 0.2 = 0.01 -> (0.25 + 0.01) * 0.25
    assert second == pytest.approx(0.26 * 0.25)


def test_derivative_term_with_kd():
    law = controlling_law(320.0, kd=0.001)
    law.update(6.0, 270.0)                  # movement 50
    out = law.update(6.1, 260.0)            # movement 60: P 0.3 + D 0.001 * 10 / 0.1 = 0.4, scale 0.3
    assert out == pytest.approx(0.4 * 0.3)


def test_every_constant_is_a_parameter():
    law = controlling_law(320.0, deadzone_px=20.0, kp=0.01, output_limit=0.3,
                          scale_distance_px=50.0, scale_gain=1.0, scale_max=0.8)
    assert law.update(6.0, 305.0) == 0.0                      # 15 px < 20 px deadzone
    # movement 25: P 0.25, scale 25 / 50 * 1.0 = 0.5 -> 0.125
    assert law.update(6.1, 295.0) == pytest.approx(0.125)
    # movement 100: P 1.0 clamped to 0.3, scale min(2.0, 0.8) -> 0.24
    assert law.update(6.2, 220.0) == pytest.approx(0.24)


def test_nan_face_x_counts_as_no_face():
    law = controlling_law(320.0)
    assert law.update(6.0, float("nan")) == 0.0


def test_bad_params_are_rejected():
    with pytest.raises(ValueError):
        FaceControlParams(scale_distance_px=0.0)
    with pytest.raises(ValueError):
        FaceControlParams(keypoints=())


def test_yaw_shift_predictor_integrates_the_commands_since_the_frame():
    f = YawShiftPredictor.focal_from_hfov(640, 62.0)
    assert f == pytest.approx(320.0 / math.tan(math.radians(31.0)))      # ~532.6 px
    pred = YawShiftPredictor(yaw_rate_per_angular_z_radps=12.6, focal_px=f)
    pred.record(10.0, 0.1)
    pred.record(10.2, -0.05)
    # Frame captured at 10.1, now 10.3: 0.1 s at 0.1 then 0.1 s at -0.05 -> 0.005 * 12.6 rad.
    rot = 12.6 * (0.1 * 0.1 - 0.05 * 0.1)
    assert pred.rotation_rad(10.1, 10.3) == pytest.approx(rot)
    assert pred.shift_px(10.1, 10.3) == pytest.approx(f * math.tan(rot))
    assert pred.shift_px(0.0, 10.3) == 0.0          # unstamped frame: no compensation
    assert pred.shift_px(8.0, 10.3) == 0.0          # older than max_age_s (2 s)
    assert pred.shift_px(10.4, 10.3) == 0.0         # from the future


def test_dead_reckoning_stops_in_the_deadzone_or_past_the_reference():
    assert not reached_by_dead_reckoning(50.0, 20.0, 5.0)     # still on the way
    assert reached_by_dead_reckoning(50.0, 4.0, 5.0)          # inside the deadzone
    assert reached_by_dead_reckoning(50.0, -12.0, 5.0)        # went past the reference
    assert reached_by_dead_reckoning(-50.0, 8.0, 5.0)
    assert not reached_by_dead_reckoning(-50.0, -30.0, 5.0)
