"""Worlds of the simulator: loading the YAML data files and answering geometric questions.

    from sim_bot.world import load_world
    w = load_world("line_track_yellow")          # a name under sim_bot/worlds/, or a path
    w.distance_to_line(x, y)       # m from (x, y) to the nearest painted line's centre-line
    w.is_floor(x, y)               # False on lava and outside the world's bounds
    w.footprint_on_floor(x, y, yaw)  # the whole robot footprint is on floor
    w.distance_to_obstacles(x, y)  # m from (x, y) to the nearest wall or box
    w.line_polylines               # list of (N, 2) arrays (closed loops repeat their first point)
    w.targets                      # list of Target (name, photo, size, scripted motion)
    w.robot_radius_m               # collision radius of the world's robot model

Coordinates: metres, x east, y north, yaw counter-clockwise from +x (REP 103). The file format is
documented in the package README and in the worlds themselves.
"""
import difflib
import math
import os

import numpy as np
import yaml

from . import geometry
from .kinematics import MODELS, normalize_angle



def _worlds_dir():
    """sim_bot/worlds beside the sources (devel space), else the installed package share."""
    here = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                         "..", "..", "worlds"))
    if os.path.isdir(here):
        return here
    try:
        import rospkg
        return os.path.join(rospkg.RosPack().get_path("sim_bot"), "worlds")
    except Exception:  # no ROS environment: keep the source-tree guess for the error message
        return here


WORLDS_DIR = _worlds_dir()

DEFAULT_CAMERA = {
    "height_m": 0.10,      # lens above the floor
    "tilt_deg": 20.0,      # positive = looking down
    "hfov_deg": 62.0,
    "forward_m": 0.05,     # lens ahead of base_link
    "width_px": 640,
    "height_px": 480,
}
DEFAULT_FLOOR_BGR = (175, 190, 200)      # light warm grey: outside every line colour's HSV range
DEFAULT_LAVA_BGR = (40, 70, 210)         # orange-red
DEFAULT_WALL_BGR = (215, 200, 170)
DEFAULT_SKY_BGR = (235, 225, 215)


class WorldError(ValueError):
    """The world file is missing or malformed; the text names the file and the field."""


def _bgr(value, default, where):
    if value is None:
        return tuple(int(c) for c in default)
    try:
        bgr = tuple(int(c) for c in value)
    except (TypeError, ValueError):
        raise WorldError("%s: colour must be [b, g, r], got %r" % (where, value))
    if len(bgr) != 3 or not all(0 <= c <= 255 for c in bgr):
        raise WorldError("%s: colour must be [b, g, r] in 0..255, got %r" % (where, value))
    return bgr


def _float(spec, key, default, where):
    value = spec.get(key, default)
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise WorldError("%s: %s must be a number, got %r" % (where, key, value))
    if not math.isfinite(value):
        raise WorldError("%s: %s must be finite" % (where, key))
    return value


def _yaw_rad(spec, default_rad=0.0):
    if "yaw_deg" in spec:
        return math.radians(float(spec["yaw_deg"]))
    return float(spec.get("yaw", default_rad))


def _polyline(spec, where):
    """A line/strip given by `points` (+ optional corner_radius_m) or a `rounded_rect`."""
    closed = bool(spec.get("closed", False))
    if "rounded_rect" in spec:
        rr = spec["rounded_rect"]
        return geometry.rounded_rectangle(rr["center"], rr["size"], float(rr.get("radius_m", 0.3)),
                                          math.radians(float(rr.get("yaw_deg", 0.0)))), True
    if "points" not in spec:
        raise WorldError("%s: needs `points` or `rounded_rect`" % where)
    try:
        pts = geometry.fillet_polyline(spec["points"], float(spec.get("corner_radius_m", 0.0)),
                                       closed=closed)
    except ValueError as exc:
        raise WorldError("%s: %s" % (where, exc))
    return pts, closed


class PaintedLine:
    """A painted line on the floor: centre-line polyline, width (m), colour (BGR)."""

    def __init__(self, points, width_m, color_bgr, closed):
        self.points = np.asarray(points, dtype=float)
        self.width_m = float(width_m)
        self.color_bgr = color_bgr
        self.closed = closed


