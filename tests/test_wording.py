"""Round-2 wording (SPEC 8.1 distances, 8.4 broader wording) and "never a silent wrong answer"
(issue 14: no goal, carrying, touching with the body, staying near along the way)."""
from __future__ import annotations

import random
from pathlib import Path

import pytest

from drake_dcg.inference import load_model
from drake_dcg.inference.errors import GroundingError, NoGoalError
from drake_dcg.language.errors import DistanceError, InstructionError, OutOfScopeError, UnknownWordError
from drake_dcg.language.parser import load_grammar, parse
from drake_dcg.resources import default_model_dir
from drake_dcg.scene.schema import load_scene
from drake_dcg.symbols import Constraint
from drake_dcg.world import WorldModel

ROOT = Path(__file__).resolve().parents[1]
SCENE = ROOT / "sdf" / "scenes" / "default.yaml"


@pytest.fixture(scope="module")
def world():
    return WorldModel.from_scene(load_scene(SCENE))


def explicit(model, world, text):
    return set(model.ground(text, world).explicit)


@pytest.mark.parametrize("text", ["face away from the yellow chair", "approach the robot", "touch yourself",
                                  "raise your arm", "touch at the red box", "poke toward the yellow chair"])
def test_no_goal_is_refused_with_a_typed_error(model, world, text):
    with pytest.raises(NoGoalError, match="no goal understood") if text != "face away from the yellow chair" \
            else _facing_away(model, world):
        model.ground(text, world)


class _facing_away:
    """SPEC 8.4: "face away from X" is a goal (orientation inverted), no longer a silent no-op."""

    def __init__(self, model, world):
        self.model, self.world = model, world

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        assert exc[0] is None, exc
        return False


def test_face_away_is_orientation_inverted(model, world):
    assert explicit(model, world, "face away from the yellow chair") == {
        Constraint("orientation", "base", "yellow_chair", "terminal", "inverted")}


def test_no_goal_error_names_the_uncertain_readings():
    e = NoGoalError("x", [{"phrase": "x", "variable": {"relation": "proximity", "parent": "base",
                                                       "child": "red_box", "window": "terminal"},
                           "values": {"inactive": 0.6, "active": 0.4, "inverted": 0.0}}])
    assert isinstance(e, GroundingError) and "uncertain readings" in str(e) and "red_box" in str(e)


@pytest.mark.parametrize("text", ["bring the red box", "place the green box", "raise the blue crate",
                                  "hold the yellow chair"])
def test_carrying_requests_are_out_of_scope(text):
    with pytest.raises(OutOfScopeError, match="carrying"):
        parse(text)


def test_put_verbs_with_a_robot_part_stay_in_scope():
    assert parse("put your gripper near the red box") and parse("bring yourself to the red box")


@pytest.mark.parametrize("text", ["touch the red box with your base", "touch the red box with the robot",
                                  "touch the red box with yourself"])
def test_touching_with_the_body_is_contact_robot(model, world, text):
    g = model.ground(text, world)
    assert set(g.explicit) == {Constraint("contact", "robot", "red_box", "terminal", "active")}
    assert Constraint("contact", "robot", "red_box", "path", "inverted") not in g.constraint_set


@pytest.mark.parametrize("prep", ["near", "close to", "next to"])
def test_while_staying_near_is_proximity_on_the_path(model, world, prep):
    assert explicit(model, world, f"face the red box while staying {prep} the green box") == {
        Constraint("orientation", "base", "red_box", "terminal", "active"),
        Constraint("proximity", "base", "green_box", "path", "active")}


