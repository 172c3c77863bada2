"""Write probe3.jsonl: people-style instructions over the p3_* scenes (SPEC section 7).

Why a script: every referring expression in braces is resolved here, by SPEC
rules, against the scene (and refused unless it picks exactly one object), so
the expected sets are computed, not typed by hand. Run from anywhere:
    /work/main/.venv/bin/python tests/data/cases/make_probe3.py
"""
from __future__ import annotations

import json
import re
from pathlib import Path

from drake_dcg.scene.schema import load_scene
from drake_dcg.symbols import Constraint, with_implicit_constraints
from drake_dcg.world import WorldModel

HERE = Path(__file__).resolve().parent
OUT = HERE / "probe3.jsonl"

TYPE_WORDS = {
    "box": "box", "crate": "box", "package": "box", "cube": "box", "block": "box", "carton": "box",
    "table": "table", "desk": "table", "counter": "table", "bench": "table",
    "chair": "chair", "seat": "chair", "stool": "chair", "couch": "couch", "sofa": "couch",
    "sink": "sink", "basin": "sink", "fridge": "fridge", "refrigerator": "fridge",
    "hammer": "hammer", "mallet": "hammer", "pipe": "pipe", "tube": "pipe",
    "bottle": "bottle", "jug": "bottle", "cone": "cone", "pylon": "cone",
    "barrel": "barrel", "drum": "barrel", "ball": "ball", "sphere": "ball",
    "object": "*", "item": "*", "thing": "*",
}
COLOURS = {"red", "green", "blue", "yellow", "orange", "purple", "white", "black"}
# size word -> (property, direction, comparative?)
SIZES = {
    "big": ("area", "max", False), "large": ("area", "max", False), "biggest": ("area", "max", False),
    "largest": ("area", "max", False), "bigger": ("area", "max", True),
    "small": ("area", "min", False), "little": ("area", "min", False), "smallest": ("area", "min", False),
    "smaller": ("area", "min", True),
    "tall": ("height", "max", False), "tallest": ("height", "max", False), "taller": ("height", "max", True),
    "short": ("height", "min", False),
    "nearest": ("distance", "min", False), "closest": ("distance", "min", False),
    "farthest": ("distance", "max", False), "furthest": ("distance", "max", False),
}
DETS = {"the", "a", "an", "this", "that"}
RELATIONS = [("to the left of", "left"), ("to the right of", "right"), ("in front of", "front"),
             ("to the front of", "front"), ("to the back of", "back"), ("behind", "back"),
             ("next to", "near"), ("close to", "near"), ("near", "near"), ("by", "near"),
             ("beside", "near"), ("far from", "far")]


class Ambiguous(ValueError):
    pass


def resolve(world: WorldModel, np_text: str) -> str:
    """The one object an NP picks by SPEC section 3/5 rules, else raise."""
    text = np_text.lower().strip()
    head, rel = text, None
    m = re.match(r"^(.*?)\s+(?:(?:that|which) is\s+)?(" + "|".join(re.escape(r) for r, _ in RELATIONS)
                 + r")\s+(.*)$", text)
    if m:
        head, prep, landmark_np = m.group(1), m.group(2), m.group(3)
        rel = (dict(RELATIONS)[prep], resolve(world, landmark_np))
    words = head.split()
    if words and words[0] in DETS:
        words = words[1:]
    *mods, noun = words
    cands = [o.name for o in world.of_type(TYPE_WORDS[noun])]
    sup = None
    for w in mods:
        if w in COLOURS:
            cands = [n for n in cands if world.object(n).color == w]
        elif w in SIZES:
            sup = SIZES[w]
        else:
            raise ValueError(f"resolver does not know '{w}' in '{np_text}'")
    if rel:
        cands = [n for n in cands if n != rel[1] and world.relation_between(rel[0], n, rel[1])]
    if sup:
        prop, direction, comparative = sup
        if comparative and len(cands) != 2:
            raise Ambiguous(f"comparative in '{np_text}' over {cands}")
        cands = list(world.extreme(cands, prop, direction))
    if len(cands) != 1:
        raise Ambiguous(f"'{np_text}' picks {cands}")
    return cands[0]


