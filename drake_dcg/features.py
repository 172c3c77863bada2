"""Features of the grounding models, vectorised per world and per phrase.

A factor scores one candidate grounding of one phrase: its value phi
(true/false for NP objects and PP regions; inactive/active/inverted for VP
constraint variables) is scored by w . f(phi, candidate, phrase, children's
groundings, world). Every feature is a conjunction of

- a *language* feature of the phrase (computed once per phrase, `PhraseInfo`):
  its words and tags and, above all, their lexicon classes (verb meaning,
  type noun, colour word, size adjective, robot part, preposition relation),
  plus scene-free context from the children's groundings (a robot part named,
  a while/without clause), and
- a *candidate* feature (a fixed template list per phrase kind, computed for
  all candidates at once with numpy): candidate properties (kind, relation,
  parent, window), agreement with the phrase's words (type, colour, part),
  world geometry (extremes among the objects the other words narrow to,
  satisfying a region of a child PP) and agreement with children's groundings.

So the model's weights are a tensor W[lang, template, phi] and a phrase
scores all its candidates at once: scores = C @ W[lang].sum(0), C a sparse
candidate x template matrix. Class features are what generalise to synonyms
never seen in training; raw words are kept only where no class applies.
"""
from __future__ import annotations

import functools

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Iterable, Sequence

import numpy as np

from drake_dcg import spatial
from drake_dcg.language.bearing import bearing_of, superlative_of
from drake_dcg.language.distance import stated_distance
from drake_dcg.language.phrase import Phrase
from drake_dcg.lexicon import Lexicon, Preposition
from drake_dcg.world import FAR_M, NEAR_M, WorldModel

if TYPE_CHECKING:  # the space lives in the inference layer, below this one
    import scipy.sparse as sp  # imported where a matrix is built (training): grounding uses none

    from drake_dcg.inference.space import SpaceConfig, SymbolSpace

KINDS = ("NP", "PP", "VP")
N_VALUES = {"NP": 2, "PP": 2, "VP": 3}

# ---------------------------------------------------------------------------
# Word classes (the lexicon is their one source: drake_dcg/data/lexicon.yaml and user files)

# Region relation of a lexicon preposition relation (the symbol space calls "away" "far").
_REGION_OF = {"away": "far"}


@functools.lru_cache(maxsize=256)
def _taught_verb(word: str, following: tuple[str, ...]) -> bool:
    """Whether a verb (with the words after it, for phrasal verbs and -ing forms) has no meaning in
    the shipped lexicon file: a word a user's lexicon file adds. A shipped verb's factors read its
    meaning class alone (the shipped corpora draw a class's verbs alike, so a verb word would only
    fit noise: "wait 1 m from the sink" lost its band when it had one); a taught verb is read by
    its word too (`vw=`), beside its class."""
    return _shipped_lexicon().verb_meaning_in(word, following) is None


@functools.lru_cache(maxsize=1)
def _shipped_lexicon() -> Lexicon:
    from drake_dcg.lexicon import _shipped_raw, from_mapping

    return from_mapping(_shipped_raw(), "<shipped lexicon>")


class WordClasses:
    """Lexicon classes of words, the features that generalise to unseen synonyms.

    Every class comes from the lexicon (no word table of its own): a user file adds words
    by merging over the shipped lexicon, and a saved model's lexicon is merged with the
    current one when it is loaded (`DCGModel.load`), so every section is present."""

    def __init__(self, lexicon: Lexicon):
        self.lexicon = lexicon
        self.colors = frozenset(lexicon.colors)
        self._instrument = frozenset(lexicon.function_words("instrument_prepositions"))
        self._heads = _place_heads(lexicon)

    def noun_type(self, word: str) -> str | None:
        return self.lexicon.type_of_noun(word)

    def part(self, word: str) -> str | None:
        return self.lexicon.robot_part(word)

    def size(self, word: str) -> tuple[str, str] | None:
        adj = self.lexicon.adjective(word)
        return (adj.property, adj.direction) if adj is not None and adj.kind == "size" else None

    def verb(self, word: str, following: Sequence[str] = ()) -> str | None:
        return self.lexicon.verb_meaning_in(word, following)

    def preposition(self, words: Sequence[str]) -> str | None:
        """The region relation a PP's own words name ('with' for an instrument PP), None if unknown.

        Words that are not one lexicon preposition (the split heads of "to the left or the
        right of X", "in front of or behind X") take the relation of the first place head
        among them: the longest lexicon preposition, or one without its final "of", that
        starts earliest."""
        words = tuple(words)
        if not words:
            return None
        if self._instrument & set(words):
            return "with"
        prep = self.lexicon.preposition(words)
        if prep is None:
            for i in range(len(words)):
                prep = next((self._heads[words[i:j]] for j in range(len(words), i, -1)
                             if words[i:j] in self._heads), None)
                if prep is not None:
                    break
        return None if prep is None else _REGION_OF.get(prep.relation, prep.relation)


