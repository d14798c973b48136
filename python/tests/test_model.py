"""neusoga.Model: round trips, vectorised evaluation against the Rust raster, editing."""

import json
import pickle

import numpy as np
import pytest

import neusoga


@pytest.fixture(scope="module")
def model():
    mask = np.zeros((96, 128), bool)
    mask[16:80, 20:110] = True
    mask[36:60, 50:80] = False  # a hole
    return neusoga.abstract(mask).model


def test_json_round_trip_is_exact(model, tmp_path):
    text = model.to_json()
    back = neusoga.Model.from_json(text)
    assert back == model and back.to_json() == text
    path = tmp_path / "model.json"
    model.save(path)
    assert neusoga.Model.load(path) == model
    assert json.loads(path.read_text())["format"] == "neusoga/1"
    assert [p.name for p in tmp_path.iterdir()] == ["model.json"]  # no temporary left


def test_pickle_round_trip(model):
    assert pickle.loads(pickle.dumps(model)) == model


def test_vectorised_value_equals_the_raster(model):
    w, h = model.image_size
    g = model.sample()
    assert g.shape == (h, w) and g.dtype == np.float64
    ys, xs = np.mgrid[0:h, 0:w] + 0.5
    np.testing.assert_allclose(model.value(xs, ys), g, atol=1e-9)
    # a scale of 2: pixel (r, c) at ((c + 1/2)/2, (r + 1/2)/2)
    g2 = model.sample(scale=2.0)
    assert g2.shape == (2 * h, 2 * w)
    np.testing.assert_allclose(model.value(10.25, 20.25), g2[40, 20], atol=1e-9)


def test_broadcasting_and_scalars(model):
    v = model.value(np.arange(5.0)[:, None] * 20, np.arange(3.0)[None, :] * 30)
    assert v.shape == (5, 3)
    assert isinstance(model.value(64.0, 20.0), float)
    assert model.gradient(64.0, 20.0).shape == (2,)
    assert model.hessian(np.zeros(4), 1.0).shape == (4, 2, 2)
    assert model.gradient(np.zeros((4, 3)), np.ones(3)).shape == (4, 3, 2)


def test_gradient_and_hessian_are_the_derivatives(model):
    rng = np.random.default_rng(1)
    x, y = rng.uniform(10, 118, 200), rng.uniform(8, 88, 200)
    e = 1e-5
    fd = np.stack(
        [(model.value(x + e, y) - model.value(x - e, y)) / (2 * e),
         (model.value(x, y + e) - model.value(x, y - e)) / (2 * e)],
        axis=-1,
    )
    np.testing.assert_allclose(model.gradient(x, y), fd, atol=1e-6)
    h = model.hessian(x, y)
    fdx = (model.gradient(x + e, y) - model.gradient(x - e, y)) / (2 * e)
    np.testing.assert_allclose(h[:, 0, :], fdx, atol=1e-5)
    np.testing.assert_allclose(h[:, 0, 1], h[:, 1, 0], atol=1e-12)


def test_area_is_the_integral_of_g(model):
    # ∫G over a grid covering the support (kernel radius beyond the rings) at step 1/4 px
    step = 0.25
    ys, xs = np.mgrid[0:96:step, 0:128:step] + step / 2
    assert model.area == pytest.approx(model.value(xs, ys).sum() * step**2, rel=1e-4)
    ring_area = 0.0
    for r in model.rings:
        x, y = r[:, 0], r[:, 1]
        ring_area += 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)
    assert model.area == pytest.approx(ring_area, rel=1e-12)


def test_parts_rings_and_kernel(model):
    assert len(model.parts) == 1 and len(model.parts[0]) == 2  # the outline and the hole
    assert all(r.ndim == 2 and r.shape[1] == 2 for r in model.rings)
    assert model.degree == 3 and model.radius > 0 and model.composition == "sum"


def test_with_vertex_moves_exactly_that_vertex(model):
    ring = model.parts[0][0]
    moved = model.with_vertex(0, 0, 2, (ring[2, 0] + 3.0, ring[2, 1] - 2.0))
    assert moved != model
    new = moved.parts[0][0]
    changed = np.argwhere(np.any(new != ring, axis=1)).ravel()
    assert changed.tolist() == [2]
    assert np.array_equal(new[2], ring[2] + [3.0, -2.0])
    assert np.array_equal(moved.parts[0][1], model.parts[0][1])
    # the field moved with it: G changes near the vertex only
    assert moved.value(*new[2]) != model.value(*new[2])
    assert moved.value(64.0, 48.0) == model.value(64.0, 48.0)


def test_with_rings_replaces_a_part(model):
    square = np.array([[10.0, 10.0], [50.0, 10.0], [50.0, 50.0], [10.0, 50.0]])
    m = model.with_rings(0, [square])
    assert m.area == pytest.approx(1600.0)
    assert m.value(30.0, 30.0) == pytest.approx(1.0)


def test_level_set_is_on_the_half_level(model):
    rings = model.level_set()
    assert len(rings) == 2
    for r in rings:
        np.testing.assert_allclose(model.value(r[:, 0], r[:, 1]), 0.5, atol=1e-6)


def test_analyze_is_analysis_json(model):
    a = model.analyze()
    assert a["format"].startswith("neusoga-analysis")
    assert a["invariants"]["area"] == pytest.approx(model.area, rel=1e-9)


@pytest.mark.parametrize(
    "call, kind",
    [
        (lambda m: m.with_vertex(5, 0, 0, (1.0, 1.0)), IndexError),
        (lambda m: m.with_vertex(0, 9, 0, (1.0, 1.0)), IndexError),
        (lambda m: m.with_vertex(0, 0, 999, (1.0, 1.0)), IndexError),
        (lambda m: m.sample(64, None), ValueError),
        (lambda m: m.sample(scale=0.0), ValueError),
        (lambda m: m.sample(100000, 10), ValueError),
        (lambda m: neusoga.Model.from_json("{}"), ValueError),
        (lambda m: neusoga.Model.from_json("not json"), ValueError),
        (lambda m: neusoga.Model.load("/nonexistent/model.json"), OSError),
        (lambda m: m.with_rings(0, [[[0.0, 0.0], [1.0, float("nan")], [2.0, 0.0]]]), ValueError),
    ],
)
def test_bad_input_raises_the_right_type(model, call, kind):
    with pytest.raises(kind):
        call(model)
