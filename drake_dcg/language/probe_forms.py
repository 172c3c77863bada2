"""Forms fresh blind probes showed, read as meant (SPEC 9.4: "the team adds the ones fresh probes show").

Run by the front end right after `read_request` (drake_dcg.inference.front_end), on what the
normaliser made of the instruction. Each rule is a general wording, not a sentence:

- sentences separated by full stops join like "and" (SPEC 8.4: a full stop between sentences
  changes nothing): "go 1m from chair. face it. touch it" is one goal of three verb phrases.
  Only where every sentence begins with a verb, so "There is a white chair over there. Face it."
  keeps its introduction (8.4);
- "´" typed for an apostrophe ("don´t", Spanish keyboards) is the apostrophe;
- Spanish-style sequencing: "after" right after "and" / "then" (or a comma, which the
  normaliser turns into "then") and before a verb or a destination is the stage marker "then"
  ("X and after Y", "first X, after to Y"); "after that" and "after touching X, ..." (SPEC 8.2)
  keep their meaning;
- "back" with no verb after a stage marker (or alone at the start) and before words naming the
  start is "go back" (SPEC 9.2: "go to the table then back here", "..., then back to start"),
  and "(back / return) to start" is "to the start";
- more learners' forms (Spanish L1, blind11), each as SPEC 9.4 reads the plain wording: "look the
  ball" / "look it" -> "look at"; "put you(rself) in front of / at the right of X" -> "go ...";
  "away of", "far of" -> "away from", "far from"; "go to behind X" -> "go behind X"; "the cone
  of the left / right" -> "the cone on the left / right" (8.4's places relative to the robot);
  "without touch it" -> "without touching it"; "(but) not pass near X" -> "while staying away
  from X" (as 9.4's "not coming close to X");
- distances, sides, the start and "between" as people word them (language.place_wording, run
  around the learners' forms: "half metre", "go to sink front", "back to start pos", "go to
  between X and Y");
- emoji carry no goal: they are dropped and listed in `ignored` (SPEC 8.4 lists emoticons with
  courtesy; the output says so, like the reasons of 9.4).
"""
from __future__ import annotations

import re
import unicodedata
from dataclasses import replace

from drake_dcg.language import learner_forms, place_wording
from drake_dcg.lexicon import Lexicon

# a stage marker the normaliser leaves before the next stage's words
_STAGE_BEFORE = frozenset({"then", "and", "finally", "afterwards"})
# after "after", these start a subordinate clause or SPEC 8.2's "after that": not "then"
_AFTER_KEEPS = frozenset({"that", "this", "which", "you", "i", "we", "it", "having", "doing"})
_SENTENCE_GAP = re.compile(r"(?<=\w)\s*\.\s+(?=[A-Za-z])")
_VERB_TAGS = ("VB",)
_EMOJI_CATEGORIES = ("So", "Sk", "Cs", "Co")


def reword(instruction: str, reading, lex: Lexicon):
    """`reading` (a normalize.Reading of `instruction`) with the module's forms applied."""
    from drake_dcg.language.normalize import read_request

    raw = _joined_sentences(instruction.replace("\u00b4", "'"), lex)
    if raw != instruction:
        reading = read_request(raw, lex)
    tokens, emoji = _without_emoji(reading.tokens)
    reading = replace(reading, tokens=_back_as_go(_after_as_then(tokens, lex)), ignored=(*reading.ignored, *emoji))
    reading = place_wording.reword(reading, lex)  # distances, sides, the start, between (reported)
    reading = learner_forms.reword(reading, lex, read_request)  # German, Spanish, French learners' forms (reported)
    reading = place_wording.refine(reading, lex, instruction)  # a goal's distance stated after it
    return replace(reading, tokens=_learners(reading.tokens, lex))


def _starts_with_verb(sentence: str, lex: Lexicon) -> bool:
    words = re.findall(r"[a-z']+", sentence.lower())
    while words and words[0] in ("please", "pls", "plz", "now", "just", "then", "ok", "okay"):
        words = words[1:]
    return bool(words) and any(t in _VERB_TAGS for t in lex.tags(words[0]))


def _joined_sentences(text: str, lex: Lexicon) -> str:
    """Three or more sentences that each begin with a verb, joined by "and" (two already read as
    one goal; a full stop changes nothing, SPEC 8.4)."""
    parts = _SENTENCE_GAP.split(text.strip())
    if len(parts) < 3 or not all(_starts_with_verb(p, lex) for p in parts):
        return text
    return " and ".join(p.strip() for p in parts)


