#!/usr/bin/env python3
"""The Floor Is NOT Lava (node `seg_drive`, SPEC 5.3): drive towards the floor, stop where it ends.

Subscribes /segnet_estimations/positions (sensor_msgs/PointCloud from segnet_node: points[0] =
floor centroid in image pixels; no points = no floor) and /image_size (std_msgs/Int32MultiArray
[width, height]); publishes /cmd_vel (geometry_msgs/Twist: linear.x, angular.z), one command per
cloud. The law is workshop.seg_drive_law (distance from the bottom centre; < 80 px -> stop).
No floor, no image size yet, or no cloud for ~positions_timeout_s (segnet died) -> zero Twist
with a log line per change of state. Parameters: config/seg_floor_drive.yaml.
"""
import threading

import rospy
from sensor_msgs.msg import PointCloud
from std_msgs.msg import Int32MultiArray

from morbot_common.cmd_vel import CmdVelPublisher
from morbot_common.ros_params import get_param
from workshop.seg_drive_law import (ORIGINAL_ANGULAR_GAIN, ORIGINAL_LINEAR_GAIN, ORIGINAL_MAX_LINEAR,
                                    ORIGINAL_SAFETY_DISTANCE_PX, FloorDriveLaw)

LOG_PERIOD_S = 5.0


class SegDriveNode:
    def __init__(self):
        self.law = FloorDriveLaw(
            safety_distance_px=get_param("~safety_distance_px", ORIGINAL_SAFETY_DISTANCE_PX, float, 0.0),
            linear_gain=get_param("~linear_gain", ORIGINAL_LINEAR_GAIN, float, 0.0),
            max_linear=get_param("~max_linear", ORIGINAL_MAX_LINEAR, float, 0.0, 1.0),
            angular_gain=get_param("~angular_gain", ORIGINAL_ANGULAR_GAIN, float),
            max_angular=get_param("~max_angular", 1.0, float, 0.0, 10.0))
        self.timeout_s = get_param("~positions_timeout_s", 0.5, float, 0.05, 60.0)
        self._lock = threading.Lock()
        self._size = (0, 0)
        self._last_cloud_s = None
        self._last_reason = None
        self.cmd_pub = CmdVelPublisher(get_param("~cmd_vel_topic", "cmd_vel", str))
        rospy.Subscriber(get_param("~image_size_topic", "image_size", str), Int32MultiArray,
                         self.on_image_size, queue_size=1, tcp_nodelay=True)
        topic = get_param("~positions_topic", "segnet_estimations/positions", str)
        rospy.Subscriber(topic, PointCloud, self.on_positions, queue_size=1, tcp_nodelay=True)
        self._timer = rospy.Timer(rospy.Duration(get_param("~watchdog_period_s", 0.1, float, 0.01, 5.0)),
                                  self.watchdog)
        rospy.on_shutdown(self.shutdown)
        law = self.law
        rospy.loginfo("seg_drive: following the floor centroid from %s; safety %.0f px, linear_gain %g "
                      "(max %.2f), angular_gain %g (max %.2f)", topic, law.safety_distance_px,
                      law.linear_gain, law.max_linear, law.angular_gain, law.max_angular)

    def on_image_size(self, msg):
        if len(msg.data) >= 2 and msg.data[0] > 0 and msg.data[1] > 0:
            with self._lock:
                self._size = (int(msg.data[0]), int(msg.data[1]))
        else:
            rospy.logwarn_throttle(LOG_PERIOD_S, "seg_drive: ignoring /image_size %s (want [width, height] > 0)"
                                   % (list(msg.data),))

    def on_positions(self, msg):
        centroid = None
        if msg.points:
            p = msg.points[0]
            centroid = (p.x, p.y)
        with self._lock:
            self._last_cloud_s = rospy.get_time()
            width, height = self._size
        linear, angular, reason = self.law.compute(centroid, width, height)
        self.cmd_pub.publish(linear, angular)
        self._log_reason(reason)

    def watchdog(self, _event):
        with self._lock:
            last = self._last_cloud_s
        now = rospy.get_time()
        if last is None or now - last > self.timeout_s:
            self.cmd_pub.publish(0.0, 0.0)
            self._log_reason("no floor estimate for %.1f s (is segnet_node running?)" % self.timeout_s)

    def _log_reason(self, reason):
        """One log line per change of state (driving, no floor, dead end, ...), not per frame."""
        kind = reason.split(" ")[0] if reason else ""
        if kind != self._last_reason:
            if reason:
                rospy.logwarn("seg_drive: stopping: %s", reason)
            else:
                rospy.loginfo("seg_drive: driving towards the floor")
        self._last_reason = kind

    def shutdown(self):
        self._timer.shutdown()
        self.cmd_pub.stop_at_shutdown()


def main():
    rospy.init_node("seg_drive")
    SegDriveNode()
    rospy.spin()


if __name__ == "__main__":
    main()
