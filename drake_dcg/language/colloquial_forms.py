"""Colloquial and dialect wording (Southern US, kitchen talk, Russian-L1 English), read as meant.

SPEC 9.4: everyday and learners' wording is read as meant where the meaning is clear, and "the team
adds the ones fresh probes show"; SPEC 9.5: "known motion verbs widen". The session-4 probes (a
Southern US retiree, a busy head chef, a Russian-L1 engineer: tests/data/cases/blind/s4_*.jsonl)
showed the families below. Each rule is a word class or a construction other people of the same
kind type, never a sentence (docs/semantics.md, "words (session 5)", lists them with examples):

- spoken spellings: g-dropping ("fixin", "mornin", "knockin'" -> the -ing word, when the -ing word
  is a lexicon word or a word of English and the typed one is not); "-er" for "-ow" ("yeller" ->
  "yellow", only onto a lexicon word); "'bout" / "bout" before a distance -> "about"; "un" / "'un"
  after a describing word -> "one"; "them" before a describing word or a noun -> "the"; "an"
  before a verb -> "and". Reported as corrections;
- go verbs and place adverbs: "mosey", "amble", "saunter", "stroll", "hustle", "skedaddle",
  "hightail (it)" ... before a direction or place -> "go"; a go verb's particle "on" before a
  direction ("go on over", "come on back", "scoot on in") dropped; "(over) yonder" before a place
  dropped; "go set / sit (down) by X" -> "go by X"; "a spell", "a while", "in a minute" after a place dropped;
- lead-ins and emphasis: "go over and touch X" at the request's start -> "touch X" (only before a verb
  that says where itself: touch, put, stand by ...; "go over and face X" is left, refused); "don't you X"
  -> "don't X"; "X and Y both" at a clause's end -> "X and Y"; a closing "now" dropped;
- opinion and hedge framing: "i reckon", "i think", "i guess", "i suppose", "you know" ... dropped
  (ignored); a leading comment segment that is about the speaker ("my grandson set you up this
  morning, ...") and a trailing one ("..., my knees ain't what they were", "..., there's just
  enough room") dropped when they name no object (SPEC 9.4's reasons rule: one that names an
  object is left, and refused) and carry no request ("so" / "and" / "but" before a verb, a manner,
  side or negation word; "i meant"): "..., there is a puddle so go slowly" is left, refused;
  "do you know" stays a question;
- "off" and distances: "keep / stay / steer off X" -> "keep away from X"; "off of" -> "off";
  "keep way from" -> "keep away from"; "a good D" -> "at least D";
  "give X a (wide) berth / plenty of room" -> "keep away from X";
- placing: "put / set / place X back / down / up on Y" -> "put X on Y" (the particle adds nothing
  where a place follows); "tump X over" -> "knock X over" (Southern); "mind (out for) X" ->
  "don't hit X";
- kitchen calls: "heard", "yes chef", "on it", "behind!", "corner!", "go go go", "come on", "move"
  as segments of their own (between typed punctuation) carry no goal: ignored ("go behind." holds a
  motion verb and a place: a request, left). "behind",
  "corner" and "on it" only with "!" or "." typed after them (a place is never dropped); a bare
  distance with a place at the start ("1 metre in front of the couch") -> "go 1 metre ..."; a bare
  object phrase before a caution naming a different object ("fridge. dont hit the bottle") -> "go
  to" it (one that refers back, "the chair: don't touch it", only introduces it: left);
- Russian-L1 prepositions and word order: "in / on (distance) D" -> "D"; "minimum D" -> "at least
  D"; "make (a) turn to X" -> "turn to X"; "look on X" -> "look at X"; "in / on the left from X"
  -> "to the left of X"; "NP not touch" -> "don't touch NP"; "NP avoid (on D)" and "from NP keep
  away (on D)" -> "keep (at least D) away from NP"; "return in start (point)", "back on place
  where you start" -> "return to the start"; "in (the) end" -> "finally"; "to NP go" -> "go to
  NP"; "by gripper" -> "with gripper"; a side word with no article ("on right side of X") gets
  "the".

Run by language.normalize.read_request before the register rules (so "go on over" is "go over"
when they look), on the normaliser's working words; every rewrite is reported as a reading
(typed, read) and every word dropped as ignored (SPEC 9.4: said so). A form outside these rules is
left as typed and refused as before (SPEC 9.5).
"""
from __future__ import annotations

import re

from drake_dcg.language.rewrite_log import RewriteLog, working_words
from drake_dcg.language.word_classes import is_goal_free, is_object_word
from drake_dcg.lexicon import Lexicon

_NUMBER = re.compile(r"^\d+([.,]\d+)?$")
_DETERMINERS = frozenset({"the", "a", "an", "this", "that", "your", "those", "these"})
# what a go verb's particle "on" may stand before ("go on over", "come on back", "scoot on in")
_DIRECTIONS = frozenset({"over", "back", "in", "out", "up", "down", "ahead", "along", "around", "round", "past",
                         "by", "to", "into", "toward", "towards", "between", "behind", "across", "through",
                         "next", "near", "beside", "home", "there", "here"})
_PLACE_WORDS = frozenset({"by", "to", "near", "next", "beside", "behind", "in", "between", "toward", "towards",
                          "at", "past", "on", "around", "round", "across", "into", "over", "in front"})
