"""The language front end of SPEC 9.4-9.6 around `ground_instruction`: what people type, understood.

ARCHITECTURE.md's pipeline: normalise -> parse -> structure -> ground -> check. This module
runs it and says what each step changed:

- normalise (drake_dcg.language.normalize.read_request): contractions, typing abbreviations,
  framing, learners' forms, stage markers; goal-free words (hedges, reasons, manner) are
  skipped and listed in `ignored`; "slowly" sets `speed`;
- a bare object phrase is "go to" it (SPEC 9.4 verbless requests), tried only when the words
  as typed are no instruction (a reading that uses every word costs less than one that adds);
- spelling (SPEC 9.5, drake_dcg.language.spelling): every word the lexicon lacks is read as a
  lexicon or scene word where it may be one; every combination of readings is grounded and
  exactly one distinct answer must remain; each correction is reported;
- "did you mean" suggestions of a refusal are grounded before they are offered, and a word of
  English is never offered another word;
- the check of SPEC 9.6 (drake_dcg.inference.nothing_dropped) runs on every answer.

`understand(model, instruction, world)` returns the Grounding with `extra["corrections"]`,
`extra["ignored"]` and `extra["speed"]`; `notes(grounding)` gives the lines the command line
prints on stderr.
"""
from __future__ import annotations

import itertools
import re
from dataclasses import replace

from drake_dcg.inference.alternatives import _lexicon_of, ground_raising as ground_instruction
from drake_dcg.inference.result import Grounding
from drake_dcg.language.errors import (DroppedPhraseError, InstructionError, OutOfScopeError, ReasonNamesObjectError,
                                       SpellingChoiceError, UnknownWordError, UnparseableError)
from drake_dcg.language.normalize import Reading, read_request
from drake_dcg.language.probe_forms import reword
from drake_dcg.lexicon import Lexicon
from drake_dcg.world import WorldModel

# At most this many combinations of spelling readings are grounded (each is one grounding).
MAX_READINGS = 24
# The key under which a corrected reading's second normalisation travels to understand_raising.
REREAD = "_reread"
# What a verbless request means (SPEC 9.4: a bare object phrase is "go to" it).
VERBLESS = ("go", "to")
# The key under which a reading the front end chose itself travels to understand_raising's corrections.
READ_AS = "_read_as"


def vocabulary(lex: Lexicon, world: WorldModel) -> frozenset[str]:
    """The words a typo may stand for: the lexicon's and the scene's names' (SPEC 9.5)."""
    names = {w for n in world.names for w in re.split(r"[_\W\d]+", n.lower()) if len(w) > 1}
    return lex.all_words() | frozenset(names)


def understand(model, instruction: str, world: WorldModel, answer: str | None = None) -> Grounding:
    """`instruction` normalised, corrected where SPEC 9.5 allows, grounded and checked (SPEC 9.6).

    Where several readings fit, the Grounding's `question` is set (SPEC 9.7; `answer` picks an
    option; `grounding.answered()` raises for callers that cannot ask). A refusal never blames
    a word the scene's names or surfaces read (inference.blame)."""
    lex = _lexicon_of(model)
    try:
        return _understood(model, instruction, world, lex, answer)
    except UnknownWordError as e:
        error, verbless = _blamed(model, e, instruction, world, lex), False
    except OutOfScopeError as e:  # the motion grammar's "picking up is not supported" (untrue: SPEC 9.8)
        raise _moving_blamed(model, e, instruction, world, lex) from None
    except UnparseableError as e:
        error, verbless = e, True
    except ReasonNamesObjectError as e:  # "Now honey I want you to ...": the call, not the clause (inference.blame)
        raise _vocative_blamed(model, e, instruction, world, lex) from None
    confirmed = _confirmed(model, error, instruction, world, lex, answer)  # SPEC 9.5/9.7 (inference.confirm)
    if confirmed is None:  # the refusal stands; a sentence with no verb is said as typed, "put" offered
        raise (_verbless_blamed(model, error, instruction, world, lex) if verbless else error) from None
    return confirmed


def _vocative_blamed(model, error: InstructionError, instruction: str, world: WorldModel, lex: Lexicon) -> Exception:
    from drake_dcg.inference.blame import vocative_blamed

    def refusal(text: str):
        try:
            understand(model, text, world)
        except ValueError as e:
            return e
        return None
    return vocative_blamed(error, instruction, lex, refusal)


