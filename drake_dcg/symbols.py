"""Symbols the grounding model infers and the planner consumes (SPEC section 4).

Value types: frozen, hashable, JSON-serialisable. `Object` is a scene object or
a robot part; `Region` a spatial relation applied to an object; `Constraint`
the SPEC tuple (relation, parent, child, window, expression).
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass, replace
from typing import Any, Iterable, Mapping

RELATIONS = ("proximity", "half_plane_x", "half_plane_y", "orientation", "contact", "side", "between")
PARENTS = ("base", "gripper", "robot")
WINDOWS = ("terminal", "path")
EXPRESSIONS = ("active", "inverted")
# Which parents each relation takes (SPEC section 4's table).
RELATION_PARENTS: dict[str, tuple[str, ...]] = {
    "proximity": ("base", "gripper"),
    "half_plane_x": ("base",),
    "half_plane_y": ("base",),
    "orientation": ("base",),
    "contact": ("gripper", "robot"),
}

# -- SPEC 9.1-9.3 (schema 3): side, between, the once window, the start landmark ------------
# side(base, X, side, frame): the wedge beyond one face of X (9.1); between(base, X, Y): the band
# between two centres (9.3); window once: at some time of the stage's motion (9.3), active only.
RELATION_PARENTS["side"] = ("base",)
RELATION_PARENTS["between"] = ("base",)
WINDOWS = WINDOWS + ("once",)
SIDES = ("front", "back", "left", "right")
FRAMES = ("object", "viewer")
# The robot's base position at the start of the instruction (9.2), a landmark like an object.
START = "start"
START_RELATIONS = ("proximity", "orientation")
# The DCG's own symbol space stays section 4's: inference.places reads 9.1-9.3 around it.
PLACE_RELATIONS = ("side", "between")
_NATIVE = tuple(RELATION_PARENTS)  # the relations of this module (drake_dcg.relations registers others)
PLACE_WINDOWS = ("once",)
# between (9.3): the band's half-width around the line of centres.
BETWEEN_HALF_WIDTH_M = 0.5
# -- end of SPEC 9.1-9.3 ------------------------------------------------------------------------


def register_relation(name: str, parents: tuple[str, ...]) -> None:
    """Let constraints use a relation beyond SPEC section 4's (a user extension).

    The grounding space (`inference.space.SpaceConfig`) must list it too, and a
    planner must know how to encode it before such a set can be executed.
    """
    unknown = [p for p in parents if p not in PARENTS]
    if not name or unknown:
        raise ConstraintFormatError(f"register_relation: bad relation '{name}' or parents {unknown}")
    RELATION_PARENTS[name] = tuple(parents)


# Thresholds of SPEC section 4 (metres, degrees).
PROXIMITY_BASE_ACTIVE_M = 0.8
PROXIMITY_BASE_INVERTED_M = 2.0
# Schema 2 (SPEC 8.1): staying away along the path keeps 1.0 m; "leave X" at the end keeps 2.0 m.
PROXIMITY_BASE_PATH_INVERTED_M = 1.0
PROXIMITY_GRIPPER_ACTIVE_M = 0.10
PROXIMITY_GRIPPER_INVERTED_M = 1.0
ORIENTATION_ACTIVE_DEG = 15.0
ORIENTATION_INVERTED_DEG = 165.0
CONTACT_M = 0.02
# SPEC 8.1: a stated distance, in metres, rounded to the millimetre.
DISTANCE_MIN_M = 0.05
DISTANCE_MAX_M = 20.0
# SPEC 8.2: at most this many stages in one instruction.
MAX_STAGES = 6
# Region relations of prepositional phrases (SPEC section 5).
REGION_RELATIONS = ("near", "far", "front", "back", "left", "right")
ROBOT_PARTS = ("base", "gripper")


class ConstraintFormatError(ValueError):
    """A constraint given as data (JSON) that is not a SPEC section 4 tuple."""


@dataclass(frozen=True, order=True)
class Object:
    """A grounding of a noun phrase: a scene object, or the robot's base or gripper."""

    name: str
    kind: str = "object"  # "object" | "robot_part"

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "kind": self.kind}


