"""Issue 21: the families fresh testers typed (blind1-9) that SPEC's closed lists refused, read by
general mechanisms: goal-free words skipped inside the parser's chart at a cost and reported;
texting shorthand and dictation homophones read only where the typed word cannot stand, and
reported; self-corrections; comments after the request; learners' wording. A content word is
never skipped, and where the reading is unclear the instruction is still refused."""
from __future__ import annotations

from pathlib import Path

import pytest

from drake_dcg.inference.front_end import understand
from drake_dcg.language.chart import Chart
from drake_dcg.language.errors import DistanceError, InstructionError, UnknownWordError, UnparseableError
from drake_dcg.language.normalize import goal_free_words
from drake_dcg.language.parser import load_grammar, parse, parse_scored
from drake_dcg.lexicon import load_lexicon
from drake_dcg.scene.schema import load_scene
from drake_dcg.symbols import Constraint
from drake_dcg.world import WorldModel

SCENES = Path(__file__).resolve().parent / "data" / "cases" / "scenes"
LEX = load_lexicon()


@pytest.fixture(scope="module")
def default():
    return WorldModel.from_scene(load_scene(SCENES / "default.yaml"))


def go(child: str) -> Constraint:
    return Constraint("proximity", "base", child, "terminal", "active")


def same_as(model, world, typed: str, plain: str):
    """`typed` grounds to exactly the set of `plain`; returns typed's grounding."""
    g, p = understand(model, typed, world), understand(model, plain, world)
    assert g.question is None and p.question is None
    assert {c for c, _ in g.constraints} == {c for c, _ in p.constraints}
    return g


# ---------------------------------------------------------------- goal-free words, in the chart

@pytest.mark.parametrize("typed, plain, skipped", [
    ("um go to the red box", "go to the red box", ["um"]),
    ("uh drive to the blue crate lol", "drive to the blue crate", ["uh", "lol"]),
    ("yo face the yellow chair", "face the yellow chair", ["yo"]),
    ("ngl go to the green box rn", "go to the green box", ["ngl", "rn"]),
    ("go to the red box and like face it", "go to the red box and face it", ["like"]),
    ("go like 1 m from the green box", "go 1 m from the green box", ["like"]),
    ("touch the red box 🔨", "touch the red box", ["🔨"]),
])
def test_goal_free_words_are_skipped_and_reported(model, default, typed, plain, skipped):
    g = same_as(model, default, typed, plain)
    assert [w for w in g.extra["ignored"] if w in skipped] == skipped


def test_a_skipped_word_costs_inside_the_chart():
    (_, plain), = [(p, lp) for p, lp in parse_scored("go to the red box", k=1)]
    (_, um), = [(p, lp) for p, lp in parse_scored("go to the um red box", k=1)]
    assert um == pytest.approx(plain - 7.0)  # one skipped word, its cost on the leaf after it


def test_only_goal_free_words_are_skipped():
    # "chair" is a content word: the chart has no edge that skips it
    with pytest.raises(UnparseableError):
        parse("go to the red box chair")
    grammar = load_grammar(LEX)
    words = "go to the red box lol".split()
    chart = Chart(grammar.chart, words, skippable=frozenset({5}))
    assert chart.roots("S")
    assert not Chart(grammar.chart, words[:-1] + ["chair"], skippable=frozenset()).roots("S")


def test_without_goal_free_words_the_chart_is_the_one_it_was():
    grammar = load_grammar(LEX)
    words = "go to the red box near the table".split()
    a, b = Chart(grammar.chart, words), Chart(grammar.chart, words, skippable=frozenset())
    assert a.edge_count == b.edge_count and a.n_leaves == len(words)


def test_a_word_of_content_unknown_is_still_named(model, default):
    with pytest.raises(UnknownWordError, match="thingamajig"):
        understand(model, "um go to the red thingamajig", default)


def test_only_fillers_give_no_goal(model, default):
    with pytest.raises(InstructionError):
        understand(model, "um lol", default)


def test_the_goal_free_class_is_the_lexicons():
    assert {"um", "uh", "yo", "ngl", "rn", "lol", "like"} <= goal_free_words(LEX)
    assert not goal_free_words(LEX) & {"box", "go", "to", "the", "not", "near", "without"}


# ---------------------------------------------------------------- shorthand and homophones

@pytest.mark.parametrize("typed, plain, typed_word, read", [
    ("go 2 the red box", "go to the red box", "2", "to"),
    ("go 2 the left of the red box", "go to the left of the red box", "2", "to"),
    ("go too the red box", "go to the red box", "too", "to"),
    ("go to the read box", "go to the red box", "read", "red"),
])
def test_shorthand_and_homophones_are_read_where_the_word_cannot_stand_and_reported(
        model, default, typed, plain, typed_word, read):
    g = same_as(model, default, typed, plain)
    assert {"typed": typed_word, "read": read} in g.extra["corrections"]


