"""A serial port that survives being unplugged, ROS-free.

One reader thread owns (re)connecting: while the port is missing it tries to open it once per
`retry_period_s` (never faster, so a dead device cannot cause a busy loop), logs one clear error
naming the port and then a reminder every `reminder_period_s`. When the port opens it calls
`on_connect()` (the driver re-sends its current command) and then feeds every received chunk to
`on_data(bytes)`. Any read or write error closes the port and starts the retry cycle.
"""
import threading
import time

import serial

from morbot_common.log_throttle import LogThrottle

SERIAL_ERRORS = (serial.SerialException, OSError, ValueError, TypeError, AttributeError)


class ReconnectingSerial(object):
    def __init__(self, port, baudrate=115200, on_data=None, on_connect=None, log=None,
                 retry_period_s=1.0, read_timeout_s=0.05, write_timeout_s=0.2,
                 reminder_period_s=10.0, serial_factory=serial.Serial, clock=time.monotonic):
        self.port = port
        self.baudrate = baudrate
        self.retry_period_s = retry_period_s
        self.read_timeout_s = read_timeout_s
        self.write_timeout_s = write_timeout_s
        self.reminder_period_s = reminder_period_s
        self._on_data = on_data or (lambda data: None)
        self._on_connect = on_connect or (lambda: None)
        self._log = LogThrottle(log, clock)
        self._factory = serial_factory
        self._clock = clock
        self._lock = threading.RLock()
        self._ser = None
        self._stop = threading.Event()
        self._next_open_s = 0.0
        self._thread = None
        self.open_attempts = 0
        self.connects = 0
        self.last_error = None

    # -- life cycle -------------------------------------------------------------------------
    def start(self):
        self._thread = threading.Thread(target=self._run, name="serial:" + self.port)
        self._thread.daemon = True
        self._thread.start()
        return self

    def close(self):
        self._stop.set()
        with self._lock:
            ser, self._ser = self._ser, None
        if ser is not None:
            try:
                ser.flush()      # let a final stop frame leave before the port closes
            except SERIAL_ERRORS:
                pass
            try:
                ser.close()
            except SERIAL_ERRORS:
                pass
        if self._thread is not None and self._thread is not threading.current_thread():
            self._thread.join(timeout=2.0)

    @property
    def connected(self):
        return self._ser is not None

    # -- I/O ----------------------------------------------------------------------------------
    def write(self, data):
        """Send bytes now; False (and the port is dropped for a reconnect) if that fails."""
        with self._lock:
            ser = self._ser
            if ser is None:
                return False
            try:
                ser.write(data)
                return True
            except SERIAL_ERRORS as exc:
                self._lost(ser, exc)
                return False

    def _lost(self, ser, exc):
        with self._lock:
            if self._ser is not ser:
                return  # already handled by the other thread
            self._ser = None
            self.last_error = str(exc)
            # Wait a full period before reopening: a half-dead device that opens and fails at
            # once must not turn the retry into a busy loop.
            self._next_open_s = self._clock() + self.retry_period_s
        try:
            ser.close()
        except SERIAL_ERRORS:
            pass
        if not self._stop.is_set():
            self._log("error", "serial port %s lost (%s); motors cannot be reached, retrying every "
                      "%.1f s" % (self.port, exc, self.retry_period_s))
            self._log.reset("open")

    def _try_open(self):
        self.open_attempts += 1
        try:
            ser = self._factory(self.port, self.baudrate, timeout=self.read_timeout_s,
                                write_timeout=self.write_timeout_s, exclusive=True)
        except SERIAL_ERRORS as exc:
            self.last_error = str(exc)
            self._log("error", "cannot open serial port %s (%s); retrying every %.1f s"
                      % (self.port, exc, self.retry_period_s), key="open",
                      period_s=self.reminder_period_s)
            return None
        try:
            ser.reset_input_buffer()  # stale bytes from before the connect are useless
        except SERIAL_ERRORS:
            pass
        return ser

    def _run(self):
        while not self._stop.is_set():
            ser = self._ser
            if ser is None:
                wait_s = self._next_open_s - self._clock()
                if wait_s > 0:
                    self._stop.wait(wait_s)
                    continue
                self._next_open_s = self._clock() + self.retry_period_s
                ser = self._try_open()
                if ser is None:
                    continue
                with self._lock:
                    if self._stop.is_set():
                        ser.close()
                        break
                    self._ser = ser
                self.connects += 1
                self._log.reset("open")
                self._log("info", "serial port %s connected at %d baud" % (self.port, self.baudrate))
                self._call(self._on_connect)
                continue
            try:
                data = ser.read(max(1, ser.in_waiting))
            except SERIAL_ERRORS as exc:
                self._lost(ser, exc)
                continue
            if data:
                self._call(self._on_data, data)

    def _call(self, callback, *args):
        # A bug in a driver's callback must not end the thread that keeps the port alive.
        try:
            callback(*args)
        except Exception as exc:
            self._log("error", "serial port %s: handler %s failed: %r" % (
                self.port, getattr(callback, "__name__", callback), exc), key="cb", period_s=10.0)
