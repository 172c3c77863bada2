"""Indian English, Australian and Mandarin- and French-L1 wording, read as the plain phrase it means.

SPEC 9.4: learners' English is read as meant where the meaning is clear, and "the team adds the
ones fresh probes show" (issue 21; the s3_indian, s3_mandarin, s3_aussie and s3_french probe
sets). Each rule is a construction or a word class, never a sentence:

- emphatic particles: "only" / "itself" after a place word (here, there, the start), a pronoun or
  a time word (then, now, first), and "itself" after a noun naming an object, where the clause
  ends or a verb follows ("stop there only", "come back here itself", "then only go to X", "on
  the yellow block itself") add no goal: dropped, listed in `ignored`. Elsewhere "only" keeps
  its meaning and is refused as a word the lexicon lacks ("touch only the red cup", "the red box
  only"): a restriction is never silently widened;
- framing that asks, also inside the instruction after a stage marker: "please help me (to) X",
  "i want (you) (to) X", "reckon you could X" when X starts with a verb the robot does; "..., can?"
  as a closing tag; "you are going to X and touching it" (a progressive request) -> "go to X and
  touch it". Absorbed like SPEC 8.4's courtesy (not listed);
- L1 verbs (the lexicon's `regional.rewrites`: "revert back to" -> "go back to", "duck over to"
  -> "go over to", "no need (to) move" -> "don't move", "turn face to" -> "face", ...; each one
  reported as a reading);
- placing verbs: "keep / pose / chuck X on Y" -> "put X on Y" when X names an object and Y a
  surface phrase (Indian "keep", French "poser", Australian "chuck"); "chuck" anywhere else stays
  throwing, which SPEC 9.4 refuses naming the verb; "put X to Y" with Y a surface -> "put X on Y"
  (Mandarin L1);
- French articles before a noun: "le frigo", "la table", "l'évier" -> "the ..." (reported);
- topic first (Mandarin L1): "red cup, put it to shelf", "green box, go to there" -> the
  pronoun (or "there") replaced by the topic; "the blue block, put on top of X" and "yellow
  block (also) put on X" -> the verb first; "X and Y both avoid" -> "avoid X and Y";
- "prepone X, first A then B": the ordering is the stated one, so the "prepone X" clause adds
  nothing (ignored; only when each object it names is named again after it);
- "(kindly) do it carefully": the manner is read (SPEC 9.4), "do it" adds nothing (ignored);
- distances and clearances: "half metre", "D (distance) minimum" -> "at least D"; "keep away
  from X, one metre minimum" and "keep away X 30 centimeter" -> "keep at least D away from X";
  a closing "..., keep D" / "..., at D" / "..., stay at D of it" -> the goal's distance; French
  "go at D of X" -> "go D from X" (`learner_forms.distance_of`, after its decimal comma);
- negations: "..., don't pick it up" where nothing else moves an object adds nothing (ignored);
  "X and Y, don't touch it" joins like "but".

docs/semantics.md ("l1: regional and L1 forms") lists every form with the probe family that
showed it and what stays refused.

Run by language.register_forms.reword (before framing, reasons and stage lists) on the
normaliser's working words, so a comma typed is still seen; every rewrite is reported as a
reading and every word dropped as ignored (SPEC 9.4: said so). A form outside these rules is
left as typed and refused as before (SPEC 9.5).
"""
from __future__ import annotations

from dataclasses import dataclass

from drake_dcg.language.rewrite_log import (drop_phrases, once_per_lexicon, phrase_tables, report, rewrite_phrases,
                                            typed_gap_after, working_words)
from drake_dcg.language.word_classes import by_first, is_goal_free, is_object_word
from drake_dcg.lexicon import Lexicon

_EMPHATICS = frozenset({"only", "itself"})
_PLACE_WORDS = frozenset({"here", "there", "start", "point", "position", "place", "location", "spot"})
_TIME_WORDS = frozenset({"then", "now", "first", "later", "finally", "afterwards", "lastly", "today"})
_PRONOUNS = frozenset({"it", "them", "that", "this", "yourself"})
_CLAUSE_WORDS = frozenset({"and", "then", "but", "do", "dont", "not", "never", "while", "without", "finally",
                           "after", "before", "so", "because"})
_DETERMINERS = frozenset({"the", "a", "an", "this", "that", "your", "its"})
_PLACING = frozenset({"keep", "keeping", "pose", "posing", "chuck", "chucking"})
_PUT_FORM = {"keep": "put", "pose": "put", "chuck": "put", "keeping": "putting", "posing": "putting",
             "chucking": "putting"}
_ON = (("on", "top", "of"), ("onto",), ("on",))
_PUT_VERBS = frozenset({"put", "place", "set", "stack", "lay", "drop", "leave"})
_TOPIC_COURTESY = frozenset({"please", "pls", "plz", "kindly"})  # between a topic and its verb
_TOPIC_VERBS = frozenset({"put", "place", "set", "stack", "lay", "drop", "leave", "pick", "take", "grab",
                          "touch", "tap", "face", "move", "bring", "carry", "hold", "go"})
