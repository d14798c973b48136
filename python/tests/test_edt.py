"""neusoga.edt and its variants against scipy.ndimage.distance_transform_edt."""

import numpy as np
import pytest
from scipy import ndimage

import neusoga


def assert_close(ours, theirs, rel=1e-6):
    theirs = np.asarray(theirs, dtype=np.float64)
    err = np.abs(ours.astype(np.float64) - theirs)
    assert np.all(err <= rel * np.maximum(theirs, 1.0)), float(err.max())


def random_masks():
    rng = np.random.default_rng(7)
    for shape in [(1, 1), (1, 37), (41, 1), (64, 64), (97, 131), (256, 180)]:
        for density in (0.05, 0.5, 0.95):
            m = rng.random(shape) < density
            if m.all():
                m.flat[0] = False
            yield m


@pytest.mark.parametrize("mask", list(random_masks()), ids=lambda m: f"{m.shape}-{m.mean():.2f}")
def test_equals_scipy_on_random_masks(mask):
    ours = neusoga.edt(mask)
    assert ours.dtype == np.float32 and ours.shape == mask.shape
    assert_close(ours, ndimage.distance_transform_edt(mask))


@pytest.mark.parametrize("sampling", [2.0, (1.0, 0.5), [3.0, 0.25]])
def test_sampling_is_scipys(sampling):
    mask = np.random.default_rng(3).random((80, 60)) < 0.7
    want = ndimage.distance_transform_edt(mask, sampling=sampling)
    assert_close(neusoga.edt(mask, sampling=sampling), want)
    sq = neusoga.squared_edt(mask, sampling=sampling)
    assert sq.dtype == np.float64
    np.testing.assert_allclose(sq, want**2, rtol=1e-12)


def test_squared_distances_are_exact_integers():
    mask = np.random.default_rng(5).random((120, 90)) < 0.9
    sq = neusoga.squared_edt(mask)
    assert np.array_equal(sq, np.round(ndimage.distance_transform_edt(mask) ** 2))


def test_signed_is_inside_minus_outside():
    mask = np.zeros((50, 70), bool)
    mask[10:40, 15:60] = True
    s = neusoga.signed_edt(mask)
    inside = ndimage.distance_transform_edt(mask)
    outside = ndimage.distance_transform_edt(~mask)
    assert_close(np.where(mask, s, 0), inside)
    assert_close(np.where(mask, 0, -s), np.where(mask, 0, outside))
    assert (np.abs(s) >= 1).all()


def test_any_dtype_and_layout():
    rng = np.random.default_rng(11)
    mask = rng.random((90, 70)) < 0.6
    want = ndimage.distance_transform_edt(mask)
    assert_close(neusoga.edt(mask.astype(np.uint8) * 7), want)
    floats = np.where(mask, np.nan, 0.0)  # nonzero (NaN included) is object, as for scipy
    assert_close(neusoga.edt(floats), ndimage.distance_transform_edt(floats))
    assert_close(neusoga.edt(mask.tolist()), want)
    # views with steps and transposes: borrowed, not copied, and still right
    big = rng.random((200, 160)) < 0.6
    for view in (big[::3, ::2], big.T, big[::-1, 5:100]):
        assert_close(neusoga.edt(view), ndimage.distance_transform_edt(view))


def test_edge_cases():
    assert neusoga.edt(np.zeros((0, 5), bool)).shape == (0, 5)
    assert (neusoga.edt(np.zeros((4, 6), bool)) == 0).all()
    # no background at all: +inf (scipy measures to a phantom pixel at (-1, 0) instead)
    assert np.isinf(neusoga.edt(np.ones((3, 3), bool))).all()


def test_real_masks_equal_scipy(modelnet):
    for path in modelnet[:6]:
        for obs in neusoga.load(path, view=["xy", "yz"], resolution=384):
            assert_close(neusoga.edt(obs.mask), ndimage.distance_transform_edt(obs.mask))


def test_coco_masks_equal_scipy(data):
    ann = data / "coco" / "COCO-MINI" / "instances_val2017.json"
    if not ann.is_file():
        pytest.skip(f"no {ann}")
    for obs in neusoga.load(ann, category="person", limit=5):
        assert_close(neusoga.edt(obs.mask), ndimage.distance_transform_edt(obs.mask))


@pytest.mark.parametrize("bad", [np.zeros((3, 4, 2), bool), np.zeros(5, bool), 3.0])
def test_not_2d_is_a_value_error(bad):
    with pytest.raises(ValueError, match="2-D mask"):
        neusoga.edt(bad)


@pytest.mark.parametrize("sampling", [0.0, -1.0, (1.0, float("nan")), "x", (1, 2, 3)])
def test_bad_sampling_is_a_value_error(sampling):
    with pytest.raises(ValueError, match="spacing|sampling"):
        neusoga.edt(np.ones((4, 4), bool), sampling=sampling)
