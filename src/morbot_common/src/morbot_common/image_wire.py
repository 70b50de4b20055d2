"""Moving camera frames through rospy cheaply (standard library only, no ROS here).

A 640x480 bgr8 frame is 0.9 MB, 30 times a second. Two costs of sending and receiving it in
Python are avoidable:
- glibc serves each buffer of that size with a fresh mmap (its threshold starts at 128 KiB), so
  every frame sent or received faults in new zeroed pages, and the kernel time of that is
  larger than the JPEG encode of the frame. keep_large_buffers() makes glibc keep such buffers
  in its heap and reuse them. morbot_common.transport calls it for every camera publisher and
  raw frame subscription, web_video_server at its start.
- rospy's generated sensor_msgs/Image.deserialize copies the pixel data out of the received
  message once more; split_image() reads the fields and leaves the data a view of the message
  (morbot_common.transport.ImageView, the message class of every raw frame subscription).
"""
import ctypes
import struct

M_TRIM_THRESHOLD, M_MMAP_THRESHOLD = -1, -3  # malloc.h
# rospy's receive buffer for image topics is 16 MiB: buffers below this stay in the heap. It is
# the most glibc accepts on 64-bit systems; where it is refused (32-bit), nothing changes.
MMAP_THRESHOLD_BYTES = 32 * 1024 * 1024
TRIM_THRESHOLD_BYTES = 64 * 1024 * 1024

_U32 = struct.Struct("<I")
_HEAD = struct.Struct("<3I")  # header.seq, stamp.secs, stamp.nsecs
_SIZE = struct.Struct("<2I")  # height, width
_STEP = struct.Struct("<BI")  # is_bigendian, step


def keep_large_buffers():
    """Tells glibc's malloc to serve buffers up to MMAP_THRESHOLD_BYTES from its heap and not to
    hand freed heap memory back to the kernel before TRIM_THRESHOLD_BYTES are free. True when
    both took effect (glibc); False elsewhere (another C library), where nothing changed."""
    try:
        mallopt = ctypes.CDLL(None).mallopt
    except (OSError, AttributeError):
        return False
    mallopt.argtypes, mallopt.restype = (ctypes.c_int, ctypes.c_int), ctypes.c_int
    return (mallopt(M_MMAP_THRESHOLD, MMAP_THRESHOLD_BYTES) == 1
            and mallopt(M_TRIM_THRESHOLD, TRIM_THRESHOLD_BYTES) == 1)


def _string(buff, pos):
    (n,) = _U32.unpack_from(buff, pos)
    end = pos + 4 + n
    if end > len(buff):
        raise ValueError("a string of %d bytes runs past the %d-byte message" % (n, len(buff)))
    return bytes(buff[pos + 4:end]).decode("utf-8", "replace"), end


def split_image(buff):
    """The fields of a serialized sensor_msgs/Image: (seq, secs, nsecs, frame_id, height, width,
    encoding, is_bigendian, step, data), data a memoryview of buff (not copied). Raises
    ValueError (or struct.error) for a message that is cut short."""
    seq, secs, nsecs = _HEAD.unpack_from(buff, 0)
    frame_id, pos = _string(buff, 12)
    height, width = _SIZE.unpack_from(buff, pos)
    encoding, pos = _string(buff, pos + 8)
    is_bigendian, step = _STEP.unpack_from(buff, pos)
    (n,) = _U32.unpack_from(buff, pos + 5)
    start = pos + 9
    if start + n > len(buff):
        raise ValueError("image data of %d bytes runs past the %d-byte message" % (n, len(buff)))
    return (seq, secs, nsecs, frame_id, height, width, encoding, is_bigendian, step,
            memoryview(buff)[start:start + n])
