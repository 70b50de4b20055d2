"""The controller core, ROS-free: Twist components in, sanitised commands to a driver out, with
the deadman watchdog. jetbot_controller.py only wires ROS topics to these methods.

    start()        zero the motors (a respawned controller must not leave the wheels turning
                   on the last PWM or motion command its killed predecessor sent)
    on_twist(...)  a /cmd_vel message: NaN/inf -> rejected, motors stopped, throttled error;
                   else clamped to the limits and sent; feeds the watchdog
    tick()         call repeatedly; returns how long to sleep before the next call. Stops the
                   motors once (one log line) when commands stop for cmd_timeout_s; re-sends the
                   live command for drivers that need a keepalive
    on_led / on_buzzer   light bar and buzzer inputs
    shutdown()     motors stopped, lights off, hardware released; later commands are ignored

All times are time.monotonic() seconds (injectable as `clock`): the deadman must not depend on
ROS time, which may be simulated or jump.
"""
import threading
import time

from .drivers import STOP, Command
from .mixing import clamp, is_finite_twist
from morbot_common.log_throttle import LogThrottle
from .watchdog import DeadmanWatchdog

MAX_TICK_SLEEP_S = 0.1     # upper bound so the node notices shutdown promptly
MIN_TICK_SLEEP_S = 0.002   # lower bound: never spin


class Limits(object):
    """Largest |value| passed to the driver per axis: vx, vy in m/s, wz in rad/s (for the JetBot
    drivers the workshop's motor units; the mixing clamps the wheels to [-1, 1] anyway).
    Defaults are the ROSMASTER X3's limits."""

    def __init__(self, vx_mps=1.0, vy_mps=1.0, wz_radps=5.0):
        self.vx_mps, self.vy_mps, self.wz_radps = vx_mps, vy_mps, wz_radps

    def apply(self, vx, vy, wz):
        return Command(clamp(vx, -self.vx_mps, self.vx_mps), clamp(vy, -self.vy_mps, self.vy_mps),
                       clamp(wz, -self.wz_radps, self.wz_radps))


def led_to_rgb255(r, g, b):
    """std_msgs/ColorRGBA components -> 0..255 ints. All three <= 1.0 means the ROS convention
    (0..1, scaled by 255); otherwise the values are taken as 0..255. Raises ValueError on NaN/inf."""
    if not is_finite_twist(r, g, b):
        raise ValueError("colour (%r, %r, %r) is not finite" % (r, g, b))
    scale = 255.0 if max(r, g, b) <= 1.0 else 1.0
    return tuple(int(round(clamp(c * scale, 0.0, 255.0))) for c in (r, g, b))


