"""`drake-dcg corpus`, `train`, `experiment`, `bench`: the offline workflow
that makes corpora and models and measures them."""
from __future__ import annotations

import argparse
import json
from pathlib import Path

from drake_dcg.cli.common import (
    EXIT_OK, RAW, CliError, add_scale_options, check_output_folder, check_output_path, missing_folder, positive_int,
    refuse_overwriting, say, say_created, scale_options)


# -- corpus ------------------------------------------------------------------
def cmd_corpus(args) -> int:
    from drake_dcg.corpus import corpus_stats, generate, read_jsonl

    check_output_path(args.out, "--out")
    refuse_overwriting({"--out": args.out}, {})
    out = Path(args.out)
    folder = missing_folder(args.out)  # created by the writer, and said
    path = generate(args.name, out, seed=args.seed, plan=args.plan, n=args.scenes, progress=not args.quiet,
                    **scale_options(args))
    say_created("--out", args.out, folder)
    records = read_jsonl(path, validate=False)
    stats = corpus_stats(records)
    say(args, f"corpus {args.name}: {len(records)} examples written to {path}")
    if args.verbose:
        say(args, json.dumps(stats, indent=2))
    return EXIT_OK


def register_corpus(sub) -> None:
    p = sub.add_parser("corpus", help="generate a training corpus (seeded, reproducible)", formatter_class=RAW,
                       epilog="examples:\n  drake-dcg corpus generate B --out corpus_b.jsonl --workers 2\n"
                              "  drake-dcg corpus generate A --out corpus_a.jsonl --seed 3\n"
                              "  drake-dcg corpus generate C --out corpus_c.jsonl --scenes 20\n"
                              "  drake-dcg corpus generate B --out corpus_b.jsonl --plan --ray auto")
    csub = p.add_subparsers(dest="corpus_command", metavar="ACTION", required=True)
    g = csub.add_parser("generate", help="write corpus A (the paper's 384 examples), B (>= 2000, wider) or C "
                                         "(picking up and placing)")
    g.add_argument("name", choices=["A", "B", "C"], help="A: 8 templates x 16 scenes x 3 instructions; B: wider "
                                                         "language; C: picking up, putting, bringing and refusals")
    g.add_argument("--out", required=True, help="JSON Lines file to write (atomically)")
    g.add_argument("--seed", type=int, default=0, help="corpus seed (default 0); each item derives its own")
    add_scale_options(g)
    g.add_argument("--scenes", type=int, help="generate only this many scenes (for quick tries)")
    g.add_argument("--plan", action="store_true", help="also plan every set; drop and log unplannable ones")
    g.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    g.add_argument("-v", "--verbose", action="store_true", help="print corpus statistics")
    g.set_defaults(func=cmd_corpus)


# -- train -------------------------------------------------------------------
def cmd_train(args) -> int:
    from drake_dcg.corpus import train
    from drake_dcg.corpus.training import TRAINING_FILE
    from drake_dcg.factors import METADATA_FILE, WEIGHTS_FILE

    check_output_folder(args.out, "--out")
    check_output_path(args.corpus_out, "--corpus-out")
    written = {f"--out ({name})": str(Path(args.out) / name) for name in (METADATA_FILE, WEIGHTS_FILE, TRAINING_FILE)}
    refuse_overwriting({"--corpus-out": args.corpus_out, **written},
                       {"corpus file": args.corpus, "cases file": args.dev_cases})
    if args.corpus is None:  # the shipped default, from its seed: corpora A + B + C -> DCG
        from drake_dcg.corpus.training import build_default_model

        if args.kind != "dcg" or args.exclude_robot:
            raise CliError("without a CORPUS, train rebuilds the default DCG model: drop --kind/--exclude-robot")
        build_default_model(args.out, corpus_out=args.corpus_out, seed=args.seed, workers=args.workers,
                            dev_cases=args.dev_cases, progress=not args.quiet, log=_stderr_unless(args))
    else:
        if not Path(args.corpus).exists():
            raise CliError(f"{args.corpus}: corpus file not found")
        train(args.corpus, args.out, kind=args.kind, seed=args.seed, exclude_robot=args.exclude_robot,
              dev_cases=args.dev_cases, progress=not args.quiet, skip_unexplained=args.skip_unexplained,
              sets_alone=args.sets_alone, em_iterations=args.em_iterations, log=_stderr_unless(args))
    info_path = Path(args.out) / "training.json"
    info = json.loads(info_path.read_text()) if info_path.exists() else {}
    say(args, f"{args.kind} model written to {args.out}")
    t = info.get("training") or {}
    if t.get("unaligned"):
        say(args, f"learned from sets alone: {t['unaligned']} case(s), {t['aligned']} annotated; "
                  f"{t['em_iterations']} EM iteration(s), objective {t['objective']:.2f}"
                  + (f"; {t['unexplained']} unexplained case(s) left out" if t.get("unexplained") else ""))
    if "held_out" in info:
        h = info["held_out"]
        say(args, f"held-out accuracy {h['accuracy'] * 100:.1f} % ({h['correct']}/{h['n']})")
    if "dev_cases" in info:
        d = info["dev_cases"]
        say(args, f"dev-case accuracy {d['accuracy'] * 100:.1f} % ({d['correct']}/{d['n']})")
    return EXIT_OK