class FloorRegion:
    """A polygon of the floor surface: kind 'floor' (drivable) or 'lava' (not floor)."""

    def __init__(self, kind, polygon, color_bgr, texture, texture_contrast):
        self.kind = kind
        self.polygon = np.asarray(polygon, dtype=float)
        self.color_bgr = color_bgr
        self.texture = texture
        self.texture_contrast = texture_contrast


class LightGradient:
    """Brightness of the floor changing linearly from gain_from at point a to gain_to at point
    b (m), constant beyond them (a sunlit side of the room, light falling off)."""

    def __init__(self, a, b, gain_from, gain_to):
        self.a = np.asarray(a, dtype=float)
        self.b = np.asarray(b, dtype=float)
        self.gain_from = float(gain_from)
        self.gain_to = float(gain_to)

    def gain(self, xs, ys):
        d = self.b - self.a
        t = ((np.asarray(xs) - self.a[0]) * d[0] + (np.asarray(ys) - self.a[1]) * d[1]) / float(d @ d)
        t = np.clip(t, 0.0, 1.0)
        return self.gain_from + (self.gain_to - self.gain_from) * t


class LightPatch:
    """A polygon (m) of the floor whose brightness is multiplied by gain (< 1: a shadow,
    > 1: a sunlit patch); soft_m blurs its edge over about that length."""

    def __init__(self, polygon, gain, soft_m):
        self.polygon = np.asarray(polygon, dtype=float)
        self.gain = float(gain)
        self.soft_m = float(soft_m)


class Wall:
    """A vertical wall segment from a to b (m), height_m tall."""

    def __init__(self, a, b, height_m, color_bgr):
        self.a = np.asarray(a, dtype=float)
        self.b = np.asarray(b, dtype=float)
        self.height_m = float(height_m)
        self.color_bgr = color_bgr


class Box:
    """A box obstacle: centre (m), size [sx, sy] (m), yaw (rad), height (m)."""

    def __init__(self, center, size, yaw_rad, height_m, color_bgr):
        self.center = np.asarray(center, dtype=float)
        self.size = np.asarray(size, dtype=float)
        self.yaw_rad = float(yaw_rad)
        self.height_m = float(height_m)
        self.color_bgr = color_bgr
        c, s = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
        hx, hy = self.size / 2.0
        local = np.array([(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)])
        rot = np.array([[c, -s], [s, c]])
        # Counter-clockwise corners in the world frame.
        self.corners = self.center + local @ rot.T


