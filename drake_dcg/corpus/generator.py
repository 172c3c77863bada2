"""Corpus generation in the paper's manner: scene, template, objects, sentences.

Each unit of work (one scene and the items drawn in it) has its own seed
derived from (corpus name, corpus seed, unit index), so a corpus is the same
whatever the number of workers or the load, and results are written in index
order. An item: sample a constraint-set template, fill it with scene objects
(checking that some base pose can satisfy it), optionally plan it (unplannable
pairs are discarded and logged), then write several instructions with their
phrase annotations.
"""
from __future__ import annotations

import hashlib
import logging
import math
import random
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Callable, Iterable

import numpy as np

from drake_dcg import geometry
from drake_dcg.corpus.grammar import Grammar, RealizeError
from drake_dcg.corpus.io import write_jsonl
from drake_dcg.corpus.phrases import Words, flatten
from drake_dcg.corpus.refer import Describer
from drake_dcg.corpus.staged import FORMS, make_staged_item
from drake_dcg.corpus.templates import (CORPUS_A_TEMPLATES, CORPUS_B_WEIGHTS, SIDES, TEMPLATES, Goal,
                                        Template, draw_distance, goal_constraints)
from drake_dcg.lexicon import load_lexicon
from drake_dcg.geometry import rects_overlap
from drake_dcg.scene.schema import ROBOT_FOOTPRINTS, Scene, SceneError, parse_scene
from drake_dcg.symbols import Constraint, find_conflicts, with_implicit_constraints
from drake_dcg.world import WorldModel

log = logging.getLogger(__name__)

BASE_CLEARANCE_M = 0.38  # base origin to an object's footprint, for the feasibility pre-check
GRID_STEP_M = 0.1


class GenerationError(ValueError):
    """A corpus request that cannot be honoured (unknown name, bad size)."""


@dataclass(frozen=True)
class CorpusConfig:
    """Shape of a named corpus."""

    name: str
    n_scenes: int
    items_per_scene: int
    instructions_per_item: int
    objects: tuple[int, int]  # min, max objects per scene
    youbot_fraction: float
    focused_fraction: float  # scenes drawn from a few types (several boxes, several chairs)
    duplicate_fraction: float  # scenes where two objects share type and colour
    colorless_prob: float
    cluster_fraction: float  # scenes where one object is moved next to a landmark
    templates: tuple[str, ...] | None  # fixed cycle (corpus A) or None: weighted draw (corpus B)
    variation: float
    staged_per_scene: int = 0  # schema 2: examples of stages and alternatives per scene (corpus.staged)


CORPORA = {
    # 8 templates x 16 scenes x 3 instructions = 384 examples.
    "A": CorpusConfig("A", 16, 8, 3, (4, 6), 0.0, 0.3, 0.0, 0.0, 0.0, CORPUS_A_TEMPLATES, 0.25),
    # 300 scenes x 4 items x 2 instructions = 2400 examples, both robots.
    # 400 scenes x 4 items x 2 instructions, both robots, and 1 example a scene of SPEC 8.2/8.3's
    # stages and alternatives (corpus.staged).
    "B": CorpusConfig("B", 400, 4, 2, (3, 8), 0.3, 0.45, 0.35, 0.08, 0.35, None, 0.35, staged_per_scene=1),
}


def derive_seed(*parts: Any) -> int:
    """A 63-bit seed from any parts (stable across processes and Python versions)."""
    h = hashlib.sha256("/".join(str(p) for p in parts).encode()).digest()
    return int.from_bytes(h[:8], "little") >> 1


def default_scene_fn(seed: int, n_objects: int, robot: str, **kwargs) -> Scene:
    from drake_dcg.scene.sampler import sample_scene  # the scene sampler's public interface

    return sample_scene(seed, n_objects, robot=robot, **kwargs)


def _focused_types(rng: random.Random, all_types: list[str]) -> list[str]:
    """A small pool of types (with repeats) so scenes hold several objects of one type."""
    k = rng.randint(1, 3)
    pool = rng.sample(all_types, k)
    return pool * 2 + rng.sample(all_types, 2)


_LANDMARK_TYPES = ("table", "couch", "fridge", "sink", "chair", "barrel")