def _place_heads(lexicon: Lexicon) -> dict[tuple[str, ...], Preposition]:
    """The lexicon's prepositions by their words, and those ending in "of" also without it
    (the grammar's split place heads, language.parser._structure_rules)."""
    heads: dict = {}
    for prep in lexicon.prepositions():
        heads.setdefault(prep.words, prep)
        if len(prep.words) >= 2 and prep.words[-1] == "of":
            heads.setdefault(prep.words[:-1], prep)
    return heads


# ---------------------------------------------------------------------------
# Per-phrase language information (once per phrase of a parse)

@dataclass
class PhraseInfo:
    """One phrase of a parse, with what the features need from its words and place in the tree."""

    index: int
    phrase: Phrase
    label: str
    kind: str | None  # NP | PP | VP (factored) or None (S, SBAR: structural)
    parent: int | None = None
    children: tuple[int, ...] = ()  # direct child phrases
    eff_children: tuple[int, ...] = ()  # children with SBARs opened (relative clauses, while/without)
    lang: tuple[str, ...] = ()
    # NP
    noun_type: str | None = None  # a type, '*' (any type) or None
    noun_word: str | None = None  # the type noun as written ("crate"): names settle types (SPEC 8.4)
    colors: tuple[str, ...] = ()
    sizes: tuple[tuple[str, str], ...] = ()
    part: str | None = None
    conjunction: bool = False
    # PP
    relation: str | None = None
    # VP
    meaning: str | None = None
    negated: bool = False  # "don't go near X" (the lexicon's negation particles among its words)
    sbar: str | None = None  # while | without | None
    bearing: str | None = None  # PP: robot-relative sector ("on your right" -> right, SPEC 8.4)
    lm_superlative: str | None = None  # PP: "nearest the table" -> min, "farthest from" -> max
    pronoun: str | None = None  # NP: "it" / "them" (SPEC 8.4), resolved to `antecedent`
    motion: str | None = None  # NP: "moving" / "still" (SPEC 8.4)
    own_word: str | None = None  # PP: a preposition the model reads by its word too ("on", "for")
    plural: bool = False  # NP: "the cones", "both boxes" (SPEC 8.4): every object that fits
    count: int | None = None  # NP: a stated count ("the two chairs") that must match
    antecedent: int | None = None  # the NP a pronoun stands for (None: nothing named before it)
    distance: object = None  # PP: language.distance.StatedDistance of "within 1 m of X" (SPEC 8.1)
    referring: bool = False  # an NP that must pick exactly one object (SPEC section 5)
    maximal: bool = False  # an NP that is an argument of a VP or PP

    @property
    def text(self) -> str:
        return self.phrase.text()


def analyse(tree: Phrase, classes: WordClasses) -> list[PhraseInfo]:
    """Every phrase of `tree`, children before parents, with language features."""
    infos: list[PhraseInfo] = []

    def visit(p: Phrase, parent_slot: list[int]) -> int:
        kids = [visit(c, []) for c in p.children]
        label = p.label
        info = PhraseInfo(len(infos), p, label, label if label in KINDS else None, children=tuple(kids))
        infos.append(info)
        for k in kids:
            infos[k].parent = info.index
        return info.index

    visit(tree, [])

    def opened(i: int) -> tuple[int, ...]:
        out: list[int] = []
        for k in infos[i].children:
            out.extend(opened(k) if infos[k].label == "SBAR" else (k,))
        return tuple(out)

    for info in infos:
        info.eff_children = opened(info.index)
    for info in infos:
        _language(info, infos, classes)
    for info in infos:
        _size_words_after_relation(info, infos)
    # referring expressions: maximal NPs (arguments of a VP or PP) and the conjuncts of maximal conjunctions
    for info in infos:
        if info.kind != "NP" or info.parent is None:
            continue
        par = infos[info.parent]
        if par.label in ("VP", "PP") or par.label == "S":  # S: an introduced referent (SPEC 8.4)
            info.maximal = True
    def mark(i: int) -> None:
        info = infos[i]
        if info.conjunction:
            for k in info.children:
                if infos[k].kind == "NP":
                    mark(k)
        else:
            info.referring = True
    for info in infos:
        if info.maximal:
            mark(info.index)
    _resolve_pronouns(infos)
    _resolve_one(infos, classes)
    return infos


def _resolve_one(infos: list[PhraseInfo], classes: WordClasses) -> None:
    """SPEC 8.4: "one" after describing words has the type of the object phrase before it
    ("the red box ... the blue one"), or any type when there is none ("face the blue one")."""
    ones = set(classes.lexicon.function_words("one_nouns"))
    for info in infos:
        if info.kind != "NP" or info.noun_type is not None or not ones & set(info.phrase.words):
            continue
        start = info.phrase.span[0]
        before = [i for i in infos if i.kind == "NP" and i.noun_type not in (None, "*")
                  and i.phrase.span[1] <= start]
        info.noun_type = max(before, key=lambda i: i.phrase.span[1]).noun_type if before else "*"
        info.lang = tuple(dict.fromkeys((*[f for f in info.lang if f != "w=one"],
                                         "noun=any" if info.noun_type == "*" else "noun=type")))


