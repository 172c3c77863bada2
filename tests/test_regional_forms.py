"""Issue 21: Indian English, Australian, Mandarin-L1 and French-L1 wording
(drake_dcg.language.regional_forms), one family per test, through the front end with the shipped
model on the repository's scenes: the grounded set is what the plain English wording gives, every
word dropped is listed as ignored and every reading is reported, and the near misses of each family
stay refused (never an exit 0 that means something else). The sentences are new ones of each
construction, not the probes' own."""
from __future__ import annotations

import pytest

from drake_dcg.inference.front_end import understand
from drake_dcg.language.errors import CannotDoError, InstructionError, UnknownWordError
from drake_dcg.symbols import START, Constraint

from helpers import avoid, explicit, face, go, grounded, hold, ignored, on, reported, same_as, touch, world


# 1. emphatic "only" / "itself" after a place word, a pronoun or a time word
def test_emphatic_only_and_itself_are_ignored_and_reported(model):
    assert explicit(model, "go to the green box and stop there only") == {go("green_box")}
    assert "only" in ignored(model, "go to the green box and stop there only")
    assert explicit(model, "touch the red box, then come back here itself") == {touch("red_box", 1), go(START, 2)}
    assert "itself" in ignored(model, "touch the red box, then come back here itself")
    assert explicit(model, "first touch the green box then only go to the red box") == {touch("green_box", 1),
                                                                                      go("red_box", 2)}
    assert explicit(model, "put the blue block on the black shelf itself", "m_kitchen") == {
        hold("blue_block", 1), on("blue_block", "black_shelf", 2)}
    assert "ignored: 'only'" in reported(model, "face the yellow chair, then go to the blue crate and wait there only")


def test_only_that_restricts_is_refused(model):
    """"only" before a noun phrase or after one naming an object restricts (or may): never dropped."""
    for text in ("touch only the red box", "go to the red box only", "only go to the red box",
                 "touch the green box only", "go to only the blue crate"):
        with pytest.raises(UnknownWordError) as e:
            understand(model, text, world("default"))
        assert "only" in [w for w, _, _ in e.value.unknown], text


# 2. discourse particles and closing tags
def test_discourse_particles_are_skipped_and_listed(model):
    assert explicit(model, "go to the blue crate yaar") == {go("blue_crate")}
    assert ignored(model, "go to the blue crate yaar") == ["yaar"]
    assert explicit(model, "go near the yellow chair na") == {go("yellow_chair")}
    assert explicit(model, "touch the red box ji") == {touch("red_box")}
    assert explicit(model, "go to the fridge lah", "kitchen") == {go("white_fridge")}
    assert explicit(model, "righto. go to the green box") == {go("green_box")}
    assert explicit(model, "ok la, go to the red box") == {go("red_box")}
    assert explicit(model, "tap the green box with ya gripper") == {touch("green_box")}
    assert "read 'ya' as 'your'" in reported(model, "tap the green box with ya gripper")


def test_a_closing_can_is_a_tag_and_the_can_stays_an_object(model):
    assert explicit(model, "touch the green box, can?") == {touch("green_box")}
    # "can" naming an object is never taken for the tag
    assert explicit(model, "pick up the green can", "m_kitchen") == {hold("green_can", None)}


# 3. framing that asks, also inside the instruction
def test_framing_that_asks(model):
    assert same_as(model, "please help me go to the red box", "go to the red box") == {go("red_box")}
    assert explicit(model, "go to the red box, then i want you to touch the green box") == {go("red_box", 1),
                                                                                           touch("green_box", 2)}
    assert explicit(model, "i want go to the yellow chair") == {go("yellow_chair")}
    assert explicit(model, "use your gripper to touch the red box") == {touch("red_box")}
    # the request is the progressive's verbs, in their base form (reported)
    assert explicit(model, "you are going to the red box and touching it") == {go("red_box"), touch("red_box")}
    assert "read 'touching' as 'touch'" in reported(model, "you are going to the red box and touching it")


