"""Deadman watchdog and controller core, with an injected clock (no sleeping): the motors stop
once when commands stop, resume on the next command, NaN/inf is rejected with a stop, and
shutdown stops and turns the lights off."""
import math

import pytest

from jetbot_control_node.controller import (MAX_TICK_SLEEP_S, Limits, MotorController,
                                            led_to_rgb255)
from jetbot_control_node.drivers import STOP, Command, NoneDriver, SimDriver
from jetbot_control_node.watchdog import DeadmanWatchdog


class Clock(object):
    def __init__(self):
        self.t = 100.0

    def __call__(self):
        return self.t


class Log(object):
    def __init__(self):
        self.lines = []

    def __call__(self, level, message):
        self.lines.append((level, message))

    def count(self, level, text):
        return sum(1 for lvl, msg in self.lines if lvl == level and text in msg)


def make(timeout_s=0.5, keepalive_s=None):
    clock, log, published = Clock(), Log(), []
    driver = SimDriver(published.append, keepalive_period_s=keepalive_s)
    core = MotorController(driver, cmd_timeout_s=timeout_s, log=log, clock=clock)
    return core, clock, log, published


def test_watchdog_fires_exactly_once_per_silence_and_rearms_on_feed():
    wd = DeadmanWatchdog(0.5)
    assert not wd.check(0.0)                 # nothing to stop before the first command
    assert wd.feed(1.0) is True              # first command = "resumed"
    assert wd.feed(1.2) is False
    assert not wd.check(1.69)
    assert wd.seconds_until_expiry(1.5) == pytest.approx(0.2)
    assert wd.check(1.70)
    assert not wd.check(1.8) and not wd.check(10.0)
    assert wd.feed(11.0) is True
    assert wd.check(11.5)


def test_watchdog_rejects_a_non_positive_timeout():
    with pytest.raises(ValueError):
        DeadmanWatchdog(0.0)


def test_robot_stops_once_when_cmd_vel_stops_and_resumes_on_the_next_command():
    core, clock, log, published = make()
    core.on_twist(0.3, 0.0, 0.1)
    assert published == [Command(0.3, 0.0, 0.1)]
    clock.t += 0.3
    core.on_twist(0.3, 0.0, 0.1)
    clock.t += 0.49
    core.tick()
    assert published[-1] != STOP             # 0.49 s of silence: still driving
    clock.t += 0.01
    core.tick()
    assert published[-1] == STOP             # 0.5 s: stopped
    for _ in range(20):                      # silence goes on: no more stops, no more log lines
        clock.t += 0.1
        core.tick()
    assert published.count(STOP) == 1
    assert log.count("warn", "no /cmd_vel for 0.50 s") == 1
    core.on_twist(0.2, 0.0, 0.0)
    assert published[-1] == Command(0.2, 0.0, 0.0)
    assert core.timeouts == 1


def test_tick_sleeps_until_the_deadline_not_longer_and_never_zero():
    core, clock, _, _ = make(timeout_s=0.5)
    assert core.tick() == pytest.approx(MAX_TICK_SLEEP_S)   # idle: relaxed polling
    core.on_twist(0.1, 0.0, 0.0)
    clock.t += 0.46
    assert core.tick() == pytest.approx(0.04)
    clock.t += 0.04
    assert core.tick() > 0.0


def test_non_finite_commands_are_rejected_and_stop_the_motors_with_a_throttled_error():
    core, clock, log, published = make()
    core.on_twist(0.4, 0.0, 0.0)
    for bad in ((math.nan, 0, 0), (0, math.inf, 0), (0, 0, -math.inf), (0.1, 0, 0, math.nan)):
        clock.t += 0.05
        assert core.on_twist(*bad) is None
    assert published == [Command(0.4, 0, 0), STOP]       # one stop, no NaN ever sent
    assert log.count("error", "non-finite") == 1           # throttled (2 s)
    clock.t += 2.5
    core.on_twist(math.nan, 0, 0)
    assert log.count("error", "non-finite") == 2
    assert core.rejected == 5
    assert core.on_twist(0.2, 0.0, 0.0) == Command(0.2, 0.0, 0.0)   # valid again: drives


def test_commands_are_clamped_to_the_limits_keeping_linear_y():
    core, _, _, published = make()
    core.limits = Limits(vx_mps=1.0, vy_mps=0.5, wz_radps=2.0)
    core.on_twist(3.0, -0.8, 7.0)
    assert published[-1] == Command(1.0, -0.5, 2.0)


