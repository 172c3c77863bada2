"""Scene files (docs/scenes.md): typed dataclasses, YAML loading, validation.

Every rule gives a `SceneError` naming the file, the object and the field,
before anything is built. Besides the file's own rules, a scene the planner
could not start from is refused here rather than failing later in Drake with
joint limits or acceleration bounds: an object within the planner's clearance
of the robot (its base or its arm in the start posture), the robot too close to
the workspace edge to move, an object outside the workspace, a name Drake
reserves.

Schema 3 (SPEC 9.8): an object may rest on another (`rests_on`, stacks allowed):
its x, y, yaw stay in the world frame and its bottom is the support's top
(`ObjectSpec.z`). Only surfaces carry things (SURFACE_TYPES and `floor`); the
footprint must lie inside the support's top; `rests_on` may not form a cycle.
`mass` is optional (DEFAULT_MASSES by type, else furniture density).

Overlaps are found through a sorted sweep over the footprints' bounding boxes
(exact oriented-rectangle tests only for the candidates it leaves), so a scene
of thousands of objects validates in about linear time.
"""
from __future__ import annotations

import functools
import math
import re
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from drake_dcg import yamlio
from drake_dcg.geometry import corners_outside, rect_corners, rects_overlap, to_local
from drake_dcg.jsonio import read_text
from drake_dcg.lexicon import Lexicon, load_lexicon

ROBOTS = ("mobile_manipulator", "youbot")
# Footprint rectangles (x, y extent in m) used for the start-overlap check;
# they match the collision geometry of the SDF bases.
ROBOT_FOOTPRINTS = {"mobile_manipulator": (0.62, 0.62), "youbot": (0.58, 0.38)}
# What the robot occupies at its start (base frame): rectangles (centre x, centre y, size x,
# size y, lowest point z), the base and the arm in its start posture reaching forward over
# it. An object of height h meets a part whose lowest point is below h. Covers every
# collision geometry of the SDF at the default posture (tests/test_schema.py checks it
# against the plant).
ROBOT_START_PARTS = {
    "mobile_manipulator": ((0.0, 0.0, 0.62, 0.62, 0.0), (0.22, 0.0, 0.45, 0.15, 0.77)),
    "youbot": ((0.0, 0.0, 0.58, 0.38, 0.0), (0.25, 0.0, 0.37, 0.13, 0.35)),
}
# The planner keeps every robot body this far from every object, the start included
# (planning.relations.Margins.collision_m is 0.045 m): closer at the start, no plan can begin.
START_CLEARANCE_M = 0.05
# The planner keeps the base origin this far inside the workspace edges (relations.base_workspace).
WORKSPACE_INSET_M = 0.35
# Model names Drake or the plant already use: SDFormat reserves "world"; the ground and the
# robots are models of every plant.
DRAKE_RESERVED_NAMES = frozenset({"world", "ground", *ROBOTS})
# Names the language reserves (SPEC 9.2, 9.8): `start` is the robot's start position, `floor`
# the ground as a surface (`rests_on: floor` is allowed and means the ground).
FLOOR = "floor"
START = "start"
LANGUAGE_RESERVED_NAMES = frozenset({FLOOR, START})
RESERVED_NAMES = DRAKE_RESERVED_NAMES | LANGUAGE_RESERVED_NAMES
NAME_PATTERN = re.compile(r"^[a-z][a-z0-9_]*$")
SCENE_KEYS = {"robot", "robot_pose", "workspace", "objects"}
OBJECT_KEYS = {"name", "type", "color", "size", "pose", "velocity", "rests_on", "mass"}
# SPEC 9.8: what other objects may rest on (besides the floor).
SURFACE_TYPES = ("table", "shelf", "box", "block")
# The types schema 3 added. Samplers of earlier corpora and experiments leave them out by default,
# so a seed gives the scene it gave before (scene.sampler.sample_manipulation_scene draws them).
MANIPULATION_TYPES = ("block", "cup", "can", "shelf")
# SPEC 9.8's default masses (kg); other types weigh FURNITURE_DENSITY x their box volume,
# clamped to FURNITURE_MASS_RANGE (the masses the generated SDF gave them before schema 3).
DEFAULT_MASSES = {"block": 0.1, "cup": 0.2, "can": 0.35, "bottle": 0.5, "hammer": 0.6, "pipe": 1.0}
FURNITURE_DENSITY = 200.0  # kg/m^3: furniture-like, mostly hollow
FURNITURE_MASS_RANGE = (1.0, 20.0)
# A footprint may reach this far past its support's edge (rounding of poses written to 2 decimals).
FOOTPRINT_TOLERANCE_M = 1e-6


