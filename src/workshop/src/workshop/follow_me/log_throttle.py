"""Throttled log lines keyed by kind: one line per kind per period, with a count of the
repeats that were held back, so a flood of bad messages neither floods the log nor hides a new
kind of problem."""
import time


class LogThrottle(object):
    def __init__(self, period_s=2.0, clock=time.monotonic):
        self.period_s = float(period_s)
        self._clock = clock
        self._last = {}        # key -> time of the last line
        self._suppressed = {}  # key -> repeats held back since

    def __call__(self, key, text):
        """The text to log now (with the held-back count), or None to stay quiet."""
        now = self._clock()
        last = self._last.get(key)
        if last is not None and now - last < self.period_s:
            self._suppressed[key] = self._suppressed.get(key, 0) + 1
            return None
        self._last[key] = now
        held = self._suppressed.pop(key, 0)
        return text if not held else "%s (%d similar in the last %.0f s)" % (text, held, now - last)
