"""morbot_common.image_wire: camera frames are read without a copy of their pixels, and glibc
keeps frame-sized buffers in its heap instead of mapping fresh pages for each one."""
import io
import os
import struct
import subprocess
import sys

import numpy as np
import pytest
import rospy
from sensor_msgs.msg import Image

from morbot_common.image_wire import split_image


def serialized(height, width, encoding, step, frame_id="camera", seq=7, stamp=(12, 345)):
    msg = Image(height=height, width=width, encoding=encoding, step=step, is_bigendian=0,
                data=(np.arange(step * height) % 251).astype(np.uint8).tobytes())
    msg.header.seq, msg.header.frame_id = seq, frame_id
    msg.header.stamp = rospy.Time(*stamp)
    buf = io.BytesIO()
    msg.serialize(buf)
    return buf.getvalue()


@pytest.mark.parametrize("height,width,encoding,step,frame_id", [
    (480, 640, "bgr8", 1920, "camera"),
    (3, 5, "mono8", 8, "käfer/optical"),  # row padding, a frame id that is not ASCII
    (2, 2, "32FC1", 8, ""),
])
def test_split_image_reads_what_genpy_reads(height, width, encoding, step, frame_id):
    buff = serialized(height, width, encoding, step, frame_id)
    ref = Image().deserialize(buff)
    (seq, secs, nsecs, fid, h, w, enc, big, st, data) = split_image(buff)
    assert (seq, secs, nsecs, fid) == (ref.header.seq, ref.header.stamp.secs, ref.header.stamp.nsecs,
                                       ref.header.frame_id)
    assert (h, w, enc, big, st) == (ref.height, ref.width, ref.encoding, ref.is_bigendian, ref.step)
    assert bytes(data) == ref.data and len(data) == step * height
    assert isinstance(data, memoryview) and data.obj is buff  # the message's bytes, not a copy


def test_a_message_cut_short_is_an_error():
    buff = serialized(4, 4, "bgr8", 12)
    for cut in (10, 30, len(buff) - 1):
        with pytest.raises((ValueError, struct.error)):
            split_image(buff[:cut])


_IN_HEAP = """
import ctypes, sys
sys.path[:0] = %r
from morbot_common.image_wire import keep_large_buffers
if sys.argv[1] == "keep":
    assert keep_large_buffers()
buffers = [bytearray(4 * 1024 * 1024) for _ in range(3)]
heap = [line.split()[0].split("-") for line in open("/proc/self/maps") if line.rstrip().endswith("[heap]")]
lo, hi = int(heap[0][0], 16), int(heap[0][1], 16)
addresses = [ctypes.addressof((ctypes.c_char * len(b)).from_buffer(b)) for b in buffers]
print(sum(lo <= a < hi for a in addresses))
"""


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc/self/maps (Linux)")
def test_keep_large_buffers_serves_frame_sized_buffers_from_the_heap():
    code = _IN_HEAP % (sys.path,)
    env = dict((k, v) for k, v in os.environ.items() if not k.startswith(("MALLOC_", "GLIBC_TUNABLES")))
    counts = {}
    for mode in ("default", "keep"):
        out = subprocess.run([sys.executable, "-c", code, mode], check=True, stdout=subprocess.PIPE,
                             env=env)
        counts[mode] = int(out.stdout)
    # glibc's default maps each 4 MiB buffer on its own; afterwards all three lie in the heap.
    assert counts == {"default": 0, "keep": 3}


def test_an_image_view_decodes_and_publishes_like_a_sensor_msgs_image():
    from morbot_common.transport import ImageView, frame_to_bgr
    buff = serialized(480, 640, "bgr8", 1920)
    ref, view = Image().deserialize(buff), ImageView().deserialize(buff)
    assert isinstance(view.data, memoryview) and view.header.stamp == ref.header.stamp
    assert (frame_to_bgr(view) == frame_to_bgr(ref)).all()
    again = io.BytesIO()
    view.serialize(again)  # a node may publish what it received
    assert again.getvalue() == buff and ImageView._md5sum == Image._md5sum
