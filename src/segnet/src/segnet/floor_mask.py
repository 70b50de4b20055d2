"""Post-processing shared by every floor segmentation method (ROS-free).

A method (the appearance model or a user's network) gives a per-pixel floor score in [0, 1] at a
small working resolution. This module turns it into what the node publishes: the floor region
that the robot can actually drive into (connected to the bottom of the image), cleaned of specks,
smoothed over time, its centroid in full-image pixels, and the class / colour masks.
"""
import cv2
import numpy as np

# SUN RGB-D class id of the floor, as in the reference segNet networks (0 other, 1 wall, 2 floor).
FLOOR_CLASS_ID = 2
# Colour of the floor in the colour mask and the overlay tint (BGR): the green of the reference's
# SUN RGB-D palette for "floor" is close to this; anything not floor stays black in the mask.
FLOOR_COLOUR_BGR = (0, 200, 0)


def working_size(width_px, height_px, work_width_px):
    """(w, h) of the working resolution: work_width_px wide, the image's aspect ratio, >= 8x8."""
    work_w = int(max(8, min(int(work_width_px), int(width_px))))
    work_h = int(max(8, round(height_px * work_w / float(width_px))))
    return work_w, work_h


def keep_bottom_connected(mask, min_bottom_px=1):
    """Keeps the connected regions of a binary mask (uint8 0/1) that touch the bottom row.

    The robot can only drive into floor that joins the floor under its front: a patch of floor
    seen beyond a gap of lava is not reachable. min_bottom_px: how many bottom-row pixels a
    region needs to count (rejects a corner speck).
    """
    n, labels = cv2.connectedComponents(mask, connectivity=4)
    if n <= 1:
        return np.zeros_like(mask)
    bottom = labels[-1]
    counts = np.bincount(bottom, minlength=n)
    keep = counts >= max(1, int(min_bottom_px))
    keep[0] = False  # label 0 is the background
    return keep[labels].astype(np.uint8)


def clean_mask(mask, kernel_px):
    """Morphological opening then closing with a square kernel (kernel_px <= 1: unchanged).

    Opening removes isolated false floor pixels (a grey speck on a wall), closing fills the
    cracks that texture and painted lines leave in a real floor.
    """
    k = int(kernel_px)
    if k <= 1:
        return mask
    kernel = np.ones((k, k), np.uint8)
    mask = cv2.morphologyEx(mask, cv2.MORPH_OPEN, kernel)
    return cv2.morphologyEx(mask, cv2.MORPH_CLOSE, kernel)


def centroid_full_px(mask, full_width_px, full_height_px):
    """Centroid (x right, y down) of a working-resolution mask, in full-image pixel coordinates.

    Returns None for an empty mask. Pixel centres map as x_full = (x_work + 0.5) * scale - 0.5.
    """
    m = cv2.moments(mask, binaryImage=True)
    if m["m00"] <= 0:
        return None
    h, w = mask.shape[:2]
    sx = full_width_px / float(w)
    sy = full_height_px / float(h)
    cx = (m["m10"] / m["m00"] + 0.5) * sx - 0.5
    cy = (m["m01"] / m["m00"] + 0.5) * sy - 0.5
    return float(cx), float(cy)


class TemporalSmoother:
    """Exponential moving average of the floor score, so a single noisy frame does not flip
    the floor region (and the centroid the driving law follows).

    alpha in (0, 1]: weight of the newest frame (1 = no smoothing). The state resets when the
    frame size changes.
    """

    def __init__(self, alpha):
        self.alpha = float(min(1.0, max(0.01, alpha)))
        self._state = None

    def reset(self):
        self._state = None

    def update(self, score):
        score = score.astype(np.float32, copy=False)
        if self._state is None or self._state.shape != score.shape or self.alpha >= 1.0:
            self._state = score.copy()
        else:
            # in place: new = a*score + (1-a)*old
            self._state *= (1.0 - self.alpha)
            self._state += self.alpha * score
        return self._state


