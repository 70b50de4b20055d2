"""The test runner itself: a failing pytest or a failing rostest must make it exit non-zero; and
the rostests it finds keep one naming pattern."""
import glob
import os
import subprocess
import sys
import textwrap
import xml.etree.ElementTree as ET

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RUNNER = os.path.join(ROOT, "tests", "run_all.py")

PACKAGE_XML = """<?xml version="1.0"?>
<package format="2">
  <name>runner_fixture</name><version>0.0.0</version><description>fixture</description>
  <maintainer email="a@b.c">x</maintainer><license>Apache-2.0</license>
  <buildtool_depend>catkin</buildtool_depend>
</package>
"""

TEST_NODE = """#!/usr/bin/env python3
import os
import unittest
import rospy
import rostest
from std_msgs.msg import Int32

class Fixture(unittest.TestCase):
    def test_counter_value(self):
        msg = rospy.wait_for_message("/counter", Int32, timeout=20)
        self.assertEqual(msg.data, {expected})

    def test_flaky_once(self):
        marker = {flaky_marker!r}
        if marker and not os.path.exists(marker):
            open(marker, "w").close()
            self.fail("first run fails on purpose")

if __name__ == "__main__":
    rospy.init_node("fixture_test")
    rostest.rosrun("runner_fixture", "fixture_test", Fixture)
"""

LAUNCH = """<launch>
  <node pkg="rostopic" type="rostopic" name="counter" args="pub -r 5 /counter std_msgs/Int32 'data: 7'"/>
  <test test-name="fixture" pkg="runner_fixture" type="check_counter.py" time-limit="40"/>
</launch>
"""


def make_rostest_package(root, expected, flaky_marker=""):
    pkg = root / "runner_fixture"
    (pkg / "test").mkdir(parents=True)
    (pkg / "package.xml").write_text(PACKAGE_XML)
    node = pkg / "test" / "check_counter.py"
    node.write_text(TEST_NODE.format(expected=expected, flaky_marker=flaky_marker))
    node.chmod(0o755)
    (pkg / "test" / "counter.test").write_text(LAUNCH)
    return str(pkg / "test" / "counter.test")


def run_runner(tmp_path, *args, package_root=None):
    env = dict(os.environ)
    env["ROS_HOME"] = str(tmp_path / "ros_home")
    if package_root:
        env["ROS_PACKAGE_PATH"] = str(package_root) + os.pathsep + env.get("ROS_PACKAGE_PATH", "")
    proc = subprocess.run([sys.executable, RUNNER] + list(args), env=env, cwd=ROOT,
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=300)
    return proc.returncode, proc.stdout.strip().splitlines()[-1], proc.stdout


def write_pytest_suite(tmp_path, body):
    suite = tmp_path / "suite"
    suite.mkdir()
    (suite / "test_fixture.py").write_text(textwrap.dedent(body))
    return str(suite)


def test_a_failing_pytest_makes_the_runner_exit_non_zero(tmp_path):
    suite = write_pytest_suite(tmp_path, """
        def test_passes():
            assert 1 + 1 == 2

        def test_fails():
            assert 1 + 1 == 3
    """)
    rc, last, out = run_runner(tmp_path, "--no-rostest", "--pytest-dir", suite)
    assert rc != 0, out
    assert last == "1 passed, 1 failed", out


def test_a_passing_pytest_suite_exits_zero(tmp_path):
    suite = write_pytest_suite(tmp_path, """
        def test_passes():
            assert sorted([3, 1, 2]) == [1, 2, 3]
    """)
    rc, last, out = run_runner(tmp_path, "--no-rostest", "--pytest-dir", suite)
    assert rc == 0, out
    assert last == "1 passed, 0 failed", out


def test_no_test_at_all_counts_as_a_failure(tmp_path):
    suite = write_pytest_suite(tmp_path, "X = 1\n")
    rc, last, out = run_runner(tmp_path, "--no-rostest", "--pytest-dir", suite)
    assert rc != 0, out
    assert last == "0 passed, 0 failed", out


