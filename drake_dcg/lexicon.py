"""The lexicon: every word drake_dcg understands, loaded from data.

The shipped file is `drake_dcg/data/lexicon.yaml`. A user extends it without
editing the package by passing extra files (or setting `DRAKE_DCG_LEXICON` to a
path list separated by os.pathsep); their entries are merged over the shipped
ones. Scene validation, the grammar, features, saved models and the corpus
generator all read the same `Lexicon`.
"""
from __future__ import annotations

import contextlib
import functools
import hashlib
import json
import math
import os
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable, Iterator

from drake_dcg import yamlio
from drake_dcg.resources import data_dir, default_model_dir

FORMAT_VERSION = 1

VERB_MEANINGS = ("go", "approach", "leave", "touch", "face", "stay_away", "put")
SIZE_PROPERTIES = ("area", "height", "distance")
SIZE_DIRECTIONS = ("max", "min")
DEGREE_TAGS = {"positive": "JJ", "comparative": "JJR", "superlative": "JJS"}
ROBOT_FRAMES = ("gripper", "base")
RELATIONS = ("near", "left", "right", "front", "back", "away")
# Sections holding {word: tag} maps of closed-class words, by grammar role.
FUNCTION_SECTIONS = ("determiners", "instrument_prepositions", "subordinators", "conjunctions",
                     "relative_pronouns", "copulas", "possessives", "sequence_words",
                     "verb_particles", "source_prepositions", "infinitive_markers", "intensifiers",
                     "pronouns", "negation_auxiliaries", "negation_particles", "serial_particles",
                     "partitives", "one_nouns", "touch_particles")
# Schema 2 (SPEC 8.2, 8.3): closed-class words of stages and alternatives, {phrase: tags}
# with one tag per word ("after that": IN DT); drake_dcg.language.structure reads them.
STRUCTURE_SECTIONS = ("stage_adverbs", "stage_next", "stage_first", "stage_after", "stage_before",
                      "subject_pronouns", "disjunctions", "either_words", "exception_words",
                      "indifference", "indefinite_determiners")
# Sections that are rules of the front end, not words a model learnt: an upgraded
# saved lexicon takes the shipped ones (keeping rules of its own the shipped file lacks).
RULE_SECTIONS = ("out_of_scope",)


class LexiconError(ValueError):
    """A lexicon file that cannot be read; the message names the file and entry."""


@dataclass(frozen=True)
class ObjectType:
    name: str
    words: tuple[str, ...]
    size: tuple[float, float, float]
    shape: str = "box"


@dataclass(frozen=True)
class Adjective:
    """A colour or a size/place adjective. Size ones compare `property` and keep the `direction` end."""

    word: str
    kind: str  # "color" | "size"
    tag: str  # JJ | JJR | JJS
    color: str | None = None
    property: str | None = None  # area | height | distance
    direction: str | None = None  # max | min
    degree: str | None = None  # positive | comparative | superlative


@dataclass(frozen=True)
class Preposition:
    """A (possibly multi-word) spatial preposition: one tag per word, the relation it names alone."""

    words: tuple[str, ...]
    tags: tuple[str, ...]
    relation: str

    @property
    def text(self) -> str:
        return " ".join(self.words)


@dataclass(frozen=True)
class OutOfScopeRule:
    """Token sequences that ask for something SPEC section 3 excludes, and what to say instead."""

    what: str
    say: str
    phrases: tuple[tuple[str, ...], ...]
    unless_followed_by: tuple[str, ...] = ()  # words or word sequences ("the robot")


@dataclass(frozen=True)
class _Index:
    tags: dict[str, tuple[str, ...]]
    verbs: dict[str, str]  # base form -> meaning
    ing: dict[str, str]  # base form -> -ing form
    ing_base: dict[str, str]  # -ing form -> base form
    phrasal: dict[tuple[str, ...], str]  # ("keep", "away", "from") -> meaning
    adjectives: dict[str, Adjective]
    parts: dict[str, tuple[str, str]]  # word -> (frame, tag)
    prepositions: dict[tuple[str, ...], Preposition]
    function: dict[str, dict[str, str]]  # section -> {word: tag}
    out_of_scope: tuple[OutOfScopeRule, ...]
    ignored: frozenset[str]
    vocatives: frozenset[str]
    wording: "Wording" = None  # round-2 sections (courtesy, distances), see `_wording`
    plurals: dict = field(default_factory=dict)  # plural noun -> singular (SPEC 8.4)
    counts: dict = field(default_factory=dict)  # count word -> number
    usage_hints: dict = field(default_factory=dict)  # word -> advice (parser's grammar errors)
    spellings: dict = field(default_factory=dict)  # chat spelling -> the words it stands for


