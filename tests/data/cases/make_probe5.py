"""Write probe5.jsonl: 30 round-2 instructions in people's style (SPEC 8.1 distances, 8.4 wording).

Written by the `wording` helper before reading the round-2 development cases, as a first
measure of where the product stands. Each expected set is SPEC's rule applied by hand
(section 5 / 8.1 / 8.4 meanings); referents of the robot-relative and landmark phrases
were checked against the scene geometry (bearings and footprint distances in comments).
Run: .venv/bin/python tests/data/cases/make_probe5.py
"""
from __future__ import annotations

import json
from pathlib import Path

from drake_dcg.scene.schema import load_scene
from drake_dcg.symbols import Constraint, with_implicit_constraints

HERE = Path(__file__).resolve().parent

T, P, A, I = "terminal", "path", "active", "inverted"


def c(rel, parent, child, window=T, expr=A, distance=None):
    return Constraint(rel, parent, child, window, expr, distance)


def near(x, **kw): return [c("proximity", "base", x, **kw)]


CASES = [
    # scene, instruction, explicit constraints
    ("r2_default", "could you please go to the red box?", near("red_box")),
    ("r2_default", "hey robot, drive over to the yellow chair", near("yellow_chair")),
    ("r2_default", "stand next to the green box please", near("green_box")),
    ("r2_default", "park beside the crate", near("blue_crate")),  # 8.4: names settle types
    ("r2_default", "go within 1 m of the red box", near("red_box", distance=1.0)),
    ("r2_default", "move about 2 meters from the yellow chair",
     near("yellow_chair", distance=2.25) + near("yellow_chair", expr=I, distance=1.75)),
    ("r2_default", "go to the red box while staying at least 1.5 m from the yellow chair",
     near("red_box") + near("yellow_chair", window=P, expr=I, distance=1.5)),
    ("r2_default", "face away from the yellow chair", [c("orientation", "base", "yellow_chair", expr=I)]),
    ("r2_default", "turn your back to the green box", [c("orientation", "base", "green_box", expr=I)]),
    ("r2_default", "go to the red box and touch it", near("red_box") + [c("contact", "gripper", "red_box")]),
    ("r2_default", "touch the blue crate with your base", [c("contact", "robot", "blue_crate")]),
    ("r2_default", "go to the red box while staying near the blue crate",
     near("red_box") + near("blue_crate", window=P)),
    ("r2_default", "go to the red box but don't go near the yellow chair",
     near("red_box") + near("yellow_chair", window=P, expr=I)),
    ("r2_default", "walk to the green box, avoiding the blue crate",
     near("green_box") + near("blue_crate", window=P, expr=I)),
    ("r2_default", "reach for the red box", [c("proximity", "gripper", "red_box")]),
    ("r2_default", "put your hand on the green box", [c("contact", "gripper", "green_box")]),
    ("r2_default", "get to the left side of the yellow chair",
     near("yellow_chair") + [c("half_plane_y", "base", "yellow_chair")]),
    ("r2_default", "wait by the green box", near("green_box")),
    # bearings from the robot at (0, 0, 0): red_box 26.6 deg (left), blue_crate -5.7, green_box -74.7 (right)
    ("r2_default", "touch the box on your right", [c("contact", "gripper", "green_box")]),
    ("r2_default", "drive to the blue crate, keep 2 m away from the green box",
     near("blue_crate") + near("green_box", window=P, expr=I, distance=2.0)),
    # living: small_box 3.29 m from blue_couch's footprint, big_box 4.5 m
    ("r2_living", "go to the box nearest the couch", near("small_box")),
    # living, robot at (0, -2.5) facing +y: white_chair bearing 30.7 deg (left), white_chair_2 -37.7 (right)
    ("r2_living", "go to the white chair on your left", near("white_chair")),
    ("r2_living", "go near the red ball please, thanks!", near("red_ball")),
    ("p4_lounge", "go to the taller of the two chairs", near("tall_chair")),
    ("r2_yard", "avoid the cones and go to the blue barrel",
     near("orange_cone", window=P, expr=I) + near("orange_cone_2", window=P, expr=I) + near("blue_barrel")),
    ("r2_kitchen", "go to sink", near("white_sink")),
    ("r2_kitchen", "see the green bottle? go touch it", [c("contact", "gripper", "green_bottle")]),
    ("r2_kitchen", "could you move less than 50cm from the orange table",
     near("orange_table", distance=0.5)),
    ("r2_kitchen", "I'd like you to head over to the fridge", near("white_fridge")),
    ("r2_kitchen", "ok, go stand behind the red chair",
     near("red_chair") + [c("half_plane_x", "base", "red_chair", expr=I)]),
]


def main() -> None:
    lines = []
    for i, (scene, text, explicit) in enumerate(CASES, 1):
        names = load_scene(HERE / "scenes" / f"{scene}.yaml").names
        full = with_implicit_constraints(explicit, names)
        lines.append(json.dumps({"id": f"p5-{i:02d}", "scene": f"scenes/{scene}.yaml", "instruction": text,
                                 "constraints": [x.to_dict() for x in full]}))
    (HERE / "probe5.jsonl").write_text("\n".join(lines) + "\n", encoding="utf-8")
    print(f"wrote {len(lines)} cases")


if __name__ == "__main__":
    main()
