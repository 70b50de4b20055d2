#!/usr/bin/env python3
"""A fake Yahboom ROS expansion board on a pseudo-terminal, for tests and dry runs.

    fake_rosmaster_board.py --link /tmp/ttyFAKE --record /tmp/frames.jsonl --voltage 11.7

It opens a pty, points the symlink --link at its slave side (use that path as the controller's
~port), and then behaves like the board (docs/rosmaster_protocol.md):
  * decodes every host frame (FF FC ...) and appends one JSON line per frame to --record:
    {"t": monotonic s, "hex": "fffc0a12...", "func": 18, "motion": [car, vx, vy, vz]}
    (time.monotonic() is system-wide on Linux, so a test process can compare its own times);
  * auto-reports every --period s (10 ms) round-robin: 0x0A speeds + battery voltage (the speeds
    echo the last MOTION command, as a board with perfect wheels would measure them), 0x0B IMU,
    0x0C attitude, 0x0D encoders;
  * --noise: garbage bytes (including false headers and corrupt frames) between the reports,
    and every write split into random pieces, as a long USB cable would deliver them.
Signals: SIGUSR1 = unplug (the pty is closed and the link removed, like pulling the USB cable),
SIGUSR2 = plug back in (a new pty, the link re-pointed), SIGINT/SIGTERM = exit (link removed).
Events go to the record too: {"event": "start" | "unplug" | "replug" | "exit", "t": ...}.
"""
import argparse
import json
import os
import pty
import random
import select
import signal
import struct
import sys
import time
import tty

from jetbot_control_node import rosmaster_protocol as rp


