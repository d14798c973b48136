"""NeuSOGA: observations (masks, point clouds, meshes, COCO annotations) to Implicit Area Spline
models F(x, y) = G(x, y) - 1/2 = 0, closed-form, C^n smooth and editable through their control
points.

The package wraps the Rust crates; its keyword options are those of the ``neusoga`` command line
(underscores for hyphens) with the same defaults.

>>> import numpy as np, neusoga
>>> mask = np.zeros((64, 64), bool); mask[16:48, 12:52] = True
>>> a = neusoga.abstract(mask)
>>> round(a.report["iou"], 2) >= 0.95
True

* :func:`edt`, :func:`squared_edt`, :func:`signed_edt`: the exact Euclidean distance transform
  (``scipy.ndimage.distance_transform_edt`` semantics);
* :func:`load`: every observation of an input file, as ``neusoga run`` reads it;
* :func:`abstract`: the pipeline on a mask or an :class:`Observation`, an :class:`Abstraction`;
* :class:`Model`: the symbol (``model.json``), evaluated, sampled and edited;
* :mod:`neusoga.dask`: datasets on a Dask cluster.
"""

from ._neusoga import (
    Abstraction,
    Model,
    Observation,
    __version__,
    abstract,
    batch_plan,
    edt,
    load,
    run_job,
    signed_edt,
    squared_edt,
)

__all__ = [
    "Abstraction",
    "Model",
    "Observation",
    "__version__",
    "abstract",
    "batch_plan",
    "edt",
    "load",
    "run_job",
    "signed_edt",
    "squared_edt",
]
