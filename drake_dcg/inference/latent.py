"""Learning the DCG from constraint sets alone (SPEC 8.5, the paper's "unaligned" training).

A plain case (SPEC section 7: scene, instruction, constraint set) says what the
whole instruction means, not what each phrase grounds to. The phrase
groundings are latent; they are learned by hard (Viterbi) EM over the DCG's
own factors:

- E-step: for each plain example, the most probable joint grounding of its
  parse under the current factors *among those that produce the example's
  set*, found by the same bottom-up beam search as inference but with each
  phrase's candidates restricted to what is consistent with the set;
- M-step: the factors are refitted by L-BFGS (`DCG.fit_rows`) on the
  completed data, annotated lines (aligned examples) included with their own
  annotations, which are never re-guessed.

Iterations stop when no example's chosen grounding changes (or at
`iterations`). Everything is deterministic: candidates are enumerated in a
fixed order and ties keep the first, so the same data and seed give the same
weights.

Consistency with a set T (explicit part E of the grounded set; the implicit
collision constraints of SPEC 5 are added by rule, so a constraint of T that
coincides with one of them may or may not come from a phrase):

- a verb phrase's value is the union of its sub-verb-phrases' values plus new
  constraints of T whose object is grounded by the phrase's own noun or
  prepositional phrases (the correspondence assumption of the DCG: a
  constraint's object is what some phrase of the verb names);
- the union over verb phrases holds every constraint of T that is not
  implicit; referring noun phrases name exactly one object (SPEC 5).

Why hard EM and this start: a set fixes the verb phrases almost completely,
and the lexicon fixes what its words name (noun types, colours, robot parts,
the relation a preposition names), so the first E-step uses a *prior DCG*
whose only non-zero weights say "a noun phrase names the objects its
lexicon classes agree with; a prepositional phrase names the region of the
relation its preposition names"; verb phrases start uniform, their candidates
(the set's constraints about objects the verb's phrases ground) ordered with the
most required constraints first and, among those, the fewest that the implicit
collision rule adds anyway, so ties go to the explanation that leaves least to
other phrases and pins no rule-made constraint on a phrase. The
prior knows no verb and no relation-to-constraint map:
those, and every weight of the final model, are learned from the sets. Hard
EM keeps the M-step identical to aligned training (counted rows), which makes
sets-alone training a small multiple of aligned training's cost.

A case whose set no grounding of any of its parses produces is *unexplained*:
`fit_unaligned` reports each one (id, line, reason) and the caller decides
(training.py refuses, or skips them with --skip-unexplained).
"""
from __future__ import annotations

import time
from collections import Counter
from dataclasses import dataclass, field
from typing import Any, Callable, Sequence

import numpy as np

from drake_dcg import features as F
from drake_dcg.inference.dcg import (DCG, KINDS, _SceneCache, alternatives, parse_instruction, prepare_parser,
                                     split_conjoined_places, tree_distances)
from drake_dcg.inference.errors import ExampleFormatError, GroundingError
from drake_dcg.inference.examples import Example, phrase_from_bracketed
from drake_dcg.inference.space import VALUES
from drake_dcg.language.errors import InstructionError
from drake_dcg.lexicon import Lexicon, load_lexicon
from drake_dcg.symbols import Constraint, implicit_collision_constraints, with_implicit_constraints
from drake_dcg.world import WorldModel

MAX_NEW_SUBSET = 6  # a verb phrase adding more than this many constraints gets only all-or-one candidates


@dataclass(frozen=True)
class Unexplained:
    """A plain case whose set no grounding of its parse(s) produces."""

    id: str
    where: str  # file:line or the example's id
    reason: str

    def message(self) -> str:
        return f"{self.where}: case '{self.id}': {self.reason}"


class UnexplainedError(ValueError):
    """Plain cases whose sets no grounding of their parses gives; the message names every one."""

    def __init__(self, cases: Sequence[Unexplained]):
        self.cases = list(cases)
        lines = "\n".join(f"  {u.message()}" for u in self.cases)
        super().__init__(f"{len(self.cases)} case(s) cannot be learned from: no grounding of their parse gives "
                         f"their set\n{lines}\n(--skip-unexplained trains on the rest)")


