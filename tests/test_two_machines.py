"""Follow the Leader split across two machines: two network namespaces joined by a veth pair.

"robot" (10.213.7.1) runs roscore, sim_bot and jetbot_controller (driver sim):
    ROS_MASTER_URI=http://10.213.7.1:<port> ROS_IP=10.213.7.1
    roslaunch workshop FTL_demo.launch sim:=true with_controller:=true perception:=false \
        camera_rate:=15
"laptop" (10.213.7.2) runs detectnet and AI_driver on the compressed camera topic:
    ROS_MASTER_URI=http://10.213.7.1:<port> ROS_IP=10.213.7.2
    roslaunch workshop FTL_demo.launch robot:=false image_transport:=compressed
exactly as docs/classroom.md tells a classroom to do it. tests/two_machines_probe.py, on the
robot, records the sim's ground truth, the laptop's detections and /cmd_vel, and the JPEG frames.

Checks (world room_person_walk): the robot turns to the person (heading error to the person's
body from 18 degrees to <= 10 degrees for 2 s, closer than at the start) with every frame
crossing the link as JPEG; the person then walks away (/sim_bot/start_motion) and, while the
robot follows (moving), the laptop's link goes down (`ip link set ... down`): the robot stands
still within 1 s. The camera -> /cmd_vel latency across the link is printed with the detection
rate and the JPEG frame rate and size (also in artifacts/two_machines/summary.json). Then net_check on
the laptop, the link up again: no fault with the right environment; the faults made on purpose
(ROS_IP unset, ROS_IP of the other machine, ROS_IP of another interface, a robot node started without ROS_IP: the ROS_IP
trap; one whose ROS_HOSTNAME does not resolve on the laptop; one whose clock runs 3 s ahead,
with faketime) are found with their one-line
fixes; with the link down again: master unreachable.

Needs root (network namespaces), as CI runs; skipped otherwise. Namespaces, veth and every
process are removed afterwards, also on failure. ~40 s.
"""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

import pytest

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(REPO, "benchmarks"))
sys.path.insert(0, os.path.join(REPO, "src", "workshop", "test"))
import benchlib  # noqa: E402
from morbot_common.testing import wait_for  # noqa: E402

ROBOT_IP, LAPTOP_IP = "10.213.7.1", "10.213.7.2"
TAG = str(os.getpid())
ROBOT_NS, LAPTOP_NS = "robot_" + TAG, "laptop_" + TAG
ROBOT_IF, LAPTOP_IF = ("vr" + TAG)[:15], ("vl" + TAG)[:15]
TURN_LIMIT_S = 40.0     # from the first detection to facing the person
STOP_LIMIT_S = 1.0      # link down -> the robot stands still
# The detector runs well below 15 frames/s on a small PC: a 15 Hz camera loses nothing and leaves
# the CPU to it (as docs/classroom.md advises for Wi-Fi too).
CAMERA_RATE_HZ = 15
HOLD_S = 2.0            # heading error <= 10 degrees this long before the link is cut
FOLLOW_MIN_S = 3.0      # following at least this long (latency samples) before the walk

pytestmark = [
    pytest.mark.skipif(os.geteuid() != 0, reason="needs root to create network namespaces "
                       "(CI runs as root)"),
    pytest.mark.skipif(shutil.which("ip") is None, reason="needs the ip command (iproute2)"),
    pytest.mark.skipif(shutil.which("roslaunch") is None, reason="needs ROS (source tools/env.sh)"),
]


def ip(*args, check=True):
    return subprocess.run(["ip"] + list(args), check=check, capture_output=True, text=True)


def side_env(own_ip, port, home):
    env = dict(os.environ)
    for name in ("ROS_HOSTNAME", "ROS_NAMESPACE"):
        env.pop(name, None)
    env.update(ROS_MASTER_URI="http://%s:%d" % (ROBOT_IP, port), ROS_IP=own_ip, ROS_HOME=home,
               PYTHONUNBUFFERED="1")
    return env


