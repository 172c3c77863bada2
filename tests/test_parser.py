"""The parser's trees follow docs/language.md (trees.md) exactly; its errors are typed and say where."""
from __future__ import annotations

import textwrap

import pytest

from drake_dcg.language.errors import (
    EmptyInstructionError,
    InstructionError,
    OutOfScopeError,
    TooLongError,
    UnknownWordError,
    UnparseableError,
)
from drake_dcg.language.parser import MAX_TOKENS, load_grammar, parse, parse_scored, tokenize
from drake_dcg.lexicon import load_lexicon

# Every instruction of shared/cases/freeform.jsonl (copied: tests read only repository files).
FREEFORM = [
    ("move near the red box and the blue crate",
     "(S (VP (VB move) (PP (IN near) (NP (NP (DT the) (JJ red) (NN box)) (CC and) (NP (DT the) (JJ blue) (NN crate))))))"),
    ("go to the green box",
     "(S (VP (VB go) (PP (TO to) (NP (DT the) (JJ green) (NN box)))))"),
    ("drive away from the yellow chair",
     "(S (VP (VB drive) (PP (RB away) (IN from) (NP (DT the) (JJ yellow) (NN chair)))))"),
    ("touch the red box",
     "(S (VP (VB touch) (NP (DT the) (JJ red) (NN box))))"),
    ("face the yellow chair",
     "(S (VP (VB face) (NP (DT the) (JJ yellow) (NN chair))))"),
    ("go to the biggest box",
     "(S (VP (VB go) (PP (TO to) (NP (DT the) (JJS biggest) (NN box)))))"),
    ("approach the smallest box",
     "(S (VP (VB approach) (NP (DT the) (JJS smallest) (NN box))))"),
    ("walk to the ball",
     "(S (VP (VB walk) (PP (TO to) (NP (DT the) (NN ball)))))"),
    ("go to the red box near the table",
     "(S (VP (VB go) (PP (TO to) (NP (NP (DT the) (JJ red) (NN box)) (PP (IN near) (NP (DT the) (NN table)))))))"),
    ("move behind the blue box",
     "(S (VP (VB move) (PP (IN behind) (NP (DT the) (JJ blue) (NN box)))))"),
    ("drive to the front of the refrigerator",
     "(S (VP (VB drive) (PP (TO to) (DT the) (NN front) (IN of) (NP (DT the) (NN refrigerator)))))"),
    ("go to the barrel and face the sink",
     "(S (VP (VP (VB go) (PP (TO to) (NP (DT the) (NN barrel)))) (CC and) (VP (VB face) (NP (DT the) (NN sink)))))"),
    ("navigate to the orange cone",
     "(S (VP (VB navigate) (PP (TO to) (NP (DT the) (JJ orange) (NN cone)))))"),
    ("go near the pipe while staying away from the green cone",
     "(S (VP (VB go) (PP (IN near) (NP (DT the) (NN pipe))) (SBAR (IN while) (VP (VBG staying) (PP (RB away) (IN from) (NP (DT the) (JJ green) (NN cone)))))))"),
    ("walk to the left of the green chair",
     "(S (VP (VB walk) (PP (TO to) (DT the) (NN left) (IN of) (NP (DT the) (JJ green) (NN chair)))))"),
    ("put your gripper near the table",
     "(S (VP (VB put) (NP (PRP$ your) (NN gripper)) (PP (IN near) (NP (DT the) (NN table)))))"),
    ("approach the blue box",
     "(S (VP (VB approach) (NP (DT the) (JJ blue) (NN box))))"),
]

