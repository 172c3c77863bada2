"""The symbol space: every grounding a phrase may take in one world.

Built from a `WorldModel` and handed to inference (never hard-coded there), so
the same model grounds in any scene and a user can widen the space (add a
relation with its parents, drop robot parts, keep only some regions):

- objects (for NPs): the scene objects, then the robot parts `base`, `gripper`;
- regions (for PPs): each region relation x each scene object;
- constraint variables (for VPs): each (relation, parent) pair that SPEC
  section 4 allows x each scene object x each window; a variable is ternary
  (inactive / active / inverted);
- SPEC 9.8's object-parent variables (`SpaceConfig.object_signatures`: on(X, Y) and
  proximity(X, Y) with X the object placed): one per (signature, X, Y) for the objects X the
  gripper can take and the objects Y (surfaces, for on) that the instruction's noun phrases can
  name (`placement_candidates`, from their type and colour words, as pruning.py reads them). So
  the space grows with what the words allow, never with the scene squared; a tree with no verb
  phrase that has both an object and a place phrase has none. The floor is no symbol of the DCG
  (its words are no lexicon noun): on(X, floor) stays the rule layer's (manipulation_language).
"""
from __future__ import annotations

import functools

from dataclasses import dataclass, field
from collections.abc import Sequence
from typing import Any, Mapping

import numpy as np

from drake_dcg.symbols import (PLACE_RELATIONS, PLACE_WINDOWS, RELATION_PARENTS, REGION_RELATIONS, ROBOT_PARTS,
                               WINDOWS, Constraint, Object, Region)
from drake_dcg.world import WorldModel

# Values of a constraint variable (index = column of the VP factor).
VALUES = ("inactive", "active", "inverted")
# SPEC 9.8 relations the DCG grounds itself (a verb the robot is taught, "snag the cup", learns them).
LEARNED_MANIPULATION: tuple[tuple[str, tuple[str, ...]], ...] = (("holding", ("gripper",)),)
ACTIVE_ONLY = ("holding",)  # SPEC 9.8: holding is supported only as active
# SPEC 9.8's relations with the object placed as parent that the DCG grounds: (relation, OBJECT_PARENT,
# window). Only active (the judge knows no inverted on(); "put X next to Y" is never "far from").
OBJECT_PARENT = "object"  # the parent slot of an object-parent signature (the variable names the object)
OBJECT_SIGNATURES: tuple[tuple[str, str, str], ...] = (("on", OBJECT_PARENT, "terminal"),
                                                       ("proximity", OBJECT_PARENT, "terminal"))


@dataclass(frozen=True)
class SpaceConfig:
    """What the space holds, independent of the scene (saved with a model)."""

    # SPEC 9.1-9.3's side, between and once are not variables of the DCG (inference.places).
    # SPEC 9.8's holding(gripper, X) is (LEARNED_MANIPULATION): its variables exist for the objects
    # the gripper can take (SymbolSpace.var_allowed) and only as active. So are on(X, Y) and
    # proximity(X, Y) with the object placed as parent (`object_signatures`, below); side / between
    # of an object placed and on(X, floor) are built by inference.manipulation_language.
    relation_parents: tuple[tuple[str, tuple[str, ...]], ...] = tuple(
        (r, tuple(p)) for r, p in RELATION_PARENTS.items() if r not in PLACE_RELATIONS) + LEARNED_MANIPULATION
    region_relations: tuple[str, ...] = REGION_RELATIONS
    windows: tuple[str, ...] = tuple(w for w in WINDOWS if w not in PLACE_WINDOWS)
    robot_parts: tuple[str, ...] = ROBOT_PARTS
    # SPEC 9.8: on(X, Y) and proximity(X, Y) with the object placed as parent (module docstring)
    object_signatures: tuple[tuple[str, str, str], ...] = OBJECT_SIGNATURES

    def __post_init__(self):
        if self.relation_parents is _DEFAULT_RELATION_PARENTS:  # drake_dcg.relations: registered ones too
            from drake_dcg.relations.registry import symbol_space_relations

            object.__setattr__(self, "relation_parents", symbol_space_relations(self.relation_parents))

    @functools.cached_property
    def signatures(self) -> tuple[tuple[str, str, str], ...]:
        """(relation, parent, window) of every constraint variable, scene-free (computed once: every
        VP factor asks for it)."""
        return tuple((r, p, w) for r, parents in self.relation_parents for p in parents for w in self.windows)

    @functools.cached_property
    def distance_signatures(self) -> tuple[tuple[str, str, str], ...]:
        """(proximity, parent, window) of the distance-carrying variables (SPEC 8.1)."""
        return tuple(s for s in self.signatures if s[0] == "proximity")

    def to_dict(self) -> dict[str, Any]:
        return {"relation_parents": {r: list(p) for r, p in self.relation_parents},
                "region_relations": list(self.region_relations), "windows": list(self.windows),
                "robot_parts": list(self.robot_parts),
                "object_signatures": [list(s) for s in self.object_signatures]}

    @staticmethod
    def from_dict(d: Mapping[str, Any]) -> "SpaceConfig":
        """A saved space; a model saved before SPEC 9.8's object parents has none."""
        return SpaceConfig(tuple((r, tuple(p)) for r, p in d["relation_parents"].items()),
                           tuple(d["region_relations"]), tuple(d["windows"]), tuple(d["robot_parts"]),
                           tuple(tuple(x) for x in d.get("object_signatures", ())))

    @staticmethod
    def paper() -> "SpaceConfig":
        """The paper's Table I space: base proximity at the end, 'near' regions, no robot parts."""
        return SpaceConfig((("proximity", ("base",)),), ("near",), ("terminal",), (), ())

    @property
    def n_signatures(self) -> int:
        """Plain, distance-carrying and object-parent signatures: the VP templates' signature blocks."""
        return len(self.signatures) + len(self.distance_signatures) + len(self.object_signatures)


