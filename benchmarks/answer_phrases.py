"""How often a phrase answer picks the option a person means (issue 22's target: 95 %).

Run from the checkout:

    python benchmarks/answer_phrases.py [CASE FILES ...] [--json out.json] [-v]

Without arguments it reads every question case (a line holding `"question": {"options": ...}`,
SPEC 9.7) of tests/data/cases/**/*.jsonl and /work/shared/cases/*.jsonl (the same instruction in
the same scene counted once). Each is grounded in-process; where the product asks, every option
gets the answers a person would give, generated from what sets the options apart in the scene,
not from the question's words:

- objects: its colour, its size, its type ("the red one", "the bigger one", "the cup"), what it
  rests on or stands by ("the one on the white table", "the one by the fridge"), where it is
  from the robot ("the one on your left", "the closer one"), its number or ordinal ("2", "the
  second one", "the last one") and its position ("the one at (2.0, 1.0)");
- a fronted object's side: "your left" / "as you see it" for the viewer's reading, "its own
  left" / "the sink's left" / "your right as you face it" for the object's own;
- spelling: the word meant ("barrel", "I meant the barrel");
- where a place after "on S" attaches: the second place alone for the verb's reading ("next to
  the tin", "beside the tin", "next to it"), the surface alone for the noun's ("on the counter",
  "anywhere on the counter");

plus a handful written by hand (HAND). An answer is right when `Question.pick` returns the
option it was written for; a case asked with exactly its expected readings as options is
counted "exact". The figure printed is right answers / answers over the cases asked,
for every answer and for phrase answers alone (neither a number nor an ordinal), with each kind's.
A case the product does not ask about is reported and counts as none of its answers right.
"""
from __future__ import annotations

import argparse
import glob
import json
import math
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
DEFAULT_FILES = (sorted(glob.glob(str(ROOT / "tests" / "data" / "cases" / "**" / "*.jsonl"), recursive=True))
                 + sorted(glob.glob("/work/shared/cases/*.jsonl")))
ORDINAL = {1: "first", 2: "second", 3: "third", 4: "fourth", 5: "fifth", 6: "sixth", 7: "seventh", 8: "eighth"}
APART_M = 0.3

# Answers written by hand: (case id, answer, what it means: an object's name or a frame).
HAND = [
    ("public3-28", "the one on the right", "orange_cone_2"),
    ("public3-28", "the left cone", "orange_cone"),
    ("public3-28", "the orange cone on the left please", "orange_cone"),
    ("public3-05", "the sink's own right", "object"),
    ("public3-05", "your right, as you see it from there", "viewer"),
    ("public3-05", "right as seen from where you are", "viewer"),
    ("kid-25", "the one on the right", "white_chair_2"),
    ("kid-25", "the chair by the table", "white_chair"),
    ("kid-20", "the one near the table", "white_chair"),
    ("kid-49", "the yellow block", "yellow_block"),
    ("kid-49", "the blue one on the table", "blue_block"),
    ("q22-03", "the can", "green_can"),
    ("q22-03", "the cup on the table", "red_cup"),
    ("q22-04", "the white table", "white_table"),
    ("q22-08", "the shelf", "black_shelf"),
    ("q22-08", "the counter", "white_counter"),
    ("q22-10", "its own left", "object"),
    ("q22-10", "your left as you look at it", "viewer"),
    ("q22-13", "the yellow block on the white table", ("yellow_block", "white_table")),
    ("q22-12", "the cone to your right", "orange_cone_2"),
    ("q22-12", "the left-hand one", "orange_cone"),
    ("public3-28", "that one on the right", "orange_cone_2"),
    ("public3-28", "the one that is on your left", "orange_cone"),
    ("kid-20", "the one nearer to you", "white_chair_2"),
    ("living-04", "the sofa's left side", "object"),
    ("living-04", "the left as I look at it", "viewer"),
    ("kitchen-05", "your left as you face the sink", "object"),
    ("kitchen-05", "right from your side", "viewer"),
    ("kid-20", "the one closest to the table", "white_chair"),
    ("kid-20", "the one further away", "white_chair"),
    ("kid-20", "the chair near the ball", "white_chair"),
    ("kid-20", "the one over by the couch", "white_chair"),  # 2.5 m from it, the other 3.1 m
    ("q22-01", "the one on the floor", "yellow_block"),
    ("q22-04", "the one with the cup on it", "orange_table"),
    ("q22-04", "the table in front of you", "orange_table"),
    ("q22-06", "the brick on the table", "blue_block"),
    ("q22-07", "the yellow", "yellow_block"),
    ("q22-08", "on the shelf", "black_shelf"),
]


