"""The `drake-dcg` command line (SPEC section 6). The only module that prints.

Exit codes: 0 done, 2 bad input, 3 no admissible plan, 4 the simulated motion
broke a constraint.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from drake_dcg import __version__
from drake_dcg.jsonio import atomic_write_text

EXIT_OK, EXIT_BAD_INPUT, EXIT_NO_PLAN, EXIT_UNSATISFIED = 0, 2, 3, 4

WORKFLOW = """\
drake-dcg turns an English instruction into planning constraints (the
Distributed Correspondence Graph), plans a motion with Drake, and simulates it.

workflow:
  drake-dcg scene                       what the robot sees in the default scene
  drake-dcg parse "go to the red box"   the parse tree the model reads
  drake-dcg ground "go to the red box"  the inferred constraint set
  drake-dcg run "move near the red box and the blue crate"
                                        ground, plan, simulate and check
  drake-dcg eval cases.jsonl            exact-set accuracy on test cases

Every command takes --help with examples. Scenes are YAML files (SPEC section 1);
a shipped scene can be named without its path (default, kitchen, yard, ...).
"""


class CliError(Exception):
    """Bad input found by the CLI itself; exit 2 with the message."""


# Every typed bad-input error of the library (all ValueError subclasses): exit 2 with the message.
_BAD_INPUT = [
    ("drake_dcg.scene.schema", "SceneError"), ("drake_dcg.lexicon", "LexiconError"),
    ("drake_dcg.symbols", "ConstraintFormatError"), ("drake_dcg.cases", "CaseFormatError"),
    ("drake_dcg.language.errors", "InstructionError"), ("drake_dcg.inference.errors", "GroundingError"),
    ("drake_dcg.inference.errors", "ExampleFormatError"), ("drake_dcg.inference.errors", "NotFittedError"),
    ("drake_dcg.factors", "ModelFormatError"), ("drake_dcg.planning.conflicts", "PlanningInputError"),
    ("drake_dcg.scene.sampler", "SamplerError"), ("drake_dcg.scene.build", "BuildError"),
    ("drake_dcg.scene.models", "ModelError"), ("drake_dcg.corpus.io", "CorpusFormatError"),
    ("drake_dcg.corpus.training", "TrainingError"), ("drake_dcg.corpus.splits", "SplitError"),
    ("drake_dcg.corpus.generator", "GenerationError"), ("drake_dcg.corpus.templates", "TemplateError"),
    ("drake_dcg.experiments.common", "ExperimentError"),
]


def _bad_input_types() -> tuple[type, ...]:
    import importlib

    types: list[type] = [CliError]
    for module, name in _BAD_INPUT:
        try:
            types.append(getattr(importlib.import_module(module), name))
        except (ImportError, AttributeError):  # pragma: no cover - a layer not installed
            pass
    return tuple(types)


def file_error_message(e: OSError | UnicodeDecodeError) -> str:
    """A one-line message for a file that cannot be read or written."""
    if isinstance(e, UnicodeDecodeError):
        return "an input file is not UTF-8 text"
    where = e.filename or "file"
    if isinstance(e, IsADirectoryError):
        return f"{where}: is a folder, not a file"
    return f"{where}: {e.strerror or e}"


def check_output_path(dest: str | None, what: str, suffixes: tuple[str, ...] = ()) -> None:
    """Refuse an output destination before any work is done (exit 2), so a long run
    does not end in a file that cannot be written."""
    if dest is None or dest == "-":
        return
    if dest == "":
        raise CliError(f"{what}: empty file name")
    path = Path(dest)
    if path.is_dir():
        raise CliError(f"{what} {dest}: is a folder, not a file")
    if suffixes and path.suffix.lower() not in suffixes:
        raise CliError(f"{what} {dest}: the file name must end in {' or '.join(suffixes)}")
    parent = path.parent
    while not parent.exists() and parent != parent.parent:
        parent = parent.parent
    if not parent.is_dir():
        raise CliError(f"{what} {dest}: {parent} is a file, not a folder")
    if not os.access(parent, os.W_OK) or str(parent).startswith("/proc"):
        raise CliError(f"{what} {dest}: cannot write in {parent}")


def write_json(obj, dest: str | None) -> None:
    """Write JSON to a file atomically, or to stdout for '-'."""
    if dest is None:
        return
    text = json.dumps(obj, indent=2) + "\n"
    if dest == "-":
        sys.stdout.write(text)
        return
    atomic_write_text(dest, text)


def _load_scene(arg: str | None):
    from drake_dcg.resources import default_scene_path, scene_path
    from drake_dcg.scene.schema import load_scene

    return load_scene(scene_path(arg) if arg else default_scene_path())


# -- scene -------------------------------------------------------------------
def cmd_scene(args) -> int:
    from drake_dcg.world import WorldModel

    check_output_path(args.json, "--json")
    scene = _load_scene(args.scene)
    world = WorldModel.from_scene(scene)
    if args.json:
        write_json({"scene": scene.to_dict()}, args.json)
        if args.json == "-":
            return EXIT_OK
    x, y, yaw = scene.robot_pose
    print(f"scene {scene.source}")
    print(f"robot {scene.robot} at x={x:.2f} y={y:.2f} yaw={yaw:.2f}; workspace x [{scene.workspace[0]:g}, "
          f"{scene.workspace[1]:g}] y [{scene.workspace[2]:g}, {scene.workspace[3]:g}]")
    print(f"{len(scene.objects)} objects:")
    for o in scene.objects:
        moving = f", moving at ({o.velocity[0]:.2f}, {o.velocity[1]:.2f}) m/s" if o.moving else ""
        print(f"  {o.name:16s} {o.color or '-':7s} {o.type:7s} size {o.size[0]:.2f}x{o.size[1]:.2f}x{o.size[2]:.2f}"
              f" at ({o.pose[0]:.2f}, {o.pose[1]:.2f}) yaw {o.pose[2]:.2f}, "
              f"{world.distance_from_robot(o.name):.2f} m away{moving}")
    return EXIT_OK


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="drake-dcg", description=WORKFLOW, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"drake-dcg {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")

    p = sub.add_parser("scene", help="load and validate a scene, print what the robot sees",
                       formatter_class=argparse.RawDescriptionHelpFormatter,
                       epilog="examples:\n  drake-dcg scene\n  drake-dcg scene sdf/scenes/kitchen.yaml\n"
                              "  drake-dcg scene yard --json -")
    p.add_argument("scene", nargs="?", help="scene YAML file or shipped scene name (default: the default scene)")
    p.add_argument("--json", metavar="F", help="also write the validated scene as JSON ('-' for stdout)")
    p.set_defaults(func=cmd_scene)
    _register_more(sub)
    return parser


def _register_more(sub) -> None:
    """Subcommands whose implementations live in drake_dcg.commands (added as layers land)."""
    try:
        from drake_dcg import commands
    except ImportError:
        return
    commands.register(sub)


class _WarningsOnly:
    """Drop Drake's INFO lines (e.g. "Meshcat listening ..."): noise on the CLI.

    A filter, not a level: importing pydrake later resets the logger's level.
    """

    @staticmethod
    def filter(record) -> bool:
        import logging

        return record.levelno >= logging.WARNING


def _quiet_drake_info() -> None:
    import logging

    logger = logging.getLogger("drake")
    if not any(isinstance(f, _WarningsOnly) for f in logger.filters):
        logger.addFilter(_WarningsOnly())


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return EXIT_OK
    _quiet_drake_info()
    bad_input = _bad_input_types()
    try:
        return int(args.func(args) or 0)
    except bad_input as e:
        print(f"drake-dcg {args.command}: error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except (OSError, UnicodeDecodeError) as e:
        print(f"drake-dcg {args.command}: error: {file_error_message(e)}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("drake-dcg: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
