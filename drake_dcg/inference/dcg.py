"""The Distributed Correspondence Graph (Howard, Tellex, Roy, ICRA 2014).

One correspondence variable per (phrase, candidate grounding): an NP's
candidates are the space's objects, a PP's its regions (true/false each), a
VP's its constraint variables (inactive/active/inverted each). Each variable
has a log-linear factor conditioned on the phrase's words, the groundings of
the phrase's children and the world (`drake_dcg.features`). Inference walks
the parse bottom-up keeping a beam of the `beam_width` most probable joint
groundings (alternatives of one phrase come from flipping its least confident
variables), scored by summed log-probabilities; each of the parser's k-best
parses is grounded and the most probable wins.

The grounded set is the union of every verb phrase's constraints (VP
conjunctions unite; the VP of a while/without clause contributes its own,
path-window ones) plus SPEC section 5's implicit collision constraints, added
by rule after inference with probability 1.0 (`symbols.with_implicit_constraints`):
they hold for every motion, so inferring them would only spend factors.

A referring expression (a maximal NP, or a conjunct of one) that grounds to
no object raises NoReferentError; to several, AmbiguousReferenceError (SPEC
section 5: the robot does not guess).
"""
from __future__ import annotations

import bisect
import sys
import time
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable, Sequence

import numpy as np

from drake_dcg import features as F
from drake_dcg.factors import (LogLinearModel, ModelFormatError, digest_json, load_folder, package_versions,
                               save_folder)
from drake_dcg.inference.errors import (AmbiguousReferenceError, CountMismatchError, DroppedPlaceError,
                                        ExampleFormatError, GroundingError, LostPlaceError, NoGoalError,
                                        NoReferentError, NotFittedError, UnlearnedError)
from drake_dcg.inference import pruning
from drake_dcg.inference.examples import Example, phrase_from_bracketed
from drake_dcg.inference.model_check import check_saved_model, unlearned_in
from drake_dcg.inference.one_goal import refuse_structured
from drake_dcg.inference.result import Grounding, PhraseGrounding
from drake_dcg.inference.space import VALUES, SpaceConfig, SymbolSpace, placement_candidates
from drake_dcg.language.distance import candidate_distances, stated_distance
from drake_dcg.language.phrase import Phrase
from drake_dcg.lexicon import Lexicon, from_mapping, load_lexicon
from drake_dcg.symbols import FLOOR, Constraint, find_conflicts, is_object_parent, with_implicit_constraints
from drake_dcg.world import WorldModel

KINDS = F.KINDS


def split_conjoined_places(phrase: Phrase) -> Phrase:
    """A verb phrase with conjoined places, VP(go, PP1, and, PP2), as conjoined verb phrases,
    VP(VP(go, PP1), and, VP(go, PP2)): each place is its own goal.

    A ternary variable per (relation, parent, object, window) cannot hold two values, so
    "go near the desk and far from the desk" would otherwise lose one of its goals; SPEC
    wants both, and the conflict reported. The verb's other arguments (a robot-part object,
    a with-phrase) go to every conjunct; a while/without clause to the last one.
    """
    from dataclasses import replace as _replace

    children = tuple(split_conjoined_places(c) for c in phrase.children)
    phrase = _replace(phrase, children=children)
    if phrase.label != "VP":
        return phrase
    ccs = [t for t in phrase.tokens if t.tag == "CC"]
    places = [c for c in children if c.label == "PP" and (not c.tokens or c.tokens[0].word != "with")]
    if len(places) < 2 or not ccs or any(c.label == "VP" for c in children):
        return phrase
    verb = tuple(t for t in phrase.tokens if t.tag != "CC")
    shared = [c for c in children if c not in places and c.label != "SBAR"]
    clauses = [c for c in children if c.label == "SBAR"]
    conjuncts = []
    for i, place in enumerate(places):
        kids = tuple(shared) + (place,) + (tuple(clauses) if i == len(places) - 1 else ())
        kids = tuple(sorted(kids, key=lambda c: c.span[0]))
        order = tuple([("t", j) for j in range(len(verb))] + [("c", j) for j in range(len(kids))])
        conjuncts.append(Phrase("VP", verb, kids, order))
    order: list[tuple[str, int]] = []
    for i in range(len(conjuncts)):
        order.append(("c", i))
        if i < len(ccs):
            order.append(("t", i))
    return Phrase("VP", tuple(ccs[: len(conjuncts) - 1]), tuple(conjuncts), tuple(order))


def tree_distances(tree: Phrase, lexicon: Lexicon) -> tuple[float, ...]:
    """Every bound the tree's numeric phrases can give (SPEC 8.1: D, D + 0.25, D - 0.25):
    the distance-carrying candidates of the symbol space for this instruction."""
    out: set[float] = set()
    for p in tree.walk():
        if p.label == "PP":
            d = stated_distance(p, lexicon)
            if d is not None:
                out.update(candidate_distances(d.metres))
    return tuple(sorted(out))


def prepare_parser(lexicon: Lexicon | None) -> None:
    """Import the parser and build its grammar for `lexicon` (cached), so timings measure parsing only."""
    try:
        from drake_dcg.language import parser
    except ImportError:  # pragma: no cover - the parser ships with the package
        return
    parser.load_grammar(lexicon)


def parse_instruction(instruction: str, k: int, lexicon: Lexicon | None) -> list[tuple[Phrase, float]]:
    """The parser's k most probable trees with their log-probabilities (drake_dcg.language.parser)."""
    try:
        from drake_dcg.language import parser
    except ImportError as e:  # pragma: no cover - the parser ships with the package
        raise GroundingError(f"the parser is not available ({e}); pass parses= explicitly") from None
    if hasattr(parser, "parse_scored"):
        return list(parser.parse_scored(instruction, k=k, lexicon=lexicon))
    return [(p, 0.0) for p in parser.parse(instruction, k=k, lexicon=lexicon)]


def _scored(parses) -> list[tuple[Phrase, float]]:
    """Parses given as Phrase trees or (Phrase, log-probability) pairs."""
    return [p if isinstance(p, tuple) else (p, 0.0) for p in parses]


