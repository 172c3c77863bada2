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
from drake_dcg.geometry import to_local as geometry_to_local
from drake_dcg.lexicon import Lexicon, load_lexicon
from drake_dcg.scene.schema import (DEFAULT_WORKSPACE, MANIPULATION_TYPES, ROBOT_FOOTPRINTS, ROBOTS, SURFACE_TYPES,
                                    Scene, default_mass, parse_scene)

DEFAULT_GAP = 0.5  # m between footprints (the robot base is 0.62 m wide)
SIZE_SCALE_XY = (0.8, 1.25)  # sizes vary around the lexicon's defaults
SIZE_SCALE_Z = (0.85, 1.15)
SPEED_RANGE = (0.2, 0.6)  # m/s of moving objects
MAX_ATTEMPTS = 500


class SamplerError(ValueError):
    """Sampling parameters that cannot give a scene (unknown type, no room left)."""


def earlier_types(lexicon: Lexicon | None = None) -> list[str]:
    """The lexicon's types without schema 3's (MANIPULATION_TYPES): what navigation scenes hold."""
    lex = lexicon or load_lexicon()
    return [t for t in lex.types if t not in MANIPULATION_TYPES]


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
    types: object types to draw from (default: every lexicon type but schema 3's small things and
    shelves, MANIPULATION_TYPES, so a seed gives the scene it gave before them).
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
    pool = list(types) if types is not None else earlier_types(lex)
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


# -- schema 3: things to pick up, on surfaces --------------------------------------------------

ITEM_TYPES = ("block", "cup", "can")  # what a pick-and-place moves (graspable by the mobile manipulator)
SURFACE_FURNITURE = ("table", "shelf", "box")  # surfaces standing on the floor
CLUTTER_TYPES = ("block", "cup", "can", "bottle", "hammer")  # other small things on the same tops
OBSTACLE_TYPES = ("chair", "barrel", "cone", "couch")  # floor furniture that is not a surface
CRATE_SIZE = (0.2, 0.2, 0.1)  # the box a stack may stand on (on a table: top 0.85 m, within reach)
TOP_INSET_M = 0.02  # items keep this far inside the edge of the top they rest on
ITEM_GAP_M = 0.08  # between small things on one top: room for the open fingers
REACH_ALLOWANCE_M = 0.1  # a surface's top stays this far below the reach: a crate's stack stays in reach


