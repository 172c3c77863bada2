"""`drake-dcg eval`: exact-set accuracy of a model on a cases file, and with `--run` the
end-to-end verdict of every case (ground, plan, simulate, judge) on local workers or Ray."""
from __future__ import annotations

import os
import sys
from pathlib import Path

from drake_dcg.cli.common import (
    EXIT_INTERRUPTED, EXIT_OK, EXIT_OUTPUT_FAILED, EXIT_STOPPED, MODEL_HELP, RAW, CliError, add_scale_options,
    check_output_path, load_model, missing_folder, model_files, refuse_overwriting, say, say_created, scale_options,
    write_json, write_outputs)


def cmd_eval(args) -> int:
    check_output_path(args.json, "--json")
    for flag, value in (("--log", args.log), ("--resume", args.resume)):
        check_output_path(value, flag)
    _refuse_overwriting_inputs(args)
    if not args.run:
        used = [f for f, v in (("--workers", args.workers), ("--ray", args.ray), ("--log", args.log),
                               ("--resume", args.resume)) if v is not None]
        if used:
            raise CliError(f"{used[0]} runs cases end to end: add --run (without it, eval only grounds)")
        return _ground_only(args)
    if args.log and args.resume:
        raise CliError("--log starts a new log, --resume continues one: give one of them")
    return _run(args)


def _refuse_overwriting_inputs(args) -> None:
    """--json, --log and --resume (appended to) must name none of the inputs, nor each other."""
    from drake_dcg.cases import scene_files

    inputs = {"cases file": args.cases, "model file": model_files(args.model)}
    if Path(args.cases).is_file():
        inputs["scene file"] = scene_files(args.cases)
    refuse_overwriting({"--json": args.json, "--log": args.log, "--resume": args.resume}, inputs)


def _ground_only(args) -> int:
    """Grounding accuracy, streaming the file (a progress bar on a terminal)."""
    from drake_dcg.cases import count_cases, iter_cases
    from drake_dcg.inference.evaluate import evaluate

    n = count_cases(args.cases)
    if not n:
        raise CliError(f"{args.cases}: no cases in the file")
    model = load_model(args.model)
    cases = iter_cases(args.cases)
    if not args.quiet:
        from tqdm import tqdm

        cases = tqdm(cases, total=n, desc="eval", unit="case", file=sys.stderr, disable=None, leave=False)
    report = evaluate(model, cases)
    for case in report["cases"]:
        mark = "ok  " if case["correct"] else "FAIL"
        say(args, f"{mark} {case['id']}" + (f"  ({case['error']})" if case.get("error") else ""))
    say(args, f"accuracy {report['accuracy'] * 100:.1f} % ({report['correct']}/{report['n']})")
    failures = write_outputs([("--json", args.json, lambda: write_json(report, args.json))])
    for message in failures:
        print(f"drake-dcg eval: error: {message}", file=sys.stderr)
    return EXIT_OUTPUT_FAILED if failures else EXIT_OK


def _run(args) -> int:
    from drake_dcg.evaluation.runner import Interrupted, RunSettings, RunStopped, run_eval

    if args.model and not Path(args.model).is_dir():
        raise CliError(f"model folder not found: {args.model}")
    settings = RunSettings(**scale_options(args))
    if settings.ray and getattr(args, "own_process", False) and not os.environ.get(SUPERVISED):
        return _watched(args)
    if args.model:
        load_model(args.model)  # its types and colours, for the cases' scenes here and in the workers

    def show(rec) -> None:
        if rec.get("satisfied"):
            say(args, f"ok   {rec['id']}")
        else:
            why = rec.get("error") or rec.get("failure") or "not satisfied"
            say(args, f"FAIL {rec['id']}  (exit {rec.get('exit_code')}: {why})")

    log_folder = missing_folder(args.log)  # a new log's missing folders are created, and said
    try:
        report = run_eval(args.cases, args.model, settings=settings, log=args.log, resume=args.resume,
                          progress=not args.quiet, on_result=show)
    except Interrupted as e:
        print(f"drake-dcg eval: {e}", file=sys.stderr)
        return EXIT_INTERRUPTED
    except RunStopped as e:  # a lost Ray node: say so, and how to go on (issue 23 item 13)
        print(f"drake-dcg eval: error: {e}", file=sys.stderr)
        return EXIT_STOPPED
    t = report["times"]["total_s"] or {}
    say(args, f"grounding accuracy {report['accuracy'] * 100:.1f} % ({report['correct']}/{report['n']}); "
              f"end-to-end success {report['success_rate'] * 100:.1f} % ({report['satisfied']}/{report['n']})")
    say(args, f"per case {t.get('median', 0):.2f} s median, {t.get('p90', 0):.2f} s 90th percentile; "
              f"{report['cases_run']} cases in {report['wall_s']:.1f} s on {report['engine']['name']}"
              + (f" ({report['cases_per_min']:.1f} cases/min)" if report["cases_per_min"] else ""))
    if report["log"] and not report.get("log_error"):
        say_created("--log", args.log, log_folder)
        say(args, f"log: {report['log']}")
    failures = write_outputs([("--json", args.json, lambda: write_json(report, args.json))])
    if report.get("log_error"):
        failures.insert(0, f"could not write --log {report['log_error']}")
    for message in failures:
        print(f"drake-dcg eval: error: {message}", file=sys.stderr)
    return EXIT_OUTPUT_FAILED if failures else EXIT_OK


