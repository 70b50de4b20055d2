#!/usr/bin/env python3
"""Two simulated robots on one master, each in its own namespace (rostest node).

two_robots_sim.test starts FTL_demo.launch with ns:=r1 (world room_person_walk) and
line_follow.launch with ns:=r2 (world line_track_yellow), both with sim:=true
with_controller:=true, under one roscore. One test checks, in this order:
1. The graph: nothing publishes the root /cmd_vel (and no message arrives there during the whole
   test); /r1/cmd_vel comes only from /r1/AI_driver, /r2/cmd_vel only from /r2/line_follower;
   each robot's sim_bot/cmd_vel goes from its own controller to its own sim_bot; every topic a
   robot's node publishes lies under its namespace (except /rosout, /tf, /tf_static). Each sim
   robot is in its own world, and its odometry and scan frames carry its prefix (r1/odom,
   r2/laser).
2. r1 does Follow the Leader as ftl_sim_follow demands (same thresholds): it settles in front of
   the person (distance range <= 0.3 m and heading error <= 10 degrees over 3 s, closer than at
   the start), holds for 3 s (distance within 0.15 m of its median, heading error <= 10 degrees,
   box size within 15 % of 0.4 x 640 px), then follows the walking person for 12 s (distance
   within 0.5 m of the settled one, never below 0.4 m, facing the person at the end).
3. r2, driving at the same time, completes a lap of the yellow loop never more than 5 cm from
   the line (line_follow_yellow's demand), without a collision.
4. Cross-talk: with both drivers stopped (their nodes shut down through the master; each
   controller's deadman then stops its robot), a turn command published on /r1/cmd_vel turns r1
   by more than 45 degrees in 2 s while r2's pose does not change (< 1 mm, < 0.1 degree).
Figures go to $TEST_ARTIFACTS_DIR/two_robots/summary.json.
"""
import json
import math
import os
import sys
import threading
import time
import unittest

import numpy as np
import rosgraph
import rosnode
import rospy
import rostest
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from sensor_msgs.msg import LaserScan

from ftl_testlib import Recorder, approach_and_hold, artifacts_dir, check_follow, follow_walk
from line_follow_testlib import GroundTruth, LapCounter, rms
from sim_bot.world import load_world

LAP_LIMIT_S = 70.0          # from the first r2 state; the lap takes ~30 s at 0.3 m/s
SHARED_TOPICS = ("/rosout", "/tf", "/tf_static")


class FrameRecorder:
    """header.frame_id (and child_frame_id) of the first odometry and scan of each robot."""

    def __init__(self, robots):
        self.frames = {}
        self.lock = threading.Lock()
        for ns in robots:
            rospy.Subscriber(ns + "/odom", Odometry, self._on, callback_args=ns + "/odom")
            rospy.Subscriber(ns + "/scan", LaserScan, self._on, callback_args=ns + "/scan")

    def _on(self, msg, topic):
        with self.lock:
            if topic not in self.frames:
                self.frames[topic] = (msg.header.frame_id, getattr(msg, "child_frame_id", ""))


