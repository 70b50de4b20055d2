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


def one_sided_flips(det, n=3, cx=300.0, w=280.0, h=360.0, grow_right=190.0):
    """A person close up whose box the detector flips, frame by frame, between the person and the
    person with what stands on their right (left edge still, the centre shifting less than
    max_shift_fraction x the width): n bursts of flips, each followed by the person alone for
    0.6 s. Returns the frame indices where a gesture fired."""
    wide = (cx + grow_right / 2.0, w + grow_right)
    frames = [(cx, w)] * 12
    for _ in range(n):
        frames += [wide, wide, (cx, w), wide, (cx, w), wide, wide] + [(cx, w)] * 7
    return [i for i, (c, width) in enumerate(frames) if det.update(i / FPS, width, h, c)]


def test_a_box_that_grows_on_one_side_only_is_not_a_gesture():
    # Seen in the simulator while following: close up, the person's box flipped between
    # ~280 px (the person) and ~480 px wide with its left edge in place; without the edge check
    # that counted as three oscillations and deactivated the robot.
    assert one_sided_flips(GestureDetector()) == []
    assert one_sided_flips(GestureDetector(min_edge_balance=-1e9)) != []  # the check is what stops it


def test_the_gesture_counts_while_the_person_drifts_slowly_in_the_picture():
    # Arms out and in around a centre drifting 2 px a frame (a slow walk, a small turn).
    det = GestureDetector()
    frames = [(70.0, 0.0)] * 12
    for _ in range(3):
        frames += [(120.0, 0.0)] * 8 + [(70.0, 0.0)] * 8
    fired = [i for i, (w, _) in enumerate(frames) if det.update(i / FPS, w, 200.0, 300.0 + 2.0 * i)]
    assert fired == [52]


def test_recorded_activation_gestures_still_count():
    # The person's boxes (centre x, width, height in px; seconds) of a simulator run's activation
    # gesture: the box widens mostly to the left, in some frames nearly on one side only.
    recorded = [(0.00, 245, 211, 297), (0.15, 244, 215, 297), (0.18, 240, 225, 297), (0.29, 232, 285, 295),
                (0.36, 215, 302, 295), (0.44, 208, 327, 293), (0.49, 205, 347, 293), (0.57, 203, 351, 293),
                (0.63, 204, 346, 294), (0.70, 208, 326, 293), (0.76, 221, 298, 294), (0.97, 240, 221, 298),
                (1.03, 243, 213, 298), (1.09, 244, 215, 297), (1.47, 240, 225, 297), (1.48, 232, 285, 295),
                (1.50, 215, 302, 295), (1.55, 205, 347, 293), (1.70, 203, 351, 293), (1.71, 204, 346, 294),
                (1.82, 208, 326, 293), (1.99, 240, 221, 298), (2.05, 243, 213, 298), (2.15, 244, 215, 297),
                (2.21, 240, 225, 297), (2.56, 205, 347, 293), (2.60, 203, 351, 293), (2.65, 204, 346, 294),
                (2.69, 208, 326, 293), (2.80, 221, 298, 294), (2.96, 240, 221, 298), (3.06, 243, 213, 298)]
    det = GestureDetector()
    fired = [t for t, c, w, h in recorded if det.update(t, w, h, c)]
    assert fired == [2.96]


def test_recorded_close_up_flips_do_not_count():
    # The target's boxes (centre x, width, height in px) of 0.8 s of a simulator run, the robot
    # 0.6 m behind the person: the width flips between the person and the person with what is
    # beside them. Fed three times in a row (2.4 s, inside the 6 s window).
    recorded = [(281, 421, 346), (296, 443, 348), (284, 435, 350), (308, 493, 352), (266, 392, 355),
                (192, 277, 356), (295, 486, 361), (288, 460, 359), (260, 356, 362), (345, 500, 360),
                (349, 492, 363), (223, 275, 356)]
    for balance, expect_fire in ((0.3, False), (-1e9, True)):
        # max_shift_fraction out of the way: the edge rule alone
        det = GestureDetector(min_edge_balance=balance, max_shift_fraction=10.0)
        fired = [i for i, (c, w, h) in enumerate(recorded * 3) if det.update(i * 0.07, w, h, c)]
        assert bool(fired) == expect_fire, (balance, fired)
