"""Motor driver backends behind one small interface, ROS-free.

Every driver takes sanitised commands (finite, clamped; see controller.py):

    set_command(cmd)   drive: cmd.vx_mps, cmd.vy_mps, cmd.wz_radps (for the JetBot drivers vx and
                       wz are the workshop's motor units, mixed left = vx - wz, right = vx + wz)
    stop()             zero velocity now
    refresh()          re-send the current command (called every keepalive_period_s while driving,
                       for receivers that time out on their own, like sim_bot)
    set_led(r, g, b)   light bar, 0..255 each; False if the robot has none
    beep(duration_ms)  buzzer; False if the robot has none
    status()           DriverStatus: connected, battery voltage, measured velocity
    close()            release the hardware (after stop())
"""
import collections
import json
import math
import threading
import time

from . import rosmaster_protocol as rp
from .mixing import apply_trim, clamp, twist_to_motors
from morbot_common.log_throttle import LogThrottle

Command = collections.namedtuple("Command", "vx_mps vy_mps wz_radps")
STOP = Command(0.0, 0.0, 0.0)

DRIVER_NAMES = ("jetbot", "rosmaster", "serial_lr", "sim", "none")


class DriverStatus(object):
    """What a driver knows about the robot. None = not reported by this driver (yet)."""
    __slots__ = ("connected", "voltage_v", "velocity", "stamp_s", "detail")

    def __init__(self, connected=True, voltage_v=None, velocity=None, stamp_s=None, detail=""):
        self.connected = connected
        self.voltage_v = voltage_v        # battery, volts
        self.velocity = velocity          # measured Command (m/s, m/s, rad/s)
        self.stamp_s = stamp_s            # monotonic time of the last report
        self.detail = detail


class Driver(object):
    name = "base"
    keepalive_period_s = None   # None: the hardware holds the last command by itself

    def set_command(self, cmd):
        raise NotImplementedError

    def stop(self):
        self.set_command(STOP)

    def refresh(self):
        pass

    def set_led(self, r, g, b):
        return False

    def beep(self, duration_ms):
        return False

    def status(self):
        return DriverStatus()

    def close(self):
        pass


class NoneDriver(Driver):
    """Dry run: logs what it would send (throttled), moves nothing."""
    name = "none"

    def __init__(self, log=None, clock=time.monotonic, log_period_s=1.0):
        self._log = LogThrottle(log, clock)
        self._period_s = log_period_s
        self.last = STOP

    def set_command(self, cmd):
        self.last = cmd
        left, right = twist_to_motors(cmd.vx_mps, cmd.wz_radps)
        self._log("info", "driver none: would drive vx=%.3f vy=%.3f wz=%.3f (JetBot motors "
                  "left=%.3f right=%.3f)" % (cmd.vx_mps, cmd.vy_mps, cmd.wz_radps, left, right),
                  key="cmd", period_s=self._period_s)

    def stop(self):
        self.last = STOP
        self._log("info", "driver none: stop")


class SimDriver(Driver):
    """sim_bot: hands the sanitised command to `publish(cmd)` (the node publishes a Twist on
    ~sim_cmd_topic with linear.x, linear.y, angular.z). Re-sent every keepalive period because
    sim_bot treats commands older than its own timeout as zero."""
    name = "sim"

    def __init__(self, publish, keepalive_period_s=0.1):
        self._publish = publish
        self.keepalive_period_s = keepalive_period_s
        self._last = STOP

    def set_command(self, cmd):
        self._last = cmd
        self._publish(cmd)

    def stop(self):
        self._last = STOP
        self._publish(STOP)

    def refresh(self):
        self._publish(self._last)


class MotorSides(object):
    """JetBot mixing + per-side calibration shared by the two-wheel drivers."""

    def __init__(self, left_trim=1.0, right_trim=1.0, max_motor=1.0):
        self.left_trim, self.right_trim, self.max_motor = left_trim, right_trim, max_motor

    def motors(self, cmd):
        left, right = twist_to_motors(cmd.vx_mps, cmd.wz_radps)
        return apply_trim(left, right, self.left_trim, self.right_trim, self.max_motor)


