"""How a question names the objects it asks about (SPEC 9.7: "the red box by the table (2.0, 1.0)").

An option names its object in the person's words ("sofa" when they said sofa, "block" in a
scene with blocks) with what tells it apart from the other candidates: its size where they
differ by it, its colour, where it rests ("on the white table"), what rests on it ("with the
cup on it"), the nearest other object ("by the fridge") when no other candidate shares it, else
where it is from the robot at the start ("on your left", "nearer you"); then its position.
`describe_object` also gives the words an answer may use for it, with those that set it apart
as a person sees it (the nearer one, the one more to the left, the one on the floor).
"""
from __future__ import annotations

import math
import re

BY_LANDMARK_M = 1.5      # "the red box by the table": the nearest other object within this


def words_of(text: str) -> list[str]:
    return re.findall(r"[a-z0-9]+", text.lower().replace("'s", ""))


# The word a question uses for a type: the lexicon's first word, except that in a scene with
# blocks "block" names them (SPEC 9.8; the lexicon files "block" under boxes for older scenes).
DISPLAY_NOUN = {"block": "block"}
NEAR_WORDS = frozenset({"closer", "closest", "nearer", "nearest"})
FAR_WORDS = frozenset({"farther", "farthest", "further", "furthest", "far"})
APART_M = 0.3            # nearer / farther, left / right only where the candidates differ this much


def noun_of(world, name: str, lex) -> str:
    """The word for an object: its name's word where that is a word for its type ("counter" for
    white_counter), else the lexicon's first word for its type."""
    o = world.object(name)
    entry = (lex.types.get(o.type) if hasattr(lex, "types") else None)
    for w in words_of(name):
        if w in (getattr(entry, "words", ()) or ()) and lex.type_of_noun(w) == o.type:
            return w
    if o.type in DISPLAY_NOUN:
        return DISPLAY_NOUN[o.type]
    entry = (lex.types.get(o.type) if hasattr(lex, "types") else None)
    words = list(getattr(entry, "words", ()) or ())
    return words[0] if words else o.type


def type_words(lex, otype: str) -> set[str]:
    """Every word the lexicon has for a type (and block, cube, brick for blocks: SPEC 9.8)."""
    entry = lex.types.get(otype) if getattr(lex, "types", None) else None
    words = {w for t in (getattr(entry, "words", ()) or ()) for w in words_of(t)} | {otype}
    return words | ({"block", "cube", "brick"} if otype == "block" else set())


def typed_noun(otype: str, said: str, world, name: str, lex) -> str:
    """The word the person used for objects of `otype` ("sofa", "block"), else the question's
    word for the type: a question asks in the person's words."""
    words = type_words(lex, otype)
    for w in reversed(words_of(said)):
        if w in words and (lex.type_of_noun(w) == otype or otype in DISPLAY_NOUN):
            return DISPLAY_NOUN.get(otype, w) if w == "brick" and "brick" not in said.split() else w
    return noun_of(world, name, lex)


def head_noun(phrase: str, names, world, lex, said: str = "") -> str:
    """The noun of "Which X do you mean": the candidates' type in the person's word, "one"
    when they are of several types ("the cup or the can")."""
    types = {world.object(n).type for n in names}
    if len(types) != 1:
        return "one"
    otype = next(iter(types))
    return typed_noun(otype, f"{phrase} {said}" if said else phrase, world, names[0], lex)


def footprint_area(o) -> float:
    """Its horizontal footprint (m²): "the big one" where the candidates differ by it."""
    size = getattr(o, "size", None) or (0.0, 0.0)
    return float(size[0]) * float(size[1])


def _landmark_words(world, landmark, lex) -> tuple[str, set[str]]:
    """("the white counter", its words): the landmark's name word where it is a word for its
    type ("counter"), its colour where another object of its type shares the scene."""
    noun = next((w for w in words_of(landmark.name) if w in type_words(lex, landmark.type)
                 and lex.type_of_noun(w) == landmark.type), None) or noun_of(world, landmark.name, lex)
    twins = [o for o in world.objects if o.type == landmark.type and o.name != landmark.name]
    colour = landmark.color if landmark.color and twins else None
    text = f"the {colour + ' ' if colour else ''}{noun}"
    words = {*words_of(noun), *words_of(landmark.name), landmark.type, *type_words(lex, landmark.type)}
    if landmark.color:
        words.add(landmark.color)
    return text, words


