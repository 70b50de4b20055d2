"""NanoDet pre-processing and output decoding (numpy + OpenCV, no ROS).

NanoDet (RangiLyu/nanodet) is an anchor-free detector with a GFL head. For each feature level
(strides 8, 16, 32 on a 416x416 input: 52², 26², 13² cells, row-major; a W x H input, both
multiples of 32, has W/s x H/s cells) it gives
  - class scores [1, N, C] (sigmoided, 0..1), C = 80 COCO classes;
  - box distances [1, N, 4·(R+1)]: for the left, top, right and bottom edges, R+1 logits over the
    bins 0..R (R = 10 for NanoDet-g); the distance is the softmax expectation of the bin index,
    times the stride, from the cell centre ((col + 0.5)·stride, (row + 0.5)·stride).
This module turns those into boxes in input-image pixels with per-class NMS.

Exports with one tensor per level ([1, N, C + 4(R+1)]) or one tensor for all levels
([1, ΣN, C + 4(R+1)]) are recognised too, so a user's own NanoDet ONNX/TorchScript file works.
"""
import functools
import math

import numpy as np

import cv2

from morbot_common.inference import letterbox_params, size_wh as input_wh, unletterbox_boxes

from .boxes import Detection, batched_nms

# NanoDet's training normalisation, per BGR channel (the network takes BGR like OpenCV).
MEAN_BGR = np.array([103.53, 116.28, 123.675], dtype=np.float32)
STD_BGR = np.array([57.375, 57.12, 58.395], dtype=np.float32)
STRIDES = (8, 16, 32)


def preprocess(image_bgr, input_size_px=416):
    """Letterboxes a BGR uint8 image (h, w, 3) into the network's input and normalises it.

    input_size_px: S for a square S x S input, or (width, height) for a rectangular one (a 4:3
    input takes a 4:3 camera frame without padding).
    Returns (blob float32 [1, 3, H, W], (scale, pad_x_px, pad_y_px)); the geometry is that of
    morbot_common.inference.letterbox (centred, black padding as in NanoDet's own pipeline).
    Written as one resize and one normalising copy into the blob: at 640x480 it costs ~1-2 ms,
    small next to the network.
    """
    if image_bgr is None or image_bgr.ndim != 3 or image_bgr.shape[2] != 3 or image_bgr.size == 0:
        raise ValueError("NanoDet needs a BGR image (h, w, 3), got shape %s"
                         % (None if image_bgr is None else image_bgr.shape,))
    h, w = image_bgr.shape[:2]
    in_w, in_h = input_wh(input_size_px)
    scale, pad_x, pad_y, new_w, new_h = letterbox_params(w, h, (in_w, in_h))
    # Bilinear: a 0.65x downscale loses nothing the detector needs, and INTER_AREA costs 8x more.
    resized = image_bgr if (new_w, new_h) == (w, h) else cv2.resize(
        image_bgr, (new_w, new_h), interpolation=cv2.INTER_LINEAR)
    blob = np.empty((1, 3, in_h, in_w), np.float32)
    blob[0] = (-MEAN_BGR / STD_BGR)[:, None, None]  # black padding, normalised
    for c in range(3):  # per channel: numpy broadcasting over a last axis of 3 is 3x slower
        plane = blob[0, c, pad_y:pad_y + new_h, pad_x:pad_x + new_w]
        np.subtract(resized[:, :, c], MEAN_BGR[c], out=plane, casting="unsafe")
        plane *= 1.0 / STD_BGR[c]
    return blob, (scale, pad_x, pad_y)


def level_cells(input_size_px, stride):
    """(columns, rows) of the cells of one level for an input of S or (width, height) pixels."""
    in_w, in_h = input_wh(input_size_px)
    return int(math.ceil(in_w / float(stride))), int(math.ceil(in_h / float(stride)))


@functools.lru_cache(maxsize=16)
def cell_centres(input_size_px, stride):
    """(N, 2) x, y centres in input pixels of the cells of one level, row-major."""
    cols, rows = level_cells(input_size_px, stride)
    ys, xs = np.mgrid[0:rows, 0:cols]
    centres = np.stack([(xs.ravel() + 0.5) * stride, (ys.ravel() + 0.5) * stride], axis=1).astype(np.float32)
    centres.flags.writeable = False  # cached and shared between calls
    return centres


def distribution_to_distance(logits, reg_max):
    """(N, 4·(reg_max+1)) bin logits -> (N, 4) distances in bins (softmax expectation)."""
    n = logits.shape[0]
    x = logits.reshape(n, 4, reg_max + 1).astype(np.float32)
    x = x - x.max(axis=2, keepdims=True)  # stable softmax
    e = np.exp(x)
    prob = e / e.sum(axis=2, keepdims=True)
    return prob @ np.arange(reg_max + 1, dtype=np.float32)


