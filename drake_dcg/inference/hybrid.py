"""The paper's hybrid baseline: G3 for noun and prepositional phrases, DCG for verb phrases.

An NP (PP) is ONE unknown variable whose values are sets of objects
(regions): every element of the power set when the phrase has at most
`power_set_max` candidates, otherwise the empty set, each single candidate
and, where a conjunction needs a set, every subset of up to as many elements
as it has conjuncts. A value S is scored by the same log-linear factors as the
DCG's (features of each candidate in S as true, of the others as false) and
normalised over the enumerated values, so the hybrid differs from the DCG in
the search space it must evaluate (the paper's Table I), not in the features.
VPs keep the DCG's ternary constraint variables. Training is the DCG's.
"""
from __future__ import annotations

import itertools

import numpy as np

from drake_dcg.inference.dcg import DCG, _Alternatives, alternatives


def set_values(n: int, power_set_max: int, max_size: int) -> np.ndarray:
    """Membership matrix (values x candidates) of the enumerated set values."""
    if n <= power_set_max:
        codes = np.arange(2 ** n)
        return ((codes[:, None] >> np.arange(n)[None, :]) & 1).astype(bool)
    rows = [np.zeros((1, n), bool), np.eye(n, dtype=bool)]
    for size in range(2, max_size + 1):
        combos = np.array(list(itertools.combinations(range(n), size)), dtype=np.int64)
        m = np.zeros((len(combos), n), bool)
        m[np.repeat(np.arange(len(combos)), size), combos.ravel()] = True
        rows.append(m)
    return np.concatenate(rows)


class HybridG3DCG(DCG):
    kind = "hybrid"

    def __init__(self, beam_width: int = 4, k_parses: int = 5, l2: float = 1.0, max_iter: int = 500,
                 space=None, lexicon=None, power_set_max: int = 6):
        super().__init__(beam_width, k_parses, l2, max_iter, space, lexicon)
        self.power_set_max = power_set_max

    @classmethod
    def from_dcg(cls, dcg: DCG, power_set_max: int = 6) -> "HybridG3DCG":
        """A hybrid sharing a fitted DCG's factors (its training is the DCG's)."""
        dcg._check_fitted()
        model = cls(dcg.beam_width, dcg.k_parses, dcg.l2, dcg.max_iter, dcg.space, dcg.lexicon, power_set_max)
        for name in ("lexicon_", "vocab_", "templates_", "weights_", "n_examples_", "training_digest_"):
            setattr(model, name, getattr(dcg, name))
        return model

    def _set_size(self, info, infos) -> int:
        """How many elements a set value may need: the number of conjuncts below (1 without a conjunction)."""
        def conjuncts(i: int) -> int:
            inf = infos[i]
            if inf.kind == "NP" and inf.conjunction:
                return sum(conjuncts(k) for k in inf.children if infos[k].kind == "NP")
            if inf.kind == "PP":
                return max([conjuncts(k) for k in inf.eff_children if infos[k].kind == "NP"] or [1])
            return 1
        return max(1, conjuncts(info.index))

    def _set_alternatives(self, logp: np.ndarray, members: np.ndarray, width: int) -> _Alternatives:
        delta = logp[:, 1] - logp[:, 0]
        scores = members.astype(np.float64) @ delta
        m = scores.max()
        log_norm = m + np.log(np.exp(scores - m).sum())
        lp = scores - log_norm
        top = np.argsort(-lp)[:width]
        alts, value_logp = [], {}
        for t in top:
            val = frozenset(int(i) for i in np.nonzero(members[t])[0])
            alts.append((val, float(lp[t])))
            value_logp[val] = float(lp[t])
        return _Alternatives(logp, alts, int(members.shape[0]), value_logp)

    def _phrase_alternatives(self, info, infos, g, scene, width):
        logp, n_dcg = self._factor_logp(info, infos, g, scene)
        if info.kind == "VP":
            return _Alternatives(logp, alternatives(logp, width, False), n_dcg)
        members = set_values(logp.shape[0], self.power_set_max, self._set_size(info, infos))
        return self._set_alternatives(logp, members, width)

    def _metadata(self, held_out_score):
        doc = super()._metadata(held_out_score)
        doc["hyperparameters"]["power_set_max"] = self.power_set_max
        return doc

    def _load_extra(self, doc, arrays, folder) -> None:
        self.power_set_max = int(doc["hyperparameters"].get("power_set_max", 6))
