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
import unittest

import rospy
import rostest

from ftl_testlib import Recorder, approach_and_hold, artifacts_dir, check_follow, follow_walk, track


class FtlSimFollowTest(unittest.TestCase):
    def test_robot_approaches_holds_and_follows_the_walking_person(self):
        rec = Recorder()
        rec.wait_until_live(self)
        summary = approach_and_hold(self, rec)                            # 1. approach and hold
        walk = follow_walk(rec, summary["settled_distance_m"])           # 2. the person walks
        summary.update(walk)
        rospy.loginfo("FTL summary: %s", json.dumps(summary, sort_keys=True))
        out = artifacts_dir("ftl")
        with open(os.path.join(out, "follow_summary.json"), "w") as f:
            json.dump(summary, f, indent=2, sort_keys=True)
        with open(os.path.join(out, "follow_track.csv"), "w") as f:
            f.write("sim_t_s,distance_m,heading_error_deg,robot_x_m,robot_y_m\n")
            for row in track(rec.states_between(0)):
                f.write("%.3f,%.3f,%.2f,%.3f,%.3f\n" % row)
        check_follow(self, walk)


if __name__ == "__main__":
    rospy.init_node("ftl_sim_follow_test")
    rostest.rosrun("workshop", "ftl_sim_follow", FtlSimFollowTest, sys.argv)