class FloorResult:
    """The outcome of one frame.

    floor_work: uint8 0/1 mask at the working resolution (the published floor region).
    centroid_px: (x, y) in full-image pixels, or None when no floor is seen.
    floor_fraction: share of the image that is floor (0..1).
    reason: '' when floor was found, else a short text for the log (why there is none).
    full_size: (width, height) of the input image in pixels.
    ground: GroundReport (distances on the floor in metres) when the camera's geometry is
        known, else None.
    """

    __slots__ = ("floor_work", "centroid_px", "floor_fraction", "reason", "full_size", "_full",
                 "ground")

    def __init__(self, floor_work, centroid_px, reason, full_size):
        self.floor_work = floor_work
        self.centroid_px = centroid_px
        self.floor_fraction = float(floor_work.mean()) if floor_work.size else 0.0
        self.reason = reason
        self.full_size = full_size
        self._full = None
        self.ground = None

    def floor_full(self):
        """uint8 0/1 floor mask at the input image's resolution (computed once)."""
        if self._full is None:
            w, h = self.full_size
            self._full = cv2.resize(self.floor_work, (w, h), interpolation=cv2.INTER_NEAREST)
        return self._full

    def class_mask(self):
        """mono8 class mask at full resolution: FLOOR_CLASS_ID on the floor, 0 elsewhere."""
        return self.floor_full() * np.uint8(FLOOR_CLASS_ID)

    def colour_mask(self):
        """bgr8 colour mask at full resolution: FLOOR_COLOUR_BGR on the floor, black elsewhere."""
        floor = self.floor_full()
        return cv2.merge([floor * np.uint8(c) for c in FLOOR_COLOUR_BGR])

    def overlay(self, bgr, alpha=0.45):
        """The input image with the floor tinted and the centroid marked (a new array)."""
        out = bgr.copy()
        floor = self.floor_full()
        if self.floor_fraction > 0:
            tint = np.empty_like(bgr)
            tint[:] = FLOOR_COLOUR_BGR
            blended = cv2.addWeighted(bgr, 1.0 - alpha, tint, alpha, 0.0)
            cv2.copyTo(blended, floor, out)
        if self.centroid_px is not None:
            c = (int(round(self.centroid_px[0])), int(round(self.centroid_px[1])))
            cv2.circle(out, c, 8, (0, 0, 255), -1)
            w, h = self.full_size
            cv2.line(out, (w // 2, h - 1), c, (0, 0, 255), 2)
        else:
            cv2.putText(out, "no floor", (10, 30), cv2.FONT_HERSHEY_SIMPLEX, 0.8, (0, 0, 255), 2)
            if self.reason:
                cv2.putText(out, self.reason[:90], (10, 55), cv2.FONT_HERSHEY_SIMPLEX, 0.4,
                            (0, 0, 255), 1)
        return out


class GroundReport:
    """The floor region measured on the ground (m, from the point on the floor under the lens;
    x forward, y to the left).

    centroid_m: (forward, left) of the floor centroid's pixel on the ground, or None.
    ahead_m: distance to the floor's far boundary straight ahead: the median of the boundary
        points within ahead_half_width_m of the heading (inf when none lies in that lane;
        None when there is no floor).
    boundary: list of (u_px, v_px, forward_m, left_m): the floor's far boundary, one point per
        working-resolution column that has floor (full-image pixel coordinates).
    """

    __slots__ = ("centroid_m", "ahead_m", "boundary")

    def __init__(self, centroid_m, ahead_m, boundary):
        self.centroid_m = centroid_m
        self.ahead_m = ahead_m
        self.boundary = boundary


def ground_report(result, geometry, ahead_half_width_m=0.1):
    """GroundReport of a FloorResult for a camera of segnet.ground.GroundGeometry."""
    from segnet.columns import boundary_rows

    w_full, h_full = result.full_size
    mask = result.floor_work
    h, w = mask.shape
    sx, sy = w_full / float(w), h_full / float(h)
    centroid_m = None
    if result.centroid_px is not None:
        f, l = geometry.ground_points([result.centroid_px[0]], [result.centroid_px[1]],
                                      w_full, h_full)
        if np.isfinite(f[0]):
            centroid_m = (float(f[0]), float(l[0]))
    tops = boundary_rows(mask)
    cols = np.nonzero(tops < h)[0]
    if result.centroid_px is None or cols.size == 0:
        return GroundReport(centroid_m, None, [])
    us = (cols + 0.5) * sx - 0.5
    vs = tops[cols] * sy - 0.5           # the top edge of the top floor pixel
    fwd, left = geometry.ground_points(us, vs, w_full, h_full)
    fwd = np.where(np.isfinite(fwd), fwd, np.inf)
    left = np.where(np.isfinite(left), left, 0.0)
    near = np.abs(left) <= ahead_half_width_m
    ahead = float(np.median(fwd[near])) if near.any() else float("inf")
    boundary = [(float(u), float(v), float(a), float(b)) for u, v, a, b in zip(us, vs, fwd, left)]
    return GroundReport(centroid_m, ahead, boundary)


def finish(score_work, smoother, full_size, threshold=0.5, kernel_px=3, min_bottom_px=2,
           min_floor_fraction=0.002, reason_if_empty="no floor region at the bottom of the image"):
    """score (working resolution, 0..1) -> smoothed, cleaned, bottom-connected FloorResult."""
    smoothed = smoother.update(score_work) if smoother is not None else score_work
    mask = (smoothed >= threshold).astype(np.uint8)
    mask = clean_mask(mask, kernel_px)
    mask = keep_bottom_connected(mask, min_bottom_px)
    if mask.mean() < min_floor_fraction:
        mask[:] = 0
        return FloorResult(mask, None, reason_if_empty, full_size)
    return FloorResult(mask, centroid_full_px(mask, full_size[0], full_size[1]), "", full_size)
