"""tools/plot_follow_me_logs.py on CSV logs written by the follower's own logger."""
import importlib.util
import math
import os

from workshop.follow_me import csv_log

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def load_tool():
    spec = importlib.util.spec_from_file_location("plot_follow_me_logs",
                                                  os.path.join(ROOT, "tools", "plot_follow_me_logs.py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def write_run(tmp_path, with_odom):
    commands, control = csv_log.open_run_logs(str(tmp_path), stamp="20260101-120000")
    # 2 s forward at 0.5 m/s, a quarter turn in 2 s (pi/4 rad/s), 2 s forward: an L, 2 m of path
    t = 0.0
    x = y = yaw = 0.0
    for i in range(61):
        phase = 0 if t < 2.0 else (1 if t < 4.0 else 2)
        vx, wz = (0.5, 0.0) if phase != 1 else (0.0, math.pi / 4)
        control.write(t_s=100.0 + t, state="following", vx_mps=vx, vy_mps=0.0, wz_rad_s=wz,
                      d_front_m=3.0 - 0.02 * i, front_blocked=False, left_blocked=False,
                      right_blocked=False, odom_x_m=x if with_odom else None,
                      odom_y_m=y if with_odom else None, odom_yaw_rad=yaw if with_odom else None,
                      voltage_v=12.1, reason="test")
        x += vx * math.cos(yaw) * 0.1
        y += vx * math.sin(yaw) * 0.1
        yaw += wz * 0.1
        t += 0.1
    commands.write(t_s=100.0, command="activate", accepted=True, note="")
    commands.write(t_s=101.0, command="", accepted=False, note="malformed JSON: '{'")
    commands.close()
    control.close()
    return control.path


def test_plot_from_dead_reckoning_and_from_odometry(tmp_path):
    tool = load_tool()
    for with_odom in (False, True):
        path = write_run(tmp_path, with_odom)
        out = str(tmp_path / ("run_%d.png" % with_odom))
        written, summary = tool.plot(path, out)
        assert written == out and os.path.getsize(out) > 10000
        assert abs(summary["path_m"] - 2.0) < 0.1
        assert abs(summary["duration_s"] - 6.0) < 0.01
        assert abs(summary["min_front_m"] - 1.8) < 1e-6
        assert summary["commands"] == {"activate": 1, "invalid": 1}
    rows = csv_log.read_rows(path)
    traj, source = tool.trajectory(rows)
    assert source == "odometry"
    # the L ends near (1, 1) after turning left
    assert abs(traj[-1][1] - 1.0) < 0.15 and abs(traj[-1][2] - 1.0) < 0.15


def test_an_unwritable_log_folder_raises_oserror_for_the_node_to_fall_back(tmp_path):
    import pytest
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    with pytest.raises(OSError):
        csv_log.open_run_logs(str(blocker / "logs"))