def default_mass(otype: str, size) -> float:
    """The mass (kg) of an object whose scene gives none: SPEC 9.8's table, else furniture density."""
    if otype in DEFAULT_MASSES:
        return DEFAULT_MASSES[otype]
    lo, hi = FURNITURE_MASS_RANGE
    return float(min(max(FURNITURE_DENSITY * size[0] * size[1] * size[2], lo), hi))


DEFAULT_WORKSPACE = (-6.0, 6.0, -6.0, 6.0)


class SceneError(ValueError):
    """A scene that cannot be honoured; the message names file, object and field."""


@dataclass(frozen=True)
class ObjectSpec:
    name: str
    type: str
    color: str | None
    size: tuple[float, float, float]
    pose: tuple[float, float, float]
    velocity: tuple[float, float] = (0.0, 0.0)
    # Schema 3 (SPEC 9.8). rests_on: the object it stands on (None: the floor); z: the height of
    # its bottom (the support's top, 0 on the floor), set by parse_scene; mass in kg (None given:
    # the type's default, filled in on construction).
    rests_on: str | None = None
    mass: float | None = None
    z: float = 0.0

    def __post_init__(self):
        if self.mass is None:
            object.__setattr__(self, "mass", default_mass(self.type, self.size))

    @property
    def moving(self) -> bool:
        return self.velocity != (0.0, 0.0)

    @property
    def top(self) -> float:
        """Height of its top above the ground (where things resting on it stand)."""
        return self.z + self.size[2]

    @property
    def is_surface(self) -> bool:
        return self.type in SURFACE_TYPES

    def to_dict(self) -> dict[str, Any]:
        d = {"name": self.name, "type": self.type, "color": self.color,
             "size": list(self.size), "pose": list(self.pose), "velocity": list(self.velocity)}
        if self.rests_on is not None:
            d["rests_on"] = self.rests_on
        d["mass"] = self.mass
        return d


@dataclass(frozen=True)
class Scene:
    robot: str = "mobile_manipulator"
    robot_pose: tuple[float, float, float] = (0.0, 0.0, 0.0)
    workspace: tuple[float, float, float, float] = DEFAULT_WORKSPACE
    objects: tuple[ObjectSpec, ...] = ()
    source: str = field(default="<scene>", compare=False)

    def object(self, name: str) -> ObjectSpec:
        for o in self.objects:
            if o.name == name:
                return o
        raise KeyError(name)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(o.name for o in self.objects)

    def with_objects(self, objects) -> "Scene":
        return replace(self, objects=tuple(objects))

    def support_of(self, name: str) -> str:
        """What `name` rests on: an object's name, or FLOOR."""
        return self.object(name).rests_on or FLOOR

    def resting_on(self, name: str) -> tuple[str, ...]:
        """The objects resting directly on `name` (FLOOR: those on the ground), in file order."""
        if name == FLOOR:
            return tuple(o.name for o in self.objects if o.rests_on is None)
        return tuple(o.name for o in self.objects if o.rests_on == name)

    def surface_top(self, name: str) -> float:
        """Height of a surface's top (FLOOR: 0)."""
        return 0.0 if name == FLOOR else self.object(name).top

    def to_dict(self) -> dict[str, Any]:
        return {"robot": self.robot, "robot_pose": list(self.robot_pose),
                "workspace": list(self.workspace), "objects": [o.to_dict() for o in self.objects]}


def _word(value, where: str, fld: str) -> str:
    """A type or colour field: one word (a list or mapping there is a typo, not a set)."""
    if not isinstance(value, str):
        raise SceneError(f"{where}: field '{fld}' must be one word, got {value!r}")
    return value


def _numbers(value, n: int, where: str, fld: str, positive: bool = False) -> tuple[float, ...]:
    if not isinstance(value, (list, tuple)) or len(value) != n:
        raise SceneError(f"{where}: field '{fld}' must be a list of {n} numbers, got {value!r}")
    out = []
    for v in value:
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise SceneError(f"{where}: field '{fld}' must hold numbers, got {v!r}")
        if not math.isfinite(v):
            raise SceneError(f"{where}: field '{fld}' must hold finite numbers, got {v!r}")
        if positive and v <= 0:
            raise SceneError(f"{where}: field '{fld}' must be positive, got {v!r}")
        out.append(float(v))
    return tuple(out)


