#!/usr/bin/env python3
"""End-to-end follow-me in the simulator: world room_obstacles_walk (mecanum robot,
LiDAR, two boxes, a person who walks past them on /sim_bot/start_motion), the whole
follow_me.launch (sim_bot, detectnet with the real NanoDet model, follow_me_vision,
autonomous_follower, jetbot_controller's sim driver) against a real mosquitto on a free port.

~activation: "mqtt" -> the test sends {"command": "activate"} over MQTT;
             "gesture" -> the test calls /sim_bot/gesture (the person's billboard widens and
             narrows three times) and the vision node must activate by itself.
Then the person walks; from ground truth (/sim_bot/state) the test checks that the robot
follows: once it has closed in (distance <= 1.5 m) its distance to the person stays within
0.5-1.5 m, and it never comes closer than 0.25 m to an obstacle (walls, boxes: world API
distance_to_obstacles from the robot centre) or to the person. Figures go to
$TEST_ARTIFACTS_DIR/follow_me/sim_<activation>/figures.txt with the trajectory PNG and CSV logs.
"""
import json
import math
import os
import signal
import subprocess
import sys
import time

import rospy
import rostest
from std_msgs.msg import String
from std_srvs.srv import Trigger

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import follow_me_testlib as lib  # noqa: E402
from sim_bot.world import load_world  # noqa: E402
from workshop.follow_me.broker import Mosquitto  # noqa: E402

WORLD = "room_obstacles_walk"


