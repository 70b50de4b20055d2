"""Adafruit DC & Stepper Motor HAT (PCA9685 PWM chip + two TB6612 drivers) over I2C, ROS-free.

Used by the `jetbot` driver when NVIDIA's `jetbot` Python library is not installed. The JetBot
kit wires its left motor to HAT channel M1 and its right motor to M2; the HAT sits on I2C bus 1
at address 0x60.

Direction convention of this workspace: a positive motor value drives that wheel so that the
robot moves forward. NVIDIA's library (jetbot.Motor) runs the HAT channel "BACKWARD" for positive
values, because the kit's motor leads are connected that way round; we do the same, so the same
wiring drives the same way with or without the library. A motor wired the other way round is
fixed with the `left_reversed` / `right_reversed` parameters, not by re-soldering.

HAT channel -> PCA9685 outputs (PWM = speed, IN1/IN2 = direction of the TB6612 bridge):
    M1: PWM 8,  IN2 9,  IN1 10        M2: PWM 13, IN2 12, IN1 11
    M3: PWM 2,  IN2 3,  IN1 4         M4: PWM 7,  IN2 6,  IN1 5
HAT "FORWARD" = IN1 high, IN2 low; "BACKWARD" = IN1 low, IN2 high; release = both low.
"""
import fcntl
import os
import time

# PCA9685 registers (datasheet rev. 4).
MODE1 = 0x00
MODE2 = 0x01
LED0_ON_L = 0x06
ALL_LED_ON_L = 0xFA
PRESCALE = 0xFE
MODE1_RESTART = 0x80
MODE1_SLEEP = 0x10
MODE1_ALLCALL = 0x01
MODE2_OUTDRV = 0x04
PCA9685_OSC_HZ = 25e6
PWM_FULL = 4096          # the "full on"/"full off" bit of the 12-bit counter registers

HAT_CHANNELS = {1: (8, 9, 10), 2: (13, 12, 11), 3: (2, 3, 4), 4: (7, 6, 5)}  # pwm, in2, in1

I2C_SLAVE = 0x0703       # linux/i2c-dev.h


class RawI2CBus(object):
    """Minimal SMBus byte access through /dev/i2c-N (no smbus module needed)."""

    def __init__(self, bus_number):
        self.path = "/dev/i2c-%d" % bus_number
        self._fd = os.open(self.path, os.O_RDWR)
        self._addr = None

    def _select(self, addr):
        if addr != self._addr:
            fcntl.ioctl(self._fd, I2C_SLAVE, addr)
            self._addr = addr

    def write_byte_data(self, addr, register, value):
        self._select(addr)
        os.write(self._fd, bytes([register & 0xFF, value & 0xFF]))

    def read_byte_data(self, addr, register):
        self._select(addr)
        os.write(self._fd, bytes([register & 0xFF]))
        return os.read(self._fd, 1)[0]

    def close(self):
        if self._fd is not None:
            os.close(self._fd)
            self._fd = None


def open_i2c_bus(bus_number):
    """smbus2 if installed, else smbus (python3-smbus), else raw /dev/i2c-N.

    Raises OSError naming the device when the bus does not exist (e.g. not a Jetson): the smbus
    modules' own errors do not say which file they tried."""
    for module_name in ("smbus2", "smbus"):
        try:
            module = __import__(module_name)
        except ImportError:
            continue
        try:
            return module.SMBus(bus_number)
        except OSError as exc:
            raise OSError(exc.errno, "%s: %s" % ("/dev/i2c-%d" % bus_number,
                                                 exc.strerror or exc)) from exc
    return RawI2CBus(bus_number)


class PCA9685(object):
    """The PWM chip: 16 outputs, 12-bit duty."""

    def __init__(self, bus, address=0x60, frequency_hz=1600.0, sleep=time.sleep):
        self.bus, self.address, self._sleep = bus, address, sleep
        self.set_all(0, 0)
        self._write(MODE2, MODE2_OUTDRV)
        self._write(MODE1, MODE1_ALLCALL)
        self._sleep(0.005)  # oscillator start-up
        mode1 = self._read(MODE1) & ~MODE1_SLEEP
        self._write(MODE1, mode1)
        self._sleep(0.005)
        self.set_frequency(frequency_hz)

    def _write(self, register, value):
        self.bus.write_byte_data(self.address, register, value & 0xFF)

    def _read(self, register):
        return self.bus.read_byte_data(self.address, register)

    def set_frequency(self, frequency_hz):
        # The prescaler can only change while the oscillator sleeps.
        prescale = int(round(PCA9685_OSC_HZ / (4096.0 * frequency_hz))) - 1
        old = self._read(MODE1)
        self._write(MODE1, (old & 0x7F) | MODE1_SLEEP)
        self._write(PRESCALE, prescale)
        self._write(MODE1, old)
        self._sleep(0.005)
        self._write(MODE1, old | MODE1_RESTART)

    def set_pwm(self, channel, on, off):
        base = LED0_ON_L + 4 * channel
        self._write(base, on & 0xFF)
        self._write(base + 1, on >> 8)
        self._write(base + 2, off & 0xFF)
        self._write(base + 3, off >> 8)

    def set_all(self, on, off):
        self._write(ALL_LED_ON_L, on & 0xFF)
        self._write(ALL_LED_ON_L + 1, on >> 8)
        self._write(ALL_LED_ON_L + 2, off & 0xFF)
        self._write(ALL_LED_ON_L + 3, off >> 8)

    def set_pin(self, channel, high):
        """Output fully on (high) or fully off: the bridge's direction inputs."""
        if high:
            self.set_pwm(channel, PWM_FULL, 0)
        else:
            self.set_pwm(channel, 0, PWM_FULL)


class MotorHat(object):
    """Two JetBot motors on a MotorHAT: set_motors(left, right) with values in [-1, 1]."""

    def __init__(self, bus_number=1, address=0x60, left_channel=1, right_channel=2,
                 left_reversed=False, right_reversed=False, bus=None, sleep=time.sleep):
        self.bus = bus if bus is not None else open_i2c_bus(bus_number)
        self.pwm = PCA9685(self.bus, address, sleep=sleep)
        self._sides = [(HAT_CHANNELS[left_channel], left_reversed),
                       (HAT_CHANNELS[right_channel], right_reversed)]

    def _drive(self, pins, reversed_, value):
        pwm_pin, in2, in1 = pins
        value = max(-1.0, min(1.0, value))
        if reversed_:
            value = -value
        duty = int(round(abs(value) * (PWM_FULL - 1)))
        if duty == 0:
            # Release: both bridge inputs low, the motor coasts.
            self.pwm.set_pin(in1, False)
            self.pwm.set_pin(in2, False)
        elif value > 0:
            # Robot forward = HAT BACKWARD on the JetBot wiring (see module docstring).
            self.pwm.set_pin(in1, False)
            self.pwm.set_pin(in2, True)
        else:
            self.pwm.set_pin(in2, False)
            self.pwm.set_pin(in1, True)
        self.pwm.set_pwm(pwm_pin, 0, duty)

    def set_motors(self, left, right):
        for (pins, reversed_), value in zip(self._sides, (left, right)):
            self._drive(pins, reversed_, value)

    def stop(self):
        self.set_motors(0.0, 0.0)

    def close(self):
        close = getattr(self.bus, "close", None)
        if close:
            close()