# "avoid" is left out: "X and Y both avoid" was meant as "don't hit them" (s3_mandarin), which SPEC's
# "avoid X" (a clearance all along the path) is not; it stays refused
_FRENCH_ARTICLES = frozenset({"le", "la", "les"})
_BOUNDARY = frozenset({"and", "then", "but", "finally", "lastly"})
# particles that open an instruction ("righto. pick up the cup", "ok la, now ..."): absorbed there like
# SPEC 8.4's leading courtesy ("ok", "alright"); elsewhere the parser skips them and reports each one
_LEADING_PARTICLES = frozenset({"righto", "yaar", "ji", "la", "lah", "mate", "ok", "okay", "alright", "so"})
_POSE_PLACES = frozenset({"at", "near", "next", "beside", "behind", "in", "to", "by", "close"})
_SENTENCE_MARKS = ",;.:!?"


@dataclass(frozen=True)
class _Tables:
    rewrites: tuple[tuple[tuple[str, ...], tuple[str, ...]], ...]
    framing: tuple[tuple[str, ...], ...]
    skips: tuple[tuple[str, ...], ...]


_TABLES: dict[str, _Tables] = {}


def _tables(lex: Lexicon) -> _Tables:
    """The lexicon's `regional` section, longest phrase first (once per lexicon)."""
    return once_per_lexicon(_TABLES, lex, _read_tables)


def _read_tables(lex: Lexicon) -> _Tables:
    rewrites, lists = phrase_tables(lex, "regional", lists=("framing", "skips"))
    return _Tables(rewrites, lists["framing"], lists["skips"])


def reword(ws, lex: Lexicon, log) -> None:
    """Apply the rules to the normaliser's working words `ws` (a normalize._Words) in place; `log`
    (a rewrite_log.RewriteLog) takes every reading (typed, read) and every skip (position, text)."""
    words = [w for _, w in ws.items]
    tables = _tables(lex)
    if not words:
        return
    _leading_particles(ws, lex)
    _half_unit(ws, lex, log)
    _distance_then_minimum(ws, lex, log)
    _table_rewrites(ws, tables, log)
    _skips(ws, tables, log)
    _framing(ws, lex, tables)
    _ya_your(ws, lex, log)
    _glosses(ws, lex, log)
    _tag_can(ws, lex)
    _emphatics(ws, lex, log)
    _french_articles(ws, lex, log)
    _progressive(ws, lex, log)
    _placing(ws, lex, log)
    _put_to_surface(ws, lex, log)
    _topic_first(ws, lex, log)
    _prepone(ws, lex, log)
    _do_it(ws, lex, log)
    _trailing_after(ws, lex, log)
    _use_part(ws, lex, log)
    _noun_top(ws, lex, log)
    _serial_put(ws, lex, log)
    _keep_distance_after(ws, lex, log)
    _clearance_after(ws, lex, log)
    _keep_away_without_from(ws, lex, log)
    _at_the_side(ws, lex, log)
    _no_pick_up(ws, lex, log)
    _comma_negation(ws, lex)


# -- helpers -------------------------------------------------------------------------------------

def _is_verb(word: str, lex: Lexicon) -> bool:
    return "VB" in lex.tags(word) or word in _TOPIC_VERBS


def _np_end(words: list[str], i: int, lex: Lexicon) -> int | None:
    """The index after a noun phrase naming an object that starts at i ("the red cup", "green box",
    "it"), or None. Determiners, colours and size words, then a noun (or "one")."""
    if i < len(words) and words[i] in ("it", "them"):
        return i + 1
    k, unknown = i, 0
    while k < len(words) and (words[k] in _DETERMINERS or words[k] in lex.colors
                              or lex.adjective(words[k]) is not None or words[k] in _FRENCH_ARTICLES
                              or (unknown < 2 and k > i and not lex.is_known(words[k]) and words[k].isalpha()
                                  and words[k] != "floor")):
        # a word the lexicon lacks inside the phrase ("the wood table": a word of wood_table's name,
        # or a typo) is left for SPEC 9.5's readings to settle, after the noun is found
        unknown += not lex.is_known(words[k])
        k += 1
    if k < len(words) and (is_object_word(words[k], lex) or words[k] == "floor") and not lex.robot_part(words[k]):
        return k + 1
    return None


def _mark_before(ws, i: int) -> bool:
    """A comma, semicolon or sentence end was typed just before working token i."""
    if ws.comma_at(i):
        return True
    src = ws.items[i][0] if 0 < i < len(ws.items) else -1
    if src <= 0 or ws.items[i - 1][0] == src:
        return False
    gap = ws.instruction[ws.spans[src - 1][1]:ws.spans[src][0]]
    return any(c in gap for c in _SENTENCE_MARKS)


