#!/usr/bin/env python3
"""Benchmark of detectnet (detectnet_ros_node.py with the shipped NanoDet-g ONNX model), on
640x480 frames (matplotlib's Grace Hopper portrait pasted into a grey camera-sized frame).

1. In process, interleaved so that every figure sees the same machine load:
   bare model = model.run() on a ready 1x3x416x416 blob;
   node pipeline = sensor_msgs/Image decode + letterbox/normalise + model + decoding/NMS +
   Detection2DArray filling and serialisation (what the node does per frame, overlay aside).
   Overhead = pipeline median / bare median (goal <= 1.15). With --torchscript FILE (made by
   tools/models/make_torchscript.sh) the same network under torch is timed alongside: the
   default backend is the faster one.
2. Through a real roscore and the real node:
   a) isolated frames (2 Hz): camera stamp -> /detections/info receive time = the node's
      per-frame time including ROS transport;
   b) a 30 Hz camera for --seconds: output rate (goal >= 20 fps), frames dropped (newest-only)
      and result age (stamp -> receive) p50/p95 (goal p95 <= 2x the bare model latency).

Run: source tools/env.sh && python3 benchmarks/bench_detectnet.py [--frames 60] [--seconds 10]
"""
import argparse
import io
import os
import sys
import time

import cv2
import numpy as np

from benchlib import (grace_hopper_frame, kill_group, percentile, private_ros_env, publish_paced,
                      spawn, start_roscore)

GOAL_OVERHEAD = 1.15
GOAL_FPS = 20.0
GOAL_AGE_RATIO = 2.0


def bench_in_process(frames, threads, torchscript=None):
    from detectnet import nanodet
    from detectnet.detector import Detector
    from detectnet.messages import detections_to_msg
    from morbot_common.image_codec import array_to_image, image_to_bgr
    from morbot_common.inference import load_model

    det = Detector.create("nanodet", threads=threads)
    torch_model = load_model(torchscript, threads=threads) if torchscript else None
    msg_in = array_to_image(grace_hopper_frame())
    blob, _ = nanodet.preprocess(image_to_bgr(msg_in), det.input_size_px)
    for _ in range(5):  # warm-up: both runtimes allocate on the first runs
        det.model.run(blob)
        det.detect(image_to_bgr(msg_in))
        if torch_model:
            torch_model.run(blob)
    bare, full, tor = [], [], []
    found = []
    for _ in range(frames):
        t0 = time.perf_counter()
        det.model.run(blob)
        t1 = time.perf_counter()
        found = det.detect(image_to_bgr(msg_in), 0.5)
        detections_to_msg(found, msg_in.header).serialize(io.BytesIO())
        t2 = time.perf_counter()
        bare.append(t1 - t0)
        full.append(t2 - t1)
        if torch_model:
            torch_model.run(blob)
            tor.append(time.perf_counter() - t2)
    m_bare, m_full = float(np.median(bare)), float(np.median(full))
    ratio = m_full / m_bare
    print("NanoDet-g 416x416, onnxruntime, %d threads, %d frames; found %s"
          % (threads, frames, [(d.class_id, round(d.score, 2)) for d in found]))
    # On a shared machine the minimum is the closest to the uncontended cost; medians carry the load.
    print("bare model: min %.1f ms, median %.1f ms, p95 %.1f ms"
          % (1e3 * min(bare), 1e3 * m_bare, 1e3 * percentile(bare, 95)))
    print("node pipeline (decode+letterbox+model+NMS+Detection2DArray): min %.1f ms, median %.1f ms, "
          "p95 %.1f ms (min ratio %.3f)" % (1e3 * min(full), 1e3 * m_full, 1e3 * percentile(full, 95),
                                            min(full) / min(bare)))
    print("node overhead %.3fx the bare model (goal <= %.2f): %s"
          % (ratio, GOAL_OVERHEAD, "ok" if ratio <= GOAL_OVERHEAD else "MISSED"))
    print("pipeline throughput if alone: %.1f fps" % (1.0 / m_full))
    if tor:
        m_tor = float(np.median(tor))
        print("same network as TorchScript under torch: min %.1f ms, median %.1f ms, p95 %.1f ms = %.2fx "
              "onnxruntime (min %.2fx) -> default backend: %s"
              % (1e3 * min(tor), 1e3 * m_tor, 1e3 * percentile(tor, 95), m_tor / m_bare, min(tor) / min(bare),
                 "onnxruntime" if m_bare <= m_tor else "torch"))
    return m_bare