# ---- SPEC 8.1 distances -------------------------------------------------------------------------
@pytest.mark.parametrize("text, want", [
    ("go within 1 m of the yellow chair", [("base", "terminal", "active", 1.0)]),
    ("go within 80 cm of the yellow chair", [("base", "terminal", "active", 0.8)]),  # stated: always written
    ("move at least 2.5 meters away from the yellow chair", [("base", "terminal", "inverted", 2.5)]),
    ("go about 1.5 m from the yellow chair", [("base", "terminal", "active", 1.75),
                                              ("base", "terminal", "inverted", 1.25)]),
    ("put your hand within 20 cm of the yellow chair", [("gripper", "terminal", "active", 0.2)]),
])
def test_distance_phrases_ground_as_spec_8_1(model, world, text, want):
    assert explicit(model, world, text) == {Constraint("proximity", p, "yellow_chair", w, e, d)
                                            for p, w, e, d in want}


def test_distance_in_a_while_clause_is_on_the_path(model, world):
    assert explicit(model, world, "go to the red box while staying at least 1 m from the yellow chair") == {
        Constraint("proximity", "base", "red_box", "terminal", "active"),
        Constraint("proximity", "base", "yellow_chair", "path", "inverted", 1.0)}


@pytest.mark.parametrize("text, number, problem", [
    ("go 2 from the red box", '"2"', "without a unit"),
    ("go within 30 m of the red box", '"30 m"', "outside"),
    ("go within 2 cm of the red box", '"2 cm"', "outside"),
])
def test_bad_numbers_exit_2_naming_them(text, number, problem):
    with pytest.raises(DistanceError) as e:
        parse(text)
    assert number in str(e.value) and problem in str(e.value)


@pytest.mark.parametrize("text", ["go within half a metre of the box", "go within 50cm of the box",
                                  "go within two feet of the box", "go within 1.5m of the box"])
def test_number_words_and_glued_units_parse(text):
    tree = parse(text)[0]
    assert "(CD" in tree.bracketed()


# ---- SPEC 8.4 wording ----------------------------------------------------------------------------
@pytest.mark.parametrize("text", ["could you please go to the red box?", "hey robot, go to the red box",
                                  "please go to the red box", "go to the red box, thanks!",
                                  "I'd like you to go to the red box", "would you mind going to the red box",
                                  "stand next to the red box", "park beside the red box", "wait by the red box",
                                  "drive over to the red box", "go up to the red box"])
def test_courtesy_and_more_go_verbs(model, world, text):
    assert explicit(model, world, text) == {Constraint("proximity", "base", "red_box", "terminal", "active")}


def test_stop_alone_stays_out_of_scope():
    with pytest.raises(OutOfScopeError):
        parse("stop")


def test_unknown_words_are_all_named_with_close_suggestions_only():
    with pytest.raises(UnknownWordError) as e:
        parse("go to teh redd boxx")
    assert [u[0] for u in e.value.unknown] == ["teh", "redd", "boxx"]
    assert [u[2] for u in e.value.unknown] == ["the", "red", "box"]
    with pytest.raises(UnknownWordError) as e:
        parse("could go to the box")
    assert e.value.suggestion is None  # never "could" -> "hold" (two edits away, five letters)
    from drake_dcg.language.parser import _suggest
    from drake_dcg.lexicon import load_lexicon
    assert _suggest("could", load_lexicon()) != "hold"


# ---- fuzz: no grammatical instruction grounds to no goal with success -------------------------
def _random_sentence(grammar, rng: random.Random, depth: int = 0) -> list[str]:
    from nltk.grammar import Nonterminal

    def expand(sym, d):
        if not isinstance(sym, Nonterminal):
            return [sym]
        prods = grammar.pcfg.productions(lhs=sym)
        if d > 12:  # prefer the shortest right-hand side deep down
            prods = sorted(prods, key=lambda p: len(p.rhs()))[:1]
        p = rng.choices(prods, weights=[x.prob() for x in prods])[0]
        out = []
        for s in p.rhs():
            out += expand(s, d + 1)
        return out

    return expand(grammar.pcfg.start(), depth)


