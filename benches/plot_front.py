"""Draws the rate–distortion front that `cargo run --release -p neusoga-benches --example front
-- DATA CSV` writes: median control points against median IoU and median Hausdorff distance, one
panel per dataset, the error-bound sweep as a line, the other methods as points.

Run: `python benches/plot_front.py CSV docs/front.png` (needs matplotlib).
"""

import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402


def main(csv_path: str, png_path: str) -> None:
    rows = defaultdict(list)
    with open(csv_path, newline="") as f:
        for r in csv.DictReader(f):
            rows[r["dataset"]].append(r)
    fig, axes = plt.subplots(2, len(rows), figsize=(6 * len(rows), 8), squeeze=False)
    for col, (dataset, rs) in enumerate(rows.items()):
        sweep = [r for r in rs if r["e"]]
        others = [r for r in rs if not r["e"]]
        for row, (key, label) in enumerate(
            [("iou", "median IoU"), ("hausdorff", "median Hausdorff, px")]
        ):
            ax = axes[row][col]
            xs = [float(r["points"]) for r in sweep]
            ys = [float(r[key]) for r in sweep]
            ax.plot(xs, ys, "o-", color="tab:blue", label="neusoga, E swept")
            for r, x, y in zip(sweep, xs, ys):
                ax.annotate(f"E={r['e']}", (x, y), fontsize=7, xytext=(3, 3),
                            textcoords="offset points")
            for r, marker in zip(others, "s^Dv"):
                ax.plot(float(r["points"]), float(r[key]), marker, label=r["method"])
            ax.set_xscale("log")
            ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
            ax.xaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
            ax.set_xlabel("median control points")
            ax.set_ylabel(label)
            ax.set_title(dataset)
            ax.grid(True, which="both", alpha=0.3)
            if row == 0:
                ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(png_path, dpi=90)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