def register_train(sub) -> None:
    p = sub.add_parser("train", help="fit a grounding model on a corpus and save it", formatter_class=RAW,
                       epilog="examples:\n  drake-dcg train --out models/default     "
                              "# rebuild the shipped model from seed 0\n"
                              "  drake-dcg train corpus_b.jsonl --out models/mine\n"
                              "  drake-dcg train corpus_a.jsonl --kind hybrid --out /tmp/hybrid\n"
                              "  drake-dcg train my_cases.jsonl --out models/mine   # plain cases: sets alone\n"
                              "  drake-dcg ground \"go to the red box\" --model models/mine")
    p.add_argument("corpus", nargs="?", help="a corpus JSON Lines file (drake-dcg corpus generate) or a cases file "
                                              "(lines without 'phrases' are learned from their sets alone); "
                                              "without it, generate corpora A, B and C from --seed and train the default")
    p.add_argument("--skip-unexplained", action="store_true",
                   help="leave out cases whose set no grounding of their parse gives (default: refuse, naming them)")
    p.add_argument("--sets-alone", action="store_true",
                   help="ignore every phrase annotation and parse tree: learn from the sets only")
    p.add_argument("--em-iterations", type=positive_int, default=8,
                   help="most EM iterations for lines without annotations (default 8; stops when nothing changes)")
    p.add_argument("--corpus-out", help="where the generated corpus goes (without CORPUS)")
    p.add_argument("--workers", type=int, default=2, help="corpus generation workers (without CORPUS)")
    p.add_argument("--out", required=True, help="model folder to write (JSON + npz with metadata)")
    p.add_argument("--kind", default="dcg", choices=["dcg", "hybrid", "g3"], help="model kind (default dcg)")
    p.add_argument("--seed", type=int, default=0, help="seed of the corpus and the train/test split (default 0)")
    p.add_argument("--exclude-robot", help="leave this robot's examples out (the transfer experiment)")
    p.add_argument("--dev-cases", help="also report accuracy on this cases file (format: docs/cli.md)")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress bars and no warnings")
    p.set_defaults(func=cmd_train)


def _stderr_unless(args):
    """Training notes and warnings go to stderr (stdout stays the summary), none with --quiet."""
    import sys

    if getattr(args, "quiet", False):
        return None
    return lambda line: print(line, file=sys.stderr)


# -- experiment --------------------------------------------------------------
def cmd_experiment(args) -> int:
    from drake_dcg.experiments import run

    check_output_folder(args.out, "--out")
    md = run(args.name, args.out, quick=args.quick, **scale_options(args))
    say(args, md.read_text(encoding="utf-8"))
    say(args, f"written to {md}")
    return EXIT_OK


# The names of drake_dcg.experiments.REGISTRY, in its order (written out: --help imports no experiment).
EXPERIMENTS = ("corpora, accuracy, runtime, evaluations, conjunction, transfer, dynamic, sequences,\n"
               "  endtoend, unaligned, coverage, unions, pickplace")


def register_experiment(sub) -> None:
    p = sub.add_parser("experiment", help="reproduce one of the paper's experiments", formatter_class=RAW,
                       epilog=f"experiments: {EXPERIMENTS}, all\n\n"
                              "examples:\n  drake-dcg experiment evaluations --out /tmp/exp\n"
                              "  drake-dcg experiment all --out docs")
    p.add_argument("name", help="experiment name, or all")
    p.add_argument("--out", required=True, help="folder for the markdown table, JSON figures and PNG plots")
    p.add_argument("--quick", action="store_true", help="small sizes, for a smoke run")
    p.add_argument("-q", "--quiet", action="store_true")
    add_scale_options(p, default_workers=2)
    p.set_defaults(func=cmd_experiment)


# -- bench -------------------------------------------------------------------
BENCHMARKS = ["inference", "planning", "parse", "build", "eval", "train", "startup", "scale", "pruning", "simspeed"]


def cmd_bench(args) -> int:
    import importlib

    import sys

    module = importlib.import_module(f"drake_dcg.benchmarks.{args.name}")
    # argparse names a parser after sys.argv[0]: "usage: drake-dcg bench inference", not "drake-dcg"
    argv0, sys.argv[0] = sys.argv[0], f"drake-dcg bench {args.name}"
    try:
        return int(module.main(args.rest) or 0)
    finally:
        sys.argv[0] = argv0


def register_bench(sub) -> None:
    p = sub.add_parser("bench", help="speed benchmarks (figures as ratios to a baseline of the same run)",
                       formatter_class=RAW,
                       epilog=f"benchmarks: {', '.join(BENCHMARKS)}\n\n"
                              "examples:\n  drake-dcg bench inference\n  drake-dcg bench planning")
    p.add_argument("name", choices=BENCHMARKS)
    p.add_argument("rest", nargs=argparse.REMAINDER, help="options passed to the benchmark")
    p.set_defaults(func=cmd_bench)


def register(sub) -> None:
    for add in (register_corpus, register_train, register_experiment, register_bench):
        add(sub)