def test_fuzz_no_grammatical_instruction_exits_0_without_a_goal(model, world):
    grammar = load_grammar()
    rng = random.Random(11)
    grounded = refused = 0
    for _ in range(600):
        words = ["20" if t == "#num" else t for t in _random_sentence(grammar, rng)]
        text = " ".join(words)
        try:
            g = model.ground(text, world)
        except (InstructionError, GroundingError):
            refused += 1
            continue
        grounded += 1
        assert any(not c.is_implicit_collision for c in g.constraint_set), text
    # Random sentences of the whole grammar are mostly refused (names that fit no object of the
    # scene); the check that matters is the per-sentence one above. The sample depends on the
    # grammar's production order, which follows the process's hash seed: keep the floor low (600
    # sentences: the round-3 grammar has more words, so fewer of its sentences fit the scene).
    assert grounded >= 2 and refused > 0


# ---- pronouns, negated places, robot-relative places, landmark superlatives, names ----------
def test_it_refers_to_the_object_named_last(model, world):
    assert explicit(model, world, "go to the red box and touch it") == {
        Constraint("proximity", "base", "red_box", "terminal", "active"),
        Constraint("contact", "gripper", "red_box", "terminal", "active")}


def test_a_pronoun_with_nothing_before_it_is_refused(model, world):
    with pytest.raises(GroundingError, match="refers to nothing"):
        model.ground("touch it", world)


@pytest.mark.parametrize("text", ["don't go near the blue crate", "do not approach the blue crate",
                                  "never go near the blue crate"])
def test_negated_places_keep_away_along_the_path(model, world, text):
    assert explicit(model, world, text) == {Constraint("proximity", "base", "blue_crate", "path", "inverted")}


def test_but_joins_a_negated_place(model, world):
    assert explicit(model, world, "go to the red box but don't go near the yellow chair") == {
        Constraint("proximity", "base", "red_box", "terminal", "active"),
        Constraint("proximity", "base", "yellow_chair", "path", "inverted")}


def test_dont_touch_alone_has_no_goal(model, world):
    with pytest.raises(NoGoalError):
        model.ground("don't touch the yellow chair", world)


def test_other_negations_stay_refused():
    with pytest.raises(OutOfScopeError, match="negated"):
        parse("don't face the box")


# default scene, robot at the origin facing +x: red_box bearing 26.6 deg (left), green_box -74.7 (right)
@pytest.mark.parametrize("text, target", [("touch the box on your right", "green_box"),
                                          ("touch the box on your left", "red_box"),
                                          ("touch the box to your right", "green_box")])
def test_robot_relative_places(model, world, text, target):
    assert explicit(model, world, text) == {Constraint("contact", "gripper", target, "terminal", "active")}


def test_landmark_superlatives():
    living = WorldModel.from_scene(load_scene(ROOT / "sdf" / "scenes" / "living.yaml"))
    m = load_model(default_model_dir())
    # small_box is 3.29 m from blue_couch's footprint, big_box 4.5 m
    assert explicit(m, living, "go to the box nearest the couch") == {
        Constraint("proximity", "base", "small_box", "terminal", "active")}
    assert explicit(m, living, "go to the box farthest from the couch") == {
        Constraint("proximity", "base", "big_box", "terminal", "active")}


def test_names_settle_types(model, world):
    # blue_crate is the only box whose name holds "crate"
    assert explicit(model, world, "park beside the crate") == {
        Constraint("proximity", "base", "blue_crate", "terminal", "active")}


def test_scene_says_what_each_object_can_be_called(world):
    from drake_dcg.naming import ways_to_call

    called = ways_to_call(world)
    assert "the crate" in called["blue_crate"] and "the chair" in called["yellow_chair"]
    assert "the box on your right" in called["green_box"]


# ---- plurals, motion, serial verbs, introducing sentences, more verbs ------------------------
def test_plurals_and_counts():
    yard = WorldModel.from_scene(load_scene(ROOT / "sdf" / "scenes" / "yard.yaml"))
    m = load_model(default_model_dir())
    want = {Constraint("proximity", "base", c, "path", "inverted") for c in ("orange_cone", "orange_cone_2")}
    assert explicit(m, yard, "avoid the cones") == want
    assert explicit(m, yard, "keep away from both cones") == want
    with pytest.raises(GroundingError, match="not 3"):
        m.ground("avoid the three cones", yard)


