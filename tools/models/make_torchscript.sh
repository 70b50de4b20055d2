#!/usr/bin/env bash
# Makes a TorchScript copy of an ONNX model (e.g. the shipped NanoDet) for the torch backend:
#   tools/models/make_torchscript.sh src/detectnet/models/nanodet.onnx /tmp/nanodet.pt
# The `onnx` parser goes into a temporary folder for this run only (the workspace does not need
# it); torch and onnxruntime come from the workspace virtualenv. Then e.g.
#   roslaunch detectnet detectnet.launch model_path:=/tmp/nanodet.pt
#   python3 benchmarks/bench_detectnet.py --torchscript /tmp/nanodet.pt
set -eo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
[[ $# -eq 2 ]] || { echo "usage: $0 MODEL.onnx OUT.pt" >&2; exit 2; }
LIB="$(mktemp -d /tmp/morbot_onnx_lib_XXXXXX)"
trap 'rm -rf "$LIB"' EXIT
PY="$ROOT/.venv/bin/python3"
"$PY" -m pip install -q --disable-pip-version-check --no-deps --target "$LIB" onnx==1.17.0
PYTHONPATH="$LIB${PYTHONPATH:+:$PYTHONPATH}" "$PY" "$ROOT/tools/models/onnx_to_torchscript.py" "$1" "$2"