class FollowMeSim(lib.CleanupOnFailedSetUp):
    @classmethod
    def _set_up(cls):
        rospy.init_node("follow_me_sim_test")
        cls.activation = rospy.get_param("~activation", "mqtt")
        cls.follow_s = rospy.get_param("~follow_s", 30.0)
        cls.art = lib.artifacts_dir("sim_" + cls.activation)
        cls.figures = []
        cls.broker = Mosquitto(log_path=os.path.join(cls.art, "mosquitto.log")).start()
        cls.states = lib.Recorder("/sim_bot/state", String)
        cls.vision_status = lib.Recorder("/follow_me_vision/status", String)
        cls.follower_status = lib.Recorder("/autonomous_follower/status", String)
        cls.cmd_vel = lib.CmdVel()
        cls.launch_log = open(os.path.join(cls.art, "roslaunch.log"), "w")
        cls.launch = subprocess.Popen(
            ["roslaunch", "--wait", "workshop", "follow_me.launch", "sim:=true", "with_controller:=true",
             "world:=" + WORLD, "start_broker:=false", "mqtt_port:=%d" % cls.broker.port,
             "web_video:=false", "camera_rate:=%s" % rospy.get_param("~camera_rate", 15),
             "min_score:=%s" % rospy.get_param("~min_score", 0.45),
             "detect_threshold:=%s" % rospy.get_param("~detect_threshold", 0.4),
             "log_dir:=" + os.path.join(cls.art, "csv"),
             "plot:=" + os.path.join(cls.art, "trajectory.png")],
            stdout=cls.launch_log, stderr=subprocess.STDOUT, start_new_session=True)
        lib.wait_status(cls.follower_status, lambda s: s.get("mqtt_connected"), 60.0)
        lib.wait_status(cls.vision_status, lambda s: s.get("mqtt_connected"), 60.0)
        cls.t_ready = time.monotonic()
        cls.mqtt = lib.MqttTester(cls.broker.port)
        cls.world = load_world(WORLD)
        rospy.wait_for_service("/sim_bot/start_motion", 30.0)

    @classmethod
    def tearDownClass(cls):
        if getattr(cls, "mqtt", None) is not None:
            cls.mqtt.stop()
        launch = getattr(cls, "launch", None)
        if launch is not None and launch.poll() is None:
            os.killpg(launch.pid, signal.SIGINT)  # roslaunch stops its nodes (sim writes the plot)
            try:
                launch.wait(20.0)
            except subprocess.TimeoutExpired:
                os.killpg(launch.pid, signal.SIGKILL)
                launch.wait()
        if getattr(cls, "launch_log", None) is not None:
            cls.launch_log.close()
        if getattr(cls, "broker", None) is not None:
            cls.broker.cleanup()
        if getattr(cls, "art", None):
            with open(os.path.join(cls.art, "figures.txt"), "w") as f:
                f.write("\n".join(cls.figures) + "\n")

    def figure(self, name, value, unit):
        line = "%-52s %8.3f %s" % (name, value, unit)
        self.figures.append(line)
        print("[figure] " + line, flush=True)

    def ground_truth(self, t0):
        """[(t, robot x, y, person x, y, person radius)] from /sim_bot/state since t0."""
        out = []
        for t, msg in self.states.since(t0):
            s = json.loads(msg.data)
            person = [p for p in s["targets"] if p["name"] == "person"][0]
            out.append((t, s["robot"]["x"], s["robot"]["y"], person["x"], person["y"]))
        return out

    def test_follows_the_walking_person_at_a_safe_distance(self):
        # the detector sees the person before anything starts
        lib.wait_status(self.vision_status, lambda s: s.get("people", 0) >= 1, 60.0)
        t_act = time.monotonic()
        try:
            self._follow_and_check(t_act)
        except AssertionError:
            # what each node did, so that a failure explains itself in the test output
            print("follow-me timeline from the %s (also in %s):" % (self.activation, self.art), flush=True)
            print("\n".join(self._timeline(t_act)), flush=True)
            raise
        self._timeline(t_act)

    def _timeline(self, t_act):
        lines = lib.status_timeline(self.vision_status, self.follower_status, t_act)
        with open(os.path.join(self.art, "timeline.txt"), "w") as f:
            f.write("\n".join(lines) + "\n")
        with open(os.path.join(self.art, "vision_status.jsonl"), "w") as f:
            for t, msg in self.vision_status.since(t_act):  # every frame, for replaying it
                f.write('{"t": %.3f, "status": %s}\n' % (t - t_act, msg.data))
        return lines

    def _follow_and_check(self, t_act):
        if self.activation == "mqtt":
            self.mqtt.send("activate")
        else:
            resp = rospy.ServiceProxy("/sim_bot/gesture", Trigger)()
            self.assertTrue(resp.success, resp.message)
        lib.wait_status(self.follower_status, lambda s: s.get("state") == "following", 20.0)
        lib.wait_status(self.vision_status, lambda s: s.get("state") == "following", 5.0)
        self.figure("%s -> robot following" % self.activation, time.monotonic() - t_act, "s")
        self.assertTrue(rospy.ServiceProxy("/sim_bot/start_motion", Trigger)().success)
        t0 = time.monotonic()
        time.sleep(self.follow_s)
        gt = self.ground_truth(t0)
        self.assertGreater(len(gt), 10 * self.follow_s, "too few ground-truth states")
        dist = [math.hypot(px - rx, py - ry) for _, rx, ry, px, py in gt]
        obstacle = [self.world.distance_to_obstacles(rx, ry) for _, rx, ry, _, _ in gt]
        path_m = sum(math.hypot(b[1] - a[1], b[2] - a[2]) for a, b in zip(gt, gt[1:]))
        person_path_m = sum(math.hypot(b[3] - a[3], b[4] - a[4]) for a, b in zip(gt, gt[1:]))
        closed = [i for i, d in enumerate(dist) if d <= 1.5]
        self.figure("robot path length", path_m, "m")
        self.figure("person path length", person_path_m, "m")
        self.figure("start distance to the person", dist[0], "m")
        self.figure("min distance robot centre - obstacle", min(obstacle), "m")
        self.figure("min distance robot - person (centres)", min(dist), "m")
        self.assertTrue(closed, "the robot never closed in (min distance %.2f m)" % min(dist))
        after = dist[closed[0]:]
        self.figure("closed in after", gt[closed[0]][0] - t0, "s")
        self.figure("distance after closing in: min", min(after), "m")
        self.figure("distance after closing in: max", max(after), "m")
        self.figure("distance after closing in: mean", sum(after) / len(after), "m")
        self.assertGreater(person_path_m, 3.0, "the person did not walk")
        self.assertGreater(path_m, 1.0, "the robot did not follow")
        self.assertGreaterEqual(min(obstacle), 0.25)
        self.assertGreaterEqual(min(dist), 0.5)
        self.assertGreaterEqual(min(after), 0.5)
        self.assertLessEqual(max(after), 1.5)


if __name__ == "__main__":
    rostest.rosrun("workshop", "follow_me_sim", FollowMeSim)