def _bearing(world, x: float, y: float) -> float:
    """Degrees from the robot's heading at the start, positive to its left."""
    rx, ry = world.start_xy[:2]
    yaw = float((world.start_pose or world.robot_pose)[2])
    ang = math.atan2(y - float(ry), x - float(rx)) - yaw
    return math.degrees((ang + math.pi) % (2 * math.pi) - math.pi)


def _distance(world, x: float, y: float) -> float:
    rx, ry = world.start_xy[:2]
    return math.hypot(x - float(rx), y - float(ry))


def _compared(world, o, others) -> set[str]:
    """The words that set `o` apart from the other candidates as a person sees them: the
    nearer / farther one, the one more to the left / right (from the robot at the start)."""
    if not others:
        return set()
    x, y = float(o.pose[0]), float(o.pose[1])
    d = _distance(world, x, y)
    ds = [_distance(world, float(p.pose[0]), float(p.pose[1])) for p in others]
    words: set[str] = set()
    if d < min(ds) - APART_M:
        words |= NEAR_WORDS
    elif d > max(ds) + APART_M:
        words |= FAR_WORDS
    b = abs(_bearing(world, x, y))  # "the one in front of you": the one nearest straight ahead
    if b < 45 and all(abs(_bearing(world, float(p.pose[0]), float(p.pose[1]))) > b + 20 for p in others):
        words |= {"front", "ahead", "straight"}
    lat = _lateral(world, x, y)  # left / right as a person sees across the scene: the lateral offset
    lats = [_lateral(world, float(p.pose[0]), float(p.pose[1])) for p in others]
    if lat > max(lats) + APART_M:
        words |= {"left", "leftmost"}
    elif lat < min(lats) - APART_M:
        words |= {"right", "rightmost"}
    return words


def _lateral(world, x: float, y: float) -> float:
    """The point's offset to the robot's left at the start (metres; negative: to its right)."""
    rx, ry = world.start_xy[:2]
    yaw = float((world.start_pose or world.robot_pose)[2])
    return -(x - float(rx)) * math.sin(yaw) + (y - float(ry)) * math.cos(yaw)


def _prefix(world, name: str, among, lex, noun: str) -> tuple[list[str], set[str]]:
    """(["the", "big", "red", "box"], their words): size where the candidates of its type differ
    by it, colour, the noun."""
    o = world.object(name)
    twins = [world.object(n) for n in among if n != name and world.object(n).type == o.type]
    parts, words = ["the"], set()
    if twins and any(abs(footprint_area(x) - footprint_area(o)) > 1e-6 for x in twins):
        big = footprint_area(o) > max(footprint_area(x) for x in twins)
        small = footprint_area(o) < min(footprint_area(x) for x in twins)
        if big or small:
            parts.append("big" if big else "small")
            words |= {"big", "large", "bigger", "larger"} if big else {"small", "little", "smaller"}
    if o.color:
        parts.append(o.color)
        words.add(o.color)
    parts.append(noun)
    return parts, words


def _place_of(world, name: str, among, avoid=frozenset()):
    """How a candidate is placed for a person: ("on", its support), ("by", the nearest other
    object) when no other candidate shares it, else ("from", None): from the robot."""
    o = world.object(name)
    support = world.object(o.rests_on) if getattr(o, "rests_on", None) in world.names else None
    if support is not None and support.name not in among and not any(
            getattr(world.object(n), "rests_on", None) == support.name for n in among if n != name):
        return "on", support
    held = [x for x in world.objects if getattr(x, "rests_on", None) == name and x.name not in among
            and x.name not in avoid]
    if len(held) == 1 and not any(getattr(x, "rests_on", None) == n and x.type == held[0].type
                                  for x in world.objects for n in among if n != name):
        return "with", held[0]
    landmark = _landmark(world, o, (*among, *avoid))
    if landmark is not None and not any(_landmark(world, world.object(n), (*among, *avoid)) is landmark
                                        for n in among if n != name):
        return "by", landmark
    return "from", None


