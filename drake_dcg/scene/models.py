"""SDF text for the robots and the scene objects, cached as strings.

Parsing a file costs about 60 ms per call while parsing a cached string costs a
few ms, and a replanner rebuilds its planning plant every time the objects
move: so every model here is text built (or read) once and reused.

Object models follow SPEC section 1: origin at the centre of the footprint on
the ground, +x the object's front, sized by the scene's size (x, y, z), shaped
by the lexicon's `shape`, coloured by the lexicon's RGBA.
"""
from __future__ import annotations

import functools
import math
from pathlib import Path

from drake_dcg.lexicon import Lexicon, load_lexicon
from drake_dcg.resources import find_resource, package_url
from drake_dcg.scene.schema import ROBOTS


class ModelError(ValueError):
    """A robot or object that has no model (unknown robot, type or shape)."""


# Friction of object surfaces. Moving objects glide "like a cart on casters"
# (SPEC section 1): their geometry gets zero friction, so every contact they
# make (ground, robot, other objects) is frictionless. Static objects keep
# ordinary friction, so they stand still until pushed and stop after a push.
OBJECT_FRICTION = 0.5
OBJECT_DENSITY = 200.0  # kg/m^3: furniture-like, mostly hollow
OBJECT_MASS_RANGE = (1.0, 20.0)
TABLE_TOP_THICKNESS = 0.05
TABLE_LEG_WIDTH = 0.05

# A comfortable arm posture per robot (joint name -> position): arm folded,
# gripper pointing down just ahead of the base's front edge, fingers open
# (gripper in the base frame: mobile_manipulator about (0.41, 0, 0.79),
# youbot about (0.42, 0, 0.36)). Planners use it as the posture-cost target;
# the plants built in build.py start in it.
NOMINAL_ARM = {
    "mobile_manipulator": {
        "torso_lift": 0.15,
        "arm_joint_1": 0.0,
        "arm_joint_2": -0.2,
        "arm_joint_3": 2.2,
        "arm_joint_4": 0.0,
        "arm_joint_5": 1.0,
        "arm_joint_6": 0.0,
        "finger_left_joint": 0.04,
        "finger_right_joint": 0.04,
    },
    "youbot": {
        "arm_joint_1": 0.0,
        "arm_joint_2": 0.0,
        "arm_joint_3": 1.2,
        "arm_joint_4": 1.2,
        "arm_joint_5": 0.0,
        "finger_left_joint": 0.03,
        "finger_right_joint": 0.03,
    },
}
BASE_JOINTS = ("base_x", "base_y", "base_yaw")


def _check_robot(robot: str) -> None:
    if robot not in ROBOTS:
        raise ModelError(f"robot '{robot}': no model (known: {', '.join(ROBOTS)})")


def robot_sdf_path(robot: str) -> Path:
    """The shipped SDF file of a robot."""
    _check_robot(robot)
    return find_resource(f"robots/{robot}.sdf")


def robot_sdf_url(robot: str) -> str:
    """The robot as a `package://drake_dcg/robots/...` URL (needs register_package)."""
    _check_robot(robot)
    return package_url(f"robots/{robot}.sdf")


@functools.lru_cache(maxsize=None)
def robot_sdf_text(robot: str) -> str:
    """The robot's SDF, read once (it references no other files)."""
    return robot_sdf_path(robot).read_text(encoding="utf-8")


def nominal_positions(robot: str) -> dict[str, float]:
    """The comfortable arm posture of `robot` (joint name -> position), base joints excluded."""
    _check_robot(robot)
    return dict(NOMINAL_ARM[robot])


# -- objects -----------------------------------------------------------------

_NAME = "@@NAME@@"


def object_sdf(obj, *, frictionless: bool | None = None, lexicon: Lexicon | None = None) -> str:
    """SDF text of one scene object (`ObjectSpec` or `WorldObject`).

    The model instance and its single body are both named `obj.name`.
    `frictionless` defaults to whether the object moves (`obj.velocity`).
    """
    return _model(obj.name, [object_link_sdf(obj, frictionless=frictionless, lexicon=lexicon)])


def objects_sdf(objects, model_name: str, *, frictionless: bool | None = None,
                lexicon: Lexicon | None = None) -> str:
    """SDF text of many scene objects as the links of ONE model named `model_name`.

    Why one model: a Drake diagram's Build time grows with the cube of the
    plant's ports, and every model instance adds ports (0.03 s with 50
    instances, 1.8 s with 200, about 30 s with 400); bodies add none. Each
    link (body) is named after its object, as in `object_sdf`.
    """
    lex = lexicon or load_lexicon()
    return _model(model_name, [object_link_sdf(o, frictionless=frictionless, lexicon=lex) for o in objects])


