"""The follow-me MQTT link and broker against a real mosquitto on a free 127.0.0.1 port:
reconnect + re-subscribe after the broker restarts, login required when a username is set."""
import threading
import time

import pytest

from workshop.follow_me import protocol
from workshop.follow_me.broker import Mosquitto, find_program
from workshop.follow_me.mqtt_link import MqttLink

try:
    find_program("mosquitto")
except FileNotFoundError:  # pragma: no cover - the Debian package is in tools/apt-packages.txt
    pytest.skip("mosquitto is not installed", allow_module_level=True)


class Inbox(object):
    def __init__(self):
        self.items = []
        self.event = threading.Event()

    def __call__(self, payload):
        self.items.append(payload)
        self.event.set()

    def wait(self, timeout_s):
        ok = self.event.wait(timeout_s)
        self.event.clear()
        return ok


@pytest.fixture
def broker():
    b = Mosquitto().start()
    yield b
    b.cleanup()


def test_link_reconnects_and_resubscribes_after_the_broker_restarts(broker):
    inbox = Inbox()
    sub = MqttLink(port=broker.port, client_id="sub", on_message=inbox)
    pub = MqttLink(port=broker.port, client_id="pub", subscribe=False)
    for link in (sub, pub):
        link.start()
    try:
        assert sub.wait_connected(5.0) and pub.wait_connected(5.0)
        time.sleep(0.2)  # the SUBACK
        assert pub.publish(protocol.encode("activate"))
        assert inbox.wait(3.0) and protocol.decode(inbox.items[-1]) == protocol.Command("activate")

        broker.kill()
        deadline = time.monotonic() + 5.0
        while time.monotonic() < deadline and (sub.connected or pub.connected):
            time.sleep(0.05)
        assert not sub.connected and not pub.connected
        assert pub.publish(protocol.encode("stop")) is False  # not queued for later delivery

        t_restart = time.monotonic()
        broker.start()
        assert sub.wait_connected(10.0) and pub.wait_connected(10.0)
        reconnect_s = time.monotonic() - t_restart
        print("reconnected %.2f s after the broker restarted" % reconnect_s)
        assert reconnect_s < 5.0  # reconnect_max_s = 2 s between tries
        assert sub.connects == 2
        time.sleep(0.2)
        assert pub.publish(protocol.encode(protocol.LEFT, 12))
        assert inbox.wait(3.0)
        assert protocol.decode(inbox.items[-1]) == protocol.Command("left", 12)
        assert len(inbox.items) == 2  # the "stop" sent while disconnected never arrived
    finally:
        sub.stop()
        pub.stop()


def test_a_broker_with_a_username_refuses_anonymous_clients():
    b = Mosquitto(username="robot", password="s3cret").start()
    statuses = []
    anon = MqttLink(port=b.port, client_id="anon", on_status=statuses.append)
    inbox = Inbox()
    user = MqttLink(port=b.port, client_id="user", username="robot", password="s3cret", on_message=inbox)
    try:
        anon.start()
        user.start()
        assert user.wait_connected(5.0)
        assert not anon.wait_connected(2.0)
        assert any("refused" in s for s in statuses)
        time.sleep(0.2)
        user.publish(protocol.encode("deactivate"))
        assert inbox.wait(3.0)
    finally:
        anon.stop()
        user.stop()
        b.cleanup()


def test_the_broker_binds_to_127_0_0_1_by_default(broker):
    with open(broker.conf_path) as f:
        conf = f.read()
    assert "listener %d 127.0.0.1" % broker.port in conf and "allow_anonymous true" in conf


def test_a_link_started_before_the_broker_connects_once_it_is_up():
    b = Mosquitto()  # configured, not started yet
    link = MqttLink(port=b.port, client_id="early")
    try:
        link.start()
        assert not link.wait_connected(1.0)
        t0 = time.monotonic()
        b.start()
        assert link.wait_connected(10.0)
        print("connected %.2f s after the broker came up" % (time.monotonic() - t0))
    finally:
        link.stop()
        b.cleanup()


def _pub(broker, cid="pub"):
    pub = MqttLink(port=broker.port, client_id=cid, subscribe=False, qos=1)
    pub.start()
    assert pub.wait_connected(5.0)
    return pub


def test_an_exception_in_the_handler_is_logged_and_the_link_keeps_delivering(broker):
    statuses, got = [], []

    def handler(payload):
        if payload == b"boom":
            raise RecursionError("maximum recursion depth exceeded")
        got.append(payload)
    sub = MqttLink(port=broker.port, client_id="sub", on_message=handler, on_status=statuses.append,
                   qos=1, supervise=True)
    sub.start()
    pub = _pub(broker)
    try:
        assert sub.wait_connected(5.0)
        time.sleep(0.2)
        for _ in range(5):
            pub.publish(b"boom")
        pub.publish(protocol.encode("emergency_stop"))
        deadline = time.monotonic() + 3.0
        while not got and time.monotonic() < deadline:
            time.sleep(0.02)
        assert got == [protocol.encode("emergency_stop")]
        assert sub.handler_errors == 5 and sub.connected and sub.restarts == 0
        errors = [s for s in statuses if "RecursionError" in s]
        assert len(errors) == 1  # throttled: one line for the five
    finally:
        sub.stop()
        pub.stop()


def _wait_dead_and_back(sub, dead, timeout_s):
    t0 = time.monotonic()
    assert dead.wait(timeout_s), "the supervisor did not notice"
    noticed_s = time.monotonic() - t0
    assert not sub.connected
    assert sub.wait_connected(10.0), "no reconnect"
    return noticed_s, time.monotonic() - t0