# SPEC section 5 phrase patterns and every construction of trees.md, plus the documented extensions.
CONSTRUCTIONS = [
    # trees.md examples verbatim
    ("go to the box",
     "(S (VP (VB go) (PP (TO to) (NP (DT the) (NN box)))))"),
    ("approach the box",
     "(S (VP (VB approach) (NP (DT the) (NN box))))"),
    ("go to the ball",
     "(S (VP (VB go) (PP (TO to) (NP (DT the) (NN ball)))))"),
    ("approach the box with your gripper",
     "(S (VP (VB approach) (NP (DT the) (NN box)) (PP (IN with) (NP (PRP$ your) (NN gripper)))))"),
    ("go to the box that is behind the chair",
     "(S (VP (VB go) (PP (TO to) (NP (NP (DT the) (NN box)) (SBAR (WDT that) (VBZ is) "
     "(PP (IN behind) (NP (DT the) (NN chair))))))))"),
    ("move to the red box and the blue crate",
     "(S (VP (VB move) (PP (TO to) (NP (NP (DT the) (JJ red) (NN box)) (CC and) (NP (DT the) (JJ blue) (NN crate))))))"),
    ("approach the red box near the table",
     "(S (VP (VB approach) (NP (NP (DT the) (JJ red) (NN box)) (PP (IN near) (NP (DT the) (NN table))))))"),
    ("go toward the cone",
     "(S (VP (VB go) (PP (IN toward) (NP (DT the) (NN cone)))))"),
    ("go towards the cone",
     "(S (VP (VB go) (PP (IN towards) (NP (DT the) (NN cone)))))"),
    ("approach to the table",
     "(S (VP (VB approach) (PP (TO to) (NP (DT the) (NN table)))))"),
    ("go at the sink",
     "(S (VP (VB go) (PP (IN at) (NP (DT the) (NN sink)))))"),
    ("go by the couch",
     "(S (VP (VB go) (PP (IN by) (NP (DT the) (NN couch)))))"),
    ("move beside the barrel",
     "(S (VP (VB move) (PP (IN beside) (NP (DT the) (NN barrel)))))"),
    ("move next to the sink",
     "(S (VP (VB move) (PP (JJ next) (TO to) (NP (DT the) (NN sink)))))"),
    ("drive close to the fridge",
     "(S (VP (VB drive) (PP (RB close) (TO to) (NP (DT the) (NN fridge)))))"),
    ("go to the right of the table",
     "(S (VP (VB go) (PP (TO to) (DT the) (NN right) (IN of) (NP (DT the) (NN table)))))"),
    ("go in front of the couch",
     "(S (VP (VB go) (PP (IN in) (NN front) (IN of) (NP (DT the) (NN couch)))))"),
    ("go to the back of the sink",
     "(S (VP (VB go) (PP (TO to) (DT the) (NN back) (IN of) (NP (DT the) (NN sink)))))"),
    ("approach the front of the fridge",
     "(S (VP (VB approach) (PP (DT the) (NN front) (IN of) (NP (DT the) (NN fridge)))))"),
    ("approach the back of the couch",
     "(S (VP (VB approach) (PP (DT the) (NN back) (IN of) (NP (DT the) (NN couch)))))"),
    ("approach the left of the table",
     "(S (VP (VB approach) (PP (DT the) (NN left) (IN of) (NP (DT the) (NN table)))))"),
    ("approach the right of the box",
     "(S (VP (VB approach) (PP (DT the) (NN right) (IN of) (NP (DT the) (NN box)))))"),
    ("leave the table",
     "(S (VP (VB leave) (NP (DT the) (NN table))))"),
    ("move far from the barrel",
     "(S (VP (VB move) (PP (RB far) (IN from) (NP (DT the) (NN barrel)))))"),
    ("run far away from the pipe",
     "(S (VP (VB run) (PP (RB far) (RB away) (IN from) (NP (DT the) (NN pipe)))))"),
    ("turn to the chair",
     "(S (VP (VB turn) (PP (TO to) (NP (DT the) (NN chair)))))"),
    ("turn toward the sink",
     "(S (VP (VB turn) (PP (IN toward) (NP (DT the) (NN sink)))))"),
    ("look at the bottle",
     "(S (VP (VB look) (PP (IN at) (NP (DT the) (NN bottle)))))"),
    ("point at the hammer",
     "(S (VP (VB point) (PP (IN at) (NP (DT the) (NN hammer)))))"),
    ("tap the ball",
     "(S (VP (VB tap) (NP (DT the) (NN ball))))"),
    ("hit the cone",
     "(S (VP (VB hit) (NP (DT the) (NN cone))))"),
    ("bump the box",
     "(S (VP (VB bump) (NP (DT the) (NN box))))"),
    ("reach the box with your hand",
     "(S (VP (VB reach) (NP (DT the) (NN box)) (PP (IN with) (NP (PRP$ your) (NN hand)))))"),
    ("move your hand to the bottle",
     "(S (VP (VB move) (NP (PRP$ your) (NN hand)) (PP (TO to) (NP (DT the) (NN bottle)))))"),
    ("approach the box with your gripper",
     "(S (VP (VB approach) (NP (DT the) (NN box)) (PP (IN with) (NP (PRP$ your) (NN gripper)))))"),
    ("go to the table without touching the chair",
     "(S (VP (VB go) (PP (TO to) (NP (DT the) (NN table))) (SBAR (IN without) (VP (VBG touching) (NP (DT the) (NN chair))))))"),
    ("go to the table while avoiding the chair",
     "(S (VP (VB go) (PP (TO to) (NP (DT the) (NN table))) (SBAR (IN while) (VP (VBG avoiding) (NP (DT the) (NN chair))))))"),
    ("avoid the red cone",
     "(S (VP (VB avoid) (NP (DT the) (JJ red) (NN cone))))"),
    ("keep away from the cone",
     "(S (VP (VB keep) (PP (RB away) (IN from) (NP (DT the) (NN cone)))))"),
    ("stay away from the barrel",
     "(S (VP (VB stay) (PP (RB away) (IN from) (NP (DT the) (NN barrel)))))"),
    ("keep clear of the couch",
     "(S (VP (VB keep) (PP (JJ clear) (IN of) (NP (DT the) (NN couch)))))"),
    ("go to the couch while keeping clear of the table",
     "(S (VP (VB go) (PP (TO to) (NP (DT the) (NN couch))) (SBAR (IN while) (VP (VBG keeping) (PP (JJ clear) (IN of) (NP (DT the) (NN table)))))))"),
    ("go to the box which is near the table",
     "(S (VP (VB go) (PP (TO to) (NP (NP (DT the) (NN box)) (SBAR (WDT which) (VBZ is) (PP (IN near) (NP (DT the) (NN table))))))))"),
    ("go to the biggest red box",
     "(S (VP (VB go) (PP (TO to) (NP (DT the) (JJS biggest) (JJ red) (NN box)))))"),
    ("go to the nearest chair",
     "(S (VP (VB go) (PP (TO to) (NP (DT the) (JJS nearest) (NN chair)))))"),
    ("approach the tallest bottle",
     "(S (VP (VB approach) (NP (DT the) (JJS tallest) (NN bottle))))"),
    ("go to the bigger box",
     "(S (VP (VB go) (PP (TO to) (NP (DT the) (JJR bigger) (NN box)))))"),
    ("go to the big red box",
     "(S (VP (VB go) (PP (TO to) (NP (DT the) (JJ big) (JJ red) (NN box)))))"),
    ("approach the farthest object",
     "(S (VP (VB approach) (NP (DT the) (JJS farthest) (NN object))))"),
    ("touch the red box the blue crate and the green ball",
     "(S (VP (VB touch) (NP (NP (DT the) (JJ red) (NN box)) (NP (DT the) (JJ blue) (NN crate)) (CC and) (NP (DT the) (JJ green) (NN ball)))))"),
    ("touch the red box and the blue crate and the green ball",
     "(S (VP (VB touch) (NP (NP (DT the) (JJ red) (NN box)) (CC and) (NP (DT the) (JJ blue) (NN crate)) (CC and) (NP (DT the) (JJ green) (NN ball)))))"),
    ("go to the box and face the chair and touch the ball",
     "(S (VP (VP (VB go) (PP (TO to) (NP (DT the) (NN box)))) (CC and) (VP (VB face) (NP (DT the) (NN chair))) (CC and) (VP (VB touch) (NP (DT the) (NN ball)))))"),
    ("go to the box and face the chair",
     "(S (VP (VP (VB go) (PP (TO to) (NP (DT the) (NN box)))) (CC and) (VP (VB face) (NP (DT the) (NN chair)))))"),
    ("put the robot's gripper near the table",
     "(S (VP (VB put) (NP (NP (DT the) (NN robot) (POS 's)) (NN gripper)) (PP (IN near) (NP (DT the) (NN table)))))"),
    ("move yourself to the box",
     "(S (VP (VB move) (NP (PRP yourself)) (PP (TO to) (NP (DT the) (NN box)))))"),
    ("move the robot to the box",
     "(S (VP (VB move) (NP (DT the) (NN robot)) (PP (TO to) (NP (DT the) (NN box)))))"),
    ("raise your arm",
     "(S (VP (VB raise) (NP (PRP$ your) (NN arm))))"),
    ("place its hand near the bottle",
     "(S (VP (VB place) (NP (PRP$ its) (NN hand)) (PP (IN near) (NP (DT the) (NN bottle)))))"),
    ("go to box",
     "(S (VP (VB go) (PP (TO to) (NP (NN box)))))"),
    ("go near the table please",
     "(S (VP (VB go) (PP (IN near) (NP (DT the) (NN table)))))"),
    ("go to the sink while avoiding the chair and staying away from the table",
     "(S (VP (VB go) (PP (TO to) (NP (DT the) (NN sink))) (SBAR (IN while) (VP (VP (VBG avoiding) (NP (DT the) (NN chair))) (CC and) (VP (VBG staying) (PP (RB away) (IN from) (NP (DT the) (NN table))))))))"),
    ("go to the sink while avoiding the chair without touching the table",
     "(S (VP (VB go) (PP (TO to) (NP (DT the) (NN sink))) (SBAR (IN while) (VP (VBG avoiding) (NP (DT the) (NN chair)))) (SBAR (IN without) (VP (VBG touching) (NP (DT the) (NN table))))))"),
    ("go to the box near the table behind the chair",
     "(S (VP (VB go) (PP (TO to) (NP (NP (DT the) (NN box)) (PP (IN near) (NP (NP (DT the) (NN table)) (PP (IN behind) (NP (DT the) (NN chair)))))))))"),
    ("face the box to the left of the table",
     "(S (VP (VB face) (NP (NP (DT the) (NN box)) (PP (TO to) (DT the) (NN left) (IN of) (NP (DT the) (NN table))))))"),
    ("touch the ball that is in front of the couch with your gripper",
     "(S (VP (VB touch) (NP (NP (DT the) (NN ball)) (SBAR (WDT that) (VBZ is) (PP (IN in) (NN front) (IN of) (NP (DT the) (NN couch))))) (PP (IN with) (NP (PRP$ your) (NN gripper)))))"),
]


