"""The HTTP side of web_video_server (standard library only, no ROS).

API of the RobotWebTools server:
    /                         HTML index of the image topics, grouped by robot namespace
    /stream?topic=T           multipart/x-mixed-replace;boundary=boundarydonotcross
    /snapshot?topic=T         one image (the newest frame)
    /stream_viewer?topic=T    an HTML page showing /stream
    query: type (mjpeg, png, ros_compressed), quality (1..100), width, height (px, -1 =
    source), invert (rotate 180 deg). Unknown path or type: 404; an unusable value: 400.
Other pages plug in through web_video_server.routes (GET and POST).

One event loop thread (selectors/epoll) owns every socket that is reading its request or
receiving a stream: an idle or slow connection costs a file descriptor and a few bytes, never a
thread. Requests whose header and body are complete go to a small pool of worker threads
(pages, snapshots, route handlers, subscribing). Stream frames are written from the loop,
non-blocking: before a client gets a new frame the kernel must have sent all but
max_unsent_bytes of the previous one (SIOCOUTQ, Linux), so a slow client skips frames and holds
at most one frame in flight. A viewer that closes or resets its connection is noticed at once
(its socket becomes readable with EOF or an error), whatever is still queued.

Limits (ServerConfig): header_timeout_s for the request line, headers and body; max_body_bytes
for a POST body; max_connections open sockets (the oldest one still reading its request is
closed to make room for a new one); max_clients streams; accept() backs off on EMFILE.
"""
import collections
import errno
import fcntl
import hmac
import html
import os
import re
import secrets
import selectors
import socket
import struct
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from urllib.parse import parse_qs, quote, urlencode, urlsplit

from . import routes, webm
from .streams import BadRequest, Busy, NotAnImage, StreamOptions, choose_source

BOUNDARY = "boundarydonotcross"
SIOCOUTQ = 0x5411  # linux/sockios.h: bytes not yet sent (TIOCOUTQ)
TOKEN_HEADER = "x-access-token"
TOKEN_COOKIE = "wvs_token"
_LEGAL_NAME = re.compile(r"^[A-Za-z~/][A-Za-z0-9_/]*$")
_REASONS = {200: "OK", 400: "Bad Request", 403: "Forbidden", 404: "Not Found",
            405: "Method Not Allowed", 408: "Request Timeout", 411: "Length Required",
            413: "Payload Too Large", 431: "Request Header Fields Too Large",
            500: "Internal Server Error", 501: "Not Implemented", 503: "Service Unavailable"}


def unsent_bytes(sock):
    """Bytes the kernel still holds for this socket, or None where the ioctl is unavailable."""
    try:
        raw = fcntl.ioctl(sock.fileno(), SIOCOUTQ, b"\0\0\0\0")
    except (OSError, ValueError):
        return None
    return struct.unpack("i", raw)[0]


def is_loopback(address):
    return address in ("localhost", "::1") or address.startswith("127.")


def legal_topic_name(name):
    return bool(_LEGAL_NAME.match(name)) and "//" not in name


def group_by_namespace(topic_types, publishers=None):
    """[(namespace, [(topic, type), ...]), ...]: root ("/") first, then each namespace sorted.

    A topic belongs to the namespace of the node that publishes it (`/r1/sim_bot` publishes in
    `/r1`), as long as the topic's name lies inside that namespace; otherwise, and when nobody
    is known to publish it, to the root."""
    publishers = publishers or {}
    groups = {}
    for topic in sorted(topic_types):
        namespace = "/"
        for node in publishers.get(topic, ()):
            ns = node.rsplit("/", 1)[0] or "/"
            if ns != "/" and topic.startswith(ns + "/"):
                namespace = ns
                break
        groups.setdefault(namespace, []).append((topic, topic_types[topic]))
    return sorted(groups.items(), key=lambda item: (item[0] != "/", item[0]))


class ServerConfig:
    """Tunables of the HTTP side; times in seconds, sizes in bytes."""

    def __init__(self, snapshot_timeout_s=5.0, send_timeout_s=15.0, max_unsent_bytes=32768,
                 header_timeout_s=10.0, max_body_bytes=65536, max_header_bytes=16384,
                 max_connections=1024, max_clients=64, workers=8, topic_poll_s=0.25,
                 title="web_video_server", access_token=None, token_hint="", require_token=None):
        self.snapshot_timeout_s = snapshot_timeout_s
        self.send_timeout_s = send_timeout_s
        self.max_unsent_bytes = max_unsent_bytes
        self.header_timeout_s = header_timeout_s
        self.max_body_bytes = max_body_bytes
        self.max_header_bytes = max_header_bytes
        self.max_connections = max_connections
        self.max_clients = max_clients
        self.workers = workers
        self.topic_poll_s = topic_poll_s
        self.title = title
        self.access_token = access_token  # needed for POSTs of changes_state routes off loopback
        self.token_hint = token_hint  # where an operator finds the token (for the node's log)
        # None: a token is needed when bound to an address other than loopback; True/False force it.
        self.require_token = require_token


