"""Ground an instruction with stages and alternatives (SPEC 8.2, 8.3) using a single-goal model.

`ground_instruction(model, instruction, world)` is what the command line and
`evaluate` call. A round-1 instruction (one goal, no "or", no "a X" with a
choice) goes straight to `model.ground`, so its answer is exactly round 1's.
Otherwise `drake_dcg.language.structure` gives the parse's choices x stages of
ordinary single-goal trees, and this module

- expands each referring noun phrase that is indefinite ("a box", "any box")
  or carries an exception ("any box except the red one") into the objects it
  fits, asking the model itself which objects those are (the phrase grounded
  as "the box": one object, or the candidates of its ambiguity), minus the
  objects the exception fits;
- grounds every stage tree once per combination of those objects with the
  noun phrases fixed to them (`DCG.ground(referents=...)`), so the cost is
  one DCG inference per stage and alternative, linear in the candidates;
- numbers the explicit constraints of a staged set by stage, adds the
  implicit collision constraints (no stage), merges identical sets, orders
  them most probable first and enforces SPEC's cap of 16.

Each of the parser's parses is tried, the most probable valid one wins
(as `DCG.ground` does for single goals).
"""
from __future__ import annotations

import itertools
import math
import time
from dataclasses import replace
from typing import Any

from drake_dcg import features as F
from drake_dcg.inference.dcg import parse_instruction, prepare_parser
from drake_dcg.inference.errors import NAME_AN_OBJECT, AmbiguousReferenceError, GroundingError, NoReferentError
from drake_dcg.inference.one_goal import NeedsStructureError, beyond_one_goal  # noqa: F401 (NeedsStructureError: re-exported)
from drake_dcg.inference.result import Grounding
from drake_dcg.language.phrase import Phrase, Token
from drake_dcg.language.structure import (MAX_ALTERNATIVES, MAX_RAW_CHOICES, Structure, TooManyAlternativesError,
                                          analyse_structure, definite, indefinite, key)
from drake_dcg.lexicon import Lexicon, load_lexicon
from drake_dcg.symbols import MAX_STAGES, Constraint, canonical, find_conflicts, with_implicit_constraints
from drake_dcg.world import WorldModel


def _lexicon_of(model) -> Lexicon:
    get = getattr(model, "_lexicon", None)
    return get() if callable(get) else load_lexicon()


def ground_instruction(model, instruction: str, world: WorldModel, answer: str | None = None) -> Grounding:
    """The grounding of `instruction` in `world`: its stages and alternatives (SPEC 8.2, 8.3).

    Where several readings fit (a phrase fitting several objects, both frames of a side), the
    Grounding's `question` is set instead (SPEC 9.7, drake_dcg.inference.questions); `answer`
    picks one of its options. `grounding.answered()` raises for callers that cannot ask.
    """
    from drake_dcg.inference.questions import ask

    return ask(lambda: ground_raising(model, instruction, world), instruction, world, _lexicon_of(model), answer)


def ground_raising(model, instruction: str, world: WorldModel) -> Grounding:
    """`ground_instruction` that raises where several readings fit (the errors name them).

    Raises the parser's InstructionErrors, GroundingErrors of the model, TooManyStagesError
    (> 6 stages) and TooManyAlternativesError (> 16 alternatives), all ValueErrors (exit 2).
    SPEC 9.1-9.3 (sides' frames, the start, between, past, via) are read by inference.places
    around this module's grounding.
    """
    from drake_dcg.inference.manipulation_forms import check_used, manipulation_reading
    from drake_dcg.inference.manipulation_language import block_words, ground_manipulation
    from drake_dcg.inference.places import ground_places

    lex = _lexicon_of(model)

    def placed(m, t, w):
        return ground_places(m, t, w, _ground_dcg, lex)

    # SPEC 9.8 (None: no manipulation clause), terse wording ("get red cup") spelled out
    g = manipulation_reading(model, instruction, world, placed, lex)
    if g is not None:
        check_used(g, world)  # SPEC 9.6 for manipulation answers (inference.manipulation_forms)
        return g
    text = block_words(instruction, world)  # SPEC 9.8: "block" / "cube" name blocks where there are some
    g = placed(model, text, world)
    if any(c.relation == "holding" for c in g.constraint_set) and len({c.stage for c in g.constraint_set}) > 1:
        # the DCG grounded a pick-up (a taught verb) in a staged instruction: SPEC 9.8's held object
        # stays held in the later stages, which the stage reader keeps
        g2 = ground_manipulation(model, instruction, world, placed, lex, learned=True)
        if g2 is not None:
            return g2
    return replace(g, instruction=instruction) if text != instruction else g


