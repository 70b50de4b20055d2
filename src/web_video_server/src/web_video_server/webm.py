"""VP8 in a live WebM stream, for `type=vp8` (no ROS here).

The encoder is libvpx through PyAV (the `av` package, whose wheels carry libvpx); without `av`
the type is not offered. The WebM container is written here, byte by byte (EBML): a header with
one video track, then one small Cluster per frame. The encoded frames are shared by every viewer
of a stream; each viewer gets its own header and its own timestamps (from its first frame, a
keyframe), so a viewer can join at any keyframe.
"""
import fractions
import importlib.util
import struct

# vp8 is served only where PyAV is installed (else a 404 that says so). It is imported with the
# first encoder, not here: its libraries cost ~25 MB of RSS that a server without vp8 viewers
# does not need.
HAVE_AV = importlib.util.find_spec("av") is not None

CONTENT_TYPE = "video/webm"
UNKNOWN_SIZE = b"\x01\xff\xff\xff\xff\xff\xff\xff"


def _size(n):
    for length in range(1, 9):
        if n < (1 << (7 * length)) - 1:
            return ((1 << (7 * length)) | n).to_bytes(length, "big")
    raise ValueError("EBML element too large")


def _id(element_id):
    return element_id.to_bytes((element_id.bit_length() + 7) // 8, "big")


def element(element_id, payload):
    return _id(element_id) + _size(len(payload)) + payload


def uint(element_id, value):
    return element(element_id, value.to_bytes(max(1, (value.bit_length() + 7) // 8), "big"))


def string(element_id, text):
    return element(element_id, text.encode("ascii"))


def header(width, height):
    """EBML header + Segment of unknown size (live) + Info + Tracks with one VP8 video track."""
    ebml = element(0x1A45DFA3, uint(0x4286, 1) + uint(0x42F7, 1) + uint(0x42F2, 4) + uint(0x42F3, 8)
                   + string(0x4282, "webm") + uint(0x4287, 2) + uint(0x4285, 2))
    info = element(0x1549A966, uint(0x2AD7B1, 1000000)  # timestamps in ms
                   + string(0x4D80, "web_video_server") + string(0x5741, "web_video_server"))
    video = element(0xE0, uint(0xB0, width) + uint(0xBA, height))
    track = element(0xAE, uint(0xD7, 1) + uint(0x73C5, 1) + uint(0x83, 1) + string(0x86, "V_VP8")
                    + uint(0x9C, 0) + video)
    return ebml + _id(0x18538067) + UNKNOWN_SIZE + info + element(0x1654AE6B, track)


def cluster(timestamp_ms, frame, keyframe):
    """One Cluster holding one SimpleBlock of track 1."""
    block = b"\x81" + struct.pack(">hB", 0, 0x80 if keyframe else 0) + frame
    return element(0x1F43B675, uint(0xE7, max(0, int(timestamp_ms))) + element(0xA3, block))


class Vp8Encoder:
    """BGR frames -> VP8 frames (bytes, keyframe) with libvpx in real-time mode.

    bitrate in bits/s; a keyframe every gop frames and whenever force_key is set (a new viewer).
    """

    def __init__(self, width, height, bitrate=1000000, gop=30):
        if not HAVE_AV:
            raise RuntimeError("type=vp8 needs the Python package av")
        import av

        self._av = av
        self.width, self.height = width, height
        ctx = av.CodecContext.create("libvpx", "w")
        ctx.width, ctx.height = width, height
        ctx.pix_fmt = "yuv420p"
        ctx.time_base = fractions.Fraction(1, 1000)
        ctx.framerate = fractions.Fraction(30, 1)
        ctx.bit_rate = int(bitrate)
        ctx.gop_size = gop
        # Real-time mode, no look-ahead (no added latency), one thread (measured: ~3 ms per
        # 640x480 frame here; libvpx's own threading was far slower on a loaded 2-core PC).
        ctx.options = {"deadline": "realtime", "cpu-used": "8", "lag-in-frames": "0", "threads": "1"}
        self.ctx = ctx
        self.pts = 0
        self.force_key = True

    def encode(self, bgr, pts_ms):
        """Returns [(frame bytes, keyframe)] (usually one)."""
        av = self._av
        frame = av.VideoFrame.from_ndarray(bgr, format="bgr24").reformat(format="yuv420p")
        self.pts = max(self.pts + 1, int(pts_ms))
        frame.pts = self.pts
        if self.force_key:
            frame.pict_type = av.video.frame.PictureType.I
            self.force_key = False
        return [(bytes(p), bool(p.is_keyframe)) for p in self.ctx.encode(frame)]