def question_cases(files):
    """(file, case dict, Scene) of every line that expects a question, each instruction-scene once."""
    from drake_dcg.scene.schema import load_scene, parse_scene

    seen, out = set(), []
    for f in files:
        for n, line in enumerate(Path(f).read_text(encoding="utf-8").splitlines(), 1):
            if '"question"' not in line:
                continue
            d = json.loads(line)
            q = d.get("question")
            if not isinstance(q, dict) or not isinstance(q.get("options"), list):
                continue
            scene = d["scene"]
            key = (d["instruction"], json.dumps(scene, sort_keys=True) if isinstance(scene, dict)
                   else str((Path(f).parent / scene).resolve()))
            if key in seen:
                continue
            seen.add(key)
            s = (load_scene(Path(f).parent / scene) if isinstance(scene, str)
                 else parse_scene(scene, f"{f}:{n} inline scene"))
            out.append((f, d, s))
    return out


# -- what an option is -----------------------------------------------------------------------

def option_keys(question):
    """For each option, what sets it apart: ("frame", f), ("spelling", word) or ("objects", names)."""
    keys = []
    sets = [frozenset(o.constraints) for o in question.options]
    for k, o in enumerate(question.options):
        if question.kind == "side":
            frames = {c.frame for c in o.constraints if c.relation == "side"}
            keys.append(("frame", frames.pop() if len(frames) == 1 else None))
            continue
        if question.kind == "attachment":
            keys.append(("attachment", o.reading))
            continue
        if question.kind == "spelling":
            corr = (o.grounding.extra or {}).get("corrections") or []
            keys.append(("spelling", tuple(c["read"] for c in corr)))
            continue
        others = frozenset().union(*(s for j, s in enumerate(sets) if j != k))
        own = [c for c in sets[k] - others if not c.is_implicit_collision]
        names = []
        for c in own:
            for n in (c.child, c.parent if c.parent not in ("base", "robot", "gripper") else None, c.child2):
                if n and n not in names and not any(n in {x.child, x.parent, x.child2} for s in
                                                    (sets[j] for j in range(len(sets)) if j != k)
                                                    for x in s if not x.is_implicit_collision):
                    names.append(n)
        keys.append(("objects", tuple(names)))
    return keys


# -- answers a person gives ------------------------------------------------------------------

def _lateral(world, o) -> float:
    """How far to the robot's left the object is (metres), as a person sees across the scene."""
    rx, ry = world.start_xy[:2]
    yaw = float((world.start_pose or world.robot_pose)[2])
    return -(float(o.pose[0]) - float(rx)) * math.sin(yaw) + (float(o.pose[1]) - float(ry)) * math.cos(yaw)


def _dist(world, o) -> float:
    rx, ry = world.start_xy[:2]
    return math.hypot(float(o.pose[0]) - float(rx), float(o.pose[1]) - float(ry))


def _noun(lex, o) -> str:
    words = [w for w in o.name.lower().split("_") if lex.type_of_noun(w) == o.type]
    if words:
        return words[0]
    return "block" if o.type == "block" else lex.types[o.type].words[0]


