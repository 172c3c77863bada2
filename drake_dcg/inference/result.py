"""What grounding an instruction returns: the constraint set with probabilities,
per-phrase groundings, the parse used, timings and factor evaluations."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from drake_dcg.language.phrase import Phrase
from drake_dcg.symbols import Constraint, canonical, stages_of
from drake_dcg.world import WorldModel

SCHEMA_VERSION = 3  # SPEC 9: every record is schema 3 (sides, questions, manipulation); older readers ignore the new keys


@dataclass(frozen=True)
class PhraseGrounding:
    """One phrase's grounding: symbols (Object, Region or Constraint) with their probabilities."""

    label: str
    text: str
    span: tuple[int, int]
    symbols: tuple[tuple[Any, float], ...]
    factor_evaluations: int = 0  # factors in one evaluation of this phrase (the paper's Table I)
    contexts: int = 1  # children's groundings the beam evaluated it under

    def to_dict(self) -> dict[str, Any]:
        return {"label": self.label, "text": self.text, "span": list(self.span),
                "symbols": [{**s.to_dict(), "probability": round(p, 6)} for s, p in self.symbols],
                "factor_evaluations": self.factor_evaluations, "contexts": self.contexts}


@dataclass(frozen=True)
class Grounding:
    """The most probable grounding of an instruction in a world.

    `constraints` holds the inferred constraints and SPEC section 5's implicit
    collision constraints (added by rule after inference, probability 1.0).
    `factor_evaluations` counts the factors of one evaluation per phrase (the
    paper's Table I), in the order of `phrases`; the beam may evaluate a phrase
    under several children's groundings (`PhraseGrounding.contexts`), which
    `total_factor_evaluations` includes; `inference_ms` is the grounding alone.
    """

    instruction: str
    constraints: tuple[tuple[Constraint, float], ...]
    phrases: tuple[PhraseGrounding, ...]
    parse: Phrase | None
    parse_ms: float | None
    inference_ms: float
    conflicts: tuple[tuple[Constraint, ...], ...] = ()
    log_probability: float = 0.0
    model: str = "dcg"
    parses_tried: int = 1
    # SPEC 8.3: every alternative set (most probable first) when there are two or more;
    # `constraints` is then alternatives[0]. Empty for a single set.
    alternatives: tuple[tuple[tuple[Constraint, float], ...], ...] = ()
    extra: dict[str, Any] = field(default_factory=dict, compare=False)
    # SPEC 9.7: several readings fit; the options (drake_dcg.inference.questions.Question) are
    # asked instead of a set, and `constraints` is empty. None: the grounding is the answer.
    question: Any = field(default=None, compare=False)

    def answered(self) -> "Grounding":
        """This grounding, or the refusal that raised the question (AmbiguousReferenceError,
        AmbiguousSideError, SpellingChoiceError: ValueErrors naming the readings) when it asks:
        for callers that plan and cannot ask, so a question never plans nothing with exit 0."""
        if self.question is not None:
            self.question.refuse()
        return self

    @property
    def constraint_set(self) -> frozenset[Constraint]:
        return canonical(c for c, _ in self.constraints)

    @property
    def alternative_sets(self) -> tuple[frozenset[Constraint], ...]:
        """Every alternative as a set; one set when the instruction has no alternatives."""
        if not self.alternatives:
            return (self.constraint_set,)
        return tuple(canonical(c for c, _ in alt) for alt in self.alternatives)

    @property
    def stages(self) -> int:
        return stages_of(c for c, _ in self.constraints)

    @property
    def explicit(self) -> tuple[Constraint, ...]:
        return tuple(c for c, _ in self.constraints if not c.is_implicit_collision)

    @property
    def factor_evaluations(self) -> tuple[int, ...]:
        return tuple(p.factor_evaluations for p in self.phrases)

    @property
    def total_factor_evaluations(self) -> int:
        return sum(p.factor_evaluations * p.contexts for p in self.phrases)

    def to_json(self, world: WorldModel) -> dict[str, Any]:
        """SPEC section 6's `ground --json` object (the keys up to `scene`), with
        SPEC 8.3's `alternatives` when there are two or more."""
        doc = {
            "schema_version": SCHEMA_VERSION,
            "instruction": self.instruction,
            "parse": self.parse.bracketed() if self.parse is not None else None,
            "constraints": [{**c.to_dict(), "probability": round(float(p), 6)} for c, p in self.constraints],
            "parse_ms": None if self.parse_ms is None else round(float(self.parse_ms), 3),
            "inference_ms": round(float(self.inference_ms), 3),
            "conflicts": [[c.to_dict() for c in group] for group in self.conflicts],
            "scene": world.to_dict(),
        }
        extra = self.extra or {}
        if extra.get("speed", 1.0) != 1.0:  # SPEC 9.4 manner, at the top of the record (absent: 1.0)
            doc = {"schema_version": doc.pop("schema_version"), "speed": extra["speed"], **doc}
        for key in ("corrections", "ignored"):  # SPEC 9.4 / 9.5: what the front end changed
            if extra.get(key):
                doc[key] = list(extra[key])
        uncertain = (self.extra or {}).get("uncertain")
        if uncertain:  # issue 11: the readings the model was unsure of (p < 0.75), never silent
            doc["uncertain"] = uncertain
        if len(self.alternatives) >= 2:
            doc["alternatives"] = [[{**c.to_dict(), "probability": round(float(p), 6)} for c, p in alt]
                                   for alt in self.alternatives]
        return doc
