"""Log-linear factors: p(phi | x) = softmax_phi(x . W[:, phi]), trained by L-BFGS.

`LogLinearModel` follows scikit-learn's estimator contract (`__init__` keeps
hyperparameters, `fit` returns self, learned state ends in `_`). Rows are
candidate groundings, columns binary features (already crossed with the
phrase's language features by `drake_dcg.features`), and the K columns of
`coef_` are the values phi the candidate's variable can take, so every
feature is crossed with phi. The objective is the conditional log-likelihood
(log-sum-exp, never products of probabilities) minus an L2 penalty.

Model folders (`save_folder` / `load_folder`) hold `model.json` (format
version, model kind, metadata) and `weights.npz`; never pickle.
"""
from __future__ import annotations

import contextlib
import ctypes
import hashlib
import json
import zipfile
from pathlib import Path
from typing import TYPE_CHECKING, Any, Mapping

import numpy as np

from drake_dcg.jsonio import atomic_write, atomic_write_text, loads

if TYPE_CHECKING:  # scipy.sparse and scipy.special are imported where they are used: training
    import scipy.sparse as sp

FORMAT_VERSION = 1
METADATA_FILE = "model.json"
WEIGHTS_FILE = "weights.npz"


def _logsumexp(a: np.ndarray, axis: int, keepdims: bool = False) -> np.ndarray:
    """scipy.special.logsumexp over finite scores (what the factors hold), imported when used:
    scipy.special's import is a tenth of a second that grounding with a saved model never needs."""
    from scipy.special import logsumexp as lse

    return lse(a, axis=axis, keepdims=keepdims)


def _minimize(*args, **kwargs):
    """scipy.optimize.minimize, imported when training: grounding with a saved model never
    optimises, and scipy.optimize is a large part of a `drake-dcg ground` start-up."""
    from scipy.optimize import minimize

    return minimize(*args, **kwargs)


@contextlib.contextmanager
def blas_threads(n: int = 1):
    """Limit OpenBLAS threads while fitting: on a small shared machine, threaded BLAS in
    L-BFGS-B's small dense products is ~10x slower than one thread (measured here)."""
    restore = []
    try:
        with open("/proc/self/maps", encoding="utf-8") as f:
            libs = sorted({line.split()[-1] for line in f if "openblas" in line.lower() and "/" in line})
    except OSError:
        libs = []
    for path in libs:
        try:
            lib = ctypes.CDLL(path)
        except OSError:
            continue
        for setter, getter in (("scipy_openblas_set_num_threads64_", "scipy_openblas_get_num_threads64_"),
                               ("scipy_openblas_set_num_threads", "scipy_openblas_get_num_threads"),
                               ("openblas_set_num_threads", "openblas_get_num_threads")):
            if hasattr(lib, setter) and hasattr(lib, getter):
                get, set_ = getattr(lib, getter), getattr(lib, setter)
                get.restype = ctypes.c_int
                old = int(get())
                set_(ctypes.c_int(n))
                restore.append((set_, old))
                break
    try:
        yield
    finally:
        for set_, old in restore:
            set_(ctypes.c_int(old))


class ModelFormatError(ValueError):
    """A model folder that cannot be loaded: missing or damaged file, other format version or kind."""