@dataclass
class _Parse:
    """One parse of a plain case, with the symbol space its stated distances give (SPEC 8.1) and
    the case's set T in that space's variables."""

    infos: list
    parse_lp: float
    vps: tuple[int, ...]
    scene: _SceneCache
    target: frozenset[tuple[int, int]]  # (constraint variable, value 1 active | 2 inverted): the whole set T
    required: frozenset[tuple[int, int]]  # (var, value) of T that no rule adds: some phrase must
    tier: int = 0  # which of the case's targets (`_targets`): a lower tier explained wins


@dataclass
class _Plain:
    """One sets-alone example, prepared once: its parses (each with its scene and target)."""

    example: Example
    where: str
    parses: list[_Parse]
    gold: list | None = None  # chosen groundings per phrase of parses[chosen]
    chosen: int = -1
    case: str = ""  # the case this example comes from, if it is one of its readings (latent_manipulation)

    @property
    def case_id(self) -> str:
        return self.case or self.example.id

    @property
    def scene(self) -> _SceneCache:
        """The scene of the chosen parse (the first before any E-step)."""
        return self.parses[max(self.chosen, 0)].scene


@dataclass
class _Aligned:
    infos: list
    gold: list
    scene: _SceneCache


@dataclass
class EMReport:
    """How a sets-alone fit went (saved in the model's metadata)."""

    n_aligned: int = 0
    n_unaligned: int = 0
    iterations: int = 0
    converged: bool = False
    objective: float = 0.0  # summed penalised negative log-likelihood of the last M-step
    e_step_score: float = 0.0  # summed log-probability of the chosen groundings, last E-step
    changed: list[int] = field(default_factory=list)  # examples whose grounding changed, per iteration
    unexplained: list[Unexplained] = field(default_factory=list)
    seconds: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        return {"method": "hard-em" if self.n_unaligned else "aligned", "aligned": self.n_aligned,
                "unaligned": self.n_unaligned, "em_iterations": self.iterations, "converged": self.converged,
                "objective": round(self.objective, 4), "e_step_log_probability": round(self.e_step_score, 4),
                "changed_per_iteration": self.changed, "unexplained": len(self.unexplained),
                "fit_s": round(self.seconds, 3)}


# ---------------------------------------------------------------------------
# Preparation: parses, targets, the explainability checks that need no model

def _targets(ex: Example, scene: _SceneCache) -> tuple[list[tuple[frozenset, frozenset]], str | None]:
    """The sets the E-step tries to explain, in order: for a case of alternatives (SPEC 8.3, "go to
    the box or face the chair") first all of them at once (the "or" verb phrase holds its disjuncts'
    constraints, as aligned training's annotations say), then its first set alone ("a box": the
    indefinite noun phrase names one object of a set); else the case's set."""
    sets = [ex.constraints]
    if len(ex.alternatives) > 1:
        sets = [None, ex.alternatives[0]]
    out = []
    for constraints in sets:
        if constraints is None:  # the union of every alternative's target and required part
            parts = [_target(a, scene) for a in ex.alternatives]
            if all(why is None for _, _, why in parts):
                out.append((frozenset().union(*(t for t, _, _ in parts)),
                            frozenset().union(*(r for _, r, _ in parts))))
            continue
        target, required, why = _target(constraints, scene)
        if why is not None:
            return out, why
        out.append((target, required))
    return out, None


def _target(constraints, scene: _SceneCache) -> tuple[frozenset, frozenset, str | None]:
    """T as variable values, the required part, or a reason why no grounding can give it."""
    space = scene.space
    names = space.object_names
    full = set(with_implicit_constraints(constraints, names))
    if full != set(constraints):
        missing = sorted(full - set(constraints))
        return frozenset(), frozenset(), (f"its set lacks the implicit collision constraint(s) every grounding adds "
                                 f"(SPEC 5), e.g. {_show(missing[0])}")
    touched = {c.child for c in constraints if c.relation == "contact" and c.expression == "active"}
    implicit = set(implicit_collision_constraints(names, touched))
    target = set()
    required = set()
    for c in constraints:
        # a stage is the structure layer's (drake_dcg.language.structure numbers the top verb phrases),
        # not a factor's: the verb phrases of a staged case learn their constraints as one tree, as
        # aligned training does; a stated distance (SPEC 8.1) is a variable of the space the parse's
        # numeric phrases give (`tree_distances`), learned like any other
        distance = getattr(c, "distance", None)
        try:
            var = space.variable_index(c.key, distance)
        except (KeyError, ValueError):
            if distance is not None:
                return frozenset(), frozenset(), (f"{_show(c)} carries a distance of {distance:g} m that no "
                                                  f"number of the instruction states (SPEC 8.1)")
            return frozenset(), frozenset(), f"{_show(c)} is outside the model's symbol space"
        # one variable may be both active and inverted ("near the desk and far from the desk"):
        # two verb phrases then give one value each, and the set is a conflict
        target.add((var, VALUES.index(c.expression)))
        if c not in implicit:
            required.add((var, VALUES.index(c.expression)))
    return frozenset(target), frozenset(required), None


