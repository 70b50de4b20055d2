"""The object detector of the detectnet node: model file + pre-processing + decoding, no ROS.

    detector = Detector.create("nanodet")            # the model that ships in detectnet/models
    detections = detector.detect(image_bgr, threshold=0.5)
    for d in detections:                             # best score first
        print(d.class_id, d.score, d.center_x_px, d.width_px)

Class ids are those of the 91-line SSD COCO list (detectnet.labels): 1 = person.
"""
import os
import time

from morbot_common.inference import load_model

from . import nanodet
from .labels import COCO80_TO_SSD_ID

def _models_dir():
    """src/detectnet/models in a source/devel workspace; share/detectnet/models once installed."""
    here = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "models")
    if os.path.isdir(here):
        return here
    try:
        import rospkg
        return os.path.join(rospkg.RosPack().get_path("detectnet"), "models")
    except Exception:  # no ROS package path: keep the source layout in the error message
        return here


MODELS_DIR = _models_dir()

# model_name -> what the detector needs to know about it. 'ssd-mobilenet-v2' is the reference
# node's default name: students' launch files that pass it get the shipped COCO detector.
MODELS = {
    "nanodet": {"file": "nanodet.onnx", "decoder": "nanodet", "input_size_px": 416, "num_classes": 80},
}
ALIASES = {"ssd-mobilenet-v2": "nanodet", "ssd-mobilenet-v1": "nanodet", "coco": "nanodet"}
DEFAULT_MODEL = "nanodet"


def resolve_model_name(model_name):
    """Canonical model name for model_name (aliases resolved); KeyError for an unknown one."""
    name = (model_name or DEFAULT_MODEL).strip().lower()
    name = ALIASES.get(name, name)
    if name not in MODELS:
        raise KeyError("unknown model_name %r (known: %s; aliases: %s)" % (
            model_name, ", ".join(sorted(MODELS)), ", ".join(sorted(ALIASES))))
    return name


class Detector:
    """A loaded detection model. Not thread-safe: call detect() from one thread."""

    def __init__(self, model, model_name, input_size_px, num_classes, iou_threshold=0.6,
                 max_detections=100):
        self.model = model
        self.model_name = model_name
        self.input_size_px = int(input_size_px)
        self.num_classes = int(num_classes)
        self.iou_threshold = float(iou_threshold)
        self.max_detections = int(max_detections)
        self.last_timing_s = {}
        self.class_id_map = COCO80_TO_SSD_ID if self.num_classes == 80 else None

    @classmethod
    def create(cls, model_name=DEFAULT_MODEL, model_path="", backend="auto", threads=2, device="cpu",
               iou_threshold=0.6, max_detections=100):
        """Loads a model by name, or the file model_path decoded the way model_name says.

        Raises KeyError for an unknown model_name and morbot_common.inference.ModelLoadError
        (naming the file) when the file is missing or not loadable.
        """
        name = resolve_model_name(model_name)
        spec = MODELS[name]
        path = model_path or os.path.join(MODELS_DIR, spec["file"])
        model = load_model(path, backend=backend, threads=threads, device=device)
        size = spec["input_size_px"]
        if model.input_shapes and model.input_shapes[0] and len(model.input_shapes[0]) == 4:
            h, w = model.input_shapes[0][2], model.input_shapes[0][3]
            if h and w and h == w:
                size = int(h)  # a user's export at another resolution
        return cls(model, name, size, spec["num_classes"], iou_threshold, max_detections)

    def detect(self, image_bgr, threshold=0.5):
        """Detections (list of boxes.Detection, best score first) with score >= threshold in a BGR
        uint8 image (h, w, 3). Timing of the last call in self.last_timing_s (pre, model, post)."""
        t0 = time.monotonic()
        blob, lb = nanodet.preprocess(image_bgr, self.input_size_px)
        t1 = time.monotonic()
        outputs = self.model.run(blob)
        t2 = time.monotonic()
        h, w = image_bgr.shape[:2]
        detections = nanodet.decode(outputs, lb, (w, h), threshold, num_classes=self.num_classes,
                                    input_size_px=self.input_size_px, iou_threshold=self.iou_threshold,
                                    max_detections=self.max_detections, class_id_map=self.class_id_map)
        t3 = time.monotonic()
        self.last_timing_s = {"pre": t1 - t0, "model": t2 - t1, "post": t3 - t2, "total": t3 - t0}
        return detections