# dialect and colloquial go verbs (SPEC 9.5: known motion verbs widen), read as "go"
_GO_VERBS = frozenset({"mosey", "amble", "saunter", "stroll", "wander", "hustle", "scurry", "skedaddle",
                       "hightail", "toddle", "trundle", "traipse", "sashay", "meander", "waddle", "scamper",
                       "hotfoot", "zip", "zoom", "scuttle", "shimmy"})
_OPINION = (("i", "reckon", "so"), ("i", "think", "so"), ("i", "guess", "so"), ("i", "suppose", "so"),
            ("i", "reckon"), ("i", "think"), ("i", "guess"), ("i", "suppose"), ("i", "believe"),
            ("i", "figure"), ("i", "imagine"), ("i", "would", "say"), ("i", "would", "think"),
            ("you", "know"), ("if", "you", "ask", "me"), ("i", "bet"), ("seems", "to", "me"))
# what opens a comment about the speaker after the request ("..., my knees ain't what they were")
_COMMENT_OPENERS = (("my",), ("our",), ("lord",), ("y'all",), ("yall",), ("bless",), ("there", "is"),
                    ("there", "are"), ("i",), ("he",), ("she",), ("they",), ("we",))
_REQUEST_AFTER_I = frozenset({"want", "need", "would", "wanna", "'d", "should", "will"})
_PERSONAL = frozenset({"my", "our", "i", "we", "he", "she", "they", "his", "her", "their", "me", "us", "mine"})
_DURATIONS = (("in", "a", "minute"), ("in", "a", "sec"), ("in", "a", "while"), ("in", "a", "moment"),
              ("for", "a", "spell"), ("a", "spell"), ("for", "a", "while"), ("a", "while"), ("a", "minute"),
              ("for", "a", "minute"), ("a", "sec"), ("for", "a", "sec"))
_CALLS = (("yes", "chef"), ("oui", "chef"), ("heard",), ("heard", "chef"), ("copy", "that"), ("copy",),
          ("roger", "that"), ("roger",), ("hands",), ("service",), ("backs",), ("coming", "through"),
          ("walking", "in"), ("go", "go", "go"), ("go", "go"), ("go",), ("come", "on"), ("move",),
          ("move", "move"), ("hurry", "up"), ("hurry",), ("chop", "chop"), ("let", "us", "go"), ("lets", "go"),
          ("now",), ("chef",), ("behind",), ("hot", "behind"), ("corner",), ("on", "it"), ("sharp",))
# calls that could be place words: dropped only with "!" or "." typed right after them
_PLACE_CALLS = frozenset({("behind",), ("hot", "behind"), ("corner",), ("on", "it"), ("sharp",)})
# calls that are motion verbs: a segment holding one and a place call ("go behind.") is no call
_MOTION_CALLS = frozenset({"go", "move", "come", "hurry", "lets", "let"})
# go verbs that take a dummy "it" ("hightail it over to", "hotfoot it"); "zip it" is "be quiet"
_GO_IT_VERBS = frozenset({"hightail", "hotfoot"})
# verbs whose own phrase says where to go: a lead-in "go over and" before them adds nothing
_WHERE_VERBS = frozenset({"touch", "tap", "poke", "press", "hit", "bump", "knock", "push", "put", "place", "set",
                          "pick", "grab", "take", "fetch", "get", "stand", "stop", "wait", "park", "sit", "go",
                          "drive", "head", "move", "come", "return"})
# what, after "so" / "and" / "but", makes a segment a request rather than a comment
_MANNER_WORDS = frozenset({"slowly", "slow", "careful", "carefully", "gently", "gentle", "quickly", "quick", "fast",
                           "cautiously", "easy", "steady", "quietly"})
_REQUEST_WORDS = frozenset({"left", "right", "behind", "front", "near", "away", "avoid", "stay", "keep", "be",
                            "dont", "don't", "do", "not", "never", "please", "side", "close", "clear"})
_CONTACT_VERBS = frozenset({"touch", "hit", "bump", "knock"})
_NEGATIONS = (("do", "n't"), ("do", "not"), ("dont",), ("not",), ("never",))
_PUT_VERBS = frozenset({"put", "set", "place", "stick", "pop", "lay", "stack"})
_SIDE_WORDS = frozenset({"left", "right", "far", "near", "back", "front", "other", "nearest", "closest",
                         "farthest", "furthest"})
_BOUNDARIES = frozenset({"and", "then", "but"})
# the verbs inference.places already reads before "between" (left as typed)
_BETWEEN_VERBS = frozenset({"go", "get", "stand", "stop", "wait", "park", "drive", "pass", "move", "head"})


