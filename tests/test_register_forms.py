"""Issue 21: formal / procedural wording (a lab technician, blind13) and British everyday wording
(blind14), read as the section 5 and 8 phrases they mean by general rules (language.register_forms
and the lexicon's `front_end.register`). Each family: typed and plain wordings ground to the same
set, and the rewrite or skip is reported. Near misses are still refused."""
from __future__ import annotations

import pytest

from drake_dcg.inference.front_end import understand
from drake_dcg.symbols import Constraint

from helpers import world


@pytest.fixture(scope="module")
def worlds():
    return {n: world(n) for n in ("default", "kitchen", "living", "m_kitchen")}


def explicit(g) -> set[Constraint]:
    return {c for c, _ in g.constraints if not c.is_implicit_collision}


def same_as(model, world, typed: str, plain: str):
    """`typed` grounds to exactly the set of `plain` (implicit constraints too); returns its grounding."""
    g, p = understand(model, typed, world), understand(model, plain, world)
    assert g.question is None and p.question is None
    assert {c for c, _ in g.constraints} == {c for c, _ in p.constraints}
    assert explicit(g)  # a goal, not only the implicit constraints
    return g


def reported(g) -> list[str]:
    """What the front end said it changed: readings ("typed -> read") and ignored phrases."""
    return [f"{c['typed']} -> {c['read']}" for c in g.extra["corrections"]] + list(g.extra["ignored"])


def prox(child, window="terminal", expression="active", distance=None, stage=None):
    return Constraint("proximity", "base", child, window, expression, distance, stage=stage)


# ------------------------------------------------------------------- numbered steps of a protocol

@pytest.mark.parametrize("typed, plain", [
    ("1) Proceed to the red box. 2) Face the yellow chair.", "go to the red box, then face the yellow chair"),
    ("1) Go to the green box 2) Touch it 3) Go to the yellow chair",
     "go to the green box, then touch it, then go to the yellow chair"),
    ("1) Proceed to the red box. 2) Stop 0.5 m from it.", "go to the red box and stop 0.5 m from it"),
])
def test_numbered_steps_are_stages_and_a_stop_step_refines_the_goal_before_it(model, worlds, typed, plain):
    g = same_as(model, worlds["default"], typed, plain)
    assert "1)" in g.extra["ignored"]
    assert any(c["typed"] == "2)" for c in g.extra["corrections"])


def test_a_number_with_its_unit_is_no_step_number(model, worlds):
    g = understand(model, "go 2 m from the red box", worlds["default"])
    assert prox("red_box", distance=2.25) in explicit(g)


# ------------------------------------------------------------------- formal and British "go"

@pytest.mark.parametrize("scene, typed, plain, said", [
    ("default", "Position yourself directly in front of the blue crate", "go in front of the blue crate",
     "Position yourself -> go"),
    ("default", "Make your way to the green box.", "go to the green box", "Make your way to -> go to"),
    ("default", "Relocate to the red box", "go to the red box", "Relocate to -> go to"),
    ("kitchen", "pop over to the fridge will you", "go over to the fridge", "pop over -> go over"),
    ("kitchen", "nip over to the green bottle", "go over to the green bottle", "nip over -> go over"),
    ("default", "nip round the back of the red box", "go to the back of the red box", "nip round -> go round"),
    ("default", "shift over to the blue crate", "move over to the blue crate", "shift -> move"),
    ("kitchen", "park up on the left hand side of the red box", "park on the left side of the red box",
     "park up -> park"),
])
def test_formal_and_british_ways_to_say_go(model, worlds, scene, typed, plain, said):
    g = same_as(model, worlds[scene], typed, plain)
    assert said in reported(g)


# ------------------------------------------------------------------- face

@pytest.mark.parametrize("typed, plain", [
    ("Orient toward the yellow chair.", "face the yellow chair"),
    ("orient yourself towards the red box", "face the red box"),
    ("Proceed to the red box; ensure you are facing it.", "go to the red box and face it"),
    ("go to the green box then have a look at the yellow chair", "go to the green box then look at the yellow chair"),
    ("rotate to face the blue crate", "face the blue crate"),
])
def test_formal_ways_to_say_face(model, worlds, typed, plain):
    g = same_as(model, worlds["default"], typed, plain)
    assert g.extra["corrections"]


# ------------------------------------------------------------------- touch