def _suggestion_test(model, world: WorldModel, lex: Lexicon):
    """text -> whether it grounds (a refusal's suggestion is tried before it is offered, SPEC 9.5)."""
    def grounds(text: str) -> bool:
        try:
            _understood(model, text, world, lex)
        except ValueError:
            return False
        return True
    return grounds


def _verbless_blamed(model, error: UnparseableError, instruction: str, world: WorldModel, lex: Lexicon) -> Exception:
    from drake_dcg.inference.blame import verbless_blamed, with_readings

    blamed = verbless_blamed(error, instruction, world, lex, _suggestion_test(model, world, lex))
    return with_readings(error, instruction) if blamed is error else blamed


def _moving_blamed(model, error: OutOfScopeError, instruction: str, world: WorldModel, lex: Lexicon) -> Exception:
    """The refusal naming why a request to move an object is not read (inference.blame)."""
    from drake_dcg.inference.blame import out_of_scope_blamed

    def reading(text: str):
        try:
            return _understood(model, text, world, lex)
        except ValueError:
            return None

    def objects(text: str):
        g = reading(text)
        if g is None or getattr(g, "question", None):
            return None
        return {c.child for c in g.constraint_set if str(c.expression) == "active" and c.child in world.names} or None
    return out_of_scope_blamed(error, instruction, world, lex, lambda text: reading(text) is not None, objects)


def _confirmed(model, error: Exception, instruction: str, world: WorldModel, lex: Lexicon, answer: str | None):
    """A refusal only for unknown words or word order asked as a question offering the readings
    that leave out the fewest goal-free words (drake_dcg.inference.confirm); with `answer`, the
    reading it picks; None when no such reading grounds (the refusal stands)."""
    from drake_dcg.inference.confirm import confirming_question

    question = confirming_question(error, instruction, world, lex,
                                   lambda text: _understood(model, text, world, lex))
    if question is None:
        return None
    if answer is None:
        return Grounding(instruction, (), (), None, None, 0.0, question=question,
                         extra={"question": question.to_json()})
    chosen = question.pick(answer)  # AnswerError (exit 2) when it picks none
    g = chosen.grounding
    return replace(g, extra={**(g.extra or {}), "answered": {"question": question.text, "answer": chosen.answer,
                                                             "given": answer}})


def _understood(model, instruction: str, world: WorldModel, lex: Lexicon, answer: str | None = None) -> Grounding:
    """`understand` with the unknown-word refusal as the parser gives it."""
    from drake_dcg.inference.questions import ask

    try:
        return ask(lambda: understand_raising(model, instruction, world), instruction, world, lex, answer,
                   unknown=lambda e: _option_words(model, e, instruction, world, lex))  # each option too
    except UnknownWordError as e:
        named = None if answer is not None else _by_name_words(model, e, instruction, world, lex)
        if named is None:
            raise
        return named


def _option_words(model, error: UnknownWordError, instruction: str, world: WorldModel, lex: Lexicon) -> Grounding:
    """A question's option refused for words the lexicon lacks: their name-word reading (SPEC
    9.5), else the refusal naming the real problem (inference.blame), which is the reason the
    option is left out."""
    try:
        named = _by_name_words(model, error, instruction, world, lex, explain="this reading")
    except UnknownWordError:  # another word than the name words ("floor"): said of the whole sentence
        named = None
    if named is None:
        raise _blamed(model, error, instruction, world, lex)
    return named


def _blamed(model, error: UnknownWordError, instruction: str, world: WorldModel, lex: Lexicon) -> Exception:
    """The refusal naming the real problem, never a scene's name word or the floor (inference.blame):
    where the name words alone are unknown and the sentence without them is read, that they name
    no object the reading uses ("the wood chair")."""
    from drake_dcg.inference.blame import NotNamedError, blamed

    from drake_dcg.inference.errors import GroundingError

    names = _name_words(world)
    if all(w in names for w, _, _ in error.unknown):
        try:
            _by_name_words(model, error, instruction, world, lex, explain="the instruction read without it")
        except NotNamedError as e:
            return e
        except InstructionError:
            pass  # the words' order: said below, where the sentence stops being an instruction
        except GroundingError as e:  # "the wood box" with no box: 'the box' fits no object
            said = "; ".join(f"'{w}' names {', '.join(sorted(names[w]))}" for w in dict.fromkeys(
                w for w, _, _ in error.unknown))
            return NotNamedError(f"{said}; read without it, {e}", getattr(e, "phrase", None))
        except ValueError:
            pass

    return blamed(error, instruction, world, lex, _suggestion_test(model, world, lex))


