"""JSON inputs json.loads refuses with errors other than JSONDecodeError (issue 14):
a huge integer (Python's int digit limit) and deep nesting (RecursionError) are bad
input naming the file and line, like any other bad JSON."""
from __future__ import annotations

import pytest

from drake_dcg.cli import main
from drake_dcg.jsonio import atomic_write, iter_json_lines, loads

HUGE_INT = '{"id": ' + "9" * 5001 + "}"
DEEP = "[" * 100_000 + "]" * 100_000


class Bad(ValueError):
    pass


@pytest.mark.parametrize("text, words", [(HUGE_INT, ["digits"]), (DEEP, ["nested too deeply"]),
                                         ("{", ["not valid JSON"])])
def test_loads_turns_every_refusal_into_the_callers_error(text, words):
    with pytest.raises(Bad) as e:
        loads(text, Bad, "f.json")
    assert str(e.value).startswith("f.json: ")
    for w in words:
        assert w in str(e.value)


@pytest.mark.parametrize("line", [HUGE_INT, DEEP])
def test_json_lines_name_the_line(tmp_path, line):
    path = tmp_path / "c.jsonl"
    path.write_text('{"ok": 1}\n' + line + "\n")
    with pytest.raises(Bad, match=r"c\.jsonl:2: "):
        list(iter_json_lines(path, Bad))


@pytest.mark.parametrize("line", [HUGE_INT, DEEP])
def test_eval_and_run_refuse_them_with_exit_2(tmp_path, capsys, line):
    path = tmp_path / "c.jsonl"
    path.write_text(line + "\n")
    assert main(["eval", str(path), "-q"]) == 2
    err = capsys.readouterr().err
    assert "c.jsonl:1" in err and "Traceback" not in err
    assert main(["run", "--constraints", str(path), "--no-sim", "-q"]) == 2
    assert "Traceback" not in capsys.readouterr().err


def test_a_failed_atomic_write_leaves_the_old_file_and_no_temporary(tmp_path):
    path = tmp_path / "out.json"
    path.write_text("old")

    def fail(f):
        f.write(b"half")
        raise OSError(28, "No space left on device")

    with pytest.raises(OSError):
        atomic_write(path, fail)
    assert path.read_text() == "old" and [p.name for p in tmp_path.iterdir()] == ["out.json"]
