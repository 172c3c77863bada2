"""The `drake-dcg` parser skeleton and the mapping from errors to exit codes.

The top of the CLI: it imports every family module; none of them imports it.
"""
from __future__ import annotations

import argparse
import logging
import sys

from drake_dcg import __version__
from drake_dcg.cli import evaluate, language, run, scene, shell, workflow
from drake_dcg.cli.common import (
    EXIT_BAD_INPUT, EXIT_INTERRUPTED, EXIT_OK, bad_input_types, file_error_message)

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

# The order the commands are listed in `drake-dcg --help`.
FAMILIES = (scene.register, language.register, run.register, evaluate.register, workflow.register,
            shell.register)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="drake-dcg", description=WORKFLOW, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"drake-dcg {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for register in FAMILIES:
        register(sub)
    return parser


class _WarningsOnly(logging.Filter):
    """Drop Drake's INFO lines (e.g. "Meshcat listening ..."): noise on the CLI.

    A filter, not a level: importing pydrake later resets the logger's level.
    """

    def filter(self, record) -> bool:
        return record.levelno >= logging.WARNING


def _quiet_drake_info() -> None:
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
    try:
        return int(args.func(args) or 0)
    except KeyboardInterrupt:
        print("drake-dcg: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        return EXIT_OK
    except (OSError, UnicodeDecodeError) as e:
        print(f"drake-dcg {args.command}: error: {file_error_message(e)}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except Exception as e:
        if not isinstance(e, bad_input_types()):
            raise
        print(f"drake-dcg {args.command}: error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
