"""Raw and compressed camera topics in rospy, under image_transport's names.

Publishing (camera_publisher, sim_bot):
    pub = CameraImagePublisher("camera/image_raw", jpeg_quality=80)
    if pub.wanted(): pub.publish(bgr, stamp, frame_id)
publishes sensor_msgs/Image on the topic and sensor_msgs/CompressedImage (JPEG) on
`<topic>/compressed`, each only while it has subscribers: nobody pays for a JPEG nobody reads.

Subscribing (the perception and line nodes):
    transport = read_transport_param()                  # ~image_transport: raw | compressed
    sub = subscribe_frames(base_topic, transport, callback)
    bgr = frame_to_bgr(msg)                             # Image or CompressedImage -> BGR array
frame_to_bgr raises FrameError (a ValueError with a one-line text) for every bad frame: an
unsupported raw encoding, inconsistent sizes, an empty CompressedImage, an unknown `format`,
corrupt JPEG data.
Raw frames arrive as ImageView, a sensor_msgs/Image whose data is a view of the received message
(no copy of the pixels). Both ends tell glibc to keep frame-sized buffers in its heap
(morbot_common.image_wire.keep_large_buffers) before rospy allocates any for them.
"""
import struct

import rospy
from sensor_msgs.msg import CompressedImage, Image

from morbot_common.compressed import (DEFAULT_JPEG_QUALITY, CompressedImageError,
                                      array_to_compressed, check_transport, decode_compressed,
                                      transport_topic)
from morbot_common.image_codec import BadImage, UnsupportedEncoding, array_to_image, image_to_bgr
from morbot_common.image_wire import keep_large_buffers, split_image

# rospy's default 64 kB receive buffer would queue a 900 kB frame in pieces, i.e. old frames.
IMAGE_BUFF_SIZE_BYTES = 2 ** 24
FRAME_ERRORS = (UnsupportedEncoding, BadImage, CompressedImageError)
_DATA_LENGTH = struct.Struct("<I")


class ImageView(Image):
    """sensor_msgs/Image whose data is a memoryview of the received message, not a copy of it.

    Same type and md5sum as sensor_msgs/Image on the wire; it can be published again."""

    __slots__ = ()

    def deserialize(self, buff):
        (self.header.seq, secs, nsecs, self.header.frame_id, self.height, self.width,
         self.encoding, self.is_bigendian, self.step, self.data) = split_image(buff)
        self.header.stamp = rospy.Time(secs, nsecs)
        return self

    def serialize(self, buff):
        view = self.data
        if not isinstance(view, memoryview):
            return Image.serialize(self, buff)
        self.data = b""
        try:  # data is the last field: every other field as genpy writes it, then the view
            Image.serialize(self, buff)
        finally:
            self.data = view
        buff.seek(-_DATA_LENGTH.size, 1)
        buff.write(_DATA_LENGTH.pack(len(view)))
        buff.write(view)


def frame_to_bgr(msg):
    """sensor_msgs/Image or sensor_msgs/CompressedImage -> contiguous BGR uint8 array.

    Raises one of FRAME_ERRORS (all ValueError) when the frame cannot be used."""
    if hasattr(msg, "format") and not hasattr(msg, "encoding"):
        return decode_compressed(msg)
    return image_to_bgr(msg)


def read_transport_param(name="~image_transport", default="raw"):
    """~image_transport as 'raw' or 'compressed'; anything else: one warning and `default`."""
    value = str(rospy.get_param(name, default)).strip().lower()
    try:
        return check_transport(value)
    except ValueError as exc:
        rospy.logwarn("parameter %s: %s; using %r", rospy.resolve_name(name), exc, default)
        return default


def subscribe_frames(base_topic, transport, callback, queue_size=1):
    """A newest-frame Subscriber of base_topic (raw) or base_topic/compressed (compressed).

    The base name is resolved first (namespace and remappings), as image_transport does: a
    remapped `camera/image_raw:=/front/image_raw` reads /front/image_raw/compressed."""
    topic = transport_topic(rospy.resolve_name(base_topic), transport)
    keep_large_buffers()
    msg_type = CompressedImage if transport == "compressed" else ImageView
    return rospy.Subscriber(topic, msg_type, callback, queue_size=queue_size,
                            buff_size=IMAGE_BUFF_SIZE_BYTES, tcp_nodelay=True)


class CameraImagePublisher:
    """A camera's Image topic and its `<topic>/compressed` JPEG twin, each encoded on demand."""

    def __init__(self, topic, jpeg_quality=DEFAULT_JPEG_QUALITY, queue_size=1):
        self.jpeg_quality = int(jpeg_quality)
        keep_large_buffers()
        self.raw = rospy.Publisher(topic, Image, queue_size=queue_size)
        self.compressed = rospy.Publisher(transport_topic(self.raw.resolved_name, "compressed"),
                                          CompressedImage, queue_size=queue_size)

    @property
    def resolved_name(self):
        return self.raw.resolved_name

    def wanted(self):
        """True while anyone subscribes to either topic (a frame is worth making)."""
        return self.raw.get_num_connections() > 0 or self.compressed.get_num_connections() > 0

    def publish(self, bgr, stamp, frame_id, always_raw=False):
        """Publishes bgr (h, w, 3 uint8) where someone listens; always_raw: raw regardless."""
        if always_raw or self.raw.get_num_connections() > 0:
            self.raw.publish(array_to_image(bgr, "bgr8", stamp=stamp, frame_id=frame_id))
        if self.compressed.get_num_connections() > 0:
            self.compressed.publish(array_to_compressed(bgr, self.jpeg_quality, stamp=stamp,
                                                        frame_id=frame_id))

    def unregister(self):
        self.raw.unregister()
        self.compressed.unregister()
