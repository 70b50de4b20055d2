"""Running a mosquitto broker for follow-me: config file, start, readiness, stop (by pid).

Used by the broker node (scripts/follow_me_broker.py, started by follow_me.launch when asked) and
by the tests, which start a real mosquitto on a free 127.0.0.1 port. Mosquitto is bound to
127.0.0.1 unless told otherwise; with a username it refuses anonymous clients (the password file
is made with mosquitto_passwd); with certfile/keyfile it speaks TLS.

The config always sets limits (DEFAULT_LIMITS, each can be changed): a payload size limit, a
per-client queue and in-flight window, a connection cap and $SYS statistics every second.
DropMonitor reads the broker's count of dropped messages from $SYS and reports each increase
as one line with the counts, so a flood that overflows a client's queue is seen in the log.
"""
import os
import shutil
import signal
import socket
import subprocess
import tempfile
import threading
import time

_SEARCH_DIRS = ("/usr/sbin", "/usr/local/sbin", "/usr/bin", "/usr/local/bin")


def _die_with_parent():
    """preexec_fn: on Linux, mosquitto gets SIGTERM when the process that started it dies, so a
    node killed hard (SIGKILL) does not leave a broker behind holding the port."""
    try:
        import ctypes
        libc = ctypes.CDLL("libc.so.6", use_errno=True)
        libc.prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


def find_program(name):
    """Path of a mosquitto program (Debian puts mosquitto in /usr/sbin, often not on PATH)."""
    found = shutil.which(name)
    if found:
        return found
    for d in _SEARCH_DIRS:
        path = os.path.join(d, name)
        if os.access(path, os.X_OK):
            return path
    raise FileNotFoundError("%s not found (Debian package: mosquitto)" % name)


