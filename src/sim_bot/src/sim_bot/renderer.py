"""The virtual camera: a pinhole camera on the robot, rendering a world into a BGR image.

* Floor (colour regions, texture, painted lines): one cv2.warpPerspective of the world's
  top-down floor raster through the ground-plane homography, so its cost does not depend on the
  world's content.
* Walls, box faces and person billboards are vertical, so their ground footprints decide who
  hides whom: they are painted far to near in an order found by comparing, for every pair that
  overlaps in bearing, their distances along a shared ray (painter's algorithm, exact for
  non-crossing footprints). Polygons are clipped at the camera's near plane before projection.
* Billboards are the real photographs of assets.py, facing the camera, warped with their plane's
  homography from a mipmap level close to their size on screen.

Camera frame: x right, y down, z forward (optical). Pixel (u, v) integer coordinates are pixel
centres; the principal point is the image centre ((W-1)/2, (H-1)/2); fx = fy = (W/2)/tan(hfov/2).
Tilt is the downward pitch in degrees (negative looks up).
"""
import math
import os

import cv2
import numpy as np

from .assets import load_photo
from .floor_map import FloorMap
from .world import WORLDS_DIR

NEAR_M = 0.01


class PinholeCamera:
    """Intrinsics and mounting of the robot's camera (lengths in m, angles in degrees)."""

    def __init__(self, width_px=640, height_px=480, hfov_deg=62.0, height_m=0.10, tilt_deg=20.0,
                 forward_m=0.05):
        if width_px <= 0 or height_px <= 0 or not 1.0 < hfov_deg < 179.0:
            raise ValueError("camera size must be positive and hfov within (1, 179) degrees")
        self.width_px, self.height_px = int(width_px), int(height_px)
        self.hfov_deg = float(hfov_deg)
        self.height_m = float(height_m)
        self.tilt_deg = float(tilt_deg)
        self.forward_m = float(forward_m)
        self.f_px = (self.width_px / 2.0) / math.tan(math.radians(self.hfov_deg) / 2.0)
        self.cx = (self.width_px - 1) / 2.0
        self.cy = (self.height_px - 1) / 2.0
        self.K = np.array([[self.f_px, 0.0, self.cx], [0.0, self.f_px, self.cy], [0.0, 0.0, 1.0]])

    @classmethod
    def from_dict(cls, spec):
        keys = ("width_px", "height_px", "hfov_deg", "height_m", "tilt_deg", "forward_m")
        return cls(**{k: spec[k] for k in keys if k in spec})

    def pose(self, robot_pose):
        """(C, R): camera centre (3,) in the world and rotation world -> camera (rows = axes)."""
        x, y, yaw = robot_pose
        c, s = math.cos(yaw), math.sin(yaw)
        th = math.radians(self.tilt_deg)
        ct, st = math.cos(th), math.sin(th)
        centre = np.array([x + self.forward_m * c, y + self.forward_m * s, self.height_m])
        rot = np.array([[s, -c, 0.0],                 # x: right of the robot
                        [-st * c, -st * s, -ct],      # y: down, pitched with the tilt
                        [ct * c, ct * s, -st]])       # z: forward, tilted down
        return centre, rot

    def project(self, robot_pose, points_xyz):
        """World points (N, 3) in m -> (pixels (N, 2), depth_m (N,)); depth <= 0: behind."""
        centre, rot = self.pose(robot_pose)
        pc = (np.asarray(points_xyz, dtype=float) - centre) @ rot.T
        z = pc[:, 2]
        with np.errstate(divide="ignore", invalid="ignore"):
            u = self.f_px * pc[:, 0] / z + self.cx
            v = self.f_px * pc[:, 1] / z + self.cy
        return np.stack([u, v], axis=1), z

    def horizon_row(self):
        """Image row (float) of the horizon of the floor plane."""
        return self.cy - self.f_px * math.tan(math.radians(self.tilt_deg))

    def floor_homography(self, robot_pose):
        """3x3 homography: world floor point (x, y, 1) -> image pixel (u, v, 1)."""
        centre, rot = self.pose(robot_pose)
        return self.K @ np.column_stack([rot[:, 0], rot[:, 1], -rot @ centre])


def _clip_near(poly_cam):
    """Sutherland-Hodgman clip of a camera-frame polygon (N, 3) against z >= NEAR_M."""
    out = []
    n = len(poly_cam)
    for i in range(n):
        p, q = poly_cam[i], poly_cam[(i + 1) % n]
        p_in, q_in = p[2] >= NEAR_M, q[2] >= NEAR_M
        if p_in:
            out.append(p)
        if p_in != q_in:
            t = (NEAR_M - p[2]) / (q[2] - p[2])
            out.append(p + (q - p) * t)
    return np.asarray(out) if len(out) >= 3 else None


