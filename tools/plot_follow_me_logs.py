#!/usr/bin/env python3
"""Plots a follow-me run from the follower's CSV logs (src/workshop/docs/follow_me.md): the
robot's trajectory and the LiDAR front distance over time, with the commands it received.

    source tools/env.sh
    python3 tools/plot_follow_me_logs.py                      # newest run in $ROS_HOME/follow_me_logs
    python3 tools/plot_follow_me_logs.py path/to/follow_me_control_<stamp>.csv -o run.png

The trajectory comes from the odometry columns when the robot published /odom, else from dead
reckoning of the commanded velocities (vx forward, vy left, wz counter-clockwise). The commands
file of the same run (follow_me_commands_<stamp>.csv, beside it) adds the command marks.
Prints a short summary (duration, path length, closest front distance, commands by kind).
"""
import argparse
import collections
import glob
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "src", "workshop", "src"))
from workshop.follow_me.csv_log import read_rows  # noqa: E402


def _num(text):
    try:
        value = float(text)
    except (TypeError, ValueError):
        return None
    return value if math.isfinite(value) else (value if value > 0 else None)


def newest_control_log(log_dir):
    files = sorted(glob.glob(os.path.join(log_dir, "follow_me_control_*.csv")))
    if not files:
        raise SystemExit("no follow_me_control_*.csv in %s" % log_dir)
    return files[-1]


def trajectory(rows):
    """[(t_s, x_m, y_m)] from odometry, else dead reckoning; and which one it was."""
    odom = [(_num(r["t_s"]), _num(r["odom_x_m"]), _num(r["odom_y_m"])) for r in rows]
    odom = [p for p in odom if None not in p]
    if len(odom) >= 2:
        return odom, "odometry"
    x = y = yaw = 0.0
    out, last_t = [], None
    for r in rows:
        t = _num(r["t_s"])
        if t is None:
            continue
        if last_t is not None:
            dt = t - last_t
            vx, vy, wz = (_num(r[k]) or 0.0 for k in ("vx_mps", "vy_mps", "wz_rad_s"))
            x += (vx * math.cos(yaw) - vy * math.sin(yaw)) * dt
            y += (vx * math.sin(yaw) + vy * math.cos(yaw)) * dt
            yaw += wz * dt
        out.append((t, x, y))
        last_t = t
    return out, "dead reckoning of the commands"


def summarize(control_rows, command_rows, traj):
    t = [_num(r["t_s"]) for r in control_rows if _num(r["t_s"]) is not None]
    fronts = [_num(r["d_front_m"]) for r in control_rows]
    fronts = [d for d in fronts if d is not None and math.isfinite(d)]
    path = sum(math.hypot(b[1] - a[1], b[2] - a[2]) for a, b in zip(traj, traj[1:]))
    kinds = collections.Counter(r["command"] or "invalid" for r in command_rows)
    return {"duration_s": (t[-1] - t[0]) if len(t) > 1 else 0.0, "path_m": path,
            "min_front_m": min(fronts) if fronts else float("nan"), "commands": dict(kinds)}


def plot(control_path, out_path=None, commands_path=None):
    rows = read_rows(control_path)
    if not rows:
        raise SystemExit("%s has no rows" % control_path)
    if commands_path is None:
        guess = control_path.replace("follow_me_control_", "follow_me_commands_")
        commands_path = guess if os.path.exists(guess) else None
    commands = read_rows(commands_path) if commands_path else []
    traj, source = trajectory(rows)
    t0 = _num(rows[0]["t_s"])
    fig, (ax_map, ax_d) = plt.subplots(1, 2, figsize=(12, 5))
    ax_map.plot([p[1] for p in traj], [p[2] for p in traj], "-", color="tab:blue", label="robot")
    ax_map.plot(traj[0][1], traj[0][2], "o", color="tab:green", label="start")
    ax_map.plot(traj[-1][1], traj[-1][2], "s", color="tab:red", label="end")
    ax_map.set_aspect("equal", adjustable="datalim")
    ax_map.set_xlabel("x (m)")
    ax_map.set_ylabel("y (m)")
    ax_map.set_title("trajectory (%s)" % source)
    ax_map.legend(loc="best", fontsize=8)

    ts = [(_num(r["t_s"]) or t0) - t0 for r in rows]
    fronts = [_num(r["d_front_m"]) for r in rows]
    ax_d.plot(ts, [d if d is not None and math.isfinite(d) else float("nan") for d in fronts],
              color="tab:blue", label="LiDAR front distance (m)")
    ax_d.plot(ts, [_num(r["vx_mps"]) or 0.0 for r in rows], color="tab:orange", label="vx (m/s)")
    ax_d.plot(ts, [_num(r["vy_mps"]) or 0.0 for r in rows], color="tab:green", label="vy (m/s)")
    ax_d.plot(ts, [_num(r["wz_rad_s"]) or 0.0 for r in rows], color="tab:purple", label="wz (rad/s)")
    marks = collections.defaultdict(list)
    for r in commands:
        tc = _num(r["t_s"])
        if tc is not None:
            marks[r["command"] or "invalid"].append(tc - t0)
    for i, (name, times) in enumerate(sorted(marks.items())):
        ax_d.plot(times, [-0.3 - 0.1 * i] * len(times), "|", markersize=8, label="cmd " + name)
    ax_d.set_xlabel("time (s)")
    ax_d.set_title("front distance, velocities, commands")
    ax_d.grid(True, alpha=0.3)
    ax_d.legend(loc="upper right", fontsize=7)
    fig.tight_layout()
    out_path = out_path or os.path.splitext(control_path)[0] + ".png"
    fig.savefig(out_path, dpi=100)
    plt.close(fig)
    return out_path, summarize(rows, commands, traj)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("control_csv", nargs="?", help="follow_me_control_<stamp>.csv (default: newest)")
    ap.add_argument("-o", "--out", help="PNG to write (default: beside the CSV)")
    ap.add_argument("--log-dir", help="where to look for the newest run (default: $ROS_HOME/follow_me_logs)")
    args = ap.parse_args(argv)
    path = args.control_csv
    if not path:
        log_dir = args.log_dir or os.path.join(os.environ.get("ROS_HOME") or os.path.expanduser("~/.ros"),
                                               "follow_me_logs")
        path = newest_control_log(log_dir)
    out, summary = plot(path, args.out)
    print("wrote %s" % out)
    print("duration %.1f s, path %.2f m, closest front distance %.2f m, commands %s" % (
        summary["duration_s"], summary["path_m"], summary["min_front_m"], summary["commands"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