@dataclass(frozen=True, order=True)
class Region:
    """A grounding of a prepositional phrase: a SPEC region of an object."""

    relation: str  # one of REGION_RELATIONS
    child: str

    def to_dict(self) -> dict[str, Any]:
        return {"relation": self.relation, "child": self.child}


@dataclass(frozen=True)
class Constraint:
    """SPEC section 4's tuple, with schema 2's optional `distance` (8.1) and `stage` (8.2).

    `distance` (metres) replaces section 4's thresholds of a proximity
    constraint; `stage` (1..6) says which goal of a staged instruction the
    constraint belongs to. Both are None in a round-1 set, which is then
    written exactly as in schema 1.
    """

    relation: str
    parent: str
    child: str
    window: str = "terminal"
    expression: str = "active"
    distance: float | None = None
    stage: int | None = None
    # SPEC 9.1 / 9.3: side's face and frame; between's second object (either order: stored sorted).
    side: str | None = None
    frame: str | None = None
    child2: str | None = None

    def __post_init__(self):
        spec = _registered(self.relation)  # drake_dcg.relations: a relation of its own module
        if spec is None and self.relation not in RELATION_PARENTS and self.relation not in MANIPULATION_RELATIONS:
            raise ConstraintFormatError(
                f"unknown relation '{self.relation}' (known: {', '.join([*RELATION_PARENTS, *MANIPULATION_RELATIONS])}"
                f"; a relation of its own module is loaded from DRAKE_DCG_RELATIONS, docs/extending.md)")
        if self.relation not in RELATION_PARENTS and self.relation not in MANIPULATION_RELATIONS:
            raise ConstraintFormatError(
                f"unknown relation '{self.relation}' (known: {', '.join([*RELATION_PARENTS, *MANIPULATION_RELATIONS])})")
        takes_object = self.relation in OBJECT_PARENT_RELATIONS  # SPEC 9.8: the object being placed
        if self.parent not in parents_of(self.relation) and not (takes_object and is_object_parent(self.parent)):
            allowed = [*parents_of(self.relation), *(["an object's name"] if takes_object else [])]
            raise ConstraintFormatError(
                f"relation '{self.relation}' takes parent {' or '.join(allowed)}, not '{self.parent}'")
        _check_manipulation(self)
        if self.window not in WINDOWS:
            raise ConstraintFormatError(f"unknown window '{self.window}' (known: {', '.join(WINDOWS)})")
        if self.expression not in EXPRESSIONS:
            raise ConstraintFormatError(f"unknown expression '{self.expression}' (known: active, inverted)")
        if self.distance is not None:
            if self.relation != "proximity":
                raise ConstraintFormatError(f"only proximity takes a distance, not '{self.relation}'")
            d = check_distance(self.distance)
            object.__setattr__(self, "distance", d)
        if self.stage is not None:
            if isinstance(self.stage, bool) or not isinstance(self.stage, int) or not 1 <= self.stage <= MAX_STAGES:
                raise ConstraintFormatError(f"stage must be a whole number from 1 to {MAX_STAGES}, got "
                                            f"{'a larger one' if isinstance(self.stage, int) and abs(self.stage) > 10 ** 9 else repr(self.stage)}")
        _check_schema3(self)
        if spec is not None:
            spec.check(self)

    def _order(self) -> tuple:
        return (self.relation, self.parent, self.child, self.window, self.expression,
                -1.0 if self.distance is None else self.distance, 0 if self.stage is None else self.stage,
                self.side or "", self.frame or "", self.child2 or "")

    def __lt__(self, other: "Constraint") -> bool:
        return self._order() < other._order()

    @property
    def key(self) -> tuple[str, str, str, str]:
        """The DCG variable this constraint is a value of: relation, parent, child, window.

        Distance and stage are not part of it: a stated distance is carried by
        the candidate (schema 2), a stage by the phrase the constraint grounds.
        """
        return (self.relation, self.parent, self.child, self.window)

    @property
    def bound(self) -> float | None:
        """The threshold the relation is judged against (metres or degrees); None for half-planes."""
        return relation_bound(self.relation, self.parent, self.window, self.expression, self.distance)

    @property
    def is_implicit_collision(self) -> bool:
        return (self.relation, self.parent, self.window, self.expression) == ("contact", "robot", "path", "inverted")

    def inverted(self) -> "Constraint":
        return replace(self, expression="inverted" if self.expression == "active" else "active")

    def with_stage(self, stage: int | None) -> "Constraint":
        return replace(self, stage=stage)

    def to_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {"relation": self.relation, "parent": self.parent, "child": self.child,
                             "window": self.window, "expression": self.expression}
        if self.distance is not None:
            d["distance"] = self.distance
        if self.stage is not None:
            d["stage"] = self.stage
        for k in ("side", "frame", "child2"):
            if getattr(self, k) is not None:
                d[k] = getattr(self, k)
        return d

    @staticmethod
    def from_dict(d: Mapping[str, Any], where: str = "constraint") -> "Constraint":
        if not isinstance(d, Mapping):
            raise ConstraintFormatError(f"{where}: a constraint must be an object with relation, parent, "
                                        f"child, window, expression")
        missing = [k for k in ("relation", "parent", "child") if k not in d]
        if missing:
            raise ConstraintFormatError(f"{where}: field '{missing[0]}' is missing")
        distance, stage = d.get("distance"), d.get("stage")
        if distance is not None and (isinstance(distance, bool) or not isinstance(distance, (int, float))):
            raise ConstraintFormatError(f"{where}: field 'distance' must be a number of metres, got {distance!r}")
        if isinstance(distance, int) and abs(distance) > 10 ** 6:  # float() of 400 digits overflows
            raise ConstraintFormatError(f"{where}: field 'distance' is a whole number of {len(str(abs(distance)))} "
                                        f"digits, outside [{DISTANCE_MIN_M:g}, {DISTANCE_MAX_M:g}] m")
        if stage is not None and (isinstance(stage, bool) or not isinstance(stage, int)):
            raise ConstraintFormatError(f"{where}: field 'stage' must be a whole number, got {stage!r}")
        extra = {}
        for k in ("side", "frame", "child2"):
            if d.get(k) is not None:
                if not isinstance(d[k], str):
                    raise ConstraintFormatError(f"{where}: field '{k}' must be a string, got {d[k]!r}")
                extra[k] = d[k]
        try:
            return Constraint(str(d["relation"]), str(d["parent"]), str(d["child"]),
                              str(d.get("window", "terminal")), str(d.get("expression", "active")),
                              None if distance is None else float(distance), stage, **extra)
        except ConstraintFormatError as e:
            raise ConstraintFormatError(f"{where}: {e}") from None

    def describe(self) -> str:
        """The constraint in words, e.g. 'base within 0.8 m of red_box at the end'."""
        when = {"terminal": "at the end", "path": "all along the path", "once": "at some point on the way"}[self.window]
        if self.stage is not None:
            when = f"{when} of stage {self.stage}"
        if self.relation in MANIPULATION_RELATIONS or is_object_parent(self.parent):  # SPEC 9.8
            return f"{describe_manipulation(self)} {when}"
        c, a = self.child, self.expression == "active"
        if c == START:
            c = "where the robot started"
        if self.relation == "proximity":
            who = "base" if self.parent == "base" else "gripper"
            text = f"{who} within {metres(self.bound)} m of {c}" if a else f"{who} at least {metres(self.bound)} m from {c}"
        elif self.relation == "half_plane_x":
            text = f"base on {c}'s own front side" if a else f"base on {c}'s own back side"
        elif self.relation == "half_plane_y":
            text = f"base on {c}'s own left side" if a else f"base on {c}'s own right side"
        elif self.relation in ("side", "between"):
            text = describe_schema3(self)
        elif _registered(self.relation) is not None:  # drake_dcg.relations
            text = _registered(self.relation).describe(self)
        elif self.relation == "orientation":
            text = (f"base facing {c} (within {ORIENTATION_ACTIVE_DEG:g} deg)" if a
                    else f"base facing away from {c}")
        else:
            who = "gripper" if self.parent == "gripper" else "robot"
            text = (f"{who} touching {c} (within {CONTACT_M} m)" if a
                    else f"{who} never touching {c}" if self.parent == "robot" else f"{who} not touching {c}")
        return f"{text} {when}"


