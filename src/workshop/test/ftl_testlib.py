"""Shared by the Follow the Leader rostest nodes: recorders of the sim's ground truth, /cmd_vel
and /detections/info, the geometry the checks use, and Follow the Leader's three phases in the
room_person_walk world (approach and settle, hold, follow the walking person) with their demands."""
import json
import math
import threading
import time

import numpy as np
import rospy
from geometry_msgs.msg import Twist
from std_msgs.msg import String
from std_srvs.srv import Trigger
from vision_msgs.msg import Detection2DArray

from morbot_common.testing import artifacts_dir  # noqa: F401 (used by the ftl test nodes)

# The person in sim_bot's `cameraman` billboard stands left of the photo's centre: in the photo
# (512 px wide) the hand-labelled person box spans x = 0..330 px (tests/test_detectnet.py), so the
# body's centre is at 165/512 of the width, 0.178 widths left of the billboard centre as the robot
# sees it (billboards face the camera). The robot aims at the body, so the heading error is
# measured to that point.
CAMERAMAN_BODY_OFFSET_WIDTHS = (256.0 - 165.0) / 512.0
CAMERAMAN_BILLBOARD_WIDTH_M = 1.6   # square photo, 1.6 m tall in the room_person worlds
BODY_OFFSET_M = CAMERAMAN_BODY_OFFSET_WIDTHS * CAMERAMAN_BILLBOARD_WIDTH_M

DESIRED_SIZE_PX = 0.4 * 640   # AI_driver's desired box size on 640 px wide frames
WINDOW_S = 3.0                # a settled window, then the hold that is checked
SETTLE_LIMIT_S = 40.0
FOLLOW_S = 12.0               # how long the walking person is followed
PERSON_START_XY = (2.7, 0.6)  # room_person_walk: 2.7 m ahead, 0.6 m to the left


def wrap_deg(angle_deg):
    return (angle_deg + 180.0) % 360.0 - 180.0


def geometry(robot, target, body_offset_m=0.0):
    """(distance_m, heading_error_deg) from the robot to the target's body.

    robot: dict with x, y, yaw (m, rad); target: dict with x, y (m); body_offset_m: how far the
    body is left of the billboard centre, seen from the robot. Heading error > 0: target to the left.
    """
    dx, dy = target["x"] - robot["x"], target["y"] - robot["y"]
    dist = math.hypot(dx, dy)
    bearing = math.degrees(math.atan2(dy, dx))
    if dist > 1e-6 and body_offset_m:
        bearing += math.degrees(math.atan2(body_offset_m, dist))
    return dist, wrap_deg(bearing - math.degrees(robot["yaw"]))


class Recorder:
    """Collects /sim_bot/state, /cmd_vel and /detections/info with receive times (s).

    ns: the robot's namespace ("/r1"); empty: the root. cmd_topic is taken as given."""

    def __init__(self, cmd_topic="/cmd_vel", ns=""):
        self.lock = threading.Lock()
        self.states = []   # (t, state dict)
        self.cmds = []     # (t, linear.x, angular.z)
        self.dets = []     # (t, stamp s, [(id, score, cx, cy, sx, sy)])
        ns = ns.rstrip("/")
        rospy.Subscriber(ns + "/sim_bot/state", String, self._on_state, queue_size=100)
        rospy.Subscriber(cmd_topic, Twist, self._on_cmd, queue_size=100)
        rospy.Subscriber(ns + "/detections/info", Detection2DArray, self._on_dets, queue_size=100)

    def _on_state(self, msg):
        with self.lock:
            self.states.append((rospy.get_time(), json.loads(msg.data)))

    def _on_cmd(self, msg):
        with self.lock:
            self.cmds.append((rospy.get_time(), msg.linear.x, msg.angular.z))

    def _on_dets(self, msg):
        boxes = [(d.results[0].id, d.results[0].score, d.bbox.center.x, d.bbox.center.y,
                  d.bbox.size_x, d.bbox.size_y) for d in msg.detections if d.results]
        with self.lock:
            self.dets.append((rospy.get_time(), msg.header.stamp.to_sec(), boxes))

    def states_between(self, t0, t1=float("inf")):
        with self.lock:
            return [s for t, s in self.states if t0 <= t <= t1]

    def cmds_between(self, t0, t1=float("inf")):
        with self.lock:
            return [c for c in self.cmds if t0 <= c[0] <= t1]

    def dets_between(self, t0, t1=float("inf")):
        with self.lock:
            return [d for d in self.dets if t0 <= d[0] <= t1]


def track(states):
    """[(sim t s, distance m, heading error deg, robot x m, robot y m)] to the body of the first
    target of each sim_bot state."""
    out = []
    for s in states:
        d, h = geometry(s["robot"], s["targets"][0], BODY_OFFSET_M)
        out.append((s["t"], d, h, s["robot"]["x"], s["robot"]["y"]))
    return out