@dataclass(frozen=True)
class Lexicon:
    """Typed view of the merged lexicon files.

    `raw` keeps the merged mapping so the language layer can read the sections
    it owns (tags, verbs, function words) without this module knowing them.
    """

    types: dict[str, ObjectType]
    any_type: tuple[str, ...]
    colors: dict[str, tuple[float, float, float, float]]
    raw: dict[str, Any] = field(repr=False)
    sources: tuple[str, ...] = ()

    def type_of_noun(self, word: str) -> str | None:
        """The object type a noun names, '*' for any type, None if not a type noun (plurals too)."""
        for t in self.types.values():
            if word in t.words:
                return t.name
        if word in self.any_type:
            return "*"
        singular = self.plurals().get(word)
        return self.type_of_noun(singular) if singular else None

    def plurals(self) -> dict[str, str]:
        """Plural type nouns -> their singular (SPEC 8.4 "the cones"): the lexicon's `plurals`
        section, else the regular English plural of every type noun."""
        return self._index.plurals

    def counts(self) -> dict[str, int]:
        """Count words before a plural noun ("both", "two"): the lexicon's `counts` section."""
        return self._index.counts

    def digest_source(self) -> dict[str, Any]:
        """The merged mapping, for saving beside a trained model."""
        return self.raw

    def digest(self) -> str:
        """A stable hash of the merged mapping: equal lexicons share caches (grammar, parser)."""
        return self._digest

    @functools.cached_property
    def _digest(self) -> str:
        text = json.dumps(self.raw, sort_keys=True, default=str)
        return hashlib.sha1(text.encode("utf-8")).hexdigest()

    @functools.cached_property
    def _index(self) -> _Index:
        return _index(self)

    # --- typed accessors for the language layer, features and corpus generator ---

    def all_words(self) -> frozenset[str]:
        """Every single token the grammar knows (multi-word entries contribute each word)."""
        return frozenset(self._index.tags)

    def tags(self, word: str) -> tuple[str, ...]:
        """The Penn Treebank tags `word` can carry, () if unknown."""
        return self._index.tags.get(word, ())

    def is_known(self, word: str) -> bool:
        return word in self._index.tags

    def verb_meaning(self, word: str) -> str | None:
        """The meaning (go, approach, leave, touch, face, stay_away, put) of a verb.

        `word` may be a base form ("drive"), an -ing form ("staying"), or a
        multi-word verb ("look at", "keeping away from"). The head of
        multi-word verbs alone ("keep") answers their meaning when they all agree.
        """
        words = tuple(word.split())
        if not words:
            return None
        base = self.verb_base(words[0]) or words[0]
        if len(words) > 1:
            return self.verb_meaning_in(base, words[1:])
        idx = self._index
        if base in idx.verbs:
            return idx.verbs[base]
        meanings = {m for k, m in idx.phrasal.items() if k[0] == base}
        return meanings.pop() if len(meanings) == 1 else None

    def verb_meaning_in(self, verb: str, following: Iterable[str] = ()) -> str | None:
        """The meaning of `verb` followed by the words of its PP: ("keep", ["away", "from", ...]) -> stay_away.

        The longest multi-word verb matching wins; otherwise the verb's own meaning.
        """
        base = self.verb_base(verb) or verb
        following = tuple(following)
        best: tuple[int, str] | None = None
        for key, meaning in self._index.phrasal.items():
            rest = key[1:]
            if key[0] == base and following[: len(rest)] == rest and (best is None or len(rest) > best[0]):
                best = (len(rest), meaning)
        if best is not None:
            return best[1]
        return self._index.verbs.get(base) if base in self._index.verbs else self.verb_meaning(base)

    def verb_base(self, word: str) -> str | None:
        """The base form of a verb given in base or -ing form, None if not a verb."""
        idx = self._index
        if word in idx.ing_base:
            return idx.ing_base[word]
        if word in idx.ing:
            return word
        return None

    def ing_form(self, verb: str) -> str | None:
        """The -ing form of a base verb ("stay" -> "staying")."""
        return self._index.ing.get(verb)

    def verbs(self, meaning: str | None = None) -> dict[str, str]:
        """Base-form single-word verbs -> meaning (only those with `meaning` if given)."""
        return {w: m for w, m in self._index.verbs.items() if meaning is None or m == meaning}

    def phrasal_verbs(self) -> dict[str, str]:
        """Multi-word verbs ("keep away from") -> meaning."""
        return {" ".join(k): m for k, m in self._index.phrasal.items()}

    def verb_heads(self) -> frozenset[str]:
        """Every base form that is tagged VB: single-word verbs and heads of multi-word ones."""
        return frozenset(self._index.ing)

    def adjective(self, word: str) -> Adjective | None:
        """The colour or size adjective `word`, None otherwise."""
        return self._index.adjectives.get(word)

    def size_adjectives(self) -> dict[str, Adjective]:
        return {w: a for w, a in self._index.adjectives.items() if a.kind == "size"}

    def robot_part(self, word: str) -> str | None:
        """The frame a robot-part word names: 'gripper' or 'base'; None if not a part."""
        part = self._index.parts.get(word)
        return part[0] if part else None

    def robot_parts(self) -> dict[str, str]:
        return {w: p[0] for w, p in self._index.parts.items()}

    def robot_part_tag(self, word: str) -> str | None:
        part = self._index.parts.get(word)
        return part[1] if part else None

    def preposition(self, words: str | Iterable[str]) -> Preposition | None:
        """The spatial preposition with these words ("in front of" or its tokens), None otherwise."""
        key = tuple(words.split()) if isinstance(words, str) else tuple(words)
        return self._index.prepositions.get(key)

    def prepositions(self) -> tuple[Preposition, ...]:
        return tuple(self._index.prepositions.values())

    def function_words(self, section: str) -> dict[str, str]:
        """{word: tag} of one closed-class section (determiners, conjunctions, subordinators, ...)."""
        return dict(self._index.function.get(section, {}))

    def out_of_scope_rules(self) -> tuple[OutOfScopeRule, ...]:
        return self._index.out_of_scope

    def ignored_words(self) -> frozenset[str]:
        """Politeness words dropped before parsing ("please")."""
        return self._index.ignored

    def wording(self) -> "Wording":
        """The round-2 sections: courtesy phrases, distance units, number words, qualifiers."""
        return self._index.wording

    def usage_hint(self, word: str, before_failure: bool = False) -> str:
        """The lexicon's advice for `word` standing where the grammar cannot take it, or (with
        `before_failure`) for `word` followed by a word the grammar cannot take after it ("the
        left chair"); "" if none. The `usage_hints` section: an entry is the advice for the word
        itself, or a mapping with `itself` and/or `next_word`."""
        return self._index.usage_hints.get(word, {}).get("next_word" if before_failure else "itself", "")

    def spelling_suggestion(self, word: str) -> str | None:
        """The words a chat spelling stands for ("ur" -> "your"), offered for an unknown word
        instead of the nearest spelling ("or"); never applied (SPEC 8.4). The `spellings` section."""
        return self._index.spellings.get(word)

    def vocatives(self) -> frozenset[str]:
        """Words addressing the robot ("robot, go to the box"), dropped at the start or end of an instruction."""
        return self._index.vocatives


