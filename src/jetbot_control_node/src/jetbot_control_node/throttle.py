"""Log throttling for ROS-free code: the node passes a plain `log(level, message)` callable
(levels "debug", "info", "warn", "error"); repeated messages are limited per key so a dead port or
a stream of bad commands gives a readable log instead of one line per attempt."""
import time


def print_log(level, message):
    """Fallback logger for code used outside a node (tests, the fake board)."""
    print("[%s] %s" % (level, message))


class LogThrottle(object):
    def __init__(self, log=print_log, clock=time.monotonic):
        self._log = log or print_log
        self._clock = clock
        self._last_s = {}
        self.suppressed = {}   # key -> messages swallowed since it last logged

    def __call__(self, level, message, key=None, period_s=None):
        """Log `message`; with key and period_s, at most once per period_s for that key."""
        if key is not None and period_s is not None:
            now = self._clock()
            last = self._last_s.get(key)
            if last is not None and now - last < period_s:
                self.suppressed[key] = self.suppressed.get(key, 0) + 1
                return False
            self._last_s[key] = now
            skipped = self.suppressed.pop(key, 0)
            if skipped:
                message = "%s (%d similar messages suppressed)" % (message, skipped)
        self._log(level, message)
        return True

    def reset(self, key):
        """Next message for key logs at once (e.g. after the problem went away)."""
        self._last_s.pop(key, None)
        self.suppressed.pop(key, None)
