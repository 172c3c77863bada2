"""Write probe4.jsonl: people-style instructions over the p4_* scenes, graded by exact set equality.

Why a generator: every referent is computed from the scene by SPEC geometry
(WorldModel), not typed by hand, and a case whose referring expression picks
no object, several, or sits within 5 cm of a threshold is dropped (printed).
Run: .venv/bin/python tests/data/cases/make_probe4.py
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

from drake_dcg.scene.schema import load_scene
from drake_dcg.symbols import Constraint, with_implicit_constraints
from drake_dcg.world import FAR_M, NEAR_M, WorldModel

HERE = Path(__file__).resolve().parent
MARGIN_M = 0.05
ADJ = {"big": ("area", "max"), "small": ("area", "min"), "tall": ("height", "max"),
       "short": ("height", "min"), "nearest": ("distance", "min"), "farthest": ("distance", "max")}
ADJ_MARGIN = {"area": 0.02, "height": 0.05, "distance": MARGIN_M}


class Drop(Exception):
    """A referring expression that is not safely unique."""


@dataclass(frozen=True)
class R:
    """A referring expression: type (None = any), colour, size/place adjective, relation to a landmark."""

    type: str | None = None
    color: str | None = None
    adj: str | None = None
    rel: tuple | None = None  # (relation, R landmark)


def resolve(w: WorldModel, r: R) -> str:
    cands = [o for o in w.objects
             if (r.type is None or o.type == r.type) and (r.color is None or o.color == r.color)]
    if r.rel is not None:
        rel, lm_ref = r.rel
        lm = w.object(resolve(w, lm_ref))
        keep = []
        for o in cands:
            if o.name == lm.name:
                continue
            d = lm.footprint_distance(o.center)
            x, y = lm.in_frame(o.center)
            threshold = FAR_M if rel == "far" else NEAR_M
            if abs(d - threshold) < MARGIN_M:
                raise Drop(f"{o.name} is {d:.3f} m from {lm.name}, near the {threshold} m threshold")
            if d <= NEAR_M and rel in ("front", "back") and abs(x) < MARGIN_M:
                raise Drop(f"{o.name} x={x:.3f} in {lm.name}'s frame")
            if d <= NEAR_M and rel in ("left", "right") and abs(y) < MARGIN_M:
                raise Drop(f"{o.name} y={y:.3f} in {lm.name}'s frame")
            if w.relation_between(rel, o.name, lm.name):
                keep.append(o)
        cands = keep
    if r.adj is not None and cands:
        prop, direction = ADJ[r.adj]
        names = [o.name for o in cands]
        best = w.extreme(names, prop, direction)
        if len(best) != 1:
            raise Drop(f"{r.adj}: tie among {best}")
        values = sorted((w._property(n, prop) for n in names), reverse=direction == "max")
        if len(values) > 1 and abs(values[0] - values[1]) < ADJ_MARGIN[prop]:
            raise Drop(f"{r.adj}: margin {abs(values[0] - values[1]):.3f} too small among {names}")
        cands = [w.object(best[0])]
    if len(cands) != 1:
        raise Drop(f"{r} picks {[o.name for o in cands]}")
    return cands[0].name


# -- constraint helpers: each returns (relation, parent, window, expression, R) tuples --------------
def near(r): return [("proximity", "base", "terminal", "active", r)]
def left(r): return near(r) + [("half_plane_y", "base", "terminal", "active", r)]
def right(r): return near(r) + [("half_plane_y", "base", "terminal", "inverted", r)]
def front(r): return near(r) + [("half_plane_x", "base", "terminal", "active", r)]
def back(r): return near(r) + [("half_plane_x", "base", "terminal", "inverted", r)]
def away(r): return [("proximity", "base", "terminal", "inverted", r)]
def avoid(r): return [("proximity", "base", "path", "inverted", r)]
def face(r): return [("orientation", "base", "terminal", "active", r)]
def touch(r): return [("contact", "gripper", "terminal", "active", r)]
def hand(r): return [("proximity", "gripper", "terminal", "active", r)]
def hand_away(r): return [("proximity", "gripper", "terminal", "inverted", r)]
def mention(r): return [(None, None, None, None, r)]  # resolved (must be unique) but adds nothing


LAB, KIT, LOU, YARD, DEP = "p4_lab", "p4_kitchen", "p4_lounge", "p4_yard", "p4_depot"

# lab: small_red_box, big_red_box, blue_cube, white_table (rotated), yellow_chair, black_chair, green_ball
SRB, BRB = R("box", "red", "small"), R("box", "red", "big")
BLUE, TABLE, YCH, BCH, GBALL = R("box", "blue"), R("table"), R("chair", "yellow"), R("chair", "black"), R("ball")
CASES = [
    (LAB, "go to the blue cube", near(BLUE)),
    (LAB, "Go toward the white table.", near(R("table", "white"))),
    (LAB, "head towards the green ball", near(GBALL)),
    (LAB, "get close to the yellow chair", near(YCH)),
    (LAB, "come near the black chair", near(BCH)),
    (LAB, "move next to the small red box", near(SRB)),
    (LAB, "drive by the big red box", near(BRB)),
    (LAB, "travel beside the table", near(TABLE)),
    (LAB, "proceed to the blue package", near(BLUE)),
    (LAB, "navigate toward the green sphere", near(R("ball", "green"))),
    (LAB, "roll to the desk", near(TABLE)),
    (LAB, "ride to the yellow seat", near(YCH)),
    (LAB, "steer toward the black stool", near(BCH)),
    (LAB, "return to the small red crate", near(SRB)),
    (LAB, "visit the bigger red box", near(BRB)),
    (LAB, "find the green ball", near(GBALL)),
    (LAB, "join the yellow chair", near(YCH)),
    (LAB, "reach the blue block", near(BLUE)),
    (LAB, "exit the white table", away(TABLE)),
    (LAB, "depart from the black chair", away(BCH)),
    (LAB, "vacate the yellow chair", away(YCH)),
    (LAB, "flee the big red box", away(BRB)),
    (LAB, "turn toward the green ball", face(GBALL)),
    (LAB, "look at the table", face(TABLE)),
    (LAB, "point at the blue cube", face(BLUE)),
    (LAB, "tap the small red box", touch(SRB)),
    (LAB, "hit the green ball", touch(GBALL)),
    (LAB, "bump the blue cube", touch(BLUE)),
    (LAB, "poke the yellow chair", touch(YCH)),
    (LAB, "contact the black chair", touch(BCH)),
    (LAB, "place your hand near the blue cube", hand(BLUE)),
    (LAB, "bring your gripper to the green ball", hand(GBALL)),
    (LAB, "hold your hand near the small red box", hand(SRB)),
    (LAB, "raise your gripper to the table", hand(TABLE)),
    (LAB, "keep clear of the black chair", avoid(BCH)),
    (LAB, "stay away from the big red box", avoid(BRB)),
    (LAB, "go to that blue box", near(BLUE)),
    (LAB, "touch a green ball", touch(GBALL)),
    (LAB, "approach the bigger chair", near(R("chair", adj="big"))),
    (LAB, "go to the taller chair", near(R("chair", adj="tall"))),
    (LAB, "face the smaller chair", face(R("chair", adj="small"))),
    (LAB, "move to the largest box", near(R("box", adj="big"))),
    (LAB, "touch the smallest box", touch(R("box", adj="small"))),
    (LAB, "drive to the nearest chair", near(R("chair", adj="nearest"))),
    (LAB, "go to the farthest box", near(R("box", adj="farthest"))),
    (LAB, "approach the closest box", near(R("box", adj="nearest"))),
    (LAB, "move to the furthest chair", near(R("chair", adj="farthest"))),
    (LAB, "go to the red box near the table", near(R("box", "red", rel=("near", TABLE)))),
    (LAB, "face the box that is behind the table", face(R("box", rel=("back", TABLE)))),
    (LAB, "go to the red box which is to the left of the table", near(R("box", "red", rel=("left", TABLE)))),
    (LAB, "go near the blue cube and the green ball", near(BLUE) + near(GBALL)),
    (LAB, "move close to the yellow chair, the black chair and the white table",
     near(YCH) + near(BCH) + near(TABLE)),
    (LAB, "go to the table and face the green ball", near(TABLE) + face(GBALL)),
    (LAB, "approach the blue cube and touch the small red box", near(BLUE) + touch(SRB)),
    (LAB, "go to the white table while staying away from the black chair", near(TABLE) + avoid(BCH)),
    (LAB, "drive to the green ball while keeping away from the yellow chair", near(GBALL) + avoid(YCH)),
    (LAB, "move to the blue cube without hitting the small red box", near(BLUE) + mention(SRB)),
    (LAB, "touch the ball with your hand", touch(GBALL)),
    (LAB, "tap the blue cube with the gripper", touch(BLUE)),
    (LAB, "move your arm to the small red box", hand(SRB)),
    (LAB, "put the hand near the big red box", hand(BRB)),
    (LAB, "move the robot to the yellow chair", near(YCH)),
    (LAB, "get yourself to the black chair", near(BCH)),
    (LAB, "GO TO THE GREEN BALL!", near(GBALL)),
    (LAB, "Go to the left of the white table.", left(TABLE)),
    (LAB, "approach the front of the yellow chair", front(YCH)),
    (LAB, "move behind the black chair", back(BCH)),
    (LAB, "go to the right of the big red box", right(BRB)),
    (LAB, "Robot, go to the blue cube.", near(BLUE)),
    (LAB, "face the tallest thing", face(R(None, adj="tall"))),
    (LAB, "go to the biggest object", near(R(None, adj="big"))),
    (LAB, "touch the yellow item", touch(R(None, "yellow"))),
    (LAB, "avoid the table and go to the green ball", avoid(TABLE) + near(GBALL)),
    (LAB, "approach the ball with your gripper", hand(GBALL)),
    (LAB, "reach the small red box with your hand", hand(SRB)),
    (LAB, "move away from the table", away(TABLE)),
    (LAB, "go far from the big red box", away(BRB)),
    (LAB, "go to blue cube", near(BLUE)),
    (LAB, "touch the blue cube while staying away from the black chair", touch(BLUE) + avoid(BCH)),
    (LAB, "go to the yellow chair without bumping the green ball", near(YCH) + mention(GBALL)),
    (LAB, "Approach the table, face the yellow chair, and avoid the black chair.",
     near(TABLE) + face(YCH) + avoid(BCH)),
    (LAB, "touch the small red box and the blue cube", touch(SRB) + touch(BLUE)),
    (LAB, "move your gripper away from the green ball", hand_away(GBALL)),
]

# kitchen: white_fridge, white_sink, orange_counter, red_jug, green_bottle, yellow_hammer, blue_box
FRIDGE, SINK, COUNTER = R("fridge"), R("sink"), R("table")
JUG, GBOT, HAM, BBOX = R("bottle", "red"), R("bottle", "green"), R("hammer"), R("box")
CASES += [
    (KIT, "go to the refrigerator", near(FRIDGE)),
    (KIT, "head toward the basin", near(SINK)),
    (KIT, "walk to the orange counter", near(COUNTER)),
    (KIT, "move close to the red jug", near(JUG)),
    (KIT, "touch the yellow mallet", touch(HAM)),
    (KIT, "bring your gripper to the mallet", hand(HAM)),
    (KIT, "Face the fridge.", face(FRIDGE)),
    (KIT, "look at the sink", face(SINK)),
    (KIT, "turn to the counter", face(COUNTER)),
    (KIT, "turn toward the blue carton", face(BBOX)),
    (KIT, "point at the green bottle", face(GBOT)),
    (KIT, "leave the sink", away(SINK)),
    (KIT, "go to the taller bottle", near(R("bottle", adj="tall"))),
    (KIT, "touch the shorter bottle", touch(R("bottle", adj="short"))),
    (KIT, "hold your hand near the nearest bottle", hand(R("bottle", adj="nearest"))),
    (KIT, "go to the farthest bottle", near(R("bottle", adj="farthest"))),
    (KIT, "approach the bottle near the counter", near(R("bottle", rel=("near", COUNTER)))),
    (KIT, "touch the jug that is to the right of the counter", touch(R("bottle", rel=("right", COUNTER)))),
    (KIT, "face the bottle far from the counter", face(R("bottle", rel=("far", COUNTER)))),
    (KIT, "go to the basin without touching the refrigerator", near(SINK) + mention(FRIDGE)),
    (KIT, "go to the counter while avoiding the blue box", near(COUNTER) + avoid(BBOX)),
    (KIT, "touch the red jug while staying away from the hammer", touch(JUG) + avoid(HAM)),
    (KIT, "stay away from the fridge and the sink", avoid(FRIDGE) + avoid(SINK)),
    (KIT, "touch the red jug and the green bottle", touch(JUG) + touch(GBOT)),
    (KIT, "go to the sink, face the fridge and avoid the hammer", near(SINK) + face(FRIDGE) + avoid(HAM)),
    (KIT, "approach the back of the counter", back(COUNTER)),
    (KIT, "approach the left of the sink", left(SINK)),
    (KIT, "go in front of the fridge", front(FRIDGE)),
    (KIT, "move to the front of the sink", front(SINK)),
    (KIT, "drive to the back of the fridge", back(FRIDGE)),
    (KIT, "put your gripper near the blue box", hand(BBOX)),
    (KIT, "move your hand to the red jug", hand(JUG)),
    (KIT, "keep away from the yellow hammer", avoid(HAM)),
    (KIT, "move the base next to the white fridge", near(FRIDGE)),
    (KIT, "go at the counter", near(COUNTER)),
    (KIT, "move the robot near to the sink", near(SINK)),
    (KIT, "touch this blue box", touch(BBOX)),
    (KIT, "go to a white sink", near(SINK)),
    (KIT, "find the red jug", near(JUG)),
    (KIT, "reach the bottle near the counter with your gripper", hand(R("bottle", rel=("near", COUNTER)))),
    (KIT, "approach the red jug with your hand", hand(JUG)),
    (KIT, "depart from the counter", away(COUNTER)),
    (KIT, "flee the fridge", away(FRIDGE)),
    (KIT, "go to the hammer while keeping clear of the blue box", near(HAM) + avoid(BBOX)),
    (KIT, "touch the blue box without bumping the hammer", touch(BBOX) + mention(HAM)),
    (KIT, "move your gripper away from the red jug", hand_away(JUG)),
    (KIT, "touch red jug", touch(JUG)),
    (KIT, "face fridge", face(FRIDGE)),
    (KIT, "Navigate toward the orange table and look at the green jug.", near(COUNTER) + face(GBOT)),
    (KIT, "touch the tallest thing", touch(R(None, adj="tall"))),
    (KIT, "go to the nearest object", near(R(None, adj="nearest"))),
    (KIT, "touch the mallet with your arm", touch(HAM)),
    (KIT, "run to the blue crate while staying away from the fridge and the sink",
     near(BBOX) + avoid(FRIDGE) + avoid(SINK)),
    (KIT, "go to the white basin without touching the green bottle and the refrigerator",
     near(SINK) + mention(GBOT) + mention(FRIDGE)),
    (KIT, "contact the blue package with your gripper", touch(BBOX)),
]

# lounge: purple_couch, tall_chair, short_chair, green_ball, white_ball, orange_cone, low_table
COUCH, CONE, LTABLE = R("couch"), R("cone"), R("table")
TCH, SCH = R("chair", "black"), R("chair", "red")
GB, WB = R("ball", "green"), R("ball", "white")
CASES += [
    (LOU, "go to the sofa", near(COUCH)),
    (LOU, "approach the purple couch", near(COUCH)),
    (LOU, "go behind the couch", back(COUCH)),
    (LOU, "approach the front of the sofa", front(COUCH)),
    (LOU, "go to the chair behind the couch", near(R("chair", rel=("back", COUCH)))),
    (LOU, "face the chair that is behind the sofa", face(R("chair", rel=("back", COUCH)))),
    (LOU, "touch the ball in front of the couch", touch(R("ball", rel=("front", COUCH)))),
    (LOU, "go to the ball which is to the left of the couch", near(R("ball", rel=("left", COUCH)))),
    (LOU, "approach the taller chair", near(R("chair", adj="tall"))),
    (LOU, "go to the shorter seat", near(R("chair", adj="short"))),
    (LOU, "touch the short chair", touch(R("chair", adj="short"))),
    (LOU, "go to the tall chair", near(R("chair", adj="tall"))),
    (LOU, "face the nearest ball", face(R("ball", adj="nearest"))),
    (LOU, "go to the farthest ball", near(R("ball", adj="farthest"))),
    (LOU, "touch the smaller ball", touch(R("ball", adj="small"))),
    (LOU, "go to the bigger ball", near(R("ball", adj="big"))),
    (LOU, "touch the little ball", touch(R("ball", adj="small"))),
    (LOU, "go to the large ball", near(R("ball", adj="big"))),
    (LOU, "steer toward the orange pylon", near(CONE)),
    (LOU, "keep clear of the cone", avoid(CONE)),
    (LOU, "go to the white table while staying away from the couch", near(LTABLE) + avoid(COUCH)),
    (LOU, "go to the red chair without touching the white ball", near(SCH) + mention(WB)),
    (LOU, "look at the orange cone and the green ball", face(CONE) + face(GB)),
    (LOU, "move near the green ball and the white ball", near(GB) + near(WB)),
    (LOU, "avoid the couch, the cone and the table", avoid(COUCH) + avoid(CONE) + avoid(LTABLE)),
    (LOU, "go to the table and touch the white ball", near(LTABLE) + touch(WB)),
    (LOU, "approach the left of the couch", left(COUCH)),
    (LOU, "go to the right of the sofa", right(COUCH)),
    (LOU, "move to the back of the couch", back(COUCH)),
    (LOU, "Put your hand near the green sphere.", hand(GB)),
    (LOU, "move your arm to the white ball", hand(WB)),
    (LOU, "raise your hand to the table", hand(LTABLE)),
    (LOU, "hit the orange cone with your arm", touch(CONE)),
    (LOU, "bump the green ball", touch(GB)),
    (LOU, "stay away from the tall chair", avoid(R("chair", adj="tall"))),
    (LOU, "leave the couch", away(COUCH)),
    (LOU, "drive away from the sofa", away(COUCH)),
    (LOU, "move far from the orange cone", away(CONE)),
    (LOU, "return to the purple sofa", near(COUCH)),
    (LOU, "ride to the table", near(LTABLE)),
    (LOU, "come close to the couch while keeping away from the cone", near(COUCH) + avoid(CONE)),
    (LOU, "go to the couch while avoiding the red chair", near(COUCH) + avoid(SCH)),
    (LOU, "touch the white ball while keeping clear of the couch", touch(WB) + avoid(COUCH)),
    (LOU, "get yourself next to the tall chair", near(R("chair", adj="tall"))),
    (LOU, "move the robot behind the sofa", back(COUCH)),
    (LOU, "go to the ball in front of the couch and face the orange cone",
     near(R("ball", rel=("front", COUCH))) + face(CONE)),
    (LOU, "turn toward the tallest chair", face(R("chair", adj="tall"))),
    (LOU, "go to the biggest thing", near(R(None, adj="big"))),
    (LOU, "touch the smallest object", touch(R(None, adj="small"))),
    (LOU, "face the purple thing", face(R(None, "purple"))),
    (LOU, "turn to face the sofa", face(COUCH)),
    (LOU, "avoid cone", avoid(CONE)),
    (LOU, "Go to the sofa!", near(COUCH)),
    (LOU, "touch the ball", touch(R("ball"))),  # two balls: dropped by the generator
    (LOU, "approach that black chair without hitting the couch", near(TCH) + mention(COUCH)),
    (LOU, "go to the front of the couch while staying away from the red chair", front(COUCH) + avoid(SCH)),
]

# yard (youbot): tall_cone, short_cone, black_drum, green_tube, red_sphere, yellow_bench
TC, SC = R("cone", adj="tall"), R("cone", adj="short")
DRUM, TUBE, SPH, BENCH = R("barrel"), R("pipe"), R("ball"), R("table")
CASES += [
    (YARD, "go to the taller cone", near(TC)),
    (YARD, "go to the shorter pylon", near(SC)),
    (YARD, "touch the tall cone", touch(TC)),
    (YARD, "face the short cone", face(SC)),
    (YARD, "go to the black drum", near(DRUM)),
    (YARD, "roll to the barrel", near(DRUM)),
    (YARD, "touch the green tube", touch(TUBE)),
    (YARD, "put your gripper near the pipe", hand(TUBE)),
    (YARD, "hit the red sphere", touch(SPH)),
    (YARD, "visit the yellow bench", near(BENCH)),
    (YARD, "go to the cone near the drum", near(R("cone", rel=("near", DRUM)))),
    (YARD, "touch the pylon to the right of the barrel", touch(R("cone", rel=("right", DRUM)))),
    (YARD, "face the cone far from the drum", face(R("cone", rel=("far", DRUM)))),
    (YARD, "go to the nearest cone", near(R("cone", adj="nearest"))),
    (YARD, "approach the farthest cone", near(R("cone", adj="farthest"))),
    (YARD, "go to the bench while staying away from the drum", near(BENCH) + avoid(DRUM)),
    (YARD, "move to the red ball without touching the short cone", near(SPH) + mention(SC)),
    (YARD, "touch the tube and the sphere", touch(TUBE) + touch(SPH)),
    (YARD, "go to the drum and face the yellow bench", near(DRUM) + face(BENCH)),
    (YARD, "approach the back of the barrel", back(DRUM)),
    (YARD, "go to the left of the bench", left(BENCH)),
    (YARD, "move in front of the yellow bench", front(BENCH)),
    (YARD, "stay away from the tall cone and the black drum", avoid(TC) + avoid(DRUM)),
    (YARD, "get close to the green pipe", near(TUBE)),
    (YARD, "bring your gripper to the red sphere", hand(SPH)),
    (YARD, "Look at the Drum!", face(DRUM)),
    (YARD, "leave the short cone", away(SC)),
    (YARD, "go far from the drum", away(DRUM)),
    (YARD, "poke the black barrel with the gripper", touch(DRUM)),
    (YARD, "move your hand near the tube", hand(TUBE)),
    (YARD, "approach the bench and avoid the tall cone", near(BENCH) + avoid(TC)),
    (YARD, "Drive towards the yellow bench, and look at the green tube.", near(BENCH) + face(TUBE)),
    (YARD, "go to the orange cone which is near the drum", near(R("cone", "orange", rel=("near", DRUM)))),
    (YARD, "go to the bigger cone", near(R("cone", adj="big"))),  # equal footprints: dropped
    (YARD, "keep clear of the red sphere", avoid(SPH)),
    (YARD, "move the robot to the right of the drum", right(DRUM)),
    (YARD, "get yourself behind the yellow bench", back(BENCH)),
    (YARD, "tap the sphere with your hand", touch(SPH)),
    (YARD, "travel beside the green tube while keeping away from the short cone", near(TUBE) + avoid(SC)),
    (YARD, "go to the tall pylon without bumping the barrel", near(TC) + mention(DRUM)),
    (YARD, "reach the pipe", near(TUBE)),
    (YARD, "vacate the bench", away(BENCH)),
]

# depot: red_crate_s, red_crate_m, blue_crate, green_block, big_bench, small_desk, yellow_drum, purple_pipe
RS, RM = R("box", "red", "small"), R("box", "red", "big")
BC, GBL = R("box", "blue"), R("box", "green")
BB, SD = R("table", adj="big"), R("table", adj="small")
YD, PP = R("barrel"), R("pipe")
CASES += [
    (DEP, "go to the small red box", near(RS)),
    (DEP, "touch the big red crate", touch(RM)),
    (DEP, "approach the bigger red box", near(RM)),
    (DEP, "go to the smaller red crate", near(RS)),
    (DEP, "face the biggest box", face(R("box", adj="big"))),
    (DEP, "go to the smallest crate", near(R("box", adj="small"))),
    (DEP, "touch the tallest box", touch(R("box", adj="tall"))),
    (DEP, "go to the shortest box", near(R("box", adj="short"))),
    (DEP, "move to the nearest box", near(R("box", adj="nearest"))),
    (DEP, "go to the farthest crate", near(R("box", adj="farthest"))),
    (DEP, "go to the big table", near(BB)),
    (DEP, "approach the small table", near(SD)),
    (DEP, "face the larger desk", face(BB)),
    (DEP, "go to the taller table", near(R("table", adj="tall"))),
    (DEP, "touch the green block", touch(GBL)),
    (DEP, "go to the blue carton", near(BC)),
    (DEP, "go to the box near the big bench", near(R("box", rel=("near", BB)))),
    (DEP, "face the crate that is behind the big bench", face(R("box", rel=("back", BB)))),
    (DEP, "touch the red box which is to the right of the white bench",
     touch(R("box", "red", rel=("right", R("table", "white"))))),
    (DEP, "go to the biggest red box", near(R("box", "red", "big"))),
    (DEP, "go to the yellow drum while staying away from the blue crate", near(YD) + avoid(BC)),
    (DEP, "touch the purple tube without touching the black desk", touch(PP) + mention(SD)),
    (DEP, "go to the black desk without hitting the purple pipe", near(SD) + mention(PP)),
    (DEP, "go near the small red box, the green block and the yellow drum", near(RS) + near(GBL) + near(YD)),
    (DEP, "avoid the blue crate and the big table", avoid(BC) + avoid(BB)),
    (DEP, "go to the big bench, face the green block and avoid the drum", near(BB) + face(GBL) + avoid(YD)),
    (DEP, "touch the green block and go to the yellow drum", touch(GBL) + near(YD)),
    (DEP, "put the gripper near the small red crate", hand(RS)),
    (DEP, "hold your gripper near the big bench", hand(BB)),
    (DEP, "approach the right of the big bench", right(BB)),
    (DEP, "go to the front of the white bench", front(R("table", "white"))),
    (DEP, "move to the left of the black desk", left(SD)),
    (DEP, "go behind the yellow drum", back(YD)),
    (DEP, "get yourself close to the purple pipe", near(PP)),
    (DEP, "move the base to the blue crate", near(BC)),
    (DEP, "keep clear of the yellow barrel", avoid(YD)),
    (DEP, "flee the purple pipe", away(PP)),
    (DEP, "vacate the black desk", away(SD)),
    (DEP, "exit the big bench", away(BB)),
    (DEP, "depart from the green block", away(GBL)),
    (DEP, "go to the biggest thing", near(R(None, adj="big"))),
    (DEP, "touch the yellow object", touch(R(None, "yellow"))),
    (DEP, "face the purple item", face(R(None, "purple"))),
    (DEP, "touch a green cube", touch(GBL)),
    (DEP, "go to this yellow drum", near(YD)),
    (DEP, "go to that big bench", near(BB)),
    (DEP, "approach the smallest red crate with your hand", hand(R("box", "red", "small"))),
    (DEP, "contact the big red crate with your gripper", touch(RM)),
    (DEP, "move your gripper to the tallest crate", hand(R("box", adj="tall"))),
    (DEP, "move to the nearest table while keeping away from the small red crate",
     near(R("table", adj="nearest")) + avoid(RS)),
    (DEP, "TOUCH THE GREEN BLOCK.", touch(GBL)),
    (DEP, "Face the drum, and go to the white bench.", face(YD) + near(R("table", "white"))),
    (DEP, "go to the red crate", near(R("box", "red"))),  # two red crates: dropped
    (DEP, "go to the nearest object", near(R(None, adj="nearest"))),  # 4 cm margin: dropped
    (DEP, "go to yellow drum", near(YD)),
    (DEP, "approach the crate which is near the big bench while avoiding the blue crate",
     near(R("box", rel=("near", BB))) + avoid(BC)),
    (DEP, "move close to the blue block with your hand", hand(BC)),
    (DEP, "look at the smallest table", face(SD)),
    (DEP, "head to the shortest thing", near(R(None, adj="short"))),
    (DEP, "drive beside the biggest crate without touching the yellow drum", near(R("box", adj="big")) + mention(YD)),
]


# harder wordings: preposed adjuncts, "its", odd-but-SPEC prepositions, nesting, spacing, mixed parts
CASES += [
    (LOU, "While staying away from the cone, go to the sofa.", near(COUCH) + avoid(CONE)),
    (KIT, "Without touching the fridge, go to the sink.", near(SINK) + mention(FRIDGE)),
    (LAB, "put its gripper near the green ball", hand(GBALL)),
    (YARD, "move its arm to the red sphere", hand(SPH)),
    (KIT, "move your base to the left of the sink", left(SINK)),
    (LAB, "hold the gripper near the blue cube", hand(BLUE)),
    (DEP, "place the arm near the green block", hand(GBL)),
    (LOU, "bring yourself to the couch", near(COUCH)),
    (KIT, "raise your arm to the counter", hand(COUNTER)),
    (YARD, "touch the bench with its hand", touch(BENCH)),
    (LAB, "reach the yellow chair with the arm", hand(YCH)),
    (DEP, "approach the green block with the hand", hand(GBL)),
    (LOU, "turn towards the white ball", face(WB)),
    (LAB, "Go To The Blue Cube", near(BLUE)),
    (LOU, "  go to   the sofa  ", near(COUCH)),
    (LOU, "go to the sofa, while staying away from the cone.", near(COUCH) + avoid(CONE)),
    (LAB, "walk to the black chair", near(BCH)),
    (YARD, "run to the yellow bench", near(BENCH)),
    (KIT, "head to the fridge", near(FRIDGE)),
    (LOU, "come to the green ball", near(GB)),
    (DEP, "get to the black desk", near(SD)),
    (YARD, "move toward the black drum", near(DRUM)),
    (LAB, "drive near the big red box", near(BRB)),
    (KIT, "proceed beside the orange counter", near(COUNTER)),
    (LOU, "come by the white table", near(LTABLE)),
    (YARD, "go close to the short cone", near(SC)),
    (DEP, "go next to the purple pipe", near(PP)),
    (KIT, "approach to the sink", near(SINK)),
    (LAB, "approach near the white table", near(TABLE)),
    (YARD, "approach toward the tall cone", near(TC)),
    (DEP, "approach to the front of the big bench", front(BB)),
    (LOU, "get away from the orange cone", away(CONE)),
    (LAB, "run away from the black chair", away(BCH)),
    (KIT, "walk far from the fridge", away(FRIDGE)),
    (YARD, "navigate away from the green tube", away(TUBE)),
    (DEP, "head away from the yellow drum", away(YD)),
    (LOU, "stay away from the cone and go to the white ball", avoid(CONE) + near(WB)),
    (KIT, "touch the red jug and the blue box with your hand", touch(JUG) + touch(BBOX)),
    (LOU, "go near the biggest chair and the ball in front of the couch",
     near(R("chair", adj="big")) + near(R("ball", rel=("front", COUCH)))),
    (LAB, "go to the table and face the green ball while staying away from the black chair",
     near(TABLE) + face(GBALL) + avoid(BCH)),
    (LAB, "go to the left of the red box near the table", left(R("box", "red", rel=("near", TABLE)))),
    (LAB, "touch the biggest box near the table", touch(R("box", adj="big", rel=("near", TABLE)))),
    (DEP, "go to the black table with your base", near(SD)),
    (LOU, "move yourself away from the cone", away(CONE)),
    (LOU, "move your hand far from the green ball", hand_away(GB)),
    (LAB, "go to the box that is to the left of the white desk", near(R("box", rel=("left", TABLE)))),
    (LAB, "touch the red cube which is behind the table", touch(R("box", "red", rel=("back", TABLE)))),
    (LOU, "go to the chair which is behind the couch", near(R("chair", rel=("back", COUCH)))),
    (LOU, "face the seat that is near the sofa", face(R("chair", rel=("near", COUCH)))),
    (LOU, "touch the ball that is near the sofa", touch(R("ball", rel=("near", COUCH)))),
    (LOU, "go to the ball far from the couch", near(R("ball", rel=("far", COUCH)))),
    (LOU, "approach the ball that is to the left of the sofa", near(R("ball", rel=("left", COUCH)))),
    (KIT, "go to the jug which is behind the counter", near(R("bottle", rel=("back", COUNTER)))),
    (YARD, "face the pylon that is behind the drum", face(R("cone", rel=("back", DRUM)))),
    (DEP, "touch the crate to the right of the big bench", touch(R("box", rel=("right", BB)))),
    (LAB, "move to the front of the white table", front(TABLE)),
    (LAB, "go to the back of the yellow chair", back(YCH)),
    (KIT, "drive in front of the orange counter", front(COUNTER)),
    (YARD, "go to the right of the yellow bench", right(BENCH)),
    (DEP, "move behind the black desk", back(SD)),
    (LOU, "approach the back of the red chair", back(SCH)),
    (KIT, "approach the right of the refrigerator", right(FRIDGE)),
    (YARD, "approach the left of the drum", left(DRUM)),
    (DEP, "approach the front of the yellow barrel", front(YD)),
    (LAB, "keep away from the green ball and the yellow chair", avoid(GBALL) + avoid(YCH)),
    (KIT, "keep clear of the blue box, the hammer and the green bottle", avoid(BBOX) + avoid(HAM) + avoid(GBOT)),
    (YARD, "avoid the black drum", avoid(DRUM)),
    (DEP, "stay away from the purple pipe", avoid(PP)),
    (LOU, "leave the couch and the white table", away(COUCH) + away(LTABLE)),
    (KIT, "face the sink and touch the green bottle", face(SINK) + touch(GBOT)),
    (YARD, "go to the drum, touch the tall cone and face the bench", near(DRUM) + touch(TC) + face(BENCH)),
    (DEP, "touch the small red crate while keeping clear of the blue crate", touch(RS) + avoid(BC)),
    (LAB, "touch the blue cube without hitting the small red box", touch(BLUE) + mention(SRB)),
    (KIT, "put your hand near the hammer without bumping the blue box", hand(HAM) + mention(BBOX)),
    (YARD, "go to the sphere while avoiding the short cone", near(SPH) + avoid(SC)),
    (DEP, "go to the green block while avoiding the blue crate and the small red crate",
     near(GBL) + avoid(BC) + avoid(RS)),
    (LOU, "face the orange cone without touching the green ball", face(CONE) + mention(GB)),
    (KIT, "look at the blue box while keeping away from the hammer", face(BBOX) + avoid(HAM)),
    (LAB, "point at the black chair", face(BCH)),
    (YARD, "turn to the red sphere", face(SPH)),
    (DEP, "turn toward the big red box", face(RM)),
    (LOU, "look at the taller chair", face(R("chair", adj="tall"))),
    (KIT, "tap the green jug", touch(GBOT)),
    (YARD, "contact the yellow bench", touch(BENCH)),
    (DEP, "hit the purple pipe with your gripper", touch(PP)),
    (LOU, "poke the white ball", touch(WB)),
    (KIT, "bump the sink", touch(SINK)),
]

# put-verbs with a base part; superlatives over a relational NP (SPEC: superlatives apply after narrowing)
CASES += [
    (LOU, "bring the robot to the couch", near(COUCH)),
    (LOU, "put the base near the cone", near(CONE)),
    (LOU, "place yourself near the cone", near(CONE)),
    (LOU, "bring your base to the white table", near(LTABLE)),
    (LOU, "move the robot away from the cone", away(CONE)),
    (LOU, "get yourself away from the couch", away(COUCH)),
    (LOU, "go to an orange cone", near(CONE)),
    (LOU, "go to the sofa, the cone, and the white ball", near(COUCH) + near(CONE) + near(WB)),
    (LOU, "go to the sofa and the cone and the white ball", near(COUCH) + near(CONE) + near(WB)),
    (LOU, "approach the front of the chair behind the couch", front(R("chair", rel=("back", COUCH)))),
    (LOU, "go to the left of the ball which is in front of the couch", left(R("ball", rel=("front", COUCH)))),
    (LOU, "move near the couch and the cone while staying away from the red chair and without touching "
          "the white table", near(COUCH) + near(CONE) + avoid(SCH) + mention(LTABLE)),
    (LOU, "go to the taller chair while staying away from the shorter chair",
     near(R("chair", adj="tall")) + avoid(R("chair", adj="short"))),
    (LOU, "place your gripper near the green ball", hand(GB)),
    (LOU, "put your arm near the cone", hand(CONE)),
    (LOU, "bring the hand to the white ball", hand(WB)),
    (LOU, "hold its hand near the table", hand(LTABLE)),
    (LAB, "go to the biggest box near the table", near(R("box", adj="big", rel=("near", TABLE)))),
    (LAB, "face the biggest red box near the table", face(R("box", "red", "big", rel=("near", TABLE)))),
    (LAB, "go to the tallest box near the table", near(R("box", adj="tall", rel=("near", TABLE)))),
    (LAB, "go to the farthest box near the table", near(R("box", adj="farthest", rel=("near", TABLE)))),
    (LAB, "go to the biggest box that is near the table", near(R("box", adj="big", rel=("near", TABLE)))),
    (LAB, "go to the smallest box near the table", near(R("box", adj="small", rel=("near", TABLE)))),
    (LAB, "go to the nearest box near the table", near(R("box", adj="nearest", rel=("near", TABLE)))),
    (LAB, "touch the box in front of the table", touch(R("box", rel=("front", TABLE)))),
    (LAB, "go to the green crate", near(R("box", "green"))),
    (LAB, "go to the box near the table", near(R("box", rel=("near", TABLE)))),  # two boxes near: dropped
    (KIT, "touch the tallest bottle near the counter", touch(R("bottle", adj="tall", rel=("near", COUNTER)))),
    (YARD, "go to the shortest cone near the drum", near(R("cone", adj="short", rel=("near", DRUM)))),
    (DEP, "touch the biggest crate near the big bench", touch(R("box", adj="big", rel=("near", BB)))),
    (LAB, "go to the bigger box near the table", near(R("box", adj="big", rel=("near", TABLE)))),
    (LAB, "go to the ball with your hand", hand(GBALL)),
    (LAB, "find the green ball with your gripper", hand(GBALL)),
    (LAB, "go to the nearest red box", near(R("box", "red", "nearest"))),
    (LAB, "touch the farthest green thing", touch(R(None, "green", "farthest"))),
    (LAB, "go to the closest thing", near(R(None, adj="nearest"))),
    (LAB, "face the furthest object", face(R(None, adj="farthest"))),
    (LAB, "touch the red box which is behind the table with your hand",
     touch(R("box", "red", rel=("back", TABLE)))),
    (LAB, "go to the larger red crate", near(BRB)),
    (KIT, "touch the red thing", touch(R(None, "red"))),
    (KIT, "touch the red jug with your gripper while staying away from the fridge", touch(JUG) + avoid(FRIDGE)),
    (KIT, "Approach The Sink, And Touch The Blue Box.", near(SINK) + touch(BBOX)),
    (DEP, "put your hand by the green block", hand(GBL)),
    (DEP, "hold your gripper beside the yellow drum", hand(YD)),
    (DEP, "place your hand next to the purple pipe", hand(PP)),
    (DEP, "raise your arm close to the big bench", hand(BB)),
    (DEP, "bring your gripper toward the blue crate", hand(BC)),
    (DEP, "put the gripper at the small red crate", hand(RS)),
    (DEP, "move yourself to the green block", near(GBL)),
    (DEP, "get the robot to the yellow drum", near(YD)),
    (DEP, "drive the robot to the yellow drum", near(YD)),
    (DEP, "move the robot next to the big bench and face the green block", near(BB) + face(GBL)),
    (DEP, "go to the smaller table without touching the bigger red crate", near(SD) + mention(RM)),
    (DEP, "go to the white bench, while avoiding the yellow drum, without touching the blue crate",
     near(R("table", "white")) + avoid(YD) + mention(BC)),
]


def build():
    scenes: dict[str, WorldModel] = {}
    lines, dropped, counts = [], [], {}
    for scene, text, items in CASES:
        if scene not in scenes:
            scenes[scene] = WorldModel.from_scene(load_scene(HERE / "scenes" / f"{scene}.yaml"))
        w = scenes[scene]
        try:
            explicit = [Constraint(rel, parent, resolve(w, r), window, expr)
                        for rel, parent, window, expr, r in items if rel is not None]
            for rel, _, _, _, r in items:
                if rel is None:
                    resolve(w, r)
        except Drop as e:
            dropped.append((scene, text, str(e)))
            continue
        counts[scene] = counts.get(scene, 0) + 1
        full = with_implicit_constraints(explicit, w.names)
        lines.append({"id": f"{scene.replace('_', '-')}-{counts[scene]:03d}", "scene": f"scenes/{scene}.yaml",
                      "instruction": text, "constraints": [c.to_dict() for c in full]})
    return lines, dropped


def main():
    lines, dropped = build()
    out = HERE / "probe4.jsonl"
    with open(out, "w", encoding="utf-8") as f:
        for line in lines:
            f.write(json.dumps(line) + "\n")
    print(f"wrote {len(lines)} cases to {out}")
    for scene, text, why in dropped:
        print(f"dropped [{scene}] {text!r}: {why}")


if __name__ == "__main__":
    main()
