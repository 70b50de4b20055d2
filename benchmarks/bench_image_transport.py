#!/usr/bin/env python3
"""Benchmark of compressed camera images (image_transport "compressed", JPEG) at 640x480, 30 Hz.

Frames: sim_bot's camera in world room_person_walk along the robot's approach (30 poses) and
matplotlib's Grace Hopper portrait in a grey frame (3 positions): simulated and photographic.
1. In process, per frame: JPEG encode (morbot_common.compressed, cv2.imencode, quality
   --quality) and decode (cv2.imdecode) median/p95 (goal <= 5 ms each), the same through
   cv_bridge's compressed functions for comparison; and the raw Image path (array_to_image +
   image_to_bgr) for scale.
2. Bytes per second at 30 Hz: sensor_msgs/Image (bgr8) vs CompressedImage, serialised message
   sizes (goal: compressed <= 1/10 of raw).
3. Through a real roscore and the real detectnet node (~image_transport compressed): this script
   is the camera, JPEG-encoding every frame at 30 Hz as camera_publisher does; results/s on
   /detections/info (goal >= 20) and the result age; then the same with raw frames, in the same
   run, for the ratio.

Run: source tools/env.sh && nice -n 10 python3 benchmarks/bench_image_transport.py [--seconds 10]
"""
import argparse
import io
import math
import sys
import time

import numpy as np

from benchlib import (grace_hopper_frame, kill_group, percentile, private_ros_env, publish_paced,
                      spawn, start_roscore)

GOAL_RATIO = 0.1
GOAL_CODEC_MS = 5.0
GOAL_FPS = 20.0
RATE_HZ = 30.0


def sim_frames(n=30):
    """n 640x480 frames of sim_bot's camera approaching the person in room_person_walk."""
    from sim_bot.renderer import PinholeCamera, Renderer
    from sim_bot.world import load_world
    world = load_world("room_person_walk")
    renderer = Renderer(world, PinholeCamera.from_dict(dict(world.camera)))
    targets = []
    for t in world.targets:
        x, y, _, _ = t.pose_at(None)
        targets.append((t, x, y, 1.0))
    out = []
    for i in range(n):
        x = 1.4 * i / max(n - 1, 1)
        yaw = math.radians(12.0) * i / max(n - 1, 1)
        out.append(renderer.render((x, 0.0, yaw), targets))
    return out


def timed(fn, arg, n):
    times = []
    for i in range(n):
        a = arg[i % len(arg)]
        t0 = time.perf_counter()
        fn(a)
        times.append(time.perf_counter() - t0)
    return 1e3 * float(np.median(times)), 1e3 * percentile(times, 95)


def serialized_size(msg):
    buf = io.BytesIO()
    msg.serialize(buf)
    return len(buf.getvalue())


def bench_in_process(frames, quality, reps):
    from morbot_common.compressed import array_to_compressed, decode_compressed, encode_jpeg
    from morbot_common.image_codec import array_to_image, image_to_bgr

    results = {}
    compressed = [array_to_compressed(f, quality) for f in frames]
    raw = [array_to_image(f) for f in frames]
    for _ in range(3):   # warm-up
        encode_jpeg(frames[0], quality)
        decode_compressed(compressed[0])
    results["encode"] = timed(lambda f: array_to_compressed(f, quality), frames, reps)
    results["decode"] = timed(decode_compressed, compressed, reps)
    results["raw encode"] = timed(array_to_image, frames, reps)
    results["raw decode"] = timed(image_to_bgr, raw, reps)
    try:
        from cv_bridge import CvBridge
        bridge = CvBridge()
        results["cv_bridge encode"] = timed(
            lambda f: bridge.cv2_to_compressed_imgmsg(f, "jpg"), frames, reps)
        cb = [bridge.cv2_to_compressed_imgmsg(f, "jpg") for f in frames]
        results["cv_bridge decode"] = timed(bridge.compressed_imgmsg_to_cv2, cb, reps)
    except Exception as exc:   # cv_bridge missing or broken: say so, keep the rest
        print("cv_bridge: not measured (%s: %s)" % (type(exc).__name__, exc))
    raw_bytes = float(np.mean([serialized_size(m) for m in raw]))
    jpeg_bytes = float(np.mean([serialized_size(m) for m in compressed]))
    return results, raw_bytes, jpeg_bytes


