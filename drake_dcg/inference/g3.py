"""The paper's G3 baseline (Generalized Grounding Graphs, Tellex et al. 2011).

Every phrase is one unknown variable over whole groundings: an NP (PP) over
sets of objects (regions), as in `HybridG3DCG`; a VP over whole candidate
trajectories, produced by a callback `trajectory_candidates(world) ->
list[CandidateTrajectory]` (each: the constraint set it was planned for and
where it ends: base pose, gripper position, objects touched). VP features are
computed on the trajectory: where it ends relative to each object (near, far,
each side, facing, gripper near), what it touches, what its path keeps clear
of, against the children's groundings, crossed with the phrase's language
features.

`endpoint_candidates` is the default, IK-free "endpoint stand-in": for each
constraint-set template (SPEC section 5's rows, their conjunctions and
while/without combinations) instantiated with the scene's objects, a
plausible endpoint computed geometrically. Its cost grows with the square of
the number of objects, which is the paper's point about G3.

The VP factor is a softmax over the trajectory variable, trained by L-BFGS on
the conditional log-likelihood of the annotated verb phrases' trajectories
(the one planned for the annotated set) without materialising the
language x trajectory-feature conjunctions (`GroupedBilinearModel`). The grounded set is the root
verb phrase's trajectory's set, plus the implicit collision constraints.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Callable

import numpy as np
import scipy.sparse as sp

from drake_dcg import features as F
from drake_dcg import geometry
from drake_dcg.factors import GroupedBilinearModel
from drake_dcg.inference.dcg import _Alternatives
from drake_dcg.inference.hybrid import HybridG3DCG
from drake_dcg.inference.space import VALUES
from drake_dcg.symbols import (ORIENTATION_ACTIVE_DEG, PROXIMITY_BASE_ACTIVE_M, PROXIMITY_BASE_INVERTED_M,
                               PROXIMITY_GRIPPER_ACTIVE_M, Constraint)
from drake_dcg.world import WorldModel


@dataclass(frozen=True)
class CandidateTrajectory:
    """A candidate motion: the explicit constraint set it was planned for and where it ends."""

    constraints: frozenset[Constraint]
    base_pose: tuple[float, float, float]
    gripper: tuple[float, float, float]
    touched: frozenset[str] = frozenset()
    path_clear: frozenset[str] = frozenset()  # objects the path keeps >= 2 m from
    no_touch: frozenset[str] = frozenset()  # objects the plan must never touch (explicitly asked)


# ---------------------------------------------------------------------------
# The default endpoint stand-in

STANDOFF_M = 0.45  # base origin's distance from the footprint when approaching
AWAY_M = PROXIMITY_BASE_INVERTED_M + 0.4
SIDES = {"front": (1, 0), "back": (-1, 0), "left": (0, 1), "right": (0, -1)}
SIDE_CONSTRAINT = {"front": ("half_plane_x", "active"), "back": ("half_plane_x", "inverted"),
                   "left": ("half_plane_y", "active"), "right": ("half_plane_y", "inverted")}


def _side_point(o, side: str) -> np.ndarray:
    ax, ay = SIDES[side]
    local = np.array([ax * (o.size[0] / 2 + STANDOFF_M), ay * (o.size[1] / 2 + STANDOFF_M)])
    return geometry.rotation(o.pose[2]) @ local + np.array(o.pose[:2])


def _closest_on(o, p) -> np.ndarray:
    """The point of o's footprint closest to p."""
    local = o.in_frame(p)
    half = np.array(o.size[:2]) / 2
    return geometry.rotation(o.pose[2]) @ np.clip(local, -half, half) + np.array(o.pose[:2])


def _yaw_to(p, target) -> float:
    return math.atan2(target[1] - p[1], target[0] - p[0])