def explicit(kind: str, x: str) -> list[Constraint]:
    near = Constraint("proximity", "base", x, "terminal", "active")
    return {
        "near": [near],
        "far": [Constraint("proximity", "base", x, "terminal", "inverted")],
        "left": [near, Constraint("half_plane_y", "base", x, "terminal", "active")],
        "right": [near, Constraint("half_plane_y", "base", x, "terminal", "inverted")],
        "front": [near, Constraint("half_plane_x", "base", x, "terminal", "active")],
        "back": [near, Constraint("half_plane_x", "base", x, "terminal", "inverted")],
        "face": [Constraint("orientation", "base", x, "terminal", "active")],
        "touch": [Constraint("contact", "gripper", x, "terminal", "active")],
        "gnear": [Constraint("proximity", "gripper", x, "terminal", "active")],
        "gfar": [Constraint("proximity", "gripper", x, "terminal", "inverted")],
        "avoid": [Constraint("proximity", "base", x, "path", "inverted")],
        "none": [],
    }[kind]


# (scene, instruction with {NP} slots, "kind index; kind index ...")
CASES: list[tuple[str, str, str]] = []


def add(scene: str, text: str, spec: str) -> None:
    CASES.append((scene, text, spec))


# ---------------------------------------------------------------- office
S = "p3_office"
add(S, "go to {the desk}", "near 0")
add(S, "Go to {the red box}.", "near 0")
add(S, "walk to {the refrigerator}", "near 0")
add(S, "drive next to {the black chair}", "near 0")
add(S, "navigate to {the blue seat}", "near 0")
add(S, "move close to {the bottle}", "near 0")
add(S, "head towards {the carton}", "near 0")
add(S, "approach {the nearest chair}", "near 0")
add(S, "go to {the farthest chair}", "near 0")
add(S, "go to {the chair in front of the desk}", "near 0")
add(S, "visit {the bottle behind the desk}", "near 0")
add(S, "go to the left of {the desk}", "left 0")
add(S, "go to the right of {the desk}", "right 0")
add(S, "go behind {the desk}", "back 0")
add(S, "move in front of {the fridge}", "front 0")
add(S, "face {the black chair}", "face 0")
add(S, "turn to {the blue chair}", "face 0")
add(S, "look at {the fridge}", "face 0")
add(S, "touch {the green bottle}", "touch 0")
add(S, "tap {the box} with your gripper", "touch 0")
add(S, "put your gripper near {the bottle}", "gnear 0")
add(S, "move your hand to {the red cube}", "gnear 0")
add(S, "reach {the jug} with your hand", "gnear 0")
add(S, "go to {the desk} and face {the fridge}", "near 0; face 1")
add(S, "go near {the black chair} and {the blue chair}", "near 0; near 1")
add(S, "go to {the desk} while avoiding {the red box}", "near 0; avoid 1")
add(S, "go to {the fridge} without touching {the blue chair}", "near 0; none 1")
add(S, "leave {the desk}", "far 0")
add(S, "move away from {the red box}", "far 0")
add(S, "avoid {the big chair}", "avoid 0")
add(S, "go to {the small chair}", "near 0")
add(S, "Approach the front of {the desk}.", "front 0")
add(S, "approach the back of {the fridge}", "back 0")
add(S, "face {the tallest object}", "face 0")
add(S, "go to {the nearest thing}", "near 0")
add(S, "go to {the chair far from the desk}", "near 0")