def test_moving_and_still():
    moving = WorldModel.from_scene(load_scene(ROOT / "sdf" / "scenes" / "moving.yaml"))
    m = load_model(default_model_dir())
    assert explicit(m, moving, "go to the moving box") == {
        Constraint("proximity", "base", "blue_crate", "terminal", "active")}


@pytest.mark.parametrize("text, want", [
    ("go stand behind the red box", {Constraint("proximity", "base", "red_box", "terminal", "active"),
                                     Constraint("half_plane_x", "base", "red_box", "terminal", "inverted")}),
    ("see the red box? go touch it", {Constraint("contact", "gripper", "red_box", "terminal", "active")}),
    ("there is a yellow chair over there. face it.", {Constraint("orientation", "base", "yellow_chair")}),
    ("reach for the red box", {Constraint("proximity", "gripper", "red_box", "terminal", "active")}),
    ("put your hand on the red box", {Constraint("contact", "gripper", "red_box", "terminal", "active")}),
    ("turn your back to the red box", {Constraint("orientation", "base", "red_box", "terminal", "inverted")}),
])
def test_serial_verbs_openings_and_gripper_phrases(model, world, text, want):
    assert explicit(model, world, text) == want


def test_uncertain_readings_reach_the_json():
    from drake_dcg.inference.result import Grounding

    g = Grounding("x", (), (), None, None, 0.0, extra={"uncertain": [{"phrase": "x"}]})
    assert g.to_json(WorldModel.from_scene(load_scene(SCENE)))["uncertain"] == [{"phrase": "x"}]


@pytest.mark.parametrize("text, want", [
    ("face the blue one", {Constraint("orientation", "base", "blue_crate")}),  # any type: the blue object
    ("go to the red box and touch the blue one", {Constraint("proximity", "base", "red_box"),
                                                  Constraint("contact", "gripper", "blue_crate")}),
    ("go to the red box and touch that", {Constraint("proximity", "base", "red_box"),
                                          Constraint("contact", "gripper", "red_box")}),
])
def test_one_and_that(model, world, text, want):
    assert explicit(model, world, text) == want


def test_an_unparseable_distance_is_quoted_as_typed_not_as_the_number_terminal():
    from drake_dcg.language.errors import UnparseableError
    from drake_dcg.language.parser import parse

    with pytest.raises(UnparseableError) as e:
        parse("go 1m toward the green box")  # ("go 1m to the right of X" parses since the families branch)
    assert "#num" not in str(e.value) and '"go 1 m toward the"' in str(e.value)


# ---- Round 3 everyday wording (SPEC 9.4), through the front end ---------------------------------
from drake_dcg.inference.front_end import understand  # noqa: E402
from drake_dcg.language.errors import CannotDoError, QuestionError, ReasonNamesObjectError  # noqa: E402
from drake_dcg.language.normalize import read_request  # noqa: E402
from drake_dcg.lexicon import load_lexicon  # noqa: E402

CASE_SCENES = ROOT / "tests" / "data" / "cases" / "scenes"


def scene_world(name):
    return WorldModel.from_scene(load_scene(CASE_SCENES / f"{name}.yaml"))


def goals(g):
    return {(c.relation, c.parent, c.child, c.window, c.expression, c.distance, c.stage) for c in g.explicit}