def reword(ws, lex: Lexicon, ignored: list, read_as: list) -> None:
    """Apply the rules to the normaliser's working words `ws` (a normalize._Words) in place; every
    rewrite is appended to `read_as` as (typed, read), every skip to `ignored` as (position, text)."""
    if not ws.items:
        return
    log = RewriteLog(read_as, ignored)
    _spoken_spellings(ws, lex, log)
    _calls(ws, lex, log)
    _opinions(ws, log)
    _comment_segments(ws, lex, log)
    _leading_discourse(ws, lex, log)
    _trailing_now(ws, log)
    _go_verbs(ws, lex, log)
    _yonder(ws, log)
    _lead_in_motion(ws, lex, log)
    _emphatic_you(ws, log)
    _trailing_both(ws, lex, log)
    _sit_by(ws, lex, log)
    _durations(ws, log)
    _off_and_distances(ws, lex, log)
    _berth(ws, lex, log)
    _placing_particles(ws, lex, log)
    _mind(ws, lex, log)
    _russian_prepositions(ws, lex, log)
    _object_first(ws, lex, log)
    _start_and_end(ws, lex, log)
    _side_articles(ws, lex, log)
    _leading_distance(ws, lex, log)
    _leading_object(ws, lex, log)


# -- helpers -------------------------------------------------------------------------------------


def _gap_before(ws, i: int) -> str:
    """The typed characters between working token i-1 and token i ('' inside one typed token)."""
    if i <= 0 or i >= len(ws.items):
        return ""
    src, prev = ws.items[i][0], ws.items[i - 1][0]
    if src < 0 or prev < 0 or src == prev:
        return ""
    return ws.instruction[ws.spans[prev][1]:ws.spans[src][0]]


def _boundary_before(ws, i: int) -> bool:
    """Token i starts a segment: the start, or typed punctuation (, ; . ! ? : -) before it."""
    return i == 0 or any(c in _gap_before(ws, i) for c in ",;.!?:-")


def _units(lex: Lexicon) -> dict[str, float]:
    return lex.wording().units


def _is_number(word: str, lex: Lexicon) -> bool:
    return bool(_NUMBER.match(word)) or (word,) in lex.wording().numbers or word in ("half", "a")


def _distance_len(words: list[str], i: int, lex: Lexicon) -> int:
    """The length of a distance ("0,5 m", "2 feet", "a metre", "half a metre", "two metres") at i, or 0."""
    units = _units(lex)
    if i + 2 < len(words) and words[i] == "half" and words[i + 1] == "a" and words[i + 2] in units:
        return 3
    if i + 1 < len(words) and _is_number(words[i], lex) and words[i + 1] in units:
        return 2
    if i < len(words) and re.match(r"^\d+([.,]\d+)?(m|cm|ft)$", words[i]):
        return 1
    return 0


def _np_end(words: list[str], i: int, lex: Lexicon, coordinated: bool = False) -> int | None:
    """The index after a noun phrase naming an object that starts at i ("the red cup", "green box",
    "it"; with `coordinated`, also "X and Y"), or None."""
    if i < len(words) and words[i] in ("it", "them"):
        return i + 1
    k = i
    while k < len(words) and (words[k] in _DETERMINERS or words[k] in lex.colors or lex.adjective(words[k]) is not None
                              or words[k] in ("both", "two")):
        k += 1
    if k < len(words) and is_object_word(words[k], lex) and not lex.robot_part(words[k]):
        end = k + 1
        if coordinated and end + 1 < len(words) and words[end] == "and":
            more = _np_end(words, end + 1, lex, True)
            if more is not None:
                return more
        return end
    return None


def _names_object(words: list[str], lex: Lexicon) -> bool:
    """A word of `words` names an object: a noun of a type, or a pronoun ("it", "them")."""
    for k, w in enumerate(words):
        if is_object_word(w, lex) and not (k and words[k - 1] in ("i", "you", "we")):
            return True
        if w in ("it", "them", "that") and (k + 1 >= len(words) or words[k + 1] not in ("is", "'s", "was", "would")):
            if w != "that":
                return True
    return False


def _clause_start(ws, i: int) -> bool:
    words = working_words(ws)
    return i == 0 or _boundary_before(ws, i) or words[i - 1] in _BOUNDARIES


def _clause_end(ws, j: int) -> bool:
    words = working_words(ws)
    return j >= len(words) or _boundary_before(ws, j) or words[j] in _BOUNDARIES


def _replace(ws, i: int, j: int, repl: tuple[str, ...], log: RewriteLog) -> None:
    """Working tokens i..j-1 replaced by `repl` and reported (as ignored when nothing replaces them)."""
    typed = ws.typed(i, j)
    if repl:
        log.read(typed, " ".join(repl))
        ws.replace(i, j - i, repl)
    else:
        log.skip(ws.items[i][0], typed)
        del ws.items[i:j]


def _phrase_at(ws, i: int, phrases) -> tuple[str, ...] | None:
    for p in phrases:
        if ws.at(i, p):
            return p
    return None


# -- spoken spellings ----------------------------------------------------------------------------