# Lists that are one value (a size, an RGBA colour, one tag per word): replaced, never united.
_VALUE_LISTS = ("size", "tags")


def _merge(base: dict, extra: dict) -> dict:
    """`extra` over `base`: mappings merge, word lists unite, other values (sizes, tags, colours) are replaced.

    Out-of-scope rules are named by their `what`: a rule of `extra` replaces the
    rules of `base` with the same `what` (so a newer release's version of a rule,
    or a user's, wins), other rules are added.
    """
    out = dict(base)
    for key, value in extra.items():
        old = out.get(key)
        if isinstance(value, dict) and isinstance(old, dict):
            out[key] = _merge(old, value)
        elif (isinstance(value, list) and isinstance(old, list) and key not in _VALUE_LISTS
              and not any(isinstance(x, (int, float)) for x in [*old, *value])):
            try:
                out[key] = list(dict.fromkeys([*old, *value]))
            except TypeError:  # lists of mappings (out_of_scope rules): `extra`'s rules replace those named alike
                whats = {r.get("what") for r in value if isinstance(r, dict)}
                out[key] = [r for r in old if not (isinstance(r, dict) and r.get("what") in whats)] + value
        else:
            out[key] = value
    return out


def _read(path: Path) -> dict:
    try:
        with open(path, encoding="utf-8") as f:  # parsed once, then read from derived_cache's JSON
            data = yamlio.load_cached(f.read(), "lexicon-yaml", default_model_dir()) or {}
    except OSError as e:
        raise LexiconError(f"{path}: cannot read lexicon: {e.strerror}") from None
    except UnicodeDecodeError:
        raise LexiconError(f"{path}: not UTF-8 text (expected a lexicon file)") from None
    except yamlio.YAMLError as e:
        raise LexiconError(f"{path}: not valid YAML: {e}") from None
    except RecursionError:
        raise LexiconError(f"{path}: not usable YAML: nested too deeply") from None
    if not isinstance(data, dict):
        raise LexiconError(f"{path}: a lexicon file must be a mapping")
    _refuse_booleans(data, str(path))
    version = data.get("format_version", FORMAT_VERSION)
    if version != FORMAT_VERSION:
        raise LexiconError(f"{path}: format_version {version} is not supported (expected {FORMAT_VERSION})")
    return normalise(data, str(path))


# Entries whose value is a word or a list of words (besides every mapping key and list item).
_WORD_VALUED = ("words", "phrases", "unless_followed_by", *("any_type", "vocatives", "ignored_words"))


def _refuse_booleans(node: Any, where: str, path: str = "") -> None:
    """Refuse a word YAML read as a boolean: bare on, off, yes, no, y, n, true and false are
    booleans in YAML 1.1, so `unless_followed_by: [on]` or `prepositions: {on: ...}` would
    silently hold true instead of the word. Every mapping key and list item of a lexicon file
    is a word or an entry, never a boolean; so are the values of word entries (`words`,
    `phrases`, a verb meaning's words)."""
    def refuse(at: str, value: bool) -> None:
        spellings = "on, yes, y or true" if value else "off, no, n or false"
        raise LexiconError(f"{where}: {at}: YAML reads a bare {spellings} as the boolean {str(value).lower()}, "
                           f"not a word: put the word in quotes (e.g. \"{'on' if value else 'off'}\")")
    if isinstance(node, dict):
        for key, value in node.items():
            here = f"{path}.{key}" if path else str(key)
            if isinstance(key, bool):
                refuse(path or "top level", key)
            if isinstance(value, bool) and (key in _WORD_VALUED or path == "verbs"):
                refuse(here, value)
            _refuse_booleans(value, where, here)
    elif isinstance(node, list):
        for i, value in enumerate(node):
            if isinstance(value, bool):
                refuse(f"{path}[{i}]", value)
            _refuse_booleans(value, where, f"{path}[{i}]")


