"""Top-down trajectory plot of a run (PNG), for teachers who want to see the path (ROS-free)."""
import os

import numpy as np


def world_start(sim):
    return sim.start_pose


def save_trajectory_plot(world, floor_map, sim, path):
    """Writes a PNG of the world map (floor, lines, walls, boxes), the robot's path and the
    targets' paths. path: output file (its folder is created)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    x0, y0, x1, y1 = world.bounds
    fig, ax = plt.subplots(figsize=(8, 8 * (y1 - y0) / max(x1 - x0, 1e-6) + 0.6), dpi=100)
    ax.imshow(floor_map.image[:, :, ::-1], extent=(x0, x0 + floor_map.res_m * floor_map.image.shape[1],
                                                  floor_map.y_max - floor_map.res_m * floor_map.image.shape[0],
                                                  floor_map.y_max), origin="upper", interpolation="bilinear")
    for wall in world.walls:
        ax.plot([wall.a[0], wall.b[0]], [wall.a[1], wall.b[1]], color="0.25", lw=3)
    for box in world.boxes:
        c = np.vstack([box.corners, box.corners[:1]])
        ax.fill(c[:, 0], c[:, 1], color=np.array(box.color_bgr[::-1]) / 255.0, alpha=0.9)
    trail = np.asarray(sim.trail)
    ax.plot(trail[:, 1], trail[:, 2], color="tab:blue", lw=2, label="robot")
    ax.plot(world_start(sim)[0], world_start(sim)[1], "o", color="tab:green", label="start")
    ax.plot(trail[-1, 1], trail[-1, 2], "s", color="tab:red", label="end")
    for name, pts in sim.target_trails.items():
        pts = np.asarray(pts)
        ax.plot(pts[:, 0], pts[:, 1], "--", color="tab:orange", lw=1.5)
        ax.plot(pts[-1, 0], pts[-1, 1], "^", color="tab:orange", ms=9, label="target %s" % name)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("%s: %.1f s, %d collision(s)" % (world.name, sim.t_s, sim.collision_count))
    ax.legend(loc="upper right", fontsize=8)
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)
    return path
