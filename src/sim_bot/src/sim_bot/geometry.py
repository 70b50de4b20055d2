"""2-D geometry helpers of the simulator (ROS-free, numpy). All lengths in metres."""
import math

import numpy as np


def as_points(points):
    """Any sequence of (x, y) -> float array of shape (N, 2)."""
    arr = np.asarray(points, dtype=float)
    if arr.ndim != 2 or arr.shape[1] != 2 or len(arr) == 0:
        raise ValueError("expected a list of [x, y] points, got shape %s" % (arr.shape,))
    if not np.all(np.isfinite(arr)):
        raise ValueError("points must be finite numbers")
    return arr


def _arc_points(corner, prev_pt, next_pt, radius_m, step_m):
    """Points of the fillet of radius radius_m that rounds `corner` between two straight legs."""
    d_in = corner - prev_pt
    d_out = next_pt - corner
    len_in, len_out = np.linalg.norm(d_in), np.linalg.norm(d_out)
    if len_in < 1e-9 or len_out < 1e-9:
        return [corner]
    u_in, u_out = d_in / len_in, d_out / len_out
    turn = math.atan2(u_in[0] * u_out[1] - u_in[1] * u_out[0], float(np.dot(u_in, u_out)))
    if abs(turn) < 1e-6:
        return [corner]
    # The fillet is tangent to both legs at distance `tangent` from the corner; never
    # longer than half a leg so neighbouring fillets do not overlap.
    tangent = min(radius_m * math.tan(abs(turn) / 2.0), 0.5 * len_in, 0.5 * len_out)
    radius = tangent / math.tan(abs(turn) / 2.0)
    start = corner - u_in * tangent
    left_normal = np.array([-u_in[1], u_in[0]])
    centre = start + left_normal * radius * (1.0 if turn > 0 else -1.0)
    a0 = math.atan2(start[1] - centre[1], start[0] - centre[0])
    n = max(2, int(math.ceil(abs(turn) * radius / step_m)) + 1)
    angles = a0 + np.linspace(0.0, turn, n)
    return list(np.stack([centre[0] + radius * np.cos(angles),
                          centre[1] + radius * np.sin(angles)], axis=1))


def fillet_polyline(points, radius_m, closed=False, step_m=0.02):
    """Rounds every interior corner (every corner when closed) with circular arcs.

    Returns an (N, 2) array; a closed result repeats its first point at the end.
    """
    pts = as_points(points)
    if closed and np.allclose(pts[0], pts[-1]):
        pts = pts[:-1]
    if radius_m <= 0 or len(pts) < 3:
        out = pts
    else:
        out = []
        n = len(pts)
        idx = range(n) if closed else range(1, n - 1)
        if not closed:
            out.append(pts[0])
        for i in idx:
            out.extend(_arc_points(pts[i], pts[i - 1], pts[(i + 1) % n], radius_m, step_m))
        if not closed:
            out.append(pts[-1])
        out = np.asarray(out)
    if closed:
        out = np.vstack([out, out[:1]])
    return out


def rounded_rectangle(center, size, radius_m, yaw_rad=0.0, step_m=0.02):
    """Closed polyline of a rectangle (size = [width_x, height_y]) with rounded corners."""
    cx, cy = center
    hw, hh = size[0] / 2.0, size[1] / 2.0
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    corners = [(-hw, -hh), (hw, -hh), (hw, hh), (-hw, hh)]
    pts = [(cx + c * x - s * y, cy + s * x + c * y) for x, y in corners]
    return fillet_polyline(pts, radius_m, closed=True, step_m=step_m)


def strip_polygon(points, width_m):
    """Polygon of a band of width width_m centred on an open polyline (mitred joints)."""
    pts = as_points(points)
    half = width_m / 2.0
    seg = np.diff(pts, axis=0)
    seg_len = np.linalg.norm(seg, axis=1)
    keep = np.concatenate([[True], seg_len > 1e-9])
    pts = pts[keep]
    seg = np.diff(pts, axis=0)
    seg /= np.linalg.norm(seg, axis=1)[:, None]
    normals = np.stack([-seg[:, 1], seg[:, 0]], axis=1)
    vn = np.empty_like(pts)
    vn[0], vn[-1] = normals[0], normals[-1]
    if len(pts) > 2:
        avg = normals[:-1] + normals[1:]
        avg /= np.maximum(np.linalg.norm(avg, axis=1), 1e-9)[:, None]
        # Mitre length so the band keeps its width through the joint.
        cos_half = np.maximum(np.sum(avg * normals[1:], axis=1), 0.2)
        vn[1:-1] = avg / cos_half[:, None]
    left = pts + vn * half
    right = pts - vn * half
    return np.vstack([left, right[::-1]])