def _registered(relation: str):
    """The RelationSpec of a relation registered in drake_dcg.relations (None for built-in ones)."""
    if relation in _NATIVE or relation in MANIPULATION_RELATIONS:
        return None
    from drake_dcg.relations.registry import get

    return get(relation)


# -- SPEC 9.1-9.3 checks and words ------------------------------------------------------------
def _check_schema3(c: "Constraint") -> None:
    """The schema-3 fields: side/frame only on side, child2 only on between, once only active,
    an inverted side or between only terminal, start only as a proximity or facing landmark."""
    if c.relation == "side":
        if c.side not in SIDES:
            raise ConstraintFormatError(f"side needs field 'side' one of {', '.join(SIDES)}, got {c.side!r}")
        if c.frame not in FRAMES:
            raise ConstraintFormatError(f"side needs field 'frame' one of {', '.join(FRAMES)}, got {c.frame!r}")
    elif c.side is not None or c.frame is not None:
        raise ConstraintFormatError(f"only relation 'side' takes fields 'side' and 'frame', not '{c.relation}'")
    if c.relation == "between":
        if not c.child2:
            raise ConstraintFormatError("between needs field 'child2' (the second object)")
        if c.child2 == c.child:
            raise ConstraintFormatError(f"between needs two different objects, got '{c.child}' twice")
        if c.child2 < c.child:  # the two orders are the same constraint (SPEC 9.3)
            a, b = c.child2, c.child
            object.__setattr__(c, "child", a)
            object.__setattr__(c, "child2", b)
    elif c.child2 is not None:
        raise ConstraintFormatError(f"only relation 'between' takes field 'child2', not '{c.relation}'")
    if c.window == "once" and c.expression != "active":
        raise ConstraintFormatError("window 'once' holds only with expression 'active' (SPEC 9.3)")
    if c.relation in ("side", "between") and c.expression == "inverted" and c.window != "terminal":
        raise ConstraintFormatError(f"an inverted {c.relation} is supported only with window 'terminal', "
                                    f"not '{c.window}' (SPEC 9.1)")
    if START in (c.child, c.child2) and c.relation not in START_RELATIONS:
        raise ConstraintFormatError(f"'{START}' (where the robot started) is a landmark of "
                                    f"{' or '.join(START_RELATIONS)} only, not of '{c.relation}'")


