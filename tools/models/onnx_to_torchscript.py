#!/usr/bin/env python3
"""Turns a small ONNX vision model (plain convolutional graphs such as the shipped NanoDet) into
TorchScript, to compare the torch backend with onnxruntime on the same network.

It interprets the ONNX graph node by node with torch operations, traces that with torch.jit.trace
and checks the TorchScript against onnxruntime on a random input (max abs difference printed).
Supported ops: Conv, Pad (constant), LeakyRelu, Relu, Clip, Sigmoid, Add, Mul, Concat, Reshape,
Transpose, Resize (linear/nearest by scales), MaxPool, Split. Anything else is refused by name.

Needs the `onnx` package for parsing, which the workspace does not install; use
tools/models/make_torchscript.sh, which puts it in a temporary folder for one run:
    tools/models/make_torchscript.sh src/detectnet/models/nanodet.onnx /tmp/nanodet.pt
"""
import argparse
import sys

import numpy as np


def _attrs(node):
    import onnx
    return {a.name: onnx.helper.get_attribute_value(a) for a in node.attribute}


def build_module(onnx_path):
    import onnx
    import torch
    import torch.nn.functional as F
    from onnx import numpy_helper

    model = onnx.load(onnx_path)
    graph = model.graph
    consts = {t.name: numpy_helper.to_array(t) for t in graph.initializer}
    for node in graph.node:  # Constant nodes are initializers too
        if node.op_type == "Constant":
            consts[node.output[0]] = numpy_helper.to_array(_attrs(node)["value"])
    input_names = [i.name for i in graph.input if i.name not in consts]
    output_names = [o.name for o in graph.output]
    supported = {"Conv", "Pad", "LeakyRelu", "Relu", "Clip", "Sigmoid", "Add", "Mul", "Concat", "Reshape",
                 "Transpose", "Resize", "MaxPool", "Split", "Constant"}
    unknown = sorted({n.op_type for n in graph.node} - supported)
    if unknown:
        raise NotImplementedError("ONNX ops not supported by this converter: %s" % ", ".join(unknown))

    class OnnxGraph(torch.nn.Module):
        def __init__(self):
            super().__init__()
            self.params = torch.nn.ParameterDict()
            self._names = {}
            for i, (name, value) in enumerate(consts.items()):
                if value.dtype.kind == "f" and value.ndim >= 1 and value.size > 16:
                    key = "w%d" % i  # weights as parameters: torch keeps them in the archive
                    self.params[key] = torch.nn.Parameter(torch.from_numpy(value.copy()), requires_grad=False)
                    self._names[name] = key

        def forward(self, x):
            env = {input_names[0]: x}

            def get(name):
                if name in env:
                    return env[name]
                if name in self._names:
                    return self.params[self._names[name]]
                return torch.from_numpy(np.array(consts[name], copy=True))

            for node in graph.node:
                op, a = node.op_type, _attrs(node)
                if op == "Constant":
                    continue
                ins = [n for n in node.input]
                if op == "Conv":
                    w = get(ins[1])
                    b = get(ins[2]) if len(ins) > 2 and ins[2] else None
                    pads = a.get("pads", [0, 0, 0, 0])
                    y = get(ins[0])
                    if pads[0] != pads[2] or pads[1] != pads[3]:
                        y = F.pad(y, [pads[1], pads[3], pads[0], pads[2]])
                        pads = [0, 0, 0, 0]
                    out = F.conv2d(y, w, b, stride=a.get("strides", [1, 1]), padding=(pads[0], pads[1]),
                                   dilation=a.get("dilations", [1, 1]), groups=a.get("group", 1))
                elif op == "Pad":
                    p = [int(v) for v in consts[ins[1]]]
                    value = float(consts[ins[2]]) if len(ins) > 2 and ins[2] else 0.0
                    n = len(p) // 2
                    torch_pad = []
                    for dim in reversed(range(n)):  # torch: last dimension first
                        torch_pad += [p[dim], p[dim + n]]
                    out = F.pad(get(ins[0]), torch_pad, value=value)
                elif op == "LeakyRelu":
                    out = F.leaky_relu(get(ins[0]), a.get("alpha", 0.01))
                elif op == "Relu":
                    out = F.relu(get(ins[0]))
                elif op == "Clip":
                    lo = float(consts[ins[1]]) if len(ins) > 1 and ins[1] else None
                    hi = float(consts[ins[2]]) if len(ins) > 2 and ins[2] else None
                    out = torch.clamp(get(ins[0]), lo, hi)
                elif op == "Sigmoid":
                    out = torch.sigmoid(get(ins[0]))
                elif op == "Add":
                    out = get(ins[0]) + get(ins[1])
                elif op == "Mul":
                    out = get(ins[0]) * get(ins[1])
                elif op == "Concat":
                    out = torch.cat([get(i) for i in ins], dim=a["axis"])
                elif op == "Reshape":
                    shape = [int(v) for v in consts[ins[1]]]
                    src = get(ins[0])
                    shape = [src.shape[i] if s == 0 else s for i, s in enumerate(shape)]
                    out = src.reshape(shape)
                elif op == "Transpose":
                    out = get(ins[0]).permute(*a["perm"])
                elif op == "Resize":
                    scales = [float(v) for v in consts[ins[2]]] if len(ins) > 2 and ins[2] else None
                    if not scales or scales[:2] != [1.0, 1.0]:
                        raise NotImplementedError("Resize %s needs scales on H and W only" % node.name)
                    mode = a.get("mode", b"nearest").decode()
                    ctm = a.get("coordinate_transformation_mode", b"half_pixel").decode()
                    if mode == "linear":
                        out = F.interpolate(get(ins[0]), scale_factor=scales[2:], mode="bilinear",
                                            align_corners=(ctm == "align_corners"))
                    else:
                        out = F.interpolate(get(ins[0]), scale_factor=scales[2:], mode="nearest")
                elif op == "MaxPool":
                    pads = a.get("pads", [0, 0, 0, 0])
                    y = get(ins[0])
                    if any(pads):
                        y = F.pad(y, [pads[1], pads[3], pads[0], pads[2]], value=float("-inf"))
                    out = F.max_pool2d(y, a["kernel_shape"], a.get("strides", a["kernel_shape"]),
                                       ceil_mode=bool(a.get("ceil_mode", 0)))
                elif op == "Split":
                    sizes = [int(v) for v in consts[ins[1]]] if len(ins) > 1 and ins[1] else a.get("split")
                    parts = torch.split(get(ins[0]), sizes, dim=a.get("axis", 0))
                    for name, part in zip(node.output, parts):
                        env[name] = part
                    continue
                env[node.output[0]] = out
            return tuple(env[n] for n in output_names)

    return OnnxGraph().eval(), input_names, output_names, graph


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("onnx_path")
    ap.add_argument("out_path")
    args = ap.parse_args(argv)
    import torch

    module, input_names, output_names, graph = build_module(args.onnx_path)
    dims = [d.dim_value or 1 for d in graph.input[0].type.tensor_type.shape.dim]
    example = torch.from_numpy(np.random.default_rng(0).standard_normal(dims).astype(np.float32))
    with torch.inference_mode():
        traced = torch.jit.trace(module, (example,), check_trace=False)
    traced = torch.jit.freeze(traced.eval()) if hasattr(torch.jit, "freeze") else traced
    torch.jit.save(traced, args.out_path)
    import onnxruntime as ort
    sess = ort.InferenceSession(args.onnx_path, providers=["CPUExecutionProvider"])
    ref = sess.run(output_names, {input_names[0]: example.numpy()})
    with torch.inference_mode():
        got = [t.numpy() for t in torch.jit.load(args.out_path)(example)]
    worst = max(float(np.abs(a - b).max()) for a, b in zip(ref, got))
    print("TorchScript %s: inputs %s outputs %s; max |torch - onnxruntime| %.3g"
          % (args.out_path, input_names, output_names, worst))
    return 0 if worst < 1e-3 else 1


if __name__ == "__main__":
    sys.exit(main())