class JetBotDriver(Driver):
    """NVIDIA/Waveshare JetBot: two DC motors on an Adafruit MotorHAT.

    backend "library": NVIDIA's `jetbot.Robot().set_motors(left, right)`; "i2c": our own
    PCA9685 code (motorhat.py) on /dev/i2c-<bus>; "auto": the library when it imports, else i2c.
    Motor hardware that cannot be opened or fails mid-run is logged (naming the device) and
    re-opened at most once per retry_period_s; the node keeps running.
    """
    name = "jetbot"

    def __init__(self, sides=None, backend="auto", i2c_bus=1, i2c_address=0x60,
                 left_reversed=False, right_reversed=False, log=None, clock=time.monotonic,
                 retry_period_s=1.0, motors_factory=None):
        self.sides = sides or MotorSides()
        self.backend = backend
        self.i2c_bus, self.i2c_address = i2c_bus, i2c_address
        self.left_reversed, self.right_reversed = left_reversed, right_reversed
        self._log = LogThrottle(log, clock)
        self._clock = clock
        self.retry_period_s = retry_period_s
        self._factory = motors_factory or self._open_motors
        self._motors = None
        self._next_open_s = 0.0
        self.device = "jetbot library" if backend == "library" else "MotorHAT at I2C bus %d " \
            "address 0x%02X" % (i2c_bus, i2c_address)
        self.last_motors = (0.0, 0.0)
        self._ensure_open()

    def _open_motors(self):
        if self.backend in ("auto", "library"):
            try:
                from jetbot import Robot
            except Exception as exc:  # ImportError, or the library's camera/I2C set-up failing
                if self.backend == "library":
                    raise
                self._log("info", "jetbot library not importable (%s): driving the MotorHAT "
                          "directly over I2C" % exc, key="lib", period_s=3600.0)
            else:
                self.device = "jetbot library"
                return Robot()
        from .motorhat import MotorHat
        self.device = "MotorHAT at I2C bus %d address 0x%02X" % (self.i2c_bus, self.i2c_address)
        return MotorHat(self.i2c_bus, self.i2c_address)

    def _ensure_open(self):
        if self._motors is not None:
            return True
        now = self._clock()
        if now < self._next_open_s:
            return False
        self._next_open_s = now + self.retry_period_s
        try:
            self._motors = self._factory()
        except Exception as exc:  # ImportError, OSError (no /dev/i2c-1), I2C NACK...
            self._log("error", "cannot open the JetBot motors (%s): %s; retrying every %.1f s"
                      % (self.device, exc, self.retry_period_s), key="open", period_s=10.0)
            return False
        self._log.reset("open")
        self._log("info", "JetBot motors ready (%s)" % self.device)
        return True

    def _send(self, left, right):
        self.last_motors = (left, right)
        if not self._ensure_open():
            return False
        # A motor wired the other way round is flipped here, for both backends.
        if self.left_reversed:
            left = -left
        if self.right_reversed:
            right = -right
        try:
            self._motors.set_motors(left, right)
            return True
        except Exception as exc:  # I2C errors surface as OSError; the library may raise others
            self._log("error", "JetBot motors (%s) failed: %s; re-opening every %.1f s"
                      % (self.device, exc, self.retry_period_s), key="io", period_s=5.0)
            self._motors = None
            return False

    def set_command(self, cmd):
        self._send(*self.sides.motors(cmd))

    def stop(self):
        self._send(0.0, 0.0)

    def status(self):
        return DriverStatus(connected=self._motors is not None, detail=self.device)

    def close(self):
        motors, self._motors = self._motors, None
        if motors is not None:
            for method in ("stop", "close"):
                fn = getattr(motors, method, None)
                if fn is not None:
                    try:
                        fn()
                    except Exception:
                        pass


class _SerialDriver(Driver):
    """Shared by the serial boards: a ReconnectingSerial and the frame to resend on reconnect."""

    def __init__(self, port, baudrate, log, clock, serial_factory, retry_period_s):
        from .serial_link import ReconnectingSerial
        self._log = LogThrottle(log, clock)
        self._clock = clock
        self._state_lock = threading.Lock()
        # Held while choosing and writing the current command, so a reconnect can never write
        # an older command after a newer one (e.g. the old motion after the watchdog's stop).
        self._send_lock = threading.Lock()
        self._current = self._stop_bytes()
        kwargs = {"serial_factory": serial_factory} if serial_factory else {}
        self.link = ReconnectingSerial(port, baudrate, on_data=self._on_data,
                                       on_connect=self._on_connect, log=log,
                                       retry_period_s=retry_period_s, clock=clock, **kwargs)
        self.link.start()

    def _stop_bytes(self):
        raise NotImplementedError

    def _on_data(self, data):
        pass

    def _on_connect(self):
        # Whatever the board did before (it may have been power-cycled, or kept the last motion
        # from before the unplug), it now gets the command that is current: stop if none.
        with self._send_lock:
            self.link.write(self._current)

    def _send(self, frame):
        with self._send_lock:
            self._current = frame
            sent = self.link.write(frame)
        if not sent:
            self._log("warn", "serial port %s not connected: command not sent" % self.link.port,
                      key="notsent", period_s=5.0)

    def stop(self):
        self._send(self._stop_bytes())

    def refresh(self):
        with self._send_lock:
            self.link.write(self._current)

    def close(self):
        self.link.close()


