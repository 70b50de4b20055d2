"""morbot_common.inference: the two backends, their errors, and the letterbox geometry."""
import os
import threading

import numpy as np
import pytest

from cpu_affinity import needs_two_cores
from morbot_common import inference
from morbot_common.inference import (ModelLoadError, letterbox, letterbox_params, load_model,
                                     unletterbox_boxes, unletterbox_points)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
NANODET = os.path.join(ROOT, "src", "detectnet", "models", "nanodet.onnx")
MOVENET = os.path.join(ROOT, "src", "posenet", "models", "movenet_multipose.onnx")


# --- letterbox ---------------------------------------------------------------------------------

def test_letterbox_of_a_640x480_frame_into_416_keeps_the_aspect_ratio_and_centres_it():
    img = np.full((480, 640, 3), 200, np.uint8)
    padded, scale, pad_x, pad_y = letterbox(img, 416, pad_value=0)
    assert padded.shape == (416, 416, 3) and padded.dtype == np.uint8
    assert scale == pytest.approx(0.65)
    assert (pad_x, pad_y) == (0, 52)                  # 480 * 0.65 = 312 rows, 104 rows of padding
    assert padded[:52].max() == 0 and padded[364:].max() == 0
    assert padded[52:364].min() == 200


def test_a_box_drawn_in_the_image_comes_back_to_its_pixels_within_one_pixel():
    img = np.zeros((480, 640, 3), np.uint8)
    x1, y1, x2, y2 = 101, 57, 333, 402
    img[y1:y2, x1:x2] = 255
    for size in (416, (256, 192), (320, 320)):
        padded, scale, pad_x, pad_y = letterbox(img, size)
        ys, xs = np.nonzero(padded[:, :, 0] > 127)
        found = [xs.min(), ys.min(), xs.max() + 1, ys.max() + 1]
        back = unletterbox_boxes([found], scale, pad_x, pad_y, image_size=(640, 480))[0]
        assert np.abs(back - [x1, y1, x2, y2]).max() <= 1.0 / scale + 0.5, (size, back)


def test_tall_images_are_padded_left_and_right_and_mono_images_keep_their_shape():
    img = np.ones((400, 100), np.uint8)
    padded, scale, pad_x, pad_y = letterbox(img, (200, 200))
    assert padded.shape == (200, 200)
    assert scale == pytest.approx(0.5) and pad_y == 0 and pad_x == 75
    assert letterbox_params(100, 400, 200)[:3] == (0.5, 75, 0)


def test_unletterbox_clips_boxes_to_the_image_and_maps_points():
    boxes = unletterbox_boxes([[-10, 40, 500, 300]], 0.65, 0, 52, image_size=(640, 480))
    assert boxes[0].tolist() == [0.0, 0.0, 640.0, pytest.approx((300 - 52) / 0.65)]
    pts = unletterbox_points([[208, 208]], 0.65, 0, 52)
    assert pts[0] == pytest.approx([320.0, 240.0])


def test_letterbox_rejects_an_empty_image():
    with pytest.raises(ValueError):
        letterbox(np.zeros((0, 10, 3), np.uint8), 416)


# --- loading errors -----------------------------------------------------------------------------

def test_a_missing_model_file_raises_an_error_naming_the_file(tmp_path):
    path = str(tmp_path / "nope.onnx")
    with pytest.raises(ModelLoadError, match="nope.onnx"):
        load_model(path)


@pytest.mark.parametrize("name", ["broken.onnx", "broken.pt", "broken.bin"])
def test_a_corrupt_model_file_raises_an_error_naming_the_file(tmp_path, name):
    path = tmp_path / name
    path.write_bytes(b"this is not a model\x00\x01\x02" * 50)
    with pytest.raises(ModelLoadError, match=name.replace(".", r"\.")):
        load_model(str(path))


def test_an_empty_model_file_is_reported_as_empty(tmp_path):
    path = tmp_path / "empty.onnx"
    path.write_bytes(b"")
    with pytest.raises(ModelLoadError, match="empty"):
        load_model(str(path))


def test_an_unknown_backend_name_is_refused():
    with pytest.raises(ValueError, match="backend"):
        load_model(NANODET, backend="tensorrt")


def test_backend_is_chosen_by_extension_and_zip_magic(tmp_path):
    assert inference.backend_for_path("m.onnx") == "onnxruntime"
    assert inference.backend_for_path("m.torchscript") == "torch"
    zipped = tmp_path / "model.bin"
    zipped.write_bytes(b"PK\x03\x04rest")
    assert inference.backend_for_path(str(zipped)) == "torch"


# --- onnxruntime backend (the shipped models) ---------------------------------------------------

def test_the_shipped_nanodet_onnx_loads_and_reports_its_interface():
    model = load_model(NANODET, threads=2)
    assert model.backend == "onnxruntime"
    assert model.input_names == ["input"] and model.input_shapes == [(1, 3, 416, 416)]
    assert model.output_names == ["cls_stride8", "cls_stride16", "cls_stride32",
                                  "box_stride8", "box_stride16", "box_stride32"]
    outs = model.run(np.zeros((1, 3, 416, 416), np.float64))   # cast to float32 by run()
    assert [o.shape for o in outs] == [(1, 2704, 80), (1, 676, 80), (1, 169, 80),
                                       (1, 2704, 44), (1, 676, 44), (1, 169, 44)]
    # class scores are sigmoided probabilities; a blank input should not look like anything
    assert 0.0 <= outs[0].min() and outs[0].max() < 0.5


