"""The lexicon holds every word of SPEC section 3 with its tags and class, and users can extend it."""
from __future__ import annotations

import textwrap

import pytest

from drake_dcg.lexicon import LexiconError, from_mapping, load_lexicon, regular_ing

SPEC_TYPES = {
    "box": "box crate package cube block carton", "table": "table desk counter bench",
    "chair": "chair seat stool", "couch": "couch sofa", "sink": "sink basin", "fridge": "fridge refrigerator",
    "hammer": "hammer mallet", "pipe": "pipe tube", "bottle": "bottle jug", "cone": "cone pylon",
    "barrel": "barrel drum", "ball": "ball sphere",
}
SPEC_VERBS = {
    "go": "go move walk drive run navigate travel proceed head get come roll ride steer return",
    "approach": "approach visit reach find join",
    "leave": "leave exit depart vacate flee",
    "touch": "touch tap hit bump poke contact",
    "face": "face",
    "stay_away": "avoid",
    "put": "put place bring hold raise",
}
SPEC_MULTIWORD_VERBS = {"turn to": "face", "turn toward": "face", "look at": "face", "point at": "face",
                        "keep away from": "stay_away", "stay away from": "stay_away", "keep clear of": "stay_away"}
FUNCTION_WORDS = ("the a an this that and then of to toward towards at near by beside next close away from far "
                  "left right front back behind in is which while with without").split()


@pytest.fixture(scope="module")
def lex():
    return load_lexicon()


def test_every_spec_word_is_known_with_a_tag(lex):
    words = [w for ws in SPEC_TYPES.values() for w in ws.split()]
    words += "object item thing red green blue yellow orange purple white black".split()
    words += "big large small little tall short bigger biggest largest smaller smallest taller tallest".split()
    words += "nearest closest farthest furthest gripper hand arm base robot yourself your its".split()
    words += [w for ws in SPEC_VERBS.values() for w in ws.split()] + FUNCTION_WORDS
    words += [w for v in SPEC_MULTIWORD_VERBS for w in v.split()]
    missing = [w for w in words if not lex.tags(w)]
    assert missing == []
    assert set(words) <= lex.all_words()


def test_types_and_nouns(lex):
    for t, words in SPEC_TYPES.items():
        for w in words.split():
            assert lex.type_of_noun(w) == t
            assert lex.tags(w) == ("NN",)
    assert lex.type_of_noun("thing") == "*" and lex.type_of_noun("red") is None


def test_tags_of_ambiguous_and_multiword_words(lex):
    assert lex.tags("that") == ("DT", "WDT")
    assert lex.tags("to") == ("TO",)
    # "next" is also a stage word (schema 2: "next go to the chair"), tagged RB there
    assert lex.tags("next") == ("JJ", "RB") and lex.tags("close") == ("RB",) and lex.tags("clear") == ("JJ",)
    assert lex.tags("front") == ("NN",) and lex.tags("of") == ("IN",)
    assert lex.tags("your") == ("PRP$",) and lex.tags("yourself") == ("PRP",)
    assert lex.tags("staying") == ("VBG",) and lex.tags("stay") == ("VB",)
    assert lex.tags("then") == ("RB",)
    assert lex.tags("wibble") == () and not lex.is_known("wibble")


def test_verb_meanings_in_every_form(lex):
    for meaning, words in SPEC_VERBS.items():
        for w in words.split():
            assert lex.verb_meaning(w) == meaning, w
            assert lex.verb_meaning(lex.ing_form(w)) == meaning, w
            assert lex.verb_base(lex.ing_form(w)) == w
    for phrase, meaning in SPEC_MULTIWORD_VERBS.items():
        assert lex.verb_meaning(phrase) == meaning
    assert lex.ing_form("stay") == "staying" and lex.ing_form("tap") == "tapping"
    assert lex.ing_form("move") == "moving" and lex.ing_form("flee") == "fleeing"
    assert lex.verb_meaning("staying away from") == "stay_away"
    assert lex.verb_meaning("keeping clear of") == "stay_away"
    assert lex.verb_meaning("looking at") == "face"
    assert lex.verb_meaning("keep") == "stay_away"  # the head of agreeing multi-word verbs
    assert lex.verb_meaning_in("keep", ["away", "from", "the", "box"]) == "stay_away"
    assert lex.verb_meaning_in("go", ["away", "from", "the", "box"]) == "go"
    assert lex.verb_meaning_in("turn", ["to", "the", "box"]) == "face"
    assert lex.verb_meaning("box") is None and lex.verb_meaning("") is None
    assert lex.verbs("touch") == {w: "touch" for w in SPEC_VERBS["touch"].split()}
    assert "stay" in lex.verb_heads() and "turn" in lex.verb_heads()
    assert lex.phrasal_verbs()["keep clear of"] == "stay_away"


