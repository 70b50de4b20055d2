"""The follow-me MQTT intake: payload size and nesting limits checked before json.loads, the
rate limit that still lets every emergency_stop through, and the drop counts it reports."""
import json
import sys

from workshop.follow_me import protocol
from workshop.follow_me.intake import CommandIntake


class FakeClock(object):
    def __init__(self):
        self.t = 100.0

    def __call__(self):
        return self.t


def test_two_kilobytes_of_nested_brackets_are_refused_without_recursion_error():
    bomb = b"[" * 2000 + b"]" * 2000
    assert len(bomb) < protocol.MAX_PAYLOAD_BYTES
    # The plain parser would blow the stack: that is the attack.
    limit = sys.getrecursionlimit()
    try:
        sys.setrecursionlimit(1000)
        try:
            json.loads(bomb.decode())
            parsed = True
        except RecursionError:
            parsed = False
    finally:
        sys.setrecursionlimit(limit)
    assert not parsed
    err = protocol.decode(bomb)
    assert isinstance(err, protocol.ProtocolError) and err.reason.startswith("too deep")
    err = protocol.decode(b'{"command": "stop", "x": ' + b'{"a": ' * 3000 + b'1' + b'}' * 3001)
    assert isinstance(err, protocol.ProtocolError)  # too large or too deep, never an exception


def test_brackets_inside_strings_do_not_count_as_nesting():
    payload = json.dumps({"command": "stop", "note": "[[[[[[[[[[[[{{{{{{{{ \\\" [[["}).encode()
    assert protocol.decode(payload) == protocol.Command("stop")
    assert protocol.nesting_depth('{"a": [[1]]}', 8) == 3


def test_payloads_over_the_size_limit_are_refused_before_parsing():
    big = json.dumps({"command": "forward", "angle": 0, "pad": "x" * 5000}).encode()
    err = protocol.decode(big)
    assert isinstance(err, protocol.ProtocolError) and err.reason.startswith("too large")
    assert protocol.decode(big, max_bytes=10000) == protocol.Command("forward", 0)


def test_rate_limit_drops_the_flood_but_never_an_emergency_stop_and_reports_counts():
    clock = FakeClock()
    intake = CommandIntake(rate_per_s=100.0, burst=50, report_period_s=2.0, clock=clock)
    fwd = protocol.encode("forward", 0)
    passed = sum(1 for _ in range(20000) if intake.admit(fwd, clock.t) is not None)
    assert passed == 50  # the burst, no time has passed
    assert intake.admit(protocol.encode("emergency_stop"), clock.t) == protocol.Command("emergency_stop")
    assert intake.admit(b"[" * 3000, clock.t) is None  # rate-limited before even a look
    assert intake.report(clock.t + 1.0) is None  # not before the period
    clock.t += 2.0
    line = intake.report(clock.t)
    assert "19951 of 20002 messages dropped" in line and "rate limited 19951" in line
    assert intake.report(clock.t + 2.0) is None  # nothing dropped since
    # a second later 100 more are let through
    t = clock.t + 3.0
    assert sum(1 for _ in range(500) if intake.admit(fwd, t) is not None) == 50
    t += 1.0
    assert sum(1 for _ in range(500) if intake.admit(fwd, t) is not None) == 50  # burst caps the refill
    counts = intake.counts()
    assert counts["received"] == 21002 and counts["rate_limited"] == 19951 + 900


def test_too_deep_and_too_large_are_counted_by_kind():
    clock = FakeClock()
    intake = CommandIntake(rate_per_s=0.0, clock=clock)
    assert isinstance(intake.admit(b"[" * 1500, clock.t), protocol.ProtocolError)
    assert isinstance(intake.admit(b"x" * 5000, clock.t), protocol.ProtocolError)
    assert isinstance(intake.admit(b"{nope", clock.t), protocol.ProtocolError)
    clock.t += 5.0
    line = intake.report(clock.t)
    assert "3 of 3 messages dropped" in line
    assert "too large 1" in line and "too deep 1" in line and "invalid 1" in line


def test_text_payloads_are_handled_like_bytes():
    intake = CommandIntake(rate_per_s=1.0, burst=1)
    assert intake.admit('{"command": "stop"}', 0.0) == protocol.Command("stop")
    assert intake.admit('{"command": "stop"}', 0.0) is None
    assert intake.admit('{"command": "emergency_stop"}', 0.0) == protocol.Command("emergency_stop")
