"""Stages and alternatives of a parse (SPEC 8.2, 8.3): the layer above single-goal grounding.

A parse of the grammar's schema-2 block holds stage words ("then", "after
that", "before you ...") at the top of its S and "or" / "except" inside its
phrases. `analyse_structure` turns it into the disjunctive normal form the
grounding layer needs: a list of choices (one per "or" combination), each a
list of stages in the order they are to be done, each stage an ordinary
single-goal tree (S (VP ...)) that the grounding model grounds as in round 1.

What it decides here, from words alone:
- stage order: "after X-ing, Y" and "before you Y, X" put X first;
- a stage without a verb ("then to the blue crate", "after that the sink")
  takes the verb (and, before a bare object, the preposition) of the stage
  before it;
- "one" after describing words takes the noun of the object phrase before it
  ("the big box, then the small one"), or "object" when there is none;
- "or" at any level (verb phrase, place, object, describing word, side)
  multiplies out into choices;
- "either X" (no "or") is "any X"; under a negation an indefinite is the plural ("don't hit
  either chair" = "don't hit the chairs"); "the left X" is "the X on the left" (the
  robot-relative bearing phrase); a negated verb phrase joined after the stages ("..., and
  don't go near Y") is conjoined into every stage (docs/semantics.md);
- "X except / other than / but Y" keeps X in the tree and records Y as its
  exception (`Structure.exceptions`): which objects are left is a question
  about the world, answered by `drake_dcg.inference.alternatives`.
Indefinites ("a box", "any box") stay in the trees; the grounding layer
expands them to every fitting object.
"""
from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field, replace
from typing import Iterator

from drake_dcg.language.bearing import position_adjectives, tag_for
from drake_dcg.language.errors import InstructionError
from drake_dcg.language.phrase import Phrase, Token
from drake_dcg.lexicon import Lexicon

# SPEC 8.3: at most this many alternative sets (after identical ones merge).
MAX_ALTERNATIVES = 16
# Choices the words alone may ask for before grounding them is refused outright (identical
# sets can merge below MAX_ALTERNATIVES, so the words may ask for a few more than it).
MAX_RAW_CHOICES = 4 * MAX_ALTERNATIVES

PhraseKey = tuple[str, tuple[int, int]]  # (label, span): a phrase of the parse


class TooManyStagesError(InstructionError):
    """More stages than SPEC 8.2 allows (symbols.MAX_STAGES, passed in: language sits above symbols)."""

    def __init__(self, n: int, limit: int):
        self.n, self.limit = n, limit
        super().__init__(f"the instruction asks for {n} stages one after another; at most {limit} "
                         f"are supported: split it into shorter instructions")


class TooManyAlternativesError(InstructionError):
    """More alternative sets than SPEC 8.3 allows."""

    def __init__(self, n: int, what: str = "alternatives"):
        self.n = n
        super().__init__(f"the instruction has {n} {what}; at most {MAX_ALTERNATIVES} alternatives are "
                         f"supported: name fewer objects or places joined by \"or\"")


class AmbiguousPronounError(InstructionError):
    """A later stage's pronoun after a choice of actions that name different objects ("go to the
    red box or go to the chair, then face it"): which object it means depends on the choice."""

    def __init__(self, pronoun: str, choice: str):
        self.pronoun, self.choice = pronoun, choice
        super().__init__(f"'{pronoun}' comes after a choice of actions that name different objects "
                         f"(\"{choice}\"), so it could mean either: name the object instead of '{pronoun}'")


