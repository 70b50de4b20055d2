#!/usr/bin/env python3
"""rostest of sim_bot's mecanum model through the node: linear.y moves the ROSMASTER sideways at
the commanded speed, commands are clamped to the X3 limits, the LiDAR reads straight ahead at
+-180 degrees when scan_front_angle is 180, and a box stops the robot with the collision flag."""
import json
import math
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from sensor_msgs.msg import LaserScan
from std_msgs.msg import String
from std_srvs.srv import Empty


class MecanumTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("sim_bot_mecanum_test")
        cls.lock = threading.Lock()
        cls.states = []
        cls.scans = []
        rospy.Subscriber("/sim_bot/state", String, cls._on_state, queue_size=50)
        rospy.Subscriber("/scan", LaserScan, cls._on_scan, queue_size=5)
        cls.cmd = rospy.Publisher("/cmd_vel", Twist, queue_size=5)
        rospy.wait_for_service("/sim_bot/reset", timeout=30.0)
        cls.reset = rospy.ServiceProxy("/sim_bot/reset", Empty)
        end = time.monotonic() + 30
        while not cls.states and time.monotonic() < end:
            time.sleep(0.1)

    @classmethod
    def _on_state(cls, msg):
        with cls.lock:
            cls.states.append(json.loads(msg.data))

    @classmethod
    def _on_scan(cls, msg):
        with cls.lock:
            cls.scans.append(msg)

    def _drive(self, vx, vy, wz, seconds):
        twist = Twist()
        twist.linear.x, twist.linear.y, twist.angular.z = vx, vy, wz
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.cmd.publish(twist)
            time.sleep(0.05)

    def _latest_state(self):
        with self.lock:
            del self.states[:]
        end = time.monotonic() + 5
        while time.monotonic() < end:
            with self.lock:
                if self.states:
                    return self.states[-1]
            time.sleep(0.02)
        self.fail("no /sim_bot/state")

    def test_1_scan_reads_straight_ahead_at_180_degrees(self):
        self.reset()
        with self.lock:
            del self.scans[:]
        time.sleep(0.5)
        with self.lock:
            msg = self.scans[-1]

        def at(deg):
            return msg.ranges[int(round((math.radians(deg) - msg.angle_min) / msg.angle_increment)) % 360]
        # Robot at (0, 0) facing east: the person (r 0.175) 2.6 m ahead, the wall 1.5 m behind,
        # walls 2.5 m to either side.
        self.assertAlmostEqual(at(-180), 2.6 - 0.175, delta=0.01)
        self.assertAlmostEqual(at(0), 1.5, delta=0.01)
        self.assertAlmostEqual(at(-90), 2.5, delta=0.01)     # ahead + 90 deg CCW = left
        self.assertAlmostEqual(at(90), 2.5, delta=0.01)

    def test_2_linear_y_translates_sideways_at_the_commanded_speed(self):
        self.reset()
        time.sleep(0.2)
        self._drive(0.0, 0.3, 0.0, 0.5)
        with self.lock:
            del self.states[:]
        self._drive(0.0, 0.3, 0.0, 1.5)
        with self.lock:
            first, last = self.states[0], self.states[-1]
        dt = last["t"] - first["t"]
        self.assertEqual(first["robot_model"], "mecanum")
        self.assertAlmostEqual(first["robot"]["vy"], 0.3, places=6)
        dy = last["robot"]["y"] - first["robot"]["y"]
        rospy.loginfo("sideways: dt %.3f s, dy %.4f m (analytic %.4f)", dt, dy, 0.3 * dt)
        self.assertAlmostEqual(dy, 0.3 * dt, delta=0.02 * 0.3 * dt)
        self.assertAlmostEqual(last["robot"]["x"], 0.0, places=6)
        self.assertAlmostEqual(last["robot"]["yaw"], 0.0, places=6)

    def test_3_commands_are_clamped_to_the_x3_limits(self):
        self.reset()
        self._drive(-3.0, 0.0, 9.0, 0.3)
        robot = self._latest_state()["robot"]
        self.assertEqual((robot["v"], robot["wz"]), (-1.0, 5.0))
        self._drive(0.0, 0.0, 0.0, 0.2)

    def test_4_a_box_stops_the_robot_and_sets_the_collision_flag(self):
        self.reset()
        time.sleep(0.2)
        # Slide left onto the line of the 0.4 m box at (1.5, 0.65), then drive into it.
        self._drive(0.0, 0.5, 0.0, 1.3)
        y = self._latest_state()["robot"]["y"]
        self.assertAlmostEqual(y, 0.65, delta=0.05)
        self._drive(0.6, 0.0, 0.0, 3.0)
        st = self._latest_state()
        self.assertTrue(st["collision"])
        self.assertGreaterEqual(st["collision_count"], 1)
        # Box face at x = 1.3, robot radius 0.17 m: stopped at x = 1.13 (within one 6 mm step).
        self.assertAlmostEqual(st["robot"]["x"], 1.3 - 0.17, delta=0.01)
        self.assertEqual(st["robot"]["v"], 0.0)


if __name__ == "__main__":
    rostest.rosrun("sim_bot", "sim_bot_mecanum", MecanumTest)
