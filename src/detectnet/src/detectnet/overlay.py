"""The overlay image: boxes, label names and confidences drawn on a copy of the frame (no ROS).

overlay_flags follow the reference detectNet: a comma-separated list of `box`, `labels`, `conf`
(or `none` for the bare image); unknown tokens are reported so a typo does not go unnoticed.
"""
import cv2
import numpy as np

OVERLAY_TOKENS = ("box", "labels", "conf", "none")


def parse_overlay_flags(text):
    """Returns (set of tokens among box/labels/conf, list of unknown tokens).
    'none' (or an empty string) gives an empty set: the frame is published undecorated."""
    tokens = [t.strip().lower() for t in str(text or "").replace("|", ",").split(",") if t.strip()]
    unknown = [t for t in tokens if t not in OVERLAY_TOKENS]
    flags = set(t for t in tokens if t in OVERLAY_TOKENS and t != "none")
    if "none" in tokens:
        flags = set()
    return flags, unknown


def class_colour_bgr(class_id):
    """A stable, saturated colour per class id (person is always the same orange)."""
    hue = (int(class_id) * 47) % 180
    hsv = np.uint8([[[hue, 220, 255]]])
    b, g, r = cv2.cvtColor(hsv, cv2.COLOR_HSV2BGR)[0, 0]
    return int(b), int(g), int(r)


def draw_detections(image_bgr, detections, labels, flags):
    """A copy of image_bgr with the detections drawn as flags ask.

    detections: boxes.Detection list (input-image pixels); labels: detectnet.labels.ClassLabels.
    """
    out = image_bgr.copy()
    if not flags:
        return out
    h, w = out.shape[:2]
    thickness = max(1, int(round(min(w, h) / 240.0)))
    font_scale = max(0.4, min(w, h) / 800.0)
    for det in detections:
        colour = class_colour_bgr(det.class_id)
        x1, y1 = int(round(det.x1)), int(round(det.y1))
        x2, y2 = int(round(det.x2)), int(round(det.y2))
        if "box" in flags:
            cv2.rectangle(out, (x1, y1), (x2, y2), colour, thickness)
        parts = []
        if "labels" in flags:
            parts.append(labels.name(det.class_id))
        if "conf" in flags:
            parts.append("%.0f%%" % (100.0 * det.score))
        if parts:
            text = " ".join(parts)
            (tw, th), base = cv2.getTextSize(text, cv2.FONT_HERSHEY_SIMPLEX, font_scale, thickness)
            ty = y1 - 4 if y1 - th - 6 >= 0 else min(h - 1, y1 + th + 6)  # inside the box at the top edge
            cv2.rectangle(out, (x1, ty - th - 3), (min(w - 1, x1 + tw + 4), ty + base - 1), colour, -1)
            cv2.putText(out, text, (x1 + 2, ty - 1), cv2.FONT_HERSHEY_SIMPLEX, font_scale, (0, 0, 0),
                        thickness, cv2.LINE_AA)
    return out
