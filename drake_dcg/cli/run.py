"""`drake-dcg run`: ground (or read) a constraint set, plan it with Drake,
simulate and judge the motion, and write the requested records."""
from __future__ import annotations

import math
import sys

from drake_dcg.cli.common import (
    EXIT_OUTPUT_FAILED, RAW, CliError, add_grounding_options, check_output_path, load_scene, model_files,
    refuse_overwriting, say, scene_file, write_json, write_outputs)
from drake_dcg.jsonio import atomic_write_text
from drake_dcg.cli.language import QuestionAsked, ask_user, ground, print_grounding

MIN_REPLAN_S = 0.1  # replanning more often than this cannot keep up with a solve
RUN_OUTCOMES = {0: "done", 2: "refused", 3: "no admissible plan", 4: "the motion broke a constraint"}


def cmd_run(args) -> int:
    from drake_dcg.execution import run_constraints
    from drake_dcg.world import WorldModel

    check_output_path(args.json, "--json")
    check_output_path(args.html, "--html", (".html", ".htm"))
    check_output_path(args.plot, "--plot", (".png", ".pdf", ".svg"))
    refuse_overwriting({"--json": args.json, "--html": args.html, "--plot": args.plot},
                       {"scene file": scene_file(args.scene), "constraints file": args.constraints,
                        "model file": [] if args.constraints else model_files(args.model)})
    if args.html and args.no_sim:
        raise CliError("--html records the simulation: drop --no-sim (or --html)")
    if args.replan is not None and not (math.isfinite(args.replan) and args.replan >= MIN_REPLAN_S):
        raise CliError(f"--replan {args.replan}: the period must be at least {MIN_REPLAN_S} s")
    if args.constraints:
        scene = load_scene(args.scene, args.robot)
        world = WorldModel.from_scene(scene)
        constraints, out = _given_constraints(args, scene, world)
        alternatives = None
    else:
        if not args.instruction:
            raise CliError("run needs an INSTRUCTION, or --constraints FILE")
        try:
            scene, world, grounding = ground(args)
        except QuestionAsked as asked:
            return ask_user(args, asked, "run")
        print_grounding(args, grounding, world)
        out = grounding.to_json(world)
        constraints = [c for c, _ in grounding.constraints]
        alternatives = [[c for c, _ in alt] for alt in grounding.alternatives] or None
    replay: dict[str, str] = {}
    outcome = run_constraints(scene, constraints, simulate_motion=not args.no_sim,
                              html=(lambda meshcat: replay.update(html=_replay_html(meshcat, world, constraints, alternatives)))
                              if args.html else None,
                              replan_period=args.replan, alternatives=alternatives,
                              speed=float(out.get("speed", 1.0)),  # SPEC 9.4 "slowly"
                              grasp=getattr(args, "grasp", "friction"))
    out.update(outcome.to_json())
    if outcome.exit_code == 2:  # SPEC 9.8 refusals (not graspable, not a surface, ...): said even with -q
        print(f"drake-dcg run: error: {outcome.plan.message}", file=sys.stderr)
    if outcome.chosen is not None:  # SPEC 8.3: `constraints` is the executed alternative
        out["constraints"] = out["alternatives"][outcome.chosen]
        constraints = list(outcome.constraints)
    _report(args, out, outcome)
    failures = write_outputs([  # the record first: a plot or replay that fails must not cost it
        ("--json", args.json, lambda: write_json(out, args.json)),
        ("--plot", args.plot, lambda: _write_plot(args, scene, constraints, out, outcome, alternatives)),
        ("--html", args.html if "html" in replay else None, lambda: atomic_write_text(args.html, replay["html"])),
    ])
    if args.plot and not any(f.startswith("could not write --plot") for f in failures):
        say(args, f"plot written to {args.plot}")
    if "html" in replay and not any(f.startswith("could not write --html") for f in failures):
        say(args, f"replay written to {args.html}")
    for failure in failures:  # exit 5 (docs/cli.md); the run's own outcome said, never as the exit code
        print(f"drake-dcg run: error: {failure}; exit {EXIT_OUTPUT_FAILED} for the missing output (the run itself "
              f"finished: {RUN_OUTCOMES.get(outcome.exit_code, f'exit {outcome.exit_code}')})", file=sys.stderr)
    return EXIT_OUTPUT_FAILED if failures else outcome.exit_code