@pytest.mark.parametrize("instruction, tree", FREEFORM, ids=[s for s, _ in FREEFORM])
def test_freeform_instructions_parse_to_the_contract_tree(instruction, tree):
    assert parse(instruction)[0].bracketed() == tree


@pytest.mark.parametrize("instruction, tree", CONSTRUCTIONS, ids=[s for s, _ in CONSTRUCTIONS])
def test_constructions_parse_to_the_contract_tree(instruction, tree):
    assert parse(instruction)[0].bracketed() == tree


def test_every_root_is_s_over_one_vp_and_scores_are_sorted():
    for instruction, _ in FREEFORM + CONSTRUCTIONS:
        scored = parse_scored(instruction, k=5)
        assert 1 <= len(scored) <= 5
        scores = [lp for _, lp in scored]
        assert scores == sorted(scores, reverse=True)
        assert all(lp < 0 for lp in scores)
        for tree, _ in scored:
            assert tree.label == "S" and not tree.tokens and [c.label for c in tree.children] == ["VP"]
        assert len({t.bracketed() for t, _ in scored}) == len(scored)  # no duplicate trees


def test_pp_attachment_ambiguity_returns_both_readings_np_attachment_first():
    trees = [t.bracketed() for t in parse("go to the box near the table", k=5)]
    assert trees[:2] == [
        "(S (VP (VB go) (PP (TO to) (NP (NP (DT the) (NN box)) (PP (IN near) (NP (DT the) (NN table)))))))",
        "(S (VP (VB go) (PP (TO to) (NP (DT the) (NN box))) (PP (IN near) (NP (DT the) (NN table)))))",
    ]
    assert len(trees) == 2
    assert [t.bracketed() for t in parse("go to the box near the table", k=1)] == trees[:1]


