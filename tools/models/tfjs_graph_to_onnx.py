#!/usr/bin/env python3
"""Converts a TensorFlow.js graph model (model.json + weight shards) to ONNX.

Runs in a throwaway virtualenv with tensorflow-cpu, tf2onnx and onnx (tools/models/convert_models.sh
makes one under /tmp); nothing here is needed at run time by the workspace.

Steps:
  1. TF.js JSON -> tf.GraphDef: the topology is a GraphDef in protobuf-JSON form; Const nodes get
     their values from the weight shards. TF.js stores float32 weights as float16 ("quantization":
     {"dtype": "float16"}) or as affine uint8/uint16, and int64 constants as int32: they are
     decoded and cast back to the dtype the node declares.
  2. TF.js-only fused ops are split into ops TensorFlow and tf2onnx know:
     _FusedConv2D / FusedDepthwiseConv2dNative / _FusedMatMul -> Conv2D | DepthwiseConv2dNative |
     MatMul, then BiasAdd, then the activation (Relu, Relu6, Elu, Sigmoid, Tanh, LeakyRelu, Prelu).
  3. The GraphDef is checked by running it in TensorFlow, converted with tf2onnx (opset 13), the
     inputs/outputs renamed, internal names made positional (so the file is byte-reproducible),
     and the ONNX model is run with onnxruntime if available (else
     onnx.reference is skipped) against TensorFlow on a random input; the largest difference is
     printed.

Usage:
  python tfjs_graph_to_onnx.py MODEL.json OUT.onnx [--rename-inputs a,b] [--rename-outputs x,y]
         [--outputs Identity:0,...] [--fix-input-shape input:1,256,256,3]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

# TF.js dtype strings -> numpy
_JS_DTYPES = {"float32": np.float32, "int32": np.int32, "bool": np.bool_, "float16": np.float16,
              "uint8": np.uint8, "uint16": np.uint16, "string": None, "complex64": np.complex64}

_ACTIVATIONS = {"Relu", "Relu6", "Elu", "Sigmoid", "Tanh", "LeakyRelu", "Prelu"}


def read_weights(model_dir, manifest):
    """Returns {weight name: numpy array (the dtype the weight was before TF.js stored it)}."""
    weights = {}
    for group in manifest:
        blob = b"".join(open(os.path.join(model_dir, p), "rb").read() for p in group["paths"])
        offset = 0
        for spec in group["weights"]:
            shape = [int(d) for d in spec["shape"]]
            count = int(np.prod(shape)) if shape else 1
            quant = spec.get("quantization")
            if spec["dtype"] == "string":
                raise NotImplementedError("string weights are not supported (%s)" % spec["name"])
            if quant:
                stored = _JS_DTYPES[quant["dtype"]]
                nbytes = count * np.dtype(stored).itemsize
                raw = np.frombuffer(blob, dtype=stored, count=count, offset=offset)
                if quant["dtype"] == "float16":
                    values = raw.astype(np.float32)
                else:  # affine uint8/uint16 quantisation: value = q * scale + min
                    values = raw.astype(np.float32) * float(quant["scale"]) + float(quant["min"])
                original = _JS_DTYPES[quant.get("original_dtype", spec["dtype"])]
                values = values.astype(original)
            else:
                dtype = _JS_DTYPES[spec["dtype"]]
                nbytes = count * np.dtype(dtype).itemsize
                values = np.frombuffer(blob, dtype=dtype, count=count, offset=offset).copy()
            offset += nbytes
            weights[spec["name"]] = values.reshape(shape)
        if offset != len(blob):
            raise ValueError("weight group %s: read %d of %d bytes" % (group["paths"], offset, len(blob)))
    return weights


def _decode_fused_ops(node):
    ops = node.attr["fused_ops"].list.s
    return [o.decode() if isinstance(o, bytes) else o for o in ops]


def split_fused_ops(graph_def, tf):
    """Replaces TF.js fused convolution / matmul nodes by their component ops, in place."""
    from tensorflow.core.framework import node_def_pb2

    base_op = {"_FusedConv2D": "Conv2D", "FusedDepthwiseConv2dNative": "DepthwiseConv2dNative",
               "_FusedDepthwiseConv2dNative": "DepthwiseConv2dNative", "_FusedMatMul": "MatMul"}
    out_nodes = []
    split = 0
    for node in graph_def.node:
        if node.op not in base_op:
            out_nodes.append(node)
            continue
        split += 1
        fused = _decode_fused_ops(node)
        data_inputs = [i for i in node.input if not i.startswith("^")]
        control = [i for i in node.input if i.startswith("^")]
        extra = data_inputs[2:]  # bias, then prelu alpha (TF.js order)
        base = node_def_pb2.NodeDef(name=node.name + "/base", op=base_op[node.op],
                                    input=data_inputs[:2] + control, device=node.device)
        keep = {"Conv2D": ("T", "strides", "padding", "explicit_paddings", "data_format", "dilations",
                           "use_cudnn_on_gpu"),
                "DepthwiseConv2dNative": ("T", "strides", "padding", "explicit_paddings", "data_format",
                                          "dilations"),
                "MatMul": ("T", "transpose_a", "transpose_b")}[base.op]
        for key in keep:
            if key in node.attr:
                base.attr[key].CopyFrom(node.attr[key])
        if base.op == "DepthwiseConv2dNative" and base.attr["padding"].s == b"EXPLICIT":
            pass  # explicit_paddings kept above
        elif "explicit_paddings" in base.attr and not base.attr["explicit_paddings"].list.i:
            del base.attr["explicit_paddings"]
        chain = [base]
        current = base.name
        for op in fused:
            if op == "BiasAdd":
                bias = node_def_pb2.NodeDef(name=node.name + "/bias", op="BiasAdd", input=[current, extra.pop(0)])
                bias.attr["T"].CopyFrom(node.attr["T"])
                if "data_format" in node.attr:
                    bias.attr["data_format"].CopyFrom(node.attr["data_format"])
                chain.append(bias)
                current = bias.name
            elif op in _ACTIVATIONS:
                act_inputs = [current]
                if op == "Prelu":
                    # Prelu(x) = max(x, 0) + alpha * min(x, 0): TF has no Prelu op, spell it out.
                    alpha = extra.pop(0)
                    pos = node_def_pb2.NodeDef(name=node.name + "/prelu_pos", op="Relu", input=[current])
                    neg_in = node_def_pb2.NodeDef(name=node.name + "/prelu_negx", op="Neg", input=[current])
                    neg_relu = node_def_pb2.NodeDef(name=node.name + "/prelu_negrelu", op="Relu",
                                                    input=[neg_in.name])
                    scaled = node_def_pb2.NodeDef(name=node.name + "/prelu_scaled", op="Mul",
                                                  input=[alpha, neg_relu.name])
                    for n in (pos, neg_in, neg_relu, scaled):
                        n.attr["T"].CopyFrom(node.attr["T"])
                    act = node_def_pb2.NodeDef(name=node.name, op="Sub", input=[pos.name, scaled.name])
                    act.attr["T"].CopyFrom(node.attr["T"])
                    chain.extend([pos, neg_in, neg_relu, scaled, act])
                else:
                    act = node_def_pb2.NodeDef(name=node.name + "/act", op=op, input=act_inputs)
                    act.attr["T"].CopyFrom(node.attr["T"])
                    if op == "LeakyRelu":
                        alpha = node.attr["leakyrelu_alpha"].f if "leakyrelu_alpha" in node.attr else 0.2
                        act.attr["alpha"].f = alpha
                    chain.append(act)
                current = chain[-1].name
            else:
                raise NotImplementedError("fused op %s in %s is not supported" % (op, node.name))
        # The last node of the chain takes the fused node's name so its consumers still find it.
        chain[-1].name = node.name
        out_nodes.extend(chain)
    del graph_def.node[:]
    graph_def.node.extend(out_nodes)
    return split


def build_graph_def(model_json_path):
    import tensorflow as tf
    from google.protobuf import json_format

    with open(model_json_path) as f:
        model = json.load(f)
    topology = dict(model["modelTopology"])
    topology.pop("library", None) if not topology.get("library") else None
    graph_def = tf.compat.v1.GraphDef()
    json_format.ParseDict(topology, graph_def, ignore_unknown_fields=True)
    weights = read_weights(os.path.dirname(os.path.abspath(model_json_path)), model["weightsManifest"])
    filled = 0
    for node in graph_def.node:
        if node.op == "Const" and node.name in weights:
            declared = tf.dtypes.as_dtype(node.attr["dtype"].type).as_numpy_dtype
            value = weights[node.name].astype(declared)  # int32-stored int64 constants, float16 weights
            node.attr["value"].tensor.CopyFrom(tf.make_tensor_proto(value, shape=value.shape))
            filled += 1
    missing = [n.name for n in graph_def.node if n.op == "Const" and n.name not in weights
               and not n.attr["value"].tensor.ByteSize()]
    split = split_fused_ops(graph_def, tf)
    print("graph: %d nodes, %d constants filled from the shards, %d fused ops split, %d constants "
          "without weights %s" % (len(graph_def.node), filled, split, len(missing), missing[:5]))
    return model, graph_def


def canonicalize_names(onnx_model):
    """Renames nodes and internal tensors by their position in the graph, in place.

    tf2onnx names the constants it creates or deduplicates after whichever twin it met first,
    and that order changes from run to run; with positional names two conversions of the same
    model give byte-identical files, so the committed checksum can be reproduced.
    """
    graph = onnx_model.graph
    keep = {v.name for v in graph.input} | {v.name for v in graph.output}
    mapping = {}

    def rename(name):
        if not name or name in keep:
            return name
        if name not in mapping:
            mapping[name] = "t%d" % len(mapping)
        return mapping[name]

    init_by_name = {t.name: t for t in graph.initializer}
    for i, node in enumerate(graph.node):
        node.name = "%s_%d" % (node.op_type, i)
        for j, name in enumerate(node.input):
            node.input[j] = rename(name)
        for j, name in enumerate(node.output):
            node.output[j] = rename(name)
    inits = []
    for name, tensor in init_by_name.items():
        tensor.name = rename(name)
        inits.append(tensor)
    inits.sort(key=lambda t: int(t.name[1:]) if t.name.startswith("t") and t.name[1:].isdigit() else -1)
    del graph.initializer[:]
    graph.initializer.extend(inits)
    del graph.value_info[:]
    onnx_model.doc_string = ""
    graph.doc_string = ""  # tf2onnx writes the temp path of the GraphDef here
    return len(mapping)


def signature_names(model, kind):
    return [spec["name"] for spec in model.get("signature", {}).get(kind, {}).values()]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("model_json")
    ap.add_argument("out_onnx")
    ap.add_argument("--outputs", help="comma-separated TF tensor names (default: the model signature, sorted)")
    ap.add_argument("--rename-inputs", help="comma-separated ONNX input names")
    ap.add_argument("--rename-outputs", help="comma-separated ONNX output names (same order as --outputs)")
    ap.add_argument("--check-shape", action="append", default=[],
                    help="input shape for the TF/ONNX comparison, e.g. 1,3,416,416 (repeat per input)")
    ap.add_argument("--opset", type=int, default=13)
    args = ap.parse_args(argv)

    import tensorflow as tf

    model, graph_def = build_graph_def(args.model_json)
    inputs = [n.name + ":0" for n in graph_def.node if n.op == "Placeholder"]
    outputs = args.outputs.split(",") if args.outputs else sorted(signature_names(model, "outputs"))
    print("inputs %s outputs %s" % (inputs, outputs))

    # Check the GraphDef runs in TensorFlow, keep its answer to compare the ONNX model with.
    rng = np.random.default_rng(0)
    feeds = {}
    graph = tf.Graph()
    with graph.as_default():
        tf.compat.v1.import_graph_def(graph_def, name="")
    for i, name in enumerate(inputs):
        t = graph.get_tensor_by_name(name)
        shape = [int(s) for s in args.check_shape[i].split(",")] if i < len(args.check_shape) else \
            [d if d is not None and d > 0 else 1 for d in t.shape.as_list()]
        if t.dtype.is_floating:
            feeds[name] = rng.standard_normal(shape).astype(t.dtype.as_numpy_dtype)
        else:
            feeds[name] = rng.integers(0, 255, size=shape).astype(t.dtype.as_numpy_dtype)
    with tf.compat.v1.Session(graph=graph) as sess:
        tf_out = sess.run(outputs, feed_dict=feeds)
    print("TensorFlow ran the graph: output shapes %s" % [o.shape for o in tf_out])

    work = tempfile.mkdtemp(prefix="tfjs2onnx_")
    pb_path = os.path.join(work, "model.pb")
    with open(pb_path, "wb") as f:
        f.write(graph_def.SerializeToString())
    cmd = [sys.executable, "-m", "tf2onnx.convert", "--graphdef", pb_path, "--output", args.out_onnx,
           "--inputs", ",".join(inputs), "--outputs", ",".join(outputs), "--opset", str(args.opset)]
    if args.rename_inputs:
        cmd += ["--rename-inputs", args.rename_inputs]
    if args.rename_outputs:
        cmd += ["--rename-outputs", args.rename_outputs]
    print("running: %s" % " ".join(cmd))
    subprocess.run(cmd, check=True)

    import onnx
    onnx_model = onnx.load(args.out_onnx)
    renamed = canonicalize_names(onnx_model)
    onnx_model.graph.doc_string = "converted from TF.js %s by tools/models/tfjs_graph_to_onnx.py" % (
        os.path.basename(args.model_json))
    onnx.checker.check_model(onnx_model)
    onnx.save(onnx_model, args.out_onnx)
    print("canonical names given to %d tensors" % renamed)
    in_names = [i.name for i in onnx_model.graph.input]
    out_names = [o.name for o in onnx_model.graph.output]
    try:
        import onnxruntime as ort
    except ImportError:
        print("onnxruntime not installed here: ONNX vs TensorFlow comparison skipped")
        return 0
    sess = ort.InferenceSession(args.out_onnx, providers=["CPUExecutionProvider"])
    onnx_out = sess.run(out_names, {n: feeds[t] for n, t in zip(in_names, inputs)})
    worst = max(float(np.max(np.abs(a.astype(np.float64) - b.astype(np.float64)))) if a.size else 0.0
                for a, b in zip(onnx_out, tf_out))
    print("ONNX inputs %s outputs %s; max |ONNX - TensorFlow| on a random input: %.3g" % (
        [(i.name, [d.dim_value or d.dim_param for d in i.type.tensor_type.shape.dim]) for i in onnx_model.graph.input],
        [(o.name, [d.dim_value or d.dim_param for d in o.type.tensor_type.shape.dim]) for o in onnx_model.graph.output],
        worst))
    if worst > 1e-2:
        print("ERROR: the ONNX model disagrees with TensorFlow")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
