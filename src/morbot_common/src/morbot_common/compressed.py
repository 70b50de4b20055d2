"""sensor_msgs/CompressedImage <-> numpy, the way image_transport's "compressed" plugin names it.

Debian ships no compressed_image_transport plugin, so the workspace produces and reads JPEG
topics in Python under image_transport's names: an image topic `camera/image_raw` has its
compressed twin on `camera/image_raw/compressed` (CompressedImage, `format` field below).

The `format` strings image_transport writes and this module reads:
    "bgr8; jpeg compressed bgr8"   what we publish (colour, channels in BGR order)
    "rgb8; jpeg compressed bgr8"   an RGB camera, JPEG-encoded from BGR (decodes the same)
    "mono8; jpeg compressed mono8" a grey camera
    "bgr8; png compressed bgr8"    PNG instead of JPEG
    "jpeg", "png"                  what older publishers (and many cameras) write
Decoding always returns a contiguous BGR uint8 array of shape (height, width, 3), like
morbot_common.image_codec.image_to_bgr. Failures raise CompressedImageError (a ValueError) whose
text is fit for one log line: EmptyCompressedImage, UnknownCompressedFormat, CorruptCompressedImage.

ROS-free: the message is anything with `format` and `data` (and `header` for encode's stamp).
cv2.imencode/imdecode do the work: on a 2-core x86-64 PC a 640x480 frame encodes at quality 80
in about 3 ms and decodes in about 3 ms (benchmarks/bench_image_transport.py measures it).
"""
import cv2
import numpy as np

DEFAULT_JPEG_QUALITY = 80
TRANSPORTS = ("raw", "compressed")
COMPRESSED_SUFFIX = "compressed"

_CODECS = ("jpeg", "png")
# the image encodings a compressed frame may declare before the ';'
_ENCODINGS = ("bgr8", "rgb8", "mono8", "bgra8", "rgba8", "8UC1", "8UC3", "8UC4")


class CompressedImageError(ValueError):
    """A CompressedImage that cannot be turned into a frame."""


class EmptyCompressedImage(CompressedImageError):
    """The message carries no data."""


class UnknownCompressedFormat(CompressedImageError):
    """The `format` field is not one image_transport writes."""


class CorruptCompressedImage(CompressedImageError):
    """The data does not decode as the declared JPEG/PNG."""


def parse_format(fmt):
    """`format` -> (encoding, codec): ("bgr8", "jpeg") for "bgr8; jpeg compressed bgr8".

    An empty or codec-only format ("jpeg", "png") gives encoding "" (unknown: whatever the
    picture holds). Raises UnknownCompressedFormat for anything else."""
    text = (fmt or "").strip()
    if not text:
        return "", "jpeg"   # image_transport's own default when a publisher leaves it empty
    low = text.lower()
    if low in _CODECS:
        return "", low
    if ";" in text:
        encoding, rest = (part.strip() for part in text.split(";", 1))
        words = rest.lower().split()
        if encoding in _ENCODINGS and len(words) >= 2 and words[0] in _CODECS and \
                words[1] == "compressed":
            return encoding, words[0]
    raise UnknownCompressedFormat(
        "unknown CompressedImage format %r (expected e.g. 'bgr8; jpeg compressed bgr8', "
        "'mono8; jpeg compressed mono8', 'jpeg' or 'png')" % (fmt,))


def decode_compressed(msg):
    """Decodes a CompressedImage (anything with .format and .data) into a BGR uint8 array."""
    encoding, codec = parse_format(getattr(msg, "format", ""))
    data = msg.data
    if data is None or len(data) == 0:
        raise EmptyCompressedImage("empty CompressedImage (format %r, 0 bytes of data)"
                                   % (msg.format,))
    buf = np.frombuffer(data, dtype=np.uint8) if not isinstance(data, np.ndarray) else data
    flags = cv2.IMREAD_GRAYSCALE if encoding in ("mono8", "8UC1") else cv2.IMREAD_COLOR
    img = cv2.imdecode(buf, flags)
    if img is None or img.size == 0:
        raise CorruptCompressedImage("CompressedImage of %d bytes does not decode as %s "
                                     "(format %r): corrupt or truncated data"
                                     % (len(data), codec.upper(), msg.format))
    if img.ndim == 2:
        img = cv2.cvtColor(img, cv2.COLOR_GRAY2BGR)
    return np.ascontiguousarray(img)


def encode_jpeg(bgr, quality=DEFAULT_JPEG_QUALITY):
    """BGR (h, w, 3) or grey (h, w) uint8 array -> (JPEG bytes, format string)."""
    arr = np.asarray(bgr)
    if arr.dtype != np.uint8 or arr.ndim not in (2, 3) or arr.size == 0:
        raise ValueError("only non-empty uint8 images are JPEG-encoded, got %s %s"
                         % (arr.dtype, arr.shape))
    mono = arr.ndim == 2 or arr.shape[2] == 1
    if not mono and arr.shape[2] != 3:
        raise ValueError("JPEG needs 1 or 3 channels, got %d" % arr.shape[2])
    ok, out = cv2.imencode(".jpg", arr, [int(cv2.IMWRITE_JPEG_QUALITY), int(quality)])
    if not ok:
        raise ValueError("JPEG encoding failed for a %s image" % (arr.shape,))
    fmt = "mono8; jpeg compressed mono8" if mono else "bgr8; jpeg compressed bgr8"
    return out.tobytes(), fmt


def array_to_compressed(bgr, quality=DEFAULT_JPEG_QUALITY, stamp=None, frame_id=""):
    """Builds a sensor_msgs/CompressedImage (JPEG) from a BGR or grey uint8 array."""
    from sensor_msgs.msg import CompressedImage  # local import: the rest needs no ROS

    data, fmt = encode_jpeg(bgr, quality)
    msg = CompressedImage()
    if stamp is not None:
        msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    msg.format = fmt
    msg.data = data
    return msg


def transport_topic(base_topic, transport):
    """The topic a subscriber with this transport reads: base for raw, base/compressed."""
    check_transport(transport)
    if transport == "raw":
        return base_topic
    return base_topic.rstrip("/") + "/" + COMPRESSED_SUFFIX


def check_transport(transport):
    """Raises ValueError naming the choices when transport is not 'raw' or 'compressed'."""
    if transport not in TRANSPORTS:
        raise ValueError("unknown image_transport %r (use %s)"
                         % (transport, " or ".join(repr(t) for t in TRANSPORTS)))
    return transport
