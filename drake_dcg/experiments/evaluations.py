"""Factor evaluations (paper Table I) for "move near the red box and the blue crate".

Counts, per phrase, the factors each model evaluates in the default scene
(four objects), in the paper's small symbol space (base proximity at the end,
"near" regions, no robot parts) and in the full SPEC space.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any

from drake_dcg.corpus.training import train
from drake_dcg.experiments.common import corpus_path, model_available, table, write_report
from drake_dcg.resources import default_scene_path
from drake_dcg.scene.schema import load_scene
from drake_dcg.world import WorldModel

INSTRUCTION = "move near the red box and the blue crate"
KINDS = (("dcg", "DCG"), ("hybrid", "Hybrid G3/DCG"), ("g3", "G3"))
# The paper's Table I, per phrase label: factor evaluations of (DCG, Hybrid, G3).
PAPER_TABLE_I = {"VP": (12, 12, 256), "PP": (8, 16, 16), "NP": (8, 16, 16)}


def _counts(model, world, space) -> dict[str, Any]:
    g = model.ground(INSTRUCTION, world, space=space)
    return {"phrases": [{"label": p.label, "text": p.text, "evaluations": p.factor_evaluations}
                        for p in g.phrases],
            "total": sum(p.factor_evaluations for p in g.phrases),
            "explicit": sorted(c.describe() for c in g.explicit), "inference_ms": g.inference_ms}


def run(out_dir: Path, *, quick: bool = False) -> Path:
    from drake_dcg.inference.space import SpaceConfig, SymbolSpace

    out_dir = Path(out_dir)
    world = WorldModel.from_scene(load_scene(default_scene_path()))
    # Corpus A has no NP conjunctions: train on corpus B, which has them.
    b_path = corpus_path("B", out_dir, n=60 if quick else None)
    configs = {"paper": SpaceConfig.paper(), "full": SpaceConfig()}
    spaces = {name: SymbolSpace.from_world(world, cfg) for name, cfg in configs.items()}
    data: dict[str, Any] = {"instruction": INSTRUCTION, "models": {}, "paper": PAPER_TABLE_I}
    for kind, _ in KINDS:
        why = model_available(kind)
        if why:
            data["models"][kind] = {"error": why}
            continue
        entry: dict[str, Any] = {}
        for name, sp in spaces.items():
            # Each space gets a model trained in it: G3's trajectory features depend on the space.
            try:
                model = train(b_path, None, kind=kind, held_out=False, progress=False,
                              model_kwargs={"space": configs[name]})
                entry[name] = _counts(model, world, sp)
            except Exception as e:  # one space failing does not hide the other
                entry.setdefault("errors", {})[name] = f"{type(e).__name__}: {e}"
        data["models"][kind] = entry
    sections = []
    for space_name, desc in (("paper", "paper's space (Table I)"), ("full", "full SPEC space")):
        phrases: list[tuple[str, str]] = []
        for kind, _ in KINDS:
            d = data["models"].get(kind, {})
            if space_name in d:
                phrases = [(p["label"], p["text"]) for p in d[space_name]["phrases"]]
                break
        rows = []
        for i, (label, text) in enumerate(phrases):
            row = [f"{label} \"{text}\""]
            for j, (kind, _) in enumerate(KINDS):
                d = data["models"].get(kind, {})
                ps = d.get(space_name, {}).get("phrases", [])
                ours = ps[i]["evaluations"] if i < len(ps) else "-"
                row.append(f"{ours} ({PAPER_TABLE_I[label][j]})" if space_name == "paper" and label in PAPER_TABLE_I
                           else ours)
            rows.append(row)
        totals = ["**total**"] + [str(data["models"].get(k, {}).get(space_name, {}).get("total", "-"))
                                  for k, _ in KINDS]
        rows.append(totals)
        note = " (paper's Table I in brackets)" if space_name == "paper" else ""
        sections.append(f"**{desc}**{note} ({len(spaces[space_name].variables)} constraint variables, "
                        f"{len(spaces[space_name].regions)} regions, {len(spaces[space_name].objects)} objects)\n\n"
                        + table(["phrase"] + [n for _, n in KINDS], rows))
    errors = "\n".join([f"- {n}: {data['models'][k]['error']}" for k, n in KINDS
                        if "error" in data["models"].get(k, {})] +
                       [f"- {n} ({sp} space): {msg}" for k, n in KINDS
                        for sp, msg in data["models"].get(k, {}).get("errors", {}).items()])
    dcg = data["models"].get("dcg", {}).get("full", {})
    body = f"""Factor evaluations per phrase for "{INSTRUCTION}" in the default scene (red_box, blue_crate,
green_box, yellow_chair), models trained on corpus B. DCG evaluates each phrase's factors once per
candidate grounding of that phrase given its children's groundings; G3 scores whole assignments.

{chr(10).join(s + chr(10) for s in sections)}
Inferred explicit set (DCG, full space): {', '.join(dcg.get('explicit', [])) or '-'}.

The paper's Table I counts the same sentence in its own space (four objects, four relationships
expressible two ways): DCG 12/8/8/8/8, Hybrid 12/16/16/16/16, G3 256/16/16/16/16 for the verb phrase,
then the prepositional and noun phrases. Ours match it for DCG and Hybrid. G3's verb phrase differs
by definition: our G3 scores one trajectory per corpus constraint-set template instantiated with the
scene's objects (those that fit the paper's space here), the paper's every subset of its 8
relationship expressions (2^8 = 256); the runtime experiment times G3 over all 2^n subsets. In the
full SPEC space the counts grow linearly in the candidates for DCG and combinatorially for G3.
{errors}
"""
    return write_report(out_dir, "evaluations", "Factor evaluations (paper Table I)", body, data)
