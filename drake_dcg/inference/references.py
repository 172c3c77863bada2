"""Two references of SPEC 9.4 that need the scene: "the other X" and "the small one, not the big one".

Both are read by grounding, not by patterns over the words:

- "the other X" (or "the other one") where the instruction named one X before it and exactly
  one more X exists is that one; it is replaced by a description of it that grounds to it
  alone (tried, among "the nearest X", "the farthest X", "the X on your left / right");
- "X, not Y" (also "X but not Y", "X and not Y"): the negated phrase must describe another object than the ones the rest of the
  instruction uses; it is then dropped (and reported), otherwise the instruction exits 2.

`ground(model, words, world)` is the caller's grounding of a word sequence (a Grounding).
"""
from __future__ import annotations

from drake_dcg.inference.errors import AmbiguousReferenceError
from drake_dcg.language.errors import InstructionError
from drake_dcg.lexicon import Lexicon


class UnresolvedReferenceError(InstructionError):
    """"the other X" or "not Y" that cannot be read in this scene (names what to change)."""


def _used(g) -> set[str]:
    return {c.child for s in g.alternative_sets for c in s if not c.is_implicit_collision}


def _stage_words(lex: Lexicon) -> set[str]:
    return {w for p in lex.function_words("stage_adverbs") for w in p.split()} | {"and", "but"}


def _fits(model, nominal: tuple[str, ...], world, ground) -> tuple[str, ...]:
    """The objects "the NOMINAL" fits (one when it settles one, the candidates when several),
    whatever an answer fixed for the instruction's own phrases (SPEC 9.7)."""
    from dataclasses import replace

    from drake_dcg.inference.choices import choosing, current

    try:
        with choosing(replace(current(), objects=())):
            g = ground(model, ("go", "to", "the", *nominal), world)
    except AmbiguousReferenceError as e:
        return tuple(e.candidates)
    except ValueError:
        return ()
    return tuple(sorted(_used(g)))


def resolve_not(model, words: tuple[str, ...], world, lex: Lexicon, ground):
    """(words without ", not Y", [(Y, object)]) when the negated noun phrase names another object."""
    dets = lex.function_words("determiners")
    stages = _stage_words(lex)
    for i in range(2, len(words) - 1):
        if words[i] != "not" or words[i + 1] not in dets or words[i - 1] in ("do", "does", "n't", "will"):
            continue
        start = i - 1 if words[i - 1] in ("but", "and") else i  # "X, not Y", "X but not Y", "X and not Y"
        j = i + 2
        while j < len(words) and words[j] not in stages:
            j += 1
        negated = words[i + 1:j]
        rest = words[:start] + words[j:]
        before = [w for w in words[:start] if lex.type_of_noun(w)]
        noun = before[-1] if before else None
        said = " ".join(negated)
        meant = tuple(noun if w == "one" and noun else w for w in negated)
        fits = _fits(model, meant[1:] if meant[0] in dets else meant, world, ground)
        if len(fits) != 1:
            raise UnresolvedReferenceError(f'"not {said}" fits {len(fits) or "no"} object{"s" * (len(fits) != 1)}'
                                  f'{" (" + ", ".join(fits) + ")" if fits else ""}: name the one you do not mean, '
                                  f'or leave it out')
        used = _used(ground(model, rest, world))
        if fits[0] in used:
            raise UnresolvedReferenceError(f'"not {said}" describes {fits[0]}, the object the instruction asks for: '
                                  f'describe the one you mean so that it is another')
        return rest, [(said, fits[0])]
    return words, []