def endpoint_candidates(world: WorldModel) -> list[CandidateTrajectory]:
    """One stand-in trajectory per template x objects (SPEC section 5 rows and their combinations)."""
    objs = list(world.objects)
    start = np.array(world.robot_pose[:2])
    tuck = lambda p, yaw: (p[0] + 0.3 * math.cos(yaw), p[1] + 0.3 * math.sin(yaw), 0.9)

    def near_point(o):
        pts = {s: _side_point(o, s) for s in SIDES}
        return min(pts.values(), key=lambda p: float(np.linalg.norm(p - start)))

    def away_point(o):
        c = np.array(o.pose[:2])
        if o.footprint_distance(start) >= AWAY_M:
            return start.copy()
        u = start - c
        u = u / (np.linalg.norm(u) or 1.0) if np.linalg.norm(u) > 1e-9 else np.array([-1.0, 0.0])
        return c + u * (AWAY_M + math.hypot(o.size[0], o.size[1]) / 2)

    def grip_point(o, base):
        local = o.in_frame(base)
        half = np.array(o.size[:2]) / 2
        closest_local = np.clip(local, -half, half)
        closest = geometry.rotation(o.pose[2]) @ closest_local + np.array(o.pose[:2])
        return closest, min(o.size[2], 0.75)

    def C(rel, parent, child, window="terminal", expr="active"):
        return Constraint(rel, parent, child, window, expr)

    goals: dict[str, list] = {}  # per object: (kind, constraints, base point, yaw, gripper, touched)
    for o in objs:
        c = np.array(o.pose[:2])
        out = []
        p = near_point(o)
        out.append(("near", [C("proximity", "base", o.name)], p, _yaw_to(p, c), None, ()))
        for s in SIDES:
            rel, expr = SIDE_CONSTRAINT[s]
            p = _side_point(o, s)
            out.append((s, [C("proximity", "base", o.name), C(rel, "base", o.name, "terminal", expr)], p,
                        _yaw_to(p, c), None, ()))
        p = away_point(o)
        out.append(("away", [C("proximity", "base", o.name, "terminal", "inverted")], p,
                    _yaw_to(c, p), None, ()))
        out.append(("face", [C("orientation", "base", o.name)], start.copy(), _yaw_to(start, c), None, ()))
        p = near_point(o)
        g, z = grip_point(o, p)
        out.append(("touch", [C("contact", "gripper", o.name)], p, _yaw_to(p, c), (g[0], g[1], z), (o.name,)))
        out.append(("gripper_near", [C("proximity", "gripper", o.name)], p, _yaw_to(p, c),
                    (g[0], g[1], z + 0.05), ()))
        goals[o.name] = out

    cands: list[CandidateTrajectory] = []

    def add(cs, p, yaw, grip, touched=(), clear=(), no_touch=()):
        grip = grip if grip is not None else tuck(p, yaw)
        cands.append(CandidateTrajectory(frozenset(cs), (float(p[0]), float(p[1]), float(yaw)),
                                         tuple(float(v) for v in grip), frozenset(touched), frozenset(clear),
                                         frozenset(no_touch)))

    for o in objs:
        for kind, cs, p, yaw, grip, touched in goals[o.name]:
            add(cs, p, yaw, grip, touched)
        add([C("proximity", "base", o.name, "path", "inverted")], start, world.robot_pose[2], None,
            clear=(o.name,))
        add([C("contact", "robot", o.name, "path", "inverted")], start, world.robot_pose[2], None,
            no_touch=(o.name,))
    for i, x in enumerate(objs):
        gx = {k: (cs, p, yaw, grip, t) for k, cs, p, yaw, grip, t in goals[x.name]}
        for j, y in enumerate(objs):
            if i == j:
                continue
            cy = np.array(y.pose[:2])
            if i < j:  # near both: midway across the gap between the two footprints
                p = (_closest_on(x, cy) + _closest_on(y, np.array(x.pose[:2]))) / 2
                add(gx["near"][0] + goals[y.name][0][1], p, _yaw_to(p, cy), None)
            away_y = C("proximity", "base", y.name, "path", "inverted")
            for k in ("near", "front", "back", "left", "right", "touch"):
                cs, p, yaw, grip, t = gx[k]
                add(cs + [away_y], p, yaw, grip, t, clear=(y.name,))
            cs, p, yaw, grip, t = gx["near"]
            add(cs + [C("contact", "robot", y.name, "path", "inverted")], p, yaw, grip, t, no_touch=(y.name,))
            face_y = C("orientation", "base", y.name)
            for k in ("near", "front", "back", "left", "right", "gripper_near", "away"):
                cs, p, yaw, grip, t = gx[k]
                add(cs + [face_y], p, _yaw_to(p, cy), grip, t)
    return cands


# ---------------------------------------------------------------------------
# Trajectory features

RELATIONS = ("end_near", "end_far", "end_front", "end_back", "end_left", "end_right", "facing", "grip_near",
             "touch", "path_clear", "no_touch", "moved_away", "moved_closer")
