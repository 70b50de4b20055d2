"""The HTTP side of web_video_server (standard library only, no ROS).

API of the RobotWebTools server:
    /                         HTML index of the image topics (links to viewer, stream, snapshot)
    /stream?topic=T           MJPEG: multipart/x-mixed-replace;boundary=boundarydonotcross
    /snapshot?topic=T         one image/jpeg
    /stream_viewer?topic=T    an HTML page showing /stream
    query: type (mjpeg only; others 404), quality (1..100, 95), width, height (px, -1 = source),
    invert (rotate 180 deg). Unknown path or type: 404; an unusable value: 400.

Each stream client has its own thread (ThreadingHTTPServer). Before sending a frame it waits
until the kernel has sent the previous one (SIOCOUTQ, Linux), then takes the newest JPEG: a slow
client skips frames and holds at most one frame in flight, so latency and memory stay bounded.
"""
import errno
import fcntl
import html
import select
import socket
import struct
import threading
import time
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from urllib.parse import parse_qs, quote, urlsplit, urlencode

from . import routes
from .streams import STREAM_TYPES, BadRequest, StreamOptions

BOUNDARY = "boundarydonotcross"
SIOCOUTQ = 0x5411  # linux/sockios.h: bytes not yet sent (TIOCOUTQ)


def unsent_bytes(sock):
    """Bytes the kernel still holds for this socket, or None where the ioctl is unavailable."""
    try:
        raw = fcntl.ioctl(sock.fileno(), SIOCOUTQ, b"\0\0\0\0")
    except (OSError, ValueError):
        return None
    return struct.unpack("i", raw)[0]


def client_closed(sock):
    """True when the peer has closed the connection (readable with no data); never blocks."""
    try:
        readable, _, _ = select.select([sock], [], [], 0)
        if not readable:
            return False
        return sock.recv(1, socket.MSG_PEEK | socket.MSG_DONTWAIT) == b""
    except (BlockingIOError, InterruptedError):
        return False
    except OSError:
        return True


class NotAnImage(Exception):
    """The topic exists with a type we cannot stream (text names the type)."""


class ServerConfig:
    """Tunables of the HTTP side; times in seconds, sizes in bytes."""

    def __init__(self, snapshot_timeout_s=5.0, send_timeout_s=15.0, max_unsent_bytes=32768,
                 drain_poll_s=0.005, keepalive_s=1.0, title="web_video_server"):
        self.snapshot_timeout_s = snapshot_timeout_s
        self.send_timeout_s = send_timeout_s
        self.max_unsent_bytes = max_unsent_bytes
        self.drain_poll_s = drain_poll_s
        self.keepalive_s = keepalive_s
        self.title = title


def _page(title, body):
    return ("<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>%s</title>"
            "<style>body{font-family:sans-serif;margin:0;background:#222;color:#eee}"
            "h1{font-size:1.1em;margin:6px 8px}a{color:#9cf}li{margin:4px 0}"
            "img{display:block;max-width:100%%}</style></head>"
            "<body>%s</body></html>\n" % (html.escape(title), body)).encode("utf-8")