def _spoken_spellings(ws, lex: Lexicon, log: RewriteLog) -> None:
    from drake_dcg.language.spelling import is_english

    i = 0
    while i < len(ws.items):
        words = working_words(ws)
        w = words[i]
        nxt = words[i + 1] if i + 1 < len(words) else ""
        prev = words[i - 1] if i else ""
        read = None
        bare = w.strip("'")
        if lex.is_known(w) and w not in ("an", "them"):
            i += 1
            continue
        if len(bare) >= 4 and bare.endswith("in") and not lex.is_known(bare):
            # g-dropping ("fixin", "mornin", "knockin'"): the -ing word, when the typed one is no word
            full = bare + "g"
            if lex.is_known(full) or (not is_english(bare) and is_english(full)):
                read = full
        elif len(bare) >= 5 and bare.endswith("er") and lex.is_known(bare[:-2] + "ow") and not is_english(bare):
            read = bare[:-2] + "ow"  # "yeller" -> "yellow"
        elif len(bare) > 5 and bare.endswith("top") and is_object_word(bare[:-3], lex):
            read = bare[:-3]  # "countertop", "tabletop": the surface's noun
        elif w in ("bout", "'bout") and _distance_len(words, i + 1, lex):
            read = "about"
        elif w in ("un", "'un") and (prev in lex.colors or lex.adjective(prev) is not None or prev in ("that", "this")):
            read = "one"
        elif w == "them" and (nxt in lex.colors or lex.adjective(nxt) is not None or is_object_word(nxt, lex)
                              or _NUMBER.match(nxt or "x")) and not lex.robot_part(nxt):
            read = "the"  # "both them white chairs", "them 2 cones"
        elif w == "an" and nxt and ("VB" in lex.tags(nxt) or nxt in ("then", "dont", "set", "sit")) \
                and not is_object_word(nxt, lex) and nxt not in lex.colors and lex.adjective(nxt) is None:
            read = "and"  # "turn around an look at the chair"
        if read == "the" and prev == "both":
            log.read(ws.typed(i - 1, i + 1), "both")  # "both them white chairs": both white chairs
            del ws.items[i]
            continue
        if read is not None:
            log.read(ws.typed(i, i + 1), read)
            ws.replace(i, 1, (read,))
        i += 1


# -- kitchen calls -------------------------------------------------------------------------------


def _segments(ws) -> list[tuple[int, int]]:
    """(start, end) of the segments between typed punctuation."""
    cuts = [i for i in range(len(ws.items)) if _boundary_before(ws, i)] + [len(ws.items)]
    return [(a, b) for a, b in zip(cuts, cuts[1:]) if b > a]


def _only_calls(ws, a: int, b: int) -> bool:
    i, place_call = a, None
    while i < b:
        p = _phrase_at(ws, i, _CALLS)
        if p is None or i + len(p) > b:
            return False
        if p in _PLACE_CALLS:
            place_call = True
        i += len(p)
    if place_call and any(ws.items[k][1] in _MOTION_CALLS for k in range(a, b)):
        return False  # "go behind.", "move behind!": a motion verb and a place, no call
    src = ws.items[b - 1][0]
    if place_call and (src < 0 or not any(c in ("!", ".") for c in ws.instruction[ws.spans[src][1]:][:3])):
        return False
    return True


def _calls(ws, lex: Lexicon, log: RewriteLog) -> None:
    segs = _segments(ws)
    if len(segs) < 2:
        return
    calls = [(a, b) for a, b in segs if _only_calls(ws, a, b)]
    if len(calls) == len(segs):
        return  # only calls: nothing else to do, left as typed
    for a, b in reversed(calls):
        if b == len(ws.items) and any(_phrase_at(ws, a, _PLACE_CALLS) == p for p in _PLACE_CALLS):
            continue  # "..., behind" at the end stays a place word
        if ws.items[a][0] < 0:
            continue
        _replace(ws, a, b, (), log)


# -- opinion and comments ------------------------------------------------------------------------


def _opinions(ws, log: RewriteLog) -> None:
    i = 0
    while i < len(ws.items):
        p = _phrase_at(ws, i, _OPINION)
        if p is None:
            i += 1
            continue
        nxt = ws.items[i + len(p)][1] if i + len(p) < len(ws.items) else ""
        before = [w for _, w in ws.items[max(0, i - 2):i]]
        if p == ("you", "know") and before and (before[-1] in ("do", "did", "dont", "does", "can")
                                                or before[-2:] == ["do", "n't"]):
            i += 1  # "do you know where X is": a question (SPEC 9.4), left
            continue
        if nxt in ("that", "it", "is", "the") and p[-1] != "so" and not _boundary_before(ws, i + len(p)):
            i += 1  # "i think that ...", "i think the box is ...": a clause of its own, left
            continue
        _replace(ws, i, i + len(p), (), log)


def _comment_segments(ws, lex: Lexicon, log: RewriteLog) -> None:
    """A segment about the speaker before the request ("my grandson set you up this morning, go to
    X") or after it ("..., my knees ain't what they were"), naming no object: ignored."""
    segs = _segments(ws)
    if len(segs) < 2:
        return
    words = working_words(ws)

    def verb_first(a: int) -> bool:
        k = a
        while k < len(words) and (is_goal_free(words[k], lex) or words[k] in ("now", "then", "first", "and")):
            k += 1
        return k < len(words) and ("VB" in lex.tags(words[k]) or words[k] in _GO_VERBS)

    first_request = next((n for n, (a, _) in enumerate(segs) if verb_first(a)), None)
    drop = []
    def asks(seg: list[str]) -> bool:
        """A segment that carries a request of its own ("there is a puddle so go slowly", "i meant on the
        left"): never a comment."""
        if any(seg[k:k + 2] in (["i", "meant"], ["i", "mean"]) for k in range(len(seg))):
            return True
        for k, w in enumerate(seg[:-1]):
            if w in ("so", "and", "but"):
                m = k + 1
                while m < len(seg) - 1 and seg[m] in ("then", "just", "please"):
                    m += 1
                nxt = seg[m]
                if "VB" in lex.tags(nxt) or nxt in _MANNER_WORDS or nxt in _REQUEST_WORDS or nxt in _GO_VERBS:
                    return True
        return False

    for n, (a, b) in enumerate(segs):
        seg = words[a:b]
        if _names_object(seg, lex) or verb_first(a) or len(seg) < 3 or asks(seg):
            continue  # a short segment ("..., my left") may still say where: left as typed
        if first_request is not None and n < first_request:
            if any(w in _PERSONAL for w in seg):
                drop.append((a, b))
        elif first_request is not None and n > first_request:
            p = _phrase_at(ws, a, _COMMENT_OPENERS)
            if p and not (p == ("i",) and len(seg) > 1 and seg[1] in _REQUEST_AFTER_I):
                drop.append((a, b))
    for a, b in reversed(drop):
        _replace(ws, a, b, (), log)


