"""Technicians', nurses' and developers' notation, read as the words the grammar takes (issue 21).

SPEC 9.4 lets the team add the forms fresh probes show; SPEC 9.5 makes typing abbreviations
lexicon entries. People who write tickets, charts and shell commands type "go to sink -> fridge
-> then black counter", "touch red box w/ gripper", "face chair; touch it", "yellow block ->
shelf, avoid chair", "red cup on floor". Each rule below is a construction over tokens and word
classes (never a sentence), run by the normaliser (language.normalize.read_request) right after
the register forms, on its working words (a normalize._Words, whose typed gaps still show the
";" and the "-" of "->"):

- stage markers of notation: an arrow ("->", "-->", "=>", "→") between two steps is "then"
  (SPEC 8.2); an arrow right before a stage marker ("-> then") adds nothing; a shell "&&" is
  "then"; a ";" before a verb of a goal ("touch red chair; face fridge") is "then" (a ";" before
  "stop", "keep", "do not" ... is left to the register forms: it refines the step before it);
- SPEC 9.4's "once you get there, Y" for a pair: "go to X -> touch it" (one arrow, a motion,
  then a verb that keeps the robot at the place just named) joins X's stage ("and");
- an arrow from a bare object phrase naming a thing the gripper can take to a bare surface is
  moving it there (SPEC 9.8: "move X to Y"); to a bare object that is no surface it is unclear
  (going to one, then the other, or moving one next to the other) and exits 2 naming the arrow;
- a closing avoidance after an arrow route ("a -> b -> c, avoid the cones") holds over the whole
  route, as SPEC 8.4's negated place after the stages does: read "and do not go near X";
- verbless placing: a clause that opens with such a thing, then "to" / "onto" / "on (the) floor"
  and a place, is putting it there ("red cup on floor", "yellow block to floor near red box");
  "X on Y" with Y an object (typed without an article, as notation does) is tried by the front
  end only after "go to X on Y" (a describing place) fails (`placing_reading`);
- abbreviations: "goto" -> "go to"; "b/4" -> "before" (the lexicon has "b4"); "dist D from X" -> "D from X" (a number still needs its
  unit, SPEC 8.1); "start pos" -> "start"; "obj(s)" -> "object(s)"; "L" / "R" before "of",
  "side" or an object word -> "left" / "right"; "with gripper" -> "with your gripper" (a robot
  part after "with" and no determiner); "cone x2" (a bare noun) -> "both cones" (SPEC 8.4's
  stated count; "touch the crate x2", a repetition, is left as typed and refused);
- "(robot pov)", "from your pov", "(robot's point of view)" -> "as you see it" (SPEC 9.1's side as
  the robot sees it); a step that opens with "left of" / "right of" X is the place "the left of X";
- a comparison sign alone before a distance: "stay > 1 m from X" -> "more than", ">=" -> "at
  least", "go < 2 m from X" -> "less than" (not after stay / keep, whose "at most" reading is no
  path requirement yet: left as typed, refused naming the sign);
- an arrow after "move / put <a thing>" that says no place gives the place ("move the cup ->
  shelf" -> "move the cup to shelf");
- scene names typed as the scene writes them ("white_chair_2", "white_chair" beside it), whose
  words alone would not pick them, are read by `typed_names` (run by the front end, which has
  the scene) as a description that picks that object alone; the answer must use it.

Never silent (SPEC 9.6): every rewrite is a reading in `read_as` (stderr "read '->' as 'then'",
`corrections` in --json), every dropped mark is listed in `ignored`; no object phrase or
distance is removed, so SPEC 9.6's check still sees every one.
"""
from __future__ import annotations

import re

from drake_dcg.language.errors import InstructionError
from drake_dcg.language.rewrite_log import RewriteLog, working_words
from drake_dcg.language.word_classes import is_object_word
from drake_dcg.lexicon import Lexicon