def _name_words(world: WorldModel) -> dict[str, set[str]]:
    """Each word of the scene's object names -> the objects whose name has it ("wood" -> wood_table)."""
    out: dict[str, set[str]] = {}
    for n in world.names:
        for w in re.split(r"[_\W\d]+", n.lower()):
            if len(w) > 1:
                out.setdefault(w, set()).add(n)
    return out


def _by_name_words(model, error: UnknownWordError, instruction: str, world: WorldModel, lex: Lexicon,
                   explain: str = ""):
    """SPEC 9.5 counts the scene's names as known words: "the wood table" where the lexicon lacks
    "wood" but wood_table has it. The instruction is grounded without those words, and the answer
    (or the one option of its question) must use, for each such word, an object whose name has
    it. Reported; None when that does not settle it (the unknown-word refusal stands); with
    `explain` (what the reading is called: "this reading"), a reading that grounds but not to
    what the words name raises saying so (a question's option: the reason it is left out)."""
    from drake_dcg.inference.questions import ask
    from drake_dcg.language.learner_forms import compound_readings
    from drake_dcg.language.request_forms import material_name_word, picked_support
    from drake_dcg.language.synonyms import is_synonym

    names = _name_words(world)
    # a WordNet word beside the name words is left in the text: its synonym is read when it is grounded
    words = [w for w, _, _ in error.unknown if w in names or not is_synonym(w)]
    # a name word run together with a known word ("woodtable": wood_table's "wood" and "table")
    split = {}
    for w in words:
        if w in names:
            continue
        material = material_name_word(w, names, lex)  # "the wooden table": wood_table's "wood"
        if material is not None:
            split[w] = (material, "")
            continue
        hits = [(a, b) for a, b in (r.split() for r in compound_readings(w, frozenset(names) | lex.all_words()))
                if a in names and not lex.is_known(a) and lex.is_known(b)]
        if len(hits) == 1:
            split[w] = hits[0]
    if not words or any((w not in names or lex.is_known(w)) and w not in split for w in words):
        return None
    def without(said: str) -> str:
        said = said.replace("_", " ")  # "wood_table": the tokenizer splits names typed with "_" too
        for w in set(words):
            said = re.sub(rf"(?i)(?<![\w'])({re.escape(w)})(?![\w'])", split[w][1] if w in split else "", said)
        return re.sub(r"\s+", " ", said).strip()

    from drake_dcg.inference.choices import choosing, current

    text = without(instruction)
    try:  # an answer already given ("on the wood table next to X": its noun reading) holds here too
        with choosing(current().reworded(without)):
            g = ask(lambda: understand_raising(model, text, world), text, world, lex, None)
    except ValueError:
        if explain:  # the reading's own reason ("next to the tin is not on the table: ..."), not "wood"
            raise
        return None

    # an answer that read "on the wood table next to Y" as the verb's place (SPEC 9.7): "wood"
    # names the surface Y rests on, which the set leaves unwritten (9.8)
    verb_places = [p for p, r in current().attachments if r == "verb"]

    def fits(grounding, plain: bool = False) -> dict[str, str] | None:
        used = {x for c, _ in grounding.constraints if not c.is_implicit_collision
                for x in (c.child, c.child2, c.parent) if x}
        used |= picked_support(grounding, world)  # "take X off the wood table": the support (SPEC 9.6)
        implied = _implied_supports(grounding, world) if verb_places else set()
        # a plain answer (no question): the supports a pick-up or an unwritten on() use; a question's
        # options are told apart by what they write (the attachment question asks between them)
        if plain and any(c.relation == "holding" for c, _ in grounding.constraints):
            # SPEC 9.6: "take X off Y" uses Y as X's support (a pick-up writes no constraint on it)
            if re.search(r"\b(?:off|from)\b", instruction.lower()):  # "put it on the wood table" names no support
                supports = {world.object(x).rests_on for x in used if x in world.names}
                named = {s.name for pg in grounding.phrases if pg.label == "NP" for s, _ in pg.symbols}
                used |= supports & named
            # SPEC 9.6: the surface of an on() that 9.8 leaves unwritten ("on the wood table next to the
            # cup": next to the cup, on the table it stands on) is used
            used |= {world.object(y).rests_on for c, _ in grounding.constraints
                     if c.relation in ("proximity", "side", "between") and c.parent in world.names
                     for y in (c.child, c.child2) if y in world.names and world.object(y).rests_on}
        # "take X to the wood table, put it next to Y": the surface X was carried to (manipulation_language)
        carried = set((grounding.extra or {}).get("carried_to", ()))
        got = {}
        for w in words:
            said = used | carried | (implied if any(re.search(rf"\b{re.escape(w)}\b", p) for p in verb_places)
                                     else set())
            hit = sorted(said & names[split[w][0] if w in split else w])
            if len(hit) != 1:
                return None
            got[w] = hit[0]
        return got

    if g.question is not None:
        chosen = [(o.grounding, f) for o in g.question.options if (f := fits(o.grounding)) is not None]
        if len(chosen) != 1:
            if not chosen and explain:
                raise _not_named(words, names, split, [o.grounding for o in g.question.options], world, explain)
            return None
        g, found = chosen[0]
    else:
        found = fits(g, plain=True)
        if found is None:
            if explain:
                raise _not_named(words, names, split, [g], world, explain)
            return None
    extra = dict(g.extra or {})
    extra["by_name"] = [{"typed": w, "name": n} for w, n in found.items()]
    return replace(g, instruction=instruction, extra=extra)


