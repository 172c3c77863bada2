"""The start-up cache (drake_dcg/derived_cache.py, issue 24): the compiled grammar and parsed YAML
are read from JSON entries keyed by digests of their inputs; a stale or damaged entry is rebuilt,
a folder that cannot be written is skipped, and grounding from the cache is grounding without it.
Also the small-scene scans that replaced scipy.spatial on the grounding and run paths."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from drake_dcg import derived_cache, spatial, yamlio
from drake_dcg.language import parser as parser_module
from drake_dcg.language.chart import Chart
from drake_dcg.language.normalize import NUMBER_TERMINAL, is_number
from drake_dcg.language.parser import load_grammar, parse_scored
from drake_dcg.lexicon import load_lexicon

REPO = Path(__file__).resolve().parents[1]
CASES = REPO / "tests" / "data" / "cases" / "freeform.jsonl"


@pytest.fixture
def cache_dir(tmp_path, monkeypatch):
    """A private cache folder, the in-process grammar cache emptied before and after."""
    folder = tmp_path / "cache"
    monkeypatch.setenv("DRAKE_DCG_CACHE_DIR", str(folder))
    monkeypatch.delenv("DRAKE_DCG_CACHE", raising=False)
    parser_module._CACHE.clear()
    yield folder
    parser_module._CACHE.clear()


def _entries(folder: Path, kind: str) -> list[Path]:
    return sorted(folder.glob(f"{kind}-*.json"))


def _parses(sentences, lexicon=None):
    return [[(p.bracketed(), repr(lp)) for p, lp in parse_scored(s, k=5, lexicon=lexicon)] for s in sentences]


SENTENCES = ["go to the red box", "go to the box near the table and face the chair while avoiding the big cone",
             "go within 1 m of the yellow chair", "go to the red box, then touch it",
             "go to the left or the right of the table", "move near the red box and the blue crate"]


def test_grammar_read_from_the_cache_parses_as_the_one_built(cache_dir):
    built = _parses(SENTENCES)  # builds the grammar and stores it
    (entry,) = _entries(cache_dir, "grammar")
    parser_module._CACHE.clear()
    loaded = load_grammar()
    assert _parses(SENTENCES) == built
    fresh = parser_module._build_grammar(load_lexicon())
    assert loaded.chart.tables() == fresh.chart.tables()
    assert loaded.tag_of == fresh.tag_of and loaded.logprob == fresh.logprob and loaded.text == fresh.text
    for s in SENTENCES:  # the same chart, edge for edge
        words = parser_module._prepare(s, load_lexicon())[0]
        terms = [NUMBER_TERMINAL if is_number(t) else t for t in words]
        a, b = Chart(loaded.chart, terms), Chart(fresh.chart, terms)
        assert (a.prod, a.dot, a.start, a.end) == (b.prod, b.dot, b.start, b.end)
        assert [list(c) for c in a.cpls] == [list(c) for c in b.cpls]
    assert json.loads(entry.read_text())["key"] == parser_module._stored_key(load_lexicon())


def test_a_changed_lexicon_gets_its_own_entry_and_the_old_one_is_not_used(cache_dir, tmp_path):
    _parses(["go to the red box"])
    (old,) = _entries(cache_dir, "grammar")
    extra = tmp_path / "mine.yaml"
    extra.write_text("colors:\n  teal: [0.0, 0.5, 0.5, 1.0]\n", encoding="utf-8")
    lex = load_lexicon([extra])
    got = _parses(["go to the teal box"], lexicon=lex)
    assert got[0][0][0] == "(S (VP (VB go) (PP (TO to) (NP (DT the) (JJ teal) (NN box)))))"
    assert len(_entries(cache_dir, "grammar")) == 2 and old.exists()
    assert "teal" not in load_grammar().chart.word_id  # the shipped lexicon's grammar is not the new one


def test_an_edited_grammar_file_makes_the_entry_stale(cache_dir, tmp_path, monkeypatch):
    _parses(["go to the red box"])
    before = parser_module._stored_key(load_lexicon())
    edited = tmp_path / "grammar.pcfg"
    edited.write_text(parser_module.GRAMMAR_PATH.read_text(encoding="utf-8") + "\n# an edit\n", encoding="utf-8")
    monkeypatch.setattr(parser_module, "GRAMMAR_PATH", edited)
    assert parser_module._stored_key(load_lexicon()) != before


def test_a_stale_or_damaged_entry_is_rebuilt(cache_dir):
    expected = _parses(SENTENCES)
    (entry,) = _entries(cache_dir, "grammar")
    doc = json.loads(entry.read_text())
    # an entry under the right name whose key is another's (a stale copy): ignored and replaced
    doc["key"] = "0" * 64
    doc["data"]["chart"]["prob"] = [0.5] * len(doc["data"]["chart"]["prob"])
    entry.write_text(json.dumps(doc))
    parser_module._CACHE.clear()
    assert _parses(SENTENCES) == expected
    assert json.loads(entry.read_text())["key"] == parser_module._stored_key(load_lexicon())
    for damage in ("{ not json", json.dumps({**doc, "key": parser_module._stored_key(load_lexicon()),
                                             "data": {"chart": {"names": []}}})):
        entry.write_text(damage)
        parser_module._CACHE.clear()
        assert _parses(SENTENCES) == expected
        assert json.loads(entry.read_text())["data"]["chart"]["names"]  # rewritten whole


def test_a_folder_that_cannot_be_written_falls_back_to_the_user_cache_then_to_memory(tmp_path, monkeypatch):
    monkeypatch.delenv("DRAKE_DCG_CACHE_DIR", raising=False)
    monkeypatch.delenv("DRAKE_DCG_CACHE", raising=False)
    blocked = tmp_path / "model_is_a_file"  # its .cache cannot be made (as in a read-only install)
    blocked.write_text("x")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "user"))
    path = derived_cache.store("probe", "k" * 64, {"a": 1}, beside=blocked)
    assert path is not None and path.parent == tmp_path / "user" / "drake_dcg"
    assert derived_cache.load("probe", "k" * 64, beside=blocked) == {"a": 1}
    monkeypatch.setenv("XDG_CACHE_HOME", str(blocked))  # the user folder cannot be made either
    assert derived_cache.store("probe", "j" * 64, {"a": 2}, beside=blocked) is None
    calls = []
    value = derived_cache.cached("probe", "j" * 64, lambda: calls.append(1) or {"b": 3}, beside=blocked)
    assert value == {"b": 3} and calls == [1]


def test_cache_off_reads_and_writes_nothing(cache_dir, monkeypatch):
    monkeypatch.setenv("DRAKE_DCG_CACHE", "off")
    _parses(["go to the red box"])
    assert not cache_dir.exists() or not list(cache_dir.iterdir())


def test_yaml_through_the_cache_is_the_yaml_parsed(cache_dir):
    text = "a: 1e6\nb: [1, 2.5, x]\nc: {d: null, e: true}\n"
    first = yamlio.load_cached(text)
    assert first == yamlio.load(text) == {"a": 1e6, "b": [1, 2.5, "x"], "c": {"d": None, "e": True}}
    assert len(_entries(cache_dir, "yaml")) == 1 and yamlio.load_cached(text) == first
    dated = "when: 2024-01-02\n"  # not JSON data: parsed each time, never stored
    assert yamlio.load_cached(dated) == yamlio.load(dated)
    assert len(_entries(cache_dir, "yaml")) == 1
    with pytest.raises(yamlio.YAMLError, match="given twice"):
        yamlio.load_cached("a: 1\na: 2\n")


_PROBE = r"""
import json, sys
from pathlib import Path
from drake_dcg.inference import load_model
from drake_dcg.inference.alternatives import ground_instruction
from drake_dcg.language.parser import parse_scored
from drake_dcg.resources import default_model_dir
from drake_dcg.scene.schema import load_scene
from drake_dcg.world import WorldModel
cases = Path(sys.argv[1])
model = load_model(default_model_dir())
out = []
for line in cases.read_text().splitlines():
    case = json.loads(line)
    world = WorldModel.from_scene(load_scene(cases.parent / case["scene"]))
    g = ground_instruction(model, case["instruction"], world)
    out.append({"parses": [(p.bracketed(), repr(lp)) for p, lp in parse_scored(case["instruction"])],
                "constraints": [(c.describe(), repr(p)) for c, p in g.constraints],
                "alternatives": [[(c.describe(), repr(p)) for c, p in alt] for alt in g.alternatives],
                "phrases": [(pg.text, [(str(s), repr(p)) for s, p in pg.symbols]) for pg in g.phrases]})
