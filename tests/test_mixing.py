"""JetBot Twist mixing (src/jetbot_control_node/README.md): left = x - z, right = x + z,
clamped to [-1, 1]."""
import math

import pytest

from jetbot_control_node.mixing import (is_finite_twist, motors_to_body_velocity,
                                        twist_to_motors)


@pytest.mark.parametrize("x, z, expected", [
    (0.3, 0.0, (0.3, 0.3)),
    (0.0, 0.2, (-0.2, 0.2)),      # positive angular.z turns left: right wheel faster
    (0.5, -0.1, (0.6, 0.4)),
    (0.9, 0.4, (0.5, 1.0)),       # right clamped to 1
    (-2.0, 0.0, (-1.0, -1.0)),
])
def test_mixing_matches_the_workshop_formula_and_clamps(x, z, expected):
    left, right = twist_to_motors(x, z)
    assert left == pytest.approx(expected[0]) and right == pytest.approx(expected[1])


def test_full_forward_is_the_max_wheel_speed_and_no_rotation():
    v, w = motors_to_body_velocity(1.0, 1.0)
    assert v == pytest.approx(0.63) and w == pytest.approx(0.0)


def test_spin_in_place_rate_follows_from_the_wheel_separation():
    v, w = motors_to_body_velocity(-0.5, 0.5, max_wheel_speed_mps=0.6, wheel_separation_m=0.1)
    assert v == pytest.approx(0.0) and w == pytest.approx(6.0)


def test_nan_and_inf_are_not_finite_twists():
    assert is_finite_twist(0.1, -0.2, 0.0)
    assert not is_finite_twist(float("nan"), 0.0)
    assert not is_finite_twist(0.0, math.inf)