def test_k_best_returns_the_k_most_probable_distinct_trees():
    # a PP chain is right-branching inside the NP; only the VP split point varies: 6 readings
    chain = "go to the box near the table near the chair near the sink near the couch near the ball"
    assert len(parse(chain, k=50)) == 6
    s = "go to the box near the table and the chair near the sink and the couch near the ball"
    every = parse_scored(s, k=50)
    assert len(every) == 14
    best = parse_scored(s, k=5)
    assert [t.bracketed() for t, _ in best] == [t.bracketed() for t, _ in every[:5]]
    assert [lp for _, lp in best] == pytest.approx([lp for _, lp in every[:5]])
    assert len({t.bracketed() for t, _ in every}) == 14


def test_tokens_carry_tags_and_positions_of_tokenize():
    instruction = "Please go to the robot's left?"
    assert tokenize(instruction) == ["please", "go", "to", "the", "robot", "'s", "left"]
    tree = parse("please, walk to the LEFT of the green chair!")[0]
    leaves = tree.leaves()
    assert [t.index for t in leaves] == list(range(1, 9))
    assert [(t.word, t.tag) for t in leaves][:3] == [("walk", "VB"), ("to", "TO"), ("the", "DT")]
    assert tree.text() == "walk to the left of the green chair"
    vp = tree.children[0]
    assert vp.tokens[0].word == "walk" and vp.children[0].label == "PP"
    assert vp.children[0].words == ("to", "the", "left", "of")
    assert vp.children[0].span == (2, 9)


def test_tokenize_drops_punctuation_and_splits_clitics():
    assert tokenize("  Go to the box.  ") == ["go", "to", "the", "box"]
    assert tokenize("don't touch the chair, please") == ["do", "n't", "touch", "the", "chair", "please"]
    assert tokenize("the robot\u2019s gripper") == ["the", "robot", "'s", "gripper"]
    assert tokenize("!!! ???") == []


# --------------------------------------------------------------------------- errors


@pytest.mark.parametrize("instruction", ["", "   ", "?!.,", "please"])
def test_empty_instruction(instruction):
    with pytest.raises(EmptyInstructionError):
        parse(instruction)


def test_unknown_word_names_word_position_and_suggestion():
    with pytest.raises(UnknownWordError) as e:
        parse("go to the redd box")
    assert (e.value.word, e.value.position, e.value.suggestion) == ("redd", 3, "red")
    assert '"redd"' in str(e.value) and "word 4" in str(e.value) and '"red"' in str(e.value)
    with pytest.raises(UnknownWordError) as e:
        parse("go to the xqzvw")
    assert e.value.suggestion is None and e.value.position == 3


