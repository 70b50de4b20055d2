"""Detections as plain data, box overlap and non-maximum suppression (numpy only, no ROS)."""
import collections

import numpy as np


class Detection(collections.namedtuple("Detection", "class_id score x1 y1 x2 y2")):
    """One detected object: class_id from the SSD COCO list (1 = person), score in 0..1, box
    corners in input-image pixels (x to the right, y down)."""

    __slots__ = ()

    @property
    def center_x_px(self):
        return 0.5 * (self.x1 + self.x2)

    @property
    def center_y_px(self):
        return 0.5 * (self.y1 + self.y2)

    @property
    def width_px(self):
        return self.x2 - self.x1

    @property
    def height_px(self):
        return self.y2 - self.y1


def iou(box_a, box_b):
    """Intersection over union of two x1, y1, x2, y2 boxes (0 when either is empty)."""
    ax1, ay1, ax2, ay2 = [float(v) for v in box_a]
    bx1, by1, bx2, by2 = [float(v) for v in box_b]
    iw = max(0.0, min(ax2, bx2) - max(ax1, bx1))
    ih = max(0.0, min(ay2, by2) - max(ay1, by1))
    inter = iw * ih
    union = max(0.0, ax2 - ax1) * max(0.0, ay2 - ay1) + max(0.0, bx2 - bx1) * max(0.0, by2 - by1) - inter
    return inter / union if union > 0 else 0.0


def nms(boxes, scores, iou_threshold):
    """Greedy non-maximum suppression.

    boxes (N, 4) x1, y1, x2, y2; scores (N,). Returns the indices kept, best score first: a box is
    dropped when it overlaps an already kept one by IoU > iou_threshold.
    """
    boxes = np.asarray(boxes, dtype=np.float64).reshape(-1, 4)
    scores = np.asarray(scores, dtype=np.float64).reshape(-1)
    if boxes.shape[0] == 0:
        return np.zeros(0, dtype=np.int64)
    x1, y1, x2, y2 = boxes.T
    areas = np.clip(x2 - x1, 0, None) * np.clip(y2 - y1, 0, None)
    order = np.argsort(-scores, kind="stable")
    keep = []
    while order.size:
        i = order[0]
        keep.append(i)
        rest = order[1:]
        iw = np.clip(np.minimum(x2[i], x2[rest]) - np.maximum(x1[i], x1[rest]), 0, None)
        ih = np.clip(np.minimum(y2[i], y2[rest]) - np.maximum(y1[i], y1[rest]), 0, None)
        inter = iw * ih
        union = areas[i] + areas[rest] - inter
        overlap = np.where(union > 0, inter / np.where(union > 0, union, 1.0), 0.0)
        order = rest[overlap <= iou_threshold]
    return np.asarray(keep, dtype=np.int64)


def batched_nms(boxes, scores, class_ids, iou_threshold):
    """Per-class NMS: boxes of different classes never suppress each other.
    Returns kept indices, best score first."""
    boxes = np.asarray(boxes, dtype=np.float64).reshape(-1, 4)
    class_ids = np.asarray(class_ids).reshape(-1)
    if boxes.shape[0] == 0:
        return np.zeros(0, dtype=np.int64)
    # Shift each class into its own region of the plane so one NMS pass handles all classes.
    span = float(max(boxes.max(), 0.0)) + 1.0
    offsets = (class_ids.astype(np.float64) * span)[:, None]
    return nms(boxes + offsets, scores, iou_threshold)
