"""The robot profile's tests run only in the robot profile's environment (tools/run_tests.sh
--robot, after tools/setup.sh --robot --with-tests): they check Debian's OpenCV and the robot
virtualenv, which the PC profile's .venv deliberately differs from."""
import os
import sys

IN_ROBOT_PROFILE = (os.environ.get("MORBOT_PROFILE") == "robot"
                    or os.path.basename(sys.prefix.rstrip("/")) == ".venv-robot")

if not IN_ROBOT_PROFILE:
    collect_ignore_glob = ["test_*.py"]
