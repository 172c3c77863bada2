"""Constraint-set templates: what a generated instruction means, before words.

A template is a small semantic pattern (one or two verb-phrase goals, an
optional while/without modifier) with object slots. `goal_constraints` is
SPEC section 5's table written once: the generator annotates every verb
phrase with it, and tests compare it with the table row by row.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from drake_dcg.symbols import Constraint

# Goal kinds (one verb phrase each) and the SPEC section 5 row they realise.
GOAL_KINDS = {
    "go_near": "go/approach + to, toward(s), at, near, by, beside, next to, close to X",
    "go_side": "... to the left/right of, in front of, behind, to the front/back of X",
    "approach": "approach X (no preposition)",
    "approach_side": "approach the front / back / left / right of X",
    "go_away": "go, move, drive ... away from X or far from X",
    "leave": "leave X",
    "face": "face X, turn to X",
    "touch": "touch X",
    "gripper_near": "put your gripper near X, reach X with your hand, move your hand to X",
    "stay_away": "avoid X (keep/stay away from X)",
    # SPEC 5: a robot part named as the verb's object sets the parent.
    "gripper_away": "move your hand away from X (the gripper at least 1 m from X at the end)",
    "gripper_stay_away": "keep your gripper away from X (all along the path)",
}
MODIFIER_KINDS = {
    "while_away": "while staying away from X",
    "without_touching": "without touching X",
}
# ---- Round 2 (SPEC 8.1 distances, 8.4 wording; wording branch) ----
GOAL_KINDS.update({
    "dist_go": "go within / at least / about D of X (base, at the end)",
    "dist_gripper": "put your hand within D of X (gripper, at the end)",
    "dist_keep": "keep / stay D away from X (base, all along the path)",
    "touch_body": "touch X with your base / the robot / yourself (SPEC 8.4: contact(robot, X))",
    "face_away": "face away from X, turn away from X (orientation inverted)",
    "dont_near": "don't go near X, do not approach X (base away from X all along the path)",
    "reach_for": "reach for X (SPEC 8.4: proximity(gripper, X, terminal, active))",
    "approach_prep": "approach to / near / toward X (the base: only 'reach for' names the gripper)",
    "hand_on": "put your hand / gripper on X (SPEC 8.4: touch X)",
    "dont_touch": "don't touch X (nothing beyond the implicit contact(robot, X, path, inverted))",
    # families branch: a stated distance with a side (docs/semantics.md: the side's half-plane and
    # the 8.1 band of the qualifier)
    "dist_side": "go 1 m to the left of X, stop 2 m in front of X (base, at the end)",
    "keep_near": "keep / stay near X (SPEC 8.4 'keep near X while ...': base near X all along the path)",
})
MODIFIER_KINDS.update({
    "while_near": "while staying near / close to / next to X (base near X all along the path)",
    "while_dist": "while staying at least / within D of X (base, path)",
    "while_going": "while going to / heading to X (the goal in the clause: base near X at the end)",
    "while_side": "while staying to the left of X (SPEC 8.4: proximity and the half-plane, on the path)",
})
DISTANCE_KINDS = ("dist_go", "dist_gripper", "dist_keep", "while_dist", "dist_side")
QUALIFIERS = ("at_most", "at_least", "about")
ABOUT_M = 0.25
SIDES = ("left", "right", "front", "back")


class TemplateError(ValueError):
    """A goal or template that SPEC section 5 does not define."""


@dataclass(frozen=True)
class Goal:
    """One verb phrase's meaning: a kind, its object(s) and, for sides, which side."""

    kind: str
    targets: tuple[str, ...]
    side: str | None = None
    # SPEC 8.1 goals: the stated distance (number as written, unit word class, metres) and its qualifier
    distance: tuple[str, str, float] | None = None
    qualifier: str | None = None

    def __post_init__(self):
        if self.kind not in GOAL_KINDS and self.kind not in MODIFIER_KINDS:
            raise TemplateError(f"unknown goal kind '{self.kind}'")
        if self.kind in ("go_side", "approach_side", "dist_side") and self.side not in SIDES:
            raise TemplateError(f"goal '{self.kind}' needs a side in {SIDES}, got {self.side!r}")
        if not self.targets:
            raise TemplateError(f"goal '{self.kind}' needs at least one object")