def _resolve_pronouns(infos: list[PhraseInfo]) -> None:
    """SPEC 8.4: "it" stands for the object named last before it, "them" for the objects of the
    last conjoined NP before it. The antecedent becomes the pronoun's only child for the
    factors (its grounding narrows the pronoun's candidates, the `in_child` templates), so the
    reference is resolved by the model, in the same beam as every other phrase."""
    for info in infos:
        if info.kind != "NP" or info.pronoun is None:
            continue
        start = info.phrase.span[0]
        before = [i for i in infos if i.kind == "NP" and i.pronoun is None and i.phrase.span[1] <= start
                  and ((i.conjunction or i.plural) if info.pronoun == "them"
                       else (i.referring and not i.conjunction and not i.plural))]
        if before:
            last_end = max(i.phrase.span[1] for i in before)
            outer = [i for i in before if i.phrase.span[1] == last_end]
            info.antecedent = min(outer, key=lambda i: i.phrase.span[0]).index
            info.eff_children = (info.antecedent,)


def _size_words_after_relation(info: PhraseInfo, infos: list[PhraseInfo]) -> None:
    """SPEC 3: superlatives apply after the other words narrow the set, a relation included:
    in "the biggest box near the table" the size word moves from the inner NP ("the biggest
    box", which then means every box) to the relational NP, which picks the biggest of the
    boxes near the table."""
    if info.kind != "NP" or info.conjunction:
        return
    kids = [infos[k] for k in info.children]
    heads = [k for k in kids if k.kind == "NP"]
    relations = [k for k in kids if k.label in ("PP", "SBAR")]
    if len(heads) != 1 or not relations or not heads[0].sizes:
        return
    head = heads[0]
    info.sizes, head.sizes = head.sizes, ()
    moved = [f for f in head.lang if f == "size" or f.startswith("size=")]
    head.lang = tuple(f for f in head.lang if f not in moved)
    info.lang = tuple(dict.fromkeys((*info.lang, *moved)))


