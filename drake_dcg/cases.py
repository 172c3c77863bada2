"""Test cases in SPEC section 7's JSON Lines format: loading with errors that
name the line and field. Corpora add phrase annotations to the same shape."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterator

from drake_dcg.jsonio import iter_json_lines
from drake_dcg.scene.schema import Scene, SceneError, load_scene, parse_scene
from drake_dcg.symbols import Constraint, ConstraintFormatError, constraints_from_json, sets_of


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
    # SPEC 8.3: a case may give alternative sets instead of one; `constraints` is then the first
    alternatives: tuple[tuple[Constraint, ...], ...] = ()

    @property
    def expected_sets(self) -> frozenset[frozenset[Constraint]]:
        """The sets a grounding must produce, as a set of sets (one set without alternatives)."""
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
        if "constraints" not in d and "alternatives" not in d:
            raise CaseFormatError(f"{where}: field 'constraints' is missing")
        try:
            if isinstance(d["scene"], str):
                scene_file = (path.parent / d["scene"]).resolve()
                if scene_file not in scenes:
                    scenes[scene_file] = load_scene(scene_file)
                scene = scenes[scene_file]
            else:
                scene = parse_scene(d["scene"], "inline scene")
            alternatives: tuple[tuple[Constraint, ...], ...] = ()
            if "alternatives" in d:
                if not isinstance(d["alternatives"], list) or not d["alternatives"]:
                    raise CaseFormatError(f"{where}: field 'alternatives' must be a non-empty list of "
                                          f"constraint lists")
                alternatives = tuple(tuple(constraints_from_json(a, f"alternatives[{i}]"))
                                     for i, a in enumerate(d["alternatives"]))
                constraints = alternatives[0]
                # a generated example holds both: its constraints must be the first alternative
                if "constraints" in d and set(constraints_from_json(d["constraints"], "constraints")) != \
                        set(constraints):
                    raise CaseFormatError(f"{where}: field 'constraints' differs from the first of 'alternatives'")
            else:
                constraints = tuple(constraints_from_json(d["constraints"], "constraints"))
        except (SceneError, ConstraintFormatError) as e:
            raise CaseFormatError(f"{where}: {e}") from None
        unknown = sorted({c.child for a in (alternatives or (constraints,)) for c in a} - set(scene.names))
        if unknown:
            raise CaseFormatError(f"{where}: constraints name '{unknown[0]}', which is not in the scene")
        yield Case(str(d["id"]), scene, str(d["instruction"]), constraints, d, n, alternatives)


def load_cases(path: str | Path) -> list[Case]:
    return list(iter_cases(path))