def _cluster(scene: Scene, rng: random.Random, mover: str | None = None) -> Scene:
    """Move one object next to a landmark, so relational NPs ("the box near the table") have a use."""
    objs = list(scene.objects)
    if len(objs) < 2:
        return scene
    names = [o.name for o in objs]
    m_name = mover if mover in names else rng.choice(names)
    landmarks = [o for o in objs if o.name != m_name]
    big = [o for o in landmarks if o.type in _LANDMARK_TYPES]
    lm = rng.choice(big if big and rng.random() < 0.7 else landmarks)
    m = next(o for o in objs if o.name == m_name)
    x0, x1, y0, y1 = scene.workspace
    robot_fp = ROBOT_FOOTPRINTS[scene.robot]
    for _ in range(40):
        # A point just outside the landmark's footprint, on a random side, in its frame.
        side = rng.choice(["front", "back", "left", "right"])
        gap = rng.uniform(0.3, 0.6)
        hx, hy = lm.size[0] / 2, lm.size[1] / 2
        mx, my = max(m.size[0], m.size[1]) / 2, max(m.size[0], m.size[1]) / 2
        along = rng.uniform(-0.3, 0.3)
        local = {"front": (hx + gap + mx, along * hy), "back": (-hx - gap - mx, along * hy),
                 "left": (along * hx, hy + gap + my), "right": (along * hx, -hy - gap - my)}[side]
        c, s_ = math.cos(lm.pose[2]), math.sin(lm.pose[2])
        px = lm.pose[0] + c * local[0] - s_ * local[1]
        py = lm.pose[1] + s_ * local[0] + c * local[1]
        pose = (round(px, 3), round(py, 3), round(rng.uniform(-math.pi, math.pi), 3))
        if not (x0 + 0.5 < px < x1 - 0.5 and y0 + 0.5 < py < y1 - 0.5):
            continue
        if rects_overlap(pose, m.size, scene.robot_pose, robot_fp, margin=0.35):
            continue
        if any(rects_overlap(pose, m.size, o.pose, o.size, margin=0.12) for o in objs if o.name != m_name):
            continue
        moved = [replace(o, pose=pose) if o.name == m_name else o for o in objs]
        try:  # the scene rules decide (a rotated footprint may still reach out of the workspace)
            return parse_scene(scene.with_objects(moved).to_dict(), scene.source)
        except SceneError:
            continue
    return scene


def _duplicate_colours(scene: Scene, rng: random.Random) -> Scene:
    """Recolour one object like another of its type, so only size or a relation tells them apart."""
    by_type: dict[str, list] = {}
    for o in scene.objects:
        by_type.setdefault(o.type, []).append(o)
    groups = [g for g in by_type.values() if len(g) >= 2 and g[0].color is not None]
    if not groups:
        return scene
    group = rng.choice(groups)
    src, dst = rng.sample(group, 2)
    names = set(scene.names) - {dst.name}
    base = f"{src.color}_{dst.type}" if src.color else dst.type
    new_name, k = base, 2
    while new_name in names:
        new_name, k = f"{base}_{k}", k + 1
    objs = [replace(o, name=new_name, color=src.color) if o.name == dst.name else o for o in scene.objects]
    out = parse_scene(scene.with_objects(objs).to_dict(), scene.source)
    # Often place one of the twins by a landmark, so a relation tells them apart.
    if rng.random() < 0.6:
        out = _cluster(out, rng, mover=rng.choice([new_name, src.name]))
    return out


# -- feasibility pre-check (no Drake) -----------------------------------------
def _grid(world: WorldModel) -> np.ndarray:
    x0, x1, y0, y1 = world.workspace
    xs = np.arange(x0 + 0.3, x1 - 0.3 + 1e-9, GRID_STEP_M)
    ys = np.arange(y0 + 0.3, y1 - 0.3 + 1e-9, GRID_STEP_M)
    gx, gy = np.meshgrid(xs, ys)
    return np.stack([gx.ravel(), gy.ravel()], axis=1)


def admissible_base_positions(world: WorldModel, constraints: Iterable[Constraint]) -> np.ndarray:
    """Grid base positions meeting every terminal base relation and path proximity, clear of objects.

    A cheap necessary condition for a plan; gripper and orientation relations
    are left to the planner (the arm and yaw can usually meet them).
    """
    pts = _grid(world)
    ok = np.ones(len(pts), dtype=bool)
    for o in world.objects:
        ok &= np.asarray(geometry.rect_distance(pts, o.pose, o.size)) >= BASE_CLEARANCE_M
    for c in constraints:
        if c.parent != "base":
            continue
        o = world.object(c.child)
        if c.relation == "proximity":
            d = np.asarray(geometry.rect_distance(pts, o.pose, o.size))
            ok &= (d <= c.bound - 0.05) if c.expression == "active" else (d >= c.bound + 0.1)
        elif c.relation in ("half_plane_x", "half_plane_y"):
            local = geometry.to_local(pts, o.pose)
            v = local[:, 0] if c.relation == "half_plane_x" else local[:, 1]
            ok &= (v > 0.05) if c.expression == "active" else (v < -0.05)
    return pts[ok]