class Target:
    """A person (or object) of the world: a photo billboard for the camera and a cylinder for
    the LiDAR, with scripted motion.

    Motion (`motion:` in the world file): `waypoints` walked from the home pose, each [x, y],
    [x, y, speed_mps], [x, y, speed_mps, pause_s] or {x, y, speed_mps, pause_s}: walk there at
    `speed_mps` (default: the motion's, 0.5), then stand pause_s seconds;
    `loop: true` walks back home and repeats; `start: auto` starts with the simulation,
    `start: manual` waits for the /sim_bot/start_motion service; `start_delay_s` delays either.
    `pose_at(t)` gives the pose t seconds after the motion was started.
    """

    def __init__(self, spec, index):
        where = "targets[%d]" % index
        self.name = str(spec.get("name", "target%d" % index))
        self.kind = str(spec.get("kind", "person"))
        self.photo = str(spec.get("photo", "cameraman"))
        self.height_m = _float(spec, "height_m", 1.5, where)
        self.width_m = spec.get("width_m")          # None: from the photo's aspect ratio
        if self.width_m is not None:
            self.width_m = _float(spec, "width_m", 1.0, where)
        self.elevation_m = _float(spec, "elevation_m", 0.0, where)
        self.radius_m = _float(spec, "radius_m", 0.175, where)
        self.x0 = _float(spec, "x", 0.0, where)
        self.y0 = _float(spec, "y", 0.0, where)
        self.yaw0 = _yaw_rad(spec)
        motion = spec.get("motion") or {}
        self.start = str(motion.get("start", "auto"))
        if self.start not in ("auto", "manual"):
            raise WorldError("%s.motion.start must be auto or manual, got %r" % (where, self.start))
        self.start_delay_s = _float(motion, "start_delay_s", 0.0, where)
        self.loop = bool(motion.get("loop", False))
        speed = _float(motion, "speed_mps", 0.5, where)
        # Legs: (from_xy, to_xy, duration_s, heading_rad, walking). A pause is a leg that
        # stays put, keeps the heading of the walk before it and does not count as moving.
        legs = []
        prev = np.array([self.x0, self.y0])
        heading = self.yaw0
        waypoints = list(motion.get("waypoints") or [])
        if self.loop and waypoints:
            waypoints.append([self.x0, self.y0])
        for wp in waypoints:
            if isinstance(wp, dict):
                xy = (wp.get("x"), wp.get("y"))
                leg_speed = wp.get("speed_mps", speed)
                pause = wp.get("pause_s", 0.0)
            elif isinstance(wp, (list, tuple)) and len(wp) in (2, 3, 4):
                xy = wp[:2]
                leg_speed = wp[2] if len(wp) >= 3 else speed
                pause = wp[3] if len(wp) == 4 else 0.0
            else:
                raise WorldError("%s.motion.waypoints: [x, y], [x, y, speed_mps], "
                                 "[x, y, speed_mps, pause_s] or {x, y, speed_mps, pause_s}, got %r"
                                 % (where, wp))
            try:
                nxt = np.array([float(xy[0]), float(xy[1])])
                leg_speed, pause = float(leg_speed), float(pause)
            except (TypeError, ValueError):
                raise WorldError("%s.motion.waypoints: numbers expected, got %r" % (where, wp))
            if not (leg_speed > 0 and pause >= 0 and np.all(np.isfinite(nxt))):
                raise WorldError("%s.motion: speeds must be positive and pauses >= 0, got %r"
                                 % (where, wp))
            dist = float(np.linalg.norm(nxt - prev))
            if dist > 0:
                heading = math.atan2(nxt[1] - prev[1], nxt[0] - prev[0])
                legs.append((prev, nxt, dist / leg_speed, heading, True))
            if pause > 0:
                legs.append((nxt, nxt, pause, heading, False))
            prev = nxt
        self.legs = legs
        self.path_duration_s = sum(leg[2] for leg in legs)

    @property
    def x(self):
        """Home x (m): where the target stands before its motion starts."""
        return self.x0

    @property
    def y(self):
        """Home y (m)."""
        return self.y0

    @property
    def yaw(self):
        """Home heading (rad); billboards always face the camera whatever the heading."""
        return self.yaw0

    @property
    def has_motion(self):
        return self.path_duration_s > 0

    def pose_at(self, t_s):
        """(x_m, y_m, yaw_rad, moving) t_s seconds after the motion was started (None: not).

        yaw is the walking direction (the heading of the last walk while pausing or done)."""
        if t_s is None or not self.has_motion:
            return self.x0, self.y0, self.yaw0, False
        t = t_s - self.start_delay_s
        if t <= 0:
            return self.x0, self.y0, self.yaw0, False
        if self.loop:
            t = t % self.path_duration_s
        elif t >= self.path_duration_s:
            _, b, _, heading, _ = self.legs[-1]
            return float(b[0]), float(b[1]), heading, False
        for a, b, dur, heading, walking in self.legs:
            if t <= dur:
                p = a + (b - a) * (t / dur)
                return float(p[0]), float(p[1]), heading, walking
            t -= dur
        _, b, _, heading, _ = self.legs[-1]
        return float(b[0]), float(b[1]), heading, False


def gesture_width_scale(t_s, period_s=1.0, count=3, amplitude=0.6):
    """Width factor of a billboard t_s seconds into the arm gesture (1 outside the gesture).

    The person opens and closes their arms `count` times: the width goes 1 -> 1+amplitude -> 1
    once per period_s (a raised cosine, so the bounding-box width oscillates smoothly).
    """
    if t_s is None or t_s < 0 or t_s >= count * period_s:
        return 1.0
    return 1.0 + amplitude * 0.5 * (1.0 - math.cos(2.0 * math.pi * t_s / period_s))


