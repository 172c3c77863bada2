"""Subcommands of `drake-dcg` beyond `scene`: parse, ground, run, eval, train,
corpus, experiment, bench, shell. Each `cmd_*` is thin: it calls the library
and prints; `cli.py` owns the parser skeleton and error-to-exit-code mapping.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

from drake_dcg import cli
from drake_dcg.cli import EXIT_BAD_INPUT, EXIT_OK, CliError, check_output_path, write_json

RAW = argparse.RawDescriptionHelpFormatter
MIN_REPLAN_S = 0.1  # replanning more often than this cannot keep up with a solve


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a whole number: {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {value}")
    return value


def _say(args, *lines) -> None:
    """Human-readable output: to stdout unless quiet or JSON goes to stdout."""
    if getattr(args, "quiet", False) or getattr(args, "json", None) == "-":
        return
    for line in lines:
        print(line)


def _load_model(folder: str | None):
    from drake_dcg.inference import load_model
    from drake_dcg.resources import default_model_dir

    path = Path(folder) if folder else default_model_dir()
    if not path.exists():
        raise CliError(f"model folder not found: {path}")
    return load_model(path)


# -- parse -------------------------------------------------------------------
def cmd_parse(args) -> int:
    import time

    from drake_dcg.language.parser import parse

    t0 = time.perf_counter()
    trees = parse(args.instruction, k=args.k)
    ms = (time.perf_counter() - t0) * 1e3
    for tree in trees:
        print(tree.bracketed())
    if args.verbose:
        print(f"# {len(trees)} parse(s) in {ms:.1f} ms", file=sys.stderr)
    return EXIT_OK


# -- ground ------------------------------------------------------------------
def _ground(args):
    from drake_dcg.world import WorldModel

    scene = cli._load_scene(args.scene)
    world = WorldModel.from_scene(scene)
    model = _load_model(args.model)
    grounding = model.ground(args.instruction, world)
    return scene, world, grounding


def _print_grounding(args, grounding, world) -> None:
    from drake_dcg.resources import default_model_dir

    model = getattr(args, "model", None) or f"{default_model_dir()} (shipped)"
    scene = getattr(args, "scene", None) or "default"
    _say(args, f"instruction: \"{grounding.instruction}\"; scene {scene}: {', '.join(world.names)}; "
               f"model {model}")
    _say(args, f"parse: {grounding.parse.bracketed() if grounding.parse is not None else '-'}")
    for line in _phrase_lines(grounding):
        _say(args, line)
    _say(args, "constraints:")
    for c, p in grounding.constraints:
        _say(args, f"  {p:5.2f}  {c.describe()}")
    for u in (getattr(grounding, "extra", None) or {}).get("uncertain", []):
        v = u["variable"]
        options = ", ".join(f"{name} {p:.2f}" for name, p in sorted(u["values"].items(), key=lambda kv: -kv[1]))
        _say(args, f"unsure: {v['relation']}({v['parent']}, {v['child']}, {v['window']}) in '{u['phrase']}': "
                   f"{options}; rephrase if this is not what you meant")
    if grounding.conflicts:
        _say(args, "conflicts (cannot hold together):")
        for group in grounding.conflicts:
            _say(args, "  " + " / ".join(c.describe() for c in group))
    _say(args, f"parse {grounding.parse_ms:.1f} ms, inference {grounding.inference_ms:.1f} ms")


def _phrase_lines(grounding) -> list[str]:
    """One line per grounded phrase: the factor graph's answer, bottom-up."""
    lines = []
    for pg in grounding.phrases:
        chosen = [(s, p) for s, p in pg.symbols]
        shown = ", ".join(f"{_symbol_text(s)} ({p:.2f})" for s, p in chosen) or "nothing"
        lines.append(f"  {pg.label:4s} '{pg.text}' -> {shown}")
    return (["groundings:"] + lines) if lines else []


def _symbol_text(symbol) -> str:
    if hasattr(symbol, "expression"):
        return f"{symbol.relation}({symbol.parent}, {symbol.child}, {symbol.window}, {symbol.expression})"
    if hasattr(symbol, "relation"):
        return f"{symbol.relation} {symbol.child}"
    return symbol.name


