"""Shared by the live-tuning rostests (tune_params_node.py, tune_page_node.py)."""
from vision_msgs.msg import BoundingBox2D, Detection2D, Detection2DArray, ObjectHypothesisWithPose


def person_detection(cx_px, size_px, stamp):
    """A Detection2DArray with one person (class 1, score 0.9): a size_px square box centred at
    (cx_px, 240) in a 640x480 image, stamped `stamp`."""
    msg = Detection2DArray()
    msg.header.stamp = stamp
    det = Detection2D()
    det.header.stamp = stamp
    det.bbox = BoundingBox2D()
    det.bbox.center.x, det.bbox.center.y = cx_px, 240.0
    det.bbox.size_x = det.bbox.size_y = size_px
    hyp = ObjectHypothesisWithPose()
    hyp.id, hyp.score = 1, 0.9
    det.results = [hyp]
    msg.detections = [det]
    return msg