def distance_constraints(parent: str, x: str, window: str, qualifier: str, d: float) -> list[Constraint]:
    """SPEC 8.1's table: within D -> active D; at least D -> inverted D; about D -> active
    D + 0.25 and, when D > 0.3, inverted D - 0.25."""
    if qualifier == "at_most":
        return [Constraint("proximity", parent, x, window, "active", d)]
    if qualifier == "at_least":
        return [Constraint("proximity", parent, x, window, "inverted", d)]
    out = [Constraint("proximity", parent, x, window, "active", round(d + ABOUT_M, 3))]
    if d > 0.3:
        out.append(Constraint("proximity", parent, x, window, "inverted", round(d - ABOUT_M, 3)))
    return out


# (unit class, spellings, metres per unit, numbers as written) the generator draws a distance from
_DISTANCE_UNITS = {
    "base": [("m", ("m", "m", "metres", "meters", "metre", "meter"), 1.0,
              ("1", "1.5", "2", "2.5", "3", "0.5", "1.2", "4", "0.75", "3.5", "5", "1.25", "2.2", "6")),
             ("cm", ("cm", "centimetres", "centimeters"), 0.01, ("50", "80", "60", "150", "120", "40")),
             ("ft", ("ft", "feet"), 0.3048, ("3", "5", "6", "10", "4"))],
    "gripper": [("cm", ("cm", "cm", "centimetres", "centimeters"), 0.01, ("5", "10", "15", "20", "30", "25", "8")),
                ("m", ("m", "metres", "meters"), 1.0, ("0.1", "0.2", "0.3", "0.5", "0.15"))],
}


def draw_distance(goal: Goal, rng) -> Goal:
    """A distance goal with its stated distance and qualifier drawn (others unchanged)."""
    if goal.kind not in DISTANCE_KINDS or goal.distance is not None:
        return goal
    unit, _, per, numbers = rng.choice(_DISTANCE_UNITS["gripper" if goal.kind == "dist_gripper" else "base"])
    number = rng.choice(numbers)
    metres = round(float(number) * per, 3)
    if goal.kind == "dist_keep":
        qualifier = "at_least"
    elif goal.kind == "while_dist":
        qualifier = rng.choice(("at_least", "at_least", "at_most"))
    elif goal.kind == "dist_gripper":
        qualifier = rng.choice(("at_most", "at_most", "about"))
    elif goal.kind == "dist_side":  # mostly bare: "1 m to the left of X"
        qualifier = rng.choice(("about", "about", "about", "at_most", "at_least"))
    else:
        qualifier = rng.choice(QUALIFIERS)
    return Goal(goal.kind, goal.targets, goal.side, (number, unit, metres), qualifier)


def half_plane(x: str, side: str, window: str = "terminal") -> Constraint:
    """SPEC section 5: the half-plane of a side of X (in X's own frame), at the end by default."""
    rel = "half_plane_y" if side in ("left", "right") else "half_plane_x"
    expr = "active" if side in ("left", "front") else "inverted"
    return Constraint(rel, "base", x, window, expr)


