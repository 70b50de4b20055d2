"""Helpers shared by the follow-me rostest nodes (not a test itself).

Real processes only: nodes are started from their devel wrappers in their own process group
and stopped by pid; mosquitto is the real broker on a free 127.0.0.1 port.
"""
import json
import math
import os
import re
import signal
import subprocess
import threading
import time
import unittest

import roslib.packages
import rospy
from geometry_msgs.msg import Twist
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import LaserScan
from std_msgs.msg import ColorRGBA
from vision_msgs.msg import Detection2D, Detection2DArray, ObjectHypothesisWithPose

from workshop.follow_me import protocol
from workshop.follow_me.mqtt_link import MqttLink


class CleanupOnFailedSetUp(unittest.TestCase):
    """A test case whose class set-up lives in _set_up(); when that fails half way (a broker or
    node started, the next one not), tearDownClass still runs, which unittest would skip."""

    @classmethod
    def setUpClass(cls):
        try:
            cls._set_up()
        except BaseException:
            cls.tearDownClass()
            raise


def artifacts_dir(*parts):
    root = os.environ.get("TEST_ARTIFACTS_DIR") or os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "artifacts")
    path = os.path.join(os.path.abspath(root), "follow_me", *parts)
    os.makedirs(path, exist_ok=True)
    return path