def cmd_ground(args) -> int:
    check_output_path(args.json, "--json")
    scene, world, grounding = _ground(args)
    _print_grounding(args, grounding, world)
    if args.json:
        write_json(grounding.to_json(world), args.json)
    return EXIT_OK


# -- run ---------------------------------------------------------------------
def cmd_run(args) -> int:
    from drake_dcg.execution import run_constraints
    from drake_dcg.inference.result import SCHEMA_VERSION
    from drake_dcg.jsonio import read_text
    from drake_dcg.symbols import constraints_from_json, find_conflicts, with_implicit_constraints
    from drake_dcg.world import WorldModel

    check_output_path(args.json, "--json")
    check_output_path(args.html, "--html", (".html", ".htm"))
    check_output_path(args.plot, "--plot", (".png", ".pdf", ".svg"))
    if args.html and args.no_sim:
        raise CliError("--html records the simulation: drop --no-sim (or --html)")
    if args.replan is not None and not (math.isfinite(args.replan) and args.replan >= MIN_REPLAN_S):
        raise CliError(f"--replan {args.replan}: the period must be at least {MIN_REPLAN_S} s")
    if args.constraints:
        scene = cli._load_scene(args.scene)
        world = WorldModel.from_scene(scene)
        try:
            data = json.loads(read_text(args.constraints, CliError, "constraints file"))
        except json.JSONDecodeError as e:
            raise CliError(f"{args.constraints}: not valid JSON ({e.msg} at line {e.lineno})") from None
        given = constraints_from_json(data, args.constraints)
        unknown = sorted({c.child for c in given} - set(scene.names))
        if unknown:
            raise CliError(f"{args.constraints}: constraint names '{unknown[0]}', which is not in the scene "
                           f"(objects: {', '.join(scene.names)})")
        constraints = with_implicit_constraints(given, scene.names)
        out = {"schema_version": SCHEMA_VERSION, "instruction": args.instruction, "parse": None,
               "constraints": [dict(c.to_dict(), probability=1.0) for c in constraints],
               "parse_ms": None, "inference_ms": None,
               "conflicts": [[c.to_dict() for c in g] for g in find_conflicts(constraints)],
               "scene": world.to_dict()}
        _say(args, f"constraints from {args.constraints} (implicit collision constraints added):")
        for c in constraints:
            _say(args, f"  1.00  {c.describe()}")
    else:
        if not args.instruction:
            raise CliError("run needs an INSTRUCTION, or --constraints FILE")
        scene, world, grounding = _ground(args)
        _print_grounding(args, grounding, world)
        out = grounding.to_json(world)
        constraints = [c for c, _ in grounding.constraints]
    outcome = run_constraints(scene, constraints, simulate_motion=not args.no_sim, html=args.html,
                              replan_period=args.replan)
    out.update(outcome.to_json())
    plan = out.get("plan", {})
    if plan.get("success"):
        _say(args, f"plan: {plan.get('duration_s', 0):.2f} s motion, solved in {plan.get('solve_s', 0):.2f} s")
    else:
        _say(args, f"no admissible plan: {plan.get('message', 'solver failed')}")
    if "satisfied" in out and plan.get("success"):
        where = "simulated motion" if not args.no_sim else "planned motion"
        _say(args, f"{where} satisfies every constraint: {'yes' if out['satisfied'] else 'NO'}")
        for line in getattr(outcome, "violations", []) or []:
            _say(args, f"  broken: {line}")
    if args.plot:
        from drake_dcg.viz import plot_run
        title = (f'"{args.instruction}": ' if args.instruction else "") + "goal region green, inadmissible grey"
        plot_run(scene, constraints, out.get("trajectory"), args.plot, title=title)
        _say(args, f"plot written to {args.plot}")
    if args.html and plan.get("success"):
        _say(args, f"replay written to {args.html}")
    if args.json:
        write_json(out, args.json)
    return outcome.exit_code


