"""Corpus C: schema-3 scenes and SPEC 9.8's manipulation instructions, seeded and annotated.

Why a module of its own: corpora A and B draw navigation templates (corpus.templates) in
navigation scenes; corpus C draws *phrase families* of SPEC 9.8 in scenes of
`scene.sampler.sample_manipulation_scene` (small things resting on tables, shelves, crates and
the floor). Each family writes its instruction as an annotated phrase tree (corpus.phrases:
NP -> objects, PP -> regions for the places the DCG has regions for, VP -> the stage's SPEC 9.8
constraints) and its expected set is built here from the family's meaning in SPEC 9.8 - never
by grounding the instruction - so the corpus can test the grounding.

Families (`FAMILIES`, weights `FAMILY_WEIGHTS`): pick (pick up / grab / take / lift / get /
fetch / grasp / hold X, "pick X up"), take_off ("take X off Y"), put_on (put / place / set /
drop / leave / stack / stick / pop / set down X on / onto / on top of Y), put_near, put_side
(left / right / behind / in front of, SPEC 9.1's frames), put_between, put_down ("put X down",
"pick up X and drop it"), bring (bring / carry / move / take X to Y), pick_then_put (two verbs
joined by "and" or a sentence break, with "it" for the held object), pick_then_go (the held
object stays held), go_and_pick ("go to Y and grab X": one stage), two_moves ("it" is the
object the previous stage moved), and the refusals of SPEC 9.8 / 9.4 (`REFUSALS`), written as
SPEC 9.7 refusal cases (`"exit": 2, "refuse": KIND, "mentions": WORD`). Courtesy ("please",
"could you", "thanks") wraps a share of the instructions.

A unit of work is one scene; its seed derives from (corpus, seed, scene index) exactly as for
A and B, so the corpus is the same on any number of workers, and the train/test split is by
scene (corpus.splits: held-out scenes are never seen in training).
"""
from __future__ import annotations

import random
from dataclasses import dataclass, replace
from typing import Any, Callable

from drake_dcg.corpus.phrases import Node, Words, flatten, w
from drake_dcg.corpus.refer import Describer
from drake_dcg.symbols import FLOOR, Constraint, with_implicit_constraints
from drake_dcg.world import WorldModel

FRONTED = ("chair", "couch", "sink", "fridge")  # SPEC 9.1: front / back in the object's own frame
NOT_SURFACES = ("chair", "barrel", "cone", "couch", "cup", "can", "bottle", "hammer")


@dataclass(frozen=True)
class ManipulationConfig:
    """Shape of corpus C."""

    name: str
    n_scenes: int
    items_per_scene: int
    youbot_fraction: float
    courtesy_prob: float
    refusal_fraction: float


MANIPULATION_CORPORA = {
    # 360 scenes x 8 items: about 2,900 examples, a fifth of them refusals.
    "C": ManipulationConfig("C", 360, 8, 0.2, 0.2, 0.2),
}

FAMILY_WEIGHTS = {
    "pick": 3, "take_off": 1, "put_on": 3, "put_near": 2, "put_side": 2, "put_between": 1, "put_down": 1,
    "bring": 2, "pick_then_put": 2, "pick_then_go": 1, "go_and_pick": 1, "two_moves": 1,
}
REFUSALS = ("not-graspable", "occupied", "not-a-surface", "container", "two-objects", "no-person",
            "cannot-do", "gripper-alone", "no-meaning")

PICK_VERBS = ("pick up", "grab", "take", "lift", "get", "fetch", "grasp", "hold", "pick_up_after")
PUT_VERBS = ("put", "place", "set", "drop", "leave", "stack", "stick", "pop", "set down")
ON_PREPS = ("on", "onto", "on top of")
NEAR_PREPS = ("next to", "near", "by", "beside")
SIDE_PREPS = {"left": ("to the left of", "left of"), "right": ("to the right of", "right of"),
              "back": ("behind",), "front": ("in front of",)}
BRING_VERBS = ("bring", "carry", "move", "take")
CANNOT_VERBS = ("push", "open", "close", "kick", "roll", "throw")
NO_MEANING = ("swap", "tidy up")
_TAG = {"on": "IN", "onto": "IN", "top": "NN", "of": "IN", "next": "JJ", "to": "TO", "near": "IN", "by": "IN",
        "beside": "IN", "the": "DT", "left": "NN", "right": "NN", "behind": "IN", "in": "IN", "front": "NN",
        "between": "IN", "off": "IN", "up": "RP", "down": "RP", "over": "RP", "and": "CC", "then": "RB",
        "it": "PRP", "now": "RB", "into": "IN", "inside": "IN", "me": "PRP", "from": "IN"}