def parse_scene(data: Any, source: str = "<scene>", lexicon: Lexicon | None = None,
                robot: str | None = None) -> Scene:
    """Validate a scene mapping (as read from YAML or given inline).

    `robot`, if given, replaces the file's `robot:` (the scene is then validated for it).
    """
    lex = lexicon or load_lexicon()
    if not isinstance(data, dict):
        raise SceneError(f"{source}: a scene must be a mapping with 'robot' and 'objects'")
    unknown = sorted(set(data) - SCENE_KEYS)
    if unknown:
        raise SceneError(f"{source}: unknown key '{unknown[0]}' (allowed: {', '.join(sorted(SCENE_KEYS))})")
    if robot is None:
        robot = data.get("robot", "mobile_manipulator")
    elif robot not in ROBOTS:
        raise SceneError(f"--robot: unknown robot {robot!r} (known: {', '.join(ROBOTS)})")
    if not isinstance(robot, str) or robot not in ROBOTS:
        raise SceneError(f"{source}: field 'robot': unknown robot {robot!r} (known: {', '.join(ROBOTS)})")
    robot_pose = _numbers(data.get("robot_pose", [0.0, 0.0, 0.0]), 3, source, "robot_pose")
    workspace = DEFAULT_WORKSPACE
    if data.get("workspace") is not None:
        workspace = _numbers(data["workspace"], 4, source, "workspace")
        if workspace[0] >= workspace[1] or workspace[2] >= workspace[3]:
            raise SceneError(f"{source}: field 'workspace' must be [x min, x max, y min, y max] with min < max")
    ws = f"x [{workspace[0]:g}, {workspace[1]:g}], y [{workspace[2]:g}, {workspace[3]:g}]"
    if not (workspace[0] <= robot_pose[0] <= workspace[1] and workspace[2] <= robot_pose[1] <= workspace[3]):
        raise SceneError(f"{source}: field 'robot_pose': ({robot_pose[0]:g}, {robot_pose[1]:g}) is outside the "
                         f"workspace {ws}")
    inset = WORKSPACE_INSET_M
    if not (workspace[0] + inset <= robot_pose[0] <= workspace[1] - inset
            and workspace[2] + inset <= robot_pose[1] <= workspace[3] - inset):
        raise SceneError(f"{source}: field 'robot_pose': ({robot_pose[0]:g}, {robot_pose[1]:g}) is within "
                         f"{inset:g} m of the edge of the workspace {ws}; the base cannot move from there "
                         f"(keep it at least {inset:g} m inside)")
    raw_objects = data.get("objects", [])
    if raw_objects is None:
        raw_objects = []
    if not isinstance(raw_objects, list):
        raise SceneError(f"{source}: field 'objects' must be a list")
    objects: list[ObjectSpec] = []
    seen: set[str] = set()
    for i, raw in enumerate(raw_objects):
        label = f"{source}: objects[{i}]"
        if not isinstance(raw, dict):
            raise SceneError(f"{label}: each object must be a mapping")
        name = raw.get("name")
        if name is not None:
            label = f"{source}: object '{name}'"
        bad = sorted(set(raw) - OBJECT_KEYS)
        if bad:
            raise SceneError(f"{label}: unknown key '{bad[0]}' (allowed: {', '.join(sorted(OBJECT_KEYS))})")
        for required in ("name", "type", "pose"):
            if required not in raw:
                raise SceneError(f"{label}: field '{required}' is missing")
        if not isinstance(name, str) or not NAME_PATTERN.match(name):
            raise SceneError(f"{label}: field 'name' must match [a-z][a-z0-9_]*, got {name!r}")
        if name in LANGUAGE_RESERVED_NAMES:
            meaning = "the robot's start position" if name == START else "the ground, a surface"
            raise SceneError(f"{label}: field 'name': '{name}' is reserved (instructions use it for {meaning}; "
                             f"reserved names: {', '.join(sorted(RESERVED_NAMES))}); choose another name")
        if name in DRAKE_RESERVED_NAMES:
            raise SceneError(f"{label}: field 'name': '{name}' is reserved (Drake's world, the ground and the "
                             f"robots are named {', '.join(sorted(DRAKE_RESERVED_NAMES))}); choose another name")
        if name in seen:
            raise SceneError(f"{label}: field 'name': duplicate name '{name}'")
        seen.add(name)
        otype = _word(raw["type"], label, "type")
        if otype not in lex.types:
            raise SceneError(f"{label}: field 'type': unknown type '{otype}' (known: {', '.join(lex.types)})")
        color = raw.get("color")
        if color is not None:
            color = _word(color, label, "color")
        if color is not None and color not in lex.colors:
            raise SceneError(f"{label}: field 'color': unknown colour '{color}' (known: {', '.join(lex.colors)})")
        size = (_numbers(raw["size"], 3, label, "size", positive=True) if raw.get("size") is not None
                else lex.types[otype].size)
        pose = _numbers(raw["pose"], 3, label, "pose")
        velocity = (_numbers(raw["velocity"], 2, label, "velocity") if raw.get("velocity") is not None
                    else (0.0, 0.0))
        rests_on = raw.get("rests_on")
        if rests_on is not None and (not isinstance(rests_on, str) or not rests_on):
            raise SceneError(f"{label}: field 'rests_on' must be the name of an object (or '{FLOOR}'), "
                             f"got {rests_on!r}")
        if rests_on == FLOOR:
            rests_on = None
        mass = raw.get("mass")
        if mass is not None:
            mass = _numbers([mass], 1, label, "mass", positive=True)[0]
        objects.append(ObjectSpec(name, otype, color, size, pose, velocity, rests_on, mass))
    objects = _resolve_supports(source, objects)
    corners = [rect_corners(o.pose, o.size) for o in objects]
    _check_inside_workspace(source, workspace, objects, corners)
    _check_robot_clear(source, robot, robot_pose, objects, corners)
    _check_overlaps(source, objects, corners)
    return Scene(robot, robot_pose, workspace, tuple(objects), source)


