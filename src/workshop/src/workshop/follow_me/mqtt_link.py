"""A paho-mqtt 2.x client that keeps itself connected (used by both follow-me nodes).

- connect_async + loop_start: the node starts even when the broker is not up yet;
- reconnect_delay_set: after the broker dies, paho's network thread retries every
  reconnect_min_s..reconnect_max_s until it is back;
- on_connect subscribes again, so a restarted broker (which forgot the subscription) still
  delivers the topic.
Optional username/password and TLS (CA file, client certificate and key).

Hardening against hostile input and a stuck client:
- every exception raised while handling a message is caught and reported (throttled, one line
  per kind of error with a count) instead of killing paho's network thread;
- a supervisor thread (supervise=True) checks every check_period_s that paho's thread is alive
  and that the link still hears itself: it publishes a small heartbeat to its own health topic
  (follow_me/health/<client id>) and expects it (or any other message) back within
  silent_timeout_s. A dead or silent
  thread makes `connected` False at once, calls on_dead(reason) (the follower stops the robot)
  and replaces the paho client with a fresh one, which connects and subscribes again.
"""
import os
import threading
import time

import paho.mqtt.client as mqtt

from . import protocol
from morbot_common.log_throttle import LogThrottle

HEALTH_TOPIC_ROOT = "follow_me/health"


def read_password_file(path):
    """The password in a file (first line, without its line break); "" for no path. The file
    keeps the password off the ROS parameter server and the process command line."""
    if not path:
        return ""
    with open(os.path.expanduser(path), "r") as f:
        return f.readline().rstrip("\r\n")


def is_trouble(status_text):
    """True for on_status lines that deserve a warning (lost, refused, dead, handler error)."""
    return any(word in status_text for word in ("lost", "refused", "dead", "error", "ignored"))