# ---------------------------------------------------------------- garage (youbot)
S = "p3_garage"
add(S, "go to {the bench}", "near 0")
add(S, "drive to {the red barrel}", "near 0")
add(S, "roll to {the blue drum}", "near 0")
add(S, "steer toward {the cone}", "near 0")
add(S, "ride to {the pylon}", "near 0")
add(S, "proceed to {the tube}", "near 0")
add(S, "travel to {the big barrel}", "near 0")
add(S, "go to {the smaller barrel}", "near 0")
add(S, "move next to {the taller drum}", "near 0")
add(S, "go in front of {the bench}", "front 0")
add(S, "go to the back of {the table}", "back 0")
add(S, "move to the left of {the table}", "left 0")
add(S, "drive to the right of {the red barrel}", "right 0")
add(S, "touch {the hammer}", "touch 0")
add(S, "hit {the mallet} with your gripper", "touch 0")
add(S, "poke {the pipe}", "touch 0")
add(S, "bump {the orange cone}", "touch 0")
add(S, "contact {the blue barrel} with the gripper", "touch 0")
add(S, "place your gripper beside {the hammer}", "gnear 0")
add(S, "bring your arm to {the pipe}", "gnear 0")
add(S, "hold the gripper near {the yellow mallet}", "gnear 0")
add(S, "raise your hand to {the table}", "gnear 0")
add(S, "point at {the cone}", "face 0")
add(S, "turn toward {the blue barrel}", "face 0")
add(S, "keep away from {the red barrel}", "avoid 0")
add(S, "stay away from {the cone}", "avoid 0")
add(S, "keep clear of {the pipe}", "avoid 0")
add(S, "exit {the bench}", "far 0")
add(S, "go to {the hammer} while staying away from {the red barrel}", "near 0; avoid 1")
add(S, "approach {the bench} and touch {the hammer}", "near 0; touch 1")
add(S, "go to {the hammer in front of the bench}", "near 0")
add(S, "move the robot to {the cone}", "near 0")
add(S, "move yourself next to {the blue barrel}", "near 0")

# ---------------------------------------------------------------- warehouse
S = "p3_warehouse"
add(S, "go to {the biggest box}", "near 0")
add(S, "go to {the smallest crate}", "near 0")
add(S, "go to {the tallest box}", "near 0")
add(S, "drive to {the big red box}", "near 0")
add(S, "drive to {the small red box}", "near 0")
add(S, "go to {the bigger red crate}", "near 0")
add(S, "go to {the smaller red crate}", "near 0")
add(S, "approach {the nearest box}", "near 0")
add(S, "approach {the closest object}", "near 0")
add(S, "go to {the farthest item}", "near 0")
add(S, "go to {the furthest drum}", "near 0")
add(S, "go to {the yellow block}", "near 0")
add(S, "navigate to {the package near the table}", "near 0")
add(S, "go to {the crate which is to the left of the table}", "near 0")
add(S, "go to {the blue crate} while keeping away from {the drum}", "near 0; avoid 1")
add(S, "go to {the big crate} while keeping clear of {the pylon}", "near 0; avoid 1")
add(S, "go near {the large red package} and {the blue package}", "near 0; near 1")
add(S, "avoid {the green drum} and {the orange cone}", "avoid 0; avoid 1")
add(S, "touch {the small box}", "touch 0")
add(S, "touch {the large box} and {the tall box}", "touch 0; touch 1")
add(S, "face {the biggest crate}", "face 0")
add(S, "look at {the tallest object}", "face 0")
add(S, "go far from {the barrel}", "far 0")
add(S, "depart from {the big box}", "far 0")
add(S, "go behind {the yellow box}", "back 0")
add(S, "go to the front of {the table}", "front 0")
add(S, "go to {the blue cube} and look at {the pylon}", "near 0; face 1")
add(S, "return to {the white table}", "near 0")
add(S, "get to {the box by the table}", "near 0")