# What the tokenizer (language.tokenize) can hand the grammar as one token: a run of letters or
# digits, with inner hyphens or apostrophes ("o'clock", "x-ray"), or a split-off clitic ("'s",
# "n't"). Anything else (a space, a double quote, punctuation) can never be typed.
_TOKEN = re.compile(r"^(?:[^\W_]+(?:[-'][^\W_]+)*|'[^\W_]+|n't)$")
# Sections whose value is {key: ...}; a list or a string there is a mistake, not a shorthand.
_MAPPING_SECTIONS = ("types", "size_adjectives", "robot_parts", "verbs", "phrasal_verbs", "ing_forms",
                     "prepositions", *FUNCTION_SECTIONS)
_WORD_LIST_SECTIONS = ("any_type", "vocatives", "ignored_words")


def _word(where: str, value: Any, several: bool = False) -> str:
    """One lexicon word, lower-cased (instructions are lower-cased before matching); refused if
    the tokenizer could never produce it (or, unless `several`, if it has several words)."""
    if isinstance(value, bool) or not isinstance(value, (str, int)):
        raise LexiconError(f"{where}: a word expected, got {value!r}")
    text = " ".join(str(value).lower().split())
    parts = text.split(" ") if text else []
    if not parts:
        raise LexiconError(f"{where}: an empty word")
    if len(parts) > 1 and not several:
        raise LexiconError(f"{where}: '{text}' has several words; a word here is one word "
                           f"(e.g. '{parts[-1]}')")
    for w in parts:
        if not _TOKEN.match(w):
            raise LexiconError(f"{where}: '{w}' can never be typed: the tokenizer splits or drops its "
                               f"characters (use letters, digits and inner - or ')")
    return text


def _numbers(where: str, value: Any, n: tuple[int, ...], low: float, high: float | None = None) -> list[float]:
    if not isinstance(value, (list, tuple)) or len(value) not in n:
        raise LexiconError(f"{where}: {' or '.join(map(str, n))} numbers expected, got {value!r}")
    out = []
    for v in value:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise LexiconError(f"{where}: numbers expected, got {v!r}")
        if v < low or (high is not None and v > high) or (low == 0 and v == 0 and high is None):
            bound = f"between {low:g} and {high:g}" if high is not None else "positive"
            raise LexiconError(f"{where}: numbers {bound} expected, got {v!r}")
        out.append(float(v))
    return out


def normalise(data: dict, where: str, complete: bool = False) -> dict:
    """One lexicon file (or saved mapping) checked for shape and put in canonical form, each
    error naming the file and entry: sections of the right kind, words lower-cased and one token
    each (a string where a list of words goes is that one word), sizes and colours as numbers,
    a colour list as a mapping (so it adds to the shipped colours instead of replacing them).
    `complete`: the merged lexicon, where every type needs its words (a user file may change
    only a shipped type's size)."""
    out = dict(data)
    for section in _MAPPING_SECTIONS:
        if out.get(section) is not None and not isinstance(out[section], dict):
            raise LexiconError(f"{where}: {section}: a mapping expected (name: entry on each line), "
                               f"got a {type(out[section]).__name__}")
    if out.get("types"):
        types = {}
        for name, entry in out["types"].items():
            label = f"{where}: types.{name}"
            if not isinstance(entry, dict) or (complete and "words" not in entry):
                raise LexiconError(f"{label}: needs 'words' (and optionally size, shape)")
            entry = dict(entry)
            if "words" in entry:
                words = entry["words"] if isinstance(entry["words"], list) else [entry["words"]]
                entry["words"] = list(dict.fromkeys(_word(f"{label}.words", w) for w in words))
            if entry.get("size") is not None:
                entry["size"] = _numbers(f"{label}.size", entry["size"], (3,), 0.0)
            types[str(name)] = entry
        out["types"] = types
    colors = out.get("colors")
    if colors is not None:
        if isinstance(colors, (list, str)):
            colors = {c: None for c in (colors if isinstance(colors, list) else [colors])}
        if not isinstance(colors, dict):
            raise LexiconError(f"{where}: colors: a mapping of colour: [r, g, b, a] expected")
        out["colors"] = {_word(f"{where}: colors.{c}", c): (None if rgba is None else
                         _numbers(f"{where}: colors.{c}", rgba, (3, 4), 0.0, 1.0)) for c, rgba in colors.items()}
    if out.get("verbs"):
        out["verbs"] = {meaning: [_word(f"{where}: verbs.{meaning}", w, several=True)  # _index says where to go
                                  for w in (words if isinstance(words, list) else [words])]
                        for meaning, words in out["verbs"].items()}
    for section in _WORD_LIST_SECTIONS:
        value = out.get(section)
        if value is not None:
            out[section] = [_word(f"{where}: {section}", w) for w in (value if isinstance(value, list) else [value])]
    for section in ("size_adjectives", "robot_parts"):
        if out.get(section):
            out[section] = {_word(f"{where}: {section}.{w}", w): e for w, e in out[section].items()}
    for section in ("prepositions", "phrasal_verbs", *FUNCTION_SECTIONS):
        if out.get(section):
            out[section] = {_word(f"{where}: {section}.{w}", w, several=True): e for w, e in out[section].items()}
    return out


def _shape(value) -> str:
    """A YAML value's shape as a lexicon file's author would name it."""
    return "a mapping" if isinstance(value, dict) else "a list" if isinstance(value, list) else "a value"


