#!/usr/bin/env python3
"""Benchmark of the Image <-> numpy conversion, per 640x480 frame: morbot_common.image_codec
(cv_bridge plus its checks) against plain numpy (frombuffer/reshape/copy, which is what a
hand-written codec does at best).

Cases: decode bgr8 -> BGR, decode rgb8 -> BGR, decode mono8 -> BGR, encode BGR -> bgr8.
The two sides run alternately, frame after frame, so that machine load hits both alike; the
figures are medians and p95 in ms, and the extra cost of image_codec (median difference).
The workspace accepts image_codec while that extra cost stays under 1 ms per frame.

Run: source tools/env.sh && python3 benchmarks/bench_image_codec.py [--frames 400]
"""
import argparse
import time

import numpy as np

from benchlib import H, W, nearest_rank_percentile
from morbot_common.image_codec import array_to_image, image_to_bgr

BUDGET_MS = 1.0


def numpy_decode(msg):
    """Plain numpy decoding of a packed 8-bit message to a BGR copy."""
    channels = {"bgr8": 3, "rgb8": 3, "mono8": 1}[msg.encoding]
    arr = np.frombuffer(msg.data, np.uint8).reshape(msg.height, msg.width, channels)
    if msg.encoding == "rgb8":
        arr = arr[:, :, ::-1]
    elif channels == 1:
        arr = np.repeat(arr, 3, axis=2)
    return np.ascontiguousarray(arr)


def numpy_encode(arr, msg_type):
    msg = msg_type()
    msg.height, msg.width = arr.shape[:2]
    msg.encoding, msg.step = "bgr8", arr.shape[1] * 3
    msg.data = np.ascontiguousarray(arr).tobytes()
    return msg


def timed_ms(fn, arg):
    t0 = time.perf_counter()
    fn(arg)
    return (time.perf_counter() - t0) * 1e3


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=400)
    args = ap.parse_args()
    from sensor_msgs.msg import Image

    rng = np.random.default_rng(0)
    bgr = rng.integers(0, 255, size=(H, W, 3), dtype=np.uint8)
    cases = [
        ("decode bgr8", lambda m: image_to_bgr(m), numpy_decode, array_to_image(bgr)),
        ("decode rgb8", lambda m: image_to_bgr(m), numpy_decode,
         array_to_image(np.ascontiguousarray(bgr[:, :, ::-1]), encoding="rgb8")),
        ("decode mono8", lambda m: image_to_bgr(m), numpy_decode, array_to_image(bgr[:, :, 1].copy())),
        ("encode bgr8", array_to_image, lambda a: numpy_encode(a, Image), bgr),
    ]
    print("Image <-> numpy, %dx%d frames, %d runs per case (ms per frame)" % (W, H, args.frames))
    print("%-13s %22s %22s %14s" % ("case", "image_codec p50 / p95", "plain numpy p50 / p95", "extra p50"))
    worst = 0.0
    for name, ours, ref, data in cases:
        assert np.array_equal(image_to_bgr(ours(data) if name.startswith("encode") else data),
                              numpy_decode(ref(data) if name.startswith("encode") else data))
        a, b = [], []
        for _ in range(args.frames):
            a.append(timed_ms(ours, data))
            b.append(timed_ms(ref, data))
        pa, pb = nearest_rank_percentile(a, 50), nearest_rank_percentile(b, 50)
        worst = max(worst, pa - pb)
        print("%-13s %10.3f / %-10.3f %10.3f / %-10.3f %+11.3f" % (
            name, pa, nearest_rank_percentile(a, 95), pb, nearest_rank_percentile(b, 95), pa - pb))
    verdict = "within" if worst <= BUDGET_MS else "OVER"
    print("largest extra cost of image_codec: %.3f ms per frame (%s the %.1f ms budget)"
          % (worst, verdict, BUDGET_MS))


if __name__ == "__main__":
    main()
