"""Formal / procedural and British everyday wording, read as the section 5 and 8 phrases it means.

SPEC 9.4: "the team adds the forms fresh probes show". A lab technician writes "Position yourself
in front of the crate at a clearance of 50 cm; ensure you are facing it", "1) Proceed to the red
box. 2) Orient toward the sink.", "whilst maintaining a clearance of at least 0.5 m from the
bottle"; a British speaker "pop over to the fridge will you", "keep a metre off the red box",
"give the ball a nudge with your gripper". Each rule below is a family of wordings (docs/language.md
lists them with examples), run by the normaliser (language.normalize.read_request) after the
contractions and abbreviations and before framing, reasons and stage lists.

Never silent (SPEC 9.6): every rewrite is reported as a reading ("read 'orient toward' as 'face'",
`corrections` in --json) and every skipped phrase as ignored (`ignored`). A rule changes only the
words it names; what it cannot place (a clearance with no landmark and no object before it) is left
as typed, so the parser refuses it naming the word.

Data: the lexicon's `front_end.register` section (`rewrites`: phrase -> words; `skips`: phrases
that add nothing to the goal). Code: the rules that look at their context (a number list, a
distance before "off", a "stop" clause refining the goal before it, "give X a tap", a reduced
relative, a clearance).
"""
from __future__ import annotations

import re
from dataclasses import dataclass

from drake_dcg.language import everyday_forms, regional_forms, request_forms
from drake_dcg.language.rewrite_log import (RewriteLog, drop_phrases, once_per_lexicon, phrase_tables, report_at_first,
                                            rewrite_phrases, typed_gap_after, working_words)
from drake_dcg.language.word_classes import distance_end  # noqa: F401 (its callers here and elsewhere)
from drake_dcg.language.word_classes import verb_meaning as _meaning
from drake_dcg.lexicon import Lexicon

_NUMBER = re.compile(r"^\d+(?:\.\d+)?$")
_GLUED = re.compile(r"^\d+(?:\.\d+)?[^\W\d_]+$")
_ENUMERATOR = re.compile(r"^\s*[).:]")          # "1)" "2." "3:" as typed after the number
_SENTENCE_END = re.compile(r"[.;:!?]\s*$")
_STOP_VERBS = frozenset({"stop", "halt", "stand", "wait", "park", "remain", "come", "get"})
_REFINES = frozenset({"stop", "halt"})          # a step that only says where to stop joins the goal before it
_CLEARANCE_VERBS = {"maintain": "stay", "maintaining": "staying", "maintains": "staying", "keep": "keep",
                    "keeping": "keeping", "ensure": "stay", "ensuring": "staying", "leave": "stay",
                    "leaving": "staying", "with": "while staying", "at": "", "to": "to"}
_CLEARANCE_NOUNS = frozenset({"clearance", "distance", "gap", "separation", "margin", "buffer", "standoff"})
_AT_LEAST = (("at", "least"), ("no", "less", "than"), ("a", "minimum", "of"), ("not", "less", "than"),
             ("minimum", "of"), ("minimum",))
_HEDGES = frozenset({"about", "around", "roughly", "approximately", "approx", "circa", "some"})
_RELATIVE_PARTICIPLES = frozenset({"located", "positioned", "situated", "placed", "standing", "sitting",
                                   "found", "lying", "resting"})
_PLACE_WORDS = frozenset({"beside", "near", "next", "by", "behind", "in", "at", "adjacent", "to", "on",
                          "close", "opposite", "alongside", "nearest", "closest", "between"})
_TOUCH_NOUNS = {"tap": "tap", "nudge": "touch", "poke": "poke", "prod": "poke", "touch": "touch",
                "bump": "bump", "knock": "tap", "pat": "tap"}
_NEGATIONS = (("do", "n't"), ("do", "not"), ("never",), ("without",), ("not",))
_HIT_VERBS = {"knock": "hit", "clout": "hit", "bash": "hit", "whack": "hit", "smack": "hit",
              "knocking": "hitting", "clouting": "hitting", "bashing": "hitting", "whacking": "hitting"}


@dataclass(frozen=True)
class _Tables:
    rewrites: tuple[tuple[tuple[str, ...], tuple[str, ...]], ...]
    skips: tuple[tuple[str, ...], ...]
    trailing: tuple[tuple[str, ...], ...] = ()


_TABLES: dict[str, _Tables] = {}


def _tables(lex: Lexicon) -> _Tables:
    """The lexicon's `front_end.register` section, longest phrase first (once per lexicon)."""
    return once_per_lexicon(_TABLES, lex, _read_tables)


def _read_tables(lex: Lexicon) -> _Tables:
    rewrites, lists = phrase_tables(lex, "front_end", "register", lists=("skips", "trailing"))
    return _Tables(rewrites, lists["skips"], lists["trailing"])


def _trailing_courtesy(ws, lex: Lexicon) -> None:
    """The register's courtesy at the end (`front_end.register.trailing`) ("pick the bottle up for us love", "pop over to the fridge will you"):
    dropped here as the parser would (SPEC 8.4 absorbs it, unlisted), so every reader after the
    normaliser (the manipulation reader of SPEC 9.8 too) sees the request alone."""
    trailing = _tables(lex).trailing
    changed = True
    while changed:
        changed = False
        for phrase in trailing:
            n = len(phrase)
            if len(ws.items) > n + 1 and ws.at(len(ws.items) - n, tuple(phrase)):
                del ws.items[len(ws.items) - n:]
                changed = True
                break