def _leading_discourse(ws, lex: Lexicon, log: RewriteLog) -> None:
    """"now honey, i want you to ...", "well now i ...": a leading "now" / "well" before an address
    term or a framing subject adds nothing (the normaliser then absorbs the framing)."""
    words = working_words(ws)
    k = 0
    while k < len(words) and words[k] in ("now", "well", "then"):
        k += 1
    if k and k < len(words) and (is_goal_free(words[k], lex) or words[k] in ("i", "you", "we")):
        _replace(ws, 0, k, (), log)


def _trailing_now(ws, log: RewriteLog) -> None:
    """"..., careful now", "dont put it down now", "dont you hit that little one now": a closing "now"
    (spoken emphasis) is SPEC 9.4's hedge; dropped here, before the rules that look at a clause's end."""
    if len(ws.items) > 1 and ws.items[-1][1] == "now" and ws.items[-1][0] >= 0:
        _replace(ws, len(ws.items) - 1, len(ws.items), (), log)


# -- go verbs, places --------------------------------------------------------------------------------


def _go_verbs(ws, lex: Lexicon, log: RewriteLog) -> None:
    go = set(lex.verbs("go")) | {"head", "scoot"}
    i = 0
    while i < len(ws.items):
        words = working_words(ws)
        w = words[i]
        nxt = words[i + 1] if i + 1 < len(words) else ""
        dialect = w in _GO_VERBS and (nxt in _DIRECTIONS or nxt in ("on", "yonder", "and", "")
                                      or nxt == "it" and w in _GO_IT_VERBS)
        if dialect or w in go:
            end = i + 2 if dialect and nxt == "it" else i + 1  # "hightail it over to"
            if ws.at(end, ("on",)) and end + 1 < len(words) and words[end + 1] in _DIRECTIONS:
                end += 1  # "go on over" -> "go over", "come on back" -> "come back"
            read = "go" if dialect else w
            if (ws.at(end, ("between",)) or ws.at(end, ("in", "between"))) and w not in _BETWEEN_VERBS:
                read = "go"  # "scoot (on) in between X and Y": the go verb SPEC 9.3's between takes
            if end > i + 1 or read != w:
                _replace(ws, i, end, (read,), log)
        i += 1


def _yonder(ws, log: RewriteLog) -> None:
    i = 0
    while i < len(ws.items):
        words = working_words(ws)
        if words[i] == "yonder" and i + 1 < len(words) and (words[i + 1] in _PLACE_WORDS):
            _replace(ws, i, i + 1, (), log)  # "(over) yonder by the crate": the place follows
            continue
        i += 1


def _lead_in_motion(ws, lex: Lexicon, log: RewriteLog) -> None:
    """"go over and touch the ball", "mosey on over and stand by the shelf": at the request's start, a
    go verb with only a direction before "and" and another verb leads in to that verb's goal (the
    verb says where; after a stage marker, "then drive over and touch it", it is left as before);
    "go over between X and Y": "over" adds nothing before SPEC 9.3's between."""
    go = set(lex.verbs("go"))
    i = 0
    while i < len(ws.items):
        words = working_words(ws)
        if words[i] in go and i == 0 and i + 3 < len(words) and words[i + 1] in ("over", "ahead", "along") \
                and words[i + 2] == "and" and words[i + 3] in _WHERE_VERBS:
            _replace(ws, i, i + 3, (), log)
            continue
        if words[i] == "over" and i and words[i - 1] in go and (ws.at(i + 1, ("between",)) or ws.at(i + 1, ("in", "between"))):
            _replace(ws, i, i + 1, (), log)
            continue
        i += 1


def _emphatic_you(ws, log: RewriteLog) -> None:
    """"dont you bump it", "don't you go near that chair" (Southern emphatic imperative): "don't X"."""
    i = 0
    while i < len(ws.items):
        neg = _phrase_at(ws, i, (("do", "n't"), ("dont",), ("do", "not")))
        if neg and ws.at(i + len(neg), ("you",)) and i + len(neg) + 1 < len(ws.items):
            _replace(ws, i + len(neg), i + len(neg) + 1, (), log)
            continue
        i += 1


