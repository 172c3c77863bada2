"""Start-up cost of the command line: whole `drake-dcg` processes against a bare
`python -c pass` measured in the same run (interleaved, median of --repeats).

Prints each command's wall time, its ratio to the bare interpreter and the
excess over it; whether the grounding path imported pydrake (it must not:
Drake is for planning and simulation) or nltk (it need not: the parser runs
nltk's chart algorithm compiled, language/chart.py, and nltk's package import
pulls in scipy.stats, most of a second); and where `ground`'s import time goes,
by top-level package (python -X importtime). Target: a whole `ground` process
<= 1.0 s on a quiet machine.
"""
from __future__ import annotations

import argparse
import os
import re
import statistics
import subprocess
import sys
import time
from collections import defaultdict

TARGET_GROUND_S = 1.0
COMMANDS = {
    "python -c pass": ["-c", "pass"],
    "parse": ["-m", "drake_dcg", "parse", "go to the red box"],
    "scene": ["-m", "drake_dcg", "scene"],
    "ground": ["-m", "drake_dcg", "ground", "go to the red box", "-q"],
}
PROBE = ("import sys\nfrom drake_dcg.cli import main\n"
         "main(['ground', 'go to the red box', '-q'])\n"
         "print(sorted({m.split('.')[0] for m in sys.modules if m.split('.')[0] in ('pydrake', 'matplotlib', 'nltk')}))")


def _env() -> dict[str, str]:
    return dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))


def wall(args: list[str]) -> float:
    t = time.perf_counter()
    subprocess.run([sys.executable, *args], check=True, stdout=subprocess.DEVNULL, env=_env())
    return time.perf_counter() - t


def import_breakdown(args: list[str]) -> dict[str, float]:
    """Seconds of import time per top-level package (self times summed)."""
    p = subprocess.run([sys.executable, "-X", "importtime", *args], stdout=subprocess.DEVNULL,
                       stderr=subprocess.PIPE, text=True, env=_env(), check=True)
    out: dict[str, float] = defaultdict(float)
    for m in re.finditer(r"import time:\s+(\d+) \|\s+\d+ \|\s+(\S+)", p.stderr):
        out[m.group(2).split(".")[0]] += int(m.group(1)) / 1e6
    return dict(out)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5, help="runs of each command (interleaved; median)")
    args = ap.parse_args(argv)
    times: dict[str, list[float]] = {name: [] for name in COMMANDS}
    for _ in range(max(1, args.repeats)):
        for name, cmd in COMMANDS.items():
            times[name].append(wall(cmd))
    base = statistics.median(times["python -c pass"])
    print(f"whole processes, median of {args.repeats} (interleaved):")
    for name, ts in times.items():
        t = statistics.median(ts)
        print(f"  {name:16s} {t:6.2f} s  x{t / base:6.1f} the bare interpreter  (+{t - base:5.2f} s)")
    ground = statistics.median(times["ground"])
    verdict = "meets" if ground <= TARGET_GROUND_S else "misses"
    print(f"ground: {ground:.2f} s, {verdict} the target of {TARGET_GROUND_S:.1f} s "
          f"({ground / base:.1f} x python -c pass in this run)")
    probe = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True, env=_env(), check=True)
    print(f"heavy packages the grounding path imported: {probe.stdout.strip().splitlines()[-1]}")
    parts = sorted(import_breakdown(COMMANDS["ground"]).items(), key=lambda kv: -kv[1])
    total = sum(v for _, v in parts)
    print(f"ground's import time by package ({total:.2f} s in all):")
    for name, s in parts[:8]:
        print(f"  {name:12s} {s:6.2f} s  {100 * s / total:5.1f} %")
    return 0


if __name__ == "__main__":
    sys.exit(main())
