"""web_video_server HTTP API on a real socket (127.0.0.1, free port), fed without a ROS master.

The rostest src/web_video_server/test/web_video_server.test checks the same server as a ROS node
(with a real master, publisher and headless Chromium); these tests pin the HTTP details.
"""
import socket
import threading
import time
import urllib.error
import urllib.request

import cv2
import numpy as np
import pytest
import rospy

from morbot_common.image_codec import array_to_image
from morbot_common.testing import quadrant_pattern
from web_video_server.server import ServerConfig, VideoServerApp
from web_video_server.streams import StreamHub

from test_web_video_streams import LocalTopics


@pytest.fixture
def server():
    bus = LocalTopics()
    hub = StreamHub(bus.subscribe, bus.unsubscribe, linger_s=0.5)
    types = {"/cam": "sensor_msgs/Image", "/mask": "sensor_msgs/Image", "/silent": "sensor_msgs/Image",
             "/odd<b>&name": "sensor_msgs/Image", "/rosout": "rosgraph_msgs/Log"}
    app = VideoServerApp(hub, lambda: dict(types), config=ServerConfig(snapshot_timeout_s=0.5))
    port = app.start("127.0.0.1", 0)
    app.bus, app.port, app.types = bus, port, types
    yield app
    app.stop()


def get(app, path, timeout_s=5.0):
    try:
        with urllib.request.urlopen("http://127.0.0.1:%d%s" % (app.port, path), timeout=timeout_s) as r:
            return r.status, r.headers, r.read()
    except urllib.error.HTTPError as err:
        return err.code, err.headers, err.read()


class MjpegReader:
    """A minimal MJPEG client on a raw socket; rcvbuf_bytes makes a deliberately small window."""

    def __init__(self, port, path, rcvbuf_bytes=None):
        self.sock = socket.socket()
        if rcvbuf_bytes:
            self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, rcvbuf_bytes)
        self.sock.settimeout(10.0)
        self.sock.connect(("127.0.0.1", port))
        self.sock.sendall(("GET %s HTTP/1.0\r\n\r\n" % path).encode())
        self.buf = b""
        self.chunk_bytes = 65536
        self.pause_s = 0.0
        head = self._until(b"\r\n\r\n")
        self.status_line = head.split(b"\r\n")[0].decode()
        self.headers = dict(line.decode().split(": ", 1) for line in head.split(b"\r\n")[1:] if line)

    def _fill(self):
        if self.pause_s:
            time.sleep(self.pause_s)
        data = self.sock.recv(self.chunk_bytes)
        if not data:
            raise EOFError("server closed the stream")
        self.buf += data

    def _until(self, marker):
        while marker not in self.buf:
            self._fill()
        head, self.buf = self.buf.split(marker, 1)
        return head

    def _exactly(self, n):
        while len(self.buf) < n:
            self._fill()
        data, self.buf = self.buf[:n], self.buf[n:]
        return data

    def next_part(self):
        """Returns (headers, jpeg bytes, time.time() when the part's headers had arrived)."""
        self._until(b"--boundarydonotcross\r\n")
        head = self._until(b"\r\n\r\n")
        t_head = time.time()
        headers = dict(line.decode().split(": ", 1) for line in head.split(b"\r\n") if line)
        return headers, self._exactly(int(headers["Content-Length"])), t_head

    def close(self):
        self.sock.close()


def decode(jpeg):
    return cv2.imdecode(np.frombuffer(jpeg, np.uint8), cv2.IMREAD_COLOR)


def publish_every(app, topic, frame_fn, period_s, stop):
    i = 0
    while not stop.is_set():
        app.bus.publish(topic, array_to_image(frame_fn(i), stamp=rospy.Time.from_sec(time.time())))
        i += 1
        stop.wait(period_s)