# -- eval --------------------------------------------------------------------
def cmd_eval(args) -> int:
    from drake_dcg.cases import load_cases
    from drake_dcg.inference.evaluate import evaluate

    check_output_path(args.json, "--json")
    cases = load_cases(args.cases)
    if not cases:
        raise CliError(f"{args.cases}: no cases in the file")
    model = _load_model(args.model)
    report = evaluate(model, cases)
    for case in report["cases"]:
        mark = "ok  " if case["correct"] else "FAIL"
        _say(args, f"{mark} {case['id']}" + (f"  ({case['error']})" if case.get("error") else ""))
    _say(args, f"accuracy {report['accuracy'] * 100:.1f} % ({report['correct']}/{report['n']})")
    if args.json:
        write_json(report, args.json)
    return EXIT_OK


SCENE_HELP = "scene YAML file or shipped scene name (default: the shipped default scene)"
MODEL_HELP = "model folder (default: the shipped model)"


def _add_grounding_options(p) -> None:
    """The options every grounding command shares: --scene, --model, --json, -q."""
    p.add_argument("--scene", help=SCENE_HELP)
    p.add_argument("--model", help=MODEL_HELP)
    p.add_argument("--json", metavar="F", help="write SPEC section 6 JSON to F ('-' for stdout)")
    p.add_argument("-q", "--quiet", action="store_true", help="print nothing but errors")


def _register_core(sub) -> None:

    p = sub.add_parser("parse", help="print the parse tree(s) of an instruction", formatter_class=RAW,
                       epilog='examples:\n  drake-dcg parse "go to the red box"\n'
                              '  drake-dcg parse "go to the box near the table" -k 3')
    p.add_argument("instruction", help='the instruction, in quotes ("go to the red box")')
    p.add_argument("-k", type=_positive_int, default=5, help="how many parses at most (default 5)")
    p.add_argument("-v", "--verbose", action="store_true", help="also print the parse time")
    p.set_defaults(func=cmd_parse)

    p = sub.add_parser("ground", help="parse and infer the constraint set (no planning)", formatter_class=RAW,
                       epilog='examples:\n  drake-dcg ground "move near the red box and the blue crate"\n'
                              '  drake-dcg ground "face the sink" --scene kitchen --json out.json\n'
                              '  drake-dcg ground "touch the red box" --json -')
    p.add_argument("instruction", help='the instruction, in quotes ("go to the red box")')
    _add_grounding_options(p)
    p.set_defaults(func=cmd_ground)

    p = sub.add_parser("run", help="ground, plan with Drake, simulate and check", formatter_class=RAW,
                       epilog='examples:\n  drake-dcg run "move near the red box and the blue crate"\n'
                              '  drake-dcg run "approach the blue box" --scene moving --html replay.html\n'
                              '  drake-dcg run --constraints my_set.json --no-sim --json -\n\n'
                              'a constraints file is a JSON list, e.g.\n'
                              '  [{"relation": "proximity", "parent": "base", "child": "red_box",\n'
                              '    "window": "terminal", "expression": "active"}]\n'
                              '("window" defaults to terminal, "expression" to active; the implicit\n'
                              'collision constraints are added where missing)\n\n'
                              'exit codes: 0 done, 2 bad input, 3 no admissible plan, '
                              '4 the simulated motion broke a constraint')
    p.add_argument("instruction", nargs="?", help="the instruction (optional with --constraints)")
    _add_grounding_options(p)
    p.add_argument("--constraints", metavar="FILE", help="plan this JSON list of constraints instead of grounding")
    p.add_argument("--html", metavar="F", help="write a self-contained Meshcat replay")
    p.add_argument("--plot", metavar="F", help="write a top-down PNG: objects, goal region, trajectory")
    p.add_argument("--no-sim", action="store_true", help="plan only; judge the planned motion")
    p.add_argument("--replan", type=float, metavar="S", help="replan every S seconds during execution")
    p.set_defaults(func=cmd_run)

    p = sub.add_parser("eval", help="exact-set accuracy on a cases file (SPEC section 7)", formatter_class=RAW,
                       epilog="examples:\n  drake-dcg eval cases.jsonl\n  drake-dcg eval cases.jsonl --json report.json")
    p.add_argument("cases", help="a SPEC section 7 JSON Lines file (id, scene, instruction, constraints)")
    p.add_argument("--model", help=MODEL_HELP)
    p.add_argument("--json", metavar="F", help="write the report as JSON ('-' for stdout)")
    p.add_argument("-q", "--quiet", action="store_true")
    p.set_defaults(func=cmd_eval)