_COURTESY_TAG = {"please": "UH", "could": "MD", "can": "MD", "you": "PRP", "thanks": "UH", "for": "IN",
                 "me": "PRP"}
_REGION = {"left": "left", "right": "right", "back": "back", "front": "front"}


class _Skip(Exception):
    """The scene cannot hold this family (no suitable objects); another is drawn."""


def _words(tokens: str) -> list[tuple[str, str]]:
    return [w(t, _TAG.get(t, "VB")) for t in tokens.split()]  # "" gives none


def _c(rel: str, parent: str, child: str, window: str = "terminal", **kw) -> Constraint:
    return Constraint(rel, parent, child, window, "active", **kw)


class _Item:
    """One instruction being written in one world: objects, NPs, the stages of its set."""

    def __init__(self, world: WorldModel, words: Words, rng: random.Random):
        self.world, self.rng = world, rng
        self.words = _scene_words(words, world)
        self.d = Describer(world, self.words, rng, variation=0.3)
        caps = _caps(world)
        self.graspable = [o.name for o in world.objects if not caps.grasp(world, o.name)]
        self.surfaces = [o.name for o in world.objects if o.is_surface and not caps.place(world, o.name)]

    def np(self, target: str) -> Node:
        if target == FLOOR:
            return Node("NP", [w("the", "DT"), w(self.rng.choice(("floor", "ground")), "NN")])  # no scene object
        ref = self.d.choose(target, allow_relation=False)
        node = None if ref is None else self.d.np(target, ref)
        if node is None or node.value != [target]:
            raise _Skip(f"no description picks {target} alone")
        return node

    def it(self, target: str) -> Node:
        """A pronoun for the object a stage moved: not annotated. SPEC 9.8's "it" is the held or the
        last moved object, which the rule layer binds; the DCG's pronoun factor learns corpus B's
        reading (the nearest earlier noun phrase), and "put the cup on the box, then put the can next
        to it" (it: the cup) would teach it the opposite."""
        return Node("NP", [w(self.rng.choice(("it", "it", "that")), "PRP")])

    def pick_vp(self, x: str, np_node: Node | None = None) -> Node:
        verb = self.rng.choice(PICK_VERBS)
        np_node = np_node or self.np(x)
        stage = [_c("holding", "gripper", x)]
        if verb == "pick_up_after":
            parts = [w(self.rng.choice(("pick", "lift")), "VB"), np_node, w("up", "RP")]
        else:
            parts = [*_words(verb), np_node]
        return Node("VP", parts, "constraints", _dicts(stage))

    def support_of(self, x: str) -> str:
        return self.world.object(x).rests_on or FLOOR

    def pick_two(self) -> tuple[str, str]:
        if len(self.graspable) < 1:
            raise _Skip("nothing graspable")
        x = self.rng.choice(self.graspable)
        return x, self.support_of(x)


def _dicts(cs: list[Constraint]) -> list[dict[str, Any]]:
    return [c.to_dict() for c in cs]


def _scene_words(words: Words, world: WorldModel) -> Words:
    """SPEC 9.8: in a scene with a block, "block" / "cube" name blocks, so boxes are not called so."""
    if not any(o.type == "block" for o in world.objects):
        return words
    types = dict(words.type_words)
    types["box"] = tuple(t for t in types["box"] if t not in ("block", "cube"))
    return replace(words, type_words=types)


class _Caps:
    """SPEC 9.8's graspability and surfaces, from scene.graspability (the one source)."""

    @staticmethod
    def grasp(world, name):
        from drake_dcg.scene.graspability import grasp_problems

        return grasp_problems(world, name)

    @staticmethod
    def place(world, name):
        from drake_dcg.scene.graspability import place_problems

        return place_problems(world, name)


def _caps(_world) -> _Caps:
    return _Caps()


def _side_frame(world: WorldModel, y: str, side: str) -> str | None:
    """SPEC 9.1's frame of "X <side> of Y" (None: the two readings are a question; not written)."""
    if world.object(y).type not in FRONTED:
        return "viewer"
    return "object" if side in ("front", "back") else None