def _clause_start(ws, i: int) -> bool:
    """Working token i begins a clause: the first word, after a typed comma, or after "and" / "then"."""
    return i == 0 or ws.comma_at(i) or ws.items[i - 1][1] in _BOUNDARY


def _clause_end(ws, i: int, lex: Lexicon) -> bool:
    """Working token i is the last word of its clause: the end, or a comma, a clause word or a verb
    (or particles of speech, then one of these) comes next."""
    words = working_words(ws)
    k = i + 1
    while k < len(words) and is_goal_free(words[k], lex) and not ws.comma_at(k):
        k += 1
    return k >= len(words) or _mark_before(ws, k) or words[k] in _CLAUSE_WORDS or "VB" in lex.tags(words[k]) \
        or words[k] in _TOPIC_VERBS


# -- rules ---------------------------------------------------------------------------------------

def _table_rewrites(ws, tables: _Tables, log) -> None:
    """`regional.rewrites`: "revert back to" -> "go back to", "duck over to" -> "go over to" (reported)."""
    rewrite_phrases(ws, tables.rewrites, log)


def _skips(ws, tables: _Tables, log) -> None:
    """`regional.skips`: "do the needful", "hang a left and" add no goal (ignored, reported)."""
    drop_phrases(ws, tables.skips, log)


def _framing(ws, lex: Lexicon, tables: _Tables) -> None:
    """"please help me go to the fridge", "..., then i want you to touch it", "i want go to X":
    framing that asks, at a clause's start and before a verb the robot does, is the request itself
    (SPEC 9.4; absorbed, not listed). Before any other word it is left (a reason, or refused)."""
    index = by_first(tables.framing)
    i = 0
    while i < len(ws.items):
        hit = None
        if _clause_start(ws, i) or (i > 0 and ws.items[i - 1][1] in ("please", "kindly")):
            for p in index.get(ws.items[i][1], ()):
                n = len(p)
                if ws.at(i, p) and i + n < len(ws.items) and _is_verb(ws.items[i + n][1], lex):
                    hit = p
                    break
        if hit is None:
            i += 1
            continue
        del ws.items[i:i + len(hit)]


def _tag_can(ws, lex: Lexicon) -> None:
    """"drive to the red box, can?": a closing "can" after a comma is a tag that asks (framing)."""
    words = working_words(ws)
    end = len(words)
    while end > 1 and is_goal_free(words[end - 1], lex):
        end -= 1
    k = end - 1
    if k > 0 and words[k] == "can" and ws.comma_at(k) and words[k - 1] not in _DETERMINERS \
            and words[k - 1] not in lex.colors and lex.adjective(words[k - 1]) is None:
        del ws.items[k]


def _emphatics(ws, lex: Lexicon, log) -> None:
    """"stop there only", "come back here itself", "then only go to X", "the yellow block itself":
    emphasis after a place word, pronoun or time word ("itself" also after a noun naming an
    object), where the clause ends or a verb follows. Ignored and reported."""
    i = 1
    while i < len(ws.items):
        w = ws.items[i][1]
        if w not in _EMPHATICS or ws.comma_at(i):
            i += 1
            continue
        prev = ws.items[i - 1][1]
        anchor = prev in _PLACE_WORDS or prev in _PRONOUNS or prev in _TIME_WORDS or \
            (w == "itself" and (is_object_word(prev, lex) or prev == "floor") and not lex.robot_part(prev))
        if anchor and _clause_end(ws, i, lex):
            report(ws, i, i + 1, (), log)
            continue
        i += 1


def _french_articles(ws, lex: Lexicon, log) -> None:
    """"go to le frigo", "from la table", "l'évier": a French article before a noun is "the"."""
    from drake_dcg.language.learner_forms import learner_tables

    table = learner_tables(lex)[0]
    i = 0
    while i < len(ws.items):
        w = ws.items[i][1]
        if w.startswith("l'") and len(w) > 2:
            rest = w[2:]
            if is_object_word(rest, lex) or rest in table:
                read = table[rest][0] if rest in table else rest
                log.append((ws.typed(i, i + 1), f"the {read}"))
                ws.replace(i, 1, ("the", *read.split()))
        elif w in _FRENCH_ARTICLES and i + 1 < len(ws.items):
            nxt = ws.items[i + 1][1]
            if is_object_word(nxt, lex) or nxt in table or nxt in lex.colors:
                report(ws, i, i + 1, ("the",), log)
        i += 1


