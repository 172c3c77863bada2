"""Start-up cost of the command line: whole `drake-dcg` processes against the floors measured
in the same run, interleaved, medians of --repeats (issue 24).

The floors: a bare `python -c pass`, `python -c "import numpy"` (numpy is the floor of the
grounding path) and, for `run --no-sim`, a process importing exactly the pydrake modules that
run imports (Drake's import cost, which no change here can remove). Every process uses this
interpreter. Targets: a whole `ground` process at most 2x the numpy floor; `run --no-sim` of
the default instruction at most 1.5 s (when the Drake floor alone exceeds that, by how much).

Bytecode: with PYTHONDONTWRITEBYTECODE set (as in some shells), every process would compile
drake_dcg's modules again, which an installed package never does; the processes here get a
private bytecode folder instead (PYTHONPYCACHEPREFIX, filled by an unmeasured first pass).
`--as-is` measures with the environment unchanged.

Also printed: whether the grounding path imported pydrake, matplotlib, nltk, PyYAML or scipy
(it must not), and where `ground`'s import time goes, by top-level package (python -X importtime).

    drake-dcg bench startup [--repeats N] [--as-is]
"""
from __future__ import annotations

import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from collections import defaultdict

INSTRUCTION = "go to the red box"
TARGET_GROUND_X_NUMPY = 2.0
TARGET_RUN_S = 1.5
NUMPY = 'python -c "import numpy"'
HEAVY = ("pydrake", "matplotlib", "nltk", "yaml", "scipy")
GROUND = ["-m", "drake_dcg", "ground", INSTRUCTION, "-q"]
RUN = ["-m", "drake_dcg", "run", INSTRUCTION, "--no-sim", "-q"]
PROBE = ("import sys\nfrom drake_dcg.cli import main\n"
         "assert main(sys.argv[1:]) == 0\n"
         "print(' '.join(sorted(m for m in sys.modules if m.split('.')[0] in {packages!r})))")


def _env(pycache: str | None) -> dict[str, str]:
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    if pycache is not None:
        env.pop("PYTHONDONTWRITEBYTECODE", None)
        env["PYTHONPYCACHEPREFIX"] = pycache
    return env


def timed(args: list[str], env: dict[str, str]) -> tuple[float, float]:
    """(wall, CPU) seconds of one process: CPU (user + system) is what the process itself cost,
    which a loaded machine inflates less than the wall time."""
    t = time.perf_counter()
    p = subprocess.Popen([sys.executable, *args], stdout=subprocess.DEVNULL, env=env)
    _, status, usage = os.wait4(p.pid, 0)
    elapsed = time.perf_counter() - t
    p.returncode = os.waitstatus_to_exitcode(status)
    if p.returncode != 0:
        raise subprocess.CalledProcessError(p.returncode, p.args)
    return elapsed, usage.ru_utime + usage.ru_stime


def imported(argv: list[str], packages: tuple[str, ...], env: dict[str, str]) -> list[str]:
    """The modules of `packages` a `drake-dcg ARGV` process has imported when it ends."""
    p = subprocess.run([sys.executable, "-c", PROBE.format(packages=packages), *argv],
                       capture_output=True, text=True, env=env, check=True)
    return p.stdout.split()


def import_breakdown(args: list[str], env: dict[str, str]) -> dict[str, float]:
    """Seconds of import time per top-level package (self times summed)."""
    p = subprocess.run([sys.executable, "-X", "importtime", *args], stdout=subprocess.DEVNULL,
                       stderr=subprocess.PIPE, text=True, env=env, check=True)
    out: dict[str, float] = defaultdict(float)
    for m in re.finditer(r"import time:\s+(\d+) \|\s+\d+ \|\s+(\S+)", p.stderr):
        out[m.group(2).split(".")[0]] += int(m.group(1)) / 1e6
    return dict(out)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=7, help="runs of each command (interleaved; median)")
    ap.add_argument("--as-is", action="store_true",
                    help="keep the environment's bytecode settings (PYTHONDONTWRITEBYTECODE included)")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="drake_dcg_pyc_") as pycache:
        env = _env(None if args.as_is else pycache)
        drake = imported(RUN[2:], ("pydrake",), env)  # also the unmeasured first pass of `run`
        commands = {
            "python -c pass": ["-c", "pass"],
            NUMPY: ["-c", "import numpy"],
            "parse": ["-m", "drake_dcg", "parse", INSTRUCTION],
            "ground": GROUND,
            "Drake imports of run": ["-c", "import " + ",".join(drake)] if drake else ["-c", "pass"],
            "run --no-sim": RUN,
        }
        for cmd in commands.values():  # unmeasured: bytecode written, files in the page cache
            timed(cmd, env)
        times: dict[str, list[tuple[float, float]]] = {name: [] for name in commands}
        for _ in range(max(1, args.repeats)):
            for name, cmd in commands.items():
                times[name].append(timed(cmd, env))
        med = {name: statistics.median(w for w, _ in ts) for name, ts in times.items()}
        cpu = {name: statistics.median(c for _, c in ts) for name, ts in times.items()}
        bare, numpy = med["python -c pass"], med[NUMPY]
        how = "environment as is" if args.as_is else "private bytecode folder"
        print(f'whole processes ("{INSTRUCTION}"), median of {args.repeats}, interleaved, {how}:')
        print(f"  {'command':26s} {'wall s':>7s} {'x pass':>7s} {'x numpy':>8s} {'cpu s':>7s} {'x numpy':>8s}")
        for name, t in med.items():
            print(f"  {name:26s} {t:7.3f} {t / bare:7.1f} {t / numpy:8.2f} {cpu[name]:7.3f} "
                  f"{cpu[name] / cpu[NUMPY]:8.2f}")
        ratio = med["ground"] / numpy
        cpu_ratio = cpu["ground"] / cpu[NUMPY]
        verdict = "meets" if ratio <= TARGET_GROUND_X_NUMPY else "misses"
        print(f"ground: {med['ground']:.3f} s = {ratio:.2f} x python -c \"import numpy\" "
              f"({med['ground'] / bare:.1f} x python -c pass), {verdict} the target of {TARGET_GROUND_X_NUMPY:.1f}x; "
              f"CPU time {cpu_ratio:.2f}x")
        run, floor = med["run --no-sim"], med["Drake imports of run"]
        verdict = "meets" if run <= TARGET_RUN_S else "misses"
        line = (f"run --no-sim: {run:.2f} s, {verdict} the target of {TARGET_RUN_S:.1f} s; importing the "
                f"{len(drake)} pydrake modules it uses takes {floor:.2f} s alone")
        if floor > TARGET_RUN_S:
            line += f" ({floor - TARGET_RUN_S:.2f} s over the target before any work)"
        print(line + f", the rest {run - floor:.2f} s (CPU time: {cpu['run --no-sim']:.2f} s, of which the Drake "
                     f"imports {cpu['Drake imports of run']:.2f} s)")
        heavy = imported(GROUND[2:], HEAVY, env)
        print(f"heavy packages the grounding path imported: {sorted({m.split('.')[0] for m in heavy})}")
        parts = sorted(import_breakdown(GROUND, env).items(), key=lambda kv: -kv[1])
    total = sum(v for _, v in parts)
    print(f"ground's import time by package ({total:.2f} s in all, python -X importtime):")
    for name, s in parts[:8]:
        print(f"  {name:12s} {s:6.3f} s  {100 * s / total:5.1f} %")
    return 0


if __name__ == "__main__":
    sys.exit(main())