# -- families -------------------------------------------------------------------------------
def _vp(parts: list, stages: list[list[Constraint]]) -> Node:
    return Node("VP", parts, "constraints", _dicts([c for s in stages for c in s]))


def _place_stage(it: _Item, x: str, kind: str) -> tuple[list, list[Constraint]]:
    """Words and the put stage for placing x by `kind` (on | near | side | between)."""
    rng, world = it.rng, it.world
    if kind == "on":
        ys = [s for s in it.surfaces if s != x and s != it.support_of(x) and not _above(world, s, x)]
        if not ys:
            raise _Skip("no other surface")
        y = rng.choice(ys)
        prep = rng.choice(ON_PREPS)
        return [Node("PP", [*_words(prep), it.np(y)]), ], [_c("on", x, y)]
    others = [o.name for o in world.objects if o.name != x and not _above(world, o.name, x)]
    if kind == "near":
        y = rng.choice(others)
        prep = rng.choice(NEAR_PREPS)
        return [Node("PP", [*_words(prep), it.np(y)], "regions", [{"relation": "near", "child": y}])], \
            [_c("proximity", x, y)]
    if kind == "side":
        for _ in range(10):
            y, side = rng.choice(others), rng.choice(tuple(SIDE_PREPS))
            frame = _side_frame(world, y, side)
            if frame is not None:
                break
        else:
            raise _Skip("no side without a question")
        prep = rng.choice(SIDE_PREPS[side])
        return [Node("PP", [*_words(prep), it.np(y)], "regions", [{"relation": _REGION[side], "child": y}])], \
            [_c("proximity", x, y), _c("side", x, y, side=side, frame=frame)]
    if len(others) < 2:
        raise _Skip("between needs two objects")
    y, z = rng.sample(others, 2)
    return [Node("PP", [w("between", "IN"), Node("NP", [it.np(y), w("and", "CC"), it.np(z)])])], \
        [_c("between", x, y, child2=z)]


def _above(world: WorldModel, a: str, x: str) -> bool:
    """Whether `a` rests (directly or through a stack) on x: x cannot be put on it or beside it."""
    cur = world.object(a).rests_on
    while cur is not None:
        if cur == x:
            return True
        cur = world.object(cur).rests_on
    return False


def _put_verb(rng: random.Random, kind: str) -> str:
    verbs = PUT_VERBS if kind == "on" else ("put", "place", "set", "stick", "pop")
    return rng.choice(verbs)


def family_pick(it: _Item) -> tuple[Node, list[list[Constraint]]]:
    x, _ = it.pick_two()
    return it.pick_vp(x), [[_c("holding", "gripper", x)]]


def family_take_off(it: _Item):
    xs = [x for x in it.graspable if it.world.object(x).rests_on is not None]
    if not xs:
        raise _Skip("nothing rests on a surface")
    x = it.rng.choice(xs)
    y = it.support_of(x)
    verb = it.rng.choice(("take", "lift", "grab", "pick up"))
    prep = it.rng.choice(("off", "off", "from"))
    vp = Node("VP", [*_words(verb), it.np(x), Node("PP", [*_words(prep), it.np(y)])], "constraints",
              _dicts([_c("holding", "gripper", x)]))
    return vp, [[_c("holding", "gripper", x)]]


def _put_family(it: _Item, kind: str):
    x, _ = it.pick_two()
    place_words, goal = _place_stage(it, x, kind)
    verb = _put_verb(it.rng, kind)
    x_np = it.np(x)
    vp = _vp([*_words(verb), x_np, *place_words], [goal])
    return vp, [[_c("holding", "gripper", x)], goal]


def family_put_on(it):
    return _put_family(it, "on")


def family_put_near(it):
    return _put_family(it, "near")


def family_put_side(it):
    return _put_family(it, "side")


def family_put_between(it):
    return _put_family(it, "between")


def family_put_down(it: _Item):
    x, support = it.pick_two()
    goal = [_c("on", x, support)]
    form = it.rng.choice(("put_x_down", "set_x_down", "pick_and_drop", "pick_and_put_down"))
    if form in ("put_x_down", "set_x_down"):
        vp = _vp([w(form.split("_")[0], "VB"), it.np(x), w("down", "RP")], [goal])
        return vp, [[_c("holding", "gripper", x)], goal]
    pick = it.pick_vp(x)
    second = ([w("drop", "VB"), it.it(x)] if form == "pick_and_drop"
              else [w("put", "VB"), it.it(x), w("down", "RP")])
    root = Node("VP", [pick, w("and", "CC"), _vp(second, [goal])])
    return root, [[_c("holding", "gripper", x)], goal]