@pytest.mark.parametrize("typed, plain", [
    ("Approach the green box and make contact with it using the gripper.",
     "approach the green box and touch it with the gripper"),
    ("Approach the green box and touch its top surface.", "approach the green box and touch it"),
    ("touch the top of the green box with your claw thing", "touch the green box with your claw"),
    ("give the red box a wee tap with your gripper", "tap the red box with your gripper"),
])
def test_touching_an_object_said_formally_or_by_its_surface(model, worlds, typed, plain):
    g = same_as(model, worlds["default"], typed, plain)
    assert reported(g)
    assert any(c.relation == "contact" and c.parent == "gripper" for c in explicit(g))


# ------------------------------------------------------------------- distances

@pytest.mark.parametrize("scene, typed, plain", [
    ("default", "Proceed to the red box; stop at a distance of approx. 0.5 m from it.",
     "go to the red box and stop about 0.5 m from it"),
    ("default", "go to the green box and stop at 0.6 m", "go to the green box and stop 0.6 m from it"),
    ("default", "Approach the blue crate to approx. 0.5 m", "go 0.5 m from the blue crate"),
    ("default", "Approach the blue crate to a distance of 0.5 m.", "go 0.5 m from the blue crate"),
    ("default", "go and stand about a yard from the green box ta", "stand 0.9144 m from the green box"),
    ("default", "stand a couple of metres from the red box", "stand 2 m from the red box"),
    ("kitchen", "go next to the chair but keep a metre off the red box",
     "go next to the chair but keep at least 1 m from the red box"),
    ("default", "go to the red box and stop about a foot off it", "go to the red box and stop about 1 ft from it"),
    ("default", "Position yourself in front of the blue crate at a clearance of 50 cm",
     "go in front of the blue crate 50 cm from it"),
])
def test_distances_said_formally_or_the_british_way(model, worlds, scene, typed, plain):
    g = same_as(model, worlds[scene], typed, plain)
    assert any(c.distance is not None for c in explicit(g))


def test_a_hedge_read_away_is_reported(model, worlds):
    g = understand(model, "go to the green box and stop at approx 0.6 m", worlds["default"])
    assert "approx" in g.extra["ignored"]
    assert prox("green_box", distance=0.85) in explicit(g)


# ------------------------------------------------------------------- clearances along the path

@pytest.mark.parametrize("scene, typed, plain", [
    ("default", "Proceed to the green box whilst maintaining a clearance of at least 1 m from the blue crate.",
     "go to the green box while staying at least 1 m from the blue crate"),
    ("default", "Proceed to the green box via a route that maintains a clearance of at least 1 m from the blue crate.",
     "go to the green box while staying at least 1 m from the blue crate"),
    ("default", "go to the green box, maintaining a clearance of no less than 0.5 m from the red box",
     "go to the green box while staying at least 0.5 m from the red box"),
    ("kitchen", "Approach the sink whilst maintaining a clearance of at least 0.5 m from the green bottle and "
                "1 m from the fridge.",
     "approach the sink while staying at least 0.5 m from the green bottle and at least 1 m from the fridge"),
])
def test_a_clearance_is_a_keep_away_with_its_distance(model, worlds, scene, typed, plain):
    g = same_as(model, worlds[scene], typed, plain)
    away = [c for c in explicit(g) if c.window == "path"]
    assert away and all(c.expression == "inverted" and c.distance is not None for c in away)  # never its opposite


def test_a_clearance_with_no_landmark_is_from_the_object_just_reached(model, worlds):
    g = same_as(model, worlds["default"], "Proceed to the red box; maintain a clearance of 0.3 m.",
                "go to the red box and stop 0.3 m from it")
    assert prox("red_box", distance=0.55) in explicit(g)


@pytest.mark.parametrize("typed", [
    "maintain a clearance of 0.5 m",                          # no landmark, no goal before it
    "go to the red box while maintaining a clearance from the blue crate",  # no distance
    "maintain the blue crate",
])
def test_a_clearance_without_its_parts_is_refused(model, worlds, typed):
    with pytest.raises(ValueError):
        understand(model, typed, worlds["default"]).answered()


# ------------------------------------------------------------------- the start and the robot's view

