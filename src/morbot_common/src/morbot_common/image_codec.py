"""sensor_msgs/Image <-> numpy conversions, written once for every node of the workspace.

Decoding accepts what cameras and our nodes send (bgr8, rgb8, bgra8, rgba8, mono8 and their
8UC1/8UC3/8UC4 aliases) and returns a contiguous BGR uint8 array of shape (height, width, 3).
Anything else raises UnsupportedEncoding; a message whose size fields do not match its data
raises BadImage. Both are ValueError subclasses whose text is fit for a log line.
"""
import numpy as np

# encoding -> (channels, code that turns it into BGR, None when already BGR)
_DECODERS = {
    "bgr8": (3, None),
    "8UC3": (3, None),
    "rgb8": (3, "rgb"),
    "bgra8": (4, "bgra"),
    "8UC4": (4, "bgra"),
    "rgba8": (4, "rgba"),
    "mono8": (1, "mono"),
    "8UC1": (1, "mono"),
}
SUPPORTED_ENCODINGS = tuple(_DECODERS)


class UnsupportedEncoding(ValueError):
    """The image encoding is not one of SUPPORTED_ENCODINGS."""


class BadImage(ValueError):
    """The image message is empty or its size fields disagree with its data."""


def image_to_array(msg):
    """Returns the image as an (h, w, channels) uint8 view of msg.data, without conversion."""
    encoding = msg.encoding
    if encoding not in _DECODERS:
        raise UnsupportedEncoding(
            "unsupported image encoding %r (supported: %s)" % (encoding, ", ".join(SUPPORTED_ENCODINGS)))
    channels = _DECODERS[encoding][0]
    h, w, step = int(msg.height), int(msg.width), int(msg.step)
    if h <= 0 or w <= 0:
        raise BadImage("empty image (%dx%d)" % (w, h))
    row_bytes = w * channels
    if step < row_bytes:
        raise BadImage("image step %d is smaller than width*channels = %d" % (step, row_bytes))
    data = msg.data
    if len(data) < step * h:
        raise BadImage("image data has %d bytes, %dx%d with step %d needs %d"
                       % (len(data), w, h, step, step * h))
    buf = np.frombuffer(data, dtype=np.uint8, count=step * h).reshape(h, step)
    return buf[:, :row_bytes].reshape(h, w, channels)


def image_to_bgr(msg):
    """Decodes a sensor_msgs/Image (or anything with its fields) into a BGR uint8 array."""
    arr = image_to_array(msg)
    code = _DECODERS[msg.encoding][1]
    if code is None:
        return np.ascontiguousarray(arr)
    if code == "rgb":
        return np.ascontiguousarray(arr[:, :, ::-1])
    if code == "bgra":
        return np.ascontiguousarray(arr[:, :, :3])
    if code == "rgba":
        return np.ascontiguousarray(arr[:, :, 2::-1])
    return np.ascontiguousarray(np.repeat(arr, 3, axis=2))  # mono


def array_to_image(array, encoding=None, stamp=None, frame_id=""):
    """Builds a sensor_msgs/Image from a uint8 array: (h, w, 3) -> bgr8, (h, w) -> mono8."""
    from sensor_msgs.msg import Image  # local import: the decoder above needs no ROS

    arr = np.ascontiguousarray(array)
    if arr.dtype != np.uint8:
        raise ValueError("only uint8 images are encoded, got %s" % arr.dtype)
    if arr.ndim == 2:
        channels, default = 1, "mono8"
    elif arr.ndim == 3 and arr.shape[2] in (1, 3, 4):
        channels = arr.shape[2]
        default = {1: "mono8", 3: "bgr8", 4: "bgra8"}[channels]
    else:
        raise ValueError("cannot encode an image of shape %s" % (arr.shape,))
    msg = Image()
    if stamp is not None:
        msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    msg.height, msg.width = int(arr.shape[0]), int(arr.shape[1])
    msg.encoding = encoding or default
    msg.is_bigendian = 0
    msg.step = msg.width * channels
    msg.data = arr.tobytes()
    return msg
