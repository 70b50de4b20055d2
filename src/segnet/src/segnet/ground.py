"""Ground-plane geometry of a camera on a robot (ROS-free).

A camera at height_m above a flat floor, pitched down by tilt_deg, with a horizontal field of
view hfov_deg (pinhole, square pixels, principal point at the image centre ((W-1)/2, (H-1)/2),
f = (W/2) / tan(hfov/2)) -- the same model sim_bot renders with. Then:

* the horizon of the floor plane is the image row  v_h = cy - f * tan(tilt): nothing at or above
  it can be floor (the floor is below the camera, so it is seen below the horizon);
* every pixel below the horizon sees the floor at one point; the homography `image_to_ground`
  maps pixel (u, v, 1) to that point (forward_m, left_m, 1), measured on the floor from the
  point right under the lens (forward along the robot's heading, left to its left).

With r = (v - cy) and d = cos(tilt) * r + sin(tilt) * f (> 0 below the horizon):
    forward_m = height_m * (f * cos(tilt) - r * sin(tilt)) / d
    left_m    = height_m * (cx - u) / d
"""
import math

import numpy as np


class GroundGeometry:
    """Camera mount: height_m (lens above the floor, m), tilt_deg (down, degrees),
    hfov_deg (horizontal field of view, degrees). Image sizes are passed per call, so one
    instance serves every resolution (the working resolution of segnet and the full frame)."""

    def __init__(self, height_m=0.10, tilt_deg=20.0, hfov_deg=62.0):
        if not height_m > 0 or not 1.0 < hfov_deg < 179.0 or not -89.0 < tilt_deg < 89.0:
            raise ValueError("camera height must be > 0 m, hfov within (1, 179) deg and tilt "
                             "within (-89, 89) deg; got %r, %r, %r" % (height_m, hfov_deg, tilt_deg))
        self.height_m = float(height_m)
        self.tilt_deg = float(tilt_deg)
        self.hfov_deg = float(hfov_deg)

    def intrinsics(self, width_px, height_px):
        """(f_px, cx, cy) for an image of the given size."""
        f = (width_px / 2.0) / math.tan(math.radians(self.hfov_deg) / 2.0)
        return f, (width_px - 1) / 2.0, (height_px - 1) / 2.0

    def horizon_row(self, width_px, height_px):
        """Image row (float, may be negative or beyond the image) of the floor's horizon."""
        f, _, cy = self.intrinsics(width_px, height_px)
        return cy - f * math.tan(math.radians(self.tilt_deg))

    def image_to_ground(self, width_px, height_px):
        """3x3 homography: pixel (u, v, 1) -> floor point (forward_m, left_m, 1) (rows below the
        horizon only; at or above it the third coordinate is <= 0)."""
        f, cx, cy = self.intrinsics(width_px, height_px)
        t = math.radians(self.tilt_deg)
        ct, st = math.cos(t), math.sin(t)
        h = self.height_m
        return np.array([[0.0, -h * st, h * (st * cy + ct * f)],
                         [-h, 0.0, h * cx],
                         [0.0, ct, st * f - ct * cy]])

    def ground_points(self, us, vs, width_px, height_px):
        """(forward_m, left_m) arrays for pixel arrays us, vs; NaN at or above the horizon."""
        hom = self.image_to_ground(width_px, height_px)
        us = np.asarray(us, dtype=np.float64)
        vs = np.asarray(vs, dtype=np.float64)
        x = hom[0, 0] * us + hom[0, 1] * vs + hom[0, 2]
        y = hom[1, 0] * us + hom[1, 1] * vs + hom[1, 2]
        w = hom[2, 0] * us + hom[2, 1] * vs + hom[2, 2]
        with np.errstate(divide="ignore", invalid="ignore"):
            fwd = np.where(w > 1e-9, x / w, np.nan)
            left = np.where(w > 1e-9, y / w, np.nan)
        return fwd, left

    def row_distance_m(self, width_px, height_px):
        """Forward distance (m) on the floor of every image row's centre column (inf at or above
        the horizon), as an array of height_px values."""
        _, cx, _ = self.intrinsics(width_px, height_px)
        rows = np.arange(height_px, dtype=np.float64)
        fwd, _ = self.ground_points(np.full(height_px, cx), rows, width_px, height_px)
        return np.where(np.isfinite(fwd), fwd, np.inf)

    def row_for_distance(self, forward_m, width_px, height_px):
        """Image row (float) where the floor forward_m ahead of the lens is seen."""
        f, _, cy = self.intrinsics(width_px, height_px)
        below = math.atan2(self.height_m, float(forward_m))     # ray angle below the horizontal
        return cy + f * math.tan(below - math.radians(self.tilt_deg))
