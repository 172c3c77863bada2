"""Score the product's grounding on the blind tester's cases (blind1.jsonl).

Run from the checkout:

    python benchmarks/score_blind.py [CASES] [--json results.json] [-v]
    (from the checkout, with the package installed)

Each case is grounded in-process with `drake_dcg.cli.main(["ground", instr,
"--scene", <tmp yaml>, "--json", <tmp json>])` (the inline scene written to a
temporary YAML file) and classified:

  correct             exit 0 and the set (or the set of alternatives) equals the
                      expected one, probabilities ignored (SPEC 7 / 8.3)
  correct (variant)   exit 0 or 2 matching an outcome the case lists under
                      `accept` (a defensible reading where SPEC is silent; a
                      refusal counts only if its message names that construction)
  correct refusal     expected exit 2, got exit 2 (the message is checked for the
                      words in message_all / message_any, with the echoed
                      instruction removed: "msg ok", or "msg weak" when it misses
                      them, e.g. names only the first unknown word or rejects a
                      SPEC word instead of the real problem)
  lenient             expected exit 2 for a real English word outside SPEC's
                      lexicon, got exit 0 with the meaning the word obviously
                      has (a lexicon extension; SPEC 3 allows one)
  WRONG (exit 0)      exit 0 with any other set: the worst kind
  refused (has meaning)  exit 2 although SPEC gives a meaning
  crash               an uncaught exception, or an exit code other than 0/2
                      (ground never plans, so 3 and 4 are not expected either)

A question that asks to confirm a reading with words left out (SPEC 9.5 / 9.7 as
drake_dcg.inference.confirm reads them: `"kind": "confirm"` in the record) is scored in
those classes as the refusal it replaces (its `refused` message), so every figure above keeps
its meaning, and also on its own, never as right at first sight:

  asked to confirm    the options include the expected (with --as-meant: the meant) set:
                      right after one answer ("--answer N", or "yes" to the only option)
  confirm, other meaning  none of the options is that set

Sets are compared as sets of (relation, parent, child, window, expression,
distance rounded to the millimetre, stage); stage is dropped from a
single-stage set (SPEC 8.2: a reader treats stage 1 of a single-stage set as
no stage).
"""
from __future__ import annotations

import argparse
import contextlib
import io
import json
import os
import re
import sys
import tempfile
import time
import traceback
from collections import Counter
from pathlib import Path

import yaml

HERE = Path(__file__).resolve().parent
CLASSES = ["correct", "correct (variant)", "correct refusal", "lenient",
           "WRONG (exit 0)", "refused (has meaning)", "crash"]


def canon_set(constraints):
    stages = [c.get("stage") for c in constraints if c.get("stage") is not None]
    multi = bool(stages) and max(stages) > 1
    out = set()
    for c in constraints:
        d = c.get("distance")
        child, child2 = c["child"], c.get("child2")
        if child2 is not None:  # SPEC 9.3: between's two orders are the same constraint
            child, child2 = sorted((child, child2))
        out.add((c["relation"], c["parent"], child, c["window"], c["expression"],
                 None if d is None else round(float(d), 3),
                 c.get("stage") if multi else None, c.get("side"), c.get("frame"), child2))
    return frozenset(out)


def supports_of(scene) -> dict[str, str]:
    """Where each object of an inline scene rests (`rests_on`, else the floor)."""
    return {o["name"]: o.get("rests_on") or "floor" for o in (scene or {}).get("objects", [])}


def without_implied_on(constraints, supports):
    """SPEC 9.8: an on(X, S) that a relation placing X beside Y implies (S the surface Y rests on)
    is not written, "the set is the same with or without it": dropped before comparing sets."""
    if not supports:
        return constraints
    beside = {(c["parent"], c.get("stage"), supports.get(y)) for c in constraints
              if c["relation"] in ("proximity", "side", "between") for y in (c["child"], c.get("child2")) if y}
    return [c for c in constraints
            if not (c["relation"] == "on" and (c["parent"], c.get("stage"), c["child"]) in beside)]


def canon_outcome(o, supports=None):
    """An expected/accepted outcome -> ('exit', 2) or ('sets', frozenset of sets)."""
    if "expect_exit" in o:
        return ("exit", int(o["expect_exit"]))
    if "question" in o:  # SPEC 9.7: exit 2 asking, the options exactly the readings
        return ("question", frozenset(canon_set(without_implied_on(opt, supports)) for opt in o["question"]["options"]))
    if "alternatives" in o:
        return ("sets", frozenset(canon_set(without_implied_on(a, supports)) for a in o["alternatives"]))
    return ("sets", frozenset([canon_set(without_implied_on(o["constraints"], supports))]))


