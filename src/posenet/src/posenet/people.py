"""People found in one frame: the ROS-free result of pose estimation, and the choice of the
main person that fills the top-level arrays of posenet/Pose2DArray.
"""
import math

import numpy as np

from posenet.keypoints import KEYPOINT_NAMES, NUM_KEYPOINTS


class Person:
    """One person's pose in input-image pixels (x right, y down).

    points_xy: (18, 2) float pixel coordinates in the order of keypoints.KEYPOINT_NAMES.
    scores: (18,) per-keypoint confidence 0..1 (0 where the model has no such keypoint).
    box_xyxy: (x1, y1, x2, y2) pixels around the person. score: overall confidence 0..1.
    """

    __slots__ = ("points_xy", "scores", "box_xyxy", "score")

    def __init__(self, points_xy, scores, box_xyxy, score):
        self.points_xy = np.asarray(points_xy, dtype=np.float64).reshape(NUM_KEYPOINTS, 2)
        self.scores = np.asarray(scores, dtype=np.float64).reshape(NUM_KEYPOINTS)
        self.box_xyxy = tuple(float(v) for v in box_xyxy)
        self.score = float(score)

    @property
    def box_area_px2(self):
        x1, y1, x2, y2 = self.box_xyxy
        return max(0.0, x2 - x1) * max(0.0, y2 - y1)

    def present(self, threshold):
        """Ids of the keypoints whose score reaches threshold and whose position is finite."""
        finite = np.isfinite(self.points_xy).all(axis=1)
        return [i for i in range(NUM_KEYPOINTS) if finite[i] and self.scores[i] >= threshold]

    def keypoint(self, name, threshold):
        """(x_px, y_px) of the named keypoint, or None when it is below threshold."""
        i = KEYPOINT_NAMES.index(name)
        if i in self.present(threshold):
            return float(self.points_xy[i, 0]), float(self.points_xy[i, 1])
        return None

    def __repr__(self):
        return "Person(score=%.2f, box=%s)" % (self.score, tuple(round(v, 1) for v in self.box_xyxy))


def main_person_rank(person):
    """Sort key of the main person: the largest box, weighted by confidence (a big, sure person
    in front of the camera wins over a small one far away and over an unsure large ghost)."""
    return person.box_area_px2 * person.score


def order_people(people, threshold):
    """Returns the people that have at least one keypoint above threshold, main person first,
    then the others by decreasing rank."""
    kept = [p for p in people if math.isfinite(p.score) and p.present(threshold)]
    return sorted(kept, key=main_person_rank, reverse=True)
