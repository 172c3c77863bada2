"""Seeded random scenes for corpora, experiments and tests.

A sampled scene is always valid per `drake_dcg.scene.schema` (it goes through
`parse_scene`), reproducible from its seed, and leaves room to move: every
object keeps at least `gap` metres from every other object and from the
robot's start footprint, so the robot can pass between them and its arm can
move at the start.
"""
from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from drake_dcg.geometry import corners_outside, rect_corners, rects_overlap
from drake_dcg.lexicon import Lexicon, load_lexicon
from drake_dcg.scene.schema import DEFAULT_WORKSPACE, ROBOT_FOOTPRINTS, ROBOTS, Scene, parse_scene

DEFAULT_GAP = 0.5  # m between footprints (the robot base is 0.62 m wide)
SIZE_SCALE_XY = (0.8, 1.25)  # sizes vary around the lexicon's defaults
SIZE_SCALE_Z = (0.85, 1.15)
SPEED_RANGE = (0.2, 0.6)  # m/s of moving objects
MAX_ATTEMPTS = 500


class SamplerError(ValueError):
    """Sampling parameters that cannot give a scene (unknown type, no room left)."""


def _rng(seed) -> np.random.Generator:
    if isinstance(seed, np.random.Generator):
        return seed
    if isinstance(seed, (bool, float)) or not isinstance(seed, (int, np.integer)):
        raise SamplerError(f"seed must be an int or a numpy Generator, got {seed!r}")
    return np.random.default_rng(int(seed))


def sample_scene(seed, n_objects: int, *, robot: str = "mobile_manipulator", types: Sequence[str] | None = None,
                 workspace: Sequence[float] = DEFAULT_WORKSPACE, lexicon: Lexicon | None = None,
                 robot_pose: Sequence[float] | None = None, gap: float = DEFAULT_GAP, n_moving: int = 0,
                 colorless_prob: float = 0.0) -> Scene:
    """A random valid scene of `n_objects` objects.

    seed: int or numpy Generator (the same int always gives the same scene).
    types: object types to draw from (default: every lexicon type).
    robot_pose: the robot's start (default: random in the inner workspace).
    n_moving: how many objects get a planar velocity (SPEED_RANGE, random heading).
    colorless_prob: probability that an object has no colour.
    Names are `colour_type` (or `type`), with `_2`, `_3` ... when repeated.
    """
    rng = _rng(seed)
    lex = lexicon or load_lexicon()
    if robot not in ROBOTS:
        raise SamplerError(f"robot '{robot}' is unknown (known: {', '.join(ROBOTS)})")
    if n_objects < 0 or n_moving < 0 or n_moving > n_objects:
        raise SamplerError(f"need 0 <= n_moving ({n_moving}) <= n_objects ({n_objects})")
    pool = list(types) if types is not None else list(lex.types)
    if not pool:
        raise SamplerError("types: empty list of object types")
    for t in pool:
        if t not in lex.types:
            raise SamplerError(f"types: unknown type '{t}' (known: {', '.join(lex.types)})")
    x0, x1, y0, y1 = (float(v) for v in workspace)
    if x0 >= x1 or y0 >= y1:
        raise SamplerError(f"workspace must be [x min, x max, y min, y max] with min < max, got {workspace}")
    colors = list(lex.colors)
    if robot_pose is None:
        inner = 1.0
        robot_pose = (_round(rng.uniform(x0 + inner, x1 - inner)) if x1 - x0 > 2 * inner else (x0 + x1) / 2,
                      _round(rng.uniform(y0 + inner, y1 - inner)) if y1 - y0 > 2 * inner else (y0 + y1) / 2,
                      _round(rng.uniform(-math.pi, math.pi)))
    robot_pose = tuple(float(v) for v in robot_pose)
    margin = gap / 2.0
    footprint = ROBOT_FOOTPRINTS[robot]
    placed: list[dict] = []
    counts: dict[str, int] = {}
    for i in range(n_objects):
        otype = pool[int(rng.integers(len(pool)))]
        color = None if (colorless_prob > 0 and rng.random() < colorless_prob) else colors[int(rng.integers(len(colors)))]
        default = lex.types[otype].size
        sxy = rng.uniform(*SIZE_SCALE_XY)
        size = (_round(default[0] * sxy), _round(default[1] * sxy), _round(default[2] * rng.uniform(*SIZE_SCALE_Z)))
        pose = _place(rng, size, (x0, x1, y0, y1), robot_pose, footprint, placed, margin)
        if pose is None:
            raise SamplerError(f"no room for object {i + 1} ({otype}) of {n_objects} in workspace {list(workspace)} "
                               f"with gap {gap} m; use fewer objects or a larger workspace")
        base = f"{color}_{otype}" if color else otype
        counts[base] = counts.get(base, 0) + 1
        name = base if counts[base] == 1 else f"{base}_{counts[base]}"
        placed.append({"name": name, "type": otype, "color": color, "size": list(size), "pose": list(pose)})
    for k in rng.permutation(len(placed))[:n_moving]:
        speed, heading = rng.uniform(*SPEED_RANGE), rng.uniform(-math.pi, math.pi)
        placed[int(k)]["velocity"] = [_round(speed * math.cos(heading)), _round(speed * math.sin(heading))]
    data = {"robot": robot, "robot_pose": list(robot_pose), "workspace": [x0, x1, y0, y1], "objects": placed}
    label = "generator" if isinstance(seed, np.random.Generator) else str(seed)
    return parse_scene(data, source=f"<sampled scene, seed {label}>", lexicon=lex)


def _round(v: float) -> float:
    return round(float(v), 2)


