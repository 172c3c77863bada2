"""What each object of a scene can be called (SPEC 8.4: `drake-dcg scene` says so).

For every object, the short descriptions that pick it alone in this scene, by SPEC's
rules: its type noun when no other object has that type, its colour and type, a type
synonym that is a word of its name and of no other candidate's ("the crate" for
blue_crate when the other boxes' names lack "crate"), and its robot-relative place
("the box on your left"). Longer descriptions (relations, sizes) are left to the user.
"""
from __future__ import annotations

import math

from drake_dcg.lexicon import Lexicon, load_lexicon
from drake_dcg.world import WorldModel

_SECTORS = (("in front of you", lambda b: abs(b) <= 60), ("behind you", lambda b: abs(b) >= 120),
            ("on your left", lambda b: 15 <= b <= 165), ("on your right", lambda b: -165 <= b <= -15))


def bearing(world: WorldModel, name: str) -> float:
    """Bearing of an object's centre in the robot's base frame at the start (degrees, CCW from +x)."""
    x, y, yaw = world.robot_pose
    cx, cy = world.object(name).pose[:2]
    dx, dy = cx - x, cy - y
    return math.degrees(math.atan2(-math.sin(yaw) * dx + math.cos(yaw) * dy, math.cos(yaw) * dx + math.sin(yaw) * dy))


def ways_to_call(world: WorldModel, lexicon: Lexicon | None = None) -> dict[str, list[str]]:
    """object name -> descriptions that pick it alone (most natural first; may be empty)."""
    lex = lexicon or load_lexicon()
    out: dict[str, list[str]] = {}
    for o in world.objects:
        same = [p for p in world.objects if p.type == o.type]
        words = list(lex.types[o.type].words) if o.type in lex.types else [o.type]
        names: list[str] = []
        if len(same) == 1:
            names.append(f"the {words[0]}")
        if o.color and sum(1 for p in same if p.color == o.color) == 1:
            names.append(f"the {o.color} {words[0]}")
        for w in words:
            holders = [p for p in same if w in p.name.lower().split("_")]
            if len(same) > 1 and len(holders) == 1 and holders[0].name == o.name:
                names.append(f"the {w}")
        b = bearing(world, o.name)
        for phrase, inside in _SECTORS:
            if inside(b) and sum(1 for p in same if inside(bearing(world, p.name))) == 1 and len(same) > 1:
                names.append(f"the {words[0]} {phrase}")
        out[o.name] = list(dict.fromkeys(names))
    return out
