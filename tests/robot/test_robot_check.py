"""tools/robot_check.py, the one-command checks of the install pages, against stand-ins that
behave like the parts: a live GStreamer test source for the camera, the fake ROSMASTER
expansion board on a pseudo-terminal for the battery and the motors, mosquitto on 127.0.0.1 for
MQTT. One roscore (free port) serves all of them, as the robot's master would."""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

import pytest

from morbot_common.testing import free_port

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CHECK = os.path.join(ROOT, "tools", "robot_check.py")
FAKE_BOARD = os.path.join(ROOT, "src", "jetbot_control_node", "test", "fake_rosmaster_board.py")
TEST_PIPELINE = ("videotestsrc is-live=true ! video/x-raw, width=(int)320, height=(int)240, "
                 "framerate=(fraction)15/1 ! videoconvert ! video/x-raw, format=(string)BGR ! "
                 "appsink drop=true max-buffers=1 sync=false")


def stop(proc):
    if proc.poll() is None:
        os.killpg(proc.pid, 15)
        try:
            proc.wait(5)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, 9)
            proc.wait()


@pytest.fixture(scope="module")
def ros_env(tmp_path_factory):
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % port, ROS_IP="127.0.0.1",
               ROS_HOME=str(tmp_path_factory.mktemp("ros_home")))
    core = subprocess.Popen(["roscore", "-p", str(port)], env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    deadline = time.time() + 30
    while subprocess.run(["rosnode", "list"], env=env, stdout=subprocess.DEVNULL,
                         stderr=subprocess.DEVNULL).returncode != 0:
        assert time.time() < deadline and core.poll() is None, "roscore did not come up"
        time.sleep(0.3)
    yield env
    stop(core)


def run_check(env, *args, timeout_s=60):
    proc = subprocess.run([sys.executable, CHECK] + list(args), env=env, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, universal_newlines=True, timeout=timeout_s)
    lines = [l for l in proc.stdout.splitlines() if re.match(r"^[a-z]+: (OK|FAIL) ", l)]
    assert len(lines) == 1, proc.stdout
    print(lines[0])
    kept_logs = re.search(r"\(logs: (\S+)\)$", lines[0])
    if kept_logs and kept_logs.group(1).startswith(tempfile.gettempdir()):
        shutil.rmtree(kept_logs.group(1), ignore_errors=True)
    return proc.returncode, lines[0]


def test_camera_check_measures_rate_and_size(ros_env):
    rc, line = run_check(ros_env, "camera", "--camera-type", "gstreamer", "--pipeline",
                         TEST_PIPELINE, "--fps", "15", "--width", "320", "--height", "240")
    assert rc == 0, line
    rate_hz = float(re.search(r"OK ([0-9.]+) Hz", line).group(1))
    assert abs(rate_hz - 15.0) <= 1.5 and "320x240 bgr8" in line


def test_battery_and_motor_checks_with_the_expansion_board(ros_env, tmp_path):
    link = str(tmp_path / "ttyBOARD")
    board = subprocess.Popen([sys.executable, FAKE_BOARD, "--link", link, "--voltage", "11.4"],
                             env=ros_env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                             start_new_session=True)
    try:
        deadline = time.time() + 15
        while not os.path.exists(link):
            assert time.time() < deadline and board.poll() is None, "fake board did not start"
            time.sleep(0.1)
        rc, line = run_check(ros_env, "battery", "--port", link)
        assert rc == 0 and re.search(r"battery: OK 11\.40 V \(60 %\)", line), line
        rc, line = run_check(ros_env, "battery", "--port", link, "--low-v", "11.5")
        assert rc == 1 and "charge the battery" in line, line
        rc, line = run_check(ros_env, "motors", "--driver", "rosmaster", "--port", link,
                             "--speed", "0.2")
        assert rc == 0, line
        # The board echoes what it was told: moving while driven, still after the stop.
        moving, after = [float(v) for v in re.findall(r"([0-9.]+) m/s", line)]
        assert abs(moving - 0.2) < 0.02 and after == 0.0, line
    finally:
        stop(board)


def test_mqtt_check_round_trip_and_refused(tmp_path):
    port = free_port()
    conf = tmp_path / "mosquitto.conf"
    conf.write_text("listener %d 127.0.0.1\nallow_anonymous true\n" % port)
    broker = subprocess.Popen(["mosquitto", "-c", str(conf)], stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        time.sleep(0.5)
        rc, line = run_check(dict(os.environ), "mqtt", "--mqtt-port", str(port))
        assert rc == 0 and line.startswith("mqtt: OK round trip through 127.0.0.1:%d" % port)
    finally:
        stop(broker)
    rc, line = run_check(dict(os.environ), "mqtt", "--mqtt-port", str(port), "--timeout-s", "3")
    assert rc == 1 and "Connection refused" in line
