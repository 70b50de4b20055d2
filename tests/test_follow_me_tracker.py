"""Centroid tracker (src/workshop/docs/follow_me.md): stable ids, 30-frame disappearance
tolerance, no id swaps."""
import math

from workshop.follow_me.tracker import Box, CentroidTracker, merge_duplicates, overlap_of_smaller


def person(cx, cy=240, w=80, h=200):
    return Box(cx, cy, w, h, 0.9, 1)


def test_two_people_crossing_keep_their_ids_for_100_frames():
    tracker = CentroidTracker()
    ids_seen = set()
    for i in range(100):
        if i == 50:
            tracker.update([person(300), person(300, 260)])  # side by side, same x
            continue
        tracks = tracker.update([person(100 + 4 * i), person(500 - 4 * i, 260)])
        by_x = sorted(tracks.values(), key=lambda t: t.box.cx_px)
        ids_seen.add((by_x[0].track_id, by_x[1].track_id) if i < 50 else (by_x[1].track_id, by_x[0].track_id))
    # The walker from the left keeps id 0 after the two cross at frame 50.
    assert ids_seen == {(0, 1)}
    assert len(tracker.tracks) == 2


def test_a_person_missing_for_30_frames_keeps_the_id_and_31_drops_it():
    tracker = CentroidTracker(max_disappeared_frames=30)
    tracker.update([person(300)])
    for _ in range(30):
        tracks = tracker.update([])
    assert list(tracks) == [0] and tracks[0].disappeared_frames == 30 and not tracks[0].matched
    tracks = tracker.update([person(305)])
    assert list(tracks) == [0] and tracks[0].matched  # came back in time: same id
    for _ in range(31):
        tracker.update([])
    assert tracker.tracks == {} and tracker.dropped_ids == [0]
    assert list(tracker.update([person(300)])) == [1]  # a new person afterwards gets a new id


def test_a_box_far_from_every_track_starts_a_new_track():
    tracker = CentroidTracker(max_match_distance_px=120)
    tracker.update([person(100)])
    tracks = tracker.update([person(400)])  # 300 px jump: not the same person
    assert sorted(tracks) == [0, 1]
    assert not tracks[0].matched and tracks[1].matched


def test_invalid_boxes_are_ignored():
    tracker = CentroidTracker()
    tracks = tracker.update([Box(float("nan"), 10, 10, 10), Box(100, 100, 0, 50),
                             Box(100, 100, 50, float("inf")), person(320)])
    assert len(tracks) == 1 and tracks[0].box.cx_px == 320


def test_closest_pairs_are_matched_first():
    tracker = CentroidTracker()
    tracker.update([person(200), person(300)])
    # Both moved 30 px right: a greedy-by-order match would give 0 the box at 230 too, but
    # box 330 is 70 from track 0 and 30 from track 1.
    tracks = tracker.update([person(330), person(230)])
    assert math.isclose(tracks[0].box.cx_px, 230) and math.isclose(tracks[1].box.cx_px, 330)


def test_a_person_reported_twice_is_merged_into_the_better_box():
    whole = Box(300, 240, 200, 400, 0.8)
    part = Box(280, 300, 120, 250, 0.6)   # inside the whole figure
    other = Box(520, 240, 100, 300, 0.7)  # beside it
    assert overlap_of_smaller(whole, part) == 1.0 and overlap_of_smaller(whole, other) == 0.0
    assert merge_duplicates([part, other, whole]) == [whole, other]
    # two people half overlapping are both kept
    a, b = Box(300, 240, 100, 300, 0.9), Box(360, 240, 100, 300, 0.8)
    assert merge_duplicates([a, b]) == [a, b]