class VideoRequestHandler(BaseHTTPRequestHandler):
    server_version = "web_video_server"
    protocol_version = "HTTP/1.0"

    # -- plumbing -----------------------------------------------------------------------------
    def log_message(self, fmt, *args):  # the default prints every request to stderr
        self.server.app.log("debug", "%s %s" % (self.address_string(), fmt % args))

    def _send_body(self, status, content_type, body, extra_headers=()):
        self.send_response(status)
        self.send_header("Content-Type", content_type)
        self.send_header("Content-Length", str(len(body)))
        self.send_header("Cache-Control", "no-cache, no-store, must-revalidate, max-age=0")
        self.send_header("Access-Control-Allow-Origin", "*")
        self.send_header("Connection", "close")
        for name, value in extra_headers:
            self.send_header(name, value)
        self.end_headers()
        if self.command != "HEAD":
            self.wfile.write(body)

    def _error(self, status, text):
        self._send_body(status, "text/plain; charset=utf-8", (text + "\n").encode("utf-8"))

    def do_HEAD(self):
        self.do_GET()

    def _extra_route(self, method):
        """Pages registered through web_video_server.routes (e.g. /tune); True when served."""
        url = urlsplit(self.path)
        entry = routes.find(url.path)
        if entry is None:
            return False
        length = int(self.headers.get("Content-Length") or 0)
        if length > 65536:
            self._error(413, "request body too large")
            return True
        body = self.rfile.read(length) if length > 0 else b""
        request = routes.Request(method, url.path, parse_qs(url.query, keep_blank_values=True),
                                 dict((k.lower(), v) for k, v in self.headers.items()), body,
                                 self.client_address)
        response = entry[0](request)
        self._send_body(response.status, response.content_type, response.body, response.headers)
        return True

    def do_POST(self):
        if not self._extra_route("POST"):
            self._error(404, "not found: %s" % urlsplit(self.path).path)

    def do_GET(self):
        if self._extra_route("GET"):
            return
        url = urlsplit(self.path)
        query = parse_qs(url.query, keep_blank_values=True)
        route = {"/": self._index, "/stream": self._stream, "/snapshot": self._snapshot,
                 "/stream_viewer": self._viewer}.get(url.path.rstrip("/") or "/")
        if route is None:
            self._error(404, "not found: %s (try / for the list of image topics)" % url.path)
            return
        try:
            route(query)
        except NotAnImage as exc:
            self._error(404, str(exc))
        except BadRequest as exc:
            self._error(400, str(exc))
        except (BrokenPipeError, ConnectionResetError, socket.timeout):
            pass  # the client went away or stopped reading: nothing to tell it

    # -- routes ------------------------------------------------------------------------------
    def _topic_and_options(self, query, check_type=True):
        topic = (query.get("topic") or [""])[0].strip()
        if not topic:
            raise BadRequest("missing parameter topic, e.g. ?topic=/camera/image_raw")
        if check_type:
            kind = (query.get("type") or ["mjpeg"])[0].strip().lower() or "mjpeg"
            if kind not in STREAM_TYPES:
                return topic, None
        topic = self.server.app.resolve(topic)
        wrong = self.server.app.wrong_type(topic)
        if wrong:
            raise NotAnImage(wrong)
        return topic, StreamOptions.from_query(query)

    def _index(self, query):
        app = self.server.app
        topics = app.list_image_topics()
        items = []
        for topic in topics:
            q = quote(topic, safe="/")
            t = html.escape(topic)
            items.append('<li><a href="/stream_viewer?topic=%s">%s</a> '
                         '(<a href="/stream?topic=%s">stream</a>, '
                         '<a href="/snapshot?topic=%s">snapshot</a>)</li>' % (q, t, q, q))
        body = "<h1>Available ROS image topics</h1>"
        body += "<ul>%s</ul>" % "".join(items) if items else "<p>No image topic is published yet.</p>"
        self._send_body(200, "text/html; charset=utf-8", _page(app.config.title, body))

    def _viewer(self, query):
        topic, options = self._topic_and_options(query)
        if options is None:
            self._error(404, "unsupported stream type (only mjpeg)")
            return
        params = {"topic": topic}
        for name in ("type", "quality", "width", "height", "invert"):
            if name in query:
                params[name] = query[name][0]
        src = "/stream?" + urlencode(params, quote_via=quote, safe="/")
        body = '<h1>%s</h1><img src="%s" alt="%s">' % (
            html.escape(topic), html.escape(src), html.escape(topic))
        self._send_body(200, "text/html; charset=utf-8", _page(topic, body))

    def _snapshot(self, query):
        topic, options = self._topic_and_options(query, check_type=False)
        app = self.server.app
        stream = app.hub.acquire(topic, options)
        try:
            jpeg, _, stamp_s = stream.wait_newer(0, app.config.snapshot_timeout_s)
        finally:
            app.hub.release(stream)
        if jpeg is None:
            self._error(503, "no image received on %s within %.1f s"
                        % (topic, app.config.snapshot_timeout_s))
            return
        self._send_body(200, "image/jpeg", jpeg, [("X-Timestamp", "%.6f" % stamp_s)])

    def _stream(self, query):
        topic, options = self._topic_and_options(query)
        if options is None:
            self._error(404, "unsupported stream type (only mjpeg)")
            return
        app = self.server.app
        cfg = app.config
        stream = app.hub.acquire(topic, options)
        try:
            self.send_response(200)
            self.send_header("Content-Type", "multipart/x-mixed-replace;boundary=" + BOUNDARY)
            self.send_header("Cache-Control", "no-cache, no-store, must-revalidate, "
                                              "pre-check=0, post-check=0, max-age=0")
            self.send_header("Pragma", "no-cache")
            self.send_header("Access-Control-Allow-Origin", "*")
            self.send_header("Connection", "close")
            self.end_headers()
            if self.command == "HEAD":
                return
            sock = self.connection
            sock.settimeout(cfg.send_timeout_s)
            self.wfile.write(("--%s\r\n" % BOUNDARY).encode("ascii"))
            last_seq = 0
            while not app.stopping.is_set():
                jpeg, seq, stamp_s = stream.wait_newer(last_seq, cfg.keepalive_s)
                if jpeg is None:
                    # No new frame (topic silent or not there yet): keep waiting, unless the
                    # browser went away meanwhile (it would hold the subscription forever).
                    if client_closed(sock):
                        return
                    continue
                if not self._wait_drained(sock, cfg):
                    return
                # While we waited for the network, newer frames may have arrived: send the newest.
                jpeg, seq, stamp_s = stream.wait_newer(last_seq, 0.0)
                header = ("Content-Type: image/jpeg\r\nContent-Length: %d\r\n"
                          "X-Timestamp: %.6f\r\n\r\n" % (len(jpeg), stamp_s)).encode("ascii")
                # The trailing boundary tells the browser at once that the frame is complete.
                self.wfile.write(header + jpeg + ("\r\n--%s\r\n" % BOUNDARY).encode("ascii"))
                last_seq = seq
                app.frames_sent += 1
        finally:
            app.hub.release(stream)

    def _wait_drained(self, sock, cfg):
        """Waits until at most max_unsent_bytes are queued in the kernel; False on timeout."""
        deadline = time.monotonic() + cfg.send_timeout_s
        while True:
            queued = unsent_bytes(sock)
            if queued is None or queued <= cfg.max_unsent_bytes:
                return True
            if time.monotonic() > deadline or self.server.app.stopping.is_set():
                self.server.app.log("info", "dropping a client that stopped reading (%s)"
                                    % self.address_string())
                return False
            time.sleep(cfg.drain_poll_s)


