"""posenet's ROS-free logic: keypoint names, MoveNet decoding, main-person choice, the
Pose2DArray it fills, the overlay, and a TorchScript model through the torch backend."""
import math

import numpy as np
import pytest

from posenet.estimator import PoseEstimator, network_size, resolve_model_path
from posenet.keypoints import KEYPOINT_NAMES, SKELETON_LINKS, add_neck
from posenet.messages import people_to_msg
from posenet.movenet import OutputFormatError, decode_movenet
from posenet.overlay import draw_overlay, parse_overlay_flags
from posenet.people import Person, order_people


def test_keypoint_names_follow_posenet_resnet18_body_with_neck_last():
    assert len(KEYPOINT_NAMES) == 18
    assert KEYPOINT_NAMES[:3] == ("nose", "left_eye", "right_eye")
    assert KEYPOINT_NAMES[5:7] == ("left_shoulder", "right_shoulder")
    assert KEYPOINT_NAMES[15:] == ("left_ankle", "right_ankle", "neck")
    assert len(SKELETON_LINKS) == 21 and (17, 0) in SKELETON_LINKS and (1, 2) in SKELETON_LINKS
    assert all(0 <= a < 18 and 0 <= b < 18 for a, b in SKELETON_LINKS)


def test_neck_is_the_shoulder_midpoint_only_when_both_shoulders_are_seen():
    pts = np.zeros((17, 2))
    scores = np.zeros(17)
    pts[5], pts[6] = (300, 200), (200, 210)
    scores[5], scores[6] = 0.8, 0.6
    p18, s18 = add_neck(pts, scores, threshold=0.5)
    assert tuple(p18[17]) == (250, 205) and s18[17] == pytest.approx(0.6)
    scores[6] = 0.4
    _, s18 = add_neck(pts, scores, threshold=0.5)
    assert s18[17] == 0.0


def multipose_row(keypoints, box, score):
    """One MoveNet row: keypoints {id: (y_norm, x_norm, score)}, box (ymin, xmin, ymax, xmax)."""
    row = np.zeros(56, np.float32)
    for i, (y, x, s) in keypoints.items():
        row[3 * i:3 * i + 3] = (y, x, s)
    row[51:55] = box
    row[55] = score
    return row


def test_decoding_maps_normalised_coordinates_through_the_letterbox_to_frame_pixels():
    # 640x480 frame -> 256x192 network input: scale 0.4, no padding.
    out = np.zeros((1, 6, 56), np.float32)
    out[0, 0] = multipose_row({0: (0.5, 0.25, 0.9), 1: (0.4, 0.3, 0.8)}, (0.1, 0.2, 0.9, 0.6), 0.7)
    people = decode_movenet([out], (256, 192), (0.4, 0, 0), (640, 480), 0.3, 0.2)
    assert len(people) == 1
    p = people[0]
    assert p.keypoint("nose", 0.3) == pytest.approx((160.0, 240.0))     # 0.25*256/0.4, 0.5*192/0.4
    assert p.keypoint("left_eye", 0.3) == pytest.approx((192.0, 192.0))
    assert p.box_xyxy == pytest.approx((128.0, 48.0, 384.0, 432.0))
    # With padding: a 512x600 photo in a 224x256 input, scale 256/600, pad_x 3.
    scale = 256 / 600.0
    people = decode_movenet([out], (224, 256), (scale, 3, 0), (512, 600), 0.3, 0.2)
    assert people[0].keypoint("nose", 0.3) == pytest.approx(((0.25 * 224 - 3) / scale, 0.5 * 256 / scale))


def test_decoding_drops_weak_people_and_never_lets_nan_through():
    out = np.zeros((1, 6, 56), np.float32)
    out[0, 0] = multipose_row({0: (0.5, 0.5, 0.9)}, (0.1, 0.1, 0.9, 0.9), 0.1)   # weak person
    out[0, 1] = multipose_row({0: (np.nan, 0.5, 0.9), 2: (0.5, 0.5, np.inf)}, (0.2, 0.2, 0.8, 0.8), 0.6)
    out[0, 2] = multipose_row({0: (0.5, 0.5, 0.9)}, (np.nan, 0.1, 0.9, 0.9), 0.9)  # bad box
    people = decode_movenet([out], (256, 256), (0.5, 0, 0), (512, 512), 0.3, 0.2)
    assert len(people) == 1
    assert people[0].present(0.3) == []          # both keypoints had a NaN/inf: not present
    assert order_people(people, 0.3) == []       # a person with no keypoint is not reported
    assert np.isfinite(people[0].points_xy).all()


