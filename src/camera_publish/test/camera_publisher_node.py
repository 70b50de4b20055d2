#!/usr/bin/env python3
"""rostest: camera_publisher as a user runs it.

- the launch file's node (file source: test/data/quadrants_400x300.png, 15 fps, 320x240)
  publishes at the requested rate (+-10 %), bgr8, the right size and picture, and /image_size;
- camera/image_raw/compressed carries the same frames as JPEG (same stamps, the same picture);
- a missing webcam gives one error naming the device and costs almost no CPU while retrying;
- an unknown camera_type is one clear error, and the node stays up;
- a missing file keeps being retried and streams as soon as it appears;
- a network stream (MJPEG over HTTP) that dies mid-run is reopened when it comes back.
The extra nodes are started here (rosrun, own process group, killed at the end).
"""
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import cv2
import numpy as np
import psutil
import rospy
import rostest
from sensor_msgs.msg import CompressedImage, Image
from std_msgs.msg import Int32MultiArray

from morbot_common.compressed import decode_compressed
from morbot_common.image_codec import array_to_image, image_to_bgr
from morbot_common.testing import artifacts_dir
from morbot_common.topic_recorder import TopicRecorder

PKG = "camera_publish"


class Node:
    """A camera_publisher started with rosrun in its own process group; log to a file."""

    def __init__(self, name, params, remaps=()):
        self.log_path = os.path.join(artifacts_dir("camera_publish"), "%s.log" % name)
        args = ["rosrun", PKG, "camera_publisher.py", "__name:=%s" % name]
        args += ["_%s:=%s" % (k, v) for k, v in params.items()]
        args += ["%s:=%s" % r for r in remaps]
        self.log = open(self.log_path, "w")
        self.proc = subprocess.Popen(args, stdout=self.log, stderr=subprocess.STDOUT,
                                     start_new_session=True)

    def python_process(self):
        """The node's interpreter (rosrun execs into it, but look below it too)."""
        proc = psutil.Process(self.proc.pid)
        for p in [proc] + proc.children(recursive=True):
            if "python" in os.path.basename(p.exe()):
                return p
        return proc

    def output(self):
        self.log.flush()
        with open(self.log_path) as f:
            return f.read()

    def alive(self):
        return self.proc.poll() is None

    def stop(self):
        for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
            if self.proc.poll() is not None:
                break
            try:
                os.killpg(self.proc.pid, sig)
            except ProcessLookupError:
                break
            try:
                self.proc.wait(3.0)
            except subprocess.TimeoutExpired:
                pass
        self.log.close()