@pytest.mark.parametrize("typed, plain", [
    ("Touch the red box, then return to your starting position.", "touch the red box, then return to the start"),
    ("Touch the red box, then return to the start position.", "touch the red box, then return to the start"),
    ("go to the green box then come back here where you started", "go to the green box then come back"),
    ("Proceed to the rear side of the blue crate", "go to the back side of the blue crate"),
    ("Go to the left of the red box (as viewed from your current position).",
     "go to the left of the red box as you see it"),
    ("nip round the back of the blue crate, the side away from you, cheers",
     "go to the back of the blue crate as you see it"),
])
def test_the_start_and_the_robots_own_view_said_formally(model, worlds, typed, plain):
    g = same_as(model, worlds["default"], typed, plain)
    assert g.extra["corrections"]


def test_the_side_away_from_you_puts_a_fronted_object_in_the_viewer_frame(model, worlds):
    g = understand(model, "go to the back of the sofa, the side away from you", worlds["living"])
    sides = [c for c in explicit(g) if c.relation == "side"]
    assert sides and sides[0].frame == "viewer" and sides[0].side == "back"


# ------------------------------------------------------------------- reduced relatives, formal negation

def test_a_reduced_relative_describes_the_noun(model, worlds):
    g = same_as(model, worlds["living"], "Proceed to the white chair located beside the black table.",
                "go to the white chair beside the black table")
    assert "located" in g.extra["ignored"]


@pytest.mark.parametrize("scene, typed, plain", [
    ("default", "Proceed to the red box; do not under any circumstances contact the green box.",
     "go to the red box and do not touch the green box"),
    ("default", "go to the red box but dont knock the blue crate over", "go to the red box but don't hit the blue crate"),
    ("kitchen", "go and stand by the red chair, mind you dont clout it", "go and stand by the red chair, don't hit it"),
    ("default", "Relocate to a position between the red box and the blue crate; do not contact either object.",
     "go between the red box and the blue crate"),
])
def test_negations_said_formally_or_the_british_way(model, worlds, scene, typed, plain):
    same_as(model, worlds[scene], typed, plain)


def test_touching_and_not_knocking_over_is_not_read_as_not_hitting(model, worlds):
    # "don't hit it" after touching it would forbid the contact asked for; "don't knock it over" is a
    # caution (language.request_forms): the touch, with the caution reported as ignored
    g = understand(model, "touch the green bottle but dont knock it over", worlds["kitchen"]).answered()
    assert {c for c in g.constraint_set if not c.is_implicit_collision} == {
        Constraint("contact", "gripper", "green_bottle", "terminal", "active")}
    assert "but dont knock it over" in g.extra["ignored"]


# ------------------------------------------------------------------- British words and courtesy

@pytest.mark.parametrize("scene, typed, plain", [
    ("living", "go and stand by the settee", "go and stand by the couch"),
    ("kitchen", "drive over to the black worktop and face it", "drive over to the black counter and face it"),
    ("default", "face the yellow chair love", "face the yellow chair"),
    ("kitchen", "go to the black counter then the sink, ta love", "go to the black counter then the sink"),
    ("living", "go over to the big box, not the wee one", "go over to the big box"),
    ("living", "go to the coffee table", "go to the table"),
])
def test_british_words_and_courtesy(model, worlds, scene, typed, plain):
    same_as(model, worlds[scene], typed, plain)


# ------------------------------------------------------------------- near misses still refused

@pytest.mark.parametrize("scene, typed", [
    ("default", "position the red box next to the chair"),            # manipulation, not "position yourself"
    ("default", "go to the yellow chair but nip round the far side of the red box on the way"),  # a waypoint
    ("m_kitchen", "relocate the yellow block to the white counter, placing it next to the green can"),
    ("default", "stop at 0.5 m"),                                     # no object to stop that far from
    ("default", "give the red box a shove"),
])
def test_near_misses_are_refused(model, worlds, scene, typed):
    with pytest.raises(ValueError):
        understand(model, typed, worlds[scene]).answered()


def test_a_waypoint_on_the_way_is_refused_naming_it(model, worlds):
    with pytest.raises(ValueError, match="on the way|along the way"):
        understand(model, "go to the yellow chair but nip round the far side of the red box on the way",
                   worlds["default"])


def test_on_the_way_after_a_path_requirement_is_still_a_hedge(model, worlds):
    g = understand(model, "go to the red box and don't touch the green box on the way", worlds["default"])
    assert prox("red_box") in explicit(g) and "on the way" in g.extra["ignored"]