class _Item:
    """Something vertical to paint: ground segments for ordering and a draw function."""

    __slots__ = ("segments", "draw", "distance")

    def __init__(self, segments, draw, distance):
        self.segments = segments      # list of ((x, y), (x, y)) in camera-local 2-D coordinates
        self.draw = draw
        self.distance = distance


def _segment_bearing(seg):
    (ax, ay), (bx, by) = seg     # local coordinates: x forward, y left
    a1, a2 = math.atan2(ay, ax), math.atan2(by, bx)
    return (a1, a2) if a1 <= a2 else (a2, a1)


def _ray_hit(seg, angle):
    (ax, ay), (bx, by) = seg
    dx, dy = math.cos(angle), math.sin(angle)
    ex, ey = bx - ax, by - ay
    den = dx * ey - dy * ex
    if abs(den) < 1e-12:
        return min(math.hypot(ax, ay), math.hypot(bx, by))
    return (ax * ey - ay * ex) / den


def _in_front(item_a, item_b):
    """+1 when a hides b somewhere, -1 when b hides a, 0 when they never overlap in bearing."""
    for sa in item_a.segments:
        lo_a, hi_a = _segment_bearing(sa)
        for sb in item_b.segments:
            lo_b, hi_b = _segment_bearing(sb)
            lo, hi = max(lo_a, lo_b), min(hi_a, hi_b)
            if hi - lo > 1e-6:
                mid = 0.5 * (lo + hi)
                da, db = _ray_hit(sa, mid), _ray_hit(sb, mid)
                if abs(da - db) > 1e-9:
                    return 1 if da < db else -1
    return 0


def paint_order(items):
    """Items sorted far to near so that painting them in order gives correct occlusion."""
    n = len(items)
    behind = [set() for _ in range(n)]     # behind[i]: items that must be painted before i
    for i in range(n):
        for j in range(i + 1, n):
            rel = _in_front(items[i], items[j])
            if rel > 0:
                behind[i].add(j)
            elif rel < 0:
                behind[j].add(i)
    order, done = [], [False] * n
    remaining = sorted(range(n), key=lambda k: -items[k].distance)
    while remaining:
        for k in remaining:
            if not (behind[k] - set(order)):
                break
        else:
            k = remaining[0]        # a cycle (crossing footprints): fall back to distance
        order.append(k)
        done[k] = True
        remaining.remove(k)
    return [items[k] for k in order]


