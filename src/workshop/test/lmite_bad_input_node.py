#!/usr/bin/env python3
"""rostest node for face_control alone, fed by a test publisher of posenet/Pose2DArray.

Checks the command values against hand computation (reference 320 px after the 5 s record
phase; face at 270 px -> movement +50 -> 0.005 * 50 * min(50 / 100 * 0.5, 0.5) = 0.0625), and
the stop between poses when the commands sent should already have brought the face back (dead
reckoning), and bad input: keypoints with NaN, names and keypoints of different lengths, no face keypoints,
unstamped messages, and posenet going silent -> zero Twist, and the node keeps working.
"""
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Pose2D, Twist

from morbot_common.testing import wait_for
from posenet.msg import Pose2DArray


def pose_msg(points, stamp=True):
    """points: {name: x}. Eyes 15 px apart around the given x unless listed."""
    msg = Pose2DArray()
    if stamp:
        msg.header.stamp = rospy.Time.now()
    for name, x in points.items():
        msg.keypoints.append(Pose2D(x=x, y=100.0, theta=0.0))
        msg.keypoint_names.append(name)
        msg.scores.append(0.9)
    return msg


def face(x):
    return {"nose": x, "left_eye": x + 15.0, "right_eye": x - 15.0}


class FaceControlBadInputTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("lmite_bad_input_test")
        cls.pub = rospy.Publisher("/pose_estimations/info", Pose2DArray, queue_size=5)
        cls.lock = threading.Lock()
        cls.cmds = []
        rospy.Subscriber("/cmd_vel", Twist, cls.on_cmd, queue_size=100)
        wait_for(lambda: cls.pub.get_num_connections() > 0, 30, 0.05)

    @classmethod
    def on_cmd(cls, msg):
        with cls.lock:
            cls.cmds.append((time.time(), msg.angular.z, msg.linear.x))

    def cmds_since(self, t):
        with self.lock:
            return [(z, x) for tt, z, x in self.cmds if tt > t]

    def send(self, msg_fn, seconds, rate_hz=10.0):
        """Publishes msg_fn() for `seconds`; returns the angular.z answers received meanwhile."""
        t0 = time.time()
        while time.time() - t0 < seconds:
            self.pub.publish(msg_fn())
            time.sleep(1.0 / rate_hz)
        time.sleep(0.15)
        return [z for z, _ in self.cmds_since(t0)]

    def test_record_then_hand_computed_commands_and_bad_input(self):
        # Before posenet's first message: zero commands only (the watchdog keeps the robot still).
        time.sleep(0.6)
        early = self.cmds_since(0.0)
        self.assertTrue(early, "face_control publishes nothing before posenet starts")
        self.assertTrue(all(z == 0.0 and x == 0.0 for z, x in early))

        # Record phase: 5 s from the first message, the robot stays still.
        during = self.send(lambda: pose_msg(face(320.0)), 5.3)
        self.assertTrue(during and all(z == 0.0 for z in during), "moved while recording")

        # Face 50 px to the left of the reference: +0.0625 (turn left).
        out = self.send(lambda: pose_msg(face(270.0)), 0.5)
        self.assertTrue(out)
        # The first answer is exact; later ones include the latency compensation of a ~ms old
        # stamp, which is a fraction of a pixel here. A zero may come between two poses when
        # the commands sent since the last frame should already have brought the face back
        # (dead reckoning; 45 px at ~420 px/s takes ~107 ms, about one pose period).
        self.assertAlmostEqual(out[0], 0.0625, places=6)
        moving = [z for z in out if z != 0.0]
        self.assertGreaterEqual(len(moving), len(out) // 2, out)
        for z in moving:
            self.assertAlmostEqual(z, 0.0625, delta=0.003)

        # Dead reckoning: one stamped pose 100 px off (angular.z 0.25, ~3 rad/s: the face should
        # be back within ~60 ms) and then silence: the node stops long before the 1 s timeout.
        time.sleep(0.3)
        t0 = time.time()
        self.pub.publish(pose_msg(face(220.0)))
        time.sleep(0.5)
        answers = [(tt - t0, z) for tt, z, _ in self.cmds if tt > t0]
        self.assertTrue(answers and abs(answers[0][1] - 0.25) < 1e-6, answers)
        stops = [dt for dt, z in answers if z == 0.0]
        self.assertTrue(stops, "no stop after the predicted arrival: %s" % answers)
        self.assertLess(stops[0] - answers[0][0], 0.25, answers)
        # Unstamped messages are not compensated: 100 px right -> -0.5 * 0.5 = -0.25 exactly.
        out = self.send(lambda: pose_msg(face(420.0), stamp=False), 0.5)
        self.assertTrue(out and all(abs(z + 0.25) < 1e-9 for z in out), out)

        # Inside the 5 px deadzone: zero.
        out = self.send(lambda: pose_msg(face(323.0)), 0.4)
        self.assertTrue(out and all(z == 0.0 for z in out), out)

        # Only the keypoints present count: nose at 270 and a NaN left eye -> mean = 270.
        out = self.send(lambda: pose_msg({"nose": 270.0, "left_eye": float("nan")}, stamp=False), 0.4)
        self.assertTrue(out and all(abs(z - 0.0625) < 1e-9 for z in out), out)

        # Names and keypoints of different lengths: uses the pairs that exist, keeps running.
        def mismatched():
            m = pose_msg({"nose": 270.0}, stamp=False)
            m.keypoint_names.extend(["left_eye", "right_eye"])
            return m
        out = self.send(mismatched, 0.4)
        self.assertTrue(out and all(abs(z - 0.0625) < 1e-9 for z in out), out)

        # No face keypoint (shoulders only) and an empty message: stop.
        out = self.send(lambda: pose_msg({"left_shoulder": 100.0, "right_shoulder": 200.0}), 0.4)
        self.assertTrue(out and all(z == 0.0 for z in out), out)
        out = self.send(lambda: Pose2DArray(), 0.4)
        self.assertTrue(out and all(z == 0.0 for z in out), out)

        # posenet goes silent while the robot turns: zero within input_timeout_s (1 s) + 0.2 s.
        self.send(lambda: pose_msg(face(200.0), stamp=False), 0.3)
        t_silent = time.time()
        time.sleep(1.8)
        late = [z for tt, z, _ in self.cmds if tt > t_silent + 1.3]
        self.assertTrue(late and all(z == 0.0 for z in late), late)
        # And it comes back to life with the same reference. The stale-input watchdog (every
        # 0.2 s) may still send one zero in the few ms before the first new pose arrives: that
        # zero is allowed only as the very first answer and only within 0.1 s of the publish.
        t_back = time.time()
        self.send(lambda: pose_msg(face(370.0), stamp=False), 0.4)
        back = [(tt - t_back, z) for tt, z, _ in self.cmds if tt > t_back]
        if back and back[0][1] == 0.0 and back[0][0] < 0.1:
            back = back[1:]
        self.assertTrue(back and all(abs(z + 0.0625) < 1e-9 for _, z in back), back)


if __name__ == "__main__":
    rostest.rosrun("workshop", "lmite_bad_input", FaceControlBadInputTest)
