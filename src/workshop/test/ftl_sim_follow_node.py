#!/usr/bin/env python3
"""Follow the Leader end to end in sim_bot with the real detector (rostest node).

The whole FTL_demo.launch runs (sim_bot in world room_person_walk, detectnet with NanoDet,
AI_driver, jetbot_controller with the sim driver). A person stands 2.7 m ahead and 0.6 m to the
left (12 degrees off the robot's heading).
1. Approach: the robot turns to the person and drives until the box has the desired size
   (0.4 x 640 = 256 px), then holds. Once a 3 s window looks settled (distance range <= 0.3 m,
   heading error to the person's body <= 10 degrees, closer than at the start), the next 3 s
   are checked: distance within +-0.15 m of its median, heading error <= 10 degrees, box size
   within 15 % of the desired size.
2. /sim_bot/start_motion: the person walks 1.6 m to the robot's right, then 1 m further away
   (0.4 m/s). For 12 s the distance stays within 0.5 m of the settled distance and never below
   0.4 m; at the end the robot faces the person again (heading error <= 10 degrees).
Figures (settling time, distances, heading errors, detection rate) are logged and written to
$TEST_ARTIFACTS_DIR/ftl/follow_summary.json and a CSV of the trajectory.
"""
import json
import os
import sys
import time
import unittest

import numpy as np
import rospy
import rostest
from std_srvs.srv import Trigger

from ftl_testlib import (CAMERAMAN_BILLBOARD_WIDTH_M, CAMERAMAN_BODY_OFFSET_WIDTHS, Recorder,
                         artifacts_dir, geometry)

DESIRED_SIZE_PX = 0.4 * 640
WINDOW_S = 3.0
SETTLE_LIMIT_S = 40.0
FOLLOW_S = 12.0
BODY_OFFSET_M = CAMERAMAN_BODY_OFFSET_WIDTHS * CAMERAMAN_BILLBOARD_WIDTH_M


def track(states):
    """[(sim t, distance m, heading error deg, robot x, y)] of the first target."""
    out = []
    for s in states:
        d, h = geometry(s["robot"], s["targets"][0], BODY_OFFSET_M)
        out.append((s["t"], d, h, s["robot"]["x"], s["robot"]["y"]))
    return out


