#!/usr/bin/env python3
"""Writes neusoga-pipeline/tests/data/pycocotools_polygons.json: synthetic COCO polygons and the
masks pycocotools makes of them (`frPyObjects` + `merge`, as `COCO.annToMask` does), as
uncompressed column-major run lengths. Run once when the cases change:

    python3 -m venv /tmp/pcv && /tmp/pcv/bin/pip install pycocotools numpy
    /tmp/pcv/bin/python scripts/pycocotools-polygons.py
"""
import json
import os
import random
from importlib.metadata import version

import numpy as np
from pycocotools import mask as mask_utils

random.seed(20261222)


def runs(m):
    flat = m.flatten(order="F")
    out, cur, n = [], 0, 0
    for b in flat:
        if b != cur:
            out.append(n)
            cur, n = b, 0
        n += 1
    out.append(n)
    return out


def case(polys, h, w):
    rles = mask_utils.frPyObjects(polys, h, w)
    m = mask_utils.decode(mask_utils.merge(rles))
    return {"height": h, "width": w, "polygons": polys, "counts": runs(m)}


cases = [
    case([[0, 0, 4, 0, 4, 2, 0, 2]], 4, 4),
    case([[1.5, 1.5, 9.5, 1.5, 9.5, 7.5, 1.5, 7.5]], 10, 12),
    case([[0.2, 0.3, 19.7, 0.1, 10.0, 14.9]], 15, 20),
    case([[2, 2, 18, 2, 18, 18, 2, 18], [6, 6, 6, 14, 14, 14, 14, 6]], 20, 20),
    case([[-5, -5, 30, -3, 28, 40, -2, 35]], 24, 20),
    case([[3, 1, 3.1, 30, 3.2, 1]], 32, 8),
    case([[0, 10, 40, 10.4, 0, 10.8]], 20, 40),
]
for k in range(60):
    h, w = random.randint(1, 48), random.randint(1, 48)
    polys = []
    for _ in range(random.randint(1, 3)):
        n = random.randint(3, 12)
        spread = random.choice([1.0, 1.3])
        polys.append([round(random.uniform(-2, spread * (w if i % 2 == 0 else h)), random.choice([0, 1, 2, 4]))
                      for i in range(2 * n)])
    cases.append(case(polys, h, w))

here = os.path.dirname(os.path.abspath(__file__))
path = os.path.join(here, "..", "neusoga-pipeline", "tests", "data", "pycocotools_polygons.json")
with open(path, "w") as f:
    json.dump({"generator": "pycocotools " + version("pycocotools"), "cases": cases}, f)
    f.write("\n")
print(f"{len(cases)} cases -> {path}")