def _resolve_supports(source, objects: list[ObjectSpec]) -> list[ObjectSpec]:
    """Check every `rests_on` (a known surface, no cycle, the footprint inside the support's
    top, nothing moving) and set each object's `z` to its support's top, stacks included."""
    by_name = {o.name: o for o in objects}
    for o in objects:
        if o.rests_on is None:
            continue
        label = f"{source}: object '{o.name}': field 'rests_on'"
        support = by_name.get(o.rests_on)
        if support is None:
            raise SceneError(f"{label}: no object named '{o.rests_on}' to rest on (objects: "
                             f"{', '.join(by_name)}; '{FLOOR}' is the ground)")
        if not support.is_surface:
            raise SceneError(f"{label}: '{o.rests_on}' is a {support.type}, not a surface (things rest on the "
                             f"{FLOOR} and on objects of type {', '.join(SURFACE_TYPES)})")
        if o.moving:
            raise SceneError(f"{label}: a moving object (field 'velocity') cannot rest on '{o.rests_on}'")
        if support.moving:
            raise SceneError(f"{label}: '{o.rests_on}' moves (its field 'velocity'); nothing can rest on a "
                             f"moving object")
    for o in objects:  # cycles: follow each chain; longer than the object count means a loop
        chain = [o.name]
        while by_name[chain[-1]].rests_on is not None:
            nxt = by_name[chain[-1]].rests_on
            if nxt in chain:
                loop = chain[chain.index(nxt):] + [nxt]
                raise SceneError(f"{source}: object '{o.name}': field 'rests_on' makes a cycle: "
                                 f"{' rests on '.join(loop)}")
            chain.append(nxt)
    for o in objects:
        if o.rests_on is None:
            continue
        support = by_name[o.rests_on]
        local = to_local(rect_corners(o.pose, o.size), support.pose)
        half = np.array(support.size[:2]) / 2.0 + FOOTPRINT_TOLERANCE_M
        if (np.abs(local) > half).any():
            raise SceneError(f"{source}: object '{o.name}': field 'pose': its footprint at ({o.pose[0]:g}, "
                             f"{o.pose[1]:g}) reaches outside the top of '{support.name}' (field 'rests_on'), "
                             f"which spans {support.size[0]:g} x {support.size[1]:g} m around ({support.pose[0]:g}, "
                             f"{support.pose[1]:g})")

    @functools.lru_cache(maxsize=None)
    def bottom(name: str) -> float:
        below = by_name[name].rests_on
        return 0.0 if below is None else bottom(below) + by_name[below].size[2]

    return [replace(o, z=bottom(o.name)) for o in objects]