def test_keypoints_are_clipped_to_the_frame():
    out = np.zeros((1, 6, 56), np.float32)
    out[0, 0] = multipose_row({0: (1.2, -0.1, 0.9)}, (0.0, 0.0, 1.0, 1.0), 0.5)
    p = decode_movenet([out], (256, 256), (0.5, 0, 0), (512, 512), 0.3, 0.2)[0]
    assert p.keypoint("nose", 0.3) == (0.0, 511.0)


def test_a_single_pose_output_is_decoded_too():
    kps = np.zeros((1, 1, 17, 3), np.float32)
    kps[0, 0, 0] = (0.5, 0.5, 0.8)
    kps[0, 0, 1] = (0.25, 0.75, 0.6)
    p = decode_movenet([kps], (256, 256), (0.5, 0, 0), (512, 512), 0.3, 0.2)[0]
    assert p.keypoint("nose", 0.3) == (256.0, 256.0)
    assert p.score == pytest.approx(0.7)
    assert p.box_xyxy == pytest.approx((256.0, 128.0, 384.0, 256.0))


def test_an_unknown_output_layout_is_a_clear_error():
    with pytest.raises(OutputFormatError, match=r"\[1, 6, 56\]"):
        decode_movenet([np.zeros((1, 100, 4))], (256, 256), (1.0, 0, 0), (256, 256), 0.3, 0.2)


def person(box, score, present_ids, x0=0.0):
    pts = np.zeros((18, 2))
    pts[:, 0] = x0 + np.arange(18)
    pts[:, 1] = 10.0 * np.arange(18)
    scores = np.zeros(18)
    scores[list(present_ids)] = 0.9
    return Person(pts, scores, box, score)


def test_main_person_is_the_largest_confident_one_and_listed_first():
    small = person((0, 0, 50, 100), 0.9, [0, 1, 2])
    big = person((100, 0, 300, 400), 0.6, [0, 5, 6])
    ghost = person((0, 0, 640, 480), 0.01, [0])          # huge but unsure: area x score is small
    nobody = person((0, 0, 10, 10), 0.9, [])
    ordered = order_people([small, ghost, big, nobody], 0.3)
    assert ordered == [big, small, ghost]


def test_pose2darray_lists_only_present_keypoints_main_person_on_top():
    from std_msgs.msg import Header
    main = person((100, 50, 300, 450), 0.8, [0, 1, 2, 17], x0=200.0)
    other = person((400, 60, 500, 300), 0.5, [0, 3], x0=450.0)
    header = Header(frame_id="camera")
    msg = people_to_msg([main, other], 0.3, header)
    assert msg.header.frame_id == "camera"
    assert list(msg.keypoint_names) == ["nose", "left_eye", "right_eye", "neck"]
    assert list(msg.keypoint_ids) == [0, 1, 2, 17]
    assert [k.x for k in msg.keypoints] == [200.0, 201.0, 202.0, 217.0]
    assert [k.y for k in msg.keypoints] == [0.0, 10.0, 20.0, 170.0]
    assert len(msg.scores) == 4 and all(s == pytest.approx(0.9) for s in msg.scores)
    assert [p.id for p in msg.people] == [0, 1]
    assert list(msg.people[1].keypoint_names) == ["nose", "left_ear"]
    assert msg.people[0].bbox.center.x == 200.0 and msg.people[0].bbox.size_y == 400.0
    # The way the workshop scripts read it:
    names = {msg.keypoint_names[i]: (msg.keypoints[i].x, msg.keypoints[i].y)
             for i in range(len(msg.keypoints))}
    assert names["left_eye"] == (201.0, 10.0)


def test_nobody_gives_empty_arrays_that_still_serialise():
    import io
    msg = people_to_msg([], 0.3)
    assert msg.keypoints == [] and msg.keypoint_names == [] and msg.people == []
    buf = io.BytesIO()
    msg.serialize(buf)
    assert len(buf.getvalue()) > 0


def test_overlay_flags_parse_like_posenet():
    assert parse_overlay_flags("links,keypoints") == ({"links", "keypoints"}, [])
    assert parse_overlay_flags("box, Links,foo") == ({"links"}, ["box", "foo"])
    assert parse_overlay_flags("keypoints,none") == ({"none"}, [])