# -- shell -------------------------------------------------------------------
SHELL_HELP = """\
Type an instruction to ground it. Commands:
  :run          plan, simulate and execute the last grounded instruction
  :auto on|off  execute every instruction right after grounding it
  :scene        what the robot sees now
  :history      the instructions so far
  :help         this text
  :quit         leave (also Ctrl-D)"""


def _advance_scene(scene, trajectory: dict):
    """The scene at the end of an executed motion: robot and objects where they ended."""
    from dataclasses import replace

    if not trajectory or not trajectory.get("base"):
        return scene
    objects = []
    for o in scene.objects:
        poses = (trajectory.get("objects") or {}).get(o.name)
        objects.append(replace(o, pose=tuple(poses[-1])) if poses else o)
    return replace(scene, robot_pose=tuple(trajectory["base"][-1]), objects=tuple(objects))


def cmd_shell(args) -> int:
    from drake_dcg.world import WorldModel

    bad_input = cli._bad_input_types()
    scene = cli._load_scene(args.scene)
    model = _load_model(args.model)
    history: list[str] = []
    last = None
    auto = args.execute
    interactive = sys.stdin.isatty()
    if interactive:
        try:
            import readline  # noqa: F401 - arrow keys recall earlier lines in input()
        except ImportError:  # pragma: no cover - not on every platform
            pass
    print(f"drake-dcg shell on {scene.source} ({len(scene.objects)} objects). :help for commands.")
    while True:
        if interactive:
            try:
                line = input("dcg> ")
            except EOFError:
                break
        else:
            line = sys.stdin.readline()
            if not line:
                break
        line = line.strip()
        if not line:
            continue
        if line in (":quit", ":q", ":exit"):
            break
        if line == ":help":
            print(SHELL_HELP)
            continue
        if line == ":history":
            for i, h in enumerate(history, 1):
                print(f"{i:3d}  {h}")
            continue
        if line == ":scene":
            _print_scene(scene)
            continue
        if line.startswith(":auto"):
            choice = line[len(":auto"):].strip()
            if choice not in ("on", "off"):
                print("say :auto on or :auto off")
                continue
            auto = choice == "on"
            print(f"auto-execute {auto and 'on' or 'off'}")
            continue
        try:
            if line == ":run":
                if last is None:
                    print("nothing grounded yet: type an instruction first")
                    continue
                scene = _execute(scene, last)
                continue
            if line.startswith(":"):
                print(f"unknown command {line}; :help lists them")
                continue
            history.append(line)
            world = WorldModel.from_scene(scene)
            grounding = model.ground(line, world)
            _print_grounding(argparse.Namespace(quiet=False, json=None), grounding, world)
            last = [c for c, _ in grounding.constraints]
            if auto:
                scene = _execute(scene, last)
        except bad_input as e:
            print(f"error: {e}")
    return EXIT_OK


def _print_scene(scene) -> None:
    from drake_dcg.world import WorldModel

    world = WorldModel.from_scene(scene)
    x, y, yaw = scene.robot_pose
    print(f"robot at ({x:.2f}, {y:.2f}) yaw {yaw:.2f}")
    for o in scene.objects:
        print(f"  {o.name:16s} at ({o.pose[0]:.2f}, {o.pose[1]:.2f}), {world.distance_from_robot(o.name):.2f} m away")


