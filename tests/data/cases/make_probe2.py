"""Write tests/data/cases/probe2.jsonl: people-style instructions over the dev scenes with their SPEC section 5 sets.

Run from a checkout: `.venv/bin/python tests/data/cases/make_probe2.py` (asserts the referring expressions
against the scene geometry; implicit collision constraints via drake_dcg.symbols.with_implicit_constraints).
"""
import json, sys
from pathlib import Path
from drake_dcg.scene.schema import load_scene
from drake_dcg.symbols import Constraint, with_implicit_constraints
from drake_dcg.world import WorldModel

ROOT = Path(__file__).resolve().parent
def P(x): return [Constraint("proximity", "base", x, "terminal", "active")]
def FAR(x): return [Constraint("proximity", "base", x, "terminal", "inverted")]
def L(x): return P(x) + [Constraint("half_plane_y", "base", x, "terminal", "active")]
def R(x): return P(x) + [Constraint("half_plane_y", "base", x, "terminal", "inverted")]
def F(x): return P(x) + [Constraint("half_plane_x", "base", x, "terminal", "active")]
def B(x): return P(x) + [Constraint("half_plane_x", "base", x, "terminal", "inverted")]
def O(x): return [Constraint("orientation", "base", x, "terminal", "active")]
def T(x): return [Constraint("contact", "gripper", x, "terminal", "active")]
def G(x): return [Constraint("proximity", "gripper", x, "terminal", "active")]
def A(x): return [Constraint("proximity", "base", x, "path", "inverted")]
def NONE(x=None): return []