# what an arrow typed between two steps tokenizes to ("->" and "-->" leave ">")
ARROWS = frozenset({">", "=>", "==>", ">>", "→", "⇒", "⟶", "➔", "➜", "➡"})
_SHELL_AND = frozenset({"&&"})
# the gripper's opening on the larger robot (SPEC 9.8: 0.14 m) and its clearance
_OPENING_M, _CLEARANCE_M = 0.14, 0.02
_BLOCK_WORDS = frozenset({"block", "cube", "brick", "blocks", "cubes", "bricks"})  # SPEC 9.8's block words
_SURFACE_TYPES = frozenset({"table", "shelf", "box", "block"})  # scene.schema.SURFACE_TYPES
_FLOOR = "floor"
_DETERMINERS = frozenset({"the", "a", "an", "this", "that", "your", "my", "both", "all", "each", "every"})
_PRONOUNS = frozenset({"it", "there", "that", "them"})
_MANIPULATION_VERBS = frozenset({"pick", "grab", "take", "put", "place", "move", "bring", "carry", "lift",
                                 "stack", "set", "drop", "get", "fetch", "grasp", "hold", "pop", "stick"})
# courtesy the lexicon does not list: never a word of an object phrase ("please take red cup to counter"
# was read as the object "please take red cup" put on the counter)
_COURTESY = frozenset({"please", "pls", "plz", "kindly", "just"})
_GOAL_MEANINGS = frozenset({"go", "face", "touch", "approach", "put"})
# a ";" before these refines the step before it (register_forms: "; stop at 40 cm", "; do not ...")
_REFINING = frozenset({"stop", "halt", "stay", "keep", "remain", "maintain", "ensure", "do", "don't", "never",
                       "avoid", "not", "without", "while", "then", "and", "but", "so", "because", "i", "it"})
_KEEPS_THERE = frozenset({"face", "touch", "approach"})  # SPEC 9.4: Y keeps the robot at X
_AVOIDING = (("while", "staying", "away", "from"), ("while", "keeping", "away", "from"), ("while", "avoiding"),
             ("stay", "away", "from"), ("keep", "away", "from"), ("staying", "away", "from"),
             ("keeping", "away", "from"), ("keep", "clear", "of"), ("stay", "clear", "of"), ("avoiding",),
             ("avoid",))
_NOT_NEAR = ("and", "do", "not", "go", "near")
_TIMES = re.compile(r"^x([2-5])$")


class UnclearNotationError(InstructionError):
    """An arrow (or other mark) whose meaning the words around it do not settle (exit 2, named)."""


# --------------------------------------------------------------------------- word classes

def _graspable_nouns(lex: Lexicon) -> frozenset[str]:
    """Nouns of things the gripper can take by their type's default size (SPEC 9.8: the smaller
    horizontal extent + 0.02 m <= 0.14 m), and SPEC 9.8's block words. The scene decides in the
    end: a noun read here that names something too big is refused by the manipulation reader."""
    words = set(_BLOCK_WORDS)
    for t in lex.types.values():
        if t.size and min(t.size[0], t.size[1]) + _CLEARANCE_M <= _OPENING_M:
            words.update(t.words)
    singular = lex.plurals()
    words.update(p for p, s in singular.items() if s in words)
    return frozenset(words)


def _is_surface(word: str, lex: Lexicon) -> bool:
    return word == _FLOOR or lex.type_of_noun(word) in _SURFACE_TYPES or word in _BLOCK_WORDS


def _describes(word: str, lex: Lexicon) -> bool:
    """A word that can stand inside an object phrase before its noun: a colour, a size, or a word
    the lexicon lacks (a word of a scene name: "wood" of wood_table, which the front end reads)."""
    return word in lex.colors or lex.adjective(word) is not None or \
        (word.isalpha() and not lex.is_known(word) and word not in ARROWS
         and word not in _MANIPULATION_VERBS and word not in _COURTESY)


def _np_end(words: list[str], i: int, lex: Lexicon) -> int | None:
    """The index after the object phrase that starts at words[i] (a determiner, describing words,
    nouns, a name's trailing number: "the white chair 2"), or None when none starts there."""
    k = i
    while k < len(words) and words[k] in _DETERMINERS:
        k += 1
    start = k
    last_noun = None
    while k < len(words):
        w = words[k]
        if (is_object_word(w, lex) and not lex.robot_part(w)) or w == _FLOOR:
            last_noun = k
        elif not _describes(w, lex):
            break
        k += 1
    if last_noun is None or last_noun < start:
        return None
    end = last_noun + 1
    if end < len(words) and words[end].isdigit():  # "white_chair_2"
        end += 1
    return end