def _execute(scene, constraints):
    from drake_dcg.execution import run_constraints

    outcome = run_constraints(scene, constraints, simulate_motion=True)
    result = outcome.to_json()
    plan = result.get("plan", {})
    if not plan.get("success"):
        print(f"no admissible plan: {plan.get('message', 'solver failed')}")
        return scene
    print(f"executed: {plan.get('duration_s', 0):.2f} s motion; every constraint satisfied: "
          f"{'yes' if result.get('satisfied') else 'NO'}")
    return _advance_scene(scene, result.get("trajectory"))


def _register_shell(sub) -> None:
    p = sub.add_parser("shell", help="interactive: type instructions, see groundings, execute them",
                       formatter_class=RAW,
                       epilog="examples:\n  drake-dcg shell\n  drake-dcg shell --scene kitchen --execute\n"
                              "  printf 'go to the red box\\n:run\\n' | drake-dcg shell")
    p.add_argument("--scene", help="scene YAML file or shipped scene name")
    p.add_argument("--model", help="model folder (default: the shipped model)")
    p.add_argument("--execute", action="store_true", help="execute each instruction from the current state")
    p.set_defaults(func=cmd_shell)


# -- corpus, train, experiment, bench --------------------------------------
def cmd_corpus(args) -> int:
    from drake_dcg.corpus import corpus_stats, generate, read_jsonl

    check_output_path(args.out, "--out")
    out = Path(args.out)
    path = generate(args.name, out, seed=args.seed, workers=args.workers, plan=args.plan, n=args.scenes,
                    progress=not args.quiet)
    records = read_jsonl(path, validate=False)
    stats = corpus_stats(records)
    _say(args, f"corpus {args.name}: {len(records)} examples written to {path}")
    if args.verbose:
        _say(args, json.dumps(stats, indent=2))
    return EXIT_OK


def _check_output_folder(dest: str, what: str) -> None:
    path = Path(dest)
    if path.exists() and not path.is_dir():
        raise CliError(f"{what} {dest}: is a file, not a folder")
    check_output_path(str(path / "x"), what)


def cmd_train(args) -> int:
    from drake_dcg.corpus import train

    _check_output_folder(args.out, "--out")
    if args.corpus is None:  # the shipped default, from its seed: corpus B -> DCG
        from drake_dcg.corpus.training import build_default_model

        if args.kind != "dcg" or args.exclude_robot:
            raise CliError("without a CORPUS, train rebuilds the default DCG model: drop --kind/--exclude-robot")
        build_default_model(args.out, corpus_out=args.corpus_out, seed=args.seed, workers=args.workers,
                            dev_cases=args.dev_cases, progress=not args.quiet)
    else:
        if not Path(args.corpus).exists():
            raise CliError(f"{args.corpus}: corpus file not found")
        train(args.corpus, args.out, kind=args.kind, seed=args.seed, exclude_robot=args.exclude_robot,
              dev_cases=args.dev_cases, progress=not args.quiet)
    info_path = Path(args.out) / "training.json"
    info = json.loads(info_path.read_text()) if info_path.exists() else {}
    _say(args, f"{args.kind} model written to {args.out}")
    if "held_out" in info:
        h = info["held_out"]
        _say(args, f"held-out accuracy {h['accuracy'] * 100:.1f} % ({h['correct']}/{h['n']})")
    if "dev_cases" in info:
        d = info["dev_cases"]
        _say(args, f"dev-case accuracy {d['accuracy'] * 100:.1f} % ({d['correct']}/{d['n']})")
    return EXIT_OK


def cmd_experiment(args) -> int:
    from drake_dcg.experiments import run

    _check_output_folder(args.out, "--out")
    md = run(args.name, args.out, quick=args.quick)
    _say(args, md.read_text(encoding="utf-8"))
    _say(args, f"written to {md}")
    return EXIT_OK


def cmd_bench(args) -> int:
    import importlib

    module = importlib.import_module(f"drake_dcg.benchmarks.{args.name}")
    return int(module.main(args.rest) or 0)