def _progressive(ws, lex: Lexicon, log) -> None:
    """"you are going to the box and touching it, then reverting back to the start": a request in
    the progressive (SPEC 9.4 reads "you are going to X" as "go to X") coordinates its later verbs
    in -ing; after "and" / "then" / a comma they are read in their base form. "you are going to"
    after a stage marker is the same request."""
    words = working_words(ws)
    if not any(ws.at(k, ("you", "are", "going")) for k in range(len(words))):
        return
    i = 1
    while i < len(ws.items):
        if ws.at(i, ("you", "are", "going")) and ws.items[i - 1][1] in _BOUNDARY | {"first"}:
            n = 4 if ws.at(i + 3, ("to",)) and i + 4 < len(ws.items) and "VB" in lex.tags(ws.items[i + 4][1]) else 3
            repl = () if n == 4 else ("go",)
            if repl:
                report(ws, i, i + n, repl, log)
            else:
                del ws.items[i:i + n]
            i += 1
            continue
        w = ws.items[i][1]
        # only the lexicon's verbs: "..., picking the block, and keeping it on X" would be read as three
        # stages where the s3_indian tester meant the pick-up at the table (left refused)
        base = lex.verb_base(w)
        if base and base != w and w.endswith("ing") and (ws.items[i - 1][1] in _BOUNDARY or ws.comma_at(i)):
            report(ws, i, i + 1, (base,), log)
        i += 1


def _placing(ws, lex: Lexicon, log) -> None:
    """"keep it on the table" (Indian English), "pose the cup on the shelf" (French poser), "chuck
    the block on the counter" (Australian): X placed on Y, "put X on Y" (SPEC 9.8). Only with an
    object phrase and then "on" / "onto" / "on top of": "keep the chair on your left" (a side
    while moving) and "keep away from X" are left as typed."""
    i = 0
    while i < len(ws.items):
        w = ws.items[i][1]
        if w not in _PLACING:
            i += 1
            continue
        words = working_words(ws)
        end = _np_end(words, i + 1, lex)
        if end is None:
            i += 1
            continue
        on = next((p for p in _ON if ws.at(end, p)), None)
        after = end + len(on) if on else end
        if on is None and w.startswith("pos") and end < len(words) and (words[end] in _POSE_PLACES or
                                                                        words[end][:1].isdigit()):
            on, after = ("down",), end  # French "poser X à côté de / devant / à D de Y": put X there
        if on is None and w.startswith("chuck") and ws.at(end, ("down",)):
            on, after = ("down",), end + 1
        if on is None and not w.startswith("chuck") and ws.at(end, ("side", "of")) and \
                _np_end(words, end + 2, lex) is not None:
            # Indian English "keep it side of the can": beside it
            log.append((ws.typed(end, end + 2), "beside"))
            ws.items[end:end + 2] = [(ws.items[end][0], "beside")]
            words = working_words(ws)
            on, after = ("down",), end
        if on is None or (on != ("down",) and _np_end(words, after, lex) is None):
            i += 1
            continue
        log.append((w, _PUT_FORM[w]))
        ws.replace(i, 1, (_PUT_FORM[w],))
        i += 1


def _surface_phrase(words: list[str], i: int, lex: Lexicon, world_surfaces=("table", "shelf", "counter",
                                                                              "floor", "box", "block")) -> bool:
    end = _np_end(words, i, lex)
    if end is None or words[i] in ("it", "them"):
        return False
    head = words[end - 1]
    return head == "floor" or lex.type_of_noun(head) in world_surfaces or head in world_surfaces


def _put_to_surface(ws, lex: Lexicon, log) -> None:
    """"put it to black shelf", "put the block to floor" (Mandarin L1 "放到...上"): "to" a surface
    after a placing verb and its object is "on"; "to" anything else is left (refused as before).
    Not before a bare noun ("put cup to table"): there the s3_mandarin tester meant either of two
    tables where SPEC 8.4's name words pick one, so the reading is left to a fuller phrase."""
    words = working_words(ws)
    for i in range(len(words)):
        if words[i] not in _PUT_VERBS:
            continue
        end = _np_end(words, i + 1, lex)
        if end is None or end >= len(words) or words[end] != "to":
            continue
        k = end + 2 if words[end + 1] in _DETERMINERS and end + 2 < len(words) else end + 1
        one_noun = (k + 1 == len(words) or words[k + 1] in (",", "and", "then", "but", ".")) and \
            words[k] not in lex.colors and lex.adjective(words[k]) is None and words[k] != "floor"
        # "put cup to table", "put the cup to the table": the type noun alone may name the surface the
        # object rests on or another (manipulation_language's bring rule asks which)
        bare = one_noun
        if not bare and _surface_phrase(words, end + 1, lex):
            report(ws, end, end + 1, ("on",), log)
            words = working_words(ws)


