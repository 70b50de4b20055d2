#!/usr/bin/env python3
"""rostest node for tfinl_sim.test (and tfinl_sim_no_controller.test, ~mode still): the robot drives on the floor strip for duration_s, never
leaves the floor (ground truth, every /sim_bot/state message), covers >= min_distance_m and ends
stopped at the dead end (~require_dead_end, default true; false for a room the robot roams). Writes tfinl/summary.json and tfinl/trajectory.csv as artefacts."""
import csv
import json
import math
import os
import threading
import time
import unittest

import cv2
import numpy as np
import rospy
import rostest
from geometry_msgs.msg import Twist
from std_msgs.msg import String

from morbot_common.testing import artifacts_dir
from sim_bot.world import load_world

STILL_MPS = 0.01         # |v| below this counts as stopped
MOVING_MPS = 0.03        # |v| above this counts as moving
STOP_MIN_S = 0.5         # a stop lasts at least this long to count


class LavaMargin:
    """Distance (m) from world points to the nearest non-floor (lava or outside), from a 5 mm
    raster of World.floor_mask and its Euclidean distance transform."""

    def __init__(self, world, res_m=0.005):
        x0, y0, x1, y1 = world.bounds
        self.res, self.x0, self.y0 = res_m, x0, y0
        xs = x0 + res_m * np.arange(int((x1 - x0) / res_m) + 1)
        ys = y0 + res_m * np.arange(int((y1 - y0) / res_m) + 1)
        gx, gy = np.meshgrid(xs, ys)
        floor = world.floor_mask(gx.ravel(), gy.ravel()).reshape(gx.shape).astype(np.uint8)
        # outside the bounds is not floor either (a room without lava: the margin to its walls)
        floor = np.pad(floor, 1)
        self.dist_m = cv2.distanceTransform(floor, cv2.DIST_L2, 5)[1:-1, 1:-1] * res_m

    def at(self, points):
        cols = np.clip(np.round((points[:, 0] - self.x0) / self.res).astype(int), 0, self.dist_m.shape[1] - 1)
        rows = np.clip(np.round((points[:, 1] - self.y0) / self.res).astype(int), 0, self.dist_m.shape[0] - 1)
        return self.dist_m[rows, cols]