def _doubled_words(ws, log) -> None:
    """A function word typed twice ("return the the start point") is typed once (reported)."""
    words = working_words(ws)
    for i in range(len(words) - 1, 0, -1):
        w = words[i]
        run = (i >= 2 and words[i - 2] == w) or (i + 1 < len(words) and words[i + 1] == w)
        if w == words[i - 1] and not run and w in ("the", "a", "an", "of", "and", "at", "from", "your", "it"):
            log.append((ws.typed(i - 1, i + 1), w))
            del ws.items[i]


def _left_hand(ws, lex: Lexicon, log) -> None:
    """"the left hand cone", "the right-hand chair": the left / right one (8.4's places relative to the robot)."""
    from drake_dcg.language.word_classes import is_object_word as _is_object_word

    i = 0
    while i < len(ws.items) - 1:
        if ws.items[i][1] not in ("left", "right", "left-hand", "right-hand"):
            i += 1
            continue
        words = working_words(ws)
        w = words[i]
        if w in ("left", "right") and words[i + 1] == "hand" and i + 2 < len(words) and \
                _is_object_word(words[i + 2], lex) and not lex.robot_part(words[i + 2]):
            report_at_first(ws, i, i + 2, (w,), log)
        elif w in ("left-hand", "right-hand") and _is_object_word(words[i + 1], lex):
            report_at_first(ws, i, i + 1, (w.split("-")[0],), log)
        i += 1


def _back_to(ws, lex: Lexicon, log) -> None:
    """"go to the counter then the sink then back to the orange table": a verbless "back to X" after
    a stage marker is "go back to X" (SPEC 9.4's verbless requests)."""
    for i in range(len(ws.items) - 2, 0, -1):
        if ws.items[i][1] != "back":
            continue
        words = working_words(ws)
        if words[i] == "back" and words[i + 1] == "to" and (words[i - 1] in ("then", "and", "finally")
                                                            or ws.comma_at(i)) \
                and "VB" not in lex.tags(words[i - 1]):
            report_at_first(ws, i, i + 2, ("go", "back", "to"), log)


_BACK_OFF = (("back", "off"), ("back", "away"), ("back", "up"), ("reverse",), ("retreat",), ("move", "back"))


def _back_off(ws, lex: Lexicon, log) -> None:
    """"tap the box then back off a couple of metres", "retreat 1 m from it": moving D away from the
    object just named ("go D away from it", SPEC 8.1's "go D away from X")."""
    units = lex.wording().units
    i = 0
    while i < len(ws.items):
        if ws.items[i][1] not in ("back", "reverse", "retreat", "move"):
            i += 1
            continue
        words = working_words(ws)
        phrase = next((p for p in _BACK_OFF if ws.at(i, p)), None)
        if phrase is None or i == 0:
            i += 1
            continue
        k = i + len(phrase)
        end = distance_end(words, k, units)
        if end is None:
            i += 1
            continue
        dist = tuple(words[k:end])
        nxt = words[end] if end < len(words) else ""
        if nxt in ("from", "away"):
            tail = ("away",) if nxt == "from" else ()
            repl = ("go", *dist, *tail)
        elif not nxt or nxt in ("and", "then", "but") or ws.comma_at(end):
            repl = ("go", *dist, "away", "from", *_last_object(words, i, lex))
        else:
            i += 1
            continue
        report_at_first(ws, i, end, repl, log)
        i += len(repl)


def _last_object(words: list[str], i: int, lex: Lexicon) -> tuple[str, ...]:
    """The last noun phrase naming an object before words[i] ("tap the red box with the gripper then
    back off": "the red box", not the gripper), or ("it",) when there is none to copy."""
    from drake_dcg.language.word_classes import is_object_word as _is_object_word

    for k in range(i - 1, -1, -1):
        if _is_object_word(words[k], lex) and not lex.robot_part(words[k]):
            a = k
            while a > 0 and (words[a - 1] in ("the", "a", "an", "that", "this") or words[a - 1] in lex.colors
                             or lex.adjective(words[a - 1]) is not None):
                a -= 1
            return tuple(words[a:k + 1])
        if words[k] in ("it", "them"):
            return ("it",)
    return ("it",)


_BRINGS = frozenset({"move", "bring", "carry", "take"})


def _move_from_to(ws, lex: Lexicon, log) -> None:
    """"transfer the can from the counter to the table": "take the can off the counter and move it to
    the table" (SPEC 9.8: "take X off Y" names Y as X's support, so no object phrase is left over)."""
    words = working_words(ws)
    for i in range(len(words) - 4, -1, -1):
        if words[i] not in _BRINGS or words[i + 1] not in ("the", "that", "this", "a", "your"):
            continue
        f = next((k for k in range(i + 2, min(i + 7, len(words))) if words[k] == "from"), None)
        if f is None:
            continue
        t = next((k for k in range(f + 2, min(f + 7, len(words))) if words[k] in ("to", "onto")), None)
        if t is None or any(words[k] in ("and", "then", "but") for k in range(i, t)):
            continue
        np, support = words[i + 1:f], words[f + 1:t]
        repl = ("take", *np, "off", *support, "and", "move", "it", words[t])
        report_at_first(ws, i, t + 1, repl, log)
        words = working_words(ws)


