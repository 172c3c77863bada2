"""Session 5 ("words"): colloquial and dialect wording (drake_dcg.language.colloquial_forms), one
family per test, through the front end with the shipped model on the repository's scenes: the
grounded set is what the plain wording gives, every rewrite is reported, every word dropped is listed
as ignored, and the near misses stay refused (never an exit 0 that means something else). The
sentences are new ones of each construction, not the s4 probes' own lines."""
from __future__ import annotations

import pytest

from drake_dcg.inference.errors import GroundingError
from drake_dcg.inference.front_end import notes, understand
from drake_dcg.language.errors import InstructionError

from helpers import avoid, explicit, face, go, hold, on, reported, touch, world


def same_as(model, typed: str, plain: str, scene: str = "default") -> list[str]:
    """`typed` grounds to exactly the set of `plain` (implicit constraints too); its notes (where
    helpers.same_as returns the constraints: the tests here assert what was reported)."""
    w = world(scene)
    g, p = understand(model, typed, w), understand(model, plain, w)
    assert g.question is None and p.question is None
    assert g.constraint_set == p.constraint_set, (typed, plain)
    return notes(g)


def refused(model, text: str, scene: str = "default") -> None:
    with pytest.raises((InstructionError, GroundingError)):
        g = understand(model, text, world(scene))
        if g.question is not None:  # a question is not an answer either
            raise InstructionError(text)


# -- spoken spellings ----------------------------------------------------------------------------


def test_g_dropping_reads_the_ing_word_and_says_so(model):
    out = same_as(model, "go to the yellow chair while stayin away from the blue crate",
                  "go to the yellow chair while staying away from the blue crate")
    assert "read 'stayin' as 'staying'" in out


def test_g_dropping_leaves_words_of_english_and_lexicon_words(model):
    # "basin" is a lexicon word (a sink): never "basing"
    same_as(model, "go to the basin", "go to the sink", "kitchen")
    refused(model, "go to the red box violin")  # "violin" is English: named, never "violing"


def test_er_for_ow_only_onto_a_lexicon_word(model):
    out = same_as(model, "face the yeller chair", "face the yellow chair")
    assert "read 'yeller' as 'yellow'" in out
    refused(model, "go to the chair by the winder")  # "window" is no word of the lexicon


def test_bout_before_a_distance_is_about(model):
    out = same_as(model, "stop bout 2 feet from the red box", "stop about 2 feet from the red box")
    assert "read 'bout' as 'about'" in out
    refused(model, "go bout the red box")  # no distance after it: left as typed


def test_un_after_a_describing_word_is_one(model):
    same_as(model, "face the big box, not the small un", "face the big box, not the small one", "living")


def test_them_before_a_noun_phrase_is_the(model):
    same_as(model, "keep away from both them orange cones and go to the barrel",
            "keep away from both orange cones and go to the barrel", "yard")


def test_an_before_a_verb_is_and(model):
    out = same_as(model, "go to the red box an face the yellow chair", "go to the red box and face the yellow chair")
    assert "read 'an' as 'and'" in out
    assert not any("as 'and'" in n for n in reported(model, "go to an orange table", "kitchen"))


def test_countertop_is_the_surface_noun(model):
    same_as(model, "face the white tabletop", "face the white table", "m_kitchen")


# -- go verbs and places -------------------------------------------------------------------------


def test_dialect_go_verbs_before_a_direction(model):
    out = same_as(model, "amble over to the green box", "go over to the green box")
    assert "read 'amble' as 'go'" in out
    same_as(model, "hightail it over to the couch", "go over to the couch", "living")
    refused(model, "zip the red box")  # not before a direction: not a go verb


def test_go_verb_particle_on_before_a_direction(model):
    out = same_as(model, "come on over to the red box", "come over to the red box")
    assert "read 'come on' as 'come'" in out
    same_as(model, "scoot on in between the red box and the blue crate", "go between the red box and the blue crate")
    refused(model, "come on")


def test_yonder_before_a_place_is_dropped(model):
    out = same_as(model, "drive over yonder to the fridge", "drive over to the fridge", "kitchen")
    assert "ignored: 'yonder'" in out
    refused(model, "go over yonder")  # no place after it


def test_go_sit_by_and_durations(model):
    same_as(model, "go sit down by the couch", "go by the couch", "living")
    out = same_as(model, "go set by the fridge for a while", "go by the fridge", "kitchen")
    assert "ignored: 'for a while'" in out


# -- opinion framing and comments -------------------------------------------------------------------


def test_opinion_hedges_are_ignored(model):
    out = same_as(model, "go to the green box i guess", "go to the green box")
    assert "ignored: 'i guess'" in out
    same_as(model, "you know, face the yellow chair", "face the yellow chair")
    refused(model, "i think the box is red")


def test_comment_segments_about_the_speaker(model):
    out = same_as(model, "my daughter bought you last week, go to the red box", "go to the red box")
    assert "ignored: 'my daughter bought you last week'" in out
    out = same_as(model, "go to the sink, my feet are tired", "go to the sink", "kitchen")
    assert "ignored: 'my feet are tired'" in out
    refused(model, "go to the sink, my bottle is by the fridge", "kitchen")  # names an object: SPEC 9.4


