"""Issue 23 item 7: a model trained on cases that never showed a meaning says so at training
time, naming each word class, verb meaning and relation it never saw, and grounding with it
refuses an instruction that needs one (exit 2 naming it) instead of guessing another goal."""
from __future__ import annotations

from pathlib import Path

import pytest

from drake_dcg.cli import main
from drake_dcg.corpus.training import train
from drake_dcg.inference import load_model
from drake_dcg.inference.alternatives import ground_instruction
from drake_dcg.inference.errors import UnlearnedError
from drake_dcg.inference.model_check import meaning_features, unlearned_meanings
from drake_dcg.resources import default_model_dir
from drake_dcg.scene.schema import load_scene
from drake_dcg.world import WorldModel

DATA = Path(__file__).parent / "data"
GO_ONLY = DATA / "training" / "plain_go_only.jsonl"  # twelve plain cases: going to named objects, nothing else
SCENE = DATA / "cases" / "scenes" / "f_warehouse.yaml"


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    out = tmp_path_factory.mktemp("go_only")
    notes: list[str] = []
    train(GO_ONLY, out, log=notes.append)
    return out, [n for n in notes if n.startswith("warning:")]


def test_training_names_each_verb_meaning_word_class_and_relation_it_never_saw(trained):
    _, warnings = trained
    text = "\n".join(warnings)
    for missing in ("touch", "face", "stay_away", "size words for the most area", "counts",
                    "stated distances", "places around the robot", "negation", "contact", "orientation"):
        assert missing in text, (missing, text)
    for seen in ("verb meaning(s) go", "'go'", "colour words"):  # what the cases did show is not listed
        assert seen not in text


def test_the_default_model_learned_every_meaning():
    """So the refusal never changes what the shipped model answers."""
    shipped = load_model(default_model_dir())
    assert unlearned_meanings(shipped.vocab_, shipped._lexicon()) == []


@pytest.mark.parametrize("text, missing", [
    ("touch the green box", "the verb meaning 'touch'"),
    ("face the red box", "the verb meaning 'face'"),
    ("go to the biggest box", "size words for the most area"),
    ("go to the box on your left", "places around the robot"),
    ("go within 1 m of the red box", "stated distances"),
    ("go to the left of the red box", "the place relation 'left'"),
    ("don't go near the red box", "negation"),
])
def test_grounding_refuses_what_the_model_never_learned(trained, text, missing):
    model = load_model(trained[0])
    with pytest.raises(UnlearnedError) as e:
        ground_instruction(model, text, WorldModel.from_scene(load_scene(SCENE)))
    assert missing in str(e.value) and "never learned" in str(e.value)


def test_grounding_what_it_learned_still_works(trained):
    g = ground_instruction(load_model(trained[0]), "go to the red box", WorldModel.from_scene(load_scene(SCENE)))
    assert {(c.relation, c.child) for c in g.explicit} == {("proximity", "red_box")}


def test_the_cli_exits_2_naming_what_the_model_never_learned(trained, capsys):
    assert main(["ground", "touch the green box", "--model", str(trained[0]), "--scene", str(SCENE)]) == 2
    err = capsys.readouterr().err
    assert "never learned the verb meaning 'touch'" in err and "Traceback" not in err


def test_every_meaning_feature_is_one_the_features_produce():
    """The catalogue names features features.py really emits (a renamed one would never match)."""
    from drake_dcg import features as F
    from drake_dcg.language.parser import parse
    from drake_dcg.lexicon import load_lexicon

    lex = load_lexicon()
    emitted = {k: set() for k in F.KINDS}
    for text in ["touch the two red boxes", "go to the biggest box near the chair and face it",
                 "don't go near the box on your left", "go within 1 m of the box", "stay at least 2 m from the box",
                 "go about 1 m from the box", "go 1 m from the box", "approach the box nearest the chair",
                 "go to the box farthest from the chair", "put your gripper on the box", "leave the box",
                 "go to the left of the box", "go in front of the box while avoiding the chair",
                 "go behind the box without touching the chair", "avoid the box", "go far from the box",
                 "go to the tallest box", "go to the shortest box", "go to the smallest box", "go to the closest box",
                 "go to the farthest box", "move your base to the box", "go to the right of the box",
                 "go to the box ahead of you", "go to the box behind you", "go to the box on your right"]:
        for info in F.analyse(parse(text, k=1)[0], F.WordClasses(lex)):
            if info.kind:
                emitted[info.kind] |= {("pron=*" if f.startswith("pron=") else f) for f in info.lang}
    for kind, feats in meaning_features(lex).items():
        assert set(feats) <= emitted[kind], (kind, set(feats) - emitted[kind])