def _show(c: Constraint) -> str:
    return f"{c.relation}({c.parent}, {c.child}, {c.window}, {c.expression})"


def prepare(model: DCG, examples: Sequence[tuple[Example, str]], lexicon: Lexicon,
            progress: Callable | None = None) -> tuple[list[_Plain], list[Unexplained]]:
    """Parse every plain example once and check what can be checked without a model."""
    classes = F.WordClasses(lexicon)
    prepare_parser(lexicon)
    plain, bad = [], []
    for ex, where in _bar(examples, progress, "parse"):
        one, reason = _prepare_one(model, ex, where, lexicon, classes)
        if one is None:
            # SPEC 9.8: a pick-and-place case (refused by the parser, or "leave the hammer on the box"
            # read as leaving it); its DCG part is the rule layer's "go to NP" readings
            from drake_dcg.inference.latent_manipulation import manipulation_readings

            readings = manipulation_readings(ex, lexicon, _relabel)
            if readings:
                parts = [_prepare_one(model, r, where, lexicon, classes) for r in readings]
                if all(q is not None for q, _ in parts):
                    for q, _ in parts:
                        q.case = ex.id
                    plain += [q for q, _ in parts]
                    continue
                reason = next(why for q, why in parts if q is None)
        if one is None:
            bad.append(Unexplained(ex.id, where, reason))
        else:
            plain.append(one)
    return plain, bad


def _relabel(constraints: list[Constraint]) -> list[Constraint]:
    """Constraints as training reads a case's set (SPEC 9.1's base sides as half-planes)."""
    from drake_dcg.inference.places import as_dcg_labels

    return [Constraint.from_dict(d) for d in as_dcg_labels([c.to_dict() for c in constraints])]


def _prepare_one(model: DCG, ex: Example, where: str, lexicon: Lexicon, classes) -> tuple[_Plain | None, str]:
    """One plain example's parses with their scenes and targets, or why none can explain it."""
    world = WorldModel.from_scene(ex.scene)
    try:
        trees = ([(phrase_from_bracketed(ex.tree), 0.0)] if ex.tree is not None
                 else parse_instruction(ex.instruction, model.k_parses, lexicon))
    except (InstructionError, GroundingError, ExampleFormatError) as e:
        return None, f"the instruction does not parse: {e}"
    parses, reason = [], None
    for tree, lp in trees[: max(1, model.k_parses)]:
        tree = split_conjoined_places(tree)
        scene = model._scene(world, None, tree_distances(tree, lexicon))
        targets, why = _targets(ex, scene)
        if why is not None:
            reason = reason or why
            continue
        infos = F.analyse(tree, classes)
        vps = tuple(i.index for i in infos if i.kind == "VP")
        parses += [_Parse(infos, float(lp), vps, scene, target, required, tier)
                   for tier, (target, required) in enumerate(targets)]
    if not parses:
        return None, reason or "the instruction has no parse"
    if not any(p.vps or not p.required for p in parses):
        return None, "no parse has a verb phrase to carry the set's constraints"
    return _Plain(ex, where, parses), ""


def _bar(items, progress, desc):
    return progress(items, desc) if progress is not None else items


# ---------------------------------------------------------------------------
# The constrained E-step

def _value_logp(logp: np.ndarray, base: float, kind: str, value) -> float:
    if kind == "VP":
        return base + float(sum(logp[var, v] - logp[var, 0] for var, v in value))
    return base + float(sum(logp[i, 1] - logp[i, 0] for i in value))