def family_bring(it: _Item):
    x, _ = it.pick_two()
    others = [o.name for o in it.world.objects if o.name != x and not _above(it.world, o.name, x)
              and o.name != it.support_of(x)]
    if not others:
        raise _Skip("nowhere to bring it")
    y = it.rng.choice(others)
    goal = [_c("on", x, y)] if y in it.surfaces else [_c("proximity", x, y)]
    if it.world.object(y).is_surface and y not in it.surfaces:
        raise _Skip("a surface out of reach")
    verb = it.rng.choice(BRING_VERBS)
    to = it.rng.choice(("to", "to", "over to"))
    vp = _vp([w(verb, "VB"), it.np(x), Node("PP", [*_words(to), it.np(y)])], [goal])
    return vp, [[_c("holding", "gripper", x)], goal]


def family_pick_then_put(it: _Item):
    x, _ = it.pick_two()
    kind = it.rng.choice(("on", "on", "near", "side"))
    place_words, goal = _place_stage(it, x, kind)
    pick = it.pick_vp(x)
    verb = _put_verb(it.rng, kind)
    put = _vp([*_words("set" if verb == "set down" else verb), it.it(x), *_words("down" if verb == "set down" else ""),
               *place_words], [goal])  # "set it down on", not "set down it on"
    joint = it.rng.choice(("and", "and then", ", then", ". now", ". then"))
    root = Node("S", [pick, *_words(joint.replace(",", "").replace(".", "").strip()), put])
    root.joint = joint  # the written joint (punctuation is not a token)
    return root, [[_c("holding", "gripper", x)], goal]


def family_pick_then_go(it: _Item):
    x, _ = it.pick_two()
    others = [o.name for o in it.world.objects if o.name != x and not _above(it.world, o.name, x)]
    z = it.rng.choice(others)
    pick = it.pick_vp(x)
    go = Node("VP", [w(it.rng.choice(("go", "drive", "head")), "VB"), Node("PP", [w("to", "TO"), it.np(z)],
              "regions", [{"relation": "near", "child": z}])], "constraints",
              _dicts([_c("proximity", "base", z)]))
    root = Node("S", [pick, w("then", "RB"), go])
    root.joint = ", then"
    return root, [[_c("holding", "gripper", x)],
                  [_c("holding", "gripper", x, "path"), _c("proximity", "base", z)]]


def family_go_and_pick(it: _Item):
    xs = [x for x in it.graspable if it.world.object(x).rests_on is not None]
    if not xs:
        raise _Skip("nothing on a surface")
    x = it.rng.choice(xs)
    y = it.support_of(x)
    go = Node("VP", [w("go", "VB"), Node("PP", [w("to", "TO"), it.np(y)], "regions",
                                          [{"relation": "near", "child": y}])], "constraints",
              _dicts([_c("proximity", "base", y)]))
    verb = it.rng.choice(("grab", "pick up", "take", "get"))
    pick = Node("VP", [*_words(verb), it.np(x)], "constraints", _dicts([_c("holding", "gripper", x)]))
    root = Node("VP", [go, w("and", "CC"), pick])
    return root, [[_c("proximity", "base", y), _c("holding", "gripper", x)]]


def family_two_moves(it: _Item):
    if len(it.graspable) < 2:
        raise _Skip("two graspable things needed")
    x, v = it.rng.sample(it.graspable, 2)
    if _above(it.world, v, x) or _above(it.world, x, v):
        raise _Skip("a stack")
    place1, goal1 = _place_stage(it, x, "on")
    side = it.rng.choice(("near", "side"))
    prep = it.rng.choice(NEAR_PREPS) if side == "near" else it.rng.choice(("to the left of", "to the right of",
                                                                           "behind", "in front of"))
    which = {"to the left of": "left", "to the right of": "right", "behind": "back", "in front of": "front"}
    goal2 = [_c("proximity", v, x)]
    region = "near"
    if side == "side":
        region = which[prep]
        goal2.append(_c("side", v, x, side=region, frame="viewer"))
    first = _vp([w(_put_verb(it.rng, "on"), "VB"), it.np(x), *place1], [goal1])
    second = _vp([w(it.rng.choice(("put", "place")), "VB"), it.np(v),
                  Node("PP", [*_words(prep), it.it(x)])], [goal2])  # its NP is a pronoun: not annotated
    root = Node("S", [first, w("then", "RB"), second])
    root.joint = ", then"
    return root, [[_c("holding", "gripper", x)], goal1, [_c("holding", "gripper", v)], goal2]


