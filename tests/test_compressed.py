"""JPEG/PNG CompressedImage encoding and decoding (morbot_common.compressed), ROS-free."""
from types import SimpleNamespace

import cv2
import numpy as np
import pytest

from morbot_common.compressed import (CorruptCompressedImage, EmptyCompressedImage,
                                      UnknownCompressedFormat, decode_compressed, encode_jpeg,
                                      parse_format, transport_topic)
from morbot_common.testing import quadrant_pattern


def msg(data, fmt="bgr8; jpeg compressed bgr8"):
    return SimpleNamespace(format=fmt, data=data)


def test_jpeg_round_trip_keeps_colours_and_orientation():
    img = quadrant_pattern(160, 120)
    data, fmt = encode_jpeg(img, quality=90)
    assert fmt == "bgr8; jpeg compressed bgr8"
    assert data[:2] == b"\xff\xd8"                      # a JPEG stream
    out = decode_compressed(msg(data, fmt))
    assert out.shape == (120, 160, 3) and out.dtype == np.uint8
    # each quadrant's centre keeps its colour (B, G, R order), within JPEG's error
    for (y, x), bgr in (((30, 40), (0, 0, 255)), ((30, 120), (0, 255, 0)),
                        ((90, 40), (255, 0, 0)), ((90, 120), (255, 255, 255))):
        assert np.abs(out[y, x].astype(int) - bgr).max() <= 12, (y, x, out[y, x])


def test_jpeg_is_at_least_ten_times_smaller_than_raw_for_a_camera_like_frame():
    rng = np.random.default_rng(3)
    # smooth gradients plus mild noise, like a real picture (pure noise would not compress)
    yy, xx = np.mgrid[0:480, 0:640]
    img = np.dstack([(xx / 640 * 255), (yy / 480 * 255), ((xx + yy) / 1120 * 255)]).astype(np.uint8)
    img = cv2.add(img, rng.integers(0, 6, img.shape, dtype=np.uint8))
    data, _ = encode_jpeg(img, quality=80)
    assert len(data) * 10 <= img.nbytes, len(data)


@pytest.mark.parametrize("fmt", ["rgb8; jpeg compressed bgr8", "jpeg", "JPEG", ""])
def test_other_image_transport_colour_formats_decode_to_bgr(fmt):
    img = quadrant_pattern(64, 48)
    data, _ = encode_jpeg(img, quality=95)
    out = decode_compressed(msg(data, fmt))
    assert np.abs(out[12, 16].astype(int) - (0, 0, 255)).max() <= 20   # red stays red


def test_mono_jpeg_decodes_to_three_equal_channels():
    grey = np.tile(np.arange(64, dtype=np.uint8) * 4, (48, 1))
    data, fmt = encode_jpeg(grey)
    assert fmt == "mono8; jpeg compressed mono8"
    out = decode_compressed(msg(data, fmt))
    assert out.shape == (48, 64, 3)
    assert np.array_equal(out[:, :, 0], out[:, :, 2])
    assert abs(int(out[10, 40, 0]) - 160) <= 8


@pytest.mark.parametrize("fmt", ["png", "bgr8; png compressed bgr8"])
def test_png_is_lossless(fmt):
    img = quadrant_pattern(40, 30)
    ok, png = cv2.imencode(".png", img)
    assert ok
    assert np.array_equal(decode_compressed(msg(png.tobytes(), fmt)), img)


def test_empty_data_is_an_empty_compressed_image_error():
    with pytest.raises(EmptyCompressedImage, match="empty CompressedImage"):
        decode_compressed(msg(b""))


@pytest.mark.parametrize("fmt", ["bgr8; tiff compressed bgr8", "h264", "16UC1; compressedDepth",
                                 "bgr8; jpeg"])
def test_unknown_format_names_the_format_and_the_expected_ones(fmt):
    with pytest.raises(UnknownCompressedFormat) as err:
        decode_compressed(msg(b"\xff\xd8\xff", fmt))
    assert repr(fmt) in str(err.value) and "bgr8; jpeg compressed bgr8" in str(err.value)


@pytest.mark.parametrize("data", [b"\xff\xd8\xff\xe0garbage" * 10, b"not a picture at all",
                                  "truncated"])
def test_corrupt_or_truncated_jpeg_is_a_corrupt_error(data):
    if data == "truncated":
        good, _ = encode_jpeg(quadrant_pattern(64, 48))
        data = good[:40]
    with pytest.raises(CorruptCompressedImage, match="does not decode as JPEG"):
        decode_compressed(msg(data))


def test_parse_format_and_transport_topics():
    assert parse_format("bgr8; jpeg compressed bgr8") == ("bgr8", "jpeg")
    assert parse_format("mono8; jpeg compressed mono8") == ("mono8", "jpeg")
    assert parse_format("png") == ("", "png")
    assert transport_topic("camera/image_raw", "raw") == "camera/image_raw"
    assert transport_topic("/r1/camera/image_raw", "compressed") == "/r1/camera/image_raw/compressed"
    with pytest.raises(ValueError, match="unknown image_transport 'theora'"):
        transport_topic("camera/image_raw", "theora")


def test_encoding_refuses_what_jpeg_cannot_hold():
    with pytest.raises(ValueError):
        encode_jpeg(np.zeros((4, 4, 3), np.float32))
    with pytest.raises(ValueError):
        encode_jpeg(np.zeros((0, 4, 3), np.uint8))
    with pytest.raises(ValueError):
        encode_jpeg(np.zeros((4, 4, 4), np.uint8))