_END_STOPS = (("and", "stop", "there"), ("and", "stop"), ("then", "stop"), ("and", "wait", "there"), ("and", "wait"),
              ("then", "wait"), ("and", "halt"), ("and", "stay", "there"), ("and", "stop", "here"))


def _trailing_stop(ws, lex: Lexicon, log) -> None:
    """"turn towards the couch and stop", "go to the ball then come back to the cones and wait": a stop
    at the very end adds nothing (every motion ends stopped); skipped and reported. "stop" alone, or
    with a place ("stop by the box"), is read as SPEC 8.4 says."""
    from drake_dcg.language.word_classes import is_goal_free, passes_without_destination

    words = working_words(ws)
    end = len(words)
    while end > 0 and is_goal_free(words[end - 1], lex):
        end -= 1
    for p in _END_STOPS:
        k = end - len(p)
        if k > 1 and tuple(words[k:end]) == p:
            clause = max((i + 1 for i in range(k) if words[i] in ("then", ".", ";")), default=0)
            # only "stop / stay there" says the stop is at the place passed ("..., then stop" may be past it)
            once = _once_between(words, clause, k) if "there" in p else None
            if once is None and passes_without_destination(words[clause:k]):
                return  # "go past the box and stop there": where it stops is not said, left to the parser
            log.skip(ws.items[k][0], ws.typed(k, end))
            del ws.items[k:end]
            if once is not None:  # "drive between X and Y and stop there": it stops between them (SPEC 9.3)
                report_at_first(ws, clause, once, ("stop",), log)
            return


# SPEC 9.3: places passed on the way (window once); a closing "and stop there" makes them the end
_ONCE_VERBS = frozenset({"drive", "pass", "move", "roll", "travel", "cross"})


def _once_between(words: list[str], start: int, end: int) -> int | None:
    """The end of "drive (through) / pass (through)" when words[start:end] is exactly "drive (through)
    between X and Y" (nothing after it), else None."""
    k = start
    if k < end and words[k] in _ONCE_VERBS:
        k += 1
        if k < end and words[k] == "through":
            k += 1
        if k < end and words[k] == "between" and "and" in words[k:end] and \
                not any(w in ("to", "toward", "towards", "then") for w in words[k:end]):
            return k
    return None


_IN_PLACE = (("do", "not", "translate"), ("do", "n't", "translate"), ("without", "translating"),
             ("rotate", "in", "place", "only"), ("rotate", "in", "place"), ("turn", "in", "place", "only"),
             ("turn", "in", "place"), ("on", "the", "spot"), ("do", "n't", "move"), ("do", "not", "move"),
             ("without", "moving"), ("stay", "in", "place"), ("in", "place", "only"), ("in", "place"))
_IN_PLACE_FIRST = frozenset(p[0] for p in _IN_PLACE)


def _in_place(ws, lex: Lexicon, log) -> None:
    """"Orient toward the chair. Do not translate; rotate in place only.", "face the barrel dont move":
    turning where it stands is SPEC 9.2's "stay where you are and face X" (proximity(base, start, path,
    active, 0.3)). Only where every other verb turns the robot (face, look, turn): "go to the box,
    don't move" is left to the parser (a contradiction is not guessed)."""
    words = working_words(ws)
    hits = []
    i = 0
    while i < len(words):
        p = None if words[i] not in _IN_PLACE_FIRST else \
            next((p for p in _IN_PLACE if tuple(words[i:i + len(p)]) == p), None)
        if p is None:
            i += 1
            continue
        hits.append((i, i + len(p)))
        i += len(p)
    if not hits or hits[0][0] == 0:
        return
    inside = {k for a, b in hits for k in range(a, b)}
    verbs = [w for k, w in enumerate(words) if k not in inside and "VB" in lex.tags(w)]
    if not verbs or any(_meaning(lex, w) != "face" and w not in ("turn", "look")
                        for w in verbs):
        return
    typed = [ws.typed(a, b) for a, b in hits]
    for a, b in reversed(hits):
        del ws.items[a:b]
        if a < len(ws.items) and ws.items[a][1] in ("and",) and (a == len(ws.items) - 1):
            del ws.items[a]
        if a > 0 and ws.items[a - 1][1] in ("and", "but") and (a >= len(ws.items) or ws.comma_at(a)):
            del ws.items[a - 1]
    src = ws.items[0][0]
    ws.items[0:0] = [(src, w) for w in ("stay", "where", "you", "are", "and")]
    log.append(("; ".join(typed), "stay where you are"))