@dataclass(frozen=True)
class Structure:
    """A parse as stages x alternatives of single-goal trees."""

    tree: Phrase
    choices: tuple[tuple[Phrase, ...], ...]  # each: its stages' (S (VP ...)) trees, in the order done
    # NP (label, span) -> the NPs its "except" phrase names (objects removed from its referents)
    exceptions: dict[PhraseKey, tuple[Phrase, ...]] = field(default_factory=dict)

    @property
    def n_stages(self) -> int:
        return max(len(c) for c in self.choices)

    @property
    def plain(self) -> bool:
        """True when the layer changed nothing: one choice, one stage, the parse itself."""
        return (len(self.choices) == 1 and len(self.choices[0]) == 1 and not self.exceptions
                and self.choices[0][0] == self.tree)

    def describe(self) -> list[str]:
        """The stage and alternative structure in lines, for `parse`."""
        lines = []
        many = len(self.choices) > 1
        for a, stages in enumerate(self.choices, 1):
            indent = ""
            if many:
                lines.append(f"alternative {a}:")
                indent = "  "
            for k, tree in enumerate(stages, 1):
                head = f"stage {k}: " if len(stages) > 1 else "goal: "
                lines.append(f"{indent}{head}{_text(tree)}")
        for (label, span), excluded in self.exceptions.items():
            lines.append(f"except: {', '.join(_text(e) for e in excluded)} (from the phrase at words "
                         f"{span[0] + 1}-{span[1]})")
        return lines


def _text(p: Phrase) -> str:
    """The phrase's words in the order its tree holds them: a stage whose pronoun became its
    antecedent reads "touch the red box", not the antecedent's place in the sentence first."""
    return " ".join(_written(p))


def _written(p: Phrase) -> list[str]:
    return [w for x in items(p) for w in ([x.word] if isinstance(x, Token) else _written(x))]


def key(p: Phrase) -> PhraseKey:
    return (p.label, p.span)


def items(p: Phrase) -> list[Token | Phrase]:
    """A phrase's own tokens and child phrases in the order they were written."""
    order = p.order or tuple([("t", i) for i in range(len(p.tokens))] + [("c", i) for i in range(len(p.children))])
    return [p.tokens[i] if kind == "t" else p.children[i] for kind, i in order]


def _rebuild(label: str, parts: list[Token | Phrase]) -> Phrase:
    tokens = tuple(x for x in parts if isinstance(x, Token))
    children = tuple(x for x in parts if isinstance(x, Phrase))
    order, nt, nc = [], 0, 0
    for x in parts:
        if isinstance(x, Token):
            order.append(("t", nt))
            nt += 1
        else:
            order.append(("c", nc))
            nc += 1
    default = [("t", i) for i in range(nt)] + [("c", i) for i in range(nc)]
    return Phrase(label, tokens, children, () if order == default else tuple(order))


class _Words:
    """The lexicon's stage and alternative words, as the structure layer asks about them."""

    def __init__(self, lex: Lexicon):
        self.lex = lex
        fw = lex.function_words
        self.after = set(fw("stage_after"))
        self.before = set(fw("stage_before"))
        self.ors = set(fw("disjunctions"))
        self.either = set(fw("either_words"))
        self.exceptions = [tuple(p.split()) for p in fw("exception_words")]
        self.ones = set(fw("one_nouns"))
        self.pronouns = set(fw("pronouns"))
        self.indefinites = set(fw("indefinite_determiners"))
        # the first words of stage adverbs that an after-word also starts ("after that")
        self.adverb_second = {tuple(p.split())[1] for p in fw("stage_adverbs") if len(p.split()) == 2}

    def is_or(self, t: Token) -> bool:
        return t.tag == "CC" and t.word in self.ors

    def exception_at(self, tokens: tuple[Token, ...]) -> bool:
        words = tuple(t.word for t in tokens)
        return any(words[i:i + len(e)] == e for e in self.exceptions for i in range(len(words)))


# --------------------------------------------------------------------------- "one"


def resolve_one(tree: Phrase, lex: Lexicon) -> Phrase:
    """Each "one" noun gets the noun of the object phrase before it (SPEC 8.4), "object" if none."""
    words = _Words(lex)
    tokens = tree.leaves()
    if not any(t.word in words.ones and t.tag == "NN" for t in tokens):
        return tree
    fallback = lex.any_type[0] if lex.any_type else "object"
    new: dict[int, Token] = {}
    last = None
    for t in tokens:
        if t.tag == "NN" and t.word in words.ones:
            new[t.index] = Token(last or fallback, "NN", t.index)
        elif t.tag == "NN" and lex.type_of_noun(t.word) is not None:
            last = t.word
    return _map_tokens(tree, lambda t: new.get(t.index, t) if t.word in words.ones else t)