class Renderer:
    """Renders a world from the robot's camera. render(robot_pose, targets) -> BGR image."""

    def __init__(self, world, camera=None):
        self.world = world
        self.camera = camera or PinholeCamera.from_dict(world.camera)
        self.floor = FloorMap(world)
        self._raster_to_world = self.floor.raster_to_world()
        self._photos = {}

    def _photo_levels(self, name):
        if name not in self._photos:
            here = os.path.dirname(os.path.abspath(self.world.source)) \
                if os.path.isfile(self.world.source) else None
            levels = [load_photo(name, [here, WORLDS_DIR])]
            while min(levels[-1].shape[:2]) > 32:
                levels.append(cv2.pyrDown(levels[-1]))
            self._photos[name] = levels
        return self._photos[name]

    def photo_size_m(self, target):
        """(width_m, height_m) of a target's billboard at rest."""
        if target.width_m is not None:
            return target.width_m, target.height_m
        photo = self._photo_levels(target.photo)[0]
        return target.height_m * photo.shape[1] / float(photo.shape[0]), target.height_m

    # --- public -------------------------------------------------------------------------------
    def render(self, robot_pose, target_states=()):
        """BGR uint8 image of the world seen from robot_pose (x_m, y_m, yaw_rad).

        target_states: iterable of (target, x_m, y_m, width_scale) (width_scale 1 at rest).
        """
        cam = self.camera
        w, h = cam.width_px, cam.height_px
        img = np.empty((h, w, 3), dtype=np.uint8)
        img[:] = self.world.sky_bgr
        self._draw_floor(img, robot_pose)
        centre, rot = cam.pose(robot_pose)
        items = self._wall_items(img, centre, rot, robot_pose)
        items += self._box_items(img, centre, rot, robot_pose)
        items += self._billboard_items(img, centre, rot, robot_pose, target_states)
        for item in paint_order(items):
            item.draw()
        return img

    def billboard_quad(self, robot_pose, target, x_m, y_m, width_scale=1.0):
        """World corners (4, 3) of a billboard facing the camera: top-left, top-right,
        bottom-right, bottom-left as the camera sees them."""
        centre, _ = self.camera.pose(robot_pose)
        width_m, height_m = self.photo_size_m(target)
        width_m *= width_scale
        dx, dy = x_m - centre[0], y_m - centre[1]
        dist = math.hypot(dx, dy)
        if dist < 1e-6:
            dx, dy, dist = 1.0, 0.0, 1.0
        # Image-right direction for a viewer looking along (dx, dy).
        rx, ry = dy / dist, -dx / dist
        hw = width_m / 2.0
        z0 = target.elevation_m
        z1 = z0 + height_m
        return np.array([[x_m - rx * hw, y_m - ry * hw, z1], [x_m + rx * hw, y_m + ry * hw, z1],
                         [x_m + rx * hw, y_m + ry * hw, z0], [x_m - rx * hw, y_m - ry * hw, z0]])

    def visible_fraction(self, robot_pose, quad_xyz):
        """Fraction (0..1) of a world quad's projected area that lies inside the image."""
        cam = self.camera
        centre, rot = cam.pose(robot_pose)
        poly = _clip_near((quad_xyz - centre) @ rot.T)
        if poly is None:
            return 0.0
        pix = cam.K @ poly.T
        pix = (pix[:2] / pix[2]).T.astype(np.float32)
        full = abs(cv2.contourArea(pix))
        if full <= 0:
            return 0.0
        w, hh = cam.width_px, cam.height_px
        screen = np.array([[-0.5, -0.5], [w - 0.5, -0.5], [w - 0.5, hh - 0.5], [-0.5, hh - 0.5]],
                          dtype=np.float32)
        inter, _ = cv2.intersectConvexConvex(pix, screen)
        return float(min(1.0, inter / full))

    # --- floor --------------------------------------------------------------------------------
    def _draw_floor(self, img, robot_pose):
        cam = self.camera
        h, w = img.shape[:2]
        first_row = int(math.floor(cam.horizon_row())) + 2
        first_row = max(0, first_row)
        if first_row >= h:
            return
        shift = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, -first_row], [0.0, 0.0, 1.0]])
        hom = shift @ cam.floor_homography(robot_pose) @ self._raster_to_world
        cv2.warpPerspective(self.floor.image, hom, (w, h - first_row), dst=img[first_row:],
                            flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT,
                            borderValue=self.floor.outside_bgr)

    # --- vertical things ----------------------------------------------------------------------
    def _local2d(self, robot_pose, centre):
        """Function world (x, y) -> camera-local 2-D (forward, left) for the ordering."""
        yaw = robot_pose[2]
        c, s = math.cos(yaw), math.sin(yaw)

        def to_local(p):
            dx, dy = p[0] - centre[0], p[1] - centre[1]
            return (c * dx + s * dy, -s * dx + c * dy)
        return to_local

    @staticmethod
    def _clip_segment_front(a, b):
        """Clips a local 2-D segment to forward >= NEAR_M; None when entirely behind."""
        (ax, ay), (bx, by) = a, b
        if ax < NEAR_M and bx < NEAR_M:
            return None
        if ax < NEAR_M:
            t = (NEAR_M - ax) / (bx - ax)
            a = (NEAR_M, ay + (by - ay) * t)
        elif bx < NEAR_M:
            t = (NEAR_M - bx) / (ax - bx)
            b = (NEAR_M, by + (ay - by) * t)
        return a, b

    def _fill_polygon_fn(self, img, centre, rot, poly_world, color):
        poly = _clip_near((np.asarray(poly_world, dtype=float) - centre) @ rot.T)
        if poly is None:
            return None
        pix = self.camera.K @ poly.T
        pix = (pix[:2] / pix[2]).T
        # Far outside the image (near-plane grazing): keep coordinates in int range.
        pix = np.clip(pix, -1e5, 1e5)
        pts = np.round(pix * 16).astype(np.int32)
        color = tuple(int(c) for c in color)

        def draw():
            cv2.fillConvexPoly(img, pts, color, cv2.LINE_AA, shift=4)
        return draw

    @staticmethod
    def _shade(color, normal_xy):
        # Faces lit from a fixed direction, so that corners of a room or a box stay visible.
        light = (0.6, 0.8)
        k = 0.78 + 0.22 * abs(normal_xy[0] * light[0] + normal_xy[1] * light[1])
        return tuple(min(255, int(c * k)) for c in color)

    def _vertical_item(self, img, centre, rot, to_local, a, b, height, color, z0=0.0):
        seg = self._clip_segment_front(to_local(a), to_local(b))
        if seg is None:
            return None
        ex, ey = b[0] - a[0], b[1] - a[1]
        length = math.hypot(ex, ey)
        if length < 1e-9:
            return None
        quad = [(a[0], a[1], z0), (b[0], b[1], z0), (b[0], b[1], z0 + height),
                (a[0], a[1], z0 + height)]
        draw = self._fill_polygon_fn(img, centre, rot, quad,
                                     self._shade(color, (-ey / length, ex / length)))
        if draw is None:
            return None
        mid = ((seg[0][0] + seg[1][0]) / 2.0, (seg[0][1] + seg[1][1]) / 2.0)
        return _Item([seg], draw, math.hypot(*mid))

    def _wall_items(self, img, centre, rot, robot_pose):
        to_local = self._local2d(robot_pose, centre)
        items = []
        for wall in self.world.walls:
            item = self._vertical_item(img, centre, rot, to_local, wall.a, wall.b, wall.height_m,
                                       wall.color_bgr)
            if item is not None:
                items.append(item)
        return items

    def _box_items(self, img, centre, rot, robot_pose):
        to_local = self._local2d(robot_pose, centre)
        items = []
        for box in self.world.boxes:
            segs, draws = [], []
            for k in range(4):
                a, b = box.corners[k], box.corners[(k + 1) % 4]
                # Counter-clockwise corners: the outward normal is (ey, -ex). Back faces skipped.
                ex, ey = b[0] - a[0], b[1] - a[1]
                mx, my = (a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0
                if (centre[0] - mx) * ey - (centre[1] - my) * ex <= 0:
                    continue
                item = self._vertical_item(img, centre, rot, to_local, a, b, box.height_m,
                                           box.color_bgr)
                if item is not None:
                    segs.extend(item.segments)
                    draws.append(item.draw)
            if centre[2] > box.height_m:
                top = [(p[0], p[1], box.height_m) for p in box.corners]
                lighter = tuple(min(255, int(c * 1.12)) for c in box.color_bgr)
                draw_top = self._fill_polygon_fn(img, centre, rot, top, lighter)
                if draw_top is not None:
                    draws.append(draw_top)
            if segs:
                def draw_all(draws=draws):
                    for d in draws:
                        d()
                dist = min(math.hypot(*s[0]) for s in segs)
                items.append(_Item(segs, draw_all, dist))
        return items

    def _billboard_items(self, img, centre, rot, robot_pose, target_states):
        to_local = self._local2d(robot_pose, centre)
        cam = self.camera
        items = []
        for target, x_m, y_m, width_scale in target_states:
            quad = self.billboard_quad(robot_pose, target, x_m, y_m, width_scale)
            seg = self._clip_segment_front(to_local(quad[0]), to_local(quad[1]))
            if seg is None:
                continue
            poly = _clip_near((quad - centre) @ rot.T)
            if poly is None:
                continue
            pix = cam.K @ poly.T
            pix = np.clip((pix[:2] / pix[2]).T, -1e5, 1e5)
            x0 = max(0, int(math.floor(pix[:, 0].min())))
            y0 = max(0, int(math.floor(pix[:, 1].min())))
            x1 = min(cam.width_px, int(math.ceil(pix[:, 0].max())) + 1)
            y1 = min(cam.height_px, int(math.ceil(pix[:, 1].max())) + 1)
            if x1 <= x0 or y1 <= y0:
                continue
            # Mipmap level whose height is still at least the billboard's height on screen.
            levels = self._photo_levels(target.photo)
            screen_h = max(1.0, float(pix[:, 1].max() - pix[:, 1].min()))
            level = levels[0]
            for lv in levels:
                if lv.shape[0] >= screen_h:
                    level = lv
            ph, pw = level.shape[:2]
            top_left = quad[0]
            a_vec = (quad[1] - quad[0]) / pw          # world step per photo column
            b_vec = (quad[3] - quad[0]) / ph          # world step per photo row
            hom = cam.K @ np.column_stack([rot @ a_vec, rot @ b_vec, rot @ (top_left - centre)])
            hom = np.array([[1.0, 0.0, -x0], [0.0, 1.0, -y0], [0.0, 0.0, 1.0]]) @ hom
            mask_pts = np.round((pix - [x0, y0]) * 16).astype(np.int32)

            def draw(level=level, hom=hom, x0=x0, y0=y0, x1=x1, y1=y1, mask_pts=mask_pts):
                size = (x1 - x0, y1 - y0)
                warped = cv2.warpPerspective(level, hom, size, flags=cv2.INTER_LINEAR,
                                             borderMode=cv2.BORDER_REPLICATE)
                mask = np.zeros((size[1], size[0]), dtype=np.uint8)
                cv2.fillConvexPoly(mask, mask_pts, 255, cv2.LINE_8, shift=4)
                cv2.copyTo(warped, mask, img[y0:y1, x0:x1])
            mid = ((seg[0][0] + seg[1][0]) / 2.0, (seg[0][1] + seg[1][1]) / 2.0)
            items.append(_Item([seg], draw, math.hypot(*mid)))
        return items
