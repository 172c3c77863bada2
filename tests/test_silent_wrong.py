"""Issue 23's silent wrong answers (exit 0 with another meaning), each pinned by a test that
failed before its fix, and property tests over the grammar for the families they came from."""
from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from drake_dcg.cli import main
from drake_dcg.inference.alternatives import ground_instruction
from drake_dcg.resources import default_scene_path
from drake_dcg.scene.schema import load_scene
from drake_dcg.world import WorldModel

DATA = Path(__file__).parent / "data"
TWO_BOXES = DATA / "scenes" / "two_boxes.yaml"
THREE_BOXES = DATA / "scenes" / "three_boxes.yaml"
PROPERTY = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])


def world(path: Path) -> WorldModel:
    return WorldModel.from_scene(load_scene(path))


def alternative_sets(g) -> list[list]:
    """Every alternative constraint set of a grounding (one set when there is no choice)."""
    sets = g.alternatives or (g.constraints,)
    return [[c for c, _ in s] for s in sets]


def targets(constraints, stage: int, relation: str) -> set[str]:
    return {c.child for c in constraints if c.stage == stage and c.relation == relation}


# --------------------------------------------------------------------------- items 1, 2: pronouns after "then"


@pytest.mark.parametrize("text, scene, pairs", [
    ("go to a box, then face it", TWO_BOXES, {("red_box", "red_box"), ("blue_box", "blue_box")}),
    ("go to any box except the red one, then face it", TWO_BOXES, {("blue_box", "blue_box")}),
    ("go to any box except the red one, then face it", THREE_BOXES,
     {("blue_box", "blue_box"), ("green_box", "green_box")}),
    ("go to the red box or the blue crate, then face it", default_scene_path(),
     {("red_box", "red_box"), ("blue_crate", "blue_crate")}),
])
def test_a_pronoun_after_then_follows_its_antecedents_alternative(model, text, scene, pairs):
    g = ground_instruction(model, text, world(scene))
    got = set()
    for cs in alternative_sets(g):
        (near,), (faced,) = targets(cs, 1, "proximity"), targets(cs, 2, "orientation")
        got.add((near, faced))
    assert got == pairs


def test_the_structure_prints_the_pronoun_stage_as_said(capsys):
    assert main(["parse", "go to the red box or the blue crate, then touch it"]) == 0
    out = capsys.readouterr().out
    assert "touch the red box" in out and "touch the blue crate" in out
    assert "the red box touch" not in out and "stage 2: touch the blue crate" in out


def test_it_after_a_joined_noun_phrase_and_then_is_the_object_named_last(model):
    g = ground_instruction(model, "go to the red box and the blue crate, then touch it",
                           world(default_scene_path()))
    (cs,) = alternative_sets(g)
    assert targets(cs, 2, "contact") == {"blue_crate"}
    assert targets(cs, 1, "proximity") == {"red_box", "blue_crate"}
    # the red box is not touched, so its implicit avoidance stays
    assert any(c.is_implicit_collision and c.child == "red_box" for c in cs)


def test_them_after_a_joined_noun_phrase_is_both(model):
    g = ground_instruction(model, "go to the red box and the blue crate, then touch them",
                           world(default_scene_path()))
    (cs,) = alternative_sets(g)
    assert targets(cs, 2, "contact") == {"red_box", "blue_crate"}


GO = ["go to", "move near", "drive to", "head to", "navigate to", "get close to"]
THEN = [", then", ", and then", " and then", ". then", ", after that"]
LATER = [("face", "orientation"), ("touch", "contact")]
# (noun phrase with alternatives, the boxes each alternative names)
CHOICES = [
    ("a box", {"red_box", "blue_box", "green_box"}),
    ("any box", {"red_box", "blue_box", "green_box"}),
    ("the red box or the blue box", {"red_box", "blue_box"}),
    ("the green box or the red box", {"green_box", "red_box"}),
    ("either the blue box or the green box", {"blue_box", "green_box"}),
    ("the red or the green box", {"red_box", "green_box"}),
    ("any box except the red one", {"blue_box", "green_box"}),
    ("a box other than the blue one", {"red_box", "green_box"}),
    ("any box but the green box", {"red_box", "blue_box"}),
]


@PROPERTY
@given(go=st.sampled_from(GO), np_=st.sampled_from(CHOICES), then=st.sampled_from(THEN),
       later=st.sampled_from(LATER), pronoun=st.sampled_from(["it", "that"]))