# --------------------------------------------------------------------------- "either X", negated indefinites


def resolve_quantifiers(tree: Phrase, lex: Lexicon) -> Phrase:
    """"either X" with no "or" is "any X" (docs/language.md); under a negation an indefinite
    is every object that fits, so it becomes the plural ("don't hit either white chair" = "don't
    hit the white chairs"; "don't go near any cone" = "... the cones": none of them is touched
    or neared, where "any" as alternatives would let the robot pick one to spare)."""
    words = _Words(lex)
    negations = set(lex.function_words("negation_particles"))
    plural_of = {sg: pl for pl, sg in lex.plurals().items()}

    def either_np(p: Phrase) -> bool:
        return (p.label == "NP" and bool(p.tokens) and p.tokens[0].word in words.either
                and p.tokens[0].tag == "CC" and not any(words.is_or(t) for t in p.tokens))

    def visit(p: Phrase, negated: bool) -> Phrase:
        negated = negated or (p.label == "VP" and any(t.word in negations for t in p.tokens))
        tokens = p.tokens
        if either_np(p):
            tokens = (Token("any", "DT", tokens[0].index),) + tokens[1:]
        if negated and p.label == "NP" and tokens and tokens[0].tag == "DT" and tokens[0].word in words.indefinites:
            nouns = [t for t in tokens if t.tag == "NN" and t.word in plural_of]
            if nouns:
                tokens = (Token("the", "DT", tokens[0].index),) + tuple(
                    Token(plural_of[t.word], "NNS", t.index) if t in nouns else t for t in tokens[1:])
        kids = tuple(visit(c, negated) for c in p.children)
        if tokens == p.tokens and kids == p.children:
            return p
        return Phrase(p.label, tokens, kids, p.order)

    return visit(tree, False)


def resolve_positions(tree: Phrase, lex: Lexicon) -> Phrase:
    """"the left white chair" as "the white chair on the left" (lexicon `position_adjectives`): the
    describing word becomes the robot-relative bearing phrase of SPEC 8.4 after the noun."""
    places = position_adjectives(lex)
    if not places or not any(t.tag == "JJ" and t.word in places for t in tree.leaves()):
        return tree

    def visit(p: Phrase) -> Phrase:
        kids = tuple(visit(c) for c in p.children)
        pos = next((t for t in p.tokens if t.tag == "JJ" and t.word in places), None) if p.label == "NP" else None
        if pos is None:
            return p if kids == p.children else Phrase(p.label, p.tokens, kids, p.order)
        inner = _rebuild("NP", [x for x in _items_with(p, kids) if x is not pos])
        at = inner.span[1] - 1  # printed after the noun, as said: "the white chair on the left"
        pp = Phrase("PP", tuple(Token(w, tag_for(w), at) for w in places[pos.word]), ())
        return Phrase("NP", (), (inner, pp))

    return visit(tree)


def _items_with(p: Phrase, kids: tuple[Phrase, ...]) -> list[Token | Phrase]:
    """items(p) with its children replaced by `kids` (same order)."""
    return [kids[p.children.index(x)] if isinstance(x, Phrase) else x for x in items(p)]


# --------------------------------------------------------------------------- pronouns across stages


def _pronoun_np(p: Phrase, words: _Words) -> bool:
    return p.label == "NP" and not p.children and bool(p.tokens) and all(
        t.tag == "PRP" and t.word in words.pronouns for t in p.tokens)


def _named_nps(p: Phrase, words: _Words) -> list[Phrase]:
    """The NPs of p that name objects (not pronouns), outermost first, in pre-order."""
    return [x for x in walk_pre(p) if x.label == "NP" and not _pronoun_np(x, words)]


def _substitute(p: Phrase, old: Phrase, new: Phrase) -> Phrase:
    if p is old:
        return new
    if not p.children:
        return p
    return Phrase(p.label, p.tokens, tuple(_substitute(c, old, new) for c in p.children), p.order)


