"""Camera sources for camera_publisher, free of ROS: pipelines, frame checks, retry with backoff.

Every source has the same small interface (`open()`, `read()`, `close()`, `name`, `paced`):
`read()` returns a BGR uint8 frame or None when the source failed to deliver one. The capture
loop (`CaptureLoop`) owns opening, reopening with a capped exponential backoff, shaping the frame
(flip, resize) and pacing file sources to the requested frame rate.

Flip codes follow nvvidconv's `flip-method` (so one parameter means the same thing on the CSI
camera, where the hardware does it, and on every other source, where numpy does it):
0 none, 1 rotate 90 deg counter-clockwise, 2 rotate 180 deg, 3 rotate 90 deg clockwise,
4 horizontal mirror, 5 upper-right diagonal (transpose + 180), 6 vertical mirror,
7 upper-left diagonal (transpose).
"""
import os
import threading
import time

import numpy as np

CAMERA_TYPES = ("jetbot", "webcam", "file", "gstreamer", "url", "mjpeg_tcp")
MJPEG_TCP_DEFAULT_PORT = 5000
IMAGE_EXTENSIONS = (".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".webp", ".ppm", ".pgm")


def jetbot_pipeline(width=640, height=480, fps=30, flip=0, sensor_id=0,
                    capture_width=1640, capture_height=1232):
    """GStreamer pipeline string for the JetBot's CSI camera (nvarguscamerasrc -> BGR appsink).

    width/height: output size in px; fps: frames per second (integer, the sensor mode's rate);
    flip: nvvidconv flip-method 0..7; capture_width/height: the sensor mode in px (1640x1232 is
    the IMX219's full-field 4:3 mode at 30 fps, so a 640x480 output is not cropped).
    The appsink keeps one buffer and drops the rest, so a slow reader gets the newest frame.
    """
    for label, value in (("width", width), ("height", height), ("fps", fps),
                         ("capture_width", capture_width), ("capture_height", capture_height)):
        if int(value) <= 0:
            raise ValueError("%s must be positive, got %r" % (label, value))
    if int(flip) not in range(8):
        raise ValueError("flip must be an nvvidconv flip-method 0..7, got %r" % (flip,))
    return ("nvarguscamerasrc sensor-id=%d ! "
            "video/x-raw(memory:NVMM), width=(int)%d, height=(int)%d, format=(string)NV12, "
            "framerate=(fraction)%d/1 ! "
            "nvvidconv flip-method=%d ! "
            "video/x-raw, width=(int)%d, height=(int)%d, format=(string)BGRx ! "
            "videoconvert ! video/x-raw, format=(string)BGR ! "
            "appsink drop=true max-buffers=1 sync=false"
            % (int(sensor_id), int(capture_width), int(capture_height), int(round(fps)),
               int(flip), int(width), int(height)))


# The original jetbot library's camera (jetbot.Camera / OpenCvGstCamera) offers width, height
# (224 x 224), fps (21), capture_width x capture_height (816 x 616 in its later releases, the
# IMX219's full 3280 x 2464 in early ones) and no flip; jetbot_pipeline() takes the same five
# plus flip (nvvidconv flip-method) and sensor_id. Its defaults with our names:
JETBOT_LIBRARY_DEFAULTS = dict(width=224, height=224, fps=21, capture_width=816,
                               capture_height=616, flip=0)


def mjpeg_tcp_server_pipeline(source, port, host="127.0.0.1", quality=85):
    """gst-launch-1.0 pipeline that serves `source` (elements ending in raw video) as MJPEG on TCP.

    On a Jetson running the workspace in a container, the host runs this with the CSI camera
    as source (see jetson_host_camera_pipeline) and the container reads it with
    tcp_mjpeg_client_pipeline(). quality: JPEG quality 1..100.
    """
    if not 0 < int(port) < 65536:
        raise ValueError("port must be 1..65535, got %r" % (port,))
    if not 1 <= int(quality) <= 100:
        raise ValueError("quality must be 1..100, got %r" % (quality,))
    return ("%s ! videoconvert ! video/x-raw, format=(string)I420 ! jpegenc quality=%d ! "
            "multipartmux boundary=frame ! tcpserversink host=%s port=%d sync=false"
            % (source, int(quality), host, int(port)))


def jetson_host_camera_pipeline(port=5000, width=640, height=480, fps=30, flip=0, sensor_id=0,
                                capture_width=1640, capture_height=1232, host="127.0.0.1"):
    """The Jetson host's side of the container camera: CSI camera -> MJPEG on TCP host:port."""
    csi = jetbot_pipeline(width, height, fps, flip, sensor_id, capture_width, capture_height)
    # Up to nvvidconv, which then converts straight to the encoder's I420 (no CPU conversion).
    csi = csi.split(" ! videoconvert ! ")[0].replace("format=(string)BGRx", "format=(string)I420")
    return mjpeg_tcp_server_pipeline(csi, port, host)


def tcp_mjpeg_client_pipeline(port=5000, host="127.0.0.1"):
    """OpenCV (cv2.CAP_GSTREAMER) pipeline reading an MJPEG-over-TCP stream as BGR frames."""
    if not 0 < int(port) < 65536:
        raise ValueError("port must be 1..65535, got %r" % (port,))
    return ("tcpclientsrc host=%s port=%d ! multipartdemux ! jpegdec ! videoconvert ! "
            "video/x-raw, format=(string)BGR ! appsink drop=true max-buffers=1 sync=false"
            % (host, int(port)))


def parse_tcp_url(url, default_port=MJPEG_TCP_DEFAULT_PORT):
    """'' -> ('127.0.0.1', 5000); 'tcp://host:port', 'host:port' or 'port' -> (host, port)."""
    text = str(url or "").strip()
    if text.startswith("tcp://"):
        text = text[len("tcp://"):]
    host, port = "127.0.0.1", default_port
    if text:
        if ":" in text:
            host, _, port_text = text.rpartition(":")
        elif text.isdigit():
            port_text = text
        else:
            host, port_text = text, str(default_port)
        if not port_text.isdigit():
            raise ValueError("mjpeg_tcp url must look like tcp://host:port, got %r" % (url,))
        port = int(port_text)
    if not 0 < port < 65536:
        raise ValueError("port must be 1..65535, got %r" % (port,))
    return host or "127.0.0.1", port


def apply_flip(frame, flip):
    """Applies an nvvidconv flip-method code (0..7) to an (h, w[, c]) array; returns a view or copy."""
    flip = int(flip)
    if flip == 0:
        return frame
    if flip == 1:
        return np.rot90(frame, 1)
    if flip == 2:
        return frame[::-1, ::-1]
    if flip == 3:
        return np.rot90(frame, -1)
    if flip == 4:
        return frame[:, ::-1]
    if flip == 5:
        return np.swapaxes(frame, 0, 1)[::-1, ::-1]
    if flip == 6:
        return frame[::-1]
    if flip == 7:
        return np.swapaxes(frame, 0, 1)
    raise ValueError("flip must be 0..7, got %r" % (flip,))


def to_bgr(frame):
    """Checks a captured frame and returns it as a contiguous (h, w, 3) uint8 BGR array.

    Returns None for anything that is not a real picture (None, empty, wrong dtype or shape),
    so that a garbage frame is never published.
    """
    import cv2

    if frame is None or not isinstance(frame, np.ndarray) or frame.size == 0:
        return None
    if frame.dtype != np.uint8:
        return None
    if frame.ndim == 2 or (frame.ndim == 3 and frame.shape[2] == 1):
        return cv2.cvtColor(frame.reshape(frame.shape[0], frame.shape[1]), cv2.COLOR_GRAY2BGR)
    if frame.ndim != 3:
        return None
    if frame.shape[2] == 4:
        return cv2.cvtColor(frame, cv2.COLOR_BGRA2BGR)
    if frame.shape[2] != 3:
        return None
    return np.ascontiguousarray(frame)


def shape_frame(frame, width, height, flip=0):
    """Flip (nvvidconv code) then resize to width x height px; width/height <= 0 keep that side."""
    import cv2

    frame = apply_flip(frame, flip)
    h, w = frame.shape[:2]
    out_w = int(width) if width and width > 0 else w
    out_h = int(height) if height and height > 0 else h
    if (out_w, out_h) != (w, h):
        interp = cv2.INTER_AREA if out_w * out_h < w * h else cv2.INTER_LINEAR
        frame = cv2.resize(np.ascontiguousarray(frame), (out_w, out_h), interpolation=interp)
    return np.ascontiguousarray(frame)


def parse_device(device):
    """'0' / 0 -> 0 (a V4L2 index); '/dev/video1' stays a path. Returns int or str."""
    if isinstance(device, int):
        return device
    text = str(device).strip()
    if text.lstrip("-").isdigit():
        return int(text)
    return text


def is_image_file(path):
    return os.path.splitext(str(path))[1].lower() in IMAGE_EXTENSIONS


class SourceError(Exception):
    """A source could not be opened; the text names the device and says why."""


class ImageFileSource:
    """A still image, repeated at the frame rate (re-read from disk on every open)."""

    paced = True

    def __init__(self, path):
        self.path = str(path)
        self.name = "image file %s" % self.path
        self._frame = None

    def open(self):
        import cv2

        if not os.path.isfile(self.path):
            raise SourceError("%s does not exist" % self.name)
        frame = to_bgr(cv2.imread(self.path, cv2.IMREAD_UNCHANGED))
        if frame is None:
            raise SourceError("%s is not a readable image" % self.name)
        self._frame = frame

    def read(self):
        return None if self._frame is None else self._frame

    def close(self):
        self._frame = None


class OpenCvSource:
    """Anything cv2.VideoCapture opens: V4L2 index/path, video file, URL, GStreamer pipeline.

    loop: for video files, rewind at the end instead of reporting a failure.
    paced: True for files (they would otherwise be read as fast as the disk allows).
    """

    def __init__(self, target, name, api=None, loop=False, paced=False, fps=None,
                 width=None, height=None, timeout_s=5.0):
        self.target = target
        self.name = name
        self.api = api
        self.loop = loop
        self.paced = paced
        self._fps = fps
        self._size = (width, height)
        self._timeout_s = timeout_s
        self._cap = None

    def open(self):
        import cv2

        device_path = _device_path(self.target) if self.api == getattr(cv2, "CAP_V4L2", -1) else None
        if device_path and os.path.isdir("/dev") and not os.path.exists(device_path):
            # Say it plainly (and skip OpenCV's own warnings) when the camera is not plugged in.
            raise SourceError("%s does not exist" % self.name)
        if self.paced and isinstance(self.target, str) and not os.path.isfile(self.target):
            raise SourceError("%s does not exist" % self.name)
        params = []
        if self.api in (None, cv2.CAP_FFMPEG) and hasattr(cv2, "CAP_PROP_OPEN_TIMEOUT_MSEC"):
            # Network streams: give up instead of blocking the node for OpenCV's default 30 s.
            ms = int(self._timeout_s * 1000)
            params = [cv2.CAP_PROP_OPEN_TIMEOUT_MSEC, ms, cv2.CAP_PROP_READ_TIMEOUT_MSEC, ms]
        api = cv2.CAP_ANY if self.api is None else self.api
        try:
            cap = cv2.VideoCapture(self.target, api, params) if params else cv2.VideoCapture(self.target, api)
        except (cv2.error, TypeError):
            cap = cv2.VideoCapture(self.target, api)
        if not cap.isOpened():
            cap.release()
            why = ""
            if self.api == getattr(cv2, "CAP_GSTREAMER", None) and not _opencv_has_gstreamer():
                why = " (this OpenCV build has no GStreamer support)"
            raise SourceError("cannot open %s%s" % (self.name, why))
        if isinstance(self.target, int) or (isinstance(self.target, str) and self.target.startswith("/dev/")):
            # Ask a webcam for the wanted mode; it may pick another one (we resize anyway).
            w, h = self._size
            if w and w > 0:
                cap.set(cv2.CAP_PROP_FRAME_WIDTH, w)
            if h and h > 0:
                cap.set(cv2.CAP_PROP_FRAME_HEIGHT, h)
            if self._fps:
                cap.set(cv2.CAP_PROP_FPS, self._fps)
            cap.set(cv2.CAP_PROP_BUFFERSIZE, 1)
        self._cap = cap

    def read(self):
        import cv2

        if self._cap is None:
            return None
        ok, frame = self._cap.read()
        if not ok and self.loop:
            # End of a video file: rewind; a file that cannot seek is reopened.
            if not self._cap.set(cv2.CAP_PROP_POS_FRAMES, 0):
                self.close()
                self.open()
            ok, frame = self._cap.read()
        return frame if ok else None

    def close(self):
        if self._cap is not None:
            self._cap.release()
            self._cap = None


def _device_path(target):
    """V4L2 device file of an index or path target; None for anything else."""
    if isinstance(target, int):
        return "/dev/video%d" % target if target >= 0 else None
    if isinstance(target, str) and target.startswith("/dev/"):
        return target
    return None


def _opencv_has_gstreamer():
    import cv2

    for line in cv2.getBuildInformation().splitlines():
        if "GStreamer" in line:
            return "YES" in line
    return False


def make_source(camera_type, width=640, height=480, fps=30.0, flip=0, device="0", path="",
                pipeline="", url="", loop=True, sensor_id=0, capture_width=1640,
                capture_height=1232, timeout_s=5.0):
    """Builds the source for a camera_type (see CAMERA_TYPES); raises ValueError on bad settings.

    Returns (source, flip_in_software): the CSI pipeline flips in hardware, the others in numpy.
    """
    import cv2

    kind = str(camera_type).strip().lower()
    if kind in ("jetbot", "csi"):
        pipe = jetbot_pipeline(width, height, fps, flip, sensor_id, capture_width, capture_height)
        return OpenCvSource(pipe, "CSI camera %d (nvarguscamerasrc pipeline)" % int(sensor_id),
                            api=cv2.CAP_GSTREAMER), 0
    if kind in ("webcam", "usb", "v4l2"):
        dev = parse_device(device)
        label = "webcam /dev/video%d" % dev if isinstance(dev, int) else "webcam %s" % dev
        return OpenCvSource(dev, label, api=cv2.CAP_V4L2, fps=fps, width=width,
                            height=height), flip
    if kind in ("file", "video", "image"):
        if not path:
            raise ValueError("camera_type %s needs the parameter file (a video or image path)" % kind)
        if is_image_file(path):
            return ImageFileSource(path), flip
        return OpenCvSource(str(path), "video file %s" % path, loop=loop, paced=True), flip
    if kind == "gstreamer":
        if not pipeline:
            raise ValueError("camera_type gstreamer needs the parameter pipeline (ending in appsink)")
        return OpenCvSource(str(pipeline), "GStreamer pipeline '%s'" % pipeline,
                            api=cv2.CAP_GSTREAMER), flip
    if kind in ("mjpeg_tcp", "container"):
        # The Jetson container's camera: the host serves it (tools/jetson/host_camera.sh).
        host, port = parse_tcp_url(url)
        return OpenCvSource(tcp_mjpeg_client_pipeline(port, host),
                            "MJPEG stream tcp://%s:%d" % (host, port), api=cv2.CAP_GSTREAMER), flip
    if kind in ("url", "rtsp", "http", "stream"):
        if not url:
            raise ValueError("camera_type url needs the parameter url (rtsp://, http://...)")
        return OpenCvSource(str(url), "stream %s" % url, api=cv2.CAP_FFMPEG,
                            timeout_s=timeout_s), flip
    raise ValueError("unknown camera_type %r (use one of %s)" % (camera_type, ", ".join(CAMERA_TYPES)))


class Backoff:
    """Capped exponential delays for retries: initial_s, 2*initial_s, ... up to max_s (seconds)."""

    def __init__(self, initial_s=0.5, max_s=8.0, factor=2.0):
        self.initial_s = max(float(initial_s), 0.01)
        self.max_s = max(float(max_s), self.initial_s)
        self.factor = max(float(factor), 1.0)
        self.attempts = 0

    def next_delay_s(self):
        delay = min(self.initial_s * self.factor ** self.attempts, self.max_s)
        self.attempts += 1
        return delay

    def reset(self):
        self.attempts = 0


class CaptureLoop:
    """Open -> read -> shape -> hand over, with reopen on failure; ROS-free.

    on_frame(bgr_frame, capture_time_s) is called for every good frame (capture_time_s is
    time.time() right after the read, for the message stamp). log(level, text) gets the messages
    a user must see: 'error' once when a source fails to open (and again only after it worked
    in between), 'warn' when a running stream stops delivering, 'info' when it (re)opens.
    The loop never busy-waits: failures wait the backoff delay on stop_event.
    """

    def __init__(self, source, on_frame, log, fps=30.0, width=640, height=480, flip=0,
                 backoff=None, failures_before_reopen=3, stop_event=None,
                 clock=time.monotonic):
        self.source = source
        self.on_frame = on_frame
        self.log = log
        self.period_s = 1.0 / fps if fps and fps > 0 else 0.0
        self.width, self.height, self.flip = width, height, flip
        self.backoff = backoff or Backoff()
        self.failures_before_reopen = max(int(failures_before_reopen), 1)
        self.stop_event = stop_event or threading.Event()
        self.clock = clock
        self.frames = 0
        self.open_failures = 0
        self.reopens = 0

    def _open(self):
        """Tries to open until it works or stop is requested; True when open."""
        reported = False
        while not self.stop_event.is_set():
            try:
                self.source.open()
            except Exception as exc:  # SourceError, cv2.error, OSError: all mean "not now"
                self.open_failures += 1
                delay = self.backoff.next_delay_s()
                text = str(exc) if isinstance(exc, SourceError) else \
                    "cannot open %s: %s" % (self.source.name, exc)
                if not reported:
                    self.log("error", "%s; retrying every %.1f s at most" % (text, self.backoff.max_s))
                    reported = True
                else:
                    self.log("debug", "%s (attempt %d); next try in %.1f s"
                             % (text, self.open_failures, delay))
                self.stop_event.wait(delay)
                continue
            self.log("info", "opened %s" % self.source.name)
            return True
        return False

    def run(self):
        """Blocks until stop_event is set."""
        while not self.stop_event.is_set():
            if not self._open():
                break
            self._stream()
            self.source.close()
            if not self.stop_event.is_set():
                self.reopens += 1
        self.source.close()

    def _stream(self):
        """Reads frames until the source fails failures_before_reopen times in a row."""
        failures = 0
        next_due = self.clock()
        while not self.stop_event.is_set():
            if self.source.paced and self.period_s > 0:
                wait_s = next_due - self.clock()
                if wait_s > 0 and self.stop_event.wait(wait_s):
                    return
                # Keep the schedule (no drift) unless we fell more than a frame behind.
                next_due = max(next_due + self.period_s, self.clock() - self.period_s)
            try:
                raw = self.source.read()
            except Exception as exc:
                self.log("warn", "reading %s failed: %s" % (self.source.name, exc))
                raw = None
            capture_time_s = time.time()
            frame = to_bgr(raw)
            if frame is None:
                failures += 1
                if failures >= self.failures_before_reopen:
                    self.log("warn", "%s stopped delivering frames; reopening" % self.source.name)
                    return
                # A live source that fails quickly must not spin.
                if self.stop_event.wait(min(self.backoff.initial_s, 0.1)):
                    return
                continue
            failures = 0
            self.backoff.reset()
            if not self.source.paced and self.period_s > 0:
                # A live camera faster than the requested rate is thinned to it: a frame more
                # than a quarter period ahead of schedule is read (keeping the driver's buffer
                # fresh) but not published.
                now = self.clock()
                if now < next_due - 0.25 * self.period_s:
                    continue
                next_due = max(next_due + self.period_s, now - self.period_s)
            self.frames += 1
            self.on_frame(shape_frame(frame, self.width, self.height, self.flip), capture_time_s)
