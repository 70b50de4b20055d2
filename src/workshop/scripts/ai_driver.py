#!/usr/bin/env python3
"""Follow the Leader (node `AI_driver`, SPEC 5.1): drive towards a detected object of one class.

Subscribes /detections/info (vision_msgs/Detection2DArray, from detectnet) and /image_size
(std_msgs/Int32MultiArray [width, height]); publishes cmd_vel (geometry_msgs/Twist: linear.x,
angular.z). One command per detection message: towards the chosen target, or zero when there is
none. No image size yet, detections older than ~stale_timeout_s, or no detection message for
that long -> zero Twist with a throttled log line. The control law is workshop.ai_driver_law;
parameters are in config/ai_driver.yaml (~target_id: class id or name to follow, 1 = person).
"""
import threading

import rospy
from std_msgs.msg import Int32MultiArray
from vision_msgs.msg import Detection2DArray

from morbot_common.cmd_vel import CmdVelPublisher
from morbot_common.ros_params import get_param
from workshop.ai_driver_law import (ORIGINAL_ANGULAR_GAIN, ORIGINAL_DESIRED_SIZE_FRACTION,
                                    ORIGINAL_LINEAR_GAIN, FollowLeaderLaw, candidates_from_msg,
                                    resolve_target_id)

LOG_PERIOD_S = 5.0


class AIDriverNode:
    def __init__(self):
        target_id = self._target_id()
        self.law = FollowLeaderLaw(
            target_id=target_id,
            angular_gain=get_param("~angular_gain", ORIGINAL_ANGULAR_GAIN, float),
            linear_gain=get_param("~linear_gain", ORIGINAL_LINEAR_GAIN, float),
            desired_size_fraction=get_param("~desired_size_fraction", ORIGINAL_DESIRED_SIZE_FRACTION,
                                            float, 0.01, 2.0),
            max_linear=get_param("~max_linear", 0.5, float, 0.0, 1.0),
            max_angular=get_param("~max_angular", 0.5, float, 0.0, 10.0),
            max_reverse=get_param("~max_reverse", 0.3, float, 0.0, 1.0),
            min_score=get_param("~min_score", 0.0, float, 0.0, 1.0),
            stale_timeout_s=get_param("~stale_timeout_s", 1.0, float, 0.05, 60.0),
            reacquire_radius_px=get_param("~reacquire_radius_px", 120.0, float, 0.0),
            memory_s=get_param("~memory_s", 1.0, float, 0.0))
        self._lock = threading.Lock()
        self._last_msg_s = None
        self._last_kind = None
        self.cmd_pub = CmdVelPublisher(get_param("~cmd_vel_topic", "cmd_vel", str))
        rospy.Subscriber(get_param("~image_size_topic", "image_size", str), Int32MultiArray,
                         self.on_image_size, queue_size=1, tcp_nodelay=True)
        topic = get_param("~detections_topic", "detections/info", str)
        rospy.Subscriber(topic, Detection2DArray, self.on_detections, queue_size=1, tcp_nodelay=True)
        self._timer = rospy.Timer(rospy.Duration(get_param("~watchdog_period_s", 0.1, float, 0.01, 5.0)),
                                  self.watchdog)
        rospy.on_shutdown(self.shutdown)
        law = self.law
        rospy.loginfo("AI_driver: following class %d from %s; angular_gain %g, linear_gain %g, desired "
                      "size %.2f x width, limits linear %.2f (reverse %.2f) angular %.2f", law.target_id,
                      topic, law.angular_gain, law.linear_gain, law.desired_size_fraction, law.max_linear,
                      law.max_reverse, law.max_angular)

    @staticmethod
    def _target_id():
        """~target_id: a class id or a class name ("dog"); missing or unknown -> 1 (person)."""
        if not rospy.has_param("~target_id"):
            rospy.logwarn("AI_driver: parameter ~target_id is not set; following class 1 (person)")
            return 1
        value = rospy.get_param("~target_id")
        try:
            from detectnet.labels import ClassLabels
            labels = ClassLabels.load()
        except (ImportError, IOError, OSError):
            labels = None
        try:
            return resolve_target_id(value, labels)
        except ValueError as exc:
            rospy.logwarn("AI_driver: %s; following class 1 (person)", exc)
            return 1

    def on_image_size(self, msg):
        with self._lock:
            ok = len(msg.data) >= 2 and self.law.set_image_size(msg.data[0], msg.data[1])
        if not ok:
            rospy.logwarn_throttle(LOG_PERIOD_S, "AI_driver: ignoring /image_size %s (want [width, height] > 0)"
                                   % (list(msg.data),))

    def on_detections(self, msg):
        now_s = rospy.get_time()
        stamp_s = msg.header.stamp.to_sec()
        with self._lock:
            self._last_msg_s = now_s
            cmd = self.law.update(candidates_from_msg(msg), now_s, stamp_s)
        self.cmd_pub.publish(cmd.linear_x, cmd.angular_z)
        self._log_reason(cmd.reason)

    def watchdog(self, _event):
        now_s = rospy.get_time()
        with self._lock:
            silent = self.law.timed_out(self._last_msg_s, now_s)
        if silent:
            self.cmd_pub.publish(0.0, 0.0)
            self._log_reason("no detections for %.1f s" % self.law.stale_timeout_s)

    def _log_reason(self, reason):
        """Logs each change of state once (following, no target, stale, ...), not every frame."""
        kind = reason.split(" ")[0]
        if kind != self._last_kind:
            log = rospy.loginfo if reason == "following" else rospy.logwarn
            log("AI_driver: %s%s", "" if reason == "following" else "stopping: ", reason)
        self._last_kind = kind

    def shutdown(self):
        self._timer.shutdown()
        self.cmd_pub.stop_at_shutdown()


def main():
    rospy.init_node("AI_driver")
    AIDriverNode()
    rospy.spin()


if __name__ == "__main__":
    main()