HALF_PLANE_MARGIN_M = 0.05  # an endpoint on a half-plane's border is on neither side
MOVED_M = 0.5  # change of distance to an object that counts as moving away from / closer to it


def trajectory_relations(cands: list[CandidateTrajectory], world: WorldModel) -> np.ndarray:
    """Boolean (trajectories x objects x RELATIONS): where each trajectory ends relative to each object."""
    objs = world.objects
    names = [o.name for o in objs]
    T, N = len(cands), len(objs)
    base = np.array([c.base_pose for c in cands], float).reshape(T, 3)
    grip = np.array([c.gripper for c in cands], float).reshape(T, 3)
    R = np.zeros((T, N, len(RELATIONS)), bool)
    for j, o in enumerate(objs):
        d = geometry.rect_distance(base[:, :2], o.pose, o.size)
        local = geometry.to_local(base[:, :2], o.pose)
        near = d <= PROXIMITY_BASE_ACTIVE_M
        R[:, j, 0] = near
        R[:, j, 1] = d >= PROXIMITY_BASE_INVERTED_M
        R[:, j, 2] = near & (local[:, 0] > HALF_PLANE_MARGIN_M)
        R[:, j, 3] = near & (local[:, 0] < -HALF_PLANE_MARGIN_M)
        R[:, j, 4] = near & (local[:, 1] > HALF_PLANE_MARGIN_M)
        R[:, j, 5] = near & (local[:, 1] < -HALF_PLANE_MARGIN_M)
        a = np.arctan2(o.pose[1] - base[:, 1], o.pose[0] - base[:, 0]) - base[:, 2]
        R[:, j, 6] = np.abs(np.arctan2(np.sin(a), np.cos(a))) <= math.radians(ORIENTATION_ACTIVE_DEG)
        R[:, j, 7] = geometry.box_distance_3d(grip, o.pose, o.size) <= PROXIMITY_GRIPPER_ACTIVE_M
        d0 = o.footprint_distance(world.robot_pose[:2])
        R[:, j, 11] = d - d0 >= MOVED_M
        R[:, j, 12] = d0 - d >= MOVED_M
    index = {n: j for j, n in enumerate(names)}
    for t, c in enumerate(cands):
        for n in c.touched:
            R[t, index[n], 8] = True
        for n in c.path_clear:
            R[t, index[n], 9] = True
        for n in c.no_touch:
            R[t, index[n], 10] = True
    return R


def g3_kinds(region_relations) -> tuple[str, ...]:
    return ("obj", *(f"reg={r}" for r in region_relations), "vp", "none")


def g3_templates(region_relations) -> tuple[str, ...]:
    out = ["const", "covers_child_vps"] + [f"size={n}" for n in (1, 2, 3, 4)]
    out += [f"size={n}&{k}" for n in (1, 2, 3, 4) for k in g3_kinds(region_relations)]
    for r in RELATIONS:
        for k in g3_kinds(region_relations):
            out += [f"any:{r}&{k}", f"all:{r}&{k}"]
    return tuple(out)