def _trailing_both(ws, lex: Lexicon, log: RewriteLog) -> None:
    """"keep clear of the fridge and the bottle both": "both" after two objects, at a clause's end, adds
    nothing (the verb already takes both). Not before a verb ("X and Y both avoid" stays refused)."""
    i = 2
    while i < len(ws.items):
        words = working_words(ws)
        if words[i] == "both" and _clause_end(ws, i + 1) and "and" in words[max(0, i - 6):i] \
                and is_object_word(words[i - 1], lex):
            _replace(ws, i, i + 1, (), log)
            continue
        i += 1


def _sit_by(ws, lex: Lexicon, log: RewriteLog) -> None:
    """"go set / sit (down) by the couch" (Southern "set" for "sit"): "go by the couch"."""
    go = set(lex.verbs("go"))
    i = 1
    while i < len(ws.items):
        words = working_words(ws)
        if words[i] in ("set", "sit", "sat") and words[i - 1] in go:
            j = i + 1 + (i + 1 < len(words) and words[i + 1] == "down")
            if j < len(words) and words[j] in ("by", "next", "near", "beside"):
                _replace(ws, i, j, (), log)
                continue
        i += 1


def _durations(ws, log: RewriteLog) -> None:
    """"go set by the couch a spell", "wait by the door for a while": how long adds no goal."""
    i = 1
    while i < len(ws.items):
        p = _phrase_at(ws, i, _DURATIONS)
        if p and _clause_end(ws, i + len(p)) and not ws.at(i - 1, ("for",)):
            _replace(ws, i, i + len(p), (), log)
            continue
        i += 1


# -- "off", distances, berth -------------------------------------------------------------------


def _off_and_distances(ws, lex: Lexicon, log: RewriteLog) -> None:
    i = 0
    while i < len(ws.items):
        words = working_words(ws)
        w = words[i]
        nxt = words[i + 1] if i + 1 < len(words) else ""
        if w == "off" and nxt == "of":
            _replace(ws, i, i + 2, ("off",), log)
            continue
        if w in ("keep", "stay", "steer", "keeping", "staying") and nxt in ("off", "way") and i + 2 < len(words) \
                and (nxt == "off" and _np_end(words, i + 2, lex, True) is not None
                     or nxt == "way" and words[i + 2] == "from"):
            j = i + 2 + (nxt == "way")
            _replace(ws, i, j, (w, "away", "from"), log)  # "keep off the red ball", "keep way from X"
            continue
        if w == "a" and nxt == "good" and _distance_len(words, i + 2, lex):
            _replace(ws, i, i + 2, ("at", "least"), log)  # "stay a good 4 feet away"
            continue
        if w == "minimum" and _distance_len(words, i + 1, lex):
            _replace(ws, i, i + 1, ("at", "least"), log)  # "keep minimum 0,7 meters"
            continue
        i += 1


def _berth(ws, lex: Lexicon, log: RewriteLog) -> None:
    """"give X a (wide) berth" / "give X plenty of room": keep away from X."""
    i = 0
    while i < len(ws.items):
        words = working_words(ws)
        if words[i] == "give":
            end = _np_end(words, i + 1, lex, True)
            if end is not None:
                for tail in (("a", "wide", "berth"), ("a", "good", "berth"), ("a", "big", "berth"), ("a", "berth"),
                             ("plenty", "of", "room"), ("plenty", "of", "space"), ("lots", "of", "room"),
                             ("some", "room"), ("some", "space"), ("a", "wide", "margin")):
                    if ws.at(end, tail):
                        np = tuple(words[i + 1:end])
                        lead = ("and",) if i and words[i - 1] not in _BOUNDARIES else ()
                        _replace(ws, i, end + len(tail), (*lead, "keep", "away", "from", *np), log)
                        break
        i += 1


def _placing_particles(ws, lex: Lexicon, log: RewriteLog) -> None:
    """"put it down on the floor", "set it up on the shelf": the particle adds nothing where a place
    follows; "tump it over" (Southern) is "knock it over". "put X back on Y" is left (refused): the
    tester may mean X is already there."""
    places = ("on", "onto", "next", "by", "near", "beside", "in", "to")
    i = 0
    while i < len(ws.items):
        words = working_words(ws)
        if words[i] == "tump":
            _replace(ws, i, i + 1, ("knock",), log)
            continue
        if i == 0 and words[0] not in _PUT_VERBS and words[0] not in ("it", "them"):
            end = _np_end(words, 0, lex)  # "yellow block up on the red box": the verbless put (SPEC 9.8 readers)
            if end is not None and end + 1 < len(words) and words[end] in ("up", "down") \
                    and words[end + 1] in ("on", "onto"):
                _replace(ws, end, end + 1, (), log)
        if words[i] in _PUT_VERBS:
            end = _np_end(words, i + 1, lex)
            if end is not None:
                k = end
                while k < len(words) and words[k] in ("down", "up", "right"):
                    k += 1
                if k > end and k < len(words) and words[k] in places and words[k - 1] != "right":
                    _replace(ws, end, k, (), log)
        i += 1


