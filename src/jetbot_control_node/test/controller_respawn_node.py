#!/usr/bin/env python3
"""rostest: kill -9 of jetbot_controller -> respawned by the launch file within 3 s, motors zeroed
at its start before anything else; the law-node side (morbot_common.cmd_vel.CmdVelPublisher)
says once that cmd_vel has no subscriber and once that it is back (log + latched Bool)."""
import json
import os
import signal
import threading
import time
import unittest

import rospy
import rostest
from rosgraph_msgs.msg import Log
from std_msgs.msg import Bool

from controller_testlib import node_pid, wait_for, wait_for_new_pid, wait_for_node
from morbot_common.cmd_vel import CmdVelPublisher


def motor_calls(path, since_s=0.0):
    if not os.path.exists(path):
        return []
    with open(path) as f:
        entries = [json.loads(line) for line in f if line.endswith("\n")]
    return [e for e in entries if e["t"] >= since_s]


class RespawnTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("controller_test")
        cls.path = rospy.get_param("~motor_log")
        cls.connected = []
        rospy.Subscriber("~cmd_vel_connected", Bool,
                         lambda m: cls.connected.append((time.monotonic(), m.data)))
        cls.rosout = []
        rospy.Subscriber("/rosout", Log, lambda m: cls.rosout.append((time.monotonic(), m.name, m.msg)))
        cls.cmd = CmdVelPublisher("/cmd_vel", watch_period_s=0.2)
        cls._stop = threading.Event()
        cls.thread = threading.Thread(target=cls._drive)
        cls.thread.daemon = True
        cls.thread.start()
        assert wait_for_node("/jetbot_controller"), "jetbot_controller did not start"

    @classmethod
    def _drive(cls):
        while not cls._stop.is_set() and not rospy.is_shutdown():
            cls.cmd.publish(0.3, 0.0)   # an AI_driver that keeps commanding
            time.sleep(0.05)

    @classmethod
    def tearDownClass(cls):
        cls._stop.set()
        if os.path.exists(cls.path):
            os.unlink(cls.path)

    def driving(self, since_s):
        return [e for e in motor_calls(self.path, since_s)
                if e["call"] == "set_motors" and abs(e["left"] - 0.3) < 1e-6 and abs(e["right"] - 0.3) < 1e-6]

    def my_lines(self, text, since_s):
        return [m for t, name, m in self.rosout if t >= since_s and name == rospy.get_name() and text in m]

    def test_killed_controller_is_back_within_3_s_with_motors_zeroed(self):
        t0 = time.monotonic()
        self.assertTrue(wait_for(lambda: self.driving(t0), 10.0), "the wheels never turned")
        self.assertTrue(wait_for(lambda: self.connected and self.connected[-1][1], 5.0))
        old_pid = node_pid("/jetbot_controller")
        t_kill = time.monotonic()
        os.kill(old_pid, signal.SIGKILL)

        # the law side notices: one warning, latched False
        self.assertTrue(wait_for(lambda: any(not c for t, c in self.connected if t >= t_kill), 3.0),
                        "no cmd_vel_connected False after the kill")
        # back: a new process, motors zeroed at its start before it drives again
        pid = wait_for_new_pid("/jetbot_controller", old_pid)
        self.assertTrue(pid, "jetbot_controller was not respawned")
        calls = lambda: [e for e in motor_calls(self.path, t_kill) if e["call"] == "set_motors"]  # noqa: E731
        self.assertTrue(wait_for(calls, 10.0), "the respawned controller never set the motors")
        first = calls()[0]
        back_s = first["t"] - t_kill
        print("[figure] kill -9 -> respawned controller zeroed the motors after %.2f s (limit 3 s)" % back_s)
        self.assertEqual((first["left"], first["right"]), (0.0, 0.0), "the first motor call was not a stop")
        self.assertLess(back_s, 3.0)
        init = [e for e in motor_calls(self.path, t_kill) if e["call"] == "init"]
        self.assertEqual(len(init), 1)  # one new process opened the motors
        # and the law node's commands reach it again; the law side says so once
        t_back = time.monotonic()
        self.assertTrue(wait_for(lambda: self.driving(t_back), 5.0), "did not drive again")
        self.assertTrue(wait_for(lambda: self.connected[-1][1], 3.0))
        print("[figure] kill -9 -> driving again after %.2f s" % (self.driving(t_back)[0]["t"] - t_kill))
        time.sleep(0.5)
        self.assertEqual(len(self.my_lines("no subscriber", t_kill)), 1, self.my_lines("", t_kill))
        self.assertEqual(len(self.my_lines("subscribes again", t_kill)), 1, self.my_lines("", t_kill))


if __name__ == "__main__":
    rostest.rosrun("jetbot_control_node", "controller_respawn_test", RespawnTest)
