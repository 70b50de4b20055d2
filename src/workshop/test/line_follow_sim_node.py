#!/usr/bin/env python3
"""Follow The Line end to end in sim_bot (rostest node), judged on sim_bot's ground truth.

The whole line_follow.launch runs with sim:=true with_controller:=true: sim_bot renders the
camera, line_follower steers, jetbot_controller's sim driver moves the simulated JetBot.

~mode lap (worlds line_track_<colour>): the robot completes one full lap of the closed loop
  (progress along the line >= its length) within ~lap_timeout_s, and its distance to the
  painted line's centre never exceeds ~max_distance_m (5 cm). RMS and max distance, lap time and
  mean speed are printed and written to $TEST_ARTIFACTS_DIR/line_follow/<label>.json, with the
  ground-truth trajectory as CSV and a PNG plot.
~mode dead_end (world line_dead_end): the robot follows the line to its end; the moment the end
  of the line leaves the camera's view (the line's last point projects below the bottom image
  row, computed with sim_bot's camera model), the robot must be stopped within 0.5 s, within
  ~0.25 m of the end, and it must stay stopped (no displacement) for ~hold_s.
"""
import json
import math
import os
import unittest

import numpy as np
import rospy
import rostest

from sim_bot.renderer import PinholeCamera
from sim_bot.world import load_world

from line_follow_testlib import GroundTruth, LapCounter, artifacts_dir, rms, save_plot, stopped, write_csv


