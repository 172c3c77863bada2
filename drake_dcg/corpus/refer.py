"""Referring expressions that pick exactly one object of a scene.

`resolve` is the SPEC section 5 meaning of a description (type noun, colour,
relation to a landmark, then size words applied last); `describe` writes an
annotated NP for a target that `resolve` maps back to that target alone.
Colour, size, superlatives and relations are used when needed to
disambiguate, and sometimes as variation, never when they would mislead
(extremes must win by a clear margin).
"""
from __future__ import annotations

import random
from dataclasses import dataclass

from drake_dcg.corpus.phrases import Node, Words, w
from drake_dcg.naming import bearing as bearing_deg
from drake_dcg.world import WorldModel

# An extreme must beat the runner-up by this much to be worth a size word.
AREA_RATIO = 1.3
HEIGHT_RATIO = 1.3
DISTANCE_GAP_M = 0.6
# Preposition words of relational NPs (the subset reading naturally after a noun).
_RELATIONAL_PREPS = {
    "near": ["near", "by", "next to", "close to", "beside"],
    "front": ["in front of"],
    "back": ["behind"],
    "left": ["to the left of"],
    "right": ["to the right of"],
}


@dataclass(frozen=True)
class Ref:
    """What a description says: noun type ('*' any), colour, size word, relation to a landmark."""

    type: str
    color: str | None = None
    size: str | None = None
    relation: tuple[str, str] | None = None  # (region, landmark object name)


def resolve(ref: Ref, world: WorldModel, words: Words) -> tuple[str, ...]:
    """Names of the objects a description fits (several if ambiguous, none if it fits nothing)."""
    cands = [o.name for o in world.of_type(ref.type)]
    if ref.color is not None:
        cands = [n for n in cands if world.object(n).color == ref.color]
    if ref.relation is not None and ref.relation[0].startswith(("lmsup_", "bearing_")):
        cands = _described(cands, ref.relation, world)
    elif ref.relation is not None:
        rel, landmark = ref.relation
        cands = [n for n in cands if n != landmark and world.relation_between(rel, n, landmark)]
    if ref.size is not None and cands:
        prop, direction, _ = words.sizes[ref.size]
        cands = list(world.extreme(cands, prop, direction))
    return tuple(cands)


_SECTOR = {"front": lambda b: abs(b) <= 60, "back": lambda b: abs(b) >= 120,
           "left": lambda b: 15 <= b <= 165, "right": lambda b: -165 <= b <= -15}
_SECTOR_EDGES = (15.0, 60.0, 120.0, 165.0)


def _described(cands: list[str], relation: tuple[str, str | None], world: WorldModel) -> list[str]:
    """SPEC 8.4 describing phrases: bearing sector from the robot; nearest / farthest to a landmark."""
    kind, landmark = relation
    if kind.startswith("bearing_"):
        return [n for n in cands if _SECTOR[kind[8:]](bearing_deg(world, n))]
    lm = world.object(landmark)
    pool = [n for n in cands if n != landmark]
    if not pool:
        return []
    d = {n: lm.footprint_distance(world.object(n).center) for n in pool}
    best = min(d.values()) if kind == "lmsup_min" else max(d.values())
    return [n for n in pool if abs(d[n] - best) <= 1e-6]


def _clear_extreme(world: WorldModel, names: list[str], target: str, prop: str, direction: str) -> bool:
    """Target is the unique extreme of prop among names, by a margin a person would see."""
    if len(names) < 2:
        return False
    vals = {n: world._property(n, prop) for n in names}
    ordered = sorted(names, key=lambda n: vals[n], reverse=(direction == "max"))
    if ordered[0] != target:
        return False
    best, second = vals[ordered[0]], vals[ordered[1]]
    if prop == "distance":
        return abs(best - second) >= DISTANCE_GAP_M
    hi, lo = max(best, second), min(best, second)
    return lo > 0 and hi / lo >= (AREA_RATIO if prop == "area" else HEIGHT_RATIO)