def free_port(host="127.0.0.1"):
    """A TCP port that is free right now on host."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind((host, 0))
        return s.getsockname()[1]


def port_open(host, port, timeout_s=0.2):
    try:
        with socket.create_connection((host, port), timeout=timeout_s):
            return True
    except OSError:
        return False


def _readable_by_broker(directory, path):
    """Started as root, mosquitto drops to the `mosquitto` user: let that user read the file."""
    if os.geteuid() != 0:
        return
    try:
        import pwd
        entry = pwd.getpwnam("mosquitto")
    except (ImportError, KeyError):
        return
    os.chmod(directory, 0o755)
    os.chown(path, entry.pw_uid, entry.pw_gid)
    os.chmod(path, 0o600)


# mosquitto.conf limits (mosquitto 2.0 names). A follow-me command is ~60 bytes and the vision
# side sends ~15 a second, so these are generous for normal use and small for a flood.
DEFAULT_LIMITS = (
    ("message_size_limit", 4096),     # larger payloads are dropped by the broker (QoS flow completed)
    ("max_packet_size", 16384),       # larger packets: the sending client is disconnected
    ("max_queued_messages", 100),     # per client: QoS 1/2 messages held beyond those in flight
    ("max_queued_bytes", 65536),      # per client: the same, in bytes
    ("max_inflight_messages", 20),    # per client: outgoing QoS 1/2 messages awaiting their ack
    ("max_keepalive", 60),            # clients must ping at least this often (s)
    ("sys_interval", 1),              # $SYS statistics (the drop count) every second
)
MAX_CONNECTIONS = 32                  # per listener


def write_config(directory, port, bind_address="127.0.0.1", username="", password="",
                 cafile="", certfile="", keyfile="", limits=None, max_connections=MAX_CONNECTIONS):
    """Writes mosquitto.conf (and a password file when username is set); returns its path.

    limits: {option: value} overriding DEFAULT_LIMITS (value None leaves the option out)."""
    chosen = dict(DEFAULT_LIMITS)
    chosen.update(limits or {})
    lines = ["# written by workshop.follow_me.broker", "persistence false",
             "log_dest stdout", "log_type error", "log_type warning", "log_type notice"]
    lines += ["%s %s" % (name, chosen[name]) for name, _ in DEFAULT_LIMITS if chosen.get(name) is not None]
    lines += ["listener %d %s" % (int(port), bind_address), "max_connections %d" % int(max_connections)]
    if username:
        passwd = os.path.join(directory, "passwd")
        subprocess.run([find_program("mosquitto_passwd"), "-b", "-c", passwd, username, password],
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        _readable_by_broker(directory, passwd)
        lines += ["allow_anonymous false", "password_file %s" % passwd]
    else:
        lines.append("allow_anonymous true")
    if certfile and keyfile:
        lines += ["certfile %s" % certfile, "keyfile %s" % keyfile]
        if cafile:
            lines.append("cafile %s" % cafile)
    path = os.path.join(directory, "mosquitto.conf")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return path


class Mosquitto(object):
    """A mosquitto child process on (bind_address, port); start() waits until it accepts."""

    def __init__(self, port=None, bind_address="127.0.0.1", log_path=None, **auth):
        self.port = int(port) if port else free_port(bind_address)
        self.bind_address = bind_address
        self._auth = auth
        self.max_connections = auth.get("max_connections", MAX_CONNECTIONS)
        self._dir = tempfile.mkdtemp(prefix="follow_me_mosquitto_")
        self.conf_path = write_config(self._dir, self.port, bind_address, **auth)
        self.log_path = log_path or os.path.join(self._dir, "mosquitto.log")
        self.proc = None

    def start(self, timeout_s=5.0):
        log = open(self.log_path, "a")
        self.proc = subprocess.Popen([find_program("mosquitto"), "-c", self.conf_path],
                                     stdout=log, stderr=subprocess.STDOUT, start_new_session=True,
                                     preexec_fn=_die_with_parent)
        log.close()
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                raise RuntimeError("mosquitto exited with %s; log %s" % (self.proc.returncode, self.log_path))
            if port_open(self.bind_address, self.port):
                return self
            time.sleep(0.05)
        self.stop()
        raise RuntimeError("mosquitto did not listen on %s:%d within %.0f s" % (
            self.bind_address, self.port, timeout_s))

    @property
    def running(self):
        return self.proc is not None and self.proc.poll() is None

    def reader(self, client_id):
        """Keyword arguments for an MqttLink/DropMonitor of this broker (its login included)."""
        return dict(host=self.bind_address if self.bind_address != "0.0.0.0" else "127.0.0.1",
                    port=self.port, username=self._auth.get("username", ""),
                    password=self._auth.get("password", ""), client_id=client_id)

    def kill(self):
        """SIGKILL, as a crash would (tests of the reconnect)."""
        if self.running:
            os.kill(self.proc.pid, signal.SIGKILL)
            self.proc.wait()

    def stop(self, timeout_s=3.0):
        if self.running:
            self.proc.terminate()
            try:
                self.proc.wait(timeout_s)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()

    def cleanup(self):
        self.stop()
        shutil.rmtree(self._dir, ignore_errors=True)


class DropMonitor(object):
    """Watches $SYS/broker/publish/messages/dropped; on_line(text) gets one line per increase:
    how many were dropped since the last line, the total, and the per-client queue limit."""

    TOPIC = "$SYS/broker/publish/messages/dropped"

    def __init__(self, on_line, host="127.0.0.1", port=1883, username="", password="",
                 client_id="follow_me_drop_monitor", queue_limit=dict(DEFAULT_LIMITS)["max_queued_messages"],
                 clock=time.monotonic):
        import paho.mqtt.client as mqtt  # here: broker.py itself needs no MQTT client library
        self._on_line = on_line
        self._clock = clock
        self.queue_limit = queue_limit
        self.total = None
        self._last_line_s = clock()
        self._lock = threading.Lock()
        self.client = mqtt.Client(mqtt.CallbackAPIVersion.VERSION2, client_id=client_id)
        if username:
            self.client.username_pw_set(username, password or None)
        self.client.reconnect_delay_set(0.5, 2.0)
        self.client.on_connect = lambda c, u, f, rc, p: (not rc.is_failure) and c.subscribe(self.TOPIC)
        self.client.on_message = self._on_message
        self._target = (host, int(port))

    def start(self):
        self.client.connect_async(self._target[0], self._target[1], keepalive=10)
        self.client.loop_start()
        return self

    def stop(self):
        try:
            self.client.disconnect()
        finally:
            self.client.loop_stop()

    def _on_message(self, client, userdata, message):
        try:
            total = int(message.payload)
        except ValueError:
            return
        self.update(total)

    def update(self, total):
        """A new broker total: reports the increase (the first value is the baseline; a lower
        one means the broker restarted)."""
        with self._lock:
            now = self._clock()
            previous, self.total = self.total, total
            if previous is None or total < previous:
                previous = 0 if previous is not None else total
            if total > previous:
                self._on_line("MQTT broker dropped %d messages in the last %.1f s (total %d): a client's "
                              "queue was full (limit %s queued messages per client)" % (
                                  total - previous, now - self._last_line_s, total, self.queue_limit))
            self._last_line_s = now