def _topic_first(ws, lex: Lexicon, log) -> None:
    """Mandarin L1 topic first: "red cup, put it to shelf" / "green box, go to there" -> the topic
    in place of the pronoun; "the blue block, put on top of X", "yellow block (also) put on X",
    "X and Y both avoid" -> the verb first. Only a topic at the start of the instruction or of a
    clause after "then" / "and", and only naming objects."""
    i = 0
    while i < len(ws.items):
        if not _clause_start(ws, i):
            i += 1
            continue
        words = working_words(ws)
        end = _np_end(words, i, lex)
        if end is None or words[i] in ("it", "them"):
            i += 1
            continue
        # "X and Y": a list of topics
        while end < len(words) and words[end] == "and" and _np_end(words, end + 1, lex):
            end = _np_end(words, end + 1, lex)
        topic = tuple(words[i:end])
        k = end
        courtesy = []  # "red cup, please put it on X": the courtesy stays, before the verb
        while k < len(words) and (words[k] in ("both", "also", "all") or words[k] in _TOPIC_COURTESY):
            if words[k] in _TOPIC_COURTESY:
                courtesy.append(k)
            k += 1
        if k >= len(words):
            break
        verb = words[k]
        comma = ws.comma_at(k) or (courtesy and ws.comma_at(courtesy[0]) and courtesy[0] == end)
        if verb not in _TOPIC_VERBS and not ("VB" in lex.tags(verb) and comma):
            i += 1
            continue
        # the pronoun (or "there") the clause after the topic refers back with
        ref = next((m for m in range(k + 1, min(k + 4, len(words))) if words[m] in ("it", "there")
                    and not ws.comma_at(m)), None)
        if comma and ref is not None:
            new = topic if words[ref] == "it" else (("to",) + topic if words[ref - 1] != "to" else topic)
            typed = ws.typed(i, ref + 1)
            rest = words[k:ref] + list(new)
            ws.items[ref:ref + 1] = [(ws.items[ref][0], w) for w in new]
            kept = [ws.items[m] for m in courtesy]
            ws.items[i:k] = kept
            log.append((typed, " ".join([w for _, w in kept] + rest)))
            i += 1
            continue
        if not comma or verb in _PUT_VERBS:
            # no object after the verb: the topic is it
            if k + 1 < len(words) and (_np_end(words, k + 1, lex) is not None or words[k + 1] in ("up",)
                                       and _np_end(words, k + 2, lex) is not None):
                i += 1
                continue
            if verb not in _TOPIC_VERBS - {"go"}:
                i += 1
                continue
            typed = ws.typed(i, k + 1)
            kept = [ws.items[m] for m in courtesy]
            moved = kept + [(ws.items[k][0], verb)] + [(ws.items[i][0], w) for w in topic]
            skipped = [ws.typed(m, m + 1) for m in range(end, k) if m not in courtesy]
            ws.items[i:k + 1] = moved
            log.append((typed, " ".join([w for _, w in kept] + [verb, *topic])))
            for s in skipped:
                log.skip(ws.items[i][0], s)
        i += 1


def _prepone(ws, lex: Lexicon, log) -> None:
    """"prepone the green box, first touch green box then go to red box": "prepone X" asks for X
    earlier, and the order that follows states it, so the clause adds nothing (ignored) when "first"
    follows and every object word of the clause is named again after it."""
    words = working_words(ws)
    if "prepone" not in words:
        return
    i = words.index("prepone")
    j = next((k for k in range(i + 1, len(words)) if ws.comma_at(k) or words[k] in ("then", "first")), None)
    if j is None or "first" not in words[j:j + 2] and "first" not in words[j:]:
        return
    named = [w for w in words[i + 1:j] if is_object_word(w, lex)]
    if not named or any(w not in words[j:] for w in named):
        return
    report(ws, i, j, (), log)


def _do_it(ws, lex: Lexicon, log) -> None:
    """"kindly do it carefully", "do it slowly": a closing clause of "do it" and a manner word; the
    manner is read (SPEC 9.4), "do it" adds nothing (ignored)."""
    words = working_words(ws)
    manner = {"carefully", "slowly", "gently", "safely", "quickly", "properly", "nicely", "well"}
    for i in range(len(words) - 2, 0, -1):  # "very gently": the intensifier adds nothing to the manner
        if words[i] == "very" and words[i + 1] in manner:
            report(ws, i, i + 1, (), log)
    words = working_words(ws)
    for i in range(len(words) - 2, 0, -1):
        if words[i:i + 2] == ["do", "it"] and (_mark_before(ws, i) or words[i - 1] in ("and", "then", "but", "kindly",
                                                                                     "please")) \
                and words[i + 2:] and all(w in manner or is_goal_free(w, lex) for w in words[i + 2:]):
            report(ws, i, i + 2, (), log)
            return


# not the placing verbs: "put X 10 cm from Y on the table" is read without its distance (issue 20's
# manipulation reader), so "pose X at 10 cm of Y" stays refused
def _leading_particles(ws, lex: Lexicon) -> None:
    """"righto. pick up the red cup", "ok la, now put ...": particles opening the instruction. A
    leading "first" before a placing verb with "then" after it is the order the stages already
    have (SPEC 8.2), so it goes too: the manipulation reader takes "pick up X, then ..." only."""
    while len(ws.items) > 1 and ws.items[0][1] in _LEADING_PARTICLES and \
            (ws.items[0][1] not in ("ok", "okay", "alright", "so") or ws.items[1][1] in _LEADING_PARTICLES):
        del ws.items[0]
    words = working_words(ws)
    if len(words) > 2 and words[0] in ("first", "firstly") and words[1] in ("pick", "take", "grab", "put", "place",
                                                                            "keep", "pose", "chuck") \
            and "then" in words[2:]:
        del ws.items[0]


