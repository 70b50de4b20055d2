"""rospy wiring shared by the two line nodes (line_follower, line_follow_with_detection).

Not ROS-free on purpose: it is the thin interface layer (params -> detector/controller ->
topics) that both scripts would otherwise duplicate. The logic lives in line_detector,
line_controller and line_target.

Behaviour on bad input, for both nodes: an image that cannot be decoded (unexpected encoding,
empty, size fields that disagree with the data) or no camera frame for `~frame_timeout_s`
-> zero Twist and a throttled error; the node keeps running and recovers on the next good frame.
"""
import threading
import time

import rospy
from sensor_msgs.msg import Image

from morbot_common.cmd_vel import CmdVelPublisher
from morbot_common.frame_worker import NewestOnlyWorker
from morbot_common.image_codec import BadImage, UnsupportedEncoding, array_to_image, image_to_bgr
from morbot_common.ros_params import get_param
from workshop.line_controller import LineController
from workshop.line_detector import DEFAULT_COLOR, detector_from_color, draw_overlay

LOG_PERIOD_S = 5.0  # throttle period of repeated warnings/errors


def read_line_params(default_color=DEFAULT_COLOR):
    """Reads the detector and controller parameters of the private namespace.

    Returns (detector, controller, settings dict). Invalid values fall back to the defaults
    with a warning (morbot_common.ros_params.get_param).
    """
    line_color = get_param("~line_color", default_color, str)
    hsv_ranges = rospy.get_param("~hsv_ranges", [])
    blur_ksize_px = get_param("~blur_ksize_px", 5, int, 1, 31)
    if blur_ksize_px % 2 == 0:  # a Gaussian kernel needs an odd size
        rospy.logwarn("%s: ~blur_ksize_px=%d must be odd; using 5" % (rospy.get_name(), blur_ksize_px))
        blur_ksize_px = 5
    detector, warnings = detector_from_color(
        line_color, hsv_ranges,
        roi_top_fraction=get_param("~roi_top_fraction", 0.8, float, 0.0, 0.95),
        blur_ksize_px=blur_ksize_px,
        erode_iterations=get_param("~erode_iterations", 2, int, 0, 20),
        dilate_iterations=get_param("~dilate_iterations", 2, int, 0, 20),
        min_area_px=get_param("~min_area_px", 0.0, float, 0.0),
        mask_threshold=get_param("~mask_threshold", 127, int, 0, 254))
    for warning in warnings:
        rospy.logwarn("%s: %s" % (rospy.get_name(), warning))
    controller = LineController(
        kp=get_param("~kp", 0.001, float),
        damping=get_param("~damping", 1.0, float, 1e-3, 1.0),
        linear_speed=get_param("~linear_speed", 0.15, float, -1.0, 1.0),
        max_angular_z=get_param("~max_angular_z", 1.0, float, 0.0, 2.0))
    settings = {
        "line_color": detector.label,   # what is really followed (yellow for an unknown name)
        "bands": [(tuple(int(v) for v in lo), tuple(int(v) for v in hi)) for lo, hi in detector.bands],
        "frame_timeout_s": get_param("~frame_timeout_s", 0.5, float, 0.05),
        "image_topic": get_param("~image_topic", "camera/image_raw", str),
        "cmd_vel_topic": get_param("~cmd_vel_topic", "cmd_vel", str),
        "overlay_topic": get_param("~overlay_topic", "line_follower/overlay_image", str),
    }
    return detector, controller, settings