def sample_manipulation_scene(seed, *, robot: str = "mobile_manipulator", n_surfaces: int = 2, n_items: int = 3,
                              n_clutter: int = 2, n_obstacles: int = 1, floor_prob: float = 0.2,
                              stack_prob: float = 0.3, surface_types: Sequence[str] = SURFACE_FURNITURE,
                              item_types: Sequence[str] = ITEM_TYPES, clutter_types: Sequence[str] = CLUTTER_TYPES,
                              obstacle_types: Sequence[str] = OBSTACLE_TYPES,
                              workspace: Sequence[float] = (-4.0, 4.0, -4.0, 4.0), within_reach: bool = True,
                              lexicon: Lexicon | None = None) -> Scene:
    """A random valid schema-3 scene (SPEC 9.8): small things resting on surfaces and the floor.

    n_surfaces pieces of furniture with a top (`surface_types`) stand on the floor, DEFAULT_GAP
    apart and from the robot, with `n_obstacles` other furniture; `n_items` things to move
    (`item_types`) rest on a random top or, with probability `floor_prob`, on the floor; with
    probability `stack_prob` an item is stacked instead: a block on a block already placed, or on a
    crate (a CRATE_SIZE box) set on a top first. `n_clutter` more small things (`clutter_types`)
    crowd the same tops. Things on one top keep ITEM_GAP_M apart and TOP_INSET_M inside its edge.
    within_reach: every top is low enough for `robot` (its reach less REACH_ALLOWANCE_M), so every
    item's support is within reach (on a shelf or table a youbot cannot reach, tops are lowered),
    and items are only of the `item_types` the robot can grasp at their SPEC size and mass (the
    youbot's 0.07 m opening takes blocks, not cups or cans); what is not graspable is clutter.
    Small things keep their SPEC sizes; furniture sizes vary as in `sample_scene`.
    The same seed gives the same scene; the result has been through `parse_scene`.
    """
    from drake_dcg.scene.graspability import GRASP_CLEARANCE_M
    from drake_dcg.scene.robots import capabilities

    rng = _rng(seed)
    lex = lexicon or load_lexicon()
    if robot not in ROBOTS:
        raise SamplerError(f"robot '{robot}' is unknown (known: {', '.join(ROBOTS)})")
    for what, n in (("n_surfaces", n_surfaces), ("n_items", n_items), ("n_clutter", n_clutter),
                    ("n_obstacles", n_obstacles)):
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 0:
            raise SamplerError(f"{what} must be a whole number >= 0, got {n!r}")
    for what, pool in (("surface_types", surface_types), ("item_types", item_types),
                       ("clutter_types", clutter_types), ("obstacle_types", obstacle_types)):
        for t in pool:
            if t not in lex.types:
                raise SamplerError(f"{what}: unknown type '{t}' (known: {', '.join(lex.types)})")
    bad = [t for t in surface_types if t not in SURFACE_TYPES or t == "block"]
    if bad:
        raise SamplerError(f"surface_types: '{bad[0]}' is not furniture with a top (use {', '.join(SURFACE_FURNITURE)})")
    if (n_items or n_clutter) and not n_surfaces and floor_prob <= 0:
        raise SamplerError("items need a surface: n_surfaces > 0 or floor_prob > 0")
    x0, x1, y0, y1 = (float(v) for v in workspace)
    if x0 >= x1 or y0 >= y1:
        raise SamplerError(f"workspace must be [x min, x max, y min, y max] with min < max, got {workspace}")
    bounds = (x0, x1, y0, y1)
    cap = capabilities(robot)
    max_top = cap.reach_top_m - REACH_ALLOWANCE_M if within_reach else math.inf
    if within_reach:
        item_types = [t for t in item_types if min(lex.types[t].size[:2]) + GRASP_CLEARANCE_M <= cap.gripper_opening_m
                      and default_mass(t, lex.types[t].size) <= cap.payload_kg]
        if n_items and not item_types:
            raise SamplerError(f"item_types: the {robot} can grasp none of them (its gripper opens "
                               f"{cap.gripper_opening_m:.2f} m, it lifts {cap.payload_kg:.2f} kg)")
    colors = list(lex.colors)
    robot_pose = (_round(rng.uniform(x0 + 1.5, x1 - 1.5)) if x1 - x0 > 3 else (x0 + x1) / 2,
                  _round(rng.uniform(y0 + 1.5, y1 - 1.5)) if y1 - y0 > 3 else (y0 + y1) / 2,
                  _round(rng.uniform(-math.pi, math.pi)))
    footprint = ROBOT_FOOTPRINTS[robot]
    margin = DEFAULT_GAP / 2.0
    floor: list[dict] = []  # what stands on the floor (furniture and floor items)
    tops: dict[str, list[dict]] = {}  # surface name -> what rests on it
    objects: list[dict] = []
    counts: dict[str, int] = {}

    def new(otype: str, size, pose, rests_on: str | None = None) -> dict:
        color = colors[int(rng.integers(len(colors)))]
        base = f"{color}_{otype}"
        counts[base] = counts.get(base, 0) + 1
        o = {"name": base if counts[base] == 1 else f"{base}_{counts[base]}", "type": otype, "color": color,
             "size": [float(s) for s in size], "pose": list(pose)}
        if rests_on is not None:
            o["rests_on"] = rests_on
            tops.setdefault(rests_on, []).append(o)
        objects.append(o)
        return o

    def furniture(otype: str, top_limit: float) -> list[float]:
        default = lex.types[otype].size
        sxy = rng.uniform(*SIZE_SCALE_XY)
        height = min(default[2] * rng.uniform(*SIZE_SCALE_Z), top_limit)
        return [_round(default[0] * sxy), _round(default[1] * sxy), math.floor(height * 100) / 100]

    def on_floor(otype: str, size) -> dict:
        pose = _place(rng, size, bounds, robot_pose, footprint, floor, margin)
        if pose is None:
            raise SamplerError(f"no room on the floor for a {otype} in workspace {list(workspace)}; use fewer "
                               f"objects or a larger workspace")
        o = new(otype, size, pose)
        floor.append(o)
        return o

    surfaces = [on_floor(t, furniture(t, max_top)) for t in
                (surface_types[int(rng.integers(len(surface_types)))] for _ in range(n_surfaces))]
    for _ in range(n_obstacles):
        t = obstacle_types[int(rng.integers(len(obstacle_types)))]
        on_floor(t, furniture(t, math.inf))

    def on_top(otype: str, size, support: dict) -> dict | None:
        pose = _place_on_top(rng, size, support, tops.get(support["name"], []))
        return None if pose is None else new(otype, size, pose, support["name"])

    def small(otype: str, stackable: bool) -> None:
        size = lex.types[otype].size
        if stackable and otype == "block" and rng.random() < stack_prob:
            blocks = [o for o in objects if o["type"] == "block" and not tops.get(o["name"])
                      and _top_of(o, objects) + size[2] <= max_top]
            if blocks and rng.random() < 0.5:  # a block on a block: the same footprint
                below = blocks[int(rng.integers(len(blocks)))]
                new(otype, size, list(below["pose"]), below["name"])
                return
            roomy = [s for s in surfaces if _top_of(s, objects) + CRATE_SIZE[2] <= max_top]
            if roomy:
                crate = on_top("box", CRATE_SIZE, roomy[int(rng.integers(len(roomy)))])
                if crate is not None and on_top(otype, size, crate) is not None:
                    return
        if surfaces and not (rng.random() < floor_prob):
            for k in rng.permutation(len(surfaces)):
                if on_top(otype, size, surfaces[int(k)]) is not None:
                    return
        on_floor(otype, size)

    for _ in range(n_items):
        small(item_types[int(rng.integers(len(item_types)))], stackable=True)
    for _ in range(n_clutter):
        small(clutter_types[int(rng.integers(len(clutter_types)))], stackable=False)
    data = {"robot": robot, "robot_pose": list(robot_pose), "workspace": [x0, x1, y0, y1], "objects": objects}
    label = "generator" if isinstance(seed, np.random.Generator) else str(seed)
    return parse_scene(data, source=f"<sampled schema-3 scene, seed {label}>", lexicon=lex)