def goal_constraints(goal: Goal) -> list[Constraint]:
    """SPEC section 5: the explicit constraints of one goal (no implicit collisions)."""
    out: list[Constraint] = []
    for x in goal.targets:
        k = goal.kind
        if k in DISTANCE_KINDS:
            if goal.distance is None:  # not drawn yet: the plain relation stands in (feasibility only)
                out.append(Constraint("proximity", "gripper" if k == "dist_gripper" else "base", x,
                                      "terminal" if k in ("dist_go", "dist_gripper", "dist_side") else "path",
                                      "active"))
                if k == "dist_side":
                    out.append(half_plane(x, goal.side))
                continue
            parent = "gripper" if k == "dist_gripper" else "base"
            window = "terminal" if k in ("dist_go", "dist_gripper", "dist_side") else "path"
            out += distance_constraints(parent, x, window, goal.qualifier, goal.distance[2])
            if k == "dist_side":
                out.append(half_plane(x, goal.side))
        elif k == "touch_body":
            out.append(Constraint("contact", "robot", x, "terminal", "active"))
        elif k == "face_away":
            out.append(Constraint("orientation", "base", x, "terminal", "inverted"))
        elif k == "approach_prep":
            out.append(Constraint("proximity", "base", x, "terminal", "active"))
        elif k == "reach_for":
            out.append(Constraint("proximity", "gripper", x, "terminal", "active"))
        elif k == "hand_on":
            out.append(Constraint("contact", "gripper", x, "terminal", "active"))
        elif k == "dont_near":
            out.append(Constraint("proximity", "base", x, "path", "inverted"))
        elif k == "dont_touch":
            out.append(Constraint("contact", "robot", x, "path", "inverted"))
        elif k == "while_going":
            out.append(Constraint("proximity", "base", x, "terminal", "active"))
        elif k == "while_side":
            out.append(Constraint("proximity", "base", x, "path", "active"))
            out.append(half_plane(x, goal.side or "left", window="path"))
        elif k in ("while_near", "keep_near"):
            out.append(Constraint("proximity", "base", x, "path", "active"))
        elif k in ("go_near", "approach"):
            out.append(Constraint("proximity", "base", x, "terminal", "active"))
        elif k in ("go_side", "approach_side"):
            out.append(Constraint("proximity", "base", x, "terminal", "active"))
            out.append(half_plane(x, goal.side))
        elif k in ("go_away", "leave"):
            out.append(Constraint("proximity", "base", x, "terminal", "inverted"))
        elif k == "face":
            out.append(Constraint("orientation", "base", x, "terminal", "active"))
        elif k == "touch":
            out.append(Constraint("contact", "gripper", x, "terminal", "active"))
        elif k == "gripper_near":
            out.append(Constraint("proximity", "gripper", x, "terminal", "active"))
        elif k == "gripper_away":
            out.append(Constraint("proximity", "gripper", x, "terminal", "inverted"))
        elif k == "gripper_stay_away":
            out.append(Constraint("proximity", "gripper", x, "path", "inverted"))
        elif k in ("stay_away", "while_away"):
            out.append(Constraint("proximity", "base", x, "path", "inverted"))
        elif k == "without_touching":
            out.append(Constraint("contact", "robot", x, "path", "inverted"))
        else:  # pragma: no cover - guarded by Goal.__post_init__
            raise TemplateError(f"unknown goal kind '{k}'")
    return out


@dataclass(frozen=True)
class Template:
    """A constraint-set template: goal kinds with object slots.

    `goals` lists (kind, number of objects, side); `modifier` is an optional
    while/without clause on one object. Slots are filled with distinct objects.
    """

    name: str
    goals: tuple[tuple[str, int, str | None], ...]
    modifier: str | None = None
    tags: tuple[str, ...] = field(default=())
    modifier_n: int = 1  # objects of the while/without clause ("without touching the chair and the table")

    @property
    def n_objects(self) -> int:
        return sum(max(n, 0) for _, n, _ in self.goals) + (self.modifier_n if self.modifier else 0)

    @property
    def plural_slot(self) -> int | None:
        """Index of the goal whose objects are a whole type (n = -1), None if there is none."""
        return next((i for i, (_, n, _) in enumerate(self.goals) if n < 0), None)

    def instantiate(self, objects: list[str], plural: tuple[str, ...] = ()) -> tuple[list[Goal], Goal | None]:
        """Goals (and the modifier goal) with their slots filled in order; `plural` fills an n = -1 slot."""
        if len(objects) != self.n_objects:
            raise TemplateError(f"template '{self.name}' takes {self.n_objects} objects, got {len(objects)}")
        it = iter(objects)
        goals = []
        for kind, n, side in self.goals:  # n == 0: the previous goal's objects again (a pronoun, SPEC 8.4)
            targets = goals[-1].targets if n == 0 and goals else tuple(plural) if n < 0 else \
                tuple(next(it) for _ in range(n))
            goals.append(Goal(kind, targets, side))
        mod = Goal(self.modifier, tuple(next(it) for _ in range(self.modifier_n))) if self.modifier else None
        return goals, mod