def describe_schema3(c: "Constraint") -> str:
    """side / between in words, without the window."""
    if c.relation == "between":
        inside = "between" if c.expression == "active" else "not between"
        return f"base {inside} {c.child} and {c.child2}"
    whose = f"{c.child}'s own {c.side} side" if c.frame == "object" else f"the {c.side} side of {c.child} as seen from the start"
    return f"base on {whose}" if c.expression == "active" else f"base not on {whose}"


def metres(x: float) -> str:
    """A distance as people write it: 2.0, 0.8, 1.25 (millimetres at most)."""
    text = f"{x:.3f}".rstrip("0")
    return text + "0" if text.endswith(".") else text


def check_distance(value: Any, what: str = "distance") -> float:
    """A stated distance in metres, rounded to the millimetre, inside SPEC 8.1's range."""
    try:
        d = float(value)
    except OverflowError:  # a whole number too large for a float (400 digits)
        raise ConstraintFormatError(f"{what} of {len(str(value))} digits is outside "
                                    f"[{DISTANCE_MIN_M:g}, {DISTANCE_MAX_M:g}] m") from None
    except (TypeError, ValueError):
        raise ConstraintFormatError(f"{what} must be a number of metres, got {value!r}") from None
    if not math.isfinite(d) or not DISTANCE_MIN_M <= round(d, 3) <= DISTANCE_MAX_M:
        raise ConstraintFormatError(
            f"{what} {value!r} m is outside [{DISTANCE_MIN_M:g}, {DISTANCE_MAX_M:g}] m")
    return round(d, 3)