def _top_of(o: dict, objects: list[dict]) -> float:
    """Height of a sampled object's top (its supports' heights added up)."""
    by_name = {x["name"]: x for x in objects}
    h, cur = 0.0, o
    while cur is not None:
        h += cur["size"][2]
        cur = by_name.get(cur.get("rests_on"))
    return h


def _place_on_top(rng, size, support: dict, resting: list[dict]):
    """A pose (world x, y, yaw) for a small thing inside `support`'s top, clear of what rests there."""
    hx, hy = support["size"][0] / 2 - TOP_INSET_M, support["size"][1] / 2 - TOP_INSET_M
    sx, sy, syaw = support["pose"]
    c, s = math.cos(syaw), math.sin(syaw)
    for _ in range(MAX_ATTEMPTS // 5):
        yaw = _round(rng.uniform(-math.pi, math.pi))
        u, v = rng.uniform(-hx, hx), rng.uniform(-hy, hy)
        pose = (_round(sx + c * u - s * v), _round(sy + s * u + c * v), yaw)
        local = np.abs(geometry_to_local(rect_corners(pose, size), support["pose"]))
        if (local > np.array([hx, hy])).any():
            continue
        if any(rects_overlap(o["pose"], o["size"], pose, size, ITEM_GAP_M / 2) for o in resting):
            continue
        return pose
    return None
