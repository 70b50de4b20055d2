#!/usr/bin/env python3
"""rostest node: detectnet and line_follower reading /camera/image_raw/compressed.

Good JPEG frames (a yellow stripe right of centre on grey) make line_follower steer to the line
and detectnet answer each frame. Then, one after the other, a corrupt JPEG, an unknown `format`
and an empty CompressedImage: for each, both nodes write one error line naming the fault on
/rosout (not one per frame: the feeder sends 15 a second), line_follower stops the robot,
detectnet answers with an empty Detection2DArray, and both follow again on the next good frame.
"""
import threading
import time
import unittest

import numpy as np
import rospy
import rostest
from geometry_msgs.msg import Twist
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import CompressedImage
from vision_msgs.msg import Detection2DArray

from morbot_common.compressed import array_to_compressed

W, H = 640, 480
FEED_HZ = 15.0
BAD_S = 2.0            # each bad input is fed this long (30 frames)


def line_frame(x_px=480):
    img = np.full((H, W, 3), (150, 160, 165), np.uint8)
    img[:, x_px - 20:x_px + 20] = (20, 200, 220)   # yellow in both yellow HSV bands
    return img


class Log_:
    """Thread-safe list of (receive time, item)."""

    def __init__(self):
        self.lock = threading.Lock()
        self.items = []

    def add(self, item):
        with self.lock:
            self.items.append((time.monotonic(), item))

    def since(self, t0):
        with self.lock:
            return [i for t, i in self.items if t >= t0]


class CompressedBadInput(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("compressed_bad_input_test")
        cls.cmd, cls.dets, cls.rosout = Log_(), Log_(), Log_()
        rospy.Subscriber("/cmd_vel", Twist, lambda m: cls.cmd.add((m.linear.x, m.angular.z)),
                         queue_size=50)
        rospy.Subscriber("/detections/info", Detection2DArray,
                         lambda m: cls.dets.add((m.header.stamp.to_sec(), len(m.detections))),
                         queue_size=50)
        rospy.Subscriber("/rosout", Log, lambda m: cls.rosout.add((m.level, m.name, m.msg)),
                         queue_size=200)
        cls.pub = rospy.Publisher("/camera/image_raw/compressed", CompressedImage, queue_size=1)
        cls.msg = None
        threading.Thread(target=cls._feed, daemon=True).start()
        deadline = time.monotonic() + 30.0
        while time.monotonic() < deadline and (cls.pub.get_num_connections() < 2
                                               or not cls.cmd.since(0)):
            time.sleep(0.1)

    @classmethod
    def _feed(cls):
        while not rospy.is_shutdown():
            msg = cls.msg
            if msg is not None:
                msg.header.stamp = rospy.Time.now()
                cls.pub.publish(msg)
            time.sleep(1.0 / FEED_HZ)

    @classmethod
    def feed(cls, msg):
        """From now on the feeder thread publishes msg."""
        cls.msg = msg

    def good(self):
        return array_to_compressed(line_frame(480), quality=80, frame_id="camera")

    def assert_following(self, within_s=10.0):
        """line_follower steers right (angular.z < 0, the stripe is right of centre) at 0.15 m/s
        and detectnet answers frames again."""
        t0 = time.monotonic()
        while time.monotonic() - t0 < within_s:
            cmds = self.cmd.since(t0)
            if cmds and cmds[-1][0] > 0.1 and cmds[-1][1] < -0.05 and len(self.dets.since(t0)) >= 2:
                return
            time.sleep(0.05)
        self.fail("not following good compressed frames within %.0f s: cmd %s, %d detection "
                  "messages" % (within_s, self.cmd.since(t0)[-2:], len(self.dets.since(t0))))

    def test_bad_compressed_frames_log_once_stop_and_recover(self):
        self.feed(self.good())
        self.assert_following(within_s=30.0)   # detectnet loads its model first

        corrupt = self.good()
        corrupt.data = b"\xff\xd8\xff\xe0" + bytes(range(256)) * 8
        unknown = self.good()
        unknown.format = "bgr8; webp compressed bgr8"
        empty = CompressedImage(format="bgr8; jpeg compressed bgr8", data=b"")
        figures = []
        for name, msg, text in (("corrupt JPEG", corrupt, "does not decode as JPEG"),
                                ("unknown format", unknown, "unknown CompressedImage format"),
                                ("empty", empty, "empty CompressedImage")):
            with self.subTest(frame=name):
                t0 = time.monotonic()
                self.feed(msg)
                time.sleep(BAD_S)
                self.feed(self.good())
                errors = [(n, m) for lvl, n, m in self.rosout.since(t0)
                          if lvl >= Log.ERROR and text in m]
                per_node = {n: sum(1 for e in errors if e[0] == n)
                            for n in ("/detectnet", "/line_follower")}
                rospy.loginfo("%s: error lines per node in %.0f s of %.0f frames/s: %s; e.g. %r",
                              name, BAD_S, FEED_HZ, per_node, errors[0][1] if errors else None)
                figures.append((name, per_node))
                self.assertEqual(per_node, {"/detectnet": 1, "/line_follower": 1},
                                 "want one error line per node naming %r, got %s" % (text, errors))
                # while fed bad frames the robot was stopped and detectnet reported nothing seen
                stopped = [c for c in self.cmd.since(t0 + 0.5) if c == (0.0, 0.0)]
                self.assertGreater(len(stopped), 10, "line_follower did not stop on %s" % name)
                empties = [d for d in self.dets.since(t0 + 0.5) if d[1] == 0]
                self.assertGreater(len(empties), 5, "detectnet did not answer %s frames" % name)
                self.assert_following(within_s=5.0)
        rospy.loginfo("compressed bad input figures: %s", figures)


if __name__ == "__main__":
    rostest.rosrun("workshop", "compressed_bad_input", CompressedBadInput)
