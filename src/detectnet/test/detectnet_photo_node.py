#!/usr/bin/env python3
"""rostest node: the detectnet node fed with real photos by a test camera publisher.

The test publishes 640x480 frames (Grace Hopper's portrait from matplotlib, pasted at a position
that changes; skimage's grey cameraman as mono8; an empty grey room; a 16UC1 depth-like frame) on
/camera/image_raw at 10 Hz and checks what detectnet publishes:
  - a person (id 1) whose bbox centre follows the photo left and right, with the input header;
  - an empty Detection2DArray for an empty scene (reference nodes publish nothing);
  - the overlay only while subscribed, with boxes drawn;
  - mono8 works; rgb8 and bgra8 give the same person as bgr8; 16UC1 gets a throttled error naming the encoding and the node keeps working;
  - vision_info (latched) and the class labels on the parameter server;
  - a missing model file: the node exits non-zero with one error naming the file.
"""
import os
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import cv2
import numpy as np
import rospy
import rostest
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import Image
from vision_msgs.msg import Detection2DArray, VisionInfo

from morbot_common.image_codec import array_to_image, image_to_bgr

W, H = 640, 480
PHOTO_W, PHOTO_H = 300, 352


def grace_photo():
    import matplotlib
    img = cv2.imread(os.path.join(matplotlib.get_data_path(), "sample_data", "grace_hopper.jpg"))
    return cv2.resize(img, (PHOTO_W, PHOTO_H))


def frame_with_photo(photo, left_px):
    frame = np.full((H, W, 3), 128, np.uint8)
    top = (H - photo.shape[0]) // 2
    frame[top:top + photo.shape[0], left_px:left_px + photo.shape[1]] = photo
    return frame


class Camera:
    """Publishes the current frame at rate_hz with a fresh stamp and a sequence number."""

    def __init__(self, topic="/camera/image_raw", rate_hz=10.0):
        self.pub = rospy.Publisher(topic, Image, queue_size=1)
        self.lock = threading.Lock()
        self.msg = None
        self.sent = {}   # stamp (float s) -> label of the frame
        self.period_s = 1.0 / rate_hz
        threading.Thread(target=self._run, daemon=True).start()

    def show(self, msg, label):
        with self.lock:
            self.msg, self.label = msg, label

    def _run(self):
        seq = 0
        while not rospy.is_shutdown():
            with self.lock:
                msg, label = self.msg, getattr(self, "label", None)
            if msg is not None:
                seq += 1
                msg.header.stamp = rospy.Time.now()
                msg.header.frame_id = "test_camera_%d" % seq
                self.sent[msg.header.stamp.to_sec()] = label
                self.pub.publish(msg)
            time.sleep(self.period_s)


class Collector:
    def __init__(self, topic, msg_type):
        self.lock = threading.Lock()
        self.msgs = []
        self.sub = rospy.Subscriber(topic, msg_type, self._cb, queue_size=20, buff_size=2 ** 24)

    def _cb(self, msg):
        with self.lock:
            self.msgs.append((time.monotonic(), msg))

    def since(self, t0):
        with self.lock:
            return [m for t, m in self.msgs if t >= t0]


class DetectNetNodeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("detectnet_node_test")
        cls.camera = Camera()
        cls.info = Collector("/detections/info", Detection2DArray)
        cls.rosout = Collector("/rosout", Log)
        cls.photo = grace_photo()
        # The model loads in a few seconds; wait for the first answer before any case runs.
        cls.camera.show(array_to_image(np.full((H, W, 3), 128, np.uint8)), "warmup")
        deadline = time.monotonic() + 60
        while not cls.info.since(0) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert cls.info.since(0), "detectnet published nothing within 60 s"

    def show_and_collect(self, msg, label, n=4, timeout_s=15.0):
        """Shows a frame and returns the first n Detection2DArrays computed from it."""
        self.camera.show(msg, label)
        t0 = time.monotonic()
        got = []
        while time.monotonic() - t0 < timeout_s and len(got) < n:
            time.sleep(0.05)
            got = [m for m in self.info.since(t0)
                   if self.camera.sent.get(m.header.stamp.to_sec()) == label]
        return got[:n]

    def test_1_person_box_follows_the_photo_and_keeps_the_input_header(self):
        centres = []
        for left in (20, 180, 340):
            label = "grace_at_%d" % left
            msgs = self.show_and_collect(array_to_image(frame_with_photo(self.photo, left)), label)
            self.assertGreaterEqual(len(msgs), 3, "too few results for %s" % label)
            for m in msgs:
                people = [d for d in m.detections if d.results and d.results[0].id == 1]
                self.assertEqual(len(people), 1, "%s: %s" % (label, m.detections))
                d = people[0]
                self.assertGreaterEqual(d.results[0].score, 0.5)
                self.assertLessEqual(d.results[0].score, 1.0)
                self.assertTrue(m.header.frame_id.startswith("test_camera_"))
                self.assertEqual(d.header.stamp, m.header.stamp)
                # the box covers the pasted photo: width and height within 25 % of it
                self.assertAlmostEqual(d.bbox.size_x, PHOTO_W, delta=0.25 * PHOTO_W)
                self.assertAlmostEqual(d.bbox.size_y, PHOTO_H, delta=0.25 * PHOTO_H)
                self.assertTrue(all(len(x.results) > 0 for x in m.detections))
            centres.append(np.median([[d.bbox.center.x for d in m.detections if d.results[0].id == 1][0]
                                      for m in msgs]))
        rospy.loginfo("person centre x at photo left 20/180/340 px: %s", centres)
        shifts = np.diff(centres)
        self.assertTrue(np.allclose(shifts, [160, 160], atol=15), centres)

    def test_2_an_empty_scene_publishes_an_empty_array(self):
        msgs = self.show_and_collect(array_to_image(np.full((H, W, 3), 128, np.uint8)), "empty")
        self.assertGreaterEqual(len(msgs), 3)
        self.assertTrue(all(len(m.detections) == 0 for m in msgs), [len(m.detections) for m in msgs])

    def test_3_overlay_is_published_while_subscribed_and_shows_the_box(self):
        frame = frame_with_photo(self.photo, 180)
        self.camera.show(array_to_image(frame), "overlay")
        overlay = Collector("/detections/overlay", Image)
        t0 = time.monotonic()
        while time.monotonic() - t0 < 15 and len(overlay.since(t0)) < 3:
            time.sleep(0.05)
        got = overlay.since(t0)
        self.assertGreaterEqual(len(got), 3, "no overlay while subscribed")
        img = image_to_bgr(got[-1])
        self.assertEqual((got[-1].encoding, img.shape), ("bgr8", (H, W, 3)))
        changed = np.any(img != frame, axis=2)
        # drawing covers a box outline and a label, not the whole picture
        self.assertGreater(int(changed.sum()), 500)
        self.assertLess(int(changed.sum()), int(0.2 * W * H))
        overlay.sub.unregister()

    def test_4_mono8_frames_are_detected(self):
        import skimage.data
        frame = np.full((H, W), 128, np.uint8)
        frame[:, 80:560] = cv2.resize(skimage.data.camera(), (480, 480))
        msgs = self.show_and_collect(array_to_image(frame, encoding="mono8"), "mono8")
        self.assertGreaterEqual(len(msgs), 3)
        for m in msgs:
            people = [d for d in m.detections if d.results[0].id == 1]
            self.assertTrue(people, "no person in the mono8 cameraman frame")
            self.assertGreaterEqual(people[0].results[0].score, 0.5)

    def test_4b_rgb8_and_bgra8_frames_give_the_same_person_as_bgr8(self):
        frame = frame_with_photo(self.photo, 180)
        results = {}
        for encoding, data in (("bgr8", frame), ("rgb8", frame[:, :, ::-1]),
                               ("bgra8", np.dstack([frame, np.full((H, W), 255, np.uint8)]))):
            msgs = self.show_and_collect(array_to_image(data, encoding=encoding), encoding, n=2)
            self.assertGreaterEqual(len(msgs), 2, encoding)
            people = [d for d in msgs[-1].detections if d.results[0].id == 1]
            self.assertEqual(len(people), 1, encoding)
            results[encoding] = (people[0].results[0].score, people[0].bbox.center.x, people[0].bbox.size_x)
        ref = results["bgr8"]
        # The decoded BGR pixels are identical, so the results must be too (a swapped channel order
        # moves the score by ~0.005 and the box width by ~5 px on this frame).
        for encoding, got in results.items():
            self.assertAlmostEqual(got[0], ref[0], delta=1e-5, msg=encoding)
            self.assertAlmostEqual(got[1], ref[1], delta=1e-3, msg=encoding)
            self.assertAlmostEqual(got[2], ref[2], delta=1e-3, msg=encoding)

    def test_5_unsupported_encoding_is_rejected_with_an_error_and_the_node_keeps_running(self):
        depth = Image()
        depth.height, depth.width, depth.encoding = H, W, "16UC1"
        depth.step = W * 2
        depth.data = np.full((H, W), 1000, np.uint16).tobytes()
        t0 = time.monotonic()
        self.camera.show(depth, "depth")
        time.sleep(3.0)
        errors = [m for m in self.rosout.since(t0) if m.name.endswith("detectnet") and "16UC1" in m.msg]
        self.assertTrue(errors, "no error naming 16UC1 in /rosout")
        self.assertEqual(errors[0].level, Log.ERROR)
        # throttled: ~30 bad frames in 3 s, at most one message per 5 s
        self.assertLessEqual(len(errors), 2)
        during = [m for m in self.info.since(t0) if self.camera.sent.get(m.header.stamp.to_sec()) == "depth"]
        self.assertTrue(all(len(m.detections) == 0 for m in during))
        msgs = self.show_and_collect(array_to_image(frame_with_photo(self.photo, 180)), "after_depth")
        self.assertGreaterEqual(len(msgs), 3, "the node stopped after the 16UC1 frames")
        self.assertTrue(all(any(d.results[0].id == 1 for d in m.detections) for m in msgs))

    def test_6_vision_info_and_class_labels(self):
        info = rospy.wait_for_message("/detectnet/vision_info", VisionInfo, timeout=10)
        self.assertEqual(info.database_location, "/detectnet/class_labels")
        self.assertIn("nanodet", info.method)
        labels = rospy.get_param(info.database_location)
        self.assertEqual(len(labels), 91)
        self.assertEqual((labels[0], labels[1], labels[90]), ("unlabeled", "person", "toothbrush"))

    def test_7_a_missing_model_file_gives_one_clear_error_and_a_non_zero_exit(self):
        missing = os.path.join(tempfile.gettempdir(), "detectnet_test_no_such_model_%d.onnx" % os.getpid())
        cmd = ["rosrun", "detectnet", "detectnet_ros_node.py", "__name:=detectnet_missing_model",
               "_model_path:=" + missing, "_input_topic:=/unused_image"]
        t0 = time.monotonic()
        proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=60,
                              env=dict(os.environ))
        out = proc.stdout.decode(errors="replace")
        self.assertNotEqual(proc.returncode, 0, out)
        self.assertIn(missing, out)
        self.assertEqual(sum(missing in line for line in out.splitlines()), 1, out)
        self.assertLess(time.monotonic() - t0, 30)


if __name__ == "__main__":
    rostest.rosrun("detectnet", "detectnet_photo", DetectNetNodeTest, sys.argv)
