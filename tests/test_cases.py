"""SPEC section 7 case files load, and bad lines are named."""
from pathlib import Path

import pytest

from drake_dcg.cases import CaseFormatError, load_cases

DATA = Path(__file__).parent / "data" / "cases"


def test_dev_cases_load_with_their_scenes():
    cases = load_cases(DATA / "freeform.jsonl")
    assert len(cases) == 17
    assert cases[0].scene.names[:2] == ("red_box", "blue_crate")
    assert all(c.constraints or c.question for c in cases)  # SPEC 9.7: public-15 is now a question


def test_bad_lines_name_line_and_field(tmp_path):
    f = tmp_path / "c.jsonl"
    f.write_text('{"id": "a", "scene": {"objects": []}, "instruction": "x", "constraints": []}\n{"id": "b"}\n')
    with pytest.raises(CaseFormatError, match=r"c.jsonl:2: field 'scene' is missing"):
        load_cases(f)
    f.write_text('{"id": "a", "scene": {"objects": []}, "instruction": "x", '
                 '"constraints": [{"relation": "proximity", "parent": "base", "child": "ghost"}]}\n')
    with pytest.raises(CaseFormatError, match="ghost"):
        load_cases(f)