def reword(ws, lex: Lexicon, ignored: list, read_as: list) -> None:
    """Apply the register rules to the normaliser's working words `ws` (a normalize._Words) in place;
    every rewrite is appended to `read_as` as (typed, read), every skip to `ignored` as (position, text)."""
    read_as = RewriteLog(read_as, ignored)
    _trailing_courtesy(ws, lex)
    everyday_forms.reword(ws, lex, read_as)  # spoken repairs and afterthoughts ("hang on", "actually", ", the black one")
    regional_forms.reword(ws, lex, read_as)  # Indian, Australian, Mandarin- and French-L1 wording
    request_forms.reword(ws, lex, read_as)  # request forms fresh probes showed (issue 21, rest2)
    _doubled_words(ws, read_as)
    _numbered_steps(ws, lex, read_as)
    _table_rewrites(ws, lex, read_as)
    _left_hand(ws, lex, read_as)
    _back_to(ws, lex, read_as)
    _back_off(ws, lex, read_as)
    _move_from_to(ws, lex, read_as)
    _skips(ws, lex, read_as)
    _negated_hits(ws, lex, read_as, ignored)
    _negated_touch_of_those(ws, lex, ignored)
    _keep_holding(ws, lex, ignored)
    _give_a_tap(ws, lex, read_as)
    _touch_surface(ws, lex, read_as)
    _reduced_relatives(ws, lex, ignored)
    _to_a_position(ws, lex, read_as)
    _route_that(ws, read_as)
    _hedged_stop(ws, lex, ignored)
    _clearances(ws, lex, read_as)
    _distance_off(ws, lex, read_as)
    _approach_to_distance(ws, lex, read_as)
    _stop_joins(ws, lex)
    _stop_at_distance(ws, lex, read_as)
    _distance_fragments(ws, lex, read_as)
    _trailing_stop(ws, lex, read_as)
    _in_place(ws, lex, read_as)
    _placing_participle(ws, lex)


# -- helpers -------------------------------------------------------------------------------------



def _typed_gap_before(ws, i: int) -> str:
    src = ws.items[i][0]
    if src <= 0:
        return ""
    return ws.instruction[ws.spans[src - 1][1]:ws.spans[src][0]]


# -- rules ---------------------------------------------------------------------------------------



def _numbered_steps(ws, lex: Lexicon, read_as: list) -> None:
    """"1) go to X. 2) face Y." is "go to X then face Y": a step number (a whole number typed with
    ")", "." or ":" after it, at the start or after a sentence's end, "and" or "then") is the stage
    marker "then"; a step that only says where to stop ("2) Stop 0.5 m from it") refines the step
    before it (joined with "and")."""
    i = 0
    first = True
    while i < len(ws.items):
        w = ws.items[i][1]
        if not w.isdigit():
            i += 1
            continue
        words = working_words(ws)
        prev = words[i - 1] if i else None
        if (w.isdigit() and _ENUMERATOR.match(typed_gap_after(ws, i))
                and (i == 0 or prev in ("and", "then") or _SENTENCE_END.search(_typed_gap_before(ws, i))
                     or (i + 1 < len(words) and "VB" in lex.tags(words[i + 1])))
                and i + 1 < len(ws.items) and not (ws.items[i + 1][1] in ("m", "cm", "ft") or
                                                   _NUMBER.match(ws.items[i + 1][1]))):
            typed = ws.typed(i, i + 1) + typed_gap_after(ws, i).strip()[:1]
            start = i - 1 if prev in ("and", "then") and i else i
            if first and start == 0:
                read_as.skip(ws.items[i][0], typed)
                del ws.items[start:i + 1]
                i = start
            else:
                nxt = ws.items[i + 1][1]
                marker = ("and",) if nxt in _REFINES else ("then",)
                read_as.append((typed, marker[0]))
                ws.items[start:i + 1] = [(ws.items[i][0], marker[0])]
                i = start + 1
            first = False
            continue
        i += 1


def _table_rewrites(ws, lex: Lexicon, read_as: RewriteLog) -> None:
    rewrite_phrases(ws, _tables(lex).rewrites, read_as, report_at_first)


def _skips(ws, lex: Lexicon, log: RewriteLog) -> None:
    drop_phrases(ws, _tables(lex).skips, log)


def _negated_hits(ws, lex: Lexicon, read_as: list, ignored: list) -> None:
    """"don't knock the chair (over)", "without knocking X over", "mind you don't clout it": after a
    negation, knocking an object is hitting it (SPEC 8.4's "do not hit X": the implicit contact
    constraint only); a trailing "over" goes with it (reported)."""
    words = working_words(ws)
    for i in range(len(words) - 1, 0, -1):
        w = words[i]
        if w not in _HIT_VERBS and not (w == "run" and i + 1 < len(words) and words[i + 1] == "over"):
            continue
        before = tuple(words[max(0, i - 2):i])
        if not any(before[-len(n):] == n for n in _NEGATIONS):
            continue
        if any(_meaning(lex, v) == "touch" for v in words[:i]):
            continue  # "touch the bottle but don't knock it over": not "don't hit it" (a contradiction)
        if w == "run":
            report_at_first(ws, i, i + 2, ("hit",), read_as)
            continue
        if before[-2:] == ("do", "not"):  # "do not hit" read as one negation ("not hit" is a learner's form)
            report_at_first(ws, i - 1, i + 1, ("n't", _HIT_VERBS[w]), read_as)
        else:
            report_at_first(ws, i, i + 1, (_HIT_VERBS[w],), read_as)
        # "knock it over", "knock the blue block over": the "over" right after the object phrase
        words2 = working_words(ws)
        for k in range(i + 2, min(i + 6, len(words2))):
            if words2[k] == "over":
                ignored.append((ws.items[k][0], ws.typed(k, k + 1)))
                del ws.items[k]
                break
            if words2[k] in ("and", "then", "but", "on", "while", "or"):
                break
        words = working_words(ws)


