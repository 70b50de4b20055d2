#!/usr/bin/env python3
"""Benchmark of posenet (posenet_ros_node.py with the shipped MoveNet MultiPose ONNX model).

1. In process, 640x480 frames (skimage's astronaut pasted into a camera-sized frame):
   bare model = model.run() on a ready network input (256x192 int32);
   node pipeline = sensor_msgs/Image decode + letterbox + model + decoding + Pose2DArray filling
   and serialisation, i.e. everything the node does per frame except the optional overlay.
   Bare and pipeline runs are interleaved so both see the same machine load; figures: medians,
   pipeline throughput (goal >= 25 fps) and overhead = pipeline median / bare median
   (goal <= 1.15). The overlay drawing is timed separately (only done for a subscriber).
   CPU time per frame with one inference thread (time.thread_time(): barely affected by other
   jobs on the machine) gives the frame rate one free core sustains, and the overhead again.
2. Through a real roscore and the real node: a) isolated frames at 2 Hz: camera stamp -> info
   receive time (the per-frame time including ROS transport); b) frames published at 30 Hz for
   --seconds: output rate of /pose_estimations/info, frames dropped (newest-only), and camera
   stamp -> info receive latency p50 / p95.

Run: source tools/env.sh && python3 benchmarks/bench_posenet.py [--frames 100] [--seconds 10]
"""
import argparse
import io
import sys
import time

import cv2
import numpy as np
import skimage.data

from benchlib import H, W, kill_group, percentile, private_ros_env, publish_paced, spawn, start_roscore

GOAL_FPS = 25.0
GOAL_OVERHEAD = 1.15


def camera_frame(offset_x_px=140):
    photo = cv2.resize(skimage.data.astronaut()[:, :, ::-1], None, fx=0.8, fy=0.8,
                       interpolation=cv2.INTER_AREA)
    frame = np.full((H, W, 3), 90, np.uint8)
    frame[30:30 + photo.shape[0], offset_x_px:offset_x_px + photo.shape[1]] = photo[:H - 30]
    return frame


def median(values):
    return float(np.median(values))


def bench_in_process(frames, threads):
    from morbot_common.image_codec import array_to_image, image_to_bgr
    from posenet.estimator import PoseEstimator
    from posenet.messages import people_to_msg
    from posenet.overlay import draw_overlay

    est = PoseEstimator.from_params(threads=threads)
    msg_in = array_to_image(camera_frame())
    blob, _, _ = est.preprocess(image_to_bgr(msg_in))
    for _ in range(5):  # warm-up: onnxruntime allocates on the first runs
        est.model.run(blob)
        est.estimate(image_to_bgr(msg_in))
    bare, full, overlay = [], [], []
    people = []
    for _ in range(frames):
        t0 = time.perf_counter()
        est.model.run(blob)
        t1 = time.perf_counter()
        bgr = image_to_bgr(msg_in)
        people = est.estimate(bgr)
        out = people_to_msg(people, est.threshold)
        out.serialize(io.BytesIO())
        t2 = time.perf_counter()
        draw_overlay(bgr, people, est.threshold, {"links", "keypoints"})
        t3 = time.perf_counter()
        bare.append(t1 - t0)
        full.append(t2 - t1)
        overlay.append(t3 - t2)
    m_bare, m_full = median(bare), median(full)
    fps = 1.0 / m_full
    ratio = m_full / m_bare
    print("model input %dx%d, %d threads, %d frames, %d person(s) found"
          % (est.last_net_size_wh[0], est.last_net_size_wh[1], threads, frames, len(people)))
    print("bare model: median %.1f ms, p95 %.1f ms" % (1e3 * m_bare, 1e3 * percentile(bare, 95)))
    print("node pipeline (decode+letterbox+model+decode+Pose2DArray): median %.1f ms, p95 %.1f ms"
          % (1e3 * m_full, 1e3 * percentile(full, 95)))
    print("throughput %.1f fps (goal >= %.0f): %s" % (fps, GOAL_FPS, "ok" if fps >= GOAL_FPS else "MISSED"))
    print("overhead %.3fx the bare model (goal <= %.2f): %s"
          % (ratio, GOAL_OVERHEAD, "ok" if ratio <= GOAL_OVERHEAD else "MISSED"))
    print("overlay drawing (only when subscribed): median %.2f ms" % (1e3 * median(overlay)))
    return fps, ratio