def _not_named(words, names, split, groundings, world: WorldModel, reading: str = "this reading"):
    """Why a reading with the scene's name words read is not what they name: "'wood' names
    wood_table, which this reading does not use (its objects: blue_block, white_counter)"."""
    from drake_dcg.inference.blame import NotNamedError

    used = sorted({x for g in groundings for c, _ in g.constraints if not c.is_implicit_collision
                   for x in (c.child, c.child2, c.parent) if x in world.names})
    said = "; ".join(f"'{w}' names {', '.join(sorted(names[split[w][0] if w in split else w]))}" for w in words)
    return NotNamedError(f"{said}, which {reading} does not use (its objects: {', '.join(used) or 'none'})",
                         words[0])


def _implied_supports(grounding: Grounding, world: WorldModel) -> set[str]:
    """The surfaces a placed object ends on without an on() written (SPEC 9.8: "put X on the wood
    table next to Y" read as next to Y is on the surface Y rests on): a name word may name them."""
    moved = {c.parent for c, _ in grounding.constraints if c.relation in ("proximity", "side", "between")}
    out = set()
    for c, _ in grounding.constraints:
        if c.parent in moved and c.parent in world.names and c.child in world.names:
            for other in (c.child, c.child2):
                support = getattr(world.object(other), "rests_on", None) if other in world.names else None
                if support:
                    out.add(support)
    return out


def understand_raising(model, instruction: str, world: WorldModel) -> Grounding:
    """`understand` that raises where several readings fit (the errors name them)."""
    from drake_dcg.inference.manipulation_language import refuse_gripper_alone

    lex = _lexicon_of(model)
    refuse_gripper_alone(instruction)  # SPEC 9.8: "open your hand" is not modelled (not "cannot open objects")
    from drake_dcg.language.terse_forms import typed_names

    text, names = typed_names(instruction, world, lex)  # "white_chair_2" typed as the scene writes it
    reading = read_request(text, lex)
    reading = reword(text, reading, lex)  # forms fresh probes showed (language.probe_forms)
    if names:
        reading = replace(reading, read_as=(*((t, r) for t, r, _ in names), *reading.read_as))
    try:
        grounding, corrections = _ground_spelled(model, reading, world, lex)
    except UnparseableError as e:
        raise _tried_nearby(model, e, world, lex) from None
    extra = dict(grounding.extra or {})
    reread = extra.pop(REREAD, None)
    if reread is not None:  # what the corrected words' second normalisation skipped or set
        reading = replace(reading, ignored=(*reading.ignored, *reread.ignored), speed=min(reading.speed, reread.speed),
                          manner=(*reading.manner, *reread.manner))
    corrections = (*reading.read_as, *(tuple(p) for p in extra.pop(READ_AS, ())), *corrections)
    extra.update(corrections=[_correction(t, r) for t, r in corrections],
                 ignored=_in_typed_order(instruction, [*reading.ignored, *skipped_words(grounding, lex)]),
                 speed=reading.speed, manner=list(reading.manner), read_as=grounding.instruction)
    if names and grounding.question is None:  # the description picked the object the name names (SPEC 9.6)
        used = {x for c in grounding.constraint_set if not c.is_implicit_collision for x in (c.child, c.child2, c.parent)}
        used |= {s.name for pg in grounding.phrases if pg.label == "NP" for s, _ in pg.symbols
                 if getattr(s, "kind", "object") == "object"}  # a landmark ("the box next to white_chair_2")
        for typed, _, name in names:
            if name not in used:
                raise DroppedPhraseError(typed)
    from drake_dcg.inference.nothing_dropped import check_path_hedges
    if grounding.question is None:
        check_path_hedges(grounding, extra["ignored"], lex)  # SPEC 9.6: "on the way" is not dropped
    return replace(grounding, instruction=instruction, extra=extra)