def bench_node(seconds, bare_s):
    env, port = private_ros_env("bench_detectnet_ros_home_")
    procs = []
    try:
        if not start_roscore(procs, env, port):
            print("node: roscore did not come up; skipped")
            return
        procs.append(spawn(["rosrun", "detectnet", "detectnet_ros_node.py", "__name:=detectnet"], env))
        import rospy
        from sensor_msgs.msg import Image
        from vision_msgs.msg import Detection2DArray
        from morbot_common.image_codec import array_to_image

        rospy.init_node("bench_detectnet", anonymous=True, disable_signals=True)
        pub = rospy.Publisher("/camera/image_raw", Image, queue_size=1)
        ages, people = [], [0]

        def on_info(msg):
            ages.append(rospy.get_rostime().to_sec() - msg.header.stamp.to_sec())
            people[0] += any(d.results and d.results[0].id == 1 for d in msg.detections)

        rospy.Subscriber("/detections/info", Detection2DArray, on_info, queue_size=100, tcp_nodelay=True)
        frames = [array_to_image(grace_hopper_frame(x)) for x in (120, 170, 220)]
        deadline = time.time() + 60
        while pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.1)
        deadline = time.time() + 30
        while not ages and time.time() < deadline:  # the node answers once its model is loaded
            frames[0].header.stamp = rospy.get_rostime()
            pub.publish(frames[0])
            time.sleep(0.2)

        def publish_for(duration_s, rate_hz):
            del ages[:]
            people[0] = 0
            sent, elapsed = publish_paced(pub, lambda i: frames[i % len(frames)], rate_hz, duration_s,
                                          rospy.get_rostime)
            time.sleep(1.0)
            return sent, elapsed, list(ages)

        sent, elapsed, iso = publish_for(5.0, 2.0)
        if iso:
            print("node per frame through ROS (isolated frames at 2 Hz, %d results): median %.1f ms, "
                  "p95 %.1f ms = %.2fx the bare model"
                  % (len(iso), 1e3 * np.median(iso), 1e3 * percentile(iso, 95), np.median(iso) / bare_s))
        sent, elapsed, got = publish_for(seconds, 30.0)
        if not got:
            print("node: no /detections/info received")
            return
        rate = len(got) / elapsed
        p95 = percentile(got, 95)
        print("node with a 30 Hz camera: %d frames in %.1f s, %d Detection2DArray (%.1f/s, goal >= %.0f: "
              "%s), %d with the person, %d frames dropped (newest-only)"
              % (sent, elapsed, len(got), rate, GOAL_FPS, "ok" if rate >= GOAL_FPS else "MISSED",
                 people[0], sent - len(got)))
        print("result age (camera stamp -> /detections/info): p50 %.1f ms, p95 %.1f ms = %.2fx the bare "
              "model (goal <= %.1f: %s)" % (1e3 * np.median(got), 1e3 * p95, p95 / bare_s, GOAL_AGE_RATIO,
                                            "ok" if p95 / bare_s <= GOAL_AGE_RATIO else "MISSED"))
    finally:
        for p in reversed(procs):
            kill_group(p)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--frames", type=int, default=60)
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--torchscript", help="TorchScript copy of nanodet.onnx to compare backends")
    ap.add_argument("--no-node", action="store_true", help="skip the roscore part")
    args = ap.parse_args()
    cv2.setNumThreads(1)
    print("machine: %d CPU cores, load average %.1f" % (os.cpu_count() or 0, os.getloadavg()[0]))
    bare_s = bench_in_process(args.frames, args.threads, args.torchscript)
    if not args.no_node:
        bench_node(args.seconds, bare_s)
    return 0


if __name__ == "__main__":
    sys.exit(main())
