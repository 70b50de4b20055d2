"""Arm gesture (src/workshop/docs/follow_me.md): three widen/close oscillations of a person's box width."""
from workshop.follow_me.gesture import GestureDetector

FPS = 12.0


def feed(detector, widths, height=200.0, t0=0.0):
    """Feeds one width per frame at 12 fps; returns the frame indices where a gesture fired."""
    fired = []
    for i, w in enumerate(widths):
        if detector.update(t0 + i / FPS, w, height):
            fired.append(i)
    return fired


def oscillations(n, narrow=70.0, wide=120.0, narrow_frames=8, wide_frames=8):
    widths = [narrow] * 12
    for _ in range(n):
        widths += [wide] * wide_frames + [narrow] * narrow_frames
    return widths


def test_three_oscillations_fire_once_at_the_end_of_the_third():
    widths = oscillations(3) + [70.0] * 30
    fired = feed(GestureDetector(), widths)
    assert fired == [12 + 2 * 16 + 8]  # first narrow frame after the third wide phase


def test_two_oscillations_are_not_a_gesture():
    assert feed(GestureDetector(), oscillations(2) + [70.0] * 40) == []


def test_jitter_of_ten_percent_is_not_a_gesture():
    widths = [70.0 * (1.0 + 0.1 * ((i * 7) % 5 - 2) / 2.0) for i in range(300)]
    assert feed(GestureDetector(), widths) == []


def test_walking_towards_the_camera_is_not_a_gesture():
    # Width and height both triple over 10 s: the aspect ratio does not change.
    det = GestureDetector()
    fired = [i for i in range(120) if det.update(i / FPS, 60 + 1.5 * i, 160 + 4.0 * i)]
    assert fired == []


def test_oscillations_spread_over_more_than_the_window_do_not_count():
    # One oscillation every 4 s: never three inside the 6 s window.
    widths = [70.0] * 12
    for _ in range(4):
        widths += [120.0] * 8 + [70.0] * 40
    assert feed(GestureDetector(window_s=6.0), widths) == []


def test_arms_held_wide_for_long_do_not_count():
    widths = [70.0] * 12
    for _ in range(3):
        widths += [120.0] * 48 + [70.0] * 24  # 4 s wide each time
    assert feed(GestureDetector(max_wide_s=3.0), widths) == []


def test_bad_sizes_are_ignored():
    det = GestureDetector()
    assert not det.update(0.0, 0.0, 100.0)
    assert not det.update(0.1, 50.0, float("nan"))
    assert feed(det, oscillations(3), t0=1.0) != []


def test_height_changes_break_the_count():
    # Three width oscillations, but the box is being cut (height jumps) in the middle one.
    det = GestureDetector()
    frames = [(70.0, 200.0)] * 12
    for i in range(3):
        h = 130.0 if i == 1 else 200.0
        frames += [(120.0, h)] * 8 + [(70.0, 200.0)] * 8
    fired = [i for i, (w, h) in enumerate(frames) if det.update(i / FPS, w, h, 320.0)]
    assert fired == []


def test_a_symmetric_widening_around_a_steady_centre_counts():
    det = GestureDetector()
    frames = [(70.0, 300.0)] * 12
    for _ in range(3):
        frames += [(120.0, 300.0)] * 8 + [(70.0, 300.0)] * 8
    fired = [i for i, (w, c) in enumerate(frames) if det.update(i / FPS, w, 200.0, c)]
    assert fired == [52]
    det.reset()
    jumpy = [i for i, (w, c) in enumerate(frames) if det.update(i / FPS, w, 200.0, c + (60 if i % 16 < 8 else 0))]
    assert jumpy == []  # the box jumps 60 px sideways each phase: not arms
