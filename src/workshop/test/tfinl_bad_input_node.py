#!/usr/bin/env python3
"""rostest node for tfinl_bad_input.test (see the .test file)."""
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Point32, Twist
from sensor_msgs.msg import PointCloud
from std_msgs.msg import Int32MultiArray


class TfinlBadInputTest(unittest.TestCase):
    def setUp(self):
        rospy.init_node("tfinl_bad_input_check")
        self.lock = threading.Lock()
        self.cmds = []
        rospy.Subscriber("/cmd_vel", Twist, self.on_cmd, queue_size=100)
        self.cloud_pub = rospy.Publisher("/segnet_estimations/positions", PointCloud, queue_size=5)
        self.size_pub = rospy.Publisher("/image_size", Int32MultiArray, queue_size=5, latch=True)
        deadline = time.monotonic() + 20
        while (self.cloud_pub.get_num_connections() == 0 or self.size_pub.get_num_connections() == 0) \
                and time.monotonic() < deadline:
            time.sleep(0.1)

    def on_cmd(self, msg):
        with self.lock:
            self.cmds.append((time.monotonic(), msg.linear.x, msg.angular.z))

    def answer(self, points):
        """Publish a cloud (points: list of (x, y)); return the next /cmd_vel (linear, angular)."""
        with self.lock:
            n = len(self.cmds)
        cloud = PointCloud()
        cloud.header.stamp = rospy.Time.now()
        cloud.points = [Point32(x=x, y=y, z=0.0) for x, y in points]
        self.cloud_pub.publish(cloud)
        deadline = time.monotonic() + 3.0
        while time.monotonic() < deadline:
            with self.lock:
                # the watchdog also publishes zeros: take the newest command after ours
                fresh = self.cmds[n:]
            if fresh:
                time.sleep(0.05)
                with self.lock:
                    return self.cmds[-1][1:]
            time.sleep(0.01)
        self.fail("no /cmd_vel after a cloud")

    def test_stops_on_bad_input_and_follows_the_law_otherwise(self):
        # no image size yet: stop
        self.assertEqual(self.answer([(320.0, 280.0)]), (0.0, 0.0))
        # a bad image size is ignored
        self.size_pub.publish(Int32MultiArray(data=[0, -3]))
        time.sleep(0.3)
        self.assertEqual(self.answer([(320.0, 280.0)]), (0.0, 0.0))
        self.size_pub.publish(Int32MultiArray(data=[640, 480]))
        time.sleep(0.3)
        linear, angular = self.answer([(160.0, 300.0)])
        self.assertAlmostEqual(linear, 0.002 * ((160.0 ** 2 + 180.0 ** 2) ** 0.5), places=4)
        self.assertAlmostEqual(angular, 0.225, places=4)
        self.assertEqual(self.answer([]), (0.0, 0.0), "empty cloud: stop")
        self.assertEqual(self.answer([(float("nan"), 300.0)]), (0.0, 0.0), "NaN: stop")
        self.assertEqual(self.answer([(320.0, 430.0)]), (0.0, 0.0), "50 px from the bottom: stop")
        # drive, then the clouds stop coming: zero commands within the 0.5 s timeout (+ margin)
        self.assertGreater(self.answer([(320.0, 200.0)])[0], 0.5)
        t_last = time.monotonic()
        time.sleep(1.5)
        with self.lock:
            after = [c for c in self.cmds if c[0] > t_last + 0.8]
        self.assertTrue(after, "the watchdog keeps publishing while segnet is silent")
        self.assertTrue(all(c[1] == 0.0 and c[2] == 0.0 for c in after))


if __name__ == "__main__":
    rostest.rosrun("workshop", "tfinl_bad_input", TfinlBadInputTest)
