"""Keypoint names, ids and skeleton links of posenet/Pose2DArray (docs/interfaces.md), ROS-free.

The order is PoseNet resnet18-body's: the 17 COCO keypoints, then `neck` (id 17). Models that
predict the 17 COCO keypoints (MoveNet) get `neck` as the midpoint of the two shoulders when both
are confident. "left" is the subject's left: on a frontal face left_eye has the larger image x.
"""
import numpy as np

KEYPOINT_NAMES = (
    "nose", "left_eye", "right_eye", "left_ear", "right_ear",
    "left_shoulder", "right_shoulder", "left_elbow", "right_elbow",
    "left_wrist", "right_wrist", "left_hip", "right_hip",
    "left_knee", "right_knee", "left_ankle", "right_ankle",
    "neck",
)
NUM_KEYPOINTS = len(KEYPOINT_NAMES)          # 18
NUM_COCO_KEYPOINTS = 17                      # what MoveNet predicts: ids 0..16 above
KEYPOINT_IDS = {name: i for i, name in enumerate(KEYPOINT_NAMES)}
NOSE, LEFT_EYE, RIGHT_EYE = 0, 1, 2
LEFT_SHOULDER, RIGHT_SHOULDER = 5, 6
NECK = 17

# Skeleton links (docs/interfaces.md) (0-based ids), drawn by the overlay.
SKELETON_LINKS = (
    (15, 13), (13, 11), (16, 14), (14, 12), (11, 12), (5, 7), (6, 8), (7, 9), (8, 10),
    (1, 2), (0, 1), (0, 2), (1, 3), (2, 4), (3, 5), (4, 6), (17, 0), (17, 5), (17, 6),
    (17, 11), (17, 12),
)


def add_neck(points_xy, scores, threshold):
    """Extends 17 COCO keypoints to the 18 of posenet/Pose2DArray.

    points_xy: (17, 2) or (18, 2) pixel coordinates; scores: (17,) or (18,) in 0..1.
    The neck is the shoulder midpoint, with the lower of the two shoulder scores, when both
    shoulders reach `threshold`; otherwise its score is 0 (not present).
    Returns new float arrays of shapes (18, 2) and (18,).
    """
    points_xy = np.asarray(points_xy, dtype=np.float64).reshape(-1, 2)
    scores = np.asarray(scores, dtype=np.float64).reshape(-1)
    if points_xy.shape[0] == NUM_KEYPOINTS and scores.shape[0] == NUM_KEYPOINTS:
        return points_xy.copy(), scores.copy()
    if points_xy.shape[0] != NUM_COCO_KEYPOINTS or scores.shape[0] != NUM_COCO_KEYPOINTS:
        raise ValueError("expected 17 COCO keypoints, got %d points and %d scores"
                         % (points_xy.shape[0], scores.shape[0]))
    out_pts = np.zeros((NUM_KEYPOINTS, 2))
    out_scores = np.zeros(NUM_KEYPOINTS)
    out_pts[:NUM_COCO_KEYPOINTS] = points_xy
    out_scores[:NUM_COCO_KEYPOINTS] = scores
    ls, rs = scores[LEFT_SHOULDER], scores[RIGHT_SHOULDER]
    if ls >= threshold and rs >= threshold:
        out_pts[NECK] = (points_xy[LEFT_SHOULDER] + points_xy[RIGHT_SHOULDER]) / 2.0
        out_scores[NECK] = min(ls, rs)
    return out_pts, out_scores
