"""`drake-dcg eval`: exact-set accuracy of a model on a cases file."""
from __future__ import annotations

from drake_dcg.cli.common import (
    EXIT_OK, MODEL_HELP, RAW, CliError, check_output_path, load_model, model_files, refuse_overwriting, say, write_json)


def cmd_eval(args) -> int:
    from drake_dcg.cases import load_cases
    from drake_dcg.inference.evaluate import evaluate

    check_output_path(args.json, "--json")
    refuse_overwriting({"--json": args.json}, {"cases file": args.cases, "model file": model_files(args.model)})
    cases = load_cases(args.cases)
    if not cases:
        raise CliError(f"{args.cases}: no cases in the file")
    refuse_overwriting({"--json": args.json}, {"scene file": sorted({c.scene.source for c in cases})})
    model = load_model(args.model)
    report = evaluate(model, cases)
    for case in report["cases"]:
        mark = "ok  " if case["correct"] else "FAIL"
        say(args, f"{mark} {case['id']}" + (f"  ({case['error']})" if case.get("error") else ""))
    say(args, f"accuracy {report['accuracy'] * 100:.1f} % ({report['correct']}/{report['n']})")
    if args.json:
        write_json(report, args.json)
    return EXIT_OK


def register(sub) -> None:
    p = sub.add_parser("eval", help="exact-set accuracy on a cases file (SPEC section 7)", formatter_class=RAW,
                       epilog="examples:\n  drake-dcg eval cases.jsonl\n  drake-dcg eval cases.jsonl --json report.json")
    p.add_argument("cases", help="a SPEC section 7 JSON Lines file (id, scene, instruction, constraints)")
    p.add_argument("--model", help=MODEL_HELP)
    p.add_argument("--json", metavar="F", help="write the report as JSON ('-' for stdout)")
    p.add_argument("-q", "--quiet", action="store_true")
    p.set_defaults(func=cmd_eval)
