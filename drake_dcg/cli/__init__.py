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


def main(argv: list[str] | None = None) -> int:
    """Run `drake-dcg` with ARGV (default: sys.argv[1:]); return the exit code."""
    from drake_dcg.cli.app import main as run

    return run(argv)


__all__ = ["main"]
