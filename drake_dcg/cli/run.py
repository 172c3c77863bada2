"""`drake-dcg run`: ground (or read) a constraint set, plan it with Drake,
simulate and judge the motion, and write the requested records."""
from __future__ import annotations

import json
import math

from drake_dcg.cli.common import RAW, CliError, add_grounding_options, check_output_path, load_scene, say, write_json
from drake_dcg.cli.language import ground, print_grounding

MIN_REPLAN_S = 0.1  # replanning more often than this cannot keep up with a solve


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
        scene = load_scene(args.scene)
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
        say(args, f"constraints from {args.constraints} (implicit collision constraints added):")
        for c in constraints:
            say(args, f"  1.00  {c.describe()}")
    else:
        if not args.instruction:
            raise CliError("run needs an INSTRUCTION, or --constraints FILE")
        scene, world, grounding = ground(args)
        print_grounding(args, grounding, world)
        out = grounding.to_json(world)
        constraints = [c for c, _ in grounding.constraints]
    outcome = run_constraints(scene, constraints, simulate_motion=not args.no_sim, html=args.html,
                              replan_period=args.replan)
    out.update(outcome.to_json())
    plan = out.get("plan", {})
    if plan.get("success"):
        say(args, f"plan: {plan.get('duration_s', 0):.2f} s motion, solved in {plan.get('solve_s', 0):.2f} s")
    else:
        say(args, f"no admissible plan: {plan.get('message', 'solver failed')}")
    if "satisfied" in out and plan.get("success"):
        where = "simulated motion" if not args.no_sim else "planned motion"
        say(args, f"{where} satisfies every constraint: {'yes' if out['satisfied'] else 'NO'}")
        for line in getattr(outcome, "violations", []) or []:
            say(args, f"  broken: {line}")
    if args.plot:
        from drake_dcg.viz import plot_run
        title = (f'"{args.instruction}": ' if args.instruction else "") + "goal region green, inadmissible grey"
        plot_run(scene, constraints, out.get("trajectory"), args.plot, title=title)
        say(args, f"plot written to {args.plot}")
    if args.html and plan.get("success"):
        say(args, f"replay written to {args.html}")
    if args.json:
        write_json(out, args.json)
    return outcome.exit_code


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
                              '4 the simulated motion broke a constraint')
    p.add_argument("instruction", nargs="?", help="the instruction (optional with --constraints)")
    add_grounding_options(p)
    p.add_argument("--constraints", metavar="FILE", help="plan this JSON list of constraints instead of grounding")
    p.add_argument("--html", metavar="F", help="write a self-contained Meshcat replay")
    p.add_argument("--plot", metavar="F", help="write a top-down PNG: objects, goal region, trajectory")
    p.add_argument("--no-sim", action="store_true", help="plan only; judge the planned motion")
    p.add_argument("--replan", type=float, metavar="S", help="replan every S seconds during execution")
    p.set_defaults(func=cmd_run)