SUPERVISED = "DRAKE_DCG_EVAL_WATCHED"  # set in the child process _watched starts


def _watched(args) -> int:
    """Run this `eval --run --ray` in a child process and explain how it ended.

    Why: when Ray loses the node the driver runs on (its raylet or dashboard agent killed, a
    crashed machine), Ray's own code ends the driver process at once (exit 1, nothing on
    standard error: "the connection to the plasma store is failed. Terminate the process" in
    Ray's log), so no Python handler in it can say what happened. The parent starts no Ray,
    forwards Ctrl-C and SIGTERM, and on such an end says so and how to continue (exit 6).
    """
    import signal
    import subprocess

    proc = subprocess.Popen([sys.executable, "-m", "drake_dcg", *args.argv], env={**os.environ, SUPERVISED: "1"})

    def forward(signum, frame):
        proc.send_signal(signum)

    # Ctrl-C reaches the child from the terminal itself (one process group); SIGTERM (kill PID)
    # reaches only this process and is passed on. Either way the child stops cleanly, its log whole.
    previous = {signal.SIGINT: signal.signal(signal.SIGINT, signal.SIG_IGN),
                signal.SIGTERM: signal.signal(signal.SIGTERM, forward)}
    try:
        code = proc.wait()
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
    if code != 1:
        return code if code >= 0 else 128 - code  # a signal: the shell's convention (SIGINT -> 130)
    log = args.log or args.resume
    if log and Path(log).is_file():
        done = max(0, sum(1 for line in Path(log).read_bytes().split(b"\n") if line.strip()) - 1)
        tail = f"the {done} finished case(s) are in {log}; continue with --resume {log}"
    else:
        tail = "nothing was kept (pass --log F to keep results as cases finish, then --resume F)"
    if sys.stderr.isatty():
        print(file=sys.stderr)  # below the progress bar the child left
    print(f"drake-dcg eval: error: the run ended abruptly (exit 1) while Ray ran its cases: Ray ends its "
          f"driver when the node it runs on is lost (a Ray process killed, the machine out of memory; "
          f"Ray's logs: /tmp/ray/session_latest/logs); {tail}", file=sys.stderr)
    return EXIT_STOPPED


def register(sub) -> None:
    p = sub.add_parser("eval", help="accuracy on a cases file (format: docs/cli.md); --run: end to end",
                       formatter_class=RAW,
                       epilog="examples:\n  drake-dcg eval cases.jsonl\n  drake-dcg eval cases.jsonl --json report.json\n"
                              "  drake-dcg eval cases.jsonl --run --workers 2 --log run.jsonl\n"
                              "  drake-dcg eval cases.jsonl --run --resume run.jsonl    # after Ctrl-C\n"
                              "  drake-dcg eval cases.jsonl --run --ray local\n"
                              "  drake-dcg eval cases.jsonl --run --ray auto           # a running cluster\n\n"
                              "--run grounds, plans, simulates and judges every case: the motion must satisfy\n"
                              "the case's expected set (any of its alternatives). See docs/scale.md.")
    p.add_argument("cases", help="a JSON Lines cases file (id, scene, instruction, constraints; docs/cli.md)")
    p.add_argument("--model", help=MODEL_HELP)
    p.add_argument("--json", metavar="F", help="write the report as JSON ('-' for stdout)")
    p.add_argument("-q", "--quiet", action="store_true", help="print nothing but errors (no progress bar)")
    p.add_argument("--run", action="store_true", help="ground, plan, simulate and judge every case")
    add_scale_options(p)
    p.add_argument("--log", metavar="F", help="stream each finished case to this JSON Lines log (new file)")
    p.add_argument("--resume", metavar="LOG", help="continue the run of LOG, skipping its finished cases")
    p.set_defaults(func=cmd_eval)