def _np_candidates(info, infos, g, logp, scene, width) -> list[frozenset]:
    """What a noun phrase may name, as inference reads it (SPEC 5, 8.4): a conjunction names the
    union of its conjuncts ("the box and the chair"); a plural or "them" every object that fits
    (the prior's best set, its antecedent's objects, or its type's objects; as many as a stated
    count says); any other referring noun phrase exactly one object."""
    space = scene.space
    kids = [k for k in info.eff_children if infos[k].kind == "NP"]
    if info.conjunction and kids:
        union = frozenset().union(*(g[k] or () for k in kids))
        return [union] if union or not info.maximal else []
    if info.part is not None and not kids:
        # the robot's own parts ("your gripper", "yourself", "the robot": part=base) name that part,
        # as the lexicon says; scored by the factor, a phrase of no scene object's words could name
        # any object and teach its place phrase a region of it ("touch the sink with yourself")
        parts = [frozenset([i]) for i, o in enumerate(space.objects) if o.kind == "robot_part" and o.name == info.part]
        if parts:
            return parts
    sets = [a for a, _ in alternatives(logp, width, True)]
    if kids:
        sets.append(frozenset().union(*(g[k] or () for k in kids)))
    several = info.plural or info.pronoun == "them"
    if several:
        sets += _typed_objects(info, scene.world)
    else:
        sets += [frozenset([i]) for i in range(len(space.objects))]
    if info.referring and several:
        sets = [s for s in sets if s and (info.count is None or len(s) == info.count)]
    elif info.referring:
        sets = [s for s in sets if len(s) == 1]
    elif info.maximal and info.conjunction:
        sets = [s for s in sets if s]
    return list(dict.fromkeys(sets))


def _typed_objects(info, world: WorldModel) -> list[frozenset]:
    """Candidate sets of a plural noun phrase beyond the factor's own: every object of its type
    (scene objects come first in the space, in world order)."""
    if info.noun_type in (None, "*"):
        return []
    typed = frozenset(i for i, o in enumerate(world.objects) if o.type == info.noun_type)
    return [typed] if typed else []


def _pp_candidates(info, infos, g, logp, space, width) -> list[frozenset]:
    """What a prepositional phrase may name: the factor's best regions or one relation's region of
    each object its noun phrase names. A place about scene objects names a region of them (only a
    robot-relative one, "behind you", or "with your gripper" names none): grounded to nothing, a
    stated distance's place ("at least 3 ft away from the table") would teach its verb phrase to
    read the distance without its object. A place about several objects ("away from the spheres",
    "far from the pipe and the box") names the same relation's region of every one of them, as
    inference's union over conjuncts does; a nearest / farthest place picks freely."""
    n = space.n_scene
    objs = sorted({o for k in info.eff_children if infos[k].kind == "NP" for o in (g[k] or ()) if o < n})
    if len(objs) > 1 and not (info.bearing or info.lm_superlative):
        return [frozenset(r * n + o for o in objs) for r in range(len(space.config.region_relations))]
    sets = [a for a, _ in alternatives(logp, width, True)]
    for r in range(len(space.config.region_relations)):
        sets += [frozenset([r * n + o]) for o in objs]
        if len(objs) > 1:
            sets.append(frozenset(r * n + o for o in objs))
    sets.append(frozenset())
    if objs and not info.bearing:
        sets = [x for x in sets if x]
    return list(dict.fromkeys(sets))


def _anchors(info, infos, g, space) -> set[int]:
    """Scene objects the verb phrase's own noun and prepositional phrases ground."""
    n = space.n_scene
    out: set[int] = set()
    for k in info.eff_children:
        kid = infos[k]
        if kid.kind == "NP":
            out |= {o for o in (g[k] or ()) if o < n}
        elif kid.kind == "PP":
            out |= {int(space.region_child[r]) for r in (g[k] or ())}
            for j in kid.eff_children:  # "with your gripper": the PP's own NP
                if infos[j].kind == "NP":
                    out |= {o for o in (g[j] or ()) if o < n}
    return out


def _vp_candidates(info, infos, g, parse: _Parse, space) -> list[tuple]:
    inherited: dict[int, int] = {}
    for k in info.eff_children:
        if infos[k].kind == "VP":
            inherited.update(dict(g[k] or ()))
    anchors = _anchors(info, infos, g, space)
    new = [(var, v) for var, v in sorted(parse.target)
           if var not in inherited and int(space.var_child[var]) in anchors]
    if len(new) <= MAX_NEW_SUBSET:
        subsets = [[new[j] for j in range(len(new)) if mask >> j & 1] for mask in range(1 << len(new))]
        # stable order for equal scores: most required constraints first, then fewest that the
        # implicit collision rule adds anyway (those are not pinned on a phrase unless they must be)
        subsets.sort(key=lambda sub: (-sum(x in parse.required for x in sub), len(sub)))
    else:
        subsets = [[x for x in new if x in parse.required], new] + [[x] for x in new] + [[]]
    base = sorted(inherited.items())
    # a verb phrase's factor gives each variable one value: no subset sets one variable twice
    return [tuple(sorted(base + sub)) for sub in subsets if len({var for var, _ in sub}) == len(sub)]