@functools.lru_cache(maxsize=16)
def _active_only_signatures(config: SpaceConfig) -> np.ndarray | None:
    """Which signatures (plain, distance-carrying, object-parent) have no inverted value (holding's
    and the object parents'); None when none has."""
    rel = [r for r, _, _ in config.signatures] + [r for r, _, _ in config.distance_signatures]
    out = np.array([r in ACTIVE_ONLY for r in rel] + [True] * len(config.object_signatures), dtype=bool)
    return out if out.any() else None


def _manipulation_masks(world: WorldModel, config: SpaceConfig, var_sig: np.ndarray, var_child: np.ndarray,
                        can: frozenset[str] | None = None):
    """(var_allowed, var_active_only) of a space (module SymbolSpace): holding variables only for
    the objects the gripper can take, and never inverted (nor are the object parents' variables,
    which exist only for such objects). (None, None) for a space without them."""
    holding = _active_only_signatures(config)
    if holding is None:
        return None, None
    if can is None:
        from drake_dcg.scene.graspability import graspable_names

        can = graspable_names(world)
    ok = np.array([nm in can for nm in world.names], dtype=bool)
    plain = var_sig < len(config.signatures) + len(config.distance_signatures)
    is_holding = holding[var_sig]
    allowed = ~(is_holding & plain) | ok[var_child]
    return (None if allowed.all() else allowed), is_holding


def placement_candidates(infos, world: WorldModel, can: frozenset[str] | None = None
                         ) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """(objects that may be placed, objects they may be placed on or by) for SPEC 9.8's object-parent
    variables of one parse, where a verb phrase has an object phrase and a place phrase ("put the cup
    on the shelf"): the placed ones are graspable (scene.graspability) and fit the type and colour
    words of such an object phrase (a pronoun or an untyped noun: any graspable), the landmarks fit
    those of a noun phrase of its place phrases. Linear in the scene for a fixed instruction."""
    objects: list = []
    places: list = []
    for i in infos:
        if i.kind != "VP":
            continue
        nps = [infos[k] for k in i.eff_children if infos[k].kind == "NP" and infos[k].part is None]
        pps = [infos[k] for k in i.eff_children if infos[k].kind == "PP"]
        if nps and pps:
            objects += nps
            places += [infos[j] for p in pps for j in p.eff_children if infos[j].kind == "NP"]
    if not objects or not places:
        return (), ()
    if can is None:
        from drake_dcg.scene.graspability import graspable_names

        can = graspable_names(world)
    placed = tuple(nm for nm in world.names if nm in can and _fits_any(objects, world, nm))
    landmarks = tuple(nm for nm in world.names if _fits_any(places, world, nm))
    if not placed or not landmarks:
        return (), ()
    return placed, landmarks


def _fits_any(nps, world: WorldModel, name: str) -> bool:
    """Whether an object fits the type and colour words of one of the noun phrases (the words
    pruning.py reads; a phrase without them fits any object, its children may name it)."""
    o = world.object(name)
    for i in nps:
        if (i.noun_type in (None, "*") or o.type == i.noun_type) and all(o.color == c for c in i.colors):
            return True
    return False