class TwoMachines:
    def __init__(self):
        self.procs = []
        self.tmp = tempfile.mkdtemp(prefix="two_machines_")
        self.logs = benchlib_artifacts()
        self.port = 20000 + os.getpid() % 20000   # inside our own namespaces: nothing else there
        self.robot_env = side_env(ROBOT_IP, self.port, os.path.join(self.tmp, "robot"))
        self.laptop_env = side_env(LAPTOP_IP, self.port, os.path.join(self.tmp, "laptop"))
        # a fresh file per run (a stale one from an earlier run must never be read)
        self.probe_file = os.path.join(self.tmp, "probe.jsonl")

    def create_network(self):
        ip("netns", "add", ROBOT_NS)
        ip("netns", "add", LAPTOP_NS)
        ip("link", "add", ROBOT_IF, "type", "veth", "peer", "name", LAPTOP_IF)
        ip("link", "set", ROBOT_IF, "netns", ROBOT_NS)
        ip("link", "set", LAPTOP_IF, "netns", LAPTOP_NS)
        for ns, ifname, addr in ((ROBOT_NS, ROBOT_IF, ROBOT_IP), (LAPTOP_NS, LAPTOP_IF, LAPTOP_IP)):
            ip("-n", ns, "addr", "add", addr + "/24", "dev", ifname)
            ip("-n", ns, "link", "set", ifname, "up")
            ip("-n", ns, "link", "set", "lo", "up")

    def run_in(self, ns, cmd, env, log_name):
        proc = benchlib.spawn(["ip", "netns", "exec", ns] + cmd, env,
                              os.path.join(self.logs, log_name))
        self.procs.append(proc)
        return proc

    def net_check(self, env, *args, timeout_s=30):
        out = subprocess.run(["ip", "netns", "exec", LAPTOP_NS, "rosrun", "workshop", "net_check",
                              "--json"] + list(args), env=env, capture_output=True, text=True,
                             timeout=timeout_s)
        findings = json.loads(out.stdout)
        with open(os.path.join(self.logs, "net_check.log"), "a") as f:
            f.write("$ %s net_check %s\n" % (" ".join("%s=%s" % (k, env.get(k, "")) for k in
                                                      ("ROS_IP", "ROS_HOSTNAME")), " ".join(args)))
            for x in findings:
                f.write("%-4s %-6s %s%s\n" % (x["level"].upper(), x["check"], x["text"],
                                              "  -> fix: " + x["fix"] if x["fix"] else ""))
        return findings, out.returncode

    def link(self, up):
        ip("-n", LAPTOP_NS, "link", "set", LAPTOP_IF, "up" if up else "down")

    def records(self, kind=None):
        out = []
        try:
            with open(self.probe_file) as f:
                for line in f:
                    if line.endswith("\n"):
                        rec = json.loads(line)
                        if kind is None or rec["k"] == kind:
                            out.append(rec)
        except FileNotFoundError:
            pass
        return out

    def close(self):
        for proc in reversed(self.procs):
            benchlib.kill_group(proc, wait_s=2.0)
        for ns in (LAPTOP_NS, ROBOT_NS):
            # anything still running inside our namespaces was started by this test
            pids = ip("netns", "pids", ns, check=False).stdout.split()
            for pid in pids:
                try:
                    os.kill(int(pid), 9)
                except (ProcessLookupError, ValueError):
                    pass
            ip("netns", "del", ns, check=False)
        if os.path.exists(self.probe_file):
            shutil.copy(self.probe_file, os.path.join(self.logs, "probe.jsonl"))
        shutil.rmtree(self.tmp, ignore_errors=True)


def benchlib_artifacts():
    from morbot_common.testing import artifacts_dir
    return artifacts_dir("two_machines")


@pytest.fixture(scope="module")
def machines():
    m = TwoMachines()
    try:
        m.create_network()
        m.run_in(ROBOT_NS, ["roscore", "-p", str(m.port)], m.robot_env, "roscore.log")
        m.run_in(ROBOT_NS, ["roslaunch", "--wait", "workshop", "FTL_demo.launch", "sim:=true",
                            "with_controller:=true", "perception:=false", "web_video:=false",
                            "world:=room_person_walk", "camera_rate:=%d" % CAMERA_RATE_HZ], m.robot_env, "robot_launch.log")
        m.run_in(ROBOT_NS, [sys.executable, os.path.join(REPO, "tests", "two_machines_probe.py"),
                            m.probe_file], m.robot_env, "probe.log")
        m.run_in(LAPTOP_NS, ["roslaunch", "--wait", "workshop", "FTL_demo.launch", "robot:=false",
                             "image_transport:=compressed"], m.laptop_env, "laptop_launch.log")
        yield m
    finally:
        m.close()