def _search(model: DCG, plain: _Plain, parse: _Parse, width: int):
    """(score, groundings) of the best grounding of `parse` consistent with the set, or None."""
    infos, scene = parse.infos, parse.scene
    space = scene.space
    last_vp = parse.vps[-1] if parse.vps else None
    cache: dict[tuple, list] = {}
    states: list[tuple[float, list]] = [(0.0, [None] * len(infos))]
    for info in infos:
        if info.kind is None:
            continue
        new: list[tuple[float, list]] = []
        for score, g in states:
            key = (info.index, tuple(g[k] for k in info.eff_children))
            cands = cache.get(key)
            if cands is None:
                logp, _ = model._factor_logp(info, infos, g, scene)
                base = float(logp[:, 0].sum())
                if info.kind == "VP":
                    # a verb phrase's rows are the variables about the objects its context names, so
                    # their number varies with the context: scored against each row's best value (a
                    # row the factor leaves at 0 costs nothing), a context naming more objects is not
                    # penalised for its size (under the prior's uniform verb factor it was, and the
                    # right reading of "clear of the pipe and that carton" fell off the beam)
                    base = float((logp[:, 0] - logp.max(axis=1)).sum())
                if info.kind == "NP":
                    values = _np_candidates(info, infos, g, logp, scene, width)
                elif info.kind == "PP":
                    values = _pp_candidates(info, infos, g, logp, space, width)
                else:
                    values = _vp_candidates(info, infos, g, parse, space)
                cands = cache[key] = [(v, _value_logp(logp, base, info.kind, v)) for v in values]
            if info.index == last_vp:
                done = set()
                for j in parse.vps[:-1]:
                    done |= set(g[j] or ())
                need = parse.required - done
            for value, lp in cands:
                if info.index == last_vp and not need <= set(value):
                    continue
                g2 = list(g)
                g2[info.index] = value
                new.append((score + lp, g2))
        if not new:
            return None
        new.sort(key=lambda s: -s[0])
        seen, states = set(), []
        for s in new:
            sig = tuple(s[1])
            if sig not in seen:
                seen.add(sig)
                states.append(s)
            if len(states) >= width:
                break
    if last_vp is None and parse.required:
        return None
    return states[0]


def e_step(model: DCG, plain: _Plain, width: int, widen: int = 3) -> tuple[int, list, float] | None:
    """The best consistent grounding over the example's parses (parse index, groundings, score).

    A beam that finds nothing is widened (x4, `widen` times) before the example counts as unexplained."""
    w = width
    for _ in range(widen + 1):
        for tier in sorted({p.tier for p in plain.parses}):
            best = None
            for i, parse in enumerate(plain.parses):
                if parse.tier != tier:
                    continue
                found = _search(model, plain, parse, w)
                if found is not None and (best is None or found[0] + parse.parse_lp > best[2] + 1e-9):
                    best = (i, found[1], found[0] + parse.parse_lp)
            if best is not None:
                return best
        w *= 4
    return None


def _shared_attribution(plain: _Plain) -> bool:
    """Whether a required constraint's object is named by two verb phrases, neither inside the
    other (its chosen grounding): the set alone does not say which of them means it."""
    parse = plain.parses[plain.chosen]
    infos, space = parse.infos, parse.scene.space

    def vp_ancestors(i: int) -> set[int]:
        out, j = set(), infos[i].parent
        while j is not None:
            if infos[j].kind == "VP":
                out.add(j)
            j = infos[j].parent
        return out

    holders: dict[int, list[int]] = {}
    for i in parse.vps:
        for o in _anchors(infos[i], infos, plain.gold, space):
            holders.setdefault(o, []).append(i)
    for var, _ in parse.required:
        vps = holders.get(int(space.var_child[var]), [])
        if any(b not in vp_ancestors(a) and a not in vp_ancestors(b) for a in vps for b in vps if a < b):
            return True
    return False


