"""Helpers the tests of several packages share (importable without ROS).

artifacts_dir(name): where a test writes figures, plots and logs for a human to read.
quadrant_pattern(w, h): a BGR test image whose orientation and colour order can be checked.
terminate_group(proc): stop a helper process started with start_new_session=True.
free_port(): a TCP port on 127.0.0.1 that is free now.
wait_for_web_video_port(timeout_s): the port a web_video_server started by the test's launch
    file listens on (needs a running rospy node; rospy is imported only when it is called).
"""
import os
import signal
import socket
import time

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
    """Stop proc's whole process group (proc must lead it: start_new_session=True): SIGINT, then
    SIGTERM, then SIGKILL, each time waiting up to wait_s seconds until no process of the group
    is left. The group, not just proc, is what counts: a wrapper such as faketime or roslaunch
    may exit at once while its child ignores the signal and would otherwise live on."""
    if proc is None:
        return
    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            break
        deadline = time.monotonic() + wait_s
        while time.monotonic() < deadline:
            proc.poll()  # reap the leader, or the group never looks empty
            try:
                os.killpg(proc.pid, 0)
            except ProcessLookupError:
                return
            time.sleep(0.05)
    proc.poll()


def wait_for(predicate, timeout_s, step_s=0.02, stop=None):
    """Polls predicate() every step_s until it returns something truthy or timeout_s passes.

    Returns that value, or predicate()'s last answer at the deadline (falsy). stop: an optional
    callable (e.g. rospy.is_shutdown) that ends the wait early.
    """
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline and not (stop and stop()):
        value = predicate()
        if value:
            return value
        time.sleep(step_s)
    return predicate()


def free_port():
    """A TCP port on 127.0.0.1 that is free now (the OS picks it)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


WEB_VIDEO_PORT_PARAM = "/web_video_server/bound_port"


def wait_for_web_video_port(timeout_s=30.0, param=WEB_VIDEO_PORT_PARAM):
    """The TCP port web_video_server listens on, waiting up to timeout_s for it.

    Launched with port 0 the server binds a port the OS picks and then sets the parameter
    `param` to it, so the parameter appearing means the server accepts connections. Call it from
    an initialised rospy node. Raises RuntimeError naming the parameter when it has not appeared
    by the deadline (the server did not start, or started under another name)."""
    import rospy  # here: the rest of this module is used by tests without ROS

    deadline = time.monotonic() + timeout_s
    while not rospy.has_param(param):
        if time.monotonic() >= deadline or rospy.is_shutdown():
            raise RuntimeError("no %s after %.0f s: web_video_server did not come up" % (param, timeout_s))
        time.sleep(0.1)
    return int(rospy.get_param(param))
