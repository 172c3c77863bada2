"""What a single goal cannot hold: `DCG.ground` (one goal) refuses stages, alternatives and
exceptions, naming `drake_dcg.inference.alternatives.ground_instruction`, which grounds them
(issue 23 item 6: "X or Y" grounded as near both, "..., then ..." with its stages lost).

A module of its own so the model (inference.dcg) can ask without importing the structured
grounding layer that imports it.
"""
from __future__ import annotations

from drake_dcg.inference.errors import GroundingError
from drake_dcg.language.structure import Structure, TooManyAlternativesError, TooManyStagesError, analyse_structure
from drake_dcg.lexicon import Lexicon
from drake_dcg.symbols import MAX_STAGES


class NeedsStructureError(GroundingError):
    """An instruction with stages or alternatives given to a single-goal `model.ground`, which
    would ground it as one goal ("the red box or the green box" as near both): refused, naming
    the call that grounds it."""

    def __init__(self, instruction: str, what: str):
        super().__init__(f'"{instruction}" has {what}, which model.ground (one goal) cannot represent: ground it '
                         f'with drake_dcg.inference.alternatives.ground_instruction(model, instruction, world)',
                         instruction)


def refuse_structured(instruction: str, parses: list, lex: Lexicon) -> None:
    """Raise NeedsStructureError when `ground_instruction` would not take its single-goal path
    for these parses (`model.ground` calls this when it parses the instruction itself)."""
    try:
        first = analyse_structure(parses[0][0], lex, MAX_STAGES)
    except ValueError as e:  # stages or alternatives beyond SPEC's limits: ground_instruction says so
        if isinstance(e, (TooManyAlternativesError, TooManyStagesError)):
            raise NeedsStructureError(instruction, "more stages or alternatives than SPEC 8.2/8.3 allow") from e
        return  # a reading the structure layer refuses: grounded as one goal, as ground_instruction tries
    # what one goal cannot hold; "a box" can (model.ground says when several fit), and so can the
    # words the structure layer only rewrites ("the blue one", "the left chair")
    what = beyond_one_goal(first)
    if what is not None:
        raise NeedsStructureError(instruction, what)


def beyond_one_goal(st: Structure) -> str | None:
    """Stages, alternatives or an exception: what no single goal holds, None if none."""
    if st.n_stages > 1:
        return f"{st.n_stages} stages"
    if len(st.choices) > 1:
        return f"{len(st.choices)} alternatives"
    if st.exceptions:
        return f"an exception ('{next(iter(st.exceptions.values()))[0].text()}' left out)"
    return None