def test_run_accepts_a_dict_and_refuses_a_wrong_input_name():
    model = load_model(NANODET)
    x = np.zeros((1, 3, 416, 416), np.float32)
    a = model.run({"input": x})
    b = model.run([x])
    assert np.array_equal(a[2], b[2])
    with pytest.raises(ValueError, match="input"):
        model.run({"image": x})


def test_the_shipped_movenet_onnx_takes_int32_rgb_of_any_multiple_of_32():
    model = load_model(MOVENET)
    assert model.input_names == ["input"]
    assert model.input_shapes == [(1, None, None, 3)]
    for h, w in ((256, 256), (192, 256)):
        out = model.run(np.zeros((1, h, w, 3), np.uint8))[0]   # cast to int32 by run()
        assert out.shape == (1, 6, 56)


def test_shipped_model_files_match_their_checksums():
    import hashlib
    for path in (NANODET, MOVENET):
        with open(path + ".sha256") as f:
            expected = f.read().split()[0]
        with open(path, "rb") as f:
            assert hashlib.sha256(f.read()).hexdigest() == expected, path


# --- torch backend ------------------------------------------------------------------------------

def _tiny_torchscript(path):
    """A 3x3 convolution with known weights, then a global mean: the answer is computable by hand."""
    import torch

    class Tiny(torch.nn.Module):
        def __init__(self):
            super().__init__()
            self.conv = torch.nn.Conv2d(3, 2, 3, padding=1, bias=True)
            with torch.no_grad():
                self.conv.weight.zero_()
                self.conv.weight[0, 0, 1, 1] = 2.0      # channel 0 doubled
                self.conv.weight[1, 2, 1, 1] = -1.0     # channel 2 negated
                self.conv.bias.copy_(torch.tensor([0.5, 0.0]))

        def forward(self, image):
            y = self.conv(image)
            return y, y.mean(dim=(2, 3))

    torch.jit.save(torch.jit.script(Tiny()), path)


def test_a_torchscript_model_runs_through_the_torch_backend(tmp_path):
    path = str(tmp_path / "tiny.pt")
    _tiny_torchscript(path)
    model = load_model(path, threads=1)
    assert model.backend == "torch" and model.input_names == ["image"]
    x = np.random.default_rng(1).random((1, 3, 8, 8)).astype(np.float32)
    y, mean = model.run(x)
    assert model.output_names == ["output0", "output1"]
    assert y.shape == (1, 2, 8, 8) and mean.shape == (1, 2)
    np.testing.assert_allclose(y[0, 0], 2.0 * x[0, 0] + 0.5, rtol=1e-5)
    np.testing.assert_allclose(y[0, 1], -x[0, 2], rtol=1e-5)
    np.testing.assert_allclose(mean[0], [2.0 * x[0, 0].mean() + 0.5, -x[0, 2].mean()], rtol=1e-5)


def test_a_torchscript_file_with_an_unusual_extension_is_still_found_by_its_zip_magic(tmp_path):
    path = str(tmp_path / "tiny.model")
    _tiny_torchscript(path)
    model = load_model(path)
    assert model.backend == "torch"
    assert model.run({"image": np.zeros((1, 3, 4, 4), np.float32)})[1].tolist() == [[0.5, 0.0]]


def test_threads_zero_leaves_one_core_to_the_rest_of_the_robot():
    from morbot_common.inference import worker_threads
    assert [worker_threads(0, cores) for cores in (1, 2, 4, 6)] == [1, 1, 3, 5]
    assert worker_threads(2, 4) == 2 and worker_threads(1, 1) == 1


def test_threads_zero_keeps_the_network_off_the_first_core():
    from morbot_common.inference import network_cores
    assert network_cores(0, [0, 1]) == {1}
    assert network_cores(0, [3, 0, 2, 1]) == {1, 2, 3}   # the lowest core is the one left free
    assert network_cores(0, [5]) is None                 # one core: nothing to keep free
    assert network_cores(2, [0, 1, 2, 3]) is None         # an explicit count is not pinned


@needs_two_cores
def test_threads_started_for_the_network_run_on_its_cores_and_the_caller_gets_its_mask_back():
    from morbot_common.inference import threads_started_on
    before = os.sched_getaffinity(0)
    cores = {max(before)}
    seen = []
    with threads_started_on(cores):
        t = threading.Thread(target=lambda: seen.append(os.sched_getaffinity(0)))
        t.start()
        t.join()
    assert seen == [cores]
    assert os.sched_getaffinity(0) == before


@needs_two_cores
def test_a_model_loaded_with_threads_zero_names_the_cores_it_keeps_to(tmp_path):
    path = str(tmp_path / "tiny.pt")
    _tiny_torchscript(path)
    before = os.sched_getaffinity(0)
    assert load_model(path, threads=0).cores == set(sorted(before)[1:])
    assert load_model(path, threads=1).cores is None
    assert os.sched_getaffinity(0) == before  # loading changed nothing for the calling thread