def points_in_polygon(xs, ys, polygon):
    """Even-odd rule: boolean array, True where (xs, ys) lies inside polygon ((N, 2))."""
    xs = np.asarray(xs, dtype=float)
    ys = np.asarray(ys, dtype=float)
    poly = as_points(polygon)
    inside = np.zeros(np.broadcast(xs, ys).shape, dtype=bool)
    x0, y0 = poly[:, 0], poly[:, 1]
    x1, y1 = np.roll(x0, -1), np.roll(y0, -1)
    for ax, ay, bx, by in zip(x0, y0, x1, y1):
        crosses = (ay > ys) != (by > ys)
        with np.errstate(divide="ignore", invalid="ignore"):
            x_at = ax + (ys - ay) * (bx - ax) / (by - ay)
        inside ^= crosses & (xs < x_at)
    return inside


def point_segments_distance(px, py, seg_a, seg_b):
    """Distance (m) from one point to each segment a[i]-b[i]; returns an array of len(a)."""
    a = np.asarray(seg_a, dtype=float).reshape(-1, 2)
    b = np.asarray(seg_b, dtype=float).reshape(-1, 2)
    if len(a) == 0:
        return np.zeros(0)
    ab = b - a
    ap = np.array([px, py]) - a
    denom = np.sum(ab * ab, axis=1)
    t = np.where(denom > 0, np.sum(ap * ab, axis=1) / np.where(denom > 0, denom, 1.0), 0.0)
    t = np.clip(t, 0.0, 1.0)
    closest = a + ab * t[:, None]
    return np.hypot(px - closest[:, 0], py - closest[:, 1])


def polyline_segments(points):
    """(a, b) arrays of the consecutive segments of a polyline."""
    pts = as_points(points)
    return pts[:-1], pts[1:]


def ray_segments(origin, directions, seg_a, seg_b):
    """Distance along each unit ray to the nearest of the segments (inf where none is hit).

    origin: (2,), directions: (R, 2) unit vectors, seg_a/seg_b: (S, 2). Returns (R,).
    """
    d = np.asarray(directions, dtype=float)
    if len(seg_a) == 0:
        return np.full(len(d), np.inf)
    a = np.asarray(seg_a, dtype=float)
    e = np.asarray(seg_b, dtype=float) - a
    w = a - np.asarray(origin, dtype=float)
    # Solve origin + t d = a + s e for every ray/segment pair (Cramer's rule).
    den = d[:, None, 0] * e[None, :, 1] - d[:, None, 1] * e[None, :, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (w[None, :, 0] * e[None, :, 1] - w[None, :, 1] * e[None, :, 0]) / den
        s = (w[None, :, 0] * d[:, None, 1] - w[None, :, 1] * d[:, None, 0]) / den
    ok = (np.abs(den) > 1e-12) & (t > 0) & (s >= 0) & (s <= 1)
    t = np.where(ok, t, np.inf)
    return t.min(axis=1)


def ray_circles(origin, directions, centres, radii):
    """Distance along each unit ray to the nearest circle (inf where none is hit). (R,)"""
    d = np.asarray(directions, dtype=float)
    if len(centres) == 0:
        return np.full(len(d), np.inf)
    c = np.asarray(centres, dtype=float) - np.asarray(origin, dtype=float)
    r = np.asarray(radii, dtype=float)
    proj = d @ c.T                                  # (R, C) distance to the closest approach
    perp2 = np.sum(c * c, axis=1)[None, :] - proj ** 2
    half = np.sqrt(np.maximum(r[None, :] ** 2 - perp2, 0.0))
    t = proj - half
    ok = (perp2 <= r[None, :] ** 2) & (t > 0)
    t = np.where(ok, t, np.inf)
    return t.min(axis=1)
