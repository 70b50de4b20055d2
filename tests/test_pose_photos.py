"""posenet's default model (MoveNet MultiPose, ONNX) on real photographs.

The face positions were labelled by hand once, on zoomed crops of the photos (pupil centres and
the tip of the nose), in the photos' own pixels. "left" is the subject's left: on a frontal
face left_eye has the larger image x.
"""
import os

import cv2
import matplotlib
import numpy as np
import pytest
import skimage.data

from posenet.estimator import MODELS_DIR, PoseEstimator

MODEL = os.path.join(MODELS_DIR, "movenet_multipose.onnx")
TOLERANCE_PX = 10.0

# (x, y) pixels in the original photo, labelled by hand.
ASTRONAUT_FACE = {"nose": (223, 125), "left_eye": (247, 103), "right_eye": (203, 102)}
GRACE_HOPPER_FACE = {"nose": (263, 238), "left_eye": (305, 186), "right_eye": (223, 191)}


def astronaut_bgr():
    return np.ascontiguousarray(skimage.data.astronaut()[:, :, ::-1])      # 512x512


def grace_hopper_bgr():
    path = os.path.join(matplotlib.get_data_path(), "sample_data", "grace_hopper.jpg")
    img = cv2.imread(path)                                                 # 512 wide, 600 high
    assert img is not None, path
    return img


@pytest.fixture(scope="module")
def estimator():
    assert os.path.isfile(MODEL), "the shipped pose model is missing: %s" % MODEL
    return PoseEstimator.from_params(threshold=0.3, threads=2)


def face_of_main_person(estimator, bgr):
    people = estimator.estimate(bgr)
    assert people, "nobody found"
    main = people[0]
    found = {name: main.keypoint(name, estimator.threshold) for name in ASTRONAUT_FACE}
    missing = [n for n, v in found.items() if v is None]
    assert not missing, "face keypoints below threshold: %s (scores %s)" % (missing, main.scores[:3])
    return found


def assert_close(found, expected, tolerance_px=TOLERANCE_PX):
    for name, (ex, ey) in expected.items():
        fx, fy = found[name]
        err = float(np.hypot(fx - ex, fy - ey))
        assert err <= tolerance_px, "%s at (%.1f, %.1f), labelled (%d, %d): %.1f px off" % (
            name, fx, fy, ex, ey, err)


@pytest.mark.parametrize("photo, labels", [(astronaut_bgr, ASTRONAUT_FACE),
                                           (grace_hopper_bgr, GRACE_HOPPER_FACE)],
                         ids=["astronaut", "grace_hopper"])
def test_nose_and_eyes_within_10_px_of_the_hand_labels(estimator, photo, labels):
    found = face_of_main_person(estimator, photo())
    assert_close(found, labels)
    # The subject's left eye is on the image's right on these frontal portraits.
    assert found["left_eye"][0] > found["nose"][0] > found["right_eye"][0]


def test_a_mirrored_photo_still_reports_the_subjects_left_eye_at_the_larger_x(estimator):
    # Mirroring swaps which physical eye is where; the mirrored person is still frontal, so the
    # eye the model calls left_eye must be the one now on the image's right.
    img = astronaut_bgr()[:, ::-1]
    w = img.shape[1]
    mirrored = {"nose": (w - 1 - ASTRONAUT_FACE["nose"][0], ASTRONAUT_FACE["nose"][1]),
                "left_eye": (w - 1 - ASTRONAUT_FACE["right_eye"][0], ASTRONAUT_FACE["right_eye"][1]),
                "right_eye": (w - 1 - ASTRONAUT_FACE["left_eye"][0], ASTRONAUT_FACE["left_eye"][1])}
    found = face_of_main_person(estimator, np.ascontiguousarray(img))
    assert_close(found, mirrored)


@pytest.mark.parametrize("offset_xy", [(100, 20), (20, 40), (170, 0)])
def test_keypoints_are_in_the_pixels_of_a_640x480_camera_frame(estimator, offset_xy):
    # The photo scaled to 0.9 and pasted into a grey 640x480 frame: the network sees a
    # letterboxed 256x192 copy, the keypoints must come back in frame pixels.
    scale = 0.9
    small = cv2.resize(astronaut_bgr(), None, fx=scale, fy=scale, interpolation=cv2.INTER_AREA)
    frame = np.full((480, 640, 3), 128, np.uint8)
    ox, oy = offset_xy
    h = min(small.shape[0], 480 - oy)
    frame[oy:oy + h, ox:ox + small.shape[1]] = small[:h]
    expected = {n: (x * scale + ox, y * scale + oy) for n, (x, y) in ASTRONAUT_FACE.items()}
    found = face_of_main_person(estimator, frame)
    assert estimator.last_net_size_wh == (256, 192)
    assert_close(found, expected)


@pytest.mark.parametrize("name", ["coffee", "brick", "grass"])
def test_photos_without_people_give_nobody(estimator, name):
    img = getattr(skimage.data, name)()
    img = cv2.cvtColor(img, cv2.COLOR_GRAY2BGR) if img.ndim == 2 else np.ascontiguousarray(img[:, :, ::-1])
    assert estimator.estimate(img) == []


def test_a_black_frame_gives_nobody(estimator):
    assert estimator.estimate(np.zeros((480, 640, 3), np.uint8)) == []


def test_two_people_are_both_reported_with_the_larger_one_as_main_person(estimator):
    from posenet.messages import people_to_msg
    # Grace Hopper (larger, right) and the astronaut (smaller, left) in one 640x480 frame.
    a_scale, g_scale = 0.55, 0.75
    a = cv2.resize(astronaut_bgr(), None, fx=a_scale, fy=a_scale, interpolation=cv2.INTER_AREA)
    g = cv2.resize(grace_hopper_bgr(), None, fx=g_scale, fy=g_scale, interpolation=cv2.INTER_AREA)
    frame = np.full((480, 640, 3), 100, np.uint8)
    a_off = (0, 480 - a.shape[0])
    g_off = (640 - g.shape[1], 480 - g.shape[0])
    frame[a_off[1]:, :a.shape[1]] = a
    frame[g_off[1]:, g_off[0]:] = g
    people = estimator.estimate(frame)
    assert len(people) == 2
    main, other = people
    assert main.box_area_px2 > other.box_area_px2
    for person, labels, scale, (ox, oy) in ((main, GRACE_HOPPER_FACE, g_scale, g_off),
                                            (other, ASTRONAUT_FACE, a_scale, a_off)):
        found = {n: person.keypoint(n, estimator.threshold) for n in labels}
        assert all(v is not None for v in found.values()), found
        assert_close(found, {n: (x * scale + ox, y * scale + oy) for n, (x, y) in labels.items()})
    msg = people_to_msg(people, estimator.threshold)
    assert [p.id for p in msg.people] == [0, 1]
    nose = list(msg.keypoint_names).index("nose")
    assert msg.keypoints[nose].x == pytest.approx(main.keypoint("nose", estimator.threshold)[0])
    assert msg.people[1].bbox.center.x < 320 < msg.people[0].bbox.center.x