def _last_named(nps: list[Phrase], words: _Words, pronoun: str = "it") -> Phrase | None:
    """The object phrase a pronoun after `nps` stands for (SPEC 8.4), as features.py resolves one
    inside a stage: "them" the last conjoined or plural NP; "it" / "that" the object named last,
    so of "the red box and the crate" the crate (a conjunction is not one object). The NP ending
    last, the outermost of those. An "or" or "except" phrase is one object: its alternatives
    choose which, and the pronoun follows that choice (`_alternatives`)."""
    if pronoun == "them":
        fits = [n for n in nps if _joined(n, words) or _plural(n)]
    else:
        fits = [n for n in nps if not _joined(n, words) and not _plural(n)]
    if not fits:
        return None
    end = max(n.span[1] for n in fits)
    return next(n for n in fits if n.span[1] == end)


def _joined(np_: Phrase, words: _Words) -> bool:
    """An NP of NPs joined by "and" (not "or", not "either", not an exception)."""
    return (any(c.label == "NP" for c in np_.children) and not words.exception_at(np_.tokens)
            and any(t.tag == "CC" and t.word not in words.ors and t.word not in words.either
                    for t in np_.tokens))


def _plural(np_: Phrase) -> bool:
    """An NP whose head noun is plural ("the chairs", "the chairs near the table")."""
    p = np_
    while True:
        if p.tokens:
            return any(t.tag == "NNS" for t in p.tokens)
        heads = [c for c in p.children if c.label == "NP"]
        if not heads:
            return False
        p = heads[0]


def resolve_stage_pronouns(stages: list[Phrase], intro: list[Phrase], words: _Words) -> list[Phrase]:
    """A stage's pronoun with nothing named before it in its own stage refers to the object named
    last before it in the instruction (SPEC 8.4): an earlier stage's, or an opening sentence's.
    Each stage is grounded as its own tree, so such a pronoun becomes that noun phrase."""
    out: list[Phrase] = []
    earlier = [n for p in intro for n in _named_nps(p, words)]
    for vp in stages:
        own = _named_nps(vp, words)
        for pron in [x for x in walk_pre(vp) if _pronoun_np(x, words)]:
            before = [n for n in own if n.span[1] <= pron.span[0]]
            antecedent = _last_named(earlier, words, pron.tokens[0].word)
            if not before and antecedent is not None:
                choice = _action_choice_around(antecedent, out, words)
                if choice is not None:
                    raise AmbiguousPronounError(pron.tokens[0].word, " ".join(t.word for t in choice.leaves()))
                vp = _substitute(vp, pron, antecedent)
        out.append(vp)
        earlier += own
    return out


def _action_choice_around(np_: Phrase, stages: list[Phrase], words: _Words) -> Phrase | None:
    """The verb phrases joined by "or" (in an earlier stage) that hold `np_`, when its disjuncts
    name different objects; a noun-level "or" is not one (`_alternatives` ties its pronouns)."""
    for stage in stages:
        for p in walk_pre(stage):
            kids = [c for c in p.children if c.label == "VP"]
            if p.label != "VP" or len(kids) < 2 or not any(words.is_or(t) for t in p.tokens):
                continue
            if not (p.span[0] <= np_.span[0] and np_.span[1] <= p.span[1]):
                continue
            named = [frozenset(" ".join(t.word for t in n.leaves()) for n in _named_nps(k, words)) for k in kids]
            if len(set(named)) > 1:
                return p
    return None


def _pronouns_kept(alt: Phrase, whole: Phrase, words: _Words) -> Phrase:
    """An alternative of `whole` whose pronoun lost its antecedent to another disjunct ("go to the
    left of the chair or to the right of it": "to the right of it") gets that noun phrase back."""
    if alt is whole:
        return alt
    own = _named_nps(alt, words)
    named = _named_nps(whole, words)
    for pron in [x for x in walk_pre(alt) if _pronoun_np(x, words)]:
        if any(n.span[1] <= pron.span[0] for n in own):
            continue
        antecedent = _last_named([n for n in named if n.span[1] <= pron.span[0]], words, pron.tokens[0].word)
        if antecedent is not None:
            alt = _substitute(alt, pron, antecedent)
    return alt


def _map_tokens(p: Phrase, f) -> Phrase:
    return Phrase(p.label, tuple(f(t) for t in p.tokens), tuple(_map_tokens(c, f) for c in p.children), p.order)


