"""Robot-side command state machine (src/workshop/docs/follow_me.md) on hand-built commands and scans."""
import pytest

from workshop.follow_me import follow_law as fl
from workshop.follow_me.follow_law import FollowerCore, FollowerParams
from workshop.follow_me.lidar import ScanSummary
from workshop.follow_me.protocol import Command


def clear_scan(d_front=5.0, **blocked):
    return ScanSummary(d_front_m=d_front, **blocked)


def active_core(t=0.0, scan=None):
    core = FollowerCore()
    core.on_scan(scan or clear_scan(), t)
    assert core.on_command(Command("activate"), t)[0]
    return core


def drive(core, name, angle, t, scan=None):
    core.on_scan(scan or clear_scan(), t)
    core.on_command(Command(name, angle), t)
    return core.step(t)


def test_inactive_robot_ignores_motion_and_shows_blue():
    core = FollowerCore()
    core.on_scan(clear_scan(), 0.0)
    accepted, why = core.on_command(Command("forward", 0), 0.0)
    out = core.step(0.0)
    assert not accepted and "not activated" in why
    assert out.is_zero and out.led == fl.LED_BLUE


@pytest.mark.parametrize("name, angle, expected", [
    ("forward", 0, (0.6, 0.0, 0.0)),
    ("left", 10, (0.6, 0.4, 0.0)),     # < 15 deg: sideways while moving forward
    ("right", 14, (0.6, -0.4, 0.0)),
    ("left", 15, (0.0, 0.0, 0.5)),     # 15..28: rotate in place slowly
    ("right", 28, (0.0, 0.0, -0.5)),
    ("left", 29, (0.0, 0.0, 0.8)),     # > 28: rotate faster
    ("right", 60, (0.0, 0.0, -0.8)),
])
def test_motion_commands(name, angle, expected):
    out = drive(active_core(), name, angle, 0.1)
    assert (out.vx_mps, out.vy_mps, out.wz_rad_s) == pytest.approx(expected)
    assert out.led == fl.LED_GREEN


def test_diagonal_motion_slows_for_what_is_in_the_direction_of_travel():
    import math
    import numpy as np
    from workshop.follow_me.lidar import LidarSectors
    angles = np.degrees(-math.pi + math.radians(1.0) * np.arange(360))
    ranges = np.full(360, 5.0)
    ranges[(angles > 25) & (angles < 45)] = 1.15  # a person ahead-left, outside the front sector
    scan = LidarSectors().summarize(ranges, -math.pi, math.radians(1.0))
    assert scan.d_front_m == 5.0
    core = active_core(scan=scan)
    out = drive(core, "left", 10, 0.1, scan)
    # travelling at atan(0.4 / 0.6) = 34 deg: scaled by (1.15 - 0.5) / (1.8 - 0.5) = 0.5
    assert (out.vx_mps, out.vy_mps) == pytest.approx((0.3, 0.2))
    out = drive(core, "right", 10, 0.2, scan)  # the other way is clear
    assert (out.vx_mps, out.vy_mps) == pytest.approx((0.6, -0.4))


def test_forward_speed_follows_the_front_distance():
    out = drive(active_core(), "forward", 0, 0.1, clear_scan(d_front=1.15))
    assert out.vx_mps == pytest.approx(0.3)


def test_backward_only_when_the_lidar_confirms_then_pause():
    core = active_core()
    core.on_command(Command("forward", 0), 0.1)
    accepted, why = core.on_command(Command("backward", 0), 0.2)  # front clear at 5 m
    assert not accepted and "backward ignored" in why
    assert core.step(0.2).is_zero  # the forward before it is not resumed
    core.on_scan(clear_scan(d_front=0.55), 1.0)
    assert core.on_command(Command("backward", 0), 1.0)[0]
    assert core.step(1.2).vx_mps == pytest.approx(-0.3)      # backing for 0.5 s
    core.on_scan(clear_scan(d_front=1.0), 1.6)
    core.on_command(Command("forward", 0), 1.6)
    assert core.step(1.6).is_zero                             # pause 0.5 s after backing
    core.on_scan(clear_scan(d_front=2.0), 2.05)
    assert core.step(2.05).vx_mps == pytest.approx(0.6)


