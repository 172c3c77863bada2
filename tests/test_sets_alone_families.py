"""Every family of case the corpus generators write trains from its set alone (issue 20).

The generator's own templates (plurals, conjoined landmarks with relational or robot-relative
descriptions, "them", stated distances, alternatives) and corpus C's pick-and-place lines are instantiated in small generated
scenes, stripped of their phrase annotations, and learned by hard EM (drake_dcg.inference.latent)
beside a small generated corpus B. Each family must be explained (no line left out), its latent
groundings must say what the words mean, and on scenes never trained on the sets-alone model
must answer the family's cases as the aligned model (trained on the same lines' annotations) does.
"""
from __future__ import annotations

import json
import random
import zlib
from pathlib import Path

import pytest

from drake_dcg.corpus.generator import CORPORA, generate_examples, make_item
from drake_dcg.corpus.phrases import Words
from drake_dcg.corpus.staged import make_staged_item
from drake_dcg.corpus.templates import TEMPLATES
from drake_dcg.corpus.training import evaluate_records, is_question_or_refusal, strip_annotations, train
from drake_dcg.inference.latent import describe_groundings
from drake_dcg.lexicon import load_lexicon
from drake_dcg.scene.schema import parse_scene
from drake_dcg.world import WorldModel

FAMILIES = {
    "plural": ("avoid_plural", "near_and_avoid_plural", "face_and_avoid_plural", "near_plural"),
    "conjoined landmarks": ("near_while_away_two", "near_without_touching_two", "near_two"),
    "them": ("near_two_and_face_them",),
    "stated distance": ("dist_go", "dist_side", "dist_keep", "near_while_dist"),
}
ALTERNATIVES = ("or_vp", "indefinite")
TRAIN_SCENES, TEST_SCENES = range(0, 14), range(14, 22)
MANIPULATION_TRAIN_SCENES, MANIPULATION_TEST_SCENES = range(0, 7), range(7, 10)


def _family_lines(scenes: list[dict], indices) -> list[dict]:
    """Generator items of every family's templates in the given scenes (2 wordings each)."""
    words = Words.from_lexicon(load_lexicon())
    variation = CORPORA["B"].variation
    out = []
    for i in indices:
        scene = parse_scene(scenes[i])
        for family, names in FAMILIES.items():
            for t in names:
                for ex in make_item(scene, TEMPLATES[t], 1000 * i + zlib.crc32(t.encode()) % 997, 2, words=words,
                                    variation=variation):
                    out.append({"id": f"F-{i}-{t}-{len(out)}", "scene": scenes[i], **ex, "template": t,
                                "family": family, "meta": {"scene_index": i}})
        world = WorldModel.from_scene(scene)
        for form in ALTERNATIVES:
            ex = make_staged_item(world, random.Random(i * 31 + len(form)), words, form, variation=variation)
            if ex is not None:
                out.append({"id": f"F-{i}-{form}", "scene": scenes[i], **ex, "template": form,
                            "family": "alternatives", "meta": {"scene_index": i}})
    return out