def _given_constraints(args, scene, world):
    """The set of a --constraints file (implicit collision constraints added) and the record
    `run` writes for it (no parse, probabilities 1.0)."""
    from drake_dcg.inference.result import SCHEMA_VERSION
    from drake_dcg.jsonio import loads, read_text
    from drake_dcg.symbols import (constraints_from_json, find_conflicts, parents_of, scene_objects_of,
                                   with_implicit_constraints)

    data = loads(read_text(args.constraints, CliError, "constraints file"), CliError, args.constraints)
    given = constraints_from_json(data, args.constraints)
    for i, c in enumerate(given):  # SPEC 9.8: an object parent must be in the scene too; floor, start are landmarks
        unknown = [n for n in scene_objects_of(c) if n not in scene.names]
        if unknown and unknown[0] == c.parent:
            raise CliError(f"{args.constraints}[{i}]: relation '{c.relation}' takes parent "
                           f"{' or '.join(parents_of(c.relation))} or an object of the scene, not '{c.parent}' "
                           f"(objects: {', '.join(scene.names)})")
        if unknown:
            raise CliError(f"{args.constraints}[{i}]: constraint names '{unknown[0]}', which is not in the scene "
                           f"(objects: {', '.join(scene.names)})")
    constraints = with_implicit_constraints(given, scene.names)
    out = {"schema_version": SCHEMA_VERSION, "instruction": args.instruction, "parse": None,
           "constraints": [dict(c.to_dict(), probability=1.0) for c in constraints],
           "parse_ms": None, "inference_ms": None,
           "conflicts": [[c.to_dict() for c in g] for g in find_conflicts(constraints)],
           "scene": world.to_dict()}
    say(args, f"constraints from {args.constraints} (implicit collision constraints added):")
    for c in constraints:
        say(args, f"  1.00  {c.describe()}")
    return constraints, out


DRIVE_NOTED_M = 0.3  # base travel worth explaining when the set does not say where the base ends


def _why_the_base_moved(outcome) -> str | None:
    """A reason, when a set that places the base nowhere ("face the chair", a gripper relation)
    still drove it: the user sees the robot leave and should know it was not asked to."""
    from drake_dcg.viz import has_base_goal

    recording = getattr(outcome, "recording", None)
    travelled = getattr(recording, "path_length_m", 0.0) if recording is not None else 0.0
    constraints = list(getattr(outcome, "constraints", None) or [])
    if travelled < DRIVE_NOTED_M or not constraints or has_base_goal(constraints):
        return None
    asked = sorted({c.describe() for c in constraints if c.window == "terminal" and not c.is_implicit_collision})
    return (f"note: the base drove {travelled:.2f} m although the set does not say where it ends "
            f"({'; '.join(asked) or 'no terminal constraint'}): the planner takes a goal pose where every "
            f"constraint holds without preferring the start; it does not minimise the distance driven "
            f"(a known limit)")


def _report(args, out, outcome) -> None:
    plan = out.get("plan", {})
    if plan.get("success"):
        say(args, f"plan: {plan.get('duration_s', 0):.2f} s motion, solved in {plan.get('solve_s', 0):.2f} s")
    else:
        say(args, f"no admissible plan: {plan.get('message', 'solver failed')}")
    for line in outcome.summary_lines(simulated=not args.no_sim):  # each alternative's outcome, replans, length
        say(args, line)
    why = _why_the_base_moved(outcome)
    if why:
        say(args, why)
    if "satisfied" in out and plan.get("success"):
        where = "simulated motion" if not args.no_sim else "planned motion"
        say(args, f"{where} satisfies every constraint: {'yes' if out['satisfied'] else 'NO'}")
        for line in getattr(outcome, "violations", []) or []:
            say(args, f"  broken: {line}")


def _write_plot(args, scene, constraints, out, outcome, alternatives) -> None:
    from drake_dcg.symbols import stages_of
    from drake_dcg.viz import plot_run, plot_stages

    if stages_of(constraints) >= 2 or outcome.alternatives is not None:  # regions numbered, others faint
        others = [cs for i, cs in enumerate(alternatives or []) if i != outcome.chosen]
        what = "goal regions numbered by stage" if stages_of(constraints) >= 2 else "goal region"
        what += ", other alternatives hatched" if others else ""
        title = (f'"{args.instruction}": ' if args.instruction else "") + what
        plot_stages(scene, constraints, out.get("trajectory"), args.plot, title=title, others=others)
        return
    title = f'"{args.instruction}"' if args.instruction else None  # the plot adds what its shading shows
    plot_run(scene, constraints, out.get("trajectory"), args.plot, title=title)


def _replay_html(meshcat, world, constraints, alternatives) -> str:
    """The replay as one HTML text, opening on a view of the robot and its goal (every
    alternative's: the one executed is known only after planning)."""
    from drake_dcg.viz import frame_scene

    frame_scene(meshcat, world, constraints, alternatives or ())
    return meshcat.StaticHtml()


def register(sub) -> None:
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
                              '4 the simulated motion broke a constraint,\n'
                              '  5 the run finished but an output file could not be written '
                              '(the others are written)\n\nfiles, outputs and the JSON record: docs/cli.md')
    p.add_argument("instruction", nargs="?", help="the instruction (optional with --constraints)")
    add_grounding_options(p)
    p.add_argument("--constraints", metavar="FILE", help="plan this JSON list of constraints instead of grounding")
    p.add_argument("--html", metavar="F", help="write a self-contained Meshcat replay")
    p.add_argument("--plot", metavar="F", help="write a top-down PNG: objects, goal region, trajectory")
    p.add_argument("--no-sim", action="store_true", help="plan only; judge the planned motion")
    p.add_argument("--replan", type=float, metavar="S", help="replan every S seconds during execution")
    p.add_argument("--grasp", choices=("friction", "weld"), default="friction",
                   help="pick and place (docs/semantics.md): hold by friction between the fingers (default), or weld "
                        "the held object to the gripper (a debugging option; the record says so)")
    p.set_defaults(func=cmd_run)
