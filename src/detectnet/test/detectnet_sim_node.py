#!/usr/bin/env python3
"""rostest node: detectnet fed by sim_bot's camera (world room_person_walk, robot standing still).

A person (the cameraman photo) stands 2.7 m ahead and 0.6 m to the left; on /sim_bot/start_motion
they walk 1.6 m to the robot's right, then 1 m away. The person (id 1) must be detected in the
simulated frames, and the box centre must follow them: its x grows as they walk right, in step
with the bearing computed from the simulator's ground truth (image x = cx + f * tan(-bearing)).
"""
import json
import math
import sys
import threading
import time
import unittest

import numpy as np
import rospy
import rostest
from std_msgs.msg import String
from std_srvs.srv import Trigger
from vision_msgs.msg import Detection2DArray

W = 640
FOCAL_PX = (W / 2.0) / math.tan(math.radians(62.0) / 2.0)   # sim camera: 62 deg horizontal FOV


class DetectNetSimTest(unittest.TestCase):
    def test_the_detected_person_follows_the_walking_target(self):
        lock = threading.Lock()
        dets, states = [], []

        def on_dets(msg):
            people = [d for d in msg.detections if d.results and d.results[0].id == 1]
            best = max(people, key=lambda d: d.results[0].score) if people else None
            with lock:
                dets.append((msg.header.stamp.to_sec(), best.bbox.center.x if best else None,
                             best.results[0].score if best else None))

        def on_state(msg):
            s = json.loads(msg.data)
            r, t = s["robot"], s["targets"][0]
            bearing = math.atan2(t["y"] - r["y"], t["x"] - r["x"]) - r["yaw"]
            with lock:
                states.append((rospy.get_time(), bearing))

        rospy.Subscriber("/detections/info", Detection2DArray, on_dets, queue_size=100)
        rospy.Subscriber("/sim_bot/state", String, on_state, queue_size=100)
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and len(dets) < 5:
            time.sleep(0.2)
        self.assertGreaterEqual(len(dets), 5, "no detections from the simulated camera")
        time.sleep(1.0)
        rospy.wait_for_service("/sim_bot/start_motion", timeout=10)
        t_walk = rospy.get_time()
        self.assertTrue(rospy.ServiceProxy("/sim_bot/start_motion", Trigger)().success)
        time.sleep(7.0)
        with lock:
            before = [x for t, x, _ in dets if t < t_walk and x is not None]
            during = [(t, x, s) for t, x, s in dets if t >= t_walk]
            st = list(states)
        seen = [d for d in during if d[1] is not None]
        rospy.loginfo("detectnet in sim: %d frames while walking, person in %d (scores %.2f..%.2f); "
                      "centre x %.0f px before, %.0f px at the end", len(during), len(seen),
                      min(s for _, _, s in seen), max(s for _, _, s in seen), np.median(before),
                      np.median([x for _, x, _ in seen[-3:]]))
        self.assertGreaterEqual(len(seen), 0.8 * len(during))
        # predicted image x of the billboard centre from the ground-truth bearing at each stamp
        times = np.array([t for t, _ in st])
        bearings = np.array([b for _, b in st])
        pred = [W / 2.0 - FOCAL_PX * math.tan(np.interp(t, times, bearings)) for t, _, _ in seen]
        got = [x for _, x, _ in seen]
        corr = float(np.corrcoef(pred, got)[0, 1])
        shift = float(np.median(got[-3:]) - np.median(before))
        pred_shift = float(pred[-1] - (W / 2.0 - FOCAL_PX * math.tan(np.interp(t_walk, times, bearings))))
        rospy.loginfo("detectnet in sim: box centre moved %+.0f px (billboard centre %+.0f px), "
                      "correlation with the ground truth %.3f", shift, pred_shift, corr)
        self.assertGreater(shift, 150.0)                       # walked to the right: x grows
        self.assertAlmostEqual(shift, pred_shift, delta=0.25 * abs(pred_shift))
        self.assertGreater(corr, 0.95)


if __name__ == "__main__":
    rospy.init_node("detectnet_sim_test")
    rostest.rosrun("detectnet", "detectnet_sim", DetectNetSimTest, sys.argv)