W, K, LV, RL, SZ, Y, D = ("f_warehouse", "f_kitchen", "f_living", "f_relational", "f_sizes", "f_yard", "f_dynamic")
CASES = [
    # leave verbs + from
    (W, "Flee from the yellow chair.", FAR("yellow_chair")),
    (K, "depart from the table", FAR("table_1")),
    (K, "exit from the sink", FAR("sink_1")),
    (Y, "depart from the green cone while avoiding the white ball", FAR("green_cone") + A("white_ball")),
    (K, "flee from the barrel and go to the sink", FAR("barrel_1") + P("sink_1")),
    # PP conjunction
    (W, "go to the red box and to the green box", P("red_box") + P("green_box")),
    (LV, "go near the couch and near the table", P("blue_couch") + P("table_1")),
    (Y, "drive to the orange cone and to the yellow pipe", P("orange_cone") + P("yellow_pipe")),
    (K, "go near the fridge, near the sink and near the table", P("fridge_1") + P("sink_1") + P("table_1")),
    (LV, "move close to the green chair and to the couch", P("green_chair") + P("blue_couch")),
    (RL, "go to the left of the table and behind the chair", L("table_1") + B("chair_1")),
    (W, "go to the red box and to the blue crate and face the chair", P("red_box") + P("blue_crate") + O("yellow_chair")),
    # go back / return
    (K, "go back to the fridge", P("fridge_1")),
    (K, "Go back to the sink and face the fridge.", P("sink_1") + O("fridge_1")),
    (W, "head back to the yellow chair", P("yellow_chair")),
    (LV, "come back to the table", P("table_1")),
    (Y, "return to the white ball", P("white_ball")),
    (Y, "move back toward the red barrel", P("red_barrel")),
    # toward / near / close
    (Y, "move toward the green cone", P("green_cone")),
    (Y, "steer towards the yellow tube", P("yellow_pipe")),
    (LV, "get near the blue chair", P("blue_chair")),
    (K, "come close to the barrel", P("barrel_1")),
    (LV, "go beside the sofa without touching the blue chair", P("blue_couch")),
    # robot parts
    (W, "go to the red box with your base", P("red_box")),
    (K, "move your arm to the table", G("table_1")),
    (W, "put the gripper near the green box", G("green_box")),
    (W, "touch the red box with the gripper", T("red_box")),
    (RL, "touch the blue box with your hand", T("blue_box")),
    (W, "hit the blue crate with your gripper", T("blue_crate")),
    (K, "reach the sink with your hand", G("sink_1")),
    (LV, "place your hand next to the blue chair", G("blue_chair")),
    (W, "bring your gripper close to the blue crate", G("blue_crate")),
    (W, "move the robot to the yellow chair", P("yellow_chair")),
    (SZ, "touch the small box with your hand", T("small_box")),
    # facing
    (LV, "face towards the green chair", O("green_chair")),
    (LV, "turn toward the couch", O("blue_couch")),
    (LV, "point at the green seat", O("green_chair")),
    (W, "look at the red box and the yellow chair", O("red_box") + O("yellow_chair")),
    (K, "travel to the counter and look at the basin", P("table_1") + O("sink_1")),
    # sides
    (W, "drive to the right of the blue crate", R("blue_crate")),
    (RL, "go to the left of the white table", L("table_1")),
    (RL, "go behind the black chair", B("chair_1")),
    (LV, "drive in front of the couch", F("blue_couch")),
    (LV, "approach the back of the blue chair", B("blue_chair")),
    (W, "proceed to the front of the blue crate", F("blue_crate")),
    # away
    (Y, "go far away from the orange cone", FAR("orange_cone")),
    (Y, "head away from the red barrel and face the white ball", FAR("red_barrel") + O("white_ball")),
    (Y, "stay clear of the red barrel", A("red_barrel")),
    (Y, "go to the yellow pipe while keeping away from the green cone", P("yellow_pipe") + A("green_cone")),
    (K, "move next to the refrigerator while staying away from the blue drum", P("fridge_1") + A("barrel_1")),
    (K, "go near the table while avoiding the sink and the barrel", P("table_1") + A("sink_1") + A("barrel_1")),
    (K, "approach the fridge without touching the barrel", P("fridge_1")),
    # referring expressions
    (RL, "approach the box which is near the table", P("red_box_a")),
    (RL, "go to the red box that is near the chair and face the table", P("red_box_b") + O("table_1")),
    (RL, "go to the red box which is next to the table", P("red_box_a")),
    (RL, "go to the red box by the chair", P("red_box_b")),
    (RL, "go to the nearest red box", P("red_box_b")),
    (RL, "approach the farthest box", P("red_box_a")),
    (SZ, "go to the biggest box and touch the smallest box", P("big_box") + T("small_box")),
    (SZ, "go near the tallest box", P("big_box")),
    (SZ, "visit the big orange box", P("big_box")),
    (SZ, "go to the biggest box while avoiding the purple ball", P("big_box") + A("purple_ball")),
    # politeness, vocatives, case, punctuation
    (W, "Please go to the green box.", P("green_box")),
    (W, "Robot, go to the blue crate.", P("blue_crate")),
    (W, "Robot, touch the green box!", T("green_box")),
    (Y, "Go To The Orange Cone", P("orange_cone")),
    (LV, "Go to the table, please.", P("table_1")),
    (Y, "Kindly move to the white ball.", P("white_ball")),
    (K, "robot, please go to the white fridge", P("fridge_1")),
    # dynamic scene
    (D, "go to the green box", P("green_box")),
    (D, "face the red box and go near the green box", O("red_box") + P("green_box")),
    (D, "drive to the blue box without touching the red box", P("blue_box")),
    # second batch: more people-style phrasings
    (W, "turn to face the yellow chair", O("yellow_chair")),
    (W, "go to the green box, avoiding the yellow chair", P("green_box") + A("yellow_chair")),
    (W, "While avoiding the chair, go to the red box.", P("red_box") + A("yellow_chair")),
    (W, "go to the red box, face the yellow chair", P("red_box") + O("yellow_chair")),
    (W, "get away from the green box", FAR("green_box")),
    (W, "move your hand to the red box while staying away from the chair", G("red_box") + A("yellow_chair")),
    (W, "put your gripper next to the blue crate without touching the red box", G("blue_crate")),
    (W, "tap the green box with your hand", T("green_box")),
    (W, "go near the blue crate and touch the red box", P("blue_crate") + T("red_box")),
    (W, "poke the red package", T("red_box")),
    (K, "go to the fridge and to the sink while avoiding the barrel", P("fridge_1") + P("sink_1") + A("barrel_1")),
    (K, "come back to the fridge without touching the table", P("fridge_1")),
    (K, "please turn towards the white sink", O("sink_1")),
    (K, "Robot, leave the table and face the fridge.", FAR("table_1") + O("fridge_1")),
    (K, "go near the black table, avoiding the blue barrel", P("table_1") + A("barrel_1")),
    (K, "approach the refrigerator with your hand", G("fridge_1")),
    (K, "Touch the blue drum.", T("barrel_1")),
    (K, "go to the front of the fridge", F("fridge_1")),
    (LV, "go to the blue chair and to the green chair", P("blue_chair") + P("green_chair")),
    (LV, "go back to the couch and look at the table", P("blue_couch") + O("table_1")),
    (LV, "move to the left of the couch", L("blue_couch")),
    (LV, "stay away from the blue chair and go to the table", A("blue_chair") + P("table_1")),
    (LV, "drive behind the sofa", B("blue_couch")),
    (LV, "face the blue seat", O("blue_chair")),
    (LV, "hit the green chair with your gripper", T("green_chair")),
    (RL, "touch the red box next to the table", T("red_box_a")),
    (RL, "go to the red box by the black chair and face the white table", P("red_box_b") + O("table_1")),
    (RL, "approach the red crate which is near the chair", P("red_box_b")),
    (RL, "look at the red box that is near the table", O("red_box_a")),
    (RL, "go to the white table while staying away from the chair", P("table_1") + A("chair_1")),
    (RL, "go to the farthest red box", P("red_box_a")),
    (SZ, "go to the smallest box", P("small_box")),
    (SZ, "touch the largest box with your hand", T("big_box")),
    (SZ, "go near the little box and face the big box", P("small_box") + O("big_box")),
    (SZ, "go to the farthest box", P("big_box")),
    (SZ, "face the purple ball", O("purple_ball")),
    (Y, "go to the white ball and to the green cone", P("white_ball") + P("green_cone")),
    (Y, "turn to face the orange cone", O("orange_cone")),
    (Y, "go near the yellow pipe avoiding the orange cone", P("yellow_pipe") + A("orange_cone")),
    (Y, "leave the green cone", FAR("green_cone")),
    (Y, "return to the yellow pipe while keeping clear of the white ball", P("yellow_pipe") + A("white_ball")),
    (Y, "Roll to the ball.", P("white_ball")),
    (D, "go to the red box and face the blue box", P("red_box") + O("blue_box")),
    (D, "touch the green box", T("green_box")),
    # third batch
    (W, "go and touch the green box", T("green_box")),
    (K, "come and face the refrigerator", O("fridge_1")),
    (LV, "go right next to the green chair", P("green_chair")),
    (Y, "move right behind the red barrel", B("red_barrel")),
    (RL, "go to the red box that's near the table", P("red_box_a")),
    (LV, "head toward the back of the couch", B("blue_couch")),
    (K, "go at the front of the fridge", F("fridge_1")),
    (Y, "go to the orange cone. face the white ball.", P("orange_cone") + O("white_ball")),
    (W, "go in front of the blue crate facing the yellow chair", F("blue_crate") + O("yellow_chair")),
    (SZ, "go to the little box, staying away from the purple ball", P("small_box") + A("purple_ball")),
    (RL, "without touching the blue box, go to the black chair", P("chair_1")),
    (K, "go to the sink while staying away from the barrel and away from the table",
     P("sink_1") + A("barrel_1") + A("table_1")),
    (LV, "walk back to the green chair", P("green_chair")),
    (Y, "touch the white ball with the hand", T("white_ball")),
    (W, "put the hand next to the red box", G("red_box")),
    (K, "go towards the barrel and look towards the sink", P("barrel_1") + O("sink_1")),
    (RL, "go to red box near table", P("red_box_a")),
    (SZ, "Go to the purple ball!!", P("purple_ball")),
    (D, "go back to the red box while avoiding the green box", P("red_box") + A("green_box")),
    (LV, "move the base behind the table", B("table_1")),
    (Y, "flee from the orange cone and the red barrel", FAR("orange_cone") + FAR("red_barrel")),
    (W, "please go to the yellow seat and look at the blue crate", P("yellow_chair") + O("blue_crate")),
    # fourth batch
    (W, "keep away from the yellow chair while moving to the red box", A("yellow_chair") + P("red_box")),
    (W, "approach the green box, keeping clear of the chair", P("green_box") + A("yellow_chair")),
    (K, "go to the sink and the fridge while avoiding the table",
     P("sink_1") + P("fridge_1") + A("table_1")),
    (K, "move its gripper to the sink", G("sink_1")),
    (K, "put the robot's hand near the table", G("table_1")),
    (LV, "approach the couch with its arm", G("blue_couch")),
    (LV, "move yourself next to the table", P("table_1")),
    (LV, "move the base to the left of the blue chair", L("blue_chair")),
    (RL, "face the red box near the table", O("red_box_a")),
    (RL, "approach the red box by the chair with your hand", G("red_box_b")),
    (RL, "go to the red box which is near the chair", P("red_box_b")),
    (SZ, "go to the big box without touching the purple ball", P("big_box")),
    (SZ, "move near the small box and the big box", P("small_box") + P("big_box")),
    (SZ, "approach the tallest object", P("big_box")),
    (Y, "go away from the orange cone and the green cone", FAR("orange_cone") + FAR("green_cone")),
    (Y, "move far away from the red barrel while avoiding the white ball", FAR("red_barrel") + A("white_ball")),
    (Y, "point to the yellow pipe", O("yellow_pipe")),
    (Y, "look toward the orange cone", O("orange_cone")),
    (Y, "stay far from the green cone", A("green_cone")),
    (D, "go to the blue box and touch the red box", P("blue_box") + T("red_box")),
    (D, "contact the red box with your gripper", T("red_box")),
    (W, "go to that blue crate", P("blue_crate")),
    (W, "approach a chair", P("yellow_chair")),
    (K, "go next to the fridge and the sink", P("fridge_1") + P("sink_1")),
    (W, "go near the red box, the blue crate, the green box and the yellow chair",
     P("red_box") + P("blue_crate") + P("green_box") + P("yellow_chair")),
    (K, "Robot: go back near the barrel.", P("barrel_1")),
    # fifth batch: combinations of meanings
    (W, "go to the blue crate and leave the yellow chair", P("blue_crate") + FAR("yellow_chair")),
    (LV, "go to the front of the couch and touch the table", F("blue_couch") + T("table_1")),
    (W, "touch the red box while staying away from the chair", T("red_box") + A("yellow_chair")),
    (Y, "touch the white ball without touching the green cone", T("white_ball")),
    (RL, "leave the red box near the table", FAR("red_box_a")),
    (RL, "avoid the chair while going to the white table", A("chair_1") + P("table_1")),
    (K, "face the sink and put your gripper near the table", O("sink_1") + G("table_1")),
    (LV, "turn to the couch while avoiding the green chair", O("blue_couch") + A("green_chair")),
    (SZ, "touch the big box and the small box", T("big_box") + T("small_box")),
    (Y, "go behind the red barrel and face the orange cone", B("red_barrel") + O("orange_cone")),
    (D, "go near the green box and stay away from the blue box", P("green_box") + A("blue_box")),
    (K, "go to the left of the table while staying away from the barrel", L("table_1") + A("barrel_1")),
    (RL, "go in front of the white table without touching the blue box", F("table_1")),
    (W, "reach the green box with your gripper and face the chair", G("green_box") + O("yellow_chair")),
    (LV, "approach the right of the couch", R("blue_couch")),
    (Y, "go close to the pipe and the white ball", P("yellow_pipe") + P("white_ball")),
    (K, "turn your base toward the table", O("table_1")),
    (LV, "turn the robot to the green chair", O("green_chair")),
    (LV, "go to the table with your gripper", G("table_1")),
    (K, "move near the sink with your hand", G("sink_1")),
    (W, "go to the yellow chair and touch the green box with your hand", P("yellow_chair") + T("green_box")),
    (Y, "go back to the orange cone, avoiding the red barrel and the white ball",
     P("orange_cone") + A("red_barrel") + A("white_ball")),
    # sixth batch
    (W, "go to the left of the red box and the green box", L("red_box") + L("green_box")),
    (LV, "approach the front of the couch and the back of the table", F("blue_couch") + B("table_1")),
    (Y, "go back behind the red barrel while avoiding the white ball", B("red_barrel") + A("white_ball")),
    (K, "go and face the sink", O("sink_1")),
    (K, "turn to face the fridge and go to the sink", O("fridge_1") + P("sink_1")),
    (RL, "go to the nearest box", P("blue_box")),
    (W, "put your gripper near the red box and the green box", G("red_box") + G("green_box")),
    (W, "touch the red box and the green box with your hand", T("red_box") + T("green_box")),
    (LV, "leave the couch and the table", FAR("blue_couch") + FAR("table_1")),
    (LV, "go to the blue chair while staying away from the couch and the table",
     P("blue_chair") + A("blue_couch") + A("table_1")),
    (Y, "go to the pipe, face the orange cone and touch the ball", P("yellow_pipe") + O("orange_cone") + T("white_ball")),
]