@pytest.mark.parametrize("instruction, phrase, what", [
    ("pick up the box", "pick up", "picking up"),
    ("grab the hammer", "grab", "picking up"),
    ("carry the box to the table", "carry", "carrying"),
    ("lift the bottle", "lift", "picking up"),
    ("turn left", "turn", "turning without a landmark"),
    ("turn around", "turn", "turning without a landmark"),
    ("turn", "turn", "turning without a landmark"),
    ("stop", "stop", "stopping"),
    ("halt now", "halt", "stopping"),
    ("wait for the ball", "wait", "stopping"),
    ("don't face the box", "don't", "negated"),
    ("go forward", "forward", "moving without a landmark"),
    ("face left", "face left", "turning without a landmark"),
    ("go back", "go back", "moving back without a landmark"),
])
def test_out_of_scope_says_what_and_what_instead(instruction, phrase, what):
    with pytest.raises(OutOfScopeError) as e:
        parse(instruction)
    assert e.value.phrase == phrase
    assert what in e.value.what
    assert "not supported" in str(e.value) and e.value.say in str(e.value)


@pytest.mark.parametrize("instruction, phrase, instead", [
    ("stop the crate", "stop the crate", "stop next to the crate"),
    ("roll the barrel over to the crate", "roll the barrel", "roll next to the barrel"),
    ("drive the red box", "drive the red box", "drive next to the red box"),
    ("get the box", "get the box", "get next to the box"),
])
def test_a_go_verb_with_an_object_moves_that_object_which_is_out_of_scope(instruction, phrase, instead):
    """Read as "go to X" these exited 0 with a goal nobody gave (blind probe 4)."""
    with pytest.raises(OutOfScopeError) as e:
        parse(instruction)
    assert (e.value.phrase, e.value.what) == (phrase, "moving or stopping objects")
    assert f'"{instead}"' in str(e.value)


@pytest.mark.parametrize("instruction", ["drive the robot to the red box", "move your gripper to the box",
                                         "stop next to the box", "go stand beside the box", "approach the box"])
def test_a_go_verb_moving_the_robot_or_a_part_stays_in_scope(instruction):
    assert parse(instruction)


def test_unknown_words_come_first_and_the_out_of_scope_phrase_is_named_too_and_turn_to_is_in_scope():
    # SPEC 8.4: every unknown word is named, whatever else the sentence asks; the out-of-scope
    # phrase is added to the same message (so one answer says everything to change), and its
    # own words ("pick") are never called unknown
    with pytest.raises(UnknownWordError) as e:
        parse("pick up the wibble")
    assert [u[0] for u in e.value.unknown] == ["wibble"]
    assert '"pick up" (word 1) asks for picking up or carrying objects' in str(e.value)
    with pytest.raises(OutOfScopeError):
        parse("pick up the red box")
    assert parse("turn to the chair")[0].bracketed() == "(S (VP (VB turn) (PP (TO to) (NP (DT the) (NN chair)))))"


def test_too_long():
    with pytest.raises(TooLongError) as e:
        parse(" ".join(["go to the box near the table"] * 7))
    assert e.value.limit == MAX_TOKENS and e.value.n_tokens == 49
    parse("go to the box " + " ".join(["near the red table"] * 9))  # exactly 40 tokens is fine


@pytest.mark.parametrize("instruction, position, fragment", [
    ("go the to box", 2, '"to" (word 3) cannot follow "go the"'),
    ("the box", None, "begin with a verb"),  # SPEC 8.4: an opening NP may introduce a referent
    ("go to the box near", None, "ends too early"),
    ("go to the red", None, "ends too early"),
    ("box go to the", None, "ends too early"),
])
def test_unparseable_says_where(instruction, position, fragment):
    with pytest.raises(UnparseableError) as e:
        parse(instruction)
    assert e.value.position == position
    assert fragment in str(e.value)


def test_unparseable_reports_the_longest_complete_prefix():
    with pytest.raises(UnparseableError) as e:
        parse("go to the box near")
    assert e.value.prefix == "go to the box"
    assert '"go to the box" alone would be one' in str(e.value)


def test_every_error_is_a_value_error():
    for cls in (EmptyInstructionError, UnknownWordError, UnparseableError, TooLongError, OutOfScopeError):
        assert issubclass(cls, InstructionError) and issubclass(cls, ValueError)
    with pytest.raises(ValueError):
        parse("go to the box", k=0)


# --------------------------------------------------------------------------- lexicon extension