# ---------------------------------------------------------------------------
# The prior DCG of the first E-step

def _prior_weights(vocab: dict[str, F.Vocabulary], templates: dict[str, tuple[str, ...]],
                   config, strength: float = 1.0) -> dict[str, np.ndarray]:
    """Weights saying only what the lexicon and the correspondence assumption say (see module doc)."""
    W = {k: np.zeros((max(1, len(vocab[k])), len(templates[k]), F.N_VALUES[k])) for k in KINDS}
    bias = {k: vocab[k].index.get("bias") for k in KINDS}

    def put(kind, lang_row, template, value, w):
        t = templates[kind]
        if lang_row is None or template not in t:
            return
        W[kind][lang_row, t.index(template), value] += strength * w

    for name, w in (("const", -1.0), ("type_agree", 2.0), ("type_disagree", -3.0), ("color_agree", 2.0),
                    ("color_disagree", -3.0), ("part_agree", 3.0), ("part_disagree", -3.0), ("kind=part", -1.5),
                    ("in_child", 2.0), ("in_child&sat_region", 1.0), ("in_child&not_sat_region", -3.0),
                    ("narrowed&ext", 1.0), ("narrowed&not_ext", -3.0)):
        put("NP", bias["NP"], name, 1, w)
    put("PP", bias["PP"], "const", 1, -1.0)
    put("PP", bias["PP"], "in_np", 1, 0.5)
    for r in config.region_relations:
        put("PP", vocab["PP"].index.get(f"prep={r}"), f"r={r}&in_np", 1, 2.0)
        # a stated distance's place carries its relation with the distance's kind ("3 feet to the
        # left of": dq=none&prep=left), not as prep=left
        for f in vocab["PP"].to_list():
            if f.startswith("dq=") and f.endswith(f"&prep={r}"):
                put("PP", vocab["PP"].index.get(f), f"r={r}&in_np", 1, 2.0)
    # verb phrases: no prior at all; their candidates come from the set, largest first (_vp_candidates)
    return W


def _prior_model(model: DCG, plain: list[_Plain], aligned: list[_Aligned]) -> DCG:
    vocab = {k: F.Vocabulary() for k in KINDS}
    for infos in [p.infos for pl in plain for p in pl.parses] + [a.infos for a in aligned]:
        for info in infos:
            if info.kind is not None:
                for s in info.lang:
                    vocab[info.kind].add(s)
    for k in KINDS:
        vocab[k].add("bias")
    model.templates_ = {k: F.templates(k, model.space_config) for k in KINDS}
    model.vocab_ = vocab
    model.weights_ = _prior_weights(vocab, model.templates_, model.space_config)
    model.__dict__.pop("_tmaps", None)
    return model


# ---------------------------------------------------------------------------
# The EM loop

def _aligned_items(model: DCG, examples: Sequence[Example], lexicon: Lexicon,
                   progress: Callable | None = None) -> list[_Aligned]:
    """Annotated examples with their parse and gold groundings (as DCG.fit aligns them)."""
    classes = F.WordClasses(lexicon)
    out = []
    model.fit_skipped_ = []
    for ex in _bar(list(examples), progress, "align") if examples else ():
        try:
            tree = model._tree_for(ex, lexicon)
        except (ExampleFormatError, GroundingError, ValueError) as e:
            model.fit_skipped_.append((ex.id, str(e)))
            continue
        # the instruction's stated distances give the candidates its annotations name (SPEC 8.1), and
        # its words and annotations the objects placed (SPEC 9.8)
        infos = F.analyse(tree, classes)
        scene = model.training_scene(ex, tree, infos, lexicon)
        try:
            gold = model._gold(ex, infos, scene.space)
        except ExampleFormatError as e:
            model.fit_skipped_.append((ex.id, str(e)))
            continue
        out.append(_Aligned(infos, gold, scene))
    return out


def _m_step(model: DCG, aligned: list[_Aligned], plain: list[_Plain]) -> float:
    vocab = {k: F.Vocabulary() for k in KINDS}
    rows: dict[str, Counter] = {k: Counter() for k in KINDS}
    for a in aligned:
        model.add_grounding_rows(vocab, rows, a.infos, a.gold, a.scene)
    for p in plain:
        if p.gold is not None:
            model.add_grounding_rows(vocab, rows, p.parses[p.chosen].infos, p.gold, p.scene)
    if all(not rows[k] for k in KINDS):
        raise ExampleFormatError("no training rows: no example could be grounded")
    return model.fit_rows(vocab, rows)


