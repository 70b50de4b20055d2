"""The P controller with low-pass of Follow The Line (SPEC 5.4)."""
import math

import pytest

from workshop.line_follow_law import LineController


def test_workshop_defaults_steer_towards_the_line():
    c = LineController()
    # line 100 px right of centre on a 640 px frame -> turn right (negative angular.z)
    assert c.compute(420.0, 640) == pytest.approx((0.15, -0.1))
    # line 200 px left -> turn left
    assert c.compute(120.0, 640) == pytest.approx((0.15, 0.2))
    # centred -> straight ahead
    assert c.compute(320.0, 640) == pytest.approx((0.15, 0.0))


def test_damping_blends_with_the_previous_command():
    c = LineController(kp=0.001, damping=0.25)
    first = c.compute(420.0, 640)[1]      # 0.25 * -0.1 + 0.75 * 0
    second = c.compute(420.0, 640)[1]     # 0.25 * -0.1 + 0.75 * first
    assert first == pytest.approx(-0.025)
    assert second == pytest.approx(0.25 * -0.1 + 0.75 * first)
    # converges to the undamped command
    for _ in range(60):
        last = c.compute(420.0, 640)[1]
    assert last == pytest.approx(-0.1, abs=1e-6)


def test_damping_one_has_no_memory():
    c = LineController(damping=1.0)
    c.compute(0.0, 640)
    assert c.compute(640.0, 640)[1] == pytest.approx(-0.32)


def test_no_line_stops_and_clears_the_filter():
    c = LineController(damping=0.5)
    c.compute(0.0, 640)
    assert c.stop() == (0.0, 0.0)
    assert c.compute(420.0, 640)[1] == pytest.approx(0.5 * -0.1)  # no stale turn blended in


@pytest.mark.parametrize("cx, width", [(float("nan"), 640), (float("inf"), 640), (None, 640),
                                       (320.0, 0), (320.0, float("nan"))])
def test_non_finite_input_is_a_stop(cx, width):
    assert LineController().compute(cx, width) == (0.0, 0.0)


def test_angular_command_is_clamped():
    c = LineController(kp=0.01, max_angular_z=0.5)
    assert c.compute(0.0, 640)[1] == pytest.approx(0.5)
    assert c.compute(640.0, 640)[1] == pytest.approx(-0.5)


@pytest.mark.parametrize("kwargs", [dict(damping=0.0), dict(damping=1.5), dict(kp=float("nan")),
                                    dict(linear_speed=float("inf")), dict(max_angular_z=-1.0),
                                    dict(kp="0.001")])
def test_invalid_settings_are_rejected(kwargs):
    with pytest.raises(ValueError):
        LineController(**kwargs)


def test_turn_direction_matches_the_jetbot_mixing():
    """A line on the right must slow the right wheel: right = x + z < left = x - z."""
    from jetbot_control_node.mixing import twist_to_motors
    lin, ang = LineController().compute(500.0, 640)
    left, right = twist_to_motors(lin, ang)
    assert right < left and math.isclose(left + right, 2 * 0.15)