def _head(words: list[str], i: int, end: int, lex: Lexicon) -> str:
    return next(w for w in reversed(words[i:end]) if is_object_word(w, lex) or w == _FLOOR)


def _is_verb(word: str, lex: Lexicon) -> bool:
    return any(t.startswith("VB") for t in lex.tags(word)) or word in _MANIPULATION_VERBS


def _meaning(words: list[str], i: int, lex: Lexicon) -> str | None:
    if i >= len(words):
        return None
    if words[i] in _MANIPULATION_VERBS and lex.verb_meaning_in(words[i], words[i + 1:i + 3]) is None:
        return "put"
    return lex.verb_meaning_in(words[i], words[i + 1:i + 3])


# --------------------------------------------------------------------------- reporting

def _typed_mark(ws, i: int) -> str:
    """Working token i as typed, with the "-" / "=" the tokenizer left in the gap before it ("->")."""
    src = ws.items[i][0]
    tok = ws.typed(i, i + 1)
    if src < 0:
        return tok
    gap = ws.instruction[ws.spans[src - 1][1] if src else 0:ws.spans[src][0]]
    lead = re.search(r"[-=]*$", gap).group(0)
    return lead + tok


# --------------------------------------------------------------------------- the rules

def reword(ws, lex: Lexicon, ignored: list, read_as: list) -> None:
    """Apply the notation rules to the normaliser's working words `ws` in place; each rewrite is
    appended to `read_as` as (typed, read), each dropped mark to `ignored` as (position, text).
    Raises UnclearNotationError for an arrow whose two readings differ."""
    log = RewriteLog(read_as, ignored, ws)
    _abbreviations(ws, lex, log)
    _point_of_view(ws, log)
    _bare_sides(ws, lex, log)
    _part_article(ws, lex, log)
    _counted_nouns(ws, lex, log)
    _comparisons(ws, log)
    _shell_and(ws, log)
    _semicolon_steps(ws, lex, log)
    _arrows(ws, lex, log)
    _verbless_placing(ws, lex, log)


def _abbreviations(ws, lex: Lexicon, log: RewriteLog) -> None:
    """goto, dist, start pos, obj(s), L / R (see the module's docstring)."""
    i = 0
    while i < len(ws.items):
        words = working_words(ws)
        w = words[i]
        nxt = words[i + 1] if i + 1 < len(words) else ""
        if w == "goto":
            log.read(ws.typed(i, i + 1), "go to")
            ws.replace(i, 1, ("go", "to"))
        elif w == "b" and words[i + 1:i + 3] in (["/", "4"], ["/", "for"]):  # "b/4": the lexicon's "b4"
            if words[i + 2] == "for" and ("4", "for") in log.read_as:
                log.read_as.remove(("4", "for"))  # the texting "4" was this abbreviation's, not "for"
            log.read(ws.typed(i, i + 3), "before")
            ws.replace(i, 3, ("before",))
        elif w == "dist" and re.match(r"^\d+(?:\.\d+)?[^\W\d_]*$", nxt):
            log.drop(i, ws.typed(i, i + 1))  # "dist 0.5 m from X" is "0.5 m from X"
            del ws.items[i]
            continue
        elif w in ("pos", "position", "posn") and i > 0 and words[i - 1] in ("start", "starting"):
            log.read(ws.typed(i - 1, i + 1), "start")
            ws.replace(i - 1, 2, ("start",))
            continue
        elif w in ("obj", "objs") and i > 0:
            read = "object" if w == "obj" else "objects"
            log.read(ws.typed(i, i + 1), read)
            ws.replace(i, 1, (read,))
        elif w in ("l", "r") and (nxt in ("of", "side", "hand") or (nxt and is_object_word(nxt, lex))
                                  or nxt in lex.colors):
            read = "left" if w == "l" else "right"
            log.read(ws.typed(i, i + 1), read)
            ws.replace(i, 1, (read,))
        i += 1


_POV_OWNERS = (("robot", "'s"), ("the", "robot", "'s"), ("robot",), ("your",), ("ur",), ("you",), ("the", "robot"))
_POV_NOUNS = (("pov",), ("point", "of", "view"))
_AS_SEEN = ("as", "you", "see", "it")