def resolve_other(model, words: tuple[str, ...], world, lex: Lexicon, ground):
    """(words with "the other X" replaced by a description of it, [(typed, object)])."""
    from drake_dcg.inference.nothing_dropped import object_phrases

    stages = _stage_words(lex)
    for i in range(1, len(words) - 1):
        if words[i] != "other" or words[i - 1] != "the":
            continue
        j = i + 1
        while j < len(words) and (words[j] in lex.colors or lex.adjective(words[j]) is not None):
            j += 1
        if j >= len(words) or not (words[j] == "one" or lex.type_of_noun(words[j])):
            continue
        said = " ".join(words[i - 1:j + 1])
        prefix = list(words[:i - 1])
        while prefix and prefix[-1] in stages:
            prefix.pop()
        chosen = _chosen(said, world)
        if chosen is not None:  # SPEC 9.7: an answer said which one
            return _described(model, words, i, j, said, chosen, world, lex, ground)
        g = None
        if any(lex.type_of_noun(w) or w in lex.any_type for w in prefix):
            try:
                g = ground(model, tuple(prefix), world)
            except AmbiguousReferenceError:
                raise
            except ValueError:  # "stay away from the ball and go to": the words before are no instruction
                g = None
        named = None
        for np_ in reversed(object_phrases(g.parse, lex)) if g is not None and g.parse is not None else ():
            head = np_
            while not head.tokens and head.children and head.children[0].label == "NP":
                head = head.children[0]  # "the white chair by the table": its head noun phrase
            nouns = [t for t in head.tokens if lex.type_of_noun(t.word)]
            if nouns and (words[j] == "one" or lex.type_of_noun(nouns[-1].word) == lex.type_of_noun(words[j])):
                objs = {s.name for pg in g.phrases if pg.label == "NP" and tuple(pg.span) == np_.span
                        for s, _ in pg.symbols if getattr(s, "kind", "object") == "object"}
                describing = tuple(t.word for t in head.tokens if t.word in lex.colors)
                named = (objs, describing + (nouns[-1].word,))
                break
        if named is None and (g is None or g.parse is None):  # no parse to read (no whole instruction, a
            named = _named_in_words(model, prefix, words[j], world, lex, ground)  # pick-up): the words
        if named is None:
            _ask_which_pair(model, words, i, j, said, world, lex, ground)
        if len(named[0]) != 1:
            raise UnresolvedReferenceError(f'"{said}": the instruction names no one {words[j]} before it; '
                                  f'describe the one you mean')
        objs, nominal = named
        if words[j] != "one":
            nominal = tuple(words[i + 1:j + 1])
        others = [o for o in _fits(model, nominal, world, ground) if o not in objs]
        if len(others) != 1:
            raise UnresolvedReferenceError(f'"{said}": {len(others) or "no"} other {" ".join(nominal)} '
                                  f'{"are" if len(others) > 1 else "is"} in the scene'
                                  f'{" (" + ", ".join(others) + ")" if others else ""}; describe the one you mean')
        return _described(model, words, i, j, said, others[0], world, lex, ground, nominal)
    return words, []


def _named_in_words(model, prefix, noun: str, world, lex: Lexicon, ground):
    """(objects, nominal) of the last noun phrase of `prefix` whose noun is of `noun`'s type (any
    type for "one"), read from the words: "pick up the yellow block, then put the other block"."""
    dets = {"the", "a", "an", "this", "that", "your"}
    for k in range(len(prefix) - 1, -1, -1):
        kind = lex.type_of_noun(prefix[k])
        if not kind or kind == "*" or (noun != "one" and kind != lex.type_of_noun(noun)):
            continue
        start = k
        while start > 0 and (prefix[start - 1] in lex.colors or lex.adjective(prefix[start - 1]) is not None):
            start -= 1
        nominal = tuple(prefix[start:k + 1])
        if start == 0 or prefix[start - 1] not in dets:
            return None
        describing = tuple(w for w in nominal if w in lex.colors)
        return set(_fits(model, nominal, world, ground)), describing + (prefix[k],)
    return None


def _chosen(said: str, world) -> str | None:
    from drake_dcg.inference.choices import current

    name = current().object_for(said)
    return name if name in world.names else None


def _ask_which_pair(model, words, i: int, j: int, said: str, world, lex: Lexicon, ground) -> None:
    """ "the other X" where the instruction names no X before it: with exactly two X in the scene
    either may be meant, so it is a question between them (SPEC 9.7); "the other one" likewise
    when exactly one kind of object comes in a pair. Otherwise a refusal naming the phrase."""
    if words[j] != "one":
        fits = _fits(model, tuple(words[i + 1:j + 1]), world, ground)
    else:
        kinds: dict[str, list[str]] = {}
        for o in world.objects:
            kinds.setdefault(o.type, []).append(o.name)
        pairs = [names for names in kinds.values() if len(names) == 2]
        fits = tuple(pairs[0]) if len(pairs) == 1 else ()
    if len(fits) == 2:
        raise AmbiguousReferenceError(f'"{said}": nothing named before it, and the scene has two '
                                      f'({fits[0]}, {fits[1]}): say which one', said, fits)
    raise UnresolvedReferenceError(f'"{said}" refers to nothing named before it: describe the object you mean '
                                   f'(e.g. "the red chair" or "the chair on your right")')


def _described(model, words, i: int, j: int, said: str, target: str, world, lex: Lexicon, ground,
               nominal: tuple[str, ...] | None = None):
    """(words with "the other X" replaced by a description that grounds to `target` alone, [(typed, target)])."""
    if nominal is None:
        o = world.object(target)
        nominal = tuple(words[i + 1:j + 1]) if words[j] != "one" else \
            tuple(w for w in (o.color, next((w for w in (t.lower() for t in lex.types[o.type].words)
                                              if lex.type_of_noun(w) == o.type), o.type)) if w)
    for desc in (("the", "nearest", *nominal), ("the", "farthest", *nominal),
                 ("the", *nominal, "on", "your", "left"), ("the", *nominal, "on", "your", "right")):
        try:
            if _used(ground(model, ("go", "to", *desc), world)) == {target}:
                return (*words[:i - 1], *desc, *words[j + 1:]), [(said, target)]
        except ValueError:
            continue
    raise UnresolvedReferenceError(f'"{said}" is {target}, which no description the robot knows picks out alone: '
                          f'describe it by a place (e.g. "the {" ".join(nominal)} near the table")')