def _place(rng, size, bounds, robot_pose, footprint, placed, margin):
    x0, x1, y0, y1 = bounds
    r = 0.5 * math.hypot(size[0], size[1])
    if x1 - x0 <= 2 * r or y1 - y0 <= 2 * r:
        return None
    for _ in range(MAX_ATTEMPTS):
        pose = (_round(rng.uniform(x0 + r, x1 - r)), _round(rng.uniform(y0 + r, y1 - r)),
                _round(rng.uniform(-math.pi, math.pi)))
        if corners_outside(rect_corners(pose, size), bounds):  # the 2-decimal rounding can push a corner out
            continue
        if rects_overlap(robot_pose, footprint, pose, size, margin):
            continue
        if any(rects_overlap(p["pose"], p["size"], pose, size, margin) for p in placed):
            continue
        return pose
    return None


# -- large scenes ---------------------------------------------------------------------------

LARGE_SPACING = 2.0  # m between grid cell centres of a large scene
# Types whose footprint fits a grid cell with room to pass (the couch is 2.5 m long at its largest).
LARGE_TYPES = ("box", "table", "chair", "sink", "fridge", "hammer", "pipe", "bottle", "cone", "barrel", "ball")
# The objects a large scene's instruction names: unique (colour, type), placed (x, y) in cell (2, 0),
# 4 m ahead of the robot, close enough together that "near both" has room.
LARGE_TARGETS = (("red", "box", (4.0, -0.55)), ("blue", "barrel", (4.0, 0.55)))
LARGE_KEEP_FREE = ((0, 0), (1, 0), (2, 0))  # the robot's cell, the way ahead, the targets' cell


def sample_large_scene(seed, n_objects: int, *, spacing: float = LARGE_SPACING,
                       targets: Sequence[tuple[str, str, tuple[float, float]]] = LARGE_TARGETS,
                       lexicon: Lexicon | None = None, n_moving: int = 0) -> Scene:
    """A warehouse-like scene of `n_objects` objects on a jittered grid (a site, not a room).

    The robot starts at the origin facing +x in an empty cell; `targets`
    (colour, type, (x, y)) are the objects an instruction names, each the
    only one of its colour and type, so "the red box" stays unambiguous
    however many distractors there are; they stand in cell (2, 0), and cell
    (1, 0) between them and the robot is kept free. Distractors fill the cells nearest
    the robot first (a square site that grows with n), with random type,
    colour, yaw, size and a jitter that keeps `DEFAULT_GAP` between
    neighbours; the workspace is the site plus one cell. Placement is by cell,
    so sampling costs O(n) (rejection sampling, `sample_scene`, is O(n^2)).
    """
    rng = _rng(seed)
    lex = lexicon or load_lexicon()
    if n_objects < len(targets):
        raise SamplerError(f"a large scene needs at least {len(targets)} objects (its targets), got {n_objects}")
    if n_moving < 0 or n_moving > n_objects - len(targets):
        raise SamplerError(f"need 0 <= n_moving ({n_moving}) <= the distractors ({n_objects - len(targets)})")
    taken = {(c, t) for c, t, _ in targets}
    pairs = [(c, t) for t in LARGE_TYPES for c in lex.colors if (c, t) not in taken]
    # Cells by distance from the robot's cell (Chebyshev rings), the robot's own cell kept empty.
    side = int(math.ceil(math.sqrt(n_objects + 1))) + 2
    half = side // 2 + 1
    cells = sorted(((i, j) for i in range(-half, half + 1) for j in range(-half, half + 1)
                    if (i, j) not in LARGE_KEEP_FREE),
                   key=lambda ij: (max(abs(ij[0]), abs(ij[1])), abs(ij[0]) + abs(ij[1]), ij))
    distractor_cells = cells[: n_objects - len(targets)]
    placed: list[dict] = []
    counts: dict[str, int] = {}

    def put(cell, color, otype, at=None):
        default = lex.types[otype].size
        sxy = rng.uniform(*SIZE_SCALE_XY)
        size = [_round(default[0] * sxy), _round(default[1] * sxy), _round(default[2] * rng.uniform(*SIZE_SCALE_Z))]
        r = 0.5 * math.hypot(size[0], size[1])
        slack = max(0.5 * spacing - r - 0.5 * DEFAULT_GAP, 0.0)
        yaw = _round(rng.uniform(-math.pi, math.pi))
        if at is not None:
            pose = [_round(at[0]), _round(at[1]), yaw]
        else:
            pose = [_round(cell[0] * spacing + rng.uniform(-slack, slack)),
                    _round(cell[1] * spacing + rng.uniform(-slack, slack)), yaw]
        base = f"{color}_{otype}"
        counts[base] = counts.get(base, 0) + 1
        name = base if counts[base] == 1 else f"{base}_{counts[base]}"
        placed.append({"name": name, "type": otype, "color": color, "size": size, "pose": pose})

    for color, otype, at in targets:
        put(None, color, otype, at=at)
    for cell in distractor_cells:
        color, otype = pairs[int(rng.integers(len(pairs)))]
        put(cell, color, otype)
    movers = rng.permutation(np.arange(len(targets), len(placed)))[:n_moving]
    for k in movers:
        speed, heading = rng.uniform(*SPEED_RANGE), rng.uniform(-math.pi, math.pi)
        placed[int(k)]["velocity"] = [_round(speed * math.cos(heading)), _round(speed * math.sin(heading))]
    reach = (max([2] + [max(abs(i), abs(j)) for i, j in distractor_cells]) + 1) * spacing
    data = {"robot": "mobile_manipulator", "robot_pose": [0.0, 0.0, 0.0], "workspace": [-reach, reach, -reach, reach],
            "objects": placed}
    label = "generator" if isinstance(seed, np.random.Generator) else str(seed)
    return parse_scene(data, source=f"<large sampled scene, seed {label}, {n_objects} objects>", lexicon=lex)