def _register_workflow(sub) -> None:
    p = sub.add_parser("corpus", help="generate a training corpus (seeded, reproducible)", formatter_class=RAW,
                       epilog="examples:\n  drake-dcg corpus generate B --out corpus_b.jsonl --workers 2\n"
                              "  drake-dcg corpus generate A --out corpus_a.jsonl --seed 3")
    csub = p.add_subparsers(dest="corpus_command", metavar="ACTION", required=True)
    g = csub.add_parser("generate", help="write corpus A (the paper's 384 examples) or B (>= 2000, wider)")
    g.add_argument("name", choices=["A", "B"], help="A: 8 templates x 16 scenes x 3 instructions; B: wider language")
    g.add_argument("--out", required=True, help="JSON Lines file to write (atomically)")
    g.add_argument("--seed", type=int, default=0, help="corpus seed (default 0); each item derives its own")
    g.add_argument("--workers", type=int, default=1, help="worker processes (default 1)")
    g.add_argument("--scenes", type=int, help="generate only this many scenes (for quick tries)")
    g.add_argument("--plan", action="store_true", help="also plan every set; drop and log unplannable ones")
    g.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    g.add_argument("-v", "--verbose", action="store_true", help="print corpus statistics")
    g.set_defaults(func=cmd_corpus)

    p = sub.add_parser("train", help="fit a grounding model on a corpus and save it", formatter_class=RAW,
                       epilog="examples:\n  drake-dcg train --out models/default     "
                              "# rebuild the shipped model from seed 0\n"
                              "  drake-dcg train corpus_b.jsonl --out models/mine\n"
                              "  drake-dcg train corpus_a.jsonl --kind hybrid --out /tmp/hybrid\n"
                              "  drake-dcg ground \"go to the red box\" --model models/mine")
    p.add_argument("corpus", nargs="?", help="a corpus JSON Lines file (drake-dcg corpus generate); "
                                              "without it, generate corpus B from --seed and train the default")
    p.add_argument("--corpus-out", help="where the generated corpus goes (without CORPUS)")
    p.add_argument("--workers", type=int, default=2, help="corpus generation workers (without CORPUS)")
    p.add_argument("--out", required=True, help="model folder to write (JSON + npz with metadata)")
    p.add_argument("--kind", default="dcg", choices=["dcg", "hybrid", "g3"], help="model kind (default dcg)")
    p.add_argument("--seed", type=int, default=0, help="seed of the corpus and the train/test split (default 0)")
    p.add_argument("--exclude-robot", help="leave this robot's examples out (the transfer experiment)")
    p.add_argument("--dev-cases", help="also report accuracy on this SPEC section 7 cases file")
    p.add_argument("-q", "--quiet", action="store_true")
    p.set_defaults(func=cmd_train)

    p = sub.add_parser("experiment", help="reproduce one of the paper's experiments", formatter_class=RAW,
                       epilog="experiments: accuracy, runtime, evaluations, conjunction, transfer, dynamic, all\n\n"
                              "examples:\n  drake-dcg experiment evaluations --out /tmp/exp\n"
                              "  drake-dcg experiment all --out docs")
    p.add_argument("name", help="experiment name, or all")
    p.add_argument("--out", required=True, help="folder for the markdown table, JSON figures and PNG plots")
    p.add_argument("--quick", action="store_true", help="small sizes, for a smoke run")
    p.add_argument("-q", "--quiet", action="store_true")
    p.set_defaults(func=cmd_experiment)

    p = sub.add_parser("bench", help="speed benchmarks (figures as ratios to a baseline of the same run)",
                       formatter_class=RAW,
                       epilog="benchmarks: inference, planning, parse, build\n\n"
                              "examples:\n  drake-dcg bench inference\n  drake-dcg bench planning")
    p.add_argument("name", choices=["inference", "planning", "parse", "build"])
    p.add_argument("rest", nargs=argparse.REMAINDER, help="options passed to the benchmark")
    p.set_defaults(func=cmd_bench)


def register(sub) -> None:
    """Add every subcommand of this module to the `drake-dcg` parser."""
    for add in (_register_core, _register_workflow, _register_shell):
        add(sub)