class FtlSimFollowTest(unittest.TestCase):
    def test_robot_approaches_holds_and_follows_the_walking_person(self):
        rec = Recorder()
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and not (rec.states_between(0) and rec.dets_between(0)):
            time.sleep(0.2)
        self.assertTrue(rec.states_between(0), "no /sim_bot/state")
        self.assertTrue(rec.dets_between(0), "no /detections/info")
        t_start = rospy.get_time()
        start = track(rec.states_between(0))[-1]
        rospy.loginfo("FTL: start distance %.2f m, heading error %.1f deg", start[1], start[2])

        # 1. approach and hold
        settled_at = None
        while rospy.get_time() - t_start < SETTLE_LIMIT_S:
            time.sleep(0.5)
            now = rospy.get_time()
            if now - t_start < WINDOW_S + 1.0:
                continue
            win = track(rec.states_between(now - WINDOW_S, now))
            d = np.array([w[1] for w in win])
            h = np.array([w[2] for w in win])
            if len(win) > 10 and d.max() - d.min() <= 0.3 and np.abs(h).max() <= 10.0 and \
                    d.mean() < start[1] - 0.1:
                settled_at = now
                break
        self.assertIsNotNone(settled_at, "the robot did not settle within %.0f s: %s" % (
            SETTLE_LIMIT_S, track(rec.states_between(rospy.get_time() - WINDOW_S))[-1:]))
        # then it must hold: the next WINDOW_S is what the figures and checks are about
        time.sleep(WINDOW_S)
        hold_end = rospy.get_time()
        win = track(rec.states_between(settled_at, hold_end))
        dist = np.array([w[1] for w in win])
        head = np.array([w[2] for w in win])
        settled_dist = float(np.median(dist))
        people = [b for _, _, boxes in rec.dets_between(settled_at, hold_end)
                  for b in boxes if b[0] == 1]
        sizes = [(b[4] + b[5]) / 2.0 for b in people]
        self.assertTrue(sizes, "no person detections while settled")
        rest_size = float(np.median(sizes))
        rospy.loginfo("FTL: settled after %.1f s at %.2f m (%.2f..%.2f), heading error %.1f..%.1f deg, "
                      "box size %.0f px (desired %.0f)", settled_at - t_start, settled_dist, dist.min(),
                      dist.max(), head.min(), head.max(), rest_size, DESIRED_SIZE_PX)
        self.assertLessEqual(np.abs(dist - settled_dist).max(), 0.15)
        self.assertLessEqual(np.abs(head).max(), 10.0)
        self.assertAlmostEqual(rest_size, DESIRED_SIZE_PX, delta=0.15 * DESIRED_SIZE_PX)

        # 2. the person walks; the robot follows
        rospy.wait_for_service("/sim_bot/start_motion", timeout=10)
        self.assertTrue(rospy.ServiceProxy("/sim_bot/start_motion", Trigger)().success)
        t_walk = rospy.get_time()
        time.sleep(FOLLOW_S)
        follow = track(rec.states_between(t_walk))
        fd = np.array([w[1] for w in follow])
        fh = np.array([w[2] for w in follow])
        robot_path_m = float(np.sum(np.hypot(np.diff([w[3] for w in follow]), np.diff([w[4] for w in follow]))))
        end_states = rec.states_between(rospy.get_time() - 1.0)
        person_moved_m = float(np.hypot(end_states[-1]["targets"][0]["x"] - 2.7,
                                        end_states[-1]["targets"][0]["y"] - 0.6))
        msgs = rec.dets_between(t_walk)
        seen = sum(1 for _, _, boxes in msgs if any(b[0] == 1 for b in boxes))
        rate_hz = len(msgs) / max(FOLLOW_S, 1e-6)
        summary = {
            "start_distance_m": start[1], "start_heading_error_deg": start[2],
            "settle_time_s": settled_at - t_start, "settled_distance_m": settled_dist,
            "settled_distance_range_m": [float(dist.min()), float(dist.max())],
            "settled_heading_error_deg": [float(head.min()), float(head.max())],
            "rest_box_size_px": rest_size, "desired_box_size_px": DESIRED_SIZE_PX,
            "follow_distance_m": [float(fd.min()), float(fd.max())],
            "follow_max_deviation_m": float(np.abs(fd - settled_dist).max()),
            "follow_max_heading_error_deg": float(np.abs(fh).max()),
            "final_heading_error_deg": float(fh[-1]), "final_distance_m": float(fd[-1]),
            "robot_path_m": robot_path_m, "person_moved_m": person_moved_m,
            "detections_hz": rate_hz, "person_seen_fraction": seen / max(len(msgs), 1),
        }
        rospy.loginfo("FTL summary: %s", json.dumps(summary, sort_keys=True))
        out = artifacts_dir("ftl")
        with open(os.path.join(out, "follow_summary.json"), "w") as f:
            json.dump(summary, f, indent=2, sort_keys=True)
        with open(os.path.join(out, "follow_track.csv"), "w") as f:
            f.write("sim_t_s,distance_m,heading_error_deg,robot_x_m,robot_y_m\n")
            for row in track(rec.states_between(0)):
                f.write("%.3f,%.3f,%.2f,%.3f,%.3f\n" % row)

        self.assertGreater(person_moved_m, 1.5, "the person did not walk")
        self.assertGreater(robot_path_m, 0.5, "the robot did not follow")
        self.assertLessEqual(np.abs(fd - settled_dist).max(), 0.5)
        self.assertGreaterEqual(fd.min(), 0.4)
        self.assertLessEqual(abs(fh[-1]), 10.0)


if __name__ == "__main__":
    rospy.init_node("ftl_sim_follow_test")
    rostest.rosrun("workshop", "ftl_sim_follow", FtlSimFollowTest, sys.argv)
