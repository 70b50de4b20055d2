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