def _is_emoji(token: str) -> bool:
    return all(unicodedata.category(ch) in _EMOJI_CATEGORIES or ch in "\u200d\ufe0f" for ch in token)


def _without_emoji(tokens) -> tuple[tuple[str, ...], tuple[str, ...]]:
    kept = tuple(t for t in tokens if not _is_emoji(t))
    return kept, tuple(t for t in tokens if _is_emoji(t))


def _after_as_then(tokens: tuple[str, ...], lex: Lexicon) -> tuple[str, ...]:
    out: list[str] = []
    for i, t in enumerate(tokens):
        nxt = tokens[i + 1] if i + 1 < len(tokens) else None
        marker = out and out[-1] in ("and", "then")
        if (t == "after" and out and nxt is not None and nxt not in _AFTER_KEEPS and "VBG" not in lex.tags(nxt)
                and (nxt == "to" or "VB" in lex.tags(nxt) or (marker and "DT" in lex.tags(nxt)))):
            # "after to Y", "after go to Y" are no English subordinate clause: the stage marker
            if out[-1] != "then":
                out.append("then")
            continue  # "then after" is "then"
        out.append(t)
    return tuple(out)


def _back_as_go(tokens: tuple[str, ...]) -> tuple[str, ...]:
    out: list[str] = []
    for i, t in enumerate(tokens):
        nxt = tokens[i + 1] if i + 1 < len(tokens) else None
        if t == "back" and (not out or out[-1] in _STAGE_BEFORE) and _to_the_start(tokens[i + 1:]):
            out.append("go")
        if t == "start" and len(out) >= 2 and out[-1] == "to" and out[-2] in ("back", "return", "returns"):
            out.append("the")
        out.append(t)
    return tuple(out)


_PLACE_AFTER_YOU = frozenset({"in", "at", "to", "behind", "near", "next", "beside", "by", "between", "close"})
_TO_DROPPED = frozenset({"behind", "beside", "near"})
_NP_TAGS = frozenset({"NN", "NNS", "JJ", "JJR", "JJS"})  # "the front of the left box": "left" describes
_GO_VERBS = frozenset({"go", "move", "drive", "walk", "come", "get", "head", "return"})


def _learners(tokens: tuple[str, ...], lex: Lexicon) -> tuple[str, ...]:
    out: list[str] = []
    i = 0
    while i < len(tokens):
        t = tokens[i]
        nxt = tokens[i + 1] if i + 1 < len(tokens) else None
        after = tokens[i + 2] if i + 2 < len(tokens) else None
        if t == "look" and nxt is not None and ("DT" in lex.tags(nxt) or nxt in ("it", "them")):
            out += ["look", "at"]
        elif t in ("put", "place") and nxt in ("you", "yourself") and after in _PLACE_AFTER_YOU:
            out.append("go")
            i += 1
        elif t in ("away", "far") and nxt == "of":
            out += [t, "from"]
            i += 1
        elif t == "to" and nxt in _TO_DROPPED and out and out[-1] in _GO_VERBS:
            pass
        elif (t == "of" and nxt == "the" and after in ("left", "right") and out and "NN" in lex.tags(out[-1])
              and (i + 3 >= len(tokens) or not (_NP_TAGS & set(lex.tags(tokens[i + 3])) or tokens[i + 3] == "of"))):
            out.append("on")
        elif t == "without" and nxt is not None and "VB" in lex.tags(nxt) and lex.ing_form(nxt):
            out += ["without", lex.ing_form(nxt)]
            i += 1
        elif t == "not" and nxt == "pass" and after == "near":
            if out and out[-1] == "but":
                out.pop()
            out += ["while", "staying", "away", "from"]
            i += 2
        else:
            out.append(t)
        i += 1
    return tuple(out)


def _to_the_start(rest: tuple[str, ...]) -> bool:
    """What follows a verbless "back" names the start (SPEC 9.2): nothing, "here", "where you
    were", "to (the / your) start(ing point)"; "back to the chair" is left as typed."""
    if not rest or rest[0] in ("here", "where"):
        return True
    if rest[0] != "to":
        return False
    words = [w for w in rest[1:3] if w not in ("the", "your")]
    return bool(words) and words[0] in ("start", "starting", "where", "here")
