"""The camera side of a perception node: newest-only subscription, decoding, error logs, stats.

detectnet, posenet and segnet all take sensor_msgs/Image frames faster than their network can
process them. This object holds what they share, so that each node only says what one decoded
frame turns into:

    self.camera = CameraFrames("detectnet", input_topic, self.on_frame, self.on_bad_frame)
    ...
    def on_frame(self, msg, bgr):      # worker thread; bgr: HxWx3 uint8 numpy array
    def on_bad_frame(self, msg):       # the frame could not be decoded (already logged)
    sys.exit(run_node("detectnet", DetectNetNode))   # init, build, spin, shut down

~image_transport (raw | compressed) picks sensor_msgs/Image on the topic or CompressedImage on
`<topic>/compressed`, as image_transport subscribers do (morbot_common.transport).
Frames arriving while the worker is busy are dropped (newest only, see frame_worker).
~max_rate (Hz, 0 = as fast as frames come; its default is in each node's config YAML) caps how
often a frame is processed; the newest frame is the one taken. Every STATS_PERIOD_S it logs
"<name>: F frames/s of C from the camera, M ms per frame, D dropped so far".
"""
import rospy

from morbot_common.frame_worker import NewestOnlyWorker
from morbot_common.transport import (FRAME_ERRORS, frame_to_bgr, read_transport_param,
                                     subscribe_frames)

LOG_PERIOD_S = 5.0     # throttle period of repeated warnings
STATS_PERIOD_S = 30.0  # how often the frame rate is logged


class CameraFrames:
    """Subscribes `topic` and calls on_frame(msg, bgr) on a worker thread for the newest frame.

    transport: "raw" (sensor_msgs/Image on `topic`) or "compressed" (sensor_msgs/CompressedImage
    on `topic`/compressed, JPEG or PNG); None reads the node's ~image_transport (default raw),
    like an image_transport subscriber.

    name: prefix of the log lines (the node's short name) and the worker thread's name.
    cpu_affinity: the cores on_frame runs on (the model's .cores), None = any.
    on_bad_frame(msg): called (after a throttled error naming the topic) when the frame has an
    unsupported encoding or inconsistent size, or is an empty, corrupt or unknown-format
    CompressedImage; the node publishes its "nothing seen" message.
    An exception escaping on_frame is logged (throttled) and the node keeps running.
    """

    def __init__(self, name, topic, on_frame, on_bad_frame, log_period_s=LOG_PERIOD_S,
                 stats_period_s=STATS_PERIOD_S, transport=None, max_rate_hz=None, cpu_affinity=None):
        self.name = name
        self.log_period_s = log_period_s
        self.stats_period_s = stats_period_s
        self._on_frame = on_frame
        self._on_bad_frame = on_bad_frame
        self.max_rate_hz = read_max_rate_param(name) if max_rate_hz is None else float(max_rate_hz)
        self.worker = NewestOnlyWorker(self._process, name=name, on_error=self.on_error,
                                       max_rate_hz=self.max_rate_hz, cpu_affinity=cpu_affinity)
        self._stats_last = (rospy.get_time(), 0, 0.0, 0)  # (time s, processed, busy s, received)
        self._bad_logged = {}   # fault kind -> when it was last logged (s)
        self.transport = transport or read_transport_param()
        self.sub = subscribe_frames(topic, self.transport, self.worker.submit)
        rospy.loginfo("%s: reading %s frames from %s, %s%s", name, self.transport,
                      self.sub.resolved_name, "at most %.3g frames/s" % self.max_rate_hz
                      if self.max_rate_hz > 0 else "as fast as they come",
                      ", network on CPU %s" % ",".join(map(str, sorted(cpu_affinity)))
                      if cpu_affinity else "")

    def _process(self, msg):
        """Worker thread: decode, hand over, log the rate now and then."""
        try:
            bgr = frame_to_bgr(msg)
        except FRAME_ERRORS as exc:
            # Throttled per kind of fault: a corrupt JPEG does not hide an unknown format.
            now = rospy.get_time()
            kind = type(exc).__name__
            if now - self._bad_logged.get(kind, -1e9) >= self.log_period_s:
                self._bad_logged[kind] = now
                rospy.logerr("%s: cannot use the frame on %s: %s"
                             % (self.name, self.sub.resolved_name, exc))
            self._on_bad_frame(msg)
            return
        self._on_frame(msg, bgr)
        self._log_stats()

    def log_frame_failure(self, bgr, exc, what="the model"):
        """Throttled error for a network/segmenter that raised on one decoded frame."""
        rospy.logerr_throttle(self.log_period_s, "%s: %s failed on a %dx%d frame: %s: %s"
                              % (self.name, what, bgr.shape[1], bgr.shape[0],
                                 type(exc).__name__, exc))

    def on_error(self, exc):
        """An exception escaped the frame handler: log it, throttled; the worker goes on."""
        rospy.logerr_throttle(self.log_period_s, "%s: frame failed: %s: %s"
                              % (self.name, type(exc).__name__, exc))

    def _log_stats(self):
        now = rospy.get_time()
        last_t, last_n, last_busy, last_received = self._stats_last
        if now - last_t >= self.stats_period_s:
            n, busy, received = self.worker.processed, self.worker.busy_s, self.worker.received
            frames = max(n - last_n, 1)
            span = max(now - last_t, 1e-6)
            rospy.loginfo("%s: %.1f frames/s of %.1f from the camera, %.1f ms per frame, "
                          "%d dropped so far", self.name, (n - last_n) / span,
                          (received - last_received) / span,
                          1000.0 * (busy - last_busy) / frames, self.worker.dropped)
            self._stats_last = (now, n, busy, received)

    def shutdown(self):
        """Stop receiving, then stop the worker (waits for the frame in progress, ≤ 2 s)."""
        self.sub.unregister()
        self.worker.stop()


def read_max_rate_param(name, param="~max_rate"):
    """~max_rate in Hz (0 = no cap); a negative or non-numeric value: one warning and 0."""
    value = rospy.get_param(param, 0.0)
    try:
        rate = float(value)
    except (TypeError, ValueError):
        rate = -1.0
    if rate < 0 or rate != rate:
        rospy.logwarn("%s: %s must be a number of Hz >= 0 (0 = as fast as frames come), got %r: "
                      "using 0", name, param, value)
        return 0.0
    return rate


def run_node(node_name, make_node):
    """rospy.init_node(node_name), node = make_node(), spin; node.camera stops at shutdown.

    make_node raises SystemExit (after a logfatal) when the node cannot start, e.g. an
    unreadable model: that exit code is returned. Returns 0 after a normal shutdown."""
    rospy.init_node(node_name)
    try:
        node = make_node()
    except SystemExit as exc:
        return int(exc.code or 1)
    rospy.on_shutdown(node.camera.shutdown)
    rospy.spin()
    return 0