class World:
    """A parsed world file. Build it with load_world()."""

    def __init__(self, spec, source="<dict>"):
        if not isinstance(spec, dict):
            raise WorldError("%s: a world file must be a mapping" % source)
        self.source = source
        self._load_header(spec)
        self._load_floor(spec.get("floor") or {})
        self._load_lighting(spec.get("lighting") or {})
        self._load_lines(spec.get("lines") or [])
        self._load_walls(spec.get("walls") or [])
        self._load_boxes(spec.get("boxes") or [])
        self._load_targets(spec.get("targets") or [])
        self._index_segments()

    # --- loading, one section of the world file per step ----------------------------------
    def _load_header(self, spec):
        """name, description, robot model, start pose, camera mount, bounds, sky colour."""
        source = self.source
        self.name = str(spec.get("name", os.path.splitext(os.path.basename(source))[0]))
        self.description = str(spec.get("description", ""))
        self.robot = str(spec.get("robot", "jetbot"))
        if self.robot not in MODELS:
            raise WorldError("%s: robot must be one of %s" % (source, sorted(MODELS)))
        start = spec.get("start") or {}
        self.start_pose = (_float(start, "x", 0.0, "start"), _float(start, "y", 0.0, "start"),
                           normalize_angle(_yaw_rad(start)))
        camera = dict(DEFAULT_CAMERA)
        camera.update(spec.get("camera") or {})
        self.camera = camera
        bounds = spec.get("bounds", [-3.0, -3.0, 3.0, 3.0])
        if len(bounds) != 4 or bounds[0] >= bounds[2] or bounds[1] >= bounds[3]:
            raise WorldError("%s: bounds must be [xmin, ymin, xmax, ymax]" % source)
        self.bounds = tuple(float(b) for b in bounds)
        self.sky_bgr = _bgr(spec.get("sky_color"), DEFAULT_SKY_BGR, "sky_color")

    def _load_floor(self, floor):
        """The floor outside every region (floor or lava), its texture, and the regions."""
        source = self.source
        self.floor_kind = str(floor.get("kind", "floor"))     # what lies outside all regions
        if self.floor_kind not in ("floor", "lava"):
            raise WorldError("%s: floor.kind must be floor or lava" % source)
        self.floor_bgr = _bgr(floor.get("color"), DEFAULT_FLOOR_BGR if self.floor_kind == "floor"
                              else DEFAULT_LAVA_BGR, "floor.color")
        self.floor_texture = floor.get("texture", "gravel")
        self.floor_texture_contrast = _float(floor, "texture_contrast", 0.08, "floor")
        self.floor_texture_tile_m = _float(floor, "texture_tile_m", 0.6, "floor")
        self.floor_resolution_m = _float(floor, "resolution_m", 0.0025, "floor")
        self.regions = []
        for i, reg in enumerate(floor.get("regions") or []):
            where = "floor.regions[%d]" % i
            kind = str(reg.get("kind", "floor"))
            if kind not in ("floor", "lava"):
                raise WorldError("%s.kind must be floor or lava" % where)
            if "strip" in reg:
                pts, _ = _polyline(reg["strip"], where + ".strip")
                polygon = geometry.strip_polygon(pts, _float(reg["strip"], "width_m", 0.5, where))
            elif "polygon" in reg:
                polygon = geometry.as_points(reg["polygon"])
            else:
                raise WorldError("%s: needs `polygon` or `strip`" % where)
            default = DEFAULT_LAVA_BGR if kind == "lava" else DEFAULT_FLOOR_BGR
            self.regions.append(FloorRegion(kind, polygon, _bgr(reg.get("color"), default, where),
                                            reg.get("texture", self.floor_texture),
                                            _float(reg, "texture_contrast",
                                                   self.floor_texture_contrast, where)))

    def _load_lighting(self, lighting):
        """Light on the floor: a linear brightness gradient and shadow (or sunlit) polygons."""
        self.light_gradient = None
        grad = lighting.get("gradient")
        if grad:
            where = "lighting.gradient"
            try:
                a = (float(grad["from"][0]), float(grad["from"][1]))
                b = (float(grad["to"][0]), float(grad["to"][1]))
            except (KeyError, TypeError, ValueError, IndexError):
                raise WorldError("%s: needs from: [x, y] and to: [x, y]" % where)
            if a == b:
                raise WorldError("%s: from and to must differ" % where)
            self.light_gradient = LightGradient(a, b, _float(grad, "gain_from", 1.0, where),
                                                _float(grad, "gain_to", 1.0, where))
        self.light_patches = []
        for i, sh in enumerate(lighting.get("shadows") or []):
            where = "lighting.shadows[%d]" % i
            if "polygon" not in sh:
                raise WorldError("%s: needs `polygon`" % where)
            gain = _float(sh, "gain", 0.55, where)
            soft = _float(sh, "soft_m", 0.0, where)
            if gain < 0 or soft < 0:
                raise WorldError("%s: gain and soft_m must be >= 0" % where)
            self.light_patches.append(LightPatch(geometry.as_points(sh["polygon"]), gain, soft))

    def _load_lines(self, lines):
        self.lines = []
        for i, ln in enumerate(lines):
            where = "lines[%d]" % i
            pts, closed = _polyline(ln, where)
            self.lines.append(PaintedLine(pts, _float(ln, "width_m", 0.03, where),
                                          _bgr(ln.get("color"), (0, 220, 255), where), closed))

    def _load_walls(self, walls):
        self.walls = []
        for i, wl in enumerate(walls):
            where = "walls[%d]" % i
            height = _float(wl, "height_m", 0.5, where)
            color = _bgr(wl.get("color"), DEFAULT_WALL_BGR, where)
            if "room" in wl:      # [xmin, ymin, xmax, ymax] -> four walls
                x0, y0, x1, y1 = [float(v) for v in wl["room"]]
                corners = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
                for k in range(4):
                    self.walls.append(Wall(corners[k], corners[(k + 1) % 4], height, color))
            elif "points" in wl:  # a polyline of walls
                pts = geometry.as_points(wl["points"])
                for a, b in zip(pts[:-1], pts[1:]):
                    self.walls.append(Wall(a, b, height, color))
            else:
                self.walls.append(Wall(wl["from"], wl["to"], height, color))

    def _load_boxes(self, boxes):
        self.boxes = []
        for i, bx in enumerate(boxes):
            where = "boxes[%d]" % i
            self.boxes.append(Box(bx["center"], bx["size"], math.radians(float(bx.get("yaw_deg", 0))),
                                  _float(bx, "height_m", 0.3, where),
                                  _bgr(bx.get("color"), (70, 140, 60), where)))

    def _load_targets(self, targets):
        self.targets = [Target(t, i) for i, t in enumerate(targets)]
        names = [t.name for t in self.targets]
        if len(set(names)) != len(names):
            raise WorldError("%s: target names must be unique, got %s" % (self.source, names))

    def _index_segments(self):
        """Obstacle segments (walls + box edges) for distances and LiDAR rays, line segments for
        distance_to_line."""
        seg_a, seg_b = [], []
        for wall in self.walls:
            seg_a.append(wall.a)
            seg_b.append(wall.b)
        for box in self.boxes:
            for k in range(4):
                seg_a.append(box.corners[k])
                seg_b.append(box.corners[(k + 1) % 4])
        self.obstacle_seg_a = np.asarray(seg_a, dtype=float).reshape(-1, 2)
        self.obstacle_seg_b = np.asarray(seg_b, dtype=float).reshape(-1, 2)
        line_a, line_b = [], []
        for line in self.lines:
            a, b = geometry.polyline_segments(line.points)
            line_a.append(a)
            line_b.append(b)
        self._line_a = np.vstack(line_a) if line_a else np.zeros((0, 2))
        self._line_b = np.vstack(line_b) if line_b else np.zeros((0, 2))

    # --- the API other packages' tests use ---------------------------------------------------
    @property
    def line_polylines(self):
        """Centre-lines of the painted lines, (N, 2) arrays in m (closed loops end at the start)."""
        return [line.points for line in self.lines]

    @property
    def robot_radius_m(self):
        """Collision radius (m) of the world's robot model (jetbot 0.09, mecanum 0.17)."""
        return MODELS[self.robot].radius_m

    def target(self, name):
        for t in self.targets:
            if t.name == name:
                return t
        raise KeyError("world %s has no target %r" % (self.name, name))

    def distance_to_line(self, x, y):
        """Distance (m) from (x, y) to the nearest painted line's centre-line (inf: no line)."""
        if len(self._line_a) == 0:
            return math.inf
        return float(geometry.point_segments_distance(x, y, self._line_a, self._line_b).min())

    def in_bounds(self, x, y):
        x0, y0, x1, y1 = self.bounds
        return x0 <= x <= x1 and y0 <= y <= y1

    def is_floor(self, x, y):
        """True when (x, y) is drivable floor: inside the bounds and not on lava."""
        return bool(self.floor_mask(np.array([x]), np.array([y]))[0])

    def floor_mask(self, xs, ys):
        """Vectorised is_floor over arrays of coordinates (m)."""
        xs = np.asarray(xs, dtype=float)
        ys = np.asarray(ys, dtype=float)
        x0, y0, x1, y1 = self.bounds
        floor = np.full(xs.shape, self.floor_kind == "floor")
        for region in self.regions:   # later regions paint over earlier ones
            inside = geometry.points_in_polygon(xs, ys, region.polygon)
            floor = np.where(inside, region.kind == "floor", floor)
        return floor & (xs >= x0) & (xs <= x1) & (ys >= y0) & (ys <= y1)

    def footprint_points(self, x, y, yaw, per_side=5):
        """Points (m) on the outline and centre of the robot's rectangular footprint."""
        model = MODELS[self.robot]
        hl, hw = model.length_m / 2.0, model.width_m / 2.0
        s = np.linspace(-1.0, 1.0, per_side)
        local = np.vstack([np.stack([hl * s, np.full_like(s, hw)], 1),
                           np.stack([hl * s, np.full_like(s, -hw)], 1),
                           np.stack([np.full_like(s, hl), hw * s], 1),
                           np.stack([np.full_like(s, -hl), hw * s], 1),
                           [[0.0, 0.0]]])
        c, sn = math.cos(yaw), math.sin(yaw)
        return np.stack([x + c * local[:, 0] - sn * local[:, 1],
                         y + sn * local[:, 0] + c * local[:, 1]], axis=1)

    def footprint_on_floor(self, x, y, yaw):
        """True when the whole rectangular footprint of the robot at (x, y, yaw) is on floor."""
        pts = self.footprint_points(x, y, yaw)
        return bool(np.all(self.floor_mask(pts[:, 0], pts[:, 1])))

    def distance_to_obstacles(self, x, y):
        """Distance (m) from (x, y) to the nearest wall or box edge (0 inside a box; inf: none)."""
        if len(self.obstacle_seg_a) == 0:
            return math.inf
        for box in self.boxes:
            if geometry.points_in_polygon(np.array([x]), np.array([y]), box.corners)[0]:
                return 0.0
        return float(geometry.point_segments_distance(x, y, self.obstacle_seg_a,
                                                      self.obstacle_seg_b).min())


