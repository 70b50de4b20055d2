#!/usr/bin/env python3
"""Look Me In The Eyes (node `face_control`, SPEC §5.2): turn the robot so that the face stays
where it was during the first seconds.

Subscribes /pose_estimations/info (posenet/Pose2DArray) and /image_size
(std_msgs/Int32MultiArray, for the camera's focal length); publishes /cmd_vel
(geometry_msgs/Twist, angular.z only). The record phase starts at posenet's first message
(no fixed 11 s sleep). The control law is workshop.face_control_law; parameters are in
config/face_control.yaml. No face in a message, malformed messages, or no message for
~input_timeout_s -> zero Twist and a throttled log line; the node keeps running.
"""
import threading

import rospy
from geometry_msgs.msg import Twist
from std_msgs.msg import Int32MultiArray

from morbot_common.ros_params import get_param
from posenet.msg import Pose2DArray
from workshop.face_control_law import (FACE_KEYPOINTS, FaceControlLaw, FaceControlParams,
                                       YawShiftPredictor, face_x_px, reached_by_dead_reckoning)

LOG_PERIOD_S = 5.0


class FaceControlNode:
    def __init__(self):
        keypoints = rospy.get_param("~keypoints", list(FACE_KEYPOINTS))
        if not isinstance(keypoints, (list, tuple)) or not keypoints or \
                not all(isinstance(k, str) for k in keypoints):
            rospy.logwarn("parameter ~keypoints=%r is not a list of names; using %s", keypoints,
                          list(FACE_KEYPOINTS))
            keypoints = list(FACE_KEYPOINTS)
        self.params = FaceControlParams(
            record_s=get_param("~record_s", 5.0, float, 0.0, 600.0),
            deadzone_px=get_param("~deadzone_px", 5.0, float, 0.0),
            kp=get_param("~kp", 0.005, float),
            ki=get_param("~ki", 0.0, float),
            kd=get_param("~kd", 0.0, float),
            output_limit=get_param("~output_limit", 0.5, float, 0.0, 10.0),
            scale_distance_px=get_param("~scale_distance_px", 100.0, float, 1e-6),
            scale_gain=get_param("~scale_gain", 0.5, float, 0.0),
            scale_max=get_param("~scale_max", 0.5, float, 0.0),
            keypoints=keypoints,
            max_dt_s=get_param("~pid_max_dt_s", 1.0, float, 1e-3))
        self.law = FaceControlLaw(self.params)
        self.input_timeout_s = get_param("~input_timeout_s", 1.0, float, 0.05)
        self.compensate = get_param("~latency_compensation", True, bool)
        self.hfov_deg = get_param("~camera_hfov_deg", 62.0, float, 1.0, 179.0)
        self.image_width_px = get_param("~image_width_px", 640, int, 1)
        self.predictor = YawShiftPredictor(
            yaw_rate_per_angular_z_radps=get_param("~yaw_rate_per_angular_z", 12.6, float, 0.0),
            focal_px=YawShiftPredictor.focal_from_hfov(self.image_width_px, self.hfov_deg),
            max_age_s=get_param("~max_compensation_age_s", 2.0, float, 0.0, 10.0))
        self._lock = threading.Lock()
        # (frame stamp s, measured face x px, movement px) behind the non-zero command in force
        self._active = None
        self._last_msg_s = None
        self._stale_logged = False
        self.cmd_pub = rospy.Publisher(get_param("~cmd_vel_topic", "cmd_vel", str), Twist, queue_size=1)
        rospy.Subscriber(get_param("~image_size_topic", "image_size", str), Int32MultiArray,
                         self.on_image_size, queue_size=1, tcp_nodelay=True)
        self.pose_topic = get_param("~pose_topic", "pose_estimations/info", str)
        rospy.Subscriber(self.pose_topic, Pose2DArray, self.on_pose, queue_size=1, tcp_nodelay=True)
        self._timer = rospy.Timer(rospy.Duration(0.2), self.watchdog)
        rate_hz = get_param("~dead_reckoning_rate_hz", 50.0, float, 0.0, 1000.0)
        if self.compensate and rate_hz > 0:
            self._dr_timer = rospy.Timer(rospy.Duration(1.0 / rate_hz), self.dead_reckoning)
        rospy.on_shutdown(self.shutdown)
        p = self.params
        rospy.loginfo("face_control: waiting for posenet on %s; then %.1f s record phase, kp=%g ki=%g"
                      " kd=%g, clamp +-%g, deadzone %.1f px, latency compensation %s", self.pose_topic,
                      p.record_s, p.kp, p.ki, p.kd, p.output_limit, p.deadzone_px,
                      "on" if self.compensate else "off")

    def publish(self, angular_z, now_s):
        msg = Twist()
        msg.angular.z = float(angular_z)
        self.cmd_pub.publish(msg)
        self.predictor.record(now_s, angular_z)

    def on_image_size(self, msg):
        if len(msg.data) >= 2 and msg.data[0] > 0 and msg.data[0] != self.image_width_px:
            with self._lock:
                self.image_width_px = int(msg.data[0])
                self.predictor.focal_px = YawShiftPredictor.focal_from_hfov(self.image_width_px,
                                                                            self.hfov_deg)

    def on_pose(self, msg):
        now = rospy.get_time()
        with self._lock:
            self._last_msg_s = now
            self._stale_logged = False
            if self.law.phase == FaceControlLaw.WAITING:
                rospy.loginfo("face_control: posenet is up; recording the face position for %.1f s",
                              self.params.record_s)
            names, points = list(msg.keypoint_names), list(msg.keypoints)
            if len(names) != len(points):
                rospy.logwarn_throttle(LOG_PERIOD_S, "face_control: Pose2DArray has %d keypoints but"
                                       " %d names; using the first %d" % (len(points), len(names),
                                                                         min(len(names), len(points))))
            n = min(len(names), len(points))
            current_x = face_x_px(names[:n], [k.x for k in points[:n]], self.params.keypoints)
            shift_px = 0.0
            stamp_s = msg.header.stamp.to_sec()
            measured_x = current_x
            if current_x is not None and self.compensate and self.law.phase == FaceControlLaw.CONTROL:
                # The frame shows the face where it was at capture; the robot has turned since.
                shift_px = self.predictor.shift_px(stamp_s, now)
                current_x += shift_px
            was_recording = self.law.phase != FaceControlLaw.CONTROL
            angular_z = self.law.update(now, current_x)
            self.publish(angular_z, now)
            self._active = None
            if angular_z != 0.0 and self.compensate and self.predictor.usable(stamp_s, now):
                self._active = (stamp_s, measured_x, self.law.last_movement_px)
        if was_recording and self.law.phase == FaceControlLaw.CONTROL:
            rospy.loginfo("face_control: reference x = %.1f px (mean of %d frames); controlling",
                          self.law.reference_x_px, len(self.law.samples_px))
        elif self.law.phase == FaceControlLaw.RECORD and current_x is None:
            rospy.logwarn_throttle(LOG_PERIOD_S, "face_control: no face (%s) in view to record yet"
                                   % ", ".join(self.params.keypoints))
        elif self.law.phase == FaceControlLaw.CONTROL:
            if current_x is None:
                rospy.logwarn_throttle(LOG_PERIOD_S, "face_control: no face (%s) in view, robot stopped"
                                       % ", ".join(self.params.keypoints))
            else:
                rospy.loginfo_throttle(LOG_PERIOD_S, "face_control: face x %.1f px (compensated %+.1f),"
                                       " movement %+.1f px, angular.z %+.4f"
                                       % (current_x, shift_px, self.law.last_movement_px, angular_z))

    def dead_reckoning(self, _event):
        """Between pose messages: stop as soon as the commands sent since the last frame have,
        by prediction, brought the face into the deadzone (or past the reference), or when the
        frame is too old to predict from. The next pose message takes over again."""
        now = rospy.get_time()
        with self._lock:
            if self._active is None:
                return
            stamp_s, measured_x, movement_px = self._active
            if self.predictor.usable(stamp_s, now):
                predicted = self.law.movement_px(measured_x + self.predictor.shift_px(stamp_s, now))
                if not reached_by_dead_reckoning(movement_px, predicted, self.params.deadzone_px):
                    return
            self._active = None
            self.publish(0.0, now)

    def watchdog(self, _event):
        now = rospy.get_time()
        with self._lock:
            last = self._last_msg_s
            stale = last is None or now - last > self.input_timeout_s
            if stale:
                self.law.pid.reset()
                self._active = None
                self.publish(0.0, now)
        if stale and last is not None and not self._stale_logged:
            rospy.logwarn("face_control: no pose message on %s for %.1f s, robot stopped"
                          % (self.pose_topic, now - last))
            self._stale_logged = True

    def shutdown(self):
        try:
            self.cmd_pub.publish(Twist())
        except Exception:  # the publisher may already be closed at shutdown
            pass


def main():
    rospy.init_node("face_control")
    FaceControlNode()
    rospy.spin()


if __name__ == "__main__":
    main()
