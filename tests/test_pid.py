"""The shared PID (morbot_common.pid) against values computed by hand."""
import math

import numpy as np
import pytest

from morbot_common.pid import PID


def test_p_only_output_is_kp_times_error_and_is_clamped():
    pid = PID(kp=0.005, output_limit=0.5)
    assert pid.update(40.0, dt_s=0.1) == pytest.approx(0.2)        # 0.005 * 40
    assert pid.update(-60.0, dt_s=0.1) == pytest.approx(-0.3)
    assert pid.update(250.0, dt_s=0.1) == pytest.approx(0.5)       # 1.25 clamped to +0.5
    assert pid.update(-1000.0, dt_s=0.1) == pytest.approx(-0.5)


def test_integral_accumulates_error_times_dt():
    pid = PID(kp=0.0, ki=0.5)
    pid.update(2.0, dt_s=0.1)          # integral 0.2 -> 0.1
    pid.update(2.0, dt_s=0.1)          # integral 0.4 -> 0.2
    assert pid.update(-1.0, dt_s=0.2) == pytest.approx(0.5 * (0.4 - 0.2))
    assert pid.integral == pytest.approx(0.2)


def test_derivative_is_the_error_change_per_second_and_zero_on_the_first_step():
    pid = PID(kp=1.0, kd=0.1)
    assert pid.update(10.0, dt_s=0.05) == pytest.approx(10.0)          # no previous error yet
    assert pid.update(12.0, dt_s=0.05) == pytest.approx(12.0 + 0.1 * 2.0 / 0.05)  # 16.0


def test_first_update_without_a_time_base_is_p_only():
    pid = PID(kp=2.0, ki=1.0, kd=1.0)
    assert pid.update(3.0, now_s=100.0) == pytest.approx(6.0)
    # 0.5 s later: P 8, I 1 * 4 * 0.5 = 2, D 1 * (4 - 3) / 0.5 = 2
    assert pid.update(4.0, now_s=100.5) == pytest.approx(12.0)


def test_anti_windup_keeps_the_integral_from_growing_while_saturated():
    pid = PID(kp=0.0, ki=1.0, output_limit=1.0)
    for _ in range(100):              # 10 s of error 5: an unbounded integral would reach 50
        out = pid.update(5.0, dt_s=0.1)
    assert out == pytest.approx(1.0)
    assert pid.integral <= 1.0 + 0.5 + 1e-9    # stopped at the step that first saturated
    # The error reverses: the output leaves saturation within two steps, not after 10 s.
    out1 = pid.update(-5.0, dt_s=0.1)
    out2 = pid.update(-5.0, dt_s=0.1)
    assert out1 < 1.0 and out2 < out1


def test_integral_limit_bounds_the_integral():
    pid = PID(kp=0.0, ki=1.0, integral_limit=0.3)
    for _ in range(20):
        pid.update(1.0, dt_s=0.1)
    assert pid.integral == pytest.approx(0.3)
    assert pid.last_output == pytest.approx(0.3)


def test_a_long_gap_or_a_bad_dt_skips_integral_and_derivative():
    pid = PID(kp=1.0, ki=1.0, kd=1.0, max_dt_s=0.5)
    pid.update(1.0, dt_s=0.1)
    before = pid.integral
    assert pid.update(3.0, dt_s=5.0) == pytest.approx(3.0 + before)   # stall: P + old I only
    assert pid.integral == pytest.approx(before)
    for bad in (0.0, -0.1, float("nan"), float("inf")):
        assert pid.update(3.0, dt_s=bad) == pytest.approx(3.0 + before)
    # The derivative restarts from the last error: no spike after the gap.
    assert pid.update(3.0, dt_s=0.1) == pytest.approx(3.0 + before + 0.3)


def test_reset_forgets_integral_and_previous_error():
    pid = PID(kp=1.0, ki=1.0, kd=1.0)
    pid.update(1.0, dt_s=0.1)
    pid.update(5.0, dt_s=0.1)
    pid.reset()
    assert pid.integral == 0.0
    assert pid.update(2.0, dt_s=0.1) == pytest.approx(2.0 + 0.2)   # no derivative from 5 -> 2


def test_non_finite_error_raises_and_leaves_the_state_alone():
    pid = PID(kp=1.0, ki=1.0)
    pid.update(1.0, dt_s=0.1)
    for bad in (float("nan"), float("inf"), None):
        with pytest.raises(ValueError):
            pid.update(bad, dt_s=0.1)
    assert pid.integral == pytest.approx(0.1)


def test_numpy_scalars_are_accepted():
    pid = PID(kp=0.5, output_limit=1.0)
    assert pid.update(np.float32(1.0), dt_s=np.float64(0.1)) == pytest.approx(0.5)


def test_bad_gains_and_limits_are_rejected():
    with pytest.raises(ValueError):
        PID(kp=math.nan)
    with pytest.raises(ValueError):
        PID(kp=1.0, output_min=1.0, output_max=-1.0)


def test_asymmetric_clamp():
    pid = PID(kp=1.0, output_min=0.0, output_max=2.0)
    assert pid.update(-3.0) == 0.0
    assert pid.update(5.0) == 2.0


def test_output_limits_pair_like_simple_pid():
    pid = PID(kp=1.0, output_limits=(-0.5, 0.25))
    assert pid.update(1.0) == 0.25
    assert pid.update(-1.0) == -0.5
    assert PID(kp=1.0, output_limits=(None, 1.0)).update(-7.0) == -7.0
