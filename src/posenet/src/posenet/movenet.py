"""Decoding MoveNet outputs into people in input-image pixels (ROS-free).

MoveNet MultiPose returns one tensor [1, 6, 56]: per candidate person 17 x (y, x, score) with y, x
normalised to the network input (0..1 over its height/width), then the person box (ymin, xmin,
ymax, xmax, normalised the same way) and the person score. MoveNet SinglePose (Lightning,
Thunder) returns [1, 1, 17, 3] of (y, x, score) and no box: the box is made from the confident
keypoints and the score is their mean.

The network sees a letterboxed copy of the frame (morbot_common.inference.letterbox): the
normalised coordinates are turned into letterbox pixels, then mapped back with the scale and
padding, and clipped to the frame.
"""
import numpy as np

from posenet.keypoints import NUM_COCO_KEYPOINTS, add_neck
from posenet.people import Person

MULTIPOSE_VALUES = NUM_COCO_KEYPOINTS * 3 + 5   # 56


class OutputFormatError(ValueError):
    """The model's output does not have a MoveNet layout."""


def find_pose_output(outputs):
    """Returns ('multi', array (N, 56)) or ('single', array (17, 3)) from the model outputs."""
    for out in outputs:
        arr = np.asarray(out)
        if arr.ndim >= 2 and arr.shape[-1] == MULTIPOSE_VALUES:
            return "multi", arr.reshape(-1, MULTIPOSE_VALUES)
        if arr.ndim >= 2 and arr.shape[-2:] == (NUM_COCO_KEYPOINTS, 3):
            return "single", arr.reshape(-1, NUM_COCO_KEYPOINTS, 3)[0]
    shapes = [tuple(np.asarray(o).shape) for o in outputs]
    raise OutputFormatError("model outputs %s are not MoveNet's [1, 6, 56] (multipose) or "
                            "[1, 1, 17, 3] (singlepose)" % shapes)


def _to_image_px(y_norm, x_norm, net_w_px, net_h_px, scale, pad_x_px, pad_y_px, image_w_px, image_h_px):
    x = (np.asarray(x_norm, dtype=np.float64) * net_w_px - pad_x_px) / scale
    y = (np.asarray(y_norm, dtype=np.float64) * net_h_px - pad_y_px) / scale
    return np.clip(x, 0.0, image_w_px - 1.0), np.clip(y, 0.0, image_h_px - 1.0)


def decode_movenet(outputs, net_size_wh, letterbox, image_size_wh, keypoint_threshold,
                   person_threshold):
    """MoveNet outputs -> list of Person (unsorted), in input-image pixels.

    net_size_wh: (width, height) of the network input in pixels.
    letterbox: (scale, pad_x_px, pad_y_px) used to make the network input from the frame.
    image_size_wh: (width, height) of the frame in pixels.
    keypoint_threshold: keypoint score needed for the neck's shoulders (0..1).
    person_threshold: candidates whose person score is below it are dropped (0..1).
    Non-finite values in the output never reach a Person: such keypoints get score 0.
    """
    kind, arr = find_pose_output(outputs)
    net_w, net_h = net_size_wh
    scale, pad_x, pad_y = letterbox
    img_w, img_h = image_size_wh
    people = []
    if kind == "multi":
        # Most of the 6 candidates are empty: drop them before any per-person work.
        person_scores = arr[:, NUM_COCO_KEYPOINTS * 3 + 4]
        rows = arr[np.isfinite(person_scores) & (person_scores >= person_threshold)]
    else:
        rows = [None]
    for row in rows:
        if kind == "multi":
            kps = row[:NUM_COCO_KEYPOINTS * 3].reshape(NUM_COCO_KEYPOINTS, 3).astype(np.float64)
            ymin, xmin, ymax, xmax, score = [float(v) for v in row[NUM_COCO_KEYPOINTS * 3:]]
        else:
            kps = arr.astype(np.float64)
            ymin = xmin = ymax = xmax = None
            score = None
        kp_scores = np.where(np.isfinite(kps).all(axis=1), kps[:, 2], 0.0)
        kp_scores = np.clip(np.nan_to_num(kp_scores), 0.0, 1.0)
        ys = np.nan_to_num(kps[:, 0])
        xs = np.nan_to_num(kps[:, 1])
        px, py = _to_image_px(ys, xs, net_w, net_h, scale, pad_x, pad_y, img_w, img_h)
        if score is None:  # single pose: overall score from its confident keypoints
            good = kp_scores >= keypoint_threshold
            score = float(kp_scores[good].mean()) if good.any() else 0.0
            if good.any():
                box = (px[good].min(), py[good].min(), px[good].max(), py[good].max())
            else:
                box = (0.0, 0.0, 0.0, 0.0)
        else:
            if not np.isfinite([ymin, xmin, ymax, xmax, score]).all():
                continue
            bx, by = _to_image_px([ymin, ymax], [xmin, xmax], net_w, net_h, scale, pad_x, pad_y,
                                  img_w, img_h)
            box = (bx[0], by[0], bx[1], by[1])
        if not np.isfinite(score) or score < person_threshold:
            continue
        points, scores18 = add_neck(np.stack([px, py], axis=1), kp_scores, keypoint_threshold)
        people.append(Person(points, scores18, box, min(max(score, 0.0), 1.0)))
    return people