def _check_shapes(data: dict, base: dict, where: str, at: tuple[str, ...] = ()) -> None:
    """A file's section shaped unlike the same section of the lexicon it adds to (a list where a
    mapping is: `learners: {words: [x]}`) is refused naming the file, the section and the shape
    expected, when the file is loaded: merged, it reaches code that reads a mapping (a bare
    traceback) or is refused later under the model's name instead of the file's."""
    for key, value in data.items():
        old = base.get(key)
        path = ".".join((*at, str(key)))
        if isinstance(old, (dict, list)) and isinstance(value, (dict, list)) and type(old) is not type(value):
            first = next(iter(old), None) if isinstance(old, dict) else None
            like = f" (as the lexicon it adds to has it: {key}: {{{first}: ...}})" if first is not None else ""
            text = repr(value)
            raise LexiconError(f"{where}: {path}: {_shape(old)} expected{like}, got {_shape(value)} "
                               f"{text if len(text) <= 60 else text[:57] + '...'}")
        if isinstance(value, dict) and isinstance(old, dict):
            _check_shapes(value, old, where, (*at, str(key)))


def _check_type_words(types: dict, where: str, earlier: dict | None = None) -> None:
    """A noun names one type: a word listed by two types (in one file, or a user file's type
    against a shipped one) would make the parser pick one silently."""
    owner: dict[str, str] = {}
    for source in (earlier or {}, types):
        for name, entry in source.items():
            for w in (entry.get("words") or []) if isinstance(entry, dict) else []:
                other = owner.get(w)
                if other is not None and other != name:
                    raise LexiconError(f"{where}: types.{name}.words: '{w}' already names type '{other}'; "
                                       f"a word names one type (drop it from one of them)")
                owner[w] = name


def _build(raw: dict, sources: tuple[str, ...]) -> Lexicon:
    where = ", ".join(sources)
    raw = normalise(raw, where, complete=True)
    _check_type_words(raw.get("types") or {}, where)
    types: dict[str, ObjectType] = {}
    for name, entry in (raw.get("types") or {}).items():
        if not isinstance(entry, dict) or "words" not in entry:
            raise LexiconError(f"{where}: types.{name}: needs 'words' (and optionally size, shape)")
        size = entry.get("size", [0.4, 0.4, 0.4])
        if len(size) != 3 or any(float(s) <= 0 for s in size):
            raise LexiconError(f"{where}: types.{name}.size: three positive numbers expected, got {size}")
        shape = entry.get("shape", "box")
        if shape not in ("box", "cylinder", "sphere", "table"):
            raise LexiconError(f"{where}: types.{name}.shape: '{shape}' is not box, cylinder, sphere or table")
        types[name] = ObjectType(name, tuple(entry["words"]), tuple(float(s) for s in size), shape)
    colors_raw = raw.get("colors") or {}
    if isinstance(colors_raw, list):
        colors_raw = {c: [0.5, 0.5, 0.5, 1.0] for c in colors_raw}
    colors = {c: tuple(float(x) for x in (rgba or [0.5, 0.5, 0.5, 1.0])) for c, rgba in colors_raw.items()}
    lex = Lexicon(types=types, any_type=tuple(raw.get("any_type") or ()), colors=colors, raw=raw, sources=sources)
    lex._index  # check the language sections now, so a bad file fails when loaded
    return lex


def regular_ing(verb: str) -> str:
    """A regular -ing form from spelling, for verbs the lexicon gives none (scoot -> scooting)."""
    if verb.endswith("ie"):
        return verb[:-2] + "ying"
    if verb.endswith("e") and not verb.endswith(("ee", "ye", "oe")) and len(verb) > 2:
        return verb[:-1] + "ing"
    if re.fullmatch(r"[^aeiou]*[aeiou][^aeiouwxy]", verb):
        return verb + verb[-1] + "ing"
    return verb + "ing"


def _words_of(where: str, section: str, value: Any) -> list[str]:
    if isinstance(value, str):
        value = [value]
    if not isinstance(value, list) or not all(isinstance(w, str) and w.strip() for w in value):
        raise LexiconError(f"{where}: {section}: a list of words expected, got {value!r}")
    return [w.strip().lower() for w in value]


def _phrases_with_tags(where: str, section: str, entries: Any) -> dict[str, str]:
    """{phrase: "TAG TAG"} of a STRUCTURE_SECTIONS section, one tag per word checked."""
    if not isinstance(entries, dict):
        raise LexiconError(f"{where}: {section}: a mapping of phrase: tags expected")
    out: dict[str, str] = {}
    for phrase, ptags in entries.items():
        words, tags = str(phrase).lower().split(), str(ptags).split()
        if not words or len(words) != len(tags):
            raise LexiconError(f"{where}: {section}.{phrase}: {len(words)} words but {len(tags)} tags")
        out[" ".join(words)] = " ".join(tags)
    return out


