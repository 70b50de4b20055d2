"""Shared MJPEG streams: one subscription per topic, one JPEG encode per stream key; no ROS here.

The reference web_video_server encodes every frame once per client, so its CPU grows with the
number of browsers. Here every client of the same (topic, quality, width, height, invert) reads
the same encoded JPEG:

    TopicFeed    one per topic: the subscription (made through an injected subscribe function,
                 so this module needs no ROS), the newest message, a NewestOnlyWorker that
                 decodes each message once and renders it for every active stream of the topic.
    JpegStream   one per stream key: the newest JPEG and a sequence number; clients wait on it
                 for "something newer than what I sent", so a slow client skips frames instead
                 of queueing them.
    StreamHub    hands out streams, counts clients, drops a stream with its last client (no
                 encoding while nobody watches) and unsubscribes a topic linger_s after its last
                 stream went away.
"""
import threading
import time

import numpy as np

from morbot_common.frame_worker import NewestOnlyWorker
from morbot_common.image_codec import BadImage, image_to_bgr

MAX_OUTPUT_SIDE_PX = 4096
STREAM_TYPES = ("mjpeg",)
_FALSE_WORDS = ("0", "false", "no", "off")


# Single-channel numeric images (depth, distance maps) shown as grey, scaled like the reference
# server scales float images: 0 -> black, the frame's largest finite value -> white.
_SCALAR_TYPES = {"32FC1": "f4", "64FC1": "f8", "16UC1": "u2", "mono16": "u2", "16SC1": "i2"}


def image_to_display_bgr(msg):
    """Any streamable sensor_msgs/Image -> BGR uint8: image_codec's encodings as they are,
    32FC1/64FC1/16UC1/mono16/16SC1 scaled to grey (NaN/inf -> black). Raises ValueError."""
    if msg.encoding not in _SCALAR_TYPES:
        return image_to_bgr(msg)
    dtype = np.dtype(_SCALAR_TYPES[msg.encoding]).newbyteorder(">" if msg.is_bigendian else "<")
    h, w, step = int(msg.height), int(msg.width), int(msg.step)
    if h <= 0 or w <= 0 or step < w * dtype.itemsize or len(msg.data) < step * h:
        raise BadImage("%s image %dx%d (step %d) does not match its %d data bytes"
                       % (msg.encoding, w, h, step, len(msg.data)))
    rows = np.frombuffer(msg.data, np.uint8, count=step * h).reshape(h, step)[:, :w * dtype.itemsize]
    values = np.ascontiguousarray(rows).view(dtype).reshape(h, w).astype(np.float64)
    values[~np.isfinite(values)] = 0.0
    top = values.max()
    grey = np.clip(values * (255.0 / top), 0, 255) if top > 0 else np.zeros_like(values)
    return np.repeat(grey.astype(np.uint8)[:, :, None], 3, axis=2)


class BadRequest(ValueError):
    """A query parameter has a value we cannot use; the text is fit for the HTTP reply."""


class StreamOptions:
    """What a client asked for: JPEG quality 1..100, output size in px (-1 = source), invert.

    width and height are independent like in the reference server: -1 (or any value <= 0)
    keeps that side of the source image. invert rotates the image by 180 degrees (for cameras
    mounted upside down); the reference treats the mere presence of the parameter as true, and so
    do we, except for the explicit values 0/false/no/off.
    """

    __slots__ = ("quality", "width", "height", "invert")

    def __init__(self, quality=95, width=-1, height=-1, invert=False):
        self.quality = int(quality)
        self.width = int(width) if int(width) > 0 else -1
        self.height = int(height) if int(height) > 0 else -1
        self.invert = bool(invert)

    @property
    def key(self):
        return (self.quality, self.width, self.height, self.invert)

    @classmethod
    def from_query(cls, query):
        """query: dict name -> list of values (urllib.parse.parse_qs with keep_blank_values)."""
        def integer(name, default, low, high):
            values = query.get(name)
            if not values or values[0].strip() == "":
                return default
            try:
                value = int(float(values[0]))
            except (ValueError, OverflowError):  # "high", "nan", "inf"
                raise BadRequest("parameter %s=%r is not a number" % (name, values[0]))
            if value != -1 and not low <= value <= high:
                raise BadRequest("parameter %s=%d is outside %d..%d" % (name, value, low, high))
            return value

        quality = integer("quality", 95, 1, 100)
        if quality == -1:
            quality = 95
        width = integer("width", -1, 0, MAX_OUTPUT_SIDE_PX)
        height = integer("height", -1, 0, MAX_OUTPUT_SIDE_PX)
        invert = "invert" in query and query["invert"][0].strip().lower() not in _FALSE_WORDS
        return cls(quality, width, height, invert)


def render_jpeg(bgr, options):
    """BGR uint8 (h, w, 3) -> JPEG bytes per options (180 deg rotation, resize, quality)."""
    import cv2

    img = bgr
    if options.invert:
        img = img[::-1, ::-1]
    h, w = img.shape[:2]
    out_w = options.width if options.width > 0 else w
    out_h = options.height if options.height > 0 else h
    if (out_w, out_h) != (w, h):
        interp = cv2.INTER_AREA if out_w * out_h < w * h else cv2.INTER_LINEAR
        img = cv2.resize(np.ascontiguousarray(img), (out_w, out_h), interpolation=interp)
    ok, buf = cv2.imencode(".jpg", np.ascontiguousarray(img),
                           [int(cv2.IMWRITE_JPEG_QUALITY), int(options.quality)])
    if not ok:
        raise ValueError("JPEG encoding failed for a %dx%d image" % (out_w, out_h))
    return buf.tobytes()