class LogLinearModel:
    """Multinomial log-linear factor over `n_values` values, sparse binary features.

    Parameters: l2 (penalty 0.5 * l2 * ||W||^2), max_iter and tol of L-BFGS-B.
    """

    def __init__(self, l2: float = 1.0, max_iter: int = 500, tol: float = 1e-7):
        self.l2 = l2
        self.max_iter = max_iter
        self.tol = tol

    # -- objective ----------------------------------------------------------
    @staticmethod
    def objective(w: np.ndarray, X: sp.csr_matrix, y: np.ndarray, sample_weight: np.ndarray,
                  n_values: int, l2: float) -> tuple[float, np.ndarray]:
        """Negative weighted conditional log-likelihood + L2, and its gradient (flattened W)."""
        W = w.reshape(X.shape[1], n_values)
        S = X @ W
        lse = _logsumexp(S, axis=1)
        rows = np.arange(S.shape[0])
        nll = float(np.dot(sample_weight, lse - S[rows, y]))
        P = np.exp(S - lse[:, None])
        P[rows, y] -= 1.0
        G = X.T @ (P * sample_weight[:, None])
        loss = nll + 0.5 * l2 * float(np.dot(w, w))
        return loss, np.asarray(G).ravel() + l2 * w

    def fit(self, X, y, sample_weight=None, n_values: int | None = None) -> "LogLinearModel":
        import scipy.sparse as sp

        X = sp.csr_matrix(X, dtype=float)
        y = np.asarray(y, dtype=np.int64)
        if X.shape[0] != y.shape[0]:
            raise ValueError(f"X has {X.shape[0]} rows but y has {y.shape[0]} labels")
        k = int(n_values if n_values is not None else (y.max() + 1 if y.size else 2))
        sw = np.ones(len(y)) if sample_weight is None else np.asarray(sample_weight, dtype=float)
        w0 = np.zeros(X.shape[1] * k)
        if X.shape[0]:
            with blas_threads(1):
                res = _minimize(self.objective, w0, args=(X, y, sw, k, self.l2), jac=True, method="L-BFGS-B",
                               options={"maxiter": self.max_iter, "gtol": self.tol, "ftol": 1e-10})
            w0 = res.x
            self.n_iter_ = int(res.nit)
            self.loss_ = float(res.fun)
        else:
            self.n_iter_, self.loss_ = 0, 0.0
        self.coef_ = w0.reshape(X.shape[1], k)
        self.n_values_ = k
        return self

    # -- prediction -----------------------------------------------------------
    def decision_function(self, X) -> np.ndarray:
        return np.asarray(X @ self.coef_)

    def predict_log_proba(self, X) -> np.ndarray:
        S = self.decision_function(X)
        return S - _logsumexp(S, axis=1, keepdims=True)

    def predict_proba(self, X) -> np.ndarray:
        return np.exp(self.predict_log_proba(X))

    def predict(self, X) -> np.ndarray:
        return np.argmax(self.decision_function(X), axis=1)


class GroupedBilinearModel:
    """Softmax over the candidates of each group (one variable over whole groundings, as G3's
    trajectory variable), score(candidate r of group p) = sum_{l in L_p, t in C_r} W[l, t].

    Trained without materialising the lang x template conjunctions: per group, v_p = L_p W,
    scores = C_r . v_p. `counts` weights duplicate candidates inside a group.
    """

    def __init__(self, l2: float = 1.0, max_iter: int = 500, tol: float = 1e-7):
        self.l2 = l2
        self.max_iter = max_iter
        self.tol = tol

    @staticmethod
    def objective(w, L, Cm, group, counts, gold, l2):
        n_lang, n_t = L.shape[1], Cm.shape[1]
        W = w.reshape(n_lang, n_t)
        V = np.asarray(L @ W)  # groups x templates
        rows = np.repeat(np.arange(Cm.shape[0]), np.diff(Cm.indptr))
        contrib = V[group[rows], Cm.indices] * Cm.data
        s = np.bincount(rows, weights=contrib, minlength=Cm.shape[0])
        n_groups = L.shape[0]
        m = np.full(n_groups, -np.inf)
        np.maximum.at(m, group, s)
        e = counts * np.exp(s - m[group])
        z = np.bincount(group, weights=e, minlength=n_groups)
        lse = m + np.log(z)
        loss = float(np.sum(lse - s[gold])) + 0.5 * l2 * float(np.dot(w, w))
        p = e / z[group]
        p[gold] -= 1.0
        G = np.bincount(group[rows] * n_t + Cm.indices, weights=p[rows] * Cm.data,
                        minlength=n_groups * n_t).reshape(n_groups, n_t)
        grad = np.asarray(L.T @ G).ravel() + l2 * w
        return loss, grad

    def fit(self, L, Cm, group, counts, gold) -> "GroupedBilinearModel":
        import scipy.sparse as sp

        L = sp.csr_matrix(L, dtype=float)
        Cm = sp.csr_matrix(Cm, dtype=float)
        group = np.asarray(group, dtype=np.int64)
        counts = np.asarray(counts, dtype=float)
        gold = np.asarray(gold, dtype=np.int64)
        w0 = np.zeros(L.shape[1] * Cm.shape[1])
        if L.shape[0]:
            with blas_threads(1):
                res = _minimize(self.objective, w0, args=(L, Cm, group, counts, gold, self.l2), jac=True,
                               method="L-BFGS-B", options={"maxiter": self.max_iter, "gtol": self.tol,
                                                           "ftol": 1e-10})
            w0 = res.x
            self.n_iter_ = int(res.nit)
        self.coef_ = w0.reshape(L.shape[1], Cm.shape[1])
        return self