def _index(lex: Lexicon) -> _Index:
    """Check the language sections and build the word -> tag/class maps once per lexicon."""
    raw, where = lex.raw, ", ".join(lex.sources)
    tags: dict[str, list[str]] = {}

    def tag(word: str, t: str) -> None:
        for w in word.split():
            lst = tags.setdefault(w, [])
            if t not in lst:
                lst.append(t)

    for t in lex.types.values():
        for w in t.words:
            tag(w, "NN")
    for w in lex.any_type:
        tag(w, "NN")
    adjectives: dict[str, Adjective] = {}
    for c in lex.colors:
        adjectives[c] = Adjective(c, "color", "JJ", color=c)
        tag(c, "JJ")
    for w, entry in (raw.get("size_adjectives") or {}).items():
        label = f"{where}: size_adjectives.{w}"
        if not isinstance(entry, dict):
            raise LexiconError(f"{label}: a mapping with property, direction, degree expected")
        prop, direction, degree = entry.get("property"), entry.get("direction"), entry.get("degree", "positive")
        if prop not in SIZE_PROPERTIES:
            raise LexiconError(f"{label}.property: '{prop}' is not one of {', '.join(SIZE_PROPERTIES)}")
        if direction not in SIZE_DIRECTIONS:
            raise LexiconError(f"{label}.direction: '{direction}' is not max or min")
        if degree not in DEGREE_TAGS:
            raise LexiconError(f"{label}.degree: '{degree}' is not one of {', '.join(DEGREE_TAGS)}")
        adjectives[w] = Adjective(w, "size", DEGREE_TAGS[degree], property=prop, direction=direction, degree=degree)
        tag(w, DEGREE_TAGS[degree])

    parts: dict[str, tuple[str, str]] = {}
    for w, entry in (raw.get("robot_parts") or {}).items():
        entry = entry if isinstance(entry, dict) else {"frame": entry}
        frame, t = entry.get("frame"), entry.get("tag", "NN")
        if frame not in ROBOT_FRAMES:
            raise LexiconError(f"{where}: robot_parts.{w}.frame: '{frame}' is not gripper or base")
        if t not in ("NN", "PRP"):
            raise LexiconError(f"{where}: robot_parts.{w}.tag: '{t}' is not NN or PRP")
        parts[w] = (frame, t)
        tag(w, t)

    verbs: dict[str, str] = {}
    for meaning, words in (raw.get("verbs") or {}).items():
        if meaning not in VERB_MEANINGS:
            raise LexiconError(f"{where}: verbs.{meaning}: not a verb meaning ({', '.join(VERB_MEANINGS)})")
        for w in _words_of(where, f"verbs.{meaning}", words):
            if " " in w:
                raise LexiconError(f"{where}: verbs.{meaning}: '{w}' has several words; list it under phrasal_verbs")
            verbs[w] = meaning

    prepositions: dict[tuple[str, ...], Preposition] = {}
    for text, entry in (raw.get("prepositions") or {}).items():
        label = f"{where}: prepositions.{text}"
        words = tuple(str(text).lower().split())
        if not isinstance(entry, dict) or "tags" not in entry:
            raise LexiconError(f"{label}: a mapping with tags (one per word) and relation expected")
        ptags = tuple(entry["tags"])
        if len(ptags) != len(words):
            raise LexiconError(f"{label}.tags: {len(words)} words but {len(ptags)} tags")
        relation = entry.get("relation", "near")
        if relation not in RELATIONS:
            raise LexiconError(f"{label}.relation: '{relation}' is not one of {', '.join(RELATIONS)}")
        prepositions[words] = Preposition(words, ptags, relation)
        for w, t in zip(words, ptags):
            tag(w, t)

    phrasal: dict[tuple[str, ...], str] = {}
    for text, meaning in (raw.get("phrasal_verbs") or {}).items():
        words = tuple(str(text).lower().split())
        label = f"{where}: phrasal_verbs.{text}"
        if len(words) < 2:
            raise LexiconError(f"{label}: a multi-word verb needs a verb and the words of its preposition")
        if meaning not in VERB_MEANINGS:
            raise LexiconError(f"{label}: '{meaning}' is not a verb meaning ({', '.join(VERB_MEANINGS)})")
        rest = words[1:]
        if not any(p[: len(rest)] == rest for p in prepositions):
            raise LexiconError(f"{label}: '{' '.join(rest)}' does not start any preposition of the lexicon")
        phrasal[words] = meaning

    ing_given = {str(k): str(v) for k, v in (raw.get("ing_forms") or {}).items()}
    ing: dict[str, str] = {}
    for base in [*verbs, *(k[0] for k in phrasal)]:
        ing[base] = ing_given.get(base) or regular_ing(base)
    for base, form in ing.items():
        tag(base, "VB")
        tag(form, "VBG")
    ing_base = {form: base for base, form in ing.items()}

    function: dict[str, dict[str, str]] = {}
    for section in FUNCTION_SECTIONS:
        entries = raw.get(section) or {}
        if not isinstance(entries, dict):
            raise LexiconError(f"{where}: {section}: a mapping of word: tag expected")
        function[section] = {str(w).lower(): str(t) for w, t in entries.items()}
        for w, t in function[section].items():
            tag(w, t)

    for section in STRUCTURE_SECTIONS:
        function[section] = _phrases_with_tags(where, section, raw.get(section) or {})
        for phrase, ptags in function[section].items():
            for w, t in zip(phrase.split(), ptags.split()):
                tag(w, t)

    rules = []
    for i, entry in enumerate(raw.get("out_of_scope") or []):
        label = f"{where}: out_of_scope[{i}]"
        if not isinstance(entry, dict) or not {"what", "say", "phrases"} <= set(entry):
            raise LexiconError(f"{label}: needs what, say and phrases")
        phrases = tuple(tuple(p.lower().split()) for p in _words_of(where, f"out_of_scope[{i}].phrases",
                                                                    entry["phrases"]))
        rules.append(OutOfScopeRule(str(entry["what"]), str(entry["say"]), phrases,
                                    tuple(" ".join(str(a).lower().split())
                                          for a in entry.get("unless_followed_by") or ())))
    wording = _wording(raw, where, tag)
    given = {str(k).lower(): str(v).lower() for k, v in (raw.get("plurals") or {}).items()}
    plurals: dict[str, str] = {}
    for noun in [*(w for t in lex.types.values() for w in t.words), *lex.any_type]:
        plural = given.get(noun) or (noun + "es" if noun.endswith(("s", "x", "ch", "sh")) else noun + "s")
        plurals[plural] = noun
        tag(plural, "NNS")
    counts: dict[str, int] = {}
    for w_, n_ in (raw.get("counts") or {}).items():
        if isinstance(n_, bool) or not isinstance(n_, int) or n_ < 2:
            raise LexiconError(f"{where}: counts.{w_}: a whole number of at least 2 expected, got {n_!r}")
        counts[str(w_).lower()] = n_
        tag(str(w_).lower(), "CD")
    for w_ in (raw.get("motion_adjectives") or {}):  # SPEC 8.4 moving / still
        tag(str(w_).lower(), "JJ")
    for section in ("introducers", "intro_places"):  # SPEC 8.4 introducing sentences (language/bearing.py)
        for phrase, tags_ in (raw.get(section) or {}).items():
            words_ = str(phrase).lower().split()
            tags_ = str(tags_).split()
            if len(tags_) != len(words_):
                raise LexiconError(f"{where}: {section}.{phrase}: {len(words_)} words but {len(tags_)} tags")
            for x, t in zip(words_, tags_):
                tag(x, str(t))
    for section in ("bearings", "landmark_superlatives"):  # SPEC 8.4 describing phrases (language/bearing.py)
        entries = raw.get(section) or {}
        if not isinstance(entries, dict):
            raise LexiconError(f"{where}: {section}: a mapping of phrase: value expected")
        for phrase in entries:
            for x in str(phrase).lower().split():
                if x not in tags:  # known words keep their own tags ("to", "the", "your")
                    tag(x, "IN")
    hints = raw.get("usage_hints") or {}
    if not isinstance(hints, dict):
        raise LexiconError(f"{where}: usage_hints: a mapping of word: advice expected")
    usage_hints: dict[str, dict[str, str]] = {}
    for w_, h_ in hints.items():
        h_ = {"itself": h_} if isinstance(h_, str) else h_
        if not (isinstance(h_, dict) and h_ and set(h_) <= {"itself", "next_word"}
                and all(isinstance(v, str) and v.strip() for v in h_.values())):
            raise LexiconError(f"{where}: usage_hints.{w_}: advice (text) expected, or a mapping with "
                               f"itself and/or next_word (text each)")
        usage_hints[str(w_).lower()] = {k: v.strip() for k, v in h_.items()}
    spell = raw.get("spellings") or {}
    if not isinstance(spell, dict) or not all(isinstance(k, str) and isinstance(v, str) and v.strip()
                                              for k, v in spell.items()):
        raise LexiconError(f"{where}: spellings: a mapping of spelling: the words it stands for (text) expected")
    spellings = {k.lower(): " ".join(v.lower().split()) for k, v in spell.items()}
    ignored = frozenset(_words_of(where, "ignored_words", raw.get("ignored_words") or []))
    vocatives = frozenset(_words_of(where, "vocatives", raw.get("vocatives") or []))
    return _Index(tags={w: tuple(t) for w, t in tags.items()}, verbs=verbs, ing=ing, ing_base=ing_base,
                  phrasal=phrasal, adjectives=adjectives, parts=parts, prepositions=prepositions,
                  function=function, out_of_scope=tuple(rules), ignored=ignored, vocatives=vocatives,
                  wording=wording, plurals=plurals, counts=counts, usage_hints=usage_hints,
                  spellings=spellings)


