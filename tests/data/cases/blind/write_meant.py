"""Write each blind line's `meant` label (the tester's intent as an outcome; benchmarks/score_blind.py
--as-meant scores against it) from `as_meant.jsonl` (issue 21).

`as_meant.jsonl` holds, for the lines whose scorer marked a disagreement with SPEC, the intent in
plain SPEC wording (written from the line's `intent` before the product ran on it), `meant_exit`
where a refusal or a question is what the tester said they accept, or `meant_set` written by hand
where no wording gives the set. A plain wording's set is what that wording grounds to (run this
with the checkout the labels should not depend on, e.g. the branch point: PYTHONPATH=/tmp/base).
Lines SPEC refuses whose labeller wrote down what the words mean (`lenient`, an accepted set)
mean that. Other lines keep their SPEC label as the intent (no `meant`).

    python tests/data/cases/blind/write_meant.py
"""
from __future__ import annotations

import json
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[3] / "benchmarks"))
import score_blind  # noqa: E402


def main() -> int:
    entries = {e["id"]: e for e in (json.loads(l) for l in (HERE / "as_meant.jsonl").read_text().splitlines()
                                    if l.strip())}
    written = 0
    with tempfile.TemporaryDirectory() as wd:
        for path in sorted(HERE.glob("blind?.jsonl")):
            out = []
            for line in path.read_text(encoding="utf-8").splitlines():
                case = json.loads(line)
                e = entries.get(case["id"])
                meant = None
                if e is not None:
                    if "meant_exit" in e:
                        meant = {"expect_exit": e["meant_exit"], **({"message_any": e["message_any"]}
                                                                     if "message_any" in e else {})}
                    elif "meant_set" in e:
                        meant = {"constraints": e["meant_set"]}
                    else:
                        rc, data, msg, _ = score_blind.ground(e["meant"], case["scene"], wd)
                        if rc != 0:
                            raise SystemExit(f"{case['id']}: the meant wording {e['meant']!r} exits {rc}: {msg}")
                        meant = {"constraints": data["constraints"]}
                    meant["from"] = e.get("meant") or e.get("why", "")
                elif score_blind.canon_outcome(case) == ("exit", 2):
                    sets = [a for a in case.get("accept", []) if "constraints" in a and a.get("by") != "issue 21"]
                    if "lenient" in case:
                        meant = {k: v for k, v in case["lenient"].items() if k in ("constraints", "alternatives")}
                        meant["from"] = "the labeller's lenient set"
                    elif sets:
                        meant = {"constraints": sets[0]["constraints"], "from": "the labeller's accepted set"}
                if meant is not None:
                    case["meant"] = meant
                    written += 1
                out.append(json.dumps(case, ensure_ascii=False))
            path.write_text("\n".join(out) + "\n", encoding="utf-8")
    print(f"{written} meant labels written")
    return 0


if __name__ == "__main__":
    sys.exit(main())
