#!/usr/bin/env python3
"""Benchmark of web_video_server: CPU for 1 vs 4 viewers of one 30 Hz topic, and memory under a
deliberately slow viewer.

It starts its own roscore (free port) and the web_video_server node (free port, 127.0.0.1),
publishes a 640x480 bgr8 camera-like topic at 30 Hz from this process, and measures the server
process with psutil:
  1. server CPU (user+system seconds per second) with 1 viewer and with 4 viewers of the same
     stream, alternating 1,4,1,4 phases in one run so that machine load affects both alike;
     goal: 4 viewers cost at most 1.3x one viewer (the reference encodes once per viewer: ~4x);
  2. server RSS every 5 s for 60 s while one viewer reads at ~150 kB/s (frames are ~80 kB at
     30 Hz, so it can take ~2 of 30 frames/s); goal: RSS grows by less than 5 MB, and the frames
     it gets are recent (no backlog).
Usage: bench_web_video_server.py [--phase-s 8] [--slow-s 60]. Exit status 1 when a goal is missed.
"""
import argparse
import os
import socket
import sys
import threading
import time

import numpy as np
import psutil

from benchlib import free_port, kill_group, private_ros_env, spawn, start_roscore


class Viewer(threading.Thread):
    """Reads /stream like a browser; counts frames; optional slow reading and lag measurement."""

    def __init__(self, port, path, chunk_bytes=65536, pause_s=0.0, rcvbuf_bytes=None):
        super().__init__(daemon=True)
        self.port, self.path = port, path
        self.chunk_bytes, self.pause_s, self.rcvbuf_bytes = chunk_bytes, pause_s, rcvbuf_bytes
        self.frames = 0
        self.lags_s = []
        self.stop_event = threading.Event()
        self.error = None

    def run(self):
        sock = socket.socket()
        try:
            if self.rcvbuf_bytes:
                sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, self.rcvbuf_bytes)
            sock.settimeout(20.0)
            sock.connect(("127.0.0.1", self.port))
            sock.sendall(("GET %s HTTP/1.0\r\n\r\n" % self.path).encode())
            buf = b""
            marker = b"--boundarydonotcross\r\n"
            while not self.stop_event.is_set():
                if self.pause_s:
                    time.sleep(self.pause_s)
                data = sock.recv(self.chunk_bytes)
                if not data:
                    break
                buf += data
                # Count parts; measure lag at the moment a part's headers arrive.
                while True:
                    i = buf.find(marker)
                    if i < 0:
                        buf = buf[-len(marker):]
                        break
                    j = buf.find(b"\r\n\r\n", i)
                    if j < 0:
                        buf = buf[i:]
                        break
                    head = buf[i + len(marker):j].decode("ascii", "replace")
                    buf = buf[j + 4:]
                    for line in head.split("\r\n"):
                        if line.startswith("X-Timestamp:"):
                            self.lags_s.append(time.time() - float(line.split(":", 1)[1]))
                            self.frames += 1
        except Exception as exc:  # reported, not raised: the benchmark prints it
            self.error = exc
        finally:
            sock.close()