def fmt_c(t):
    rel, par, ch, win, ex, dist, st, side, frame, ch2 = t
    s = f"{rel}({par},{ch}{',' + ch2 if ch2 else ''},{win},{ex}{',' + side + '/' + frame if side else ''}"
    if dist is not None:
        s += f",d={dist}"
    if st is not None:
        s += f",stage={st}"
    return s + ")"


def fmt_sets(sets, drop_implicit=True):
    parts = []
    for s in sets:
        explicit = sorted((t for t in s if not (t[0] == "contact" and t[1] == "robot"
                                                 and t[3] == "path" and t[4] == "inverted")),
                          key=lambda t: tuple((-1, "") if x is None else (0, x) if isinstance(x, (int, float))
                                              else (1, str(x)) for x in t))  # distance, stage, side may be None
        implicit = sorted(t[2] for t in s if t not in explicit)
        parts.append("{" + ", ".join(fmt_c(t) for t in explicit)
                     + (f" +implicit{implicit}" if not drop_implicit else f" +{len(implicit)} implicit")
                     + "}")
    return " | ".join(parts)


def ground(instruction, scene, workdir, model=None):
    """Run the CLI in-process; return (exit code or None, json or None, stderr, traceback)."""
    from drake_dcg.cli import main

    scene_path = Path(workdir) / "scene.yaml"
    scene_path.write_text(yaml.safe_dump(scene, sort_keys=False))
    out_path = Path(workdir) / "out.json"
    if out_path.exists():
        out_path.unlink()
    err, out = io.StringIO(), io.StringIO()
    rc, tb = None, None
    try:
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
            rc = main(["ground", instruction, "--scene", str(scene_path), "--json", str(out_path)]
                      + (["--model", model] if model else []))
    except SystemExit as e:           # argparse errors
        rc = e.code if isinstance(e.code, int) else 2
    except BaseException:             # noqa: BLE001 - a crash is a result here
        tb = traceback.format_exc()
    data = None
    if rc in (0, 2) and out_path.exists():  # exit 2 writes a question or refused record
        try:
            data = json.loads(out_path.read_text())
        except ValueError:
            tb = "unreadable --json output:\n" + out_path.read_text()[:500]
    return rc, data, err.getvalue().strip(), tb


def got_sets(data, supports=None):
    alts = data.get("alternatives")
    if alts and len(alts) >= 2:
        return frozenset(canon_set(without_implied_on(a, supports)) for a in alts)
    return frozenset([canon_set(without_implied_on(data.get("constraints") or [], supports))])


def _strip_echo(msg):
    """Drop quoted spans of three or more words: the product echoes the whole
    instruction (or a prefix of it) in quotes, which would make every word
    look "named". Single quoted words (the ones a message points at) stay."""
    return re.sub(r'"[^"]*"', lambda m: m.group(0) if len(m.group(0).split()) < 3 else '""', msg)


def message_ok(spec, msg):
    """Does the message name what spec's message_all (every one) and
    message_any (at least one) list? Returns (ok, missing words)."""
    text = _strip_echo(msg).lower()

    def has(word):
        return re.search(r"(?<![a-z])" + re.escape(word.lower()) + r"(?![a-z])", text)

    need_all = spec.get("message_all", [])
    need_any = spec.get("message_any", [])
    missing = [w for w in need_all if not has(w)]
    if need_any and not any(has(w) for w in need_any):
        missing.append("one of " + "/".join(need_any))
    return not missing, missing


def got_question(data, supports=None):
    q = (data or {}).get("question")
    return None if not q else ("question", frozenset(canon_set(without_implied_on(o["constraints"], supports))
                                                     for o in q["options"]))


def as_meant(case):
    """The case with the tester's intent ("meant", a scorer's label) as its expected outcome:
    first sight against what the person meant, not what SPEC's words give."""
    meant = case.get("meant")
    if meant is None:
        return case
    out = {k: v for k, v in case.items()
           if k not in ("constraints", "alternatives", "question", "expect_exit", "message_all",
                        "message_any", "accept", "lenient")}
    out.update(meant)
    return out


MANIPULATION_RELATIONS = {"holding", "on"}
MANIPULATION_REFUSALS = ("wide", "heavy", "container", "surface", "person", "pick", "put", "hold")


def moves_objects(case) -> bool:
    """A request to move an object (issue 20's subset): a set of its SPEC label, its `meant` or
    an accepted outcome holds or places something, or a refusal names a manipulation reason."""
    outcomes = [case, case.get("meant") or {}, *case.get("accept", [])]
    for o in outcomes:
        sets = ([o["constraints"]] if "constraints" in o else o.get("alternatives", [])
                + list((o.get("question") or {}).get("options", [])))
        if any(c.get("relation") in MANIPULATION_RELATIONS for s in sets for c in s):
            return True
    meant = case.get("meant") or {}
    words = " ".join(meant.get("message_all", []) + meant.get("message_any", [])).lower()
    return "expect_exit" in meant and any(w in words for w in MANIPULATION_REFUSALS)