def _point_of_view(ws, log: RewriteLog) -> None:
    """"behind the crate (robot pov)", "left of X from your pov": SPEC 9.1's side as the robot sees it
    ("as you see it", the register forms' reading of "as seen from your position")."""
    i = 0
    while i < len(ws.items):
        words = working_words(ws)
        k = i + 1 if words[i] in ("from", "in") else i
        owner = next((p for p in _POV_OWNERS if tuple(words[k:k + len(p)]) == p), None)
        noun = None if owner is None else next(
            (p for p in _POV_NOUNS if tuple(words[k + len(owner):k + len(owner) + len(p)]) == p), None)
        if noun is None:
            i += 1
            continue
        end = k + len(owner) + len(noun)
        log.read(ws.typed(i, end), " ".join(_AS_SEEN))
        ws.replace(i, end - i, _AS_SEEN)
        i += len(_AS_SEEN)


# "front of the couch" is left as typed: whether the robot then faces a fronted object is not settled
_SIDES = frozenset({"left", "right"})


def _bare_sides(ws, lex: Lexicon, log: RewriteLog) -> None:
    """"left of red_box", "right of the crate": a step that opens with a side and "of" is the place "the
    left of X", so SPEC 9.4's verbless reading makes it "go to the left of X"."""
    stage = lex.function_words("stage_adverbs")
    for i in range(len(ws.items) - 2, -1, -1):
        words = working_words(ws)
        if words[i] in _SIDES and words[i + 1] == "of" and (i == 0 or words[i - 1] in stage or words[i - 1] in ARROWS):
            log.read(ws.typed(i, i + 2), f"the {words[i]} of")
            ws.items.insert(i, (-1, "the"))


def _part_article(ws, lex: Lexicon, log: RewriteLog) -> None:
    """"touch it with gripper" (also from "w/ gripper"): "with your gripper" (SPEC 8.4's missing
    article, before a robot part)."""
    for i in range(len(ws.items) - 1, 0, -1):
        words = working_words(ws)
        if words[i - 1] in ("with", "using") and lex.robot_part(words[i]) and words[i] not in ("robot", "yourself"):
            log.read(ws.typed(i - 1, i + 1), f"{words[i - 1]} your {words[i]}")
            ws.items.insert(i, (-1, "your"))


def _counted_nouns(ws, lex: Lexicon, log: RewriteLog) -> None:
    """"avoid cone x2": a bare noun counted with "xN" is "the N cones" (SPEC 8.4: a stated count
    must match the scene). After a determiner or a pronoun ("touch the crate x2") it is a
    repetition, not modelled: left as typed, so the parser refuses "x2" by name."""
    plural_of = {s: p for p, s in lex.plurals().items()}
    counts = {n: w for w, n in lex.counts().items() if w != "both"}
    for i in range(len(ws.items) - 1, 0, -1):
        words = working_words(ws)
        m = _TIMES.match(words[i])
        noun = words[i - 1]
        if m is None or not is_object_word(noun, lex) or int(m.group(1)) not in counts:
            continue
        a = i - 1
        while a > 0 and _describes(words[a - 1], lex):
            a -= 1
        if a > 0 and words[a - 1] in _DETERMINERS | _PRONOUNS:
            continue
        plural = plural_of.get(noun, noun)
        read = ("the", counts[int(m.group(1))], *words[a:i - 1], plural)
        log.read(ws.typed(a, i + 1), " ".join(read))
        ws.replace(a, i + 1 - a, read)


_COMPARED = {">": ("more", "than"), "<": ("less", "than"), ">=": ("at", "least"), "<=": ("at", "most"),
             "≥": ("at", "least"), "≤": ("at", "most")}
_STAY = frozenset({"stay", "keep", "staying", "keeping", "remain", "remaining"})
_NUMBER_START = re.compile(r"^\.?\d")


