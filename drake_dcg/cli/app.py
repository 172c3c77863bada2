"""The `drake-dcg` parser skeleton and the mapping from errors to exit codes.

The top of the CLI: it imports every family module; none of them imports it.
"""
from __future__ import annotations

import argparse
import logging
import os
import signal
import sys

from drake_dcg import __version__
from drake_dcg.cli import evaluate, language, run, scene, shell, workflow
from drake_dcg.cli.common import (
    EXIT_BAD_INPUT, EXIT_INTERRUPTED, EXIT_OK, EXIT_OUTPUT_FAILED, EXIT_STOPPED, bad_input_types, file_error_message,
    forget_model_words)
from drake_dcg.jsonio import WriteError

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

Every command takes --help with examples. Scenes are YAML files (docs/scenes.md);
a shipped scene can be named without its path (default, kitchen, yard, ...).
Outputs, exit codes and file formats: docs/cli.md; what the words mean:
docs/semantics.md and docs/language.md.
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


def _discard_stdout() -> None:
    """Point standard output at /dev/null so the interpreter's final flush finds no broken pipe."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError, AttributeError):  # stdout replaced by a non-file (tests, embedding)
        pass


def _printable(text: str) -> str:
    """TEXT with control characters shown as escapes: a message quoting the user's input must
    not drive the terminal (an ESC in an instruction would otherwise reach it raw)."""
    return "".join(c if c in "\n\t" or (c.isprintable() or c == " ") else repr(c)[1:-1] for c in text)


def _escape_unencodable() -> None:
    """Print what the terminal's encoding cannot hold as escapes (\\udcff from an undecodable
    byte in an argument, say) instead of dying in the middle of the output."""
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.reconfigure(errors="backslashreplace")
        except (AttributeError, ValueError):  # not a text file (tests, embedding)
            pass


class _LineTracker:
    """Standard error, remembering whether the last thing written ended its line: a progress bar
    leaves its line open (or only returned to its start, which a log file does not show), and an
    error message must not be glued to it."""

    def __init__(self, stream):
        self._stream, self.last = stream, "\n"

    def write(self, text: str) -> int:
        if text:
            self.last = text[-1]
        return self._stream.write(text)

    def __getattr__(self, name):
        return getattr(self._stream, name)


def _end_progress_bars() -> None:
    """Close the progress bars an error interrupted, and end the line they left, so the message
    starts a line of its own (a terminal shows a cleared bar's line as empty: it is reused)."""
    tqdm = sys.modules.get("tqdm")
    for bar in list(getattr(getattr(tqdm, "tqdm", None), "_instances", ()) or ()):
        try:
            bar.close()
        except Exception:  # a bar half torn down by the error itself
            pass
    err = sys.stderr
    if isinstance(err, _LineTracker) and err.last != "\n":
        tty = hasattr(err, "isatty") and err.isatty()
        if not (tty and err.last == "\r"):
            err.write("\n")


def _engine_failure(e: BaseException) -> str | None:
    """What failed, if E is the failure of a run's workers (drake_dcg.workers, loaded only then)."""
    workers = sys.modules.get("drake_dcg.workers")
    return workers.engine_failure(e) if workers is not None else None


def _error(command: str, message: str) -> None:
    _end_progress_bars()
    print(f"drake-dcg {command}: error: {_printable(message)}", file=sys.stderr)


def _terminate(signum, frame):
    """SIGTERM ends the command like Ctrl-C: temporary files are removed, no output is half-written."""
    raise KeyboardInterrupt


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    # The command as typed, and whether it is the process's own command (not main() called from
    # a program): `eval --run --ray` re-runs it in a child process it can watch (cli/evaluate.py).
    args.argv, args.own_process = list(sys.argv[1:] if argv is None else argv), argv is None
    if not getattr(args, "func", None):
        parser.print_help()
        return EXIT_OK
    _quiet_drake_info()
    _escape_unencodable()
    try:
        previous = signal.signal(signal.SIGTERM, _terminate)
    except ValueError:  # not the main thread (embedded): leave signals alone
        previous = None
    stderr = sys.stderr
    sys.stderr = _LineTracker(stderr)
    try:
        code = int(args.func(args) or 0)
        sys.stdout.flush()  # a reader that left early shows here, not in the interpreter's exit
        return code
    except KeyboardInterrupt:
        print("drake-dcg: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        # The reader of our standard output left (`drake-dcg scene | head -1`): stop quietly,
        # as Unix tools do; no output file is affected (they are written atomically).
        _discard_stdout()
        return EXIT_OK
    except WriteError as e:  # an output that could not be written; what was there is intact
        _error(args.command, f"could not write {e.filename}: {e.strerror}; what was there before is unchanged")
        return EXIT_OUTPUT_FAILED
    except (OSError, UnicodeDecodeError) as e:
        _error(args.command, file_error_message(e))
        return EXIT_BAD_INPUT
    except Exception as e:
        if isinstance(e, bad_input_types()):
            _error(args.command, str(e))
            return EXIT_BAD_INPUT
        lost = _engine_failure(e)
        if lost is None:
            raise
        _error(args.command, f"stopped: {lost}; nothing was written (run the command again)")
        return EXIT_STOPPED
    finally:
        forget_model_words()
        sys.stderr = stderr
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)
