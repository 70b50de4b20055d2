#!/usr/bin/env python3
"""rostest of the sim_bot node in room_person_walk: camera and /image_size rates, a constant
Twist gives the analytic motion on /odom and in the ground truth, /scan ranges, services, the
command watchdog and NaN commands."""
import json
import math
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import PoseStamped, Twist
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Image, LaserScan
from std_msgs.msg import Int32MultiArray, String
from std_srvs.srv import Empty, Trigger

CAMERA_RATE_HZ = 30.0
SCAN_RATE_HZ = 10.0


class Recorder:
    """Keeps (receive_time_s, msg) of a topic while recording."""

    def __init__(self, topic, cls):
        self.lock = threading.Lock()
        self.items = []
        rospy.Subscriber(topic, cls, self._cb, queue_size=50, buff_size=2 ** 24)

    def _cb(self, msg):
        with self.lock:
            self.items.append((time.monotonic(), msg))

    def clear(self):
        with self.lock:
            self.items = []

    def messages(self):
        with self.lock:
            return [m for _, m in self.items]

    def wait(self, n=1, timeout_s=15.0):
        end = time.monotonic() + timeout_s
        while time.monotonic() < end and not rospy.is_shutdown():
            with self.lock:
                if len(self.items) >= n:
                    return True
            time.sleep(0.02)
        return False


