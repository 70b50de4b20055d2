"""Top-down trajectory plot of a run (PNG), for teachers who want to see the path (ROS-free).

The map shows the robot's path and the targets' paths with time markers (the same colour and
label on both paths at the same instant, joined by a thin line), so that a follower reads as
following; a second panel shows the distance from the robot to each person over time.
"""
import math
import os

import numpy as np

# Marker spacing: the smallest of these that puts at most MAX_MARKERS markers on the run.
MARKER_PERIODS_S = (1.0, 2.0, 5.0, 10.0, 20.0, 30.0, 60.0, 120.0, 300.0)
MAX_MARKERS = 12


def world_start(sim):
    return sim.start_pose


def marker_period_s(duration_s):
    """Time between two markers (s) for a run of duration_s seconds."""
    for period in MARKER_PERIODS_S:
        if duration_s / period <= MAX_MARKERS:
            return period
    return MARKER_PERIODS_S[-1]


def marker_indices(times_s, period_s):
    """Indices of the samples closest after each multiple of period_s (0 excluded), per run:
    times restart at 0 after a reset, and each run gets its own markers. NaN rows are breaks."""
    picked = []
    next_mark = period_s
    previous = -math.inf
    for i, t in enumerate(times_s):
        if not math.isfinite(t):
            continue
        if t < previous:                # a reset: a new run starts at t = 0
            next_mark = period_s
        previous = t
        if t >= next_mark - 1e-9:
            picked.append(i)
            next_mark = (math.floor(t / period_s + 1e-9) + 1) * period_s
    return picked


def target_distances_m(trail, target_trail):
    """Robot centre to target centre (m) per trail sample; both trails are sampled together."""
    trail = np.asarray(trail, dtype=float)
    pts = np.asarray(target_trail, dtype=float)
    n = min(len(trail), len(pts))
    return np.hypot(trail[:n, 1] - pts[:n, 0], trail[:n, 2] - pts[:n, 1])


def _draw_map(ax, world, floor_map):
    x0, y0, x1, y1 = world.bounds
    h, w = floor_map.image.shape[:2]
    ax.imshow(floor_map.image[:, :, ::-1], extent=(x0, x0 + floor_map.res_m * w,
                                                  floor_map.y_max - floor_map.res_m * h,
                                                  floor_map.y_max), origin="upper", interpolation="bilinear")
    for wall in world.walls:
        ax.plot([wall.a[0], wall.b[0]], [wall.a[1], wall.b[1]], color="0.25", lw=3)
    for box in world.boxes:
        c = np.vstack([box.corners, box.corners[:1]])
        ax.fill(c[:, 0], c[:, 1], color=np.array(box.color_bgr[::-1]) / 255.0, alpha=0.9)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")


def marker_labels(trail, indices, min_gap_m=0.15):
    """(index, text) of the robot's marker labels: markers closer than min_gap_m to the first of
    their group (the robot stood still) share one label, "30-40 s"."""
    labels = []
    group = []
    for i in list(indices) + [None]:
        if i is not None and group and math.hypot(trail[i, 1] - trail[group[0], 1],
                                                  trail[i, 2] - trail[group[0], 2]) < min_gap_m:
            group.append(i)
            continue
        if group:
            first, last = trail[group[0], 0], trail[group[-1], 0]
            text = "%.0f s" % first if len(group) == 1 else "%.0f-%.0f s" % (first, last)
            labels.append((group[0], text))
        group = [i] if i is not None else []
    return labels


def _draw_time_markers(ax, trail, target_trails, indices, cmap, t_max_s):
    for i, text in marker_labels(trail, indices):
        ax.annotate(text, (trail[i, 1], trail[i, 2]), xytext=(5, -11), textcoords="offset points",
                    fontsize=7)
    for i in indices:
        t, x, y = trail[i, 0], trail[i, 1], trail[i, 2]
        colour = cmap(t / t_max_s if t_max_s > 0 else 0.0)
        ax.plot(x, y, "o", ms=7, mfc=colour, mec="black", mew=0.6, zorder=5)
        for pts in target_trails:
            if i < len(pts) and np.all(np.isfinite(pts[i])):
                ax.plot(pts[i, 0], pts[i, 1], "D", ms=6, mfc=colour, mec="black", mew=0.6, zorder=5)
                ax.plot([x, pts[i, 0]], [y, pts[i, 1]], ":", color=colour, lw=1.0, zorder=4)


def save_trajectory_plot(world, floor_map, sim, path):
    """Writes a PNG of the world map (floor, lines, walls, boxes), the robot's path and the
    targets' paths with time markers, and (when the world has people) the robot-to-person
    distance over time. path: output file (its folder is created)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    trail = np.asarray(sim.trail, dtype=float)
    names = list(sim.target_trails)
    target_trails = [np.asarray(sim.target_trails[n], dtype=float) for n in names]
    people = [k for k, t in enumerate(world.targets) if t.kind == "person" and t.name in names]
    x0, y0, x1, y1 = world.bounds
    map_h_in = 8 * (y1 - y0) / max(x1 - x0, 1e-6) + 0.6
    panel_h_in = 2.4 if people else 0.0
    fig = plt.figure(figsize=(8, map_h_in + panel_h_in), dpi=100)
    grid = fig.add_gridspec(2 if people else 1, 1, height_ratios=[map_h_in, panel_h_in] if people else [1])
    ax = fig.add_subplot(grid[0])
    _draw_map(ax, world, floor_map)

    times = trail[:, 0]
    t_max_s = float(np.nanmax(times)) if np.any(np.isfinite(times)) else 0.0
    period = marker_period_s(t_max_s)
    cmap = plt.get_cmap("viridis")
    ax.plot(trail[:, 1], trail[:, 2], color="tab:blue", lw=2, label="robot")
    for name, pts in zip(names, target_trails):
        ax.plot(pts[:, 0], pts[:, 1], "--", color="tab:orange", lw=1.5)
        ax.plot(pts[-1, 0], pts[-1, 1], "^", color="tab:orange", ms=9, label="target %s" % name)
    _draw_time_markers(ax, trail, target_trails, marker_indices(times, period), cmap, t_max_s)
    ax.plot(world_start(sim)[0], world_start(sim)[1], "o", color="tab:green", label="start")
    ax.plot(trail[-1, 1], trail[-1, 2], "s", color="tab:red", label="end")
    ax.plot([], [], "o", mfc="white", mec="black", label="robot every %.0f s" % period)
    if target_trails:
        ax.plot([], [], "D", mfc="white", mec="black", label="target at the same time")
    ax.set_title("%s: %.1f s, %d collision(s)" % (world.name, sim.t_s, sim.collision_count))
    ax.legend(loc="upper right", fontsize=8)

    if people:
        dax = fig.add_subplot(grid[1])
        for k in people:
            name = world.targets[k].name
            dist = target_distances_m(trail, sim.target_trails[name])
            dax.plot(times[:len(dist)], dist, color="tab:purple", lw=1.8, label="robot to %s" % name)
        for i in marker_indices(times, period):
            dax.axvline(times[i], color=cmap(times[i] / t_max_s if t_max_s > 0 else 0.0), lw=0.8, ls=":")
        dax.set_xlabel("time (s)")
        dax.set_ylabel("distance (m)")
        dax.set_ylim(bottom=0.0)
        dax.grid(alpha=0.3)
        dax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)
    return path
