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
# SPEC 9.8: the things a gripper moves. They (and whatever rests on another object) are
# simulated as compliant hydroelastic bodies so they sit still on their supports and are
# held by friction patches between the finger pads (docs/semantics.md, "Grasping").
SMALL_TYPES = frozenset({"block", "cup", "can", "bottle", "hammer", "pipe"})
DEFAULT_MASS_KG = {"block": 0.1, "cup": 0.2, "can": 0.35, "bottle": 0.5, "hammer": 0.6, "pipe": 1.0}
# Objects other things may rest on (SPEC 9.8 surfaces); their top is rigid hydroelastic.
SURFACE_TYPES = frozenset({"table", "shelf", "box", "block"})
SMALL_FRICTION = 0.8
SMALL_HYDROELASTIC_MODULUS = 1e7   # Pa: a stiff rubbery skin (a 0.1 kg block sinks about 0.1 mm)
SURFACE_HYDROELASTIC_MODULUS = 1e8  # Pa: tables, shelves, boxes (a 13 kg box sinks well under 1 mm)
HUNT_CROSSLEY_DISSIPATION = 10.0   # s/m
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
    role = contact_role(obj)
    mass = object_mass(size, obj.type, getattr(obj, "mass", None))
    template = _object_link(lex.types[obj.type].shape, size, tuple(rgba), bool(frictionless), role, mass)
    return template.replace(_NAME, obj.name)


def is_small(obj) -> bool:
    """A thing a gripper moves (SPEC 9.8): a small type, or anything resting on another object."""
    return obj.type in SMALL_TYPES or getattr(obj, "rests_on", None) not in (None, "floor")


def contact_role(obj) -> str:
    """'small' (compliant hydroelastic), 'surface' (rigid hydroelastic) or 'plain' (point contact).

    Only pairs of hydroelastic geometries with one compliant side use hydroelastic
    contact; every other pair keeps point contact, so navigation scenes (no small
    objects) simulate exactly as before.
    """
    if is_small(obj):
        return "small"
    return "surface" if obj.type in SURFACE_TYPES else "plain"


def object_mass(size, type_: str | None = None, mass: float | None = None) -> float:
    """The scene's `mass`, else SPEC 9.8's default for small types, else furniture density (clamped)."""
    if mass is not None:
        return float(mass)
    if type_ in DEFAULT_MASS_KG:
        return DEFAULT_MASS_KG[type_]
    x, y, z = size
    lo, hi = OBJECT_MASS_RANGE
    return float(min(max(OBJECT_DENSITY * x * y * z, lo), hi))


def _fmt(*values: float) -> str:
    return " ".join(f"{v:.6g}" for v in values)


@functools.lru_cache(maxsize=512)
def _object_link(shape: str, size: tuple, rgba: tuple, frictionless: bool, role: str = "plain",
                 mass: float | None = None) -> str:
    x, y, z = size
    mass = object_mass(size) if mass is None else mass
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
    mu = 0.0 if frictionless else (SMALL_FRICTION if role == "small" else OBJECT_FRICTION)
    hydro = ""
    if role == "small":  # compliant skin: a patch of contact on its support and under each finger pad
        hint = f"<drake:mesh_resolution_hint>{0.5 * min(x, y, z):.6g}</drake:mesh_resolution_hint>"
        hydro = (f"<drake:compliant_hydroelastic/><drake:hydroelastic_modulus>{SMALL_HYDROELASTIC_MODULUS:.6g}"
                 f"</drake:hydroelastic_modulus>{hint}<drake:hunt_crossley_dissipation>"
                 f"{HUNT_CROSSLEY_DISSIPATION:.6g}</drake:hunt_crossley_dissipation>")
    elif role == "surface":  # compliant too: a patch on the floor keeps it from rocking on one point
        hydro = (f"<drake:compliant_hydroelastic/><drake:hydroelastic_modulus>{SURFACE_HYDROELASTIC_MODULUS:.6g}"
                 f"</drake:hydroelastic_modulus><drake:hunt_crossley_dissipation>"
                 f"{HUNT_CROSSLEY_DISSIPATION:.6g}</drake:hunt_crossley_dissipation>")
    color = _fmt(*rgba)
    geoms = []
    for i, (geometry, (px, py, pz)) in enumerate(parts):
        pose = f"<pose>{_fmt(px, py, pz)} 0 0 0</pose>"
        # A table's legs touch only the floor: point contact there (four points) costs far less per
        # time step than four hydroelastic patches; its top keeps the surface's contact model.
        skin = "" if shape == "table" and i > 0 else hydro
        geoms.append(
            f'      <collision name="collision_{i}">{pose}<geometry>{geometry}</geometry>\n'
            f"        <drake:proximity_properties>{skin}<drake:mu_dynamic>{mu:.6g}</drake:mu_dynamic>"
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
