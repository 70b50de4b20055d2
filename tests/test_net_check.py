"""net_check against faults made on purpose on this machine (loopback only): a real roscore, a
real publisher, a master under faketime for a clock offset. The multi-machine faults (the
ROS_IP trap, a master behind a cut link) are made in tests/test_two_machines.py."""
import os
import shutil
import sys
import tempfile
import time

import pytest

from workshop import net_check as nc

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(REPO, "benchmarks"))
import benchlib  # noqa: E402

pytestmark = pytest.mark.skipif(shutil.which("roscore") is None, reason="needs ROS (source tools/env.sh)")


def by_check(findings, check):
    return [f for f in findings if f.check == check]


def levels(findings, check):
    return [f.level for f in by_check(findings, check)]


def start_master(procs, prefix=()):
    port = benchlib.free_port()
    env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % port, ROS_IP="127.0.0.1",
               ROS_HOME=tempfile.mkdtemp(prefix="net_check_"))
    env.pop("ROS_HOSTNAME", None)
    procs.append(benchlib.spawn(list(prefix) + ["roscore", "-p", str(port)], env))
    deadline = time.time() + 20
    while time.time() < deadline:
        if nc.tcp_probe("127.0.0.1", port, 0.5) is None:
            f, state = nc.check_master(env["ROS_MASTER_URI"], 1.0)
            if state is not None and any("/rosout" in ns for _, ns in state[0]):
                return env
        time.sleep(0.2)
    raise RuntimeError("roscore did not start")


@pytest.fixture(scope="module")
def master():
    procs = []
    env = start_master(procs)
    procs.append(benchlib.spawn(["rostopic", "pub", "-r", "20", "/stamped",
                                 "geometry_msgs/PointStamped", "{header: {stamp: now}}", "-s"], env))
    procs.append(benchlib.spawn(["rostopic", "pub", "-r", "20", "/chatter", "std_msgs/String",
                                 "hello"], env))
    deadline = time.time() + 20
    while time.time() < deadline:
        _, state = nc.check_master(env["ROS_MASTER_URI"], 1.0)
        if state and {"/stamped", "/chatter"} <= set(t for t, _ in state[0]):
            break
        time.sleep(0.2)
    yield env
    for p in reversed(procs):
        benchlib.kill_group(p)


def test_pure_helpers():
    assert nc.parse_uri("http://10.1.2.3:11311/") == ("10.1.2.3", 11311)
    with pytest.raises(ValueError):
        nc.parse_uri("localhost:11311")
    assert nc.is_local_address("127.0.0.1")
    assert not nc.is_local_address("192.0.2.7")        # TEST-NET-1: never on this machine
    assert nc.resolve("nosuch-host.invalid") == []
    assert nc._has_header("# comment\nHeader header\nfloat64 x")
    assert not nc._has_header("string data")
    assert nc.resolve_topic("camera/image_raw") == "/camera/image_raw"
    assert nc.resolve_topic("camera/image_raw", "/r1/") == "/r1/camera/image_raw"
    assert nc.resolve_topic("/cmd_vel", "r1") == "/cmd_vel"
    blob = nc._pack_header({"topic": "/a", "md5sum": "*"})
    assert nc._parse_header(blob[4:]) == {"topic": "/a", "md5sum": "*"}


def test_healthy_machine_reports_no_fault_and_the_stamp_age(master):
    findings = nc.run_checks(env=master, topics=["stamped", "/chatter"])
    print("\n".join(f.line() for f in findings))
    assert not [f for f in findings if f.level == "fail"], findings
    assert levels(findings, "master") == ["ok"]
    clock = by_check(findings, "clock")[0]
    assert clock.level == "ok" and "+-" in clock.text
    topics = by_check(findings, "topic")
    assert [f.level for f in topics] == ["ok", "ok"]
    assert "geometry_msgs/PointStamped" in topics[0].text and "stamp age" in topics[0].text
    assert "std_msgs/String" in topics[1].text