def _page(title, body):
    return ("<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>%s</title>"
            "<style>body{font-family:sans-serif;margin:0;background:#222;color:#eee}"
            "h1{font-size:1.1em;margin:6px 8px}h2{font-size:1em;margin:10px 8px 2px}"
            "a{color:#9cf}li{margin:4px 0}img{display:block;max-width:100%%}</style></head>"
            "<body>%s</body></html>\n" % (html.escape(title), body)).encode("utf-8")


class HttpError(Exception):
    def __init__(self, status, text):
        super().__init__(text)
        self.status = status


class Request:
    """A parsed request: method, path, query (parse_qs), headers (lower-case), body."""

    def __init__(self, method, target, version, headers, body=b""):
        self.method = method
        self.target = target
        self.version = version
        url = urlsplit(target)
        self.path = url.path or "/"
        self.query = parse_qs(url.query, keep_blank_values=True)
        self.headers = headers
        self.body = body

    def cookie(self, name):
        for part in self.headers.get("cookie", "").split(";"):
            key, _, value = part.strip().partition("=")
            if key == name:
                return value
        return None


def parse_head(raw):
    """b"GET /x HTTP/1.1\\r\\nHost: a\\r\\n..." (without the blank line) -> (method, target,
    version, headers dict with lower-case names). Raises HttpError(400)."""
    try:
        text = raw.decode("iso-8859-1")
        lines = text.split("\r\n")
        method, target, version = lines[0].split(" ")
    except (ValueError, UnicodeDecodeError):
        raise HttpError(400, "malformed request line")
    if not version.startswith("HTTP/") or not target.startswith("/"):
        raise HttpError(400, "malformed request line")
    headers = {}
    for line in lines[1:]:
        if not line:
            continue
        name, sep, value = line.partition(":")
        if not sep:
            raise HttpError(400, "malformed header line")
        headers[name.strip().lower()] = value.strip()
    return method.upper(), target, version, headers


class Connection:
    """One accepted socket and where it is in its life: reading the request, with a worker,
    waiting for its topic, or streaming."""

    __slots__ = ("sock", "addr", "buf", "deadline", "state", "request", "stream", "out",
                 "last_seq", "last_progress", "queued", "options", "topic", "want_write",
                 "closed", "accepted", "listener", "video_t0", "decodable")

    def __init__(self, sock, addr, deadline):
        self.sock, self.addr, self.deadline = sock, addr, deadline
        self.buf = bytearray()
        self.state = "head"
        self.request = None
        self.stream = None
        self.out = None  # memoryview of bytes still to send from user space
        self.last_seq = 0
        self.last_progress = time.monotonic()
        self.queued = 0  # the kernel's unsent count at the last check
        self.options = None
        self.topic = None
        self.want_write = False
        self.closed = False
        self.accepted = time.monotonic()
        self.listener = None
        self.video_t0 = None  # vp8: stamp of the viewer's first frame (its WebM header is sent)
        self.decodable = False  # vp8: the viewer has had every frame since its last keyframe