def _give_a_tap(ws, lex: Lexicon, read_as: list) -> None:
    """"give the red box a (wee / little / gentle) tap / nudge / poke with your gripper" is "tap the
    red box with your gripper"."""
    words = working_words(ws)
    for i in range(len(words) - 2, -1, -1):
        if words[i] not in ("give", "giving"):
            continue
        for a in range(i + 2, min(i + 8, len(words) - 1)):
            if words[a] not in ("a", "an"):
                continue
            k = a + 1
            while k < len(words) and words[k] in ("wee", "little", "gentle", "light", "quick", "small", "soft",
                                                   "tiny", "slight"):
                k += 1
            if k < len(words) and words[k] in _TOUCH_NOUNS:
                verb = _TOUCH_NOUNS[words[k]]
                if words[i] == "giving":
                    verb = lex.ing_form(verb) or verb + "ing"
                np = tuple(words[i + 1:a])
                typed = ws.typed(i, k + 1)
                src = ws.items[i][0]
                ws.items[i:k + 1] = [(src, verb)] + [(src, w) for w in np]
                read_as.append((typed, " ".join((verb, *np))))
            break
        words = working_words(ws)


_SURFACE = (("its", "top", "surface"), ("its", "upper", "surface"), ("its", "surface"), ("its", "top"),
            ("the", "top", "surface", "of"), ("the", "upper", "surface", "of"), ("the", "surface", "of"),
            ("the", "top", "of"), ("the", "top", "side", "of"))


def _touch_surface(ws, lex: Lexicon, read_as: list) -> None:
    """After a touch verb, "its (top) surface" is "it" and "the top (surface) of X" is X: touching
    the object (SPEC 4's contact is with the object, whatever face the gripper meets); "using the
    gripper" is "with the gripper"."""
    i = 0
    while i < len(ws.items):
        if ws.items[i][1] != "using" and (i + 1 >= len(ws.items) or ws.items[i + 1][1] not in ("its", "the")):
            i += 1
            continue
        words = working_words(ws)
        w = words[i]
        if w == "using" and i + 2 < len(words) and words[i + 1] in ("the", "your", "its") \
                and lex.robot_part(words[i + 2]):
            report_at_first(ws, i, i + 1, ("with",), read_as)
        elif _meaning(lex, w) == "touch":
            for phrase in _SURFACE:
                if ws.at(i + 1, phrase):
                    repl = ("it",) if phrase[0] == "its" else ()
                    report_at_first(ws, i + 1, i + 1 + len(phrase), repl, read_as)
                    break
        i += 1


def _reduced_relatives(ws, lex: Lexicon, ignored: list) -> None:
    """"the white chair located / positioned / situated beside the table", "the red chair, which is
    positioned adjacent to it": the participle adds nothing to the place after it (reported)."""
    from drake_dcg.language.word_classes import is_object_word as _is_object_word

    i = 1
    while i < len(ws.items) - 1:
        if ws.items[i][1] not in _RELATIVE_PARTICIPLES:
            i += 1
            continue
        words = working_words(ws)
        if words[i] in _RELATIVE_PARTICIPLES and words[i + 1] in _PLACE_WORDS and \
                (_is_object_word(words[i - 1], lex) or words[i - 1] in ("is", "are")):
            ignored.append((ws.items[i][0], ws.typed(i, i + 1)))
            del ws.items[i]
            continue
        i += 1


_POINT_WORDS = frozenset({"position", "point", "location", "spot", "place"})


def _to_a_position(ws, lex: Lexicon, read_as: list) -> None:
    """"go to a position between X and Y", "relocate to a point about 1 m to the right of X": the
    position is the place that follows it."""
    units = lex.wording().units
    words = working_words(ws)
    for i in range(len(words) - 3, -1, -1):
        if words[i] == "to" and words[i + 1] in ("a", "the") and words[i + 2] in _POINT_WORDS:
            nxt = words[i + 3]
            k = i + 3 + (1 if nxt in ("that", "which") and words[i + 4:i + 5] == ["is"] else 0)
            if nxt in ("that", "which"):
                k += 1
            nxt = words[k] if k < len(words) else ""
            if nxt in ("between", "behind", "beside", "near", "next", "in", "at", "by", "on", "to", "close") or \
                    nxt in _HEDGES or distance_end(words, k, units) is not None:
                report_at_first(ws, i, k, (), read_as)
                words = working_words(ws)


_ROUTE_OPENERS = frozenset({"via", "along", "by", "taking", "using", "on", "following", "with"})
_ROUTE_NOUNS = frozenset({"route", "path", "way", "trajectory", "course"})
_ROUTE_VERBS = {"maintains": "maintaining", "keeps": "keeping", "stays": "staying", "ensures": "ensuring",
                "maintaining": "maintaining", "keeping": "keeping", "staying": "staying"}


def _route_that(ws, log: RewriteLog) -> None:
    """"proceed to X via a route that maintains a clearance of 1 m from Y": the route is the motion's
    path, so its requirement is a while-clause ("while maintaining ...")."""
    words = working_words(ws)
    for i in range(len(words) - 4, -1, -1):
        if words[i] in _ROUTE_OPENERS and words[i + 1] in ("a", "the") and words[i + 2] in _ROUTE_NOUNS:
            k = i + 3
            if words[k] in ("that", "which"):
                k += 1
            if k < len(words) and words[k] in _ROUTE_VERBS:
                report_at_first(ws, i, k + 1, ("while", _ROUTE_VERBS[words[k]]), log)
                words = working_words(ws)