def relation_bound(relation: str, parent: str, window: str, expression: str,
                   distance: float | None = None) -> float | None:
    """SPEC 4 / 8.1's threshold of a relation: metres for proximity and contact, degrees
    for orientation, None for half-planes (their bound is the landmark's axis)."""
    active = expression == "active"
    if relation == "proximity":
        if distance is not None:
            return distance
        if is_object_parent(parent):  # SPEC 9.8: an object placed near another
            return PROXIMITY_OBJECT_M
        if parent == "base":
            if active:
                return PROXIMITY_BASE_ACTIVE_M
            return PROXIMITY_BASE_PATH_INVERTED_M if window == "path" else PROXIMITY_BASE_INVERTED_M
        return PROXIMITY_GRIPPER_ACTIVE_M if active else PROXIMITY_GRIPPER_INVERTED_M
    if relation == "orientation":
        return ORIENTATION_ACTIVE_DEG if active else ORIENTATION_INVERTED_DEG
    if relation == "contact":
        return CONTACT_M
    if relation == "holding":  # SPEC 9.8
        return HOLDING_GRIPPER_M
    if relation == "on":
        return ON_HEIGHT_M
    return None


def stages_of(constraints: Iterable[Constraint]) -> int:
    """How many stages a set has (1 when none is staged)."""
    return max((c.stage for c in constraints if c.stage is not None), default=1)


def stage_constraints(constraints: Iterable[Constraint], stage: int) -> list[Constraint]:
    """The constraints that hold during stage `stage`: its own and the stage-less ones
    (implicit collision constraints, or every constraint of a single-stage set)."""
    return [c for c in constraints if c.stage is None or c.stage == stage]


def constraints_from_json(data: Any, where: str = "constraints") -> list[Constraint]:
    """A JSON list of constraint objects (SPEC section 6)."""
    if not isinstance(data, list):
        raise ConstraintFormatError(f"{where}: expected a JSON list of constraint objects")
    return [Constraint.from_dict(d, f"{where}[{i}]") for i, d in enumerate(data)]


def implicit_collision_constraints(object_names: Iterable[str], touched: Iterable[str] = ()) -> list[Constraint]:
    """SPEC section 5: contact(robot, Y, path, inverted) for every Y not asked to be touched."""
    touched = set(touched)
    return [Constraint("contact", "robot", n, "path", "inverted") for n in object_names if n not in touched]


def with_implicit_constraints(constraints: Iterable[Constraint], object_names: Iterable[str]) -> list[Constraint]:
    """Add the implicit collision constraints that are missing; keep order, drop duplicates.

    An object touched by an active contact constraint is exempt; a user-given
    contact(robot, X, path, ...) already in the set stays as given.
    """
    out = list(dict.fromkeys(constraints))
    touched = {c.child for c in out if c.relation == "contact" and c.expression == "active"}
    touched |= moved_objects(out)  # SPEC 9.8: an object held, placed or put beside another is exempt
    present = {c.key for c in out}
    for c in implicit_collision_constraints(object_names, touched):
        if c.key not in present:
            out.append(c)
    return out


def _opposites_conflict(active: Constraint, inverted: Constraint) -> bool:
    """An active and an inverted constraint on the same relation, parent and child that
    must hold at a common time: proximity only conflicts when the inverted bound lies
    beyond the active one ("about 1.5 m from X" is a ring, not a conflict)."""
    if active.relation == "proximity":
        return inverted.bound > active.bound
    return True


def _same_variable(a: Constraint, b: Constraint) -> bool:
    return ((a.relation, a.parent, a.child, a.child2, a.side, a.frame)
            == (b.relation, b.parent, b.child, b.child2, b.side, b.frame))