class TfinlSimTest(unittest.TestCase):
    def setUp(self):
        rospy.init_node("tfinl_sim_check")
        self.world = load_world(rospy.get_param("~world", "lava_corridor"))
        self.margin = LavaMargin(self.world)
        self.lock = threading.Lock()
        self.states = []
        self.cmds = []
        rospy.Subscriber("/sim_bot/state", String, self.on_state, queue_size=100)
        rospy.Subscriber("/cmd_vel", Twist, self.on_cmd, queue_size=100)

    def on_state(self, msg):
        with self.lock:
            self.states.append(json.loads(msg.data))

    def on_cmd(self, msg):
        with self.lock:
            self.cmds.append((rospy.get_time(), msg.linear.x, msg.angular.z))

    def test_drives_on_the_floor_and_stops_at_the_dead_end(self):
        if rospy.get_param("~mode", "drive") == "still":
            return self.check_still()
        duration_s = rospy.get_param("~duration_s", 60.0)
        deadline = time.monotonic() + 60
        while not rospy.is_shutdown():   # the clock starts with the first command that moves
            with self.lock:
                moving = any(c[1] > 0 for c in self.cmds)
            if moving:
                break
            self.assertLess(time.monotonic(), deadline, "seg_drive never commanded a move")
            time.sleep(0.1)
        with self.lock:
            first = len(self.states)
        t_end = time.monotonic() + duration_s
        while time.monotonic() < t_end and not rospy.is_shutdown():
            time.sleep(0.2)
        with self.lock:
            states = self.states[max(0, first - 1):]
            cmds = list(self.cmds)
        self.assertGreater(len(states), duration_s * 10, "sim state arrives at ~20 Hz")

        off_floor = []
        distance_m = 0.0
        min_margin_m = math.inf
        stops = 0
        still_since = None
        counted = True
        rows = []
        prev = None
        for s in states:
            r = s["robot"]
            pts = self.world.footprint_points(r["x"], r["y"], r["yaw"])
            on = self.world.footprint_on_floor(r["x"], r["y"], r["yaw"])
            margin = float(self.margin.at(pts).min()) if on else 0.0
            min_margin_m = min(min_margin_m, margin)
            if not on:
                off_floor.append((s["t"], r["x"], r["y"]))
            if prev is not None:
                distance_m += math.hypot(r["x"] - prev["x"], r["y"] - prev["y"])
            prev = r
            speed = abs(r["v"])
            if speed > MOVING_MPS:
                still_since, counted = None, False
            elif speed < STILL_MPS:
                still_since = s["t"] if still_since is None else still_since
                if not counted and s["t"] - still_since >= STOP_MIN_S:
                    stops += 1
                    counted = True
            rows.append((s["t"], r["x"], r["y"], r["yaw"], r["v"], r["wz"], int(on), margin))
        end = states[-1]["robot"]
        dead_end = (rospy.get_param("~dead_end_x"), rospy.get_param("~dead_end_y"))
        to_dead_end = math.hypot(end["x"] - dead_end[0], end["y"] - dead_end[1])
        last_2s = [s for s in states if s["t"] >= states[-1]["t"] - 2.0]
        stopped_at_end = all(abs(s["robot"]["v"]) < STILL_MPS and abs(s["robot"]["wz"]) < 0.05
                             for s in last_2s)
        moving_cmds = [c for c in cmds if c[1] > 0]
        summary = {
            "duration_s": states[-1]["t"] - states[0]["t"],
            "distance_m": round(distance_m, 3),
            "min_margin_to_lava_m": round(min_margin_m, 3),
            "stops": stops,
            "off_floor_samples": len(off_floor),
            "samples": len(states),
            "end_pose": {k: round(end[k], 3) for k in ("x", "y", "yaw")},
            "end_distance_to_dead_end_m": round(to_dead_end, 3),
            "end_margin_to_lava_m": round(rows[-1][-1], 3),
            "stopped_at_end": stopped_at_end,
            "max_linear_cmd": round(max((c[1] for c in cmds), default=0.0), 3),
            "mean_linear_cmd_moving": round(float(np.mean([c[1] for c in moving_cmds])), 3) if moving_cmds else 0.0,
        }
        out = artifacts_dir("tfinl")
        with open(os.path.join(out, "summary.json"), "w") as f:
            json.dump(summary, f, indent=2)
        with open(os.path.join(out, "trajectory.csv"), "w") as f:
            w = csv.writer(f)
            w.writerow(["t_s", "x_m", "y_m", "yaw_rad", "v_mps", "wz_radps", "on_floor", "margin_m"])
            w.writerows(rows)
        rospy.loginfo("TFINL: %s", json.dumps(summary))
        print("TFINL summary: %s" % json.dumps(summary))

        self.assertEqual(off_floor, [], "the footprint left the floor at %s" % off_floor[:5])
        self.assertGreaterEqual(distance_m, rospy.get_param("~min_distance_m", 3.0))
        self.assertGreater(rows[-1][-1], 0.0, "ended on the floor, before the lava")
        if rospy.has_param("~must_reach_x"):   # crossed what lies across the floor before that x
            max_x = max(r[1] for r in rows)
            self.assertGreater(max_x, rospy.get_param("~must_reach_x"),
                               "got no further east than x = %.2f m" % max_x)
        if not rospy.get_param("~require_dead_end", True):
            return       # a room without a dead end: the robot may roam as long as it stays on floor
        self.assertTrue(stopped_at_end, "still moving at the end")
        self.assertLess(to_dead_end, rospy.get_param("~dead_end_radius_m", 0.6),
                        "stopped %.2f m from the dead end" % to_dead_end)

    def check_still(self):
        """with_controller:=false: seg_drive commands a move, the sim robot does not move."""
        time.sleep(rospy.get_param("~duration_s", 8.0))
        with self.lock:
            states = list(self.states)
            cmds = list(self.cmds)
        self.assertGreater(len(states), 20)
        moving = [c for c in cmds if c[1] > 0.1]
        self.assertGreater(len(moving), 10, "seg_drive should command a move on the strip")
        r0, r1 = states[0]["robot"], states[-1]["robot"]
        moved_m = math.hypot(r1["x"] - r0["x"], r1["y"] - r0["y"])
        print("TFINL without controller: %d move commands, robot moved %.4f m" % (len(moving), moved_m))
        self.assertLess(moved_m, 0.005)
        self.assertLess(abs(r1["yaw"] - r0["yaw"]), 0.01)


if __name__ == "__main__":
    rostest.rosrun("workshop", "tfinl_sim", TfinlSimTest)