def _ya_your(ws, lex: Lexicon, log) -> None:
    """"tap it with ya gripper": Australian "ya" before a noun is "your" (elsewhere a particle)."""
    for i in range(len(ws.items) - 1):
        nxt = ws.items[i + 1][1]
        if ws.items[i][1] == "ya" and (lex.robot_part(nxt) or is_object_word(nxt, lex)):
            report(ws, i, i + 1, ("your",), log)


def _glosses(ws, lex: Lexicon, log) -> None:
    """"the sink (l'évier)", "the green can (la canette)": a gloss in brackets right after a noun,
    in the learner's first language, naming the same type, adds nothing (ignored)."""
    from drake_dcg.language.learner_forms import learner_tables

    if "(" not in ws.instruction:
        return
    table = learner_tables(lex)[0]
    i = 1
    while i < len(ws.items):
        src = ws.items[i][0]
        if src <= 0 or "(" not in ws.instruction[ws.spans[src - 1][1]:ws.spans[src][0]]:
            i += 1
            continue
        j = i
        while j < len(ws.items) and ws.items[j][0] >= 0 and ")" not in typed_gap_after(ws, j) and j - i < 4:
            j += 1
        # the bracket's words as read: articles dropped ("la", "l'"), first-language words in English
        inner = [w[2:] if w.startswith("l'") else w for w in working_words(ws)[i:j + 1] if w not in _FRENCH_ARTICLES]
        inner = [table[w][0] if w in table else w for w in inner]
        prev = lex.type_of_noun(ws.items[i - 1][1])
        if prev and inner and lex.type_of_noun(inner[-1].split()[-1]) == prev and \
                all(is_object_word(w.split()[-1], lex) or w in lex.colors for w in inner):
            report(ws, i, j + 1, (), log)
            continue
        i = j + 1


def _trailing_after(ws, lex: Lexicon, log) -> None:
    """French "après" at the end: "touch the box, and the chair after", "touch the ball and come
    back here after" -> "and then ...": the last "and" of the clause is the stage marker."""
    words = working_words(ws)
    end = len(words)
    while end > 1 and is_goal_free(words[end - 1], lex):
        end -= 1
    k = end - 1
    if k < 2 or words[k] != "after":
        return
    a = next((m for m in range(k - 1, 0, -1) if words[m] == "and"), None)
    if a is None or words[a + 1] == "then":
        return
    log.append((ws.typed(a, k + 1), " ".join(["and", "then", *words[a + 1:k]])))
    del ws.items[k]
    ws.items.insert(a + 1, (-1, "then"))


def _use_part(ws, lex: Lexicon, log) -> None:
    """"use your gripper (to) touch the red box" -> "touch the red box with your gripper"."""
    words = working_words(ws)
    for i in range(len(words) - 3):
        if words[i] != "use" or words[i + 1] not in ("your", "the", "its") or not lex.robot_part(words[i + 2]):
            continue
        v = i + 3 + (1 if words[i + 3] == "to" else 0)
        if v >= len(words) or "VB" not in lex.tags(words[v]):
            continue
        e = v + 1
        while e < len(words) and not ws.comma_at(e) and words[e] not in _BOUNDARY:
            e += 1
        part = tuple(words[i + 1:i + 3])
        typed = ws.typed(i, e)
        moved = [*words[v:e], "with", *part]
        src = ws.items[i][0]
        ws.items[i:e] = [(src, w) for w in moved]
        log.append((typed, " ".join(moved)))
        return


def _noun_top(ws, lex: Lexicon, log) -> None:
    """Mandarin L1 "on red box top" (红盒子上面) -> "on top of red box"."""
    words = working_words(ws)
    for i in range(len(words) - 2):
        if words[i] != "on":
            continue
        end = _np_end(words, i + 1, lex)
        if end is None or end >= len(words) or words[end] != "top" or words[i + 1] in ("it", "them"):
            continue
        new = ("on", "top", "of", *words[i + 1:end])
        report(ws, i, end + 1, new, log)
        return


def _serial_put(ws, lex: Lexicon, log) -> None:
    """Serial verbs (Mandarin L1): "take yellow block put on wood table" -> "take yellow block and
    put it on wood table"."""
    words = working_words(ws)
    for i in range(len(words) - 3):
        if words[i] not in ("take", "pick", "grab", "get"):
            continue
        a = i + 1 + (1 if words[i + 1] == "up" else 0)
        end = _np_end(words, a, lex)
        if end is None or end >= len(words) - 1 or words[end] not in _PUT_VERBS or ws.comma_at(end):
            continue
        if _np_end(words, end + 1, lex) is not None:
            continue
        typed = ws.typed(end, end + 1)
        src = ws.items[end][0]
        ws.items[end:end + 1] = [(src, "and"), (src, words[end]), (src, "it")]
        log.append((typed, f"and {words[end]} it"))
        return