def object_link_sdf(obj, *, frictionless: bool | None = None, lexicon: Lexicon | None = None) -> str:
    """The SDF <link> of one scene object (its body, named `obj.name`), for `object_sdf` / `objects_sdf`."""
    lex = lexicon or load_lexicon()
    if obj.type not in lex.types:
        raise ModelError(f"object '{obj.name}': unknown type '{obj.type}' (known: {', '.join(lex.types)})")
    if obj.color is not None and obj.color not in lex.colors:
        raise ModelError(f"object '{obj.name}': unknown colour '{obj.color}'")
    if frictionless is None:
        frictionless = tuple(getattr(obj, "velocity", (0.0, 0.0))) != (0.0, 0.0)
    rgba = lex.colors[obj.color] if obj.color is not None else (0.6, 0.6, 0.6, 1.0)
    size = tuple(float(s) for s in obj.size)
    if len(size) != 3 or min(size) <= 0:
        raise ModelError(f"object '{obj.name}': size must be three positive numbers, got {obj.size}")
    template = _object_link(lex.types[obj.type].shape, size, tuple(rgba), bool(frictionless))
    return template.replace(_NAME, obj.name)


def object_mass(size) -> float:
    x, y, z = size
    lo, hi = OBJECT_MASS_RANGE
    return float(min(max(OBJECT_DENSITY * x * y * z, lo), hi))


def _fmt(*values: float) -> str:
    return " ".join(f"{v:.6g}" for v in values)


@functools.lru_cache(maxsize=512)
def _object_link(shape: str, size: tuple, rgba: tuple, frictionless: bool) -> str:
    x, y, z = size
    mass = object_mass(size)
    if shape == "box":
        parts = [(f"<box><size>{_fmt(x, y, z)}</size></box>", (0.0, 0.0, z / 2))]
        com = z / 2
    elif shape == "cylinder":
        r = min(x, y) / 2
        parts = [(f"<cylinder><radius>{r:.6g}</radius><length>{z:.6g}</length></cylinder>", (0.0, 0.0, z / 2))]
        com = z / 2
    elif shape == "sphere":
        r = min(x, y, z) / 2
        parts = [(f"<sphere><radius>{r:.6g}</radius></sphere>", (0.0, 0.0, r))]
        com = r
    elif shape == "table":
        t = min(TABLE_TOP_THICKNESS, z / 2)
        leg = min(TABLE_LEG_WIDTH, x / 4, y / 4)
        leg_h = z - t
        parts = [(f"<box><size>{_fmt(x, y, t)}</size></box>", (0.0, 0.0, z - t / 2))]
        for sx in (-1, 1):
            for sy in (-1, 1):
                parts.append((f"<box><size>{_fmt(leg, leg, leg_h)}</size></box>",
                              (sx * (x / 2 - leg / 2), sy * (y / 2 - leg / 2), leg_h / 2)))
        com = z * 0.8
    else:
        raise ModelError(f"shape '{shape}' is not box, cylinder, sphere or table")
    ixx = mass * (y * y + z * z) / 12
    iyy = mass * (x * x + z * z) / 12
    izz = mass * (x * x + y * y) / 12
    mu = 0.0 if frictionless else OBJECT_FRICTION
    color = _fmt(*rgba)
    geoms = []
    for i, (geometry, (px, py, pz)) in enumerate(parts):
        pose = f"<pose>{_fmt(px, py, pz)} 0 0 0</pose>"
        geoms.append(
            f'      <collision name="collision_{i}">{pose}<geometry>{geometry}</geometry>\n'
            f"        <drake:proximity_properties><drake:mu_dynamic>{mu:.6g}</drake:mu_dynamic>"
            f"<drake:mu_static>{mu:.6g}</drake:mu_static></drake:proximity_properties>\n"
            f"      </collision>\n"
            f'      <visual name="visual_{i}">{pose}<geometry>{geometry}</geometry>'
            f"<material><diffuse>{color}</diffuse></material></visual>")
    body = "\n".join(geoms)
    return (f'    <link name="{_NAME}">\n'
            f"      <inertial><pose>0 0 {com:.6g} 0 0 0</pose><mass>{mass:.6g}</mass>"
            f"<inertia><ixx>{ixx:.6g}</ixx><ixy>0</ixy><ixz>0</ixz><iyy>{iyy:.6g}</iyy><iyz>0</iyz>"
            f"<izz>{izz:.6g}</izz></inertia></inertial>\n"
            f"{body}\n"
            f"    </link>\n")


def _model(name: str, links: list[str]) -> str:
    return (f'<?xml version="1.0"?>\n<sdf version="1.9" xmlns:drake="http://drake.mit.edu">\n'
            f'  <model name="{name}">\n' + "".join(links) + "  </model>\n</sdf>\n")


def footprint_radius(size) -> float:
    """Half the footprint's diagonal: a disc that contains the object's footprint."""
    return 0.5 * math.hypot(size[0], size[1])
