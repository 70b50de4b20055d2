#!/usr/bin/env python3
"""rostest node: posenet_node fed by sim_bot's camera (world face_close: a portrait 0.7 m ahead).

The robot does not move (no controller). Before the motion the face keypoints (nose, left_eye,
right_eye) are reported near the image centre with left_eye at the larger x; after
/sim_bot/start_motion the person steps 0.25 m to the robot's left, so the face must move to
smaller x by about f * 0.25 / 0.7 px (f = 320 / tan(31 deg), the sim camera's focal length):
~190 px. Keypoint scores and positions are logged.
"""
import math
import threading
import time
import unittest

import rospy
import rostest
from std_srvs.srv import Trigger

from posenet.msg import Pose2DArray

FACE = ("nose", "left_eye", "right_eye")
FOCAL_PX = 320.0 / math.tan(math.radians(31.0))
STEP_M, DISTANCE_M = 0.25, 0.7


class PosenetSimTest(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.msgs = []
        rospy.Subscriber("/pose_estimations/info", Pose2DArray, self.on_info, queue_size=50)

    def on_info(self, msg):
        with self.lock:
            self.msgs.append((rospy.get_time(), msg))

    def face_after(self, t0_s, timeout_s, predicate=lambda face: True):
        """The face {name: (x, y)} of the first message received after t0_s with all three face
        keypoints that satisfies predicate."""
        deadline = time.time() + timeout_s
        while time.time() < deadline and not rospy.is_shutdown():
            with self.lock:
                msgs = [m for t, m in self.msgs if t > t0_s]
            for msg in msgs:
                face = {msg.keypoint_names[i]: (msg.keypoints[i].x, msg.keypoints[i].y)
                        for i in range(len(msg.keypoints)) if msg.keypoint_names[i] in FACE}
                if len(face) == 3 and predicate(face):
                    return face, msg
            time.sleep(0.05)
        return None, None

    def test_face_keypoints_move_left_when_the_person_steps_left(self):
        before, msg = self.face_after(0.0, 90.0)
        self.assertIsNotNone(before, "no Pose2DArray with nose and both eyes from the sim camera")
        self.assertEqual(msg.header.frame_id, "camera")
        self.assertGreater(before["left_eye"][0], before["nose"][0])
        self.assertGreater(before["nose"][0], before["right_eye"][0])
        self.assertLess(abs(before["nose"][0] - 320.0), 60.0, "the face is ahead: near the centre")
        rospy.loginfo("face before the step: %s, scores %s", before, list(msg.scores[:3]))

        rospy.wait_for_service("/sim_bot/start_motion", 10.0)
        self.assertTrue(rospy.ServiceProxy("/sim_bot/start_motion", Trigger)().success)
        t_start = rospy.get_time()
        expected_shift = FOCAL_PX * STEP_M / DISTANCE_M
        # The step takes 1.25 s; wait until the nose has moved at least 80 % of the way.
        after, msg = self.face_after(t_start + 1.3, 20.0,
                                     lambda f: f["nose"][0] < before["nose"][0] - 0.8 * expected_shift)
        self.assertIsNotNone(after, "the face did not move left by %.0f px" % (0.8 * expected_shift))
        time.sleep(1.0)
        with self.lock:
            last = self.msgs[-1][1]
        names = list(last.keypoint_names)
        final = {n: last.keypoints[names.index(n)].x for n in FACE if n in names}
        self.assertEqual(len(final), 3, "face keypoints lost after the step: %s" % names)
        shift = before["nose"][0] - final["nose"]
        rospy.loginfo("nose moved %.1f px to the left (expected ~%.0f)", shift, expected_shift)
        self.assertAlmostEqual(shift, expected_shift, delta=0.2 * expected_shift)
        for name in FACE:
            self.assertLess(final[name], before[name][0] - 0.7 * expected_shift, name)


if __name__ == "__main__":
    rospy.init_node("posenet_sim_test")
    rostest.rosrun("posenet", "posenet_sim", PosenetSimTest)