@pytest.mark.filterwarnings("ignore::pytest.PytestUnhandledThreadExceptionWarning")
def test_a_dead_client_thread_is_noticed_reported_and_replaced(broker):
    dead, got, statuses = threading.Event(), [], []

    def handler(payload):
        if payload == b"die":
            raise SystemExit("not an Exception: ends paho's thread")
        got.append(payload)
    sub = MqttLink(port=broker.port, client_id="sub", on_message=handler, qos=1, supervise=True,
                   on_status=statuses.append, on_dead=lambda reason: dead.set(), check_period_s=0.2)
    sub.start()
    pub = _pub(broker)
    try:
        assert sub.wait_connected(5.0)
        time.sleep(0.2)
        pub.publish(b"die")
        noticed_s, back_s = _wait_dead_and_back(sub, dead, 3.0)
        print("dead thread noticed after %.2f s, reconnected after %.2f s" % (noticed_s, back_s))
        assert noticed_s < 1.0 and sub.restarts == 1
        assert any("thread has died" in s for s in statuses)
        time.sleep(0.3)
        pub.publish(protocol.encode("emergency_stop"))
        deadline = time.monotonic() + 3.0
        while not got and time.monotonic() < deadline:
            time.sleep(0.02)
        assert got == [protocol.encode("emergency_stop")]
    finally:
        sub.stop()
        pub.stop()


def test_a_silent_client_thread_is_noticed_and_replaced(broker):
    dead, got, release = threading.Event(), [], threading.Event()

    def handler(payload):
        if payload == b"hang":
            release.wait(30.0)  # a handler stuck for good
        got.append(payload)
    sub = MqttLink(port=broker.port, client_id="sub", on_message=handler, qos=1, supervise=True,
                   on_dead=lambda reason: dead.set(), check_period_s=0.2, silent_timeout_s=1.0)
    sub.start()
    pub = _pub(broker)
    try:
        assert sub.wait_connected(5.0)
        time.sleep(1.5)
        assert sub.connected and sub.restarts == 0  # heartbeats come back while healthy
        pub.publish(b"hang")
        noticed_s, back_s = _wait_dead_and_back(sub, dead, 4.0)
        print("silent thread noticed after %.2f s, reconnected after %.2f s" % (noticed_s, back_s))
        assert noticed_s < 2.0
        time.sleep(0.3)
        pub.publish(protocol.encode("activate"))
        deadline = time.monotonic() + 3.0
        while protocol.encode("activate") not in got and time.monotonic() < deadline:
            time.sleep(0.02)
        assert protocol.encode("activate") in got
    finally:
        release.set()
        sub.stop()
        pub.stop()


def test_the_generated_config_limits_size_queues_and_connections(broker):
    with open(broker.conf_path) as f:
        conf = f.read().splitlines()
    for line in ("message_size_limit 4096", "max_queued_messages 100", "max_inflight_messages 20",
                 "max_connections 32", "sys_interval 1"):
        assert line in conf
    got = []
    sub = MqttLink(port=broker.port, client_id="sub", on_message=got.append, qos=1)
    sub.start()
    pub = _pub(broker)
    try:
        assert sub.wait_connected(5.0)
        time.sleep(0.2)
        pub.publish(b"x" * 5000)              # over message_size_limit: dropped by the broker
        pub.publish(protocol.encode("stop"))
        deadline = time.monotonic() + 3.0
        while not got and time.monotonic() < deadline:
            time.sleep(0.02)
        time.sleep(0.2)
        assert got == [protocol.encode("stop")]
    finally:
        sub.stop()
        pub.stop()


def test_the_drop_monitor_reports_each_increase_of_the_brokers_count_once():
    from workshop.follow_me.broker import DropMonitor
    lines, now = [], [10.0]
    mon = DropMonitor(lines.append, clock=lambda: now[0])
    mon.update(120)            # the count when the monitor connects: the baseline
    now[0] = 11.0
    mon.update(120)
    assert lines == []
    now[0] = 12.0
    mon.update(19000)
    assert len(lines) == 1 and "dropped 18880 messages in the last 1.0 s (total 19000)" in lines[0]
    assert "limit 100 queued messages per client" in lines[0]
    now[0] = 13.0
    mon.update(5)              # the broker restarted: its count starts again
    assert len(lines) == 2 and "dropped 5 messages" in lines[1]


def test_a_nodes_two_links_take_commands_and_emergency_stops_on_separate_connections(broker):
    """MqttLink.control_and_estop_from_params, as both follow-me nodes build their links."""
    params = {"~mqtt_port": broker.port}

    def get_param(name, default, kind, minimum=None, maximum=None):
        return kind(params.get(name, default))

    commands, stops = Inbox(), Inbox()
    control, estop = MqttLink.control_and_estop_from_params(get_param, "node", commands, stops)
    pub = MqttLink(port=broker.port, client_id="pub", subscribe=False)
    assert (control.topic, estop.topic) == (protocol.DEFAULT_TOPIC, protocol.ESTOP_TOPIC)
    for link in (control, estop, pub):
        link.start()
    try:
        assert control.wait_connected(5.0) and estop.wait_connected(5.0) and pub.wait_connected(5.0)
        time.sleep(0.2)  # the SUBACKs
        assert pub.publish(protocol.encode(protocol.LEFT, 10), topic=protocol.DEFAULT_TOPIC)
        assert commands.wait(3.0) and protocol.decode(commands.items[-1]) == protocol.Command("left", 10)
        assert pub.publish(protocol.encode(protocol.EMERGENCY_STOP), topic=protocol.ESTOP_TOPIC)
        assert stops.wait(3.0)
        assert protocol.decode(stops.items[-1]) == protocol.Command(protocol.EMERGENCY_STOP)
        time.sleep(0.2)
        assert len(commands.items) == 1 and len(stops.items) == 1  # each on its own link only
    finally:
        for link in (control, estop, pub):
            link.stop()