# --------------------------------------------------------------------------- stages


def _stage_vps(tree: Phrase, words: _Words) -> list[Phrase]:
    """The stage VPs of the top S in the order they are to be done."""
    parts = items(tree)
    vps: list[tuple[Phrase, str | None]] = []
    pending: str | None = None
    everywhere: list[tuple[Token, Phrase]] = []  # "..., and don't hit the chairs" after the stages
    for i, x in enumerate(parts):
        if isinstance(x, Phrase) and x.label == "VP" and i and isinstance(parts[i - 1], Token) \
                and parts[i - 1].tag == "CC" and vps:
            everywhere.append((parts[i - 1], x))
            continue
        if isinstance(x, Token):
            nxt = parts[i + 1] if i + 1 < len(parts) else None
            follows_adverb = isinstance(nxt, Token) and nxt.word in words.adverb_second
            if x.word in words.after and not follows_adverb:
                pending = "after"
            elif x.word in words.before:
                pending = "before"
            continue
        if x.label != "VP":
            continue
        vps.append((_base_forms(x, words.lex) if pending else x, pending))
        pending = None
    stages: list[Phrase] = []
    i = 0
    while i < len(vps):
        vp, kind = vps[i]
        if kind is not None and not stages and i + 1 < len(vps):  # "after X-ing, Y": the next VP is the main
            main = vps[i + 1][0]
            stages += [vp, main] if kind == "after" else [main, vp]
            i += 2
            continue
        if kind is not None and stages:  # "Y after X-ing": the VP before is the main
            main = stages.pop()
            stages += [vp, main] if kind == "after" else [main, vp]
        else:
            stages.append(vp)
        i += 1
    out: list[Phrase] = []
    for vp in stages:
        if out and _elliptical(vp):
            vp = _carry_verb(vp, out[-1])
        elif out and _opens_elliptical(vp):  # "then the cone, keep clear of X": into the first conjunct
            vp = _substitute(vp, vp.children[0], _carry_verb(vp.children[0], out[-1]))
        out.append(vp)
    # a negated verb phrase joined after the stages holds over the whole motion: every stage's
    # (docs/semantics.md); each stage becomes "<stage> and <it>"
    for cc, vp in everywhere:
        out = [_rebuild("VP", [stage, cc, vp]) for stage in out]
    return out


def _base_forms(p: Phrase, lex: Lexicon) -> Phrase:
    """A gerund clause ("after touching X") as an imperative: VBG verbs to their base form (VB);
    while/without clauses inside keep theirs."""
    if p.label == "SBAR":
        return p
    tokens = tuple(Token(lex.verb_base(t.word) or t.word, "VB", t.index) if t.tag == "VBG" else t for t in p.tokens)
    return Phrase(p.label, tokens, tuple(_base_forms(c, lex) for c in p.children), p.order)


def _elliptical(vp: Phrase) -> bool:
    return not any(t.tag.startswith("VB") for t in vp.tokens) and not any(c.label == "VP" for c in vp.children)


def _opens_elliptical(vp: Phrase) -> bool:
    """A conjunction of verb phrases whose first one has no verb ("the cone and keep clear of X")."""
    return (not any(t.tag.startswith("VB") for t in vp.tokens) and bool(vp.children)
            and vp.children[0].label == "VP" and _elliptical(vp.children[0]))


def _head_vp(vp: Phrase) -> Phrase:
    """The last verb phrase with a verb of its own (the last conjunct of a conjunction)."""
    inner = [c for c in vp.children if c.label == "VP"]
    return _head_vp(inner[-1]) if inner and not any(t.tag.startswith("VB") for t in vp.tokens) else vp


