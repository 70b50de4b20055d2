"""The robot profile (tools/setup.sh --robot) installed what a robot needs, from where it should:
Debian's OpenCV with GStreamer (and no pip OpenCV that could shadow it), Debian's numpy, yaml,
serial and smbus, onnxruntime and paho-mqtt 2 from requirements-robot.txt in .venv-robot, none
of the PC profile's heavy packages, and its own catkin build."""
import importlib
import os
import re
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
VENV = os.path.join(ROOT, ".venv-robot")
DEBIAN_DIST = "/usr/lib/python3/dist-packages"

try:
    from importlib import metadata
except ImportError:  # Python 3.7
    import importlib_metadata as metadata


def venv_site_packages():
    return os.path.join(VENV, "lib", "python%d.%d" % sys.version_info[:2], "site-packages")


def venv_distributions():
    """{normalised name: version} of what pip installed into the robot virtualenv itself."""
    found = {}
    for dist in metadata.distributions(path=[venv_site_packages()]):
        name = re.sub(r"[-_.]+", "-", dist.metadata["Name"]).lower()
        found[name] = dist.version
    return found


def pins(path):
    """{name: version} of the name==version lines of a requirements file."""
    result = {}
    with open(path) as f:
        for line in f:
            line = line.split("#", 1)[0].strip()
            if "==" in line:
                name, version = line.split("==", 1)
                result[re.sub(r"[-_.]+", "-", name).lower()] = version.strip()
    return result


def test_tests_run_in_the_robot_virtualenv():
    assert os.path.realpath(sys.prefix) == os.path.realpath(VENV)
    with open(os.path.join(VENV, "pyvenv.cfg")) as f:
        cfg = f.read()
    # Made from Debian's interpreter, seeing Debian's packages (rospy, cv_bridge, cv2).
    assert re.search(r"include-system-site-packages\s*=\s*true", cfg)
    assert re.search(r"home\s*=\s*/usr/bin", cfg)


def test_opencv_is_debians_build_with_gstreamer():
    import cv2

    assert os.path.dirname(os.path.realpath(cv2.__file__)) == DEBIAN_DIST, cv2.__file__
    info = cv2.getBuildInformation()
    gst = [line for line in info.splitlines() if line.strip().startswith("GStreamer:")]
    assert gst and "YES" in gst[0], gst


def test_no_pip_opencv_is_installed_or_importable():
    pip_opencv = {n: v for n, v in venv_distributions().items() if n.startswith("opencv")}
    assert not pip_opencv, "pip OpenCV in .venv-robot: %s" % pip_opencv
    # And nothing anywhere on sys.path before Debian's copy could provide cv2.
    for entry in sys.path:
        if not entry or os.path.realpath(entry) == DEBIAN_DIST:
            break
        assert not os.path.exists(os.path.join(entry, "cv2")), "cv2 package in %s" % entry
    import cv2

    # Debian 12 ships OpenCV 4.6; every pip wheel the PC profile pins is 4.11.
    assert cv2.__version__.startswith("4.6."), cv2.__version__


@pytest.mark.parametrize("module", ["numpy", "yaml", "serial", "smbus"])
def test_runtime_packages_come_from_debian(module):
    mod = importlib.import_module(module)
    assert os.path.realpath(mod.__file__).startswith(DEBIAN_DIST + "/"), mod.__file__


def test_numpy_stays_1x_for_cv_bridge():
    import numpy

    assert int(numpy.__version__.split(".")[0]) == 1, numpy.__version__


def test_pip_packages_are_the_pinned_ones_in_the_robot_virtualenv():
    wanted = pins(os.path.join(ROOT, "requirements-robot.txt"))
    assert set(wanted) == {"onnxruntime", "paho-mqtt"}
    installed = venv_distributions()
    for name, version in wanted.items():
        assert installed.get(name) == version, (name, installed.get(name), version)
    import onnxruntime
    import paho.mqtt.client as mqtt

    assert os.path.realpath(onnxruntime.__file__).startswith(os.path.realpath(VENV))
    # The follow-me nodes use the 2.x client API (Debian 12's python3-paho-mqtt is 1.6).
    assert hasattr(mqtt, "CallbackAPIVersion")
    assert mqtt.Client(mqtt.CallbackAPIVersion.VERSION2, client_id="profile-test")


def test_pc_only_python_packages_are_not_installed():
    installed = venv_distributions()
    for name in ("torch", "matplotlib", "scikit-image", "pytest", "opencv-python-headless"):
        assert name not in installed, "%s %s installed in .venv-robot" % (name, installed[name])


def test_onnxruntime_runs_the_detector_model_on_cpu():
    import numpy as np
    import onnxruntime

    model = os.path.join(ROOT, "src", "detectnet", "models", "nanodet.onnx")
    session = onnxruntime.InferenceSession(model, providers=["CPUExecutionProvider"])
    inp = session.get_inputs()[0]
    shape = [d if isinstance(d, int) and d > 0 else 1 for d in inp.shape]
    outputs = session.run(None, {inp.name: np.zeros(shape, dtype=np.float32)})
    assert outputs and all(np.isfinite(o).all() for o in outputs)


def test_cv_bridge_converts_with_debians_opencv_and_numpy():
    import numpy as np
    from cv_bridge import CvBridge

    frame = np.zeros((48, 64, 3), dtype=np.uint8)
    frame[:, 32:] = (255, 0, 0)
    bridge = CvBridge()
    back = bridge.imgmsg_to_cv2(bridge.cv2_to_imgmsg(frame, "bgr8"), "rgb8")
    assert back.shape == (48, 64, 3) and tuple(back[0, 40]) == (0, 0, 255)
    jpeg = bridge.cv2_to_compressed_imgmsg(frame)
    assert bridge.compressed_imgmsg_to_cv2(jpeg).shape == (48, 64, 3)


def test_catkin_build_is_its_own_and_nodes_use_the_robot_interpreter():
    with open(os.path.join(ROOT, "build-robot", "CMakeCache.txt")) as f:
        cache = f.read()
    assert "PYTHON_EXECUTABLE:FILEPATH=%s/bin/python3\n" % VENV in cache
    assert "CATKIN_DEVEL_PREFIX:PATH=%s/devel-robot\n" % ROOT in cache
    wrapper = os.path.join(ROOT, "devel-robot", "lib", "camera_publish", "camera_publisher.py")
    with open(wrapper) as f:
        first_line = f.readline().strip()
    assert first_line == "#!%s/bin/python3" % VENV
    # This test's own environment is the robot one (tools/env.sh robot).
    assert os.path.join(ROOT, "devel-robot") in os.environ.get("CMAKE_PREFIX_PATH", "")
