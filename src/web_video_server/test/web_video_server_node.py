#!/usr/bin/env python3
"""rostest: web_video_server as a ROS node, seen from a browser.

The node comes from launch/web_video_server.launch (port 0 = a free port, 127.0.0.1). This test
node publishes a known test pattern and checks, through real HTTP and a headless Chromium:
the index lists the topic, /snapshot is a decodable JPEG of the right size (and of width/height),
mono8 masks stream, unknown paths/types are 404 (a wrong type without subscribing),
/stream_viewer shows the picture in Chromium, png and ros_compressed streams decode in Chromium,
a JPEG viewer at the compressed companion's quality gets its bytes unchanged,
a client that connects before the topic exists gets frames within 1 s of the first publish, and
the topic is unsubscribed once nobody watches.
"""
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import threading
import time
import unittest
import urllib.error
import urllib.parse
import urllib.request
import xmlrpc.client

import cv2
import numpy as np
import rosgraph
import rospy
import rostest
from sensor_msgs.msg import CompressedImage, Image

from morbot_common.image_codec import array_to_image
from morbot_common.testing import artifacts_dir, quadrant_pattern, terminate_group, wait_for_web_video_port

PKG = "web_video_server"
W, H = 320, 240


def decode(jpeg):
    return cv2.imdecode(np.frombuffer(jpeg, np.uint8), cv2.IMREAD_COLOR)


def near(pixel, colour, tol=20):
    return int(np.abs(pixel.astype(int) - colour).max()) <= tol


class Publisher:
    """Publishes `frame` on `topic` at rate_hz from its own thread until stop(): as a
    sensor_msgs/Image, or with jpeg_quality as its JPEG in a sensor_msgs/CompressedImage (an
    image_transport companion topic; the bytes are kept in .data)."""

    def __init__(self, topic, frame, rate_hz, jpeg_quality=None):
        self.frame, self.period_s = frame, 1.0 / rate_hz
        self.data = None
        if jpeg_quality is not None:
            ok, buf = cv2.imencode(".jpg", frame, [int(cv2.IMWRITE_JPEG_QUALITY), jpeg_quality])
            assert ok, "cv2 could not encode the test frame"
            self.data = buf.tobytes()
        self.pub = rospy.Publisher(topic, Image if self.data is None else CompressedImage, queue_size=1)
        self.first_publish_s = None
        self.count = 0
        self.stop_event = threading.Event()
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _message(self):
        if self.data is None:
            return array_to_image(self.frame, stamp=rospy.Time.now(), frame_id="test")
        msg = CompressedImage(format="bgr8; jpeg compressed bgr8", data=self.data)
        msg.header.stamp = rospy.Time.now()
        return msg

    def _run(self):
        while not self.stop_event.is_set() and not rospy.is_shutdown():
            msg = self._message()
            if self.first_publish_s is None:
                self.first_publish_s = time.time()
            self.pub.publish(msg)
            self.count += 1
            self.stop_event.wait(self.period_s)

    def stop(self):
        self.stop_event.set()
        self.thread.join(2.0)
        self.pub.unregister()