def _language(info: PhraseInfo, infos: list[PhraseInfo], classes: WordClasses) -> None:
    p = info.phrase
    words, tags = p.words, p.tags
    kids = [infos[k] for k in info.eff_children]
    lang = ["bias"] + [f"t={t}" for t in tags] + sorted({f"child={infos[k].label}" for k in info.children})
    if info.parent is not None:
        lang.append(f"parent={infos[info.parent].label}")
    if "CC" in tags:
        info.conjunction = True
        lang.append("cc")
    if info.kind == "NP" and tags == ("PRP",) and words[0] in classes.lexicon.function_words("pronouns"):
        info.pronoun = words[0]
        lang.append(f"pron={words[0]}")
    elif info.kind == "NP":
        for w, t in zip(words, tags):
            nt = classes.noun_type(w) if t.startswith("NN") else None
            part = classes.part(w) if t in ("NN", "PRP") else None
            size = classes.size(w) if t.startswith("JJ") else None
            motion = (classes.lexicon.raw.get("motion_adjectives") or {}).get(w) if t == "JJ" else None
            if motion in ("moving", "still"):  # narrows like a colour (np_features)
                info.motion = motion
                lang.append("color")
                continue
            if t == "CD" and w in classes.lexicon.counts():
                info.count = classes.lexicon.counts()[w]
                lang.append("count")
                continue
            if nt is not None and part is None:
                info.noun_type = nt
                info.noun_word = w
                if t == "NNS":
                    info.plural = True
                    lang.append("plural")
                lang.append("noun=any" if nt == "*" else "noun=type")
            elif part is not None:
                info.part = part
                lang += ["part", f"part={part}"]
            elif w in classes.colors and t == "JJ":
                info.colors += (w,)
                lang.append("color")
            elif size is not None:
                info.sizes += (size,)
                lang += ["size", f"size={size[0]}:{size[1]}"]
            elif t != "CC":
                lang.append(f"w={w}")
        if not words:
            lang.append("no_words")
    elif info.kind == "PP" and (bearing_of(p, classes.lexicon) or superlative_of(p, classes.lexicon)):
        info.bearing = bearing_of(p, classes.lexicon)
        info.lm_superlative = None if info.bearing else superlative_of(p, classes.lexicon)
        lang += [f"bearing={info.bearing}"] if info.bearing else ["lmsup", f"lmsup={info.lm_superlative}"]
    elif info.kind == "PP":
        info.distance = stated_distance(p, classes.lexicon)
        if info.distance is not None:  # the words around the number: qualifier class, joining words
            q = info.distance.qualifier or "none"
            rest = _after_distance(words, classes.lexicon)
            rel = classes.preposition(rest) or "near"
            lang += ["dist", f"dq={q}", f"dq={q}&prep={rel}"] + [f"w={w}" for w in rest]
        else:
            rel = classes.preposition(words)
        info.relation = rel
        if info.distance is not None:
            pass
        elif rel is None:
            lang += [f"w={w}" for w in words]
        else:
            lang.append(f"prep={rel}")
            entry = (classes.lexicon.raw.get("prepositions") or {}).get(" ".join(words))
            if isinstance(entry, dict) and entry.get("own_word"):  # "on", "for": a meaning of their own
                info.own_word = " ".join(words)
                lang += [f"pw={info.own_word}", f"prep={rel}&pw={info.own_word}"]
        if not any(k.kind == "NP" for k in kids):
            lang.append("no_np")
    elif info.kind == "VP":
        verb_i = next((i for i, t in enumerate(tags) if t.startswith("VB")), None)
        following: tuple[str, ...] = ()
        pp = next((k for k in kids if k.label == "PP"), None)
        if pp is not None:
            following = pp.phrase.words
            if pp.distance is not None:  # "keep 2 m away from X": the verb reads with "away from"
                following = _after_distance(following, classes.lexicon)
        meaning = classes.verb(words[verb_i], following) if verb_i is not None else None
        info.meaning = meaning
        if info.parent is not None and infos[info.parent].label == "SBAR":
            sb = infos[info.parent].phrase.words
            info.sbar = sb[0] if sb and sb[0] in ("while", "without") else None
        for i, (w, t) in enumerate(zip(words, tags)):
            if i == verb_i:
                if meaning is None:
                    lang.append(f"w={w}")
                elif _taught_verb(w, tuple(following)):  # a taught verb ("snag" = pick up, tutorial 10) gets
                    lang.append(f"vw={w}")  # its own feature: teaching it does not move its class's verbs
            elif t != "CC":
                lang.append(f"w={w}")
        v = meaning or "none"
        s = info.sbar or "none"
        has_obj = any(k.kind == "NP" for k in kids)
        if set(words) & set(classes.lexicon.function_words("negation_particles")):  # SPEC 8.4 negated places
            info.negated = True
            lang += ["neg", f"v={v}&neg"]
        lang += [f"v={v}", f"sbar={s}", f"v={v}&sbar={s}", f"v={v}&obj={has_obj}"]
        for k in kids:  # "put your hand on X" touches where "near X" does not: the verb reads the word
            if k.kind == "PP" and k.own_word:
                lang += [f"pw={k.own_word}", f"v={v}&pw={k.own_word}"]
        for k in kids:  # SPEC 8.1: which bound a stated distance gives depends on verb, clause, qualifier
            if k.kind == "PP" and k.distance is not None:
                q = k.distance.qualifier or "none"
                lang += ["dist", f"dq={q}", f"v={v}&dq={q}", f"v={v}&sbar={s}&dq={q}"]
    info.lang = tuple(dict.fromkeys(lang))


def _after_distance(words: Sequence[str], lexicon: Lexicon) -> tuple[str, ...]:
    """The words of a distance PP after its number and unit (and an "or more"): "away from", "of"."""
    from drake_dcg.language.normalize import is_number

    k = next((i for i, t in enumerate(words) if is_number(t)), None)
    if k is None:
        return tuple(words)
    rest = tuple(words[k + 2:])
    quals = lexicon.wording().qualifiers
    for n in (2, 1):
        if rest[:n] in quals:
            rest = rest[n:]
            break
    return rest


def vp_context(info: PhraseInfo, infos: list[PhraseInfo], objects_of) -> list[str]:
    """VP language features that depend on the children's groundings: the robot part named
    (verb's object or a with-phrase), crossed with the verb meaning and clause."""
    part = "none"
    for k in info.eff_children:
        kid = infos[k]
        nps = [kid] if kid.kind == "NP" else [infos[g] for g in kid.eff_children if infos[g].kind == "NP"] \
            if kid.kind == "PP" else []
        for np_ in nps:
            parts = objects_of(np_.index)
            if parts:
                part = parts[0]
    v, s = info.meaning or "none", info.sbar or "none"
    return [f"part={part}", f"v={v}&part={part}", f"v={v}&sbar={s}&part={part}"]


# ---------------------------------------------------------------------------
# Candidate templates (scene-free names; fixed per space configuration)

NP_TEMPLATES = (
    "const", "kind=object", "kind=part", "type_agree", "type_disagree", "color_agree", "color_disagree",
    "type&color_agree", "part_agree", "part_disagree", "narrowed", "narrowed&ext", "narrowed&not_ext",
    "ext=area:max", "ext=area:min", "ext=height:max", "ext=height:min", "ext=distance:max", "ext=distance:min",
    "in_child", "sat_region", "in_child&sat_region", "in_child&not_sat_region", "unique_narrowed",
)
_NP_T = {n: i for i, n in enumerate(NP_TEMPLATES)}
_EXT_NAMES = {(p, d): f"ext={p}:{d}" for p in ("area", "height", "distance") for d in ("max", "min")}


