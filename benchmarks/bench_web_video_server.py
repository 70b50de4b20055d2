#!/usr/bin/env python3
"""Benchmark of web_video_server against a reference-like per-client-encode server, in one run.

It starts its own roscore (free port), our web_video_server node and a baseline server (this
script with --baseline: a rospy node that, like the C++ RobotWebTools server, decodes and
encodes every frame once per client, one thread per client), both on free ports of 127.0.0.1.
This process publishes a 640x480 bgr8 camera-like topic at 30 Hz, `/bench/image_raw`, with its
image_transport companion `/bench/image_raw/compressed` (JPEG quality 80), and the same frames
raw-only on `/bench/raw_only`. Viewers ask for `type=mjpeg&quality=80`:
  ours        /bench/image_raw  -> served from the compressed companion, passed on unchanged
  ours raw    /bench/raw_only   -> one decode + one encode per frame, shared by every viewer
  baseline    /bench/image_raw  -> one decode + encode per frame per viewer
For 1, 2, 4, 8 viewers (phases interleaved, twice, so machine load hits all alike) it prints
each server's CPU (user+system s/s, psutil), its thread count, fps per viewer and the latency of
the frames (arrival - header stamp) p50/p95. Then bytes/s of type=vp8 against MJPEG, and RSS
under a deliberately slow viewer.
Goals: ours <= 0.077 cores at 1 viewer and <= 0.3 x 0.451 = 0.135 at 8 (the C++ reference's
figures, measured on a 2-core x86-64 PC with the same topic and query), slow viewer: RSS grows < 5 MB.
Usage: bench_web_video_server.py [--phase-s 6] [--reps 2] [--slow-s 20]. Exit 1 on a missed goal.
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

REF_1, REF_8 = 0.077, 0.451  # the C++ reference, cores, 1 and 8 viewers (same topic and query)
QUERY = "type=mjpeg&quality=80"


# -- the baseline: per-client encode, one thread per client ----------------------------------------
def run_baseline(port):
    import cv2
    import rospy
    from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
    from urllib.parse import parse_qs, urlsplit
    from sensor_msgs.msg import Image
    from morbot_common.image_codec import image_to_bgr

    rospy.init_node("bench_baseline_server", disable_signals=True)
    cond = threading.Condition()
    newest = {}

    def on_image(msg):
        with cond:
            newest["msg"] = msg
            newest["seq"] = newest.get("seq", 0) + 1
            cond.notify_all()
    subs = {}

    class Handler(BaseHTTPRequestHandler):
        def log_message(self, *args):
            pass

        def do_GET(self):
            url = urlsplit(self.path)
            q = parse_qs(url.query)
            topic, quality = q["topic"][0], int(q.get("quality", ["95"])[0])
            if topic not in subs:
                subs[topic] = rospy.Subscriber(topic, Image, on_image, queue_size=1, buff_size=2 ** 24)
            self.send_response(200)
            self.send_header("Content-Type", "multipart/x-mixed-replace;boundary=boundarydonotcross")
            self.end_headers()
            self.wfile.write(b"--boundarydonotcross\r\n")
            last = 0
            try:
                while True:
                    with cond:
                        while newest.get("seq", 0) <= last:
                            cond.wait(1.0)
                        msg, last = newest["msg"], newest["seq"]
                    ok, buf = cv2.imencode(".jpg", image_to_bgr(msg), [int(cv2.IMWRITE_JPEG_QUALITY), quality])
                    jpeg = buf.tobytes()
                    self.wfile.write(("Content-Type: image/jpeg\r\nContent-Length: %d\r\nX-Timestamp: %.6f\r\n\r\n"
                                      % (len(jpeg), msg.header.stamp.to_sec())).encode() + jpeg
                                     + b"\r\n--boundarydonotcross\r\n")
            except OSError:
                pass

    ThreadingHTTPServer.daemon_threads = True
    ThreadingHTTPServer(("127.0.0.1", port), Handler).serve_forever()


class Viewer(threading.Thread):
    """Reads /stream like a browser; counts frames; optional slow reading and lag measurement."""

    def __init__(self, port, path, chunk_bytes=65536, pause_s=0.0, rcvbuf_bytes=None):
        super().__init__(daemon=True)
        self.port, self.path = port, path
        self.chunk_bytes, self.pause_s, self.rcvbuf_bytes = chunk_bytes, pause_s, rcvbuf_bytes
        self.frames = 0
        self.bytes = 0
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
                self.bytes += len(data)
                buf += data
                while True:  # count parts; lag measured when a part's headers arrive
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
    total = t.user + t.system
    for child in proc.children(recursive=True):
        try:
            ct = child.cpu_times()
            total += ct.user + ct.system
        except psutil.NoSuchProcess:
            pass
    return total


def python_process(proc):
    """rosrun execs python in the same pid; wait until that happened."""
    return psutil.Process(proc.pid)


def wait_port(port, timeout_s=30.0):
    deadline = time.time() + timeout_s
    while time.time() < deadline:
        try:
            socket.create_connection(("127.0.0.1", port), timeout=1).close()
            return True
        except OSError:
            time.sleep(0.2)
    return False


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--phase-s", type=float, default=6.0, help="length of each measured phase")
    ap.add_argument("--reps", type=int, default=2, help="rounds over all viewer counts and servers")
    ap.add_argument("--slow-s", type=float, default=20.0, help="length of the slow-viewer phase")
    ap.add_argument("--baseline", type=int, default=0, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.baseline:
        run_baseline(args.baseline)
        return 0

    env, master_port = private_ros_env("bench_wvs_ros_home_")
    ros_home = env["ROS_HOME"]
    ours_port, base_port = free_port(), free_port()
    procs = []
    try:
        start_roscore(procs, env, master_port, log_path=os.path.join(ros_home, "roscore.log"))
        server = spawn(["rosrun", "web_video_server", "web_video_server", "_port:=%d" % ours_port,
                        "_address:=127.0.0.1", "_linger_s:=2.0"], env, os.path.join(ros_home, "server.log"))
        procs.append(server)
        baseline = spawn([sys.executable, os.path.abspath(__file__), "--baseline", str(base_port)],
                         env, os.path.join(ros_home, "baseline.log"))
        procs.append(baseline)

        import cv2
        import rospy
        from sensor_msgs.msg import CompressedImage, Image
        from skimage import data as skdata
        from morbot_common.image_codec import array_to_image

        rospy.init_node("bench_web_video_server", disable_signals=True)
        pub_raw = rospy.Publisher("/bench/image_raw", Image, queue_size=1)
        pub_jpeg = rospy.Publisher("/bench/image_raw/compressed", CompressedImage, queue_size=1)
        pub_only = rospy.Publisher("/bench/raw_only", Image, queue_size=1)
        # A real photo, moving (rolled) so that each frame is new work like a camera's.
        photo = cv2.resize(cv2.cvtColor(skdata.astronaut(), cv2.COLOR_RGB2BGR), (640, 480))
        frames = [np.ascontiguousarray(np.roll(photo, 8 * i, axis=1)) for i in range(30)]
        jpegs = [cv2.imencode(".jpg", f, [int(cv2.IMWRITE_JPEG_QUALITY), 80])[1].tobytes() for f in frames]
        stop_pub = threading.Event()

        def publish():
            i, period_s, next_t = 0, 1.0 / 30.0, time.monotonic()
            while not stop_pub.is_set():
                stamp = rospy.Time.from_sec(time.time())
                msg = array_to_image(frames[i % 30], stamp=stamp)
                pub_raw.publish(msg)
                pub_only.publish(msg)
                c = CompressedImage(format="bgr8; jpeg compressed bgr8", data=jpegs[i % 30])
                c.header.stamp = stamp
                pub_jpeg.publish(c)
                i += 1
                next_t += period_s
                stop_pub.wait(max(0.0, next_t - time.monotonic()))
        threading.Thread(target=publish, daemon=True).start()

        if not (wait_port(ours_port) and wait_port(base_port)):
            print("a server did not start; see %s" % ros_home)
            return 1
        time.sleep(2.0)
        sp, bp = python_process(server), python_process(baseline)
        servers = [("ours", ours_port, "/stream?topic=/bench/image_raw&" + QUERY, sp),
                   ("ours raw", ours_port, "/stream?topic=/bench/raw_only&" + QUERY, sp),
                   ("baseline", base_port, "/stream?topic=/bench/image_raw&" + QUERY, bp)]

        def phase(name, port, path, proc, n):
            viewers = [Viewer(port, path) for _ in range(n)]
            for v in viewers:
                v.start()
            time.sleep(1.5)  # subscribed, first frames through
            f0 = [v.frames for v in viewers]
            b0 = [v.bytes for v in viewers]
            lag0 = [len(v.lags_s) for v in viewers]
            c0, t0 = cpu_s(proc), time.monotonic()
            time.sleep(args.phase_s)
            c1, t1 = cpu_s(proc), time.monotonic()
            threads = proc.num_threads()
            fps = [(v.frames - f) / (t1 - t0) for v, f in zip(viewers, f0)]
            bps = [(v.bytes - b) / (t1 - t0) for v, b in zip(viewers, b0)]
            lags = [x for v, k in zip(viewers, lag0) for x in v.lags_s[k:]]
            for v in viewers:
                v.stop_event.set()
            for v in viewers:
                v.join(5)
            time.sleep(0.5)
            return {"cpu": (c1 - c0) / (t1 - t0), "fps": min(fps), "threads": threads,
                    "bps": float(np.mean(bps)), "lags": lags}

        print("web_video_server benchmark: 640x480 bgr8 at 30 Hz, %s, phases of %.0f s, %d rounds"
              % (QUERY, args.phase_s, args.reps), flush=True)
        results = {}
        for rep in range(args.reps):
            for n in (1, 2, 4, 8):
                for name, port, path, proc in servers:
                    r = phase(name, port, path, proc, n)
                    results.setdefault((name, n), []).append(r)
                    print("  round %d, %s, %d viewer(s): CPU %.3f s/s, %d threads, min %.1f fps, "
                          "%.0f kB/s per viewer" % (rep + 1, name, n, r["cpu"], r["threads"], r["fps"],
                                                   r["bps"] / 1000.0), flush=True)
        print("\n| viewers | ours CPU | ours raw | baseline | ours/baseline | ours/C++ ref figure "
              "| p50 / p95 latency ours | ours raw | baseline | min fps ours / baseline | threads ours / baseline |")
        print("|---|---|---|---|---|---|---|---|---|---|---|")
        summary = {}
        for n in (1, 2, 4, 8):
            row = {}
            for name, _, _, _ in servers:
                rs = results[(name, n)]
                lags = [x for r in rs for x in r["lags"]] or [float("nan")]
                row[name] = (float(np.mean([r["cpu"] for r in rs])),
                             1000 * float(np.percentile(lags, 50)), 1000 * float(np.percentile(lags, 95)),
                             min(r["fps"] for r in rs), max(r["threads"] for r in rs))
            summary[n] = row
            ref = {1: REF_1, 2: 0.143, 4: 0.254, 8: REF_8}[n]
            o, r_, b = row["ours"], row["ours raw"], row["baseline"]
            print("| %d | %.3f | %.3f | %.3f | %.2f | %.2f | %.1f / %.1f ms | %.1f / %.1f ms | %.1f / %.1f ms "
                  "| %.1f / %.1f | %d / %d |"
                  % (n, o[0], r_[0], b[0], o[0] / b[0], o[0] / ref, o[1], o[2], r_[1], r_[2], b[1], b[2],
                     o[3], b[3], o[4], b[4]))
        print(flush=True)

        # VP8 (WebM) against MJPEG: bytes/s per viewer and server CPU, same topic and size.
        vp8 = {}
        for n in (1, 8):
            vp8[n] = phase("ours vp8", ours_port, "/stream?topic=/bench/raw_only&type=vp8", sp, n)
        mjpeg_bps = float(np.mean([r["bps"] for r in results[("ours raw", 1)]]))
        for n in (1, 8):
            print("vp8 (1 Mbit/s target), %d viewer(s): %.0f kB/s per viewer (MJPEG quality 80: %.0f kB/s, "
                  "%.1fx less), server CPU %.3f s/s" % (n, vp8[n]["bps"] / 1000.0, mjpeg_bps / 1000.0,
                                                      mjpeg_bps / max(1.0, vp8[n]["bps"]), vp8[n]["cpu"]))
        print(flush=True)

        # Slow viewer: ~150 kB/s with a small receive window, of the raw-only topic (encoded here).
        time.sleep(3.0)
        slow = Viewer(ours_port, "/stream?topic=/bench/raw_only", chunk_bytes=8192, pause_s=0.05,
                      rcvbuf_bytes=8192)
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
        print("slow viewer for %.0f s: server RSS %s MB; growth %.1f MB (goal < 5 MB); it got %.2f fps "
              "of 30, lag at arrival median %.2f s, max %.2f s"
              % (args.slow_s, " ".join("%.1f" % r for r in rss), growth, slow.frames / (args.slow_s + 3.0),
                 float(np.median(lags)), float(np.max(lags))))
        stop_pub.set()
        one, eight = summary[1]["ours"][0], summary[8]["ours"][0]
        goals = [("ours at 1 viewer <= %.3f cores (C++ reference)" % REF_1, one <= REF_1),
                 ("ours at 8 viewers <= 0.3 x %.3f = %.3f cores" % (REF_8, 0.3 * REF_8), eight <= 0.3 * REF_8),
                 ("ours at 8 viewers <= 0.3 x the baseline in this run", eight <= 0.3 * summary[8]["baseline"][0]),
                 ("ours keeps >= 25 fps per viewer", min(summary[n]["ours"][3] for n in summary) >= 25.0),
                 ("slow viewer: RSS growth < 5 MB", growth < 5.0)]
        for text, ok in goals:
            print("goal %-60s %s" % (text, "met" if ok else "MISSED"))
        return 0 if all(ok for _, ok in goals) else 1
    finally:
        for p in reversed(procs):
            kill_group(p)


if __name__ == "__main__":
    sys.exit(main())