def test_index_lists_the_image_topics_with_escaped_names_and_links(server):
    status, headers, body = get(server, "/")
    text = body.decode()
    assert status == 200 and headers["Content-Type"].startswith("text/html")
    assert '<a href="/stream_viewer?topic=/cam">/cam</a>' in text
    assert '/stream?topic=/mask' in text and '/snapshot?topic=/mask' in text
    assert "<b>" not in text and "/odd&lt;b&gt;&amp;name" in text
    assert "topic=/odd%3Cb%3E%26name" in text


def test_unknown_paths_and_stream_types_are_404_and_bad_values_400(server):
    assert get(server, "/nothing_here")[0] == 404
    assert get(server, "/stream?topic=/cam&type=vp9")[0] == 404
    assert get(server, "/stream_viewer?topic=/cam&type=h264")[0] == 404
    assert get(server, "/stream?topic=/cam&quality=best")[0] == 400
    status, _, body = get(server, "/snapshot")
    assert status == 400 and b"topic" in body


def test_snapshot_is_one_jpeg_of_the_source_or_requested_size(server):
    stop = threading.Event()
    pub = threading.Thread(target=publish_every, args=(server, "/cam", lambda i: quadrant_pattern(160, 120), 0.05, stop))
    get(server, "/snapshot?topic=/nobody")  # (503 after 0.5 s; see below)
    pub.start()
    try:
        status, headers, body = get(server, "/snapshot?topic=/cam")
        assert status == 200 and headers["Content-Type"] == "image/jpeg"
        img = decode(body)
        assert img.shape == (120, 160, 3)
        assert np.abs(img[30, 40].astype(int) - (0, 0, 255)).max() < 20
        status, _, body = get(server, "/snapshot?topic=/cam&width=64&height=48&quality=30")
        assert status == 200 and decode(body).shape == (48, 64, 3)
        status, _, body = get(server, "/snapshot?topic=cam&invert")  # relative name -> /cam
        assert status == 200
        assert np.abs(decode(body)[90, 120].astype(int) - (0, 0, 255)).max() < 20
    finally:
        stop.set()
        pub.join()
    status, _, body = get(server, "/snapshot?topic=/nobody")  # the master lists no /nobody
    assert status == 404 and b"/nobody is not published" in body
    status, _, body = get(server, "/snapshot?topic=/silent")  # listed, but no frame comes
    assert status == 503 and b"/silent" in body
    assert server.bus.subscribe_calls.count("/nobody") == 0


def test_stream_is_multipart_jpeg_with_the_reference_boundary(server):
    stop = threading.Event()
    pub = threading.Thread(target=publish_every,
                           args=(server, "/cam", lambda i: np.full((48, 64, 3), (i * 10) % 250, np.uint8), 0.03, stop))
    pub.start()
    try:
        reader = MjpegReader(server.port, "/stream?topic=/cam&width=32&height=24")
        assert reader.status_line.startswith("HTTP/1.0 200")
        assert reader.headers["Content-Type"] == "multipart/x-mixed-replace;boundary=boundarydonotcross"
        parts = [reader.next_part() for _ in range(5)]
        reader.close()
    finally:
        stop.set()
        pub.join()
    for headers, jpeg, _ in parts:
        assert headers["Content-Type"] == "image/jpeg" and float(headers["X-Timestamp"]) > 0
        assert decode(jpeg).shape == (24, 32, 3)
    stamps = [float(h["X-Timestamp"]) for h, _, _ in parts]
    assert all(b > a for a, b in zip(stamps, stamps[1:])), "each part is a new frame"


def test_viewer_page_embeds_the_stream_with_the_same_options(server):
    status, headers, body = get(server, "/stream_viewer?topic=/cam&width=320&height=240&quality=70")
    text = body.decode()
    assert status == 200 and headers["Content-Type"].startswith("text/html")
    assert '<img src="/stream?topic=/cam&amp;quality=70&amp;width=320&amp;height=240"' in text


