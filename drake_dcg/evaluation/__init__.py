"""End-to-end evaluation at scale: ground, plan, simulate and judge every case of a file.

- `judge`: was the grounding right, and does the simulated motion satisfy the
  case's expected set (any of its alternatives), by SPEC sections 4 and 8.
- `case_run`: one case's whole pipeline, as a worker runs it.
- `log`: the JSON Lines log that results stream to (and `--resume` reads).
- `runner`: `run_eval`, which feeds the cases to the workers of
  `drake_dcg.workers` (this process, local processes or Ray) and sums up.

Import the submodules you need; this package imports nothing on its own so
that loading it stays cheap.
"""