def test_a_number_without_a_unit_is_still_refused(model, default):
    with pytest.raises(DistanceError, match="unit"):
        understand(model, "go 2 from the red box", default)
    g = understand(model, "go 2 m from the red box", default)
    assert {c.distance for c, _ in g.constraints if c.relation == "proximity"} == {2.25, 1.75}


def test_a_homophone_elsewhere_is_still_a_word_the_lexicon_lacks(model, default):
    with pytest.raises(UnknownWordError, match="too"):
        understand(model, "go to the red box too", default)


@pytest.mark.parametrize("typed, plain", [
    ("go to the red box n face the chair", "go to the red box and face the chair"),
    ("go to the red box but dont touch the chair", "go to the red box but don't touch the chair"),
    ("go thru the gap between the red box and the blue crate",
     "go through the gap between the red box and the blue crate"),
    ("touch the green box with ur claw", "touch the green box with your gripper"),
    ("touch the green box w ur grabber thingy", "touch the green box with your gripper"),
])
def test_typing_forms_are_lexicon_entries(model, default, typed, plain):
    same_as(model, default, typed, plain)


# ---------------------------------------------------------------- self-corrections, comments

def test_a_self_correction_keeps_the_later_phrase_and_reports_the_other(model, default):
    g = understand(model, "go to the red box no wait the green box", default)
    assert {c for c, _ in g.constraints if c.relation == "proximity"} == {go("green_box")}
    assert g.extra["ignored"] == ["the red box no wait"]
    g = understand(model, "touch the green box, sorry, the red one", default)
    assert {c.child for c, _ in g.constraints if c.relation == "contact" and c.parent == "gripper"} == {"red_box"}


def test_an_unclear_self_correction_is_refused(model, default):
    with pytest.raises(InstructionError):
        understand(model, "go to the red box no wait", default)


def test_a_chat_comment_after_the_request_is_ignored_unless_it_names_an_object(model, default):
    g = same_as(model, default, "go to the red box lol long trip", "go to the red box")
    assert "lol long trip" in g.extra["ignored"]
    g = same_as(model, default, "go to the red box im tired", "go to the red box")
    assert g.extra["ignored"] == ["im tired"]
    with pytest.raises(InstructionError, match="chair"):
        understand(model, "go to the red box omg the chair is so ugly", default)


# ---------------------------------------------------------------- learners' and children's wording

@pytest.mark.parametrize("typed, plain", [
    ("spin around and face the chair", "face the chair"),
    ("go to the red box and then turn around and look at the chair", "go to the red box and then face the chair"),
    ("go in between the red box and the blue crate", "go between the red box and the blue crate"),
    ("drive until the red box", "drive to the red box"),
    ("go to the box red por favor", "go to the red box"),
    ("go to the red box gracias", "go to the red box"),
    ("go crate", "go to the crate"),
])
def test_learners_wording_is_read_as_meant(model, default, typed, plain):
    same_as(model, default, typed, plain)


def test_slowly_reaches_the_drake_planner_system(model, default):
    from drake_dcg.systems import LanguageGrounder

    spec = LanguageGrounder._spec_of("go slowly to the red box", understand(model, "go slowly to the red box", default))
    assert spec.speed == 0.5
    assert LanguageGrounder._spec_of("go to the red box", understand(model, "go to the red box", default)).speed == 1.0


# ---------------------------------------------------------------- referring expressions on wedges

WEDGE_SCENE = """robot: mobile_manipulator
robot_pose: [-3.0, 0.0, 0.0]
workspace: [-6, 6, -6, 6]
objects:
  - {name: yellow_chair, type: chair, color: yellow, size: [0.5, 0.5, 0.9], pose: [0.0, 0.0, 0.0]}
  - {name: red_box, type: box, color: red, size: [0.4, 0.4, 0.4], pose: [-1.5, 2.0, 0.0]}
  - {name: green_box, type: box, color: green, size: [0.4, 0.4, 0.4], pose: [-1.0, 0.2, 0.0]}
  - {name: blue_box, type: box, color: blue, size: [0.4, 0.4, 0.4], pose: [1.5, -1.0, 0.0]}
"""


@pytest.fixture(scope="module")
def wedges(tmp_path_factory):
    path = tmp_path_factory.mktemp("wedge") / "scene.yaml"
    path.write_text(WEDGE_SCENE)
    return WorldModel.from_scene(load_scene(path))


