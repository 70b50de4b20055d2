#!/usr/bin/env python3
"""camera_publisher: a camera (CSI, webcam, file, GStreamer, URL) -> /camera/image_raw + /image_size.

Also /camera/image_raw/compressed (JPEG, ~jpeg_quality), encoded only while someone subscribes.

Thin ROS wrapper around camera_publish.sources.CaptureLoop; see the package README for params.
"""
import os
import threading

import rospy
from std_msgs.msg import Int32MultiArray

from camera_publish.sources import Backoff, CaptureLoop, make_source
from morbot_common.names import prefixed_frame, tf_prefix_from_namespace
from morbot_common.ros_params import get_param
from morbot_common.transport import CameraImagePublisher


class CameraPublisherNode:
    def __init__(self):
        self.camera_type = get_param("~camera_type", "jetbot", str)
        self.width = get_param("~width", 640, int, minimum=0)
        self.height = get_param("~height", 480, int, minimum=0)
        self.fps = get_param("~fps", 30.0, float, minimum=0.1, maximum=1000.0)
        self.flip = get_param("~flip", 0, int, minimum=0, maximum=7)
        # "camera" at the root, "<ns>/camera" under a namespace (~tf_prefix overrides the prefix).
        self.frame_id = prefixed_frame(
            get_param("~tf_prefix", tf_prefix_from_namespace(rospy.get_namespace()), str),
            get_param("~frame_id", "camera", str))
        self.size_period_s = get_param("~image_size_period_s", 1.0, float, minimum=0.0)
        device = rospy.get_param("~device", 0)
        self.stop_event = threading.Event()
        self.source, soft_flip = make_source(
            self.camera_type, width=self.width, height=self.height, fps=self.fps, flip=self.flip,
            device=device, path=self.file_param(device),
            pipeline=get_param("~pipeline", "", str), url=get_param("~url", "", str),
            loop=get_param("~loop", True, bool), sensor_id=get_param("~sensor_id", 0, int),
            capture_width=get_param("~capture_width", 1640, int, minimum=1),
            capture_height=get_param("~capture_height", 1232, int, minimum=1),
            timeout_s=get_param("~timeout_s", 5.0, float, minimum=0.1))
        backoff = Backoff(get_param("~retry_initial_s", 0.5, float, minimum=0.01),
                          get_param("~retry_max_s", 5.0, float, minimum=0.01))
        # camera/image_raw (always) and camera/image_raw/compressed (JPEG, only for a subscriber)
        self.image_pub = CameraImagePublisher(
            "camera/image_raw", jpeg_quality=get_param("~jpeg_quality", 80, int, 1, 100))
        # Latched: a node started later (ai_driver, seg_drive) gets the size at once.
        self.size_pub = rospy.Publisher("image_size", Int32MultiArray, queue_size=1, latch=True)
        self.size = None
        self.loop = CaptureLoop(
            self.source, self.publish_frame, self.log, fps=self.fps, width=self.width,
            height=self.height, flip=soft_flip, backoff=backoff,
            failures_before_reopen=get_param("~failures_before_reopen", 3, int, minimum=1),
            stop_event=self.stop_event)
        if self.size_period_s > 0:
            rospy.Timer(rospy.Duration(self.size_period_s), self.publish_size)
        rospy.on_shutdown(self.stop_event.set)
        rospy.loginfo("camera_publisher: %s, %dx%d at %.1f fps, flip %d",
                      self.source.name, self.width, self.height, self.fps, self.flip)

    @staticmethod
    def file_param(device):
        """~file, or the names people also try (~path, ~video, ~filename, a file as ~device)."""
        for name in ("~file", "~path", "~video", "~filename"):
            value = get_param(name, "", str)
            if value:
                return value
        if isinstance(device, str) and not device.startswith("/dev/") and os.path.isfile(device):
            return device
        return ""

    @staticmethod
    def log(level, text):
        if level == "error":
            rospy.logerr("camera_publisher: %s", text)
        elif level == "warn":
            rospy.logwarn_throttle(5.0, "camera_publisher: %s" % text)
        elif level == "info":
            rospy.loginfo("camera_publisher: %s", text)
        else:
            rospy.logdebug("camera_publisher: %s", text)

    def publish_frame(self, frame, capture_time_s):
        stamp = rospy.Time.from_sec(capture_time_s)
        self.image_pub.publish(frame, stamp, self.frame_id, always_raw=True)
        size = (int(frame.shape[1]), int(frame.shape[0]))
        if size != self.size:
            self.size = size
            self.publish_size()

    def publish_size(self, _event=None):
        if self.size is not None:
            self.size_pub.publish(Int32MultiArray(data=list(self.size)))

    def spin(self):
        self.loop.run()


def main():
    rospy.init_node("camera_publisher")
    try:
        node = CameraPublisherNode()
    except ValueError as exc:
        # A configuration error: say so (again every 30 s, for whoever looks at the log later)
        # and stay up idle rather than crash-looping the launch file.
        while not rospy.is_shutdown():
            rospy.logerr("camera_publisher: %s; publishing nothing until fixed", exc)
            rospy.sleep(30.0)
        return
    node.spin()


if __name__ == "__main__":
    main()
