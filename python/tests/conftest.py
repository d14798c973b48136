"""Shared fixtures: the shared data folder, the `neusoga` binary and its batch run over the
shared ModelNet40 files (the reference the package must equal)."""

import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

#: The four views every ModelNet40 file is run in.
VIEWS = "xy;xz;yz;1,1,1"


def data_dir():
    """``$NEUSOGA_DATA``, else ``../shared/data`` beside the repository (or ``None``)."""
    d = Path(os.environ.get("NEUSOGA_DATA", ROOT.parent / "shared" / "data"))
    return d if d.is_dir() else None


def modelnet_files():
    d = data_dir()
    if d is None:
        return []
    return sorted(p for p in (d / "modelnet40").rglob("*") if p.suffix in (".txt", ".off"))


@pytest.fixture(scope="session")
def data():
    d = data_dir()
    if d is None:
        pytest.skip("no shared data: set $NEUSOGA_DATA or provide ../shared/data")
    return d


@pytest.fixture(scope="session")
def modelnet(data):
    files = modelnet_files()
    if not files:
        pytest.skip(f"no ModelNet40 files under {data}/modelnet40")
    return files


@pytest.fixture(scope="session")
def cli():
    """The `neusoga` binary: ``$NEUSOGA_BIN``, else the newest of target/{release,debug}."""
    env = os.environ.get("NEUSOGA_BIN")
    found = [Path(env)] if env else [ROOT / "target" / k / "neusoga" for k in ("release", "debug")]
    found = [p for p in found if p.is_file()]
    if not found:
        pytest.skip("no neusoga binary: build it (cargo build) or set $NEUSOGA_BIN")
    return max(found, key=lambda p: p.stat().st_mtime)


@pytest.fixture(scope="session")
def cli_batch(cli, modelnet, tmp_path_factory):
    """`neusoga batch` over the shared ModelNet40 files in the four views: its folder."""
    out = tmp_path_factory.mktemp("cli") / "batch"
    cmd = [str(cli), "batch", *map(str, modelnet), "--view", VIEWS, "--out", str(out)]
    subprocess.run(cmd, check=True, capture_output=True)
    return out


def model_files(folder):
    """``{observation folder name: model.json text}`` of a batch folder."""
    return {p.parent.name: p.read_text() for p in Path(folder).glob("*/model.json")}
