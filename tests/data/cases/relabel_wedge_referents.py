"""Relabel the case lines whose referring expression with a side SPEC 9.1's wedges settle
differently from section 4's half-planes (issue 21, inference/referring_sides.py).

Each listed line's expected set becomes what `ground --json` answers now (a question's option
sets, SPEC 9.7's case form), after checking by hand that it is 9.1's reading (the reason is
kept beside it). The old lines are appended to `relabelled_issue21.jsonl` beside this script.

    python tests/data/cases/relabel_wedge_referents.py
"""
from __future__ import annotations

import json
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
RECORD = HERE / "relabelled_issue21.jsonl"
LINES = {
    ("probe3.jsonl", "living-08"): "the couch is fronted and the robot starts outside its back wedge: its own left "
                                   "(yellow_ball) and the robot's left (blue_ball) disagree: a question (9.1, 9.7)",
    ("probe4.jsonl", "p4-lab-109"): "a table is not fronted: its front is the side facing the robot, where "
                                    "small_red_box and big_red_box both lie; green_crate is the table's own front",
}


def main() -> int:
    record = []
    for (name, case_id), why in LINES.items():
        path = HERE / name
        out = []
        for line in path.read_text().splitlines():
            case = json.loads(line) if line.strip() else None
            if case is None or case["id"] != case_id or "question" in case:
                out.append(line)
                continue
            with tempfile.TemporaryDirectory() as wd:
                js = Path(wd) / "out.json"
                subprocess.run([sys.executable, "-m", "drake_dcg", "ground", case["instruction"], "--scene",
                                str(HERE / case["scene"]), "--json", str(js)], capture_output=True)
                answer = json.loads(js.read_text())
            options = [o["constraints"] for o in answer["question"]["options"]]
            old = {k: v for k, v in case.items() if k != "scene"}  # a record, not a case file (as relabelled_9_1)
            record.append({**old, "scene_file": case["scene"], "relabelled_because": why})
            new = {k: v for k, v in case.items() if k != "constraints"}
            new["question"] = {"options": options}
            new["relabelled"] = f"issue 21: {why}"
            out.append(json.dumps(new))
            print(f"{case_id}: question with {len(options)} options")
        path.write_text("\n".join(out) + "\n")
    with RECORD.open("a") as f:
        for r in record:
            f.write(json.dumps(r) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
