"""Detections -> vision_msgs/Detection2DArray (message classes only; no rospy calls)."""
from vision_msgs.msg import BoundingBox2D, Detection2D, Detection2DArray, ObjectHypothesisWithPose


def detections_to_msg(detections, header):
    """Detection2DArray for one frame: one Detection2D per boxes.Detection, with
    results[0] = its class id and score (never an empty results list: scenario code reads
    results[0]), bbox centre/size in input-image pixels, and the frame's header on the array and
    on every detection."""
    out = Detection2DArray()
    out.header = header
    for det in detections:
        d = Detection2D()
        d.header = header
        hyp = ObjectHypothesisWithPose()
        hyp.id = int(det.class_id)
        hyp.score = float(det.score)
        d.results.append(hyp)
        d.bbox = BoundingBox2D()
        d.bbox.center.x = det.center_x_px
        d.bbox.center.y = det.center_y_px
        d.bbox.size_x = det.width_px
        d.bbox.size_y = det.height_px
        out.detections.append(d)
    return out