print(json.dumps(out))
print(json.dumps(sorted({m.split(".")[0] for m in sys.modules} & {"yaml", "scipy", "nltk", "pydrake"})))
"""


def test_grounding_from_the_cache_equals_grounding_without_it(tmp_path):
    """Three processes on the development cases: the cache empty (built and stored), the cache
    read, and no cache at all. Same parses, scores and groundings to the last bit; the warm one
    imports neither PyYAML nor scipy."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p),
               DRAKE_DCG_CACHE_DIR=str(tmp_path / "cache"))
    env.pop("DRAKE_DCG_CACHE", None)

    def run(**extra):
        p = subprocess.run([sys.executable, "-c", _PROBE, str(CASES)], capture_output=True, text=True,
                           env={**env, **extra}, timeout=600)
        assert p.returncode == 0, p.stderr
        results, heavy = p.stdout.strip().splitlines()[-2:]
        return json.loads(results), json.loads(heavy)

    cold, _ = run()
    assert _entries(tmp_path / "cache", "grammar") and _entries(tmp_path / "cache", "lexicon-yaml")
    warm, heavy = run()
    off, _ = run(DRAKE_DCG_CACHE="off")
    assert len(cold) == len(CASES.read_text().splitlines()) > 10
    assert cold == warm == off
    assert heavy == []