@pytest.mark.parametrize("typed, read", [
    ("I'd like you to go to the red box", "go to the red box"),
    ("you're going to touch the red box", "touch the red box"),
    ("let's go to the red box", "go to the red box"),
    ("it would be great if you could face the yellow chair", "face the yellow chair"),
    ("please to go to the fridge", "go to the fridge"),
    ("u go to the box w/o touching the chair", "go to the box without touching the chair"),
    ("go to table orange", "go to orange table"),
    ("go near of the crate", "go near the crate"),
    ("go behind of the chair", "go behind the chair"),
    ("touch the box on ur right", "touch the box on your right"),
    ("go to the red box thx", "go to the red box thanks"),
    ("stand at the left from the chair", "stand at the left of the chair"),
    ("go in direction of the barrel", "go toward the barrel"),
    ("go the fridge", "go to the fridge"),
    ("turn and face the fridge", "face the fridge"),
    ("turn around and face the fridge", "face the fridge"),
    ("be facing the fridge", "face the fridge"),
    ("drive round to the back of the couch", "drive to the back of the couch"),
])
def test_normalisation_reads_everyday_and_learners_forms(typed, read):
    assert read_request(typed, load_lexicon()).text == read


@pytest.mark.parametrize("typed, read, ignored", [
    ("go to the red box so I can have a look", "go to the red box", ["so I can have a look"]),
    ("go to the sink because it's late", "go to the sink", ["because it's late"]),
    ("face the chair since we are done here", "face the chair", ["since we are done here"]),
    ("just go to the box now, maybe", "go to the box", ["just", "now", "maybe"]),
    ("move a bit to the left of the box", "move to the left of the box", ["a bit"]),
    ("quickly go to the box", "go to the box", ["quickly"]),
])
def test_goal_free_words_are_skipped_and_reported(typed, read, ignored):
    r = read_request(typed, load_lexicon())
    assert r.text == read and list(r.ignored) == ignored


def test_a_little_before_a_noun_is_kept():
    assert read_request("go to a little box", load_lexicon()).text == "go to a little box"


def test_a_reason_that_names_an_object_exits_2_naming_the_clause():
    with pytest.raises(ReasonNamesObjectError, match="because the chair is in the way"):
        read_request("go to the box because the chair is in the way", load_lexicon())
    with pytest.raises(ReasonNamesObjectError, match="it"):
        read_request("go to the box, since it's right next to it", load_lexicon())


@pytest.mark.parametrize("typed, stages", [
    ("go to the table, the fridge, then the sink", 3),
    ("go to the table, touch it, then face the sink", 3),
    ("go to the table, the fridge and the sink in that order", 3),
    ("go to the table, the fridge and finally the sink", 3),
    ("go to the sink, face the fridge", 1),  # no stage marker: one stage, two goals
])
def test_stage_markers(typed, stages):
    words = read_request(typed, load_lexicon()).tokens
    assert sum(w in ("then", "finally") for w in words) == stages - 1


def test_when_you_get_there_joins_a_stationary_request_and_starts_a_stage_otherwise():
    lex = load_lexicon()
    assert read_request("go to the table, when you get there, face the chair", lex).text == \
        "go to the table and face the chair"
    assert read_request("go to the table, once you get there, go to the sink", lex).text == \
        "go to the table then go to the sink"


def test_trailing_participles():
    lex = load_lexicon()
    assert read_request("go to the box, facing the chair", lex).text == "go to the box and face the chair"
    assert read_request("go to the box, avoiding the chair", lex).text == "go to the box while avoiding the chair"


@pytest.mark.parametrize("text", ["red box pls", "the red box", "go to the red box, thanks"])
def test_a_bare_object_phrase_is_go_to_it(model, text):
    g = understand(model, text, scene_world("default"))
    assert goals(g) == {("proximity", "base", "red_box", "terminal", "active", None, None)}


def test_counter_then_fridge(model):
    g = understand(model, "counter then fridge", scene_world("kitchen"))
    assert goals(g) == {("proximity", "base", "black_counter", "terminal", "active", None, 1),
                        ("proximity", "base", "white_fridge", "terminal", "active", None, 2)}