class RosmasterDriver(_SerialDriver):
    """Yahboom ROS expansion board (ROSMASTER X3 ...): MOTION frames, light bar, buzzer, and the
    auto-reported speeds and battery voltage (SPEC §7.3).

    axis_signs (sx, sy, sz) multiply vx, vy, wz on the way to the board and the reported speeds
    on the way back, for boards whose axes are inverted relative to REP 103 (the thesis robot
    needed vy and vz inverted). limits: |vx|, |vy| m/s and |wz| rad/s sent at most.
    """
    name = "rosmaster"

    def __init__(self, port="/dev/ttyUSB0", baudrate=115200, car_type=1, axis_signs=(1, 1, 1),
                 limits=(1.0, 1.0, 5.0), log=None, clock=time.monotonic, serial_factory=None,
                 retry_period_s=1.0):
        self.car_type = car_type
        self.axis_signs = tuple(1.0 if s >= 0 else -1.0 for s in axis_signs)
        self.limits = limits
        self._decoder = rp.FrameDecoder(rp.BOARD_TO_HOST)
        self._report = None
        self._report_s = None
        _SerialDriver.__init__(self, port, baudrate, log, clock, serial_factory, retry_period_s)

    def _stop_bytes(self):
        return rp.encode_stop(self.car_type)

    def motion_frame(self, cmd):
        sx, sy, sz = self.axis_signs
        lx, ly, lz = self.limits
        return rp.encode_motion(self.car_type, clamp(sx * cmd.vx_mps, -lx, lx),
                                clamp(sy * cmd.vy_mps, -ly, ly), clamp(sz * cmd.wz_radps, -lz, lz))

    def set_command(self, cmd):
        self._send(self.motion_frame(cmd))

    def set_led(self, r, g, b):
        self.link.write(rp.encode_rgb(r, g, b))
        return True

    def beep(self, duration_ms):
        self.link.write(rp.encode_beep(duration_ms))
        return True

    def _on_connect(self):
        self._decoder = rp.FrameDecoder(rp.BOARD_TO_HOST)
        _SerialDriver._on_connect(self)

    def _on_data(self, data):
        for frame in self._decoder.feed(data):
            if frame.func != rp.REPORT_SPEED:
                continue   # IMU, attitude, encoders: not used by this node
            try:
                report = rp.parse_speed_report(frame.payload)
            except ValueError as exc:
                self._log("warn", "bad speed report from %s: %s" % (self.link.port, exc),
                          key="report", period_s=5.0)
                continue
            with self._state_lock:
                self._report, self._report_s = report, self._clock()

    def status(self):
        with self._state_lock:
            report, stamp = self._report, self._report_s
        if report is None:
            return DriverStatus(connected=self.link.connected, detail=self.link.port)
        sx, sy, sz = self.axis_signs
        velocity = Command(sx * report.vx_mps, sy * report.vy_mps, sz * report.wz_radps)
        return DriverStatus(connected=self.link.connected, voltage_v=report.voltage_v,
                            velocity=velocity, stamp_s=stamp, detail=self.link.port)

    @property
    def decoder(self):
        return self._decoder


class SerialLRDriver(_SerialDriver):
    """Plain-text serial motor board for DIY JetBots (e.g. an Arduino with a motor shield).

    Host -> board, one JSON object per line, 115200 8N1:  {"left": 0.25, "right": 0.4}\\n
    values in [-1, 1] after mixing and trim (positive = that wheel drives the robot forward).
    While driving the line is re-sent every keepalive_period_s (0.2 s), so the board can stop
    by itself when lines stop coming (e.g. after 0.5 s). Stop = {"left": 0.0, "right": 0.0}.
    Board -> host (optional): JSON lines with "voltage" (V) -> published as battery voltage.
    """
    name = "serial_lr"
    keepalive_period_s = 0.2

    def __init__(self, port="/dev/ttyUSB0", baudrate=115200, sides=None, log=None,
                 clock=time.monotonic, serial_factory=None, retry_period_s=1.0):
        self.sides = sides or MotorSides()
        self._rx = bytearray()
        self._voltage_v = None
        self._voltage_s = None
        _SerialDriver.__init__(self, port, baudrate, log, clock, serial_factory, retry_period_s)

    @staticmethod
    def encode(left, right):
        return (json.dumps({"left": round(left, 3), "right": round(right, 3)}) + "\n").encode()

    def _stop_bytes(self):
        return self.encode(0.0, 0.0)

    def set_command(self, cmd):
        self._send(self.encode(*self.sides.motors(cmd)))

    def _on_connect(self):
        del self._rx[:]
        _SerialDriver._on_connect(self)

    def _on_data(self, data):
        self._rx.extend(data)
        if len(self._rx) > 4096 and b"\n" not in self._rx:
            del self._rx[:]   # a board that never sends a newline is not speaking this protocol
        while b"\n" in self._rx:
            line, _, rest = bytes(self._rx).partition(b"\n")
            self._rx[:] = rest
            line = line.strip()
            if not line:
                continue
            try:
                message = json.loads(line.decode("utf-8"))
                voltage = float(message["voltage"])
                if not math.isfinite(voltage):
                    raise ValueError("voltage not finite")
            except (ValueError, KeyError, TypeError, UnicodeDecodeError) as exc:
                self._log("warn", "ignoring line from %s (%s): %r" % (self.link.port, exc, line[:80]),
                          key="line", period_s=5.0)
                continue
            with self._state_lock:
                self._voltage_v, self._voltage_s = voltage, self._clock()

    def status(self):
        with self._state_lock:
            return DriverStatus(connected=self.link.connected, voltage_v=self._voltage_v,
                                stamp_s=self._voltage_s, detail=self.link.port)
