#!/usr/bin/env python3
"""rostest: the /tune page of web_video_server in a real headless Chromium, driving AI_driver.

web_video_server (free port, 127.0.0.1) and AI_driver (config/ai_driver.yaml) come from
tune_page.test. This node publishes the image size, a detection stream and an image (the page's
live stream), opens http://127.0.0.1:<port>/tune in Chromium (DevTools protocol over a pipe),
moves AI_driver's angular_gain slider to twice its value and checks that the node's value
changed and that angular.z doubled for the same detection. Bad input through the page's API
(not a number, NaN, out of range, unknown node / parameter) gets HTTP 400 with a clear error
and changes nothing; a non-number typed into the page shows its error on the page. The
screenshot goes to artifacts/ (and docs/img/tune.png when TUNE_SCREENSHOT_TO_DOCS=1).
"""
import base64
import json
import os
import shutil
import signal
import subprocess
import tempfile
import threading
import time
import unittest
import urllib.error
import urllib.request

import numpy as np
import rospy
import rostest
from dynamic_reconfigure.client import Client
from geometry_msgs.msg import Twist
from sensor_msgs.msg import Image
from std_msgs.msg import Int32MultiArray
from vision_msgs.msg import Detection2DArray

from morbot_common.image_codec import array_to_image
from morbot_common.testing import artifacts_dir, wait_for_web_video_port
from tune_testlib import person_detection

PKG = "workshop"
REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))


class Chromium:
    """Headless Chromium driven through the DevTools protocol on --remote-debugging-pipe."""

    def __init__(self, width=1100, height=700):
        exe = shutil.which("chromium") or "/usr/bin/chromium"
        self.profile = tempfile.mkdtemp(prefix="tune_chromium_")
        to_child_r, self._to_child = os.pipe()
        self._from_child, from_child_w = os.pipe()

        def fds():
            os.dup2(to_child_r, 3)
            os.dup2(from_child_w, 4)
        self.proc = subprocess.Popen(
            [exe, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-sync",
             "--disable-background-networking", "--disable-component-update", "--remote-debugging-pipe",
             "--user-data-dir=" + self.profile, "--window-size=%d,%d" % (width, height), "about:blank"],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, pass_fds=(3, 4, to_child_r, from_child_w),
            preexec_fn=fds, start_new_session=True)
        os.close(to_child_r)
        os.close(from_child_w)
        self._id = 0
        self._buffer = b""
        self.session = None
        self.size = (width, height)

    def call(self, method, params=None, session=True, timeout_s=30.0):
        self._id += 1
        msg = {"id": self._id, "method": method, "params": params or {}}
        if session and self.session:
            msg["sessionId"] = self.session
        os.write(self._to_child, json.dumps(msg).encode() + b"\0")
        deadline = time.time() + timeout_s
        while time.time() < deadline:
            while b"\0" in self._buffer:
                raw, self._buffer = self._buffer.split(b"\0", 1)
                reply = json.loads(raw.decode())
                if reply.get("id") == self._id:
                    if "error" in reply:
                        raise RuntimeError("%s: %s" % (method, reply["error"]))
                    return reply.get("result", {})
            chunk = os.read(self._from_child, 1 << 20)
            if not chunk:
                raise RuntimeError("chromium closed the pipe")
            self._buffer += chunk
        raise RuntimeError("no answer to %s" % method)

    def open(self, url):
        target = self.call("Target.createTarget", {"url": url}, session=False)["targetId"]
        self.session = self.call("Target.attachToTarget", {"targetId": target, "flatten": True},
                                 session=False)["sessionId"]
        self.call("Emulation.setDeviceMetricsOverride", {"width": self.size[0], "height": self.size[1],
                                                         "deviceScaleFactor": 1, "mobile": False})

    def js(self, expression):
        result = self.call("Runtime.evaluate", {"expression": expression, "returnByValue": True,
                                                "awaitPromise": True})
        if "exceptionDetails" in result:
            raise RuntimeError("page JS failed: %s" % result["exceptionDetails"])
        return result["result"].get("value")

    def wait_js(self, expression, timeout_s=30.0):
        deadline = time.time() + timeout_s
        while time.time() < deadline:
            value = self.js(expression)
            if value:
                return value
            time.sleep(0.2)
        raise AssertionError("timed out waiting for %s" % expression)

    def screenshot(self, path):
        data = self.call("Page.captureScreenshot", {"format": "png"})["data"]
        with open(path, "wb") as f:
            f.write(base64.b64decode(data))

    def close(self):
        for sig in (signal.SIGTERM, signal.SIGKILL):
            try:
                os.killpg(self.proc.pid, sig)
                self.proc.wait(3.0)
                break
            except ProcessLookupError:
                break
            except subprocess.TimeoutExpired:
                continue
        for fd in (self._to_child, self._from_child):
            try:
                os.close(fd)
            except OSError:
                pass
        shutil.rmtree(self.profile, ignore_errors=True)