def _clearances(ws, lex: Lexicon, read_as: list) -> None:
    """"maintain(ing) / keep / ensure a clearance of (at least / no less than) D from X" is "stay(ing) at
    least D from X" (SPEC 9.6's keep-away with a distance, along the path); "at a clearance / distance
    of D" is "D" (SPEC 8.1's "D from X"), "D from it" when no landmark follows."""
    units = lex.wording().units
    i = 0
    while i < len(ws.items):
        if ws.items[i][1] not in _CLEARANCE_VERBS:
            i += 1
            continue
        words = working_words(ws)
        w = words[i]
        if w not in _CLEARANCE_VERBS:
            i += 1
            continue
        k = i + 1
        if k < len(words) and words[k] in ("a", "an"):
            k += 1
        while k < len(words) and words[k] in ("minimum", "safe", "minimal"):
            k += 1
        if k + 1 >= len(words) or words[k] not in _CLEARANCE_NOUNS or words[k + 1] != "of":
            i += 1
            continue
        k += 2
        least = False
        for q in _AT_LEAST:
            if tuple(words[k:k + len(q)]) == q:
                least, k = True, k + len(q)
                break
        end = distance_end(words, k, units)
        if end is None:
            i += 1
            continue
        dist = tuple(words[k:end])
        has_from = end < len(words) and words[end] in ("from", "to", "of", "between")
        if has_from and words[end] in ("to", "of"):
            ws.replace(end, 1, ("from",))
        if w in ("at", "to"):  # "at a clearance of 50 cm (from X)", "to a distance of 0.5 m": SPEC 8.1's D
            if w == "to" and not has_from and not _after_approach(words, i, lex):
                i += 1
                continue
            lead = ("to",) if w == "to" else ()
            repl = (*lead, *dist) if has_from or w == "to" else (*dist, "from", "it")
            report_at_first(ws, i, end, repl, read_as)
            i += len(repl)
            continue
        if not has_from:  # "maintain a clearance of 0.3 m" after a goal: stop that far from its object
            if i == 0:
                i += 1
                continue
            if least:  # "..., maintaining a clearance of no less than 0.3 m": never nearer than that to it
                repl = ("while", "staying", "at", "least", *dist, "from", "it")
                if words[i - 1] in ("while", "whilst", "and"):
                    repl = repl[1:]
                report_at_first(ws, i, end, repl, read_as)
                i += len(repl)
                continue
            after_comma = ws.comma_at(i) or words[i - 1] in ("and", "then")
            repl = (("stop",) if after_comma else ("and", "stop")) + dist + ("from", "it")
            if words[i - 1] == "then":
                ws.replace(i - 1, 1, ("and",))
            report_at_first(ws, i, end, repl, read_as)
            i += len(repl)
            continue
        verb = _CLEARANCE_VERBS[w]
        lead = tuple(verb.split())
        if w.endswith("ing") and ws.comma_at(i) and (i == 0 or words[i - 1] not in ("while", "whilst", "and")):
            lead = ("while", *lead)
        repl = (*lead, "at", "least", *dist)
        report_at_first(ws, i, end, repl, read_as)
        i += len(repl)
        _conjoined_least(ws, i, units)


def _conjoined_least(ws, i: int, units) -> None:
    """"... at least 0.5 m from the bottle and 1 m from the fridge": the clearance holds for each
    distance of the clause ("and at least 1 m from the fridge"), never SPEC 8.1's band for the second."""
    words = working_words(ws)
    for k in range(i, min(i + 12, len(words) - 2)):
        if words[k] in ("then", "while", "but") or ws.comma_at(k) and words[k] != "and":
            return
        if words[k] == "and":
            end = distance_end(words, k + 1, units)
            if end is not None and end < len(words) and words[end] == "from":
                ws.items[k + 1:k + 1] = [(ws.items[k][0], "at"), (ws.items[k][0], "least")]
                return


def _after_approach(words: list[str], i: int, lex: Lexicon) -> bool:
    """An approach verb begins the clause that `words[i]` is in ("approach the barrel to ...")."""
    for k in range(i - 1, max(-1, i - 9), -1):
        if words[k] in ("and", "then", "but"):
            return False
        if _meaning(lex, words[k]) == "approach":
            return True
    return False


def _distance_off(ws, lex: Lexicon, read_as: list) -> None:
    """British "keep a metre off the red box", "stop about a foot off it": "D off X" is "D from X";
    "D off" at the end of a clause is "D from it"."""
    units = lex.wording().units
    i = 1
    while i < len(ws.items):
        if ws.items[i][1] != "off":
            i += 1
            continue
        words = working_words(ws)
        if words[i] == "off" and (words[i - 1] in units or (_GLUED.match(words[i - 1]) and
                                                            re.sub(r"^\d+(?:\.\d+)?", "", words[i - 1]) in units)):
            nxt = words[i + 1] if i + 1 < len(words) else ""
            ends = not nxt or ws.comma_at(i + 1) or nxt in ("and", "then", "but", "while")
            report_at_first(ws, i, i + 1, ("from", "it") if ends else ("from",), read_as)
        i += 1


def _hedged_stop(ws, lex: Lexicon, ignored: list) -> None:
    """"stop at approx. 0.5 m", "approach X to about 0.4 m": a hedge between "at" / "to" and a
    distance is dropped (reported): SPEC 8.1 reads "D from X" and "about D from X" alike."""
    units = lex.wording().units
    i = 1
    while i < len(ws.items):
        if ws.items[i][1] not in _HEDGES:
            i += 1
            continue
        words = working_words(ws)
        if words[i] in _HEDGES and words[i - 1] in ("at", "to", "of") and distance_end(words, i + 1, units):
            ignored.append((ws.items[i][0], ws.typed(i, i + 1)))
            del ws.items[i]
            continue
        i += 1


