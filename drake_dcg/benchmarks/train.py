"""How long training takes, aligned and from sets alone (not a test).

Generates corpus B (seed 0, 2,288 examples; or --corpus FILE) and trains the
DCG twice in the same run on all of it: once on the phrase annotations
(aligned) and once with every annotation and parse tree removed (sets alone,
hard EM: drake_dcg.inference.latent). Prints each one's fit, wall and CPU time
(the process's, which a busy shared machine does not inflate), the ratios
sets-alone / aligned (comparable across machines) and the EM iterations;
accuracy is `experiment unaligned`'s job. The target (issue 12) is sets alone
under 10 minutes on 2 cores at this size.

    drake-dcg bench train [--corpus FILE] [--scenes N] [--json FILE]
"""
from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path

TARGET_S = 600.0


def measure(corpus: Path, progress: bool = False) -> dict:
    from drake_dcg.corpus.training import train

    out = {}
    for name, sets_alone in (("aligned", False), ("sets_alone", True)):
        t, cpu = time.perf_counter(), time.process_time()
        # sets alone: cases no grounding of their parse explains are counted, not fatal (a benchmark)
        model = train(corpus, None, split="all", held_out=False, sets_alone=sets_alone, progress=progress,
                      skip_unexplained=sets_alone)
        wall, cpu = time.perf_counter() - t, time.process_time() - cpu
        info = model.training_info_
        out[name] = {"wall_s": round(wall, 2), "cpu_s": round(cpu, 2), "fit_s": info["fit_s"], "n_train": info["n_train"],
                     "em_iterations": info["training"].get("em_iterations", 0),
                     "unexplained": info["training"].get("unexplained", 0)}
    out["ratio_fit"] = round(out["sets_alone"]["fit_s"] / max(out["aligned"]["fit_s"], 1e-9), 2)
    out["ratio_cpu"] = round(out["sets_alone"]["cpu_s"] / max(out["aligned"]["cpu_s"], 1e-9), 2)
    out["target_s"] = TARGET_S
    out["within_target"] = out["sets_alone"]["wall_s"] < TARGET_S
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="drake-dcg bench train", description=__doc__.splitlines()[0])
    ap.add_argument("--corpus", help="a corpus file (default: generate corpus B, seed 0, in a temporary folder)")
    ap.add_argument("--scenes", type=int, help="generate only this many scenes (quick tries)")
    ap.add_argument("--workers", type=int, default=2, help="corpus generation workers (default 2)")
    ap.add_argument("--json", help="also write the figures to this JSON file")
    ap.add_argument("--progress", action="store_true", help="progress bars while training")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        if args.corpus:
            corpus = Path(args.corpus)
        else:
            from drake_dcg.corpus.generator import generate

            t = time.perf_counter()
            corpus = generate("B", Path(tmp) / "corpus_b.jsonl", seed=0, workers=args.workers, n=args.scenes,
                              progress=args.progress)
            print(f"corpus B generated in {time.perf_counter() - t:.1f} s")
        res = measure(corpus, args.progress)
    a, s = res["aligned"], res["sets_alone"]
    print(f"{'training':<12}{'examples':>9}{'fit s':>9}{'wall s':>9}{'CPU s':>9}{'EM iters':>10}{'unexplained':>13}")
    for name, r in (("aligned", a), ("sets alone", s)):
        print(f"{name:<12}{r['n_train']:>9}{r['fit_s']:>9.1f}{r['wall_s']:>9.1f}{r['cpu_s']:>9.1f}"
              f"{r['em_iterations']:>10}{r['unexplained']:>13}")
    print(f"sets alone / aligned: {res['ratio_fit']:.1f}x fit time, {res['ratio_cpu']:.1f}x CPU time (CPU time "
          f"does not count waiting for a busy machine); sets alone under {TARGET_S / 60:.0f} min: "
          f"{'yes' if res['within_target'] else 'NO'}")
    if args.json:
        from drake_dcg.jsonio import atomic_write_text

        atomic_write_text(Path(args.json), json.dumps(res, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
