"""neusoga.load and neusoga.abstract: the same models and files as the command line."""

import json
import re

import numpy as np
import pytest

import neusoga
from conftest import VIEWS, model_files


def ring_mask(n=96):
    r, c = np.mgrid[0:n, 0:n]
    d2 = (r - n / 2 + 0.5) ** 2 + (c - n / 2 + 0.5) ** 2
    return (d2 >= (n / 8) ** 2) & (d2 < (n / 2.5) ** 2)


def test_models_equal_the_clis(modelnet, cli_batch):
    """Every shared ModelNet40 file in four views: abstract() writes the CLI's model.json."""
    want = model_files(cli_batch)
    plan = neusoga.batch_plan(modelnet, view=VIEWS)
    assert len(plan) == len(want) == 4 * len(modelnet)
    for path, view, stem in plan:
        (obs,) = neusoga.load(path, view=view)
        got = neusoga.abstract(obs).model.to_json() + "\n"
        folder = re.sub(r"[^A-Za-z0-9._-]", "_", f"{stem}-{obs.view}")
        assert got == want[folder], (path, view)


def test_write_gives_the_run_files(modelnet, cli, tmp_path):
    import subprocess

    path = modelnet[0]
    subprocess.run([str(cli), "run", str(path), "--out", str(tmp_path / "cli")], check=True,
                   capture_output=True)
    (obs,) = neusoga.load(path)
    neusoga.abstract(obs).write(tmp_path / "py")
    names = sorted(p.name for p in (tmp_path / "cli").iterdir())
    assert sorted(p.name for p in (tmp_path / "py").iterdir()) == names
    for name in ("model.json", "topology.json", "edt.npy", "field.npy", "model.svg"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes()
    strip = lambda r: {k: v for k, v in r.items() if k != "timings_ms"}  # noqa: E731
    report = lambda d: strip(json.loads((d / "report.json").read_text()))  # noqa: E731
    assert report(tmp_path / "py") == report(tmp_path / "cli")


def test_abstraction_holds_every_stage():
    mask = ring_mask()
    a = neusoga.abstract(mask, max_error=0.5, degree=2)
    assert a.report["betti_observation"] == {"b0": 1, "b1": 1}
    assert a.report["betti_preserved"] and a.report["iou"] > 0.97
    assert a.topology["betti"] == {"b0": 1, "b1": 1} or "components" in a.topology
    assert a.edt.dtype == np.float32 and a.edt.shape == mask.shape
    np.testing.assert_array_equal(a.edt, neusoga.edt(mask))
    assert a.field.shape == mask.shape and a.model_mask.dtype == bool
    np.testing.assert_array_equal(a.model_mask, a.field >= 0.5)
    assert len(a.parts) == 1 and np.array_equal(a.parts[0], mask)
    assert a.model.degree == 2
    assert a.analysis["symmetry"]["continuous"] is True


def test_segmenter_and_options_are_the_clis():
    r, c = np.mgrid[0:128, 0:160]
    disc = lambda x: (r - 64) ** 2 + (c - x) ** 2 < 30**2  # noqa: E731
    mask = disc(40) | disc(120) | ((abs(r - 64) < 4) & (c > 40) & (c < 120))  # a dumbbell
    a = neusoga.abstract(mask, segmenter="parts", composition="smooth_union", preset="paper")
    assert a.report["segmentation"]["backend"] != "identity"
    assert len(a.parts) == a.report["parts"] >= 2
    b = neusoga.abstract(neusoga.Observation(mask, name="T"), radius=3.0, betti_check=False)
    assert b.model.radius == pytest.approx(3.0) and b.report["input"] == "T"


def test_observation_round_trip_and_image():
    mask = ring_mask(64)
    image = np.zeros((64, 64, 3), np.uint8)
    image[..., 0] = 200
    obs = neusoga.Observation(mask, image=image, name="ring")
    assert np.array_equal(obs.mask, mask) and np.array_equal(obs.image, image)
    assert (obs.name, obs.view, obs.frame) == ("ring", "image", (1.0, 0.0, 0.0, 0.0, 1.0, 0.0))


def test_load_reads_every_view(modelnet):
    obs = neusoga.load(modelnet[0], view="all", resolution=256)
    assert [o.view for o in obs] == ["xy", "xz", "yz"]
    assert all(o.mask.shape == (256, 256) and o.mask.any() for o in obs)
    assert obs[0].input_points > 0


def test_load_coco(data):
    ann = data / "coco" / "COCO-MINI" / "instances_val2017.json"
    if not ann.is_file():
        pytest.skip(f"no {ann}")
    (obs,) = neusoga.load(ann, image_id=139, image=data / "coco" / "images" / "val2017")
    assert obs.image is not None and obs.image.shape == obs.mask.shape + (3,)
    assert obs.view == "coco" and obs.mask.any()


@pytest.mark.parametrize(
    "call, kind, message",
    [
        (lambda: neusoga.abstract(np.zeros((32, 32), bool)), ValueError, "empty"),
        (lambda: neusoga.abstract(ring_mask(), max_error=-1.0), ValueError, "max_error"),
        (lambda: neusoga.abstract(ring_mask(), segmenter="magic"), ValueError, "segmenter"),
        (lambda: neusoga.abstract(ring_mask(), bogus=1), TypeError, "bogus"),
        (lambda: neusoga.abstract(ring_mask(), degree="three"), TypeError, "degree"),
        (lambda: neusoga.abstract(np.zeros((2, 3, 4))), ValueError, "2-D"),
        (lambda: neusoga.abstract(ring_mask(), image=np.zeros((5, 5, 3), np.uint8)), ValueError,
         "image"),
        (lambda: neusoga.load("/nonexistent/mask.png"), FileNotFoundError, "nonexistent"),
        (lambda: neusoga.load("/tmp"), OSError, "regular file"),
        (lambda: neusoga.load(__file__), ValueError, "unknown input format"),
        (lambda: neusoga.load("x.off", resolution=3), ValueError, "resolution"),
        (lambda: neusoga.load("x.off", view="up"), ValueError, "view"),
    ],
)
def test_bad_input_raises_one_line(call, kind, message):
    with pytest.raises(kind, match=message) as e:
        call()
    assert "\n" not in str(e.value)


def test_write_refuses_a_foreign_folder(tmp_path):
    (tmp_path / "mine.txt").write_text("keep")
    with pytest.raises(ValueError, match="cannot write into"):
        neusoga.abstract(ring_mask()).write(tmp_path)
    assert [p.name for p in tmp_path.iterdir()] == ["mine.txt"]