class VideoServerApp:
    """The server: event loop, worker pool, routes. Everything the handlers need comes in here.

    hub: a streams.StreamHub. topic_types() -> dict name -> type of the topics the master lists
    (the caller caches it; it is called from worker threads). resolve(name) -> full topic name.
    publishers() -> dict topic -> [publishing node names] (for the index's namespace groups).
    """

    def __init__(self, hub, topic_types, resolve=None, config=None, log=None, publishers=None):
        self.hub = hub
        self.topic_types = topic_types
        self.publishers = publishers or (lambda: {})
        self.resolve = resolve or (lambda name: name if name.startswith("/") else "/" + name)
        self.config = config or ServerConfig()
        self.log = log or (lambda level, text: None)
        self.stopping = threading.Event()
        self.token_required = False
        self.frames_sent = 0
        self.header_timeouts = 0
        self.evicted = 0
        self.accept_errors = 0
        self.drops = 0
        self._sel = None
        self._listen = None
        self._thread = None
        self._reaper = None
        self._pool = None
        self._conns = {}  # fd -> Connection (every open socket of the loop)
        self._reading = collections.OrderedDict()  # fd -> Connection still reading its request
        self._streams = {}  # fd -> Connection streaming
        self._waiting = {}  # fd -> Connection waiting for its topic to be listed
        self._draining = set()  # stream connections waiting for the kernel to send
        self._calls = collections.deque()  # callables to run on the loop thread
        self._ready = set()  # stream connections with a new frame
        self._ready_lock = threading.Lock()
        self._wake_r = self._wake_w = None
        self._wake_pending = False
        self._accept_paused_until = 0.0
        self._accept_backoff_s = 0.05
        self._poll_busy = False
        self._next_poll = 0.0
        self._next_scan = 0.0
        # Snapshots may wait seconds for a frame: at most half the workers do, so pages, streams
        # and route handlers always find a free one.
        self._snapshot_slots = threading.BoundedSemaphore(max(1, self.config.workers // 2))

    # -- life cycle ------------------------------------------------------------------------------
    def start(self, address, port):
        """Binds and serves in a background thread; returns the bound port. Raises OSError."""
        family = socket.AF_INET6 if ":" in address else socket.AF_INET
        sock = socket.socket(family, socket.SOCK_STREAM)
        try:
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            sock.bind((address, port))
            sock.listen(256)
        except OSError:
            sock.close()
            raise
        sock.setblocking(False)
        self._listen = sock
        self.token_required = (not is_loopback(address) if self.config.require_token is None
                               else bool(self.config.require_token))
        self._sel = selectors.DefaultSelector()
        self._wake_r, self._wake_w = socket.socketpair()
        self._wake_r.setblocking(False)
        self._wake_w.setblocking(False)
        self._sel.register(self._wake_r, selectors.EVENT_READ, "wake")
        self._sel.register(sock, selectors.EVENT_READ, "listen")
        self._pool = ThreadPoolExecutor(max_workers=self.config.workers, thread_name_prefix="http")
        # Start every worker now, so the thread count stays the same whatever the load.
        barrier = threading.Barrier(self.config.workers + 1)
        for _ in range(self.config.workers):
            self._pool.submit(_wait_barrier, barrier)
        _wait_barrier(barrier)
        self._thread = threading.Thread(target=self._loop, name="http-loop", daemon=True)
        self._thread.start()
        self._reaper = threading.Thread(target=self._reap_loop, name="reaper", daemon=True)
        self._reaper.start()
        return sock.getsockname()[1]

    def _reap_loop(self):
        while not self.stopping.wait(1.0):
            try:
                self.hub.reap()
            except Exception as exc:  # an unsubscribe that failed must not end the reaper
                self.log("warn", "cannot unsubscribe: %s" % exc)

    def stop(self):
        self.stopping.set()
        self._wake()
        if self._thread is not None:
            self._thread.join(3.0)
        self.hub.close()
        if self._pool is not None:
            self._pool.shutdown(wait=False)

    def thread_safe(self, fn):
        """Runs fn() on the loop thread soon."""
        self._calls.append(fn)
        self._wake()

    def _wake(self):
        with self._ready_lock:
            if self._wake_pending or self._wake_w is None:
                return
            self._wake_pending = True
        try:
            self._wake_w.send(b"x")
        except OSError:
            pass

    def counts(self):
        """Open connections by state (for tests and logs)."""
        return {"open": len(self._conns), "reading": len(self._reading),
                "streaming": len(self._streams), "waiting": len(self._waiting)}

    # -- the event loop --------------------------------------------------------------------------
    def _loop(self):
        while not self.stopping.is_set():
            now = time.monotonic()
            timeout = 0.25
            if self._draining:
                timeout = 0.005
            if self._accept_paused_until:
                timeout = min(timeout, max(0.0, self._accept_paused_until - now))
            try:
                events = self._sel.select(timeout)
            except OSError as exc:  # should not happen; do not spin on it
                self.log("error", "select failed: %s" % exc)
                time.sleep(0.1)
                continue
            for key, mask in events:
                tag = key.data
                if tag == "listen":
                    self._accept()
                elif tag == "wake":
                    self._drain_wake()
                else:
                    conn = tag
                    if conn.closed:
                        continue
                    try:
                        if mask & selectors.EVENT_READ:
                            self._on_readable(conn)
                        if not conn.closed and mask & selectors.EVENT_WRITE:
                            self._pump(conn)
                    except Exception as exc:  # one broken connection must not stop the loop
                        self.log("warn", "connection from %s failed: %r" % (conn.addr[0], exc))
                        self._close(conn)
            while self._calls:
                try:
                    self._calls.popleft()()
                except Exception as exc:
                    self.log("warn", "server task failed: %r" % exc)
            with self._ready_lock:
                ready, self._ready = self._ready, set()
            for conn in ready | set(self._draining):
                if not conn.closed:
                    try:
                        self._pump(conn)
                    except Exception as exc:
                        self.log("warn", "stream to %s failed: %r" % (conn.addr[0], exc))
                        self._close(conn)
            self._housekeeping(time.monotonic())
        for conn in list(self._conns.values()):
            self._close(conn)
        for sock in (self._listen, self._wake_r, self._wake_w):
            try:
                sock.close()
            except OSError:
                pass
        self._sel.close()

    def _drain_wake(self):
        # Read first, then allow the next wake-up byte: the other order could swallow a byte
        # written in between and leave _wake_pending set for good (the loop would then only run
        # on its timeouts). What a wake-up announces is handled later in this same iteration.
        try:
            while self._wake_r.recv(4096):
                pass
        except (BlockingIOError, InterruptedError):
            pass
        with self._ready_lock:
            self._wake_pending = False

    def _accept(self):
        for _ in range(64):
            try:
                sock, addr = self._listen.accept()
            except (BlockingIOError, InterruptedError):
                return
            except OSError as exc:
                if exc.errno in (errno.EMFILE, errno.ENFILE, errno.ENOBUFS, errno.ENOMEM):
                    # Out of descriptors: stop accepting for a while (the kernel keeps the
                    # backlog) instead of spinning on a listening socket that stays readable.
                    self.accept_errors += 1
                    self.log("warn", "cannot accept connections (%s); pausing %.2f s (%d open)"
                             % (os.strerror(exc.errno), self._accept_backoff_s, len(self._conns)))
                    self._sel.unregister(self._listen)
                    self._accept_paused_until = time.monotonic() + self._accept_backoff_s
                    self._accept_backoff_s = min(2.0, self._accept_backoff_s * 2.0)
                    return
                if exc.errno in (errno.ECONNABORTED, errno.EPROTO, errno.EPERM):
                    continue
                raise
            self._accept_backoff_s = 0.05
            if len(self._conns) >= self.config.max_connections:
                try:
                    self._evict_one(sock)
                except _TurnedAway:
                    sock.close()
                    continue
            sock.setblocking(False)
            try:
                sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
            except OSError:
                pass
            conn = Connection(sock, addr, time.monotonic() + self.config.header_timeout_s)
            self._conns[sock.fileno()] = conn
            self._reading[sock.fileno()] = conn
            self._sel.register(sock, selectors.EVENT_READ, conn)

    def _evict_one(self, new_sock):
        """At max_connections: close the oldest connection still reading its request; if every
        connection is past that (streams), the new one is turned away."""
        if self._reading:
            _, oldest = next(iter(self._reading.items()))
            self.evicted += 1
            self._close(oldest)
            return
        try:
            new_sock.send(b"HTTP/1.0 503 Service Unavailable\r\nConnection: close\r\n\r\n")
        except OSError:
            pass
        raise _TurnedAway()

    def _housekeeping(self, now):
        if self._accept_paused_until and now >= self._accept_paused_until:
            self._accept_paused_until = 0.0
            self._sel.register(self._listen, selectors.EVENT_READ, "listen")
        if now >= self._next_scan:
            self._next_scan = now + 0.1
            for conn in list(self._reading.values()):
                if now > conn.deadline:
                    self.header_timeouts += 1
                    self.log("debug", "dropping %s: no complete request within %.0f s"
                             % (conn.addr[0], self.config.header_timeout_s))
                    self._close(conn)
            for conn in list(self._streams.values()):
                if (conn.out is not None or conn.queued > self.config.max_unsent_bytes) and \
                        now - conn.last_progress > self.config.send_timeout_s:
                    self.log("info", "dropping a viewer that stopped reading (%s)" % conn.addr[0])
                    self._close(conn)
        if self._waiting and not self._poll_busy and now >= self._next_poll:
            self._poll_busy = True
            self._next_poll = now + self.config.topic_poll_s
            self._pool.submit(self._poll_waiting, list(self._waiting.values()))

    def _close(self, conn):
        if conn.closed:
            return
        conn.closed = True
        fd = conn.sock.fileno()
        for table in (self._conns, self._reading, self._streams, self._waiting):
            table.pop(fd, None)
        self._draining.discard(conn)
        try:
            self._sel.unregister(conn.sock)
        except (KeyError, ValueError):
            pass
        try:
            conn.sock.close()
        except OSError:
            pass
        stream = conn.stream
        if stream is not None:
            conn.stream = None
            stream.remove_listener(conn.listener)
            self.drops += 1
            # Unsubscribing talks to the master: never on the loop thread.
            self._pool.submit(self._release, stream)

    def _release(self, stream):
        try:
            self.hub.release(stream)
        except Exception as exc:
            self.log("warn", "cannot unsubscribe %s: %s" % (stream.topic, exc))

    # -- reading requests ------------------------------------------------------------------------
    def _on_readable(self, conn):
        try:
            data = conn.sock.recv(65536)
        except (BlockingIOError, InterruptedError):
            return
        except OSError:  # reset: the client is gone
            self._close(conn)
            return
        if not data:
            self._close(conn)  # EOF: a viewer that left, or a client that gave up
            return
        if conn.state != "head":
            return  # a stream client has nothing to say; what it sends is ignored
        conn.buf += data
        end = conn.buf.find(b"\r\n\r\n")
        if end < 0:
            if len(conn.buf) > self.config.max_header_bytes:
                self._reply_now(conn, 431, "request headers larger than %d bytes"
                                % self.config.max_header_bytes)
            return
        if conn.request is None:
            if end > self.config.max_header_bytes:
                self._reply_now(conn, 431, "request headers larger than %d bytes"
                                % self.config.max_header_bytes)
                return
            try:
                method, target, version, headers = parse_head(bytes(conn.buf[:end]))
            except HttpError as exc:
                self._reply_now(conn, exc.status, str(exc))
                return
            length = 0
            if method == "POST":
                try:
                    length = int(headers.get("content-length", ""))
                except ValueError:
                    self._reply_now(conn, 411, "a POST needs a Content-Length")
                    return
                if length < 0 or length > self.config.max_body_bytes:
                    self._reply_now(conn, 413, "a request body may have at most %d bytes"
                                    % self.config.max_body_bytes)
                    return
            conn.request = (Request(method, target, version, headers), end + 4, length)
        request, start, length = conn.request
        if len(conn.buf) - start < length:
            return  # the body is still coming (within the same header_timeout_s)
        request.body = bytes(conn.buf[start:start + length])
        conn.request = request
        conn.buf = bytearray()
        conn.state = "worker"
        self._reading.pop(conn.sock.fileno(), None)
        self._sel.unregister(conn.sock)
        self._pool.submit(self._handle, conn)

    def _reply_now(self, conn, status, text):
        """A short error reply from the loop (non-blocking, best effort), then close."""
        try:
            conn.sock.send(_response_bytes(status, "text/plain; charset=utf-8",
                                           (text + "\n").encode("utf-8")))
        except OSError:
            pass
        self._close(conn)

    # -- worker side: answering ------------------------------------------------------------------
    def _handle(self, conn):
        request = conn.request
        keep = False
        try:
            conn.sock.setblocking(True)
            conn.sock.settimeout(self.config.send_timeout_s)
            keep = self._dispatch(conn, request)
        except (HttpError, NotAnImage, BadRequest, Busy) as exc:
            status = getattr(exc, "status", None) or {NotAnImage: 404, BadRequest: 400,
                                                      Busy: 503}[type(exc)]
            try:
                self._send(conn, status, "text/plain; charset=utf-8", (str(exc) + "\n").encode("utf-8"))
            except OSError:
                pass
        except (OSError, socket.timeout):
            pass  # the client went away or stopped reading: nothing to tell it
        except Exception as exc:
            self.log("error", "request %s %s failed: %r" % (request.method, request.path, exc))
            try:
                self._send(conn, 500, "text/plain; charset=utf-8", b"internal error\n")
            except OSError:
                pass
        finally:
            if not keep:
                self.thread_safe(lambda: self._close_socket_only(conn))

    def _close_socket_only(self, conn):
        fd = conn.sock.fileno()
        self._conns.pop(fd, None)
        conn.closed = True
        try:
            conn.sock.close()
        except OSError:
            pass

    def _send(self, conn, status, content_type, body, extra_headers=()):
        data = _response_bytes(status, content_type, body, extra_headers,
                               head_only=conn.request.method == "HEAD")
        conn.sock.sendall(data)

    def _dispatch(self, conn, request):
        """Answers request; True when the connection was handed on (stream) and stays open."""
        path = request.path.rstrip("/") or "/"
        entry = routes.find(request.path) if path not in ("/", "/stream", "/snapshot",
                                                          "/stream_viewer") else None
        if entry is not None:
            self._custom_route(conn, request, entry)
            return False
        if request.method not in ("GET", "HEAD"):
            raise HttpError(405 if request.method == "POST" else 501,
                            "%s is not served at %s" % (request.method, path))
        if path == "/":
            self._index(conn)
        elif path == "/stream_viewer":
            self._viewer(conn, request)
        elif path == "/snapshot":
            self._snapshot(conn, request)
        elif path == "/stream":
            return self._stream(conn, request)
        else:
            raise HttpError(404, "not found: %s (try / for the list of image topics)" % path)
        return False

    def _token_ok(self, request):
        token = self.config.access_token
        if not token:
            return False
        offered = [request.headers.get(TOKEN_HEADER), request.cookie(TOKEN_COOKIE)]
        offered += request.query.get("token", [])
        if request.headers.get("content-type", "").startswith("application/x-www-form-urlencoded"):
            form = parse_qs(request.body.decode("utf-8", "replace"), keep_blank_values=True)
            offered += form.get("token", [])
        return any(o is not None and hmac.compare_digest(o.encode(), token.encode()) for o in offered)

    def _custom_route(self, conn, request, entry):
        handler, changes_state = entry
        if request.method not in ("GET", "HEAD", "POST"):
            raise HttpError(501, "%s is not served" % request.method)
        token_ok = self._token_ok(request)
        if request.method == "POST" and changes_state and self.token_required and not token_ok:
            # (Where the token file lies is said in the robot's log, not to remote clients.)
            raise HttpError(403, "this page changes the robot: a POST needs the access token "
                                 "(header X-Access-Token, form field token, or open the page once "
                                 "with ?token=...); the robot's web_video_server log says where "
                                 "to find it")
        response = handler(routes.Request("GET" if request.method == "HEAD" else request.method,
                                          request.path, request.query, request.headers,
                                          request.body if request.method == "POST" else b"",
                                          conn.addr[:2]))
        extra = list(response.headers)
        if token_ok and request.method != "POST" and self.token_required:
            # Remember the token in the browser, for this site only, so the page's forms work.
            extra.append(("Set-Cookie", "%s=%s; Path=/; HttpOnly; SameSite=Strict"
                          % (TOKEN_COOKIE, self.config.access_token)))
        self._send(conn, response.status, response.content_type, response.body, extra)

    def _options(self, request):
        topic = (request.query.get("topic") or [""])[0].strip()
        if not topic:
            raise BadRequest("missing parameter topic, e.g. ?topic=/camera/image_raw")
        if not legal_topic_name(topic):
            raise BadRequest("%r is not a legal ROS topic name" % topic)
        options = StreamOptions.from_query(request.query)  # NotAnImage for an unknown type
        return self.resolve(topic), options

    def _index(self, conn):
        types = self.topic_types()
        images = dict((t, k) for t, k in types.items()
                      if k in ("sensor_msgs/Image", "sensor_msgs/CompressedImage"))
        body = "<h1>Available ROS image topics</h1>"
        if not images:
            body += "<p>No image topic is published yet.</p>"
        for namespace, topics in group_by_namespace(images, self.publishers()):
            title = "root namespace" if namespace == "/" else "namespace " + namespace
            items = []
            for topic, kind in topics:
                q = quote(topic, safe="/")
                t = html.escape(topic)
                if kind == "sensor_msgs/CompressedImage":
                    items.append('<li><a href="/stream_viewer?topic=%s&amp;type=ros_compressed">%s</a>'
                                 ' (compressed: <a href="/stream?topic=%s&amp;type=ros_compressed">'
                                 'stream</a>, <a href="/snapshot?topic=%s">snapshot</a>)</li>'
                                 % (q, t, q, q))
                else:
                    items.append('<li><a href="/stream_viewer?topic=%s">%s</a> '
                                 '(<a href="/stream?topic=%s">stream</a>, '
                                 '<a href="/snapshot?topic=%s">snapshot</a>)</li>' % (q, t, q, q))
            body += '<h2 id="ns%s">%s</h2><ul>%s</ul>' % (
                html.escape(namespace.replace("/", "_")), html.escape(title), "".join(items))
        self._send(conn, 200, "text/html; charset=utf-8", _page(self.config.title, body))

    def _viewer(self, conn, request):
        topic, options = self._options(request)
        self._check_type(topic)
        params = {"topic": topic}
        for name in ("type", "quality", "width", "height", "invert"):
            if name in request.query:
                params[name] = request.query[name][0]
        for name in ("bitrate",):
            if name in request.query:
                params[name] = request.query[name][0]
        src = "/stream?" + urlencode(params, quote_via=quote, safe="/")
        if options.kind == "vp8":
            body = '<h1>%s</h1><video src="%s" autoplay muted playsinline></video>' % (
                html.escape(topic), html.escape(src))
        else:
            body = '<h1>%s</h1><img src="%s" alt="%s">' % (
                html.escape(topic), html.escape(src), html.escape(topic))
        self._send(conn, 200, "text/html; charset=utf-8", _page(topic, body))

    def _check_type(self, topic):
        kind = self.topic_types().get(topic)
        if kind is not None and kind not in ("sensor_msgs/Image", "sensor_msgs/CompressedImage"):
            raise NotAnImage("topic %s is a %s, not a sensor_msgs/Image or "
                             "sensor_msgs/CompressedImage" % (topic, kind))

    def _snapshot(self, conn, request):
        topic, options = self._options(request)
        if options.kind == "vp8":
            options.kind = "mjpeg"  # a snapshot is one picture
        if not self._snapshot_slots.acquire(blocking=False):
            raise Busy("%d snapshots are waiting for frames (the cap); try later"
                       % max(1, self.config.workers // 2))
        try:
            self._snapshot_locked(conn, topic, options)
        finally:
            self._snapshot_slots.release()

    def _snapshot_locked(self, conn, topic, options):
        deadline = time.monotonic() + self.config.snapshot_timeout_s
        source = choose_source(topic, options, self.topic_types())
        while source is None and time.monotonic() < deadline and not self.stopping.is_set():
            time.sleep(self.config.topic_poll_s)
            source = choose_source(topic, options, self.topic_types())
        if source is None:
            raise HttpError(404, "topic %s is not published (the master lists no publisher of it)"
                            % topic)
        stream = self.hub.acquire(source[0], options, source[1])
        try:
            frame, _, stamp_s = stream.wait_newer(0, max(0.0, deadline - time.monotonic()))
            content_type = stream.content_type
        finally:
            self.hub.release(stream)
        if frame is None:
            raise HttpError(503, "no image received on %s within %.1f s"
                            % (topic, self.config.snapshot_timeout_s))
        self._send(conn, 200, content_type, frame, [("X-Timestamp", "%.6f" % stamp_s)])

    def _stream(self, conn, request):
        topic, options = self._options(request)
        source = choose_source(topic, options, self.topic_types())  # NotAnImage: 404
        if len(self._streams) + len(self._waiting) >= self.config.max_clients:
            raise Busy("%d viewers are connected (the cap); try later" % self.config.max_clients)
        stream = None
        if source is not None:
            stream = self.hub.acquire(source[0], options, source[1])  # Busy: 503
        head = _stream_head(request.method == "HEAD", options.kind == "vp8")
        try:
            conn.sock.sendall(head)
        except OSError:
            if stream is not None:
                self.hub.release(stream)
            raise
        if request.method == "HEAD":
            if stream is not None:
                self.hub.release(stream)
            return False
        conn.sock.setblocking(False)
        conn.topic, conn.options = topic, options
        self.thread_safe(lambda: self._start_streaming(conn, stream))
        return True

    # -- streaming (loop thread) -----------------------------------------------------------------
    def _start_streaming(self, conn, stream):
        if self.stopping.is_set():
            if stream is not None:
                self._pool.submit(self._release, stream)
            self._close_socket_only(conn)
            return
        fd = conn.sock.fileno()
        conn.state = "stream"
        conn.last_progress = time.monotonic()
        self._sel.register(conn.sock, selectors.EVENT_READ, conn)
        if stream is None:
            self._waiting[fd] = conn
            return
        self._attach(conn, stream)

    def _attach(self, conn, stream):
        fd = conn.sock.fileno()
        self._waiting.pop(fd, None)
        self._streams[fd] = conn
        conn.stream = stream
        conn.listener = _Listener(self, conn)
        stream.add_listener(conn.listener)
        self._pump(conn)

    def _poll_waiting(self, conns):
        """Worker: subscribes the waiting viewers whose topic the master now lists."""
        try:
            types = self.topic_types()
            for conn in conns:
                try:
                    source = choose_source(conn.topic, conn.options, types)
                except NotAnImage as exc:
                    self.log("info", "closing a viewer of %s: %s" % (conn.topic, exc))
                    self.thread_safe(lambda c=conn: self._close(c))
                    continue
                if source is None:
                    continue
                try:
                    stream = self.hub.acquire(source[0], conn.options, source[1])
                except Busy as exc:
                    self.log("warn", "viewer of %s: %s" % (conn.topic, exc))
                    continue
                self.thread_safe(lambda c=conn, s=stream: self._attach_if_open(c, s))
        finally:
            self._poll_busy = False

    def _attach_if_open(self, conn, stream):
        if conn.closed:
            self._pool.submit(self._release, stream)
        else:
            self._attach(conn, stream)

    def _pump(self, conn):
        """Sends what is pending, then the newest frame if the kernel has room for it."""
        sock = conn.sock
        cfg = self.config
        while True:
            if conn.out is not None:
                try:
                    sent = sock.send(conn.out)
                except (BlockingIOError, InterruptedError):
                    sent = 0
                except OSError:
                    self._close(conn)
                    return
                if sent:
                    conn.last_progress = time.monotonic()
                    conn.out = conn.out[sent:] if sent < len(conn.out) else None
                if conn.out is not None:
                    self._want_write(conn, True)
                    return
                self._want_write(conn, False)
            stream = conn.stream
            if stream is None:
                return
            frame, seq, stamp_s, content_type, key = stream.newest()
            if frame is None or seq <= conn.last_seq:
                self._draining.discard(conn)
                return
            queued = unsent_bytes(sock)
            if queued is not None:
                if queued < conn.queued:
                    conn.last_progress = time.monotonic()
                conn.queued = queued
                if queued > cfg.max_unsent_bytes:
                    self._draining.add(conn)  # checked again in a few ms
                    return
            self._draining.discard(conn)
            if conn.options.kind == "vp8":
                if not key and (not conn.decodable or seq != conn.last_seq + 1):
                    # This frame needs the ones before it: skip to the next keyframe.
                    conn.decodable = False
                    conn.last_seq = seq
                    stream.request_keyframe()
                    continue
                prefix = b""
                if conn.video_t0 is None:
                    conn.video_t0 = stamp_s
                    prefix = webm.header(*stream.video_size)
                conn.decodable = True
                conn.out = memoryview(prefix + webm.cluster(1000.0 * (stamp_s - conn.video_t0), frame, key))
                conn.last_seq = seq
                self.frames_sent += 1
                continue
            header = ("Content-Type: %s\r\nContent-Length: %d\r\nX-Timestamp: %.6f\r\n\r\n"
                      % (content_type, len(frame), stamp_s)).encode("ascii")
            # The trailing boundary tells the browser at once that the frame is complete.
            conn.out = memoryview(header + frame + ("\r\n--%s\r\n" % BOUNDARY).encode("ascii"))
            conn.last_seq = seq
            self.frames_sent += 1

    def _want_write(self, conn, on):
        if conn.want_write != on and not conn.closed:
            conn.want_write = on
            events = selectors.EVENT_READ | (selectors.EVENT_WRITE if on else 0)
            self._sel.modify(conn.sock, events, conn)


def _wait_barrier(barrier):
    try:
        barrier.wait(5.0)
    except threading.BrokenBarrierError:
        pass


class _TurnedAway(Exception):
    pass


class _Listener:
    """Called by a FrameStream (encoding thread) after each new frame: marks the viewer ready."""

    __slots__ = ("app", "conn")

    def __init__(self, app, conn):
        self.app, self.conn = app, conn

    def __call__(self):
        app = self.app
        with app._ready_lock:
            app._ready.add(self.conn)
        app._wake()


def _stream_head(head_only=False, video=False):
    if video:  # one live WebM file, no multipart
        return ("HTTP/1.0 200 OK\r\nServer: web_video_server\r\nContent-Type: %s\r\n"
                "Cache-Control: no-cache, no-store, must-revalidate, max-age=0\r\n"
                "Connection: close\r\n\r\n" % webm.CONTENT_TYPE).encode("ascii")
    return ("HTTP/1.0 200 OK\r\nServer: web_video_server\r\n"
            "Content-Type: multipart/x-mixed-replace;boundary=%s\r\n"
            "Cache-Control: no-cache, no-store, must-revalidate, pre-check=0, post-check=0, max-age=0\r\n"
            "Pragma: no-cache\r\nConnection: close\r\n\r\n%s"
            % (BOUNDARY, "" if head_only else "--%s\r\n" % BOUNDARY)).encode("ascii")


def _response_bytes(status, content_type, body, extra_headers=(), head_only=False):
    lines = ["HTTP/1.0 %d %s" % (status, _REASONS.get(status, "Status")),
             "Server: web_video_server",
             "Content-Type: %s" % content_type,
             "Content-Length: %d" % len(body),
             "Cache-Control: no-cache, no-store, must-revalidate, max-age=0",
             "X-Content-Type-Options: nosniff",
             "Connection: close"]
    lines += ["%s: %s" % (name, value) for name, value in extra_headers]
    return ("\r\n".join(lines) + "\r\n\r\n").encode("latin-1") + (b"" if head_only else body)


def new_access_token():
    return secrets.token_urlsafe(18)


def bind_error_text(exc, address, port):
    if getattr(exc, "errno", None) == errno.EADDRINUSE:
        return "port %d on %s is already in use (another web_video_server?)" % (port, address)
    return "cannot listen on %s:%d: %s" % (address, port, exc)