def test_adjectives(lex):
    red = lex.adjective("red")
    assert (red.kind, red.tag, red.color) == ("color", "JJ", "red")
    big = lex.adjective("biggest")
    assert (big.kind, big.tag, big.property, big.direction, big.degree) == ("size", "JJS", "area", "max",
                                                                            "superlative")
    assert (lex.adjective("small").property, lex.adjective("small").direction) == ("area", "min")
    assert (lex.adjective("tall").property, lex.adjective("short").direction) == ("height", "min")
    assert lex.adjective("taller").tag == "JJR"
    for w in ("nearest", "closest"):
        assert (lex.adjective(w).property, lex.adjective(w).direction) == ("distance", "min")
    for w in ("farthest", "furthest"):
        assert (lex.adjective(w).property, lex.adjective(w).direction) == ("distance", "max")
    assert lex.adjective("box") is None
    assert set(lex.size_adjectives()) >= {"big", "large", "little", "largest", "smallest"}


def test_robot_parts(lex):
    for w in ("gripper", "hand", "arm"):
        assert lex.robot_part(w) == "gripper"
    for w in ("base", "robot", "yourself"):
        assert lex.robot_part(w) == "base"
    assert lex.robot_part("box") is None
    assert lex.robot_part_tag("yourself") == "PRP" and lex.robot_part_tag("hand") == "NN"


def test_prepositions(lex):
    p = lex.preposition("in front of")
    assert p.tags == ("IN", "NN", "IN") and p.relation == "front" and p.text == "in front of"
    assert lex.preposition(["to", "the", "left", "of"]).relation == "left"
    assert lex.preposition("behind").relation == "back"
    assert lex.preposition("far from").relation == "away"
    assert lex.preposition("next to").tags == ("JJ", "TO")
    assert lex.preposition("of") is None
    assert len(lex.prepositions()) >= 20
    assert lex.function_words("subordinators") == {"while": "IN", "without": "IN"}


def test_out_of_scope_rules_are_data(lex):
    whats = " ".join(r.what for r in lex.out_of_scope_rules())
    for kind in ("sequence", "picking up", "turning", "stopping"):
        assert kind in whats
    assert ("pick", "up") in [p for r in lex.out_of_scope_rules() for p in r.phrases]
    assert lex.ignored_words() == {"please", "kindly"}


def test_regular_ing():
    assert [regular_ing(v) for v in ("scoot", "glide", "hop", "tie", "see", "zoom")] == \
        ["scooting", "gliding", "hopping", "tying", "seeing", "zooming"]


def test_extension_merges_and_keeps_the_shipped_entries(tmp_path):
    path = tmp_path / "extra.yaml"
    path.write_text(textwrap.dedent("""\
        types:
          basket: {words: [basket], size: [0.5, 0.4, 0.4]}
          box: {words: [bin]}
        verbs: {approach: [seek]}
        ing_forms: {seek: seeking}
        size_adjectives: {huge: {property: area, direction: max, degree: positive}}
        robot_parts: {claw: {frame: gripper}}
        phrasal_verbs: {steer clear of: stay_away}
        out_of_scope:
          - {what: dancing, say: "ask for a place to go", phrases: [dance]}
        """), encoding="utf-8")
    lex = load_lexicon(extra=[path])
    assert lex.type_of_noun("bin") == "box" and lex.type_of_noun("crate") == "box"
    assert lex.types["box"].size == (0.4, 0.4, 0.4)
    assert lex.verb_meaning("seek") == "approach" and lex.verb_meaning("seeking") == "approach"
    assert lex.verb_meaning("visit") == "approach"
    assert lex.adjective("huge").tag == "JJ" and lex.robot_part("claw") == "gripper"
    assert lex.verb_meaning("steering clear of") == "stay_away"
    assert [r.what for r in lex.out_of_scope_rules()][-1] == "dancing"
    assert len(lex.out_of_scope_rules()) == len(load_lexicon().out_of_scope_rules()) + 1
    assert lex.digest() != load_lexicon().digest()
    assert from_mapping(lex.digest_source()).digest() == lex.digest()


