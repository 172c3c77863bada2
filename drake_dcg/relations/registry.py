"""The relation registry: one `RelationSpec` per relation beyond the built-in ones.

A relation's whole meaning in one object: which parents, windows and
expressions it takes, how a constraint's fields are checked, its sentence, its
SPEC geometry at base positions (numpy; the judge, the planner's dense check,
the conflict grid, the goal-region plots and Meshcat replays all measure with
it), its Drake constraints and an optional conflicts check. The consumers
(symbols, planning, conflicts, regions, viz, the symbol space) look a relation
up here when they do not know it natively, so adding one is one module that
calls `register(spec)` (docs/extending.md).

Relation modules outside the package are loaded from `DRAKE_DCG_RELATIONS`
(module names or .py paths, separated by os.pathsep) and from the
`drake_dcg.relations` entry-point group, once, the first time a relation name
is looked up that nobody has registered.
"""
from __future__ import annotations

import importlib
import importlib.util
import os
import sys
import threading
from dataclasses import dataclass
from importlib.metadata import entry_points
from pathlib import Path
from typing import Any, Callable

from drake_dcg.symbols import ConstraintFormatError

ENV = "DRAKE_DCG_RELATIONS"
ENTRY_POINT_GROUP = "drake_dcg.relations"
# The relations the package knows natively (SPEC 4, 9.1-9.3, 9.8): a spec may not take their names.
BUILT_IN = ("proximity", "half_plane_x", "half_plane_y", "orientation", "contact", "side", "between", "holding", "on")
# What a registered relation may restrict today: the base position (its geometry is a margin at base points).
SUPPORTED_PARENTS = ("base",)


class RelationSpecError(ConstraintFormatError):
    """A relation spec, or a relation module, that cannot be registered (names which and why); a
    ConstraintFormatError, so a constraints file naming a broken relation module is refused cleanly."""


@dataclass(frozen=True)
class RelationSpec:
    """Everything the product needs to know about one relation of the base position.

    - `describe(c)`: the constraint in words without its window ("base in line with table").
    - `margin(c, P, obj, obj2, start_xy)`: SPEC margin at base points P (N, 2) as an (N,) array,
      the expression applied: >= 0 holds (> 0 when `strict`). obj is the child as a
      `WorldObject` at the time judged (obj2 the second object when the spec uses `child2`).
      In metres, at most the distance to the region's edge (the planner keeps every object
      within its reach of the region, `planning.relevance`).
    - `drake_constraints(bm, c, world, margins, description)`: a list of Drake constraints on the
      planning plant's whole q (`planning.relations.BaseMap` maps q to the base pose), each
      labelled `description`, planned strictly inside `margin` so tracking error keeps SPEC.
    - `validate(c)`: raise `symbols.ConstraintFormatError` for fields that make no sense.
    - `conflicts(world, c)`: a reason the constraint cannot hold in this world, or None
      (before planning; the grid search over `margin` already finds empty regions).
    - `draws_base_region`: whether it restricts where the base stands (plots shade it).
    - `dcg`: whether the grounding model may ground phrases to it: it is then a variable of the
      default symbol space (`inference.space.SpaceConfig()`, so `train` learns words for it from
      cases that use it; a model trained before keeps its own space and never grounds to it).
    """

    name: str
    describe: Callable[[Any], str]
    margin: Callable[..., Any]
    drake_constraints: Callable[..., list]
    parents: tuple[str, ...] = ("base",)
    windows: tuple[str, ...] = ("terminal", "path")  # and "once" (SPEC 9.3) when it makes sense
    expressions: tuple[str, ...] = ("active", "inverted")
    strict: bool = False
    validate: Callable[[Any], None] | None = None
    conflicts: Callable[[Any, Any], str | None] | None = None
    draws_base_region: bool = True
    dcg: bool = False

    def check(self, c) -> None:
        """The registry's own rules for a constraint of this relation, then `validate`."""
        if c.window not in self.windows:
            raise ConstraintFormatError(f"relation '{self.name}' holds with window "
                                        f"{' or '.join(self.windows)}, not '{c.window}'")
        if c.expression not in self.expressions:
            raise ConstraintFormatError(f"relation '{self.name}' takes expression "
                                        f"{' or '.join(self.expressions)}, not '{c.expression}'")
        if self.validate is not None:
            self.validate(c)

    def margins_at(self, c, P, obj, obj2=None, start_xy=None):
        """`margin` at points P (N, 2), as floats."""
        import numpy as np

        return np.asarray(self.margin(c, np.asarray(P, float), obj, obj2, start_xy), float)


_SPECS: dict[str, RelationSpec] = {}
_EVER: set[str] = set()  # every name a spec was registered under (symbol_space_relations)
_LOADED = False
_LOCK = threading.RLock()


