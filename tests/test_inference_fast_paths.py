"""The grounding model's fast paths give what the straightforward code gives, to the last bit.

`_entries_times` multiplies a VP's feature entries by the weights without building the scipy
matrix; `alternatives` encodes the beam's assignments without numpy calls per row. Both must
leave every grounding unchanged, so they are checked against the plain versions here.
"""
from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from drake_dcg.inference.dcg import _entries_times, alternatives


def _scipy_product(rows, cols, shape, kept, Ms):
    C = sp.csr_matrix((np.ones(len(rows)), (rows, cols)), shape=shape)
    if kept is not None:
        C = C[kept]
    return np.asarray(C @ Ms)


@pytest.mark.parametrize("seed", range(30))
def test_entries_times_is_the_scipy_product_bit_for_bit(seed):
    rng = np.random.default_rng(seed)
    n_rows, n_cols = int(rng.integers(1, 60)), int(rng.integers(1, 40))
    nnz = int(rng.integers(0, 6 * n_rows))
    rows = rng.integers(0, n_rows, nnz)
    cols = rng.integers(0, n_cols, nnz)  # repeated (row, column) pairs included
    Ms = rng.normal(size=(n_cols, 3)) * 10 ** rng.uniform(-3, 3, size=(n_cols, 1))
    kept = None if seed % 3 == 0 else np.flatnonzero(rng.random(n_rows) < 0.6)
    ours = _entries_times(rows, cols, (n_rows, n_cols), kept, Ms)
    theirs = _scipy_product(rows, cols, (n_rows, n_cols), kept, Ms)
    assert ours.shape == theirs.shape
    assert ours.tobytes() == theirs.tobytes()


def _plain_alternatives(logp, width, as_set):
    """alternatives() as it was written before the fast encoding (one numpy row scan per assignment)."""
    best = np.argmax(logp, axis=1)
    rows = np.arange(logp.shape[0])
    top = logp[rows, best]
    base = float(top.sum())

    def encode(values):
        nz = np.nonzero(values)[0]
        if as_set:
            return frozenset(int(i) for i in nz)
        return tuple((int(i), int(values[i])) for i in nz)

    out = [(encode(best), base)]
    if width > 1 and logp.shape[0]:
        masked = logp.copy()
        masked[rows, best] = -np.inf
        second = np.argmax(masked, axis=1)
        delta = masked[rows, second] - top
        m = min(width - 1, len(delta))
        order = np.argpartition(-delta, m - 1)[:m] if m < len(delta) else np.arange(len(delta))
        order = order[np.argsort(-delta[order])]
        for r in order:
            v = best.copy()
            v[r] = second[r]
            out.append((encode(v), base + float(delta[r])))
    return out


@pytest.mark.parametrize("seed", range(20))
def test_alternatives_are_the_plain_encoding(seed):
    rng = np.random.default_rng(seed)
    for _ in range(200):
        n, k = int(rng.integers(0, 12)), int(rng.choice([2, 3]))
        logp = rng.normal(size=(n, k))
        if rng.random() < 0.3:
            logp = np.round(logp, 1)  # ties
        width, as_set = int(rng.integers(1, 6)), bool(rng.random() < 0.5)
        ours, plain = alternatives(logp, width, as_set), _plain_alternatives(logp, width, as_set)
        assert ours == plain
        assert [list(a) for a, _ in ours] == [list(a) for a, _ in plain]  # same iteration order too


def test_phrase_weights_kept_with_a_scene_follow_weights_that_training_replaces():
    """EM training (latent.py) replaces the model's weights between iterations while the scene
    caches stay: the weights kept with a scene must not outlive the weights they came from."""
    from drake_dcg.cases import load_cases
    from drake_dcg.inference import load_model
    from drake_dcg.resources import bench_cases_path, default_model_dir
    from drake_dcg.world import WorldModel

    model = load_model(default_model_dir())
    case = load_cases(bench_cases_path())[0]
    scene = model._scene(WorldModel.from_scene(case.scene))
    li = np.arange(min(3, model.weights_["VP"].shape[0]))
    before = model._phrase_weights("VP", li, scene).copy()
    model.weights_ = dict(model.weights_, VP=model.weights_["VP"] * 2.0)  # what a training step does
    after = model._phrase_weights("VP", li, scene)
    assert np.array_equal(after, 2.0 * before)
