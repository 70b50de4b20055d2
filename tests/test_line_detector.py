"""The HSV line detector of Follow The Line (docs/scenarios.md) on synthetic frames with painted lines."""
import cv2
import numpy as np
import pytest

from workshop.line_detector import (COLOR_RANGES, LineDetector, detector_from_color, draw_overlay,
                                    parse_hsv_ranges, resolve_color)

W, H = 640, 480


def hsv_to_bgr(h, s, v):
    """One OpenCV-HSV colour (H 0..180) as a BGR triple."""
    px = np.array([[[h, s, v]]], dtype=np.uint8)
    return tuple(int(c) for c in cv2.cvtColor(px, cv2.COLOR_HSV2BGR)[0, 0])


# Paint colours well inside each band, and red on both ends of the hue circle.
PAINT = {
    "yellow": hsv_to_bgr(27, 200, 220),
    "black": hsv_to_bgr(0, 0, 20),
    "red_low": hsv_to_bgr(3, 220, 200),
    "red_high": hsv_to_bgr(176, 220, 200),
    "blue": hsv_to_bgr(110, 200, 180),
}
FLOOR_BGR = (150, 160, 165)  # light grey, V ~165, S low: matches no line colour


def floor(seed=0):
    """A light grey floor with mild noise (so the pipeline sees texture, not a flat colour)."""
    rng = np.random.default_rng(seed)
    img = np.empty((H, W, 3), np.uint8)
    img[:] = FLOOR_BGR
    noise = rng.integers(-12, 13, size=(H, W, 1))
    return np.clip(img.astype(np.int16) + noise, 0, 255).astype(np.uint8)


def painted_stripe(colour_bgr, x_bottom, x_top, width_px=40, img=None):
    """A straight stripe from (x_bottom, H) to (x_top, 0), as a camera sees a line ahead."""
    img = floor() if img is None else img
    cv2.line(img, (int(x_bottom), H - 1), (int(x_top), 0), colour_bgr, width_px)
    return img


def color_of(paint_name):
    return "red" if paint_name.startswith("red") else paint_name


@pytest.mark.parametrize("paint", sorted(PAINT))
def test_each_colour_finds_its_line_and_the_centroid_is_on_it(paint):
    img = painted_stripe(PAINT[paint], 450, 450)
    det, warnings = detector_from_color(color_of(paint), roi_top_fraction=0.0)
    d = det.detect(img)
    assert warnings == []
    assert d.found
    assert abs(d.cx_px - 450) < 2.0, d
    assert abs(d.cy_px - H / 2) < 3.0, d
    # a 40 px stripe over the full height: area close to 40 x 480
    assert 0.85 * 40 * H < d.area_px < 1.15 * 40 * H


@pytest.mark.parametrize("paint", sorted(PAINT))
def test_a_line_of_another_colour_is_not_followed(paint):
    img = painted_stripe(PAINT[paint], 200, 200)
    others = [c for c in COLOR_RANGES if c != color_of(paint)]
    for other in others:
        det, _ = detector_from_color(other)
        assert not det.detect(img).found, (paint, other)


def test_red_needs_both_hue_ends_near_0_and_near_180():
    img = painted_stripe(PAINT["red_high"], 100, 100)
    # the workshop's single band H0-10 misses a red whose hue is 176 ...
    single = LineDetector([((0, 120, 70), (10, 255, 255))])
    assert not single.detect(img).found
    # ... the wrap-around band catches it
    d = LineDetector(resolve_color("red")[0]).detect(img)
    assert d.found and abs(d.cx_px - 100) < 2.0


def test_largest_contour_wins_over_a_small_blob():
    img = painted_stripe(PAINT["yellow"], 500, 500, width_px=40)
    cv2.circle(img, (100, 400), 15, PAINT["yellow"], -1)  # a yellow sticky note on the floor
    d = detector_from_color("yellow", roi_top_fraction=0.0)[0].detect(img)
    assert abs(d.cx_px - 500) < 2.0


def test_roi_ignores_the_far_part_of_the_image():
    # the near line (bottom half) is at x=500; something yellow far away (top quarter) at x=100
    img = floor()
    cv2.rectangle(img, (480, 240), (520, H - 1), PAINT["yellow"], -1)
    cv2.rectangle(img, (0, 0), (300, 120), PAINT["yellow"], -1)
    whole = detector_from_color("yellow", roi_top_fraction=0.0)[0].detect(img)
    lower = detector_from_color("yellow", roi_top_fraction=0.5)[0].detect(img)
    assert whole.cx_px < 200        # the big far blob wins over the whole frame
    assert abs(lower.cx_px - 500) < 2.0
    assert lower.cy_px > 240 and lower.roi_top_px == 240
    # contour coordinates are full-image coordinates, not ROI coordinates
    assert lower.contour[:, 0, 1].min() >= 240