def _comparisons(ws, log: RewriteLog) -> None:
    """"stay > 1 m from X", "keep <=0.5m from it": a comparison sign typed alone before a number is
    SPEC 8.1's "more than" / "less than" / "at least" / "at most" (an arrow "->" has its "-")."""
    for i in range(len(ws.items) - 2, -1, -1):
        w = ws.items[i][1]
        if w in _COMPARED and _NUMBER_START.match(ws.items[i + 1][1]) and _typed_mark(ws, i) == w:
            if _COMPARED[w][0] in ("less", "at") and _COMPARED[w][1] != "least" and \
                    _STAY.intersection(x for _, x in ws.items[max(0, i - 2):i]):
                continue  # "stay < 1 m from X": the product's "stay at most D" is no path requirement yet
            log.read(w, " ".join(_COMPARED[w]))
            ws.replace(i, 1, _COMPARED[w])


def _shell_and(ws, log: RewriteLog) -> None:
    """"touch small box && touch big box": a shell's "&&" runs the second after the first: "then"."""
    for i, (_, w) in enumerate(list(ws.items)):
        if w in _SHELL_AND:
            log.read(ws.typed(i, i + 1), "then")
            ws.replace(i, 1, ("then",))


def _semicolon_steps(ws, lex: Lexicon, log: RewriteLog) -> None:
    """"touch red chair; face fridge": a ";" before a verb of a new goal is "then"."""
    for i in range(len(ws.items) - 1, 0, -1):
        src = ws.items[i][0]
        if src <= 0 or ";" not in ws.instruction[ws.spans[src - 1][1]:ws.spans[src][0]]:
            continue
        words = working_words(ws)
        typed = ws.instruction[ws.spans[src][0]:ws.spans[src][1]].lower()  # before the register forms' rewrites
        if words[i] in _REFINING or typed in _REFINING or _meaning(words, i, lex) not in _GOAL_MEANINGS:
            continue
        start = _clause_start(ws, words, i, lex)
        if _stays_there(words, start, i, lex):
            continue  # "go to X; face it": SPEC 9.4's "once you get there" (the ";" joins as a comma does)
        log.read(";", "then")
        ws.items.insert(i, (-1, "then"))


def _clause_start(ws, words: list[str], i: int, lex: Lexicon) -> int:
    """Where the step that ends before words[i] begins (after an arrow, a stage marker or a comma)."""
    stage = lex.function_words("stage_adverbs")
    k = i
    while k > 0 and words[k - 1] not in ARROWS and words[k - 1] not in stage and not ws.comma_at(k):
        k -= 1
    return k


def _arrows(ws, lex: Lexicon, log: RewriteLog) -> None:
    """Arrows between steps (see the module's docstring)."""
    words = working_words(ws)
    at = [i for i, w in enumerate(words) if w in ARROWS]
    if not at:
        return
    stage = lex.function_words("stage_adverbs")
    graspable = _graspable_nouns(lex)
    steps = 0
    for i in reversed(at):
        words = working_words(ws)
        typed = _typed_mark(ws, i)
        if i == 0 or i == len(words) - 1:
            raise UnclearNotationError(f"'{typed}' (word {i + 1}) has no step on one side: write the steps on "
                                       f"both sides of it (\"go to the sink -> the fridge\")")
        nxt = words[i + 1]
        if nxt in stage or (nxt == "and" and words[i + 2:i + 3] and words[i + 2] in stage):
            log.drop(i, typed)  # "-> then": the stage marker says it
            del ws.items[i]
            steps += 1
            continue
        start = _clause_start(ws, words, i, lex)
        left_end = _np_end(words, start, lex)
        right_end = _np_end(words, i + 1, lex)
        left_bare = left_end == i
        right_bare = right_end is not None and (right_end == len(words) or words[right_end] in ARROWS
                                               or words[right_end] in stage or ws.comma_at(right_end)
                                               or _avoiding_at(words, right_end) is not None)
        if left_bare and _head(words, start, i, lex) in graspable:
            if right_bare and _is_surface(_head(words, i + 1, right_end, lex), lex):
                read = ("move", *words[start:i], "to", *words[i + 1:right_end])
                log.read(ws.typed(start, right_end), " ".join(read))
                ws.replace(i, 1, ("to",))
                # "a -> b, c -> d": a comma between two steps of the notation is "then"
                between_steps = bool(start) and ws.comma_at(start)
                if between_steps:
                    log.read(",", "then")
                ws.items[start:start] = [(-1, "then"), (-1, "move")] if between_steps else [(-1, "move")]
                continue
            if right_bare or words[i + 1] in ("on", "onto", "to", "next", "near", "by", "beside", "behind",
                                              "left", "right", "in", "between"):
                left, right = ws.typed(start, i), ws.typed(i + 1, right_end or i + 2)
                raise UnclearNotationError(
                    f"'{typed}' between '{left}' and '{right}' is unclear: it may mean moving {left} there or "
                    f"going to {left}, then to {right}; say \"move {left} next to {right}\" (or \"on {right}\") "
                    f"or \"go to {left}, then to {right}\"")
        carried = _carried(words, start, i, lex, graspable)
        if carried is not None and right_bare:
            into = "on" if carried in _PUT_VERBS else "to"
            if into == "to" or _is_surface(_head(words, i + 1, right_end, lex), lex):
                log.read(typed, into)  # "move the cup -> shelf": SPEC 9.8's "move X to Y"
                ws.replace(i, 1, (into,))
                continue
        if len(at) == 1 and _stays_there(words, start, i + 1, lex):
            log.read(typed, "and")  # SPEC 9.4: "once you get there, touch it" joins X's stage
            ws.replace(i, 1, ("and",))
            continue
        log.read(typed, "then")
        ws.replace(i, 1, ("then",))
        steps += 1
    if steps:
        _route_avoidance(ws, lex, log)