class TestWebVideoServer(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_web_video_server")
        cls.port = wait_for_web_video_port(30.0)
        cls.base = "http://127.0.0.1:%d" % cls.port
        cls.pattern_pub = Publisher("/wvs_test/pattern", quadrant_pattern(W, H), 15.0)
        mask = np.zeros((H, W), np.uint8)
        mask[:, W // 2:] = 255
        cls.mask_pub = Publisher("/wvs_test/mask", mask, 5.0)
        cls.jpeg_pub = Publisher("/wvs_test/pattern/compressed", quadrant_pattern(W, H), 15.0, jpeg_quality=90)
        time.sleep(1.0)  # let the master list the topics

    @classmethod
    def tearDownClass(cls):
        cls.pattern_pub.stop()
        cls.mask_pub.stop()
        cls.jpeg_pub.stop()

    def get(self, path, timeout_s=10.0):
        try:
            with urllib.request.urlopen(self.base + path, timeout=timeout_s) as r:
                return r.status, r.headers, r.read()
        except urllib.error.HTTPError as err:
            return err.code, err.headers, err.read()

    def subscribed_topics(self):
        master = xmlrpc.client.ServerProxy(rosgraph.get_master_uri())
        _, _, state = master.getSystemState("/test")
        return [t for t, nodes in state[1] if "/web_video_server" in nodes]

    def test_index_lists_the_image_topics(self):
        status, headers, body = self.get("/")
        text = body.decode()
        self.assertEqual(status, 200)
        self.assertIn('<a href="/stream_viewer?topic=/wvs_test/pattern">/wvs_test/pattern</a>', text)
        self.assertIn("/stream?topic=/wvs_test/mask", text)
        self.assertNotIn("/rosout", text)  # not an image topic
        # Grouped by the publishing node's namespace: the root first, then /r1 with its camera.
        deadline = time.time() + 10.0
        while "/r1/camera/image_raw" not in text and time.time() < deadline:
            time.sleep(0.5)
            text = self.get("/")[2].decode()
        root, r1 = text.index("root namespace"), text.index("namespace /r1")
        self.assertLess(root, text.index("topic=/wvs_test/pattern"))
        self.assertLess(text.index("topic=/wvs_test/pattern"), r1)
        self.assertLess(r1, text.index("topic=/r1/camera/image_raw"))

    def test_snapshot_is_a_jpeg_of_the_source_size_or_of_width_and_height(self):
        status, headers, body = self.get("/snapshot?topic=/wvs_test/pattern")
        self.assertEqual((status, headers["Content-Type"]), (200, "image/jpeg"))
        img = decode(body)
        self.assertEqual(img.shape, (H, W, 3))
        self.assertTrue(near(img[60, 80], (0, 0, 255)) and near(img[60, 240], (0, 255, 0)))
        self.assertTrue(near(img[180, 80], (255, 0, 0)) and near(img[180, 240], (255, 255, 255)))
        status, _, body = self.get("/snapshot?topic=/wvs_test/pattern&width=160&height=90&quality=50")
        self.assertEqual(status, 200)
        self.assertEqual(decode(body).shape, (90, 160, 3))
        status, _, body = self.get("/snapshot?topic=/wvs_test/pattern&invert=true")
        self.assertTrue(near(decode(body)[60, 80], (255, 255, 255)), "invert turns it by 180 deg")

    def test_mono8_masks_stream_too(self):
        status, _, body = self.get("/snapshot?topic=/wvs_test/mask")
        self.assertEqual(status, 200)
        img = decode(body)
        self.assertEqual(img.shape, (H, W, 3))
        self.assertLess(int(img[120, 40].max()), 15)
        self.assertGreater(int(img[120, 280].min()), 240)

    def test_unknown_paths_and_types_are_404(self):
        self.assertEqual(self.get("/no/such/page")[0], 404)
        self.assertEqual(self.get("/stream?topic=/wvs_test/pattern&type=vp9")[0], 404)
        self.assertEqual(self.get("/stream_viewer?topic=/wvs_test/pattern&type=h264")[0], 404)
        status, _, body = self.get("/stream?topic=/rosout")
        self.assertEqual(status, 404)
        self.assertIn(b"rosgraph_msgs/Log, not a sensor_msgs/Image", body)
        self.assertNotIn("/rosout", self.subscribed_topics(), "no subscription for a wrong type")

    def screenshot(self, url, name, size="640,480"):
        """Headless Chromium's screenshot of url (BGR array), saved as artifacts/.../name."""
        chromium = shutil.which("chromium") or "/usr/bin/chromium"
        self.assertTrue(os.path.exists(chromium), "Debian chromium is in tools/apt-packages.txt")
        profile = tempfile.mkdtemp(prefix="wvs_chromium_")
        shot = os.path.join(artifacts_dir("web_video_server"), name)
        if os.path.exists(shot):
            os.remove(shot)
        cmd = [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
               "--no-first-run", "--disable-background-networking", "--disable-component-update",
               "--disable-sync", "--user-data-dir=" + profile, "--window-size=" + size,
               "--virtual-time-budget=4000", "--screenshot=" + shot, url]
        proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                start_new_session=True)
        try:
            proc.wait(90.0)
        except subprocess.TimeoutExpired:
            pass
        finally:
            terminate_group(proc, 2.0)  # chromium's helper processes too
            shutil.rmtree(profile, ignore_errors=True)
        self.assertTrue(os.path.exists(shot), "chromium wrote no screenshot")
        return cv2.imread(shot)

    def assert_quadrants(self, img, label):
        centres = {}
        for name, colour in (("red", (0, 0, 255)), ("green", (0, 255, 0)),
                             ("blue", (255, 0, 0)), ("white", (255, 255, 255))):
            ys, xs = np.nonzero(np.abs(img.astype(int) - colour).max(axis=2) <= 12)
            quarter_px = (W // 2) * (H // 2)
            print("screenshot %s: %s %d px (a quarter of the image is %d px)" % (label, name, len(xs), quarter_px))
            self.assertGreater(len(xs), 0.85 * quarter_px, "%s quadrant missing from the page" % name)
            self.assertLess(len(xs), 1.15 * quarter_px, name)
            centres[name] = (xs.mean(), ys.mean())
        # The layout of the picture: red left of green, blue below red, white right of blue.
        self.assertLess(centres["red"][0] + 100, centres["green"][0])
        self.assertLess(centres["red"][1] + 80, centres["blue"][1])
        self.assertLess(centres["blue"][0] + 100, centres["white"][0])

    def test_stream_viewer_shows_the_picture_in_headless_chromium(self):
        img = self.screenshot(self.base + "/stream_viewer?topic=/wvs_test/pattern", "stream_viewer.png")
        self.assert_quadrants(img, "mjpeg")

    def test_png_and_ros_compressed_streams_decode_in_headless_chromium(self):
        # A PNG stream of the raw topic, and the JPEGs of its compressed companion passed on
        # unchanged, each in the server's own viewer page (a page of another origin may not load
        # images from a loopback server in Chromium).
        for kind in ("png", "ros_compressed"):
            img = self.screenshot(self.base + "/stream_viewer?topic=/wvs_test/pattern&type=" + kind,
                                  "stream_viewer_%s.png" % kind)
            self.assert_quadrants(img, kind)

    def test_a_jpeg_viewer_of_the_source_quality_gets_the_compressed_topics_bytes(self):
        status, headers, body = self.get("/snapshot?topic=/wvs_test/pattern&quality=90")
        self.assertEqual((status, headers["Content-Type"]), (200, "image/jpeg"))
        self.assertEqual(body, self.jpeg_pub.data, "passed on unchanged, not re-encoded")
        status, _, body = self.get("/snapshot?topic=/wvs_test/pattern&quality=50")
        self.assertEqual(status, 200)
        self.assertNotEqual(body, self.jpeg_pub.data)
        self.assertEqual(decode(body).shape, (H, W, 3))

    def test_a_client_connected_before_the_topic_exists_gets_frames_within_1s(self):
        topic = "/wvs_test/late_%d" % os.getpid()
        got = {}
        sock = socket.create_connection(("127.0.0.1", self.port), timeout=20.0)

        def read_first_part():
            sock.sendall(("GET /stream?topic=%s HTTP/1.0\r\n\r\n" % topic).encode())
            buf = b""
            while b"\r\n\r\n" not in buf:
                buf += sock.recv(65536)
            got["status"] = buf.split(b"\r\n")[0]
            buf = buf.split(b"\r\n\r\n", 1)[1]
            while buf.count(b"\r\n\r\n") < 1 or b"Content-Length" not in buf:
                buf += sock.recv(65536)
            head, rest = buf.split(b"\r\n\r\n", 1)
            length = int([l for l in head.split(b"\r\n") if l.startswith(b"Content-Length")][0].split(b": ")[1])
            got["t_header"] = time.time()
            while len(rest) < length:
                rest += sock.recv(65536)
            got["jpeg"] = rest[:length]
            got["t"] = time.time()

        reader = threading.Thread(target=read_first_part, daemon=True)
        reader.start()
        time.sleep(2.0)  # the browser waits on a topic nobody publishes yet
        self.assertNotIn("t", got)
        pub = Publisher(topic, quadrant_pattern(W, H), 20.0)
        try:
            reader.join(10.0)
            self.assertIn("t", got, "no frame reached the early client")
            delay_s = got["t"] - pub.first_publish_s
            print("early client: first frame %.3f s after the first publish" % delay_s)
            self.assertLess(delay_s, 1.0)
            self.assertIn(b"200", got["status"])
            self.assertEqual(decode(got["jpeg"]).shape, (H, W, 3))
        finally:
            sock.close()
            pub.stop()
        # Nobody watches any more: after linger_s (1 s in this test) the server unsubscribes.
        master = xmlrpc.client.ServerProxy(rosgraph.get_master_uri())
        deadline = time.time() + 10.0
        while time.time() < deadline:
            _, _, state = master.getSystemState("/test")
            subscribers = dict((t, nodes) for t, nodes in state[1])
            if "/web_video_server" not in subscribers.get(topic, []):
                break
            time.sleep(0.2)
        self.assertNotIn("/web_video_server", subscribers.get(topic, []),
                         "the topic must be unsubscribed when nobody watches")


if __name__ == "__main__":
    rostest.rosrun(PKG, "test_web_video_server", TestWebVideoServer, sys.argv)
