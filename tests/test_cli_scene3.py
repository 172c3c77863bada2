"""`drake-dcg scene` on a schema-3 scene (SPEC 9.8): what rests on what, and for every object
whether this robot can pick it up and, if not, why."""
import json

from drake_dcg.cli import main

KITCHEN = "tests/data/cases/scenes/m_kitchen.yaml"


def lines_of(out: str, name: str) -> list[str]:
    """The object's line and its indented detail lines."""
    lines = out.splitlines()
    start = next(i for i, l in enumerate(lines) if l.strip().startswith(name + " "))
    block = [lines[start]]
    for l in lines[start + 1:]:
        if not l.startswith(" " * 19):
            break
        block.append(l)
    return block


def test_scene_shows_supports_and_what_can_be_picked_up(capsys):
    assert main(["scene", KITCHEN]) == 0
    out = capsys.readouterr().out
    assert "gripper opens 0.14 m, it lifts 1.50 kg, it reaches surfaces up to 0.90 m high" in out
    cup = lines_of(out, "red_cup")
    assert "on wood_table (z 0.75 m)" in cup[0] and any("can pick up (0.20 kg)" in l for l in cup)
    table = "\n".join(lines_of(out, "wood_table"))
    assert "holds: red_cup, blue_block" in table
    assert "cannot pick up: wood_table is 0.80 m wide; the gripper opens 0.14 m" in table
    assert "red_cup, blue_block rest on wood_table; move them first" in table
    box = "\n".join(lines_of(out, "red_box"))
    assert "red_box is 0.40 m wide; the gripper opens 0.14 m" in box and "12.80 kg" in box


def test_scene_for_the_youbot_names_its_opening_and_reach(capsys):
    assert main(["scene", KITCHEN, "--robot", "youbot"]) == 0
    out = capsys.readouterr().out
    block = "\n".join(lines_of(out, "blue_block"))
    assert "cannot pick up: blue_block rests on wood_table, whose top is 0.75 m high; the youbot reaches " \
           "surfaces up to 0.45 m" in block
    assert any("can pick up" in l and "cannot" not in l for l in lines_of(out, "yellow_block"))
    assert "green_can is 0.066 m wide; the gripper opens 0.07 m" in out


def test_scene_json_has_rests_on_mass_and_graspability(capsys):
    assert main(["scene", KITCHEN, "--json", "-"]) == 0
    data = json.loads(capsys.readouterr().out)
    cup = next(o for o in data["scene"]["objects"] if o["name"] == "red_cup")
    assert cup["rests_on"] == "wood_table" and cup["mass"] == 0.2
    assert data["graspable"]["red_cup"] == {"graspable": True, "reasons": []}
    box = data["graspable"]["red_box"]
    assert not box["graspable"] and [r["kind"] for r in box["reasons"]] == ["width", "mass"]
    assert box["reasons"][0]["refusal"] == "not-graspable"


def test_bad_schema3_scene_exits_2_naming_the_field(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("objects:\n  - {name: table, type: table, pose: [2, 0, 0]}\n"
                   "  - {name: cup, type: cup, pose: [2, 0.9, 0], rests_on: table}\n")
    assert main(["scene", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "object 'cup'" in err and "outside the top of 'table'" in err and "Traceback" not in err
