"""Throttled log lines keyed by kind, for ROS-free code and nodes alike.

One line per key per period, with a count of the repeats held back, so a flood of bad messages
(a dead port, a stream of bad commands) neither floods the log nor hides a new kind of problem.
Two ways to use it:

    throttle = LogThrottle(log)              # log(level, message); levels debug/info/warn/error
    throttle("warn", "cannot open /dev/ttyUSB0", key="open", period_s=5.0)   # logs or stays quiet

    throttle = LogThrottle(period_s=2.0)     # the caller logs the returned text itself
    line = throttle.text("bad_box", "bad box in /detections/info")          # text or None
"""
import time


def print_log(level, message):
    """Fallback logger for code used outside a node (tests, the fake board)."""
    print("[%s] %s" % (level, message))


class LogThrottle(object):
    def __init__(self, log=print_log, clock=time.monotonic, period_s=None):
        self._log = log or print_log
        self._clock = clock
        self.period_s = None if period_s is None else float(period_s)
        self._last_s = {}
        self.suppressed = {}   # key -> messages held back since it last logged

    def text(self, key, message, period_s=None):
        """message (with the held-back count) when key may log now, else None."""
        period_s = self.period_s if period_s is None else period_s
        now = self._clock()
        last = self._last_s.get(key)
        if last is not None and period_s is not None and now - last < period_s:
            self.suppressed[key] = self.suppressed.get(key, 0) + 1
            return None
        self._last_s[key] = now
        held = self.suppressed.pop(key, 0)
        if held:
            message = "%s (%d similar messages in the last %.0f s)" % (message, held, now - last)
        return message

    def __call__(self, level, message, key=None, period_s=None):
        """Log `message`; with a key, at most once per period_s (or the default period) for it.
        Returns True when it was logged."""
        if key is not None:
            message = self.text(key, message, period_s)
            if message is None:
                return False
        self._log(level, message)
        return True

    def reset(self, key):
        """Next message for key logs at once (e.g. after the problem went away)."""
        self._last_s.pop(key, None)
        self.suppressed.pop(key, None)