class JpegStream:
    """The newest JPEG of one stream key, with a sequence number clients wait on."""

    def __init__(self, topic, options):
        self.topic = topic
        self.options = options
        self.clients = 0
        self.seq = 0
        self.jpeg = None
        self.stamp_s = 0.0
        self.source_msg = None  # the message the current JPEG was rendered from
        self._cond = threading.Condition()

    def put(self, jpeg, stamp_s):
        with self._cond:
            self.jpeg, self.stamp_s = jpeg, stamp_s
            self.seq += 1
            self._cond.notify_all()

    def wait_newer(self, last_seq, timeout_s):
        """Returns (jpeg, seq, stamp_s) of a frame newer than last_seq, or (None, last_seq, 0)."""
        deadline = time.monotonic() + timeout_s
        with self._cond:
            while self.seq <= last_seq or self.jpeg is None:
                remaining = deadline - time.monotonic()
                if remaining <= 0:
                    return None, last_seq, 0.0
                self._cond.wait(remaining)
            return self.jpeg, self.seq, self.stamp_s

    def wake(self):
        """Wakes every waiting client (used at shutdown)."""
        with self._cond:
            self._cond.notify_all()


class TopicFeed:
    """One subscription to an image topic and the streams rendered from it."""

    def __init__(self, topic, hub):
        self.topic = topic
        self.hub = hub
        self.streams = {}  # options.key -> JpegStream
        self.handle = None
        self.last_msg = None
        self.unused_since = None
        self.worker = NewestOnlyWorker(self._process, name="encode %s" % topic,
                                       on_error=self._on_error)

    def on_message(self, msg):
        """Subscriber callback: keep the newest message, render only when someone watches."""
        self.last_msg = msg
        self.hub.received += 1
        if self.streams:
            self.worker.submit(msg)

    def _on_error(self, exc):
        self.hub.log("warn", "cannot stream %s: %s" % (self.topic, exc))

    def _process(self, msg):
        # Streams that already show this message (a new client re-submits the newest one) skip it.
        streams = [s for s in self.hub.streams_of(self) if s.source_msg is not msg]
        if not streams:
            return
        bgr = image_to_display_bgr(msg)  # once per message, shared by every stream key
        stamp = getattr(getattr(msg, "header", None), "stamp", None)
        stamp_s = stamp.to_sec() if hasattr(stamp, "to_sec") else time.time()
        for stream in streams:
            stream.source_msg = msg
            stream.put(render_jpeg(bgr, stream.options), stamp_s)
            self.hub.encodes += 1


class StreamHub:
    """Hands out shared streams per (topic, options); subscribes lazily, unsubscribes when unused.

    subscribe(topic, callback) -> handle and unsubscribe(handle) connect it to ROS (or to
    anything else that delivers sensor_msgs/Image-like messages). log(level, text) reports
    decoding problems (throttling is the caller's business). linger_s: how long a topic stays
    subscribed after its last client left, so that snapshot polling does not resubscribe each
    time.
    """

    def __init__(self, subscribe, unsubscribe, log=None, linger_s=10.0):
        self._subscribe = subscribe
        self._unsubscribe = unsubscribe
        self.log = log or (lambda level, text: None)
        self.linger_s = float(linger_s)
        self._lock = threading.Lock()
        self._feeds = {}
        self.received = 0
        self.encodes = 0
        self.subscriptions = 0

    def acquire(self, topic, options):
        """Registers a client; returns its JpegStream (call release(stream) when it leaves)."""
        with self._lock:
            self._reap_locked()
            feed = self._feeds.get(topic)
            if feed is None:
                feed = TopicFeed(topic, self)
                self._feeds[topic] = feed
            if feed.handle is None:
                feed.handle = self._subscribe(topic, feed.on_message)
                self.subscriptions += 1
            feed.unused_since = None
            stream = feed.streams.get(options.key)
            new = stream is None
            if new:
                stream = JpegStream(topic, options)
                feed.streams[options.key] = stream
            stream.clients += 1
            last = feed.last_msg
        if new and last is not None:
            # A new stream starts from the newest frame already received, not the next one.
            feed.worker.submit(last)
        return stream

    def release(self, stream):
        with self._lock:
            feed = self._feeds.get(stream.topic)
            stream.clients -= 1
            if feed is None or stream.clients > 0:
                return
            if feed.streams.get(stream.options.key) is stream:
                del feed.streams[stream.options.key]
            if not feed.streams:
                feed.unused_since = time.monotonic()
        self.reap()

    def streams_of(self, feed):
        with self._lock:
            return list(feed.streams.values())

    def reap(self):
        """Unsubscribes topics unused for linger_s; call now and then (the server does, 1 Hz)."""
        with self._lock:
            self._reap_locked()

    def _reap_locked(self):
        now = time.monotonic()
        for topic, feed in list(self._feeds.items()):
            if feed.unused_since is not None and now - feed.unused_since >= self.linger_s:
                if feed.handle is not None:
                    self._unsubscribe(feed.handle)
                    feed.handle = None
                feed.worker.stop(timeout=0.5)
                del self._feeds[topic]

    def subscribed_topics(self):
        with self._lock:
            return sorted(t for t, f in self._feeds.items() if f.handle is not None)

    def client_count(self):
        with self._lock:
            return sum(s.clients for f in self._feeds.values() for s in f.streams.values())

    def close(self):
        with self._lock:
            feeds = list(self._feeds.values())
            self._feeds.clear()
        for feed in feeds:
            if feed.handle is not None:
                self._unsubscribe(feed.handle)
            feed.worker.stop(timeout=0.5)
            for stream in feed.streams.values():
                stream.wake()
