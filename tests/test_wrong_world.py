"""A mistyped `world:=` ends the whole launch at once and says which worlds were meant.

Runs the real `roslaunch workshop FTL_demo.launch sim:=true` with its own master on a free port.
"""
import os
import signal
import subprocess
import tempfile
import time

import pytest

from morbot_common.testing import free_port
from sim_bot.world import WorldError, world_path


def test_unknown_world_error_lists_the_worlds_and_the_close_names():
    with pytest.raises(WorldError) as err:
        world_path("room_persn")
    lines = str(err.value).splitlines()
    assert "room_obstacles_walk" in lines[0]  # every shipped world is listed
    assert lines[1] == "did you mean world:=room_person or world:=room_person_walk?"


def test_a_far_away_name_gets_no_guess():
    with pytest.raises(WorldError) as err:
        world_path("xyzzy")
    assert "did you mean" not in str(err.value)


def test_wrong_world_ends_the_scenario_launch_with_a_did_you_mean_line():
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % port, ROS_IP="127.0.0.1")
    with tempfile.TemporaryDirectory(prefix="wrong_world_") as ros_home:
        env["ROS_HOME"] = ros_home
        cmd = ["roslaunch", "-p", str(port), "workshop", "FTL_demo.launch", "sim:=true",
               "with_controller:=true", "world:=line_track_yelow", "web_port:=0",
               "web_address:=127.0.0.1"]
        t0 = time.monotonic()
        proc = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                text=True, start_new_session=True)
        try:
            out, _ = proc.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGINT)
            out, _ = proc.communicate(timeout=20)
            pytest.fail("the launch was still running 60 s after the wrong world:\n" + out[-3000:])
        finally:
            if proc.poll() is None:
                os.killpg(proc.pid, signal.SIGKILL)
        elapsed_s = time.monotonic() - t0
    assert "did you mean world:=line_track_yellow" in out, out[-3000:]
    assert "REQUIRED process [sim_bot" in out, out[-3000:]
    # the other nodes were started and then taken down with it
    assert "process[AI_driver" in out and "[AI_driver-" in out.split("REQUIRED process")[1]
    assert elapsed_s < 60.0


def test_demo_with_a_wrong_world_stops_and_says_no_plot_was_written(tmp_path):
    port = free_port()
    plot = tmp_path / "plot.png"
    plot.write_bytes(b"an old plot")          # a plot from an earlier run must not be reported
    env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % port, ROS_IP="127.0.0.1",
               ROS_HOME=str(tmp_path / "ros_home"), DEMO_PLOT=str(plot), DEMO_SECONDS="60")
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    proc = subprocess.Popen([os.path.join(root, "tools", "demo.sh"), "world:=room_persn", "web_port:=0",
                             "web_address:=127.0.0.1"], env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, start_new_session=True)
    try:
        out, _ = proc.communicate(timeout=90)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert "did you mean world:=room_person" in out, out[-3000:]
    assert out.rstrip().splitlines()[-1].startswith("[demo] no trajectory plot was written"), out[-3000:]
    assert not plot.exists()
