#!/usr/bin/env python3
"""Looking For Something On The Line end to end in sim_bot, with the real detector (rostest node).

The whole line_follow_with_detection.launch runs with sim:=true with_controller:=true: sim_bot
renders the yellow loop with a person (a photo poster) beside it, detectnet (NanoDet) finds the
person, line_follow_with_detection follows the line and stops, jetbot_controller's sim driver
moves the simulated JetBot. Judged on sim_bot's ground truth (/sim_bot/state):

1. The robot follows the line (moves, stays within ~max_distance_m of it) until the person is
   detected. "Detectable" = the capture stamp of the first /detections/info message holding a
   person (class ~target_id): the robot must be stopped within 1 s of that stamp, with the
   person still ahead of it (not passed), and stay stopped for ~hold_s.
2. ~mode resume (world with a person who leaves on /sim_bot/start_motion, node param
   resume_after_s): the robot stays stopped while the person is in view (longer than
   resume_after_s), then the person walks away; the robot moves again no sooner than
   resume_after_s after the last detection of the person, and within +1.5 s of it, and follows
   the line again (moves >= 0.3 m along it, within the distance limit).
Figures (detection scores, delays, distances) go to $TEST_ARTIFACTS_DIR/line_follow/<label>.*
"""
import json
import math
import os
import threading
import unittest

import rospy
import rostest
from std_srvs.srv import Trigger
from vision_msgs.msg import Detection2DArray

from sim_bot.world import load_world

from line_follow_testlib import (GroundTruth, artifacts_dir, polyline_arclength, rms, save_plot, stopped,
                                 write_csv)