def test_no_line_and_noise_give_no_detection():
    det = detector_from_color("yellow")[0]
    assert not det.detect(floor()).found
    # salt-and-pepper specks of line colour are removed by blur + erode
    img = floor()
    rng = np.random.default_rng(3)
    ys, xs = rng.integers(0, H, 300), rng.integers(0, W, 300)
    img[ys, xs] = PAINT["yellow"]
    d = det.detect(img)
    assert not d.found and d.area_px == 0.0


def test_min_area_turns_a_tiny_blob_into_no_line():
    img = floor()
    cv2.circle(img, (300, 400), 8, PAINT["yellow"], -1)
    assert detector_from_color("yellow")[0].detect(img).found
    assert not detector_from_color("yellow", min_area_px=500)[0].detect(img).found


def test_unknown_colour_warns_and_follows_yellow():
    bands, warning = resolve_color("purple")
    assert bands == COLOR_RANGES["yellow"]
    assert "purple" in warning and "yellow" in warning
    assert resolve_color(" Blue ")[1] is None


def test_custom_hsv_ranges_win_over_the_colour_name():
    green = hsv_to_bgr(60, 200, 200)
    img = painted_stripe(green, 320, 320)
    det, warnings = detector_from_color("yellow", [[50, 100, 100, 70, 255, 255]], roi_top_fraction=0.0)
    assert warnings == [] and det.detect(img).found
    # a malformed custom range falls back to the colour, with a warning naming the problem
    det, warnings = detector_from_color("yellow", [[50, 100, 100, 70, 255]])
    assert len(warnings) == 1 and "6 numbers" in warnings[0]
    assert not det.detect(img).found


@pytest.mark.parametrize("bad", [
    [[0, 0, 0, 200, 255, 255]],          # H above 180
    [[30, 0, 0, 20, 255, 255]],          # lower above upper
    [[0, 0, float("nan"), 10, 255, 255]],
    "yellow",
    [[0, 0, 0, "x", 255, 255]],
])
def test_malformed_hsv_ranges_are_rejected_with_a_reason(bad):
    with pytest.raises(ValueError):
        parse_hsv_ranges(bad)


def test_hsv_ranges_accept_a_flat_list_and_several_bands():
    assert parse_hsv_ranges([20, 100, 100, 30, 255, 255]) == [((20, 100, 100), (30, 255, 255))]
    assert len(parse_hsv_ranges([[0, 1, 2, 3, 4, 5], [6, 7, 8, 9, 10, 11]])) == 2
    assert parse_hsv_ranges([]) == []


@pytest.mark.parametrize("shape", [(1, 1, 3), (3, 7, 3), (479, 641, 3), (2, 640, 3)])
def test_odd_sized_frames_do_not_crash(shape):
    img = np.zeros(shape, np.uint8)
    img[:] = PAINT["yellow"]
    d = detector_from_color("yellow")[0].detect(img)
    assert d.width_px == shape[1] and d.height_px == shape[0]
    if d.found:
        assert 0 <= d.cx_px <= shape[1] and 0 <= d.cy_px <= shape[0]


@pytest.mark.parametrize("bad", [np.zeros((0, 0, 3), np.uint8), np.zeros((10, 10), np.uint8),
                                 np.zeros((10, 10, 3), np.float32), None])
def test_not_an_image_raises_a_clear_value_error(bad):
    with pytest.raises(ValueError, match="BGR image"):
        detector_from_color("yellow")[0].detect(bad)


def test_overlay_draws_green_contours_and_a_centroid_dot():
    img = painted_stripe(PAINT["blue"], 320, 320)
    det = detector_from_color("blue", roi_top_fraction=0.5)[0]
    d = det.detect(img)
    out = draw_overlay(img, d)
    assert out.shape == img.shape and not np.array_equal(out, img)
    green = np.all(out == (0, 255, 0), axis=2)
    assert green.sum() > 500
    assert tuple(out[int(d.cy_px), int(d.cx_px)]) == (0, 0, 255)
    assert np.array_equal(img, painted_stripe(PAINT["blue"], 320, 320))  # input untouched


def test_threshold_zero_is_the_workshop_pipeline_where_specks_survive():
    # Documents why mask_threshold defaults to 127: with the original's implicit threshold of 0
    # the blur spreads each speck into a blob that erode x2 / dilate x2 do not remove.
    img = floor()
    rng = np.random.default_rng(3)
    ys, xs = rng.integers(0, H, 300), rng.integers(0, W, 300)
    img[ys, xs] = PAINT["yellow"]
    assert detector_from_color("yellow", mask_threshold=0)[0].detect(img).found
    assert not detector_from_color("yellow", mask_threshold=127)[0].detect(img).found


def test_the_label_says_what_is_really_followed():
    assert detector_from_color("Red")[0].label == "red"
    assert detector_from_color("purple")[0].label == "yellow"
    det, warnings = detector_from_color("purple", [[50, 100, 100, 70, 255, 255]])
    assert det.label.startswith("custom HSV") and warnings == []