def _ground_dcg(model, instruction: str, world: WorldModel) -> Grounding:
    """`ground_instruction` without SPEC 9.1-9.3's readings (what the DCG and its structure give)."""
    lex = _lexicon_of(model)
    prepare_parser(lex)
    t0 = time.perf_counter()
    parses = parse_instruction(instruction, getattr(model, "k_parses", 5), lex)
    parse_ms = (time.perf_counter() - t0) * 1e3
    first_tree = parses[0][0]
    try:
        first = analyse_structure(first_tree, lex, MAX_STAGES)
    except ValueError:  # the best parse is refused ("the box 1 m from it": the pronoun inside the
        first = None    # phrase it would name); SPEC 8.4 attachment: another reading may hold
    classes = F.WordClasses(lex)
    if first is not None and _structure_in(first_tree, first, lex, classes) is None:
        plain = [(t, lp) for t, lp in parses if _plain(t, lex)]  # a lower parse with "or" is not a conjunction
        return replace(model.ground(instruction, world, parses=plain), parse_ms=parse_ms)
    return _ground_structured(model, instruction, world, parses, parse_ms, lex, classes, first)


def _structure_in(tree: Phrase, st: Structure, lex: Lexicon, classes) -> str | None:
    """What of `tree` the single-goal path of `ground_instruction` does not take: stages, "or",
    an exception, a choice of objects ("a box"), words the structure layer rewrote; None if nothing."""
    what = beyond_one_goal(st)
    if what is not None:
        return what
    choices = _expanded_nps(tree, st, lex, classes)
    if choices:
        return f"a choice of objects ('{choices[0].text()}')"
    return None if st.plain else "words the structure layer rewrites"


def _plain(tree: Phrase, lex: Lexicon) -> bool:
    try:
        return analyse_structure(tree, lex, MAX_STAGES).plain
    except ValueError:  # a reading the structure layer refuses is no round-1 reading either
        return False


def _expanded_nps(tree: Phrase, st: Structure, lex: Lexicon, classes) -> list[Phrase]:
    """The referring noun phrases of a stage tree that stand for a choice of objects."""
    out = []
    for info in F.analyse(tree, classes):
        if info.kind == "NP" and info.referring and (key(info.phrase) in st.exceptions
                                                      or indefinite(info.phrase, lex)):
            out.append(info.phrase)
    return out


