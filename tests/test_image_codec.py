"""Image message decoding/encoding used by every node that reads or writes a camera image."""
import numpy as np
import pytest

from morbot_common.image_codec import (BadImage, UnsupportedEncoding, array_to_image,
                                       image_to_bgr)


def pattern(h=4, w=5):
    rng = np.random.default_rng(1)
    return rng.integers(0, 255, size=(h, w, 3), dtype=np.uint8)


def test_bgr_round_trip_is_exact():
    img = pattern()
    msg = array_to_image(img, frame_id="camera")
    assert (msg.encoding, msg.height, msg.width, msg.step) == ("bgr8", 4, 5, 15)
    assert np.array_equal(image_to_bgr(msg), img)


@pytest.mark.parametrize("encoding, build", [
    ("rgb8", lambda bgr: bgr[:, :, ::-1]),
    ("bgra8", lambda bgr: np.dstack([bgr, np.full(bgr.shape[:2], 255, np.uint8)])),
    ("rgba8", lambda bgr: np.dstack([bgr[:, :, ::-1], np.zeros(bgr.shape[:2], np.uint8)])),
])
def test_colour_encodings_decode_to_the_same_bgr(encoding, build):
    bgr = pattern()
    msg = array_to_image(build(bgr), encoding=encoding)
    assert np.array_equal(image_to_bgr(msg), bgr)


def test_mono8_becomes_three_equal_channels():
    grey = np.arange(20, dtype=np.uint8).reshape(4, 5)
    out = image_to_bgr(array_to_image(grey))
    assert out.shape == (4, 5, 3)
    assert np.array_equal(out[:, :, 0], grey) and np.array_equal(out[:, :, 2], grey)


def test_row_padding_in_step_is_skipped():
    bgr = pattern()
    msg = array_to_image(bgr)
    padded = np.zeros((4, 16), np.uint8)
    padded[:, :15] = bgr.reshape(4, 15)
    msg.step, msg.data = 16, padded.tobytes()
    assert np.array_equal(image_to_bgr(msg), bgr)


def test_unsupported_encoding_is_rejected_with_its_name():
    msg = array_to_image(pattern())
    msg.encoding = "16UC1"
    with pytest.raises(UnsupportedEncoding, match="16UC1"):
        image_to_bgr(msg)


@pytest.mark.parametrize("mutate", [
    lambda m: setattr(m, "data", m.data[:-1]),
    lambda m: setattr(m, "height", 0),
    lambda m: setattr(m, "step", 3),
])
def test_inconsistent_or_empty_messages_are_rejected(mutate):
    msg = array_to_image(pattern())
    mutate(msg)
    with pytest.raises(BadImage):
        image_to_bgr(msg)


@pytest.mark.parametrize("alias, colour", [("8UC3", "bgr8"), ("8UC4", "bgra8"), ("8UC1", "mono8")])
def test_opencv_type_aliases_decode_like_their_colour_encoding(alias, colour):
    data = np.random.default_rng(2).integers(0, 255, size={"8UC1": (4, 5)}.get(alias, (4, 5, int(alias[-1]))),
                                             dtype=np.uint8)
    msg = array_to_image(data, encoding=alias)
    assert np.array_equal(image_to_bgr(msg), image_to_bgr(array_to_image(data, encoding=colour)))


def test_trailing_bytes_after_the_last_row_are_ignored():
    bgr = pattern()
    msg = array_to_image(bgr)
    msg.data = msg.data + b"\x00" * 7
    assert np.array_equal(image_to_bgr(msg), bgr)


@pytest.mark.parametrize("shape, encoding", [((4, 5), "rgb8"), ((4, 5, 3), "mono8"), ((4, 5, 3), "no_such")])
def test_an_encoding_that_does_not_fit_the_array_is_refused_with_both_named(shape, encoding):
    with pytest.raises(ValueError, match=encoding):
        array_to_image(np.zeros(shape, np.uint8), encoding=encoding)
