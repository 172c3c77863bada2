"""Language features of every parse of corpus B and the case files, to check that a change
leaves the shipped model's inputs as they were (issue 11: the word tables features.py kept
beside the lexicon were removed with this check: identical on 4581 parsed sentences).

Run from the checkout:

    python benchmarks/feature_snapshot.py dump before.json      # on the old commit
    python benchmarks/feature_snapshot.py dump after.json       # on the new one
    python benchmarks/feature_snapshot.py compare before.json after.json

`dump` parses each sentence (k=5) with the shipped lexicon and with the default model's
saved lexicon and records `features.analyse` of each tree (every PhraseInfo field but the
phrase itself: language features, word classes, relations). `compare` lists the sentences
whose record differs (a refusal's error class included) and exits 1 if a parsed one did.
"""
from __future__ import annotations

import argparse
import dataclasses
import glob
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def sentences() -> list[str]:
    out: set[str] = set()
    with open(ROOT / "models" / ".corpus_b.jsonl", encoding="utf-8") as f:
        for line in f:
            d = json.loads(line)
            out.add(d.get("instruction") or "")
    cases = glob.glob(str(ROOT / "tests" / "data" / "cases" / "*.jsonl")) + \
        glob.glob(str(ROOT / "tests" / "data" / "cases" / "blind" / "*.jsonl")) + \
        glob.glob(str(ROOT.parent / "shared" / "cases" / "*.jsonl"))
    for path in cases:
        with open(path, encoding="utf-8") as f:
            out.update(json.loads(line).get("instruction", "") for line in f if line.strip())
    return sorted(s for s in out if s)


def dump(path: str) -> None:
    from drake_dcg import features as F
    from drake_dcg.language.errors import InstructionError
    from drake_dcg.language.parser import parse
    from drake_dcg.lexicon import from_mapping, load_lexicon

    model = json.loads((ROOT / "models" / "default" / "model.json").read_text(encoding="utf-8"))
    sents = sentences()
    out: dict[str, dict] = {}
    for name, lex in (("shipped", load_lexicon()), ("model", from_mapping(model["lexicon"]))):
        classes = F.WordClasses(lex)
        rec: dict = {}
        for s in sents:
            try:
                trees = parse(s, k=5, lexicon=lex)
            except InstructionError as e:
                rec[s] = f"refused: {type(e).__name__}"
                continue
            rec[s] = [[{f.name: repr(getattr(i, f.name)) for f in dataclasses.fields(i) if f.name != "phrase"}
                       for i in F.analyse(t, classes)] for t in trees]
        out[name] = rec
    Path(path).write_text(json.dumps(out, sort_keys=True), encoding="utf-8")
    parsed = sum(isinstance(v, list) for v in out["shipped"].values())
    print(f"{len(sents)} sentences, {parsed} parsed with the shipped lexicon -> {path}")


def compare(a: str, b: str) -> int:
    before, after = (json.loads(Path(p).read_text(encoding="utf-8")) for p in (a, b))
    changed_parse = 0
    for lex in before:
        diff = [s for s in before[lex] if before[lex][s] != after[lex].get(s)]
        parsed = [s for s in diff if isinstance(before[lex][s], list) or isinstance(after[lex].get(s), list)]
        changed_parse += len(parsed)
        print(f"{lex} lexicon: {len(before[lex])} sentences, {len(diff)} differ, {len(parsed)} of them parsed")
        for s in diff[:30]:
            print(f"  {s!r}: {str(before[lex][s])[:50]} -> {str(after[lex].get(s))[:50]}")
    return 1 if changed_parse else 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    sub.add_parser("dump").add_argument("out")
    c = sub.add_parser("compare")
    c.add_argument("before")
    c.add_argument("after")
    args = ap.parse_args(argv)
    if args.cmd == "dump":
        dump(args.out)
        return 0
    return compare(args.before, args.after)


if __name__ == "__main__":
    sys.exit(main())