def _correction(typed: str, read: str) -> dict:
    """One entry of `corrections`; a WordNet synonym says so ("by": "WordNet synonym")."""
    from drake_dcg.language.synonyms import note

    by = note(typed, read)
    return {"typed": typed, "read": read, **({"by": by} if by else {})}


def _in_typed_order(instruction: str, texts: list[str]) -> list[str]:
    """What was ignored, in the order it was typed (the chart's skips and the normaliser's together)."""
    low = instruction.lower()
    return sorted(texts, key=lambda t: low.find(t.lower()) if t.lower() in low else len(low))


def skipped_words(grounding: Grounding, lex: Lexicon) -> list[str]:
    """The goal-free words ("um", "yo", "lol") the parser skipped in the reading that was grounded
    (its chart may skip them at a cost, SPEC 9.4): every one is reported, none is dropped silently."""
    from drake_dcg.language.normalize import is_goal_free
    from drake_dcg.language.parser import _prepare

    if grounding.parse is None:
        return []
    try:
        words, index = _prepare(grounding.instruction, lex)
    except ValueError:
        return []
    used: set[int] = set()
    todo = [grounding.parse]
    while todo:
        phrase = todo.pop()
        used.update(t.index for t in phrase.tokens)
        todo.extend(phrase.children)
    return [w for w, i in zip(words, index) if is_goal_free(w, lex) and i not in used]


def notes(grounding: Grounding) -> list[str]:
    """What the front end changed, one line each (stderr: never silent, also with -q)."""
    extra = grounding.extra or {}
    lines = [f"read '{c['typed']}' as '{c['read']}'" + (f" ({c['by']})" if c.get("by") else "")
             for c in extra.get("corrections", [])]
    lines += [f"ignored: '{t}'" for t in extra.get("ignored", [])]
    lines += [f"read '{b['typed']}' as naming {b['name']} (a word of its name)" for b in extra.get("by_name", [])]
    if extra.get("other"):
        lines += [f"read '{t}' as {name} (the one not named before it)" for t, name in extra["other"]]
    lines += [f"read '{w['phrase']}' as {w['read']} (SPEC 9.1's wedge; the model's pick, {w['was']}, lies outside it)"
              for w in extra.get("wedge_referents", [])]
    if extra.get("excluded"):
        lines += [f"'{t}' is {name}, not the object meant: left out" for t, name in extra["excluded"]]
    if extra.get("answered"):  # SPEC 9.7: the question an answer (or the one option left) settled
        a = extra["answered"]
        lines.append(f"asked: {a['question']} -> {a['answer']}" if a.get("given") is not None else
                     f"one reading left: {a['answer']}")
    lines += [f"left out: {x['answer']}: {x['reason']}" for x in extra.get("left_out", [])]
    lines += [f"left out, as the answer confirmed: '{p}'" for p in extra.get("confirmed_dropped", [])]
    if extra.get("unused_answer") is not None:
        lines.append(f"--answer '{extra['unused_answer']}' not used: the instruction asks nothing")
    if extra.get("speed", 1.0) != 1.0:
        lines.append(f"speed: {extra['speed']:g} ('{', '.join(extra.get('manner', []))}': the speed limits are "
                     f"scaled by {extra['speed']:g})")
    return lines