def main(out):
    scenes = {}
    lines = []
    for i, (scene, text, cs) in enumerate(CASES, 1):
        path = f"scenes/{scene}.yaml"
        if path not in scenes:
            scenes[path] = WorldModel.from_scene(load_scene(ROOT / path))
        world = scenes[path]
        for c in cs:
            assert c.child in world.names, (text, c)
        full = with_implicit_constraints(cs, world.names)
        lines.append(json.dumps({"id": f"probe2-{i:02d}", "scene": path, "instruction": text,
                                 "constraints": [c.to_dict() for c in full]}))
    # referring-expression checks from the geometry (SPEC section 5)
    rl = scenes["scenes/f_relational.yaml"]
    assert rl.relation_between("near", "red_box_a", "table_1") and not rl.relation_between("near", "red_box_b", "table_1")
    assert not rl.relation_between("near", "blue_box", "table_1")
    assert rl.relation_between("near", "red_box_b", "chair_1") and not rl.relation_between("near", "red_box_a", "chair_1")
    assert rl.extreme(["red_box_a", "red_box_b"], "distance", "min") == ("red_box_b",)
    assert rl.extreme(["red_box_a", "red_box_b", "blue_box"], "distance", "max") == ("red_box_a",)
    sz = scenes["scenes/f_sizes.yaml"]
    boxes = ["big_box", "small_box", "mid_box"]
    assert sz.extreme(boxes, "area", "max") == ("big_box",) and sz.extreme(boxes, "area", "min") == ("small_box",)
    assert sz.extreme(boxes, "height", "max") == ("big_box",)
    assert sz.extreme(boxes, "distance", "max") == ("big_box",)
    assert rl.extreme(["red_box_a", "red_box_b"], "distance", "max") == ("red_box_a",)
    assert rl.extreme(["red_box_a", "red_box_b", "blue_box"], "distance", "min") == ("blue_box",)
    Path(out).write_text("\n".join(lines) + "\n", encoding="utf-8")
    print(len(lines), "cases ->", out)

main(sys.argv[1] if len(sys.argv) > 1 else ROOT / "probe2.jsonl")
