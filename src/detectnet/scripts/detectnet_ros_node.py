#!/usr/bin/env python3
"""detectnet_ros_node.py (node name in launch files: detectnet): COCO object detection.

Subscribes ~input_topic (default /camera/image_raw, sensor_msgs/Image in bgr8, rgb8, bgra8,
rgba8 or mono8); publishes /detections/info (vision_msgs/Detection2DArray, one per processed
frame, with the input image's header; an empty array when nothing is seen unless
~publish_empty is false), /detections/overlay (bgr8 boxes, labels, confidences; rendered only
while someone subscribes) and ~vision_info (vision_msgs/VisionInfo, latched). The class names
are on the parameter server at ~class_labels. Frames arriving while the network is busy are
dropped (newest-only). Parameters: see config/detectnet.yaml.
"""
import sys

import rospy
from sensor_msgs.msg import Image
from vision_msgs.msg import Detection2DArray, VisionInfo

from detectnet.cfg import DetectNetConfig
from detectnet.detector import DEFAULT_MODEL, Detector
from detectnet.labels import ClassLabels
from detectnet.messages import detections_to_msg
from detectnet.overlay import draw_detections, parse_overlay_flags
from morbot_common.image_codec import array_to_image
from morbot_common.image_node import CameraFrames, run_node
from morbot_common.inference import ModelLoadError
from morbot_common.ros_params import get_param
from morbot_common.tunable import TunableParams


class DetectNetNode:
    def __init__(self):
        model_name = get_param("~model_name", DEFAULT_MODEL, str)
        model_path = get_param("~model_path", "", str)
        labels_path = get_param("~class_labels_path", "", str)
        # Live tuning (cfg/DetectNet.cfg, the one home of threshold's default): dynparam, /tune,
        # ~save_params, ~reset_params; the start values arrive through _apply_tunables.
        self.threshold = None
        self.tunables = TunableParams(DetectNetConfig, self._apply_tunables, self._read_tunables)
        self.publish_empty = get_param("~publish_empty", True, bool)
        input_topic = get_param("~input_topic", "camera/image_raw", str)
        flags_text = get_param("~overlay_flags", "box,labels,conf", str)
        self.flags, unknown = parse_overlay_flags(flags_text)
        if unknown:
            rospy.logwarn("detectnet: unknown overlay_flags token(s) %s (known: box, labels, conf, none)",
                          ", ".join(unknown))
        try:
            self.labels = ClassLabels.load(labels_path or None)
        except (IOError, OSError, ValueError) as exc:
            rospy.logfatal("detectnet: cannot read class_labels_path %s: %s", labels_path, exc)
            raise SystemExit(1)
        try:
            self.detector = Detector.create(
                model_name, model_path=model_path, backend=get_param("~backend", "auto", str),
                threads=get_param("~threads", 2, int, 0, 64), device=get_param("~device", "cpu", str),
                iou_threshold=get_param("~nms_iou", 0.6, float, 0.0, 1.0),
                max_detections=get_param("~max_detections", 100, int, 1, 10000),
                input_width=get_param("~input_width", 0, int, 0, 4096),
                input_height=get_param("~input_height", 0, int, 0, 4096),
                threshold=self.threshold)
        except (ModelLoadError, KeyError, ValueError) as exc:
            rospy.logfatal("detectnet: cannot load the detection model: %s", exc)
            raise SystemExit(1)
        model = self.detector.model
        size = self.detector.input_size_px
        rospy.loginfo("detectnet: %s (%s, %s, network input %s), %d labels, threshold %.2f, input %s, "
                      "overlay %s", model.path, model.backend, self.detector.model_name,
                      "%dx%d" % size if size else "the network's own", len(self.labels),
                      self.threshold, input_topic, ",".join(sorted(self.flags)) or "none")

        # Like the reference: labels on the parameter server, VisionInfo pointing at them.
        labels_param = rospy.resolve_name("~class_labels")
        rospy.set_param(labels_param, list(self.labels.names))
        self.info_pub = rospy.Publisher("detections/info", Detection2DArray, queue_size=2)
        self.overlay_pub = rospy.Publisher("detections/overlay", Image, queue_size=1)
        self.vision_info_pub = rospy.Publisher("~vision_info", VisionInfo, queue_size=1, latch=True)
        info = VisionInfo()
        info.header.stamp = rospy.Time.now()
        info.method = "%s (%s)" % (self.detector.model_name, model.path)
        info.database_location = labels_param
        info.database_version = 0
        self.vision_info_pub.publish(info)

        self.camera = CameraFrames("detectnet", input_topic, self.on_frame, self.on_bad_frame,
                                   cpu_affinity=getattr(model, "cores", None))

    def _read_tunables(self):
        return {"threshold": self.threshold}

    def _apply_tunables(self, values):
        self.threshold = values["threshold"]

    def on_bad_frame(self, msg):
        # Nothing can be seen in an unreadable frame: consumers stop rather than act on old news.
        if self.publish_empty:
            self.info_pub.publish(detections_to_msg([], msg.header))

    def on_frame(self, msg, bgr):
        """Worker thread: one decoded frame in, one Detection2DArray out."""
        try:
            detections = self.detector.detect(bgr, self.threshold)
        except Exception as exc:  # a model that fails on one frame must not stop the node
            self.camera.log_frame_failure(bgr, exc)
            detections = []
        if detections or self.publish_empty:
            self.info_pub.publish(detections_to_msg(detections, msg.header))
        if self.overlay_pub.get_num_connections() > 0:
            overlay = draw_detections(bgr, detections, self.labels, self.flags)
            self.overlay_pub.publish(array_to_image(overlay, stamp=msg.header.stamp,
                                                    frame_id=msg.header.frame_id))


def main():
    return run_node("detectnet", DetectNetNode)


if __name__ == "__main__":
    sys.exit(main())
