"""The symbol space: every grounding a phrase may take in one world.

Built from a `WorldModel` and handed to inference (never hard-coded there), so
the same model grounds in any scene and a user can widen the space (add a
relation with its parents, drop robot parts, keep only some regions):

- objects (for NPs): the scene objects, then the robot parts `base`, `gripper`;
- regions (for PPs): each region relation x each scene object;
- constraint variables (for VPs): each (relation, parent) pair that SPEC
  section 4 allows x each scene object x each window; a variable is ternary
  (inactive / active / inverted).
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


@dataclass(frozen=True)
class SpaceConfig:
    """What the space holds, independent of the scene (saved with a model)."""

    # SPEC 9.1-9.3's side, between and once are not variables of the DCG (inference.places).
    # SPEC 9.8's holding(gripper, X) is (LEARNED_MANIPULATION): its variables exist for the objects
    # the gripper can take (SymbolSpace.var_allowed) and only as active. on(X, Y) and the object
    # parents of proximity / side / between are built by inference.manipulation_language.
    relation_parents: tuple[tuple[str, tuple[str, ...]], ...] = tuple(
        (r, tuple(p)) for r, p in RELATION_PARENTS.items() if r not in PLACE_RELATIONS) + LEARNED_MANIPULATION
    region_relations: tuple[str, ...] = REGION_RELATIONS
    windows: tuple[str, ...] = tuple(w for w in WINDOWS if w not in PLACE_WINDOWS)
    robot_parts: tuple[str, ...] = ROBOT_PARTS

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
                "robot_parts": list(self.robot_parts)}

    @staticmethod
    def from_dict(d: Mapping[str, Any]) -> "SpaceConfig":
        return SpaceConfig(tuple((r, tuple(p)) for r, p in d["relation_parents"].items()),
                           tuple(d["region_relations"]), tuple(d["windows"]), tuple(d["robot_parts"]))

    @staticmethod
    def paper() -> "SpaceConfig":
        """The paper's Table I space: base proximity at the end, 'near' regions, no robot parts."""
        return SpaceConfig((("proximity", ("base",)),), ("near",), ("terminal",), ())


def _manipulation_masks(world: WorldModel, config: SpaceConfig, var_sig: np.ndarray, var_child: np.ndarray):
    """(var_allowed, var_active_only) of a space (module SymbolSpace): holding variables only for
    the objects the gripper can take, and never inverted. (None, None) for a space without them."""
    sig_rel = np.array([r for r, _, _ in config.signatures] + [r for r, _, _ in config.distance_signatures])
    holding = np.isin(sig_rel, ACTIVE_ONLY)
    if not holding.any():
        return None, None
    from drake_dcg.scene.graspability import grasp_problems

    ok = np.array([not grasp_problems(world, nm) for nm in world.names], dtype=bool)
    is_holding = holding[var_sig]
    allowed = ~is_holding | ok[var_child]
    return (None if allowed.all() else allowed), is_holding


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

    @staticmethod
    def from_world(world: WorldModel, config: SpaceConfig | None = None,
                   distances: tuple[float, ...] = ()) -> "SymbolSpace":
        """The space of `world`; `distances` (metres, from the instruction's numeric phrases,
        language.distance.candidate_distances) add distance-carrying proximity candidates."""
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
        nr = len(config.region_relations)
        allowed, active_only = _manipulation_masks(world, config, var_sig, var_child)
        return SymbolSpace(
            config, names, objects, regions, variables,
            region_rel=np.repeat(np.arange(nr), n), region_child=np.tile(np.arange(n), nr),
            var_sig=var_sig, var_child=var_child, distances=distances, var_distance=var_distance,
            var_allowed=allowed, var_active_only=active_only)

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
