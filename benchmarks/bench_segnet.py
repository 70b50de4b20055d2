#!/usr/bin/env python3
"""Benchmark of segnet (floor segmentation) on 640x480 frames.

1. Per-frame time of the appearance method (decode + segment + centroid), and of the outputs
   (class mask, colour mask, overlay), on frames rendered by sim_bot in the lava_corridor world
   and on the Middlebury garage photo resized to 640x480; median and p95, and the frame rate
   that allows (goal >= 30 fps: the camera's 30 fps).
2. Node throughput through a real roscore: the real segnet_ros_node.py is fed 640x480 bgr8
   frames at 60 Hz (twice the camera rate, so the node is the bottleneck) for N seconds;
   clouds received per second, with and without a subscriber to the overlay (which makes the
   node render and publish the overlay too). Its ratio to 30 fps is the figure to watch.

Run: source tools/env.sh && python3 benchmarks/bench_segnet.py [--frames 200] [--seconds 8]
"""
import argparse
import math
import os
import sys
import threading
import time

import cv2
import numpy as np

from benchlib import (H, W, kill_group, nearest_rank_percentile, private_ros_env, publish_paced,
                      spawn, start_roscore)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CAMERA_FPS = 30.0


def test_frames():
    """sim frames along the lava corridor + the garage photo at 640x480 (BGR)."""
    frames = []
    try:
        from sim_bot.renderer import Renderer
        from sim_bot.world import load_world

        world = load_world("lava_corridor")
        renderer = Renderer(world)
        x0, y0, yaw0 = world.start_pose
        for i in range(8):
            frames.append(renderer.render((x0 + 0.15 * i, y0, yaw0 + math.radians(4 * (i % 3 - 1)))))
    except Exception as exc:  # the benchmark still runs on the photo alone
        print("sim frames unavailable (%s); photo only" % exc)
    import skimage.data

    photo = np.ascontiguousarray(skimage.data.stereo_motorcycle()[0][:, :, ::-1])
    frames.append(cv2.resize(photo, (W, H), interpolation=cv2.INTER_AREA))
    return frames


def bench_processing(n_frames):
    from morbot_common.image_codec import array_to_image, image_to_bgr
    from segnet.appearance import AppearanceFloorSegmenter

    frames = test_frames()
    msgs = [array_to_image(f) for f in frames]
    seg = AppearanceFloorSegmenter()
    seg_times, out_times = [], []
    for i in range(n_frames + 10):
        msg = msgs[(i // 10) % len(msgs)]   # 10 frames of each view, like a slow drive
        t0 = time.perf_counter()
        bgr = image_to_bgr(msg)
        result = seg.segment(bgr)
        t1 = time.perf_counter()
        result.class_mask()
        result.colour_mask()
        result.overlay(bgr)
        t2 = time.perf_counter()
        if i >= 10:
            seg_times.append(t1 - t0)
            out_times.append(t2 - t1)
    med = nearest_rank_percentile(seg_times, 50)
    print("appearance method, 640x480 (decode + segment + centroid): median %.2f ms, p95 %.2f ms "
          "-> %.0f fps possible, %.1fx the 30 fps camera" % (
              1e3 * med, 1e3 * nearest_rank_percentile(seg_times, 95), 1.0 / med, (1.0 / med) / CAMERA_FPS))
    print("outputs (class mask + colour mask + overlay at 640x480): median %.2f ms, p95 %.2f ms"
          % (1e3 * nearest_rank_percentile(out_times, 50), 1e3 * nearest_rank_percentile(out_times, 95)))
    return med


def bench_node(seconds):
    env, port = private_ros_env("bench_segnet_ros_home_")
    procs = []
    try:
        if not start_roscore(procs, env, port):
            print("node throughput: roscore did not come up; skipped")
            return None
        procs.append(spawn(["rosrun", "segnet", "segnet_ros_node.py"], env))
        import rospy
        from sensor_msgs.msg import Image, PointCloud
        from morbot_common.image_codec import array_to_image

        rospy.init_node("bench_segnet", anonymous=True, disable_signals=True)
        pub = rospy.Publisher("/camera/image_raw", Image, queue_size=1)
        lock = threading.Lock()
        received = {"clouds": 0, "with_floor": 0, "overlays": 0}

        def on_cloud(msg):
            with lock:
                received["clouds"] += 1
                received["with_floor"] += 1 if msg.points else 0

        def on_overlay(_msg):
            with lock:
                received["overlays"] += 1

        rospy.Subscriber("/segnet_estimations/positions", PointCloud, on_cloud, queue_size=100, tcp_nodelay=True)
        frames = [array_to_image(f) for f in test_frames()]
        deadline = time.time() + 30
        while pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.1)
        time.sleep(1.0)

        def run_phase(label):
            with lock:
                for k in received:
                    received[k] = 0
            sent, elapsed = publish_paced(pub, lambda i: frames[(i // 10) % len(frames)], 60.0, seconds,
                                          rospy.get_rostime)
            time.sleep(0.3)
            with lock:
                got = dict(received)
            fps = got["clouds"] / elapsed
            print("node throughput %s: %d frames sent at 60 Hz, %.1f clouds/s (%.2fx 30 fps), "
                  "%d with floor, %.1f overlays/s" % (label, sent, fps, fps / CAMERA_FPS,
                                                      got["with_floor"], got["overlays"] / elapsed))
            return fps

        fps_plain = run_phase("(positions only)")
        sub = rospy.Subscriber("/segnet_estimations/overlay", Image, on_overlay, queue_size=2,
                               buff_size=2 ** 24, tcp_nodelay=True)
        time.sleep(1.0)
        fps_overlay = run_phase("(overlay subscribed)")
        sub.unregister()
        return fps_plain, fps_overlay
    finally:
        for p in reversed(procs):
            kill_group(p)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--frames", type=int, default=200)
    ap.add_argument("--seconds", type=float, default=8.0)
    ap.add_argument("--no-node", action="store_true")
    args = ap.parse_args()
    bench_processing(args.frames)
    if not args.no_node:
        bench_node(args.seconds)
    return 0


if __name__ == "__main__":
    sys.exit(main())