@pytest.mark.parametrize("text, fragment", [
    ("verbs: {fly: [soar]}", "verbs.fly"),
    ("verbs: {go: [go away]}", "phrasal_verbs"),
    ("size_adjectives: {huge: {property: volume, direction: max}}", "size_adjectives.huge.property"),
    ("size_adjectives: {huge: {property: area, direction: up}}", "size_adjectives.huge.direction"),
    ("size_adjectives: {huge: {property: area, direction: max, degree: extreme}}", "degree"),
    ("robot_parts: {claw: {frame: wrist}}", "robot_parts.claw.frame"),
    ("prepositions: {on top of: {tags: [IN, NN], relation: near}}", "3 words but 2 tags"),
    ("prepositions: {atop: {tags: [IN], relation: above}}", "prepositions.atop.relation"),
    ("phrasal_verbs: {jump over: go}", "does not start any preposition"),
    ("phrasal_verbs: {look at: stare}", "not a verb meaning"),
    ("out_of_scope: [{what: x}]", f"out_of_scope[{len(load_lexicon().out_of_scope_rules())}]"),
])
def test_bad_extension_names_the_file_and_entry(tmp_path, text, fragment):
    path = tmp_path / "bad.yaml"
    path.write_text(text + "\n", encoding="utf-8")
    with pytest.raises(LexiconError) as e:
        load_lexicon(extra=[path])
    assert fragment in str(e.value) and "bad.yaml" in str(e.value)


def test_extension_replaces_sizes_tags_and_colours_instead_of_uniting_them(tmp_path):
    path = tmp_path / "extra.yaml"
    path.write_text(textwrap.dedent("""\
        types: {box: {size: [0.5, 0.5, 0.5]}}
        colors: {red: [1.0, 0.0, 0.0, 1.0]}
        prepositions: {by: {tags: [RB], relation: near}}
        """), encoding="utf-8")
    lex = load_lexicon(extra=[path])
    assert lex.types["box"].size == (0.5, 0.5, 0.5) and "crate" in lex.types["box"].words
    assert lex.colors["red"] == (1.0, 0.0, 0.0, 1.0)
    assert lex.preposition("by").tags == ("RB",)


def test_a_saved_lexicon_of_an_older_release_is_upgraded_and_keeps_its_own_words():
    current = load_lexicon()
    old = {k: v for k, v in current.raw.items()
           if k not in ("lexicon_version", "verb_particles", "source_prepositions", "vocatives")}
    old["verbs"] = {**old["verbs"], "go": [*old["verbs"]["go"], "scoot"]}  # a user's word the model learnt
    moving = next(r for r in old["out_of_scope"] if r["what"] == "moving back without a landmark")
    old["out_of_scope"] = [r for r in old["out_of_scope"] if r is not moving] + [
        {**moving, "unless_followed_by": []},  # an older version of a shipped rule
        {"what": "dancing", "say": "ask for a place to go", "phrases": ["dance"]}]
    lex = from_mapping(old, "<saved model>")
    assert lex.raw["lexicon_version"] == current.raw["lexicon_version"]
    assert lex.function_words("verb_particles") == {"back": "RB"} and lex.vocatives() == {"robot"}
    assert lex.verb_meaning("scoot") == "go" and lex.verb_meaning("flee") == "leave"
    rules = {r.what: r for r in lex.out_of_scope_rules()}
    assert "to" in rules["moving back without a landmark"].unless_followed_by  # the shipped rule wins
    assert "dancing" in rules and len(lex.out_of_scope_rules()) == len(current.out_of_scope_rules()) + 1
    # a mapping of the current release is taken as it is
    assert from_mapping(current.raw).digest() == current.digest()


def test_front_end_sections():
    lex = load_lexicon()
    assert lex.vocatives() == {"robot"} and "please" in lex.ignored_words()
    assert lex.function_words("source_prepositions") == {"from": "IN"}
    assert "RB" in lex.tags("back") and "NN" in lex.tags("back")


def test_a_rule_named_like_an_earlier_one_replaces_it_when_merged():
    from drake_dcg.lexicon import _merge

    current = load_lexicon().raw
    older = {**current, "out_of_scope": [{"what": "moving back without a landmark", "say": "x",
                                          "phrases": ["go back"]},
                                         {"what": "dancing", "say": "y", "phrases": ["dance"]}]}
    # a saved model's lexicon with the current one merged over it (how models are loaded)
    lex = from_mapping(_merge(older, current), "<saved model>")
    rules = [r for r in lex.out_of_scope_rules() if r.what == "moving back without a landmark"]
    assert len(rules) == 1 and "to" in rules[0].unless_followed_by
    assert [r.what for r in lex.out_of_scope_rules()][0] == "dancing"