# ---------------------------------------------------------------- garden (robot faces -x)
S = "p3_garden"
add(S, "go to {the ball}", "near 0")
add(S, "go to {the big cone}", "near 0")
add(S, "go to {the little cone}", "near 0")
add(S, "go to {the short cone}", "near 0")
add(S, "run to {the tall cone}", "near 0")
add(S, "approach {the nearest cone}", "near 0")
add(S, "approach {the farthest cone}", "near 0")
add(S, "walk to {the bench}", "near 0")
add(S, "go to {the jug to the left of the bench}", "near 0")
add(S, "go to the left of {the bench}", "left 0")
add(S, "go to the right of {the white chair}", "right 0")
add(S, "go in front of {the seat}", "front 0")
add(S, "move behind {the chair}", "back 0")
add(S, "touch {the green sphere}", "touch 0")
add(S, "face {the black barrel}", "face 0")
add(S, "turn towards {the bench}", "face 0")
add(S, "go to {the ball} and face {the barrel}", "near 0; face 1")
add(S, "go to {the bench} without touching {the jug}", "near 0; none 1")
add(S, "go to {the bench} without hitting {the big cone}", "near 0; none 1")
add(S, "go to {the white chair} while staying away from {the barrel}", "near 0; avoid 1")
add(S, "flee {the black barrel}", "far 0")
add(S, "vacate {the bench}", "far 0")
add(S, "put your gripper next to {the blue jug}", "gnear 0")
add(S, "place the hand close to {the green ball}", "gnear 0")
add(S, "find {the jug}", "near 0")
add(S, "join {the white chair}", "near 0")
add(S, "approach {the bench} with your gripper", "gnear 0")
add(S, "approach the right of {the barrel}", "right 0")

# ---------------------------------------------------------------- living room (rotated couch)
S = "p3_living"
add(S, "go to {the couch}", "near 0")
add(S, "go in front of {the sofa}", "front 0")
add(S, "go behind {the couch}", "back 0")
add(S, "go to the left of {the sofa}", "left 0")
add(S, "go to the right of {the couch}", "right 0")
add(S, "go to {the chair in front of the couch}", "near 0")
add(S, "go to {the chair that is behind the sofa}", "near 0")
add(S, "approach {the ball to the left of the couch}", "near 0")
add(S, "approach {the ball which is next to the sofa}", "near 0")
add(S, "go to {the ball near the table}", "near 0")
add(S, "touch {the small ball}", "touch 0")
add(S, "touch {the big ball}", "touch 0")
add(S, "face {the couch}", "face 0")
add(S, "look at {the chair behind the couch}", "face 0")
add(S, "go near {the red chair} and face {the purple couch}", "near 0; face 1")
add(S, "go to {the black table}", "near 0")
add(S, "move your gripper to {the yellow ball}", "gnear 0")
add(S, "go to {the green chair} while avoiding {the couch}", "near 0; avoid 1")
add(S, "leave {the sofa}", "far 0")
add(S, "go to {the nearest chair}", "near 0")
add(S, "go to the back of {the red chair}", "back 0")
add(S, "touch {the ball near the table} with your hand", "touch 0")
add(S, "go to {the table} and touch {the blue ball}", "near 0; touch 1")

# ---------------------------------------------------------------- kitchen (youbot)
S = "p3_kitchen"
add(S, "go to {the sink}", "near 0")
add(S, "go to {the basin}", "near 0")
add(S, "go to {the fridge}", "near 0")
add(S, "go in front of {the refrigerator}", "front 0")
add(S, "go to the right of {the sink}", "right 0")
add(S, "go to the left of {the counter}", "left 0")
add(S, "drive behind {the counter}", "back 0")
add(S, "touch {the tall bottle}", "touch 0")
add(S, "touch {the short bottle}", "touch 0")
add(S, "put your hand near {the taller bottle}", "gnear 0")
add(S, "put your gripper by {the orange box}", "gnear 0")
add(S, "bring your gripper to {the bottle in front of the counter}", "gnear 0")
add(S, "face {the sink}", "face 0")
add(S, "look at {the green jug}", "face 0")
add(S, "approach {the nearest bottle}", "near 0")
add(S, "go to {the counter} and face {the fridge}", "near 0; face 1")
add(S, "go to {the sink} while keeping away from {the fridge}", "near 0; avoid 1")
add(S, "go to {the fridge} without touching {the red bottle}", "near 0; none 1")
add(S, "leave {the sink}", "far 0")
add(S, "reach {the box}", "near 0")
add(S, "move your base to {the counter}", "near 0")
add(S, "come to {the orange carton}", "near 0")
add(S, "touch {the red bottle} and {the green bottle}", "touch 0; touch 1")
add(S, "Touch {the short bottle}.", "touch 0")