def _yaw(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def _wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


class SimBotNodeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("sim_bot_node_test")
        cls.image = Recorder("/camera/image_raw", Image)
        cls.size = Recorder("/image_size", Int32MultiArray)
        cls.odom = Recorder("/odom", Odometry)
        cls.scan = Recorder("/scan", LaserScan)
        cls.state = Recorder("/sim_bot/state", String)
        cls.gt = Recorder("/sim_bot/ground_truth/robot", PoseStamped)
        cls.cmd = rospy.Publisher("/cmd_vel", Twist, queue_size=5)
        for srv in ("/sim_bot/reset", "/sim_bot/start_motion", "/sim_bot/gesture"):
            rospy.wait_for_service(srv, timeout=30.0)
        cls.reset = rospy.ServiceProxy("/sim_bot/reset", Empty)
        cls.start_motion = rospy.ServiceProxy("/sim_bot/start_motion", Trigger)
        cls.gesture = rospy.ServiceProxy("/sim_bot/gesture", Trigger)
        assert cls.state.wait(1, 30.0), "no /sim_bot/state"

    def _state(self):
        self.state.clear()
        self.assertTrue(self.state.wait(1, 5.0))
        return json.loads(self.state.messages()[-1].data)

    def _drive(self, twist, seconds):
        """Publishes twist at 20 Hz for seconds."""
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.cmd.publish(twist)
            time.sleep(0.05)

    def test_1_camera_and_image_size_arrive_at_the_configured_rate(self):
        self.image.clear()
        self.size.clear()
        time.sleep(4.0)
        images = self.image.messages()
        sizes = self.size.messages()
        stamps = [m.header.stamp.to_sec() for m in images]
        rate = (len(stamps) - 1) / (stamps[-1] - stamps[0])
        rospy.loginfo("camera rate %.2f Hz over %d frames, /image_size %d msgs", rate,
                      len(stamps), len(sizes))
        self.assertAlmostEqual(rate, CAMERA_RATE_HZ, delta=0.1 * CAMERA_RATE_HZ)
        self.assertAlmostEqual(len(sizes) / 4.0, CAMERA_RATE_HZ, delta=0.1 * CAMERA_RATE_HZ)
        img = images[-1]
        self.assertEqual((img.width, img.height, img.encoding, img.header.frame_id),
                         (640, 480, "bgr8", "camera"))
        self.assertEqual(len(img.data), 640 * 480 * 3)
        self.assertEqual(list(sizes[-1].data), [640, 480])
        # Stamped at render time: recent, and increasing.
        self.assertLess(abs(rospy.Time.now().to_sec() - stamps[-1]), 0.5)
        self.assertTrue(all(b > a for a, b in zip(stamps, stamps[1:])))

    def test_2_scan_has_360_readings_with_the_room_and_the_person(self):
        self.reset()
        self.scan.clear()
        time.sleep(1.2)
        scans = self.scan.messages()
        rate = (len(scans) - 1) / (scans[-1].header.stamp.to_sec() - scans[0].header.stamp.to_sec())
        self.assertAlmostEqual(rate, SCAN_RATE_HZ, delta=0.1 * SCAN_RATE_HZ + 1.0)
        msg = scans[-1]
        self.assertEqual(len(msg.ranges), 360)
        self.assertAlmostEqual(msg.angle_increment, math.radians(1.0), places=6)
        self.assertAlmostEqual(msg.angle_min, -math.pi, places=6)
        self.assertAlmostEqual(msg.range_min, 0.15, places=6)
        self.assertAlmostEqual(msg.range_max, 12.0, places=6)

        def at(deg):
            return msg.ranges[int(round((math.radians(deg) - msg.angle_min) / msg.angle_increment)) % 360]
        # Robot at (0, 0) facing east; walls x = -1 and 5, y = +-2.5; person (r 0.175) at (2.7, 0.6).
        self.assertAlmostEqual(at(0), 5.0, delta=0.01)
        self.assertAlmostEqual(at(90), 2.5, delta=0.01)
        self.assertAlmostEqual(at(-180), 1.0, delta=0.01)
        bearing = math.degrees(math.atan2(0.6, 2.7))
        self.assertAlmostEqual(at(round(bearing)), math.hypot(2.7, 0.6) - 0.175, delta=0.03)

    def test_3_constant_twist_moves_the_robot_on_the_analytic_arc(self):
        self.reset()
        time.sleep(0.3)
        # JetBot mixing: (0.4, 0.1) -> motors (0.3, 0.5) -> v = 0.252 m/s, w = 1.26 rad/s.
        v, w = 0.252, 1.26
        twist = Twist()
        twist.linear.x, twist.angular.z = 0.4, 0.1
        self._drive(twist, 1.0)
        self.state.clear()
        self.odom.clear()
        self._drive(twist, 4.0)
        states = [json.loads(m.data) for m in self.state.messages()]
        first, last = states[0], states[-1]
        dt = last["t"] - first["t"]
        self.assertGreater(dt, 3.5)
        r0 = first["robot"]
        self.assertAlmostEqual(r0["v"], v, places=6)
        self.assertAlmostEqual(r0["wz"], w, places=6)
        # Analytic pose after dt on the circle of radius v/w through the first pose.
        yaw1 = r0["yaw"] + w * dt
        x1 = r0["x"] + v / w * (math.sin(yaw1) - math.sin(r0["yaw"]))
        y1 = r0["y"] - v / w * (math.cos(yaw1) - math.cos(r0["yaw"]))
        travelled = v * dt
        err = math.hypot(last["robot"]["x"] - x1, last["robot"]["y"] - y1)
        rospy.loginfo("arc: dt %.3f s, travelled %.3f m, position error %.4f m", dt, travelled, err)
        self.assertLess(err, 0.02 * travelled)
        self.assertLess(abs(_wrap(last["robot"]["yaw"] - yaw1)), 0.02 * w * dt)
        # The simulation clock runs at wall-clock speed (within 2 %).
        wall = self.state.items[-1][0] - self.state.items[0][0]
        self.assertAlmostEqual(dt / wall, 1.0, delta=0.02 + 0.1 / wall)
        # /odom: start pose (0, 0, 0) is the odom origin here, so odom = ground truth.
        odom = self.odom.messages()[-1]
        self.assertAlmostEqual(odom.twist.twist.linear.x, v, places=6)
        self.assertAlmostEqual(odom.twist.twist.angular.z, w, places=6)
        self.cmd.publish(Twist())
        time.sleep(0.5)
        st = self._state()["robot"]
        self.odom.clear()
        self.gt.clear()
        self.assertTrue(self.odom.wait(1) and self.gt.wait(1))
        o = self.odom.messages()[-1].pose.pose
        g = self.gt.messages()[-1].pose
        self.assertAlmostEqual(o.position.x, st["x"], delta=1e-3)
        self.assertAlmostEqual(o.position.y, st["y"], delta=1e-3)
        self.assertAlmostEqual(g.position.x, st["x"], delta=1e-3)
        self.assertAlmostEqual(_yaw(o.orientation), st["yaw"], delta=1e-3)
        self.assertEqual(self.gt.messages()[-1].header.frame_id, "world")

    def test_4_stale_commands_stop_the_robot_and_nan_is_rejected(self):
        twist = Twist()
        twist.linear.x = 0.5
        self._drive(twist, 0.5)
        time.sleep(0.5 + 0.3)                       # cmd_timeout 0.5 s, then some margin
        a = self._state()["robot"]
        time.sleep(0.5)
        b = self._state()["robot"]
        self.assertEqual((a["v"], a["wz"]), (0.0, 0.0))
        self.assertAlmostEqual(math.hypot(b["x"] - a["x"], b["y"] - a["y"]), 0.0, places=9)
        self._drive(twist, 0.4)
        bad = Twist()
        bad.linear.x = float("nan")
        self.cmd.publish(bad)
        time.sleep(0.2)
        st = self._state()
        self.assertEqual(st["robot"]["v"], 0.0)
        self.assertTrue(self.image.wait(1))         # the node is still alive

    def test_5_reset_start_motion_and_gesture_services(self):
        self.reset()
        time.sleep(0.2)
        st = self._state()
        self.assertAlmostEqual(st["robot"]["x"], 0.0, places=9)
        person = st["targets"][0]
        self.assertEqual((person["name"], person["x"], person["y"]), ("person", 2.7, 0.6))
        self.assertTrue(person["visible"])
        self.assertFalse(person["moving"])
        resp = self.start_motion()
        self.assertTrue(resp.success, resp.message)
        time.sleep(1.5)
        person = self._state()["targets"][0]
        self.assertTrue(person["moving"])
        self.assertLess(person["y"], 0.6 - 0.4)     # 0.4 m/s for > 1 s towards y = -1
        resp = self.gesture()
        self.assertTrue(resp.success, resp.message)
        scales = []
        end = time.monotonic() + 3.5
        while time.monotonic() < end:
            scales.append(self._state()["targets"][0]["width_scale"])
        self.assertGreater(max(scales), 1.4)
        peaks = sum(1 for a, b, c in zip(scales, scales[1:], scales[2:]) if b > a and b >= c and b > 1.3)
        self.assertEqual(peaks, 3)


if __name__ == "__main__":
    rostest.rosrun("sim_bot", "sim_bot_jetbot", SimBotNodeTest)