def _mind(ws, lex: Lexicon, log: RewriteLog) -> None:
    """"mind the chair (on the way)", "mind out for the bottle": don't hit it (the implicit contact
    constraint, SPEC 9.6)."""
    i = 0
    while i < len(ws.items):
        words = working_words(ws)
        if words[i] == "mind" and _clause_start(ws, i):
            k = i + 1
            if ws.at(k, ("out", "for")):
                k += 2
            end = _np_end(words, k, lex, True)
            if end is not None and words[k] != "it":
                _replace(ws, i, k, ("do", "n't", "hit"), log)
        i += 1


# -- Russian-L1 ---------------------------------------------------------------------------------


def _russian_prepositions(ws, lex: Lexicon, log: RewriteLog) -> None:
    i = 0
    while i < len(ws.items):
        words = working_words(ws)
        w = words[i]
        nxt = words[i + 1] if i + 1 < len(words) else ""
        if w == "make" and nxt in ("turn", "a") and (nxt == "turn" or ws.at(i + 1, ("a", "turn"))):
            j = i + 2 + (nxt == "a")
            _replace(ws, i, j, ("turn",), log)  # "make turn to X", "make a turn to X"
            continue
        if w == "look" and nxt == "on" and _np_end(words, i + 2, lex) is not None:
            _replace(ws, i, i + 2, ("look", "at"), log)
            continue
        # "stop on 0,5 m", "stop in 1 m from", "stay on distance 0,4 m", "avoid on 0,5 m"
        if w in ("in", "on", "at") and i:
            k = i + 1
            if ws.at(k, ("distance",)):
                k += 1
            elif ws.at(k, ("a", "distance", "of")) or ws.at(k, ("distance", "of")):
                k += 3 if words[k] == "a" else 2
            n = _distance_len(words, k, lex)
            first_clause = not any(words[m] in _BOUNDARIES or _boundary_before(ws, m) for m in range(1, i))
            if n and (k > i + 1 or w != "at") and first_clause and ws.at(k + n, ("from",)):
                _replace(ws, i, k, (), log)  # "stop in 1,5 m from the chair": a stop of its own
                continue
        if w == "touch":
            end = _np_end(words, i + 1, lex)
            if end is not None and (ws.at(end, ("on", "top")) or ws.at(end, ("on", "the", "top"))):
                n = 2 + (words[end + 1] == "the")
                if _clause_end(ws, end + n):  # "touch it on top": its top (register_forms: touch X)
                    _replace(ws, i, end + n, ("touch", "the", "top", "of", *words[i + 1:end]), log)
                    continue
        # "in the left from X", "on left from X", "in the right of X": to the left of X
        if w in ("in", "on") and i + 2 < len(words):
            k = i + 1 + (nxt == "the")
            if k + 1 < len(words) and words[k] in ("left", "right") and words[k + 1] in ("from", "of") \
                    and _np_end(words, k + 2, lex) is not None:
                _replace(ws, i, k + 2, ("to", "the", words[k], "of"), log)
                continue
        if w == "by" and lex.robot_part(nxt) or (w == "by" and nxt in ("the", "your") and i + 2 < len(words)
                                                  and lex.robot_part(words[i + 2])):
            if i and words[i - 1] not in ("go", "stand", "stop"):
                _replace(ws, i, i + 1, ("with",), log)  # "touch X by gripper"
                continue
        i += 1


def _object_first(ws, lex: Lexicon, log: RewriteLog) -> None:
    """Object before verb (Russian-L1): "cones not touch" -> "don't touch cones"; "red ball and small
    box avoid (D)" -> "keep (at least D) away from ..."; "from X and Y keep away (D)" likewise."""
    i = 0
    while i < len(ws.items):
        words = working_words(ws)
        if not _clause_start(ws, i):
            i += 1
            continue
        # "from NP keep (away) (at least D)"
        if words[i] == "from":
            end = _np_end(words, i + 1, lex, True)
            if end is not None and end < len(words) and words[end] == "keep":
                k = end + 1 + (end + 1 < len(words) and words[end + 1] == "away")
                dist = _dist_tail(words, k, lex)
                if dist is not None and _clause_end(ws, k + dist[0]):
                    np = tuple(words[i + 1:end])
                    _replace(ws, i, k + dist[0], ("keep", *dist[1], "away", "from", *np), log)
                    continue
        start = i
        lead = ()
        if words[i] in _BOUNDARIES and i + 1 < len(words):
            lead, start = (words[i],), i + 1
        end = _np_end(words, start, lex, True)
        if end is None or end == start or words[start] in ("it", "them"):
            i += 1
            continue
        k = end
        if ws.at(k, ("on", "way")) or ws.at(k, ("on", "the", "way")):
            k += 2 + (words[k + 1] == "the")
        neg = _phrase_at(ws, k, _NEGATIONS)
        np = tuple(words[start:end])
        if neg and k + len(neg) < len(words) and words[k + len(neg)] in _CONTACT_VERBS \
                and _clause_end(ws, k + len(neg) + 1):
            verb = words[k + len(neg)]
            if not lead and i:
                lead = ("but",)  # "..., red ball not touch": joins like "but" (SPEC 8.4)
            _replace(ws, i, k + len(neg) + 1, (*lead, "do", "n't", verb, *np), log)
            continue
        if k < len(words) and words[k] == "avoid":
            dist = _dist_tail(words, k + 1, lex)
            if dist is not None and _clause_end(ws, k + 1 + dist[0]):
                repl = (*lead, "keep", *dist[1], "away", "from", *np) if dist[1] else (*lead, "avoid", *np)
                _replace(ws, i, k + 1 + dist[0], repl, log)
                continue
        i += 1