_MOVE_VERBS = frozenset({"move", "bring", "carry", "take"})
_PUT_VERBS = frozenset({"put", "place", "set", "stack", "drop"})


def _carried(words: list[str], start: int, i: int, lex: Lexicon, graspable) -> str | None:
    """The verb of a step "move / put <a thing the gripper takes>" that says no place yet (the arrow
    after it gives the place), else None."""
    if start >= i or words[start] not in _MOVE_VERBS | _PUT_VERBS:
        return None
    end = _np_end(words, start + 1, lex)
    return words[start] if end == i and _head(words, start + 1, i, lex) in graspable else None


def _stays_there(words: list[str], start: int, i: int, lex: Lexicon) -> bool:
    """The step at `start` is a motion and the one at `i` a verb that keeps the robot at the place just
    named, of "it" / "there" / "that" (SPEC 9.4: "when you get there, face it" joins X's stage)."""
    return _meaning(words, start, lex) == "go" and _meaning(words, i, lex) in _KEEPS_THERE \
        and any(w in _PRONOUNS for w in words[i + 1:i + 3])


def _avoiding_at(words: list[str], i: int) -> tuple[str, ...] | None:
    k = i + 1 if i < len(words) and words[i] in ("and", "but") else i
    return next((p for p in _AVOIDING if tuple(words[k:k + len(p)]) == p), None)


def _route_avoidance(ws, lex: Lexicon, log: RewriteLog) -> None:
    """"ball -> barrel -> crate, avoid cones": an avoidance closing an arrow route is kept along the
    whole route (SPEC 8.4: a negated place after the stages holds over every stage's path)."""
    words = working_words(ws)
    stage = lex.function_words("stage_adverbs")
    last = max((i for i, w in enumerate(words) if w in stage), default=None)
    if last is None:
        return
    for k in range(last + 1, len(words)):
        phrase = _avoiding_at(words, k)
        if phrase is None or (k > 0 and words[k - 1] in ("and", "but")):
            continue
        n = len(phrase) + (1 if words[k] in ("and", "but") else 0)
        end = _np_end(words, k + n, lex)
        if end != len(words):
            return
        log.read(ws.typed(k, k + n), " ".join(_NOT_NEAR[1:]))
        ws.replace(k, n, _NOT_NEAR)
        return