def feasible(world: WorldModel, explicit: list[Constraint]) -> bool:
    """No logical conflict, path constraints hold at the start, and some base position fits."""
    if find_conflicts(explicit):
        return False
    start = np.array(world.robot_pose[:2])
    for c in explicit:
        if c.window == "path" and c.relation == "proximity" and c.parent == "base" and c.expression == "inverted":
            if world.object(c.child).footprint_distance(start) < c.bound + 0.2:
                return False
    return len(admissible_base_positions(world, explicit)) > 0


# -- one item ------------------------------------------------------------------
def _fill(template: Template, world: WorldModel, rng: random.Random) -> tuple[list[Goal], Goal | None] | None:
    names = list(world.names)
    if len(names) < template.n_objects:
        return None
    for _ in range(30):
        plural: tuple[str, ...] = ()
        pool = names
        if template.plural_slot is not None:  # every object of one type with two or more (SPEC 8.4)
            by_type: dict[str, list[str]] = {}
            for o in world.objects:
                by_type.setdefault(o.type, []).append(o.name)
            types = sorted(t for t, ns in by_type.items() if len(ns) >= 2)
            if not types:
                return None
            plural = tuple(by_type[rng.choice(types)])
            pool = [n for n in names if n not in plural]
            if len(pool) < template.n_objects:
                continue
        chosen = rng.sample(pool, template.n_objects)
        goals, mod = template.instantiate(chosen, plural)
        # Sides are redrawn outside the four single-side templates, so every side appears everywhere.
        if template.name not in SIDES:
            goals = [Goal(g.kind, g.targets, rng.choice(SIDES)) if g.side else g for g in goals]
        if mod is not None and mod.kind == "while_side":  # "while staying to the left of X"
            mod = Goal(mod.kind, mod.targets, rng.choice(SIDES))
        goals = [draw_distance(g, rng) for g in goals]  # SPEC 8.1 goals get a stated distance
        mod = draw_distance(mod, rng) if mod is not None else None
        explicit = [c for g in goals for c in goal_constraints(g)]
        if mod is not None:
            explicit += goal_constraints(mod)
        if feasible(world, explicit):
            return goals, mod
    return None


def make_item(scene: Scene, template: Template, item_seed: int, n_instructions: int, *,
              words: Words, variation: float, plan: bool = False) -> list[dict[str, Any]]:
    """Examples (SPEC section 7 cases + annotations) for one template in one scene; [] if none fit."""
    rng = random.Random(item_seed)
    world = WorldModel.from_scene(scene)
    filled = _fill(template, world, rng)
    if filled is None:
        log.info("template %s does not fit scene (seed %d); skipped", template.name, item_seed)
        return []
    goals, mod = filled
    explicit = [c for g in goals for c in goal_constraints(g)]
    if mod is not None:
        explicit += goal_constraints(mod)
    full = with_implicit_constraints(explicit, world.names)
    plan_info = None
    if plan:
        plan_info = _plan(world, full)
        if not plan_info["success"]:
            log.warning("unplannable: template %s, seed %d: %s", template.name, item_seed, plan_info["why"])
            return []
    out: list[dict[str, Any]] = []
    seen: set[str] = set()
    for attempt in range(6 * n_instructions):
        if len(out) == n_instructions:
            break
        sub = random.Random(derive_seed(item_seed, "sentence", attempt))
        grammar = Grammar(words, Describer(world, words, sub, variation=variation), sub)
        try:
            root = grammar.sentence(goals, mod)
        except RealizeError:
            continue
        tokens, annotations, tree = flatten(root)
        sentence = " ".join(tokens)
        if sentence in seen:
            continue
        seen.add(sentence)
        ex = {
            "instruction": sentence,
            "constraints": [c.to_dict() for c in full],
            "phrases": annotations,
            "tree": tree,
            "template": template.name,
        }
        if plan_info is not None:
            ex["plan"] = plan_info
        out.append(ex)
    return out


def _plan(world: WorldModel, constraints: list[Constraint]) -> dict[str, Any]:
    from drake_dcg.planning.planner import plan as plan_fn  # the planner's public interface

    try:
        result = plan_fn(world, constraints)
    except Exception as e:  # a planner failure is a discarded item, not a crashed corpus
        return {"success": False, "why": f"{type(e).__name__}: {e}"}
    ok = bool(getattr(result, "success", False))
    return {"success": ok, "why": "" if ok else str(getattr(result, "message", "") or "no plan")}