def _check_inside_workspace(source, workspace, objects, corners) -> None:
    x0, x1, y0, y1 = workspace
    for o, c in zip(objects, corners):
        if corners_outside(c, workspace):
            raise SceneError(f"{source}: object '{o.name}': field 'pose': its footprint at ({o.pose[0]:g}, "
                             f"{o.pose[1]:g}) reaches outside the workspace x [{x0:g}, {x1:g}], "
                             f"y [{y0:g}, {y1:g}]")


def _start_parts(robot, robot_pose):
    """The robot's start-posture parts as world poses: (pose, size xy, lowest z, label)."""
    x, y, yaw = robot_pose
    c, s = math.cos(yaw), math.sin(yaw)
    for k, (px, py, sx, sy, z) in enumerate(ROBOT_START_PARTS[robot]):
        yield (x + c * px - s * py, y + s * px + c * py, yaw), (sx, sy), z, ("the robot" if k == 0 else
                                                                            "the robot's arm")


def _check_robot_clear(source, robot, robot_pose, objects, corners) -> None:
    """Every object at least START_CLEARANCE_M from the robot's base and (if taller than its
    lowest point) its arm, at the start."""
    reach = max(math.hypot(abs(px) + sx / 2, abs(py) + sy / 2) for px, py, sx, sy, _ in ROBOT_START_PARTS[robot])
    reach += START_CLEARANCE_M
    for o, c in zip(objects, corners):
        if np.hypot(*(c.mean(axis=0) - robot_pose[:2])) > reach + 0.5 * math.hypot(o.size[0], o.size[1]):
            continue  # too far for any part to matter
        for pose, size, z, part in _start_parts(robot, robot_pose):
            if o.top <= z:
                continue  # passes under the arm
            if rects_overlap(pose, size, o.pose, o.size, margin=START_CLEARANCE_M / 2):
                touching = rects_overlap(pose, size, o.pose, o.size)
                what = f"overlaps {part}" if touching else f"is within {START_CLEARANCE_M:g} m of {part}"
                raise SceneError(f"{source}: object '{o.name}': field 'pose' {what} at its start (the planner "
                                 f"keeps every part of the robot {START_CLEARANCE_M:g} m clear of objects)")


def _check_overlaps(source, objects, corners) -> None:
    """Objects overlapping each other: a sweep along x over the footprints' bounding boxes, the
    exact test for pairs whose boxes and heights meet (an object resting on another only touches
    it); the first offending pair in file order is named."""
    if len(objects) < 2:
        return
    lo = np.array([c.min(axis=0) for c in corners])
    hi = np.array([c.max(axis=0) for c in corners])
    order = np.argsort(lo[:, 0], kind="stable")
    active: list[int] = []
    found: list[tuple[int, int]] = []
    for j in order:
        j = int(j)
        active = [i for i in active if hi[i, 0] > lo[j, 0]]
        for i in active:
            if (lo[i, 1] < hi[j, 1] and lo[j, 1] < hi[i, 1]
                    and objects[i].z < objects[j].top and objects[j].z < objects[i].top):  # heights meet too
                a, b = min(i, j), max(i, j)
                if rects_overlap(objects[a].pose, objects[a].size, objects[b].pose, objects[b].size):
                    found.append((a, b))
        active.append(j)
    if found:
        a, b = min(found)
        raise SceneError(f"{source}: object '{objects[b].name}': field 'pose' overlaps object '{objects[a].name}'")


def load_scene(path: str | Path, lexicon: Lexicon | None = None, robot: str | None = None) -> Scene:
    """Read and validate a scene YAML file (`robot` replaces its `robot:`, see parse_scene)."""
    p = Path(path)
    text = read_text(p, SceneError, "scene file")
    try:
        data = yamlio.load(text)
    except yamlio.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        at = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        raise SceneError(f"{p}: not valid YAML{at}: {getattr(e, 'problem', e)}") from None
    except RecursionError:
        raise SceneError(f"{p}: not usable YAML: nested too deeply") from None
    return parse_scene(data, str(p), lexicon, robot)