def cpu_s(proc):
    t = proc.cpu_times()
    return t.user + t.system


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--phase-s", type=float, default=8.0, help="length of each 1- or 4-viewer phase")
    ap.add_argument("--slow-s", type=float, default=60.0, help="length of the slow-viewer phase")
    args = ap.parse_args()

    env, master_port = private_ros_env("bench_wvs_ros_home_")
    ros_home, http_port = env["ROS_HOME"], free_port()
    procs = []
    try:
        start_roscore(procs, env, master_port, log_path=os.path.join(ros_home, "roscore.log"))
        server = spawn(["rosrun", "web_video_server", "web_video_server", "_port:=%d" % http_port,
                        "_address:=127.0.0.1", "_linger_s:=2.0"], env, os.path.join(ros_home, "server.log"))
        procs.append(server)

        import rospy
        from sensor_msgs.msg import Image
        from morbot_common.image_codec import array_to_image
        import cv2
        from skimage import data as skdata

        rospy.init_node("bench_web_video_server", disable_signals=True)
        pub = rospy.Publisher("/bench/image_raw", Image, queue_size=1)
        # A real photo, moving (rolled) so that each frame is new work like a camera's.
        photo = cv2.resize(cv2.cvtColor(skdata.astronaut(), cv2.COLOR_RGB2BGR), (640, 480))
        frames = [np.ascontiguousarray(np.roll(photo, 8 * i, axis=1)) for i in range(30)]
        stop_pub = threading.Event()

        def publish():
            i, period_s, next_t = 0, 1.0 / 30.0, time.monotonic()
            while not stop_pub.is_set():
                pub.publish(array_to_image(frames[i % 30], stamp=rospy.Time.from_sec(time.time())))
                i += 1
                next_t += period_s
                stop_pub.wait(max(0.0, next_t - time.monotonic()))
        threading.Thread(target=publish, daemon=True).start()

        # The server's python process (rosrun execs into it).
        sp = psutil.Process(server.pid)
        deadline = time.time() + 20
        while time.time() < deadline:
            try:
                socket.create_connection(("127.0.0.1", http_port), timeout=1).close()
                break
            except OSError:
                time.sleep(0.2)
        path = "/stream?topic=/bench/image_raw"

        # Warm up: subscription made, connections up.
        warm = Viewer(http_port, path)
        warm.start()
        time.sleep(3.0)
        viewers = [warm]

        def phase(n):
            while len(viewers) < n:
                v = Viewer(http_port, path)
                v.start()
                viewers.append(v)
            while len(viewers) > n:
                v = viewers.pop()
                v.stop_event.set()
                v.join(5)
            time.sleep(1.0)  # settle
            f0 = [v.frames for v in viewers]
            c0, t0 = cpu_s(sp), time.monotonic()
            time.sleep(args.phase_s)
            c1, t1 = cpu_s(sp), time.monotonic()
            fps = [(v.frames - f) / (t1 - t0) for v, f in zip(viewers, f0)]
            load = (c1 - c0) / (t1 - t0)
            print("  %d viewer(s): server CPU %.3f s/s (%.1f %% of a core), %s fps per viewer"
                  % (n, load, 100 * load, ", ".join("%.1f" % x for x in fps)), flush=True)
            return load, min(fps)

        print("web_video_server benchmark: 640x480 bgr8 at 30 Hz, quality 95, phases of %.0f s" % args.phase_s)
        results = {1: [], 4: []}
        for n in (1, 4, 1, 4):
            results[n].append(phase(n))
        one = float(np.mean([load for load, _ in results[1]]))
        four = float(np.mean([load for load, _ in results[4]]))
        min_fps = min(f for r in results.values() for _, f in r)
        ratio = four / one
        print("server CPU: 1 viewer %.3f s/s, 4 viewers %.3f s/s, ratio 4/1 = %.2f (goal <= 1.30); "
              "slowest viewer %.1f fps" % (one, four, ratio, min_fps), flush=True)
        for v in viewers:
            v.stop_event.set()
        for v in viewers:
            v.join(5)
        viewers.clear()
        time.sleep(4.0)  # linger 2 s + reaper: unsubscribed
        c0, t0 = cpu_s(sp), time.monotonic()
        time.sleep(3.0)
        idle = (cpu_s(sp) - c0) / (time.monotonic() - t0)
        print("server CPU with nobody watching (topic still published at 30 Hz): %.3f s/s" % idle, flush=True)

        # Slow viewer: ~150 kB/s with a small receive window.
        slow = Viewer(http_port, path, chunk_bytes=8192, pause_s=0.05, rcvbuf_bytes=8192)
        slow.start()
        time.sleep(3.0)
        rss = []
        t_end = time.monotonic() + args.slow_s
        while time.monotonic() < t_end:
            rss.append(sp.memory_info().rss / 2.0 ** 20)
            time.sleep(min(5.0, max(0.0, t_end - time.monotonic())))
        rss.append(sp.memory_info().rss / 2.0 ** 20)
        slow.stop_event.set()
        slow.join(5)
        growth = rss[-1] - rss[0]
        lags = slow.lags_s[1:] or [float("nan")]
        print("slow viewer for %.0f s: server RSS %s MB; growth %.1f MB (goal < 5 MB)"
              % (args.slow_s, " ".join("%.1f" % r for r in rss), growth))
        print("slow viewer got %d frames (%.2f fps of 30); lag of each frame at arrival: "
              "median %.2f s, max %.2f s" % (slow.frames, slow.frames / (args.slow_s + 3.0),
                                              float(np.median(lags)), float(np.max(lags))))
        stop_pub.set()
        ok = ratio <= 1.3 and growth < 5.0 and min_fps > 20.0
        print("goals %s" % ("met" if ok else "MISSED"))
        return 0 if ok else 1
    finally:
        for p in reversed(procs):
            kill_group(p)


if __name__ == "__main__":
    sys.exit(main())