@pytest.fixture()
def extra_lexicon(tmp_path):
    path = tmp_path / "my_words.yaml"
    path.write_text(textwrap.dedent("""\
        format_version: 1
        types:
          basket: {words: [basket, hamper], size: [0.5, 0.4, 0.4], shape: box}
          box: {words: [bin]}
        verbs:
          go: [scoot]
        colors:
          pink: [1.0, 0.6, 0.8, 1.0]
        prepositions:
          alongside: {tags: [IN], relation: near}
        """), encoding="utf-8")
    return path


def test_user_lexicon_adds_type_synonym_verb_colour_and_preposition(extra_lexicon):
    lex = load_lexicon(extra=[extra_lexicon])
    assert parse("scoot to the pink hamper", lexicon=lex)[0].bracketed() == \
        "(S (VP (VB scoot) (PP (TO to) (NP (DT the) (JJ pink) (NN hamper)))))"
    assert parse("approach the bin alongside the basket", lexicon=lex)[0].bracketed() == \
        "(S (VP (VB approach) (NP (NP (DT the) (NN bin)) (PP (IN alongside) (NP (DT the) (NN basket))))))"
    assert parse("go to the box while scooting away from the hamper", lexicon=lex)[0].bracketed() == \
        ("(S (VP (VB go) (PP (TO to) (NP (DT the) (NN box))) (SBAR (IN while) (VP (VBG scooting) "
         "(PP (RB away) (IN from) (NP (DT the) (NN hamper)))))))")
    assert lex.type_of_noun("hamper") == "basket" and lex.type_of_noun("bin") == "box"
    assert lex.verb_meaning("scoot") == "go"
    # the shipped lexicon does not know the new words, and grammars are cached per lexicon
    with pytest.raises(UnknownWordError):
        parse("scoot to the hamper")
    assert load_grammar(lex) is load_grammar(load_lexicon(extra=[extra_lexicon]))
    assert load_grammar(lex) is not load_grammar()


def test_user_lexicon_through_the_environment(extra_lexicon, monkeypatch):
    monkeypatch.setenv("DRAKE_DCG_LEXICON", str(extra_lexicon))
    assert parse("scoot near the basket")[0].bracketed() == \
        "(S (VP (VB scoot) (PP (IN near) (NP (DT the) (NN basket)))))"


def test_grammar_file_holds_no_words_and_lexical_rules_come_from_the_lexicon():
    from drake_dcg.language.parser import GRAMMAR_PATH

    text = "\n".join(line.split("#", 1)[0] for line in GRAMMAR_PATH.read_text().splitlines())
    assert '"' not in text and "'" not in text  # no terminals: the vocabulary lives in the lexicon only
    grammar = load_grammar()
    lexical = {p.rhs()[0] for p in grammar.pcfg.productions() if p.is_lexical()}
    # schema 2: "then" is a stage word, no longer refused; numbers are one open-class terminal (SPEC 8.1)
    assert lexical == set(load_lexicon().all_words()) | {"#num"}


def test_a_lexicon_without_some_word_classes_still_parses_what_it_can():
    from drake_dcg.lexicon import from_mapping

    raw = {k: v for k, v in load_lexicon().raw.items()
           if k not in ("possessives", "relative_pronouns", "subordinators", "instrument_prepositions")}
    lex = from_mapping(raw, "<reduced>")
    assert parse("go to the box near the table", lexicon=lex)[0].bracketed() == \
        "(S (VP (VB go) (PP (TO to) (NP (NP (DT the) (NN box)) (PP (IN near) (NP (DT the) (NN table)))))))"
    with pytest.raises(UnknownWordError):
        parse("go to the box while avoiding the chair", lexicon=lex)


# --------------------------------------------------------------------------- how people phrase instructions

