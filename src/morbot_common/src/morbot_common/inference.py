"""Neural-network inference backends and the letterbox geometry shared by the perception nodes.

One loader for the model files the workspace ships (ONNX, run by onnxruntime on the CPU) and the
ones a user may bring (TorchScript, run by torch, on CUDA where a Jetson or a PC has it):

    model = load_model("nanodet.onnx", threads=2)      # backend chosen by the file extension
    print(model.input_names, model.input_shapes, model.output_names)
    outputs = model.run(blob)                           # list of numpy arrays, in output order

Extensions: `.onnx` -> onnxruntime; `.pt`, `.pth`, `.ts`, `.torchscript`, `.jit` -> torch.jit.load.
A file that is missing, empty or not a loadable model raises ModelLoadError, whose message names
the file, so a node can log one clear line and exit.

Letterbox: networks want a fixed square input; resizing a 640x480 frame without keeping its aspect
ratio would squash people. `letterbox` scales the image to fit and pads the rest; the returned
scale and padding map boxes back to input-image pixels with `unletterbox_boxes`.
Cores: with threads 0 the network gets every core but one, and it is kept on those cores
(network_cores): the lowest-numbered core stays free for the camera, the ROS transport and the
driver, and the network's threads neither wait behind them nor move between cores mid-frame.
No ROS imports here: posenet, segnet and detectnet all import this module.
"""
import contextlib
import os

import numpy as np

ONNX_EXTENSIONS = (".onnx",)
TORCH_EXTENSIONS = (".pt", ".pth", ".ts", ".torchscript", ".jit")
BACKENDS = ("auto", "onnxruntime", "torch")

# onnxruntime's element type strings -> numpy dtypes (the ones a vision model uses)
_ORT_DTYPES = {
    "tensor(float)": np.float32,
    "tensor(float16)": np.float16,
    "tensor(double)": np.float64,
    "tensor(uint8)": np.uint8,
    "tensor(int8)": np.int8,
    "tensor(int32)": np.int32,
    "tensor(int64)": np.int64,
    "tensor(bool)": np.bool_,
}


class ModelLoadError(RuntimeError):
    """The model file is missing, unreadable or not a model the chosen backend can load."""


def backend_for_path(path):
    """Backend name ('onnxruntime' or 'torch') implied by the file name.

    An unknown extension is sniffed: TorchScript archives are zip files ('PK' magic), anything
    else is tried as ONNX.
    """
    ext = os.path.splitext(path)[1].lower()
    if ext in ONNX_EXTENSIONS:
        return "onnxruntime"
    if ext in TORCH_EXTENSIONS:
        return "torch"
    try:
        with open(path, "rb") as f:
            magic = f.read(2)
    except OSError:
        return "onnxruntime"
    return "torch" if magic == b"PK" else "onnxruntime"


def usable_cores():
    """The CPUs this process may run on (its affinity mask where the OS has one)."""
    if hasattr(os, "sched_getaffinity"):
        return sorted(os.sched_getaffinity(0))
    return list(range(os.cpu_count() or 1))


def worker_threads(threads, cpu_count=None):
    """The network's thread count: threads itself when >= 1; 0 = every core but one (at least
    one), so that the camera, the driver and ROS keep a core on any robot computer."""
    threads = int(threads)
    if threads >= 1:
        return threads
    cores = cpu_count if cpu_count is not None else len(usable_cores())
    return max(1, cores - 1)


def network_cores(threads, cores=None):
    """The CPUs the network's threads are kept on, or None to leave them to the scheduler.

    threads 0 (every core but one): all of `cores` (default: usable_cores()) but the lowest,
    which is left to the camera, the ROS transport and the driver. An explicit thread count, a
    single core, or an OS without affinity masks: None."""
    if int(threads) != 0 or not hasattr(os, "sched_setaffinity"):
        return None
    cores = sorted(usable_cores() if cores is None else cores)
    return frozenset(cores[1:]) if len(cores) >= 2 else None


def keep_on_cores(cores):
    """Keeps the calling thread on `cores` (None: no change). False where the OS refused."""
    if not cores:
        return True
    try:
        os.sched_setaffinity(0, cores)  # Linux: 0 is the calling thread, not the whole process
    except OSError:
        return False
    return True