class MotorController(object):
    def __init__(self, driver, cmd_timeout_s=0.5, limits=None, log=None, clock=time.monotonic,
                 error_period_s=2.0):
        self.driver = driver
        self.watchdog = DeadmanWatchdog(cmd_timeout_s)
        self.limits = limits or Limits()
        self._log = LogThrottle(log, clock)
        self._clock = clock
        self._error_period_s = error_period_s
        self._lock = threading.RLock()
        self._next_keepalive_s = None
        self._closed = False
        self._stop_pending = False
        self.current = STOP
        self.commands = 0
        self.rejected = 0
        self.timeouts = 0

    def start(self):
        """Motors to zero at start-up."""
        with self._lock:
            self._stop()
        self._log("info", "motors zeroed at start (driver %s)" % self.driver.name)

    # -- inputs -------------------------------------------------------------------------------
    def on_twist(self, linear_x, linear_y, angular_z, *others):
        """One /cmd_vel. `others`: the remaining Twist components (linear.z, angular.x,
        angular.y), unused but checked: a message with NaN anywhere is not trusted.
        Returns the Command sent, or None if rejected."""
        now = self._clock()
        with self._lock:
            if self._closed:
                return None
            if not is_finite_twist(linear_x, linear_y, angular_z, *others):
                self.rejected += 1
                self._log("error", "rejected /cmd_vel with a non-finite value (linear.x=%r "
                          "linear.y=%r angular.z=%r others=%r): motors stopped"
                          % (linear_x, linear_y, angular_z, others), key="nan",
                          period_s=self._error_period_s)
                if self.watchdog.armed or self.current != STOP:
                    self._stop()
                return None
            cmd = self.limits.apply(float(linear_x), float(linear_y), float(angular_z))
            if self.watchdog.feed(now):
                # A change of state (stopped -> driving); throttled so that valid and NaN
                # commands alternating fast give a line every few seconds, not one per message.
                self._log("info", "driving: /cmd_vel received (vx=%.3f vy=%.3f wz=%.3f)" % cmd,
                          key="driving", period_s=self._error_period_s)
            self.current = cmd
            self.commands += 1
            self.driver.set_command(cmd)
            if self.driver.keepalive_period_s:
                self._next_keepalive_s = now + self.driver.keepalive_period_s
            return cmd

    def on_led(self, r, g, b):
        try:
            rgb = led_to_rgb255(r, g, b)
        except ValueError as exc:
            self._log("warn", "ignoring /led: %s" % exc, key="led", period_s=self._error_period_s)
            return None
        with self._lock:
            if self._closed:
                return None
            if not self.driver.set_led(*rgb):
                self._log("info", "driver %s has no light bar: /led ignored" % self.driver.name,
                          key="noled", period_s=60.0)
                return None
        return rgb

    def on_buzzer(self, duration_ms):
        with self._lock:
            if self._closed:
                return None
            if not self.driver.beep(int(duration_ms)):
                self._log("info", "driver %s has no buzzer: /buzzer ignored" % self.driver.name,
                          key="nobuzzer", period_s=60.0)
                return None
        return int(duration_ms)

    # -- timer --------------------------------------------------------------------------------
    def tick(self):
        """Watchdog and keepalive. Returns the seconds to sleep before the next tick."""
        now = self._clock()
        with self._lock:
            if self._closed:
                return MAX_TICK_SLEEP_S
            if self._stop_pending and not self.watchdog.armed:
                self._try_stop()
            if self.watchdog.check(now):
                self.timeouts += 1
                self._log("warn", "no /cmd_vel for %.2f s: motors stopped (the next command "
                          "resumes)" % self.watchdog.timeout_s)
                self._stop()
            elif self.watchdog.armed and self._next_keepalive_s is not None \
                    and now >= self._next_keepalive_s:
                self.driver.refresh()
                self._next_keepalive_s = now + self.driver.keepalive_period_s
            wake = [now + MAX_TICK_SLEEP_S]
            if self.watchdog.armed:
                wake.append(self.watchdog.deadline_s())
                if self._next_keepalive_s is not None:
                    wake.append(self._next_keepalive_s)
        return clamp(min(wake) - now, MIN_TICK_SLEEP_S, MAX_TICK_SLEEP_S)

    def _stop(self):
        self.watchdog.disarm()
        self.current = STOP
        self._next_keepalive_s = None
        self._stop_pending = True
        self._try_stop()

    def _try_stop(self):
        # A driver that raises while stopping (a bug, a dying publisher) must not leave the robot
        # driving: the stop is retried on every tick until it goes through.
        try:
            self.driver.stop()
            self._stop_pending = False
        except Exception as exc:
            self._log("error", "driver %s failed to stop (%r); retrying" % (self.driver.name, exc),
                      key="stopfail", period_s=self._error_period_s)

    # -- end ------------------------------------------------------------------------------------
    def shutdown(self):
        """Stop the motors, lights off, release the hardware. Safe to call twice."""
        with self._lock:
            if self._closed:
                return
            self._closed = True
            self._stop()
            lights = self.driver.set_led(0, 0, 0)
            self.driver.close()
        self._log("info", "shut down: motors stopped" + (", lights off" if lights else ""))
