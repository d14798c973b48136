"""neusoga.dask.abstract_many on a LocalCluster, and `neusoga batch --shard`: the CLI's models."""

import json
import subprocess

import pytest

import neusoga
import neusoga.dask
from conftest import VIEWS, model_files

distributed = pytest.importorskip("dask.distributed")


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    )
    with distributed.Client(cluster) as c:
        yield c
    cluster.close()


def test_local_cluster_writes_the_clis_models(client, modelnet, cli_batch, tmp_path):
    out = tmp_path / "runs"
    rows = neusoga.dask.abstract_many(modelnet, out, views=VIEWS.split(";"), client=client)
    assert len(rows) == 4 * len(modelnet)
    assert {r["status"] for r in rows} == {"done"}, [r["error"] for r in rows if r["error"]]
    assert model_files(out) == model_files(cli_batch)
    import pyarrow.parquet as pq

    table = pq.read_table(out / "reports.parquet").to_pylist()
    assert len(table) == len(rows)
    assert all(t["iou"] > 0.9 and t["betti_preserved"] for t in table)
    # resumable: a second run finds every report and runs nothing
    again = neusoga.dask.abstract_many(modelnet, out, views=VIEWS.split(";"), client=client)
    assert {r["status"] for r in again} == {"skipped"}
    assert model_files(out) == model_files(cli_batch)


def test_a_failing_input_is_a_row(client, modelnet, tmp_path):
    bad = tmp_path / "broken.off"
    bad.write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n")  # cut short
    missing = tmp_path / "missing.txt"
    rows = neusoga.dask.abstract_many([modelnet[0], bad, missing], tmp_path / "o", client=client)
    by_input = {r["input"]: r for r in rows}
    assert by_input[str(modelnet[0])]["status"] == "done"
    for p in (bad, missing):
        r = by_input[str(p)]
        assert r["status"] == "failed" and r["error_type"] == "ValueError" and str(p) in r["error"]


def test_local_scheduler_and_jsonl_without_client(modelnet, tmp_path, monkeypatch):
    import builtins

    real_import = builtins.__import__

    def no_pyarrow(name, *args, **kwargs):
        if name.startswith("pyarrow"):
            raise ImportError(name)
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_pyarrow)
    rows = neusoga.dask.abstract_many(modelnet[:2], tmp_path, views="xy")
    lines = (tmp_path / "reports.jsonl").read_text().splitlines()
    assert len(lines) == len(rows) == 2
    assert all(json.loads(line)["status"] == "done" for line in lines)


def test_invalid_options_raise_before_any_work(modelnet, tmp_path):
    with pytest.raises(ValueError, match="max_error"):
        neusoga.dask.abstract_many(modelnet, tmp_path / "x", max_error=0.0)
    with pytest.raises(TypeError, match="colour"):
        neusoga.dask.abstract_many(modelnet, tmp_path / "x", colour="red")
    assert not (tmp_path / "x").exists()


def test_shards_together_are_the_whole_batch(cli, modelnet, cli_batch, tmp_path):
    shards = []
    for i in range(3):
        out = tmp_path / f"shard-{i}"
        cmd = [str(cli), "batch", *map(str, modelnet), "--view", VIEWS, "--shard", f"{i}/3",
               "--out", str(out)]
        subprocess.run(cmd, check=True, capture_output=True)
        shards.append(model_files(out))
    merged = {}
    for s in shards:
        assert not set(s) & set(merged)  # no job in two shards
        merged.update(s)
    assert merged == model_files(cli_batch)
    bad = subprocess.run([str(cli), "batch", str(modelnet[0]), "--shard", "3/3", "--out",
                          str(tmp_path / "bad")], capture_output=True, text=True)
    assert bad.returncode == 2 and "--shard" in bad.stderr