def register(spec: RelationSpec) -> RelationSpec:
    """Make a relation known to every consumer. Registering the same spec twice is a no-op;
    another spec under a taken name, or a built-in name, is refused."""
    from drake_dcg import symbols

    if not isinstance(spec, RelationSpec):
        raise RelationSpecError(f"register() takes a RelationSpec, got {type(spec).__name__}")
    if not spec.name or not spec.name.replace("_", "").isalnum() or not spec.name[0].isalpha():
        raise RelationSpecError(f"relation name {spec.name!r}: letters, digits and '_', starting with a letter")
    if spec.name in BUILT_IN:
        raise RelationSpecError(f"relation '{spec.name}' is built in; choose another name")
    bad = [p for p in spec.parents if p not in SUPPORTED_PARENTS]
    if bad or not spec.parents:
        raise RelationSpecError(f"relation '{spec.name}': parents {list(spec.parents)} (a registered relation "
                                f"restricts the base position: parents {list(SUPPORTED_PARENTS)})")
    bad = [w for w in spec.windows if w not in ("terminal", "path", "once")] + \
          [e for e in spec.expressions if e not in symbols.EXPRESSIONS]
    if bad or not spec.windows or not spec.expressions:
        raise RelationSpecError(f"relation '{spec.name}': windows {list(spec.windows)} / expressions "
                                f"{list(spec.expressions)} (windows: terminal, path, once; expressions: active, inverted)")
    with _LOCK:
        old = _SPECS.get(spec.name)
        if old is not None and old != spec:
            raise RelationSpecError(f"relation '{spec.name}' is registered already (by {old.describe.__module__})")
        _SPECS[spec.name] = spec
        _EVER.add(spec.name)
        symbols.register_relation(spec.name, spec.parents)
    return spec


def unregister(name: str) -> None:
    """Forget a registered relation (tests; a process normally keeps its relations)."""
    from drake_dcg import symbols

    with _LOCK:
        if _SPECS.pop(name, None) is not None:
            symbols.RELATION_PARENTS.pop(name, None)


def get(name: str) -> RelationSpec | None:
    """The spec of a registered relation, None for a built-in or unknown name (loads the
    relation modules of DRAKE_DCG_RELATIONS and the entry points the first time it misses)."""
    spec = _SPECS.get(name)
    if spec is None and not _LOADED and name not in BUILT_IN:
        load_plugins()
        spec = _SPECS.get(name)
    return spec


def names() -> tuple[str, ...]:
    """The registered relations' names, in registration order."""
    return tuple(_SPECS)


def base_position_names() -> tuple[str, ...]:
    return tuple(n for n, s in _SPECS.items() if s.draws_base_region)


def symbol_space_relations(default) -> tuple[tuple[str, tuple[str, ...]], ...]:
    """The default symbol space's (relation, parents): `default` (the space's own list, which holds
    whatever was in symbols.RELATION_PARENTS when it was imported) without any relation a spec ever
    registered, then the registered relations the DCG grounds (`RelationSpec.dcg`). Loads
    DRAKE_DCG_RELATIONS first, so a training process sees them."""
    if not _LOADED:
        load_plugins()
    kept = tuple((r, p) for r, p in default if r not in _EVER)
    return kept + tuple((n, tuple(s.parents)) for n, s in _SPECS.items() if s.dcg)


def load_plugins() -> list[str]:
    """Import the relation modules of DRAKE_DCG_RELATIONS and of the entry points (once per
    process); returns what was imported. A module that fails to import is refused naming it."""
    global _LOADED
    with _LOCK:
        if _LOADED:
            return []
        _LOADED = True
        done = []
        for item in [p for p in os.environ.get(ENV, "").split(os.pathsep) if p.strip()]:
            _import(item.strip(), f"{ENV} entry '{item}'")
            done.append(item)
        for ep in entry_points(group=ENTRY_POINT_GROUP):
            try:
                ep.load()
            except Exception as e:  # a broken plug-in names itself, never a bare traceback
                _LOADED = False
                raise RelationSpecError(f"entry point '{ep.name}' ({ep.value}) of {ENTRY_POINT_GROUP}: "
                                        f"{type(e).__name__}: {e}") from e
            done.append(ep.value)
        return done


def _import(item: str, where: str) -> None:
    global _LOADED
    try:
        if item.endswith(".py") or os.sep in item:
            path = Path(item)
            if not path.is_file():
                raise FileNotFoundError(f"no such file: {path}")
            modname = f"drake_dcg_relation_{path.stem}"
            if modname in sys.modules:
                return
            spec = importlib.util.spec_from_file_location(modname, path)
            module = importlib.util.module_from_spec(spec)
            sys.modules[modname] = module
            try:
                spec.loader.exec_module(module)
            except BaseException:
                sys.modules.pop(modname, None)
                raise
        else:
            importlib.import_module(item)
    except RelationSpecError as e:
        _LOADED = False
        raise RelationSpecError(f"{where}: {e}") from None
    except Exception as e:
        _LOADED = False
        raise RelationSpecError(f"{where}: {type(e).__name__}: {e}") from e


class RegisteredNames(tuple):
    """A tuple of built-in relation names whose `in` also answers for registered relations
    (`kind`: "any", "base_position" or "strict"), so a module's name list stays one line."""

    def __new__(cls, names, kind: str = "any"):
        t = super().__new__(cls, names)
        t.kind = kind
        return t

    def __contains__(self, name) -> bool:
        if tuple.__contains__(self, name):
            return True
        spec = get(name) if isinstance(name, str) else None  # loads DRAKE_DCG_RELATIONS (a worker process)
        if spec is None:
            return False
        if self.kind == "base_position":
            return spec.draws_base_region
        if self.kind == "strict":
            return spec.strict
        return True

    def __reduce__(self):
        return (RegisteredNames, (tuple(self), self.kind))
