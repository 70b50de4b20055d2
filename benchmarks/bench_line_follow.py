#!/usr/bin/env python3
"""Benchmark of Follow The Line (line_follower).

1. Per-frame processing time on 640x480: decode (sensor_msgs/Image -> BGR) + HSV line detector
   + P controller, and the overlay drawing separately; median and p95 over N frames, and the
   ratio of the median to the 33 ms camera frame period (goal <= 0.15).
2. Camera stamp -> /cmd_vel latency through a real roscore and the real line_follow.py node:
   frames are published at 30 Hz with the stripe at a position that encodes the frame number,
   so each /cmd_vel message identifies the frame it answers (angular.z = -kp (cx - W/2));
   latency = receive time - the frame's header stamp; p50 and p95.

Run: source tools/env.sh && python3 benchmarks/bench_line_follow.py [--frames 300] [--seconds 10]
"""
import argparse
import os
import sys
import time

import cv2
import numpy as np

from benchlib import (H, W, kill_group, nearest_rank_percentile, private_ros_env, spawn,
                      start_roscore)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FRAME_PERIOD_S = 1.0 / 30.0
YELLOW_BGR = (20, 200, 220)


def realistic_frame(rng, shift_px=0):
    """A textured floor with a curved yellow line in perspective (wide near, thin far)."""
    img = rng.integers(90, 170, size=(H, W, 1), dtype=np.uint8).repeat(3, axis=2)
    img = cv2.GaussianBlur(img, (7, 7), 0)
    pts = []
    for y in range(H - 1, H // 3, -8):
        t = (H - y) / float(H)
        pts.append((int(320 + shift_px + 150 * t * t), y))
    for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
        width = int(10 + 40 * y0 / H)
        cv2.line(img, (x0, y0), (x1, y1), YELLOW_BGR, width)
    return img


def bench_processing(frames):
    from morbot_common.image_codec import array_to_image, image_to_bgr
    from workshop.line_follow_law import LineController
    from workshop.line_detector import detector_from_color, draw_overlay

    rng = np.random.default_rng(0)
    msgs = [array_to_image(realistic_frame(rng, s)) for s in range(-60, 60, 12)]
    results = {}
    for roi in (0.8, 0.0):
        detector, _ = detector_from_color("yellow", roi_top_fraction=roi)
        controller = LineController()
        times, draw_times = [], []
        for i in range(frames + 20):
            msg = msgs[i % len(msgs)]
            t0 = time.perf_counter()
            bgr = image_to_bgr(msg)
            det = detector.detect(bgr)
            controller.compute(det.cx_px, det.width_px) if det.found else controller.stop()
            t1 = time.perf_counter()
            draw_overlay(bgr, det)
            t2 = time.perf_counter()
            if i >= 20:  # warm-up frames excluded
                times.append(t1 - t0)
                draw_times.append(t2 - t1)
        results[roi] = (times, draw_times)
    for roi, (times, draw_times) in results.items():
        med = nearest_rank_percentile(times, 50)
        print("processing 640x480, roi_top_fraction=%.1f: median %.2f ms, p95 %.2f ms, ratio to 33 ms"
              " frame period %.3f (goal <= 0.15); overlay drawing median %.2f ms"
              % (roi, 1e3 * med, 1e3 * nearest_rank_percentile(times, 95), med / FRAME_PERIOD_S,
                 1e3 * nearest_rank_percentile(draw_times, 50)))
    return results


def bench_latency(seconds):
    env, port = private_ros_env("bench_line_ros_home_")
    procs = []
    try:
        if not start_roscore(procs, env, port):
            print("latency: roscore did not come up; skipped")
            return None
        procs.append(spawn(["rosrun", "workshop", "line_follow.py"], env))
        import rospy
        from geometry_msgs.msg import Twist
        from sensor_msgs.msg import Image
        from morbot_common.image_codec import array_to_image

        rospy.init_node("bench_line_follow", anonymous=True, disable_signals=True)
        pub = rospy.Publisher("/camera/image_raw", Image, queue_size=1)
        kp = 0.001
        positions = list(range(120, 521, 8))       # stripe centre columns, 8 px apart
        stamps = {}                                # position index -> stamp of its last frame
        latencies = []

        def on_cmd(msg):
            now = rospy.get_rostime().to_sec()
            if msg.linear.x == 0.0:
                return
            cx = W / 2.0 - msg.angular.z / kp + 0.5     # stripe centroid is centre - 0.5 px
            idx = int(round((cx - positions[0]) / 8.0))
            if 0 <= idx < len(positions) and idx in stamps:
                latencies.append(now - stamps.pop(idx))

        rospy.Subscriber("/cmd_vel", Twist, on_cmd, queue_size=100, tcp_nodelay=True)
        frames = []
        for x in positions:
            img = np.full((H, W, 3), (150, 160, 165), np.uint8)
            img[:, x - 20:x + 20] = YELLOW_BGR
            frames.append(img)
        deadline = time.time() + 20
        while pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.1)
        time.sleep(1.0)
        t_end = time.time() + seconds
        i = 0
        next_t = time.time()
        while time.time() < t_end:
            idx = (i * 7) % len(positions)        # jump around so consecutive frames differ
            stamp = rospy.get_rostime()
            msg = array_to_image(frames[idx], stamp=stamp, frame_id="camera")
            stamps[idx] = stamp.to_sec()
            pub.publish(msg)
            i += 1
            next_t += FRAME_PERIOD_S
            time.sleep(max(0.0, next_t - time.time()))
        time.sleep(0.5)
        if not latencies:
            print("latency: no /cmd_vel answers received")
            return None
        print("camera stamp -> /cmd_vel latency over %d answered frames of %d sent at 30 Hz: p50 %.1f ms,"
              " p95 %.1f ms, max %.1f ms" % (len(latencies), i, 1e3 * nearest_rank_percentile(latencies, 50),
                                            1e3 * nearest_rank_percentile(latencies, 95), 1e3 * max(latencies)))
        return latencies
    finally:
        for p in reversed(procs):
            kill_group(p)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--frames", type=int, default=300)
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--no-latency", action="store_true")
    args = ap.parse_args()
    cv2.setNumThreads(1)  # the node runs one frame at a time on a 2-core robot
    bench_processing(args.frames)
    if not args.no_latency:
        bench_latency(args.seconds)
    return 0


if __name__ == "__main__":
    sys.exit(main())