class LineFollowWithDetectionSim(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("line_follow_with_detection_sim_test")
        cls.mode = rospy.get_param("~mode", "stop")
        cls.world = load_world(rospy.get_param("~world"))
        cls.label = rospy.get_param("~label", cls.world.name)
        cls.target_id = int(rospy.get_param("/line_follow_with_detection/target_id", 1))
        cls.resume_after_s = float(rospy.get_param("/line_follow_with_detection/resume_after_s", -1.0))
        cls.timeout_s = float(rospy.get_param("~timeout_s", 60.0))
        cls.hold_s = float(rospy.get_param("~hold_s", 6.0))
        cls.max_distance_m = float(rospy.get_param("~max_distance_m", 0.05))
        cls.gt = GroundTruth()
        cls.lock = threading.Lock()
        cls.person_msgs = []     # (stamp s, receive s, best score)
        cls.det_msgs = 0
        cls.det_latencies = []   # receive - capture stamp of every /detections/info message (s)
        rospy.Subscriber("/detections/info", Detection2DArray, cls.on_detections, queue_size=50)
        cls.out = artifacts_dir("line_follow")

    @classmethod
    def on_detections(cls, msg):
        scores = [r.score for d in msg.detections for r in d.results if r.id == cls.target_id]
        with cls.lock:
            cls.det_msgs += 1
            cls.det_latencies.append(rospy.get_time() - msg.header.stamp.to_sec())
            if scores:
                cls.person_msgs.append((msg.header.stamp.to_sec(), rospy.get_time(), max(scores)))

    def first_stop_after_detection(self, t_detect):
        """Index of the first state received after the detection's capture stamp that is at rest."""
        states, _ = self.gt.snapshot()
        for i, s in enumerate(states):
            if s["wall"] >= t_detect and stopped(s):
                return i, states
        return None, states

    def test_stops_for_the_person_on_the_line(self):
        self.assertIsNotNone(self.gt.wait_first_state(40.0), "no /sim_bot/state from sim_bot")
        t0 = rospy.get_time()
        # 1. follow until the person is detected
        while not rospy.is_shutdown() and rospy.get_time() - t0 < self.timeout_s:
            with self.lock:
                if self.person_msgs:
                    break
            rospy.sleep(0.1)
        with self.lock:
            self.assertTrue(self.person_msgs, "detectnet never reported a person (%d messages)" % self.det_msgs)
            t_detect, t_detect_recv, first_score = self.person_msgs[0]
        rospy.sleep(1.5)
        stop_idx, states = self.first_stop_after_detection(t_detect)
        moved_before = [s for s in states if s["wall"] < t_detect and not stopped(s)]
        self.assertTrue(moved_before, "the robot did not follow the line before the person was seen")
        self.assertIsNotNone(stop_idx, "the robot did not stop after the person was detected")
        s_stop = states[stop_idx]
        stop_delay_s = s_stop["wall"] - t_detect
        target = s_stop["targets"][0]
        c, s_ = math.cos(s_stop["yaw"]), math.sin(s_stop["yaw"])
        person_ahead_m = c * (target["x"] - s_stop["x"]) + s_ * (target["y"] - s_stop["y"])
        visible = [s for s in states if s["targets"] and s["targets"][0].get("visible")]
        follow_dists = [s["dist"] for s in states[:stop_idx + 1] if s["dist"] is not None]
        # 2. stays stopped while the person is there
        if self.mode == "resume":
            s_stop, stop_idx, cycles = self.wait_settled(stop_idx)
        else:
            rospy.sleep(self.hold_s)
            cycles = 0
        states, _ = self.gt.snapshot()
        held = states[stop_idx:]
        drift_m = max(math.hypot(s["x"] - s_stop["x"], s["y"] - s_stop["y"]) for s in held)
        summary = {
            "world": self.world.name,
            "first_person_score": round(first_score, 3),
            "person_detected_stamp_s": round(t_detect - t0, 2),
            "detector_latency_s": round(t_detect_recv - t_detect, 3),
            "stop_delay_s": round(stop_delay_s, 3),
            "person_ahead_at_stop_m": round(person_ahead_m, 3),
            "distance_robot_person_at_stop_m": round(math.hypot(target["x"] - s_stop["x"], target["y"] - s_stop["y"]), 3),
            "held_stopped_s": round(held[-1]["wall"] - s_stop["wall"], 2),
            "drift_while_stopped_mm": round(1e3 * drift_m, 2),
            "max_distance_following_mm": round(1e3 * max(follow_dists), 1) if follow_dists else None,
            "rms_distance_following_mm": round(1e3 * rms(follow_dists), 1) if follow_dists else None,
        }
        with self.lock:
            lat = sorted(self.det_latencies)
            hold_hits = [m for m in self.person_msgs if m[1] >= s_stop["wall"]]
        summary["person_detections_while_stopped"] = len(hold_hits)
        summary["detector_messages"] = len(lat)
        summary["detector_latency_median_s"] = round(lat[len(lat) // 2], 3)
        summary["detector_latency_p95_s"] = round(lat[int(0.95 * (len(lat) - 1))], 3)
        if visible:
            summary["visible_to_detected_s"] = round(t_detect - visible[0]["wall"], 2)
        self.assertLessEqual(stop_delay_s, 1.0, "stopped %.2f s after the person became detectable" % stop_delay_s)
        self.assertGreater(person_ahead_m, 0.2, "the robot passed the person before stopping")
        self.assertTrue(all(stopped(s) for s in held), "moved again while the person was in view")
        self.assertLess(drift_m, 0.002)
        self.assertLessEqual(max(follow_dists), self.max_distance_m)
        if self.mode == "resume":
            summary["stop_go_cycles_before_settling"] = cycles
            self.check_resume(summary, s_stop)
        else:
            self.assertGreaterEqual(held[-1]["wall"] - s_stop["wall"], self.hold_s - 0.5)
        self.save(summary)

    def wait_settled(self, stop_idx):
        """Resume mode: the detector can miss the poster for a while (scores near its threshold);
        the node then resumes after resume_after_s, creeps on and stops at the next detection.
        Waits until the robot has been at rest for resume_after_s + hold_s; returns the
        state where that rest began, its index and how many stop-go cycles it took."""
        deadline = rospy.get_time() + 30.0
        while not rospy.is_shutdown() and rospy.get_time() < deadline:
            states, _ = self.gt.snapshot()
            i = len(states) - 1
            while i > stop_idx and stopped(states[i - 1]):
                i -= 1
            if stopped(states[-1]) and states[-1]["wall"] - states[i]["wall"] >= self.resume_after_s + self.hold_s:
                cycles = sum(1 for a, b in zip(states[stop_idx:i], states[stop_idx + 1:i + 1])
                             if stopped(a) and not stopped(b))
                target = states[i]["targets"][0]
                c, s_ = math.cos(states[i]["yaw"]), math.sin(states[i]["yaw"])
                ahead = c * (target["x"] - states[i]["x"]) + s_ * (target["y"] - states[i]["y"])
                self.assertGreater(ahead, 0.2, "crept past the person")
                self.assertLessEqual(cycles, 5, "kept stopping and going while the person stood there")
                return states[i], i, cycles
            rospy.sleep(0.2)
        self.fail("the robot never settled in front of the person")

    def assert_resumes_only_after_target_gone(self, states):
        """Every stopped -> moving transition comes >= resume_after_s after the last person detection."""
        with self.lock:
            seen = [m[1] for m in self.person_msgs]
        gaps = []
        for a, b in zip(states, states[1:]):
            if stopped(a) and not stopped(b) and seen and b["wall"] > seen[0]:
                last = max([t for t in seen if t <= b["wall"]] or [float("-inf")])
                gaps.append(b["wall"] - last)
        for gap in gaps:
            self.assertGreaterEqual(gap, self.resume_after_s - 0.15,
                                    "moved %.2f s after a person detection (resume_after_s %.1f)"
                                    % (gap, self.resume_after_s))
        return gaps

    def check_resume(self, summary, s_stop):
        self.assertGreater(self.resume_after_s, 0.0, "resume mode needs resume_after_s > 0")
        with self.lock:
            seen_recently = self.person_msgs and rospy.get_time() - self.person_msgs[-1][1] < self.resume_after_s
        self.assertTrue(seen_recently, "the person was not in view while the robot waited (test set-up)")
        rospy.wait_for_service("/sim_bot/start_motion", 10.0)
        res = rospy.ServiceProxy("/sim_bot/start_motion", Trigger)()
        self.assertTrue(res.success, res.message)
        t_motion = rospy.get_time()
        resumed = None
        while not rospy.is_shutdown() and rospy.get_time() - t_motion < 20.0 and resumed is None:
            states, _ = self.gt.snapshot()
            for s in states:
                if s["wall"] > t_motion and not stopped(s):
                    resumed = s
                    break
            rospy.sleep(0.1)
        self.assertIsNotNone(resumed, "the robot did not resume after the person left")
        with self.lock:
            last_person = [m for m in self.person_msgs if m[1] <= resumed["wall"]][-1]
        gap_s = resumed["wall"] - last_person[1]
        rospy.sleep(5.0)   # follows the line again
        states, _ = self.gt.snapshot()
        after = [s for s in states if s["wall"] >= resumed["wall"]]
        poly = self.world.line_polylines[0]
        perimeter = float(sum(math.hypot(*(b - a)) for a, b in zip(poly[:-1], poly[1:])))
        ds = polyline_arclength(poly, after[-1]["x"], after[-1]["y"]) - polyline_arclength(poly, s_stop["x"], s_stop["y"])
        ds = (ds + perimeter / 2) % perimeter - perimeter / 2
        dists = [s["dist"] for s in after if s["dist"] is not None]
        gaps = self.assert_resumes_only_after_target_gone(states)
        summary.update({
            "resume_gaps_s": [round(g, 2) for g in gaps],
            "resume_after_s": self.resume_after_s,
            "last_person_seen_to_resume_s": round(gap_s, 2),
            "start_motion_to_resume_s": round(resumed["wall"] - t_motion, 2),
            "progress_after_resume_m": round(abs(ds), 3),
            "max_distance_after_resume_mm": round(1e3 * max(dists), 1),
        })
        self.assertGreaterEqual(gap_s, self.resume_after_s - 0.1, "resumed before the person was gone long enough")
        self.assertLessEqual(gap_s, self.resume_after_s + 1.5, "resumed late")
        self.assertGreater(abs(ds), 0.3, "did not follow the line after resuming")
        self.assertLessEqual(max(dists), self.max_distance_m)

    def save(self, summary):
        states, _ = self.gt.snapshot()
        base = os.path.join(self.out, self.label)
        with open(base + ".json", "w") as f:
            json.dump(summary, f, indent=1, sort_keys=True)
        write_csv(states, base + ".csv")
        title = "%s: stop %.2f s after the person was detectable (score %.2f), %.2f m before them" % (
            self.label, summary["stop_delay_s"], summary["first_person_score"], summary["person_ahead_at_stop_m"])
        home = self.world.targets[0]
        save_plot(self.world, states, base + ".png", title, limit_mm=1e3 * self.max_distance_m,
                  marks=[("person at the start", home.x0, home.y0, "v")])
        print("line_follow_with_detection %s: %s" % (self.label, json.dumps(summary, sort_keys=True)))


if __name__ == "__main__":
    rostest.rosrun("workshop", "line_follow_with_detection_sim", LineFollowWithDetectionSim)