def split_outputs(outputs, num_classes, input_size_px, strides=STRIDES):
    """Groups raw model outputs into [(stride, cls (N, C), box (N, 4(R+1)))] per level.

    Accepts separate class/box tensors per level (the shipped model), a concatenated tensor per
    level, or one concatenated tensor for all levels. Levels are identified by their cell count.
    Raises ValueError for outputs that do not look like NanoDet's.
    """
    arrays = [np.asarray(o).reshape(-1, np.asarray(o).shape[-1]) for o in outputs]
    by_count = {}
    for stride in strides:
        cols, rows = level_cells(input_size_px, stride)
        by_count[cols * rows] = stride
    per_level = {}
    for arr in arrays:
        n, width = arr.shape
        if n in by_count:
            per_level.setdefault(by_count[n], []).append(arr)
        elif n == sum(by_count) and width > num_classes:
            start = 0  # all levels concatenated, in stride order, class scores first
            for stride in sorted(by_count.values()):
                cols, rows = level_cells(input_size_px, stride)
                cells = cols * rows
                per_level.setdefault(stride, []).append(arr[start:start + cells])
                start += cells
        else:
            raise ValueError("unexpected NanoDet output with %d rows (levels of a %dx%d px input have %s)"
                             % ((n,) + input_wh(input_size_px) + (sorted(by_count),)))
    levels = {}
    for stride, parts in per_level.items():
        if len(parts) == 1:  # class scores and box bins in one tensor
            cls, box = parts[0][:, :num_classes], parts[0][:, num_classes:]
        elif len(parts) == 2:
            cls, box = parts if parts[0].shape[1] == num_classes else parts[::-1]
        else:
            raise ValueError("NanoDet level of stride %d has %d outputs" % (stride, len(parts)))
        if cls.shape[1] != num_classes or box.shape[1] < 8 or box.shape[1] % 4:
            raise ValueError("NanoDet level of stride %d: class width %d (want %d), box width %d "
                             "(want 4 x bins)" % (stride, cls.shape[1], num_classes, box.shape[1]))
        levels[stride] = (cls, box)
    return [(stride,) + levels[stride] for stride in sorted(levels)]


def decode(outputs, letterbox_info, image_size, score_threshold, num_classes=80, input_size_px=416,
           iou_threshold=0.6, max_detections=100, pre_nms_top_k=1000, class_id_map=None,
           strides=STRIDES):
    """Turns NanoDet outputs into Detections in input-image pixels, best score first.

    letterbox_info: (scale, pad_x_px, pad_y_px) from preprocess(); image_size: (width, height) of
    the input image in pixels; score_threshold: minimum class score (0..1), always applied;
    class_id_map: sequence mapping the model's class index to the published id (e.g.
    detectnet.labels.COCO80_TO_SSD_ID); None keeps the index.
    """
    levels = split_outputs(outputs, num_classes, input_size_px, strides)
    all_boxes, all_scores, all_classes = [], [], []
    for stride, cls, box in levels:
        # Most (cell, class) pairs score below the threshold: one flat comparison finds the few
        # that pass (5x faster than a row-wise max over the 80 classes of each cell).
        scores_flat = np.ravel(cls)
        pairs = np.flatnonzero(scores_flat >= score_threshold)
        if pairs.size == 0:
            continue
        cells, classes = np.divmod(pairs, cls.shape[1])
        scores = scores_flat[pairs]
        reg_max = box.shape[1] // 4 - 1
        centres = cell_centres(input_size_px, stride)[cells]
        dist = distribution_to_distance(box[cells], reg_max) * stride
        boxes = np.concatenate([centres - dist[:, :2], centres + dist[:, 2:]], axis=1)
        all_boxes.append(boxes)
        all_scores.append(scores)
        all_classes.append(classes)
    if not all_boxes:
        return []
    boxes = np.concatenate(all_boxes)
    scores = np.concatenate(all_scores).astype(np.float64)
    classes = np.concatenate(all_classes)
    if scores.size > pre_nms_top_k:  # bounds the NMS cost on busy scenes
        top = np.argsort(-scores, kind="stable")[:pre_nms_top_k]
        boxes, scores, classes = boxes[top], scores[top], classes[top]
    in_w, in_h = input_wh(input_size_px)
    boxes[:, [0, 2]] = np.clip(boxes[:, [0, 2]], 0.0, float(in_w))
    boxes[:, [1, 3]] = np.clip(boxes[:, [1, 3]], 0.0, float(in_h))
    keep = batched_nms(boxes, scores, classes, iou_threshold)[:max_detections]
    scale, pad_x, pad_y = letterbox_info
    img_boxes = unletterbox_boxes(boxes[keep], scale, pad_x, pad_y, image_size=image_size)
    detections = []
    for (x1, y1, x2, y2), score, cls_index in zip(img_boxes, scores[keep], classes[keep]):
        if x2 - x1 < 1.0 or y2 - y1 < 1.0:
            continue  # a box that lies in the padding only
        class_id = int(class_id_map[cls_index]) if class_id_map is not None else int(cls_index)
        detections.append(Detection(class_id, float(score), float(x1), float(y1), float(x2), float(y2)))
    return detections