def test_overlay_draws_links_between_present_keypoints_only():
    frame = np.zeros((200, 300, 3), np.uint8)
    pts = np.zeros((18, 2))
    pts[1], pts[2], pts[3] = (200, 50), (100, 50), (250, 60)   # left_eye, right_eye, left_ear
    scores = np.zeros(18)
    scores[[1, 2]] = 0.9                                       # left_ear below threshold
    p = Person(pts, scores, (90, 40, 260, 120), 0.8)
    drawn = draw_overlay(frame, [p], 0.3, {"links", "keypoints"})
    assert frame.max() == 0                                    # input untouched
    assert drawn[50, 150].any()                                # the eye-eye link (1-2)
    assert drawn[50, 200].any() and drawn[50, 100].any()       # the two eye dots
    assert not drawn[55, 225].any()                            # no link to the absent ear
    assert not draw_overlay(frame, [p], 0.3, {"none"}).any()
    boxed = draw_overlay(frame, [p], 0.3, {"boxes"})
    assert boxed[40, 170].any() and not boxed[50, 150].any()


def test_network_size_keeps_the_aspect_ratio_in_multiples_of_32():
    assert network_size(640, 480) == (256, 192)
    assert network_size(512, 600) == (224, 256)
    assert network_size(1280, 720) == (256, 160)
    assert network_size(640, 480, fixed_wh=(256, 256)) == (256, 256)


def test_unknown_model_name_lists_the_built_in_ones():
    with pytest.raises(ValueError, match="movenet_multipose"):
        resolve_model_path("resnet18-hand")
    # The reference's body model names select the shipped body model.
    assert resolve_model_path("resnet18-body") == resolve_model_path("movenet_multipose")
    assert resolve_model_path("movenet_multipose").endswith("movenet_multipose.onnx")
    assert resolve_model_path("whatever", "my_models/pose.onnx") == "my_models/pose.onnx"


def _brightest_spot_model(path):
    """Saves a TorchScript module with MoveNet's interface (int32 NHWC RGB in, [1, 6, 56] out)
    that puts the nose on the brightest pixel: a real TorchScript file for the torch backend."""
    import torch

    class BrightestSpotPose(torch.nn.Module):
        def forward(self, image):
            img = image.to(torch.float32)[0].sum(dim=2)           # (H, W)
            h, w = img.shape[0], img.shape[1]
            flat = int(torch.argmax(img).item())
            y = float(flat // w) / float(h)
            x = float(flat % w) / float(w)
            out = torch.zeros(1, 6, 56)
            out[0, 0, 0] = y
            out[0, 0, 1] = x
            out[0, 0, 2] = 0.9
            out[0, 0, 51:55] = torch.tensor([max(y - 0.1, 0.0), max(x - 0.1, 0.0),
                                             min(y + 0.1, 1.0), min(x + 0.1, 1.0)])
            out[0, 0, 55] = 0.8
            return out

    torch.jit.script(BrightestSpotPose()).save(str(path))


def test_a_torchscript_model_runs_through_the_torch_backend(tmp_path):
    path = tmp_path / "spot_pose.pt"
    _brightest_spot_model(path)
    est = PoseEstimator.from_params(model_path=str(path), threshold=0.3, threads=1)
    assert est.model.backend == "torch" and est.input_dtype == np.int32
    frame = np.zeros((480, 640, 3), np.uint8)
    frame[98:103, 498:503] = 255                                 # a white spot around (500, 100)
    people = est.estimate(frame)
    assert len(people) == 1
    x, y = people[0].keypoint("nose", 0.3)
    # 640 -> 256 px: one network pixel is 2.5 frame pixels.
    assert math.hypot(x - 500.0, y - 100.0) <= 3.0
    assert people[0].keypoint("left_eye", 0.3) is None


def test_a_missing_or_broken_model_file_is_a_clear_error_naming_it(tmp_path):
    from morbot_common.inference import ModelLoadError
    missing = str(tmp_path / "nope.onnx")
    with pytest.raises(ModelLoadError, match="nope.onnx"):
        PoseEstimator.from_params(model_path=missing)
    broken = tmp_path / "broken.onnx"
    broken.write_bytes(b"not a model")
    with pytest.raises(ModelLoadError, match="broken.onnx"):
        PoseEstimator.from_params(model_path=str(broken))


def test_a_fixed_input_size_is_used_for_models_that_do_not_declare_one(tmp_path):
    path = tmp_path / "spot_pose.pt"
    _brightest_spot_model(path)
    est = PoseEstimator.from_params(model_path=str(path), threshold=0.3, threads=1,
                                    fixed_size="256x256")
    frame = np.zeros((480, 640, 3), np.uint8)
    frame[298:303, 98:103] = 255                                 # a spot around (100, 300)
    people = est.estimate(frame)
    assert est.last_net_size_wh == (256, 256)                    # 640x480 letterboxed, padded
    x, y = people[0].keypoint("nose", 0.3)
    assert math.hypot(x - 100.0, y - 300.0) <= 3.0
    with pytest.raises(ValueError, match="256x192"):
        PoseEstimator.from_params(model_path=str(path), fixed_size="big")