def test_leading_now_before_address_and_framing(model):
    same_as(model, "now darling, i want you to face the red box", "face the red box")


# -- "off", distances, berth --------------------------------------------------------------------------


def test_keep_off_and_keep_way_from(model):
    out = same_as(model, "keep off the green box and go to the yellow chair",
                  "keep away from the green box and go to the yellow chair")
    assert "read 'keep off' as 'keep away from'" in out
    same_as(model, "stay way from the blue crate and go to the red box",
            "stay away from the blue crate and go to the red box")


def test_a_good_distance_and_minimum(model):
    out = same_as(model, "stay a good 2 metres from the red box and go to the yellow chair",
                  "stay at least 2 metres from the red box and go to the yellow chair")
    assert "read 'a good' as 'at least'" in out
    same_as(model, "go to the sink and keep minimum 1 m from the bottle",
            "go to the sink and keep at least 1 m from the bottle", "kitchen")


def test_give_it_a_wide_berth(model):
    same_as(model, "go to the fridge and give the bottle a wide berth",
            "go to the fridge and keep away from the bottle", "kitchen")
    refused(model, "give the bottle a wide smile", "kitchen")


# -- placing and cautions ---------------------------------------------------------------------------


def test_put_down_on_and_tump_over(model):
    same_as(model, "set the red cup down on the white counter", "set the red cup on the white counter", "m_kitchen")
    refused(model, "put the green can back on the white counter", "m_kitchen")  # may already be there


def test_mind_the_object_is_dont_hit_it(model):
    out = same_as(model, "go to the fridge, mind the bottle", "go to the fridge, don't hit the bottle", "kitchen")
    assert any("'mind'" in n for n in out)
    refused(model, "go to the fridge, mind the gap", "kitchen")  # names no object: left as typed


# -- kitchen calls ------------------------------------------------------------------------------------


def test_calls_as_segments_of_their_own(model):
    out = same_as(model, "heard. go to the couch", "go to the couch", "living")
    assert "ignored: 'heard'" in out
    same_as(model, "yes chef, face the red ball", "face the red ball", "living")
    same_as(model, "corner! drive to the barrel", "drive to the barrel", "yard")
    same_as(model, "the barrel. go go go", "go to the barrel", "yard")


def test_place_calls_need_their_punctuation(model):
    # "behind" with no "!" or "." after it stays the place word
    g = understand(model, "behind the red box", world("default"))
    assert any(c.relation == "side" for c in g.constraint_set)
    refused(model, "go go go")  # only calls: nothing to do


def test_leading_distance_and_bare_object_with_a_caution(model):
    same_as(model, "2 metres in front of the fridge", "go 2 metres in front of the fridge", "kitchen")
    same_as(model, "couch. don't hit the red ball", "go to the couch and don't hit the red ball", "living")


# -- Russian-L1 ---------------------------------------------------------------------------------------


def test_make_a_turn_and_look_on(model):
    same_as(model, "make a turn to the red chair", "turn to the red chair", "kitchen")
    same_as(model, "look on the sink", "look at the sink", "kitchen")


def test_in_the_left_from(model):
    same_as(model, "stand in the left from the red box", "stand to the left of the red box", "kitchen")
    same_as(model, "stand on left side of the orange table", "stand on the left side of the orange table", "kitchen")


def test_object_before_verb(model):
    same_as(model, "go to the barrel, pipe not touch", "go to the barrel but don't touch the pipe", "yard")
    same_as(model, "go to the barrel, pipe and hammer avoid on 1 m",
            "go to the barrel, keep at least 1 m away from pipe and hammer", "yard")
    same_as(model, "go to the barrel, from the pipe keep away on 1 m minimum",
            "go to the barrel, keep at least 1 m away from the pipe", "yard")


def test_start_end_and_verb_last(model):
    same_as(model, "go to the couch, then return in start point", "go to the couch, then return to the start", "living")
    same_as(model, "go to the fridge, in end face the sink", "go to the fridge, finally face the sink", "kitchen")
    same_as(model, "to the fridge go", "go to the fridge", "kitchen")
    same_as(model, "touch the red box by gripper", "touch the red box with gripper")


def test_in_distance_only_for_a_stop_of_its_own(model):
    same_as(model, "stop in 2 m from the fridge", "stop 2 m from the fridge", "kitchen")
    # after a goal, "stop in D" is left refused: the testers meant more than the union SPEC gives
    refused(model, "go to the fridge and stop in 2 m from it", "kitchen")


def test_lead_in_motion_before_another_verb(model):
    out = same_as(model, "come over and touch the red box", "touch the red box")
    assert "ignored: 'come over and'" in out
    same_as(model, "go over between the red box and the blue crate", "go between the red box and the blue crate")
    refused(model, "go over")  # no goal at all


def test_emphatic_dont_you(model):
    out = same_as(model, "go to the red box but don't you touch the green box",
                  "go to the red box but don't touch the green box")
    assert "ignored: 'you'" in out