class LineFollowNode:
    """Camera frames -> line detector -> P controller -> cmd_vel (+ overlay).

    `hold` is an optional callable returning a reason string (e.g. "target in view") while the
    robot must stay stopped whatever the line does, or None to follow; the combined node uses it.
    """

    def __init__(self, hold=None, default_color=DEFAULT_COLOR):
        self.detector, self.controller, self.settings = read_line_params(default_color)
        self._hold = hold
        self._lock = threading.Lock()
        self._last_frame_s = None
        self.proc_times_s = []
        self.cmd_pub = CmdVelPublisher(self.settings["cmd_vel_topic"])
        self.overlay_pub = rospy.Publisher(self.settings["overlay_topic"], Image, queue_size=1)
        self._worker = NewestOnlyWorker(self._process, name="line_follow", on_error=self._on_error)
        self._sub = rospy.Subscriber(self.settings["image_topic"], Image, self._worker.submit,
                                     queue_size=1, buff_size=2 ** 24, tcp_nodelay=True)
        self._timer = rospy.Timer(rospy.Duration(0.2), self._watchdog)
        rospy.on_shutdown(self._shutdown)
        rospy.loginfo("%s: following %s line (HSV bands %s), kp=%g damping=%g speed=%g, roi from %.0f%% of"
                      " the height, on %s -> %s", rospy.get_name(), self.settings["line_color"],
                      self.settings["bands"], self.controller.kp, self.controller.damping,
                      self.controller.linear_speed, 100 * self.detector.roi_top_fraction,
                      self.settings["image_topic"], self.cmd_pub.resolved_name)

    # --- publishing -----------------------------------------------------------------------------
    def publish_cmd(self, linear_x, angular_z):
        self.cmd_pub.publish(linear_x, angular_z)

    def stop(self):
        """Zero Twist now (and forget the steering filter)."""
        with self._lock:
            self.controller.stop()
            self.publish_cmd(0.0, 0.0)

    # --- frames ---------------------------------------------------------------------------------
    def _process(self, msg):
        start = time.monotonic()
        self._last_frame_s = start
        try:
            bgr = image_to_bgr(msg)
        except (UnsupportedEncoding, BadImage) as exc:
            self.stop()
            rospy.logerr_throttle(LOG_PERIOD_S, "%s: bad camera frame, robot stopped: %s"
                                  % (rospy.get_name(), exc))
            return
        detection = self.detector.detect(bgr)
        # Decide and publish under the lock that stop() takes: a target reported while this
        # frame was being processed must not be overtaken by this frame's forward command.
        with self._lock:
            hold = self._hold() if self._hold else None
            if hold:
                linear, angular = self.controller.stop()
            elif detection.found:
                linear, angular = self.controller.compute(detection.cx_px, detection.width_px)
            else:
                linear, angular = self.controller.stop()
            self.publish_cmd(linear, angular)
        if not detection.found and not hold:
            rospy.logwarn_throttle(LOG_PERIOD_S, "%s: no %s line in view (largest blob %.0f px), stopped"
                                   % (rospy.get_name(), self.settings["line_color"], detection.area_px))
        self.proc_times_s.append(time.monotonic() - start)
        if len(self.proc_times_s) >= 300:
            times = sorted(self.proc_times_s)
            rospy.loginfo("%s: frame processing median %.1f ms, max %.1f ms; %d frames dropped so far"
                          % (rospy.get_name(), 1e3 * times[len(times) // 2], 1e3 * times[-1],
                             self._worker.dropped))
            self.proc_times_s = []
        if self.overlay_pub.get_num_connections() > 0:  # draw only for a watcher
            self.overlay_pub.publish(array_to_image(draw_overlay(bgr, detection),
                                                    stamp=msg.header.stamp, frame_id=msg.header.frame_id))

    def _on_error(self, exc):
        # Whatever went wrong on this frame, the robot must not keep the last command.
        self.stop()
        rospy.logerr_throttle(LOG_PERIOD_S, "%s: frame processing failed, robot stopped: %r"
                              % (rospy.get_name(), exc))

    def _watchdog(self, _event):
        last = self._last_frame_s
        if last is None or time.monotonic() - last > self.settings["frame_timeout_s"]:
            self.stop()
            rospy.logwarn_throttle(LOG_PERIOD_S, "%s: no camera frame on %s for %.1f s, robot stopped"
                                   % (rospy.get_name(), self.settings["image_topic"],
                                      self.settings["frame_timeout_s"]))

    def _shutdown(self):
        try:
            self.publish_cmd(0.0, 0.0)
        except Exception:  # publisher may already be closed at shutdown
            pass
        self._worker.stop(timeout=1.0)
