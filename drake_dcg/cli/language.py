"""`drake-dcg parse` and `drake-dcg ground`: words to trees to constraint sets.

Also the grounding printout that `run` and `shell` reuse, so a grounding reads
the same wherever it is shown.
"""
from __future__ import annotations

import sys

from drake_dcg.cli.common import (
    EXIT_BAD_INPUT, EXIT_OK, EXIT_OUTPUT_FAILED, RAW, add_grounding_options, check_output_path, load_model, load_scene, model_files, positive_int,
    refuse_overwriting, say, scene_file, write_json)


# -- parse -------------------------------------------------------------------
def cmd_parse(args) -> int:
    import time

    from drake_dcg.language.parser import parse
    from drake_dcg.language.structure import analyse_structure
    from drake_dcg.lexicon import load_lexicon
    from drake_dcg.symbols import MAX_STAGES

    t0 = time.perf_counter()
    trees = parse(args.instruction, k=args.k)
    ms = (time.perf_counter() - t0) * 1e3
    structure = analyse_structure(trees[0], load_lexicon(), MAX_STAGES)  # refuses > 6 stages, > 64 choices (exit 2)
    for tree in trees:
        print(tree.bracketed())
    if not structure.plain:  # SPEC 8.2/8.3: the stages and alternatives of the best parse
        print("# stages and alternatives of the first parse:")
        for line in structure.describe():
            print(f"#   {line}")
    if args.verbose:
        print(f"# {len(trees)} parse(s) in {ms:.1f} ms", file=sys.stderr)
    return EXIT_OK


# -- ground ------------------------------------------------------------------
def ground(args):
    """Load the scene and model named by ARGS and ground ARGS.instruction."""
    from drake_dcg.world import WorldModel

    from drake_dcg.inference.front_end import understand  # SPEC 9.4-9.6 around ground_instruction

    from drake_dcg.inference.errors import GroundingError
    from drake_dcg.language.errors import InstructionError

    model = load_model(args.model)  # first: the scene may name a type only the model's lexicon holds
    scene = load_scene(args.scene, getattr(args, "robot", None))
    world = WorldModel.from_scene(scene)
    try:
        grounding = understand(model, args.instruction, world, answer=getattr(args, "answer", None))
    except (InstructionError, GroundingError) as e:
        # SPEC 9.7: a refusal of the instruction writes a `refused` record with --json (exit unchanged)
        if getattr(args, "json", None):
            from drake_dcg.inference.questions import refusal_record

            write_json(refusal_record(args.instruction, e), args.json)
        raise
    if grounding.question is not None:
        raise QuestionAsked(grounding)
    return scene, world, grounding


class QuestionAsked(Exception):
    """SPEC 9.7: the instruction is a question to the user (exit 2, the question said)."""

    def __init__(self, grounding):
        self.grounding = grounding
        super().__init__(grounding.question.message())


def ask_user(args, asked: QuestionAsked, command: str) -> int:
    """Exit 2 asking the question: on stderr, and as the `question` record with --json."""
    from drake_dcg.inference.front_end import notes

    g = asked.grounding
    for line in notes(g):  # SPEC 9.5: a correction is said also when the instruction then asks
        print(line, file=sys.stderr)
    if getattr(args, "json", None):
        from drake_dcg.inference.questions import question_record

        write_json(question_record(g), args.json)
    print(f"drake-dcg {command}: question: {g.question.message()} (answer with --answer N or words of an "
          f"option, e.g. --answer 1)", file=sys.stderr)
    return EXIT_BAD_INPUT


def print_grounding(args, grounding, world) -> None:
    from drake_dcg.resources import default_model_dir

    model = getattr(args, "model", None) or f"{default_model_dir()} (shipped)"
    scene = getattr(args, "scene", None) or "default"
    say(args, f"instruction: \"{grounding.instruction}\"; scene {scene}: {', '.join(world.names)}; "
              f"model {model}")
    say(args, f"parse: {grounding.parse.bracketed() if grounding.parse is not None else '-'}")
    for line in _phrase_lines(grounding):
        say(args, line)
    extra = getattr(grounding, "extra", None) or {}
    if extra.get("structure") and (len(grounding.alternatives) > 1 or grounding.stages > 1):
        say(args, "structure:")
        for line in structure_lines(extra["structure"], extra.get("structure_choice")):
            say(args, f"  {line}")
    alternatives = grounding.alternatives if len(grounding.alternatives) > 1 else (grounding.constraints,)
    for i, alt in enumerate(alternatives, 1):
        say(args, "constraints:" if len(alternatives) == 1 else
            f"alternative {i} of {len(alternatives)}{' (most probable)' if i == 1 else ''}:")
        for c, p in alt:
            say(args, f"  {p:5.2f}  {c.describe()}")
    from drake_dcg.inference.front_end import notes

    for line in notes(grounding):  # SPEC 9.4 / 9.5: every correction and skip is said (stderr, also with -q)
        print(line, file=sys.stderr)

    from drake_dcg.inference.errors import describe_variable  # the stated distance too (issue 23 item 15)

    for u in (getattr(grounding, "extra", None) or {}).get("uncertain", []):
        v = u["variable"]
        options = ", ".join(f"{name} {p:.2f}" for name, p in sorted(u["values"].items(), key=lambda kv: -kv[1]))
        # issue 11: doubt is never silent: stderr, also with -q or --json -
        stage = f" (stage {u['stage']})" if u.get("stage") else ""
        print(f"unsure: {describe_variable(v)} in '{u['phrase']}'"
              f"{stage}: {options}; rephrase if this is not what you meant", file=sys.stderr)
    if grounding.conflicts:
        say(args, "conflicts (cannot hold together):")
        for group in grounding.conflicts:
            say(args, "  " + " / ".join(c.describe() for c in group))
    say(args, f"parse {grounding.parse_ms:.1f} ms, inference {grounding.inference_ms:.1f} ms")