def _checked(model, words: tuple[str, ...], world: WorldModel, lex: Lexicon) -> Grounding:
    """One reading grounded (with "the other X" and "X, not Y" resolved) and checked (SPEC 9.6)."""
    from drake_dcg.inference.nothing_dropped import (check_no_place_on_an_object, check_nothing_dropped,
                                                     check_one_destination, check_one_window_per_place)
    from drake_dcg.inference.references import resolve_not, resolve_other

    words, excluded = resolve_not(model, words, world, lex, _plain_ground)
    words, other = resolve_other(model, words, world, lex, _plain_ground)
    from drake_dcg.inference.referring_sides import select_by_wedges

    g = select_by_wedges(ground_instruction(model, " ".join(words), world), world, lex)  # SPEC 9.1 referents
    check_nothing_dropped(g, lex)
    if not any(c.relation in ("holding", "on") for c in g.constraint_set):
        check_no_place_on_an_object(g)  # the robot never stands on an object
    check_one_window_per_place(g)
    check_one_destination(g)
    if excluded or other:
        g = replace(g, extra={**(g.extra or {}), "excluded": excluded, "other": other})
    return g


def _plain_ground(model, words: tuple[str, ...], world: WorldModel) -> Grounding:
    return ground_instruction(model, " ".join(words), world)


def _ground_words(model, words: tuple[str, ...], world: WorldModel, lex: Lexicon) -> Grounding:
    """Ground the words as typed; a verbless request as "go to" them (SPEC 9.4), tried only when
    the words as typed are no instruction, or one that drops a phrase (SPEC 9.6)."""
    try:
        return _checked(model, words, world, lex)
    except (UnparseableError, DroppedPhraseError) as e:
        if not words or "VB" in lex.tags(words[0]) or words[:2] == VERBLESS:
            raise
        first_error = e
    try:
        return _checked(model, (*VERBLESS, *words), world, lex)
    except InstructionError as e:
        placed = _placing(model, words, world, lex)  # "yellow block on blue block" (language.terse_forms)
        if placed is not None:
            return placed
        # the verbless reading's reason is more to the point than "begin with a verb"
        raise e if isinstance(first_error, UnparseableError) else first_error from None
    except ValueError:
        raise first_error from None


def _placing(model, words: tuple[str, ...], world: WorldModel, lex: Lexicon) -> Grounding | None:
    """A verbless "X on Y" with X a thing the gripper takes, as putting X on Y, when the "go to"
    reading (a describing place) failed; None when it is no such phrase or does not ground. The
    reading is reported with the corrections (`READ_AS`)."""
    from drake_dcg.language.terse_forms import placing_reading

    read = placing_reading(words, lex)
    if read is None:
        return None
    try:
        g = _checked(model, read, world, lex)
    except ValueError:
        return None
    return replace(g, extra={**(g.extra or {}), READ_AS: [(" ".join(words), " ".join(read))]})


