#!/usr/bin/env python3
"""Times the contour / polygon peers of neusoga-scalespace and neusoga-pipeline on the masks of
`benches/benches/scalespace.rs` (blob and thin at 1024², seed 1) and of
`benches/benches/pipeline.rs` (a wavy blob with two holes and thin strokes at 1024², potrace CLI
only: the pipeline goal is stated against the CLI).

Not run in CI. Needs numpy; optional: opencv-python-headless (findContours, approxPolyDP) and the
potrace C library and CLI (Debian: `apt-get install potrace libpotrace-dev`). Missing peers are
skipped with a note. Example:

    python3 -m venv /tmp/peers && /tmp/peers/bin/pip install numpy opencv-python-headless
    /tmp/peers/bin/python benches/peers_scalespace.py

Printed: median wall time over the repetitions (one thread for OpenCV), in ms. Compare with
`cargo bench -p neusoga-benches --bench scalespace` (trace, abstract_mask) and
`--bench pipeline` (mask → model).
"""

import ctypes
import ctypes.util
import math
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from peers_edt import blob, thin  # noqa: E402  (same generators as neusoga_benches::masks)


def median_ms(fn, reps):
    fn()
    out = []
    for _ in range(reps):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return statistics.median(out) * 1e3


def wobbly(n):
    """The 10 000-point closed curve of the Rust benches."""
    t = np.arange(n) / n * math.tau
    r = 1500.0 + 60.0 * np.sin(7.0 * t) + 15.0 * np.cos(53.0 * t) + 3.0 * np.sin(611.0 * t)
    return np.stack([r * np.cos(t), r * np.sin(t)], axis=1)


class PotraceBitmap(ctypes.Structure):
    _fields_ = [
        ("w", ctypes.c_int),
        ("h", ctypes.c_int),
        ("dy", ctypes.c_int),
        ("map", ctypes.POINTER(ctypes.c_ulong)),
    ]


def potrace_lib():
    name = ctypes.util.find_library("potrace")
    if not name:
        return None
    lib = ctypes.CDLL(name)
    lib.potrace_param_default.restype = ctypes.c_void_p
    lib.potrace_trace.restype = ctypes.c_void_p
    lib.potrace_trace.argtypes = [ctypes.c_void_p, ctypes.POINTER(PotraceBitmap)]
    lib.potrace_state_free.argtypes = [ctypes.c_void_p]
    lib.potrace_param_free.argtypes = [ctypes.c_void_p]
    return lib


def potrace_bitmap(m):
    """potrace's bitmap: 64-bit words, the leftmost pixel in the most significant bit."""
    h, w = m.shape
    words = (w + 63) // 64
    padded = np.zeros((h, words * 64), dtype=bool)
    padded[:, :w] = m
    be = np.packbits(padded, axis=1).view(">u8")
    arr = np.ascontiguousarray(be.astype(np.uint64))
    bm = PotraceBitmap(w, h, words, arr.ctypes.data_as(ctypes.POINTER(ctypes.c_ulong)))
    return bm, arr


def pipeline_blob(n):
    """`benches/benches/pipeline.rs` `blob`: a wavy disc with two holes."""
    c = n / 2.0
    r, col = np.mgrid[0:n, 0:n].astype(float)
    x, y = col + 0.5 - c, r + 0.5 - c
    a = np.arctan2(y, x)
    rad = np.sqrt(x * x + y * y)
    edge = 0.38 * n * (1.0 + 0.08 * np.sin(5.0 * a) + 0.03 * np.cos(13.0 * a))
    h1 = np.sqrt((x - 0.12 * n) ** 2 + y * y) < 0.06 * n
    h2 = np.sqrt((x + 0.15 * n) ** 2 + (y - 0.1 * n) ** 2) < 0.04 * n
    return (rad < edge) & ~h1 & ~h2


def pipeline_strokes(n):
    """`benches/benches/pipeline.rs` `strokes`: a grid of 3-px lines and diagonals."""
    r, c = np.mgrid[0:n, 0:n]
    m = 0.1 * n
    inside = (c > m) & (r > m) & (c < n - m) & (r < n - m)
    lines = (r % 64 < 3) | (c % 64 < 3) | ((r + c) % 181 < 3) | ((r + 2 * n - c) % 233 < 3)
    return inside & lines


def main():
    masks = [("blob", blob(1024, 1024, 1)), ("thin", thin(1024, 1024, 1))]
    pipeline_masks = [("pipeline blob", pipeline_blob(1024)), ("pipeline strokes", pipeline_strokes(1024))]
    reps = 41
    try:
        import cv2

        cv2.setNumThreads(1)
        for name, m in masks:
            u8 = m.astype(np.uint8)
            t = median_ms(lambda: cv2.findContours(u8, cv2.RETR_TREE, cv2.CHAIN_APPROX_NONE), reps)
            cs, _ = cv2.findContours(u8, cv2.RETR_TREE, cv2.CHAIN_APPROX_NONE)
            pts = sum(len(c) for c in cs)
            print(f"opencv {cv2.__version__} findContours TREE/NONE {name} 1024²: {t:.3f} ms ({len(cs)} rings, {pts} points)")
        ring = wobbly(10_000).astype(np.float32).reshape(-1, 1, 2)
        for eps in (0.8, 2.0):
            t = median_ms(lambda: cv2.approxPolyDP(ring, eps, True), reps)
            print(f"opencv approxPolyDP 10k wobbly eps {eps}: {t:.3f} ms")
    except ImportError:
        print("# opencv-python-headless not installed: skipped")

    lib = potrace_lib()
    if lib is None:
        print("# libpotrace not found: in-process potrace skipped")
    else:
        for name, m in masks:
            bm, keep = potrace_bitmap(m)

            def run():
                param = lib.potrace_param_default()
                st = lib.potrace_trace(param, ctypes.byref(bm))
                lib.potrace_state_free(st)
                lib.potrace_param_free(param)

            t = median_ms(run, 21)
            print(f"potrace library (default: turdsize 2, alphamax 1, opticurve) {name} 1024²: {t:.3f} ms")
            del keep
    exe = shutil.which("potrace")
    if exe is None:
        print("# potrace CLI not found: skipped")
    else:
        with tempfile.TemporaryDirectory() as d:
            for name, m in masks + pipeline_masks:
                pbm = os.path.join(d, f"{name.replace(' ', '_')}.pbm")
                with open(pbm, "wb") as f:
                    f.write(b"P4\n1024 1024\n")
                    f.write(np.packbits(m, axis=1).tobytes())
                out = os.path.join(d, f"{name.replace(' ', '_')}.svg")
                t = median_ms(lambda: subprocess.run([exe, "-s", pbm, "-o", out], check=True), 21)
                print(f"potrace CLI -s (SVG) {name} 1024²: {t:.3f} ms (process start included)")


if __name__ == "__main__":
    main()