def _distance_end(words: list[str], i: int, units) -> int | None:
    """register_forms.distance_end, also for a decimal comma ("0,5 m", read by learner_forms later)."""
    import re

    from drake_dcg.language.word_classes import distance_end

    if i < len(words):
        m = re.match(r"^\d+,\d{1,2}([^\W\d_]*)$", words[i])
        if m and m.group(1) in units:
            return i + 1
        if m and not m.group(1) and i + 1 < len(words) and words[i + 1] in units:
            return i + 2
    return distance_end(words, i, units)


def _keep_distance_after(ws, lex: Lexicon, log) -> None:
    """"green ball, go there, keep 50 centimeter": a closing "keep D" with no landmark after a goal
    says how far from that goal's object to end (the bare distance after a place, learner_forms);
    "keep D from / away from X" is left to SPEC 9.6's reading."""
    from drake_dcg.language.word_classes import distance_end

    units = lex.wording().units
    words = working_words(ws)
    for i in range(1, len(words) - 1):
        if not ws.comma_at(i):
            continue
        # "..., keep D", "..., at D" (French "à 0,5 m"), "..., stay at D of it" (French "reste à D de lui")
        lead = next((p for p in (("keep",), ("at",), ("stay", "at")) if ws.at(i, p)), None)
        if lead is None:
            continue
        end = _distance_end(words, i + len(lead), units)
        if end is None:
            continue
        if lead == ("stay", "at"):
            if words[end:] != ["of", "it"]:
                continue
            report(ws, i, i + len(lead), (), log)
            words = working_words(ws)
            end = _distance_end(words, i, units)
            report(ws, end, end + 2, (), log)
            return
        if end != len(words):
            continue
        report(ws, i, i + len(lead), (), log)
        return


def _half_unit(ws, lex: Lexicon, log) -> None:
    """"stop at half metre distance from the sink" (Indian English, no article): "half" right before
    a unit is 0.5 of it (SPEC 8.1's "half a metre")."""
    units = lex.wording().units
    for i in range(len(ws.items) - 1):
        before = ws.items[i - 1][1] if i else ""
        # "a half metre", "one and a half metres" are language.place_wording's (whole numbers too)
        if ws.items[i][1] == "half" and ws.items[i + 1][1] in units and before not in ("a", "an", "and"):
            report(ws, i, i + 1, ("0.5",), log)


def _distance_then_minimum(ws, lex: Lexicon, log) -> None:
    """"keep 1 m minimum", "one metre distance minimum" (Indian, French L1): the bound after the
    distance is "at least D" / "at most D" before it (learner_forms reads "minimum D")."""
    from drake_dcg.language.word_classes import distance_end

    units = lex.wording().units
    i = 0
    while i < len(ws.items):
        words = working_words(ws)
        end = distance_end(words, i, units)
        if end is None:
            i += 1
            continue
        k = end + (1 if end < len(words) and words[end] == "distance" else 0)
        if k < len(words) and words[k] in ("minimum", "min", "maximum", "max"):
            bound = ("at", "least") if words[k].startswith("min") else ("at", "most")
            report(ws, i, k + 1, (*bound, *words[i:end]), log)
        i = end


def _clearance_after(ws, lex: Lexicon, log) -> None:
    """"keep away from the table and the ball, one metre distance minimum", "pass not near of the
    hammer, keep 1 m minimum": a closing "(keep) at least D" after a clause that keeps away from
    objects is that clause's clearance ("keep at least D away from X", SPEC 9.6)."""
    from drake_dcg.language.word_classes import distance_end

    units = lex.wording().units
    words = working_words(ws)
    for a in range(1, len(words) - 2):
        if words[a:a + 2] != ["away", "from"] or words[a - 1] not in ("keep", "stay", "staying", "keeping"):
            continue
        end = _np_end(words, a + 2, lex)
        while end is not None and end < len(words) and words[end] == "and" and _np_end(words, end + 1, lex):
            end = _np_end(words, end + 1, lex)
        if end is None or end >= len(words) or not ws.comma_at(end):
            continue
        k = end + (1 if words[end] == "keep" else 0)
        if words[k:k + 2] != ["at", "least"]:
            continue
        d = distance_end(words, k + 2, units)
        if d is None or not (d == len(words) or ws.comma_at(d) or words[d] in _BOUNDARY):
            continue
        dist = words[k + 2:d]
        typed = ws.typed(a - 1, d)
        new = [words[a - 1], "at", "least", *dist, "away", "from", *words[a + 2:end]]
        src = ws.items[a - 1][0]
        last = ws.items[d - 1][0]
        ws.items[a - 1:d] = [(last if n == len(new) - 1 else src, w) for n, w in enumerate(new)]
        log.append((typed, " ".join(new)))
        return


