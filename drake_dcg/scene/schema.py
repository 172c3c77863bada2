"""Scene files (SPEC section 1): typed dataclasses, YAML loading, validation.

Every rule of SPEC section 1 gives a `SceneError` naming the file, the object
and the field, before anything is built.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import yaml

from drake_dcg.geometry import rects_overlap
from drake_dcg.jsonio import read_text
from drake_dcg.lexicon import Lexicon, load_lexicon

ROBOTS = ("mobile_manipulator", "youbot")
# Footprint rectangles (x, y extent in m) used for the start-overlap check;
# they match the collision geometry of the SDF bases.
ROBOT_FOOTPRINTS = {"mobile_manipulator": (0.62, 0.62), "youbot": (0.58, 0.38)}
NAME_PATTERN = re.compile(r"^[a-z][a-z0-9_]*$")
SCENE_KEYS = {"robot", "robot_pose", "workspace", "objects"}
OBJECT_KEYS = {"name", "type", "color", "size", "pose", "velocity"}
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

    @property
    def moving(self) -> bool:
        return self.velocity != (0.0, 0.0)

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "type": self.type, "color": self.color,
                "size": list(self.size), "pose": list(self.pose), "velocity": list(self.velocity)}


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

    def to_dict(self) -> dict[str, Any]:
        return {"robot": self.robot, "robot_pose": list(self.robot_pose),
                "workspace": list(self.workspace), "objects": [o.to_dict() for o in self.objects]}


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


def parse_scene(data: Any, source: str = "<scene>", lexicon: Lexicon | None = None) -> Scene:
    """Validate a scene mapping (as read from YAML or given inline)."""
    lex = lexicon or load_lexicon()
    if not isinstance(data, dict):
        raise SceneError(f"{source}: a scene must be a mapping with 'robot' and 'objects'")
    unknown = sorted(set(data) - SCENE_KEYS)
    if unknown:
        raise SceneError(f"{source}: unknown key '{unknown[0]}' (allowed: {', '.join(sorted(SCENE_KEYS))})")
    robot = data.get("robot", "mobile_manipulator")
    if robot not in ROBOTS:
        raise SceneError(f"{source}: field 'robot': unknown robot {robot!r} (known: {', '.join(ROBOTS)})")
    robot_pose = _numbers(data.get("robot_pose", [0.0, 0.0, 0.0]), 3, source, "robot_pose")
    workspace = DEFAULT_WORKSPACE
    if data.get("workspace") is not None:
        workspace = _numbers(data["workspace"], 4, source, "workspace")
        if workspace[0] >= workspace[1] or workspace[2] >= workspace[3]:
            raise SceneError(f"{source}: field 'workspace' must be [x min, x max, y min, y max] with min < max")
    if not (workspace[0] <= robot_pose[0] <= workspace[1] and workspace[2] <= robot_pose[1] <= workspace[3]):
        raise SceneError(f"{source}: field 'robot_pose': ({robot_pose[0]:g}, {robot_pose[1]:g}) is outside the "
                         f"workspace x [{workspace[0]:g}, {workspace[1]:g}], y [{workspace[2]:g}, {workspace[3]:g}]")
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
        if name in seen:
            raise SceneError(f"{label}: field 'name': duplicate name '{name}'")
        seen.add(name)
        otype = raw["type"]
        if otype not in lex.types:
            raise SceneError(f"{label}: field 'type': unknown type '{otype}' (known: {', '.join(lex.types)})")
        color = raw.get("color")
        if color is not None and color not in lex.colors:
            raise SceneError(f"{label}: field 'color': unknown colour '{color}' (known: {', '.join(lex.colors)})")
        size = (_numbers(raw["size"], 3, label, "size", positive=True) if raw.get("size") is not None
                else lex.types[otype].size)
        pose = _numbers(raw["pose"], 3, label, "pose")
        velocity = (_numbers(raw["velocity"], 2, label, "velocity") if raw.get("velocity") is not None
                    else (0.0, 0.0))
        objects.append(ObjectSpec(name, otype, color, size, pose, velocity))
    _check_overlaps(source, robot, robot_pose, objects)
    return Scene(robot, robot_pose, workspace, tuple(objects), source)


def _check_overlaps(source, robot, robot_pose, objects) -> None:
    footprint = ROBOT_FOOTPRINTS[robot]
    for o in objects:
        if rects_overlap(robot_pose, footprint, o.pose, o.size):
            raise SceneError(f"{source}: object '{o.name}': field 'pose' overlaps the robot at its start")
    for i, a in enumerate(objects):
        for b in objects[i + 1:]:
            if rects_overlap(a.pose, a.size, b.pose, b.size):
                raise SceneError(f"{source}: object '{b.name}': field 'pose' overlaps object '{a.name}'")


def load_scene(path: str | Path, lexicon: Lexicon | None = None) -> Scene:
    """Read and validate a scene YAML file."""
    p = Path(path)
    text = read_text(p, SceneError, "scene file")
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        at = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        raise SceneError(f"{p}: not valid YAML{at}: {getattr(e, 'problem', e)}") from None
    return parse_scene(data, str(p), lexicon)