class TwoRobotsSimTest(unittest.TestCase):
    def test_two_namespaced_robots_do_their_own_jobs_on_one_master(self):
        root_cmds = []
        rospy.Subscriber("/cmd_vel", Twist, lambda m: root_cmds.append(rospy.get_time()))
        ftl = Recorder(cmd_topic="/r1/cmd_vel", ns="/r1")
        line = GroundTruth(ns="/r2")
        frames = FrameRecorder(("/r1", "/r2"))
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and not (
                ftl.states_between(0) and ftl.dets_between(0) and line.snapshot()[0]
                and len(frames.frames) == 4):
            time.sleep(0.2)
        self.assertTrue(ftl.states_between(0), "no /r1/sim_bot/state")
        self.assertTrue(ftl.dets_between(0), "no /r1/detections/info")
        self.assertTrue(line.snapshot()[0], "no /r2/sim_bot/state")
        summary = {}

        # 1. the graph, the worlds, the frames
        pubs, subs, _ = rosgraph.Master(rospy.get_name()).getSystemState()
        pubs, subs = dict(pubs), dict(subs)
        self.assertNotIn("/cmd_vel", pubs, "something publishes the root /cmd_vel")
        self.assertEqual(pubs.get("/r1/cmd_vel"), ["/r1/AI_driver"])
        self.assertEqual(pubs.get("/r2/cmd_vel"), ["/r2/line_follower"])
        for ns in ("/r1", "/r2"):
            self.assertEqual(pubs.get(ns + "/sim_bot/cmd_vel"), [ns + "/jetbot_controller"])
            self.assertEqual(subs.get(ns + "/sim_bot/cmd_vel"), [ns + "/sim_bot"])
            readers = subs.get(ns + "/camera/image_raw", [])
            self.assertTrue(readers, "nobody reads %s/camera/image_raw" % ns)
            self.assertEqual([n for n in readers if not n.startswith(ns + "/")], [],
                             "another robot's node reads %s/camera/image_raw" % ns)
        stray = sorted("%s by %s" % (topic, node) for topic, nodes in pubs.items()
                       for node in nodes for ns in ("/r1/", "/r2/")
                       if node.startswith(ns) and not topic.startswith(ns)
                       and topic not in SHARED_TOPICS)
        self.assertEqual(stray, [], "robot nodes publishing outside their namespace")
        self.assertEqual(ftl.states_between(0)[-1]["world"], "room_person_walk")
        self.assertIsNone(ftl.states_between(0)[-1].get("distance_to_line"))
        self.assertIsNotNone(line.snapshot()[0][-1]["dist"], "r2's world has no line")
        self.assertEqual(len(ftl.states_between(0)[-1]["targets"]), 1)
        self.assertEqual(line.snapshot()[0][-1]["targets"], [])
        self.assertEqual(frames.frames.get("/r1/odom"), ("r1/odom", "r1/base_link"))
        self.assertEqual(frames.frames.get("/r2/odom"), ("r2/odom", "r2/base_link"))
        self.assertEqual(frames.frames.get("/r1/scan"), ("r1/laser", ""))
        self.assertEqual(frames.frames.get("/r2/scan"), ("r2/laser", ""))

        # 2. r1: Follow the Leader (approach, hold, follow), as ftl_sim_follow demands
        hold = approach_and_hold(self, ftl, who="r1")
        walk = follow_walk(ftl, hold["settled_distance_m"], ns="/r1")
        summary["r1_ftl"] = {k: v for k, v in dict(hold, **walk).items() if k in (
            "start_distance_m", "settle_time_s", "settled_distance_m", "rest_box_size_px",
            "follow_max_deviation_m", "final_heading_error_deg", "robot_path_m", "person_moved_m",
            "detections_hz")}
        summary["r1_ftl"]["follow_min_distance_m"] = walk["follow_distance_m"][0]
        check_follow(self, walk, who="r1")

        # 3. r2: one lap of the yellow loop, as line_follow_yellow demands
        world = load_world("line_track_yellow")
        lap = LapCounter([p for p in world.line_polylines if np.allclose(p[0], p[-1])][0])
        used, done_idx = 0, None
        t_first = line.snapshot()[0][0]["wall"]
        while done_idx is None and rospy.get_time() - t_first < LAP_LIMIT_S:
            states, _ = line.snapshot()
            for i in range(used, len(states)):
                if abs(lap.update(states[i]["x"], states[i]["y"])) >= lap.perimeter_m:
                    done_idx = i
                    break
            used = len(states)
            if done_idx is None:
                time.sleep(0.2)
        states, _ = line.snapshot()
        lap_states = states[:done_idx + 1] if done_idx is not None else states
        dists = [s["dist"] for s in lap_states if s["dist"] is not None]
        summary["r2_line"] = {
            "lap_complete": done_idx is not None, "progress_m": abs(lap.progress_m),
            "lap_length_m": lap.perimeter_m, "max_distance_mm": 1e3 * max(dists),
            "rms_distance_mm": 1e3 * rms(dists), "lap_time_s": lap_states[-1]["t"] - lap_states[0]["t"],
            "collisions": sum(1 for s in lap_states if s["collision"])}
        self.assertIsNotNone(done_idx, "r2: lap not completed within %.0f s (%.2f of %.2f m)"
                             % (LAP_LIMIT_S, abs(lap.progress_m), lap.perimeter_m))
        self.assertGreater(len(dists), 200)
        self.assertLessEqual(max(dists), 0.05, "r2 left the line: %.1f mm" % (1e3 * max(dists)))
        self.assertEqual(summary["r2_line"]["collisions"], 0)

        # 4. a command on /r1/cmd_vel moves r1 only
        self.assertEqual(rosnode.kill_nodes(["/r1/AI_driver", "/r2/line_follower"])[1], [])
        time.sleep(1.5)      # past each controller's 0.5 s deadman
        r1_before = ftl.states_between(rospy.get_time() - 0.3)[-1]["robot"]
        r2_before = line.snapshot()[0][-1]
        self.assertLess(abs(r1_before["wz"]) + abs(r1_before["v"]), 1e-6, "r1 still moving")
        self.assertLess(abs(r2_before["wz"]) + abs(r2_before["v"]), 1e-6, "r2 still moving")
        pub = rospy.Publisher("/r1/cmd_vel", Twist, queue_size=1)
        cmd = Twist()
        cmd.angular.z = 1.0
        t_cmd = rospy.get_time()
        while rospy.get_time() - t_cmd < 2.0:
            pub.publish(cmd)
            time.sleep(0.05)
        time.sleep(0.3)
        r1_after = ftl.states_between(rospy.get_time() - 0.3)[-1]["robot"]
        r2_after = line.snapshot()[0][-1]
        r1_turn_deg = abs(math.degrees(math.atan2(math.sin(r1_after["yaw"] - r1_before["yaw"]),
                                                  math.cos(r1_after["yaw"] - r1_before["yaw"]))))
        r2_moved_mm = 1e3 * math.hypot(r2_after["x"] - r2_before["x"], r2_after["y"] - r2_before["y"])
        r2_turn_deg = abs(math.degrees(r2_after["yaw"] - r2_before["yaw"]))
        summary["cross_talk"] = {"r1_turn_deg": r1_turn_deg, "r2_moved_mm": r2_moved_mm,
                                 "r2_turn_deg": r2_turn_deg, "root_cmd_vel_messages": len(root_cmds)}
        rospy.loginfo("two robots: %s", json.dumps(summary, sort_keys=True))
        print("two robots: %s" % json.dumps(summary, sort_keys=True))
        with open(os.path.join(artifacts_dir("two_robots"), "summary.json"), "w") as f:
            json.dump(summary, f, indent=2, sort_keys=True)
        self.assertGreater(r1_turn_deg, 45.0, "r1 did not obey /r1/cmd_vel")
        self.assertLess(r2_moved_mm, 1.0, "r2 moved on a command for r1")
        self.assertLess(r2_turn_deg, 0.1, "r2 turned on a command for r1")
        self.assertEqual(root_cmds, [], "messages arrived on the root /cmd_vel")


if __name__ == "__main__":
    rospy.init_node("two_robots_sim_test")
    rostest.rosrun("workshop", "two_robots_sim", TwoRobotsSimTest, sys.argv)