def object_answers(world, lex, objs):
    """{name: [answers]} for the candidate objects `objs` (one per option)."""
    out = {o.name: [] for o in objs}
    for o in objs:
        rest = [x for x in objs if x.name != o.name]
        def say(answer, what=None):
            out[o.name].append((answer, what or category))

        category = "colour"
        if o.color and all(x.color != o.color for x in rest):
            say(f"the {o.color} one")
            say(f"the {o.color} {_noun(lex, o)}")
        category = "type"
        if all(x.type != o.type for x in rest):
            say(f"the {_noun(lex, o)}")
        category = "size"
        area = lambda x: float(x.size[0]) * float(x.size[1])  # noqa: E731
        twins = [x for x in rest if x.type == o.type]
        if twins and area(o) > max(area(x) for x in twins) + 1e-6:
            say("the bigger one")
            say(f"the big {_noun(lex, o)}")
        if twins and area(o) < min(area(x) for x in twins) - 1e-6:
            say("the smaller one")
            say("the small one")
        category = "place"
        support = getattr(o, "rests_on", None)
        if support and all(getattr(x, "rests_on", None) != support for x in rest):
            s = world.object(support)
            say(f"the one on the {_noun(lex, s)}" if sum(_noun(lex, x) == _noun(lex, s) for x in world.objects) == 1
                else f"the one on the {s.color} {_noun(lex, s)}")
        near = _nearest(world, o, objs)
        if near is not None and all(_nearest(world, x, objs) is not near for x in rest):
            noun = _noun(lex, near)
            twin = sum(_noun(lex, x) == noun for x in world.objects) > 1
            say(f"the one by the {near.color + ' ' if twin and near.color else ''}{noun}")
            say(f"the one next to the {near.color + ' ' if twin and near.color else ''}{noun}")
        category = "from the robot"
        b, d = _lateral(world, o), _dist(world, o)
        if all(b > _lateral(world, x) + APART_M for x in rest):
            say("the one on the left" if len(objs) == 2 else "the leftmost one")
            say("the left one")
        if all(b < _lateral(world, x) - APART_M for x in rest):
            say("the one on the right" if len(objs) == 2 else "the rightmost one")
            say("the right one")
        if all(d < _dist(world, x) - APART_M for x in rest):
            say("the closer one" if len(objs) == 2 else "the closest one")
            say("the nearest one")
        if all(d > _dist(world, x) + APART_M for x in rest):
            say("the farther one" if len(objs) == 2 else "the farthest one")
        say(f"the one at ({float(o.pose[0]):.1f}, {float(o.pose[1]):.1f})", "position")
    return out


def frame_answers(side: str, noun: str):
    other = {"left": "right", "right": "left"}[side]
    return {"object": [f"its own {side}", f"the {noun}'s own {side}", f"the {noun}'s {side}",
                       f"your {other} as you face it", f"its {side}"],
            "viewer": [f"your {side}", f"your {side} as you look at it", "as you see it",
                       "from where you are", f"the {side} as you see it", f"my {side}"]}


def answers_for(question, keys, world, lex):
    """[(answer, option index, category)] for every option of a question."""
    n = len(question.options)
    out = []
    for k in range(n):
        out += [(str(k + 1), k, "number"), (f"the {ORDINAL[k + 1]} one", k, "ordinal"), (f"number {k + 1}", k, "number")]
    out.append(("the last one", n - 1, "ordinal"))
    kind = keys[0][0]
    side = getattr(question, "side", None) or getattr(question.error, "side", None)
    if kind == "frame" and side in ("left", "right"):
        noun = _noun(lex, world.object(question.error.child)) if question.error is not None else "object"
        answers = frame_answers(side, noun)
        for k, (_, frame) in enumerate(keys):
            out += [(a, k, "frame") for a in answers.get(frame, ())]
    elif kind == "attachment" and question.error is not None:
        second, surface = question.error.second, question.error.surface
        words = second.split()
        target = " ".join(words[next((i for i, w in enumerate(words) if w in ("the", "a", "an")), len(words)):])
        said = {"verb": [second, f"just {second}", f"beside {target}", f"close to {target}", "next to it",
                         f"right {second}"],
                "noun": [surface, f"just {surface}", f"anywhere {surface}", f"anywhere {surface} is fine"]}
        for k, (_, reading) in enumerate(keys):
            out += [(a, k, "attachment") for a in said.get(reading, ())]
    elif kind == "spelling":
        for k, (_, words) in enumerate(keys):
            out += [(w, k, "spelling") for w in words] + [(f"i meant the {w}", k, "spelling") for w in words]
    elif kind == "objects" and all(len(names) == 1 for _, names in keys):
        objs = [world.object(names[0]) for _, names in keys]
        by_name = object_answers(world, lex, objs)
        for k, o in enumerate(objs):
            out += [(a, k, what) for a, what in by_name[o.name]]
    elif kind == "objects" and all(len(names) == 2 for _, names in keys):  # two phrases asked together
        for k, (_, names) in enumerate(keys):
            a, b = (world.object(x) for x in names)
            if a.color and b.color:
                out.append((f"the {a.color} {_noun(lex, a)} and the {b.color} {_noun(lex, b)}", k, "colour"))
    spoken = []  # as people say them: framed, with a please
    for a, k, what in out:
        if not a.isdigit():
            spoken += [(f"i mean {a}", k, what), (f"{a} please", k, what), (f"{a}.", k, what)]
    return out + spoken