def _carry_verb(vp: Phrase, before: Phrase) -> Phrase:
    """'then to the blue crate' after 'go to the red box' is 'go to the blue crate'; 'after that the
    sink' after 'go to the fridge' is 'go to the sink' (the preposition too before a bare object)."""
    head = _head_vp(before)
    at = vp.span[0]
    verb = [Token(t.word, t.tag, at) for t in items(head) if isinstance(t, Token) and t.tag != "CC"]
    parts = items(vp)
    place = next((c for c in head.children if c.label == "PP" and c.tokens and c.tokens[0].word != "with"), None)
    if place is not None and not any(isinstance(x, Phrase) and x.label == "PP" for x in parts):
        prep = [Token(t.word, t.tag, at) for t in place.tokens]
        parts = [_rebuild("PP", prep + [x]) if isinstance(x, Phrase) and x.label == "NP" else x for x in parts]
    return _rebuild("VP", verb + parts)


# --------------------------------------------------------------------------- alternatives


def _split_here(p: Phrase, words: _Words) -> tuple[list[Phrase], tuple[Phrase, ...]] | None:
    """The phrases one "or" (or "except") at p's own level leaves, or None when there is none there.

    Returns (variants, excluded): for an exception, the base NP and the excluded NPs.
    """
    own = [t for t in p.tokens if not (t.tag == "CC" and t.word in words.either)]
    has_or = any(words.is_or(t) for t in own)
    if p.label == "NP" and len(p.children) >= 2 and words.exception_at(p.tokens) and not has_or:
        nps = [c for c in p.children if c.label == "NP"]
        return [nps[0]], tuple(nps[1:])
    if not has_or:
        return None
    kids = list(p.children)
    if p.label == "VP" and any(c.label == "VP" for c in kids):
        return [c for c in kids if c.label == "VP"], ()
    if p.label == "NP" and any(c.label == "NP" for c in kids):
        return [c for c in kids if c.label == "NP"], ()
    if p.label == "VP":
        places = [c for c in kids if c.label == "PP" and (not c.tokens or c.tokens[0].word != "with")]
        verb = [t for t in own if not words.is_or(t)]
        others = [c for c in kids if c not in places]
        return [_rebuild("VP", verb + sorted(others + [pp], key=lambda c: c.span[0])) for pp in places], ()
    cut = next(i for i, t in enumerate(own) if words.is_or(t))
    left, right = own[:cut], own[cut + 1:]
    if p.label == "NP":
        noun = next((i for i, t in enumerate(right) if t.tag.startswith("NN")), len(right))
        dets = [t for t in left[:1] if t.tag in ("DT", "PRP$")]
        has_det = bool(right) and right[0].tag in ("DT", "PRP$")
        return [_rebuild("NP", left + right[noun:] + list(kids)),
                _rebuild("NP", ([] if has_det else dets) + right + list(kids))], ()
    if p.label == "PP":
        return [_rebuild("PP", _side(left, right, words.lex, p, first=True) + list(kids)),
                _rebuild("PP", _side(left, right, words.lex, p, first=False) + list(kids))], ()
    raise InstructionError(f'"{_text(p)}": cannot tell what "or" joins here; repeat the words on each side')


def _side(left: list[Token], right: list[Token], lex: Lexicon, p: Phrase, first: bool) -> list[Token]:
    """One side of "the left or the right of X" as a whole preposition of the lexicon."""
    def is_prep(ts):
        return lex.preposition(tuple(t.word for t in ts)) is not None

    if first:
        for k in range(len(right) + 1):
            if is_prep(left + right[k:]):
                return left + right[k:]
    else:
        for j in range(len(left), -1, -1):
            if is_prep(left[:j] + right):
                return left[:j] + right
    raise InstructionError(f'"{_text(p)}": cannot tell which places "or" joins; say each whole, '
                           f'e.g. "the left of the table or the right of the table"')


def _count(p: Phrase, words: _Words) -> int:
    split = _split_here(p, words)
    if split is not None:
        return sum(_count(v, words) for v in split[0])
    return math.prod(_count(c, words) for c in p.children)


Picks = tuple[tuple[PhraseKey, int], ...]  # which variant each "or" phrase took, by the phrase