class G3(HybridG3DCG):
    kind = "g3"

    def __init__(self, beam_width: int = 4, k_parses: int = 5, l2: float = 1.0, max_iter: int = 500,
                 space=None, lexicon=None, power_set_max: int = 6,
                 trajectory_candidates: Callable[[WorldModel], list[CandidateTrajectory]] | None = None):
        super().__init__(beam_width, k_parses, l2, max_iter, space, lexicon, power_set_max)
        self.trajectory_candidates = trajectory_candidates

    # -- per-scene trajectories ------------------------------------------------
    def _trajectories(self, scene):
        cache = self.__dict__.setdefault("_traj_cache", {})
        key = (scene.world, scene.space.config)
        hit = cache.get(key)
        if hit is None:
            make = self.trajectory_candidates or endpoint_candidates
            space = scene.space
            cands, sets = [], []
            for c in make(scene.world):
                try:  # candidates planned for constraints outside this space are not groundings here
                    sets.append(tuple(sorted((space.variable_index(x.key), VALUES.index(x.expression))
                                             for x in c.constraints)))
                except ValueError:
                    continue
                cands.append(c)
            R = trajectory_relations(cands, scene.world)
            sizes = np.array([len(c.constraints) for c in cands])
            if len(cache) > 16:
                cache.clear()
            hit = cache[key] = (cands, R, sets, sizes)
        return hit

    def _vp_matrix(self, info, infos, g, scene) -> sp.csr_matrix:
        """(trajectories x g3 templates) features of one VP in context."""
        cands, R, sets, sizes = self._trajectories(scene)
        space = scene.space
        objs, regs, vals, _ = self._context(info, infos, g, space)
        n = space.n_scene
        nr = len(space.config.region_relations)
        kinds = np.zeros((n, nr + 3), bool)
        kinds[:, 0] = objs[:n]
        for r in regs:
            kinds[space.region_child[r], 1 + space.region_rel[r]] = True
        child_sets = []
        for k in info.eff_children:
            if infos[k].kind == "VP" and g[k]:
                child_sets.append(set(g[k]))
                for var, _ in g[k]:
                    kinds[space.var_child[var], 1 + nr] = True
        kinds[:, 2 + nr] = ~kinds[:, :2 + nr].any(axis=1)
        T = R.shape[0]
        nk = kinds.shape[1]
        Rf = R.astype(np.float32)
        anyf = np.einsum("tjr,jk->trk", Rf, kinds.astype(np.float32)) > 0
        has = kinds.any(axis=0)
        miss = np.einsum("tjr,jk->trk", 1.0 - Rf, kinds.astype(np.float32)) == 0
        allf = miss & has[None, None, :]
        nrel = R.shape[2]
        head = 6 + 4 * nk
        cols = np.zeros((T, head + 2 * nrel * nk), bool)
        cols[:, 0] = True
        if child_sets:
            union = set().union(*child_sets)
            cols[:, 1] = [union <= set(s) for s in sets]
        sz = np.maximum(np.minimum(sizes, 4), 1)
        cols[np.arange(T), 1 + sz] = True
        for k in np.nonzero(has)[0]:  # set size crossed with the kinds of mention the children make
            cols[np.arange(T), 6 + (sz - 1) * nk + k] = True
        body = np.stack([anyf, allf], axis=-1).reshape(T, nrel * nk * 2)
        cols[:, head:] = body
        return sp.csr_matrix(cols)

    def _vp_scores(self, info, infos, g, scene) -> tuple[np.ndarray, int]:
        C = self._vp_matrix(info, infos, g, scene)
        extra = F.vp_context(info, infos, self._parts_getter(g, scene.space))
        li = self.vocab_["G3"].lookup((*info.lang, *extra))
        W = self.weights_["G3"]
        M = W[li].sum(axis=0) if li.size else np.zeros(W.shape[1:])
        S = np.asarray(C @ M)
        return S[:, 1] - S[:, 0], C.shape[0]

    @staticmethod
    def _parts_getter(g, space):
        def parts_of(i):
            v = g[i] or ()
            return [space.objects[o].name for o in sorted(v) if space.objects[o].kind == "robot_part"]
        return parts_of

    def _phrase_alternatives(self, info, infos, g, scene, width):
        if info.kind != "VP":
            return super()._phrase_alternatives(info, infos, g, scene, width)
        s, n = self._vp_scores(info, infos, g, scene)
        m = s.max()
        lp = s - (m + np.log(np.exp(s - m).sum()))
        _, _, sets, _ = self._trajectories(scene)
        top = np.argsort(-lp)[:width]
        alts, value_logp = [], {}
        for t in top:
            val = sets[t]
            if val in value_logp:
                continue
            alts.append((val, float(lp[t])))
            value_logp[val] = float(lp[t])
        return _Alternatives(np.zeros((0, 3)), alts, n, value_logp)

    def _phrase_results(self, infos, g, cache, evals, space):
        """As the DCG's, but the grounded set is the top-most verb phrases' trajectories' sets
        (a trajectory is the whole motion; inner VPs' groundings are kept per phrase only)."""
        phrases, _, _ = super()._phrase_results(infos, g, cache, evals, space)
        explicit: dict = {}
        for info, pg in zip([i for i in infos if i.kind is not None], phrases):
            if info.kind != "VP":
                continue
            up, inner = info.parent, False
            while up is not None:
                inner = inner or infos[up].kind == "VP"
                up = infos[up].parent
            if not inner:
                for c, p in pg.symbols:
                    explicit[c] = max(p, explicit.get(c, 0.0))
        return phrases, explicit, []

    # -- training: the DCG's NP/PP factors plus the trajectory factor ------------
    def fit(self, examples, lexicon=None) -> "G3":
        examples = list(examples)
        super().fit(examples, lexicon)
        t0 = time.perf_counter()
        classes = F.WordClasses(self.lexicon_)
        vocab = F.Vocabulary()
        lang_rows: list[tuple[int, ...]] = []
        blocks: list[np.ndarray] = []
        counts: list[np.ndarray] = []
        golds: list[int] = []
        for ex in examples:
            try:
                tree = self._tree_for(ex, self.lexicon_)
            except ValueError:
                continue
            scene = self._scene(WorldModel.from_scene(ex.scene))
            infos = F.analyse(tree, classes)
            try:
                gold = self._gold(ex, infos, scene.space)
            except ValueError:
                continue
            context = [v if v is not None else (() if i.kind == "VP" else frozenset()) for v, i in zip(gold, infos)]
            _, _, sets, _ = self._trajectories(scene)
            for info in infos:
                if info.kind != "VP" or gold[info.index] is None:
                    continue
                hits = [t for t, s in enumerate(sets) if s == gold[info.index]]
                if not hits:
                    continue
                C = self._vp_matrix(info, infos, context, scene).toarray()
                extra = F.vp_context(info, infos, self._parts_getter(context, scene.space))
                lang_rows.append(tuple(vocab.add(s) for s in (*info.lang, *extra)))
                # duplicates inside the group merge with a count; the gold row stays its own
                mark = np.zeros((C.shape[0], 1), bool)
                mark[hits[0]] = True
                uniq, inverse, cnt = np.unique(np.concatenate([C, mark], axis=1), axis=0,
                                               return_inverse=True, return_counts=True)
                blocks.append(uniq[:, :-1])
                counts.append(cnt.astype(float))
                golds.append(int(np.ravel(inverse)[hits[0]]))
        templates = g3_templates(self.space_config.region_relations)
        n_lang = max(1, len(vocab))
        L = sp.csr_matrix((np.ones(sum(len(l) for l in lang_rows)),
                           np.concatenate([np.array(l, np.int64) for l in lang_rows]) if lang_rows else [],
                           np.concatenate([[0], np.cumsum([len(l) for l in lang_rows])])),
                          shape=(len(lang_rows), n_lang))
        offsets = np.concatenate([[0], np.cumsum([len(b) for b in blocks])]).astype(np.int64)
        Cm = sp.csr_matrix(np.concatenate(blocks) if blocks else np.zeros((0, len(templates))))
        group = np.repeat(np.arange(len(blocks)), [len(b) for b in blocks])
        gold_rows = offsets[:-1] + np.array(golds, dtype=np.int64)
        model = GroupedBilinearModel(l2=self.l2, max_iter=self.max_iter).fit(
            L, Cm, group, np.concatenate(counts) if counts else np.zeros(0), gold_rows)
        W = np.zeros((n_lang, len(templates), 2))
        W[:, :, 1] = model.coef_  # score = W[..., 1] - W[..., 0], as the DCG's true/false factors
        self.vocab_["G3"] = vocab
        self.templates_["G3"] = templates
        self.weights_["G3"] = W
        self.factors_["G3"] = model
        self.fit_seconds_ += time.perf_counter() - t0
        return self

    def _metadata(self, held_out_score):
        doc = super()._metadata(held_out_score)
        doc["vocabulary"]["G3"] = self.vocab_["G3"].to_list()
        doc["templates"]["G3"] = list(self.templates_["G3"])
        doc["trajectory_candidates"] = ("default endpoint stand-in" if self.trajectory_candidates is None
                                        else getattr(self.trajectory_candidates, "__name__", "callback"))
        return doc

    def _arrays(self):
        arrays = super()._arrays()
        arrays["W_G3"] = self.weights_["G3"]
        return arrays

    def _load_extra(self, doc, arrays, folder) -> None:
        from drake_dcg.factors import ModelFormatError

        super()._load_extra(doc, arrays, folder)
        try:
            self.vocab_["G3"] = F.Vocabulary(doc["vocabulary"]["G3"])
            self.templates_["G3"] = tuple(doc["templates"]["G3"])
            self.weights_["G3"] = arrays["W_G3"].astype(np.float64)
        except KeyError as e:
            raise ModelFormatError(f"{folder}: G3 model lacks {e}") from None
        expected = (max(1, len(self.vocab_["G3"])), len(self.templates_["G3"]), 2)
        if self.weights_["G3"].shape != expected:
            raise ModelFormatError(f"{folder}/weights.npz: W_G3 has shape {self.weights_['G3'].shape}, "
                                   f"expected {expected}")