def _nearest(world, o, among, within=1.5):
    names = {x.name for x in among}
    best, best_d = None, within
    for x in world.objects:
        if x.name in names or getattr(x, "rests_on", None) == o.name:
            continue
        d = math.hypot(float(x.pose[0]) - float(o.pose[0]), float(x.pose[1]) - float(o.pose[1]))
        if d < best_d:
            best, best_d = x, d
    return best


# -- the measurement -------------------------------------------------------------------------

def measure(files=DEFAULT_FILES, model=None, verbose=False):
    from drake_dcg.inference import load_model
    from drake_dcg.inference.alternatives import _lexicon_of
    from drake_dcg.inference.front_end import understand
    from drake_dcg.resources import default_model_dir
    from drake_dcg.inference.evaluate import question_matches
    from drake_dcg.symbols import constraints_from_json
    from drake_dcg.world import WorldModel

    model = model or load_model(default_model_dir())
    lex = _lexicon_of(model)
    rows, total, right, not_asked, by_kind, exact = [], 0, 0, [], {}, 0
    for f, d, scene in question_cases(files):
        world = WorldModel.from_scene(scene)
        why = "grounded to a set without asking"
        try:
            q = understand(model, d["instruction"], world).question
        except ValueError as e:
            q, why = None, f"refused: {e}"
        if q is None:
            not_asked.append({"file": f, "id": d["id"], "instruction": d["instruction"], "why": why})
            continue
        expected = [constraints_from_json(o, "question.options") for o in d["question"]["options"]]
        exact += question_matches([o.constraints for o in q.options], expected)
        keys = option_keys(q)
        probes = answers_for(q, keys, world, lex)
        for cid, answer, meant in HAND:
            if cid == d["id"]:
                k = next((k for k, (_, v) in enumerate(keys) if v == meant or (isinstance(v, tuple) and meant in v)
                          or (isinstance(meant, tuple) and isinstance(v, tuple) and set(meant) == set(v))), None)
                if k is not None:
                    probes.append((answer, k, "by hand"))
        for answer, k, what in probes:
            try:
                got = q.options.index(q.pick(answer))
            except ValueError as e:
                got, why = None, str(e)
            ok = got == k
            total += 1
            right += ok
            tally = by_kind.setdefault(what, [0, 0])
            tally[0] += ok
            tally[1] += 1
            if not ok or verbose:
                rows.append({"file": f, "id": d["id"], "instruction": d["instruction"], "question": q.text,
                             "answer": answer, "meant": k + 1, "picked": None if got is None else got + 1,
                             "ok": ok, **({"why": why} if got is None else {})})
    cases = len(question_cases(files))
    phrase = [v for k, v in by_kind.items() if k not in ("number", "ordinal")]
    p_right, p_total = sum(v[0] for v in phrase), sum(v[1] for v in phrase)
    return {"cases": cases, "asked": cases - len(not_asked), "exact": exact, "answers": total, "right": right,
            "rate": right / total if total else 0.0,
            "phrase_answers": p_total, "phrase_right": p_right, "phrase_rate": p_right / p_total if p_total else 0.0,
            "by_kind": {k: {"right": v[0], "answers": v[1]} for k, v in sorted(by_kind.items())},
            "not_asked": not_asked, "rows": rows}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("files", nargs="*", help="case files (default: every case file of the checkout and shared/)")
    p.add_argument("--json", help="write the figures and every miss as JSON")
    p.add_argument("-v", "--verbose", action="store_true", help="list every answer, not only the misses")
    args = p.parse_args(argv)
    report = measure(args.files or DEFAULT_FILES, verbose=args.verbose)
    for r in report["rows"]:
        mark = "ok  " if r["ok"] else "MISS"
        print(f"{mark} {r['id']}: '{r['answer']}' meant {r['meant']}, picked {r['picked']}"
              + ("" if r["ok"] else f"  [{r['question']}]"))
    for r in report["not_asked"]:
        print(f"NOT ASKED {r['id']}: {r['instruction']} ({r['why']})")
    for kind, v in report["by_kind"].items():
        print(f"  {kind:15s} {v['right']:5d}/{v['answers']:<5d} right")
    print(f"all answers: {report['right']}/{report['answers']} right = {100 * report['rate']:.1f} %")
    print(f"phrase answers (not a number or ordinal): {report['phrase_right']}/{report['phrase_answers']} right = "
          f"{100 * report['phrase_rate']:.1f} % over {report['asked']} of {report['cases']} question cases asked "
          f"({report['exact']} with exactly the expected readings as options)")
    if args.json:
        Path(args.json).write_text(json.dumps(report, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
