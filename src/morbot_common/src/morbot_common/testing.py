"""Helpers the tests of several packages share (ROS-free).

artifacts_dir(name): where a test writes figures, plots and logs for a human to read.
quadrant_pattern(w, h): a BGR test image whose orientation and colour order can be checked.
terminate_group(proc): stop a helper process started with start_new_session=True.
"""
import os
import signal
import subprocess

import numpy as np

# src/morbot_common/src/morbot_common/testing.py -> the workspace root, four folders up.
_REPO_ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                          "..", "..", "..", ".."))


def artifacts_dir(name):
    """$TEST_ARTIFACTS_DIR/<name> (set by tests/run_all.py), else artifacts/<name> in the
    workspace; created if missing."""
    root = os.environ.get("TEST_ARTIFACTS_DIR") or os.path.join(_REPO_ROOT, "artifacts")
    path = os.path.join(root, name)
    os.makedirs(path, exist_ok=True)
    return path


def quadrant_pattern(w=160, h=120):
    """h x w BGR uint8 image: red top-left, green top-right, blue bottom-left, white
    bottom-right (a flip, a rotation or an RGB/BGR swap each show)."""
    img = np.zeros((h, w, 3), np.uint8)
    img[:h // 2, :w // 2] = (0, 0, 255)
    img[:h // 2, w // 2:] = (0, 255, 0)
    img[h // 2:, :w // 2] = (255, 0, 0)
    img[h // 2:, w // 2:] = (255, 255, 255)
    return img


def terminate_group(proc, wait_s=5.0):
    """SIGTERM to proc's process group, SIGKILL if proc is still there after wait_s seconds;
    nothing when proc has already exited. proc must lead its own group (start_new_session)."""
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGTERM)
        try:
            proc.wait(wait_s)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
