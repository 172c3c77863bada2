"""Corpora as JSON Lines: atomic writing and a validating loader.

A corpus line is a SPEC section 7 case (id, scene, instruction, constraints;
readable by `drake-dcg eval`) plus `phrases`, the phrase annotations of
drake_dcg.inference.examples `[{"label", "span": [start, end), "objects" | "regions" | "constraints"}]`
with spans over `tokenize(instruction)` tokens. Writes go to a temporary
file in the target's folder and are moved into place with `os.replace`, so
an interrupted run never leaves a half-written corpus.
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Iterable, Iterator

from drake_dcg.jsonio import atomic_write_jsonl, atomic_write_text, iter_json_lines
from drake_dcg.scene.schema import SceneError, parse_scene
from drake_dcg.symbols import FLOOR, START, ConstraintFormatError, Constraint

REQUIRED = ("id", "scene", "instruction", "constraints")
GROUNDING_KINDS = ("objects", "regions", "constraints")
PHRASE_LABELS = ("NP", "PP", "VP", "SBAR")


class CorpusFormatError(ValueError):
    """A corpus line that is not a valid example; the message names the file, line and field."""


def write_jsonl(path: Path, records: Iterable[dict[str, Any]]) -> Path:
    """Write records one JSON object a line, atomically (temp file + os.replace)."""
    return atomic_write_jsonl(path, records)


def write_json(path: Path, data: Any) -> Path:
    """Write one JSON document atomically."""
    return atomic_write_text(path, json.dumps(data, indent=2, sort_keys=True) + "\n")


def _tokenize(text: str) -> list[str]:
    try:
        from drake_dcg.language.tokenize import tokenize
    except ImportError:  # the parser's tokenizer not installed yet: whitespace split
        return text.lower().split()
    return tokenize(text)


def validate_record(d: Any, where: str, *, check_scene: bool = True) -> dict[str, Any]:
    """Check one example; raise CorpusFormatError naming `where` (file:line) and the field."""
    if not isinstance(d, dict):
        raise CorpusFormatError(f"{where}: an example must be a JSON object")
    for key in REQUIRED:
        if key not in d:
            raise CorpusFormatError(f"{where}: field '{key}' is missing")
    if not isinstance(d["instruction"], str) or not d["instruction"].strip():
        raise CorpusFormatError(f"{where}: field 'instruction' must be a non-empty string")
    names: set[str] | None = None
    if isinstance(d["scene"], dict):
        if check_scene:
            try:
                names = set(parse_scene(d["scene"], f"{where}: field 'scene'").names)
            except SceneError as e:
                raise CorpusFormatError(str(e)) from None
        else:
            names = {o.get("name") for o in d["scene"].get("objects", []) if isinstance(o, dict)}
    elif not isinstance(d["scene"], str):
        raise CorpusFormatError(f"{where}: field 'scene' must be a path or an inline scene object")
    if not isinstance(d["constraints"], list):
        raise CorpusFormatError(f"{where}: field 'constraints' must be a list")
    for i, c in enumerate(d["constraints"]):
        try:
            con = Constraint.from_dict(c, f"{where}: field 'constraints[{i}]'")
        except ConstraintFormatError as e:
            raise CorpusFormatError(str(e)) from None
        if names is not None and con.child not in names and con.child not in (FLOOR, START):  # SPEC 9.2 / 9.8 landmarks
            raise CorpusFormatError(f"{where}: field 'constraints[{i}].child': '{con.child}' is not in the scene")
    ann = d.get("phrases")
    if ann is not None:
        n_tokens = len(_tokenize(d["instruction"]))
        if not isinstance(ann, list):
            raise CorpusFormatError(f"{where}: field 'phrases' must be a list")
        for i, a in enumerate(ann):
            f = f"phrases[{i}]"
            if not isinstance(a, dict):
                raise CorpusFormatError(f"{where}: field '{f}' must be an object")
            if a.get("label") not in PHRASE_LABELS:
                raise CorpusFormatError(f"{where}: field '{f}.label': {a.get('label')!r} is not one of "
                                        f"{', '.join(PHRASE_LABELS)}")
            span = a.get("span")
            if (not isinstance(span, list) or len(span) != 2 or not all(isinstance(s, int) for s in span)
                    or not 0 <= span[0] < span[1] <= n_tokens):
                raise CorpusFormatError(f"{where}: field '{f}.span': {span!r} is not [start, end) within the "
                                        f"{n_tokens} tokens of the instruction")
            kinds = [k for k in GROUNDING_KINDS if k in a]
            if len(kinds) != 1:
                raise CorpusFormatError(f"{where}: field '{f}': needs exactly one of objects, regions, constraints")
            if not isinstance(a[kinds[0]], list):
                raise CorpusFormatError(f"{where}: field '{f}.{kinds[0]}' must be a list")
            if kinds[0] == "constraints":
                for j, c in enumerate(a["constraints"]):
                    try:
                        Constraint.from_dict(c, f"{where}: field '{f}.constraints[{j}]'")
                    except ConstraintFormatError as e:
                        raise CorpusFormatError(str(e)) from None
    return d


def iter_jsonl(path: Path, *, validate: bool = True, check_scene: bool = True) -> Iterator[dict[str, Any]]:
    """Records of a corpus file, validated; errors name the file, line and field."""
    for n, d in iter_json_lines(path, CorpusFormatError, "corpus file"):
        yield validate_record(d, f"{path}:{n}", check_scene=check_scene) if validate else d


def read_jsonl(path: Path, *, validate: bool = True, check_scene: bool = True) -> list[dict[str, Any]]:
    return list(iter_jsonl(path, validate=validate, check_scene=check_scene))


def load_examples(path: Path, records: list[dict[str, Any]] | None = None) -> list:
    """Training examples (drake_dcg.inference.examples.Example) of a corpus file."""
    from drake_dcg.inference.examples import Example  # the grounding engineer's format

    recs = read_jsonl(path) if records is None else records
    base = Path(path).parent
    out = []
    for r in recs:
        out.append(_example_from(Example, r, base))
    return out


def _example_from(Example, record: dict[str, Any], base: Path):
    return Example.from_dict(record, base_dir=base, where=f"example '{record.get('id')}'")
