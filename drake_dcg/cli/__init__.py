"""The `drake-dcg` command line (docs/cli.md). The only package that prints.

One module per family of commands, each holding its commands' argument
registration beside their implementation:

  common.py     exit codes, CliError, shared options, output writing (used by all)
  scene.py      scene
  language.py   parse, ground (and the grounding printout run and shell reuse)
  run.py        run
  evaluate.py   eval
  workflow.py   corpus, train, experiment, bench
  shell.py      shell
  app.py        the parser skeleton and the error-to-exit-code mapping

Imports point one way: app -> families -> common; nothing imports this package's
__init__ (it only forwards `main`, so `drake-dcg = "drake_dcg.cli:main"` works
without loading any command module until it runs).
"""
from __future__ import annotations


# Commands whose process may end without the interpreter's teardown (below).
_QUICK_EXIT = ("parse", "ground", "scene")


def main(argv: list[str] | None = None) -> int:
    """Run `drake-dcg` with ARGV (default: sys.argv[1:]); return the exit code."""
    from drake_dcg.cli.app import main as run

    code = run(argv)
    if argv is None:  # the process's own command line (the console script, python -m drake_dcg)
        _quick_exit(code)
    return code


def _quick_exit(code: int) -> None:
    """End a `parse`, `ground` or `scene` process at once: the interpreter's teardown (freeing every
    module and object) is a tenth of such a process's CPU time and does nothing for it. Only when
    nothing needs it: no thread or child process, no exit handler but logging's (run here), the
    output flushed; otherwise the interpreter ends as usual."""
    import atexit
    import os
    import sys
    import threading

    if len(sys.argv) < 2 or sys.argv[1] not in _QUICK_EXIT or threading.active_count() > 1:
        return
    if "multiprocessing" in sys.modules or not hasattr(atexit, "_ncallbacks"):
        return
    if atexit._ncallbacks() > (1 if "logging" in sys.modules else 0):
        return
    try:
        if "logging" in sys.modules:
            sys.modules["logging"].shutdown()
        sys.stdout.flush()
        sys.stderr.flush()
    except (OSError, ValueError):  # a closed or broken stream: let the interpreter end it as usual
        return
    os._exit(code)


__all__ = ["main"]