def pp_templates(config: "SpaceConfig") -> tuple[str, ...]:
    out = ["const", "in_np"]
    for r in config.region_relations:
        out += [f"r={r}", f"r={r}&in_np"]
    return tuple(out)


def vp_kinds(config: "SpaceConfig") -> tuple[str, ...]:
    """How a constraint candidate matches the children's groundings; with SPEC 9.8's object-parent
    variables, "placing": a robot-part variable of a verb phrase that places an object (`PLACING`)."""
    placing = ("placing",) if getattr(config, "object_signatures", ()) else ()
    return ("obj", *(f"reg={r}" for r in config.region_relations), "vp=active", "vp=inverted", "none", *placing)


# Verb meanings of SPEC 9.8's put / bring clauses (corpus C: put, place, bring -> put; leave; move ->
# go; set, drop, stack, stick, pop, carry, take have none). A verb phrase with one of them whose object
# phrase grounded an object it may place and whose place phrase a landmark is a placing verb phrase:
# its robot-part variables read the one kind "placing" instead of their children's kinds, so the
# placing clauses of corpus C teach those variables' weights for placing alone, never the weights
# "approach the desk with the robot" or "touch the cup" read (their verbs are not placing verbs).
PLACING_MEANINGS = ("put", "leave", "go", None)


# How a distance-carrying candidate's distance relates to the numeric phrase of a child PP
# naming the same object (SPEC 8.1): the stated D, D + 0.25, D - 0.25, or another phrase's.
DIST_KINDS = ("d=stated", "d=plus", "d=minus", "d=other")


# How an object-parent candidate (SPEC 9.8: X placed on / by Y) matches the verb phrase's children:
# X is an object its object phrase grounded, Y one its place phrase's noun phrase grounded, both,
# both with Y a surface ("bring X to Y": on Y when Y is a surface, else next to it). These replace
# the region kinds for such a candidate: "on the shelf" has no region of its own, and the region
# its place phrase's factor reads (near the shelf) would make every put a "next to".
PAIR_KINDS = ("placed_np", "landmark_pp", "pair", "pair&surface")


def vp_templates(config: "SpaceConfig") -> tuple[str, ...]:
    kinds = vp_kinds(config)
    out = []
    sigs = [f"{r}|{p}|{w}" for (r, p, w) in config.signatures]
    sigs += [f"{r}|{p}|{w}|d" for (r, p, w) in config.distance_signatures]
    sigs += [f"{r}|{p}|{w}" for (r, p, w) in getattr(config, "object_signatures", ())]
    for s in sigs:
        out.append(s)
        out += [f"{s}&{k}" for k in kinds]
    for (r, p, w) in config.distance_signatures:
        out += [f"{r}|{p}|{w}|d&{dk}" for dk in DIST_KINDS]
    out += list(kinds)
    for (r, p, w) in getattr(config, "object_signatures", ()):
        out += [f"{r}|{p}|{w}&{k}" for k in PAIR_KINDS]
    return tuple(out)


def templates(kind: str, config: "SpaceConfig") -> tuple[str, ...]:
    return {"NP": lambda: NP_TEMPLATES, "PP": lambda: pp_templates(config), "VP": lambda: vp_templates(config)}[kind]()


# ---------------------------------------------------------------------------
# World features (once per scene)