def test_backward_is_confirmed_by_something_close_anywhere_in_the_cameras_view():
    import math
    import numpy as np
    from workshop.follow_me.lidar import LidarSectors
    angles = np.degrees(-math.pi + math.radians(1.0) * np.arange(360))
    ranges = np.full(360, 5.0)
    ranges[(angles > -33) & (angles < -24)] = 0.55  # a person close, front-right
    scan = LidarSectors().summarize(ranges, -math.pi, math.radians(1.0))
    core = active_core(scan=scan)
    assert core.on_command(Command("backward", 30), 0.1)[0]
    ranges[(angles > -60) & (angles < -40)] = 0.55  # beside the robot instead: not in view
    ranges[(angles > -33) & (angles < -24)] = 5.0
    core = active_core(scan=LidarSectors().summarize(ranges, -math.pi, math.radians(1.0)))
    assert not core.on_command(Command("backward", 30), 0.1)[0]


def test_pause_after_stop():
    core = active_core()
    core.on_command(Command("stop"), 1.0)
    core.on_command(Command("forward", 0), 1.2)
    core.on_scan(clear_scan(), 1.4)
    assert core.step(1.4).is_zero and "pause" in core.step(1.4).reason
    core.on_scan(clear_scan(), 1.55)
    assert core.step(1.55).vx_mps == pytest.approx(0.6)


def test_emergency_stop_latches_until_activate():
    core = active_core()
    assert drive(core, "forward", 0, 0.1).vx_mps > 0
    core.on_command(Command("emergency_stop"), 0.2)
    out = core.step(0.2)
    assert out.is_zero and out.led == fl.LED_RED and core.state == fl.EMERGENCY
    for name in ("forward", "deactivate", "stop"):
        accepted, why = core.on_command(Command(name, 0 if name == "forward" else None), 0.3)
        assert not accepted and "latched" in why
    assert core.step(0.3).is_zero
    core.on_command(Command("activate"), 0.4)
    assert drive(core, "forward", 0, 0.5).vx_mps == pytest.approx(0.6)


def test_watchdog_stops_and_deactivates_after_3_s_without_commands():
    core = active_core()
    core.on_command(Command("forward", 0), 0.0)
    times = [i / 10.0 for i in range(0, 40)]
    moving, states = [], []
    for t in times:
        core.on_scan(clear_scan(), t)
        out = core.step(t)
        moving.append(not out.is_zero)
        states.append(out.state)
    # moving during the 1 s command hold, stopped after; deactivated after 3 s
    assert moving[:10] == [True] * 10 and not any(moving[11:])
    assert states[30] == fl.FOLLOWING and states[31] == fl.INACTIVE
    assert core.on_command(Command("forward", 0), 4.0)[0] is False


def test_obstacle_rules():
    cases = [
        (dict(left_blocked=True), (0.6, -0.4)),                     # translate right, forward
        (dict(right_blocked=True), (0.6, 0.4)),
        (dict(d_front=0.4, front_blocked=True), (-0.3, 0.0)),       # back up
        (dict(d_front=0.4, front_blocked=True, left_blocked=True), (0.0, -0.4)),
        (dict(d_front=0.4, front_blocked=True, right_blocked=True), (0.0, 0.4)),
        (dict(d_front=0.4, front_blocked=True, left_blocked=True, right_blocked=True), (0.0, 0.0)),
    ]
    for blocked, (vx, vy) in cases:
        out = drive(active_core(), "forward", 0, 0.1, clear_scan(**blocked))
        assert (out.vx_mps, out.vy_mps) == pytest.approx((vx, vy)), blocked
        assert out.led == fl.LED_RED