def _dist_tail(words: list[str], k: int, lex: Lexicon):
    """After "avoid" / "keep away": nothing, or "(on) (minimum / at least) D (minimum)" ->
    (length, ("at", "least", D...))."""
    j = k
    if j < len(words) and words[j] in ("on", "by") or (j + 1 < len(words) and words[j] == "at"
                                                       and words[j + 1] != "least"):
        j += 1
    if j < len(words) and words[j] == "minimum":
        j += 1
    elif j + 1 < len(words) and words[j] == "at" and words[j + 1] == "least":
        j += 2
    n = _distance_len(words, j, lex)
    if not n:
        return (0, ()) if j == k else None
    d = tuple(words[j:j + n])
    end = j + n + (j + n < len(words) and words[j + n] == "minimum")
    return end - k, ("at", "least", *d)


def _start_and_end(ws, lex: Lexicon, log: RewriteLog) -> None:
    """"return in start (point)", "come back in start", "go back on place where you start" -> to the
    start; "in (the) end" at a clause's start -> "finally"; "to X go" -> "go to X"."""
    i = 0
    while i < len(ws.items):
        words = working_words(ws)
        w = words[i]
        if w in ("return", "back") and i + 1 < len(words) and words[i + 1] in ("in", "on", "into"):
            k = i + 2 + (i + 2 < len(words) and words[i + 2] == "the")
            if ws.at(k, ("start",)):
                j = k + 1 + (k + 1 < len(words) and words[k + 1] in ("point", "position", "place"))
                _replace(ws, i + 1, j, ("to", "the", "start"), log)
                continue
            if ws.at(k, ("place", "where", "you", "start")) or ws.at(k, ("place", "where", "you", "started")) \
                    or ws.at(k, ("place", "where", "you", "were")):
                _replace(ws, i + 1, k + 4, ("to", "the", "start"), log)
                continue
        if w == "in" and _clause_start(ws, i) and (ws.at(i + 1, ("end",)) or ws.at(i + 1, ("the", "end"))):
            n = 2 + (words[i + 1] == "the")
            _replace(ws, i, i + n, ("finally",), log)
            continue
        if w == "where" and ws.at(i + 1, ("you", "started", "at")) and _clause_end(ws, i + 4):
            _replace(ws, i + 3, i + 4, (), log)  # "where you started at"
            continue
        if w == "to" and _clause_start(ws, i):
            end = _np_end(words, i + 1, lex)
            if end is not None and end < len(words) and words[end] == "go" and _clause_end(ws, end + 1):
                _replace(ws, i, end + 1, ("go", "to", *words[i + 1:end]), log)
                continue
        i += 1


def _side_articles(ws, lex: Lexicon, log: RewriteLog) -> None:
    """"stand on right side of X" (no article, Russian L1): "on the right side of X"."""
    i = 0
    while i + 3 < len(ws.items):
        words = working_words(ws)
        if words[i] in ("on", "at", "to", "from", "in") and words[i + 1] in _SIDE_WORDS and words[i + 2] == "side" \
                and words[i + 3] == "of":
            log.read(ws.typed(i, i + 3), " ".join((words[i], "the", words[i + 1], "side")))
            ws.replace(i, 1, (words[i], "the"))
        i += 1


def _leading_object(ws, lex: Lexicon, log: RewriteLog) -> None:
    """"fridge. dont hit the bottle": a bare object phrase as the first sentence, then a caution
    of its own, is "go to" it (SPEC 9.4's bare object phrase; the caution keeps its meaning)."""
    words = working_words(ws)
    end = _np_end(words, 0, lex)
    if end is None or end >= len(words) or words[0] in ("it", "them") or not _boundary_before(ws, end):
        return
    if not (_phrase_at(ws, end, _NEGATIONS) or words[end] in ("avoid", "without")):
        return
    # the caution must name a different object ("fridge. dont hit the bottle"); one that refers back
    # ("the chair: don't touch it", "the box. avoid the box") only introduces it (SPEC 9.4): left as typed
    k = end + 1
    while k < len(words) and not _boundary_before(ws, k):
        k += 1
    caution = words[end:k]
    others = [w for w in caution if is_object_word(w, lex) and w != words[end - 1] and not lex.robot_part(w)]
    if others and not any(w in ("it", "them", "that", "this", "one") for w in caution):
        log.read(ws.typed(0, end), " ".join(("go", "to", *words[:end])))
        ws.items[0:0] = [(-1, "go"), (-1, "to")]


def _leading_distance(ws, lex: Lexicon, log: RewriteLog) -> None:
    """"1 metre in front of the couch facing it", "half a metre off the red box": with no verb, a
    distance and a place at the start is "go" there."""
    words = working_words(ws)
    n = _distance_len(words, 0, lex)
    if not n or n >= len(words):
        return
    if words[n] in ("in", "from", "off", "behind", "to", "left", "right", "away", "short", "of"):
        log.read(ws.typed(0, n), " ".join(("go", *words[:n])))
        ws.items.insert(0, (-1, "go"))
