#!/usr/bin/env python3
"""rostest: jetbot_controller with driver sim publishes the sanitised Twist on /sim_bot/cmd_vel
(linear.y kept, clamped, NaN never passed on) and zero within 0.6 s after /cmd_vel stops."""
import math
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist

from controller_testlib import CmdVelPublisher, twist, wait_for, wait_for_node


class SimControllerTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("controller_test")
        cls.received = []   # (monotonic s, vx, vy, wz)
        rospy.Subscriber("/sim_bot/cmd_vel", Twist, lambda m: cls.received.append(
            (time.monotonic(), m.linear.x, m.linear.y, m.angular.z)), tcp_nodelay=True)
        cls.cmd = CmdVelPublisher()
        assert wait_for_node("/jetbot_controller"), "jetbot_controller did not start"
        assert cls.cmd.wait_connected(), "jetbot_controller does not subscribe /cmd_vel"
        assert wait_for(lambda: rospy.get_published_topics() and any(
            t == "/sim_bot/cmd_vel" for t, _ in rospy.get_published_topics()), 10.0)
        time.sleep(0.5)   # let our subscription to /sim_bot/cmd_vel connect

    def since(self, t0):
        return [r for r in self.received if r[0] >= t0]

    def test_1_the_command_goes_to_the_sim_with_linear_y_and_is_clamped(self):
        t0 = time.monotonic()
        self.cmd.drive(twist(0.4, 0.2, 0.3))
        self.assertTrue(wait_for(lambda: any(r[1:] == (0.4, 0.2, 0.3) for r in self.since(t0)), 3.0))
        t1 = time.monotonic()
        self.cmd.drive(twist(3.0, -2.0, 9.0))
        self.assertTrue(wait_for(lambda: any(r[1:] == (1.0, -1.0, 5.0) for r in self.since(t1)), 3.0))
        self.assertTrue(all(abs(r[1]) <= 1.0 and abs(r[2]) <= 1.0 and abs(r[3]) <= 5.0
                            for r in self.received))

    def test_2_the_sim_command_goes_to_zero_within_0_6_s_after_the_publisher_stops(self):
        latencies = []
        for trial in range(2):
            self.cmd.drive(twist(0.3, 0.1 * trial, 0.2))
            time.sleep(0.4)
            last_s = self.cmd.silence()
            zero = wait_for(lambda: [r for r in self.since(last_s) if r[1:] == (0.0, 0.0, 0.0)], 2.0)
            self.assertTrue(zero, "no zero Twist on /sim_bot/cmd_vel")
            latencies.append(zero[0][0] - last_s)
            time.sleep(0.6)
            after = [r for r in self.since(zero[0][0] + 1e-6) if r[1:] != (0.0, 0.0, 0.0)]
            self.assertEqual(after, [], "the sim was told to move after the stop")
        print("zero Twist on /sim_bot/cmd_vel after the last /cmd_vel: %s s"
              % ", ".join("%.3f" % s for s in latencies))
        for latency in latencies:
            self.assertGreaterEqual(latency, 0.45)
            self.assertLess(latency, 0.6)

    def test_3_nan_is_never_passed_on(self):
        t0 = time.monotonic()
        self.cmd.drive(twist(0.3, 0.0, 0.0))
        time.sleep(0.3)
        self.cmd.drive(twist(float("nan"), 0.0, 0.0))
        time.sleep(0.5)
        self.cmd.silence()
        got = self.since(t0)
        self.assertTrue(got and got[-1][1:] == (0.0, 0.0, 0.0))
        self.assertTrue(all(math.isfinite(v) for r in got for v in r[1:]))


if __name__ == "__main__":
    rostest.rosrun("jetbot_control_node", "sim_controller", SimControllerTest)