def test_near_side_obstacle_pushes_gently_away_while_moving_forward():
    out = drive(active_core(), "right", 10, 0.1, clear_scan(right_near=True))
    assert (out.vx_mps, out.vy_mps) == pytest.approx((0.6, 0.15))
    out = drive(active_core(), "forward", 0, 0.1, clear_scan(left_near=True))
    assert (out.vx_mps, out.vy_mps) == pytest.approx((0.6, -0.15))
    out = drive(active_core(), "left", 10, 0.1, clear_scan(left_near=True, right_near=True))
    assert (out.vx_mps, out.vy_mps) == pytest.approx((0.6, 0.0))  # a gap: straight through
    out = drive(active_core(), "right", 20, 0.1, clear_scan(right_near=True))
    assert (out.vy_mps, out.wz_rad_s) == pytest.approx((0.0, -0.5))  # rotating in place: unchanged


def test_diagonal_blocked_by_an_obstacle_goes_straight_on_when_the_front_is_open():
    import math
    import numpy as np
    from workshop.follow_me.lidar import LidarSectors
    angles = np.degrees(-math.pi + math.radians(1.0) * np.arange(360))
    ranges = np.full(360, 5.0)
    ranges[(angles > 25) & (angles < 50)] = 0.45  # a box ahead-left, the person beyond it
    scan = LidarSectors().summarize(ranges, -math.pi, math.radians(1.0))
    out = drive(active_core(scan=scan), "left", 10, 0.1, scan)
    assert (out.vx_mps, out.vy_mps) == pytest.approx((0.6, 0.0)) and "straight on" in out.reason


def test_forward_blocked_by_an_obstacle_short_of_the_person_sidesteps_to_the_freer_side():
    scan = clear_scan(d_front=0.55)
    scan.d_left_m, scan.d_right_m = 1.2, 2.5
    out = drive(active_core(), "forward", 0, 0.1, scan)
    assert (out.vx_mps, out.vy_mps, out.wz_rad_s) == pytest.approx((0.0, -0.4, 0.0))
    assert "sidestep right" in out.reason
    out = drive(active_core(), "right", 20, 0.1, scan)  # rotating in place: no sidestep
    assert (out.vy_mps, out.wz_rad_s) == pytest.approx((0.0, -0.5))
    core = active_core()
    drive(core, "forward", 0, 0.1, scan)
    core.on_scan(scan, 0.7)
    out = core.step(0.7)  # the same command 0.6 s later, not renewed: no guessing, the front-distance scaling
    assert (out.vx_mps, out.vy_mps) == pytest.approx((0.6 * 0.05 / 1.3, 0.0)) and "sidestep" not in out.reason


def test_no_motion_without_a_fresh_scan():
    core = active_core()
    core.on_command(Command("forward", 0), 0.1)
    out = core.step(0.7)  # last scan at t=0, timeout 0.5 s
    assert out.is_zero and out.led == fl.LED_RED and "LiDAR" in out.reason


def test_unknown_parameter_is_refused():
    with pytest.raises(TypeError):
        FollowerParams(linear_speed=1.0)
    assert FollowerParams(linear_speed_mps=0.3).linear_speed_mps == 0.3


def test_a_dead_mqtt_link_stops_and_deactivates_but_keeps_an_emergency_stop_latched():
    core = active_core()
    assert drive(core, "forward", 0, 0.1).vx_mps > 0
    changed, why = core.on_link_lost("the MQTT client thread has died")
    out = core.step(0.15)
    assert changed and "stopped and deactivated" in why
    assert out.is_zero and core.state == fl.INACTIVE and out.led == fl.LED_BLUE
    assert not core.on_command(Command("forward", 0), 0.2)[0]  # needs a new activate
    core = active_core()
    core.on_command(Command("emergency_stop"), 0.1)
    changed, _ = core.on_link_lost("silent")
    assert not changed and core.state == fl.EMERGENCY