def structure_lines(lines: list[str], choice_of_set: list[int] | None) -> list[str]:
    """The structure's lines with its choices numbered as the sets printed below them (issue 23,
    second hunt 10): the structure lists the choices as parsed, the sets come most probable
    first, and one choice ("a box") can give several sets. A choice is shown once, under the
    numbers of its sets ("alternatives 1, 3:"), in the order of its first set; a choice no set
    reads (every object it fits excepted, or a set equal to another's) is not shown."""
    blocks: dict[int, list[str]] = {}
    rest: list[str] = []
    current = None
    for line in lines:
        if line.startswith("alternative ") and line.endswith(":") and line[12:-1].isdigit():
            current = int(line[12:-1])
            blocks[current] = []
        elif current is not None and line.startswith("  "):
            blocks[current].append(line)
        else:
            current = None
            rest.append(line)
    if not blocks or not choice_of_set:
        return list(lines)
    sets_of: dict[int, list[int]] = {}
    for number, choice in enumerate(choice_of_set, 1):
        sets_of.setdefault(choice, []).append(number)
    out = []
    for choice, numbers in sorted(sets_of.items(), key=lambda kv: kv[1][0]):
        out.append(f"alternative{'s' * (len(numbers) > 1)} {', '.join(map(str, numbers))}:")
        out.extend(blocks.get(choice, []))
    return out + rest


def _phrase_lines(grounding) -> list[str]:
    """One line per grounded phrase: the factor graph's answer, bottom-up."""
    lines = []
    for pg in grounding.phrases:
        shown = ", ".join(f"{_symbol_text(s)} ({p:.2f})" for s, p in pg.symbols) or "nothing"
        lines.append(f"  {pg.label:4s} '{pg.text}' -> {shown}")
    return (["groundings:"] + lines) if lines else []


def _symbol_text(symbol) -> str:
    if hasattr(symbol, "expression"):
        # SPEC 9.1 / 9.3: a side's face and frame, between's second object (a left and a right side
        # of one object are two symbols, not the same one printed twice)
        extra = [x for x in (getattr(symbol, "child2", None), getattr(symbol, "side", None),
                             getattr(symbol, "frame", None)) if x]
        args = ", ".join([symbol.parent, symbol.child, *extra, symbol.window, symbol.expression])
        return f"{symbol.relation}({args})"
    if hasattr(symbol, "relation"):
        return f"{symbol.relation} {symbol.child}"
    return symbol.name


def cmd_ground(args) -> int:
    check_output_path(args.json, "--json")
    refuse_overwriting({"--json": args.json},
                       {"scene file": scene_file(args.scene), "model file": model_files(args.model)})
    try:
        scene, world, grounding = ground(args)
    except QuestionAsked as asked:
        return ask_user(args, asked, "ground")
    print_grounding(args, grounding, world)
    if args.json:
        try:
            write_json(grounding.to_json(world), args.json)
        except OSError as e:  # the grounding is done: exit 5 names the file (docs/cli.md), not exit 2
            where = "standard output" if args.json == "-" else args.json
            print(f"drake-dcg ground: could not write --json {where}: {e.strerror or e}; "
                  f"what was there before is unchanged", file=sys.stderr)
            return EXIT_OUTPUT_FAILED
    return EXIT_OK


def register(sub) -> None:
    p = sub.add_parser("parse", help="print the parse tree(s) of an instruction", formatter_class=RAW,
                       epilog='examples:\n  drake-dcg parse "go to the red box"\n'
                              '  drake-dcg parse "go to the box near the table" -k 3\n'
                              '  drake-dcg parse "go to the red box, then face the chair or the table"')
    p.add_argument("instruction", help='the instruction, in quotes ("go to the red box")')
    p.add_argument("-k", type=positive_int, default=5, help="how many parses at most (default 5)")
    p.add_argument("-v", "--verbose", action="store_true", help="also print the parse time")
    p.set_defaults(func=cmd_parse)

    p = sub.add_parser("ground", help="parse and infer the constraint set (no planning)", formatter_class=RAW,
                       epilog='examples:\n  drake-dcg ground "move near the red box and the blue crate"\n'
                              '  drake-dcg ground "face the sink" --scene kitchen --json out.json\n'
                              '  drake-dcg ground "touch the red box" --json -\n'
                              '  drake-dcg ground "go to any box except the red one, then face the chair"')
    p.add_argument("instruction", help='the instruction, in quotes ("go to the red box")')
    add_grounding_options(p)
    p.set_defaults(func=cmd_ground)
