"""detectnet's ROS-free detector on real photographs, and its decoding, NMS and id mapping."""
import os

import cv2
import numpy as np
import pytest

from detectnet import nanodet
from detectnet.boxes import Detection, batched_nms, iou, nms
from detectnet.detector import Detector, resolve_model_name
from detectnet.labels import COCO80_TO_SSD_ID, PERSON_ID, ClassLabels
from detectnet.overlay import draw_detections, parse_overlay_flags
from morbot_common.inference import ModelLoadError

# Person boxes labelled by hand once, on a grid drawn over each photo (x1, y1, x2, y2 in pixels):
# the body and head of the person, not the things they hold.
HAND_LABELLED_PERSON = {
    "astronaut": (18, 15, 368, 512),   # skimage astronaut (512x512): hair top to the image bottom
    "camera": (0, 62, 330, 512),       # skimage cameraman (512x512 grey): coat to the hand on the camera
    "grace_hopper": (15, 22, 512, 600),  # matplotlib grace_hopper.jpg (512x600): cap to the image bottom
}


def load_photo(name):
    """The photo as BGR uint8, as a camera node would send it (the grey one as 3 equal channels)."""
    import skimage.data
    if name == "astronaut":
        return np.ascontiguousarray(skimage.data.astronaut()[:, :, ::-1])
    if name == "camera":
        return cv2.cvtColor(skimage.data.camera(), cv2.COLOR_GRAY2BGR)
    if name == "coffee":
        return np.ascontiguousarray(skimage.data.coffee()[:, :, ::-1])
    if name == "grace_hopper":
        import matplotlib
        img = cv2.imread(os.path.join(matplotlib.get_data_path(), "sample_data", "grace_hopper.jpg"))
        assert img is not None
        return img
    raise KeyError(name)


@pytest.fixture(scope="module")
def detector():
    return Detector.create("nanodet", threads=2)


def persons(detections):
    return [d for d in detections if d.class_id == PERSON_ID]


@pytest.mark.parametrize("photo", sorted(HAND_LABELLED_PERSON))
def test_the_person_in_each_photo_is_found_with_the_hand_labelled_box(detector, photo):
    img = load_photo(photo)
    found = persons(detector.detect(img, threshold=0.5))
    assert found, "no person at threshold 0.5 in %s" % photo
    best = found[0]
    overlap = iou((best.x1, best.y1, best.x2, best.y2), HAND_LABELLED_PERSON[photo])
    print("%s: person %.2f, IoU %.2f with the hand label" % (photo, best.score, overlap))
    assert overlap >= 0.5
    assert 0.5 <= best.score <= 1.0
    # boxes are in the photo's pixels, inside the photo
    h, w = img.shape[:2]
    assert 0 <= best.x1 < best.x2 <= w and 0 <= best.y1 < best.y2 <= h


def test_the_coffee_photo_has_no_person_even_at_a_low_threshold(detector):
    found = detector.detect(load_photo("coffee"), threshold=0.3)
    assert not persons(found), found


def test_the_threshold_is_always_honoured(detector):
    img = load_photo("camera")
    low = detector.detect(img, threshold=0.3)
    high = detector.detect(img, threshold=0.8)
    assert all(d.score >= 0.3 for d in low) and all(d.score >= 0.8 for d in high)
    assert len(high) < len(low)                     # the cameraman photo has weak extra boxes
    assert [d.class_id for d in high] == [PERSON_ID]
    assert detector.detect(img, threshold=1.01) == []
    scores = [d.score for d in low]
    assert scores == sorted(scores, reverse=True)   # best first


def test_a_person_moved_across_a_640x480_frame_moves_the_box_centre_by_the_same_pixels(detector):
    """The letterbox mapping puts boxes back in input pixels: shift the person, the box follows."""
    photo = cv2.resize(load_photo("grace_hopper"), (300, 352))   # aspect ratio kept
    centres = []
    for left in (20, 180, 340):
        frame = np.full((480, 640, 3), 128, np.uint8)
        frame[64:416, left:left + 300] = photo
        found = persons(detector.detect(frame, threshold=0.5))
        assert found, "no person with the photo at x=%d" % left
        centres.append(found[0].center_x_px)
    shifts = np.diff(centres)
    assert shifts == pytest.approx([160, 160], abs=12), centres


def test_an_empty_scene_gives_no_detections(detector):
    assert detector.detect(np.full((480, 640, 3), 90, np.uint8), threshold=0.5) == []


def test_unknown_model_names_and_missing_files_are_clear_errors(tmp_path):
    with pytest.raises(KeyError, match="yolo9000"):
        Detector.create("yolo9000")
    with pytest.raises(ModelLoadError, match="missing.onnx"):
        Detector.create("nanodet", model_path=str(tmp_path / "missing.onnx"))
    assert resolve_model_name("ssd-mobilenet-v2") == "nanodet"   # the reference's default name


