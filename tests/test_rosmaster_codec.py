"""Yahboom ROS expansion board codec (docs/rosmaster_protocol.md): the worked examples byte for byte, corrupt
frames rejected, a noisy and split stream still decoded."""
import math
import random

import pytest

from jetbot_control_node import rosmaster_protocol as rp


def hexbytes(text):
    return bytes.fromhex(text)


@pytest.mark.parametrize("frame, expected", [
    (lambda: rp.encode_motion(rp.CAR_TYPES["X3"], 0.5, 0.0, -1.0), "FF FC 0A 12 01 F4 01 00 00 18 FC 26"),
    (lambda: rp.encode_stop(1), "FF FC 0A 12 01 00 00 00 00 00 00 1D"),
    (lambda: rp.encode_beep(100), "FF FC 05 02 64 00 6B"),
    (lambda: rp.encode_rgb(255, 0, 0), "FF FC 07 05 FF FF 00 00 0A"),
])
def test_worked_examples_of_the_spec_are_reproduced_byte_for_byte(frame, expected):
    assert frame() == hexbytes(expected)


def test_lights_off_is_all_leds_zero():
    assert rp.encode_rgb(0, 0, 0) == hexbytes("FF FC 07 05 FF 00 00 00 0B")


def test_motion_encodes_each_axis_as_int16_thousandths_little_endian():
    frame = rp.encode_motion(2, -0.25, 0.4, 3.2)
    assert frame[:5] == hexbytes("FF FC 0A 12 02")
    assert int.from_bytes(frame[5:7], "little", signed=True) == -250
    assert int.from_bytes(frame[7:9], "little", signed=True) == 400
    assert int.from_bytes(frame[9:11], "little", signed=True) == 3200
    assert frame[11] == (0x0A + 0x12 + sum(frame[4:11])) & 0xFF


def test_values_that_cannot_be_encoded_raise_instead_of_wrapping():
    with pytest.raises(rp.ProtocolError):
        rp.encode_motion(1, float("nan"), 0, 0)
    with pytest.raises(rp.ProtocolError):
        rp.encode_motion(1, 40.0, 0, 0)    # 40000 does not fit int16: never wrap to reverse
    with pytest.raises(rp.ProtocolError):
        rp.encode_rgb(1, 2, 3, led_id=14)


def test_beep_duration_is_clamped_to_int16_and_colours_to_a_byte():
    assert rp.encode_beep(70000)[4:6] == (32767).to_bytes(2, "little")
    assert rp.encode_beep(-5)[4:6] == b"\x00\x00"
    assert rp.encode_rgb(300, -4, 127.6, led_id=3)[4:8] == bytes([3, 255, 0, 128])


def test_speed_report_round_trip_gives_velocities_and_battery_voltage():
    frame = rp.encode_speed_report(0.5, -0.2, 1.25, 12.3)
    assert frame[:4] == hexbytes("FF FB 0A 0A")
    decoded = rp.FrameDecoder().feed(frame)
    assert len(decoded) == 1 and decoded[0].func == rp.REPORT_SPEED
    report = rp.parse_speed_report(decoded[0].payload)
    assert (report.vx_mps, report.vy_mps, report.wz_radps) == (0.5, -0.2, 1.25)
    assert report.voltage_v == pytest.approx(12.3)


def test_a_hand_built_board_frame_is_decoded():
    # 0x0A report: vx=0x0064 (0.1 m/s), vy=0, vz=0xFF38 (-0.2 rad/s), 0x7B = 12.3 V.
    payload = bytes([0x64, 0x00, 0x00, 0x00, 0x38, 0xFF, 0x7B])
    chk = (0x0A + 0x0A + sum(payload)) % 256
    frames = rp.FrameDecoder().feed(bytes([0xFF, 0xFB, 0x0A, 0x0A]) + payload + bytes([chk]))
    report = rp.parse_speed_report(frames[0].payload)
    assert (report.vx_mps, report.wz_radps, report.voltage_v) == (0.1, -0.2, 12.3)


@pytest.mark.parametrize("corrupt, counter", [
    (lambda f: bytes([0xFF, 0xFA]) + f[2:], None),                  # wrong second header byte
    (lambda f: f[:2] + bytes([0x02]) + f[3:], "bad_length"),         # LEN < 3
    (lambda f: f[:2] + bytes([0xF0]) + f[3:], "bad_length"),         # LEN beyond any report
    (lambda f: f[:-1] + bytes([(f[-1] + 1) & 0xFF]), "bad_checksum"),
    (lambda f: f[:6] + bytes([f[6] ^ 0x10]) + f[7:], "bad_checksum"),  # payload bit flip
])
def test_corrupt_frames_are_rejected(corrupt, counter):
    good = rp.encode_speed_report(0.3, 0.0, 0.0, 11.1)
    decoder = rp.FrameDecoder()
    assert decoder.feed(corrupt(good)) == []
    if counter:
        assert getattr(decoder, counter) == 1
    # ... and the decoder is not stuck: the next good frame comes through.
    frames = decoder.feed(good)
    assert [f.to_bytes() for f in frames] == [good]


def test_host_frames_are_not_taken_for_board_frames():
    decoder = rp.FrameDecoder(rp.BOARD_TO_HOST)
    assert decoder.feed(rp.encode_stop(1)) == []
    assert rp.FrameDecoder(rp.HOST_TO_BOARD).feed(rp.encode_stop(1))[0].func == rp.FUNC_MOTION


def test_noisy_stream_split_at_every_byte_boundary_yields_every_good_frame_in_order():
    rng = random.Random(7)
    sent = []
    stream = bytearray()
    for i in range(300):
        if rng.random() < 0.5:
            stream += bytes(rng.randrange(256) for _ in range(rng.randrange(1, 12)))
        if rng.random() < 0.2:
            stream += bytes([0xFF, 0xFB, rng.randrange(3, 30)])          # false header
        if rng.random() < 0.2:
            bad = bytearray(rp.encode_speed_report(9.0, 9.0, 9.0, 25.0))
            bad[-1] ^= 0xFF
            stream += bad                                                # corrupt frame
        frame = rp.encode_speed_report(i / 1000.0, -i / 2000.0, 0.001 * (i % 50), 10 + i % 30 / 10.0)
        sent.append(frame)
        stream += frame
    decoder = rp.FrameDecoder()
    got = []
    pos = 0
    while pos < len(stream):   # random chunk sizes, including 1-byte reads
        size = rng.choice([1, 1, 2, 3, 7, 13, 64])
        got += decoder.feed(bytes(stream[pos:pos + size]))
        pos += size
    got_bytes = [f.to_bytes() for f in got]
    # A false header makes the decoder wait for its LEN bytes; the checksum then fails and it
    # resyncs one byte later, so the real frame inside those bytes is found again. (Only random
    # bytes that happen to pass the checksum, 1 in 256, could hide a frame; not with this seed.)
    assert got_bytes == sent
    assert decoder.bad_checksum > 0 and decoder.dropped_bytes > 0
    reports = [rp.parse_speed_report(f.payload) for f in got]
    assert all(math.isfinite(r.vx_mps) and r.voltage_v < 25.0 for r in reports)


def test_truncated_speed_report_payload_is_an_error_not_garbage():
    with pytest.raises(ValueError):
        rp.parse_speed_report(b"\x00\x01\x02")
