"""The floor as a top-down raster: colour regions, texture, painted lines (ROS-free).

The camera renders the floor by warping this raster into the image with the ground-plane
homography; the trajectory plot uses it as its background map.

Raster convention: pixel (col j, row i) -- integer coordinates at pixel centres, as OpenCV uses
them -- shows the world point x = x_min + j * res_m, y = y_max - i * res_m (north is up).
"""
import math

import cv2
import numpy as np

from .assets import load_texture

MAX_RASTER_PX = 4096      # per side; a bigger world gets a coarser raster


def _textured(color_bgr, texture, contrast, shape, tile_px, rows=None, cols=None):
    """color_bgr modulated by a texture tiled over a raster of `shape` (h, w); only the window
    rows=(r0, r1), cols=(c0, c1) of it is returned (default: all), so textures line up."""
    r0, r1 = rows or (0, shape[0])
    c0, c1 = cols or (0, shape[1])
    base = np.empty((r1 - r0, c1 - c0, 3), dtype=np.float32)
    base[:] = np.asarray(color_bgr, dtype=np.float32)
    tex = load_texture(texture)
    if tex is not None and contrast > 0:
        tile = cv2.resize(tex, (tile_px, tile_px), interpolation=cv2.INTER_AREA)
        rr = np.arange(r0, r1) % tile_px
        cc = np.arange(c0, c1) % tile_px
        tiled = tile[rr[:, None], cc[None, :]]
        base *= (1.0 + contrast * np.clip(tiled, -3.0, 3.0))[:, :, None]
    return np.clip(base, 0, 255).astype(np.uint8)


class FloorMap:
    """The rendered floor of a world: `image` (BGR), `res_m` per pixel, `x_min`, `y_max`."""

    def __init__(self, world):
        x0, y0, x1, y1 = world.bounds
        res = world.floor_resolution_m
        res = max(res, (x1 - x0) / (MAX_RASTER_PX - 1), (y1 - y0) / (MAX_RASTER_PX - 1))
        self.res_m = res
        self.x_min, self.y_max = x0, y1
        w = int(math.floor((x1 - x0) / res)) + 1
        h = int(math.floor((y1 - y0) / res)) + 1
        tile_px = max(8, int(round(world.floor_texture_tile_m / res)))
        outside = world.floor_bgr
        self.outside_bgr = tuple(int(c) for c in outside)
        self.image = _textured(outside, world.floor_texture, world.floor_texture_contrast,
                               (h, w), tile_px)
        for region in world.regions:
            # Only the region's bounding box is blended (memory and time stay small).
            pix = self.to_pixels(region.polygon)
            c0, r0 = np.maximum(pix.min(axis=0) - 2, 0)
            c1, r1 = np.minimum(pix.max(axis=0) + 3, [w, h])
            if c1 <= c0 or r1 <= r0:
                continue
            mask = np.zeros((r1 - r0, c1 - c0), dtype=np.uint8)
            local = self.to_pixels(region.polygon, shift=4) - np.array([c0, r0]) * 16
            cv2.fillPoly(mask, [local.astype(np.int32)], 255, cv2.LINE_AA, shift=4)
            layer = _textured(region.color_bgr, region.texture, region.texture_contrast,
                              (h, w), tile_px, rows=(r0, r1), cols=(c0, c1))
            alpha = (mask.astype(np.float32) / 255.0)[:, :, None]
            view = self.image[r0:r1, c0:c1]
            view[:] = (view * (1.0 - alpha) + layer * alpha).astype(np.uint8)
        for line in world.lines:
            thickness = max(1, int(round(line.width_m / res)))
            cv2.polylines(self.image, [self.to_pixels(line.points, shift=4)], False,
                          tuple(int(c) for c in line.color_bgr), thickness, cv2.LINE_AA, shift=4)
        self._light(world, h, w)

    def _light(self, world, h, w):
        """Multiplies the floor (lines included) by the world's lighting: the gradient, then
        each shadow / sunlit polygon (edge blurred over soft_m)."""
        gradient = getattr(world, "light_gradient", None)
        patches = getattr(world, "light_patches", ())
        if gradient is None and not patches:
            return
        gain = np.ones((h, w), np.float32)
        if gradient is not None:
            xs = self.x_min + self.res_m * np.arange(w, dtype=np.float32)
            ys = self.y_max - self.res_m * np.arange(h, dtype=np.float32)
            gain *= gradient.gain(xs[None, :], ys[:, None]).astype(np.float32)
        for patch in patches:
            mask = np.zeros((h, w), np.float32)
            cv2.fillPoly(mask, [self.to_pixels(patch.polygon, shift=4)], 1.0, cv2.LINE_AA, shift=4)
            sigma_px = patch.soft_m / self.res_m / 2.0
            if sigma_px >= 0.5:
                mask = cv2.GaussianBlur(mask, (0, 0), sigma_px)
            gain *= 1.0 + (patch.gain - 1.0) * mask
        lit = self.image.astype(np.float32) * gain[:, :, None]
        self.image = np.clip(lit, 0, 255).astype(np.uint8)

    def to_pixels(self, points_m, shift=0):
        """World points (N, 2) in m -> raster pixel coordinates as int32, scaled by 2**shift."""
        pts = np.asarray(points_m, dtype=float)
        cols = (pts[:, 0] - self.x_min) / self.res_m
        rows = (self.y_max - pts[:, 1]) / self.res_m
        return np.round(np.stack([cols, rows], axis=1) * (1 << shift)).astype(np.int32)

    def raster_to_world(self):
        """3x3 matrix mapping raster pixel (col, row, 1) to world (x, y, 1)."""
        return np.array([[self.res_m, 0.0, self.x_min],
                         [0.0, -self.res_m, self.y_max],
                         [0.0, 0.0, 1.0]])