def classify(case, rc, data, msg, tb):
    data, msg = as_refusal(data, msg)  # a confirm question counts as the refusal it replaces
    sup = supports_of(case.get("scene"))
    expected = canon_outcome(case, sup)
    accepts = case.get("accept", [])
    lenient = canon_outcome(case["lenient"], sup) if "lenient" in case else None
    if tb is not None or rc not in (0, 2):
        return "crash", None
    if rc == 2 and expected[0] == "question":
        got_q = got_question(data, sup)
        if got_q == expected:
            return "correct", "asked with exactly the readings"
        if got_q is not None:
            return "refused (has meaning)", "asked, but with other options"
        return "refused (has meaning)", "refused instead of asking"
    if rc == 2:
        if got_question(data, sup) is not None and expected != ("exit", 2):
            for a in accepts:
                if got_question(data, sup) == canon_outcome(a, sup):
                    return "correct (variant)", "a question with accepted options"
        if expected == ("exit", 2):
            ok, missing = message_ok(case, msg)
            return "correct refusal", ("msg ok" if ok else f"msg weak (missing {missing})")
        refusal_variants = [a for a in accepts if "expect_exit" in a]
        for a in refusal_variants:
            if message_ok(a, msg)[0]:
                return "correct (variant)", "refusal of the construction SPEC leaves open"
        if refusal_variants:
            return "refused (has meaning)", "a refusal would be accepted, but not for this reason"
        return "refused (has meaning)", None
    got = ("sets", got_sets(data, sup))
    if expected[0] == "question":
        return "WRONG (exit 0)", "answered where the words fit several readings"
    if got == expected:
        return "correct", None
    if got in [canon_outcome(a, sup) for a in accepts if "expect_exit" not in a]:
        return "correct (variant)", "variant set"
    if lenient is not None and got == lenient:
        return "lenient", None
    meant = case.get("meant")
    if expected == ("exit", 2) and meant and "expect_exit" not in meant and "question" not in meant \
            and got == canon_outcome(meant, sup):
        # SPEC refuses the words, the product reads them as the tester meant (SPEC 9.4: the team
        # adds the forms fresh probes show): a lexicon extension, not a wrong answer
        return "lenient", "the meaning the tester wrote down"
    return "WRONG (exit 0)", None


def confirm_question(data):
    """The record's question when it asks to confirm a reading with words left out, else None."""
    q = (data or {}).get("question")
    return q if q and q.get("kind") == "confirm" else None


def as_refusal(data, msg):
    """A confirm question's record and stderr as the refusal it replaces (the figures' meaning)."""
    q = confirm_question(data)
    if q is None:
        return data, msg
    refused = q["refused"]
    lines = [l for l in msg.splitlines() if not l.startswith("drake-dcg ground: question: ")]
    return ({"schema_version": data.get("schema_version"), "instruction": data.get("instruction"),
             "refused": refused}, "\n".join([*lines, f"drake-dcg ground: error: {refused['message']}"]))