# Constructions beyond trees.md (docs/language.md, "How people phrase instructions"): each tree is one the
# grounding model already reads (checked with the shipped model on tests/data/cases/probe2.jsonl).
PEOPLE = [
    ("flee from the barrel",
     "(S (VP (VB flee) (IN from) (NP (DT the) (NN barrel))))"),
    ("depart from the red box and the chair",
     "(S (VP (VB depart) (IN from) (NP (NP (DT the) (JJ red) (NN box)) (CC and) (NP (DT the) (NN chair)))))"),
    ("go back to the table",
     "(S (VP (VB go) (RB back) (PP (TO to) (NP (DT the) (NN table)))))"),
    ("move back behind the chair",
     "(S (VP (VB move) (RB back) (PP (IN behind) (NP (DT the) (NN chair)))))"),
    ("go right next to the box",
     "(S (VP (VB go) (RB right) (PP (JJ next) (TO to) (NP (DT the) (NN box)))))"),
    ("go to the red box and to the green box",
     "(S (VP (VB go) (PP (TO to) (NP (DT the) (JJ red) (NN box))) (CC and) (PP (TO to) (NP (DT the) (JJ green) (NN box)))))"),
    ("go to the left of the table and behind the chair",
     "(S (VP (VB go) (PP (TO to) (DT the) (NN left) (IN of) (NP (DT the) (NN table))) (CC and) "
     "(PP (IN behind) (NP (DT the) (NN chair)))))"),
    ("go near the fridge, near the sink and near the table",
     "(S (VP (VB go) (PP (IN near) (NP (DT the) (NN fridge))) (PP (IN near) (NP (DT the) (NN sink))) (CC and) "
     "(PP (IN near) (NP (DT the) (NN table)))))"),
    ("go to the table while staying away from the chair and away from the sink",
     "(S (VP (VB go) (PP (TO to) (NP (DT the) (NN table))) (SBAR (IN while) (VP (VBG staying) "
     "(PP (RB away) (IN from) (NP (DT the) (NN chair))) (CC and) (PP (RB away) (IN from) (NP (DT the) (NN sink)))))))"),
    ("turn to face the chair",
     "(S (VP (VB turn) (TO to) (VP (VB face) (NP (DT the) (NN chair)))))"),
    ("go and touch the box",
     "(S (VP (VB go) (CC and) (VP (VB touch) (NP (DT the) (NN box)))))"),
    ("while avoiding the chair, go to the box",
     "(S (VP (SBAR (IN while) (VP (VBG avoiding) (NP (DT the) (NN chair)))) (VB go) (PP (TO to) (NP (DT the) (NN box)))))"),
    ("go to the box, avoiding the chair",
     "(S (VP (VB go) (PP (TO to) (NP (DT the) (NN box))) (SBAR (VP (VBG avoiding) (NP (DT the) (NN chair))))))"),
    ("go to the sink while avoiding the chair and without touching the table",
     "(S (VP (VB go) (PP (TO to) (NP (DT the) (NN sink))) (SBAR (IN while) (VP (VBG avoiding) (NP (DT the) (NN chair)))) "
     "(CC and) (SBAR (IN without) (VP (VBG touching) (NP (DT the) (NN table))))))"),
    ("go to the sink, face the fridge",
     "(S (VP (VP (VB go) (PP (TO to) (NP (DT the) (NN sink)))) (VP (VB face) (NP (DT the) (NN fridge)))))"),
    ("Robot, go to the Red Box.",
     "(S (VP (VB go) (PP (TO to) (NP (DT the) (JJ red) (NN box)))))"),
    ("robot, please touch the box with the gripper!",
     "(S (VP (VB touch) (NP (DT the) (NN box)) (PP (IN with) (NP (DT the) (NN gripper)))))"),
    ("put the gripper near the box",
     "(S (VP (VB put) (NP (DT the) (NN gripper)) (PP (IN near) (NP (DT the) (NN box)))))"),
    ("face towards the chair",
     "(S (VP (VB face) (PP (IN towards) (NP (DT the) (NN chair)))))"),
    ("touch the red box, the blue crate, the ball and the chair",
     "(S (VP (VB touch) (NP (NP (DT the) (JJ red) (NN box)) (NP (DT the) (JJ blue) (NN crate)) (NP (DT the) (NN ball)) "
     "(CC and) (NP (DT the) (NN chair)))))"),
    ("turn your base toward the table",
     "(S (VP (VB turn) (NP (PRP$ your) (NN base)) (PP (IN toward) (NP (DT the) (NN table)))))"),
    ("head toward the back of the couch",
     "(S (VP (VB head) (PP (IN toward) (DT the) (NN back) (IN of) (NP (DT the) (NN couch)))))"),
    ("go to the box that's near the table",
     "(S (VP (VB go) (PP (TO to) (NP (NP (DT the) (NN box)) (SBAR (WDT that) (VBZ 's) (PP (IN near) (NP (DT the) (NN table))))))))"),
]


@pytest.mark.parametrize("instruction, tree", PEOPLE, ids=[s for s, _ in PEOPLE])
def test_people_phrasings_parse_to_trees_the_model_reads(instruction, tree):
    assert parse(instruction)[0].bracketed() == tree


def test_a_leading_vocative_is_dropped_and_keeps_its_slot():
    tree = parse("Robot, go to the box")[0]
    assert [t.index for t in tree.leaves()] == [1, 2, 3, 4]
    # "robot" is dropped only when a verb follows: elsewhere it is the robot part
    assert parse("move the robot to the box")[0].bracketed() == \
        "(S (VP (VB move) (NP (DT the) (NN robot)) (PP (TO to) (NP (DT the) (NN box)))))"
    with pytest.raises(UnparseableError):
        parse("robot the box")
    assert parse("go to the box, robot.")[0].bracketed() == "(S (VP (VB go) (PP (TO to) (NP (DT the) (NN box)))))"
    assert parse("approach the box with the robot")[0].children[0].children[1].words == ("with",)