@contextlib.contextmanager
def threads_started_on(cores):
    """Threads started inside the block run on `cores` (a new thread inherits its creator's
    mask); the calling thread gets its own mask back afterwards. None: no change."""
    if not cores or not hasattr(os, "sched_getaffinity"):
        yield
        return
    before = os.sched_getaffinity(0)
    keep_on_cores(cores)
    try:
        yield
    finally:
        keep_on_cores(before)


def load_model(path, backend="auto", threads=2, device="cpu", input_hw=None):
    """Loads a model file and returns an object with .run(), .input_names, .output_names,
    .input_shapes, .backend and .path.

    backend: 'auto' (by extension), 'onnxruntime' or 'torch'.
    threads: CPU threads for the backend's intra-op pool (2 on a two-core robot computer); 0 =
        every core but one (worker_threads), the pool's threads kept on those cores; the
        returned model's .cores names them (network_cores; None: not pinned), for the thread that
        calls run() to keep itself there too (keep_on_cores).
    device: 'cpu', or 'cuda' to ask for the GPU (onnxruntime's CUDA provider or torch on cuda);
    falls back to the CPU when the GPU is not available.
    input_hw: (height, width) in pixels to run an ONNX image model at instead of the size its file
    declares (a fully convolutional network runs at any multiple of its largest stride); the
    declared input and output sizes are rewritten in memory (onnx_with_input_hw), the file is
    untouched. None: the file's own size. TorchScript files take any size as they are.
    Raises ModelLoadError naming the file when it cannot be loaded.
    """
    if backend not in BACKENDS:
        raise ValueError("unknown inference backend %r (choose from %s)" % (backend, ", ".join(BACKENDS)))
    path = os.path.expanduser(str(path))
    if not os.path.isfile(path):
        raise ModelLoadError("model file %s does not exist" % path)
    if os.path.getsize(path) == 0:
        raise ModelLoadError("model file %s is empty" % path)
    if backend == "auto":
        backend = backend_for_path(path)
    cores = network_cores(threads)
    threads = worker_threads(threads)
    with threads_started_on(cores):  # onnxruntime starts its pool threads in the session
        if backend == "onnxruntime":
            model = OnnxModel(path, threads=threads, device=device, input_hw=input_hw)
        else:
            model = TorchScriptModel(path, threads=threads, device=device)
    model.cores = cores
    return model


def _as_input_list(inputs, names):
    """Normalises run()'s argument (dict, one array, or a sequence) to arrays in input order."""
    if isinstance(inputs, dict):
        missing = [n for n in names if n not in inputs]
        if missing:
            raise ValueError("missing model input(s) %s (the model takes %s)" % (missing, names))
        return [inputs[n] for n in names]
    if isinstance(inputs, (list, tuple)):
        if len(inputs) != len(names):
            raise ValueError("the model takes %d input(s) %s, got %d" % (len(names), names, len(inputs)))
        return list(inputs)
    if len(names) != 1:
        raise ValueError("the model takes %d inputs %s: pass a dict" % (len(names), names))
    return [inputs]


class OnnxModel:
    """An ONNX model run by onnxruntime (CPU by default)."""

    backend = "onnxruntime"

    def __init__(self, path, threads=2, device="cpu", input_hw=None):
        try:
            import onnxruntime as ort
        except ImportError as exc:  # pragma: no cover - onnxruntime is in requirements.txt
            raise ModelLoadError("cannot load %s: onnxruntime is not installed (%s)" % (path, exc))
        self.path = path
        options = ort.SessionOptions()
        options.intra_op_num_threads = threads
        # One graph branch at a time: on two cores a second pool only competes with the first.
        options.inter_op_num_threads = 1
        options.execution_mode = ort.ExecutionMode.ORT_SEQUENTIAL
        options.graph_optimization_level = ort.GraphOptimizationLevel.ORT_ENABLE_ALL
        # No busy-waiting between operators: on a 2-core robot the camera, the ROS transport and
        # the scenario node need those cycles, and a spinning pool delays them (and itself).
        options.add_session_config_entry("session.intra_op.allow_spinning", "0")
        providers = ["CPUExecutionProvider"]
        if str(device).startswith("cuda") and "CUDAExecutionProvider" in ort.get_available_providers():
            providers.insert(0, "CUDAExecutionProvider")
        source = path
        if input_hw is not None:
            with open(path, "rb") as f:
                data = f.read()
            try:
                source = onnx_with_input_hw(data, input_hw)
            except ValueError as exc:
                raise ModelLoadError("model file %s: cannot run it at %s: %s" % (path, tuple(input_hw), exc))
        try:
            self._session = ort.InferenceSession(source, sess_options=options, providers=providers)
        except Exception as exc:  # onnxruntime raises its own exception types for bad files
            raise ModelLoadError("model file %s is not a valid ONNX model: %s" % (path, _short(exc)))
        self._inputs = self._session.get_inputs()
        self.input_names = [i.name for i in self._inputs]
        self.output_names = [o.name for o in self._session.get_outputs()]
        # Dynamic dimensions are reported as None (onnxruntime gives a string or None for them).
        self.input_shapes = [tuple(d if isinstance(d, int) else None for d in i.shape) for i in self._inputs]
        self.output_shapes = [tuple(d if isinstance(d, int) else None for d in o.shape)
                              for o in self._session.get_outputs()]
        self.input_dtypes = [_ORT_DTYPES.get(i.type, np.float32) for i in self._inputs]
        self.providers = self._session.get_providers()

    def run(self, inputs):
        """Runs the model; inputs: dict name -> array, one array, or a list in input order.
        Arrays are cast to the dtype the model declares. Returns the outputs as numpy arrays."""
        arrays = _as_input_list(inputs, self.input_names)
        feed = {name: np.ascontiguousarray(np.asarray(a), dtype=dtype)
                for name, a, dtype in zip(self.input_names, arrays, self.input_dtypes)}
        return list(self._session.run(self.output_names, feed))


