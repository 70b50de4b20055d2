#!/usr/bin/env python3
"""Benchmark of the Follow the Leader chain: camera stamp -> /cmd_vel latency.

For each detectnet configuration (pc: config/detectnet.yaml; robot: config/detectnet_robot.yaml
layered over it, as the robot profile loads them): a real roscore, the real detectnet node
(onnxruntime) with those parameters and the real AI_driver node (config/ai_driver.yaml). This
script is the camera: it publishes /image_size and 640x480 frames at 30 Hz (Grace Hopper's
portrait at a position that changes every frame, 30 positions), and listens to
/detections/info and /cmd_vel.

Twist has no header, so each /cmd_vel is matched to the detection it came from: AI_driver sends
one command per detection message, and the command is a known function of the box (the law in
workshop.ai_driver_law with the YAML's parameters); the latest detection whose predicted command
equals the received one is its source. Latency = /cmd_vel receive time - that frame's camera
stamp. The bare model latency (model.run on a ready blob, in this process, with the same
configuration and threads) is measured before and after the ROS phase, in the same run; goal:
the robot configuration's latency p95 <= 1.5x its bare model median (the pc one, whose two
model threads share two cores with the camera and the driver, is printed beside it).
Where the rest of the time goes: the chain crosses five threads in three processes (camera
publisher -> detectnet's receive thread -> its newest-only worker -> AI_driver -> this
listener), and each hop waits for a free core; "camera stamp -> /detections/info" is printed
to show how much of it is spent before AI_driver. Pre-processing and decoding (about 1 ms) are
in the chain but not in the bare model.
The floor: the same chain with a 0 ms detector (benchmarks/ftl_floor_node.py: detectnet's frame
path and message builder, without pre-processing, network or decoding), run as a third
configuration. Its latency is printed as a fraction of the robot configuration's bare model:
the part of the 1.5x that the ROS transport and the thread hand-offs take before any image
work is done. The bare model's own p95 (back to back) and its median when it runs once per
camera frame are printed too.

Run: source tools/env.sh && python3 benchmarks/bench_ftl_latency.py [--seconds 15]
     [--config pc|robot|floor]
"""
import argparse
import os
import subprocess
import sys
import threading
import time

import cv2
import numpy as np
import yaml

from benchlib import (DETECTNET_CONFIGS, detectnet_params, grace_hopper_frame, kill_group, make_detector,
                      private_ros_env, publish_paced, spawn, start_roscore)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CONFIG = os.path.join(ROOT, "src", "workshop", "config", "ai_driver.yaml")
W, H = 640, 480
GOAL_RATIO = 1.5
CAMERA_HZ = 30.0
POSITIONS = 30
FLOOR = "floor"  # the chain with ftl_floor_node.py in place of detectnet
FLOOR_NODE = os.path.join(ROOT, "benchmarks", "ftl_floor_node.py")


def frames():
    # 0..330 px in 30 steps: a distinct box (and command) per frame
    return [grace_hopper_frame(int(round(i * 330.0 / (POSITIONS - 1)))) for i in range(POSITIONS)]


def bare_model_ms(det, n=30, period_s=0.0):
    """(median, p95) ms of det's model.run on a ready blob: back to back, or one run every
    period_s seconds (the camera's cadence, as in the chain)."""
    from detectnet import nanodet
    blob, _ = nanodet.preprocess(frames()[10], det.input_size_px)
    for _ in range(5):
        det.model.run(blob)
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        det.model.run(blob)
        times.append(time.perf_counter() - t0)
        time.sleep(max(0.0, period_s - times[-1]))
    return 1e3 * float(np.median(times)), 1e3 * float(np.percentile(times, 95))