# ---------------------------------------------------------------- yard (moving ball, robot faces +y)
S = "p3_yard"
add(S, "go to {the red ball}", "near 0")
add(S, "touch {the red ball}", "touch 0")
add(S, "face {the red ball}", "face 0")
add(S, "avoid {the red ball}", "avoid 0")
add(S, "go to {the cone} while avoiding {the red ball}", "near 0; avoid 1")
add(S, "go to {the green ball}", "near 0")
add(S, "go to {the package}", "near 0")
add(S, "stay away from {the barrel} and go to {the cone}", "avoid 0; near 1")
add(S, "get away from {the drum}", "far 0")
add(S, "go to {the box} without touching {the red ball}", "near 0; none 1")
add(S, "put your arm near {the red sphere}", "gnear 0")
add(S, "go to {the orange pylon} and touch {the red ball}", "near 0; touch 1")
add(S, "go to the left of {the cone}", "left 0")
add(S, "move to the right of {the barrel}", "right 0")
add(S, "face {the barrel} and keep away from {the cone}", "face 0; avoid 1")
add(S, "go by {the green ball}", "near 0")
add(S, "go to {that cone}", "near 0")
add(S, "go to {a barrel}", "near 0")
add(S, "approach {an orange cone}", "near 0")
add(S, "approach {this box}", "near 0")

# ---------------------------------------------------------------- harder mixes over all scenes
S = "p3_office"
add(S, "GO TO {THE RED BOX}", "near 0")
add(S, "go to {the desk} with your hand", "gnear 0")
add(S, "put your hand next to {the red box} and face {the black chair}", "gnear 0; face 1")
add(S, "go toward {the box} and {the blue chair} while avoiding {the fridge}", "near 0; near 1; avoid 2")
add(S, "go to {the desk} without touching {the black chair} and {the bottle}", "near 0; none 1; none 2")
add(S, "face {the chair beside the desk}", "face 0")
add(S, "go near {the desk} and {the bottle} and {the black chair}", "near 0; near 1; near 2")
add(S, "walk near {the white desk}", "near 0")
add(S, "go beside {the fridge}", "near 0")
add(S, "return to {the blue chair}", "near 0")
add(S, "leave {the fridge} and go to {the red box}", "far 0; near 1")
add(S, "move its gripper to {the bottle}", "gnear 0")
add(S, "touch {the box} while staying away from {the desk}", "touch 0; avoid 1")
add(S, "go to the left of {the black chair} and face {the desk}", "left 0; face 1")
add(S, "travel next to {the nearest chair}", "near 0")
S = "p3_garage"
add(S, "Avoid {the pylon}.", "avoid 0")
add(S, "touch {the cone} with your arm", "touch 0")
add(S, "bump {the red barrel} with your hand", "touch 0")
add(S, "reach {the hammer} with your gripper", "gnear 0")
add(S, "approach {the tube} with the arm", "gnear 0")
add(S, "bring your hand close to {the cone}", "gnear 0")
add(S, "raise the gripper near {the bench}", "gnear 0")
add(S, "drive the robot away from {the blue barrel}", "far 0")
add(S, "stay away from {the big barrel} while going to {the hammer}", "avoid 0; near 1")
add(S, "keep away from {the red barrel} and {the blue barrel}", "avoid 0; avoid 1")
add(S, "approach the front of {the bigger barrel}", "front 0")
add(S, "put your gripper near {the hammer that is in front of the bench}", "gnear 0")
add(S, "touch {the nearest barrel}", "touch 0")
add(S, "head away from {the pylon}", "far 0")
add(S, "go to {the table} without bumping {the hammer}", "near 0; none 1")
S = "p3_warehouse"
add(S, "head to {the nearest red thing}", "near 0")
add(S, "go to {the biggest red object}", "near 0")
add(S, "go to {the nearest orange item}", "near 0")
add(S, "face {the furthest object}", "face 0")
add(S, "touch {the box which is near the table}", "touch 0")
add(S, "go to {the box near the table} and face {the tallest crate}", "near 0; face 1")
add(S, "move toward {the green barrel}", "near 0")
add(S, "run away from {the cone}", "far 0")
add(S, "go to the left of {the blue crate}", "left 0")
add(S, "go to the right of {the biggest crate}", "right 0")
add(S, "keep clear of {the small red box} while heading to {the yellow box}", "avoid 0; near 1")
add(S, "go to {the small crate} without touching {the yellow crate}", "near 0; none 1")
S = "p3_garden"
add(S, "touch {the ball} with your hand while staying away from {the barrel}", "touch 0; avoid 1")
add(S, "move to the front of {the white bench}", "front 0")
add(S, "come close to {the green ball}", "near 0")
add(S, "steer towards {the small cone}", "near 0")
add(S, "navigate close to {the farthest cone}", "near 0")
add(S, "drive far from {the big cone}", "far 0")
add(S, "face {the chair} and avoid {the small cone}", "face 0; avoid 1")
add(S, "approach the left of {the bench}", "left 0")
add(S, "hold your arm by {the jug}", "gnear 0")
add(S, "get close to {the jug} without touching {the bench}", "near 0; none 1")
S = "p3_living"
add(S, "go in front of {the chair which is behind the couch}", "front 0")
add(S, "go to the left of {the ball near the table}", "left 0")
add(S, "go to the right of {the nearest chair}", "right 0")
add(S, "face {the chair in front of the couch}", "face 0")
add(S, "go next to {the ball that is near the table}", "near 0")
add(S, "approach {the ball which is close to the table}", "near 0")
add(S, "go to {the couch} while avoiding {the table} and {the red chair}", "near 0; avoid 1; avoid 2")
add(S, "touch {the yellow ball} without touching {the blue ball}", "touch 0; none 1")
add(S, "move yourself away from {the couch}", "far 0")
add(S, "approach the back of {the sofa}", "back 0")
add(S, "go to the back of {the chair which is in front of the sofa}", "back 0")
add(S, "flee from {the yellow ball}", "far 0")
S = "p3_kitchen"
add(S, "get near {the sink}", "near 0")
add(S, "move the base near {the fridge}", "near 0")
add(S, "go to {the sink} and touch {the short bottle}", "near 0; touch 1")
add(S, "put your gripper near {the green bottle} while avoiding {the fridge}", "gnear 0; avoid 1")
add(S, "look at {the taller bottle}", "face 0")
add(S, "go to the front of {the counter}", "front 0")
add(S, "approach the right of {the fridge}", "right 0")
add(S, "depart {the counter}", "far 0")
S = "p3_yard"
add(S, "Keep clear of {the red ball} while going to {the cone}.", "avoid 0; near 1")
add(S, "go away from {the red ball}", "far 0")
add(S, "touch {the red ball} without touching {the green ball}", "touch 0; none 1")
add(S, "go to {the cone} without touching {the barrel} and {the box}", "near 0; none 1; none 2")
add(S, "drive behind {the barrel}", "back 0")
add(S, "turn to {the package}", "face 0")