@dataclass
class WorldFeatures:
    """Object properties and pairwise regions of one world, as arrays."""

    names: tuple[str, ...]
    types: np.ndarray
    colors: np.ndarray
    area: np.ndarray
    height: np.ndarray
    distance: np.ndarray
    region_relations: tuple[str, ...]
    regions: "spatial.RegionTable"  # [relation, :, landmark] -> subjects whose centre is in landmark's region
    props: dict[str, np.ndarray] = field(default_factory=dict)
    moving: np.ndarray | None = None  # objects with a non-zero velocity (SPEC 8.4 "moving")
    # (centres, yaw, half extents) of the objects, for distances to one landmark on demand
    geometry: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
    sectors: dict[str, np.ndarray] = field(default_factory=dict)  # SPEC 8.4 bearing sector -> objects in it

    def landmark_distances(self, j: int) -> np.ndarray:
        """Every object's centre to landmark j's footprint (m): O(n) for the one landmark a
        superlative names ("the box nearest the table"), not all pairs up front."""
        centers, yaw, half = self.geometry
        d = centers - centers[j]
        c, s = np.cos(yaw[j]), np.sin(yaw[j])
        x = c * d[:, 0] + s * d[:, 1]
        y = -s * d[:, 0] + c * d[:, 1]
        return np.hypot(np.maximum(np.abs(x) - half[j, 0], 0.0), np.maximum(np.abs(y) - half[j, 1], 0.0))

    @staticmethod
    def from_world(world: WorldModel, region_relations: Sequence[str]) -> "WorldFeatures":
        objs = world.objects
        n = len(objs)
        centers = np.array([o.pose[:2] for o in objs], dtype=float).reshape(n, 2)
        yaw = np.array([o.pose[2] for o in objs], dtype=float)
        half = np.array([o.size[:2] for o in objs], dtype=float).reshape(n, 2) / 2.0
        # Regions per landmark on demand through a spatial index: O(n) per landmark a phrase names,
        # not O(n^2) pairs up front (large scenes; spatial.RegionTable).
        regions = spatial.RegionTable(objs, region_relations, NEAR_M, FAR_M)
        rp = np.array(world.robot_pose[:2], dtype=float)
        loc = rp[None, :] - centers
        lx = np.cos(yaw) * loc[:, 0] + np.sin(yaw) * loc[:, 1]
        ly = -np.sin(yaw) * loc[:, 0] + np.cos(yaw) * loc[:, 1]
        rdist = np.hypot(np.maximum(np.abs(lx) - half[:, 0], 0), np.maximum(np.abs(ly) - half[:, 1], 0))
        area = np.array([o.footprint_area for o in objs], dtype=float)
        height = np.array([o.height for o in objs], dtype=float)
        wf = WorldFeatures(world.names, np.array([o.type for o in objs], dtype=object),
                           np.array([o.color for o in objs], dtype=object), area, height, rdist,
                           tuple(region_relations), regions)
        wf.props = {"area": area, "height": height, "distance": rdist}
        wf.geometry = (centers, yaw, half)
        wf.moving = np.array([bool(np.hypot(*o.velocity[:2]) > 0) for o in objs], bool)
        # bearing of each centre in the robot's base frame at the start (degrees, CCW from +x)
        ryaw = float(world.robot_pose[2])
        rel = centers - rp[None, :]
        b = np.degrees(np.arctan2(-np.sin(ryaw) * rel[:, 0] + np.cos(ryaw) * rel[:, 1],
                                  np.cos(ryaw) * rel[:, 0] + np.sin(ryaw) * rel[:, 1]))
        wf.sectors = {"front": np.abs(b) <= 60, "back": np.abs(b) >= 120,
                      "left": (b >= 15) & (b <= 165), "right": (b >= -165) & (b <= -15)}
        return wf


# ---------------------------------------------------------------------------
# Candidate features of one phrase (vectorised over its candidates)

