"""morbot_common.log_throttle: one line per key per period, with the count held back."""
from morbot_common.log_throttle import LogThrottle


class Clock:
    def __init__(self):
        self.now = 0.0

    def __call__(self):
        return self.now


def test_a_flood_gives_one_line_per_period_with_the_count_held_back():
    lines, clock = [], Clock()
    throttle = LogThrottle(lambda level, text: lines.append((level, text)), clock)
    for i in range(10):
        clock.now = i * 0.5
        throttle("warn", "port gone", key="open", period_s=2.0)
    throttle("error", "other problem", key="other", period_s=2.0)   # a new kind logs at once
    assert lines[0] == ("warn", "port gone")
    assert lines[1] == ("warn", "port gone (3 similar messages in the last 2 s)")
    assert len([t for _, t in lines if t.startswith("port gone")]) == 3
    assert lines[-1] == ("error", "other problem")
    throttle.reset("open")
    assert throttle("warn", "port gone", key="open", period_s=2.0)


def test_text_mode_returns_the_line_for_the_caller_to_log():
    clock = Clock()
    throttle = LogThrottle(clock=clock, period_s=2.0)
    assert throttle.text("box", "bad box") == "bad box"
    clock.now = 1.0
    assert throttle.text("box", "bad box") is None
    clock.now = 2.5
    assert throttle.text("box", "bad box") == "bad box (1 similar messages in the last 2 s)"