def test_a_slow_client_gets_the_newest_frame_not_a_growing_backlog(server):
    """Frames of ~100 kB at 30 Hz to a client that reads ~200 kB/s: it must skip frames, and
    each frame it gets must be recent (lag bounded), not seconds old and growing."""
    rng = np.random.default_rng(3)
    noise = [rng.integers(0, 255, (240, 320, 3), dtype=np.uint8) for _ in range(4)]
    stop = threading.Event()
    pub = threading.Thread(target=publish_every, args=(server, "/cam", lambda i: noise[i % 4], 1 / 30.0, stop))
    pub.start()
    try:
        reader = MjpegReader(server.port, "/stream?topic=/cam", rcvbuf_bytes=8192)
        reader.chunk_bytes, reader.pause_s = 8192, 0.04  # ~200 kB/s
        first_size = len(reader.next_part()[1])
        parts = [reader.next_part() for _ in range(5)]
        reader.close()
    finally:
        stop.set()
        pub.join()
    assert first_size > 60000, "frames must be large enough to make this client slow"
    lags_s = [t_head - float(h["X-Timestamp"]) for h, _, t_head in parts]
    gaps_s = [float(b[0]["X-Timestamp"]) - float(a[0]["X-Timestamp"]) for a, b in zip(parts, parts[1:])]
    # At ~1.5 frames/s the client skips most frames; what it gets was the newest one when sent.
    assert min(gaps_s) > 0.3, gaps_s
    assert max(lags_s) < 1.0, lags_s


def test_a_viewer_that_leaves_a_silent_topic_is_noticed_and_the_topic_dropped(server):
    reader = MjpegReader(server.port, "/stream?topic=/silent")
    assert reader.status_line.startswith("HTTP/1.0 200")
    deadline = time.monotonic() + 3.0
    while server.hub.client_count() != 1 and time.monotonic() < deadline:
        time.sleep(0.02)
    assert server.hub.client_count() == 1 and server.hub.subscribed_topics() == ["/silent"]
    reader.close()
    deadline = time.monotonic() + 5.0
    while server.hub.subscribed_topics() and time.monotonic() < deadline:
        time.sleep(0.05)
    # Gone within keepalive (1 s) + linger (0.5 s) + reaper period (1 s), not held forever.
    assert server.hub.client_count() == 0 and server.hub.subscribed_topics() == []


def test_vp8_is_a_live_webm_that_decodes_from_the_first_byte_of_any_viewer(server):
    import io

    import av

    stop = threading.Event()
    pub = threading.Thread(target=publish_every, args=(server, "/cam", lambda i: quadrant_pattern(160, 120), 1 / 30.0, stop))
    pub.start()
    try:
        blobs = []
        for late_s in (0.0, 0.7):  # a second viewer joins the running stream later
            time.sleep(late_s)
            s = socket.create_connection(("127.0.0.1", server.port), timeout=5)
            s.sendall(b"GET /stream?topic=/cam&type=vp8&bitrate=300000 HTTP/1.0\r\n\r\n")
            data, t_end = b"", time.monotonic() + 1.5
            while time.monotonic() < t_end:
                data += s.recv(65536)
            s.close()
            blobs.append(data)
    finally:
        stop.set()
        pub.join()
    for data in blobs:
        head, body = data.split(b"\r\n\r\n", 1)
        assert b"Content-Type: video/webm" in head
        frames = list(av.open(io.BytesIO(body), format="webm").decode(video=0))
        img = frames[-1].to_ndarray(format="bgr24")
        print("vp8: %d frames decoded, %d bytes in 1.5 s" % (len(frames), len(body)))
        assert len(frames) >= 20 and img.shape == (120, 160, 3)
        for (y, x), colour in (((30, 40), (0, 0, 255)), ((30, 120), (0, 255, 0)),
                               ((90, 40), (255, 0, 0)), ((90, 120), (255, 255, 255))):
            assert np.abs(img[y, x].astype(int) - colour).max() < 30
    assert server.hub.encodes > 0