FAMILIES: dict[str, Callable[[_Item], tuple[Node, list[list[Constraint]]]]] = {
    "pick": family_pick, "take_off": family_take_off, "put_on": family_put_on, "put_near": family_put_near,
    "put_side": family_put_side, "put_between": family_put_between, "put_down": family_put_down,
    "bring": family_bring, "pick_then_put": family_pick_then_put, "pick_then_go": family_pick_then_go,
    "go_and_pick": family_go_and_pick, "two_moves": family_two_moves,
}


# -- refusals ---------------------------------------------------------------------------------
def _refusal(it: _Item, kind: str) -> tuple[str, str, str]:
    """(instruction, SPEC 9.7 kind, a word the message must name) of one refusal."""
    rng, world = it.rng, it.world

    def text(node: Node) -> str:
        return " ".join(flatten(node)[0])

    caps = _caps(world)
    if kind == "not-graspable":
        xs = [o.name for o in world.objects if any(p.refusal == "not-graspable" for p in caps.grasp(world, o.name))
              and not any(p.refusal == "occupied" for p in caps.grasp(world, o.name))]
        if not xs:
            raise _Skip("everything graspable")
        x = rng.choice(xs)
        verb = rng.choice(("pick up", "grab", "lift"))
        return f"{verb} {text(it.np(x))}", "not-graspable", "gripper"
    if kind == "occupied":
        xs = [o.name for o in world.objects if any(p.refusal == "occupied" for p in caps.grasp(world, o.name))]
        if not xs:
            raise _Skip("nothing has something on it")
        x = rng.choice(xs)
        on_it = sorted(o.name for o in world.objects if o.rests_on == x)
        return f"{rng.choice(('pick up', 'grab'))} {text(it.np(x))}", "occupied", on_it[0]
    if kind == "not-a-surface":
        x, _ = it.pick_two()
        ys = [o.name for o in world.objects if o.type in NOT_SURFACES and o.name != x and not o.is_surface]
        if not ys:
            raise _Skip("no non-surface")
        y = rng.choice(ys)
        return f"put {text(it.np(x))} {rng.choice(ON_PREPS)} {text(it.np(y))}", "not-a-surface", y
    if kind == "container":
        x, _ = it.pick_two()
        y = rng.choice([o.name for o in world.objects if o.name != x])
        return f"{rng.choice(('put', 'place'))} {text(it.np(x))} {rng.choice(('in', 'into', 'inside'))} " \
               f"{text(it.np(y))}", "container", "container"
    if kind == "two-objects":
        if len(it.graspable) < 2:
            raise _Skip("two graspable things needed")
        x, v = rng.sample(it.graspable, 2)
        return f"{rng.choice(('pick up', 'grab'))} {text(it.np(x))} and {text(it.np(v))}", "two-objects", "one"
    if kind == "no-person":
        x, _ = it.pick_two()
        verb = rng.choice(("bring me", "hand me", "get me"))
        return f"{verb} {text(it.np(x))}", "no-person", "where"
    if kind == "cannot-do":
        verb = rng.choice(CANNOT_VERBS)
        x = rng.choice(list(world.names))
        return f"{verb} {text(it.np(x))}", "cannot-do", verb
    if kind == "gripper-alone":
        return rng.choice(("open your hand", "close your gripper", "open the gripper")), "cannot-do", "gripper"
    verb = rng.choice(NO_MEANING)
    return f"{verb} {text(it.np(rng.choice(list(world.names))))}" if verb == "swap" else "tidy up the room", \
        "cannot-do", verb.split()[0]


# -- courtesy and writing ---------------------------------------------------------------------
def _courtesy(rng: random.Random, tokens: list[str]) -> tuple[list[str], int]:
    """Courtesy around the instruction (SPEC 8.4 / 9.4: absorbed); returns the tokens and the offset
    the annotated spans move by."""
    form = rng.choice(("please", "could you", "can you", "please", "thanks", "for me"))
    if form in ("please", "could you", "can you"):
        head = form.split()
        return [*head, *tokens], len(head)
    return [*tokens, *form.split()], 0


