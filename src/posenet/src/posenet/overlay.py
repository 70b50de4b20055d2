"""The /pose_estimations/overlay image: keypoints and the skeleton (docs/interfaces.md) drawn on the frame.

overlay_flags (as jetson-inference's poseNet): comma-separated tokens `links` (skeleton lines),
`keypoints` (dots), `boxes` (person boxes with the score), `none` (the plain frame).
"""
import cv2
import numpy as np

from posenet.keypoints import LEFT_EYE, RIGHT_EYE, SKELETON_LINKS

OVERLAY_TOKENS = ("links", "keypoints", "boxes", "none")
DEFAULT_OVERLAY_FLAGS = "links,keypoints"
# BGR colours per person (main person first), repeating.
_PERSON_COLOURS = ((0, 255, 0), (255, 128, 0), (0, 200, 255), (255, 0, 255), (0, 0, 255), (255, 255, 0))
# The subject's left eye is drawn cyan and the right eye orange, so a student can check
# left/right on the overlay at a glance (left_eye sits at the larger x on a frontal face).
_LEFT_COLOUR = (255, 255, 0)
_RIGHT_COLOUR = (0, 128, 255)


def parse_overlay_flags(text):
    """'links,keypoints' -> {'links', 'keypoints'}. Returns (flags, unknown tokens)."""
    tokens = [t.strip().lower() for t in str(text or "").replace("|", ",").split(",") if t.strip()]
    unknown = [t for t in tokens if t not in OVERLAY_TOKENS]
    flags = set(t for t in tokens if t in OVERLAY_TOKENS)
    if "none" in flags:
        flags = {"none"}
    return flags, unknown


def draw_overlay(bgr, people, threshold, flags):
    """Returns a copy of bgr with each person's pose drawn (flags from parse_overlay_flags)."""
    out = np.ascontiguousarray(bgr).copy()
    if "none" in flags:
        return out
    thickness = max(1, int(round(min(out.shape[:2]) / 240.0)))
    radius = thickness + 2
    for index, person in enumerate(people):
        colour = _PERSON_COLOURS[index % len(_PERSON_COLOURS)]
        present = set(person.present(threshold))
        pts = person.points_xy
        if "boxes" in flags:
            x1, y1, x2, y2 = [int(round(v)) for v in person.box_xyxy]
            cv2.rectangle(out, (x1, y1), (x2, y2), colour, thickness)
            cv2.putText(out, "%d: %.0f%%" % (index, 100.0 * person.score), (x1 + 2, max(12, y1 - 4)),
                        cv2.FONT_HERSHEY_SIMPLEX, 0.45, colour, 1, cv2.LINE_AA)
        if "links" in flags:
            for a, b in SKELETON_LINKS:
                if a in present and b in present:
                    cv2.line(out, _pt(pts[a]), _pt(pts[b]), colour, thickness, cv2.LINE_AA)
        if "keypoints" in flags:
            for i in present:
                c = _LEFT_COLOUR if i == LEFT_EYE else _RIGHT_COLOUR if i == RIGHT_EYE else colour
                cv2.circle(out, _pt(pts[i]), radius, c, -1, cv2.LINE_AA)
    return out


def _pt(xy):
    return int(round(float(xy[0]))), int(round(float(xy[1])))