# ---------------------------------------------------------------- PP conjunctions, incl. SPEC's own
# "near X and far from X" (a set with no admissible state: the set still holds both, then exit 3)
S = "p3_office"
add(S, "go near {the red box} and far from {the desk}", "near 0; far 1")
add(S, "go near {the bottle} and behind {the desk}", "near 0; back 1")
add(S, "go near {the black chair} and away from {the fridge}", "near 0; far 1")
add(S, "go near {the desk} and far from {the desk}", "near 0; far 1")
add(S, "go to the left of {the desk} and to the right of {the desk}", "left 0; right 1")
add(S, "go in front of {the fridge} and behind {the fridge}", "front 0; back 1")
add(S, "approach {the red box} and move away from {the red box}", "near 0; far 1")

# ---------------------------------------------------------------- more mixes
S = "p3_office"
add(S, "go to {the desk} and to {the fridge}", "near 0; near 1")
add(S, "go to {the red box} and {the blue chair} and face {the fridge}", "near 0; near 1; face 2")
add(S, "approach {the desk} with the robot", "near 0")
add(S, "move next to {the chair which is in front of the desk} and touch {the bottle}", "near 0; touch 1")
add(S, "face {the desk} while staying away from {the box}", "face 0; avoid 1")
add(S, "turn toward {the fridge} without touching {the black chair}", "face 0; none 1")
add(S, "look at {the red box} while keeping clear of {the blue chair}", "face 0; avoid 1")
add(S, "Head to {the Red Box}", "near 0")
add(S, "go  to   {the desk}", "near 0")
add(S, "go to {the desk} .", "near 0")
S = "p3_living"
add(S, "get to the front of {the couch}", "front 0")
add(S, "travel behind {the sofa}", "back 0")
add(S, "approach the front of {the chair that is behind the couch}", "front 0")
add(S, "go to {the thing near the table}", "near 0")
add(S, "touch {the object which is in front of the couch}", "touch 0")
S = "p3_garage"
add(S, "steer the robot toward {the blue drum}", "near 0")
add(S, "go to the right of {the bench} while keeping away from {the red barrel}", "right 0; avoid 1")
add(S, "touch {the hammer} and {the pipe} without touching {the bench}", "touch 0; touch 1; none 2")