def _instruction(root: Node, rng: random.Random, courtesy: bool) -> tuple[str, list[dict[str, Any]], str]:
    tokens, annotations, tree = flatten(root)
    joint = getattr(root, "joint", None)
    offset = 0
    if courtesy:
        before = len(tokens)
        tokens, offset = _courtesy(rng, tokens)
        for a in annotations:
            a["span"] = [a["span"][0] + offset, a["span"][1] + offset]
        extra = tokens[:offset] if offset else tokens[before:]
        leaves = " ".join(f"({_COURTESY_TAG.get(t, 'UH')} {t})" for t in extra)
        tree = f"(S {leaves} {tree})" if offset else f"(S {tree} {leaves})"
    text = " ".join(tokens)
    if joint in (", then", ". now", ". then"):  # punctuation the tokenizer drops
        marker = joint.split()[-1]
        text = text.replace(f" {marker} ", f"{joint[:1]} {marker} ", 1)
    return text, annotations, tree


def _full_set(stages: list[list[Constraint]], world: WorldModel) -> list[Constraint]:
    staged = len(stages) > 1
    explicit = [c.with_stage(k) if staged else c for k, cs in enumerate(stages, 1) for c in cs]
    return with_implicit_constraints(list(dict.fromkeys(explicit)), world.names)


def make_manipulation_item(world: WorldModel, words: Words, rng: random.Random, family: str,
                           courtesy: bool) -> dict[str, Any] | None:
    """One example of `family` (a FAMILIES key or a REFUSALS kind) in `world`, None when the scene
    cannot hold it."""
    it = _Item(world, words, rng)
    try:
        if family in REFUSALS:
            text, kind, mentions = _refusal(it, family)
            if courtesy:
                text = f"please {text}"
            return {"instruction": text, "exit": 2, "refuse": kind, "mentions": mentions}
        root, stages = FAMILIES[family](it)
    except _Skip:
        return None
    text, annotations, tree = _instruction(root, rng, courtesy)
    return {"instruction": text, "constraints": [c.to_dict() for c in _full_set(stages, world)],
            "phrases": annotations, "tree": tree}


def _scene(cfg: ManipulationConfig, unit_seed: int):
    from drake_dcg.corpus.generator import derive_seed
    from drake_dcg.scene.sampler import SamplerError, sample_manipulation_scene

    rng = random.Random(unit_seed)
    robot = "youbot" if rng.random() < cfg.youbot_fraction else "mobile_manipulator"
    for attempt in range(20):
        try:
            return robot, sample_manipulation_scene(
                derive_seed(unit_seed, "scene", attempt), robot=robot, n_surfaces=rng.randint(1, 3),
                n_items=rng.randint(2, 4), n_clutter=rng.randint(0, 2), n_obstacles=rng.randint(1, 2))
        except SamplerError:
            continue
    raise RuntimeError(f"corpus {cfg.name}: no scene fits after 20 draws (seed {unit_seed})")


def manipulation_unit(args) -> list[dict[str, Any]]:
    """The examples of one scene of corpus C (`args`: name, seed, index)."""
    from drake_dcg.corpus.generator import derive_seed
    from drake_dcg.lexicon import load_lexicon

    name, seed, index = args[:3]
    cfg = MANIPULATION_CORPORA[name]
    unit_seed = derive_seed("corpus", name, seed, "scene", index)
    robot, scene = _scene(cfg, unit_seed)
    world = WorldModel.from_scene(scene)
    words = Words.from_lexicon(load_lexicon())
    scene_dict = scene.to_dict()
    rng = random.Random(derive_seed(unit_seed, "items"))
    fams, weights = zip(*FAMILY_WEIGHTS.items())
    out, seen = [], set()
    for j in range(cfg.items_per_scene):
        item_seed = derive_seed(unit_seed, "item", j)
        irng = random.Random(item_seed)
        for attempt in range(6):
            family = (irng.choice(REFUSALS) if rng.random() < cfg.refusal_fraction
                      else irng.choices(fams, weights=weights, k=1)[0])
            ex = make_manipulation_item(world, words, irng, family, irng.random() < cfg.courtesy_prob)
            if ex is not None and ex["instruction"] not in seen:
                break
        else:
            continue
        seen.add(ex["instruction"])
        out.append({"id": f"{name}-{index:04d}-{j}", "scene": scene_dict, **ex, "template": family,
                    "meta": {"corpus": name, "corpus_seed": seed, "scene_index": index, "item": j,
                             "item_seed": item_seed, "robot": robot}})
    return out