def _stop_joins(ws, lex: Lexicon) -> None:
    """"proceed to the red box; stop 40 cm from it": a "stop" clause after a comma or semicolon that
    says how far from the object just named ("it", or a distance with no landmark of its own) says
    where the goal before it ends, so it joins that stage ("and stop ..."), also in a list of stages
    (SPEC 9.4's stage lists would make it a stage of its own). "..., stop by the fridge, then ..."
    names a place of its own (SPEC 8.4's stop with a place): a stage as before."""
    from drake_dcg.language.word_classes import is_object_word as _is_object_word

    units = lex.wording().units
    for i in range(len(ws.items) - 1, 0, -1):
        if ws.items[i][1] not in _REFINES or not ws.comma_at(i) or ws.items[i - 1][1] in ("and", "then"):
            continue
        words = working_words(ws)
        e = i + 1
        while e < len(words) and not ws.comma_at(e) and words[e] not in ("and", "then", "but"):
            e += 1
        clause = words[i + 1:e]
        own_place = any(_is_object_word(w, lex) for w in clause)
        far = any(distance_end(words, k, units) for k in range(i + 1, e))
        if own_place or not (far or "it" in clause):
            continue
        src = ws.items[i][0]
        ws.items[i:i + 1] = [(src, "and"), (src, ws.items[i][1])]


def _stop_at_distance(ws, lex: Lexicon, read_as: list) -> None:
    """"stop at 0.6 m", "stop (about) 2 foot short of it", "stop 0.5 m": a stop with a distance and no
    landmark is that far from the object just named ("from it"); "stop at D from X" is "stop D from X"."""
    units = lex.wording().units
    i = 0
    while i < len(ws.items):
        if ws.items[i][1] not in _STOP_VERBS:
            i += 1
            continue
        words = working_words(ws)
        if words[i] in _STOP_VERBS:
            k = i + 1 + (1 if words[i + 1:i + 2] == ["at"] else 0)
            h = k
            while h < len(words) and words[h] in _HEDGES:
                h += 1
            end = distance_end(words, h, units)
            if end is not None and i == 0 and (end >= len(words) or words[end] in ("and", "then", "but", "short")
                                               or ws.comma_at(end)):
                end = None  # at the start no object is named before it; "stop at D from X" is read below
            if end is not None:
                nxt = words[end] if end < len(words) else ""
                typed = ws.typed(i, end + (1 if nxt == "short" else 0))
                if nxt == "short" and words[end + 1:end + 2] == ["of"]:
                    ws.replace(end, 2, ("from",))
                elif nxt == "short":
                    ws.replace(end, 1, ("from", "it"))
                elif not nxt or nxt in ("and", "then", "but") or ws.comma_at(end):
                    src = ws.items[end - 1][0]
                    ws.items[end:end] = [(src, "from"), (src, "it")]
                elif k == i + 1:
                    i += 1
                    continue
                if k > i + 1:  # "stop at 0.6 m" -> "stop 0.6 m from it"
                    del ws.items[i + 1]
                words2 = working_words(ws)
                stop = i + 1
                while stop < len(words2) and words2[stop] not in ("from", "and", "then", "but"):
                    stop += 1
                read_as.append((typed, " ".join(words2[i:min(len(words2), stop + 2)])))
        i += 1


def _distance_fragments(ws, lex: Lexicon, log) -> None:
    """"position yourself on the near side of the crate, roughly 1 m off, then touch it": a comma
    fragment that is only a distance from an object ("(about) D from it / X") says where the goal
    before it ends; it joins that goal's clause (the comma stops making it a stage of its own)."""
    units = lex.wording().units
    words = working_words(ws)
    for s in range(1, len(words)):
        if not ws.comma_at(s):
            continue
        k = s
        while k < len(words) and words[k] in _HEDGES:
            k += 1
        end = distance_end(words, k, units)
        if end is None or end >= len(words) or words[end] not in ("from", "away"):
            continue
        e = end + 1
        while e < len(words) and not ws.comma_at(e) and words[e] not in ("then", "and", "but", "while"):
            e += 1
        if any("VB" in lex.tags(w) for w in words[s:e]):
            continue
        b = s - 1  # the verb of the clause before it
        while b > 0 and not {"VB", "VBG"} & set(lex.tags(words[b])) and not ws.comma_at(b):
            b -= 1
        before = _meaning(lex, words[b]) if b >= 0 else None
        if before in ("face", "touch"):
            # "stand in front of the settee facing it, about 3 foot off": the distance says where the
            # motion before the facing ends: moved before it ("... about 3 foot from it and face it")
            frag = ws.items[s:e]
            log.append((ws.typed(s, e), " ".join(w for _, w in frag) + f" (said before '{words[b]}')"))
            del ws.items[s:e]
            verb = ws.items[b]
            base = lex.verb_base(verb[1])
            ws.items[b:b] = frag
            k = b + len(frag)
            if base and base != verb[1] and not (k > 0 and ws.items[k - 1][1] in ("and", "then")):
                ws.items[k:k + 1] = [(verb[0], "and"), (verb[0], base)]
            return
        else:
            ws.items[s] = (ws.items[s - 1][0], ws.items[s][1])  # no comma before it any more