def _verbless_placing(ws, lex: Lexicon, log: RewriteLog) -> None:
    """"red cup on floor", "yellow block to floor near red box", "green can onto the shelf": a clause
    that opens with a thing the gripper can take and goes on with "to" / "onto" / "on (the) floor"
    is putting it there (SPEC 9.8); "X to Y" with Y no surface is moving X next to Y."""
    stage = lex.function_words("stage_adverbs")
    graspable = _graspable_nouns(lex)
    i = 0
    while i < len(ws.items):
        words = working_words(ws)
        opens = i == 0 or (words[i - 1] in stage or (ws.comma_at(i) and words[i - 1] != "and")) \
            and not _is_verb(words[i - 1], lex)
        end = _np_end(words, i, lex) if opens and not _is_verb(words[i], lex) else None
        if end is None or end >= len(words) - 1 or _head(words, i, end, lex) not in graspable:
            i += 1
            continue
        prep = words[end]
        on_top = tuple(words[end:end + 3]) == ("on", "top", "of")  # never a describing place here
        after = end + (3 if on_top else 1)
        k = after + (1 if after < len(words) and words[after] == "the" else 0)
        onto_floor = prep == "on" and k < len(words) and words[k] == _FLOOR
        if prep in ("to", "onto") or onto_floor or on_top:
            place_end = _np_end(words, after, lex)
            surface = place_end is not None and _is_surface(_head(words, after, place_end, lex), lex)
            verb, prep_read = ("put", "on") if (surface or prep == "onto" or onto_floor or on_top) else ("move", "to")
            prep_read = ("on", "top", "of") if on_top else (prep_read,)
            rest_end = next((j for j in range(after, len(words)) if words[j] in stage), len(words))
            if any(_is_verb(w, lex) for w in words[after:rest_end]):
                i += 1  # "that yellow block on the floor, put it on the shelf": it introduces the block (8.4)
                continue
            read = (verb, *words[i:end], *prep_read, *words[after:rest_end])
            log.read(ws.typed(i, rest_end), " ".join(read))
            ws.replace(end, after - end, prep_read)
            ws.items.insert(i, (-1, verb))
            i = end + 2
            continue
        i += 1


def placing_reading(words: tuple[str, ...], lex: Lexicon) -> tuple[str, ...] | None:
    """"yellow block on blue block", "blue block on top of yellow block": the words with "put" before
    them when they are a thing the gripper can take followed by "on" / "on top of" and an object,
    else None. The front end tries it only after the "go to" reading (a describing place: "the cup
    on the table") fails, so a phrase that describes keeps its SPEC 9.4 meaning."""
    if not words or _is_verb(words[0], lex) or words[0] in _DETERMINERS:
        return None  # notation drops the article; "the block on the counter" stays a place (refused)
    end = _np_end(list(words), 0, lex)
    if end is None or end >= len(words) - 1 or _head(list(words), 0, end, lex) not in _graspable_nouns(lex):
        return None
    rest = words[end:]
    if any(_is_verb(w, lex) for w in rest):
        return None  # a verb of its own: the phrase introduces the thing (SPEC 8.4), it is no request
    if rest[:3] == ("on", "top", "of") or rest[:1] in (("on",), ("onto",)):
        return ("put", *words)
    return None


def typed_names(instruction: str, world, lex: Lexicon) -> tuple[str, list[tuple[str, str, str]]]:
    """Scene names typed as they are written ("white_chair_2", "white_chair" beside it), whose words
    alone would not pick them ("2" reads as a distance without its unit, "white chair" fits both
    chairs), replaced by a description that picks that object alone in the scene (naming.py, what
    `drake-dcg scene` says each object can be called). Returns the text and (typed, read, object)
    for each replacement; the front end checks that the answer uses each object (SPEC 9.6)."""
    from drake_dcg.naming import ways_to_call

    named = [n for n in world.names if "_" in n and re.search(rf"(?i)(?<![\w]){re.escape(n)}(?![\w])", instruction)]
    if not named:
        return instruction, []
    called = ways_to_call(world, lex)
    out, reads = instruction, []
    for n in sorted(named, key=len, reverse=True):
        parts = n.split("_")
        crowded = any(o != n and o.startswith(n + "_") for o in world.names)
        if not (crowded or any(p.isdigit() for p in parts)) or not called.get(n):
            continue
        read = called[n][0]
        pattern = re.compile(rf"(?i)(?<![\w])(?:(the|a|an)\s+)?{re.escape(n)}(?![\w])")
        typed = pattern.search(out).group(0)
        out = pattern.sub(read, out)
        reads.append((typed, read, n))
    return out, reads