class TorchScriptModel:
    """A TorchScript model (torch.jit.save / torch.jit.trace output) run by torch."""

    backend = "torch"

    def __init__(self, path, threads=2, device="cpu"):
        try:
            import torch
        except ImportError as exc:  # pragma: no cover - torch is in requirements.txt
            raise ModelLoadError("cannot load %s: torch is not installed (%s)" % (path, exc))
        self._torch = torch
        self.path = path
        # torch's pool size is process-wide; set it only when it differs (setting it is costly).
        if torch.get_num_threads() != threads:
            torch.set_num_threads(threads)
        want_cuda = str(device).startswith("cuda") and torch.cuda.is_available()
        self.device = torch.device(device if want_cuda else "cpu")
        try:
            module = torch.jit.load(path, map_location=self.device)
        except Exception as exc:  # torch raises RuntimeError/ValueError for non-TorchScript files
            raise ModelLoadError("model file %s is not a valid TorchScript model: %s" % (path, _short(exc)))
        module.eval()
        self._module = module
        try:
            args = module.forward.schema.arguments[1:]  # [0] is self
            self.input_names = [a.name for a in args]
        except Exception:  # older TorchScript archives may not expose a schema
            self.input_names = ["input"]
        # TorchScript keeps no static shapes; a tensor attribute 'input_shape' may document one.
        self.input_shapes = [None] * len(self.input_names)
        self.output_names = None  # known after the first run (the module may return a tuple)
        self.input_dtypes = [None] * len(self.input_names)
        self.providers = [str(self.device)]

    def run(self, inputs):
        """Runs the module under torch.inference_mode(); returns its outputs as numpy arrays
        (a tuple/list/dict of tensors is flattened in order)."""
        torch = self._torch
        arrays = _as_input_list(inputs, self.input_names)
        tensors = [torch.from_numpy(np.ascontiguousarray(np.asarray(a))).to(self.device) for a in arrays]
        with torch.inference_mode():
            out = self._module(*tensors)
        flat = _flatten_outputs(out)
        if self.output_names is None:
            self.output_names = ["output%d" % i for i in range(len(flat))]
        return [t.detach().cpu().numpy() if hasattr(t, "detach") else np.asarray(t) for t in flat]


def _flatten_outputs(out):
    if isinstance(out, dict):
        return [v for _, v in sorted(out.items())]
    if isinstance(out, (list, tuple)):
        flat = []
        for item in out:
            flat.extend(_flatten_outputs(item))
        return flat
    return [out]


def _short(exc, limit=300):
    text = " ".join(str(exc).split())
    return text if len(text) <= limit else text[:limit] + "..."


# --- input size of an ONNX file, rewritten in memory ---------------------------------------------
# ONNX files are protocol buffers. The declared sizes sit at ModelProto.graph (field 7) ->
# GraphProto.input (11) / .output (12) -> ValueInfoProto.type (2) -> TypeProto.tensor_type (1) ->
# .shape (2) -> TensorShapeProto.dim (1) -> Dimension.dim_value (1, varint) or .dim_param (2, text).
# Only those few fields are decoded; every other byte is copied as it is.