class TestTunePage(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_tune_page")
        cls.base = "http://127.0.0.1:%d" % wait_for_web_video_port(60.0)
        cls.cmds = []
        rospy.Subscriber("/cmd_vel", Twist, lambda m: cls.cmds.append((time.time(), m.angular.z)), queue_size=50)
        cls.size_pub = rospy.Publisher("/image_size", Int32MultiArray, queue_size=1, latch=True)
        cls.size_pub.publish(Int32MultiArray(data=[640, 480]))
        cls.det_pub = rospy.Publisher("/detections/info", Detection2DArray, queue_size=1)
        cls.img_pub = rospy.Publisher("/detections/overlay", Image, queue_size=1)
        frame = np.zeros((240, 320, 3), np.uint8)
        frame[:, :160] = (0, 160, 0)
        frame[60:180, 180:260] = (0, 0, 255)   # a red "person" box on the right
        cls.stop = threading.Event()

        def images():
            while not cls.stop.is_set():
                cls.img_pub.publish(array_to_image(frame, stamp=rospy.Time.now()))
                cls.stop.wait(0.1)
        cls.img_thread = threading.Thread(target=images, daemon=True)
        cls.img_thread.start()
        cls.client = Client("/AI_driver", timeout=60.0)
        cls.browser = Chromium()

    @classmethod
    def tearDownClass(cls):
        cls.stop.set()
        cls.browser.close()

    def angular_z(self):
        for _ in range(50):
            t0 = time.time()
            self.det_pub.publish(person_detection(400.0, 200.0, rospy.Time.now()))
            while time.time() < t0 + 0.5:
                got = [a for t, a in self.cmds if t > t0 and a != 0.0]
                if got:
                    return got[0]
                time.sleep(0.01)
        self.fail("AI_driver never answered a detection with a turn")

    def post(self, what, body):
        req = urllib.request.Request(self.base + "/tune/api/" + what, data=json.dumps(body).encode(),
                                     headers={"Content-Type": "application/json"}, method="POST")
        try:
            with urllib.request.urlopen(req, timeout=20) as r:
                return r.status, json.loads(r.read().decode())
        except urllib.error.HTTPError as err:
            return err.code, json.loads(err.read().decode())

    def test_1_moving_the_slider_changes_the_node_and_the_command(self):
        gain = self.client.get_configuration(timeout=20)["angular_gain"]
        before = self.angular_z()
        self.assertAlmostEqual(before, -gain * 80.0, places=9)
        b = self.browser
        b.open(self.base + "/tune")
        slider = 'document.querySelector(\'input[type=range][data-node="/AI_driver"][data-name="angular_gain"]\')'
        b.wait_js(slider + " !== null")
        self.assertEqual(b.js(slider + ".max"), "0.01")
        self.assertIn("[per px]", b.js("document.body.innerText"))
        # What a user does: drag the slider to twice the value and let go ("change").
        b.js("(function(s){s.value=%r; s.dispatchEvent(new Event('change'));})(%s)" % (2 * gain, slider))
        b.wait_js("document.getElementById('status').textContent.indexOf('angular_gain = %r') >= 0" % (2 * gain))
        self.assertEqual(self.client.get_configuration(timeout=20)["angular_gain"], 2 * gain)
        doubled = self.angular_z()
        print("page slider angular_gain %g -> %g: angular.z %.4f -> %.4f" % (gain, 2 * gain, before, doubled))
        self.assertAlmostEqual(doubled / before, 2.0, places=6)
        b.wait_js("document.getElementById('stream').naturalWidth === 320")   # the live stream shows
        shot = os.path.join(artifacts_dir("tune_page"), "tune.png")
        b.screenshot(shot)
        if os.environ.get("TUNE_SCREENSHOT_TO_DOCS") == "1":
            os.makedirs(os.path.join(REPO, "docs", "img"), exist_ok=True)
            shutil.copy(shot, os.path.join(REPO, "docs", "img", "tune.png"))
        # A non-number typed into the field: the page says why and the node keeps its value.
        field = slider.replace("type=range", "type=number")
        b.js("(function(f){f.type='text'; f.value='fast'; f.dispatchEvent(new Event('change'));})(%s)" % field)
        b.wait_js("document.getElementById('status').className === 'error'")
        self.assertIn("must be a number", b.js("document.getElementById('status').textContent"))
        self.assertEqual(self.client.get_configuration(timeout=20)["angular_gain"], 2 * gain)
        status, answer = self.post("reset", {"node": "/AI_driver"})
        self.assertEqual(status, 200, answer)
        self.assertEqual(self.client.get_configuration(timeout=20)["angular_gain"], gain)

    def test_2_bad_input_gets_a_clear_error_and_changes_nothing(self):
        before = self.client.get_configuration(timeout=20)
        cases = [
            ({"node": "/AI_driver", "name": "angular_gain", "value": "fast"}, "must be a number"),
            ({"node": "/AI_driver", "name": "angular_gain", "value": "NaN"}, "finite number"),
            ({"node": "/AI_driver", "name": "angular_gain", "value": 1.0}, "outside its range"),
            ({"node": "/AI_driver", "name": "no_such_gain", "value": 1.0}, "has no parameter"),
            ({"node": "/<script>alert(1)</script>", "name": "angular_gain", "value": 0.001}, "unknown node"),
        ]
        for body, text in cases:
            status, answer = self.post("set", body)
            self.assertEqual(status, 400, body)
            self.assertIn(text, answer["error"])
        status, answer = self.post("save", {"node": "/nobody"})
        self.assertEqual(status, 400)
        after = self.client.get_configuration(timeout=20)
        for key in before:
            if key != "groups":
                self.assertEqual(after[key], before[key], key)


if __name__ == "__main__":
    rostest.rosrun(PKG, "tune_page", TestTunePage)