def test_the_box_left_of_the_chair_is_the_one_in_its_left_wedge(model, wedges):
    # the robot starts behind the chair: its own left is the robot's left. green_box lies left of
    # the chair's centre line (y 0.2) but behind it, not in the left wedge; red_box (y 2.0) is in it
    g = understand(model, "go to the box to the left of the chair", wedges)
    assert {c for c, _ in g.constraints if c.relation == "proximity"} == {go("red_box")}
    assert g.extra["wedge_referents"] == [{"phrase": "the box to the left of the chair", "was": "green_box",
                                           "read": "red_box"}]


def test_the_box_behind_the_chair_is_the_one_in_its_back_wedge(model, wedges):
    # red_box is behind the centre line too (x -1.5) but 2 m to the side: outside the back wedge
    g = understand(model, "touch the box behind the chair", wedges)
    assert {c.child for c, _ in g.constraints if c.parent == "gripper"} == {"green_box"}


def test_two_phrases_that_the_model_read_as_one_object_are_told_apart(model, wedges):
    g = understand(model, "go to the box behind the chair and face the box to the left of the chair", wedges)
    g = g.answered() if g.question is not None else g
    explicit = {(c.relation, c.child) for c, _ in g.constraints if not c.is_implicit_collision}
    assert explicit == {("proximity", "green_box"), ("orientation", "red_box")}


def test_a_side_no_candidate_lies_in_is_no_referent(model, wedges):
    from drake_dcg.inference.errors import NoReferentError

    with pytest.raises(NoReferentError, match="in front of the chair"):
        understand(model, "go to the box in front of the chair", wedges).answered()


def test_a_word_of_a_scene_name_describes_that_object(model, tmp_path):
    scene = tmp_path / "s.yaml"
    scene.write_text("""robot: mobile_manipulator
robot_pose: [0.0, 0.0, 0.0]
objects:
  - {name: wood_table, type: table, pose: [2.0, 1.0, 0.0]}
  - {name: steel_table, type: table, pose: [2.0, -1.5, 0.0]}
""")
    world = WorldModel.from_scene(load_scene(scene))
    g = understand(model, "go to the wood table", world)
    assert {c for c, _ in g.constraints if c.relation == "proximity"} == {go("wood_table")}
    assert g.extra["by_name"] == [{"typed": "wood", "name": "wood_table"}]
    # no box has it: refused saying what "wood" names and what fails without it (inference.blame), not "unknown"
    with pytest.raises(ValueError, match="'wood' names wood_table; read without it, 'the box' fits no object"):
        understand(model, "go to the wood box", world)


@pytest.mark.parametrize("typed, plain", [
    ("go to the green box but don't hit the red box on the way", "go to the green box but don't hit the red box"),
    ("go to the green box but keep at least 80 cm from the blue crate the whole way",
     "go to the green box but keep at least 80 cm from the blue crate"),
    ("touch the green box without going anywhere near the blue crate",
     "touch the green box without going near the blue crate"),
    ("good morning robot, could you please drive over to the red box", "drive over to the red box"),
    ("drive up to the red box, but take care not to bump into the green box",
     "drive up to the red box, but don't bump into the green box"),
    ("go round behind the red box", "go behind the red box"),
    ("touch the right-hand box", "touch the right box"),
    ("go to the red box, and once you have done that, go to the chair", "go to the red box, then go to the chair"),
])
def test_polite_and_path_wording_of_the_home_testers(model, default, typed, plain):
    same_as(model, default, typed, plain)


def test_inches_are_a_unit(model, default):
    g = understand(model, "get your gripper within 8 inches of the green box", default)
    assert {c.distance for c, _ in g.constraints if c.relation == "proximity"} == {0.203}


def test_the_constraint_planner_plans_with_the_instructions_speed():
    from types import SimpleNamespace

    from drake_dcg.planning.planner import PlannerOptions
    from drake_dcg.systems import ConstraintPlanner, ConstraintSpec

    base = PlannerOptions()
    planner = SimpleNamespace(_options=base)
    slow = ConstraintPlanner._opts(planner, SimpleNamespace(spec=ConstraintSpec(speed=0.5)))
    assert slow.velocity_fraction == pytest.approx(base.velocity_fraction * 0.5)
    assert slow.base_acceleration == pytest.approx(base.base_acceleration * 0.5)
    assert slow.arm_acceleration == pytest.approx(base.arm_acceleration * 0.5)
    assert ConstraintPlanner._opts(planner, SimpleNamespace(spec=ConstraintSpec())) == base
    assert ConstraintPlanner._opts(planner, SimpleNamespace(spec=None)) == base
