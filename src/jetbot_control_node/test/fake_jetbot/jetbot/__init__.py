"""Stand-in for NVIDIA's `jetbot` package, for tests on machines without a MotorHAT.

The controller test puts this directory first on PYTHONPATH; `jetbot.Robot` then appends one
JSON line per call to the file named by $FAKE_JETBOT_LOG:
    {"t": time.monotonic(), "call": "set_motors", "left": 0.32, "right": 0.6}
(same signature as the real jetbot.Robot.set_motors(left_speed, right_speed), values in [-1, 1]).
"""
import json
import os
import time


class Robot(object):
    def __init__(self, *args, **kwargs):
        self._path = os.environ["FAKE_JETBOT_LOG"]
        self._record("init")

    def _record(self, call, **values):
        entry = dict(t=time.monotonic(), call=call, **values)
        with open(self._path, "a") as f:
            f.write(json.dumps(entry) + "\n")

    def set_motors(self, left_speed, right_speed):
        self._record("set_motors", left=left_speed, right=right_speed)

    def stop(self):
        self._record("stop")