def _t(name, *goals, modifier=None, tags=(), modifier_n=1):
    return Template(name, tuple(goals), modifier, tags, modifier_n)


# Every row of SPEC section 5, plus conjunctions and path windows.
TEMPLATES: dict[str, Template] = {t.name: t for t in [
    _t("near", ("go_near", 1, None)),
    _t("left", ("go_side", 1, "left")),
    _t("right", ("go_side", 1, "right")),
    _t("front", ("go_side", 1, "front")),
    _t("back", ("go_side", 1, "back")),
    _t("approach", ("approach", 1, None)),
    _t("approach_side", ("approach_side", 1, "front")),  # side re-drawn by the generator
    _t("away", ("go_away", 1, None)),
    _t("leave", ("leave", 1, None)),
    _t("face", ("face", 1, None)),
    _t("touch", ("touch", 1, None)),
    _t("gripper_near", ("gripper_near", 1, None)),
    _t("avoid", ("stay_away", 1, None)),
    _t("gripper_away", ("gripper_away", 1, None)),
    _t("gripper_stay_away", ("gripper_stay_away", 1, None)),
    _t("near_two", ("go_near", 2, None), tags=("np_conjunction",)),
    _t("near_while_away", ("go_near", 1, None), modifier="while_away", tags=("path",)),
    _t("side_while_away", ("go_side", 1, "left"), modifier="while_away", tags=("path",)),
    _t("near_without_touching", ("go_near", 1, None), modifier="without_touching"),
    _t("near_and_face", ("go_near", 1, None), ("face", 1, None), tags=("vp_conjunction",)),
    _t("side_and_face", ("go_side", 1, "front"), ("face", 1, None), tags=("vp_conjunction",)),
    _t("gripper_and_face", ("gripper_near", 1, None), ("face", 1, None), tags=("vp_conjunction",)),
    _t("touch_while_away", ("touch", 1, None), modifier="while_away", tags=("path",)),
    _t("away_and_face", ("go_away", 1, None), ("face", 1, None), tags=("vp_conjunction",)),
    _t("near_and_avoid", ("go_near", 1, None), ("stay_away", 1, None), tags=("vp_conjunction", "path")),
    _t("touch_and_face", ("touch", 1, None), ("face", 1, None), tags=("vp_conjunction",)),
    _t("near_without_touching_two", ("go_near", 1, None), modifier="without_touching", modifier_n=2,
       tags=("np_conjunction",)),
    _t("near_while_away_two", ("go_near", 1, None), modifier="while_away", modifier_n=2,
       tags=("np_conjunction", "path")),
]}

# Round 1's templates (SPEC sections 3-5 only): what sets-alone training learns today.
ROUND1_TEMPLATES = frozenset(TEMPLATES)

