"""The MQTT intake of the follow-me nodes: rate limit, decode, and counts of what was dropped.

A flood on `robot/control` (someone publishing thousands of messages a second) must neither
keep the node busy decoding nor hide among normal traffic. CommandIntake lets through at most
rate_per_s messages a second (a token bucket holding burst messages; the vision side sends one
per camera frame, ~15 a second); the others are counted and dropped without decoding, except
those that name "emergency_stop", which are always decoded and obeyed. Every drop is counted by
kind, and report(now_s) gives one log line with the counts per report_period_s while there are
drops, so a flood is seen in the log with its size instead of vanishing silently.
"""
import time

from . import protocol

RATE_LIMITED = "rate_limited"
TOO_LARGE = "too_large"
TOO_DEEP = "too_deep"
INVALID = "invalid"
DROP_KINDS = (RATE_LIMITED, TOO_LARGE, TOO_DEEP, INVALID)

_ESTOP_MARK = protocol.EMERGENCY_STOP.encode("ascii")


class CommandIntake(object):
    """admit(payload, now_s) -> protocol.Command, protocol.ProtocolError, or None (rate-limited).

    rate_per_s: messages a second let through on average (0: no limit); burst: how many may
    arrive at once; max_bytes / max_depth: see protocol.decode; report_period_s: at most one
    summary line this often.
    """

    def __init__(self, rate_per_s=100.0, burst=50, max_bytes=protocol.MAX_PAYLOAD_BYTES,
                 max_depth=protocol.MAX_DEPTH, report_period_s=2.0, clock=time.monotonic):
        self.rate_per_s = float(rate_per_s)
        self.burst = float(max(burst, 1))
        self.max_bytes = int(max_bytes)
        self.max_depth = int(max_depth)
        self.report_period_s = float(report_period_s)
        self._tokens = self.burst
        self._refill_s = None
        self.received = 0
        self.dropped = dict((k, 0) for k in DROP_KINDS)   # totals since start
        self._window = dict((k, 0) for k in DROP_KINDS)   # since the last report
        self._window_received = 0
        self._window_start_s = clock()

    @classmethod
    def from_params(cls, get_param):
        """From the nodes' ~mqtt_* intake parameters (get_param as in MqttLink.from_params)."""
        return cls(
            rate_per_s=get_param("~mqtt_rate_limit_per_s", 100.0, float, 0.0),
            burst=get_param("~mqtt_rate_burst", 50, int, 1),
            max_bytes=get_param("~mqtt_max_payload_bytes", protocol.MAX_PAYLOAD_BYTES, int, 64),
            max_depth=get_param("~mqtt_max_depth", protocol.MAX_DEPTH, int, 1, 64),
            report_period_s=get_param("~log_throttle_s", 2.0, float, 0.0))

    def _take_token(self, now_s):
        if self.rate_per_s <= 0.0:
            return True
        if self._refill_s is not None:
            self._tokens = min(self.burst, self._tokens + (now_s - self._refill_s) * self.rate_per_s)
        self._refill_s = now_s
        if self._tokens >= 1.0:
            self._tokens -= 1.0
            return True
        return False

    def _drop(self, kind):
        self.dropped[kind] += 1
        self._window[kind] += 1

    def admit(self, payload, now_s):
        if isinstance(payload, str):
            payload = payload.encode("utf-8", "replace")
        self.received += 1
        self._window_received += 1
        if not self._take_token(now_s) and _ESTOP_MARK not in bytes(payload[:self.max_bytes]):
            self._drop(RATE_LIMITED)
            return None
        cmd = protocol.decode(payload, self.max_bytes, self.max_depth)
        if isinstance(cmd, protocol.ProtocolError):
            self._drop(TOO_LARGE if cmd.reason.startswith("too large")
                       else TOO_DEEP if cmd.reason.startswith("too deep") else INVALID)
        return cmd

    def report(self, now_s):
        """One line with the drop counts since the last line, when there were drops and
        report_period_s has passed; None otherwise."""
        if now_s - self._window_start_s < self.report_period_s:
            return None
        dropped = sum(self._window.values())
        line = None
        if dropped:
            line = "MQTT intake: %d of %d messages dropped in the last %.1f s (%s)" % (
                dropped, self._window_received, now_s - self._window_start_s,
                ", ".join("%s %d" % (k.replace("_", " "), self._window[k])
                          for k in DROP_KINDS if self._window[k]))
            if self._window[RATE_LIMITED]:
                line += "; limit %.0f messages/s, emergency_stop always let through" % self.rate_per_s
        self._window = dict((k, 0) for k in DROP_KINDS)
        self._window_received = 0
        self._window_start_s = now_s
        return line

    def counts(self):
        """Totals since start, for ~status."""
        out = dict(self.dropped)
        out["received"] = self.received
        return out