def _keep_away_without_from(ws, lex: Lexicon, log) -> None:
    """Mandarin L1 "keep away orange table 30 centimeter", "keep away it 50 centimeter", "but blue
    crate keep away 1 meter" (离...远一点): "keep at least D away from X" (SPEC 9.6), "keep away from
    X" without a distance. Only with an object phrase right before or after "keep away"."""
    from drake_dcg.language.word_classes import distance_end

    units = lex.wording().units
    words = working_words(ws)
    for k in range(len(words) - 1):
        if words[k:k + 2] != ["keep", "away"] or words[k + 2:k + 3] == ["from"]:
            continue
        end = _np_end(words, k + 2, lex)
        a = k
        if end is not None:  # "keep away X (D)"
            np, after = words[k + 2:end], end
        else:  # "X keep away D": the object phrase before it, at the start of its clause
            a = next((m for m in range(k - 1, -1, -1) if _clause_start(ws, m)), None)
            if a is None or _np_end(words, a, lex) != k or words[a] in ("it", "them"):
                continue
            np, after = words[a:k], k + 2
        d = distance_end(words, after, units)
        stop = d if d is not None else after
        if not (stop == len(words) or ws.comma_at(stop) or words[stop] in _BOUNDARY):
            continue
        dist = words[after:d] if d is not None else []
        new = ["keep", *(["at", "least", *dist] if dist else []), "away", "from", *np]
        typed = ws.typed(a, stop)
        first, last = ws.items[a][0], ws.items[stop - 1][0]
        ws.items[a:stop] = [(last if n == len(new) - 1 else first, w) for n, w in enumerate(new)]
        log.append((typed, " ".join(new)))
        return


def _at_the_side(ws, lex: Lexicon, log) -> None:
    """French "le cône à gauche": "the cone at the left" (the clause ending there) is "the cone on the
    left" (SPEC 8.4's places relative to the robot)."""
    words = working_words(ws)
    for i in range(1, len(words) - 2):
        if words[i:i + 2] == ["at", "the"] and words[i + 2] in ("left", "right") and is_object_word(words[i - 1], lex) \
                and (i + 3 == len(words) or _mark_before(ws, i + 3) or words[i + 3] in _BOUNDARY):
            report(ws, i, i + 1, ("on",), log)
            return


_NEGATION_STARTS = (("do", "n't"), ("dont",), ("do", "not"), ("never",))
_PICK_VERBS = frozenset({"pick", "take", "grab", "lift", "hold", "carry", "grasp"})
_MOVE_VERBS = _PICK_VERBS | _PUT_VERBS | frozenset({"keep", "pose", "chuck", "bring", "move", "fetch", "get"})


def _no_pick_up(ws, lex: Lexicon, log) -> None:
    """"tap the hammer with your gripper. dont pick it up", "touch the cup, but don't take it": the
    robot picks nothing up unless asked (SPEC 9.8), so a negated pick-up adds nothing (ignored)
    where no other verb of the instruction moves an object; else it is left (refused)."""
    words = working_words(ws)
    for i in range(1, len(words) - 1):
        neg = next((p for p in _NEGATION_STARTS if ws.at(i, p)), None)
        if neg is None:
            continue
        v = i + len(neg)
        if v >= len(words) or words[v] not in _PICK_VERBS:
            continue
        k = v + 1
        if k < len(words) and words[k] == "up":
            k += 1
        end = _np_end(words, k, lex)
        if end is None and k < len(words) and words[k] in ("anything", "nothing"):
            end = k + 1
        if end is None:
            continue
        if end < len(words) and words[end] == "up":
            end += 1
        if not (end == len(words) or _mark_before(ws, end) or words[end] in _BOUNDARY):
            continue
        if any(w in _MOVE_VERBS for m, w in enumerate(words) if not i <= m < end):
            continue
        head = words[end - 1] if words[end - 1] != "up" else words[end - 2]
        if head not in ("it", "them", "anything", "nothing") and head not in words[:i]:
            continue  # an object named only here is left to SPEC 9.6's check, never dropped
        a = i - 1 if words[i - 1] in ("and", "but") else i
        report(ws, a, end, (), log)
        return


def _comma_negation(ws, lex: Lexicon) -> None:
    """"go near the crate and face it, dont touch it": a negated clause after a comma joins like
    "but" (SPEC 8.4), as "..., but don't touch it" does; nothing is dropped."""
    for i in range(len(ws.items) - 1, 1, -1):
        if not ws.comma_at(i) or ws.items[i - 1][1] in ("and", "but", "then"):
            continue
        neg = next((p for p in _NEGATION_STARTS if ws.at(i, p)), None)
        # only a negated touch (SPEC 8.4's "don't touch / hit X": the implicit constraint); "..., don't
        # go up to the couch" was meant as "not all the way", which "but don't go to X" (avoid it) is not
        if neg is not None and "and" in working_words(ws)[:i] and i + len(neg) < len(ws.items) and \
                ws.items[i + len(neg)][1] in ("touch", "hit", "bump", "knock", "tap", "contact"):
            ws.items.insert(i, (ws.items[i][0], "but"))
