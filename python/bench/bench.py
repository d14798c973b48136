"""Speed of the Python package, each figure a ratio measured side by side in one run.

1. ``abstract`` over the Rust pipeline: the wall time of ``neusoga.abstract(mask)`` against the
   pipeline's own ``timings_ms.total`` (goal: at most 5 % more) on 1024² masks;
2. ``neusoga.edt`` against ``scipy.ndimage.distance_transform_edt`` on 1024² and 4096² masks
   (goal: at least 5x), the two called alternately;
3. ``neusoga.dask.abstract_many`` on a LocalCluster of 2 workers against 1 worker, the shared
   ModelNet40 files x 4 views (goal: at least 1.7x the throughput), one thread per worker.

    python python/bench/bench.py [--data ../shared/data] [--rounds 7] [--skip-dask]
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np


def blob(n: int, seed: int = 0) -> np.ndarray:
    """A smooth random blob with two holes, about half the canvas."""
    rng = np.random.default_rng(seed)
    t = np.linspace(0, 2 * np.pi, 721)
    r = 0.3 * n * (1 + 0.25 * sum(rng.normal() * np.cos(k * t + rng.uniform(0, 6)) / k for k in range(2, 7)))
    r_of = np.interp
    yy, xx = np.mgrid[0:n, 0:n] + 0.5
    ang = np.mod(np.arctan2(yy - n / 2, xx - n / 2), 2 * np.pi)
    mask = np.hypot(xx - n / 2, yy - n / 2) < r_of(ang, t, r)
    for cx in (0.42, 0.58):
        mask &= np.hypot(xx - cx * n, yy - n / 2) > 0.05 * n
    return mask


def edt_masks(n: int, data: Path | None):
    """(name, mask) pairs at side n: a blob, its thin complement, random noise, a real view."""
    b = blob(n)
    yield "blob", b
    yield "complement", ~b
    yield "noise 50%", np.random.default_rng(1).random((n, n)) < 0.5
    if data is not None:
        import neusoga

        path = data / "modelnet40" / "chair" / "chair_0890.off"
        if path.is_file():
            yield "chair_0890 xy", neusoga.load(path, resolution=n)[0].mask


def median_time(f, rounds: int) -> float:
    times = []
    for _ in range(rounds):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def bench_overhead(rounds: int) -> None:
    import neusoga

    print("## abstract() over the Rust pipeline (1024², default options)")
    print(f"{'mask':<14} {'python ms':>10} {'pipeline ms':>12} {'overhead':>9}")
    for name, mask in [("blob", blob(1024)), ("blob seed 3", blob(1024, 3))]:
        neusoga.abstract(mask)  # warm
        walls, totals = [], []
        for _ in range(rounds):
            t = time.perf_counter()
            a = neusoga.abstract(mask)
            walls.append((time.perf_counter() - t) * 1e3)
            totals.append(a.report["timings_ms"]["total"])
            del a  # freeing the result is not part of the call
        w, p = statistics.median(walls), statistics.median(totals)
        print(f"{name:<14} {w:>10.1f} {p:>12.1f} {100 * (w / p - 1):>8.1f}%")


def bench_edt(rounds: int, data: Path | None) -> None:
    import neusoga
    from scipy import ndimage

    print("## neusoga.edt against scipy.ndimage.distance_transform_edt")
    print(f"{'mask':<16} {'side':>5} {'neusoga ms':>11} {'scipy ms':>9} {'ratio':>7}")
    for n in (1024, 4096):
        for name, mask in edt_masks(n, data):
            ours, theirs = [], []
            for _ in range(rounds):  # alternate A B A B
                ours.append(median_time(lambda: neusoga.edt(mask), 1))
                theirs.append(median_time(lambda: ndimage.distance_transform_edt(mask), 1))
            a, b = statistics.median(ours), statistics.median(theirs)
            print(f"{name:<16} {n:>5} {a * 1e3:>11.1f} {b * 1e3:>9.1f} {b / a:>6.1f}x")


def bench_dask(data: Path | None, rounds: int) -> None:
    if data is None:
        print("## Dask: skipped (no shared data)")
        return
    os.environ["RAYON_NUM_THREADS"] = "1"  # one thread per worker, inherited by the workers
    from dask.distributed import Client, LocalCluster

    import neusoga.dask

    files = sorted(p for p in (data / "modelnet40").rglob("*") if p.suffix in (".txt", ".off"))
    views = ["xy", "xz", "yz", "1,1,1"]
    print(f"## Dask: {len(files)} ModelNet40 files x {len(views)} views, 1 thread per worker")
    rate = {}
    for workers in (1, 2):
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, dashboard_address=None)
        with Client(cluster) as client:
            runs = []
            for _ in range(rounds):
                with tempfile.TemporaryDirectory() as out:
                    t = time.perf_counter()
                    neusoga.dask.abstract_many(files, out, views=views, client=client, resume=False)
                    runs.append(time.perf_counter() - t)
        cluster.close()
        s = statistics.median(runs)
        rate[workers] = len(files) * len(views) / s
        print(f"{workers} worker(s): {s:.2f} s, {rate[workers]:.1f} observations/s")
    print(f"2 workers / 1 worker: {rate[2] / rate[1]:.2f}x")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    root = Path(__file__).resolve().parents[2]
    ap.add_argument("--data", type=Path, default=root.parent / "shared" / "data")
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--skip-dask", action="store_true")
    args = ap.parse_args()
    data = args.data if args.data.is_dir() else None
    bench_overhead(args.rounds)
    bench_edt(args.rounds, data)
    if not args.skip_dask:
        bench_dask(data, max(1, args.rounds // 3))
    return 0


if __name__ == "__main__":
    sys.exit(main())