class FakeBoard(object):
    def __init__(self, link, record, voltage_v=11.7, period_s=0.01, noise=False, seed=1):
        self.link = link
        self.record_path = record
        self.voltage_v = voltage_v
        self.period_s = period_s
        self.noise = noise
        self.rng = random.Random(seed)
        self.master = self.slave = None
        self.decoder = rp.FrameDecoder(rp.HOST_TO_BOARD)
        self.velocity = (0.0, 0.0, 0.0)
        self.report_index = 0
        self.outbox = bytearray()
        self.flags = set()
        self.record_file = open(record, "a") if record else None

    def log(self, **entry):
        entry.setdefault("t", time.monotonic())
        if self.record_file:
            self.record_file.write(json.dumps(entry) + "\n")
            self.record_file.flush()

    # -- the "USB cable" -------------------------------------------------------------------
    def plug(self):
        self.master, self.slave = pty.openpty()
        tty.setraw(self.slave)          # no echo, no newline translation: a binary line
        os.set_blocking(self.master, False)
        tmp = self.link + ".tmp"
        if os.path.lexists(tmp):
            os.unlink(tmp)
        os.symlink(os.ttyname(self.slave), tmp)
        os.replace(tmp, self.link)      # atomic: the path never points at a dead pty
        self.decoder = rp.FrameDecoder(rp.HOST_TO_BOARD)
        self.outbox = bytearray()

    def unplug(self):
        if os.path.lexists(self.link):
            os.unlink(self.link)
        for fd in (self.master, self.slave):
            if fd is not None:
                os.close(fd)
        self.master = self.slave = None

    # -- protocol -------------------------------------------------------------------------------
    def handle(self, frame):
        entry = {"hex": frame.to_bytes().hex(), "func": frame.func}
        if frame.func == rp.FUNC_MOTION and len(frame.payload) == 7:
            car, vx, vy, vz = struct.unpack("<B3h", frame.payload)
            self.velocity = (vx / 1000.0, vy / 1000.0, vz / 1000.0)
            entry["motion"] = [car, vx / 1000.0, vy / 1000.0, vz / 1000.0]
        self.log(**entry)

    def next_report(self):
        kind = self.report_index % 4
        self.report_index += 1
        if kind == 0:
            return rp.encode_speed_report(self.velocity[0], self.velocity[1], self.velocity[2],
                                          self.voltage_v)
        if kind == 1:   # IMU raw: gyro, accel (1 g on z), magnetometer, int16 each
            payload = struct.pack("<9h", 0, 0, 0, 0, 0, 16384, 0, 0, 0)
            return rp.encode_frame(0x0B, payload, rp.BOARD_TO_HOST)
        if kind == 2:   # attitude: roll, pitch, yaw (int16 / 10000 rad)
            return rp.encode_frame(0x0C, struct.pack("<3h", 0, 0, 0), rp.BOARD_TO_HOST)
        return rp.encode_frame(0x0D, struct.pack("<4i", 0, 0, 0, 0), rp.BOARD_TO_HOST)

    def garbage(self):
        choice = self.rng.randrange(3)
        if choice == 0:
            return bytes(self.rng.randrange(256) for _ in range(self.rng.randrange(1, 8)))
        if choice == 1:   # a false header with a plausible length
            return bytes([0xFF, 0xFB, self.rng.randrange(3, 12)])
        good = bytearray(rp.encode_speed_report(9.9, 9.9, 9.9, 25.0))
        good[-1] ^= 0x5A   # a corrupt speed report the host must not believe
        return bytes(good)

    def pump_out(self):
        if self.master is None or not self.outbox:
            return
        size = len(self.outbox)
        if self.noise:
            size = self.rng.randrange(1, size + 1)   # split frames across writes
        try:
            written = os.write(self.master, bytes(self.outbox[:size]))
        except BlockingIOError:
            written = 0
        except OSError:
            # EIO while nobody holds the slave open is normal; drop what cannot be sent.
            written = len(self.outbox)
        del self.outbox[:written]
        if len(self.outbox) > 4096:
            del self.outbox[:-1024]   # nobody reading: do not grow without bound

    def run(self):
        self.plug()
        self.log(event="start", slave=os.ttyname(self.slave), pid=os.getpid())
        next_report_s = time.monotonic()
        while "exit" not in self.flags:
            if "unplug" in self.flags:
                self.flags.discard("unplug")
                if self.master is not None:
                    self.unplug()
                    self.log(event="unplug")
            if "replug" in self.flags:
                self.flags.discard("replug")
                if self.master is None:
                    self.plug()
                    self.log(event="replug", slave=os.ttyname(self.slave))
            now = time.monotonic()
            timeout = max(0.0, next_report_s - now)
            if self.master is None:
                time.sleep(min(timeout, self.period_s) or self.period_s)
            else:
                ready, _, _ = select.select([self.master], [], [], timeout)
                if ready:
                    try:
                        data = os.read(self.master, 4096)
                    except (BlockingIOError, OSError):
                        data = b""
                    for frame in self.decoder.feed(data):
                        self.handle(frame)
            now = time.monotonic()
            if now >= next_report_s:
                next_report_s += self.period_s
                if next_report_s < now:
                    next_report_s = now + self.period_s   # fell behind (CPU busy): skip
                if self.noise and self.rng.random() < 0.3:
                    self.outbox.extend(self.garbage())
                self.outbox.extend(self.next_report())
            self.pump_out()
        if self.master is not None:
            self.unplug()
        self.log(event="exit")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--link", required=True, help="symlink to create, pointing at the pty slave")
    ap.add_argument("--record", help="JSON-lines file of received frames and events")
    ap.add_argument("--voltage", type=float, default=11.7, help="reported battery voltage, V")
    ap.add_argument("--period", type=float, default=0.01, help="auto-report period, s")
    ap.add_argument("--noise", action="store_true", help="garbage and split writes on the line")
    args, _ros_args = ap.parse_known_args(argv)   # roslaunch appends __name:= etc.
    board = FakeBoard(args.link, args.record, args.voltage, args.period, args.noise)
    signal.signal(signal.SIGUSR1, lambda *a: board.flags.add("unplug"))
    signal.signal(signal.SIGUSR2, lambda *a: board.flags.add("replug"))
    signal.signal(signal.SIGTERM, lambda *a: board.flags.add("exit"))
    signal.signal(signal.SIGINT, lambda *a: board.flags.add("exit"))
    board.run()
    return 0


if __name__ == "__main__":
    sys.exit(main())