def test_property_every_alternative_binds_the_pronoun_to_its_own_antecedent(model, go, np_, then, later, pronoun):
    phrase, boxes = np_
    verb, relation = later
    text = f"{go} {phrase}{then} {verb} {pronoun}"
    g = ground_instruction(model, text, world(THREE_BOXES))
    pairs = set()
    for cs in alternative_sets(g):
        near, later_target = targets(cs, 1, "proximity"), targets(cs, 2, relation)
        assert len(near) == 1 and near == later_target, (text, cs)
        pairs |= near
    assert pairs == boxes, text


@PROPERTY
@given(go=st.sampled_from(GO), first=st.sampled_from(["red", "blue", "green"]),
       second=st.sampled_from(["red", "blue", "green"]), then=st.sampled_from(THEN), later=st.sampled_from(LATER))
def test_property_it_after_a_joined_noun_phrase_is_the_last_one(model, go, first, second, then, later):
    if first == second:
        second = {"red": "blue", "blue": "green", "green": "red"}[first]
    verb, relation = later
    text = f"{go} the {first} box and the {second} box{then} {verb} it"
    (cs,) = alternative_sets(ground_instruction(model, text, world(THREE_BOXES)))
    assert targets(cs, 1, "proximity") == {f"{first}_box", f"{second}_box"}, text
    assert targets(cs, 2, relation) == {f"{second}_box"}, text


# --------------------------------------------------------------------------- items 3, 4: distances as typed


def test_a_decimal_without_its_leading_zero_is_that_distance(model):
    g = ground_instruction(model, "go within .5 m of the chair", world(default_scene_path()))
    assert {c.distance for c, _ in g.constraints if c.relation == "proximity"} == {0.5}
    g = ground_instruction(model, "go to about .5 m from the chair", world(default_scene_path()))
    assert {c.distance for c, _ in g.constraints if c.relation == "proximity"} == {0.25, 0.75}


@pytest.mark.parametrize("text, said", [
    ("go within -1 m of the chair", '"-1 m"'),
    ("go at least -2 m from the chair", '"-2 m"'),
    ("go within -0.5m of the chair", '"-0.5 m"'),
    ("go within \u22121 m of the chair", '"-1 m"'),
])
def test_a_negative_distance_exits_2_naming_it(capsys, text, said):
    assert main(["ground", text]) == 2
    err = capsys.readouterr().err
    assert said in err and "outside the distances" in err


UNITS = {"m": 1.0, "metres": 1.0, "cm": 0.01}
QUALIFIED = ["go within {d} of the chair", "go at least {d} from the chair", "stay no more than {d} from the chair",
             "get to about {d} from the chair", "go {d} or more from the chair"]


def typed_number(value: float, style: str) -> str:
    """`value` as a person may type it: "0.5", ".5", "0.50", "2"."""
    text = f"{value:.2f}".rstrip("0").rstrip(".") if style != "trailing zero" else f"{value:.2f}"
    if style == "no leading zero" and text.startswith("0."):
        text = text[1:]
    return text


@settings(max_examples=150, deadline=None)
@given(hundredths=st.integers(min_value=0, max_value=2500), sign=st.sampled_from(["", "-"]),
       style=st.sampled_from(["plain", "no leading zero", "trailing zero"]), unit=st.sampled_from(sorted(UNITS)),
       glued=st.booleans(), template=st.sampled_from(QUALIFIED))
def test_property_a_distance_is_read_as_typed_or_refused_naming_it(hundredths, sign, style, unit, glued, template):
    from drake_dcg.language.distance import stated_distance
    from drake_dcg.language.errors import DistanceError
    from drake_dcg.language.parser import parse
    from drake_dcg.lexicon import load_lexicon

    value = hundredths / 100 if unit != "cm" else float(hundredths)
    number = sign + typed_number(value, style)
    typed = f"{number}{unit}" if glued else f"{number} {unit}"
    text = template.format(d=typed)
    metres = round(float(number) * UNITS[unit], 3)
    if not 0.05 <= metres <= 20.0:
        with pytest.raises(DistanceError) as e:
            parse(text, k=1)
        assert f'"{number} {unit}"' in str(e.value), text
        return
    tree = parse(text, k=1)[0]
    lex = load_lexicon()
    stated = [d for p in tree.walk() if p.label == "PP" and (d := stated_distance(p, lex)) is not None]
    assert [d.metres for d in stated] == [metres], text