def _at_common_time(a: Constraint, b: Constraint) -> bool:
    """Whether two constraints of one stage must hold at a common time: a `once` constraint
    shares a time with a path one only (SPEC 9.3: at some time of the stage)."""
    if "once" not in (a.window, b.window):
        return True
    return "path" in (a.window, b.window)


def find_conflicts(constraints: Iterable[Constraint]) -> list[list[Constraint]]:
    """Groups of constraints that cannot hold together, by logic alone (no geometry).

    Stage by stage (SPEC 8.2; the stage-less implicit constraints hold in every
    stage), two constraints on the same relation, parent and child with opposite
    expressions conflict when they must hold at a common time: both terminal,
    both on the path, or one terminal and one on the path (the end of a stage is
    on its path). Proximity pairs conflict only when their bounds leave no room.
    A contact required at the end conflicts with contact(robot, X, path, inverted).
    """
    cs = list(dict.fromkeys(constraints))
    conflicts: list[list[Constraint]] = []
    seen: set[frozenset] = set()

    def add(group: list[Constraint]) -> None:
        k = frozenset(group)
        if k not in seen:
            seen.add(k)
            conflicts.append(group)

    for stage in range(1, stages_of(cs) + 1):
        here = stage_constraints(cs, stage)
        for a in here:
            if a.expression != "active":
                continue
            for b in here:
                if (b.expression == "inverted" and _same_variable(a, b) and _at_common_time(a, b)
                        and _opposites_conflict(a, b)):
                    add([a, b])
                if (a.relation == b.relation == "side" and b.expression == "active" and a < b
                        and (a.child, a.frame) == (b.child, b.frame) and a.side != b.side and _at_common_time(a, b)):
                    add([a, b])  # two faces' wedges of one frame are disjoint (SPEC 9.1)
            if a.relation == "contact" and a.window == "terminal":
                for b in here:
                    if b.is_implicit_collision and b.child == a.child:
                        add([a, b])
    return conflicts


def canonical(constraints: Iterable[Constraint]) -> frozenset[Constraint]:
    """Sets are unordered (SPEC section 6): compare them as frozensets."""
    return frozenset(constraints)


def sets_of(constraints: Iterable[Constraint], alternatives: Iterable[Iterable[Constraint]] = ()
            ) -> frozenset[frozenset[Constraint]]:
    """SPEC 8.3: the sets an answer holds, as a set of sets: its alternatives, or its one set."""
    alts = frozenset(frozenset(a) for a in alternatives)
    return alts or frozenset([frozenset(constraints)])


# -- SPEC 9.8 (schema 3): manipulation relations and an object as a parent ---------------------
# holding(gripper, X): X between the fingers and lifted; on(X, Y): X resting on surface Y's top
# (Y an object or FLOOR). proximity / side / between may take as parent the object being placed
# (its centre is the point, SPEC 9.8). These are not in RELATION_PARENTS: that table is the
# grounding space of the language model (inference.space), which does not ground them yet.
MANIPULATION_RELATIONS = ("holding", "on")
MANIPULATION_PARENTS: dict[str, tuple[str, ...]] = {"holding": ("gripper",)}  # on: an object
OBJECT_PARENT_RELATIONS = ("on", "proximity", "side", "between")
RELATIONS = RELATIONS + MANIPULATION_RELATIONS
FLOOR = "floor"  # the ground as a surface (scene.schema.FLOOR; scenes may not name an object so)
_RESERVED_LANDMARKS = (FLOOR, "start")
_OBJECT_NAME = re.compile(r"^[a-z][a-z0-9_]*$")
# Windows and expressions each schema-3 relation takes (the judge knows only these).
MANIPULATION_WINDOWS = {"holding": ("terminal", "path"), "on": ("terminal",)}
# Thresholds of SPEC 9.8 (metres, degrees, m/s) for the planner and the judge.
HOLDING_GRIPPER_M = 0.02  # the gripper origin within this of X's box
HOLDING_LIFT_M = 0.03  # X's bottom at least this above where it rested
ON_HEIGHT_M = 0.01  # X's bottom within this of Y's top
ON_INSET_M = 0.02  # X's centre inside Y's top inset by this (or a quarter of Y's smaller extent)
ON_TILT_DEG = 10.0
RELEASED_M = 0.05  # the gripper origin at least this from X's box
AT_REST_MPS = 0.01
PROXIMITY_OBJECT_M = 0.15  # proximity(X, Y) with X an object: footprints this close
UNMOVED_SHIFT_M = 0.02  # an object the set does not move shifts at most this