class Describer:
    """Writes NPs for one world with one random stream."""

    def __init__(self, world: WorldModel, words: Words, rng: random.Random, *, variation: float = 0.3):
        self.world, self.words, self.rng, self.variation = world, words, rng, variation

    # -- choosing what to say ------------------------------------------------
    def _size_words(self, names: list[str], target: str, allow_positive: bool = True) -> list[str]:
        out = []
        for word, (prop, direction, degree) in self.words.sizes.items():
            if degree == "positive" and not allow_positive:
                continue
            if degree == "comparative" and len(names) != 2:
                continue
            if _clear_extreme(self.world, names, target, prop, direction):
                out.append(word)
        return sorted(out)

    def choose(self, target: str, *, allow_relation: bool = True, avoid: frozenset[str] = frozenset()) -> Ref | None:
        """A description that picks `target` alone, or None if none is found."""
        rng, world = self.rng, self.world
        obj = world.object(target)
        same_type = [o.name for o in world.of_type(obj.type)]
        colored = [n for n in same_type if world.object(n).color == obj.color] if obj.color else same_type
        options: list[Ref] = []
        # Bare noun, colour, colour with any-type noun.
        if len(same_type) == 1:
            options.append(Ref(obj.type))
        if obj.color and len(colored) == 1:
            options.append(Ref(obj.type, obj.color))
        if obj.color and sum(1 for o in world.objects if o.color == obj.color) == 1:
            options.append(Ref("*", obj.color))
        # Size words among the same type, or among same type and colour.
        for pool, color in ((same_type, None), (colored, obj.color)):
            if color is None and len(colored) == 1 and obj.color and len(same_type) > 1 and rng.random() < 0.5:
                continue
            for s in self._size_words(pool, target):
                options.append(Ref(obj.type, color, s))
        simple = [o for o in options if o.size is None and o.type != "*"]
        if allow_relation and rng.random() < 0.12 * self.variation / 0.3:  # SPEC 8.4 bearing / landmark superlative
            described = self._described(target, avoid)
            if described is not None:
                return described
        if allow_relation and (not options or rng.random() < 0.2 * self.variation / 0.3):
            rel = self._relation(target, obj.color if obj.color and len(colored) < len(same_type) else None, avoid)
            if rel is not None:
                return rel
        if not options:
            return None
        # Prefer the minimal description; vary sometimes.
        if simple and rng.random() > self.variation:
            # minimal: bare noun if unique, else colour
            simple.sort(key=lambda r: r.color is not None)
            choice = simple[0]
            if choice.color is None and obj.color and rng.random() < 0.5:
                choice = Ref(obj.type, obj.color)
            return choice
        choice = rng.choice(options)
        if choice.type != "*" and choice.color is None and choice.size is None and obj.color and rng.random() < 0.5:
            choice = Ref(obj.type, obj.color)
        return choice

    def _described(self, target: str, avoid: frozenset[str]) -> Ref | None:
        """A robot-relative place or a landmark superlative that picks target alone, by a clear margin."""
        world, rng = self.world, self.rng
        obj = world.object(target)
        opts: list[Ref] = []
        b = bearing_deg(world, target)
        if min(abs(abs(b) - e) for e in _SECTOR_EDGES) >= 8.0:
            for sector in ("front", "back", "left", "right"):
                ref = Ref(obj.type, None, None, (f"bearing_{sector}", None))
                if resolve(ref, world, self.words) == (target,):
                    opts.append(ref)
        same = [o.name for o in world.of_type(obj.type) if o.name != target]
        if same:
            for lm in world.objects:
                if lm.name == target or lm.name in avoid or lm.type == obj.type:
                    continue
                if self.choose(lm.name, allow_relation=False) is None:
                    continue
                d = sorted((lm.footprint_distance(world.object(n).center), n) for n in [target, *same])
                for kind, ordered in (("lmsup_min", d), ("lmsup_max", d[::-1])):
                    if ordered[0][1] == target and abs(ordered[0][0] - ordered[1][0]) >= 0.4:
                        opts.append(Ref(obj.type, None, None, (kind, lm.name)))
        return rng.choice(opts) if opts else None

    def _relation(self, target: str, color: str | None, avoid: frozenset[str] = frozenset()) -> Ref | None:
        """A relation to a landmark (not one of `avoid`, the sentence's other targets) picking target alone."""
        world = self.world
        obj = world.object(target)
        rels = []
        for lm in world.objects:
            if lm.name == target or lm.name in avoid:
                continue
            for region in ("front", "back", "left", "right", "near"):
                ref = Ref(obj.type, color, None, (region, lm.name))
                if resolve(ref, world, self.words) == (target,):
                    lm_ref = self.choose(lm.name, allow_relation=False)
                    if lm_ref is not None:
                        rels.append(ref)
        if not rels:
            return None
        near = [r for r in rels if r.relation[0] == "near"]
        # "near" reads most naturally; the sides give variety.
        return self.rng.choice(near) if near and self.rng.random() < 0.6 else self.rng.choice(rels)

    # -- writing it --------------------------------------------------------
    def noun(self, otype: str) -> str:
        if otype == "*":
            return self.rng.choice(list(self.words.any_type))
        ws = list(self.words.type_words[otype])
        # The type's own name is the most common word; synonyms for variety.
        return ws[0] if (otype in ws and self.rng.random() < 0.5) else self.rng.choice(ws)

    def determiner(self) -> str:
        r = self.rng.random()
        return "the" if r < 0.92 else ("that" if r < 0.96 else "this")

    def simple_np(self, ref: Ref) -> Node:
        parts = [w(self.determiner(), "DT")]
        if ref.size:
            parts.append(w(ref.size, self.words.size_tag(ref.size)))
        if ref.color:
            parts.append(w(ref.color, "JJ"))
        parts.append(w(self.noun(ref.type), "NN"))
        bare = Ref(ref.type, ref.color, ref.size, None)
        return Node("NP", parts, "objects", list(resolve(bare, self.world, self.words)))

    def np(self, target: str, ref: Ref | None = None, avoid: frozenset[str] = frozenset()) -> Node | None:
        ref = ref or self.choose(target, avoid=avoid)
        if ref is None:
            return None
        if ref.relation is None:
            return self.simple_np(ref)
        region, landmark = ref.relation
        if region.startswith(("lmsup_", "bearing_")):
            return self._described_np(target, ref)
        lm_node = self.simple_np(self.choose(landmark, allow_relation=False))
        inner = self.simple_np(Ref(ref.type, ref.color, ref.size, None))
        prep = self.rng.choice(_RELATIONAL_PREPS[region])
        pp = Node("PP", [*self.words.prep_tokens(prep), lm_node], "regions",
                  [{"relation": region, "child": landmark}])
        if self.rng.random() < 0.35:
            rel_pron = self.rng.choice(["that", "which"])
            sbar = Node("SBAR", [w(rel_pron, "WDT"), w("is", "VBZ"), pp], "regions",
                        [{"relation": region, "child": landmark}])
            return Node("NP", [inner, sbar], "objects", [target])
        return Node("NP", [inner, pp], "objects", [target])

    def _described_np(self, target: str, ref: Ref) -> Node:
        """NP(NP the box)(PP on your right) / NP(NP the box)(PP nearest NP(the table))."""
        from drake_dcg.language.bearing import bearings, landmark_superlatives, tag_for
        from drake_dcg.lexicon import load_lexicon

        lex = load_lexicon()
        kind, landmark = ref.relation
        inner = self.simple_np(Ref(ref.type, ref.color, ref.size, None))
        if kind.startswith("bearing_"):
            phrases = sorted(p for p, v in bearings(lex).items() if v == kind[8:])
            phrase = self.rng.choice(phrases)
            pp = Node("PP", [w(x, tag_for(x)) for x in phrase], "regions", [])
        else:
            phrases = sorted(p for p, v in landmark_superlatives(lex).items() if v == kind[6:])
            phrase = self.rng.choice(phrases)
            lm_node = self.simple_np(self.choose(landmark, allow_relation=False))
            pp = Node("PP", [*(w(x, tag_for(x)) for x in phrase), lm_node], "regions",
                      [{"relation": "near", "child": landmark}])
        return Node("NP", [inner, pp], "objects", [target])

    def plural_np(self, targets: list[str]) -> Node | None:
        """"the cones", "both cones", "the two cones": every object of one type (SPEC 8.4)."""
        from drake_dcg.lexicon import load_lexicon

        types = {self.world.object(t).type for t in targets}
        if len(targets) < 2 or len(types) != 1:
            return None
        otype = types.pop()
        if sorted(o.name for o in self.world.of_type(otype)) != sorted(targets):
            return None
        lex = load_lexicon()
        singular = self.noun(otype)
        plural = next((p for p, s_ in sorted(lex.plurals().items()) if s_ == singular), None)
        if plural is None:
            return None
        counts = {n: w_ for w_, n in sorted(lex.counts().items(), reverse=True)}
        r = self.rng.random()
        if r < 0.55 or len(targets) not in counts:
            parts = [w("the", "DT"), w(plural, "NNS")]
        elif r < 0.8 and len(targets) == 2 and "both" in lex.counts():
            parts = [w("both", "CD"), w(plural, "NNS")]
        else:
            word = next(w_ for w_, n in lex.counts().items() if n == len(targets) and w_ != "both")
            parts = [w("the", "DT"), w(word, "CD"), w(plural, "NNS")]
        return Node("NP", parts, "objects", list(targets))

    def conj_np(self, targets: list[str]) -> Node | None:
        if len(targets) >= 2 and self.rng.random() < 0.8:
            node = self.plural_np(targets)
            if node is not None:
                return node
        others = frozenset(targets)
        nodes = [self.np(t, avoid=others - {t}) for t in targets]
        if any(n is None for n in nodes):
            return None
        if len(nodes) == 1:
            return nodes[0]
        parts: list = []
        for i, n in enumerate(nodes):
            if i:
                parts.append(w("and", "CC"))
            parts.append(n)
        return Node("NP", parts, "objects", list(targets))

    def part_np(self, frame: str) -> Node:
        """A robot part: "your gripper", "the hand", "yourself"; grounded to {"part": frame}."""
        word = self.rng.choice(self.words.parts_for(frame))
        tag = self.words.parts[word][1]
        if tag == "PRP":
            return Node("NP", [w(word, "PRP")], "objects", [{"part": frame}])
        det = self.rng.choice(["your", "your", "your", "the"]) if word != "robot" else "the"
        return Node("NP", [w(det, "PRP$" if det in ("your", "its") else "DT"), w(word, "NN")], "objects",
                    [{"part": frame}])