def world_path(name_or_path):
    """Resolves a world name (worlds/<name>.yaml) or a path to a file path."""
    if os.path.isfile(name_or_path):
        return name_or_path
    candidate = os.path.join(WORLDS_DIR, name_or_path)
    if not candidate.endswith((".yaml", ".yml")):
        candidate += ".yaml"
    if os.path.isfile(candidate):
        return candidate
    known = list_worlds()
    close = difflib.get_close_matches(os.path.splitext(os.path.basename(name_or_path))[0], known, n=3,
                                      cutoff=0.6)
    hint = ("\ndid you mean world:=%s?" % " or world:=".join(close)) if close else ""
    raise WorldError("world %r not found (neither a file nor one of: %s)%s"
                     % (name_or_path, ", ".join(known), hint))


def list_worlds():
    """Names of the worlds shipped in sim_bot/worlds/."""
    if not os.path.isdir(WORLDS_DIR):
        return []
    return sorted(os.path.splitext(f)[0] for f in os.listdir(WORLDS_DIR) if f.endswith(".yaml"))


def load_world(name_or_path):
    """Loads a world by name (sim_bot/worlds/<name>.yaml) or path; raises WorldError."""
    path = world_path(name_or_path)
    try:
        with open(path) as f:
            spec = yaml.safe_load(f)
    except yaml.YAMLError as exc:
        raise WorldError("%s: not valid YAML: %s" % (path, exc))
    try:
        return World(spec, source=path)
    except (KeyError, TypeError, IndexError) as exc:
        raise WorldError("%s: malformed world (%s: %s)" % (path, type(exc).__name__, exc))
