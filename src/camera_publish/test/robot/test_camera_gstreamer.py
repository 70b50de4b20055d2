#!/usr/bin/env python3
"""rostest (robot profile): camera_publisher on GStreamer pipelines with Debian's OpenCV.

- the launch file's node on `videotestsrc` (live, 30 fps, 640x480, SMPTE bars) publishes
  30 Hz (+-10 %, by capture stamps and by receipt), bgr8 640x480, stamps that increase and lag
  receipt by less than 0.5 s, the bars in the right places, and /image_size;
- the Jetson container's camera path: gst-launch-1.0 serves the same test source as MJPEG over
  TCP (the host's side, mjpeg_tcp_server_pipeline) and a second camera_publisher reads it
  (camera_type mjpeg_tcp, url tcp://127.0.0.1:<port>) and resizes it to 320x240, again at 30 Hz
  with the bars in place.
"""
import os
import subprocess
import time
import unittest

import cv2
import numpy as np
import rospy
import rostest
from sensor_msgs.msg import Image
from std_msgs.msg import Int32MultiArray

from camera_publish.sources import mjpeg_tcp_server_pipeline
from morbot_common.image_codec import image_to_bgr
from morbot_common.testing import artifacts_dir, free_port, terminate_group
from morbot_common.topic_recorder import TopicRecorder

PKG = "camera_publish"
TEST_SOURCE = ("videotestsrc is-live=true pattern=smpte ! "
               "video/x-raw, width=(int)640, height=(int)480, framerate=(fraction)30/1")


def smpte_bars_ok(bgr, tolerance=40):
    """The first three of videotestsrc's seven bars: white, yellow, cyan (BGR)."""
    h, w = bgr.shape[:2]
    y = h // 3
    expect = [(255, 255, 255), (0, 255, 255), (255, 255, 0)]
    return all(np.abs(bgr[y, int((i + 0.5) * w / 7)].astype(int) - c).max() <= tolerance
               for i, c in enumerate(expect))


class TestCameraGstreamer(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_camera_gstreamer")

    def check_stream(self, label, images, fps, size, seconds=5.0):
        self.assertTrue(images.wait_for(1, 30.0), "%s: no image" % label)
        time.sleep(1.0)  # past the start-up
        t0 = time.time()
        time.sleep(seconds)
        got = images.since(t0)
        self.assertGreater(len(got), 10, "%s: only %d frames in %.0f s" % (label, len(got), seconds))
        stamps = [m.header.stamp.to_sec() for _, m in got]
        stamped_hz = (len(stamps) - 1) / (stamps[-1] - stamps[0])
        received_hz = (len(got) - 1) / (got[-1][0] - got[0][0])
        lag_s = max(t - s for (t, _), s in zip(got, stamps))
        print("%s: %d frames, %.2f Hz by capture stamps, %.2f Hz received, max lag %.3f s"
              % (label, len(got), stamped_hz, received_hz, lag_s))
        self.assertAlmostEqual(stamped_hz, fps, delta=0.1 * fps)
        self.assertAlmostEqual(received_hz, fps, delta=0.1 * fps)
        self.assertTrue(all(b > a for a, b in zip(stamps, stamps[1:])), "stamps must increase")
        self.assertLess(lag_s, 0.5, "stamped at capture: receipt is shortly after the stamp")
        self.assertGreaterEqual(min(t - s for (t, _), s in zip(got, stamps)), -0.01,
                                "a stamp is never in the future")
        msg = got[-1][1]
        self.assertEqual((msg.width, msg.height, msg.encoding, msg.step),
                         (size[0], size[1], "bgr8", 3 * size[0]))
        bgr = image_to_bgr(msg)
        cv2.imwrite(os.path.join(artifacts_dir("camera_publish"), "%s.png" % label), bgr)
        self.assertTrue(smpte_bars_ok(bgr), "%s: the picture is not the test source's bars" % label)

    def test_1_gstreamer_pipeline_publishes_30_hz_640x480_stamped_frames(self):
        images = TopicRecorder("/camera/image_raw", Image)
        try:
            self.check_stream("videotestsrc", images, 30.0, (640, 480))
        finally:
            images.close()
        size = rospy.wait_for_message("/image_size", Int32MultiArray, timeout=3.0)
        self.assertEqual(list(size.data), [640, 480])

    def test_2_jetson_container_path_mjpeg_over_tcp(self):
        port = free_port()
        log_dir = artifacts_dir("camera_publish")
        server_log = open(os.path.join(log_dir, "gst_tcp_server.log"), "w")
        # gst-launch-1.0 takes the pipeline as words (as a shell would split it unquoted).
        server = subprocess.Popen(["gst-launch-1.0", "-q"] + mjpeg_tcp_server_pipeline(TEST_SOURCE, port).split(),
                                  stdout=server_log, stderr=subprocess.STDOUT, start_new_session=True)
        ns = "/container/container_camera/"
        for name, value in (("camera_type", "mjpeg_tcp"), ("url", "tcp://127.0.0.1:%d" % port),
                            ("fps", 30.0), ("width", 320), ("height", 240),
                            ("retry_initial_s", 0.2), ("retry_max_s", 1.0)):
            rospy.set_param(ns + name, value)
        node_log = open(os.path.join(log_dir, "container_camera.log"), "w")
        env = dict(os.environ, ROS_NAMESPACE="container")
        node = subprocess.Popen(["rosrun", PKG, "camera_publisher.py", "__name:=container_camera"],
                                stdout=node_log, stderr=subprocess.STDOUT, env=env,
                                start_new_session=True)
        images = TopicRecorder("/container/camera/image_raw", Image)
        try:
            self.check_stream("container_tcp_mjpeg", images, 30.0, (320, 240))
            self.assertIsNone(server.poll(), "the stand-in host stream stays up")
        finally:
            images.close()
            terminate_group(node)
            terminate_group(server)
            node_log.close()
            server_log.close()


if __name__ == "__main__":
    rostest.rosrun(PKG, "camera_gstreamer", TestCameraGstreamer)