def test_a_want_that_is_no_request_is_a_reason(model):
    assert explicit(model, "go to the white sink, i want wash hand", "kitchen") == {go("white_sink")}
    assert ignored(model, "go to the white sink, i want wash hand", "kitchen") == ["i want wash hand"]
    # a reason that names an object is refused (SPEC 9.4)
    with pytest.raises(InstructionError):
        understand(model, "go to the white sink, i want the red box", world("kitchen"))


# 4. L1 verbs and words
def test_revert_back_and_the_starting_place(model):
    assert explicit(model, "touch the green box, then revert back to the starting place") == {
        touch("green_box", 1), go(START, 2)}
    notes_ = reported(model, "touch the green box, then revert back to the starting place")
    assert "read 'revert back to' as 'go back to'" in notes_
    assert explicit(model, "touch the red box, then revert back to where you are standing now itself") == {
        touch("red_box", 1), go(START, 2)}


def test_australian_motion_verbs(model):
    assert same_as(model, "duck over to the green box", "go over to the green box") == {go("green_box")}
    assert "read 'duck over to' as 'go over to'" in reported(model, "duck over to the green box")
    assert explicit(model, "go sit by the yellow chair") == {go("yellow_chair")}
    assert explicit(model, "chuck a look at the red box") == {face("red_box")}
    assert explicit(model, "hang a left and go to the blue crate") == {go("blue_crate")}
    assert "hang a left and" in ignored(model, "hang a left and go to the blue crate")


def test_no_need_to_move_turns_in_place(model):
    stay = Constraint("proximity", "base", START, "path", "active", 0.3)
    assert explicit(model, "face the red box, no need to move") == {face("red_box"), stay}
    assert explicit(model, "turn face to the green box, no need move") == {face("green_box"), stay}
    # with a goal elsewhere "don't move" contradicts it: not guessed
    with pytest.raises(InstructionError):
        understand(model, "go to the red box, no need to move", world("default"))


# 5. placing verbs
def test_keep_pose_chuck_on_a_surface_is_put(model):
    plain = {hold("blue_block", 1), on("blue_block", "black_shelf", 2)}
    assert explicit(model, "pick up the blue block and keep it on the black shelf", "m_kitchen") == plain
    assert explicit(model, "pose the blue block on the black shelf", "m_kitchen") == plain
    assert explicit(model, "chuck the blue block on the black shelf", "m_kitchen") == plain
    assert "read 'keep' as 'put'" in reported(model, "keep the blue block on the black shelf", "m_kitchen")


def test_keep_and_chuck_elsewhere_keep_their_meaning(model):
    # "keep X on your left" is no placing
    g = grounded(model, "keep the yellow chair on your left and go to the black shelf", "m_kitchen")
    assert not any(c.relation in ("holding", "on") for c in g.constraint_set)
    # SPEC 9.4: throwing exits 2 naming the verb, never "unknown word"
    for text in ("chuck the yellow block", "chuck the yellow block to the black shelf"):
        with pytest.raises(CannotDoError) as e:
            understand(model, text, world("m_kitchen"))
        assert "chuck" in str(e.value)


def test_put_to_a_surface_is_put_on(model):
    assert explicit(model, "put the red cup to the black shelf", "m_kitchen") == {
        hold("red_cup", 1), on("red_cup", "black_shelf", 2)}
    assert "read 'to' as 'on'" in reported(model, "put the red cup to the black shelf", "m_kitchen")
    assert explicit(model, "put the yellow block on red box top", "m_kitchen") == {
        hold("yellow_block", 1), on("yellow_block", "red_box", 2)}
    assert explicit(model, "take yellow block put on black shelf", "m_kitchen") == {
        hold("yellow_block", 1), on("yellow_block", "black_shelf", 2)}
    # a bare type noun after "to" is not read as "on" here (the tester meant either table): the bring
    # rule of manipulation_language asks which table; "to" a non-surface is the bring rule's "next to"
    for text in ("put cup to table", "put the red cup to the table"):
        assert understand(model, text, world("m_kitchen")).question is not None
    assert explicit(model, "put the red cup to the yellow chair", "m_kitchen") == {
        hold("red_cup", 1), Constraint("proximity", "red_cup", "yellow_chair", "terminal", "active", None, 2)}


