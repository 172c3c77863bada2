"""Corpus B's schema-2 forms (SPEC 8.2, 8.3): stages and alternatives, generated with round 1's care.

Each item draws one of the forms below, realises every goal with round 1's
grammar and describer (so each referring expression is checked against the
world to pick exactly its object), joins the verb phrases with stage or
alternative words, and computes the expected answer from SPEC: a staged set
(explicit constraints numbered by stage, implicit collisions without) or the
list of alternative sets. The examples carry the phrase annotations of
their goals, so the grounding model learns from them as from round 1's.

Forms: "A, then B", "A and then B", "first A, then B", "A, after that B",
"A, then B, and finally C", "before you B, A" (done A first), "A or B",
"go to a X" / "go to any X" (every X of the scene), "go to any X except Y"
(every other X).
"""
from __future__ import annotations

import random
from typing import Any

from drake_dcg.corpus.grammar import Grammar, RealizeError
from drake_dcg.corpus.phrases import Node, Words, flatten, w
from drake_dcg.corpus.refer import Describer
from drake_dcg.corpus.templates import Goal, goal_constraints
from drake_dcg.symbols import Constraint, with_implicit_constraints
from drake_dcg.world import WorldModel

# single goals a stage may hold (kinds of corpus.templates, one object each)
STAGE_KINDS = ("go_near", "face", "touch", "gripper_near", "go_side", "go_away")
FORMS = {
    "then": 3.0, "and_then": 2.0, "first_then": 1.0, "after_that": 1.0, "three_stages": 1.0,
    "before_you": 0.7, "or_vp": 1.5, "indefinite": 1.5, "except": 1.0,
}


def _stage_goal(rng: random.Random, target: str) -> Goal:
    kind = rng.choice(STAGE_KINDS)
    return Goal(kind, (target,), rng.choice(("left", "right", "front", "back")) if kind == "go_side" else None)


def _full_set(stages: list[list[Constraint]], world: WorldModel) -> list[Constraint]:
    staged = len(stages) > 1
    explicit = [c.with_stage(k) if staged else c for k, cs in enumerate(stages, 1) for c in cs]
    return with_implicit_constraints(list(dict.fromkeys(explicit)), world.names)


def make_staged_item(world: WorldModel, rng: random.Random, words: Words, form: str,
                     variation: float = 0.3) -> dict[str, Any] | None:
    """One example of `form` in `world` (None if the scene cannot hold it): instruction, the
    expected `constraints` or `alternatives`, phrase annotations and the tree."""
    grammar = Grammar(words, Describer(world, words, rng, variation=variation), rng)
    names = list(world.names)
    try:
        if form in ("indefinite", "except"):
            return _indefinite(world, rng, words, grammar, form)
        n = 3 if form == "three_stages" else 2
        if len(names) < n:
            return None
        goals = [_stage_goal(rng, t) for t in rng.sample(names, n)]
        vps = [grammar.vp(g) for g in goals]
    except RealizeError:
        return None
    sets = [goal_constraints(g) for g in goals]
    if form == "or_vp":
        root = Node("S", [Node("VP", [vps[0], w("or", "CC"), vps[1]])])
        alternatives = [with_implicit_constraints(s, world.names) for s in sets]
        return _example(root, alternatives=alternatives)
    if form == "before_you":  # "before you B, A": A is done first
        root = Node("S", [w("before", "IN"), w("you", "PRP"), vps[1], vps[0]])
    elif form == "first_then":
        root = Node("S", [w("first", "RB"), vps[0], w("then", "RB"), vps[1]])
    elif form == "and_then":
        root = Node("S", [vps[0], w("and", "CC"), w("then", "RB"), vps[1]])
    elif form == "after_that":
        root = Node("S", [vps[0], w("after", "IN"), w("that", "DT"), vps[1]])
    elif form == "three_stages":
        root = Node("S", [vps[0], w("then", "RB"), vps[1], w("and", "CC"), w("finally", "RB"), vps[2]])
    else:
        root = Node("S", [vps[0], w("then", "RB"), vps[1]])
    return _example(root, constraints=_full_set(sets, world))


def _indefinite(world, rng, words, grammar, form) -> dict[str, Any] | None:
    """"go to a box" (every box), "go to any box except the red one" (every other box)."""
    by_type: dict[str, list[str]] = {}
    for o in world.objects:
        by_type.setdefault(o.type, []).append(o.name)
    need = 3 if form == "except" else 2
    types = sorted(t for t, ns in by_type.items() if len(ns) >= need)
    if not types:
        return None
    otype = rng.choice(types)
    members = by_type[otype]
    det = rng.choice(("a", "any")) if form == "indefinite" else "any"
    noun = grammar.d.noun(otype)
    np_ = Node("NP", [w(det, "DT"), w(noun, "NN")], "objects", list(members))
    left = list(members)
    if form == "except":
        excluded = rng.choice(members)
        ex_np = grammar.d.np(excluded, ref=None, avoid=frozenset())
        if ex_np is None or ex_np.value != [excluded]:
            return None
        left.remove(excluded)
        np_ = Node("NP", [np_, w(rng.choice(("except", "besides")), "IN"), ex_np])
    prep = rng.choice(("to", "near", "next to", "close to"))
    pp = Node("PP", [*words.prep_tokens(prep), np_])
    vp = Node("VP", [w(rng.choice(("go", "move", "drive")), "VB"), pp])
    root = Node("S", [vp])
    alternatives = [with_implicit_constraints([Constraint("proximity", "base", x, "terminal", "active")],
                                              world.names) for x in left]
    return _example(root, alternatives=alternatives)


def _example(root: Node, constraints=None, alternatives=None) -> dict[str, Any]:
    tokens, annotations, tree = flatten(root)
    ex: dict[str, Any] = {"instruction": " ".join(tokens), "phrases": annotations, "tree": tree}
    if alternatives is not None and len(alternatives) > 1:
        ex["alternatives"] = [[c.to_dict() for c in s] for s in alternatives]
        ex["constraints"] = ex["alternatives"][0]
    else:
        ex["constraints"] = [c.to_dict() for c in (constraints if constraints is not None else alternatives[0])]
    return ex


def staged_examples(scenes, seed: int, per_scene: int = 2) -> list[dict[str, Any]]:
    """Examples of the schema-2 forms over `scenes` (deterministic in `seed`)."""
    from drake_dcg.lexicon import load_lexicon

    words = Words.from_lexicon(load_lexicon())
    out = []
    names, weights = zip(*FORMS.items())
    for i, scene in enumerate(scenes):
        world = WorldModel.from_scene(scene)
        rng = random.Random(f"staged-{seed}-{i}")  # str seeds are hashed deterministically
        for j, form in enumerate(rng.choices(names, weights=weights, k=per_scene)):
            ex = make_staged_item(world, random.Random(f"staged-{seed}-{i}-{j}"), words, form)
            if ex is not None:
                out.append({"id": f"staged-{i:04d}-{j}", "scene": scene.to_dict(), **ex, "template": form})
    return out