# --------------------------------------------------------------------------- item 5: robot-relative places


@pytest.mark.parametrize("text, scene, phrase", [
    ("go to the chair on your right", "default", "the chair on your right"),
    ("go to the table on the left", "kitchen", "the table on the left"),
    ("face the chair in front of you", "default", "the chair in front of you"),
])
def test_a_robot_relative_place_that_matches_nothing_exits_2_naming_it(capsys, text, scene, phrase):
    assert main(["ground", text, "--scene", scene]) == 2
    assert f"'{phrase}'" in capsys.readouterr().err


SECTORS = {"in front of you": "front", "ahead of you": "front", "behind you": "back", "on your left": "left",
           "to your left": "left", "on the left": "left", "on your right": "right", "to your right": "right",
           "on the right": "right"}
BEARING_SCENES = sorted((DATA / "cases" / "scenes").glob("r2_*.yaml")) + [THREE_BOXES, TWO_BOXES]


def in_sector(scene, obj, sector: str) -> bool:
    """SPEC 8.4's sectors, from the bearing of the object's centre in the robot's start frame."""
    import math
    x, y, yaw = scene.robot_pose
    dx, dy = obj.pose[0] - x, obj.pose[1] - y
    b = math.degrees(math.atan2(-math.sin(yaw) * dx + math.cos(yaw) * dy, math.cos(yaw) * dx + math.sin(yaw) * dy))
    return {"front": abs(b) <= 60, "back": abs(b) >= 120, "left": 15 <= b <= 165, "right": -165 <= b <= -15}[sector]


@PROPERTY
@given(data=st.data(), scene_path=st.sampled_from(BEARING_SCENES), place=st.sampled_from(sorted(SECTORS)),
       verb=st.sampled_from(["go to", "face", "move near"]))
def test_property_a_robot_relative_place_picks_only_what_it_says(model, data, scene_path, place, verb):
    from drake_dcg.inference.errors import GroundingError
    scene = load_scene(scene_path)
    noun = data.draw(st.sampled_from(sorted({o.type for o in scene.objects})))
    fits = {o.name for o in scene.objects if o.type == noun and in_sector(scene, o, SECTORS[place])}
    phrase = f"the {noun} {place}"
    try:
        g = ground_instruction(model, f"{verb} {phrase}", WorldModel.from_scene(scene)).answered()  # a question raises
    except GroundingError as e:
        assert len(fits) != 1, (phrase, fits, str(e))
        assert f"'{phrase}'" in str(e), str(e)
        return
    goal = {c.child for c, _ in g.constraints if not c.is_implicit_collision}
    assert len(fits) == 1 and goal == fits, (scene_path.name, phrase, fits, goal)


# --------------------------------------------------------------------------- item 6: model.ground and structure


@pytest.mark.parametrize("text, what", [
    ("go to the red box or the green box", "2 alternatives"),
    ("go to the red box, then face the chair", "2 stages"),
    ("go to any box except the red one", "an exception"),
])
def test_model_ground_refuses_what_one_goal_cannot_hold_naming_ground_instruction(model, text, what):
    from drake_dcg.inference.alternatives import NeedsStructureError
    w = world(default_scene_path())
    with pytest.raises(NeedsStructureError) as e:
        model.ground(text, w)
    assert what in str(e.value) and "drake_dcg.inference.alternatives.ground_instruction" in str(e.value)
    g = ground_instruction(model, text, w)  # what the error points to grounds it
    assert g.extra.get("stages", 1) > 1 or len(alternative_sets(g)) >= 1


def test_model_ground_still_grounds_one_goal(model):
    g = model.ground("move near the red box and the blue crate", world(default_scene_path()))
    assert {c.child for c in g.explicit} == {"red_box", "blue_crate"}
    # an indefinite is one goal when one object fits, and refused as ambiguous when several do
    assert {c.child for c in model.ground("go to a chair", world(default_scene_path())).explicit} == {"yellow_chair"}
    from drake_dcg.inference.errors import AmbiguousReferenceError
    with pytest.raises(AmbiguousReferenceError):
        model.ground("go to a box", world(default_scene_path()))


# --------------------------------------------------------------------------- item 12: an exception keeps its place

