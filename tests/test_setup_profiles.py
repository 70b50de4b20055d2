"""tools/setup.sh --robot says what to do on the systems it must not touch (JetPack 4's Ubuntu
18.04, Ubuntu 20.04 with Noetic) and stops before changing anything; the profiles' package lists
are consistent."""
import os
import subprocess

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run_setup(tmp_path, os_id, version):
    release = tmp_path / "os-release"
    release.write_text('ID=%s\nVERSION_ID="%s"\n' % (os_id, version))
    env = dict(os.environ, MORBOT_OS_RELEASE=str(release))
    return subprocess.run([os.path.join(ROOT, "tools", "setup.sh"), "--robot"], env=env,
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          universal_newlines=True, timeout=60)


def test_jetpack4_ubuntu_18_04_is_sent_to_the_container(tmp_path):
    proc = run_setup(tmp_path, "ubuntu", "18.04")
    assert proc.returncode == 2, proc.stdout
    assert "tools/jetson/run_container.sh" in proc.stdout and "installing" not in proc.stdout


def test_ubuntu_20_04_noetic_is_sent_to_rosdep_and_the_python38_pins(tmp_path):
    proc = run_setup(tmp_path, "ubuntu", "20.04")
    assert proc.returncode == 2, proc.stdout
    assert "requirements-noetic-py38.txt" in proc.stdout and "Nothing was changed" in proc.stdout
    assert "installing" not in proc.stdout


def test_unknown_option_is_refused():
    proc = subprocess.run([os.path.join(ROOT, "tools", "setup.sh"), "--robto"],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
    assert proc.returncode == 2 and "unknown option --robto" in proc.stdout


def read_list(name):
    with open(os.path.join(ROOT, "tools", name)) as f:
        return [l.strip() for l in f if l.strip() and not l.startswith("#")]


def test_robot_lists_add_debians_opencv_and_leave_out_only_pc_test_tools():
    pc, pc_only, robot = (read_list("apt-packages.txt"), read_list("apt-packages-pc-only.txt"),
                          read_list("apt-packages-robot.txt"))
    assert set(pc_only) <= set(pc), "a PC-only package that the PC profile does not install"
    assert {"python3-opencv", "python3-serial", "python3-smbus", "gstreamer1.0-plugins-base"} <= set(robot)
    # Everything ROS of the PC profile is also on the robot.
    assert {"catkin", "python3-cv-bridge", "ros-sensor-msgs"} <= set(pc) - set(pc_only)
    with open(os.path.join(ROOT, "requirements-robot.txt")) as f:
        text = f.read().lower()
    for heavy in ("torch", "matplotlib", "scikit-image", "pytest", "opencv"):
        assert not any(l.split("#")[0].strip().startswith(heavy) for l in text.splitlines()), heavy