def _write(path: Path, records) -> Path:
    path.write_text("".join(json.dumps(r) + "\n" for r in records), encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("families")
    base = generate_examples("B", n=max(TEST_SCENES) + 1, workers=1, progress=False)
    scenes = {r["meta"]["scene_index"]: r["scene"] for r in base}
    train_lines = [r for r in base if r["meta"]["scene_index"] in TRAIN_SCENES] + _family_lines(scenes, TRAIN_SCENES)
    test_lines = _family_lines(scenes, TEST_SCENES)
    # corpus C (SPEC 9.8's pick and place): a plain case file of manipulation instructions
    for r in generate_examples("C", n=max(MANIPULATION_TEST_SCENES) + 1, workers=1, progress=False):
        if is_question_or_refusal(r):
            continue
        r = dict(r, family="manipulation")
        (train_lines if r["meta"]["scene_index"] in MANIPULATION_TRAIN_SCENES else test_lines).append(r)
    annotated = _write(tmp / "annotated.jsonl", train_lines)
    plain = _write(tmp / "plain.jsonl", [strip_annotations(r) for r in train_lines])
    aligned = train(annotated, None, split="all", held_out=False, progress=False)
    sets = train(plain, None, split="all", held_out=False, progress=False, skip_unexplained=True)
    return {"train": train_lines, "test": test_lines, "aligned": aligned, "sets": sets, "tmp": tmp}


def _parse_holds_phrases(record) -> bool:
    """Whether one of the parser's parses holds every phrase the generator annotated."""
    from drake_dcg.corpus.io import load_examples
    from drake_dcg.inference.dcg import DCG
    from drake_dcg.inference.errors import ExampleFormatError

    ex = load_examples(Path("."), [{k: v for k, v in record.items() if k != "tree"}])[0]
    try:
        DCG()._tree_for(ex, load_lexicon())
    except (ExampleFormatError, ValueError):  # no parse holds them, or the parser refuses the words
        return False
    return True


def _of(lines, family):
    return [r for r in lines if r.get("family") == family]


@pytest.mark.slow
@pytest.mark.parametrize("family", [*FAMILIES, "alternatives", "manipulation"])
def test_every_family_trains_from_its_sets_and_answers_as_aligned(trained, family):
    lines = _of(trained["train"], family)
    assert len(lines) >= 4, f"the generator wrote too few {family} lines to test"
    left_out = set(trained["sets"].training_method_.get("unexplained_ids", ())) & {r["id"] for r in lines}
    # the only lines that may stay unexplained: those the parser gives no parse of the generator's
    # reading (its phrases), e.g. "avoid the orange sink and ... the sink closer to the furthest
    # fridge and the sink farthest from the black fridge"; a set alone cannot say more than the parses
    unreachable = {r["id"] for r in lines if r["id"] in left_out and not _parse_holds_phrases(r)}
    assert left_out == unreachable, f"{family}: {sorted(left_out - unreachable)} left out as unexplained"
    assert len(left_out) <= len(lines) // 20
    test = _of(trained["test"], family)
    assert test, f"no held-out {family} lines"
    path = _write(trained["tmp"] / f"test_{family.replace(' ', '_')}.jsonl", test)
    got = {name: evaluate_records(trained[name], test, path) for name in ("aligned", "sets")}
    right = {c["id"] for c in got["aligned"]["cases"] if c["correct"]}
    wrong_exit0 = [c["id"] for c in got["sets"]["cases"]
                   if not c["correct"] and c.get("error") is None and c["id"] in right]
    assert not wrong_exit0, f"{family}: sets alone answers {wrong_exit0} wrongly where aligned is right"
    assert got["sets"]["correct"] >= got["aligned"]["correct"] - max(1, len(test) // 10), (family, got["sets"]["accuracy"],
                                                                                          got["aligned"]["accuracy"])


def _learned(trained, template):
    """The latent groundings (readable) of the first trained line of `template`."""
    line = next(r for r in trained["train"] if r.get("template") == template
                and r["id"] in trained["sets"].latent_groundings_)
    return line, describe_groundings(*trained["sets"].latent_groundings_[line["id"]])


@pytest.mark.slow
def test_a_plural_names_every_object_of_its_type(trained):
    line, phrases = _learned(trained, "avoid_plural")
    plural = next(p for p in phrases if p["label"] == "NP")
    typed = {o["name"] for o in line["scene"]["objects"]
             if any(o["name"] == c["child"] for c in line["constraints"] if c["relation"] == "proximity")}
    assert set(plural["grounding"]) == typed and len(typed) >= 2


@pytest.mark.slow
def test_a_conjoined_landmark_is_the_union_of_its_conjuncts(trained):
    line, phrases = _learned(trained, "near_while_away_two")
    conj = next(p for p in phrases if p["label"] == "NP" and " and " in p["text"])
    kids = [p for p in phrases if p["label"] == "NP" and p["text"] in conj["text"] and p is not conj
            and " and " not in p["text"]]
    assert len(conj["grounding"]) == 2
    assert set(conj["grounding"]) <= {o for p in kids for o in p["grounding"]}


@pytest.mark.slow
def test_a_stated_distance_is_learned_as_its_distance_variables(trained):
    line, _ = _learned(trained, "dist_go")
    infos, gold, space = trained["sets"].latent_groundings_[line["id"]]
    vp = gold[[i.index for i in infos if i.kind == "VP"][-1]]
    learned = {(space.constraint(var, v).child, space.distance_of(var)) for var, v in vp}
    stated = {(c["child"], c["distance"]) for c in line["constraints"] if c.get("distance") is not None}
    assert stated and stated <= learned, (line["instruction"], stated, learned)


@pytest.mark.slow
def test_a_pick_and_place_case_teaches_its_noun_phrases_as_go_to_readings(trained):
    """SPEC 9.8's rule layer reads "place X behind Y" and asks the DCG for X and Y as "go to X",
    "go to Y": from the set alone those readings are what is learned, with the right objects."""
    put = next(r for r in trained["train"] if r.get("family") == "manipulation"
               and r.get("template") in ("put_on", "put_near", "put_side"))
    readings = {k: v for k, v in trained["sets"].latent_groundings_.items() if k.startswith(put["id"] + "#")}
    assert readings, put["instruction"]
    named = set()
    for infos, gold, space in readings.values():
        vp = gold[[i.index for i in infos if i.kind == "VP"][-1]]
        named |= {space.constraint(var, v).child for var, v in vp if space.constraint(var, v).relation == "proximity"}
    moved = {c["parent"] for c in put["constraints"] if c["parent"] not in ("base", "gripper", "robot")}
    landmarks = {c["child"] for c in put["constraints"] if c["parent"] in moved}
    assert moved | landmarks <= named, (put["instruction"], named)


@pytest.mark.slow
def test_experiment_coverage_reports_both_corpora(tmp_path, monkeypatch):
    from drake_dcg.experiments import run

    monkeypatch.setenv("DRAKE_DCG_CACHE", str(tmp_path / "cache"))
    md = run("coverage", tmp_path, quick=True).read_text()
    data = json.loads((tmp_path / "coverage.json").read_text())
    corpora = data["corpora"]
    assert set(corpora) == {"B", "C"}
    for name, d in corpora.items():
        assert d["n_train"] > 0 and d["n_test"] > 0
        assert d["unexplained_fraction"] <= 0.02, (name, d["causes"])
        assert not d["wrong_exit0_aligned_right"], (name, d["misses"])
    assert "unexplained (left out)" in md and "wrong at exit 0 (aligned right)" in md


# ---------------------------------------------------------------------------
# Fast: one generated line of each family, explained by the E-step alone (tiny corpora)

@pytest.fixture(scope="module")
def one_of_each():
    """The first generated line of every family template in the first scenes of corpus B, and a
    few corpus C lines, as plain cases."""
    base = generate_examples("B", n=6, workers=1, progress=False)
    scenes = {r["meta"]["scene_index"]: r["scene"] for r in base}
    lines = _family_lines(scenes, range(6))
    firsts = list({r["template"]: r for r in reversed(lines)}.values())
    firsts += [r for r in generate_examples("C", n=2, workers=1, progress=False) if not is_question_or_refusal(r)]
    return firsts


@pytest.mark.parametrize("family", [*FAMILIES, "alternatives", "manipulation"])
def test_each_family_is_explained_by_its_set_alone(one_of_each, tmp_path, family):
    from drake_dcg.corpus.io import load_examples
    from drake_dcg.corpus.training import read_numbered
    from drake_dcg.inference.dcg import DCG
    from drake_dcg.inference.latent import fit_unaligned

    lines = [dict(r, family=family) for r in one_of_each if r.get("family", "manipulation") == family]
    assert lines, family
    path = _write(tmp_path / "plain.jsonl", [strip_annotations(r) for r in lines])
    recs = [r for _, r in read_numbered(path)]  # as training reads them (SPEC 9.1 sides relabelled)
    examples = load_examples(path, recs)
    model = DCG()
    report = fit_unaligned(model, [], [(e, f"{path}:{i + 1}") for i, e in enumerate(examples)], iterations=1)
    reachable = {r["id"] for r in lines if family == "manipulation" or _parse_holds_phrases(r)}
    assert not ({u.id for u in report.unexplained} & reachable), [u.message() for u in report.unexplained]
    assert report.n_unaligned >= len(reachable)
