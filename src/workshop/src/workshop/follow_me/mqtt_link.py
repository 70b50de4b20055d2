"""A paho-mqtt 2.x client that keeps itself connected (used by both follow-me nodes).

- connect_async + loop_start: the node starts even when the broker is not up yet;
- reconnect_delay_set: after the broker dies, paho's network thread retries every
  reconnect_min_s..reconnect_max_s until it is back;
- on_connect subscribes again, so a restarted broker (which forgot the subscription) still
  delivers the topic.
Optional username/password and TLS (CA file, client certificate and key).
"""
import threading

import paho.mqtt.client as mqtt

from . import protocol


class MqttLink(object):
    """on_message(payload_bytes) is called on paho's thread for each message on `topic`
    (only when subscribe=True). on_status(text) gets connection changes for logging."""

    @classmethod
    def from_params(cls, get_param, client_id, on_message=None, on_status=None):
        """Builds the link from the nodes' shared ~mqtt_* parameters.

        get_param(name, default, kind, minimum=None, maximum=None) is the parameter reader
        (morbot_common.ros_params.get_param in the nodes), so this module stays ROS-free.
        """
        return cls(
            host=get_param("~mqtt_host", "127.0.0.1", str),
            port=get_param("~mqtt_port", 1883, int, 1, 65535),
            topic=get_param("~mqtt_topic", protocol.DEFAULT_TOPIC, str),
            client_id=client_id, subscribe=True, on_message=on_message, on_status=on_status,
            username=get_param("~mqtt_username", "", str),
            password=get_param("~mqtt_password", "", str),
            tls_ca_file=get_param("~mqtt_tls_ca_file", "", str),
            tls_cert_file=get_param("~mqtt_tls_cert_file", "", str),
            tls_key_file=get_param("~mqtt_tls_key_file", "", str),
            tls_insecure=get_param("~mqtt_tls_insecure", False, bool),
            qos=get_param("~mqtt_qos", 1, int, 0, 2),
            reconnect_min_s=get_param("~mqtt_reconnect_min_s", 0.5, float, 0.1),
            reconnect_max_s=get_param("~mqtt_reconnect_max_s", 2.0, float, 0.1))

    def __init__(self, host="127.0.0.1", port=1883, topic="robot/control", client_id="",
                 subscribe=True, on_message=None, on_status=None, username="", password="",
                 tls_ca_file="", tls_cert_file="", tls_key_file="", tls_insecure=False,
                 qos=0, keepalive_s=5, reconnect_min_s=0.5, reconnect_max_s=2.0):
        self.host, self.port, self.topic = host, int(port), topic
        self.qos = int(qos)
        self._subscribe = subscribe
        self._on_message_cb = on_message
        self._on_status = on_status or (lambda text: None)
        self._connected = threading.Event()
        self.connects = 0
        self.client = mqtt.Client(mqtt.CallbackAPIVersion.VERSION2, client_id=client_id)
        if username:
            self.client.username_pw_set(username, password or None)
        if tls_ca_file or tls_cert_file:
            self.client.tls_set(ca_certs=tls_ca_file or None, certfile=tls_cert_file or None,
                                keyfile=tls_key_file or None)
            if tls_insecure:
                self.client.tls_insecure_set(True)
        # Seconds; paho doubles the wait per failed try up to the maximum.
        self.client.reconnect_delay_set(min_delay=float(reconnect_min_s),
                                        max_delay=float(max(reconnect_max_s, reconnect_min_s)))
        self.client.on_connect = self._on_connect
        self.client.on_disconnect = self._on_disconnect
        self.client.on_message = self._on_message
        self._keepalive_s = int(keepalive_s)

    def start(self):
        self.client.connect_async(self.host, self.port, keepalive=self._keepalive_s)
        self.client.loop_start()

    def stop(self):
        try:
            self.client.disconnect()
        finally:
            self.client.loop_stop()

    @property
    def connected(self):
        return self._connected.is_set()

    def wait_connected(self, timeout_s):
        return self._connected.wait(timeout_s)

    def publish(self, payload):
        """Publish bytes on the topic; False when not connected (the message is dropped:
        a stale command must not be delivered after a reconnect)."""
        if not self._connected.is_set():
            return False
        info = self.client.publish(self.topic, payload, qos=self.qos)
        return info.rc == mqtt.MQTT_ERR_SUCCESS

    # paho callbacks (network thread) ------------------------------------------------------
    def _on_connect(self, client, userdata, flags, reason_code, properties):
        if reason_code.is_failure:
            self._on_status("MQTT connection to %s:%d refused: %s" % (self.host, self.port, reason_code))
            return
        self.connects += 1
        if self._subscribe:
            client.subscribe(self.topic, qos=self.qos)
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
        if self._on_message_cb is not None:
            self._on_message_cb(message.payload)
