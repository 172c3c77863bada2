"""Symbols the grounding model infers and the planner consumes (SPEC section 4).

Value types: frozen, hashable, JSON-serialisable. `Object` is a scene object or
a robot part; `Region` a spatial relation applied to an object; `Constraint`
the SPEC tuple (relation, parent, child, window, expression).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Iterable, Mapping

RELATIONS = ("proximity", "half_plane_x", "half_plane_y", "orientation", "contact")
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
PROXIMITY_GRIPPER_ACTIVE_M = 0.10
PROXIMITY_GRIPPER_INVERTED_M = 1.0
ORIENTATION_ACTIVE_DEG = 15.0
ORIENTATION_INVERTED_DEG = 165.0
CONTACT_M = 0.02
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


@dataclass(frozen=True, order=True)
class Constraint:
    relation: str
    parent: str
    child: str
    window: str = "terminal"
    expression: str = "active"

    def __post_init__(self):
        if self.relation not in RELATION_PARENTS:
            raise ConstraintFormatError(
                f"unknown relation '{self.relation}' (known: {', '.join(RELATION_PARENTS)})")
        if self.parent not in RELATION_PARENTS[self.relation]:
            raise ConstraintFormatError(
                f"relation '{self.relation}' takes parent {' or '.join(RELATION_PARENTS[self.relation])}, "
                f"not '{self.parent}'")
        if self.window not in WINDOWS:
            raise ConstraintFormatError(f"unknown window '{self.window}' (known: terminal, path)")
        if self.expression not in EXPRESSIONS:
            raise ConstraintFormatError(f"unknown expression '{self.expression}' (known: active, inverted)")

    @property
    def key(self) -> tuple[str, str, str, str]:
        """The variable this constraint is a value of: everything but the expression."""
        return (self.relation, self.parent, self.child, self.window)

    @property
    def is_implicit_collision(self) -> bool:
        return (self.relation, self.parent, self.window, self.expression) == ("contact", "robot", "path", "inverted")

    def inverted(self) -> "Constraint":
        return Constraint(self.relation, self.parent, self.child, self.window,
                          "inverted" if self.expression == "active" else "active")

    def to_dict(self) -> dict[str, str]:
        return {"relation": self.relation, "parent": self.parent, "child": self.child,
                "window": self.window, "expression": self.expression}

    @staticmethod
    def from_dict(d: Mapping[str, Any], where: str = "constraint") -> "Constraint":
        if not isinstance(d, Mapping):
            raise ConstraintFormatError(f"{where}: a constraint must be an object with relation, parent, "
                                        f"child, window, expression")
        missing = [k for k in ("relation", "parent", "child") if k not in d]
        if missing:
            raise ConstraintFormatError(f"{where}: field '{missing[0]}' is missing")
        try:
            return Constraint(str(d["relation"]), str(d["parent"]), str(d["child"]),
                              str(d.get("window", "terminal")), str(d.get("expression", "active")))
        except ConstraintFormatError as e:
            raise ConstraintFormatError(f"{where}: {e}") from None

    def describe(self) -> str:
        """The constraint in words, e.g. 'base within 0.8 m of red_box at the end'."""
        when = "at the end" if self.window == "terminal" else "all along the path"
        c, a = self.child, self.expression == "active"
        if self.relation == "proximity":
            if self.parent == "base":
                text = (f"base within {PROXIMITY_BASE_ACTIVE_M} m of {c}" if a
                        else f"base at least {PROXIMITY_BASE_INVERTED_M} m from {c}")
            else:
                text = (f"gripper within {PROXIMITY_GRIPPER_ACTIVE_M} m of {c}" if a
                        else f"gripper at least {PROXIMITY_GRIPPER_INVERTED_M} m from {c}")
        elif self.relation == "half_plane_x":
            text = f"base in front of {c}" if a else f"base behind {c}"
        elif self.relation == "half_plane_y":
            text = f"base on the left of {c}" if a else f"base on the right of {c}"
        elif self.relation == "orientation":
            text = (f"base facing {c} (within {ORIENTATION_ACTIVE_DEG:g} deg)" if a
                    else f"base facing away from {c}")
        else:
            who = "gripper" if self.parent == "gripper" else "robot"
            text = (f"{who} touching {c} (within {CONTACT_M} m)" if a
                    else f"{who} never touching {c}" if self.parent == "robot" else f"{who} not touching {c}")
        return f"{text} {when}"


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
    present = {c.key for c in out}
    for c in implicit_collision_constraints(object_names, touched):
        if c.key not in present:
            out.append(c)
    return out


def find_conflicts(constraints: Iterable[Constraint]) -> list[list[Constraint]]:
    """Groups of constraints that cannot hold together, by logic alone (no geometry).

    - the same variable both active and inverted (near X and far from X);
    - a contact required at the end (gripper touches X) while the robot must
      never touch X along the path (the end is part of the path);
    - proximity(base, X) active with X required >= 2 m away along the path
      (the terminal state is on the path).
    """
    cs = list(dict.fromkeys(constraints))
    by_key: dict[tuple, set[str]] = {}
    for c in cs:
        by_key.setdefault(c.key, set()).add(c.expression)
    conflicts: list[list[Constraint]] = []
    for key, exprs in by_key.items():
        if len(exprs) == 2:
            conflicts.append([Constraint(*key, "active"), Constraint(*key, "inverted")])
    index = set(cs)
    for c in cs:
        if c.window != "terminal" or c.expression != "active":
            continue
        if c.relation == "contact":
            forbid = Constraint("contact", "robot", c.child, "path", "inverted")
            if forbid in index:
                conflicts.append([c, forbid])
        same_on_path = Constraint(c.relation, c.parent, c.child, "path", "inverted")
        if same_on_path in index:
            conflicts.append([c, same_on_path])
    return conflicts


def canonical(constraints: Iterable[Constraint]) -> frozenset[Constraint]:
    """Sets are unordered (SPEC section 6): compare them as frozensets."""
    return frozenset(constraints)