# ---------------------------------------------------------------------------
# Model folders

def package_versions() -> dict[str, str]:
    from importlib import metadata as importlib_metadata  # only when a model is saved

    out = {}
    for name in ("drake_dcg", "numpy", "scipy", "nltk"):
        try:
            out[name] = importlib_metadata.version(name)
        except importlib_metadata.PackageNotFoundError:
            out[name] = "unknown"
    return out


def digest_json(data: Any) -> str:
    """sha256 of a JSON-serialisable value (training data digests)."""
    return hashlib.sha256(json.dumps(data, sort_keys=True, default=str).encode("utf-8")).hexdigest()


def save_folder(folder: str | Path, kind: str, meta: Mapping[str, Any], arrays: Mapping[str, np.ndarray]) -> Path:
    """Write model.json (format_version, kind, meta) and weights.npz into `folder`."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    doc = {"format_version": FORMAT_VERSION, "kind": kind, **meta}
    doc.setdefault("package_versions", package_versions())
    # Each file atomically, its errors naming it (a whole folder at once: jsonio.atomic_folder, as train does).
    weights = {k: np.asarray(v) for k, v in arrays.items()}
    atomic_write(folder / WEIGHTS_FILE, lambda f: np.savez_compressed(f, **weights))
    doc["weights_sha256"] = hashlib.sha256((folder / WEIGHTS_FILE).read_bytes()).hexdigest()
    atomic_write_text(folder / METADATA_FILE, json.dumps(doc, indent=1, sort_keys=False))
    return folder


def read_metadata(folder: str | Path) -> dict[str, Any]:
    folder = Path(folder)
    path = folder / METADATA_FILE
    if not folder.is_dir():
        raise ModelFormatError(f"{folder}: model folder not found")
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ModelFormatError(f"{path}: missing (a model folder holds {METADATA_FILE} and {WEIGHTS_FILE})") from None
    except UnicodeDecodeError:
        raise ModelFormatError(f"{path}: damaged, not UTF-8 text") from None
    except OSError as e:
        raise ModelFormatError(f"{path}: cannot read ({e.strerror})") from None
    doc = loads(text, ModelFormatError, f"{path}: damaged")
    if not isinstance(doc, dict):
        raise ModelFormatError(f"{path}: damaged, expected a JSON object")
    version = doc.get("format_version")
    if version != FORMAT_VERSION:
        raise ModelFormatError(f"{path}: format_version {version!r} is not supported (this drake_dcg reads "
                               f"{FORMAT_VERSION}); retrain or use the drake_dcg that wrote it")
    if "kind" not in doc:
        raise ModelFormatError(f"{path}: field 'kind' is missing")
    if not isinstance(doc["kind"], str):
        raise ModelFormatError(f"{path}: field 'kind' must be a string (dcg, hybrid or g3), got {doc['kind']!r}")
    return doc


def load_folder(folder: str | Path, kind: str | None = None,
                required: tuple[str, ...] = ()) -> tuple[dict[str, Any], dict[str, np.ndarray]]:
    """model.json and weights.npz of a model folder, checked (kind, digest, required arrays)."""
    folder = Path(folder)
    doc = read_metadata(folder)
    if kind is not None and doc["kind"] != kind:
        raise ModelFormatError(f"{folder / METADATA_FILE}: holds a '{doc['kind']}' model, not '{kind}'")
    wpath = folder / WEIGHTS_FILE
    try:
        blob = wpath.read_bytes()
    except FileNotFoundError:
        raise ModelFormatError(f"{wpath}: missing (a model folder holds {METADATA_FILE} and {WEIGHTS_FILE})") from None
    expected = doc.get("weights_sha256")
    if expected is not None and hashlib.sha256(blob).hexdigest() != expected:
        raise ModelFormatError(f"{wpath}: damaged (sha256 differs from the one recorded in {METADATA_FILE})")
    try:
        with np.load(wpath, allow_pickle=False) as z:
            arrays = {k: z[k] for k in z.files}
    except (ValueError, OSError, zipfile.BadZipFile, EOFError) as e:
        raise ModelFormatError(f"{wpath}: damaged, not a readable npz file ({e})") from None
    missing = [k for k in required if k not in arrays]
    if missing:
        raise ModelFormatError(f"{wpath}: array '{missing[0]}' is missing")
    return doc, arrays