def bench_cpu_time(frames):
    """CPU time per frame with one inference thread (it runs in the calling thread, so
    time.thread_time() counts it): unlike wall-clock medians it hardly changes when other jobs
    compete for the cores, and 1 / CPU time is the frame rate one free core sustains."""
    from morbot_common.image_codec import array_to_image, image_to_bgr
    from posenet.estimator import PoseEstimator
    from posenet.messages import people_to_msg

    est = PoseEstimator.from_params(threads=1)
    msg_in = array_to_image(camera_frame())
    blob, _, _ = est.preprocess(image_to_bgr(msg_in))
    for _ in range(3):
        est.model.run(blob)
    bare, full = [], []
    for _ in range(frames):
        t0 = time.thread_time()
        est.model.run(blob)
        t1 = time.thread_time()
        people = est.estimate(image_to_bgr(msg_in))
        people_to_msg(people, est.threshold).serialize(io.BytesIO())
        t2 = time.thread_time()
        bare.append(t1 - t0)
        full.append(t2 - t1)
    m_bare, m_full = median(bare), median(full)
    print("CPU time per frame, 1 thread: bare model %.1f ms, node pipeline %.1f ms -> %.1f fps on one "
          "free core (goal >= %.0f), overhead %.3fx (goal <= %.2f)"
          % (1e3 * m_bare, 1e3 * m_full, 1.0 / m_full, GOAL_FPS, m_full / m_bare, GOAL_OVERHEAD))
    return m_bare, m_full


def bench_node(seconds):
    env, port = private_ros_env("bench_posenet_ros_home_")
    procs = []
    try:
        if not start_roscore(procs, env, port):
            print("node: roscore did not come up; skipped")
            return None
        procs.append(spawn(["rosrun", "posenet", "posenet_ros_node.py", "__name:=posenet_node"], env))
        import rospy
        from sensor_msgs.msg import Image
        from morbot_common.image_codec import array_to_image
        from posenet.msg import Pose2DArray

        rospy.init_node("bench_posenet", anonymous=True, disable_signals=True)
        pub = rospy.Publisher("/camera/image_raw", Image, queue_size=1)
        latencies, with_face = [], [0]

        def on_info(msg):
            latencies.append(rospy.get_rostime().to_sec() - msg.header.stamp.to_sec())
            if "nose" in msg.keypoint_names:
                with_face[0] += 1

        rospy.Subscriber("/pose_estimations/info", Pose2DArray, on_info, queue_size=100, tcp_nodelay=True)
        frames = [array_to_image(camera_frame(x)) for x in (100, 140, 180)]
        deadline = time.time() + 60
        while pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.1)
        # The node loads its model after connecting; give it frames until it answers.
        deadline = time.time() + 30
        while not latencies and time.time() < deadline:
            m = frames[0]
            m.header.stamp = rospy.get_rostime()
            pub.publish(m)
            time.sleep(0.1)
        time.sleep(0.5)
        # a) isolated frames at 2 Hz: the node's per-frame time including ROS transport.
        isolated = []
        for i in range(10):
            del latencies[:]
            m = frames[i % len(frames)]
            m.header.stamp = rospy.get_rostime()
            pub.publish(m)
            deadline = time.time() + 2.0
            while not latencies and time.time() < deadline:
                time.sleep(0.002)
            if latencies:
                isolated.append(latencies[0])
            time.sleep(max(0.0, 0.5 - (time.time() - (deadline - 2.0))))
        if isolated:
            print("isolated frames (2 Hz): camera stamp -> /pose_estimations/info median %.1f ms, "
                  "max %.1f ms (%d of 10 answered)" % (1e3 * percentile(isolated, 50),
                                                      1e3 * max(isolated), len(isolated)))
        # b) a 30 Hz camera.
        del latencies[:]
        with_face[0] = 0
        sent, elapsed = publish_paced(pub, lambda i: frames[i % len(frames)], 30.0, seconds, rospy.get_rostime)
        time.sleep(0.5)
        if not latencies:
            print("node: no /pose_estimations/info received")
            return None
        rate = len(latencies) / elapsed
        print("node through roscore: %d frames sent at 30 Hz in %.1f s, %d Pose2DArray (%.1f/s, "
              "%d with the face), %d frames dropped (newest-only)"
              % (sent, elapsed, len(latencies), rate, with_face[0], sent - len(latencies)))
        print("camera stamp -> /pose_estimations/info latency: p50 %.1f ms, p95 %.1f ms"
              % (1e3 * percentile(latencies, 50), 1e3 * percentile(latencies, 95)))
        return rate
    finally:
        for p in reversed(procs):
            kill_group(p)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--frames", type=int, default=100)
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--no-node", action="store_true", help="skip the roscore part")
    args = ap.parse_args()
    cv2.setNumThreads(1)
    bench_in_process(args.frames, args.threads)
    bench_cpu_time(max(20, args.frames // 2))
    if not args.no_node:
        bench_node(args.seconds)
    return 0


if __name__ == "__main__":
    sys.exit(main())
