"""Test cases in SPEC section 7's JSON Lines format: loading with errors that
name the line and field. Corpora add phrase annotations to the same shape.

A case holds either `constraints` (one expected set) or, by SPEC section 8.3,
`alternatives` (a list of expected sets, any of which is right);
`Case.alternatives` always gives the list and `Case.constraints` its first set.
`iter_cases` streams (a 50 MB file is never held whole); `count_cases` counts
the lines to come, for a progress bar."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterator

from drake_dcg.jsonio import iter_json_lines
from drake_dcg.scene.schema import Scene, SceneError, load_scene, parse_scene
from drake_dcg.symbols import FLOOR, START, Constraint, ConstraintFormatError, constraints_from_json, sets_of


class CaseFormatError(ValueError):
    """A cases file line that is not a SPEC section 7 case; names the file, line and field."""


@dataclass(frozen=True)
class Case:
    id: str
    scene: Scene
    instruction: str
    constraints: tuple[Constraint, ...]
    raw: dict[str, Any] = field(default_factory=dict, compare=False, repr=False)
    line: int = 0
    # SPEC 8.3: a case may give alternative sets instead of one; `constraints` is then the first.
    # A case without alternatives has one: its `constraints`.
    alternatives: tuple[tuple[Constraint, ...], ...] = ()
    # SPEC 9.7: a case may instead expect a question whose options are these sets (any order).
    question: tuple[tuple[Constraint, ...], ...] = ()

    def __post_init__(self):
        if not self.alternatives:
            object.__setattr__(self, "alternatives", (tuple(self.constraints),))

    @property
    def refusal(self) -> dict[str, Any] | None:
        """SPEC 9.7: `"exit": 2, "refuse": KIND`, optionally `"mentions": WORD` (None for a case with sets)."""
        if "exit" not in self.raw:
            return None
        return {"exit": self.raw["exit"], "refuse": self.raw.get("refuse"), "mentions": self.raw.get("mentions")}

    @property
    def speed(self) -> float:
        """SPEC 9.4 manner: the speed factor the answer must give (1.0 unless the case says)."""
        return float(self.raw.get("speed", 1.0))

    @property
    def expected_sets(self) -> frozenset[frozenset[Constraint]]:
        """The sets a grounding must produce, as a set of sets (SPEC 8.3)."""
        return sets_of(self.constraints, self.alternatives)


def iter_cases(path: str | Path) -> Iterator[Case]:
    """Yield the cases of a JSON Lines file; scene paths are relative to the file."""
    path = Path(path)
    scenes: dict[Path, Scene] = {}
    for n, d in iter_json_lines(path, CaseFormatError, "cases file"):
        where = f"{path}:{n}"
        if not isinstance(d, dict):
            raise CaseFormatError(f"{where}: a case must be a JSON object")
        for key in ("id", "scene", "instruction"):
            if key not in d:
                raise CaseFormatError(f"{where}: field '{key}' is missing")
        if "exit" in d and "constraints" not in d and "alternatives" not in d and "question" not in d:
            if d["exit"] != 2 or not isinstance(d.get("refuse"), str):
                raise CaseFormatError(f'{where}: a refusal case holds "exit": 2 and "refuse": KIND (SPEC 9.7)')
            d = dict(d, constraints=[])
        if "constraints" not in d and "alternatives" not in d and "question" not in d:
            raise CaseFormatError(f"{where}: field 'constraints' is missing (or 'alternatives', a list of sets, "
                                  f"or 'question' with its options)")
        try:
            if isinstance(d["scene"], str):
                scene_file = (path.parent / d["scene"]).resolve()
                if scene_file not in scenes:
                    scenes[scene_file] = load_scene(scene_file)
                scene = scenes[scene_file]
            else:
                scene = parse_scene(d["scene"], "inline scene")
            question = _question_sets(d)
            alternatives = _expected_sets(d) if not question or "constraints" in d else ((),)
        except (SceneError, ConstraintFormatError) as e:
            raise CaseFormatError(f"{where}: {e}") from None
        unknown = sorted({n for s in alternatives + question for c in s for n in (c.child, c.child2) if n}
                         - set(scene.names) - {START, FLOOR})  # SPEC 9.2 / 9.8: the start and the floor are landmarks
        if unknown:
            raise CaseFormatError(f"{where}: constraints name '{unknown[0]}', which is not in the scene")
        yield Case(str(d["id"]), scene, str(d["instruction"]), alternatives[0], d, n, alternatives, question)


def _question_sets(d: dict[str, Any]) -> tuple[tuple[Constraint, ...], ...]:
    """SPEC 9.7: `"question": {"options": [[...], [...]]}`, the sets the question offers."""
    if "question" not in d:
        return ()
    q = d["question"]
    options = q.get("options") if isinstance(q, dict) else None
    if not isinstance(options, list) or len(options) < 2:
        raise ConstraintFormatError("field 'question' must be {\"options\": [set, set, ...]} with two or more sets")
    return tuple(tuple(constraints_from_json(o, f"question.options[{i}]")) for i, o in enumerate(options))


def _expected_sets(d: dict[str, Any]) -> tuple[tuple[Constraint, ...], ...]:
    if "alternatives" not in d:
        return (tuple(constraints_from_json(d["constraints"], "constraints")),)
    alts = d["alternatives"]
    if not isinstance(alts, list) or not alts:
        raise ConstraintFormatError("field 'alternatives' must be a non-empty list of constraint lists")
    sets = tuple(tuple(constraints_from_json(a, f"alternatives[{i}]")) for i, a in enumerate(alts))
    # a generated example holds both: its constraints must be the first alternative
    if "constraints" in d and set(constraints_from_json(d["constraints"], "constraints")) != set(sets[0]):
        raise ConstraintFormatError("field 'constraints' differs from the first of 'alternatives'")
    return sets


def scene_files(path: str | Path) -> list[Path]:
    """The scene files a cases file names (resolved), from its JSON alone: no scene is loaded."""
    path = Path(path)
    found: dict[Path, None] = {}
    for _, d in iter_json_lines(path, CaseFormatError, "cases file"):
        if isinstance(d, dict) and isinstance(d.get("scene"), str):
            found[(path.parent / d["scene"]).resolve()] = None
    return list(found)


def copy_cases(src: str | Path, dest: str | Path, n: int | None = None) -> Path:
    """The first `n` cases of `src` (all with None) written to `dest` with their scenes inline,
    so that the copy reads from any folder (benchmarks and quick experiments run on such slices)."""
    import json

    from drake_dcg.jsonio import atomic_write_text

    lines = []
    for k, case in enumerate(iter_cases(src)):
        if n is not None and k == n:
            break
        lines.append(json.dumps(dict(case.raw, scene=case.scene.to_dict())) + "\n")
    return atomic_write_text(dest, "".join(lines))


def count_cases(path: str | Path) -> int:
    """The number of non-blank lines (cases to come), read in blocks without parsing them."""
    if not Path(path).is_file():  # missing or a folder: the reader's own message, naming the file
        next(iter_json_lines(path, CaseFormatError, "cases file"), None)
    n = 0
    try:
        f = open(path, "rb")
    except FileNotFoundError:
        raise CaseFormatError(f"{path}: cases file not found") from None
    except IsADirectoryError:
        raise CaseFormatError(f"{path}: is a folder, not a cases file") from None
    with f:
        for line in f:
            n += bool(line.strip())
    return n


def load_cases(path: str | Path) -> list[Case]:
    return list(iter_cases(path))