class MqttLink(object):
    """on_message(payload_bytes) is called on paho's thread for each message on `topic`
    (only when subscribe=True). on_status(text) gets connection changes and handler errors for
    logging; on_dead(reason) is called (on the supervisor's thread) when the supervisor found
    the client dead or silent, before it reconnects."""

    @classmethod
    def from_params(cls, get_param, client_id, on_message=None, on_status=None, on_dead=None,
                    topic_param="~mqtt_topic", default_topic=protocol.DEFAULT_TOPIC,
                    qos_param="~mqtt_qos"):
        """Builds the link from the nodes' shared ~mqtt_* parameters.

        get_param(name, default, kind, minimum=None, maximum=None) is the parameter reader
        (morbot_common.ros_params.get_param in the nodes), so this module stays ROS-free.
        The password is read from the file named by ~mqtt_password_file. topic_param/qos_param
        name the topic and QoS parameters (the e-stop link uses ~mqtt_estop_topic/_qos).
        """
        if get_param("~mqtt_password", "", str) and on_status is not None:
            on_status("~mqtt_password is ignored: a password on the parameter server can be read "
                      "by anyone with rosparam; put it in a file and set ~mqtt_password_file")
        return cls(
            host=get_param("~mqtt_host", "127.0.0.1", str),
            port=get_param("~mqtt_port", 1883, int, 1, 65535),
            topic=get_param(topic_param, default_topic, str),
            client_id=client_id, subscribe=True, on_message=on_message, on_status=on_status,
            on_dead=on_dead,
            username=get_param("~mqtt_username", "", str),
            password=read_password_file(get_param("~mqtt_password_file", "", str)),
            tls_ca_file=get_param("~mqtt_tls_ca_file", "", str),
            tls_cert_file=get_param("~mqtt_tls_cert_file", "", str),
            tls_key_file=get_param("~mqtt_tls_key_file", "", str),
            tls_insecure=get_param("~mqtt_tls_insecure", False, bool),
            qos=get_param(qos_param, 1, int, 0, 2),
            reconnect_min_s=get_param("~mqtt_reconnect_min_s", 0.5, float, 0.1),
            reconnect_max_s=get_param("~mqtt_reconnect_max_s", 2.0, float, 0.1),
            supervise=True,
            silent_timeout_s=get_param("~mqtt_silent_timeout_s", 5.0, float, 0.5))

    @classmethod
    def control_and_estop_from_params(cls, get_param, client_id, on_message, on_estop,
                                      on_status=None, on_dead=None):
        """The two links of a follow-me node: commands on ~mqtt_topic, and emergency stops on
        ~mqtt_estop_topic over a connection of their own (client id + "_estop"), so a flood of
        commands cannot starve a stop. Returns (control_link, estop_link), not started."""
        control = cls.from_params(get_param, client_id, on_message=on_message, on_status=on_status,
                                  on_dead=on_dead)
        estop = cls.from_params(get_param, client_id + "_estop", on_message=on_estop,
                                on_status=on_status, on_dead=on_dead,
                                topic_param="~mqtt_estop_topic", default_topic=protocol.ESTOP_TOPIC,
                                qos_param="~mqtt_estop_qos")
        return control, estop

    def __init__(self, host="127.0.0.1", port=1883, topic="robot/control", client_id="",
                 subscribe=True, on_message=None, on_status=None, username="", password="",
                 tls_ca_file="", tls_cert_file="", tls_key_file="", tls_insecure=False,
                 qos=0, keepalive_s=5, reconnect_min_s=0.5, reconnect_max_s=2.0,
                 supervise=False, on_dead=None, check_period_s=1.0, silent_timeout_s=5.0,
                 error_log_period_s=2.0):
        self.host, self.port, self.topic = host, int(port), topic
        self.qos = int(qos)
        self.client_id = client_id or "follow_me_%d_%d" % (os.getpid(), id(self))
        self._subscribe = subscribe
        self._on_message_cb = on_message
        self._on_status = on_status or (lambda text: None)
        self._on_dead = on_dead or (lambda reason: None)
        self._connected = threading.Event()
        self.connects = 0
        self.restarts = 0           # paho clients replaced by the supervisor
        self.handler_errors = 0     # exceptions caught in on_message
        self._errors = LogThrottle(period_s=error_log_period_s)
        self._auth = (username, password)
        self._tls = (tls_ca_file, tls_cert_file, tls_key_file, tls_insecure)
        self._reconnect = (float(reconnect_min_s), float(max(reconnect_max_s, reconnect_min_s)))
        self._keepalive_s = int(keepalive_s)
        self.health_topic = "%s/%s" % (HEALTH_TOPIC_ROOT, self.client_id)
        self._supervise = bool(supervise)
        self.check_period_s = float(check_period_s)
        self.silent_timeout_s = float(silent_timeout_s)
        self._heard_s = None        # last heartbeat heard back (monotonic)
        self._healthy = True
        self._stop = threading.Event()
        self._supervisor = None
        self.client = self._make_client()

    def _make_client(self):
        client = mqtt.Client(mqtt.CallbackAPIVersion.VERSION2, client_id=self.client_id)
        username, password = self._auth
        if username:
            client.username_pw_set(username, password or None)
        ca, cert, key, insecure = self._tls
        if ca or cert:
            client.tls_set(ca_certs=ca or None, certfile=cert or None, keyfile=key or None)
            if insecure:
                client.tls_insecure_set(True)
        # Seconds; paho doubles the wait per failed try up to the maximum.
        client.reconnect_delay_set(min_delay=self._reconnect[0], max_delay=self._reconnect[1])
        client.on_connect = self._on_connect
        client.on_disconnect = self._on_disconnect
        client.on_message = self._on_message
        return client

    def start(self):
        self.client.connect_async(self.host, self.port, keepalive=self._keepalive_s)
        self.client.loop_start()
        if self._supervise and self._supervisor is None:
            self._supervisor = threading.Thread(target=self._supervise_loop, daemon=True,
                                                name="mqtt-supervisor-%s" % self.client_id)
            self._supervisor.start()

    def stop(self):
        self._stop.set()
        try:
            self.client.disconnect()
        finally:
            self.client.loop_stop()

    @property
    def connected(self):
        """Connected, and the client thread alive and not found silent by the supervisor."""
        return self._connected.is_set() and self._healthy and self._thread_alive()

    def wait_connected(self, timeout_s):
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if self.connected:
                return True
            self._connected.wait(min(0.05, max(deadline - time.monotonic(), 0.0)))
        return self.connected

    def publish(self, payload, topic=None):
        """Publish bytes on the topic; False when not connected (the message is dropped:
        a stale command must not be delivered after a reconnect)."""
        if not self.connected:
            return False
        info = self.client.publish(topic or self.topic, payload, qos=self.qos)
        return info.rc == mqtt.MQTT_ERR_SUCCESS

    # supervisor (its own thread) -----------------------------------------------------------
    def _thread_alive(self):
        # paho keeps its network thread in Client._thread (loop_start); None before it starts.
        thread = getattr(self.client, "_thread", None)
        return thread is not None and thread.is_alive()

    def check(self, now_s):
        """One supervisor check: None when healthy, else why the client is dead or silent."""
        if not self._thread_alive():
            return "the MQTT client thread has died"
        if not self._connected.is_set():
            self._heard_s = None  # paho is reconnecting by itself; nothing to hear yet
            return None
        if self._heard_s is None:
            self._heard_s = now_s  # just connected: the clock starts now
        elif now_s - self._heard_s > self.silent_timeout_s:
            return "the MQTT client has not heard its own heartbeat for %.1f s" % (now_s - self._heard_s)
        self.client.publish(self.health_topic, b"1", qos=0)
        return None

    def _supervise_loop(self):
        while not self._stop.wait(self.check_period_s):
            reason = self.check(time.monotonic())
            if reason is not None:
                self._restart(reason)

    def _restart(self, reason):
        self._healthy = False
        self._connected.clear()
        self._on_status("MQTT link to %s:%d is dead (%s): stopping and reconnecting with a fresh client"
                        % (self.host, self.port, reason))
        try:
            self._on_dead(reason)
        except Exception as exc:  # the supervisor must survive its callback
            self._on_status("MQTT on_dead handler failed: %r" % (exc,))
        old = self.client
        # A stuck thread never returns from join(): let it go on a side thread. The broker drops
        # the old session when the new client connects with the same client id.
        old.on_connect = old.on_disconnect = old.on_message = None
        threading.Thread(target=old.loop_stop, daemon=True).start()
        self.restarts += 1
        self._heard_s = None
        self.client = self._make_client()
        self._healthy = True
        if not self._stop.is_set():
            self.client.connect_async(self.host, self.port, keepalive=self._keepalive_s)
            self.client.loop_start()

    # paho callbacks (network thread) ------------------------------------------------------
    def _on_connect(self, client, userdata, flags, reason_code, properties):
        if reason_code.is_failure:
            self._on_status("MQTT connection to %s:%d refused: %s" % (self.host, self.port, reason_code))
            return
        self.connects += 1
        if self._subscribe:
            client.subscribe(self.topic, qos=self.qos)
        if self._supervise:
            client.subscribe(self.health_topic, qos=0)
        self._heard_s = None
        self._connected.set()
        self._on_status("MQTT connected to %s:%d (%s, topic %s)" % (
            self.host, self.port, "first" if self.connects == 1 else "reconnect %d" % (self.connects - 1),
            self.topic))

    def _on_disconnect(self, client, userdata, flags, reason_code, properties):
        was = self._connected.is_set()
        self._connected.clear()
        if was:
            self._on_status("MQTT connection to %s:%d lost (%s); reconnecting" % (
                self.host, self.port, reason_code))

    def _on_message(self, client, userdata, message):
        # Any message shows the thread is alive and reading: under a flood that fills this
        # client's queue at the broker the heartbeat itself may be dropped, the flood is not.
        self._heard_s = time.monotonic()
        if message.topic == self.health_topic:
            return
        if self._on_message_cb is None:
            return
        try:
            self._on_message_cb(message.payload)
        except Exception as exc:  # noqa: BLE001 - whatever it is, the network thread must live
            self.handler_errors += 1
            line = self._errors.text(type(exc).__name__, "error while handling an MQTT message (%d bytes): %s: %s"
                                % (len(message.payload), type(exc).__name__, str(exc)[:200]))
            if line is not None:
                self._on_status(line)