def np_features(info: PhraseInfo, child_objects: np.ndarray, child_regions: Sequence[int],
                has_child_np: bool, space: "SymbolSpace", wf: WorldFeatures,
                described: Sequence[tuple[str, str, Sequence[int]]] = ()) -> np.ndarray:
    """Boolean (objects x NP_TEMPLATES) matrix of one NP's candidate features.

    child_objects: bool over space.objects (grounded by a child NP); child_regions: region indices
    grounded by child PPs (relational NPs, relative clauses).
    """
    n, n_all = space.n_scene, len(space.objects)
    F = np.zeros((n_all, len(NP_TEMPLATES)), dtype=bool)
    scene = np.zeros(n_all, bool)
    scene[:n] = True
    F[:, _NP_T["const"]] = True
    F[:n, _NP_T["kind=object"]] = True
    F[n:, _NP_T["kind=part"]] = True
    type_ok = np.ones(n, bool)
    color_ok = np.ones(n, bool)
    for c in info.colors:
        color_ok &= (wf.colors == c)
    if info.motion is not None:  # SPEC 8.4: a non-zero velocity, or none
        color_ok &= wf.moving if info.motion == "moving" else ~wf.moving
    if info.noun_type is not None:
        type_ok = np.ones(n, bool) if info.noun_type == "*" else (wf.types == info.noun_type)
        if info.noun_type != "*" and info.noun_word and info.referring and not info.sizes and not has_child_np:
            # SPEC 8.4 names settle types: among the candidates the other words leave, a synonym that is
            # a word of exactly one candidate's name picks it ("the crate" = blue_crate); a tie-break
            # only, for a whole description without size words or relations, so "the green jug"
            # (red_jug, green_bottle) and "the shorter bottle" still mean what their other words say
            named = type_ok & color_ok & np.array([info.noun_word in nm.lower().split("_") for nm in wf.names])
            if (type_ok & color_ok).sum() > 1 and named.sum() == 1:
                type_ok = named
        F[:n, _NP_T["type_agree"]] = type_ok
        F[:n, _NP_T["type_disagree"]] = ~type_ok
    if info.colors or info.motion:
        F[:n, _NP_T["color_agree"]] = color_ok
        F[:n, _NP_T["color_disagree"]] = ~color_ok
        if info.noun_type is not None:
            F[:n, _NP_T["type&color_agree"]] = type_ok & color_ok
    if info.part is not None:
        parts = np.array([o.name == info.part for o in space.objects[n:]], bool)
        F[n:, _NP_T["part_agree"]] = parts
        F[n:, _NP_T["part_disagree"]] = ~parts
    narrowed = type_ok & color_ok
    if has_child_np:
        narrowed &= child_objects[:n]
        F[:, _NP_T["in_child"]] = child_objects
    if len(child_regions) or described:
        sat = np.zeros(n, bool) if len(child_regions) else np.ones(n, bool)
        for r in child_regions:
            sat |= wf.regions[space.region_rel[r], :, space.region_child[r]]
        # SPEC 8.4 describing phrases read like a region the object is in: a bearing sector from the
        # robot, or being the nearest / farthest (of the objects the other words narrow to) to a landmark
        for kind, value, regs in described:
            if kind == "bearing":
                sat &= wf.sectors[value]
                continue
            landmarks = {int(space.region_child[r]) for r in regs}
            ok = np.zeros(n, bool)
            if len(landmarks) == 1:
                j = landmarks.pop()
                pool = type_ok & color_ok & (child_objects[:n] if has_child_np else True)
                pool[j] = False
                if pool.any():
                    d = wf.landmark_distances(j)
                    target = d[pool].min() if value == "min" else d[pool].max()
                    ok = pool & (np.abs(d - target) <= 1e-6)
            sat &= ok
        F[:n, _NP_T["sat_region"]] = sat
        narrowed &= sat
        if has_child_np:
            F[:n, _NP_T["in_child&sat_region"]] = child_objects[:n] & sat
            F[:n, _NP_T["in_child&not_sat_region"]] = child_objects[:n] & ~sat
    if info.noun_type is not None or info.colors or info.motion or has_child_np or len(child_regions) or described:
        F[:n, _NP_T["narrowed"]] = narrowed
        if narrowed.sum() == 1:
            F[:n, _NP_T["unique_narrowed"]] = narrowed
    if info.sizes and narrowed.any():
        ext_all = narrowed.copy()
        for prop, direction in info.sizes:
            vals = wf.props[prop]
            sub = vals[narrowed]
            target = sub.max() if direction == "max" else sub.min()
            ext = narrowed & (np.abs(vals - target) <= 1e-6)
            F[:n, _NP_T[_EXT_NAMES[(prop, direction)]]] = ext
            ext_all &= ext
        F[:n, _NP_T["narrowed&ext"]] = ext_all
        F[:n, _NP_T["narrowed&not_ext"]] = narrowed & ~ext_all
    return F


def pp_features(child_objects: np.ndarray, space: "SymbolSpace") -> np.ndarray:
    """Boolean (regions x pp_templates) matrix: region relation, and whether its object is the child NP's."""
    nr = len(space.config.region_relations)
    m = len(space.regions)
    F = np.zeros((m, 2 + 2 * nr), dtype=bool)
    F[:, 0] = True
    in_np = child_objects[space.region_child]
    F[:, 1] = in_np
    cols = 2 + 2 * space.region_rel
    F[np.arange(m), cols] = True
    F[np.arange(m), cols + 1] = in_np
    return F


def vp_features(child_objects: np.ndarray, child_regions: np.ndarray, child_values: np.ndarray,
                space: "SymbolSpace", child_distances: Sequence[tuple[float, np.ndarray]] = (),
                place_objects: np.ndarray | None = None, placing: bool = False) -> sp.csr_matrix:
    """Sparse (variables x vp_templates) matrix of one VP's candidate features.

    child_objects: bool over scene objects (child NPs); child_regions: bool over space.regions (child
    PPs); child_values: int over variables, the value child VPs give it (0 none, 1 active, 2 inverted);
    place_objects: bool over scene objects, those the noun phrases of its child PPs grounded (SPEC 9.8's
    landmark of an object placed).
    """
    import scipy.sparse as sp

    rows, cols, shape = vp_feature_entries(child_objects, child_regions, child_values, space, child_distances,
                                           place_objects, placing)
    return sp.csr_matrix((np.ones(len(rows)), (rows, cols)), shape=shape)