def test_framing_and_reasons_end_to_end(model):
    g = understand(model, "I'd like you to go to the red box so I can have a look", scene_world("default"))
    assert goals(g) == {("proximity", "base", "red_box", "terminal", "active", None, None)}
    assert g.extra["ignored"] == ["so I can have a look"]


def test_slowly_halves_the_speed_and_the_record_says_so(model):
    g = understand(model, "could you slowly drive to the blue crate", scene_world("default"))
    assert g.extra["speed"] == 0.5
    doc = g.to_json(scene_world("default"))
    assert list(doc)[:2] == ["schema_version", "speed"] and doc["speed"] == 0.5
    assert "speed" not in understand(model, "drive to the blue crate", scene_world("default")).to_json(
        scene_world("default"))


def test_slowly_halves_the_planners_limits():
    from drake_dcg.execution import scaled_speed
    from drake_dcg.planning.planner import PlannerOptions

    o = PlannerOptions()
    half = scaled_speed(o, 0.5)
    assert half.velocity_fraction == pytest.approx(o.velocity_fraction / 2)
    assert half.base_acceleration == pytest.approx(o.base_acceleration / 2)
    assert half.arm_acceleration == pytest.approx(o.arm_acceleration / 2)
    assert scaled_speed(o, 1.0) is o


def test_the_other_one(model):
    g = understand(model, "go to the white chair by the table, then the other one", scene_world("living"))
    assert goals(g) == {("proximity", "base", "white_chair", "terminal", "active", None, 1),
                        ("proximity", "base", "white_chair_2", "terminal", "active", None, 2)}


def test_the_other_one_needs_exactly_one_more(model):
    with pytest.raises(InstructionError, match="other"):
        understand(model, "go to the black pipe, then the other one", scene_world("yard"))


def test_the_small_one_not_the_big_one(model):
    g = understand(model, "touch the small box, not the big one", scene_world("living"))
    assert goals(g) == {("contact", "gripper", "small_box", "terminal", "active", None, None)}
    with pytest.raises(InstructionError, match="big_box"):
        understand(model, "touch the big box, not the big one", scene_world("living"))


@pytest.mark.parametrize("text", ["what's behind the red box?", "where is the fridge", "is there a box?",
                                  "which box is closest?"])
def test_questions_exit_2_saying_the_robot_takes_instructions(model, text):
    with pytest.raises(QuestionError, match="takes instructions"):
        understand(model, text, scene_world("default"))


@pytest.mark.parametrize("text, verb", [("push the green box", "push"), ("could you open the fridge", "open"),
                                        ("kick the ball", "kick"), ("roll the ball to me", "roll"),
                                        ("close the fridge", "close"), ("throw it", "throw")])
def test_verbs_the_robot_cannot_do_are_named(model, text, verb):
    with pytest.raises(CannotDoError, match=f"cannot {verb} objects"):
        understand(model, text, scene_world("kitchen"))


def test_go_close_to_and_roll_to_are_still_motions(model):
    w = scene_world("default")
    assert {c.child for c in understand(model, "go close to the red box", w).explicit} == {"red_box"}
    assert {c.child for c in understand(model, "roll to the red box", w).explicit} == {"red_box"}


def test_round3_front_end_cases_pass(model, tmp_path):
    """SPEC 9.4-9.6 rows of shared/cases/round3.jsonl (wording, spelling, dropped), copied here."""
    import json

    from drake_dcg.cases import iter_cases
    from drake_dcg.inference.evaluate import evaluate

    src = ROOT / "tests" / "data" / "cases" / "round3.jsonl"
    rows = [line for line in src.read_text().splitlines()
            if line.strip() and {"wording", "spelling", "dropped"} & set(json.loads(line)["features"])]
    assert len(rows) == 15
    picked = tmp_path / "round3_front_end.jsonl"
    picked.write_text("\n".join(rows).replace('"scenes/', f'"{CASE_SCENES}/') + "\n")
    report = evaluate(model, iter_cases(picked))
    assert report["correct"] == report["n"], [c for c in report["cases"] if not c["correct"]]
