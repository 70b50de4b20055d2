#!/usr/bin/env python3
"""rostest node for posenet_ros_node.py fed with a real photo (skimage's astronaut) pasted into a
640x480 camera frame at different places, and with frames it cannot read.

Checks: the face keypoints come out in frame pixels and follow the photo when it moves; the
input header is kept; rgb8 and mono8 frames work; unsupported encodings and broken frames give an
empty Pose2DArray (the scenario stops) and the node keeps going; the overlay is drawn only for a
subscriber and shows the skeleton.
"""
import threading
import time
import unittest

import cv2
import numpy as np
import rospy
import rostest
import skimage.data
from sensor_msgs.msg import Image

from morbot_common.image_codec import array_to_image, image_to_bgr
from morbot_common.testing import wait_for
from posenet.msg import Pose2DArray

# Hand labels of the astronaut's face in the 512x512 photo (see tests/test_pose_photos.py).
FACE = {"nose": (223, 125), "left_eye": (247, 103), "right_eye": (203, 102)}
PHOTO_SCALE = 0.8
TOLERANCE_PX = 12.0


def frame_with_photo(offset_x_px, offset_y_px=30):
    photo = cv2.resize(skimage.data.astronaut()[:, :, ::-1], None, fx=PHOTO_SCALE, fy=PHOTO_SCALE,
                       interpolation=cv2.INTER_AREA)
    frame = np.full((480, 640, 3), 90, np.uint8)
    h = min(photo.shape[0], 480 - offset_y_px)
    w = min(photo.shape[1], 640 - offset_x_px)
    frame[offset_y_px:offset_y_px + h, offset_x_px:offset_x_px + w] = photo[:h, :w]
    return frame


def expected_face(offset_x_px, offset_y_px=30):
    return {n: (x * PHOTO_SCALE + offset_x_px, y * PHOTO_SCALE + offset_y_px) for n, (x, y) in FACE.items()}


class PosenetPhotoTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("posenet_photo_test")
        cls.pub = rospy.Publisher("/camera/image_raw", Image, queue_size=1)
        cls.lock = threading.Lock()
        cls.infos = []
        cls.overlays = []
        rospy.Subscriber("/pose_estimations/info", Pose2DArray, cls._on_info, queue_size=20)
        wait_for(lambda: cls.pub.get_num_connections() > 0, 60.0, 0.1)

    @classmethod
    def _on_info(cls, msg):
        with cls.lock:
            cls.infos.append(msg)

    def send_until(self, image_msg, predicate, timeout_s=20.0):
        """Publishes image_msg at 5 Hz (fresh stamp each time) until an info with that stamp
        satisfies predicate; returns it (or the last one with that stamp, or None)."""
        deadline = time.time() + timeout_s
        last = None
        while time.time() < deadline and not rospy.is_shutdown():
            image_msg.header.stamp = rospy.Time.now()
            image_msg.header.frame_id = "test_camera"
            stamp = image_msg.header.stamp
            self.pub.publish(image_msg)
            end = time.time() + 0.2
            while time.time() < end:
                with self.lock:
                    mine = [m for m in self.infos if m.header.stamp == stamp]
                if mine:
                    last = mine[-1]
                    if predicate(last):
                        return last
                time.sleep(0.01)
        return last

    @staticmethod
    def face_of(msg):
        return {msg.keypoint_names[i]: (msg.keypoints[i].x, msg.keypoints[i].y)
                for i in range(len(msg.keypoints)) if msg.keypoint_names[i] in FACE}

    def assert_face_at(self, msg, expected):
        self.assertIsNotNone(msg, "no Pose2DArray came back")
        face = self.face_of(msg)
        self.assertEqual(set(face), set(FACE), "face keypoints present: %s" % sorted(face))
        for name, (ex, ey) in expected.items():
            err = float(np.hypot(face[name][0] - ex, face[name][1] - ey))
            self.assertLessEqual(err, TOLERANCE_PX, "%s at %s, expected (%.0f, %.0f)" % (
                name, face[name], ex, ey))
        self.assertGreater(face["left_eye"][0], face["right_eye"][0])
        return face

    def has_face(self, msg):
        return set(self.face_of(msg)) == set(FACE)

    def test_1_face_keypoints_follow_the_photo_and_keep_the_header(self):
        xs = []
        for offset in (40, 140, 240):
            msg = self.send_until(array_to_image(frame_with_photo(offset)), self.has_face)
            face = self.assert_face_at(msg, expected_face(offset))
            self.assertEqual(msg.header.frame_id, "test_camera")
            self.assertEqual(len(msg.people), 1)
            self.assertEqual(list(msg.people[0].keypoint_names), list(msg.keypoint_names))
            xs.append(face["nose"][0])
        # 100 px of photo motion -> 100 px of nose motion, in the same direction.
        self.assertAlmostEqual(xs[1] - xs[0], 100.0, delta=10.0)
        self.assertAlmostEqual(xs[2] - xs[1], 100.0, delta=10.0)

    def test_2_rgb8_and_mono8_frames_work(self):
        bgr = frame_with_photo(100)
        rgb_msg = array_to_image(np.ascontiguousarray(bgr[:, :, ::-1]), encoding="rgb8")
        self.assert_face_at(self.send_until(rgb_msg, self.has_face), expected_face(100))
        mono = cv2.cvtColor(bgr, cv2.COLOR_BGR2GRAY)
        mono_msg = array_to_image(mono)
        self.assertEqual(mono_msg.encoding, "mono8")
        self.assert_face_at(self.send_until(mono_msg, self.has_face), expected_face(100))

    def test_3_bad_frames_give_empty_poses_and_the_node_keeps_going(self):
        bad_encoding = array_to_image(np.zeros((480, 640, 3), np.uint8))
        bad_encoding.encoding = "32FC1"
        truncated = array_to_image(frame_with_photo(100))
        truncated.data = truncated.data[:1000]
        empty = Image(encoding="bgr8")
        for bad in (bad_encoding, truncated, empty):
            msg = self.send_until(bad, lambda m: True, timeout_s=10.0)
            self.assertIsNotNone(msg, "no Pose2DArray for a bad frame (%s)" % bad.encoding)
            self.assertEqual(len(msg.keypoints), 0)
            self.assertEqual(len(msg.people), 0)
        # Still alive and correct afterwards.
        self.assert_face_at(self.send_until(array_to_image(frame_with_photo(60)), self.has_face),
                            expected_face(60))

    def test_4_overlay_only_for_a_subscriber_with_the_skeleton_drawn(self):
        got = []
        sub = rospy.Subscriber("/pose_estimations/overlay", Image, got.append, queue_size=5)
        try:
            bgr = frame_with_photo(140)
            deadline = time.time() + 20.0
            while not got and time.time() < deadline:
                self.send_until(array_to_image(bgr), self.has_face, timeout_s=1.0)
            self.assertTrue(got, "no overlay image while subscribed")
            overlay = image_to_bgr(got[-1])
            self.assertEqual(overlay.shape, (480, 640, 3))
            self.assertEqual(got[-1].header.frame_id, "test_camera")
            # The eye-to-eye link is drawn between the eyes' positions.
            face = expected_face(140)
            mid_x = int((face["left_eye"][0] + face["right_eye"][0]) / 2)
            mid_y = int((face["left_eye"][1] + face["right_eye"][1]) / 2)
            patch = np.abs(overlay[mid_y - 4:mid_y + 5, mid_x - 2:mid_x + 3].astype(int)
                           - bgr[mid_y - 4:mid_y + 5, mid_x - 2:mid_x + 3].astype(int))
            self.assertGreater(patch.max(), 60, "nothing drawn between the eyes")
            changed = (np.abs(overlay.astype(int) - bgr.astype(int)).max(axis=2) > 30).mean()
            self.assertLess(changed, 0.05, "the overlay should be the frame plus thin lines")
        finally:
            sub.unregister()
        # Unsubscribed: the node stops publishing overlays.
        time.sleep(1.0)
        count = len(got)
        self.send_until(array_to_image(frame_with_photo(140)), self.has_face, timeout_s=2.0)
        time.sleep(0.5)
        self.assertEqual(len(got), count)


if __name__ == "__main__":
    rostest.rosrun("posenet", "posenet_photo", PosenetPhotoTest)
