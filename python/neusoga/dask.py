"""Datasets on Dask: every (input, view) of ``neusoga batch`` as one task on the workers.

>>> from dask.distributed import Client                     # doctest: +SKIP
>>> client = Client("tcp://scheduler:8786")                 # doctest: +SKIP
>>> rows = neusoga.dask.abstract_many(paths, "runs", views="all", client=client)  # doctest: +SKIP

Each observation's files are written by its worker into ``out_dir/STEM-VIEW`` (the folder names
of ``neusoga batch``), published whole; ``out_dir/reports.parquet`` (``reports.jsonl`` without
pyarrow) holds one row per observation. A run is resumable: an observation whose
``report.json`` exists is not run again. A failing input is a row with its error, never a
failed job.
"""

from __future__ import annotations

import json
import os
import tempfile
from typing import Any, Iterable, Optional, Sequence, Union

from . import _neusoga

#: The scalar columns of the table, from each report (``None`` for failed rows).
REPORT_COLUMNS = (
    "iou",
    "hausdorff",
    "mean_distance",
    "betti_preserved",
    "control_points",
    "parts",
)


def _run(job: tuple, out_dir: str, resume: bool, options: dict) -> list:
    """One job on a worker: its rows (a Python-level failure is a row too)."""
    input_path, view, stem = job
    try:
        rows = _neusoga.run_job(input_path, view, stem, out_dir, resume, **options)
        for r in rows:
            r["input"] = os.fspath(r["input"])
        return rows
    except Exception as e:  # noqa: BLE001 - a failing input is a row, never a crashed job
        return [
            {
                "input": os.fspath(input_path),
                "view": view,
                "folder": None,
                "status": "failed",
                "report": None,
                "error_type": type(e).__name__,
                "error": str(e),
            }
        ]


def _table_row(row: dict) -> dict:
    """A row of the table: the job's fields, the report's scalars and its total time."""
    report = json.loads(row["report"]) if row.get("report") else {}
    out = {k: row.get(k) for k in ("input", "view", "folder", "status", "error_type", "error")}
    for k in REPORT_COLUMNS:
        out[k] = report.get(k)
    out["total_ms"] = (report.get("timings_ms") or {}).get("total")
    out["report"] = row.get("report")
    return out


def _write_atomic(path: str, write) -> None:
    """Writes through ``write(tmp_path)`` into a temporary file beside ``path``, then renames."""
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".tmp-", dir=folder)
    os.close(fd)
    try:
        write(tmp)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_table(rows: Sequence[dict], out_dir: str) -> str:
    """Writes ``reports.parquet`` (``reports.jsonl`` when pyarrow is absent); returns its path."""
    table = [_table_row(r) for r in rows]
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        path = os.path.join(out_dir, "reports.jsonl")

        def write(tmp):
            with open(tmp, "w", encoding="utf-8") as f:
                for r in table:
                    f.write(json.dumps(r) + "\n")

        _write_atomic(path, write)
        return path
    path = os.path.join(out_dir, "reports.parquet")
    _write_atomic(path, lambda tmp: pq.write_table(pa.Table.from_pylist(table), tmp))
    return path


def abstract_many(
    inputs: Iterable[Union[str, os.PathLike]],
    out_dir: Union[str, os.PathLike],
    *,
    views: Union[str, Sequence[str]] = ("xy",),
    client: Optional[Any] = None,
    resume: bool = True,
    **options: Any,
) -> list:
    """Runs every (input, view) on Dask and returns one row per observation.

    ``inputs``: files of any kind ``neusoga run`` reads; ``views``: the views of 3-D inputs
    (``"all"``, ``["xy", "1,1,1"]``, ...); ``client``: a ``dask.distributed.Client`` (default:
    Dask's current scheduler, processes on this machine); ``resume``: skip observations whose
    report.json exists; ``options``: those of :func:`neusoga.load` and :func:`neusoga.abstract`.

    Rows are dicts: ``input``, ``view``, ``folder``, ``status`` (``done``, ``skipped``,
    ``failed``), ``report`` (report.json's text), ``error_type``, ``error``. Invalid options
    raise before any work.
    """
    import dask.bag as db

    out_dir = os.fspath(out_dir)
    view = views if isinstance(views, str) else ";".join(views)
    jobs = _neusoga.batch_plan([os.fspath(p) for p in inputs], view=view, **options)
    os.makedirs(out_dir, exist_ok=True)
    if not jobs:
        write_table([], out_dir)
        return []
    bag = db.from_sequence(jobs, npartitions=len(jobs))
    bag = bag.map(_run, out_dir=out_dir, resume=resume, options=options).flatten()
    rows = bag.compute(scheduler=client) if client is not None else bag.compute()
    write_table(rows, out_dir)
    return rows
