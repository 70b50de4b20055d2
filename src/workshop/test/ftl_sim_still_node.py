#!/usr/bin/env python3
"""Follow the Leader cases where the robot must not move (rostest node; ~mode picks the case).

- absent_class: target_id is a class that is not in the world ("dog", id 18, given by name)
  with the controller on.
  Every /cmd_vel is zero and the sim robot does not move, while a probe AI_driver started
  without a target_id param (so it warns and follows class 1; output /probe/cmd_vel) gets
  non-zero commands: the person is detected all along.
- no_controller: with_controller:=false, a person in view. /cmd_vel carries non-zero commands,
  but no jetbot_controller runs, nothing is published on /sim_bot/cmd_vel and the robot stays.
  Then detectnet is killed: AI_driver's watchdog publishes zero Twists after ~stale_timeout_s.
- no_person: an empty room with the controller on. detectnet publishes empty arrays, every
  /cmd_vel is zero and the robot stays.
Each case observes OBSERVE_S seconds after the first detection message.
"""
import glob
import math
import os
import sys
import threading
import time
import unittest

import rosnode
import rospkg
import rospy
import rostest
from geometry_msgs.msg import Twist

from ftl_testlib import Recorder

OBSERVE_S = 8.0


class Counter:
    def __init__(self, topic):
        self.lock = threading.Lock()
        self.msgs = []
        rospy.Subscriber(topic, Twist, self._cb, queue_size=100)

    def _cb(self, msg):
        with self.lock:
            self.msgs.append((msg.linear.x, msg.angular.z))


class FtlStillTest(unittest.TestCase):
    def setUp(self):
        self.mode = rospy.get_param("~mode")
        self.rec = Recorder()
        self.probe = Counter("/probe/cmd_vel")
        self.sim_cmd = Counter("/sim_bot/cmd_vel")
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and not (self.rec.states_between(0) and self.rec.dets_between(0)):
            time.sleep(0.2)
        self.assertTrue(self.rec.dets_between(0), "no /detections/info within 60 s")

    def observe(self):
        t0 = rospy.get_time()
        time.sleep(OBSERVE_S)
        states = self.rec.states_between(t0)
        first, last = states[0]["robot"], states[-1]["robot"]
        moved_m = math.hypot(last["x"] - first["x"], last["y"] - first["y"])
        turned_deg = abs(math.degrees(last["yaw"] - first["yaw"]))
        cmds = self.rec.cmds_between(t0)
        dets = self.rec.dets_between(t0)
        rospy.loginfo("FTL %s: %d /cmd_vel (%d non-zero), %d detection messages (%d with a person), "
                      "robot moved %.3f m, turned %.2f deg, probe %d commands (%d non-zero)",
                      self.mode, len(cmds), sum(1 for c in cmds if c[1] or c[2]), len(dets),
                      sum(1 for d in dets if any(b[0] == 1 for b in d[2])), moved_m, turned_deg,
                      len(self.probe.msgs), sum(1 for c in self.probe.msgs if any(c)))
        return cmds, dets, moved_m, turned_deg

    def test_the_robot_stays_where_it_is(self):
        cmds, dets, moved_m, turned_deg = self.observe()
        self.assertGreaterEqual(len(dets), 4, "detectnet is too slow to judge")
        self.assertGreaterEqual(len(cmds), 4, "AI_driver published too few commands")
        self.assertLess(moved_m, 0.01)
        self.assertLess(turned_deg, 0.5)
        nonzero = [c for c in cmds if c[1] != 0.0 or c[2] != 0.0]
        if self.mode == "absent_class":
            self.assertEqual(nonzero, [])
            self.assertTrue(all(any(b[0] == 1 for b in d[2]) for d in dets), "the person was not seen")
            self.assertGreaterEqual(sum(1 for c in self.probe.msgs if c[1] != 0.0), 4,
                                    "the probe following class 1 did not steer")
            self.assertFalse(rospy.has_param("/AI_driver_probe/target_id"))
            self.assertEqual(rospy.get_param("/AI_driver/target_id"), "dog")
            # the probe logged its warning at start-up (before this node listened): read its log
            logs = glob.glob(os.path.join(rospkg.get_log_dir(), rospy.get_param("/run_id"),
                                          "AI_driver_probe*.log"))
            text = "".join(open(p, errors="replace").read() for p in logs)
            self.assertIn("~target_id is not set; following class 1", text, logs)
        elif self.mode == "no_person":
            self.assertEqual(nonzero, [])
            self.assertTrue(all(len(d[2]) == 0 for d in dets), [d[2] for d in dets if d[2]])
        elif self.mode == "no_controller":
            self.assertGreaterEqual(len(nonzero), 4, "/cmd_vel should steer towards the person")
            self.assertEqual(self.sim_cmd.msgs, [])
            names = rosnode.get_node_names()
            self.assertFalse([n for n in names if "jetbot_controller" in n], names)
            # the detector dies: within stale_timeout_s (1 s) + a watchdog period AI_driver
            # publishes zero Twists, and keeps doing so
            rosnode.kill_nodes(["/detectnet"])
            t_kill = rospy.get_time()
            time.sleep(3.0)
            after = self.rec.cmds_between(t_kill + 1.3)
            rospy.loginfo("FTL no_controller: detectnet killed; %d commands from 1.3 s to 3 s after, "
                          "%d non-zero", len(after), sum(1 for c in after if c[1] or c[2]))
            self.assertGreaterEqual(len(after), 10, "no zero Twists after the detector died")
            self.assertTrue(all(c[1] == 0.0 and c[2] == 0.0 for c in after), after[:5])
        else:
            self.fail("unknown ~mode %r" % self.mode)


if __name__ == "__main__":
    rospy.init_node("ftl_sim_still_test")
    rostest.rosrun("workshop", "ftl_sim_still", FtlStillTest, sys.argv)
