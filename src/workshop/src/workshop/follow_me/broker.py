"""Running a mosquitto broker for follow-me: config file, start, readiness, stop (by pid).

Used by the broker node (scripts/follow_me_broker.py, started by follow_me.launch when asked) and
by the tests, which start a real mosquitto on a free 127.0.0.1 port. Mosquitto is bound to
127.0.0.1 unless told otherwise; with a username it refuses anonymous clients (the password file
is made with mosquitto_passwd); with certfile/keyfile it speaks TLS.
"""
import os
import shutil
import signal
import socket
import subprocess
import tempfile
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


def write_config(directory, port, bind_address="127.0.0.1", username="", password="",
                 cafile="", certfile="", keyfile=""):
    """Writes mosquitto.conf (and a password file when username is set); returns its path."""
    lines = ["# written by workshop.follow_me.broker", "persistence false",
             "log_dest stdout", "log_type error", "log_type warning", "log_type notice",
             "listener %d %s" % (int(port), bind_address)]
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