@pytest.mark.parametrize("instruction, phrase", [
    ("go back", "go back"), ("go right", "go right"), ("move right and face the box", "move right"),
    ("turn around and face the chair", "turn"),
])
def test_back_and_right_without_a_place_stay_out_of_scope(instruction, phrase):
    with pytest.raises(OutOfScopeError) as e:
        parse(instruction)
    assert e.value.phrase == phrase


@pytest.mark.parametrize("instruction, phrase, what", [
    # issue 11: these were unknown words (or "cannot follow") that did not say what to change
    ("go between the box and the chair", "between", "a place between"),
    ("walk along the table", "along", "a place between"),
    ("put your hand on top of the red box", "on top of", "a place between"),
    ("go to the red box quickly", "quickly", "a manner, speed or repetition"),
    ("touch the box for 2 seconds", "seconds", "timing"),  # before the unit-less "2"
    ("where is the red box?", "where is", "a question"),
    ("how many boxes?", "how many", "a question"),
    ("avoid everything", "everything", "every object at once"),
])
def test_unsupported_places_manners_and_questions_are_out_of_scope(instruction, phrase, what):
    with pytest.raises(OutOfScopeError) as e:
        parse(instruction)
    assert e.value.phrase == phrase and e.value.what.startswith(what)
    assert "(e.g." in str(e.value)  # says what to type instead


def test_closest_to_a_landmark_is_a_describing_phrase():
    # SPEC 8.4: "the box closest to the table" is the box nearest the table's footprint
    tree = parse("go to the box closest to the table")[0]
    assert "(PP (JJS closest) (TO to) (NP (DT the) (NN table)))" in tree.bracketed()
    assert parse("go to the closest box")[0].bracketed() == \
        "(S (VP (VB go) (PP (TO to) (NP (DT the) (JJS closest) (NN box)))))"


def test_a_model_lexicon_of_an_older_release_parses_the_new_constructions():
    from drake_dcg.lexicon import from_mapping

    raw = {k: v for k, v in load_lexicon().raw.items()
           if k not in ("lexicon_version", "verb_particles", "source_prepositions", "vocatives",
                        "infinitive_markers", "intensifiers")}
    old = from_mapping(raw, "<saved model>")
    assert parse("robot, flee from the barrel", lexicon=old)[0].bracketed() == PEOPLE[0][1]
    assert parse("go back to the table", lexicon=old)[0].bracketed() == PEOPLE[2][1]


def test_every_people_style_probe_instruction_parses():
    import json
    from pathlib import Path

    path = Path(__file__).parent / "data" / "cases" / "probe2.jsonl"
    instructions = [json.loads(line)["instruction"] for line in path.read_text(encoding="utf-8").splitlines() if line]
    assert len(instructions) >= 60
    for text in instructions:
        trees = parse(text, k=1)
        assert trees and trees[0].label == "S", text


def test_turning_a_robot_part_toward_a_landmark_is_in_scope_turning_an_object_is_not():
    assert parse("turn the robot toward the table")[0].bracketed() == \
        "(S (VP (VB turn) (NP (DT the) (NN robot)) (PP (IN toward) (NP (DT the) (NN table)))))"
    for text in ("turn the chair", "turn around", "rotate the robot to the chair"):
        with pytest.raises(OutOfScopeError):
            parse(text)


def test_a_relational_conjunct_ranks_above_a_conjoined_landmark():
    trees = [t.bracketed() for t in parse("go to the box near the table and the ball", k=5)]
    assert trees[0] == ("(S (VP (VB go) (PP (TO to) (NP (NP (NP (DT the) (NN box)) (PP (IN near) (NP (DT the) (NN table)))) "
                        "(CC and) (NP (DT the) (NN ball))))))")
    assert ("(S (VP (VB go) (PP (TO to) (NP (NP (DT the) (NN box)) (PP (IN near) (NP (NP (DT the) (NN table)) (CC and) "
            "(NP (DT the) (NN ball))))))))") in trees  # the other reading is still returned


@pytest.mark.parametrize("instruction, unknown, also", [
    # a negation the grammar cannot take used to hide the unknown word (the message named "don't")
    ("don't smash the red box", ["smash"], '"don\'t" (word 1) asks for negated commands'),
    ("go to the red box but don't smush the blue crate", ["smush"], '"don\'t" (word 7)'),
    ("don't go to the blub box", ["blub"], ""),
    # a bad distance does not hide them either
    ("go 5 blorps from the box", ["blorps"], '"5" (word 2) is a number without a unit'),
])
def test_unknown_words_are_named_before_negation_and_distance_problems(instruction, unknown, also):
    with pytest.raises(UnknownWordError) as e:
        parse(instruction)
    assert [u[0] for u in e.value.unknown] == unknown
    assert e.value.also.startswith(also) if also else e.value.also == ""
    assert "do n't" not in str(e.value)  # the sentence is quoted with "don't" as typed