def bench_detectnet(seconds, quality, frames):
    env, port = private_ros_env("bench_image_transport_ros_home_")
    procs = []
    out = {}
    try:
        if not start_roscore(procs, env, port):
            print("node: roscore did not come up; skipped")
            return out
        import rospy
        from sensor_msgs.msg import CompressedImage, Image
        from vision_msgs.msg import Detection2DArray
        from morbot_common.compressed import array_to_compressed
        from morbot_common.image_codec import array_to_image

        rospy.init_node("bench_image_transport", anonymous=True, disable_signals=True)
        for transport in ("compressed", "raw"):
            node = "detectnet_" + transport
            procs.append(spawn(["rosrun", "detectnet", "detectnet_ros_node.py", "__name:=" + node,
                                "_image_transport:=" + transport,
                                "/detections/info:=/%s/info" % node], env))
            if transport == "compressed":
                pub = rospy.Publisher("/camera/image_raw/compressed", CompressedImage, queue_size=1)
                make = lambda f: array_to_compressed(f, quality)   # noqa: E731
            else:
                pub = rospy.Publisher("/camera/image_raw", Image, queue_size=1)
                make = array_to_image
            ages = []
            sub = rospy.Subscriber("/%s/info" % node, Detection2DArray,
                                   lambda m: ages.append(time.time() - m.header.stamp.to_sec()),
                                   queue_size=100, tcp_nodelay=True)
            deadline = time.time() + 60
            while (pub.get_num_connections() == 0 or not ages) and time.time() < deadline:
                m = make(frames[0])
                m.header.stamp = rospy.Time.now()
                pub.publish(m)      # the node answers once its model is loaded
                time.sleep(0.2)
            del ages[:]
            # encoded live, as a camera does
            sent, elapsed = publish_paced(pub, lambda i: make(frames[i % len(frames)]), RATE_HZ, seconds,
                                          rospy.Time.now)
            time.sleep(0.5)
            got = list(ages)
            out[transport] = (len(got) / elapsed, sent / elapsed,
                              1e3 * float(np.median(got)) if got else float("nan"),
                              1e3 * percentile(got, 95) if got else float("nan"))
            sub.unregister()
            pub.unregister()
            kill_group(procs.pop())
    finally:
        for p in reversed(procs):
            kill_group(p)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seconds", type=float, default=10.0, help="per detectnet run")
    ap.add_argument("--quality", type=int, default=80, help="JPEG quality (the nodes' default)")
    ap.add_argument("--reps", type=int, default=90, help="frames timed per codec figure")
    ap.add_argument("--no-node", action="store_true", help="skip the detectnet runs")
    args = ap.parse_args()

    sims = sim_frames()
    photos = [grace_hopper_frame(x) for x in (120, 170, 220)]
    print("image transport at 640x480, %d Hz, JPEG quality %d (%d sim_bot frames, %d photo frames)"
          % (RATE_HZ, args.quality, len(sims), len(photos)))
    for name, frames in (("sim_bot", sims), ("photo", photos)):
        res, raw_b, jpeg_b = bench_in_process(frames, args.quality, args.reps)
        ratio = jpeg_b / raw_b
        print("%s frames: raw Image %.0f kB = %.1f MB/s, CompressedImage %.1f kB = %.2f MB/s at %d Hz: "
              "%.3f of raw = 1/%.0f (goal <= 1/10: %s)"
              % (name, raw_b / 1e3, raw_b * RATE_HZ / 1e6, jpeg_b / 1e3, jpeg_b * RATE_HZ / 1e6,
                 RATE_HZ, ratio, 1.0 / ratio, "ok" if ratio <= GOAL_RATIO else "MISSED"))
        for key in ("encode", "decode"):
            med, p95 = res[key]
            print("  JPEG %s (morbot_common.compressed, cv2): median %.2f ms, p95 %.2f ms per frame "
                  "(goal <= %.0f ms: %s)" % (key, med, p95, GOAL_CODEC_MS,
                                             "ok" if med <= GOAL_CODEC_MS else "MISSED"))
        for key in ("cv_bridge encode", "cv_bridge decode", "raw encode", "raw decode"):
            if key in res:
                print("  %s: median %.2f ms, p95 %.2f ms per frame" % ((key,) + res[key]))
    if args.no_node:
        return 0
    figures = bench_detectnet(args.seconds, args.quality, photos)
    for transport in ("compressed", "raw"):
        if transport in figures:
            rate, sent_rate, p50, p95 = figures[transport]
            goal = " (goal >= %.0f: %s)" % (GOAL_FPS, "ok" if rate >= GOAL_FPS else "MISSED") \
                if transport == "compressed" else ""
            print("detectnet fed %s frames at %.1f Hz: %.1f results/s%s, result age p50 %.0f ms, "
                  "p95 %.0f ms" % (transport, sent_rate, rate, goal, p50, p95))
    if "compressed" in figures and "raw" in figures and figures["raw"][0] > 0:
        print("detectnet results/s compressed / raw: %.2f" % (figures["compressed"][0] / figures["raw"][0]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
