"""Issue 21: blind lines whose words SPEC's closed lists refused, now read by the team's
extensions (docs/language.md, "Beyond SPEC's lists"), gain an accepted variant.

A line gains one only when (1) it is listed below with the plain wording the extension reads it
as (written by hand from the words and the tester's intent, the family named), and (2) the
product's answer to the line as typed has exactly the set of that plain wording. The by-SPEC
label (a refusal) stays; the variant records the reading. Re-running is harmless (an accepted
variant already present is not added twice).

    python tests/data/cases/blind/accept_issue21.py
"""
from __future__ import annotations

import json
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[3] / "benchmarks"))
import score_blind  # noqa: E402

READS_AS = {
    "kid-03": ("touch the green box with your gripper", "claw = gripper"),
    "kid-06": ("face the chair", "spin around and face X = face X"),
    "voice-01": ("go to the red box", "filler 'okay so'; homophone 'read' before a noun = red"),
    "voice-02": ("drive over to the blue crate and face it", "fillers 'um', 'like'; homophone 'too' before a determiner"),
    "voice-08": ("stay away from the red box and go to the chair", "homophone 'too'; filler 'okay'"),
    "voice-13": ("go to the counter but stay away from the red chair", "filler 'um'; homophone 'read'"),
    "voice-18": ("drive to the small box and touch it", "filler 'um'; homophone 'too'"),
    "voice-29": ("go to the purple crate and stay away from the cones", "homophone 'too'"),
    "voice-34": ("pick up the red cup", "homophone 'read'"),
    "voice-38": ("move the red cup to the counter", "homophone 'too'"),
    "teen-01": ("go to the red box", "'2' = to; 'yo'"),
    "teen-02": ("drive to the blue crate", "'2' = to; 'rn'"),
    "teen-06": ("go to the left of the red box but don't touch the blue crate", "'2' = to; dont; 'fr'"),
    "teen-08": ("stay 1m away from the crate and go to the red box", "'like' filler; 'n' = and; '2' = to"),
    "teen-10": ("go to the fridge", "'2' = to; comment 'im starving' ignored"),
    "teen-14": ("go to the counter then the sink then the fridge", "'2' = to"),
    "teen-18": ("go to the couch", "'2' = to; 'lol'"),
    "teen-22": ("go to the small box then the big box, don't touch the small one", "'2' = to; dont; 'tho'"),
    "teen-23": ("get to the black table but keep away from the ball", "'yo'; '2' = to"),
    "teen-27": ("go to the barrel", "'2' = to; 'fast' ignored (manner); comment 'i dont have all day' ignored"),
    "teen-29": ("go to the purple crate but stay away from the pipe", "'2' = to"),
    "teen-30": ("go to the green ball then the barrel then the crate", "'2' = to; comment 'lol long trip' ignored"),
    "teen-44": ("put the yellow block next to the cup", "'2' = to (and the corrections yelow, nxt)"),
    "teen-45": ("move the blue block to the left side of the table", "'2' = to"),
    "blind-09": ("move your hand close to the red box, don't touch it", "dont; 'tho'"),
    "blind-70": ("go near the pipe but don't touch it", "dont"),
    "blind4-13": ("move close to the chair but stay 50cm away from it", "'like' filler (and the typo teh)"),
    "blind4-39": ("drive to the ball but keep 30cm from it", "'like' filler"),
    "blind4-52": ("drive through the gap between the cones", "thru = through"),
    "kid-30": ("touch the green ball with the gripper", "grabber = gripper; 'thingy' after a part"),
    "teen-04": ("go touch the green box with your gripper", "w = with, ur = your; claw = gripper; 'thing' after a part"),
    "teen-37": ("move the green can to the table", "'2' = to; 'wood' a word of wood_table's name"),
    "blind5-18": ("drive to the sink, and when you get there, face the counter",
                  "'once you are there' as SPEC 9.4's arrival clause (face joins the sink's stage)"),
}
# Lines whose `lenient` set (the meaning the labeller gave the word outside SPEC's lists) the
# extensions now give: the variant is that set, as the labeller wrote it.
LENIENT = {
    "blind-07": "'well' before away: a goal-free word",
    "blind2-26": "self-correction 'actually no'",
    "blind2-39": "dont",
    "blind2-62": "'well' before away: a goal-free word",
    "blind2-68": "self-correction 'wait no'",
    "blind4-02": "'n' = and",
    "blind4-22": "dont",
    "blind4-58": "'n' = and",
    "blind2-20": "'on the way' ignored (a path adverbial)",
    "blind2-38": "'round behind' = behind",
    "blind2-61": "'right-hand' = right",
    "blind2-70": "inches, a unit",
    "blind3-22": "'on the way' ignored",
    "blind3-47": "'anywhere near' = near",
    "blind4-04": "'on the way' ignored; dont",
    "blind5-01": "greeting 'good morning'",
    "blind5-02": "'be careful not to' = don't",
    "blind5-25": "'I should like you to' framing; 'on the way' ignored",
    "blind5-30": "'if you please' courtesy",
    "blind5-31": "'take care not to' = don't; 'on the way' ignored",
    "blind6-03": "'the whole way' ignored",
    "blind6-44": "'whatever it is' ignored",
}


def main() -> int:
    added = 0
    with tempfile.TemporaryDirectory() as wd:
        for path in sorted(HERE.glob("blind?.jsonl")):
            lines = path.read_text(encoding="utf-8").splitlines()
            out = []
            for line in lines:
                case = json.loads(line) if line.strip() else None
                if case is None or (case["id"] not in READS_AS and case["id"] not in LENIENT):
                    out.append(line)
                    continue
                rc, data, _, _ = score_blind.ground(case["instruction"], case["scene"], wd)
                if case["id"] in LENIENT:
                    family = LENIENT[case["id"]]
                    ok = rc == 0 and score_blind.got_sets(data) == score_blind.canon_outcome(case["lenient"])[1]
                    variant = {**case["lenient"], "by": "issue 21", "family": family}
                else:
                    words, family = READS_AS[case["id"]]
                    rc2, data2, _, _ = score_blind.ground(words, case["scene"], wd)
                    ok = rc == 0 and rc2 == 0 and score_blind.got_sets(data) == score_blind.got_sets(data2)
                    variant = {"constraints": data2["constraints"] if ok else None, "by": "issue 21",
                               "reads_as": words, "family": family}
                if not ok:
                    print(f"{case['id']}: not accepted (exit {rc}, or another set)")
                    out.append(line)
                    continue
                accepts = case.setdefault("accept", [])
                if not any(a.get("by") == "issue 21" for a in accepts):
                    accepts.append(variant)
                    added += 1
                out.append(json.dumps(case, ensure_ascii=False))
            path.write_text("\n".join(out) + "\n", encoding="utf-8")
    print(f"{added} accepted variants added")
    return 0


if __name__ == "__main__":
    sys.exit(main())