def test_master_unreachable_says_start_roscore():
    port = benchlib.free_port()   # nothing listens there
    findings = nc.run_checks(env={"ROS_MASTER_URI": "http://127.0.0.1:%d" % port,
                                  "ROS_IP": "127.0.0.1"}, timeout_s=1.0)
    print("\n".join(f.line() for f in findings))
    master = by_check(findings, "master")
    assert [f.level for f in master] == ["fail"]
    assert "unreachable" in master[0].text and "start roscore" in master[0].fix


def test_unset_master_uri_and_unresolvable_master_host():
    findings = nc.run_checks(env={"ROS_IP": "127.0.0.1"})
    assert findings[0].level == "fail" and "ROS_MASTER_URI is not set" in findings[0].text
    findings = nc.run_checks(env={"ROS_MASTER_URI": "http://robot-42.invalid:11311",
                                  "ROS_IP": "127.0.0.1"}, timeout_s=1.0)
    master = by_check(findings, "master")[0]
    assert master.level == "fail" and "does not resolve" in master.text
    assert "ROS_MASTER_URI=http://<robot-ip>" in master.fix


@pytest.mark.parametrize("env, level, words", [
    ({"ROS_IP": "192.0.2.7"}, "fail", "not an address of this machine"),
    ({"ROS_IP": "not-an-ip"}, "fail", "not an IP address"),
    ({"ROS_HOSTNAME": "laptop-7.invalid"}, "fail", "does not resolve"),
    ({"ROS_HOSTNAME": "localhost"}, "ok", "resolves to"),
    ({}, "warn", "unset"),
])
def test_ros_ip_and_hostname_faults(master, env, level, words):
    e = {"ROS_MASTER_URI": master["ROS_MASTER_URI"]}
    e.update(env)
    findings = nc.check_env(e)
    print("\n".join(f.line() for f in findings))
    ip_finding = findings[1]
    assert ip_finding.level == level and words in ip_finding.text
    if level == "fail":
        assert "export ROS_IP=" in ip_finding.fix


def test_listed_topic_without_publisher_and_idle_topic(master):
    findings = nc.check_topics(master["ROS_MASTER_URI"], nc.check_master(master["ROS_MASTER_URI"])[1],
                               ["camera/image_raw", "rosout_agg"], timeout_s=1.0)
    print("\n".join(f.line() for f in findings))
    assert findings[0].level == "fail" and "has no publisher" in findings[0].text
    # /rosout_agg is reachable but silent while nobody logs: a warning, not the ROS_IP trap
    assert findings[1].level == "warn" and "reachable but sent nothing" in findings[1].text


@pytest.mark.skipif(shutil.which("faketime") is None, reason="needs faketime (apt: faketime)")
def test_clock_offset_of_the_master_machine_and_of_a_publisher_is_found():
    """A roscore and a publisher whose clocks run 3 s ahead (libfaketime), as on a laptop that
    never synced its clock."""
    procs = []
    try:
        env = start_master(procs, prefix=["faketime", "-f", "+3s"])
        procs.append(benchlib.spawn(["faketime", "-f", "+3s", "rostopic", "pub", "-r", "20",
                                     "/ahead", "geometry_msgs/PointStamped",
                                     "{header: {stamp: now}}", "-s"], env))
        offset, err = nc.master_clock_offset(env["ROS_MASTER_URI"])
        print("master clock offset %+.3f s (+-%.3f)" % (offset, err))
        assert abs(offset - 3.0) < 0.1 and err < 0.1
        clock = nc.check_clock(env["ROS_MASTER_URI"])[0]
        assert clock.level == "fail" and "chrony" in clock.fix
        deadline = time.time() + 20
        findings = []
        while time.time() < deadline:
            findings = nc.check_topics(env["ROS_MASTER_URI"], nc.check_master(env["ROS_MASTER_URI"])[1],
                                       ["ahead"], timeout_s=2.0)
            if "no publisher" not in findings[0].text:
                break
            time.sleep(0.3)
        print("\n".join(f.line() for f in findings))
        assert findings[0].level == "fail" and findings[0].check == "clock"
        age = float(findings[0].text.split("stamp age ")[1].split()[0])
        assert abs(age + 3.0) < 0.2 and "clock is 3.0 s ahead" in findings[0].text
    finally:
        for p in reversed(procs):
            benchlib.kill_group(p)