def test_trailing_both_after_two_objects(model):
    same_as(model, "go to the couch and keep clear of the red ball and the small box both",
            "go to the couch and keep clear of the red ball and the small box", "living")


def test_verbless_put_with_up_on(model):
    same_as(model, "blue block up on the red box", "blue block on the red box", "m_kitchen")


def test_a_short_segment_is_not_a_comment(model):
    refused(model, "go to the red box, my left")  # may say where: never dropped as a comment


def test_lead_in_only_at_the_start(model):
    # after a stage marker the words are left to the readers before this module (blind4's labels)
    refused(model, "face the red box first, then go over and touch it")


def test_closing_now_is_a_hedge(model):
    out = same_as(model, "pick up the red cup, dont put it down now", "pick up the red cup", "m_kitchen")
    assert "ignored: 'now'" in out


# -- reviewer's round (words2): no exit 0 with a wrong or incomplete meaning ---------------------------


def as_plain(model, typed: str, plain: str, scene: str = "default") -> None:
    """`typed` has the outcome of the plain wording: the same set, or refused (or asked) as it is."""
    try:
        p = understand(model, plain, world(scene))
    except (InstructionError, GroundingError):
        p = None
    if p is None or p.question is not None:
        refused(model, typed, scene)
    else:
        same_as(model, typed, plain, scene)


def never_goes_to(model, text: str, x: str, scene: str = "default") -> None:
    """`text` is refused, asked, or grounded without a "go to x" stage."""
    try:
        g = understand(model, text, world(scene))
    except (InstructionError, GroundingError):
        return
    if g.question is None:
        assert not any(c.relation == "proximity" and c.child == x and c.window == "terminal"
                       and c.expression == "active" for c in g.constraint_set), (text, g.constraint_set)


def test_bare_object_then_a_caution_that_refers_back_only_introduces_it(model):
    """SPEC 9.4: a bare object phrase followed by a sentence that refers back (a pronoun, the same noun)
    only introduces it: never "go to" it (which would contradict "don't go near it")."""
    for text, scene, x in (("the chair: don't touch it", "m_kitchen", "yellow_chair"),
                           ("the chair. don't go near it", "m_kitchen", "yellow_chair"),
                           ("the red box. avoid it", "default", "red_box"),
                           ("couch. dont go near it", "living", "blue_couch"),
                           ("the red box. dont touch the red box", "default", "red_box"),
                           ("the cup. dont knock it over, put the block on the shelf", "m_kitchen", "red_cup")):
        never_goes_to(model, text, x, scene)
    as_plain(model, "the chair. don't go near it", "don't go near the chair", "m_kitchen")
    as_plain(model, "the red box. avoid it", "avoid the red box")
    as_plain(model, "couch. dont go near it", "dont go near the couch", "living")
    # a caution naming a different object still makes the bare phrase the goal
    same_as(model, "couch. don't hit the red ball", "go to the couch and don't hit the red ball", "living")


def test_a_segment_with_a_motion_verb_is_no_kitchen_call(model):
    for text, scene in (("touch the red box. go behind!", "default"), ("go behind. then touch the chair", "m_kitchen"),
                        ("move behind. touch the chair", "m_kitchen")):
        refused(model, text, scene)  # "go behind" is a request: never ignored as a call
    same_as(model, "heard. go to the couch", "go to the couch", "living")
    same_as(model, "the barrel. go go go", "go to the barrel", "yard")


def test_lead_in_motion_is_kept_before_face_and_look(model):
    """"go over and face X" asks to travel as well: the lead-in is dropped only before a verb that says
    where to go itself (touch, put, stand by ...)."""
    refused(model, "go over and face the chair", "m_kitchen")
    refused(model, "go over and look at the chair", "m_kitchen")
    refused(model, "come over and face the red box")
    same_as(model, "go over and touch the red box", "touch the red box")


def test_a_segment_carrying_a_request_is_no_comment(model):
    for text, scene in (("go to the chair, there is a puddle so go slowly", "m_kitchen"),
                        ("go to the chair, my back hurts so be careful", "m_kitchen"),
                        ("go to the chair, there is a spill on the left so avoid that side", "m_kitchen"),
                        ("touch the red box, i meant on the left", "default")):
        refused(model, text, scene)  # the speed, the care, the side are never dropped with the comment
    out = same_as(model, "go to the fridge, my knees ain't what they were", "go to the fridge", "kitchen")
    assert any(line.startswith("ignored:") for line in out)


def test_in_a_minute_is_dropped_whole(model):
    out = same_as(model, "go to the red box in a minute", "go to the red box")
    assert "ignored: 'in a minute'" in out


def test_you_know_after_do_stays_a_question(model):
    with pytest.raises(InstructionError) as e:
        g = understand(model, "do you know where the chair is", world("m_kitchen"))
        if g.question is not None:
            raise InstructionError(g.question.text)
    assert "do where" not in str(e.value)
    out = same_as(model, "go to the chair you know", "go to the chair", "m_kitchen")
    assert "ignored: 'you know'" in out


def test_zip_it_is_not_go(model):
    refused(model, "zip it over to the chair", "m_kitchen")
    same_as(model, "zip over to the chair", "go over to the chair", "m_kitchen")