@dataclass
class _SceneCache:
    world: WorldModel
    space: SymbolSpace
    wf: F.WorldFeatures
    weights: dict = field(default_factory=dict)  # (kind, language features) -> (the model's W, phrase weights)


class _Alternatives:
    """One phrase's factor outputs in one context: log-probabilities and its beam alternatives."""

    __slots__ = ("logp", "alts", "evals", "value_logp")

    def __init__(self, logp: np.ndarray, alts: list[tuple[Any, float]], evals: int,
                 value_logp: dict | None = None):
        self.logp, self.alts, self.evals = logp, alts, evals
        # models whose phrase variable is one unknown over sets (Hybrid, G3): log p of each value kept
        self.value_logp = value_logp


def _entries_times(rows: np.ndarray, cols: np.ndarray, shape: tuple[int, int], kept: np.ndarray | None,
                   Ms: np.ndarray) -> np.ndarray:
    """`csr_matrix((ones, (rows, cols)), shape)[kept] @ Ms`, to the last bit, without the matrix.

    A VP's feature matrix has a handful of entries per row; building, slicing and multiplying
    it as a scipy matrix cost more than the product (most of a VP factor's time). scipy sums
    repeated entries, sorts each row's columns and then adds `1 * Ms[column]` row by row in
    that order, from zero; np.unique gives the entries in that order with their counts and
    np.add.at adds them in it, so the scores (and every grounding) are unchanged."""
    n_rows, n_cols = shape
    if kept is not None:
        at = np.full(n_rows, -1, np.int64)
        at[kept] = np.arange(len(kept))
        rows = at[rows]
        ok = rows >= 0
        rows, cols, n_rows = rows[ok], cols[ok], len(kept)
    key, count = np.unique(rows.astype(np.int64) * n_cols + cols, return_counts=True)
    out = np.zeros((n_rows, Ms.shape[1]))
    np.add.at(out, key // n_cols, count[:, None] * Ms[key % n_cols])
    return out


def alternatives(logp: np.ndarray, width: int, as_set: bool) -> list[tuple[Any, float]]:
    """The best assignment of independent variables and up to width-1 single flips of the least confident.

    An assignment is the frozenset of true rows (as_set) or the (row, value) pairs of the rows
    not at value 0, both built in increasing row order."""
    best = np.argmax(logp, axis=1)
    rows = np.arange(logp.shape[0])
    top = logp[rows, best]
    base = float(top.sum())
    nz = np.flatnonzero(best).tolist()
    values = dict(zip(nz, best[nz].tolist())) if not as_set else None

    def encode(on: list[int], vals: dict | None) -> Any:
        if as_set:
            return frozenset(on)
        return tuple((i, vals[i]) for i in on)

    out = [(encode(nz, values), base)]
    if width > 1 and logp.shape[0]:
        masked = logp.copy()
        masked[rows, best] = -np.inf
        second = np.argmax(masked, axis=1)
        delta = masked[rows, second] - top
        m = min(width - 1, len(delta))
        order = np.argpartition(-delta, m - 1)[:m] if m < len(delta) else np.arange(len(delta))
        order = order[np.argsort(-delta[order])]
        for r, v, d in zip(order.tolist(), second[order].tolist(), delta[order].tolist()):
            # row r flipped to its second value: in or out of the nonzero rows, order kept
            at = bisect.bisect_left(nz, r)
            present = at < len(nz) and nz[at] == r
            on = nz[:at] + ([r] if v else []) + nz[at + present:]
            if as_set:
                out.append((encode(on, None), base + d))
            else:
                vals = dict(values)
                vals[r] = v
                out.append((encode(on, vals), base + d))
    return out


def _mask_impossible(S: np.ndarray, kept: np.ndarray | None, space: SymbolSpace) -> None:
    """SPEC 9.8 in a VP factor's scores (in place): a variable that cannot be true here (holding an
    object the gripper cannot take) stays inactive, and holding is never inverted, whether or not
    the phrase is pruned."""
    allowed, active_only = getattr(space, "var_allowed", None), getattr(space, "var_active_only", None)
    if active_only is None:
        return
    rows = kept if kept is not None else slice(None)
    S[active_only[rows], 2] = pruning.PRUNED_LOGP
    if allowed is not None:
        S[~allowed[rows], 1:] = pruning.PRUNED_LOGP


class DCG:
    """Distributed Correspondence Graph grounding model.

    `DCG(beam_width=4, k_parses=5, l2=1.0).fit(examples)` then
    `ground(instruction, world)`; `save(folder)` / `DCG.load(folder)`.
    """

    kind = "dcg"
    prune = True  # evaluate factors on the candidates a phrase's words allow (pruning.py); not saved

    def __init__(self, beam_width: int = 4, k_parses: int = 5, l2: float = 1.0, max_iter: int = 500,
                 space: SpaceConfig | None = None, lexicon: Lexicon | None = None):
        self.beam_width = beam_width
        self.k_parses = k_parses
        self.l2 = l2
        self.max_iter = max_iter
        self.space = space
        self.lexicon = lexicon

    # ------------------------------------------------------------------ setup
    @property
    def space_config(self) -> SpaceConfig:
        return self.space or SpaceConfig()

    def _lexicon(self) -> Lexicon:
        if getattr(self, "lexicon_", None) is not None:
            return self.lexicon_
        return self.lexicon or load_lexicon()

    def _scene(self, world: WorldModel, space: SymbolSpace | None = None,
               distances: tuple[float, ...] = (),
               placed: tuple[tuple[str, ...], tuple[str, ...]] = ((), ())) -> _SceneCache:
        """The world's symbol space and features; `distances` (from the parse's numeric phrases)
        add SPEC 8.1's distance-carrying candidates, `placed` (space.placement_candidates, from its
        noun phrases' words) SPEC 9.8's object-parent ones."""
        cache = self.__dict__.setdefault("_scene_cache", {})
        key = (world, space.config if space is not None else self.space_config,
               () if space is not None else tuple(distances), () if space is not None else placed)
        hit = cache.get(key)
        if hit is None:
            sp_ = space or SymbolSpace.from_world(world, self.space_config, tuple(distances), placed)
            hit = _SceneCache(world, sp_, F.WorldFeatures.from_world(world, sp_.config.region_relations))
            if len(cache) > 32:
                cache.clear()
            cache[key] = hit
        return hit

    def _template_map(self, kind: str, config: SpaceConfig) -> np.ndarray:
        """Index of each of this space's templates in the model's weights (-1: never trained)."""
        cache = self.__dict__.setdefault("_tmaps", {})
        key = (kind, config)
        if key not in cache:
            index = {n: i for i, n in enumerate(self.templates_[kind])}
            cache[key] = np.array([index.get(n, -1) for n in F.templates(kind, config)], dtype=np.int64)
        return cache[key]

    # --------------------------------------------------------------- features
    def _context(self, info: F.PhraseInfo, infos: list[F.PhraseInfo], g: Sequence[Any], space: SymbolSpace):
        """Children's groundings as the feature functions take them."""
        n_obj = len(space.objects)
        child_objects = np.zeros(n_obj, bool)
        child_regions: set[int] = set()
        child_values = np.zeros(len(space.variables), np.int64)
        has_np = False
        for k in info.eff_children:
            kid = infos[k]
            val = g[k]
            if kid.kind == "NP":
                has_np = True
                if val:
                    child_objects[list(val)] = True
            elif kid.kind == "PP" and val:
                child_regions |= set(val)

            elif kid.kind == "VP" and val:
                for var, v in val:
                    child_values[var] = v
        return child_objects, child_regions, child_values, has_np

    def _candidate_matrix(self, info, infos, g, scene: _SceneCache, context=None,
                          entries: bool = False) -> tuple[Any, list[str]]:
        """(candidates x templates) feature matrix of a phrase in context, and extra language features.

        `entries`: a VP's matrix as `features.vp_feature_entries` gives it (rows, columns, shape),
        which `_entries_times` multiplies without building it."""
        space, wf = scene.space, scene.wf
        objs, regs, vals, has_np = context if context is not None else self._context(info, infos, g, space)
        if info.kind == "NP":
            described = []  # SPEC 8.4: bearing and landmark-superlative PPs describe this NP
            for k in info.eff_children:
                kid = infos[k]
                if kid.kind == "PP" and (kid.bearing or kid.lm_superlative):
                    regs = regs - set(g[k] or ())  # a copy: the context is shared with pruning
                    described.append(("bearing", kid.bearing, ()) if kid.bearing else
                                     ("lmsup", kid.lm_superlative, sorted(g[k] or ())))
            return F.np_features(info, objs, sorted(regs), has_np, space, wf, described), []
        if info.kind == "PP":
            return F.pp_features(objs, space), []
        regions = np.zeros(len(space.regions), bool)
        if regs:
            regions[list(regs)] = True

        def parts_of(i: int) -> list[str]:
            v = g[i] or ()
            return [space.objects[o].name for o in sorted(v) if space.objects[o].kind == "robot_part"]

        extra = F.vp_context(info, infos, parts_of)
        features = F.vp_feature_entries if entries else F.vp_features
        place = self._place_objects(info, infos, g, space)
        return features(objs, regions, vals, space, self._child_distances(info, infos, g, space), place,
                        _placing(info, infos, objs, place, space)), extra

    @staticmethod
    def _place_objects(info, infos, g, space: SymbolSpace) -> np.ndarray | None:
        """The scene objects the noun phrases of a VP's place phrases grounded ("on the shelf": the
        shelf), the landmarks of SPEC 9.8's object-parent variables; None in a space without them."""
        if getattr(space, "var_parent", None) is None:
            return None
        out = np.zeros(space.n_scene, bool)
        for k in info.eff_children:
            kid = infos[k]
            if kid.kind != "PP":
                continue
            for j in kid.eff_children:
                if infos[j].kind == "NP" and g[j]:
                    idx = [o for o in g[j] if o < space.n_scene]
                    out[idx] = True
        return out

    @staticmethod
    def _child_distances(info, infos, g, space: SymbolSpace) -> list[tuple[float, np.ndarray]]:
        """(metres, objects its regions name) of each child PP stating a distance (SPEC 8.1)."""
        out = []
        for k in info.eff_children:
            kid = infos[k]
            if kid.kind == "PP" and kid.distance is not None and g[k]:
                named = np.zeros(space.n_scene, bool)
                named[space.region_child[sorted(g[k])]] = True
                out.append((kid.distance.metres, named))
        return out

    def _lang_index(self, kind: str, feats: Iterable[str]) -> np.ndarray:
        return self.vocab_[kind].lookup(feats)

    def _phrase_weights(self, kind: str, li: np.ndarray, scene: _SceneCache) -> np.ndarray:
        """(templates x values) weights of a phrase with language features `li` in `scene`'s space:
        W[li] summed, laid out in the space's template order. The beam scores a phrase in every
        context its children give it, and each parse again, with the same words: kept with the
        scene (so dropped with it)."""
        key = (kind, li.tobytes())
        W = self.weights_[kind]
        hit = scene.weights.get(key)
        if hit is not None and hit[0] is W:  # training (EM) replaces the weights: computed anew then
            return hit[1]
        tmap = self._template_map(kind, scene.space.config)
        M = W[li].sum(axis=0) if li.size else np.zeros((W.shape[1], W.shape[2]))
        Ms = np.where((tmap >= 0)[:, None], M[np.maximum(tmap, 0)], 0.0)
        scene.weights[key] = (W, Ms)
        return Ms

    def _factor_logp(self, info, infos, g, scene: _SceneCache) -> tuple[np.ndarray, int]:
        kind = info.kind
        context = self._context(info, infos, g, scene.space)
        C, extra = self._candidate_matrix(info, infos, g, scene, context, entries=kind == "VP")
        # Only the symbols the phrase's words and children allow (pruning.py; prune=False: every symbol).
        place = self._place_objects(info, infos, g, scene.space) if kind == "VP" else None
        keep = pruning.candidate_rows(info, context, scene.space, scene.wf, place) if self.prune else None
        kept = None if keep is None else np.flatnonzero(keep)
        if kept is not None and kind != "VP":
            C = C[kept]
        li = self._lang_index(kind, (*info.lang, *extra))
        K = self.weights_[kind].shape[2]
        Ms = self._phrase_weights(kind, li, scene)
        if kind == "VP":
            S = _entries_times(*C, kept, Ms)
            _mask_impossible(S, kept, scene.space)
        else:
            S = C @ Ms if _issparse(C) else C.astype(np.float64) @ Ms
            S = np.asarray(S)
        m = S.max(axis=1, keepdims=True)
        logp = S - (m + np.log(np.exp(S - m).sum(axis=1, keepdims=True)))
        if keep is not None:  # the count stays the phrase's whole space (the paper's Table I measure)
            return pruning.expand(logp, keep), len(keep) * K
        return logp, S.shape[0] * K

    # -------------------------------------------------------------- inference
    def _check_fitted(self) -> None:
        if not hasattr(self, "weights_"):
            raise NotFittedError(f"this {type(self).__name__} is not fitted: call fit(examples) or load(folder)")

    def _ground_parse(self, tree: Phrase, scene: _SceneCache, referents: dict | None = None, infos=None):
        """Beam search over one parse: (log-probability, groundings per phrase, phrase results).

        `referents` fixes noun phrases, {(label, span): object name}, to one object each: the
        alternatives layer (drake_dcg.inference.alternatives) grounds "a box" once per box so.
        `infos`: the parse's `features.analyse` when the caller has it.
        """
        from drake_dcg.inference.choices import current

        infos = infos if infos is not None else F.analyse(tree, F.WordClasses(self._lexicon()))
        chosen = current()
        width = max(1, int(self.beam_width))
        cache: dict[tuple, _Alternatives] = {}
        evals = [0] * len(infos)  # factors of one evaluation of the phrase (the paper's Table I)
        contexts = [0] * len(infos)  # how many children's contexts the beam evaluated it in
        states: list[tuple[float, list[Any]]] = [(0.0, [None] * len(infos))]
        for info in infos:
            if info.kind is None:
                continue
            new: list[tuple[float, list[Any]]] = []
            for score, g in states:
                key = (info.index, tuple(g[k] for k in info.eff_children))
                alt = cache.get(key)
                if alt is None:
                    alt = self._phrase_alternatives(info, infos, g, scene, width)
                    fixed = referents.get((info.label, info.phrase.span)) if referents else None
                    if fixed is None and info.kind == "NP" and chosen.objects:  # SPEC 9.7: an answered question
                        fixed = chosen.object_for(info.text)
                        fixed = fixed if fixed in scene.space.object_names else None
                    if fixed is not None and info.kind == "NP":
                        alt = _fixed_referent(alt, scene.space.object_index(fixed))
                    cache[key] = alt
                    evals[info.index] = max(evals[info.index], alt.evals)
                    contexts[info.index] += 1
                for grounding, lp in alt.alts:
                    g2 = list(g)
                    g2[info.index] = grounding
                    new.append((score + lp, g2))
            new.sort(key=lambda s: -s[0])
            seen, states = set(), []
            for s in new:
                sig = tuple(map(_hashable, s[1]))
                if sig not in seen:
                    seen.add(sig)
                    states.append(s)
                if len(states) >= width:
                    break
        score, g = states[0]
        return score, g, infos, cache, (evals, contexts)

    def _phrase_alternatives(self, info, infos, g, scene: _SceneCache, width: int) -> _Alternatives:
        """A phrase's factors in one context and its `width` best groundings."""
        logp, n = self._factor_logp(info, infos, g, scene)
        return _Alternatives(logp, alternatives(logp, width, info.kind != "VP"), n)

    def _phrase_results(self, infos, g, cache, evals, space: SymbolSpace):
        evals, contexts = evals
        out = []
        uncertain: list[dict[str, Any]] = []
        probs: dict[Constraint, float] = {}
        for info in infos:
            if info.kind is None:
                continue
            alt = cache[(info.index, tuple(g[k] for k in info.eff_children))]
            val = g[info.index]
            if info.kind == "VP":
                if alt.logp is not None:
                    uncertain.extend(_uncertain_variables(alt.logp, space, info.text))
                syms = []
                for var, v in val:
                    c = space.constraint(var, v)
                    p = float(np.exp(alt.value_logp[val])) if alt.value_logp is not None \
                        else float(np.exp(alt.logp[var, v]))
                    syms.append((c, p))
                    probs[c] = max(p, probs.get(c, 0.0))
            else:
                pool = space.objects if info.kind == "NP" else space.regions
                if alt.value_logp is not None:
                    syms = [(pool[i], float(np.exp(alt.value_logp[val]))) for i in sorted(val)]
                else:
                    syms = [(pool[i], float(np.exp(alt.logp[i, 1]))) for i in sorted(val)]
            out.append(PhraseGrounding(info.label, info.text, info.phrase.span, tuple(syms), evals[info.index],
                                       contexts[info.index]))
        return out, probs, uncertain

    def _check_references(self, infos, g, space: SymbolSpace) -> None:
        for info in infos:
            if info.kind != "NP":
                continue
            val = g[info.index] or frozenset()
            if info.pronoun is not None and info.antecedent is None:
                raise NoReferentError(f"'{info.text}' refers to nothing named before it",
                                      info.text, say="name the object")
            if info.maximal and info.conjunction and not val:
                raise NoReferentError(f"'{info.text}' fits no object of the scene", info.text)
            if not info.referring:
                continue
            names = tuple(space.objects[i].name for i in sorted(val))
            if not names:
                raise NoReferentError(f"'{info.text}' fits no object of the scene", info.text)
            if info.plural or info.pronoun == "them":  # SPEC 8.4: every object that fits ("them": its antecedent's)
                if info.count is not None and len(names) != info.count:
                    raise CountMismatchError(
                        f"'{info.text}' fits {len(names)} object{'s' * (len(names) != 1)} ({', '.join(names)}), "
                        f"not {info.count}: "
                        f"drop the count to mean all of them, or name the ones you mean",
                        info.text, names)
                continue
            if len(names) > 1:
                raise AmbiguousReferenceError(
                    f"'{info.text}' fits several objects: {', '.join(names)}; say which one", info.text, names)

    @staticmethod
    def _check_places(infos, g, space: SymbolSpace) -> None:
        """Each side a verb phrase's own place phrase names ("in front of X") is one of its
        constraints (SPEC 5: a half-plane of X). The DCG grounds every phrase on its own, so a
        verb phrase of a shape no example showed can keep the proximity and drop the side, a
        different goal with exit 0 (the worst defect); such a reading loses (LostPlaceError)."""
        for info in infos:
            if info.kind != "VP" or info.negated:
                continue
            sides = {(c.relation, c.child) for c in (space.constraint(var, v) for var, v in (g[info.index] or ()))
                     if c.relation.startswith("half_plane")}
            for k in info.children:
                kid = infos[k]
                if kid.kind != "PP":
                    continue
                for r in sorted(g[k] or ()):
                    reg = space.regions[r]
                    want = "half_plane_y" if reg.relation in ("left", "right") else "half_plane_x"
                    if reg.relation in ("left", "right", "front", "back") and (want, reg.child) not in sides:
                        raise LostPlaceError(kid.text, info.text)

    def _check_learned(self, infos) -> None:
        """A reading that uses a meaning the training data never showed (model_check.unlearned_in)
        is refused rather than grounded as if those words were not said (issue 23 item 7)."""
        missing = unlearned_in(infos, self.vocab_, self._lexicon())
        if missing:
            raise UnlearnedError(missing)

    @staticmethod
    def _check_described(infos) -> None:
        """A robot-relative or landmark-superlative place ("on your right", "nearest the table")
        only picks among the objects of the noun phrase it belongs to; under a verb phrase (or
        anything but an NP) it grounds to nothing and would be dropped (issue 23 item 5)."""
        for info in infos:
            if info.kind == "NP":
                continue
            for k in info.children:
                kid = infos[k]
                if kid.kind == "PP" and (kid.bearing or kid.lm_superlative):
                    raise DroppedPlaceError(kid.text, info.text)

    def _check_goal(self, instruction, infos, g, cache, evals, space: SymbolSpace) -> None:
        """SPEC 8.4: a reading with no explicit constraint (only implicit collision ones) is not a
        goal; it raises NoGoalError with the model's uncertain readings, so a parse that does
        carry a goal wins, and with none the user hears why nothing would happen."""
        for info in infos:
            if info.kind == "VP" and any(not space.constraint(var, v).is_implicit_collision
                                         for var, v in (g[info.index] or ())):
                return
        _, _, uncertain = self._phrase_results(infos, g, cache, evals, space)
        raise NoGoalError(instruction, uncertain)

    def ground(self, instruction: str, world: WorldModel, parses: Sequence[Phrase] | None = None,
               space: SymbolSpace | None = None, referents: dict | None = None) -> Grounding:
        """The most probable constraint set of `instruction` in `world` (implicit collisions included).

        One goal: an instruction with stages or alternatives ("..., then ...", "X or Y", "a box")
        raises NeedsStructureError naming `drake_dcg.inference.alternatives.ground_instruction`,
        which grounds those. `referents` ({(label, span): object name}) fixes noun phrases of the
        parses to one object each.
        """
        self._check_fitted()
        parse_ms = None
        if parses is None:
            lexicon = self._lexicon()
            prepare_parser(lexicon)  # one-off import and grammar build: not part of parse_ms
            t0 = time.perf_counter()
            parses = parse_instruction(instruction, self.k_parses, lexicon)
            parse_ms = (time.perf_counter() - t0) * 1e3
            refuse_structured(instruction, parses, lexicon)  # "or", "then": not one goal (issue 23 item 6)
        parses = _scored(parses)
        t0 = time.perf_counter()
        best = None
        first_error: GroundingError | None = None
        lost: LostPlaceError | None = None
        dropped: DroppedPlaceError | None = None
        lexicon = self._lexicon()
        for tree, parse_lp in parses[: max(1, self.k_parses)]:
            tree = split_conjoined_places(tree)
            infos = F.analyse(tree, F.WordClasses(lexicon))
            placed = placement_candidates(infos, world) if space is None else ((), ())
            scene = self._scene(world, space, tree_distances(tree, lexicon), placed)
            score, g, infos, cache, evals = self._ground_parse(tree, scene, referents, infos)
            score += parse_lp
            try:
                self._check_learned(infos)
                self._check_references(infos, g, scene.space)
                self._check_places(infos, g, scene.space)
                self._check_described(infos)
                self._check_goal(instruction, infos, g, cache, evals, scene.space)
            except LostPlaceError as e:  # said first: the reading that grounded all but one place
                lost = lost or e
                continue
            except DroppedPlaceError as e:  # said last: the reading with the place on its object says more
                dropped = dropped or e
                continue
            except GroundingError as e:
                first_error = first_error or e
                continue
            if best is None or score > best[0] + 1e-9:
                best = (score, g, infos, cache, evals, tree, scene)
        if best is None:
            if first_error is None and lost is None and dropped is None:
                raise GroundingError(f"no parse of '{instruction}' to ground")
            raise lost or first_error or dropped
        score, g, infos, cache, evals, tree, scene = best
        return self._result(instruction, scene, score, g, infos, cache, evals, tree, parse_ms, t0, len(parses))

    def _result(self, instruction, scene, score, g, infos, cache, evals, tree, parse_ms, t0, n_parses,
                explicit: dict[Constraint, float] | None = None, phrases=None) -> Grounding:
        uncertain: list[dict[str, Any]] = []
        if phrases is None:
            phrases, explicit, uncertain = self._phrase_results(infos, g, cache, evals, scene.space)
        full = with_implicit_constraints(list(explicit), scene.space.object_names)
        constraints = tuple((c, explicit.get(c, 1.0)) for c in full)
        conflicts = tuple(tuple(group) for group in find_conflicts(full))
        inference_ms = (time.perf_counter() - t0) * 1e3
        return Grounding(instruction, constraints, tuple(phrases), tree, parse_ms, inference_ms, conflicts,
                         float(score), self.kind, n_parses, extra={"uncertain": uncertain})

    # --------------------------------------------------------------- training
    def _tree_for(self, ex: Example, lexicon: Lexicon) -> Phrase:
        wanted = {(a.label, a.span) for a in ex.phrases}
        if ex.tree is not None:
            return phrase_from_bracketed(ex.tree)
        parses = parse_instruction(ex.instruction, self.k_parses, lexicon)
        for tree, _ in parses:
            have = {(p.label, p.span) for p in tree.walk()}
            if wanted <= have:
                return tree
        raise ExampleFormatError(f"example {ex.id}: no parse of '{ex.instruction}' holds every annotated "
                                 f"phrase {sorted(wanted - have)}")

    def _gold(self, ex: Example, infos: list[F.PhraseInfo], space: SymbolSpace) -> list[Any]:
        """Annotated groundings per phrase (None: not annotated), SBAR ones handed to their inner VP,
        unannotated conjunctions given the union of their annotated conjuncts."""
        by_key = {(a.label, a.span): a for a in ex.phrases}
        gold: list[Any] = [None] * len(infos)
        for info in infos:
            a = by_key.get((info.label, info.phrase.span))
            if a is None and info.kind == "VP" and info.parent is not None and infos[info.parent].label == "SBAR":
                a = by_key.get(("SBAR", infos[info.parent].phrase.span))
            if a is None or info.kind is None:
                continue
            try:
                if info.kind == "NP" and a.objects is not None:
                    gold[info.index] = frozenset(space.object_index(o) for o in a.objects)
                elif info.kind == "PP" and a.regions is not None:
                    gold[info.index] = frozenset(space.region_index(r.relation, r.child) for r in a.regions)
                elif info.kind == "VP" and a.constraints is not None:
                    placed = [c for c in a.constraints if is_object_parent(c.parent)]
                    if placed and (any(c.relation not in _LEARNED_OBJECT_RELATIONS or c.child == FLOOR
                                       for c in placed)
                                   or not any(infos[k].kind == "PP" for k in info.eff_children)):
                        # SPEC 9.8's side / between of an object placed, on(X, floor) and a put with no
                        # place phrase ("put X down": the surface below it) stay the rule layer's
                        # (manipulation_language); on(X, Y) / proximity(X, Y) of "put X on / by Y" are
                        # variables. (A put with no place phrase would teach "approach the desk with
                        # the robot" that a verb's object is no goal.)
                        continue
                    vals = {}
                    for c in a.constraints:
                        vals[space.variable_index(c.key, c.distance)] = VALUES.index(c.expression)
                    gold[info.index] = tuple(sorted(vals.items()))
            except (KeyError, ValueError):
                raise ExampleFormatError(f"example {ex.id}: annotation of '{info.text}' names a symbol outside "
                                         f"the symbol space") from None
        for info in infos:  # children before parents
            if gold[info.index] is None and info.kind in ("NP", "VP") and info.conjunction:
                kids = [k for k in info.eff_children if infos[k].kind == info.kind]
                if kids and all(gold[k] is not None for k in kids):
                    if info.kind == "NP":
                        gold[info.index] = frozenset().union(*(gold[k] for k in kids))
                    else:
                        merged = {}
                        for k in kids:
                            merged.update(dict(gold[k]))
                        gold[info.index] = tuple(sorted(merged.items()))
        return gold

    def _labels(self, kind: str, value: Any, n: int) -> np.ndarray:
        y = np.zeros(n, np.int64)
        if kind == "VP":
            for var, v in value:
                y[var] = v
        elif value:
            y[list(value)] = 1
        return y

    def _training_rows(self, examples: Sequence[Example], lexicon: Lexicon):
        classes = F.WordClasses(lexicon)
        vocab = {k: F.Vocabulary() for k in KINDS}
        rows: dict[str, Counter] = {k: Counter() for k in KINDS}
        self.fit_skipped_ = []
        self.templates_ = {k: F.templates(k, self.space_config) for k in KINDS}
        for ex in examples:
            try:
                tree = self._tree_for(ex, lexicon)
            except (ExampleFormatError, GroundingError, ValueError) as e:
                self.fit_skipped_.append((ex.id, str(e)))
                continue
            infos = F.analyse(tree, classes)
            scene = self.training_scene(ex, tree, infos, lexicon)
            try:
                gold = self._gold(ex, infos, scene.space)
            except ExampleFormatError as e:  # annotations outside this model's symbol space
                self.fit_skipped_.append((ex.id, str(e)))
                continue
            self.add_grounding_rows(vocab, rows, infos, gold, scene)
        return vocab, rows

    def training_scene(self, ex: Example, tree: Phrase, infos, lexicon: Lexicon) -> _SceneCache:
        """The scene an annotated example trains in: its stated distances' candidates (SPEC 8.1) and
        the object-parent candidates its words and annotations give (SPEC 9.8, `_placed_for`)."""
        world = WorldModel.from_scene(ex.scene)
        return self._scene(world, None, tree_distances(tree, lexicon), _placed_for(ex, infos, world))

    def add_grounding_rows(self, vocab: dict[str, F.Vocabulary], rows: dict[str, Counter], infos, gold,
                           scene: _SceneCache, weight: float = 1.0, fill: dict[int, Any] | None = None) -> None:
        """Training rows of one parse whose phrases have the groundings `gold` (None: no rows for that
        phrase), added to `rows` with `weight`; shared by aligned training and latent (sets-alone) EM.
        `fill`: groundings of unannotated phrases their parents' factors see (no rows of their own;
        default: SPEC 9.8's placed object for an unannotated pronoun, `_placed_objects_of`)."""
        if fill is None:
            fill = _placed_objects_of(infos, gold, scene.space)
        context = [v if v is not None else (fill or {}).get(i.index, () if i.kind == "VP" else frozenset())
                   for v, i in zip(gold, infos)]
        for info in infos:
            if info.kind is None or gold[info.index] is None:
                continue
            C, extra = self._candidate_matrix(info, infos, context, scene)
            lang = tuple(vocab[info.kind].add(s) for s in (*info.lang, *extra))
            dense = C.toarray().astype(bool) if _issparse(C) else C
            y = self._labels(info.kind, gold[info.index], dense.shape[0])
            self._add_rows(rows[info.kind], lang, dense, y, weight)

    @staticmethod
    def _add_rows(counter: Counter, lang: tuple[int, ...], dense: np.ndarray, y: np.ndarray,
                  weight: float = 1.0) -> None:
        packed = np.packbits(dense, axis=1)
        keyed = np.concatenate([packed, y[:, None].astype(np.uint8)], axis=1)
        uniq, first, counts = np.unique(keyed, axis=0, return_index=True, return_counts=True)
        for r, c in zip(first, counts):
            counter[(lang, tuple(np.nonzero(dense[r])[0].tolist()), int(y[r]))] += int(c) * weight

    def fit(self, examples: Iterable[Example], lexicon: Lexicon | None = None) -> "DCG":
        """Maximise the conditional log-likelihood (+ L2) of the annotated phrase groundings."""
        examples = list(examples)
        lexicon = lexicon or self.lexicon or load_lexicon()
        self.lexicon_ = lexicon
        t0 = time.perf_counter()
        vocab, rows = self._training_rows(examples, lexicon)
        self.fit_rows(vocab, rows)
        self.n_examples_ = len(examples)
        self.training_digest_ = digest_json([e.to_dict() for e in examples])
        self.fit_seconds_ = time.perf_counter() - t0
        if all(not rows[k] for k in KINDS):
            raise ExampleFormatError("no training rows: no example had an annotated phrase that aligned "
                                     f"with its parse (skipped: {self.fit_skipped_[:3]})")
        return self

    def fit_rows(self, vocab: dict[str, F.Vocabulary], rows: dict[str, Counter]) -> float:
        """Fit every factor by L-BFGS on weighted training rows (what `_training_rows` or
        `add_grounding_rows` collect); returns the summed objective (negative log-likelihood + L2)."""
        self.templates_ = {k: F.templates(k, self.space_config) for k in KINDS}
        self.vocab_, self.weights_, self.factors_ = vocab, {}, {}
        for kind in KINDS:
            n_t = len(self.templates_[kind])
            k = F.N_VALUES[kind]
            keys = list(rows[kind])
            n_lang = max(1, len(vocab[kind]))
            X = F.cross_rows([(l, t) for l, t, _ in keys], n_lang, n_t)
            y = np.array([v for _, _, v in keys], dtype=np.int64)
            w = np.array([rows[kind][key] for key in keys], dtype=float)
            model = LogLinearModel(l2=self.l2, max_iter=self.max_iter).fit(X, y, w, n_values=k)
            self.factors_[kind] = model
            self.weights_[kind] = model.coef_.reshape(n_lang, n_t, k)
        self.__dict__.pop("_tmaps", None)
        return float(sum(m.loss_ for m in self.factors_.values()))

    # -------------------------------------------------------------- save/load
    def _metadata(self, held_out_score: float | None) -> dict[str, Any]:
        return {
            "hyperparameters": {"beam_width": self.beam_width, "k_parses": self.k_parses, "l2": self.l2,
                                "max_iter": self.max_iter},
            "space": self.space_config.to_dict(),
            "lexicon": self.lexicon_.digest_source(),
            "vocabulary": {k: self.vocab_[k].to_list() for k in KINDS},
            "templates": {k: list(self.templates_[k]) for k in KINDS},
            "regulariser": {"type": "l2", "l2": self.l2},
            "training": {"n_examples": self.n_examples_, "sha256": self.training_digest_,
                         "skipped": len(getattr(self, "fit_skipped_", [])),
                         **getattr(self, "training_method_", {})},
            "held_out_score": held_out_score,
            "package_versions": package_versions(),
        }

    def _arrays(self) -> dict[str, np.ndarray]:
        return {f"W_{k}": self.weights_[k] for k in KINDS}

    def save(self, folder: str | Path, held_out_score: float | None = None) -> Path:
        """One folder: model.json (metadata, vocabulary, lexicon) + weights.npz."""
        self._check_fitted()
        return save_folder(folder, self.kind, self._metadata(held_out_score), self._arrays())

    @classmethod
    def load(cls, folder: str | Path, lexicon: Lexicon | None = None) -> "DCG":
        """A saved model. Its lexicon is the one it was trained with, with `lexicon` (default: the
        current `load_lexicon()`, user files and DRAKE_DCG_LEXICON included) merged over it, so a
        synonym or verb added later is understood through its class features without retraining."""
        doc, arrays = load_folder(folder, cls.kind, tuple(f"W_{k}" for k in KINDS))
        check_saved_model(doc, arrays, folder)  # every field inference relies on (inference/model_check.py)
        where = Path(folder) / "model.json"
        try:
            hp = doc["hyperparameters"]
            model = cls(beam_width=int(hp["beam_width"]), k_parses=int(hp["k_parses"]), l2=float(hp["l2"]),
                        max_iter=int(hp.get("max_iter", 500)), space=SpaceConfig.from_dict(doc["space"]))
            current = lexicon if lexicon is not None else load_lexicon()
            model.lexicon_ = from_mapping(_merge_lexicons(doc["lexicon"], current.raw), str(where))
            model.vocab_ = {k: F.Vocabulary(doc["vocabulary"][k]) for k in KINDS}
            model.templates_ = {k: tuple(doc["templates"][k]) for k in KINDS}
            model.n_examples_ = doc["training"]["n_examples"]
            model.training_digest_ = doc["training"]["sha256"]
            model.training_method_ = {k: v for k, v in doc["training"].items()
                                      if k not in ("n_examples", "sha256", "skipped")}
        except (KeyError, TypeError, ValueError, AttributeError) as e:
            raise ModelFormatError(f"{where}: damaged metadata ({type(e).__name__}: {e})") from None
        model.weights_ = {}
        for k in KINDS:
            W = arrays[f"W_{k}"]
            expected = (max(1, len(model.vocab_[k])), len(model.templates_[k]), F.N_VALUES[k])
            if W.shape != expected:
                raise ModelFormatError(f"{Path(folder) / 'weights.npz'}: W_{k} has shape {W.shape}, "
                                       f"the vocabulary says {expected}")
            if not np.isfinite(W).all():
                raise ModelFormatError(f"{Path(folder) / 'weights.npz'}: W_{k} holds non-finite weights")
            model.weights_[k] = W.astype(np.float64)
        model.held_out_score_ = doc.get("held_out_score")
        model._load_extra(doc, arrays, folder)
        return model

    def _load_extra(self, doc, arrays, folder) -> None:
        """Subclasses read their own arrays here."""


_LEARNED_OBJECT_RELATIONS = ("on", "proximity")  # SPEC 9.8's object-parent relations the DCG grounds


_NOT_PLACE_WORDS = ("off", "from", "with", "of")  # "take X off Y", "touch X with Y": where from, with what


def _placing(info, infos, objs: np.ndarray, place: np.ndarray | None, space: SymbolSpace) -> bool:
    """Whether a verb phrase places an object (features.PLACING_MEANINGS): a placing verb, no
    source or instrument phrase ("take X off Y" picks X up), and an object-parent variable of its
    space pairs an object its object phrase grounded with one its place phrase's noun phrase
    grounded."""
    parent = getattr(space, "var_parent", None)
    if parent is None or place is None or info.meaning not in F.PLACING_MEANINGS:
        return False
    if any(infos[k].kind == "PP" and infos[k].phrase.words[:1] and infos[k].phrase.words[0] in _NOT_PLACE_WORDS
           for k in info.eff_children):
        return False
    block = np.flatnonzero(parent >= 0)
    return bool((objs[:space.n_scene][parent[block]] & place[space.var_child[block]]).any())


def _placed_objects_of(infos, gold, space: SymbolSpace) -> dict[int, frozenset]:
    """SPEC 9.8's pronouns as the verb phrase's factor sees them in training: "put it on the shelf"
    after a pick-up, its "it" unannotated (corpus C leaves pronouns to their rule, see
    corpus.manipulation), is the object its annotated on() / proximity() places; "then put the can
    next to it", the landmark. Only the context of that verb phrase's factor: the pronoun's own factor
    gets no row from it."""
    parent = getattr(space, "var_parent", None)
    if parent is None:
        return {}
    out = {}
    for info in infos:
        if info.kind != "VP" or not gold[info.index]:
            continue
        placed = {int(parent[var]) for var, _ in gold[info.index] if parent[var] >= 0}
        landmarks = {int(space.var_child[var]) for var, _ in gold[info.index] if parent[var] >= 0}
        if len(placed) != 1:
            continue
        for k in info.eff_children:
            if infos[k].kind == "NP" and gold[k] is None and infos[k].pronoun is not None:
                out[k] = frozenset(placed)
            if infos[k].kind == "PP" and len(landmarks) == 1:  # "..., then put the can next to it"
                for j in infos[k].eff_children:
                    if infos[j].kind == "NP" and gold[j] is None and infos[j].pronoun is not None:
                        out[j] = frozenset(landmarks)
    return out


def _placed_for(ex: Example, infos, world: WorldModel) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """A training example's object-parent candidates: what its words allow (as in grounding), and the
    objects its annotations place, so an annotated placement is always a variable of its space."""
    placed, landmarks = placement_candidates(infos, world)
    gold = [c for a in ex.phrases if a.constraints for c in a.constraints
            if is_object_parent(c.parent) and c.relation in _LEARNED_OBJECT_RELATIONS and c.child != FLOOR
            and c.parent in world.names and c.child in world.names]
    if not gold:
        return placed, landmarks
    xs, ys = {c.parent for c in gold} | set(placed), {c.child for c in gold} | set(landmarks)
    return tuple(n for n in world.names if n in xs), tuple(n for n in world.names if n in ys)


def _issparse(C) -> bool:
    """scipy.sparse.issparse without importing scipy for grounding's dense matrices (a sparse one
    was built by scipy.sparse, so it is loaded then)."""
    sp = sys.modules.get("scipy.sparse")
    return sp is not None and sp.issparse(C)


def _fixed_referent(alt: _Alternatives, index: int) -> _Alternatives:
    """An NP's factor outputs with its grounding fixed to one object: that object true, every
    other false, scored by the factors' own log-probabilities (which stay as computed)."""
    value = frozenset({index})
    score = float(alt.logp[:, 0].sum() - alt.logp[index, 0] + alt.logp[index, 1])
    return _Alternatives(alt.logp, [(value, score)], alt.evals)


UNSURE_BELOW = 0.75


def _uncertain_variables(logp: np.ndarray, space: SymbolSpace, text: str) -> list[dict[str, Any]]:
    """Constraint variables of a VP whose most probable value is below UNSURE_BELOW, with the
    probability of each value: the alternatives a user is shown instead of a silent guess."""
    probs = np.exp(logp)
    out = []
    for var in np.nonzero(probs.max(axis=1) < UNSURE_BELOW)[0]:
        r, p, c, w = space.variables[int(var)]
        variable = {"relation": r, "parent": p, "child": c, "window": w}
        d = space.distance_of(int(var))
        if d is not None:  # SPEC 8.1: a stated distance's candidates are different variables; say which
            variable["distance"] = d
        out.append({"phrase": text, "variable": variable,
                    "values": {VALUES[v]: round(float(probs[var, v]), 4) for v in range(probs.shape[1])}})
    return out


def _hashable(v: Any) -> Any:
    return v


def _merge_lexicons(saved: dict, current: dict) -> dict:
    """The saved mapping with the current one merged over it (the lexicon module's merge rules)."""
    from drake_dcg.lexicon import _merge  # one merge rule for every lexicon layer

    if not isinstance(saved, dict):
        raise TypeError("the saved lexicon is not a mapping")
    return _merge(saved, current)
