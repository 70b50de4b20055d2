"""CSV logs of the follower: commands and the LiDAR front distance, for later analysis
(src/workshop/docs/follow_me.md).

Two files per run in log_dir, named with the start time:
    follow_me_commands_<YYYYmmdd-HHMMSS>.csv  one row per MQTT message (accepted or not)
    follow_me_control_<YYYYmmdd-HHMMSS>.csv   one row per 10 Hz control step
tools/plot_follow_me_logs.py reads them (trajectory from odometry when it was logged, else
dead reckoning of the commanded velocities; front distance over time).
"""
import csv
import math
import os
import time

COMMAND_COLUMNS = ("t_s", "command", "angle_deg", "accepted", "note")
CONTROL_COLUMNS = ("t_s", "state", "vx_mps", "vy_mps", "wz_rad_s", "d_front_m", "front_blocked",
                   "left_blocked", "right_blocked", "odom_x_m", "odom_y_m", "odom_yaw_rad",
                   "voltage_v", "reason")


def _cell(value):
    if value is None:
        return ""
    if isinstance(value, bool):
        return int(value)
    if isinstance(value, float):
        return "%.4f" % value if math.isfinite(value) else str(value)
    return value


class CsvLog(object):
    """One CSV file with a fixed header; rows are dicts; flushed every flush_every rows."""

    def __init__(self, path, columns, flush_every=10):
        directory = os.path.dirname(path)
        if directory:
            os.makedirs(directory, exist_ok=True)
        self.path = path
        self.columns = tuple(columns)
        self._file = open(path, "w", newline="")
        self._writer = csv.writer(self._file)
        self._writer.writerow(self.columns)
        self._flush_every = max(1, int(flush_every))
        self._pending = 0
        self.rows = 0

    def write(self, **row):
        if self._file is None:
            return
        self._writer.writerow([_cell(row.get(c)) for c in self.columns])
        self.rows += 1
        self._pending += 1
        if self._pending >= self._flush_every:
            self._file.flush()
            self._pending = 0

    def close(self):
        if self._file is not None:
            self._file.close()
            self._file = None


class NullLog(object):
    """Stands in when the log folder cannot be written: the robot must not stop for that."""

    path = None
    rows = 0

    def write(self, **row):
        pass

    def close(self):
        pass


def open_run_logs(log_dir, stamp=None):
    """(commands CsvLog, control CsvLog) for a new run in log_dir."""
    stamp = stamp or time.strftime("%Y%m%d-%H%M%S")
    commands = CsvLog(os.path.join(log_dir, "follow_me_commands_%s.csv" % stamp), COMMAND_COLUMNS, 1)
    control = CsvLog(os.path.join(log_dir, "follow_me_control_%s.csv" % stamp), CONTROL_COLUMNS, 10)
    return commands, control


def read_rows(path):
    """The rows of a log as dicts of strings (for the plot tool and tests)."""
    with open(path, newline="") as f:
        return list(csv.DictReader(f))