class LineFollowSim(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("line_follow_sim_test")
        cls.mode = rospy.get_param("~mode", "lap")
        cls.world = load_world(rospy.get_param("~world"))
        cls.label = rospy.get_param("~label", cls.world.name)
        cls.lap_timeout_s = float(rospy.get_param("~lap_timeout_s", 90.0))
        cls.max_distance_m = float(rospy.get_param("~max_distance_m", 0.05))
        cls.hold_s = float(rospy.get_param("~hold_s", 4.0))
        cls.gt = GroundTruth()
        cls.out = artifacts_dir("line_follow")

    def save(self, states, summary, marks=()):
        base = os.path.join(self.out, self.label)
        with open(base + ".json", "w") as f:
            json.dump(summary, f, indent=1, sort_keys=True)
        write_csv(states, base + ".csv")
        title = "%s (%s): " % (self.label, self.world.name) + ", ".join(
            "%s %s" % (k, ("%.3g" % v) if isinstance(v, float) else v) for k, v in sorted(summary.items())
            if k in ("max_distance_mm", "rms_distance_mm", "lap_time_s", "stop_delay_s"))
        save_plot(self.world, states, base + ".png", title, marks, limit_mm=1e3 * self.max_distance_m)
        rospy.loginfo("line_follow %s: %s (artefacts %s.*)", self.label, summary, base)
        print("line_follow %s: %s" % (self.label, json.dumps(summary, sort_keys=True)))

    def test_follow_the_line(self):
        first = self.gt.wait_first_state(30.0)
        self.assertIsNotNone(first, "no /sim_bot/state from sim_bot")
        if self.mode == "lap":
            self.run_lap()
        else:
            self.run_dead_end()

    # --- one lap of the closed loop ---------------------------------------------------------
    def run_lap(self):
        closed = [p for p, c in zip(self.world.line_polylines, [True] * 99) if np.allclose(p[0], p[-1])]
        self.assertTrue(closed, "world %s has no closed line" % self.world.name)
        lap = LapCounter(closed[0])
        t_start = rospy.get_time()
        done_idx, t0_sim = None, None
        used = 0
        while not rospy.is_shutdown() and rospy.get_time() - t_start < self.lap_timeout_s:
            states, _ = self.gt.snapshot()
            for i in range(used, len(states)):
                lap.update(states[i]["x"], states[i]["y"])
                if t0_sim is None and not stopped(states[i]):
                    t0_sim = states[i]["t"]
                if abs(lap.progress_m) >= lap.perimeter_m:
                    done_idx = i
                    break
            used = len(states)
            if done_idx is not None:
                break
            rospy.sleep(0.2)
        states, cmds = self.gt.snapshot()
        lap_states = states[:done_idx + 1] if done_idx is not None else states
        dists = [s["dist"] for s in lap_states if s["dist"] is not None]
        summary = {
            "world": self.world.name,
            "line_color": rospy.get_param("/line_follower/line_color", "?"),
            "linear_speed": rospy.get_param("/line_follower/linear_speed", None),
            "lap_length_m": round(lap.perimeter_m, 3),
            "progress_m": round(abs(lap.progress_m), 3),
            "lap_complete": done_idx is not None,
            "max_distance_mm": round(1e3 * max(dists), 1) if dists else None,
            "rms_distance_mm": round(1e3 * rms(dists), 1) if dists else None,
            "samples": len(dists),
            "collisions": sum(1 for s in lap_states if s["collision"]),
        }
        if done_idx is not None and t0_sim is not None:
            summary["lap_time_s"] = round(lap_states[-1]["t"] - t0_sim, 1)
            summary["mean_speed_mps"] = round(lap.perimeter_m / max(summary["lap_time_s"], 1e-3), 3)
        self.save(lap_states, summary)
        self.assertTrue(dists, "no ground-truth distance samples")
        self.assertIsNotNone(done_idx, "lap not completed within %.0f s: progress %.2f of %.2f m"
                             % (self.lap_timeout_s, abs(lap.progress_m), lap.perimeter_m))
        self.assertGreater(len(dists), 200, "too few ground-truth samples to judge a lap")
        self.assertLessEqual(max(dists), self.max_distance_m,
                             "left the line: %.1f mm from its centre (limit %.0f mm)"
                             % (1e3 * max(dists), 1e3 * self.max_distance_m))
        self.assertEqual(summary["collisions"], 0)

    # --- the line ends --------------------------------------------------------------------------
    def run_dead_end(self):
        open_lines = [p for p in self.world.line_polylines if not np.allclose(p[0], p[-1])]
        self.assertTrue(open_lines, "world %s has no open line" % self.world.name)
        end = open_lines[0][-1]
        cam = PinholeCamera.from_dict(self.world.camera)

        def end_in_view(s):
            uv, depth = cam.project((s["x"], s["y"], s["yaw"]), np.array([[end[0], end[1], 0.0]]))
            return depth[0] > 0 and uv[0, 1] <= cam.height_px - 0.5 and 0 <= uv[0, 0] <= cam.width_px

        t_start = rospy.get_time()
        t_gone_idx = None
        moved = False
        while not rospy.is_shutdown() and rospy.get_time() - t_start < self.lap_timeout_s:
            states, _ = self.gt.snapshot()
            moved = moved or any(not stopped(s) for s in states)
            if moved and t_gone_idx is None:
                seen = False
                for i, s in enumerate(states):
                    if end_in_view(s):
                        seen = True
                    elif seen:
                        t_gone_idx = i
                        break
            if t_gone_idx is not None and states[-1]["t"] - states[t_gone_idx]["t"] > self.hold_s + 1.0:
                break
            rospy.sleep(0.2)
        states, cmds = self.gt.snapshot()
        self.assertTrue(moved, "the robot never moved")
        self.assertIsNotNone(t_gone_idx, "the line's end never left the camera view (robot got stuck?)")
        t_gone = states[t_gone_idx]["t"]
        # first sample of the final standstill: stopped from there to the end of the record
        stop_idx = len(states) - 1
        while stop_idx > 0 and stopped(states[stop_idx - 1]):
            stop_idx -= 1
        s_stop = states[stop_idx]
        dists = [s["dist"] for s in states[:stop_idx + 1] if s["dist"] is not None]
        held = states[stop_idx:]
        drift_m = max(math.hypot(s["x"] - s_stop["x"], s["y"] - s_stop["y"]) for s in held)
        summary = {
            "world": self.world.name,
            "end_of_line_out_of_view_t_s": round(t_gone, 2),
            "stop_t_s": round(s_stop["t"], 2),
            "stop_delay_s": round(s_stop["t"] - t_gone, 2),
            "stop_distance_to_end_m": round(math.hypot(s_stop["x"] - end[0], s_stop["y"] - end[1]), 3),
            "held_stopped_s": round(held[-1]["t"] - s_stop["t"], 2),
            "drift_while_stopped_mm": round(1e3 * drift_m, 2),
            "max_distance_mm": round(1e3 * max(dists), 1) if dists else None,
            "rms_distance_mm": round(1e3 * rms(dists), 1) if dists else None,
        }
        self.save(states, summary, marks=[("end of the line", end[0], end[1], "x")])
        self.assertLessEqual(s_stop["t"] - t_gone, 0.5,
                             "stopped %.2f s after the line ended in view (limit 0.5 s)" % (s_stop["t"] - t_gone))
        self.assertLess(summary["stop_distance_to_end_m"], 0.25, "stopped too far before the end")
        self.assertGreaterEqual(summary["held_stopped_s"], self.hold_s, "did not stay stopped")
        self.assertLess(drift_m, 0.002)
        self.assertLessEqual(max(dists), self.max_distance_m)


if __name__ == "__main__":
    rostest.rosrun("workshop", "line_follow_sim", LineFollowSim)