@pytest.mark.parametrize("expected, should_pass", [(7, True), (8, False)])
def test_a_failing_rostest_makes_the_runner_exit_non_zero(tmp_path, expected, should_pass):
    pkg_root = tmp_path / "pkgs"
    launch = make_rostest_package(pkg_root, expected)
    rc, last, out = run_runner(tmp_path, "--no-pytest", "--rostest", launch, package_root=pkg_root)
    if should_pass:
        assert rc == 0, out
        assert last == "2 passed, 0 failed", out
    else:
        assert rc != 0, out
        assert last == "1 passed, 1 failed", out
        assert "FAILED: rostest runner_fixture/counter.test" in out, out
        assert "(re-run)" in out, "a failed rostest is run once more"


def test_a_rostest_that_fails_once_then_passes_counts_as_passed_and_is_named_flaky(tmp_path):
    pkg_root = tmp_path / "pkgs"
    launch = make_rostest_package(pkg_root, 7, flaky_marker=str(tmp_path / "ran_once"))
    rc, last, out = run_runner(tmp_path, "--no-pytest", "--rostest", launch, package_root=pkg_root)
    assert rc == 0, out
    assert last == "2 passed, 0 failed", out
    assert "FLAKY" in out and "runner_fixture/counter.test" in out, out
    # --no-rerun: the same first failure fails the run
    (tmp_path / "ran_once").unlink()
    rc, last, out = run_runner(tmp_path, "--no-pytest", "--no-rerun", "--rostest", launch,
                               package_root=pkg_root)
    assert rc != 0 and last == "1 passed, 1 failed", out


def test_a_pytest_that_fails_once_then_passes_is_named_flaky_and_a_real_failure_still_fails(tmp_path):
    marker = tmp_path / "ran_once"
    suite = write_pytest_suite(tmp_path, """
        import os

        def test_steady():
            assert 2 * 2 == 4

        def test_flaky():
            if not os.path.exists(%r):
                open(%r, "w").close()
                assert False, "first run fails on purpose"

        def test_broken():
            assert 1 + 1 == 3, "always wrong"
    """ % (str(marker), str(marker)))
    rc, last, out = run_runner(tmp_path, "--no-rostest", "--pytest-dir", suite)
    assert rc != 0, out
    assert last == "2 passed, 1 failed", out
    assert "FLAKY" in out and "test_flaky" in out.split("FLAKY", 1)[1].splitlines()[0], out
    failed = [line for line in out.splitlines() if line.startswith("FAILED: ")]
    assert len(failed) == 1 and "test_broken" in failed[0] and "always wrong" in failed[0], out


def _in_test_folders(pattern):
    return sorted(glob.glob(os.path.join(ROOT, "src", "*", "test", pattern)))


def _rostest_scripts():
    """{(package, .test file name): [type= of each <test>]} for every .test file the runner runs."""
    found = {}
    for path in _in_test_folders("*.test"):
        pkg = os.path.basename(os.path.dirname(os.path.dirname(path)))
        found[(pkg, os.path.basename(path))] = [t.get("type") for t in ET.parse(path).iter("test")]
    return found


def test_every_rostest_runs_a_name_node_py_script_of_its_own_package():
    """The script a <name>.test runs is test/<name>_node.py; one script shared by several .test
    files keeps one common <stem>_node.py. Modules they share are *_testlib.py, and nothing else
    in a package's test/ folder is named like a pytest or rostest script."""
    scripts = _rostest_scripts()
    assert len(scripts) >= 40, scripts  # the workspace has 43 .test files
    users = {}
    for (pkg, test_file), types in scripts.items():
        assert len(types) == 1, "%s/%s has %d <test> elements" % (pkg, test_file, len(types))
        users.setdefault((pkg, types[0]), []).append(test_file)
    for (pkg, script), test_files in sorted(users.items()):
        path = os.path.join(ROOT, "src", pkg, "test", script)
        assert script.endswith("_node.py"), "%s/%s runs %s" % (pkg, test_files, script)
        assert os.path.isfile(path) and os.access(path, os.X_OK), path + " (missing or not executable)"
        if len(test_files) == 1:
            assert test_files[0][:-len(".test")] + "_node.py" == script, (pkg, test_files, script)
    for path in _in_test_folders("*.py"):
        pkg, name = path.split(os.sep)[-3], os.path.basename(path)
        assert not (name.startswith("test_") or name.endswith(("_test.py", "_check.py"))), path
        if name.endswith("_node.py"):
            assert (pkg, name) in users, path + " is run by no .test file"