# ------------------------------------------------------------------- between with a verb after it

def test_a_verb_phrase_after_the_pair_of_between_is_kept(model, worlds):
    g = understand(model, "Position yourself between the orange table and the black counter, facing the counter.",
                   worlds["kitchen"])
    rels = {c.relation for c in explicit(g)}
    assert rels == {"between", "orientation"}


# ------------------------------------------------------------------- turning in place, stopping, not touching anything

@pytest.mark.parametrize("typed, plain", [
    ("Orient toward the yellow chair. Do not translate; rotate in place only.",
     "stay where you are and face the yellow chair"),
    ("face the red box dont move", "stay where you are and face the red box"),
    ("turn to the blue crate without moving", "stay where you are and face the blue crate"),
])
def test_turning_in_place_is_staying_where_you_are(model, worlds, typed, plain):
    g = same_as(model, worlds["default"], typed, plain)
    assert Constraint("proximity", "base", "start", "path", "active", 0.3) in explicit(g)


def test_not_moving_while_going_somewhere_is_not_guessed(model, worlds):
    with pytest.raises(ValueError):
        understand(model, "go to the yellow chair, don't move", worlds["default"]).answered()


@pytest.mark.parametrize("typed, plain, skipped", [
    ("face the yellow chair and stop", "face the yellow chair", "and stop"),
    ("go to the red box then the green box and wait", "go to the red box then the green box", "and wait"),
    ("go to the red box but dont touch anything", "go to the red box", "but dont touch anything"),
    ("go between the red box and the blue crate but dont bump either", "go between the red box and the blue crate",
     "but dont bump either"),
])
def test_words_that_add_only_what_every_motion_does_are_skipped_and_reported(model, worlds, typed, plain, skipped):
    g = same_as(model, worlds["default"], typed, plain)
    assert skipped in g.extra["ignored"]


def test_stop_alone_is_still_refused(model, worlds):
    with pytest.raises(ValueError):
        understand(model, "stop", worlds["default"]).answered()


def test_dont_touch_them_with_nothing_named_before_is_refused(model, worlds):
    with pytest.raises(ValueError):
        understand(model, "do not touch them", worlds["default"]).answered()


# ------------------------------------------------------------------- manipulation verbs said formally

@pytest.mark.parametrize("typed, plain", [
    ("Retrieve the red cup.", "pick up the red cup"),
    ("Deposit the red cup on the white counter.", "put the red cup on the white counter"),
    ("Transfer the green can from the white counter to the wood table.",
     "take the green can off the white counter and move it to the wood table"),
    ("Pick up the green can and hold it; do not deposit it anywhere.", "pick up the green can"),
    ("pick up the green can and hang on to it", "pick up the green can and hold it"),
    ("shift that blue block onto the worktop", "move that blue block onto the white counter"),
])
def test_manipulation_verbs_said_formally_or_the_british_way(model, worlds, typed, plain):
    g = same_as(model, worlds["m_kitchen"], typed, plain)
    assert any(c.relation == "holding" for c in explicit(g))
    assert reported(g)


def test_not_putting_it_down_without_a_pick_up_is_refused(model, worlds):
    with pytest.raises(ValueError):
        understand(model, "go to the red box and do not put it anywhere", worlds["m_kitchen"]).answered()


def test_a_stop_with_a_place_of_its_own_stays_a_stage(model, worlds):
    g = same_as(model, worlds["kitchen"], "go to the orange table, stop by the fridge, then the sink",
                "go to the orange table, then stop by the fridge, then go to the sink")
    assert {c.stage for c in explicit(g)} == {1, 2, 3}


def test_backing_off_a_distance_is_from_the_object_just_touched(model, worlds):
    g = same_as(model, worlds["default"], "tap the red box with the gripper then back off a couple of metres",
                "tap the red box with the gripper then go 2 m away from the red box")
    assert prox("red_box", distance=2.25, stage=2) in explicit(g)


def test_a_distance_after_a_facing_says_where_the_motion_ends(model, worlds):
    g = same_as(model, worlds["living"], "stand in front of the settee facing it, about 3 foot off",
                "stand in front of the couch about 3 ft from it and face it")
    assert prox("blue_couch", distance=1.164) in explicit(g)