_PUT_PARTICIPLES = frozenset({"placing", "putting", "setting", "leaving", "positioning", "depositing", "laying"})


def _placing_participle(ws, lex: Lexicon) -> None:
    """"relocate the block to the counter, placing it next to the can": a second place for the
    moved object in a participle is not read (the manipulation reader would keep only the first
    place): refused, saying how to put it, never answered without it (SPEC 9.6)."""
    from drake_dcg.language.errors import OutOfScopeError

    words = working_words(ws)
    for i in range(1, len(words) - 1):
        if words[i] in _PUT_PARTICIPLES and ws.comma_at(i) and words[i + 1] in ("it", "them", "the", "this", "that"):
            raise OutOfScopeError(ws.typed(i, len(words)), ws.items[i][0],
                                  "a second place for the object it moves, in a participle",
                                  'name one place for it (e.g. "put the block next to the can" or '
                                  '"put the block on the counter")')


def _approach_to_distance(ws, lex: Lexicon, log: RewriteLog) -> None:
    """"approach the barrel to (a distance of) 0.5 m" is "go 0.5 m from the barrel" (SPEC 8.1's "D
    from X"): the distance says how near the approach ends."""
    units = lex.wording().units
    words = working_words(ws)
    for i in range(len(words) - 4, -1, -1):
        if _meaning(lex, words[i]) != "approach":
            continue
        for t in range(i + 2, min(i + 9, len(words) - 1)):
            if words[t] in ("and", "then", "but", "while") or ws.comma_at(t):
                break
            if words[t] != "to":
                continue
            end = distance_end(words, t + 1, units)
            if end is None:
                break
            if end < len(words) and not (ws.comma_at(end) or words[end] in ("and", "then", "but", "while")):
                break
            np, dist = words[i + 1:t], words[t + 1:end]
            src = ws.items[i][0]
            typed = ws.typed(i, end)
            ws.items[i:end] = [(src, w) for w in ("go", *dist, "from", *np)]
            log.append((typed, " ".join(("go", *dist, "from", *np))))
            break
        words = working_words(ws)


_THOSE = (("anything", "else"), ("anything",), ("any", "objects"), ("any", "object"), ("any", "of", "it"),
          ("either", "object"), ("either", "of", "them"), ("either", "one"), ("any", "of", "them"),
          ("either",), ("both", "objects"), ("them",))
_EVERY = frozenset({"anything", "any"})  # every object: no object named before is needed


_KEEP_HOLDING = (("put", "it", "anywhere"), ("put", "it", "down"), ("put", "it", "down", "anywhere"),
                 ("place", "it", "anywhere"), ("set", "it", "down"), ("drop", "it"), ("let", "go"),
                 ("let", "go", "of", "it"), ("release", "it"))


def _keep_holding(ws, lex: Lexicon, ignored: list) -> None:
    """"pick up the can and hold it; do not put it anywhere": after a pick-up, not putting it down is
    what holding it already means (SPEC 9.8's holding at the end); skipped and reported. Without a
    pick-up or hold before it, the negation is left to the parser."""
    words = working_words(ws)
    for i in range(1, len(words) - 1):
        neg = 2 if tuple(words[i:i + 2]) in (("do", "not"), ("do", "n't")) else 1 if words[i] == "never" else 0
        if not neg:
            continue
        p = next((p for p in sorted(_KEEP_HOLDING, key=len, reverse=True)
                  if tuple(words[i + neg:i + neg + len(p)]) == p), None)
        if p is None:
            continue
        end = i + neg + len(p)
        if end < len(words) and not (ws.comma_at(end) or words[end] in ("and", "then", "but")):
            continue
        if not any(w in ("pick", "grab", "hold", "take", "lift", "retrieve", "grasp") for w in words[:i]):
            continue
        start = i - 1 if words[i - 1] in ("and", "but") else i
        ignored.append((ws.items[start][0], ws.typed(start, end)))
        del ws.items[start:end]
        return


def _negated_touch_of_those(ws, lex: Lexicon, ignored: list) -> None:
    """"relocate between the red box and the blue crate; do not contact either object": not touching
    objects already named is SPEC 8.4's "don't touch X", the implicit contact constraints and nothing
    more; the clause is skipped and reported (its objects are used by the phrase that named them)."""
    from drake_dcg.language.word_classes import is_goal_free, is_object_word as _is_object_word

    words = working_words(ws)
    for i in range(1, len(words) - 2):
        neg = 2 if tuple(words[i:i + 2]) in (("do", "not"), ("do", "n't")) else 1 if words[i] == "never" else 0
        if not neg:
            continue
        v = i + neg
        if v >= len(words) or _meaning(lex, words[v]) != "touch":
            continue
        those = next((p for p in _THOSE if tuple(words[v + 1:v + 1 + len(p)]) == p), None)
        if those is None:
            continue
        end = v + 1 + len(those)
        rest = words[end:]
        if rest and not (ws.comma_at(end) or rest[0] in ("and", "then", "but")
                         or all(is_goal_free(w, lex) for w in rest)):
            continue
        if those[0] not in _EVERY and sum(_is_object_word(w, lex) for w in words[:i]) < 2:
            continue  # nothing before it for "either" / "them" to stand for: left to the parser to refuse
        start = i - 1 if words[i - 1] in ("and", "but") else i
        ignored.append((ws.items[start][0], ws.typed(start, end)))
        del ws.items[start:end]
        return