def run_chain(seconds, config):
    with open(CONFIG) as f:
        params = yaml.safe_load(f)
    env, port = private_ros_env("bench_ftl_ros_home_")
    procs = []
    try:
        if not start_roscore(procs, env, port):
            print("roscore did not come up; skipped")
            return None
        subprocess.run(["rosparam", "load", CONFIG, "/AI_driver"], env=env, check=True)
        if config == FLOOR:
            detector = [sys.executable, FLOOR_NODE, "__name:=detectnet"]
        else:
            for path in DETECTNET_CONFIGS[config]:
                subprocess.run(["rosparam", "load", path, "/detectnet"], env=env, check=True)
            detector = ["rosrun", "detectnet", "detectnet_ros_node.py", "__name:=detectnet"]
        for cmd in (detector, ["rosrun", "workshop", "ai_driver.py", "__name:=AI_driver"]):
            procs.append(spawn(cmd, env))
        import rospy
        from geometry_msgs.msg import Twist
        from sensor_msgs.msg import Image
        from std_msgs.msg import Int32MultiArray
        from vision_msgs.msg import Detection2DArray

        from morbot_common.image_codec import array_to_image
        from morbot_common.image_wire import keep_large_buffers
        from workshop.ai_driver_law import FollowLeaderLaw, candidates_from_msg

        law_keys = ("target_id", "angular_gain", "linear_gain", "desired_size_fraction", "max_linear",
                    "max_angular", "max_reverse", "min_score", "stale_timeout_s", "reacquire_radius_px",
                    "memory_s")
        law = FollowLeaderLaw(**{k: params[k] for k in law_keys if k in params})
        law.set_image_size(W, H)
        lock = threading.Lock()
        dets, cmds = [], []   # (receive t, stamp, predicted (lin, ang)) / (receive t, lin, ang)

        def on_dets(msg):
            now = rospy.get_rostime().to_sec()
            with lock:
                cmd = law.update(candidates_from_msg(msg), now)  # same law, same inputs as AI_driver
                dets.append((now, msg.header.stamp.to_sec(), (cmd.linear_x, cmd.angular_z)))

        def on_cmd(msg):
            with lock:
                cmds.append((rospy.get_rostime().to_sec(), msg.linear.x, msg.angular.z))

        rospy.init_node("bench_ftl_latency", anonymous=True, disable_signals=True)
        rospy.Subscriber("/detections/info", Detection2DArray, on_dets, queue_size=100, tcp_nodelay=True)
        rospy.Subscriber("/cmd_vel", Twist, on_cmd, queue_size=100, tcp_nodelay=True)
        keep_large_buffers()  # as the camera nodes' publisher does (transport.CameraImagePublisher)
        img_pub = rospy.Publisher("/camera/image_raw", Image, queue_size=1)
        size_pub = rospy.Publisher("/image_size", Int32MultiArray, queue_size=1, latch=True)
        size_pub.publish(Int32MultiArray(data=[W, H]))
        msgs = [array_to_image(f, frame_id="camera") for f in frames()]
        deadline = time.time() + 60
        while not cmds and time.time() < deadline:  # until the model is loaded and the chain answers
            msgs[0].header.stamp = rospy.get_rostime()
            img_pub.publish(msgs[0])
            time.sleep(0.2)
        time.sleep(0.5)
        with lock:
            del dets[:], cmds[:]
        sent, elapsed = publish_paced(img_pub, lambda i: msgs[i % len(msgs)], CAMERA_HZ, seconds, rospy.get_rostime)
        time.sleep(1.0)
        with lock:
            d_list, c_list = list(dets), list(cmds)
        latencies, unmatched = [], 0
        for tc, lin, ang in c_list:
            match = [s for td, s, (plin, pang) in d_list
                     if abs(plin - lin) < 1e-9 and abs(pang - ang) < 1e-9 and tc - 1.0 <= td <= tc + 0.2]
            if match:
                latencies.append(tc - max(match))
            else:
                unmatched += 1
        moving = sum(1 for _, lin, ang in c_list if lin or ang)
        ages = [td - stamp for td, stamp, _ in d_list]
        if ages:
            print("%s camera stamp -> /detections/info here: p50 %.1f ms, p95 %.1f ms" % (
                config, 1e3 * float(np.percentile(ages, 50)), 1e3 * float(np.percentile(ages, 95))))
        print("%s chain: %d frames at %g Hz in %.1f s -> %d Detection2DArray (%.1f/s) -> %d /cmd_vel "
              "(%d steering, %d unmatched)" % (config, sent, CAMERA_HZ, elapsed, len(d_list),
                                               len(d_list) / elapsed, len(c_list), moving, unmatched))
        return latencies
    finally:
        for p in reversed(procs):
            kill_group(p)