class _Grounder:
    """One instruction's groundings, memoised: the same stage tree with the same fixed objects,
    or the same noun phrase's referents, is asked once whatever parse or alternative needs it."""

    def __init__(self, model, world: WorldModel, lex: Lexicon, classes):
        self.model, self.world, self.lex, self.classes = model, world, lex, classes
        self.stages: dict[tuple, Grounding] = {}
        self.fits: dict[str, tuple[str, ...]] = {}

    def stage(self, tree: Phrase, referents: dict) -> Grounding:
        k = (tree.bracketed(), tuple(sorted(referents.items())))
        if k not in self.stages:
            text = " ".join(t.word for t in tree.leaves())
            self.stages[k] = self.model.ground(text, self.world, parses=[tree], referents=referents or None)
        return self.stages[k]

    def objects_fitting(self, np_: Phrase) -> tuple[str, ...]:
        """The objects a noun phrase fits, by the model: "the X" grounded alone."""
        np_ = definite(np_, self.lex)
        text = np_.text()
        if text in self.fits:
            return self.fits[text]
        at = np_.span[0]
        tree = Phrase("S", (), (Phrase("VP", (Token("go", "VB", at),), (Phrase("PP", (Token("to", "TO", at),),
                                                                                (np_,)),)),))
        try:
            g = self.model.ground(f"go to {text}", self.world, parses=[tree])
            names = next((tuple(s.name for s, _ in pg.symbols) for pg in g.phrases
                          if pg.label == "NP" and pg.span == np_.span), ())
        except AmbiguousReferenceError as e:
            if e.phrase != text:
                raise
            names = e.candidates
        except NoReferentError as e:
            if e.phrase != text:
                raise
            names = ()
        self.fits[text] = names
        return names

    def candidates(self, np_: Phrase, excluded: tuple[Phrase, ...]) -> tuple[str, ...]:
        """The objects an indefinite or excepted NP stands for. An exception removes every object
        it fits ("except the red one" with two red boxes removes both). An indefinite stands for
        every object of its type (SPEC 8.3), so it is asked as its plural: "any table" is "the
        tables", also where a name settles "the table" (SPEC 8.4: black_counter is a table too)."""
        names = self.objects_fitting(_plural(np_, self.lex) if indefinite(np_, self.lex) else np_)
        removed: set[str] = set()
        for e in _conjuncts(excluded):
            fits = self.objects_fitting(e)
            if not fits:  # an exception that fits nothing was misread or is false: never dropped
                raise NoReferentError(f"the exception '{e.text()}' of \"{np_.text()}\" fits no object of the scene",
                                      e.text())
            removed.update(fits)
        left = tuple(n for n in names if n not in removed)
        text = np_.text()
        if not left:
            if excluded and names:
                noun = _noun(np_, self.lex)
                raise NoReferentError(
                    f'nothing is left of "{noun}": every object "{text}" fits is excepted by '
                    f'"{", ".join(e.text() for e in excluded)}" ({", ".join(names)})', noun,
                    say=f'drop the exception, or {NAME_AN_OBJECT.replace("an object", "another object")}')
            raise NoReferentError(f"'{text}' fits no object of the scene", text)
        if len(left) > 1 and not indefinite(np_, self.lex):
            raise AmbiguousReferenceError(f"'{text}' fits several objects: {', '.join(left)}; say which one",
                                          text, left)
        return left


def _plural(np_: Phrase, lex: Lexicon) -> Phrase:
    """The NP with its singular type nouns in the plural ("any red table" -> "any red tables")."""
    plural_of = {sg: pl for pl, sg in lex.plurals().items()}

    def swap(t: Token) -> Token:
        pl = plural_of.get(t.word) if t.tag == "NN" else None
        return Token(pl, "NNS", t.index) if pl else t

    def walk(p: Phrase) -> Phrase:  # the head's own tokens only: "a box near the table" keeps "table"
        heads = [c for c in p.children if c.label == "NP"]
        if p.tokens and any(t.tag == "NN" for t in p.tokens):
            return Phrase(p.label, tuple(swap(t) for t in p.tokens), p.children, p.order)
        if heads:
            first = heads[0]
            return Phrase(p.label, p.tokens, tuple(walk(c) if c is first else c for c in p.children), p.order)
        return p
    return walk(np_)


def _conjuncts(nps: tuple[Phrase, ...]) -> list[Phrase]:
    """"the red one and the blue one" as its two noun phrases."""
    out: list[Phrase] = []
    for p in nps:
        kids = [c for c in p.children if c.label == "NP"]
        out.extend(_conjuncts(tuple(kids)) if kids and any(t.tag == "CC" for t in p.tokens) else [p])
    return out


def _noun(np_: Phrase, lex: Lexicon) -> str:
    return next((t.word for t in np_.leaves() if t.tag.startswith("NN") and lex.type_of_noun(t.word)), np_.text())