def _alternatives(p: Phrase, words: _Words, exceptions: dict) -> list[tuple[Phrase, Picks]]:
    """p's alternatives, each with the variant it took at every "or" phrase it passed. A phrase
    said once and met again (a pronoun's antecedent copied into a later stage) has the same key,
    so `_consistent` keeps only the combinations that choose it the same way each time."""
    split = _split_here(p, words)
    if split is not None:
        variants, excluded = split
        if excluded:
            exceptions[key(variants[0])] = excluded
            return _alternatives(variants[0], words, exceptions)
        return [(a, picks + ((key(p), i),)) for i, v in enumerate(variants)
                for a, picks in _alternatives(v, words, exceptions)]
    if not p.children:
        return [(p, ())]
    out = []
    for combo in itertools.product(*(_alternatives(c, words, exceptions) for c in p.children)):
        picks = _consistent([pk for _, pk in combo])
        if picks is None:
            continue
        kids = tuple(a for a, _ in combo)
        out.append((p if kids == p.children else replace(p, children=kids), picks))
    return out


def _consistent(all_picks: list[Picks]) -> Picks | None:
    """The union of several alternatives' picks, None when one "or" phrase is chosen two ways."""
    merged: dict[PhraseKey, int] = {}
    for picks in all_picks:
        for k, i in picks:
            if merged.setdefault(k, i) != i:
                return None
    return tuple(merged.items())


def analyse_structure(tree: Phrase, lex: Lexicon, max_stages: int) -> Structure:
    """The stages x alternatives of one parse (see the module docstring).

    Raises TooManyStagesError beyond `max_stages` (SPEC 8.2: symbols.MAX_STAGES) and
    TooManyAlternativesError when the words alone ask for more than MAX_RAW_CHOICES choices.
    """
    words = _Words(lex)
    resolved = resolve_positions(resolve_quantifiers(resolve_one(tree, lex), lex), lex)
    intro = [c for c in resolved.children if c.label == "NP"]  # "see the green cone? go touch it"
    stages = _stage_vps(resolved, words)
    if len(stages) == 1 and intro and len(resolved.children) == len(intro) + 1:
        stages = []  # one goal after an opening sentence: the tree itself (its pronoun sees the intro)
        choices = ((tree,),)
        return Structure(tree, choices, {})
    stages = resolve_stage_pronouns(stages, intro, words)
    if len(stages) > max_stages:
        raise TooManyStagesError(len(stages), max_stages)
    n = math.prod(_count(vp, words) for vp in stages)
    if n > MAX_RAW_CHOICES:
        raise TooManyAlternativesError(n, "alternatives in its words alone")
    exceptions: dict[PhraseKey, tuple[Phrase, ...]] = {}
    per_stage = [[(_pronouns_kept(alt, vp, words), picks) for alt, picks in _alternatives(vp, words, exceptions)]
                 for vp in stages]
    # a stage's pronoun copied its antecedent from an earlier stage: only the combinations where
    # both take the same "or" variant are readings ("the red box or the crate, then touch it")
    choices = tuple(tuple(Phrase("S", (), (vp,)) for vp, _ in combo) for combo in itertools.product(*per_stage)
                    if _consistent([picks for _, picks in combo]) is not None)
    if len(stages) == 1 and len(choices) == 1 and not exceptions and stages[0] == tree.children[0] \
            and len(tree.children) == 1 and not tree.tokens:
        choices = ((tree,),)
    return Structure(tree, choices, exceptions)


def indefinite(np_: Phrase, lex: Lexicon) -> bool:
    """An NP whose head starts with "a", "an" or "any" (SPEC 8.3: every fitting object is an alternative)."""
    words = _Words(lex)
    p = np_
    while True:
        if p.tokens and p.tokens[0].tag == "DT" and p.tokens[0].word in words.indefinites:
            return True
        heads = [c for c in p.children if c.label == "NP"]
        if p.tokens or not heads:
            return False
        p = heads[0]


def definite(np_: Phrase, lex: Lexicon) -> Phrase:
    """The NP with its head's indefinite determiner made "the" (to ask which objects it fits)."""
    words = _Words(lex)

    def swap(t: Token) -> Token:
        return Token("the", "DT", t.index) if t.tag == "DT" and t.word in words.indefinites else t
    return _map_tokens(np_, swap)


def walk_pre(p: Phrase) -> Iterator[Phrase]:
    yield p
    for c in p.children:
        yield from walk_pre(c)
