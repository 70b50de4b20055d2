#!/usr/bin/env python3
"""Saves what sim_bot's camera sees in each world, as PNG files, to look at them.

    source tools/env.sh
    python3 tools/sim_frames.py                      # every world, start pose
    python3 tools/sim_frames.py room_person --ahead 1.0 --out /tmp/frames

For each world it writes <world>.png (the camera at the start pose), <world>_map.png (the
top-down floor map with walls, boxes and targets) and, with --ahead D, <world>_ahead.png (the
robot D metres further along its start heading). Output folder: --out, else
$TEST_ARTIFACTS_DIR/sim_frames, else artifacts/sim_frames in the repository.
"""
import argparse
import math
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "src", "sim_bot", "src"))
sys.path.insert(0, os.path.join(ROOT, "src", "jetbot_control_node", "src"))

import cv2  # noqa: E402

from sim_bot.kinematics import make_model  # noqa: E402
from sim_bot.plot import save_trajectory_plot  # noqa: E402
from sim_bot.renderer import Renderer  # noqa: E402
from sim_bot.sim import Simulation  # noqa: E402
from sim_bot.world import list_worlds, load_world  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("worlds", nargs="*", help="world names (default: all)")
    ap.add_argument("--out", help="output folder")
    ap.add_argument("--ahead", type=float, default=0.0, help="also render D m ahead of the start")
    args = ap.parse_args(argv)
    out = args.out or os.path.join(os.environ.get("TEST_ARTIFACTS_DIR") or os.path.join(ROOT, "artifacts"),
                                   "sim_frames")
    os.makedirs(out, exist_ok=True)
    for name in args.worlds or list_worlds():
        world = load_world(name)
        renderer = Renderer(world)
        sim = Simulation(world, make_model(world.robot))
        targets = [(t, x, y, 1.0) for t, x, y, _, _ in sim.target_poses()]
        poses = [("", world.start_pose)]
        if args.ahead:
            x, y, yaw = world.start_pose
            poses.append(("_ahead", (x + args.ahead * math.cos(yaw), y + args.ahead * math.sin(yaw), yaw)))
        for suffix, pose in poses:
            path = os.path.join(out, "%s%s.png" % (name, suffix))
            cv2.imwrite(path, renderer.render(pose, targets))
            print(path)
        path = os.path.join(out, "%s_map.png" % name)
        save_trajectory_plot(world, renderer.floor, sim, path)
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