def start_node(pkg, node_type, name, log_path, **params):
    """Starts pkg/node_type as node `name` with private params; returns the Popen."""
    exe = roslib.packages.find_node(pkg, node_type)
    if not exe:
        raise RuntimeError("node %s/%s not found (run make setup)" % (pkg, node_type))
    args = [exe[0], "__name:=%s" % name] + ["_%s:=%s" % (k, v) for k, v in params.items()]
    log = open(log_path, "a")
    proc = subprocess.Popen(args, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    log.close()
    return proc


def stop_process(proc, sig=signal.SIGINT, timeout_s=5.0):
    """Stops a process group started by start_node (SIGINT, then SIGKILL)."""
    if proc is None or proc.poll() is not None:
        return
    try:
        os.killpg(proc.pid, sig)
        proc.wait(timeout_s)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    except ProcessLookupError:
        pass


class Recorder(object):
    """Keeps (monotonic time, message) of a topic."""

    def __init__(self, topic, msg_type):
        self.lock = threading.Lock()
        self.items = []
        self.sub = rospy.Subscriber(topic, msg_type, self._cb, queue_size=50)

    def _cb(self, msg):
        with self.lock:
            self.items.append((time.monotonic(), msg))

    def since(self, t0):
        with self.lock:
            return [(t, m) for t, m in self.items if t >= t0]

    def latest(self):
        with self.lock:
            return self.items[-1] if self.items else (None, None)


def wait_status(recorder, predicate, timeout_s):
    """Waits for a JSON ~status message (std_msgs/String) satisfying predicate; returns it."""
    deadline = time.monotonic() + timeout_s
    msg = None
    while time.monotonic() < deadline and not rospy.is_shutdown():
        _, msg = recorder.latest()
        if msg is not None:
            status = json.loads(msg.data)
            if predicate(status):
                return status
        time.sleep(0.05)
    raise AssertionError("no status satisfying the condition within %.0f s (last: %s)" % (
        timeout_s, None if msg is None else msg.data))


def twist_moving(msg, eps=1e-6):
    return abs(msg.linear.x) > eps or abs(msg.linear.y) > eps or abs(msg.angular.z) > eps


class CmdVel(Recorder):
    def __init__(self, topic="/cmd_vel"):
        Recorder.__init__(self, topic, Twist)

    def first_zero_after(self, t0):
        """Seconds from t0 to the first zero Twist after it (None if none)."""
        for t, m in self.since(t0):
            if not twist_moving(m):
                return t - t0
        return None

    def first_moving_after(self, t0):
        for t, m in self.since(t0):
            if twist_moving(m):
                return t - t0
        return None

    def wait_for(self, predicate, timeout_s):
        """Waits until a message after now satisfies predicate; returns seconds waited or None."""
        t0 = time.monotonic()
        while time.monotonic() - t0 < timeout_s and not rospy.is_shutdown():
            for t, m in self.since(t0):
                if predicate(m):
                    return t - t0
            time.sleep(0.02)
        return None


class Led(Recorder):
    def __init__(self, topic="/led"):
        Recorder.__init__(self, topic, ColorRGBA)

    def colour(self):
        _, m = self.latest()
        if m is None:
            return None
        rgb = (m.r, m.g, m.b)
        return {(0.0, 0.0, 1.0): "blue", (0.0, 1.0, 0.0): "green", (1.0, 0.0, 0.0): "red",
                (0.0, 0.0, 0.0): "off"}.get(tuple(float(c) for c in rgb), str(rgb))


class Rosout(Recorder):
    def __init__(self):
        Recorder.__init__(self, "/rosout", Log)

    def lines_from(self, node_name, t0=0.0):
        return [m.msg for t, m in self.since(t0) if m.name == node_name]

    def wait_line(self, node_name, text, t0, timeout_s=3.0):
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            for line in self.lines_from(node_name, t0):
                if text in line:
                    return line
            time.sleep(0.05)
        return None


class Periodic(object):
    """Calls fn() at rate_hz on a thread until stop()."""

    def __init__(self, fn, rate_hz):
        self._fn, self._period = fn, 1.0 / rate_hz
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def _run(self):
        while not self._stop.is_set() and not rospy.is_shutdown():
            self._fn()
            self._stop.wait(self._period)

    def stop(self):
        self._stop.set()
        self._thread.join(2.0)


def clear_scan(front_m=5.0, n=360):
    """A REP 103 scan (0 = ahead), everything at front_m... a room with walls 5 m away."""
    msg = LaserScan()
    msg.header.stamp = rospy.Time.now()
    msg.header.frame_id = "laser"
    msg.angle_min = -math.pi
    msg.angle_increment = 2 * math.pi / n
    msg.angle_max = msg.angle_min + msg.angle_increment * (n - 1)
    msg.range_min, msg.range_max = 0.15, 12.0
    msg.ranges = [front_m] * n
    return msg


def person_detections(cx_px=320.0, bottom_px=400.0, w_px=80.0, h_px=220.0, score=0.9):
    """A Detection2DArray with one person (class 1) box, as detectnet sends it."""
    det = Detection2D()
    hyp = ObjectHypothesisWithPose()
    hyp.id, hyp.score = 1, score
    det.results.append(hyp)
    det.bbox.center.x, det.bbox.center.y = cx_px, bottom_px - h_px / 2.0
    det.bbox.size_x, det.bbox.size_y = w_px, h_px
    msg = Detection2DArray()
    msg.header.stamp = rospy.Time.now()
    msg.header.frame_id = "camera"
    msg.detections.append(det)
    return msg


class MqttTester(object):
    """The test's own MQTT client (like a teacher with mosquitto_pub)."""

    def __init__(self, port, topic=protocol.DEFAULT_TOPIC):
        self.received = []
        self.link = MqttLink(port=port, topic=topic, client_id="test_%d" % os.getpid(),
                             on_message=lambda p: self.received.append((time.monotonic(), p)))
        self.link.start()
        if not self.link.wait_connected(10.0):
            raise RuntimeError("test MQTT client could not connect")

    def send(self, payload):
        """payload: a command name, (name, angle), or raw bytes."""
        if isinstance(payload, str):
            payload = protocol.encode(payload)
        elif isinstance(payload, tuple):
            payload = protocol.encode(*payload)
        t = time.monotonic()
        if not self.link.publish(payload):
            raise RuntimeError("publish failed (not connected)")
        return t

    def stop(self):
        self.link.stop()


def _no_numbers(text):
    return re.sub(r"-?[0-9]+(\.[0-9]+)?", "#", text)


def status_timeline(vision, follower, t0, max_lines=300):
    """What the two follow-me nodes did since t0, as lines "  +12.34 s vision ..." / "follower
    ...": one per change of the vision side's state, target, commands or arm oscillations
    counted (a status without commands only when one of the others changed) and per change of
    the follower's state or reason (its numbers left out). vision, follower: Recorders of /follow_me_vision/status and
    /autonomous_follower/status."""
    events = []
    last = None
    for t, msg in vision.since(t0):
        s = json.loads(msg.data)
        cmds = " ".join(n if a is None else "%s:%s" % (n, a) for n, a in s.get("commands", []))
        cycles = max([tr[5] for tr in s.get("tracks", [])] or [0])
        key = (s.get("state"), s.get("target_id"), _no_numbers(cmds), cycles)
        if key != last and (cmds or last is None or key[:2] != last[:2] or key[3] != last[3]):
            box = s.get("target_box")
            events.append((t, "vision   %-9s target %-4s people %d  cmd [%s]  box %s  gesture %d" % (
                s.get("state"), s.get("target_id"), s.get("people", 0), cmds,
                "-" if box is None else "cx %.0f w %.0f h %.0f" % (box[0], box[2], box[3]), cycles)))
            last = key
    last = None
    for t, msg in follower.since(t0):
        s = json.loads(msg.data)
        key = (s.get("state"), _no_numbers(s.get("reason", "")))
        if key != last:
            events.append((t, "follower %-9s vx %.2f vy %.2f wz %.2f  %s" % (
                s.get("state"), s.get("vx_mps", 0.0), s.get("vy_mps", 0.0), s.get("wz_rad_s", 0.0),
                s.get("reason", ""))))
            last = key
    events.sort(key=lambda e: e[0])
    lines = ["%+8.2f s %s" % (t - t0, text) for t, text in events]
    if len(lines) > max_lines:
        lines = lines[:max_lines // 2] + ["... %d lines left out ..." % (len(lines) - max_lines)] + lines[-max_lines // 2:]
    return lines
