"""Deadman watchdog, ROS-free and time-injected (every method takes `now_s`, a monotonic time
in seconds), so it is tested without sleeping.

The motors may only move while commands keep arriving: `feed()` on every valid command,
`check()` on a timer. `check()` reports the expiry exactly once per silence, so the controller
sends one stop and logs one line, not one per tick; the next `feed()` re-arms it.
"""


class DeadmanWatchdog(object):
    def __init__(self, timeout_s):
        if not timeout_s > 0:
            raise ValueError("cmd timeout must be > 0 s, got %r" % (timeout_s,))
        self.timeout_s = float(timeout_s)
        self._last_feed_s = None
        self._armed = False   # a command is live: expiry not yet reported

    def feed(self, now_s):
        """A valid command arrived. Returns True when this resumes after an expiry (or is the
        first command), so the caller can log "resumed" once."""
        resumed = not self._armed
        self._last_feed_s = now_s
        self._armed = True
        return resumed

    def disarm(self):
        """Forget the live command (it was rejected or the motors were stopped on purpose): no
        expiry will be reported until the next feed()."""
        self._armed = False

    def check(self, now_s):
        """True exactly once when no feed() came for timeout_s."""
        if self._armed and now_s - self._last_feed_s >= self.timeout_s:
            self._armed = False
            return True
        return False

    @property
    def armed(self):
        """True while a command is live (the motors may be moving)."""
        return self._armed

    def deadline_s(self):
        """Monotonic time at which check() will fire, or None while disarmed."""
        return self._last_feed_s + self.timeout_s if self._armed else None

    def seconds_until_expiry(self, now_s):
        """Time left before the stop (>= 0), or None while disarmed."""
        deadline = self.deadline_s()
        return None if deadline is None else max(0.0, deadline - now_s)