def _ground_structured(model, instruction, world, parses, parse_ms, lex, classes, first) -> Grounding:
    t0 = time.perf_counter()
    grounder = _Grounder(model, world, lex, classes)
    best = None
    first_error: ValueError | None = None
    for n, (tree, parse_lp) in enumerate(parses):
        try:
            st = first if n == 0 and first is not None else analyse_structure(tree, lex, MAX_STAGES)
            alts = _alternative_sets(st, grounder)
        except (GroundingError, TooManyAlternativesError) as e:
            first_error = first_error or e
            continue
        except ValueError as e:  # a later parse the structure layer refuses: the first one's reason stands
            first_error = first_error or e
            continue
        score = alts[0][0] + parse_lp
        if best is None or score > best[0] + 1e-9:
            best = (score, st, alts)
    if best is None:
        raise first_error if first_error is not None else GroundingError(f"no parse of '{instruction}' to ground")
    score, st, alts = best
    sets = [a[1] for a in alts]
    top_score, top, top_stages, _ = alts[0]
    phrases = tuple(p for g in top_stages for p in g.phrases)
    uncertain: list[dict[str, Any]] = []
    for k, g in enumerate(top_stages, 1):
        for u in g.extra.get("uncertain", []):
            uncertain.append({**u, "stage": k} if len(top_stages) > 1 else u)
    full = [c for c, _ in top]
    return Grounding(
        instruction, tuple(top), phrases, st.tree, parse_ms, (time.perf_counter() - t0) * 1e3,
        tuple(tuple(group) for group in find_conflicts(full)), float(top_score), getattr(model, "kind", "dcg"),
        len(parses), tuple(tuple(s) for s in sets) if len(sets) > 1 else (),
        extra={"uncertain": uncertain, "stages": len(top_stages), "structure": st.describe(),
               "structure_choice": [a[3] for a in alts],  # each set's choice in `structure` (from 1)
               "alternative_conflicts": [[[c.to_dict() for c in group] for group in find_conflicts(c for c, _ in s)]
                                         for s in sets] if len(sets) > 1 else []})


def _alternative_sets(st: Structure, grounder: _Grounder) -> list[tuple[float, list[tuple[Constraint, float]], list, int]]:
    """(score, constraints with probabilities, stage groundings, the structure's choice it reads,
    from 1) of each distinct alternative, most probable first."""
    plans = []  # (choice, slots, stages of each slot): a slot is (NP key, candidates)
    total = 0
    for choice in st.choices:
        # one slot per noun phrase as said: a later stage's pronoun carries its antecedent's
        # phrase (same key), so both stages take the object chosen for it ("a box, then face it")
        slots: dict[tuple, tuple[str, ...]] = {}
        where: dict[tuple, list[int]] = {}
        for k, tree in enumerate(choice):
            for np_ in _expanded_nps(tree, st, grounder.lex, grounder.classes):
                np_key = key(np_)
                if np_key not in slots:
                    slots[np_key] = grounder.candidates(np_, st.exceptions.get(np_key, ()))
                where.setdefault(np_key, []).append(k)
        plans.append((choice, slots, where))
        total += math.prod(len(c) for c in slots.values())
    if total > MAX_RAW_CHOICES:
        raise TooManyAlternativesError(total)
    out = []
    seen: set[frozenset] = set()
    for number, (choice, slots, where) in enumerate(plans, 1):
        for combo in itertools.product(*slots.values()):
            referents: list[dict] = [{} for _ in choice]
            for np_key, name in zip(slots, combo):
                for k in where[np_key]:
                    referents[k][np_key] = name
            stage_groundings = [grounder.stage(tree, referents[k]) for k, tree in enumerate(choice)]
            constraints = _staged_set(stage_groundings, grounder.world)
            c_set = canonical(c for c, _ in constraints)
            if c_set in seen:
                continue
            seen.add(c_set)
            out.append((sum(g.log_probability for g in stage_groundings), constraints, stage_groundings, number))
    out.sort(key=lambda a: -a[0])
    if len(out) > MAX_ALTERNATIVES:
        raise TooManyAlternativesError(len(out))
    return out


def _staged_set(stage_groundings: list[Grounding], world: WorldModel) -> list[tuple[Constraint, float]]:
    """One alternative's set: each stage's explicit constraints, numbered by stage when there are
    two or more (SPEC 8.2), then the implicit collision constraints (no stage)."""
    staged = len(stage_groundings) > 1
    probs: dict[Constraint, float] = {}
    for k, g in enumerate(stage_groundings, 1):
        for c, p in g.constraints:
            if c.is_implicit_collision:
                continue
            c = c.with_stage(k) if staged else c
            probs[c] = max(p, probs.get(c, 0.0))
    full = with_implicit_constraints(list(probs), world.names)
    return [(c, probs.get(c, 1.0)) for c in full]