def topic_findings(m, topic, *args, checks=("topic",)):
    """The laptop's net_check findings about topic once its publisher is seen (<= 20 s), of the
    given checks."""
    return wait_for(lambda: [f for f in m.net_check(m.laptop_env, "--no-clock", "--topic", topic, *args)[0]
                             if f["check"] in checks and "no publisher" not in f["text"]], 20.0, 0.5)


def heading_and_distance(state):
    from ftl_testlib import CAMERAMAN_BILLBOARD_WIDTH_M, CAMERAMAN_BODY_OFFSET_WIDTHS, geometry
    d, h = geometry(state["robot"], state["targets"][0],
                    CAMERAMAN_BODY_OFFSET_WIDTHS * CAMERAMAN_BILLBOARD_WIDTH_M)
    return h, d


def latencies_ms(dets, cmds, t0, t1):
    """Each /cmd_vel received on the robot between t0 and t1, minus the camera stamp of the
    detection message that came just before it (AI_driver answers each detection message with
    one command)."""
    out, i = [], 0
    dets = sorted(dets, key=lambda r: r["t"])
    for c in cmds:
        if not t0 <= c["t"] <= t1:
            continue
        while i + 1 < len(dets) and dets[i + 1]["t"] <= c["t"]:
            i += 1
        if dets and dets[i]["t"] <= c["t"] and dets[i]["stamp"] > 0:
            out.append(1e3 * (c["t"] - dets[i]["stamp"]))
    return out