def vp_feature_entries(child_objects: np.ndarray, child_regions: np.ndarray, child_values: np.ndarray,
                       space: "SymbolSpace", child_distances: Sequence[tuple[float, np.ndarray]] = (),
                       place_objects: np.ndarray | None = None, placing: bool = False
                       ) -> tuple[np.ndarray, np.ndarray, tuple[int, int]]:
    """The nonzero (row, column) entries of `vp_features` (each 1; a pair listed twice counts
    twice) and its shape: what grounding multiplies by the weights without building the matrix."""
    n = space.n_scene
    nr = len(space.config.region_relations)
    n_osig = len(getattr(space.config, "object_signatures", ()))
    n_sig = len(space.config.signatures) + len(space.config.distance_signatures) + n_osig
    n_dsig = len(space.config.distance_signatures)
    nk = nr + 4 + (n_osig > 0)  # obj, reg*, vp=active, vp=inverted, none (, placing)
    nv = len(space.variables)
    K = np.zeros((nv, nk), dtype=bool)
    child = space.var_child
    K[:, 0] = child_objects[:n][child]
    if nr:
        K[:, 1:1 + nr] = child_regions.reshape(nr, n).T[child]
    K[:, 1 + nr] = child_values == 1
    K[:, 2 + nr] = child_values == 2
    parent = getattr(space, "var_parent", None)
    if parent is not None and n_osig:
        K[parent >= 0, :3 + nr] = False  # an object placed: its children's pair kinds below instead
        if placing:  # a placing verb phrase (PLACING_MEANINGS): its robot-part variables read "placing"
            K[parent < 0, :3 + nr] = False
            K[parent < 0, 4 + nr] = True
    K[:, 3 + nr] = ~K[:, :3 + nr].any(axis=1)
    if placing and parent is not None and n_osig:
        K[parent < 0, 3 + nr] = False
    rows, kinds = np.nonzero(K)
    block = nk + 1
    sig_base = space.var_sig * block
    signed = np.arange(nv)
    if placing and parent is not None and n_osig:  # its robot-part variables: "placing" alone, no signature
        signed = np.flatnonzero(parent >= 0)
    all_rows = [signed, rows, rows]
    dist_base = n_sig * block
    all_cols = [sig_base[signed], sig_base[rows] + 1 + kinds, dist_base + n_dsig * len(DIST_KINDS) + kinds]
    if space.distances:
        first = len(space.config.signatures)
        dvars = np.nonzero((space.var_sig >= first) & (space.var_sig < first + n_dsig))[0]
        dk = np.full(len(dvars), 3)  # d=other
        dval = space.var_distance[dvars]
        dchild = child[dvars]
        for metres, objs in child_distances:
            named = objs[dchild]
            for code, value in ((2, metres - 0.25), (1, metres + 0.25), (0, metres)):  # stated wins ties
                dk = np.where(named & (np.abs(dval - round(value, 3)) < 1e-9), code, dk)
        all_rows.append(dvars)
        all_cols.append(dist_base + (space.var_sig[dvars] - first) * len(DIST_KINDS) + dk)
    pair_base = dist_base + n_dsig * len(DIST_KINDS) + nk
    if parent is not None and n_osig:  # SPEC 9.8: the object placed and its landmark, from the children
        ovars = np.flatnonzero(parent >= 0)
        placed = child_objects[:n][parent[ovars]]
        by = (place_objects[:n] if place_objects is not None else np.zeros(n, bool))[child[ovars]]
        surface = space.surface[child[ovars]]
        pk = np.stack([placed, by, placed & by, placed & by & surface], axis=1)
        r, k = np.nonzero(pk)
        o = space.var_sig[ovars[r]] - (n_sig - n_osig)
        all_rows.append(ovars[r])
        all_cols.append(pair_base + o * len(PAIR_KINDS) + k)
    return np.concatenate(all_rows), np.concatenate(all_cols), (nv, pair_base + n_osig * len(PAIR_KINDS))


class Vocabulary:
    """Language-feature strings -> row index of the weight tensor (saved with the model)."""

    def __init__(self, items: Iterable[str] = ()):
        self.index: dict[str, int] = {}
        for s in items:
            self.add(s)

    def add(self, s: str) -> int:
        i = self.index.get(s)
        if i is None:
            i = self.index[s] = len(self.index)
        return i

    def lookup(self, feats: Iterable[str]) -> np.ndarray:
        idx = self.index
        return np.array([idx[f] for f in feats if f in idx], dtype=np.int64)

    def __len__(self) -> int:
        return len(self.index)

    def to_list(self) -> list[str]:
        return list(self.index)


def cross_rows(rows: Sequence[tuple[Sequence[int], Sequence[int]]], n_lang: int,
               n_templates: int) -> sp.csr_matrix:
    """Materialise the lang x template conjunctions of training rows: row (L, T) gets the columns
    l * n_templates + t for l in L, t in T (the flattened weight tensor's index)."""
    import scipy.sparse as sp

    ptr = [0]
    cols: list[np.ndarray] = []
    for ls, ts in rows:
        c = (np.asarray(ls, dtype=np.int64)[:, None] * n_templates + np.asarray(ts, dtype=np.int64)[None, :]).ravel()
        cols.append(c)
        ptr.append(ptr[-1] + c.size)
    col = np.concatenate(cols) if cols else np.zeros(0, np.int64)
    return sp.csr_matrix((np.ones(col.size), col, np.array(ptr)), shape=(len(rows), n_lang * n_templates))