def quadrant_colours_ok(bgr):
    h, w = bgr.shape[:2]
    expect = {(h // 4, w // 4): (0, 0, 255), (h // 4, 3 * w // 4): (0, 255, 0),
              (3 * h // 4, w // 4): (255, 0, 0), (3 * h // 4, 3 * w // 4): (255, 255, 255)}
    return all(np.abs(bgr[y, x].astype(int) - c).max() <= 10 for (y, x), c in expect.items())


class TestCameraPublisher(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_camera_publisher")

    def test_1_file_source_publishes_at_the_requested_rate_size_and_encoding(self):
        images = TopicRecorder("/camera/image_raw", Image)
        sizes = TopicRecorder("/image_size", Int32MultiArray)
        try:
            self.assertTrue(images.wait_for(1, 20.0), "no image on /camera/image_raw")
            t_start = time.time()
            time.sleep(4.0)
            got = [(t, m) for t, m in images.snapshot() if t >= t_start]
        finally:
            images.close()
        rate_hz = rospy.get_param("/camera_publisher/fps")
        self.assertEqual(rate_hz, 15)
        stamps = [m.header.stamp.to_sec() for _, m in got]
        measured_hz = (len(stamps) - 1) / (stamps[-1] - stamps[0])
        received_hz = (len(got) - 1) / (got[-1][0] - got[0][0])
        print("file source: %d frames, %.2f Hz by capture stamps, %.2f Hz received (asked %.1f)"
              % (len(got), measured_hz, received_hz, rate_hz))
        self.assertAlmostEqual(measured_hz, rate_hz, delta=0.1 * rate_hz)
        self.assertAlmostEqual(received_hz, rate_hz, delta=0.1 * rate_hz)
        self.assertTrue(all(b > a for a, b in zip(stamps, stamps[1:])), "stamps must increase")
        lag_s = max(t - m.header.stamp.to_sec() for t, m in got)
        self.assertLess(lag_s, 0.5, "stamped at capture, so receipt is shortly after the stamp")
        msg = got[-1][1]
        self.assertEqual((msg.width, msg.height, msg.encoding, msg.step), (320, 240, "bgr8", 960))
        self.assertEqual(msg.header.frame_id, "camera")
        self.assertTrue(quadrant_colours_ok(image_to_bgr(msg)), "the picture is the file's, resized")
        self.assertTrue(sizes.wait_for(1, 3.0), "no /image_size")
        self.assertEqual(list(sizes.snapshot()[-1][1].data), [320, 240])
        sizes.close()
        # Latched: a node that subscribes late still gets it at once.
        late = rospy.wait_for_message("/image_size", Int32MultiArray, timeout=2.0)
        self.assertEqual(list(late.data), [320, 240])

    def test_1b_the_compressed_twin_carries_the_same_frames_as_jpeg(self):
        images = TopicRecorder("/camera/image_raw", Image)
        jpegs = TopicRecorder("/camera/image_raw/compressed", CompressedImage)
        try:
            self.assertTrue(jpegs.wait_for(1, 20.0), "no image on /camera/image_raw/compressed")
            t_start = time.time()
            time.sleep(2.0)
            got = [m for t, m in jpegs.snapshot() if t >= t_start]
            raw_stamps = set(m.header.stamp.to_nsec() for _, m in images.snapshot())
        finally:
            images.close()
            jpegs.close()
        print("compressed: %d JPEG frames in 2 s, %d bytes each (raw %d)"
              % (len(got), len(got[-1].data), 320 * 240 * 3))
        self.assertGreaterEqual(len(got), 24, "the JPEG twin must keep the camera's rate (15 Hz)")
        msg = got[-1]
        self.assertEqual(msg.format, "bgr8; jpeg compressed bgr8")
        self.assertEqual(msg.header.frame_id, "camera")
        self.assertEqual(msg.data[:2], b"\xff\xd8")
        self.assertLess(len(msg.data), 320 * 240 * 3 / 10)
        bgr = decode_compressed(msg)
        self.assertEqual(bgr.shape, (240, 320, 3))
        self.assertTrue(quadrant_colours_ok(bgr), "the JPEG shows the file's picture")
        matched = sum(1 for m in got if m.header.stamp.to_nsec() in raw_stamps)
        self.assertGreaterEqual(matched, len(got) - 2, "JPEG frames carry the raw frames' stamps")

    def test_2_missing_webcam_logs_one_error_and_retries_without_burning_cpu(self):
        node = Node("cam_missing", {"camera_type": "webcam", "device": "/dev/video99",
                                    "retry_initial_s": 0.2, "retry_max_s": 1.0},
                    remaps=[("camera/image_raw", "/missing/image_raw"), ("image_size", "/missing/image_size")])
        images = TopicRecorder("/missing/image_raw", Image)
        try:
            deadline = time.time() + 15.0
            while "/dev/video99" not in node.output() and time.time() < deadline:
                time.sleep(0.1)
            proc = node.python_process()
            proc.cpu_percent(None)
            cpu0 = sum(proc.cpu_times()[:2])
            time.sleep(5.0)
            cpu_s = sum(proc.cpu_times()[:2]) - cpu0
            out = node.output()
            print("missing webcam: %.3f s CPU in 5 s (%.1f %% of a core)" % (cpu_s, cpu_s / 5.0 * 100))
            errors = [line for line in out.splitlines() if "ERROR" in line and "/dev/video99" in line]
            self.assertEqual(len(errors), 1, out)
            self.assertIn("does not exist", errors[0])
            self.assertLess(cpu_s / 5.0, 0.03, "retrying must not spin")
            self.assertTrue(node.alive(), "the node keeps running")
            self.assertEqual(images.snapshot(), [], "no garbage frame is ever published")
        finally:
            images.close()
            node.stop()

    def test_2b_an_unknown_camera_type_is_a_clear_error_and_the_node_stays_up(self):
        node = Node("cam_bad_type", {"camera_type": "kinect"},
                    remaps=[("camera/image_raw", "/bad/image_raw"), ("image_size", "/bad/image_size")])
        try:
            deadline = time.time() + 15.0
            while "kinect" not in node.output() and time.time() < deadline:
                time.sleep(0.1)
            time.sleep(1.0)
            errors = [l for l in node.output().splitlines() if "ERROR" in l]
            self.assertEqual(len(errors), 1, node.output())
            self.assertIn("unknown camera_type 'kinect'", errors[0])
            self.assertTrue(node.alive(), "a typo in a launch file must not crash-loop the node")
        finally:
            node.stop()

    def test_3_a_missing_file_is_retried_and_streams_once_it_appears(self):
        tmp = tempfile.mkdtemp(prefix="camera_publish_test_")
        path = os.path.join(tmp, "appears_later.png")
        node = Node("cam_later", {"camera_type": "file", "file": path, "fps": 10,
                                  "retry_initial_s": 0.2, "retry_max_s": 1.0},
                    remaps=[("camera/image_raw", "/later/image_raw"), ("image_size", "/later/image_size")])
        images = TopicRecorder("/later/image_raw", Image)
        try:
            # Wait for the node to report the missing file (its start-up is slow on a loaded
            # machine), then give it 2 s of retries that must stay silent.
            deadline = time.time() + 15.0
            while path not in node.output() and time.time() < deadline:
                time.sleep(0.1)
            time.sleep(2.0)
            self.assertEqual(images.snapshot(), [])
            errors = [l for l in node.output().splitlines() if "ERROR" in l and path in l]
            self.assertEqual(len(errors), 1, node.output())
            img = np.zeros((240, 320, 3), np.uint8)
            img[:120, :160], img[:120, 160:] = (0, 0, 255), (0, 255, 0)
            img[120:, :160], img[120:, 160:] = (255, 0, 0), (255, 255, 255)
            cv2.imwrite(path + ".tmp.png", img)
            os.rename(path + ".tmp.png", path)
            t_file = time.time()
            self.assertTrue(images.wait_for(3, 5.0), node.output())
            first_s = images.snapshot()[0][0] - t_file
            print("file appeared: first frame after %.2f s (retry cap 1.0 s)" % first_s)
            self.assertLess(first_s, 2.0)
            m = images.snapshot()[-1][1]
            self.assertEqual((m.width, m.height), (640, 480))  # default size: resized from 320x240
            self.assertTrue(quadrant_colours_ok(image_to_bgr(m)))
        finally:
            images.close()
            node.stop()

    def test_4_a_network_stream_that_dies_is_reopened(self):
        # An MJPEG-over-HTTP camera, served by the (ROS-free) web_video_server server classes.
        from web_video_server.server import VideoServerApp
        from web_video_server.streams import StreamHub

        class Feed:
            def __init__(self):
                self.cb = None

            def subscribe(self, topic, kind, cb):  # StreamHub's subscriber: topic, message kind, callback
                self.cb = cb
                return topic

            def unsubscribe(self, handle):
                self.cb = None

        def start_camera(colour, port):
            feed = Feed()
            app = VideoServerApp(StreamHub(feed.subscribe, feed.unsubscribe),
                                 lambda: {"/cam": "sensor_msgs/Image"})
            bound = app.start("127.0.0.1", port)
            stop = threading.Event()

            def run():
                frame = np.full((120, 160, 3), colour, np.uint8)
                while not stop.wait(0.05):
                    if feed.cb:
                        feed.cb(array_to_image(frame))
            thread = threading.Thread(target=run, daemon=True)
            thread.start()
            return app, stop, bound

        app, stop, port = start_camera((0, 200, 0), 0)
        url = "http://127.0.0.1:%d/stream?topic=/cam" % port
        node = Node("cam_url", {"camera_type": "url", "url": url, "fps": 20, "width": 160,
                                "height": 120, "timeout_s": 2.0, "retry_initial_s": 0.2,
                                "retry_max_s": 1.0},
                    remaps=[("camera/image_raw", "/url/image_raw"), ("image_size", "/url/image_size")])
        images = TopicRecorder("/url/image_raw", Image)
        try:
            self.assertTrue(images.wait_for(5, 15.0), node.output())
            self.assertGreater(image_to_bgr(images.snapshot()[-1][1])[60, 80, 1], 180)
            stop.set()
            app.stop()
            t_dead = time.time()
            time.sleep(3.0)
            n_dead = len(images.snapshot())
            time.sleep(1.0)
            self.assertEqual(len(images.snapshot()), n_dead, "nothing is published while it is down")
            app, stop, _ = start_camera((0, 0, 200), port)  # back, now red
            t_back = time.time()
            deadline = t_back + 10.0
            red_at = None
            while time.time() < deadline and red_at is None:
                for t, m in images.snapshot()[n_dead:]:
                    if image_to_bgr(m)[60, 80, 2] > 180:
                        red_at = t
                        break
                time.sleep(0.05)
            self.assertIsNotNone(red_at, node.output())
            print("stream died at +0 s, came back at +%.1f s, frames again at +%.1f s"
                  % (t_back - t_dead, red_at - t_dead))
            self.assertLess(red_at - t_back, 3.0)
            self.assertIn("reopening", node.output())
            self.assertTrue(node.alive())
        finally:
            images.close()
            node.stop()
            stop.set()
            app.stop()


if __name__ == "__main__":
    rostest.rosrun(PKG, "test_camera_publisher", TestCameraPublisher, sys.argv)