def fit_unaligned(model: DCG, aligned: Sequence[Example], plain: Sequence[tuple[Example, str]],
                  lexicon: Lexicon | None = None, *, iterations: int = 8, beam: int = 12,
                  progress: Callable | None = None, log: Callable[[str], None] | None = None,
                  strict: bool = False, unexplained: Sequence[Unexplained] = ()) -> EMReport:
    """Fit `model` on annotated `aligned` examples and plain (sets-alone) examples by hard EM.

    `plain` pairs each example with where it came from (file:line), named in unexplained reports.
    Unexplained examples are left out of training and listed in the report (`strict`: raise
    UnexplainedError naming all of them, after the first E-step at the latest; `unexplained`: cases the
    caller already refused, reported with them); `progress(iterable,
    desc)` wraps loops (a progress bar), `log` receives one line per EM iteration.
    """
    t0 = time.perf_counter()
    lexicon = lexicon or model.lexicon or load_lexicon()
    model.lexicon_ = lexicon
    report = EMReport(n_aligned=len(aligned))
    items = _aligned_items(model, list(aligned), lexicon, progress)
    prepared, bad = prepare(model, plain, lexicon, progress)
    report.unexplained = list(unexplained) + bad
    if strict and report.unexplained and not prepared:
        raise UnexplainedError(report.unexplained)
    if prepared:
        _prior_model(model, prepared, items)
    else:
        report.objective = _m_step(model, items, [])
    for it in range(1, iterations + 1 if prepared else 1):
        changed, score, still = 0, 0.0, []
        for p in _bar(prepared, progress, f"EM {it}/{iterations}"):
            found = e_step(model, p, beam)
            if found is None:
                if p.case_id not in {u.id for u in report.unexplained}:
                    report.unexplained.append(Unexplained(
                        p.case_id, p.where, "no grounding of its parse gives this set (each constraint's object "
                        "must be named by a phrase of its verb, each referring noun phrase names one object)"))
                continue
            chosen, gold, s = found
            if (chosen, gold) != (p.chosen, p.gold):
                changed += 1
            p.chosen, p.gold = chosen, gold
            score += s
            still.append(p)
        left_out = {u.id for u in report.unexplained}
        prepared = [q for q in still if q.case_id not in left_out]  # a case is learned whole or not at all
        if strict and report.unexplained:
            raise UnexplainedError(report.unexplained)
        # The first M-step learns from the cases whose set says which verb phrase holds each
        # constraint; where two verb phrases name the same object ("go to the box and face it")
        # the uniform first E-step cannot tell which verb means which constraint, and the
        # factors trained on the clear cases decide it from the second E-step on.
        clear = [q for q in prepared if not _shared_attribution(q)] if it == 1 else prepared
        report.objective = _m_step(model, items, clear if clear else prepared)
        report.iterations, report.e_step_score = it, score
        report.changed.append(changed)
        if log is not None:
            log(f"EM iteration {it}: {changed} of {len(prepared)} groundings changed, "
                f"objective {report.objective:.2f}")
        if changed == 0 and it > 1:
            report.converged = True
            break
    # cases learned from (a pick-and-place case counts once, however many readings it gave), none
    # of whose readings is unexplained
    left_out = {u.id for u in report.unexplained}
    report.n_unaligned = len({p.case_id for p in prepared} - left_out)
    report.seconds = time.perf_counter() - t0
    model.latent_groundings_ = {p.example.id: (p.parses[p.chosen].infos, p.gold, p.scene.space) for p in prepared}
    return report


def describe_groundings(infos, gold, space) -> list[dict[str, Any]]:
    """The learned grounding of each phrase of one example, readable (tutorial 8, docs)."""
    out = []
    for info in infos:
        if info.kind is None or gold[info.index] is None:
            continue
        v = gold[info.index]
        if info.kind == "NP":
            shown = [space.objects[i].name for i in sorted(v)]
        elif info.kind == "PP":
            shown = [f"{space.regions[i].relation}({space.regions[i].child})" for i in sorted(v)]
        else:
            shown = [_show(space.constraint(var, val)) for var, val in v]
        out.append({"label": info.label, "text": info.text, "grounding": shown})
    return out
