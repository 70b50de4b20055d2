#!/usr/bin/env python3
"""Benchmarks of follow-me (src/workshop/docs/follow_me.md), no ROS master needed, printing figures:

1. Vision side: FollowMeVision.process() per frame with 1, 3 and 8 people (tracker, gestures,
   safety checks, rules), in ms and as a fraction of the 33 ms camera period.
2. Robot side: LidarSectors.summarize() of a 360-beam scan and FollowerCore.step(), in ms and as
   a fraction of the 100 ms control period.
3. MQTT: command round trip through a real mosquitto on 127.0.0.1 (publish -> the subscriber's
   callback), median / p95 / max over 300 messages, QoS 0 and 1.
"""
import math
import statistics
import threading
import time

import numpy as np

from workshop.follow_me import protocol
from workshop.follow_me.broker import Mosquitto
from workshop.follow_me.follow_law import FollowerCore
from workshop.follow_me.lidar import LidarSectors
from workshop.follow_me.mqtt_link import MqttLink
from workshop.follow_me.protocol import Command
from workshop.follow_me.tracker import Box
from workshop.follow_me.vision import FollowMeVision


def timed(fn, n):
    samples = []
    for i in range(n):
        t0 = time.perf_counter()
        fn(i)
        samples.append(time.perf_counter() - t0)
    return statistics.median(samples) * 1000.0, sorted(samples)[int(0.95 * n)] * 1000.0


def bench_vision():
    print("1. vision pipeline per frame (640x480 boxes, 12 fps clock)")
    for people in (1, 3, 8):
        vision = FollowMeVision()
        vision.on_external_command(protocol.ACTIVATE, 0.0)

        states = []

        def frame(i, people=people, vision=vision, states=states):
            # people standing 75 px apart, swaying a little; a chair low in the picture, aside
            boxes = [Box(60 + 75 * k + 3 * math.sin(i / 5.0 + k), 300, 60, 200, 0.9, 1)
                     for k in range(people)]
            boxes.append(Box(600, 430, 60, 60, 0.8, 62))
            states.append(vision.process(i / 12.0, boxes).state)
        med, p95 = timed(frame, 2000)
        following = 100.0 * states.count("following") / len(states)
        print("   %d people: median %.3f ms, p95 %.3f ms = %.2f %% of the 33 ms camera period "
              "(following in %.0f %% of the frames)" % (people, med, p95, 100.0 * med / 33.3, following))


def bench_robot():
    print("2. robot side per step")
    sectors = LidarSectors()
    rng = np.random.default_rng(1)
    scans = [rng.uniform(0.2, 6.0, 360) for _ in range(50)]
    med, p95 = timed(lambda i: sectors.summarize(scans[i % 50], -math.pi, math.radians(1.0), 0.15, 12.0), 2000)
    print("   LiDAR sectors of a 360-beam scan: median %.3f ms, p95 %.3f ms = %.2f %% of the 100 ms period"
          % (med, p95, med))
    core = FollowerCore()
    summary = sectors.summarize(scans[0], -math.pi, math.radians(1.0))
    core.on_scan(summary, 0.0)
    core.on_command(Command("activate"), 0.0)

    def step(i):
        t = i * 0.001
        core.on_scan(summary, t)
        core.on_command(Command("left", 10), t)
        core.step(t)
    med, p95 = timed(step, 5000)
    print("   follower command + step: median %.4f ms, p95 %.4f ms" % (med, p95))


def bench_mqtt():
    print("3. MQTT round trip through mosquitto on 127.0.0.1")
    broker = Mosquitto().start()
    try:
        for qos in (0, 1):
            got = {}
            done = threading.Event()

            def on_message(payload):
                cmd = protocol.decode(payload)
                got[cmd.angle_deg] = time.perf_counter()
                done.set()
            sub = MqttLink(port=broker.port, client_id="bench_sub", on_message=on_message, qos=qos)
            pub = MqttLink(port=broker.port, client_id="bench_pub", subscribe=False, qos=qos)
            sub.start()
            pub.start()
            sub.wait_connected(5.0)
            pub.wait_connected(5.0)
            time.sleep(0.3)
            rtts = []
            for i in range(300):
                done.clear()
                angle = i % 90
                t0 = time.perf_counter()
                pub.publish(protocol.encode("left", angle))
                if done.wait(1.0) and angle in got:
                    rtts.append(got.pop(angle) - t0)
                time.sleep(0.005)
            sub.stop()
            pub.stop()
            rtts.sort()
            print("   QoS %d: %d/300 delivered, median %.2f ms, p95 %.2f ms, max %.2f ms" % (
                qos, len(rtts), 1000 * statistics.median(rtts), 1000 * rtts[int(0.95 * len(rtts))],
                1000 * rtts[-1]))
    finally:
        broker.cleanup()


if __name__ == "__main__":
    bench_vision()
    bench_robot()
    bench_mqtt()