def approach_and_hold(test, rec, who="the robot"):
    """Phase 1: the robot turns to the person and drives until it is settled (a WINDOW_S window
    with distance range <= 0.3 m, heading error <= 10 degrees, closer than at the start, within
    SETTLE_LIMIT_S), then holds for WINDOW_S: distance within 0.15 m of its median, heading error
    <= 10 degrees, person box size within 15 % of DESIRED_SIZE_PX. test: the unittest.TestCase
    that asserts; rec: a Recorder. Returns the figures (distances m, angles deg, times s)."""
    t_start = rospy.get_time()
    start = track(rec.states_between(0))[-1]
    rospy.loginfo("FTL %s: start distance %.2f m, heading error %.1f deg", who, start[1], start[2])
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
    test.assertIsNotNone(settled_at, "%s did not settle within %.0f s: start %s, now %s, %.1f "
                         "detections/s" % (who, SETTLE_LIMIT_S, start, track(rec.states_between(0))[-1],
                                           len(rec.dets_between(t_start)) / SETTLE_LIMIT_S))
    # then it must hold: the next WINDOW_S is what the figures and checks are about
    time.sleep(WINDOW_S)
    hold_end = rospy.get_time()
    hold = track(rec.states_between(settled_at, hold_end))
    dist = np.array([w[1] for w in hold])
    head = np.array([w[2] for w in hold])
    settled_dist = float(np.median(dist))
    sizes = [(b[4] + b[5]) / 2.0 for _, _, boxes in rec.dets_between(settled_at, hold_end)
             for b in boxes if b[0] == 1]
    test.assertTrue(sizes, "%s: no person detections while settled" % who)
    rest_size = float(np.median(sizes))
    rospy.loginfo("FTL %s: settled after %.1f s at %.2f m (%.2f..%.2f), heading error %.1f..%.1f "
                  "deg, box size %.0f px (desired %.0f)", who, settled_at - t_start, settled_dist,
                  dist.min(), dist.max(), head.min(), head.max(), rest_size, DESIRED_SIZE_PX)
    test.assertLessEqual(np.abs(dist - settled_dist).max(), 0.15)
    test.assertLessEqual(np.abs(head).max(), 10.0)
    test.assertAlmostEqual(rest_size, DESIRED_SIZE_PX, delta=0.15 * DESIRED_SIZE_PX)
    return {"start_distance_m": start[1], "start_heading_error_deg": start[2],
            "settle_time_s": settled_at - t_start, "settled_distance_m": settled_dist,
            "settled_distance_range_m": [float(dist.min()), float(dist.max())],
            "settled_heading_error_deg": [float(head.min()), float(head.max())],
            "rest_box_size_px": rest_size, "desired_box_size_px": DESIRED_SIZE_PX}


def follow_walk(rec, settled_dist_m, ns=""):
    """Phase 2: starts the person's walk (ns + /sim_bot/start_motion: 1.6 m to the robot's right,
    then 1 m further away at 0.4 m/s) and records FOLLOW_S seconds. Returns the figures;
    check_follow() holds them to the demands."""
    rospy.wait_for_service(ns + "/sim_bot/start_motion", timeout=10)
    started = rospy.ServiceProxy(ns + "/sim_bot/start_motion", Trigger)().success
    t_walk = rospy.get_time()
    time.sleep(FOLLOW_S)
    follow = track(rec.states_between(t_walk))
    fd = np.array([w[1] for w in follow])
    fh = np.array([w[2] for w in follow])
    path_m = float(np.sum(np.hypot(np.diff([w[3] for w in follow]), np.diff([w[4] for w in follow]))))
    person = rec.states_between(rospy.get_time() - 1.0)[-1]["targets"][0]
    msgs = rec.dets_between(t_walk)
    seen = sum(1 for _, _, boxes in msgs if any(b[0] == 1 for b in boxes))
    return {"walk_started": started,
            "follow_distance_m": [float(fd.min()), float(fd.max())],
            "follow_max_deviation_m": float(np.abs(fd - settled_dist_m).max()),
            "follow_max_heading_error_deg": float(np.abs(fh).max()),
            "final_heading_error_deg": float(fh[-1]), "final_distance_m": float(fd[-1]),
            "robot_path_m": path_m,
            "person_moved_m": float(math.hypot(person["x"] - PERSON_START_XY[0],
                                               person["y"] - PERSON_START_XY[1])),
            "detections_hz": len(msgs) / FOLLOW_S, "person_seen_fraction": seen / max(len(msgs), 1)}


def check_follow(test, walk, who="the robot"):
    """The demands on follow_walk()'s figures: the person walked (> 1.5 m), the robot followed
    (path > 0.5 m), its distance stayed within 0.5 m of the settled one and never below 0.4 m,
    and at the end it faces the person (heading error <= 10 degrees)."""
    test.assertTrue(walk["walk_started"], "start_motion refused")
    test.assertGreater(walk["person_moved_m"], 1.5, "the person did not walk")
    test.assertGreater(walk["robot_path_m"], 0.5, "%s did not follow" % who)
    test.assertLessEqual(walk["follow_max_deviation_m"], 0.5)
    test.assertGreaterEqual(walk["follow_distance_m"][0], 0.4)
    test.assertLessEqual(abs(walk["final_heading_error_deg"]), 10.0)