# -- one unit (a scene and its items) -----------------------------------------
def _unit_task(_state, args) -> list[dict[str, Any]]:
    """`_unit` as a drake_dcg.workers task (no per-worker state)."""
    return _unit(args)


def _manipulation_task(_state, args) -> list[dict[str, Any]]:
    """Corpus C's unit (drake_dcg.corpus.manipulation) as a drake_dcg.workers task."""
    from drake_dcg.corpus.manipulation import manipulation_unit

    return manipulation_unit(args)


def _unit(args) -> list[dict[str, Any]]:
    name, seed, index, plan, scene_fn = args
    cfg = CORPORA[name]
    words = Words.from_lexicon(load_lexicon())
    unit_seed = derive_seed("corpus", name, seed, "scene", index)
    rng = random.Random(unit_seed)
    robot = "youbot" if rng.random() < cfg.youbot_fraction else "mobile_manipulator"
    n_obj = rng.randint(*cfg.objects)
    scene_seed = derive_seed(unit_seed, "scene")
    if scene_fn is not None:
        scene = scene_fn(scene_seed, n_obj, robot)
    else:
        kwargs: dict[str, Any] = {"colorless_prob": cfg.colorless_prob}
        if rng.random() < cfg.focused_fraction:
            from drake_dcg.scene.sampler import earlier_types  # schema 3's types are corpus C's

            kwargs["types"] = _focused_types(rng, sorted(earlier_types()))
        scene = default_scene_fn(scene_seed, n_obj, robot, **kwargs)
    if rng.random() < cfg.duplicate_fraction:
        scene = _duplicate_colours(scene, rng)
    if rng.random() < cfg.cluster_fraction:
        scene = _cluster(scene, rng)
    scene_dict = scene.to_dict()
    examples: list[dict[str, Any]] = []
    if cfg.templates is not None:
        chosen = [cfg.templates[j % len(cfg.templates)] for j in range(cfg.items_per_scene)]
    else:
        names, weights = zip(*CORPUS_B_WEIGHTS.items())
        chosen = rng.choices(names, weights=weights, k=cfg.items_per_scene)
    for j, tname in enumerate(chosen):
        item_seed = derive_seed(unit_seed, "item", j)
        template = TEMPLATES[tname]
        exs = make_item(scene, template, item_seed, cfg.instructions_per_item, words=words,
                        variation=cfg.variation, plan=plan)
        if not exs and cfg.templates is not None:
            # Corpus A keeps its shape: retry the template with fresh object draws.
            for retry in range(1, 6):
                exs = make_item(scene, template, derive_seed(item_seed, "retry", retry),
                                cfg.instructions_per_item, words=words, variation=cfg.variation, plan=plan)
                if exs:
                    break
        for k, ex in enumerate(exs):
            ex_id = f"{name}-{index:04d}-{j}-{k}"
            examples.append({"id": ex_id, "scene": scene_dict, **ex,
                             "meta": {"corpus": name, "corpus_seed": seed, "scene_index": index,
                                      "item": j, "item_seed": item_seed, "robot": robot}})
    examples += _staged_unit(cfg, scene, unit_seed, index, seed, robot)
    return examples


def _staged_unit(cfg: CorpusConfig, scene: Scene, unit_seed: int, index: int, seed: int,
                 robot: str) -> list[dict[str, Any]]:
    """The unit's examples of SPEC 8.2/8.3's forms (drake_dcg.corpus.staged)."""
    out: list[dict[str, Any]] = []
    if not cfg.staged_per_scene:
        return out
    world = WorldModel.from_scene(scene)
    words = Words.from_lexicon(load_lexicon())
    forms, weights = zip(*FORMS.items())
    for j in range(cfg.staged_per_scene):
        item_seed = derive_seed(unit_seed, "staged", j)
        rng = random.Random(item_seed)
        form = rng.choices(forms, weights=weights, k=1)[0]
        ex = make_staged_item(world, rng, words, form, variation=cfg.variation)
        if ex is not None:
            out.append({"id": f"{cfg.name}-{index:04d}-s{j}", "scene": scene.to_dict(), **ex, "template": form,
                        "meta": {"corpus": cfg.name, "corpus_seed": seed, "scene_index": index,
                                 "item": f"s{j}", "item_seed": item_seed, "robot": robot}})
    return out