def _read_varint(buf, i):
    value, shift = 0, 0
    while True:
        if i >= len(buf):
            raise ValueError("truncated protocol buffer")
        b = buf[i]
        i += 1
        value |= (b & 0x7F) << shift
        if not b & 0x80:
            return value, i
        shift += 7


def _varint(value):
    out = bytearray()
    while True:
        b = value & 0x7F
        value >>= 7
        if value:
            out.append(b | 0x80)
        else:
            out.append(b)
            return bytes(out)


def _pb_fields(buf):
    """[(field number, wire type, payload, raw bytes of the whole field)] of one message."""
    fields, i = [], 0
    while i < len(buf):
        start = i
        key, i = _read_varint(buf, i)
        number, wire = key >> 3, key & 7
        if wire == 0:
            value, i = _read_varint(buf, i)
        elif wire == 1:
            value, i = buf[i:i + 8], i + 8
        elif wire == 2:
            n, i = _read_varint(buf, i)
            value, i = buf[i:i + n], i + n
        elif wire == 5:
            value, i = buf[i:i + 4], i + 4
        else:
            raise ValueError("unsupported protocol buffer wire type %d" % wire)
        if i > len(buf):
            raise ValueError("truncated protocol buffer")
        fields.append((number, wire, value, buf[start:i]))
    return fields


def _len_field(number, payload):
    return _varint(number << 3 | 2) + _varint(len(payload)) + bytes(payload)


def _edit(buf, number, fn):
    """buf with each length-delimited field `number` replaced by fn(payload) (None keeps it)."""
    out = []
    for n, wire, value, raw in _pb_fields(buf):
        new = fn(value) if n == number and wire == 2 else None
        out.append(raw if new is None else _len_field(n, new))
    return b"".join(bytes(part) for part in out)


def _dims(value_info):
    """The dims (int or None) declared in a ValueInfoProto."""
    dims = []
    for n, _, typ, _ in _pb_fields(value_info):
        if n != 2:
            continue
        for n2, _, tensor, _ in _pb_fields(typ):
            if n2 != 1:
                continue
            for n3, _, shape, _ in _pb_fields(tensor):
                if n3 != 2:
                    continue
                for n4, _, dim, _ in _pb_fields(shape):
                    if n4 == 1:
                        fs = {f[0]: f[2] for f in _pb_fields(dim)}
                        dims.append(fs.get(1) if isinstance(fs.get(1), int) else None)
    return dims


def _with_dims(value_info, make_dim):
    """value_info whose k-th dim is replaced by make_dim(k) (Dimension bytes; None keeps it)."""
    counter = [0]

    def shape_fn(shape):
        out = []
        for n, _, dim, raw in _pb_fields(shape):
            if n == 1:
                new = make_dim(counter[0])
                counter[0] += 1
                out.append(raw if new is None else _len_field(1, new))
            else:
                out.append(raw)
        return b"".join(bytes(p) for p in out)

    return _edit(value_info, 2, lambda typ: _edit(typ, 1, lambda t: _edit(t, 2, shape_fn)))


def onnx_with_input_hw(model_bytes, input_hw, layout="nchw"):
    """ONNX model bytes whose first image input ([N, C, H, W], or [N, H, W, C] for layout
    "nhwc") declares input_hw = (height, width) and whose outputs declare free sizes (their cell
    counts follow the input). Raises ValueError when the model has no 4-d input."""
    height, width = int(input_hw[0]), int(input_hw[1])
    h_axis, w_axis = (1, 2) if layout == "nhwc" else (2, 3)
    if height <= 0 or width <= 0:
        raise ValueError("input size must be positive, got %dx%d" % (width, height))
    done = [False]

    def input_fn(value_info):
        if done[0] or len(_dims(value_info)) != 4:
            return None
        done[0] = True
        return _with_dims(value_info, lambda k: _varint(1 << 3) + _varint(height) if k == h_axis else
                          _varint(1 << 3) + _varint(width) if k == w_axis else None)

    def output_fn(value_info):
        return _with_dims(value_info, lambda k: _len_field(2, b"out_dim%d" % k))

    def graph_fn(graph):
        return _edit(_edit(graph, 11, input_fn), 12, output_fn)

    result = _edit(memoryview(model_bytes), 7, graph_fn)
    if not done[0]:
        raise ValueError("the model has no [N, C, H, W] image input")
    return result


