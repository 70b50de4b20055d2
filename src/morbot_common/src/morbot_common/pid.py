"""A PID controller with an output clamp, anti-windup and careful dt handling (ROS-free).

    pid = PID(kp=0.005, ki=0.0, kd=0.0, output_limit=0.5)
    u = pid.update(error, dt_s=0.033)      # or pid.update(error, now_s=time.monotonic())

Units are the caller's: the output has the units of kp * error. Conventions:
- output = kp * e + ki * integral(e dt) + kd * de/dt, then clamped to [output_min, output_max].
- Anti-windup by conditional integration: while the output is saturated, the integral only
  changes in the direction that brings the output back inside the clamp; it is also bounded
  by integral_limit (in units of the integral of the error, e.g. px*s) when one is given.
- dt: the first update after construction or reset() has no dt, so it is P-only (no integral
  step, derivative 0). An update whose dt is not finite, is <= 0 or exceeds max_dt_s (a stall,
  a paused sensor) also skips the integral step and the derivative, and restarts the
  derivative memory, so a long gap never produces a derivative spike or a big integral jump.
- A non-finite error raises ValueError: the caller decides what a bad measurement means
  (in our nodes: stop the robot), the controller state is left untouched.
"""
import math


class PID:
    """Discrete PID controller; see the module docstring for the conventions."""

    def __init__(self, kp, ki=0.0, kd=0.0, output_limit=None, output_min=None, output_max=None,
                 integral_limit=None, max_dt_s=1.0, output_limits=None):
        """kp, ki, kd: gains. output_limit: symmetric clamp |u| <= output_limit (None = none);
        output_min/output_max override either side; output_limits=(min, max) is the same as a
        pair (either may be None), as simple_pid spells it. integral_limit: |integral| bound
        (None = none). max_dt_s: longer gaps between updates count as a restart (seconds)."""
        if output_limits is not None:
            output_min, output_max = output_limits
        for name, value in (("kp", kp), ("ki", ki), ("kd", kd)):
            if not _finite(value):
                raise ValueError("PID gain %s=%r is not a finite number" % (name, value))
        self.kp, self.ki, self.kd = float(kp), float(ki), float(kd)
        low = -abs(output_limit) if output_limit is not None else -math.inf
        high = abs(output_limit) if output_limit is not None else math.inf
        if output_min is not None:
            low = float(output_min)
        if output_max is not None:
            high = float(output_max)
        if low > high:
            raise ValueError("PID output_min %r is above output_max %r" % (low, high))
        self.output_min, self.output_max = low, high
        self.integral_limit = abs(integral_limit) if integral_limit is not None else None
        self.max_dt_s = float(max_dt_s)
        self.reset()

    def reset(self):
        """Forgets the integral, the previous error and the time base (e.g. after a stop)."""
        self.integral = 0.0
        self._prev_error = None
        self._prev_time_s = None
        self.last_output = 0.0
        self.last_terms = (0.0, 0.0, 0.0)

    def update(self, error, dt_s=None, now_s=None):
        """One control step. error: setpoint - measurement. Give either dt_s (seconds since the
        previous update) or now_s (a monotonic clock in seconds); with neither, the step is
        P-only. Returns the clamped output."""
        if not _finite(error):
            raise ValueError("PID error %r is not a finite number" % (error,))
        error = float(error)
        if dt_s is None and now_s is not None:
            dt_s = None if self._prev_time_s is None else now_s - self._prev_time_s
            self._prev_time_s = now_s
        dt_ok = dt_s is not None and _finite(dt_s) and 0.0 < dt_s <= self.max_dt_s

        p_term = self.kp * error
        d_term = 0.0
        if dt_ok and self._prev_error is not None:
            d_term = self.kd * (error - self._prev_error) / dt_s

        integral = self.integral
        if dt_ok and self.ki != 0.0:
            candidate = integral + error * dt_s
            if self.integral_limit is not None:
                candidate = max(-self.integral_limit, min(self.integral_limit, candidate))
            raw = p_term + self.ki * candidate + d_term
            # Conditional integration: accept the step unless it pushes further into saturation.
            push = self.ki * (candidate - integral)
            if (raw > self.output_max and push > 0.0) or (raw < self.output_min and push < 0.0):
                candidate = integral
            integral = candidate
        self.integral = integral
        # After a bad dt the derivative restarts from this error (no spike on the next step).
        self._prev_error = error
        i_term = self.ki * self.integral
        output = p_term + i_term + d_term
        output = max(self.output_min, min(self.output_max, output))
        self.last_terms = (p_term, i_term, d_term)
        self.last_output = output
        return output


def _finite(value):
    """True for a finite real number (numpy scalars included), False for NaN, inf, None, bool."""
    if isinstance(value, bool):
        return False
    try:
        return math.isfinite(float(value))
    except (TypeError, ValueError):
        return False