def generate_examples(name: str, *, seed: int = 0, workers: int | None = 1, plan: bool = False,
                      n: int | None = None, progress: bool = True,
                      scene_fn: Callable[[int, int, str], Scene] | None = None,
                      ray: str | None = None) -> list[dict[str, Any]]:
    """The examples of corpus `name` ("A", "B" or "C", SPEC 9.8's manipulation), in index order. `n` caps the number of scenes.

    Scenes are generated by `drake_dcg.workers` (`workers` local processes, or Ray at the
    address `ray`): each scene's items derive their seeds from the scene's index, so the
    corpus is the same on every engine."""
    from drake_dcg.corpus.manipulation import MANIPULATION_CORPORA  # corpus C: SPEC 9.8's manipulation

    if name not in CORPORA and name not in MANIPULATION_CORPORA:
        raise GenerationError(f"unknown corpus '{name}' (known: {', '.join([*CORPORA, *MANIPULATION_CORPORA])})")
    manipulation = name in MANIPULATION_CORPORA
    cfg = MANIPULATION_CORPORA[name] if manipulation else CORPORA[name]
    if manipulation and (plan or scene_fn is not None):
        raise GenerationError(f"corpus {name}: --plan and scene_fn apply to corpora A and B only")
    n_units = cfg.n_scenes if n is None else int(n)
    if n_units <= 0:
        raise GenerationError(f"corpus {name}: n must be a positive number of scenes, got {n}")
    tasks = [(name, seed, i, plan, scene_fn) for i in range(n_units)]
    unit, unit_task = (_unit, _unit_task)
    if manipulation:
        from drake_dcg.corpus.manipulation import manipulation_unit

        unit, unit_task = manipulation_unit, _manipulation_task
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=n_units, desc=f"corpus {name}", unit="scene")
    from drake_dcg.workers import Done, in_order, run_tasks

    results: list[list[dict[str, Any]]] = []
    try:
        if (workers or 1) <= 1 and not ray:  # here, so that an error keeps its type and traceback
            outcomes: Iterable[Any] = (Done(i, unit(t)) for i, t in enumerate(tasks))
        else:
            outcomes = in_order(run_tasks(unit_task, tasks, workers=workers, ray=ray))
        for o in outcomes:
            if not isinstance(o, Done):
                raise RuntimeError(f"corpus {name}: scene {o.index} failed: {o.error}")
            results.append(o.value)
            if bar:
                bar.update()
    finally:
        if bar:
            bar.close()
    return [ex for r in results for ex in r]


def generate(name: str, out: Path, *, seed: int = 0, workers: int | None = 1, plan: bool = False,
             n: int | None = None, progress: bool = True, ray: str | None = None) -> Path:
    """Generate corpus `name` ("A" | "B" | "C") into the JSON Lines file `out` (written atomically)."""
    examples = generate_examples(name, seed=seed, workers=workers, plan=plan, n=n, progress=progress, ray=ray)
    return write_jsonl(Path(out), examples)


def corpus_stats(examples: list[dict[str, Any]]) -> dict[str, Any]:
    """Counts by template, robot and phenomenon, for docs and tests."""
    by_template: dict[str, int] = {}
    robots: dict[str, int] = {}
    phen = {"np_conjunction": 0, "vp_conjunction": 0, "relational_np": 0, "size_word": 0,
            "path_window": 0, "gripper": 0, "with_phrase": 0,
            "refusal": 0}
    for ex in examples:
        by_template[ex.get("template", "?")] = by_template.get(ex.get("template", "?"), 0) + 1
        r = ex["scene"]["robot"] if isinstance(ex["scene"], dict) else "?"
        robots[r] = robots.get(r, 0) + 1
        tree = ex.get("tree", "")
        phen["np_conjunction"] += "(NP (NP" in tree and "(CC and) (NP" in tree
        phen["vp_conjunction"] += "(VP (VP" in tree
        phen["relational_np"] += ("(NP (NP" in tree and ("(PP" in tree.split("(NP (NP", 1)[1][:400]))
        phen["size_word"] += "(JJS" in tree or "(JJR" in tree or any(
            f"(JJ {s})" in tree for s in ("big", "large", "small", "little", "tall", "short"))
        phen["path_window"] += any(c["window"] == "path" and c["relation"] == "proximity"
                                   for c in ex.get("constraints") or [])
        phen["gripper"] += any(c["parent"] == "gripper" for c in ex.get("constraints") or [])
        phen["refusal"] += "exit" in ex  # corpus C's SPEC 9.7 refusal cases
        phen["with_phrase"] += "(IN with)" in tree
    return {"n": len(examples), "templates": dict(sorted(by_template.items())), "robots": robots,
            "phenomena": phen}