S = "p3_garden"
add(S, "go to {the bench} without poking {the jug}", "near 0; none 1")
add(S, "go to {the white chair} without tapping {the small cone}", "near 0; none 1")
add(S, "go to {the bench} while staying away from {the big cone} and {the barrel}", "near 0; avoid 1; avoid 2")
add(S, "navigate to the left of {the white chair}", "left 0")
add(S, "proceed behind {the bench}", "back 0")
add(S, "come in front of {the black barrel}", "front 0")
add(S, "go to {that jug to the left of the bench}", "near 0")
S = "p3_kitchen"
add(S, "move its arm near {the sink}", "gnear 0")
add(S, "bring the gripper near {the fridge}", "gnear 0")
add(S, "go to {the fridge} without contacting {the short bottle}", "near 0; none 1")
add(S, "walk to the right of {the counter} and point at {the sink}", "right 0; face 1")
add(S, "Turn towards {the refrigerator}.", "face 0")
S = "p3_warehouse"
add(S, "drive to {the crate near the table} without touching {the table}", "near 0; none 1")
add(S, "ride next to {the tall box} and face {the small red crate}", "near 0; face 1")
add(S, "head toward {the big red crate} while avoiding {the pylon} and {the small red crate}", "near 0; avoid 1; avoid 2")

# A robot part as the verb's object sets the parent (SPEC 5), also for "away from".
S = "p3_office"
add(S, "move your hand away from {the red box}", "gfar 0")
add(S, "move your gripper away from {the bottle}", "gfar 0")


def build() -> list[dict]:
    rows = []
    errors = 0
    counts: dict[str, int] = {}
    for scene_name, text, spec in CASES:
        scene = load_scene(HERE / "scenes" / f"{scene_name}.yaml")
        world = WorldModel.from_scene(scene)
        nps = re.findall(r"\{([^}]*)\}", text)
        try:
            names = [resolve(world, np_text) for np_text in nps]
        except Ambiguous as e:
            print(f"DROP? {scene_name}: {text!r}: {e}")
            errors += 1
            continue
        instruction = re.sub(r"\{([^}]*)\}", r"\1", text)
        cs: list[Constraint] = []
        for part in spec.split(";"):
            kind, idx = part.split()
            cs += explicit(kind, names[int(idx)])
        full = with_implicit_constraints(cs, world.names)
        counts[scene_name] = counts.get(scene_name, 0) + 1
        rows.append({"id": f"{scene_name[3:]}-{counts[scene_name]:02d}", "scene": f"scenes/{scene_name}.yaml",
                     "instruction": instruction, "constraints": [c.to_dict() for c in full]})
    if errors:
        raise SystemExit(f"{errors} referring expressions do not pick one object")
    return rows


if __name__ == "__main__":
    rows = build()
    seen = set()
    for r in rows:
        key = (r["scene"], r["instruction"])
        assert key not in seen, key
        seen.add(key)
    OUT.write_text("".join(json.dumps(r) + "\n" for r in rows), encoding="utf-8")
    print(f"wrote {len(rows)} cases to {OUT}")
