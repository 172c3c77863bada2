"""The lexicon: every word drake_dcg understands, loaded from data.

The shipped file is `drake_dcg/data/lexicon.yaml`. A user extends it without
editing the package by passing extra files (or setting `DRAKE_DCG_LEXICON` to a
path list separated by os.pathsep); their entries are merged over the shipped
ones. Scene validation, the grammar, features, saved models and the corpus
generator all read the same `Lexicon`.
"""
from __future__ import annotations

import functools
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable

import yaml

from drake_dcg.resources import data_dir

FORMAT_VERSION = 1


class LexiconError(ValueError):
    """A lexicon file that cannot be read; the message names the file and entry."""


@dataclass(frozen=True)
class ObjectType:
    name: str
    words: tuple[str, ...]
    size: tuple[float, float, float]
    shape: str = "box"


@dataclass(frozen=True)
class Lexicon:
    """Typed view of the merged lexicon files.

    `raw` keeps the merged mapping so the language layer can read the sections
    it owns (tags, verbs, function words) without this module knowing them.
    """

    types: dict[str, ObjectType]
    any_type: tuple[str, ...]
    colors: dict[str, tuple[float, float, float, float]]
    raw: dict[str, Any] = field(repr=False)
    sources: tuple[str, ...] = ()

    def type_of_noun(self, word: str) -> str | None:
        """The object type a noun names, '*' for any type, None if not a type noun."""
        for t in self.types.values():
            if word in t.words:
                return t.name
        if word in self.any_type:
            return "*"
        return None

    def digest_source(self) -> dict[str, Any]:
        """The merged mapping, for saving beside a trained model."""
        return self.raw


def _merge(base: dict, extra: dict) -> dict:
    out = dict(base)
    for key, value in extra.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _merge(out[key], value)
        elif isinstance(value, list) and isinstance(out.get(key), list):
            out[key] = list(dict.fromkeys([*out[key], *value]))
        else:
            out[key] = value
    return out


def _read(path: Path) -> dict:
    try:
        with open(path, encoding="utf-8") as f:
            data = yaml.safe_load(f) or {}
    except OSError as e:
        raise LexiconError(f"{path}: cannot read lexicon: {e.strerror}") from None
    except yaml.YAMLError as e:
        raise LexiconError(f"{path}: not valid YAML: {e}") from None
    if not isinstance(data, dict):
        raise LexiconError(f"{path}: a lexicon file must be a mapping")
    version = data.get("format_version", FORMAT_VERSION)
    if version != FORMAT_VERSION:
        raise LexiconError(f"{path}: format_version {version} is not supported (expected {FORMAT_VERSION})")
    return data


def _build(raw: dict, sources: tuple[str, ...]) -> Lexicon:
    where = ", ".join(sources)
    types: dict[str, ObjectType] = {}
    for name, entry in (raw.get("types") or {}).items():
        if not isinstance(entry, dict) or "words" not in entry:
            raise LexiconError(f"{where}: types.{name}: needs 'words' (and optionally size, shape)")
        size = entry.get("size", [0.4, 0.4, 0.4])
        if len(size) != 3 or any(float(s) <= 0 for s in size):
            raise LexiconError(f"{where}: types.{name}.size: three positive numbers expected, got {size}")
        shape = entry.get("shape", "box")
        if shape not in ("box", "cylinder", "sphere", "table"):
            raise LexiconError(f"{where}: types.{name}.shape: '{shape}' is not box, cylinder, sphere or table")
        types[name] = ObjectType(name, tuple(entry["words"]), tuple(float(s) for s in size), shape)
    colors_raw = raw.get("colors") or {}
    if isinstance(colors_raw, list):
        colors_raw = {c: [0.5, 0.5, 0.5, 1.0] for c in colors_raw}
    colors = {c: tuple(float(x) for x in (rgba or [0.5, 0.5, 0.5, 1.0])) for c, rgba in colors_raw.items()}
    return Lexicon(types=types, any_type=tuple(raw.get("any_type") or ()), colors=colors, raw=raw, sources=sources)


def lexicon_paths(extra: Iterable[str | Path] = ()) -> tuple[Path, ...]:
    paths = [data_dir() / "lexicon.yaml"]
    env = os.environ.get("DRAKE_DCG_LEXICON")
    if env:
        paths += [Path(p) for p in env.split(os.pathsep) if p]
    paths += [Path(p) for p in extra]
    return tuple(paths)


def load_lexicon(extra: Iterable[str | Path] = ()) -> Lexicon:
    """The shipped lexicon merged with `extra` files (and DRAKE_DCG_LEXICON)."""
    paths = lexicon_paths(extra)
    return _cached(tuple(str(p) for p in paths))


def from_mapping(raw: dict, source: str = "<model>") -> Lexicon:
    """A lexicon from an already merged mapping (as saved with a model)."""
    return _build(raw, (source,))


@functools.lru_cache(maxsize=16)
def _cached(paths: tuple[str, ...]) -> Lexicon:
    raw: dict = {}
    for p in paths:
        raw = _merge(raw, _read(Path(p)))
    return _build(raw, paths)