@dataclass(frozen=True)
class Wording:
    """SPEC 8.1 / 8.4 word lists of the lexicon (sections courtesy, distance_units,
    number_words, distance_qualifiers, distance_prepositions)."""

    courtesy_anywhere: tuple[tuple[str, ...], ...] = ()
    courtesy_leading: tuple[tuple[str, ...], ...] = ()
    courtesy_trailing: tuple[tuple[str, ...], ...] = ()
    before_ing: tuple[tuple[str, ...], ...] = ()
    units: dict[str, float] = field(default_factory=dict)  # unit word -> metres
    numbers: dict[tuple[str, ...], float] = field(default_factory=dict)  # ("half", "a") -> 0.5
    qualifiers: dict[tuple[str, ...], str] = field(default_factory=dict)  # ("at", "least") -> at_least
    distance_prepositions: dict[tuple[str, ...], tuple[str, ...]] = field(default_factory=dict)  # words -> tags


QUALIFIER_MEANINGS = ("at_most", "at_least", "about")


def _wording(raw: dict, where: str, tag) -> Wording:
    """Check the round-2 sections and tag their words (so they are known to the parser)."""
    def phrases(section: str, value) -> tuple[tuple[str, ...], ...]:
        return tuple(tuple(p.split()) for p in _words_of(where, section, value or []))

    court = raw.get("courtesy") or {}
    if not isinstance(court, dict):
        raise LexiconError(f"{where}: courtesy: a mapping with anywhere, leading, trailing expected")
    units: dict[str, float] = {}
    for w, metres in (raw.get("distance_units") or {}).items():
        try:
            units[str(w).lower()] = float(metres)
        except (TypeError, ValueError):
            raise LexiconError(f"{where}: distance_units.{w}: metres per unit expected, got {metres!r}") from None
        if not units[str(w).lower()] > 0:
            raise LexiconError(f"{where}: distance_units.{w}: must be positive")
        tag(str(w).lower(), "NN")
    numbers: dict[tuple[str, ...], float] = {}
    for w, value in (raw.get("number_words") or {}).items():
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise LexiconError(f"{where}: number_words.{w}: a number expected, got {value!r}")
        numbers[tuple(str(w).lower().split())] = float(value)
    qualifiers: dict[tuple[str, ...], str] = {}
    for text, meaning in (raw.get("distance_qualifiers") or {}).items():
        if meaning not in QUALIFIER_MEANINGS:
            raise LexiconError(f"{where}: distance_qualifiers.{text}: '{meaning}' is not one of "
                               f"{', '.join(QUALIFIER_MEANINGS)}")
        key = tuple(str(text).lower().split())
        qualifiers[key] = meaning
        for w in key:
            tag(w, "RB")
    dpreps: dict[tuple[str, ...], tuple[str, ...]] = {}
    for text, entry in (raw.get("distance_prepositions") or {}).items():
        key = tuple(str(text).lower().split())
        tags = tuple((entry or {}).get("tags") or ["IN"] * len(key)) if isinstance(entry, dict) else ("IN",) * len(key)
        if len(tags) != len(key):
            raise LexiconError(f"{where}: distance_prepositions.{text}.tags: {len(key)} words but {len(tags)} tags")
        dpreps[key] = tags
        for w, t in zip(key, tags):
            tag(w, t)
    return Wording(phrases("courtesy.anywhere", court.get("anywhere")), phrases("courtesy.leading", court.get("leading")),
                   phrases("courtesy.trailing", court.get("trailing")), phrases("courtesy.before_ing", court.get("before_ing")),
                   units, numbers, qualifiers, dpreps)


