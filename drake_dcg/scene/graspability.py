"""Which objects this robot can pick up, and where it can put them (SPEC 9.8), from the scene alone.

An object is graspable when its smaller horizontal extent plus GRASP_CLEARANCE_M
fits the gripper's opening, its mass is within the payload, the top of what it
rests on is within reach, nothing rests on it and it is not moving. Each
failure is a `GraspProblem` whose message names the numbers ("red_box is
0.40 m wide; the gripper opens 0.14 m ..."), so a refusal can say exactly why;
its `refusal` is the SPEC 9.7 kind a case names (not-graspable, too-high,
occupied). Nothing here builds Drake systems: `drake-dcg scene`, the grounding's
options and the planners ask the same questions and get the same answers.

`scene` arguments are anything with `.robot` and `.objects` of `ObjectSpec`s:
a `Scene`, or a `WorldModel` snapshot.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from drake_dcg.scene.robots import capabilities
from drake_dcg.scene.schema import FLOOR, SURFACE_TYPES

GRASP_CLEARANCE_M = 0.02  # the open fingers clear the object by this much in all (SPEC 9.8)

# GraspProblem.kind -> the refusal kind of SPEC 9.7.
REFUSALS = {"width": "not-graspable", "mass": "not-graspable", "moving": "not-graspable",
            "height": "too-high", "occupied": "occupied", "not-a-surface": "not-a-surface"}


@dataclass(frozen=True)
class GraspProblem:
    """One reason the robot cannot pick an object up (or put one on a surface).

    kind: width | mass | height | occupied | moving | not-a-surface;
    message: a sentence naming the object and the numbers.
    """

    kind: str
    message: str

    @property
    def refusal(self) -> str:
        return REFUSALS[self.kind]


def _m(x: float) -> str:
    """Metres or kilograms for a message: two decimals, three when two would hide the difference
    (a 0.066 m can is not "0.07 m wide" next to a 0.07 m opening)."""
    return f"{x:.2f}" if abs(round(x, 2) - x) < 5e-4 else f"{x:.3f}"


def _robot(scene, robot: str | None) -> str:
    return robot or scene.robot


def _objects(scene) -> dict:
    return {o.name: o for o in scene.objects}


def _object(scene, name: str):
    try:
        return _objects(scene)[name]
    except KeyError:
        raise KeyError(f"no object named '{name}' in the scene") from None


def _resting_on(scene, name: str) -> list[str]:
    return [o.name for o in scene.objects if o.rests_on == name]


def grasp_problems(scene, name: str, robot: str | None = None) -> tuple[GraspProblem, ...]:
    """Why `robot` (default: the scene's) cannot pick up object `name`; empty when it can."""
    cap = capabilities(_robot(scene, robot))
    o = _object(scene, name)
    problems: list[GraspProblem] = []
    width = min(o.size[0], o.size[1])
    if width + GRASP_CLEARANCE_M > cap.gripper_opening_m + 1e-9:
        problems.append(GraspProblem("width", (
            f"{o.name} is {_m(width)} m wide; the gripper opens {_m(cap.gripper_opening_m)} m "
            f"(it needs the object's width plus {_m(GRASP_CLEARANCE_M)} m)")))
    if o.mass > cap.payload_kg + 1e-9:
        problems.append(GraspProblem("mass", (
            f"{o.name} weighs {_m(o.mass)} kg; the {cap.robot} lifts at most {_m(cap.payload_kg)} kg")))
    top = support_top(scene, name)
    if top > cap.reach_top_m + 1e-9:
        problems.append(GraspProblem("height", (
            f"{o.name} rests on {o.rests_on}, whose top is {_m(top)} m high; the {cap.robot} reaches "
            f"surfaces up to {_m(cap.reach_top_m)} m")))
    above = _resting_on(scene, name)
    if above:
        what = ", ".join(above)
        verb = "rests" if len(above) == 1 else "rest"
        problems.append(GraspProblem("occupied", f"{what} {verb} on {o.name}; move {'it' if len(above) == 1 else 'them'} first"))
    if _moving(o):
        problems.append(GraspProblem("moving", f"{o.name} is moving; the robot does not pick up moving objects"))
    return tuple(problems)


AT_REST_MPS = 0.01  # SPEC 9.8: an object is at rest at speeds up to 0.01 m/s


def _moving(o) -> bool:
    """Faster than SPEC 9.8's "at rest": a block settling on a table in a running simulation
    (speeds of micrometres per second) is still at rest and can be picked up."""
    return float(np.hypot(*o.velocity)) > AT_REST_MPS


def graspable_names(scene, robot: str | None = None) -> frozenset[str]:
    """The objects `robot` can pick up: those with no grasp_problems, in one pass over the scene
    (the DCG's symbol space asks this for every world it grounds in; grasp_problems writes the
    messages of a refusal)."""
    cap = capabilities(_robot(scene, robot))
    objects = _objects(scene)
    occupied = {o.rests_on for o in scene.objects if o.rests_on is not None}
    out = []
    for o in scene.objects:
        if (min(o.size[0], o.size[1]) + GRASP_CLEARANCE_M > cap.gripper_opening_m + 1e-9
                or o.mass > cap.payload_kg + 1e-9 or o.name in occupied or _moving(o)):
            continue
        support = objects.get(o.rests_on) if o.rests_on is not None else None
        # a world narrowed to some candidates may leave the support out: its height is then
        # judged where the whole scene is (the refusal of grasp_problems), not here
        if support is not None and support.top > cap.reach_top_m + 1e-9:
            continue
        out.append(o.name)
    return frozenset(out)


def is_graspable(scene, name: str, robot: str | None = None) -> bool:
    return not grasp_problems(scene, name, robot)


def graspability(scene, robot: str | None = None) -> dict[str, tuple[GraspProblem, ...]]:
    """grasp_problems of every object, in scene order."""
    return {o.name: grasp_problems(scene, o.name, robot) for o in scene.objects}


def support_top(scene, name: str) -> float:
    """Height of the top of what `name` rests on (0 on the floor)."""
    o = _object(scene, name)
    return 0.0 if o.rests_on is None else _object(scene, o.rests_on).top


def place_problems(scene, surface: str, robot: str | None = None) -> tuple[GraspProblem, ...]:
    """Why `robot` cannot put something on `surface` (an object's name or 'floor'); empty when it can.

    Room on the top is the planner's question (placements), not this one's.
    """
    if surface == FLOOR:
        return ()
    cap = capabilities(_robot(scene, robot))
    s = _object(scene, surface)
    if s.type not in SURFACE_TYPES:
        return (GraspProblem("not-a-surface", (
            f"{s.name} is a {s.type}, not a surface (things can be put on the {FLOOR} and on objects of type "
            f"{', '.join(SURFACE_TYPES)})")),)
    if s.top > cap.reach_top_m + 1e-9:
        return (GraspProblem("height", (
            f"the top of {s.name} is {_m(s.top)} m high; the {cap.robot} reaches surfaces up to "
            f"{_m(cap.reach_top_m)} m")),)
    return ()