def is_object_parent(parent: str) -> bool:
    """Whether a constraint's parent names a scene object (not a robot part or a landmark)."""
    return parent not in PARENTS and parent not in _RESERVED_LANDMARKS and bool(_OBJECT_NAME.match(parent))


def _check_manipulation(c: "Constraint") -> None:
    """SPEC 9.8's rules for holding, on and object parents (after the relation is known)."""
    if c.relation in MANIPULATION_WINDOWS:
        if c.window not in MANIPULATION_WINDOWS[c.relation]:
            raise ConstraintFormatError(f"relation '{c.relation}' holds with window "
                                        f"{' or '.join(MANIPULATION_WINDOWS[c.relation])}, not '{c.window}'")
        if c.expression != "active":
            raise ConstraintFormatError(f"relation '{c.relation}' is supported only with expression 'active'")
    if is_object_parent(c.parent):
        if c.window != "terminal":
            raise ConstraintFormatError(f"an object's {c.relation} ('{c.parent}' placed) holds at the end of its "
                                        f"stage: window 'terminal', not '{c.window}'")
        if c.child == c.parent:
            raise ConstraintFormatError(f"relation '{c.relation}' relates '{c.parent}' to itself")
    if c.child == FLOOR and c.relation != "on":
        raise ConstraintFormatError(f"'{FLOOR}' is a landmark of relation 'on' only, not of '{c.relation}'")


def parents_of(relation: str) -> tuple[str, ...]:
    """The robot-part parents a relation takes (an object parent is checked by is_object_parent)."""
    return RELATION_PARENTS.get(relation) or MANIPULATION_PARENTS.get(relation, ())


def moved_objects(constraints: Iterable["Constraint"]) -> set[str]:
    """SPEC 9.8: the objects a set moves: X of holding(gripper, X) and on(X, Y), the object
    parent of proximity / side / between."""
    out = set()
    for c in constraints:
        if c.relation == "holding":
            out.add(c.child)
        elif is_object_parent(c.parent):
            out.add(c.parent)
    return out


def scene_objects_of(c: "Constraint") -> tuple[str, ...]:
    """The scene objects a constraint names (parent, child, child2), landmarks (floor, start) left out."""
    names = [c.parent] if is_object_parent(c.parent) else []
    names += [n for n in (c.child, getattr(c, "child2", None)) if n is not None and n not in _RESERVED_LANDMARKS]
    return tuple(names)


def describe_manipulation(c: "Constraint") -> str:
    """holding, on and object-parent relations in words, without the window."""
    a = c.expression == "active"
    if c.relation == "holding":
        return f"gripper holding {c.child}"
    if c.relation == "on":
        return f"{c.parent} resting on the {FLOOR}" if c.child == FLOOR else f"{c.parent} resting on {c.child}"
    if c.relation == "proximity":
        bound = metres(c.bound)
        return (f"{c.parent} within {bound} m of {c.child}, resting" if a
                else f"{c.parent} at least {bound} m from {c.child}, resting")
    if c.relation == "side":
        frame = getattr(c, "frame", None)
        whose = (f"{c.child}'s own {getattr(c, 'side', None)} side" if frame == "object"
                 else f"the {getattr(c, 'side', None)} side of {c.child} as seen from the start")
        return f"{c.parent} resting on {whose}" if a else f"{c.parent} resting, not on {whose}"
    if c.relation == "between":
        return f"{c.parent} resting {'between' if a else 'not between'} {c.child} and {getattr(c, 'child2', None)}"
    return f"{c.parent} {c.relation} {c.child}"
# -- end of SPEC 9.8 ------------------------------------------------------------------------------