# --- decoding ----------------------------------------------------------------------------------

def _fake_outputs(cells_scores, num_classes=80, reg_max=10, size=416):
    """NanoDet-shaped outputs, zero everywhere except the given cells.

    cells_scores: list of (stride, row, col, class_index, score, (l, t, r, b) distances in bins).
    """
    cls, box = {}, {}
    for stride in nanodet.STRIDES:
        n = (size // stride) ** 2
        cls[stride] = np.zeros((1, n, num_classes), np.float32)
        box[stride] = np.zeros((1, n, 4 * (reg_max + 1)), np.float32)
    for stride, row, col, k, score, dists in cells_scores:
        cell = row * (size // stride) + col
        cls[stride][0, cell, k] = score
        logits = np.full((4, reg_max + 1), -30.0, np.float32)
        for side, d in enumerate(dists):
            logits[side, d] = 30.0   # a sharp distribution: the expectation is the bin itself
        box[stride][0, cell] = logits.ravel()
    return [cls[s] for s in nanodet.STRIDES] + [box[s] for s in nanodet.STRIDES]


def test_distribution_expectation_of_bins():
    sharp = np.full((1, 44), -50.0, np.float32)
    for side, b in enumerate((0, 3, 7, 10)):
        sharp[0, side * 11 + b] = 50.0
    assert nanodet.distribution_to_distance(sharp, 10)[0] == pytest.approx([0, 3, 7, 10], abs=1e-4)
    flat = np.zeros((1, 44), np.float32)
    assert nanodet.distribution_to_distance(flat, 10)[0] == pytest.approx([5, 5, 5, 5])


def test_a_single_cell_decodes_to_the_box_around_its_centre_in_input_pixels():
    # stride 16, row 10, col 5: centre (5.5*16, 10.5*16) = (88, 168) in the 416 input;
    # distances 2, 3, 4, 5 bins * 16 px -> box (56, 120, 152, 248)
    outs = _fake_outputs([(16, 10, 5, 0, 0.9, (2, 3, 4, 5))])
    # a 640x480 frame letterboxed to 416: scale 0.65, padding 52 rows at the top
    dets = nanodet.decode(outs, (0.65, 0, 52), (640, 480), 0.5, class_id_map=COCO80_TO_SSD_ID)
    assert len(dets) == 1
    d = dets[0]
    assert d.class_id == 1 and d.score == pytest.approx(0.9)
    assert [d.x1, d.y1, d.x2, d.y2] == pytest.approx([56 / 0.65, 68 / 0.65, 152 / 0.65, 196 / 0.65], abs=1e-3)
    assert d.center_x_px == pytest.approx(104 / 0.65) and d.width_px == pytest.approx(96 / 0.65)


def test_cells_below_the_threshold_are_dropped_and_ids_are_mapped_to_the_91_list():
    outs = _fake_outputs([(8, 5, 5, 11, 0.7, (1, 1, 1, 1)),      # 80-class 11 = stop sign -> id 13
                          (32, 2, 2, 79, 0.95, (2, 2, 2, 2)),    # toothbrush -> id 90
                          (8, 40, 40, 0, 0.49, (3, 3, 3, 3))])   # person below threshold
    dets = nanodet.decode(outs, (1.0, 0, 0), (416, 416), 0.5, class_id_map=COCO80_TO_SSD_ID)
    assert [(d.class_id, round(d.score, 2)) for d in dets] == [(90, 0.95), (13, 0.7)]


def test_overlapping_boxes_of_one_class_merge_but_other_classes_are_kept():
    # two neighbouring stride-32 cells with nearly the same person box, plus a dog on the same spot
    outs = _fake_outputs([(32, 6, 6, 0, 0.9, (3, 3, 3, 3)), (32, 6, 7, 0, 0.8, (4, 3, 2, 3)),
                          (32, 6, 6, 16, 0.6, (3, 3, 3, 3))])
    dets = nanodet.decode(outs, (1.0, 0, 0), (416, 416), 0.5, class_id_map=COCO80_TO_SSD_ID)
    assert [(d.class_id, round(d.score, 2)) for d in dets] == [(1, 0.9), (18, 0.6)]


def test_concatenated_exports_decode_like_separate_outputs():
    separate = _fake_outputs([(16, 3, 4, 2, 0.8, (1, 2, 3, 4)), (8, 20, 30, 0, 0.7, (2, 2, 2, 2))])
    per_level = [np.concatenate([separate[i], separate[i + 3]], axis=2) for i in range(3)]
    all_levels = [np.concatenate(per_level, axis=1)]
    ref = nanodet.decode(separate, (1.0, 0, 0), (416, 416), 0.5)
    assert ref == nanodet.decode(per_level, (1.0, 0, 0), (416, 416), 0.5)
    assert ref == nanodet.decode(all_levels, (1.0, 0, 0), (416, 416), 0.5)
    with pytest.raises(ValueError):
        nanodet.decode([np.zeros((1, 100, 80), np.float32)], (1.0, 0, 0), (416, 416), 0.5)


def test_nms_and_iou():
    assert iou((0, 0, 10, 10), (5, 0, 15, 10)) == pytest.approx(50 / 150)
    assert iou((0, 0, 10, 10), (20, 20, 30, 30)) == 0.0
    boxes = [(0, 0, 10, 10), (1, 0, 11, 10), (50, 50, 60, 60)]
    assert nms(boxes, [0.5, 0.9, 0.7], 0.5).tolist() == [1, 2]
    assert batched_nms(boxes, [0.5, 0.9, 0.7], [1, 2, 1], 0.5).tolist() == [1, 2, 0]
    assert nms(np.zeros((0, 4)), [], 0.5).tolist() == []


def test_the_80_class_list_maps_onto_the_ssd_ids_by_name():
    labels = ClassLabels.load()
    coco80 = ["person", "bicycle", "car", "motorcycle", "airplane", "bus", "train", "truck", "boat",
              "traffic light", "fire hydrant", "stop sign", "parking meter", "bench"]
    assert [labels.name(COCO80_TO_SSD_ID[i]) for i in range(len(coco80))] == coco80
    assert labels.name(COCO80_TO_SSD_ID[56]) == "chair"
    assert labels.name(COCO80_TO_SSD_ID[79]) == "toothbrush"
    assert len(COCO80_TO_SSD_ID) == 80 and len(set(COCO80_TO_SSD_ID)) == 80


# --- overlay -------------------------------------------------------------------------------------

def test_overlay_flags_parse_like_the_reference():
    assert parse_overlay_flags("box,labels,conf") == ({"box", "labels", "conf"}, [])
    assert parse_overlay_flags("none") == (set(), [])
    assert parse_overlay_flags("box, Conf ,bogus") == ({"box", "conf"}, ["bogus"])


def test_the_overlay_draws_the_box_only_where_the_flags_ask():
    labels = ClassLabels.load()
    img = np.zeros((480, 640, 3), np.uint8)
    det = Detection(1, 0.87, 100.0, 120.0, 300.0, 400.0)
    boxed = draw_detections(img, [det], labels, {"box"})
    assert boxed[250, 100].any() and boxed[120, 200].any()   # left and top edges drawn
    assert not boxed[250, 200].any()                          # inside stays untouched
    labelled = draw_detections(img, [det], labels, {"box", "labels", "conf"})
    assert int(labelled[100:120, 100:200].astype(bool).sum()) > int(boxed[100:120, 100:200].astype(bool).sum())
    assert not draw_detections(img, [det], labels, set()).any()
    assert not img.any()                                      # the input frame is never drawn on


def test_preprocess_is_the_shared_letterbox_then_nanodet_normalisation():
    from morbot_common.inference import letterbox
    img = load_photo("coffee")  # 600x400: padded top and bottom
    blob, (scale, pad_x, pad_y) = nanodet.preprocess(img, 416)
    padded, ref_scale, ref_x, ref_y = letterbox(img, 416, pad_value=0, interpolation=cv2.INTER_LINEAR)
    assert (scale, pad_x, pad_y) == (ref_scale, ref_x, ref_y)
    ref = ((padded.astype(np.float32) - nanodet.MEAN_BGR) / nanodet.STD_BGR).transpose(2, 0, 1)[None]
    assert blob.shape == (1, 3, 416, 416) and blob.dtype == np.float32
    np.testing.assert_allclose(blob, ref, atol=1e-4)
    with pytest.raises(ValueError):
        nanodet.preprocess(np.zeros((480, 640), np.uint8))


def test_detections_become_a_detection2darray_with_the_frame_header_and_one_result_each():
    from std_msgs.msg import Header
    from detectnet.messages import detections_to_msg
    import rospy
    header = Header(seq=7, stamp=rospy.Time(12, 345), frame_id="camera")
    msg = detections_to_msg([Detection(1, 0.9, 10.0, 20.0, 110.0, 220.0),
                             Detection(47, 0.6, 300.0, 300.0, 340.0, 360.0)], header)
    assert msg.header.stamp == rospy.Time(12, 345) and msg.header.frame_id == "camera"
    first = msg.detections[0]
    assert [(r.id, r.score) for r in first.results] == [(1, 0.9)]
    assert (first.bbox.center.x, first.bbox.center.y, first.bbox.size_x, first.bbox.size_y) == (60, 120, 100, 200)
    assert first.header.frame_id == "camera"
    assert msg.detections[1].results[0].id == 47
    assert len(detections_to_msg([], header).detections) == 0
