#!/usr/bin/env python3
"""The classroom launcher end to end (rostest node).

Runs `classroom_sim.py` (as a teacher would, with rosrun) on a list of three robots: c1 follows
the yellow loop, c2 the red one, and a third robot named "bad robot!" that must be left out.
Checks, on the rostest's master:
1. The launcher prints exactly one line about the bad name (saying what a name may hold), keeps
   running, and starts the two others: /c1/... and /c2/... (sim_bot, line_follower,
   jetbot_controller), nothing with the bad name, and exactly ONE web_video_server, at the root.
2. Each robot is in its own world and follows its line: at least 0.8 m of progress along its loop in
   12 s, never more than 5 cm from the line.
3. The one web server (one port) lists both robots' camera and overlay streams on its index
   page and serves a JPEG snapshot of /c2/camera/image_raw.
Then the launcher is stopped with SIGINT (as Ctrl-C does) and must exit within 20 s.
"""
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest
import urllib.request

import numpy as np
import rosgraph
import rospy
import rostest
from std_msgs.msg import String

from line_follow_testlib import GroundTruth, LapCounter
from sim_bot.world import load_world

CONFIG = """web_port: 0
web_address: 127.0.0.1
robots:
  - {name: c1, scenario: line_follow, world: line_track_yellow}
  - {name: "bad robot!", scenario: line_follow, world: line_track_yellow}
  - {name: c2, scenario: line_follow, world: line_track_red, args: {line_color: red}}
"""
DRIVE_S = 12.0


def progress_m(world_name, states):
    world = load_world(world_name)
    lap = LapCounter([p for p in world.line_polylines if np.allclose(p[0], p[-1])][0])
    for s in states:
        lap.update(s["x"], s["y"])
    return abs(lap.progress_m)


class ClassroomSimTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="classroom_test_")
        config = os.path.join(self.tmp, "classroom.yaml")
        with open(config, "w") as f:
            f.write(CONFIG)
        self.log_path = os.path.join(self.tmp, "launcher.log")
        self.log = open(self.log_path, "w")
        self.proc = subprocess.Popen(
            ["rosrun", "workshop", "classroom_sim.py", config,
             "--output", os.path.join(self.tmp, "classroom.launch")],
            stdout=self.log, stderr=subprocess.STDOUT, start_new_session=True)

    def tearDown(self):
        if self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGKILL)
            self.proc.wait()
        self.log.close()
        shutil.rmtree(self.tmp, ignore_errors=True)

    def launcher_lines(self):
        with open(self.log_path) as f:
            return f.read().splitlines()

    def test_launcher_starts_the_listed_robots_and_one_web_server_and_refuses_an_odd_name(self):
        c1, c2 = GroundTruth(ns="/c1"), GroundTruth(ns="/c2")
        master = rosgraph.Master(rospy.get_name())
        wanted = {"/c%d/%s" % (i, n) for i in (1, 2) for n in ("sim_bot", "line_follower",
                                                                "jetbot_controller")}
        deadline = time.monotonic() + 60
        nodes = set()
        while time.monotonic() < deadline:
            pubs, subs, srvs = master.getSystemState()
            nodes = {n for _, ns in pubs + subs + srvs for n in ns}
            if wanted <= nodes and "/web_video_server" in nodes and rospy.has_param(
                    "/web_video_server/bound_port") and c1.snapshot()[0] and c2.snapshot()[0]:
                break
            self.assertIsNone(self.proc.poll(), "the launcher exited: %s" % self.launcher_lines())
            time.sleep(0.5)
        lines = self.launcher_lines()
        bad = [line for line in lines if "bad robot!" in line]
        self.assertEqual(len(bad), 1, lines)
        self.assertIn("left out", bad[0])
        self.assertIn("must start with a letter", bad[0])
        self.assertLessEqual(wanted, nodes)
        self.assertEqual(sorted(n for n in nodes if n.endswith("web_video_server")),
                         ["/web_video_server"])
        self.assertEqual([n for n in nodes if "bad" in n], [])

        for name, world in (("c1", "line_track_yellow"), ("c2", "line_track_red")):
            state = rospy.wait_for_message("/%s/sim_bot/state" % name, String, timeout=10)
            self.assertEqual(json.loads(state.data)["world"], world)

        # 2. each robot follows its own line
        t0 = rospy.get_time()
        time.sleep(DRIVE_S)
        for name, gt, world in (("c1", c1, "line_track_yellow"), ("c2", c2, "line_track_red")):
            states = [s for s in gt.snapshot()[0] if s["wall"] >= t0]
            dists = [s["dist"] for s in states if s["dist"] is not None]
            moved = progress_m(world, states)
            rospy.loginfo("classroom: %s went %.2f m along its line in %.0f s, max %.1f mm off",
                          name, moved, DRIVE_S, 1e3 * max(dists))
            self.assertGreater(len(dists), 100, name)
            self.assertGreater(moved, 0.8, "%s did not follow its line" % name)
            self.assertLessEqual(max(dists), 0.05, "%s left its line" % name)

        # 3. one port serves both robots
        port = rospy.get_param("/web_video_server/bound_port")
        index = urllib.request.urlopen("http://127.0.0.1:%d/" % port, timeout=10).read().decode()
        for topic in ("/c1/camera/image_raw", "/c2/camera/image_raw",
                      "/c1/line_follower/overlay_image", "/c2/line_follower/overlay_image"):
            self.assertIn(topic, index)
        jpeg = urllib.request.urlopen("http://127.0.0.1:%d/snapshot?topic=/c2/camera/image_raw"
                                      % port, timeout=20).read()
        self.assertEqual(jpeg[:2], b"\xff\xd8")

        self.assertIsNone(self.proc.poll(), "the launcher crashed")
        os.killpg(self.proc.pid, signal.SIGINT)
        try:
            self.proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            self.fail("the launcher did not stop within 20 s of SIGINT")


if __name__ == "__main__":
    rospy.init_node("classroom_sim_test")
    rostest.rosrun("workshop", "classroom_sim", ClassroomSimTest, sys.argv)
