"""Relabel case files for SPEC 9.1 (schema 3): expected half-plane constraints become sides.

Each expected set's half_plane_x / half_plane_y constraint is rewritten as the `side` that
9.1's frame rules give for the case's instruction and scene (`drake_dcg.inference.places`);
a fronted object's left / right that the robot does not face from behind becomes a
`question` with both readings' sets. The old labels of the changed lines are kept in
`relabelled_9_1.jsonl` beside this script, as a record.

    python tests/data/cases/relabel_sides.py tests/data/cases/*.jsonl tests/data/cases/blind/*.jsonl
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

from drake_dcg.inference.places import AmbiguousSideError, frame_hint, side_of
from drake_dcg.lexicon import load_lexicon
from drake_dcg.scene.schema import load_scene, parse_scene
from drake_dcg.symbols import constraints_from_json
from drake_dcg.world import WorldModel

RECORD = Path(__file__).parent / "relabelled_9_1.jsonl"


def convert(cs: list[dict], world, hint, lex, ambiguous=None) -> list[dict]:
    out = []
    for c in constraints_from_json(cs):
        out.append(side_of(c, world, hint, lex, "", ambiguous).to_dict())
    return out


def relabel(path: Path, lex, record: list) -> tuple[int, int]:
    lines = path.read_text().splitlines()
    changed = questions = 0
    out = []
    scenes = {}
    for line in lines:
        if not line.strip():
            out.append(line)
            continue
        d = json.loads(line)
        sets = [d["constraints"]] if "constraints" in d else []
        accepts = [a for a in d.get("accept", []) if isinstance(a, dict)]  # blind probes' variant readings
        if isinstance(d.get("lenient"), dict):
            accepts = accepts + [d["lenient"]]
        sets += [s for a in accepts for s in ([a["constraints"]] if "constraints" in a else []) + a.get("alternatives", [])]
        if not any(c.get("relation", "").startswith("half_plane") for s in sets + d.get("alternatives", [])
                   for c in s):
            out.append(line)
            continue
        scene = d["scene"]
        if isinstance(scene, str):
            if scene not in scenes:
                scenes[scene] = load_scene(path.parent / scene)
            sc = scenes[scene]
        else:
            sc = parse_scene(scene)
        world = WorldModel.from_scene(sc)
        hint, _ = frame_hint(d["instruction"].lower())
        new = dict(d)
        try:
            if "constraints" in d:
                new["constraints"] = convert(d["constraints"], world, hint, lex)
            if "alternatives" in d:
                new["alternatives"] = [convert(a, world, hint, lex) for a in d["alternatives"]]
        except AmbiguousSideError:
            if "alternatives" in d:
                raise SystemExit(f"{path}: {d['id']}: an ambiguous side inside alternatives; relabel it by hand")
            new.pop("constraints")
            new["question"] = {"options": [convert(d["constraints"], world, hint, lex, f) for f in ("object", "viewer")]}
            questions += 1
        if d.get("accept"):
            kept = []
            for a in d["accept"]:
                try:
                    a = dict(a)
                    if "constraints" in a:
                        a["constraints"] = convert(a["constraints"], world, hint, lex)
                    if "alternatives" in a:
                        a["alternatives"] = [convert(x, world, hint, lex) for x in a["alternatives"]]
                    kept.append(a)
                except AmbiguousSideError:  # that reading is now a question: no longer an exit-0 variant
                    continue
            new["accept"] = kept
        if isinstance(d.get("lenient"), dict) and "constraints" in d["lenient"]:
            try:
                new["lenient"] = dict(d["lenient"], constraints=convert(d["lenient"]["constraints"], world, hint, lex))
            except AmbiguousSideError:
                new.pop("lenient")
        changed += 1
        record.append({"file": str(path.resolve().relative_to(Path(__file__).resolve().parent)), "id": d["id"],
                       "old": {k: d[k] for k in ("constraints", "alternatives", "accept") if k in d}})
        out.append(json.dumps(new))
    path.write_text("\n".join(out) + "\n")
    return changed, questions


def main(paths: list[str]) -> None:
    lex = load_lexicon()
    record: list = [json.loads(x) for x in RECORD.read_text().splitlines()] if RECORD.exists() else []
    total = 0
    for p in paths:
        n, q = relabel(Path(p), lex, record)
        total += n
        print(f"{p}: {n} answers changed ({q} now questions)")
    RECORD.write_text("".join(json.dumps(r) + "\n" for r in record))
    print(f"total {total} answers changed")


if __name__ == "__main__":
    main(sys.argv[1:])