def confirm_class(case, data):
    """'asked to confirm' (an option is the expected set; 'the only option' when it is the one
    offered), 'confirm, other meaning', or None for no confirm question."""
    q = confirm_question(data)
    if q is None:
        return None
    sup = supports_of(case.get("scene"))
    expected = canon_outcome(case, sup)
    if expected[0] != "sets":
        return "confirm, other meaning"
    hits = [o for o in q["options"] if got_sets(o, sup) == expected[1]]
    if not hits:
        return "confirm, other meaning"
    return "asked to confirm (the only option)" if len(q["options"]) == 1 else "asked to confirm"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("cases", nargs="?", default=str(HERE.parent / "tests" / "data" / "cases" / "blind" / "blind1.jsonl"))
    ap.add_argument("--json", help="write per-case results here")
    ap.add_argument("-v", "--verbose", action="store_true", help="show expected sets too")
    ap.add_argument("--model", help="model folder to ground with (default: the shipped model)")
    ap.add_argument("--as-meant", action="store_true",
                    help="also score against the tester's intent (the cases' `meant` labels)")
    args = ap.parse_args(argv)

    import drake_dcg
    print(f"product: {Path(drake_dcg.__file__).parent} "
          f"(DRAKE_DCG_RESOURCE_ROOT={os.environ.get('DRAKE_DCG_RESOURCE_ROOT')})")
    cases = [json.loads(l) for l in Path(args.cases).read_text().splitlines() if l.strip()]
    results, counts, meant_counts, confirm_counts = [], Counter(), Counter(), Counter()
    t0 = time.time()
    with tempfile.TemporaryDirectory() as wd:
        for case in cases:
            rc, raw, raw_msg, tb = ground(case["instruction"], case["scene"], wd, args.model)
            data, msg = as_refusal(raw, raw_msg)  # a confirm question counts as its refusal here
            confirm = confirm_class(as_meant(case) if args.as_meant else case, raw)
            if confirm:
                confirm_counts[confirm] += 1
            cls, detail = classify(case, rc, data, msg, tb)
            counts[cls] += 1
            cls_meant = classify(as_meant(case), rc, data, msg, tb)[0] if args.as_meant else None
            if args.as_meant:
                meant_counts[cls_meant] += 1
            question = got_question(raw)
            got = (None if raw is None or (rc != 0 and question is None)
                   else "question " + fmt_sets(question[1]) if question else fmt_sets(got_sets(raw)))
            exp = canon_outcome(case)
            exp_s = "exit 2" if exp[0] == "exit" else ("question " if exp[0] == "question" else "") + fmt_sets(exp[1])
            results.append({"id": case["id"], "instruction": case["instruction"], "class": cls,
                            "detail": detail, "exit": rc, "message": raw_msg, "got": got,
                            "expected": exp_s, "traceback": tb, "class_as_meant": cls_meant,
                            "moves_objects": moves_objects(case), "confirm": confirm})
            line = f"{case['id']}  {cls:<22} exit={rc}  {case['instruction']!r}"
            if detail:
                line += f"  [{detail}]"
            if confirm:
                line += f"  [{confirm}]"
            print(line)
            if cls != "correct" or args.verbose:
                if got is not None:
                    print(f"      got:      {got}")
                if raw_msg:
                    print(f"      stderr:   {raw_msg.splitlines()[-1][:300]}")
                if cls in ("WRONG (exit 0)", "refused (has meaning)", "lenient") or args.verbose:
                    print(f"      expected: {exp_s}")
                if tb:
                    print("      crash:    " + tb.strip().splitlines()[-1][:300])
    n = len(cases)
    print(f"\n{n} cases in {time.time() - t0:.0f} s\n")
    print(f"{'class':<24}{'count':>6}{'share':>8}")
    for c in CLASSES:
        print(f"{c:<24}{counts[c]:>6}{counts[c] / n:>8.1%}")
    good = counts["correct"] + counts["correct (variant)"] + counts["correct refusal"]
    print(f"{'= right by SPEC':<24}{good:>6}{good / n:>8.1%}")
    if args.as_meant:
        good_m = meant_counts["correct"] + meant_counts["correct (variant)"] + meant_counts["correct refusal"]
        print(f"{'= right as meant':<24}{good_m:>6}{good_m / n:>8.1%}   "
              f"(wrong exit 0 against the intent: {meant_counts['WRONG (exit 0)']}, "
              f"refused though meant: {meant_counts['refused (has meaning)']})")
        right = ("correct", "correct (variant)", "correct refusal")
        moving = [r for r in results if r["moves_objects"]]
        if moving:
            by_spec = sum(r["class"] in right for r in moving)
            meant_ok = sum(r["class_as_meant"] in right for r in moving)
            print(f"{'moving objects':<24}{len(moving):>6}   right by SPEC {by_spec / len(moving):.1%}, "
                  f"as meant {meant_ok / len(moving):.1%}, other meaning with exit 0 "
                  f"{sum(r['class_as_meant'] == 'WRONG (exit 0)' for r in moving)}")
    asked = sum(confirm_counts.values())
    right_after = confirm_counts["asked to confirm"] + confirm_counts["asked to confirm (the only option)"]
    against = "the meant set" if args.as_meant else "the expected set"
    print(f"{'= right after one answer':<24}{right_after:>6}{right_after / n:>8.1%}   (asked to confirm: {asked}; "
          f"{against} among the options: {right_after}, as the only option: "
          f"{confirm_counts['asked to confirm (the only option)']}; confirm, other meaning: "
          f"{confirm_counts['confirm, other meaning']}; never counted as right above)")
    weak = sum(1 for r in results if r["detail"] and r["detail"].startswith("msg weak"))
    print(f"correct refusals whose message misses the expected words: {weak}")
    wrong = [r for r in results if r["class"] == "WRONG (exit 0)"]
    if wrong:
        print("\nwrong answers with exit 0:")
        for r in wrong:
            print(f"  {r['id']} {r['instruction']!r}\n      got:      {r['got']}\n"
                  f"      expected: {r['expected']}")
    if args.json:
        Path(args.json).write_text(json.dumps({"counts": dict(counts), "n": n,
                                               "counts_as_meant": dict(meant_counts),
                                               "counts_confirm": dict(confirm_counts),
                                               "cases": results}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