# ----------------------------------------------------------------- small-scene scans (no scipy)


class _Obj:
    def __init__(self, name, pose, size):
        self.name, self.pose, self.size = name, tuple(pose), tuple(size)


def _objects(rng, n):
    return [_Obj(f"o{i}", (*rng.uniform(-4, 4, 2), rng.uniform(-np.pi, np.pi)), (*rng.uniform(0.1, 1.5, 2), 0.5))
            for i in range(n)]


def test_region_columns_by_scan_equal_the_trees(monkeypatch):
    rng = np.random.default_rng(3)
    rel = ("near", "far", "front", "back", "left", "right")
    for n in (1, 2, 7, 30):
        objs = _objects(rng, n)
        scanned = spatial.RegionTable(objs, rel, 1.0, 3.0).dense()
        monkeypatch.setattr(spatial, "SCAN_BELOW", 0)
        by_tree = spatial.RegionTable(objs, rel, 1.0, 3.0).dense()
        monkeypatch.setattr(spatial, "SCAN_BELOW", 64)
        assert np.array_equal(scanned, by_tree)


def test_points_near_footprints_and_nearest_distances_by_scan_equal_the_trees(monkeypatch):
    from scipy.spatial import cKDTree

    rng = np.random.default_rng(4)
    for n in (1, 5, 20):
        objs = _objects(rng, n)
        P = rng.uniform(-5, 5, (3000, 2))
        for inclusive in (True, False):
            scanned = spatial.points_near_footprints(P, objs, 0.4, inclusive=inclusive)
            monkeypatch.setattr(spatial, "SCAN_BELOW", 0)
            by_tree = spatial.points_near_footprints(P, objs, 0.4, inclusive=inclusive)
            monkeypatch.setattr(spatial, "SCAN_BELOW", 64)
            assert np.array_equal(scanned, by_tree) and scanned.any()
        Q = np.array([o.pose[:2] for o in objs])
        assert np.array_equal(spatial.nearest_distances(P[:200], Q), cKDTree(P[:200]).query(Q)[0])


def test_the_ascii_tokenizer_equals_the_regex_engines():
    """On printable ASCII `re` and `regex` read the tokenizer's pattern alike (tokenize.py uses
    `re` there and imports `regex` for other text)."""
    import random

    import regex

    from drake_dcg.language import tokenize as tk

    engine = regex.compile(tk._PATTERN, regex.UNICODE | regex.MULTILINE | regex.DOTALL)
    alphabet = [chr(c) for c in range(32, 127)] + ["\t", "\n", "\r"]
    rnd = random.Random(7)
    samples = ["go to the red box's left, don't stop", "1.5m & 2 m!", "a-b 'c d' x_y"]
    samples += ["".join(rnd.choice(alphabet) for _ in range(rnd.randint(0, 16))) for _ in range(20000)]
    samples += [a + b + "x" + a for a in alphabet for b in alphabet]
    for s in samples:
        assert tk._ASCII_TOKENIZER.findall(s) == engine.findall(s), repr(s)
    assert tk.tokenize("go to the rëd box") == ["go", "to", "the", "rëd", "box"]  # other text: regex
