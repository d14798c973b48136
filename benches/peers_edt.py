#!/usr/bin/env python3
"""Times the Python EDT peers on the masks of `benches/benches/edt.rs`, side by side.

Not run in CI. Needs any of: numpy (required), scipy, opencv-python-headless, edt (seung-lab);
missing peers are skipped with a note. Example:

    python3 -m venv /tmp/peers && /tmp/peers/bin/pip install numpy scipy opencv-python-headless edt
    /tmp/peers/bin/python benches/peers_edt.py            # all sizes
    /tmp/peers/bin/python benches/peers_edt.py 1024 4096  # chosen sizes

The masks are regenerated here with the same SplitMix64 generator and drawing rules as
`neusoga_benches::masks` (blob ~40 %, thin 3-px strokes ~3 %, thin complement ~97 %; seed 2024).
They match the Rust masks pixel for pixel except where a libm `sin`/`cos` differs in the last bit.

For every peer the script prints the median wall time and, for single-threaded runs, the median
CPU time of the calling thread (`time.thread_time`), which is far less sensitive to other load on
a shared machine. Compare with `NEUSOGA_EDT_CPU_TIME=1 cargo bench -p neusoga-benches --bench edt`,
which prints the same two figures for neusoga-edt.
"""

import math
import statistics
import sys
import time

import numpy as np

MASK64 = (1 << 64) - 1


class SplitMix64:
    def __init__(self, seed):
        self.state = seed & MASK64

    def next_u64(self):
        self.state = (self.state + 0x9E3779B97F4A7C15) & MASK64
        z = self.state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK64
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK64
        return z ^ (z >> 31)

    def next_f64(self):
        return (self.next_u64() >> 11) * (1.0 / (1 << 53))

    def range(self, lo, hi):
        return lo + (hi - lo) * self.next_f64()


def paint_disc(m, cy, cx, radius, value):
    nr, nc = m.shape
    if nr == 0 or nc == 0 or radius <= 0.0:
        return 0
    r0 = int(max(math.floor(cy - radius - 0.5), 0.0))
    r1 = int(min(max(math.ceil(cy + radius - 0.5), -1.0) + 1.0, float(nr)))
    rr = radius * radius
    changed = 0
    for r in range(r0, r1):
        dy = r + 0.5 - cy
        h2 = rr - dy * dy
        if h2 < 0.0:
            continue
        h = math.sqrt(h2)
        c0 = max(math.ceil(cx - h - 0.5), 0.0)
        c1 = min(math.floor(cx + h - 0.5), nc - 1.0)
        if c1 < c0:
            continue
        row = m[r, int(c0) : int(c1) + 1]
        changed += int(np.count_nonzero(row != value))
        row[:] = value
    return changed


def blob(nr, nc, seed):
    m = np.zeros((nr, nc), dtype=bool)
    total = nr * nc
    if total == 0:
        return m
    rng = SplitMix64(seed ^ 0xB10B000000000001)
    s = float(min(nr, nc))
    target = int(total * 0.40)
    filled = 0
    while filled < target:
        cy = rng.range(0.0, float(nr))
        cx = rng.range(0.0, float(nc))
        rad = max(rng.range(s / 40.0, s / 10.0), 1.0)
        filled += paint_disc(m, cy, cx, rad, True)
    n_holes = filled // 4000
    placed = tries = 0
    while placed < n_holes and tries < n_holes * 20 + 20:
        tries += 1
        r = rng.next_u64() % nr
        c = rng.next_u64() % nc
        if not m[r, c]:
            continue
        rad = rng.range(2.0, 5.0)
        paint_disc(m, r + 0.5, c + 0.5, rad, False)
        placed += 1
    return m


def thin(nr, nc, seed):
    m = np.zeros((nr, nc), dtype=bool)
    total = nr * nc
    if total == 0:
        return m
    rng = SplitMix64(seed ^ 0x7417000000000002)
    s = float(min(nr, nc))
    target = max(int(total * 0.03), 1)
    filled = 0
    guard = 0
    while filled < target and guard < 1_000_000:
        guard += 1
        y0 = rng.range(0.0, float(nr))
        x0 = rng.range(0.0, float(nc))
        ang = rng.range(0.0, math.tau)
        length = max(rng.range(s / 16.0, s / 4.0), 2.0)
        steps = math.ceil(length * 2.0)
        dy = math.sin(ang) * length / steps
        dx = math.cos(ang) * length / steps
        for k in range(steps + 1):
            y = y0 + dy * k
            x = x0 + dx * k
            if y < 0.0 or x < 0.0:
                continue
            r, c = int(y), int(x)
            sub = m[max(r - 1, 0) : min(r + 2, nr), max(c - 1, 0) : min(c + 2, nc)]
            filled += int(sub.size - np.count_nonzero(sub))
            sub[:] = True
    return m


def thin_complement(nr, nc, seed):
    return ~thin(nr, nc, seed)


def measure(fn, reps):
    fn()  # warm-up
    wall, cpu = [], []
    for _ in range(reps):
        t0, c0 = time.perf_counter(), time.process_time()
        fn()
        cpu.append(time.process_time() - c0)
        wall.append(time.perf_counter() - t0)
    return statistics.median(wall) * 1e3, statistics.median(cpu) * 1e3


def peers():
    out = []
    try:
        from scipy import ndimage

        out.append(("scipy distance_transform_edt (1 thread)", 1, lambda m, u8: ndimage.distance_transform_edt(m)))
    except ImportError:
        print("# scipy not installed: skipped")
    try:
        import cv2

        def cv(threads):
            def run(m, u8):
                cv2.setNumThreads(threads)
                return cv2.distanceTransform(u8, cv2.DIST_L2, cv2.DIST_MASK_PRECISE)

            return run

        out.append((f"opencv {cv2.__version__} DIST_MASK_PRECISE, 1 thread", 1, cv(1)))
        out.append((f"opencv {cv2.__version__} DIST_MASK_PRECISE, 2 threads", 2, cv(2)))
    except ImportError:
        print("# opencv-python-headless not installed: skipped")
    try:
        import edt

        out.append(("edt (seung-lab) uint8, parallel=1", 1, lambda m, u8: edt.edt(u8, parallel=1)))
        out.append(("edt (seung-lab) uint8, parallel=2", 2, lambda m, u8: edt.edt(u8, parallel=2)))
    except ImportError:
        print("# edt not installed: skipped")
    return out


def main():
    sizes = [int(a) for a in sys.argv[1:]] or [512, 1024, 2048, 4032, 4096]
    kinds = [("blob", blob), ("thin", thin), ("thin_complement", thin_complement)]
    ps = peers()
    print("size  kind             peer                                         wall ms   cpu ms   Mpx/s(wall)")
    for n in sizes:
        reps = 7 if n <= 1024 else 3
        for kname, make in kinds:
            m = make(n, n, 2024)
            u8 = m.astype(np.uint8)
            for pname, threads, fn in ps:
                wall, cpu = measure(lambda: fn(m, u8), reps)
                cpu_s = f"{cpu:8.1f}" if threads == 1 else "       -"
                print(f"{n:<5} {kname:<16} {pname:<44} {wall:8.1f} {cpu_s} {n * n / wall / 1e3:10.1f}", flush=True)


if __name__ == "__main__":
    main()