def _ground_spelled(model, reading: Reading, world: WorldModel, lex: Lexicon):
    """(grounding, corrections): the words grounded, with SPEC 9.5's readings of unknown words."""
    words = reading.tokens
    try:
        return _ground_words(model, words, world, lex), ()
    except UnknownWordError as e:
        unknown = e
    from drake_dcg.language import synonyms
    from drake_dcg.language.learner_forms import compound_readings
    from drake_dcg.language.spelling import readings

    vocab = vocabulary(lex, world)
    slots = []  # (position, typed, readings)
    for word, pos, _ in unknown.unknown:
        if pos >= len(words) or words[pos] != word:
            pos = words.index(word) if word in words else -1
        # a WordNet word is English, not a typo: its synonyms are its readings (language.synonyms)
        # (a word of a scene name is the scene's own word first: "wood" of wood_table, SPEC 9.5);
        # else SPEC 9.5's readings, and run-together scene words split in two ("redbox": learner_forms)
        if pos < 0:
            found = ()
        elif synonyms.is_synonym(word) and word not in vocab:
            found = synonyms.readings(word, words[pos + 1] if pos + 1 < len(words) else None, lex)
        else:
            found = (*readings(word, vocab), *compound_readings(word, vocab))
        slots.append((pos, word, found))
    if all(r for _, _, r in slots):
        from drake_dcg.inference.choices import current
        from drake_dcg.inference.questions import ASKING

        chosen = current().spelling  # SPEC 9.7: the reading an answer picked
        found = []  # (grounding, corrections) of each reading that grounds
        asking = None  # a reading whose grounding is itself a question (several objects fit)
        refusal = None  # why the one synonym reading was refused
        for combo in itertools.islice(itertools.product(*(r for _, _, r in slots)), MAX_READINGS):
            corr = tuple((typed, read) for (_, typed, _), read in zip(slots, combo))
            if chosen is not None and corr != chosen:
                continue
            fixed = list(words)
            for (pos, _, _), read in sorted(zip(slots, combo), key=lambda sr: -sr[0][0]):
                fixed[pos:pos + 1] = read.split()  # a synonym may be two words ("next to")
            reread = _reread(fixed, lex)
            try:
                g = _ground_words(model, reread.tokens, world, lex)
                if reread.ignored or reread.manner:
                    g = replace(g, extra={**(g.extra or {}), REREAD: reread})
            except ASKING as e:
                asking = asking or e
                continue
            except UnknownWordError:
                continue
            except ValueError as e:
                # a synonym's reading refused for its own reason ("a second place ... is not modelled"):
                # that reason says what to change, "unknown word" would not (the only reading only, and
                # not a message naming the synonym: "'the couch' fits no object" for "the settee")
                quoted = " ".join(a or b for a, b in re.findall(r"'([^']*)'|\"([^\"]*)\"", str(e)))
                if refusal is None and all(synonyms.note(t, r) and not re.search(rf"\b{re.escape(r)}\b", quoted)
                                           for t, r in corr):
                    refusal = e
                continue
            found.append((g, corr))
        if not found and asking is not None:
            raise asking
        if not found and refusal is not None and len(slots) == 1 and len(slots[0][2]) == 1:
            raise refusal
        distinct: dict = {}
        for g, corr in found:
            distinct.setdefault(frozenset(g.alternative_sets), (g, corr))
        if len(distinct) == 1:
            return next(iter(distinct.values()))
        if len(distinct) > 1:
            options = [", ".join(f"'{t}' as '{r}'" for t, r in corr) for _, corr in distinct.values()]
            raise SpellingChoiceError(" ".join(words), options, [corr for _, corr in distinct.values()])
    raise _tried_suggestions(model, unknown, words, world, lex)


def _reread(words, lex: Lexicon) -> Reading:
    """The corrected words normalised again, so SPEC 9.4's rewrites see them: "without goign near X"
    (or "without hurrying near X") is "without going near X", which is staying away from X, not
    ending near it. What this second reading ignores or sets (manner) is reported with the first's."""
    text = " ".join(words)
    return reword(text, read_request(text, lex), lex)


def _tried_suggestions(model, error: UnknownWordError, words, world, lex: Lexicon) -> UnknownWordError:
    """The parser's unknown-word error with only the suggestions that ground (each is tried),
    none for a word of English (SPEC 9.5: real words are not offered for real words)."""
    from drake_dcg.language.spelling import is_english

    kept = []
    for word, pos, suggestion in error.unknown:
        if suggestion is not None and (is_english(word) or not _grounds(model, words, pos, word, suggestion,
                                                                         world, lex)):
            suggestion = None
        kept.append((word, pos, suggestion))
    return UnknownWordError(*kept[0], " ".join(words), tuple(kept[1:]), also=error.also)


def _tried_nearby(model, error: UnparseableError, world, lex: Lexicon) -> UnparseableError:
    """The parser's "did you mean" sentence is offered only when it grounds (it is tried first)."""
    if not error.nearby:
        return error
    try:
        _ground_words(model, tuple(error.nearby.split()), world, lex)
        return error
    except ValueError:
        pass
    text = str(error).replace(f'; did you mean "{error.nearby}"?', "")
    return UnparseableError(text, error.position, error.prefix, None)


def _grounds(model, words, pos: int, word: str, suggestion: str, world, lex: Lexicon) -> bool:
    fixed = list(words)
    if not (0 <= pos < len(fixed) and fixed[pos] == word):
        if word not in fixed:
            return False
        pos = fixed.index(word)
    fixed[pos:pos + 1] = suggestion.split()
    try:
        _ground_words(model, tuple(fixed), world, lex)
    except UnknownWordError:
        return False  # another unknown word: the suggestion alone does not make it an instruction
    except ValueError:
        return False
    return True