EXCEPT_PLACES = DATA / "scenes" / "except_places.yaml"


@pytest.mark.parametrize("text, left", [
    ("go to any box except the box on your left", {"red_box", "green_box"}),
    ("go to any box except the box near the chair", {"blue_box", "green_box"}),
    ("go to any box except the one near the chair", {"blue_box", "green_box"}),
    ("go to a box other than the box in front of you", {"red_box", "blue_box"}),
])
def test_an_exception_keeps_its_place(model, text, left):
    g = ground_instruction(model, text, world(EXCEPT_PLACES))
    assert {c.child for cs in alternative_sets(g) for c in cs if c.relation == "proximity"} == left


def test_an_exception_that_fits_nothing_is_refused_not_dropped(model):
    from drake_dcg.inference.errors import NoReferentError
    for text, phrase in (("go to any box except the purple one", "the purple box"),
                         ("go to any box except the box near the crate", "the box near the crate")):
        with pytest.raises(NoReferentError) as e:
            ground_instruction(model, text, world(default_scene_path()))
        assert f"'{phrase}'" in str(e.value)


@PROPERTY
@given(base=st.sampled_from(["any box", "a box"]), word=st.sampled_from(["except", "other than", "but"]),
       head=st.sampled_from(["the box", "the one"]), place=st.sampled_from(sorted(SECTORS) + ["near the chair"]),
       verb=st.sampled_from(["go to", "face", "touch"]))
def test_property_every_alternative_leaves_out_what_the_exception_names(model, base, word, head, place, verb):
    from drake_dcg.inference.errors import GroundingError
    scene = load_scene(EXCEPT_PLACES)
    boxes = {o.name for o in scene.objects if o.type == "box"}
    if place == "near the chair":
        excepted = {"red_box"}
    else:
        excepted = {o.name for o in scene.objects if o.type == "box" and in_sector(scene, o, SECTORS[place])}
    text = f"{verb} {base} {word} {head} {place}"
    try:
        g = ground_instruction(model, text, WorldModel.from_scene(scene))
    except GroundingError as e:
        assert not excepted or excepted == boxes, (text, str(e))
        return
    chosen = {c.child for cs in alternative_sets(g) for c in cs if not c.is_implicit_collision}
    assert chosen == boxes - excepted, (text, chosen)


# --------------------------------------------------------------------------- item 15: unsure lines say the distance


def test_unsure_lines_show_the_stated_distance(capsys):
    text = "go within 1 m of the red box while staying away from the chair"
    assert main(["ground", text]) == 0
    unsure = [line for line in capsys.readouterr().err.splitlines() if line.startswith("unsure: proximity")]
    assert unsure, "the shipped model is unsure of this reading's distances (issue 23 item 15's example)"
    assert len(set(unsure)) == len(unsure)  # one line per candidate distance, never the same line repeated
    assert any("path, 1 m)" in line for line in unsure)
    assert all(" m) in '" in line for line in unsure)


def test_the_uncertain_record_carries_the_distance(model):
    g = ground_instruction(model, "go within 1 m of the red box while staying away from the chair",
                           world(default_scene_path()))
    distances = {u["variable"].get("distance") for u in g.extra["uncertain"] if u["variable"]["relation"] == "proximity"}
    assert {0.75, 1.0, 1.25} <= distances


@pytest.mark.parametrize("text", [
    "go to the red box or go to the chair, then face it",   # second hunt: "it" was always the chair
    "face the red box or go to the chair, then touch it",
])
def test_a_pronoun_after_a_choice_of_actions_naming_different_objects_is_refused(model, text):
    from drake_dcg.language.structure import AmbiguousPronounError

    with pytest.raises(AmbiguousPronounError, match="could mean either"):
        ground_instruction(model, text, world(default_scene_path()))


def test_a_pronoun_after_a_choice_of_objects_still_follows_each_alternative(model):
    g = ground_instruction(model, "go to the red box or go to the red box, then face it", world(default_scene_path()))
    assert all(targets(s, 2, "orientation") == {"red_box"} for s in alternative_sets(g))


def test_a_minus_sign_set_apart_from_its_number_is_still_a_sign(capsys):
    """Second hunt: "go within - 1 m of the red box" exited 0 with 1.0 m."""
    assert main(["ground", "go within - 1 m of the red box", "-q"]) == 2
    assert "-1 m" in capsys.readouterr().err
