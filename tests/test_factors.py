"""LogLinearModel: gradient, fitting, and model folders."""
from __future__ import annotations

import json

import numpy as np
import pytest
import scipy.sparse as sp
from scipy.optimize import check_grad

from drake_dcg.factors import LogLinearModel, ModelFormatError, load_folder, save_folder


def _data(seed=0, n=60, d=12, k=3):
    rng = np.random.default_rng(seed)
    X = sp.csr_matrix((rng.random((n, d)) < 0.3).astype(float))
    W = rng.normal(size=(d, k)) * 2
    logits = X @ W
    y = np.argmax(logits + rng.gumbel(size=logits.shape), axis=1)
    return X, y, rng.integers(1, 4, size=n).astype(float)


def test_gradient_matches_finite_differences():
    X, y, w = _data()
    k = 3
    rng = np.random.default_rng(1)
    w0 = rng.normal(size=X.shape[1] * k)
    f = lambda v: LogLinearModel.objective(v, X, y, w, k, 0.7)[0]
    g = lambda v: LogLinearModel.objective(v, X, y, w, k, 0.7)[1]
    assert check_grad(f, g, w0) < 1e-4 * max(1.0, np.linalg.norm(g(w0)))


def test_fit_learns_a_separable_rule_and_probabilities_sum_to_one():
    X = sp.csr_matrix(np.array([[1, 0, 1], [0, 1, 1], [1, 0, 1], [0, 1, 1]], float))
    y = np.array([0, 1, 0, 1])
    m = LogLinearModel(l2=0.01).fit(X, y, n_values=2)
    assert m is not None and m.coef_.shape == (3, 2)
    assert list(m.predict(X)) == [0, 1, 0, 1]
    np.testing.assert_allclose(m.predict_proba(X).sum(axis=1), 1.0)
    assert m.predict_proba(X)[0, 0] > 0.9


def test_sample_weights_equal_repeated_rows():
    X, y, w = _data(n=20, d=6, k=2)
    y = y % 2
    a = LogLinearModel(l2=0.3).fit(X, y, w, n_values=2)
    reps = w.astype(int)
    Xr = sp.vstack([X[i] for i in range(X.shape[0]) for _ in range(reps[i])])
    yr = np.repeat(y, reps)
    b = LogLinearModel(l2=0.3).fit(Xr, yr, n_values=2)
    np.testing.assert_allclose(a.coef_, b.coef_, atol=1e-4)


def test_folder_round_trip_and_damage(tmp_path):
    arrays = {"W": np.arange(6.0).reshape(2, 3)}
    folder = save_folder(tmp_path / "m", "dcg", {"note": "x"}, arrays)
    doc, back = load_folder(folder, "dcg", ("W",))
    assert doc["note"] == "x" and doc["format_version"] == 1
    np.testing.assert_array_equal(back["W"], arrays["W"])
    with pytest.raises(ModelFormatError, match="not 'g3'"):
        load_folder(folder, "g3")
    with pytest.raises(ModelFormatError, match="array 'V' is missing"):
        load_folder(folder, "dcg", ("V",))
    (folder / "model.json").write_text("{ not json")
    with pytest.raises(ModelFormatError, match="not valid JSON"):
        load_folder(folder)
    folder = save_folder(tmp_path / "m2", "dcg", {}, arrays)
    blob = bytearray((folder / "weights.npz").read_bytes())
    blob[len(blob) // 2] ^= 0xFF
    (folder / "weights.npz").write_bytes(bytes(blob))
    with pytest.raises(ModelFormatError, match="damaged"):
        load_folder(folder)
    (folder / "weights.npz").unlink()
    with pytest.raises(ModelFormatError, match="missing"):
        load_folder(folder)
    with pytest.raises(ModelFormatError, match="not found"):
        load_folder(tmp_path / "absent")
    assert issubclass(ModelFormatError, ValueError)
    doc = json.loads((tmp_path / "m2" / "model.json").read_text())
    assert "drake_dcg" in doc["package_versions"]


def test_grouped_bilinear_gradient_and_fit():
    from drake_dcg.factors import GroupedBilinearModel

    rng = np.random.default_rng(3)
    n_groups, n_lang, n_t = 5, 4, 6
    L = sp.csr_matrix((rng.random((n_groups, n_lang)) < 0.6).astype(float))
    sizes = rng.integers(2, 5, size=n_groups)
    group = np.repeat(np.arange(n_groups), sizes)
    Cm = sp.csr_matrix((rng.random((len(group), n_t)) < 0.4).astype(float))
    counts = rng.integers(1, 3, size=len(group)).astype(float)
    offsets = np.concatenate([[0], np.cumsum(sizes)])
    gold = offsets[:-1] + rng.integers(0, sizes)
    w0 = rng.normal(size=n_lang * n_t)
    f = lambda v: GroupedBilinearModel.objective(v, L, Cm, group, counts, gold, 0.3)[0]
    g = lambda v: GroupedBilinearModel.objective(v, L, Cm, group, counts, gold, 0.3)[1]
    assert check_grad(f, g, w0) < 1e-4 * max(1.0, np.linalg.norm(g(w0)))
    m = GroupedBilinearModel(l2=0.3).fit(L, Cm, group, counts, gold)
    assert m.coef_.shape == (n_lang, n_t)
    assert f(m.coef_.ravel()) < f(np.zeros(n_lang * n_t))