# 6. topic first (Mandarin L1)
def test_topic_first(model):
    assert explicit(model, "yellow block, put it to black shelf", "m_kitchen") == {
        hold("yellow_block", 1), on("yellow_block", "black_shelf", 2)}
    assert explicit(model, "the green box, go to there") == {go("green_box")}
    assert explicit(model, "yellow block put on black shelf", "m_kitchen") == {
        hold("yellow_block", 1), on("yellow_block", "black_shelf", 2)}
    assert explicit(model, "the blue block, put on black shelf", "m_kitchen") == {
        hold("blue_block", 1), on("blue_block", "black_shelf", 2)}
    # a courtesy between the topic and its verb stays (Japanese L1, round 3 session 5): the put
    # once lost its topic and "put on white counter" was read as touching the counter
    for text in ("Red cup, please put on white counter.", "Red cup, please put it on white counter."):
        assert explicit(model, text, "m_kitchen") == {hold("red_cup", 1), on("red_cup", "white_counter", 2)}


def test_topic_lists_to_avoid_stay_refused(model):
    """"X and Y both avoid" was meant as not hitting them, which SPEC's "avoid" (a clearance) is not."""
    with pytest.raises(InstructionError):
        understand(model, "go to the couch, small box and red ball both avoid", world("living"))


# 7. French L1
def test_french_articles_glosses_and_distances(model):
    assert explicit(model, "go to le frigo", "kitchen") == {go("white_fridge")}
    assert "read 'le' as 'the'" in reported(model, "go to le frigo", "kitchen")
    assert same_as(model, "go in front of the sink (l'évier)", "go in front of the sink", "kitchen")
    assert "l'évier" in ignored(model, "go in front of the sink (l'évier)", "kitchen")
    assert explicit(model, "go at 1,5 m of the yellow chair") == {
        go("yellow_chair", d=1.75), Constraint("proximity", "base", "yellow_chair", "terminal", "inverted", 1.25)}
    assert explicit(model, "touch the red box, and the green box after") == {touch("red_box", 1),
                                                                           touch("green_box", 2)}
    assert explicit(model, "touch the green box and come back here after") == {touch("green_box", 1),
                                                                              go(START, 2)}
    assert explicit(model, "go to the cone at the left", "yard") == {go("orange_cone")}


def test_french_distance_after_stay_and_put(model):
    """"..., reste à D de lui" closing a goal says where it ends (the goal's distance), never SPEC 9.6's
    clearance; "stay at D of X" naming another object, and a placing with a distance (the placing
    reader drops a distance), stay refused rather than read as something else."""
    assert same_as(model, "go to the right of the red box, stay at 1 metre of it",
                   "go 1 metre to the right of the red box")
    assert same_as(model, "go on the left of the red box, at 0,5 m", "go 0.5 m to the left of the red box")
    with pytest.raises(ValueError):  # exit 2
        understand(model, "go to the red box, stay at 1 metre of the blue crate", world("default"))
    # a placing with a distance is manipulation_places' measured place (SPEC 8.1's band for "D from Y",
    # the on() the red cup's table implies left unwritten, 9.8)
    assert explicit(model, "pose the blue block at 10 cm of the red cup, on the wood table", "m_kitchen") == {
        hold("blue_block", 1), Constraint("proximity", "blue_block", "red_cup", "terminal", "active", 0.35, 2)}


# 8. manner and ordering clauses
def test_do_it_carefully_and_prepone(model):
    g = grounded(model, "touch the green box. kindly do it carefully.")
    assert {c for c in g.constraint_set if not c.is_implicit_collision} == {touch("green_box")}
    assert g.extra["speed"] == 0.5 and "do it" in g.extra["ignored"]
    text = "kindly prepone the green box, first touch the green box then go to the red box"
    assert explicit(model, text) == {touch("green_box", 1), go("red_box", 2)}
    assert ignored(model, text) == ["prepone the green box"]
    # an object named only in the "prepone" clause is never dropped
    with pytest.raises(InstructionError):
        understand(model, "prepone the yellow chair, first touch the green box then go to the red box",
                   world("default"))