def test_1_follow_the_leader_across_the_link_and_stop_when_it_is_cut(machines):
    m = machines
    m.link(True)  # another test may have left the laptop cut off
    first_det = wait_for(lambda: [d for d in m.records("det") if d["boxes"]], 90.0, 0.2)
    assert first_det, "no detection with a box from the laptop within 90 s (logs in %s)" % m.logs
    t_first = first_det[0]["t"]
    start_h, start_d = heading_and_distance(m.records("state")[0]["s"])   # where it started

    def motion(states, window_s=0.5):
        """(speed m/s, yaw rate rad/s) over the last window_s of ground truth."""
        now = states[-1]
        back = [x for x in states if x["t"] >= now["t"] - window_s][0]
        r0, r1 = back["s"]["robot"], now["s"]["robot"]
        dt = max(now["t"] - back["t"], 1e-3)
        dyaw = (r1["yaw"] - r0["yaw"] + math.pi) % (2 * math.pi) - math.pi
        return math.hypot(r1["x"] - r0["x"], r1["y"] - r0["y"]) / dt, abs(dyaw) / dt

    def turned():
        # facing the person for the last HOLD_S, closer than at the start, and following long
        # enough for a fair count of latency samples
        states = m.records("state")
        now = states[-1]
        h, d = heading_and_distance(now["s"])
        held = [abs(heading_and_distance(x["s"])[0]) for x in states if x["t"] >= now["t"] - HOLD_S]
        if now["t"] - t_first >= FOLLOW_MIN_S and max(held) <= 10.0 and d < start_d - 0.05:
            return now["t"], h, d
        return None

    faced = wait_for(turned, TURN_LIMIT_S, 0.1)
    assert faced, "the robot did not turn to the person and approach: last state %s" % (
        heading_and_distance(m.records("state")[-1]["s"]),)
    t_turned, h_turned, d_turned = faced

    # the person walks away to the robot's right: the robot follows, i.e. it is moving now
    subprocess.run(["ip", "netns", "exec", ROBOT_NS, "rosservice", "call", "/sim_bot/start_motion"],
                   env=m.robot_env, check=True, capture_output=True, timeout=20)
    t_walk = time.time()

    def moving():
        states = m.records("state")
        speed, yaw_rate = motion(states)
        if states[-1]["t"] - t_walk >= 2.0 and (speed >= 0.05 or yaw_rate >= 0.2):
            return speed, yaw_rate
        return None

    moved = wait_for(moving, 10.0, 0.05)
    assert moved, "the robot did not follow the walking person: %s" % (motion(m.records("state")),)
    speed, yaw_rate = moved

    # cut the laptop off
    t_cut_wall = time.time()
    m.link(False)
    time.sleep(STOP_LIMIT_S + 1.5)
    states = [s for s in m.records("state") if s["t"] >= t_cut_wall - 1.0]
    after = [s for s in states if s["t"] >= t_cut_wall]
    assert len(after) > 20, "sim_bot/state stopped coming on the robot itself"
    # the last moment the pose changed; the robot must stand still from then on
    last_move_t = t_cut_wall
    for a, b in zip(states, states[1:]):
        ra, rb = a["s"]["robot"], b["s"]["robot"]
        if math.hypot(rb["x"] - ra["x"], rb["y"] - ra["y"]) > 1e-4 or abs(rb["yaw"] - ra["yaw"]) > 1e-4:
            last_move_t = b["t"]
    stop_s = last_move_t - t_cut_wall

    dets, cmds = m.records("det"), m.records("cmd")
    lat = latencies_ms(dets, cmds, t_first, t_cut_wall)
    frames = [f for f in m.records("frame") if t_first <= f["t"] <= t_cut_wall]
    span = max(frames[-1]["t"] - frames[0]["t"], 1e-3) if len(frames) > 1 else 1.0
    det_rate = len([d for d in dets if t_first <= d["t"] <= t_cut_wall]) / max(t_cut_wall - t_first, 1e-3)
    summary = {
        "start_heading_error_deg": start_h, "start_distance_m": start_d,
        "faced_after_s": t_turned - t_first, "heading_error_deg": h_turned,
        "distance_m": d_turned, "speed_mps_before_cut": speed,
        "yaw_rate_radps_before_cut": yaw_rate,
        "stopped_after_cut_s": stop_s,
        "latency_ms_p50": benchlib.percentile(lat, 50) if lat else None,
        "latency_ms_p95": benchlib.percentile(lat, 95) if lat else None,
        "latency_samples": len(lat), "detections_hz": det_rate,
        "jpeg_frames_hz": len(frames) / span,
        "jpeg_bytes_per_frame": sum(f["n"] for f in frames) / max(len(frames), 1),
        "jpeg_formats": sorted(set(f["fmt"] for f in frames)),
    }
    with open(os.path.join(m.logs, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2, sort_keys=True)
    print("\ntwo machines (robot %s, laptop %s, JPEG over a veth pair):" % (ROBOT_IP, LAPTOP_IP))
    print("  turned from %.1f deg to %.1f deg (%.2f m -> %.2f m) %.1f s after the first detection"
          % (start_h, h_turned, start_d, d_turned, t_turned - t_first))
    print("  camera -> /cmd_vel across the link: p50 %.0f ms, p95 %.0f ms (%d commands); "
          "detections %.1f /s; JPEG %.1f frames/s, %.0f kB/frame"
          % (summary["latency_ms_p50"] or -1, summary["latency_ms_p95"] or -1, len(lat), det_rate,
             summary["jpeg_frames_hz"], summary["jpeg_bytes_per_frame"] / 1e3))
    print("  link down -> robot still after %.2f s (was moving at %.2f m/s, %.2f rad/s)"
          % (stop_s, speed, yaw_rate))

    assert abs(start_h) >= 10.0, "the person must start off the robot's heading"
    assert summary["jpeg_formats"] == ["bgr8; jpeg compressed bgr8"]
    assert lat, "no /cmd_vel could be matched to a detection"
    assert 0 < summary["latency_ms_p50"] < 1000.0
    assert stop_s <= STOP_LIMIT_S, "the robot kept moving %.2f s after the link went down" % stop_s


def findings_of(findings, check):
    return [f for f in findings if f["check"] == check]


def test_2_net_check_on_the_laptop_finds_the_classroom_faults(machines):
    m = machines
    m.link(True)
    topic = "camera/image_raw/compressed"
    # after the link comes back, the laptop's nodes talk to the master again
    good = wait_for(lambda: m.net_check(m.laptop_env, "--topic", topic, "--timeout", "2")[1] == 0, 20.0, 1.0)
    findings, rc = m.net_check(m.laptop_env, "--topic", topic, "--topic", "sim_bot/state")
    assert good and rc == 0, findings
    assert [f["level"] for f in findings_of(findings, "topic")] == ["ok", "ok"], findings
    assert "sensor_msgs/CompressedImage" in findings_of(findings, "topic")[0]["text"]
    assert findings_of(findings, "clock")[0]["level"] == "ok"

    # ROS_IP unset on the laptop: the robot's nodes would be told the laptop's host name
    env = dict(m.laptop_env)
    env.pop("ROS_IP")
    findings, rc = m.net_check(env, "--no-clock", "--topic", topic)
    env_fail = [f for f in findings_of(findings, "env") if f["level"] == "fail"]
    assert rc == 1 and env_fail and "unset" in env_fail[0]["text"]
    assert env_fail[0]["fix"] == "export ROS_IP=%s" % LAPTOP_IP

    # ROS_IP of another interface of the laptop (here an extra address on its loopback)
    ip("-n", LAPTOP_NS, "addr", "add", "10.213.9.2/32", "dev", "lo")
    env["ROS_IP"] = "10.213.9.2"
    findings, rc = m.net_check(env, "--no-clock", "--topic", topic)
    ip_warn = [f for f in findings_of(findings, "env") if f["level"] == "warn"]
    assert ip_warn and "reaches the master from %s" % LAPTOP_IP in ip_warn[0]["text"], findings
    assert ip_warn[0]["fix"] == "export ROS_IP=%s" % LAPTOP_IP

    # ROS_IP copied from the robot
    env["ROS_IP"] = ROBOT_IP
    findings, rc = m.net_check(env, "--no-clock", "--topic", topic)
    env_fail = [f for f in findings_of(findings, "env") if f["level"] == "fail"]
    assert rc == 1 and "not an address of this machine" in env_fail[0]["text"]

    # the ROS_IP trap: a robot node started in a shell without ROS_IP advertises the host name,
    # which means this laptop itself here; rostopic list shows the topic, no data ever arrives
    trap_env = dict(m.robot_env)
    trap_env.pop("ROS_IP")
    m.run_in(ROBOT_NS, ["rostopic", "pub", "-r", "5", "/trap", "std_msgs/String", "hello"],
             trap_env, "trap_publisher.log")
    findings = topic_findings(m, "trap", "--timeout", "1")
    assert findings and findings[0]["level"] == "fail", findings
    assert "ROS_IP trap" in findings[0]["text"] and "export ROS_IP" in findings[0]["fix"]

    # a robot node started with a ROS_HOSTNAME that the laptop cannot resolve
    named_env = dict(m.robot_env, ROS_HOSTNAME="jetbot-%s.invalid" % TAG)
    named_env.pop("ROS_IP")
    m.run_in(ROBOT_NS, ["rostopic", "pub", "-r", "5", "/named", "std_msgs/String", "hello"],
             named_env, "named_publisher.log")
    findings = topic_findings(m, "named", "--timeout", "1")
    assert findings and findings[0]["level"] == "fail", findings
    assert "which does not resolve here" in findings[0]["text"] and "ROS_IP trap" in findings[0]["text"]

    # a robot node on a clock 3 s ahead (libfaketime): its stamps look 3 s in the future here
    if shutil.which("faketime"):
        m.run_in(ROBOT_NS, ["faketime", "-f", "+3s", "rostopic", "pub", "-r", "10", "/ahead",
                            "geometry_msgs/PointStamped", "{header: {stamp: now}}", "-s"],
                 m.robot_env, "ahead_publisher.log")
        findings = topic_findings(m, "ahead", checks=("topic", "clock"))
        assert findings and findings[0]["level"] == "fail" and findings[0]["check"] == "clock", findings
        assert "clock is 3.0 s ahead" in findings[0]["text"]

    # the link goes down: master unreachable
    m.link(False)
    findings, rc = m.net_check(m.laptop_env, "--timeout", "1")
    master = findings_of(findings, "master")
    assert rc == 1 and master[0]["level"] == "fail" and "unreachable" in master[0]["text"]
    print("\nnet_check findings: see %s" % os.path.join(m.logs, "net_check.log"))