# ---- Round 2 templates (SPEC 8.1, 8.4; wording branch) ----
TEMPLATES.update({t.name: t for t in [
    _t("dist_go", ("dist_go", 1, None), tags=("distance",)),
    _t("dist_gripper", ("dist_gripper", 1, None), tags=("distance",)),
    _t("dist_keep", ("dist_keep", 1, None), tags=("distance", "path")),
    _t("near_while_dist", ("go_near", 1, None), modifier="while_dist", tags=("distance", "path")),
    _t("touch_body", ("touch_body", 1, None)),
    _t("face_away", ("face_away", 1, None)),
    _t("near_while_near", ("go_near", 1, None), modifier="while_near", tags=("path",)),
    _t("face_while_near", ("face", 1, None), modifier="while_near", tags=("path",)),
    _t("near_and_dist_keep", ("go_near", 1, None), ("dist_keep", 1, None), tags=("distance", "vp_conjunction")),
    _t("dont_near", ("dont_near", 1, None), tags=("path", "negation")),
    _t("reach_for", ("reach_for", 1, None)),
    _t("approach_prep", ("approach_prep", 1, None)),
    _t("hand_on", ("hand_on", 1, None)),
    _t("near_but_dont_near", ("go_near", 1, None), ("dont_near", 1, None), tags=("path", "negation")),
    _t("face_and_dont_near", ("face", 1, None), ("dont_near", 1, None), tags=("path", "negation")),
    _t("near_and_dont_touch", ("go_near", 1, None), ("dont_touch", 1, None), tags=("negation",)),
    # plurals: n = -1 is every object of one type that has two or more (SPEC 8.4 "avoid the cones")
    _t("avoid_plural", ("stay_away", -1, None), tags=("path", "plural")),
    _t("near_and_avoid_plural", ("go_near", 1, None), ("stay_away", -1, None), tags=("path", "plural")),
    _t("near_plural", ("go_near", -1, None), tags=("plural",)),
    _t("face_and_avoid_plural", ("face", 1, None), ("stay_away", -1, None), tags=("path", "plural")),
    # pronouns: the second goal is about the first one's object ("go to the red box and touch it")
    _t("near_and_touch_it", ("go_near", 1, None), ("touch", 0, None), tags=("vp_conjunction", "pronoun")),
    _t("near_and_face_it", ("go_near", 1, None), ("face", 0, None), tags=("vp_conjunction", "pronoun")),
    _t("face_and_approach_it", ("face", 1, None), ("approach", 0, None), tags=("vp_conjunction", "pronoun")),
    _t("near_two_and_face_them", ("go_near", 2, None), ("face", 0, None), tags=("vp_conjunction", "pronoun")),
    # families branch: a distance with a side ("go 1 m to the left of X"; side re-drawn by the generator)
    _t("dist_side", ("dist_side", 1, "left"), tags=("distance",)),
    # "keep near X while going to Y": the goal is in the while-clause (SPEC 8.4)
    _t("keep_near_while_going", ("keep_near", 1, None), modifier="while_going", tags=("path",)),
    # "go to X while staying to the left of Y" (SPEC 8.4; the side is drawn by the generator)
    _t("near_while_side", ("go_near", 1, None), modifier="while_side", tags=("path",)),
]})

# The paper's first corpus: eight constraint-set templates.
CORPUS_A_TEMPLATES = ("near", "left", "right", "front", "back", "away", "face", "gripper_near")

# Corpus B draws templates with these weights (single goals dominate, as in
# people's instructions; every template appears).
CORPUS_B_WEIGHTS: dict[str, float] = {
    "near": 4.0, "left": 1.5, "right": 1.5, "front": 1.5, "back": 1.5, "approach": 2.0,
    "approach_side": 1.0, "away": 1.5, "leave": 1.0, "face": 2.0, "touch": 2.0,
    "gripper_near": 2.0, "avoid": 0.7, "near_two": 1.5, "near_while_away": 1.5,
    "side_while_away": 0.5, "near_without_touching": 0.8, "near_and_face": 1.5,
    "side_and_face": 0.6, "gripper_and_face": 0.5, "touch_while_away": 0.4, "away_and_face": 0.5,
    "near_and_avoid": 0.6, "touch_and_face": 0.5, "near_without_touching_two": 0.3, "near_while_away_two": 0.3,
    "gripper_away": 0.5, "gripper_stay_away": 0.4,
    # round 2 (SPEC 8.1, 8.4)
    "dist_go": 2.0, "dist_gripper": 0.8, "dist_keep": 0.6, "near_while_dist": 0.8, "touch_body": 0.6,
    "face_away": 0.8, "near_while_near": 0.7, "face_while_near": 0.3, "near_and_dist_keep": 0.3,
    "avoid_plural": 0.4, "near_and_avoid_plural": 0.6, "near_plural": 0.3, "face_and_avoid_plural": 0.2,
    "reach_for": 0.6, "approach_prep": 0.5, "hand_on": 0.6, "dont_near": 0.5, "near_but_dont_near": 0.8, "face_and_dont_near": 0.3, "near_and_dont_touch": 0.4,
    "dist_side": 1.5, "keep_near_while_going": 0.4, "near_while_side": 0.5,
    "near_and_touch_it": 0.8, "near_and_face_it": 0.5, "face_and_approach_it": 0.3, "near_two_and_face_them": 0.2,
}