class VideoHttpServer(ThreadingHTTPServer):
    daemon_threads = True
    allow_reuse_address = True
    request_queue_size = 64

    def __init__(self, address, port, app):
        self.app = app
        if ":" in address:
            self.address_family = socket.AF_INET6
        super().__init__((address, port), VideoRequestHandler)


class VideoServerApp:
    """Everything the handlers need: the hub, topic listing/resolution, config, logging.

    list_image_topics() -> sorted list of image topic names; resolve(name) -> full topic name;
    wrong_type(name) -> None, or a text when the topic is published with a type that is not an
    image (a topic nobody publishes yet is fine: it may come).
    """

    def __init__(self, hub, list_image_topics, resolve=None, config=None, log=None,
                 wrong_type=None):
        self.hub = hub
        self.list_image_topics = list_image_topics
        self.wrong_type = wrong_type or (lambda name: None)
        self.resolve = resolve or (lambda name: name if name.startswith("/") else "/" + name)
        self.config = config or ServerConfig()
        self.log = log or (lambda level, text: None)
        self.stopping = threading.Event()
        self.frames_sent = 0
        self.httpd = None
        self._thread = None
        self._reaper = None

    def start(self, address, port):
        """Binds and serves in a background thread; returns the bound port. Raises OSError."""
        self.httpd = VideoHttpServer(address, port, self)
        self._thread = threading.Thread(target=self.httpd.serve_forever, kwargs={"poll_interval": 0.5},
                                        name="http", daemon=True)
        self._thread.start()
        self._reaper = threading.Thread(target=self._reap_loop, name="reaper", daemon=True)
        self._reaper.start()
        return self.httpd.server_address[1]

    def _reap_loop(self):
        while not self.stopping.wait(1.0):
            self.hub.reap()

    def stop(self):
        self.stopping.set()
        self.hub.close()
        if self.httpd is not None:
            self.httpd.shutdown()
            self.httpd.server_close()


def bind_error_text(exc, address, port):
    if getattr(exc, "errno", None) == errno.EADDRINUSE:
        return "port %d on %s is already in use (another web_video_server?)" % (port, address)
    return "cannot listen on %s:%d: %s" % (address, port, exc)