# 9. distances and clearances said the learners' way
def test_half_metre_and_a_bound_after_the_distance(model):
    assert explicit(model, "stop at half metre distance from the green box") == {
        go("green_box", d=0.75), Constraint("proximity", "base", "green_box", "terminal", "inverted", 0.25)}
    assert explicit(model, "keep atleast half metre away from the red box and go to the yellow chair") == {
        avoid("red_box", 0.5), go("yellow_chair")}
    text = "go to the yellow chair but keep away from the red box and the blue crate, one metre distance minimum"
    assert explicit(model, text) == {go("yellow_chair"), avoid("red_box", 1.0), avoid("blue_crate", 1.0)}
    assert "read 'one metre distance minimum' as 'at least one metre'" in reported(model, text)


def test_keep_away_without_from(model):
    assert explicit(model, "go to the yellow chair but keep away red box 30 centimeter") == {
        go("yellow_chair"), avoid("red_box", 0.3)}
    assert explicit(model, "go to the yellow chair but red box keep away 1 meter") == {
        go("yellow_chair"), avoid("red_box", 1.0)}
    assert explicit(model, "go to the yellow chair, heaps of room round the red box") == {
        go("yellow_chair"), avoid("red_box")}
    assert explicit(model, "keep distance from the red box and go to the green box") == {
        go("green_box"), avoid("red_box")}


def test_a_closing_keep_distance_after_a_goal(model):
    assert same_as(model, "go to the green box, keep 50 centimeter", "go 50 centimeter from the green box")
    assert "keep" in ignored(model, "go to the green box, keep 50 centimeter")


# 10. more placing and returning
def test_keep_it_side_of_and_returning(model):
    assert explicit(model, "pick up the yellow block and keep it side of the green can", "m_kitchen") == {
        hold("yellow_block", 1), Constraint("proximity", "yellow_block", "green_can", "terminal", "active", None, 2)}
    text = "first pick up the blue block, then put it on the black shelf, lastly come back to here"
    assert explicit(model, text, "m_kitchen") == {hold("blue_block", 1), on("blue_block", "black_shelf", 2),
                                                  go(START, 3)}
    assert explicit(model, "grab the red cup, put it on the black shelf and come back where you started",
                    "m_kitchen") == {hold("red_cup", 1), on("red_cup", "black_shelf", 2), go(START, 3)}
    assert explicit(model, "go to the green box, dont go bumping the red box") == {go("green_box")}
    assert explicit(model, "go to the orange table passing not near the red chair", "kitchen") == {
        go("orange_table"), avoid("red_chair")}


# 11. negated clauses
def test_a_negated_pick_up_with_nothing_picked_up_adds_nothing(model):
    assert explicit(model, "tap the red box with your gripper. dont pick it up") == {touch("red_box")}
    assert "dont pick it up" in ignored(model, "tap the red box with your gripper. dont pick it up")
    assert explicit(model, "touch the red cup, but don't take it", "m_kitchen") == {touch("red_cup")}
    # with a pick-up asked elsewhere it is no idle remark: left to the parser (refused)
    with pytest.raises(ValueError):
        understand(model, "pick up the red cup and put it on the black shelf, don't pick up the blue block",
                   world("m_kitchen"))


def test_a_negated_touch_after_a_comma_joins_like_but(model):
    assert same_as(model, "go near the blue crate and face it, dont touch it",
                   "go near the blue crate and face it but don't touch it")
    # "don't go up to X" after a comma was meant as "not all the way": not read as avoiding X
    with pytest.raises(ValueError):
        understand(model, "go near the blue crate and face it, dont go up to the blue crate", world("default"))