CONFIGS = tuple(DETECTNET_CONFIGS) + (FLOOR,)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seconds", type=float, default=15.0)
    ap.add_argument("--config", choices=("all",) + CONFIGS, default="all",
                    help="all (the default): pc, robot and the floor, each in a process of its own")
    args = ap.parse_args()
    cv2.setNumThreads(1)
    print("machine: %d CPU cores, load average %.1f" % (os.cpu_count() or 0, os.getloadavg()[0]))
    if args.config == "all":
        return compare_configs(args.seconds)
    config = args.config
    bare = bare_p95 = float("nan")
    if config != FLOOR:
        params = detectnet_params(config)
        det = make_detector(params)
        before = bare_model_ms(det)
    latencies = run_chain(args.seconds, config)
    if config != FLOOR:
        after = bare_model_ms(det)
        at_cadence = bare_model_ms(det, period_s=1.0 / CAMERA_HZ)
        bare = float(np.median([before[0], after[0]]))
        bare_p95 = max(before[1], after[1])
        print("%s bare model (%s, %d thread(s)): median %.1f ms before, %.1f ms after the run; "
              "its own p95 %.1f ms; run once per camera frame (%g Hz) instead of back to back: "
              "median %.1f ms" % (config, params["model_name"], params["threads"], before[0],
                                  after[0], bare_p95, CAMERA_HZ, at_cadence[0]))
    if not latencies:
        print("%s: no /cmd_vel matched to a frame" % config)
        return report({config: None})
    p50, p95 = (1e3 * float(np.percentile(latencies, q)) for q in (50, 95))
    print("RESULT %s %.3f %.3f %.3f %.3f" % (config, p50, p95, bare, bare_p95))
    return report({config: (p50, p95, bare, bare_p95)})


def compare_configs(seconds):
    """Each configuration in a process of its own (rospy joins one master per process)."""
    results = {}
    for config in CONFIGS:
        out = subprocess.run([sys.executable, os.path.abspath(__file__), "--config", config,
                              "--seconds", str(seconds)], stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, universal_newlines=True).stdout
        results[config] = None
        for line in out.splitlines():
            if line.startswith("RESULT "):
                results[config] = tuple(float(v) for v in line.split()[2:])
            elif not line.startswith(("robot chain p95", "config ", "machine:", "load average now",
                                      "without a network")) and \
                    not line.startswith(tuple("%-6s " % c for c in CONFIGS)):
                print(line)
        print("load average after the %s run: %.1f" % (config, os.getloadavg()[0]))
    return report(results)


def report(results):
    """The table; the goal line when the robot ran; where the floor lies when it ran too."""
    print("load average now: %.1f" % os.getloadavg()[0])
    print("%-6s %9s %9s %9s %9s %9s" % ("config", "model ms", "p50 ms", "p95 ms", "p50/model", "p95/model"))
    robot = results.get("robot")
    for config, r in results.items():
        if r and config != FLOOR:
            print("%-6s %9.1f %9.1f %9.1f %9.2f %9.2f" % (config, r[2], r[0], r[1], r[0] / r[2], r[1] / r[2]))
        elif r:  # no model of its own: against the robot's, when it ran
            ratios = (r[0] / robot[2], r[1] / robot[2]) if robot else (float("nan"),) * 2
            print("%-6s %9s %9.1f %9.1f %9.2f %9.2f  (no network; against the robot's model)"
                  % ((config, "-", r[0], r[1]) + ratios))
    if robot:
        ok = robot[1] / robot[2] <= GOAL_RATIO
        print("robot chain p95 <= %.1fx its bare model: %s" % (GOAL_RATIO, "ok" if ok else "MISSED"))
        floor = results.get(FLOOR)
        if floor:
            print("without a network the chain takes p50 %.2fx, p95 %.2fx of the robot's "
                  "bare model (whose own p95 is %.2fx its median); with the model, %.2fx at the median "
                  "before any pre-processing or decoding" % (floor[0] / robot[2], floor[1] / robot[2],
                                                             robot[3] / robot[2], 1 + floor[0] / robot[2]))
    return 0 if all(results.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