def test_keepalive_resends_the_live_command_and_stops_after_the_timeout():
    core, clock, _, published = make(timeout_s=0.5, keepalive_s=0.1)
    core.on_twist(0.25, 0.1, 0.0)
    for i in range(1, 5):
        clock.t = 100.0 + i * 0.1
        core.tick()
    assert published == [Command(0.25, 0.1, 0.0)] * 5
    clock.t = 100.0 + 5 * 0.1
    core.tick()
    assert published[-1] == STOP
    n = len(published)
    clock.t += 1.0
    core.tick()
    assert len(published) == n               # no keepalive of a stopped robot


def test_shutdown_stops_turns_lights_off_and_ignores_later_commands():
    calls = []

    class RecordingDriver(NoneDriver):
        def set_command(self, cmd):
            calls.append(("cmd", cmd))

        def stop(self):
            calls.append(("stop",))

        def set_led(self, r, g, b):
            calls.append(("led", r, g, b))
            return True

        def close(self):
            calls.append(("close",))

    core = MotorController(RecordingDriver(log=Log()), log=Log(), clock=Clock())
    core.on_twist(0.5, 0.0, 0.0)
    core.shutdown()
    core.shutdown()
    assert calls == [("cmd", Command(0.5, 0.0, 0.0)), ("stop",), ("led", 0, 0, 0), ("close",)]
    assert core.on_twist(0.5, 0.0, 0.0) is None


@pytest.mark.parametrize("rgba, expected", [
    ((1.0, 0.0, 0.0), (255, 0, 0)),          # ROS convention 0..1
    ((0.0, 0.5, 1.0), (0, 128, 255)),
    ((255.0, 128.0, 0.0), (255, 128, 0)),    # 0..255 as Yahboom's tools send
    ((300.0, -5.0, 2.0), (255, 0, 2)),
])
def test_led_colours_accept_both_scales(rgba, expected):
    assert led_to_rgb255(*rgba) == expected


def test_led_with_nan_is_refused():
    with pytest.raises(ValueError):
        led_to_rgb255(math.nan, 0, 0)


def test_a_stop_that_raises_is_retried_on_every_tick_until_it_goes_through():
    failures = [2]
    stops = []

    class FlakyDriver(NoneDriver):
        def set_command(self, cmd):
            pass

        def stop(self):
            if failures[0]:
                failures[0] -= 1
                raise OSError("I2C bus busy")
            stops.append(True)

    clock, log = Clock(), Log()
    core = MotorController(FlakyDriver(log=Log()), log=log, clock=clock)
    core.on_twist(0.5, 0.0, 0.0)
    clock.t += 0.5
    core.tick()                      # timeout: the stop raises
    assert stops == [] and log.count("error", "failed to stop") == 1
    clock.t += 0.1
    core.tick()                      # raises again
    clock.t += 0.1
    core.tick()                      # goes through
    assert stops == [True]
    clock.t += 0.1
    core.tick()
    assert stops == [True]           # and only once


def test_none_driver_moves_nothing_and_logs_at_most_once_a_second():
    clock, log = Clock(), Log()
    core = MotorController(NoneDriver(log=log, clock=clock), log=Log(), clock=clock)
    for _ in range(30):                     # 1.5 s of commands at 20 Hz
        core.on_twist(0.2, 0.0, 0.1)
        clock.t += 0.05
    would = [m for lvl, m in log.lines if "would drive" in m]
    assert len(would) == 2
    assert "left=0.100 right=0.300" in would[0]
    assert core.driver.last == Command(0.2, 0.0, 0.1)


def test_valid_and_nan_commands_alternating_at_1_khz_log_a_few_lines_not_thousands():
    core, clock, log, published = make()
    for i in range(10000):                   # 10 s at 1 kHz
        clock.t += 0.001
        if i % 2:
            core.on_twist(float("nan"), 0.0, 0.0)
        else:
            core.on_twist(0.3, 0.0, 0.1)
        core.tick()
    assert core.rejected == 5000 and core.commands == 5000
    print("%d log lines for 10 s of alternating valid/NaN commands" % len(log.lines))
    assert log.count("info", "driving") <= 6      # once per 2 s at most
    assert log.count("error", "non-finite") <= 6
    assert len(log.lines) <= 12


def test_start_zeroes_the_motors():
    core, clock, log, published = make()
    core.start()
    assert published and published[-1] == STOP
    assert log.count("info", "zeroed at start") == 1
