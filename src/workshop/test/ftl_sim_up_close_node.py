#!/usr/bin/env python3
"""Follow the Leader up close, end to end in sim_bot with the real detector (rostest node).

The whole FTL_demo.launch runs with its shipped parameters; ~scenario picks the world (~world):
- walk (test/worlds/room_person_walk_up.yaml): a standing person 2.5 m ahead, 14 degrees left.
  The robot turns to them and comes to rest. On /sim_bot/start_motion they walk up to 0.7 m in
  front of it, stand for 2 s and walk back. Their head leaves the view at about 2 m: while they
  are closer than 1.5 m the robot holds still (it moves less than 0.05 m), turning to keep
  facing them (at least 10 degrees), and it detects them in >= 80 % of the frames while they
  are closer than 1.2 m.
- seated (test/worlds/room_person_seated.yaml): a seated person, upper body only, 2.4 m ahead
  and 14 degrees left. The robot turns and drives towards them until their head leaves the view
  (about 2 m; their box is still smaller than the desired size), then holds. On start_motion
  their chair rolls to 1.1 m ahead and 0.3 m to the right: the robot stays put, turns with them
  (at least 10 degrees) and still detects them at the end.
In both, once the robot has turned to the person (heading error <= 5 degrees) and come to rest
(still for 1 s), the heading error to the centre of the part of the person the camera can see
(ftl_testlib.PersonView) is <= 10 degrees at every /sim_bot/state sample where that part is in
the camera's field of view, and it is in view at >= 95 % of them; the robot never touches the person (centre distance > both radii,
no collision in the sim). Figures go to the log and $TEST_ARTIFACTS_DIR/ftl/up_close_<scenario>.json.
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

from ftl_testlib import PersonView, Recorder, artifacts_dir, wrap_deg
from sim_bot.kinematics import MODELS
from sim_bot.world import load_world

ACQUIRE_LIMIT_S = 30.0
SETTLE_S = 1.0          # robot still (yaw within 2 degrees, position within 3 cm) this long: at rest
AFTER_MOTION_S = 3.0    # observed after the person's path ends
MAX_HEADING_ERROR_DEG = 10.0


class Track:
    """Ground truth of the run: per /sim_bot/state sample t, robot pose, distance, heading error."""

    def __init__(self, view, states):
        rows = []
        for s in states:
            r, p = s["robot"], s["targets"][0]
            dist, head, in_view = view.track(r, p)
            rows.append((s["t"], r["x"], r["y"], r["yaw"], dist, head, in_view, s["collision_count"]))
        self.t = np.array([x[0] for x in rows])
        self.xy = np.array([(x[1], x[2]) for x in rows]).reshape(-1, 2)
        self.yaw_deg = np.degrees(np.unwrap([x[3] for x in rows])) if rows else np.array([])
        self.dist = np.array([x[4] for x in rows])
        self.head = np.array([x[5] for x in rows])
        self.in_view = np.array([x[6] for x in rows], dtype=bool)
        self.collisions = rows[-1][7] if rows else 0

    def between(self, t0, t1=float("inf")):
        return (self.t >= t0) & (self.t <= t1)


def heading_figures(track, mask):
    err = np.abs(track.head[mask & track.in_view])
    if not len(err):
        return {"samples": 0}
    return {"samples": int(len(err)), "max_deg": float(err.max()), "p95_deg": float(np.percentile(err, 95)),
            "in_view_fraction": float(np.mean(track.in_view[mask]))}


def person_seen_fraction(msgs):
    return sum(1 for _, _, boxes in msgs if any(b[0] == 1 for b in boxes)) / float(max(len(msgs), 1))


class FtlSimUpCloseTest(unittest.TestCase):
    def test_the_robot_faces_the_person_up_close_and_never_touches_them(self):
        scenario = rospy.get_param("~scenario")
        world = load_world(rospy.get_param("~world"))
        person = world.targets[0]
        view = PersonView(world, person)
        contact_m = MODELS[world.robot].radius_m + person.radius_m
        rec = Recorder()
        rec.wait_until_live(self)
        t_start = rospy.get_time()
        first = Track(view, rec.states_between(0))
        h0, yaw0, xy0 = first.head[0], first.yaw_deg[0], first.xy[0]

        # 1. the robot turns to the person (and, seated, drives towards them), then rests
        t_acquired = t_rest = None
        while rospy.get_time() - t_start < ACQUIRE_LIMIT_S and t_rest is None:
            time.sleep(0.25)
            now = rospy.get_time()
            tr = Track(view, rec.states_between(0))
            turned = np.nonzero(np.abs(tr.head) <= 5.0)[0]
            if t_acquired is None and len(turned):
                t_acquired = rec.states_between(0)[turned[0]]["t"]
            recent = tr.between(tr.t[-1] - SETTLE_S) if len(tr.t) else None
            if t_acquired is not None and tr.t[-1] - t_acquired > SETTLE_S and \
                    np.ptp(tr.yaw_deg[recent]) < 2.0 and np.ptp(tr.xy[recent], axis=0).max() < 0.03:
                t_rest = now
        self.assertIsNotNone(t_acquired, "the robot never faced the person (heading error %.1f deg at "
                             "the start)" % h0)
        tr = Track(view, rec.states_between(0))
        self.assertIsNotNone(t_rest, "the robot did not come to rest within %.0f s; last 3 s (t, yaw deg, "
                             "heading error deg): %s" % (ACQUIRE_LIMIT_S, [
                                 (round(t, 2), round(y, 1), round(h, 1)) for t, y, h in
                                 zip(tr.t, tr.yaw_deg, tr.head) if t > tr.t[-1] - 3.0][::4]))
        rest = Track(view, rec.states_between(0))
        rest_xy, rest_yaw, sim_t_rest = rest.xy[-1], rest.yaw_deg[-1], rest.t[-1]

        # 2. the person walks up (or the chair rolls closer)
        rospy.wait_for_service("/sim_bot/start_motion", timeout=10)
        self.assertTrue(rospy.ServiceProxy("/sim_bot/start_motion", Trigger)().success)
        t_motion = rospy.get_time()
        sim_t_motion = rec.states_between(0)[-1]["t"]
        time.sleep(person.path_duration_s + AFTER_MOTION_S)
        tr = Track(view, rec.states_between(0))
        sim_t_acquired = t_acquired
        turning = tr.between(sim_t_acquired, sim_t_rest)
        resting = tr.between(sim_t_rest, sim_t_motion)
        motion = tr.between(sim_t_motion)
        after = tr.between(sim_t_rest)
        near = motion & (tr.dist < 1.5)
        moved_m = float(np.linalg.norm(tr.xy[near] - rest_xy, axis=1).max()) if near.any() else 0.0
        turned_deg = float(np.abs(tr.yaw_deg[motion] - rest_yaw).max())
        close = motion & (tr.dist < 1.2)
        summary = {
            "scenario": scenario, "world": world.name, "contact_distance_m": contact_m,
            "start_heading_error_deg": float(h0),
            "acquire_time_s": float(sim_t_acquired - first.t[0]),
            "approach_turn_deg": float(abs(rest_yaw - yaw0)),
            "approach_drive_m": float(np.linalg.norm(rest_xy - xy0)),
            "rest_distance_m": float(rest.dist[-1]),
            "heading_turning": heading_figures(tr, turning),
            "heading_resting": heading_figures(tr, resting),
            "heading_motion": heading_figures(tr, motion),
            "min_distance_approach_m": float(tr.dist[tr.between(0, sim_t_motion)].min()),
            "min_distance_motion_m": float(tr.dist[motion].min()),
            "moved_within_1_5m_m": moved_m, "turned_during_motion_deg": turned_deg,
            "person_seen_close_fraction": person_seen_fraction(
                rec.dets_between(t_motion + (tr.t[close][0] - sim_t_motion) if close.any() else t_motion,
                                 t_motion + (tr.t[close][-1] - sim_t_motion) if close.any() else t_motion)),
            "person_seen_last_2s_fraction": person_seen_fraction(rec.dets_between(rospy.get_time() - 2.0)),
            "detections_hz": len(rec.dets_between(t_start)) / max(rospy.get_time() - t_start, 1e-6),
            "collisions": int(tr.collisions),
        }
        rospy.loginfo("FTL up close summary: %s", json.dumps(summary, sort_keys=True))
        out = artifacts_dir("ftl")
        with open(os.path.join(out, "up_close_%s.json" % scenario), "w") as f:
            json.dump(summary, f, indent=2, sort_keys=True)
        with open(os.path.join(out, "up_close_%s_track.csv" % scenario), "w") as f:
            f.write("sim_t_s,robot_x_m,robot_y_m,robot_yaw_deg,distance_m,heading_error_deg,in_view\n")
            for i in range(len(tr.t)):
                f.write("%.3f,%.3f,%.3f,%.2f,%.3f,%.2f,%d\n" % (tr.t[i], tr.xy[i, 0], tr.xy[i, 1], tr.yaw_deg[i],
                                                                tr.dist[i], tr.head[i], tr.in_view[i]))

        # the robot had to turn, and did
        self.assertGreaterEqual(abs(h0), 10.0, "the person must start off the robot's heading")
        self.assertGreaterEqual(abs(wrap_deg(rest_yaw - yaw0)), 8.0, "the robot did not turn to the person")
        # facing them whenever they are in view, never touching them
        err = np.abs(tr.head[after & tr.in_view])
        self.assertGreater(len(err), 50)
        self.assertGreaterEqual(float(np.mean(tr.in_view[after])), 0.95, "the person was out of view")
        self.assertLessEqual(float(err.max()), MAX_HEADING_ERROR_DEG, json.dumps(summary, sort_keys=True))
        self.assertGreater(float(tr.dist.min()), contact_m)
        self.assertEqual(tr.collisions, 0, "the robot touched something")
        # up close it holds still, turning to keep facing them, and keeps detecting them
        self.assertLessEqual(moved_m, 0.05, "the robot drove while the person was up close")
        self.assertGreaterEqual(turned_deg, 10.0, "the robot did not turn with the person")
        if scenario == "walk":
            self.assertLessEqual(summary["min_distance_motion_m"], 0.75, "the person did not come up close")
            self.assertGreaterEqual(summary["person_seen_close_fraction"], 0.8)
        else:
            self.assertGreaterEqual(summary["approach_drive_m"], 0.2, "the robot did not drive to the person")
            self.assertLessEqual(summary["min_distance_motion_m"], 1.2, "the chair did not come close")
            self.assertGreaterEqual(summary["person_seen_last_2s_fraction"], 0.8, "the robot lost the person")


if __name__ == "__main__":
    rospy.init_node("ftl_sim_up_close_test")
    rostest.rosrun("workshop", "ftl_sim_up_close", FtlSimUpCloseTest, sys.argv)