def onnx_input_dims(model_bytes):
    """[(dims of each graph input)] as declared in ONNX model bytes (None for a free size)."""
    out = []
    for n, _, graph, _ in _pb_fields(memoryview(model_bytes)):
        if n == 7:
            out += [_dims(v) for n2, _, v, _ in _pb_fields(graph) if n2 == 11]
    return out


# --- letterbox geometry --------------------------------------------------------------------------

def size_wh(size):
    """(width, height) of a size given as S (a square) or (width, height)."""
    if isinstance(size, (int, np.integer)):
        return int(size), int(size)
    w, h = size
    return int(w), int(h)


def letterbox_params(image_w_px, image_h_px, size):
    """(scale, pad_x_px, pad_y_px, resized_w_px, resized_h_px) that fit an image of
    image_w_px x image_h_px into size (int, or (width, height)) keeping its aspect ratio,
    centred."""
    out_w, out_h = size_wh(size)
    if image_w_px <= 0 or image_h_px <= 0:
        raise ValueError("cannot letterbox an empty image (%dx%d)" % (image_w_px, image_h_px))
    scale = min(out_w / float(image_w_px), out_h / float(image_h_px))
    new_w = max(1, min(out_w, int(round(image_w_px * scale))))
    new_h = max(1, min(out_h, int(round(image_h_px * scale))))
    pad_x = (out_w - new_w) // 2
    pad_y = (out_h - new_h) // 2
    return scale, pad_x, pad_y, new_w, new_h


def letterbox(image, size, pad_value=0, interpolation=None):
    """Resizes image (h, w[, c]) to fit size (int, or (width, height)) keeping its aspect ratio
    and pads the borders with pad_value, centred.

    Returns (padded, scale, pad_x_px, pad_y_px): a pixel (x, y) of the input lands at
    (x * scale + pad_x_px, y * scale + pad_y_px) in the padded image.
    """
    import cv2  # local: only the image path needs OpenCV

    if image is None or image.ndim < 2 or image.shape[0] == 0 or image.shape[1] == 0:
        raise ValueError("cannot letterbox an empty image")
    h, w = image.shape[:2]
    out_w, out_h = size_wh(size)
    scale, pad_x, pad_y, new_w, new_h = letterbox_params(w, h, (out_w, out_h))
    if interpolation is None:
        interpolation = cv2.INTER_AREA if scale < 1.0 else cv2.INTER_LINEAR
    resized = image if (new_w, new_h) == (w, h) else cv2.resize(image, (new_w, new_h), interpolation=interpolation)
    if resized.ndim == 2 and image.ndim == 3:  # cv2 drops a trailing channel axis of size 1
        resized = resized[:, :, None]
    shape = (out_h, out_w) + image.shape[2:]
    padded = np.full(shape, pad_value, dtype=image.dtype)
    padded[pad_y:pad_y + new_h, pad_x:pad_x + new_w] = resized
    return padded, scale, pad_x, pad_y


def unletterbox_boxes(boxes_xyxy, scale, pad_x, pad_y, image_size=None):
    """Maps boxes (N, 4) of x1, y1, x2, y2 in letterboxed pixels back to input-image pixels.

    image_size: (width, height) of the input image; when given, boxes are clipped to it.
    Returns a new float64 array (N, 4).
    """
    boxes = np.array(boxes_xyxy, dtype=np.float64).reshape(-1, 4)
    boxes[:, [0, 2]] = (boxes[:, [0, 2]] - pad_x) / scale
    boxes[:, [1, 3]] = (boxes[:, [1, 3]] - pad_y) / scale
    if image_size is not None:
        w, h = image_size
        boxes[:, [0, 2]] = np.clip(boxes[:, [0, 2]], 0.0, float(w))
        boxes[:, [1, 3]] = np.clip(boxes[:, [1, 3]], 0.0, float(h))
    return boxes


def unletterbox_points(points_xy, scale, pad_x, pad_y):
    """Maps points (N, 2) of x, y in letterboxed pixels back to input-image pixels."""
    pts = np.array(points_xy, dtype=np.float64).reshape(-1, 2)
    pts[:, 0] = (pts[:, 0] - pad_x) / scale
    pts[:, 1] = (pts[:, 1] - pad_y) / scale
    return pts