def lexicon_paths(extra: Iterable[str | Path] = ()) -> tuple[Path, ...]:
    paths = [data_dir() / "lexicon.yaml"]
    env = os.environ.get("DRAKE_DCG_LEXICON")
    if env:
        paths += [Path(p) for p in env.split(os.pathsep) if p]
    paths += [Path(p) for p in extra]
    return tuple(paths)


@contextlib.contextmanager
def extra_lexicon(path: str | Path) -> Iterator[None]:
    """Add `path` to DRAKE_DCG_LEXICON for the block, then restore it.

    For the steps that take no lexicon argument (case loading checks scenes
    against the lexicon in use), as a user's script would set the variable.
    """
    old = os.environ.get("DRAKE_DCG_LEXICON")
    os.environ["DRAKE_DCG_LEXICON"] = str(path) if not old else os.pathsep.join([old, str(path)])
    try:
        yield
    finally:
        if old is None:
            os.environ.pop("DRAKE_DCG_LEXICON", None)
        else:
            os.environ["DRAKE_DCG_LEXICON"] = old


def load_lexicon(extra: Iterable[str | Path] = ()) -> Lexicon:
    """The shipped lexicon merged with `extra` files (and DRAKE_DCG_LEXICON)."""
    paths = lexicon_paths(extra)
    return _cached(tuple(str(p) for p in paths))


def lexicon_version(raw: dict) -> int:
    """The release of the shipped word lists a mapping was made from (1 before versions were recorded)."""
    try:
        return int(raw.get("lexicon_version", 1))
    except (TypeError, ValueError):
        raise LexiconError(f"lexicon_version: an integer expected, got {raw.get('lexicon_version')!r}") from None


@functools.lru_cache(maxsize=1)
def _shipped_raw() -> dict:
    """The shipped file alone (read once; never mutated: merging copies what it changes)."""
    return _read(data_dir() / "lexicon.yaml")


def upgrade(raw: dict) -> dict:
    """A mapping saved from an older shipped lexicon, with the current release's words and rules.

    The saved entries win (a model keeps the words and classes it was trained
    with, a user's additions included); the shipped file adds what is newer:
    words, word classes, sections, and its front-end rules (RULE_SECTIONS).
    A mapping of the current release is returned unchanged.
    """
    shipped = _shipped_raw()
    if lexicon_version(raw) >= lexicon_version(shipped):
        return raw
    out = _merge(shipped, {k: v for k, v in raw.items() if k not in RULE_SECTIONS})
    for section in RULE_SECTIONS:
        rules = list(shipped.get(section) or [])
        known = {r.get("what") for r in rules if isinstance(r, dict)}
        rules += [r for r in raw.get(section) or [] if not (isinstance(r, dict) and r.get("what") in known)]
        out[section] = rules
    out["lexicon_version"] = lexicon_version(shipped)
    return out


def from_mapping(raw: dict, source: str = "<model>") -> Lexicon:
    """A lexicon from an already merged mapping (as saved with a model), upgraded if older (see `upgrade`)."""
    return _build(upgrade(raw), (source,))


@functools.lru_cache(maxsize=16)
def _cached(paths: tuple[str, ...]) -> Lexicon:
    raw: dict = {}
    for p in paths:
        data = _read(Path(p))
        _check_shapes(data, raw, p)
        _check_type_words(data.get("types") or {}, p, earlier=raw.get("types"))
        raw = _merge(raw, data)
    return _build(raw, paths)