def describe_object(world, name: str, among, lex, noun: str | None = None,
                    avoid=frozenset()) -> tuple[str, frozenset[str]]:
    """("the red cup on the orange table (1.8, 0.3)", the words an answer may use for it):
    size where the candidates of its type differ by it, colour, where it rests or the nearest
    other object within BY_LANDMARK_M (when no other candidate shares it), else where it is from
    the robot; and its position. The words add what sets it apart as a person sees it (the
    nearer one, the left one)."""
    o = world.object(name)
    others = [world.object(n) for n in among if n != name]
    noun = noun or noun_of(world, name, lex)  # the noun the question's phrase used, else its type's
    words = {*words_of(name), *words_of(noun), *type_words(lex, o.type)}
    parts, said = _prefix(world, name, among, lex, noun)
    words |= said
    x, y = float(o.pose[0]), float(o.pose[1])
    how, landmark = _place_of(world, name, among, avoid)  # not by an object another answer chose
    if landmark is not None:
        text, lwords = _landmark_words(world, landmark, lex)
        parts.append(f"with {text} on it" if how == "with" else f"{how} {text}")
        words |= lwords | ({"on", "top"} if how == "on" else {"with"} if how == "with" else
                           {"by", "near", "next", "beside"})
    else:
        # told apart by position only from the candidates it would otherwise share its words with
        alike = [world.object(n) for n in among if n != name and _place_of(world, n, among, avoid)[0] == "from"
                 and _prefix(world, n, among, lex, noun)[0] == parts]
        where = _from_robot(world, x, y, alike)
        parts.append(where)
        words |= set(words_of(where)) - {"of", "you", "your", "the", "to", "more", "away", "on", "than", "other"}
        words |= ({"front", "ahead"} if "ahead" in where else set()) | \
            ({"back", "behind"} if "behind" in where else set())
    if getattr(o, "rests_on", None) is None and any(getattr(x, "rests_on", None) for x in others):
        words |= {"floor", "ground"}  # "the one on the floor": the others rest on something
    compared = _compared(world, o, others)
    if "left" in compared or "right" in compared:  # "the left one" is the one more to the left
        words -= {"left", "right"}
    words |= compared
    return f"{' '.join(parts)} ({x:.1f}, {y:.1f})", frozenset(w for w in words if not w.isdigit())


def _landmark(world, o, among):
    """The nearest object not among the candidates, within BY_LANDMARK_M of `o`'s centre."""
    best, best_d = None, BY_LANDMARK_M
    for other in world.objects:
        if other.name in among or other.name == o.name or getattr(other, "rests_on", None) == o.name:
            continue  # what rests on it says "with ... on it" instead
        d = math.hypot(float(other.pose[0]) - float(o.pose[0]), float(other.pose[1]) - float(o.pose[1]))
        if d < best_d:
            best, best_d = other, d
    return best


def _from_robot(world, x: float, y: float, others=()) -> str:
    """Where a point is from the robot at the start, in words that set it apart from `others`
    where its side does not: "on your left", "nearer you", "farther away", "more to your left"."""
    ang = _bearing(world, x, y)
    if abs(ang) <= 3:
        side = "straight ahead of you"
    elif abs(ang) >= 177:
        side = "straight behind you"
    else:
        side = "on your left" if ang > 0 else "on your right"
    same = [p for p in others if _from_robot(world, float(p.pose[0]), float(p.pose[1])) == side]
    if not same:
        return side
    d = _distance(world, x, y)
    ds = [_distance(world, float(p.pose[0]), float(p.pose[1])) for p in same]
    if d < min(ds) - APART_M:
        return f"{side}, nearer you"
    if d > max(ds) + APART_M:
        return f"{side}, farther away"
    lat = _lateral(world, x, y)
    lats = [_lateral(world, float(p.pose[0]), float(p.pose[1])) for p in same]
    if lat > max(lats):
        return f"{side}, furthest to the left" if len(same) > 1 else f"{side}, left of the other"
    if lat < min(lats):
        return f"{side}, furthest to the right" if len(same) > 1 else f"{side}, right of the other"
    return side


def places(world, candidates, lex) -> tuple:
    """The scene's objects other than the candidates: (their words, position), for answers that
    name another object ("the one closest to the table")."""
    out = []
    for o in world.objects:
        if o.name in candidates:
            continue
        words = {*words_of(o.name), *type_words(lex, o.type), *([o.color] if o.color else [])}
        out.append((frozenset(words), (float(o.pose[0]), float(o.pose[1]))))
    return tuple(out)
