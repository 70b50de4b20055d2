"""Detections as plain data, box overlap and non-maximum suppression (OpenCV's), no ROS."""
import collections

import cv2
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


def _xywh(boxes):
    """(N, 4) x1, y1, x2, y2 -> (N, 4) x, y, width, height, the box layout of OpenCV's NMS."""
    boxes = np.asarray(boxes, dtype=np.float64).reshape(-1, 4)
    return np.concatenate([boxes[:, :2], boxes[:, 2:] - boxes[:, :2]], axis=1)


def _as_indices(kept):
    return np.asarray(kept, dtype=np.int64).reshape(-1)


def nms(boxes, scores, iou_threshold):
    """Greedy non-maximum suppression (OpenCV's cv2.dnn.NMSBoxes).

    boxes (N, 4) x1, y1, x2, y2; scores (N,) in 0..1 (a score of 0 is never kept). Returns the
    indices kept, best score first: a box is dropped when it overlaps an already kept one by
    IoU > iou_threshold.
    """
    xywh = _xywh(boxes)
    if xywh.shape[0] == 0:
        return np.zeros(0, dtype=np.int64)
    scores = np.asarray(scores, dtype=np.float32).reshape(-1)
    return _as_indices(cv2.dnn.NMSBoxes(xywh, scores, 0.0, float(iou_threshold)))


def batched_nms(boxes, scores, class_ids, iou_threshold):
    """Per-class NMS (OpenCV's cv2.dnn.NMSBoxesBatched): boxes of different classes never
    suppress each other. Returns kept indices, best score first."""
    xywh = _xywh(boxes)
    if xywh.shape[0] == 0:
        return np.zeros(0, dtype=np.int64)
    scores = np.asarray(scores, dtype=np.float32).reshape(-1)
    class_ids = np.asarray(class_ids, dtype=np.int32).reshape(-1)
    return _as_indices(cv2.dnn.NMSBoxesBatched(xywh, scores, class_ids, 0.0, float(iou_threshold)))