class _Chain(Sequence):
    """Sequences one after the other, each item read from its own (the plain variables stay lazy)."""

    def __init__(self, *parts: Sequence):
        self._parts = tuple(p for p in parts if len(p))
        self._ends = np.cumsum([len(p) for p in self._parts]) if self._parts else np.zeros(0, np.int64)

    def __len__(self) -> int:
        return int(self._ends[-1]) if len(self._ends) else 0

    def __getitem__(self, k):
        if isinstance(k, slice):
            return tuple(self[i] for i in range(*k.indices(len(self))))
        if k < 0:
            k += len(self)
        if not 0 <= k < len(self):
            raise IndexError(k)
        j = int(np.searchsorted(self._ends, k, side="right"))
        return self._parts[j][k - (int(self._ends[j - 1]) if j else 0)]

    def __eq__(self, other) -> bool:
        return isinstance(other, Sequence) and len(self) == len(other) and tuple(self) == tuple(other)

    def __hash__(self) -> int:
        return hash(self._parts)


def _variable(sig: tuple[str, str, str], name: str) -> tuple[str, str, str, str]:
    r, p, w = sig
    return (r, p, name, w)


class _Grid(Sequence):
    """The sequence make(a, b) for a in outer for b in inner, each item made when read."""

    def __init__(self, outer: Sequence, inner: Sequence, make):
        self._outer, self._inner, self._make = tuple(outer), tuple(inner), make

    def __len__(self) -> int:
        return len(self._outer) * len(self._inner)

    def __getitem__(self, k):
        if isinstance(k, slice):
            return tuple(self[i] for i in range(*k.indices(len(self))))
        n = len(self._inner)
        if k < 0:
            k += len(self)
        if not 0 <= k < len(self):
            raise IndexError(k)
        return self._make(self._outer[k // n], self._inner[k % n])

    def __eq__(self, other) -> bool:
        return isinstance(other, Sequence) and len(self) == len(other) and tuple(self) == tuple(other)

    def __hash__(self) -> int:
        return hash((self._outer, self._inner, self._make))


_DEFAULT_RELATION_PARENTS = SpaceConfig.__dataclass_fields__["relation_parents"].default


@dataclass(frozen=True)
class SymbolSpace:
    config: SpaceConfig
    object_names: tuple[str, ...]  # scene objects, world order
    objects: tuple[Object, ...]  # scene objects then robot parts
    regions: tuple[Region, ...]
    variables: tuple[tuple[str, str, str, str], ...]  # (relation, parent, child, window)
    # index arrays (numpy) for vectorised features
    region_rel: np.ndarray = field(repr=False, compare=False)  # region -> index into config.region_relations
    region_child: np.ndarray = field(repr=False, compare=False)  # region -> scene object index
    var_sig: np.ndarray = field(repr=False, compare=False)  # variable -> index into config.signatures
    var_child: np.ndarray = field(repr=False, compare=False)  # variable -> scene object index
    # SPEC 8.1: the distances the instruction states give extra proximity variables, one per
    # (distance-signature, distance, object) after the plain ones; NaN for a plain variable.
    distances: tuple[float, ...] = ()
    var_distance: np.ndarray | None = field(default=None, repr=False, compare=False)
    # SPEC 9.8: False where a variable cannot be true in this world (holding an object the gripper
    # cannot take: scene.graspability), None when every variable can; `var_active_only` marks the
    # variables that have no inverted value (holding). Both are masks over `variables`.
    var_allowed: np.ndarray | None = field(default=None, repr=False, compare=False)
    var_active_only: np.ndarray | None = field(default=None, repr=False, compare=False)
    # SPEC 9.8: the scene object index of an object-parent variable's parent (the object placed),
    # -1 for a robot-part parent; None when the space has no object-parent variable.
    var_parent: np.ndarray | None = field(default=None, repr=False, compare=False)
    surface: np.ndarray | None = field(default=None, repr=False, compare=False)  # scene objects that are surfaces

    @property
    def n_plain(self) -> int:
        """The variables before the object-parent ones (robot-part parents, plain and distance)."""
        return len(self.variables) if self.var_parent is None else int((self.var_parent < 0).sum())

    @staticmethod
    def from_world(world: WorldModel, config: SpaceConfig | None = None,
                   distances: tuple[float, ...] = (),
                   placed: tuple[tuple[str, ...], tuple[str, ...]] = ((), ())) -> "SymbolSpace":
        """The space of `world`; `distances` (metres, from the instruction's numeric phrases,
        language.distance.candidate_distances) add distance-carrying proximity candidates, and
        `placed` (`placement_candidates`: objects placed, landmarks) SPEC 9.8's object-parent ones."""
        config = config or SpaceConfig()
        names = world.names
        n = len(names)
        objects = tuple(Object(nm) for nm in names) + tuple(Object(p, "robot_part") for p in config.robot_parts)
        # Built on demand (large scenes: 2,000 objects make 40,000 symbols, and a phrase reads a few).
        regions = _Grid(config.region_relations, names, Region)
        sigs = config.signatures
        dsigs = config.distance_signatures
        distances = tuple(sorted(set(distances)))
        variables = _Grid(sigs, names, _variable)
        if distances:  # SPEC 8.1: distance-carrying proximity candidates after the plain ones
            variables = tuple(variables) + tuple((r, p, nm, w) for (r, p, w) in dsigs for _ in distances
                                                 for nm in names)
        var_sig = np.concatenate([np.repeat(np.arange(len(sigs)), n),
                                  len(sigs) + np.repeat(np.arange(len(dsigs)), n * len(distances))]).astype(np.int64)
        var_child = np.tile(np.arange(n), len(sigs) + len(dsigs) * len(distances))
        var_distance = np.concatenate([np.full(len(sigs) * n, np.nan),
                                       np.tile(np.repeat(np.array(distances, float), n), len(dsigs))])
        var_parent = None
        surface = np.array([o.is_surface for o in world.objects], dtype=bool)
        parents, landmarks = placed if config.object_signatures else ((), ())
        if parents and landmarks:  # SPEC 9.8: the object placed as parent, after every other variable
            index = {nm: i for i, nm in enumerate(names)}
            rows = [(len(sigs) + len(dsigs) + s, index[x], index[y])
                    for s, (r, _, _) in enumerate(config.object_signatures) for x in parents for y in landmarks
                    if x != y and (r != "on" or surface[index[y]])]
            block = np.array(rows, dtype=np.int64).reshape(-1, 3)
            first = len(var_sig)
            keys = tuple((config.object_signatures[s - len(sigs) - len(dsigs)][0], names[x], names[y],
                          config.object_signatures[s - len(sigs) - len(dsigs)][2]) for s, x, y in rows)
            variables = _Chain(variables, keys)
            var_parent = np.concatenate([np.full(first, -1, np.int64), block[:, 1]])
            var_sig = np.concatenate([var_sig, block[:, 0]])
            var_child = np.concatenate([var_child, block[:, 2]])
            var_distance = np.concatenate([var_distance, np.full(len(rows), np.nan)])
        nr = len(config.region_relations)
        allowed, active_only = _manipulation_masks(world, config, var_sig, var_child)
        return SymbolSpace(
            config, names, objects, regions, variables,
            region_rel=np.repeat(np.arange(nr), n), region_child=np.tile(np.arange(n), nr),
            var_sig=var_sig, var_child=var_child, distances=distances, var_distance=var_distance,
            var_allowed=allowed, var_active_only=active_only, var_parent=var_parent, surface=surface)

    @property
    def n_scene(self) -> int:
        return len(self.object_names)

    def object_index(self, name: str) -> int:
        for i, o in enumerate(self.objects):
            if o.name == name:
                return i
        raise KeyError(name)

    def region_index(self, relation: str, child: str) -> int:
        r = self.config.region_relations.index(relation)
        return r * self.n_scene + self.object_names.index(child)

    def variable_index(self, key: tuple[str, str, str, str], distance: float | None = None) -> int:
        relation, parent, child, window = key
        n = self.n_scene
        if parent not in self.config.robot_parts and parent in self.object_names:  # SPEC 9.8: the object placed
            if self.var_parent is None:
                raise KeyError(key)
            return self.n_plain + tuple(self.variables[self.n_plain:]).index(tuple(key))
        if distance is None:
            s = self.config.signatures.index((relation, parent, window))
            return s * n + self.object_names.index(child)
        ds = self.config.distance_signatures.index((relation, parent, window))
        k = self.distances.index(round(distance, 3))
        return (len(self.config.signatures) * n + (ds * len(self.distances) + k) * n
                + self.object_names.index(child))

    def distance_of(self, var: int) -> float | None:
        if self.var_distance is None or var >= len(self.var_distance) or np.isnan(self.var_distance[var]):
            return None
        return float(self.var_distance[var])

    def constraint(self, var: int, value: int) -> Constraint:
        """The Constraint of variable `var` taking value 1 (active) or 2 (inverted)."""
        r, p, c, w = self.variables[var]
        return Constraint(r, p, c, w, VALUES[value], self.distance_of(var))
