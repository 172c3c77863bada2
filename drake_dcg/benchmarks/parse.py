"""How long parsing takes (not a test).

Prints the median wall time (ms) of `parse` (k=5) over the development
instructions (target <= 5 ms) and over sentences of 20 and 40 tokens (target
<= 20 ms at 40), each also as a ratio of tokenising the same sentences alone,
measured in the same run (so the numbers compare across machines). The grammar
is built once before timing (it is cached per lexicon); that one-off cost is
printed too.

With `--baseline CHECKOUT` (another revision's top folder; round 1:
`git worktree add /tmp/r1 a4a4e20`), the same sentences are also timed with that
revision's parser, in two worker processes taking turns (baseline.py), and each
set's ratio to it is printed (target: at most 1.0 on the development set).

    drake-dcg bench parse [--repeats N] [--baseline CHECKOUT]
"""
from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from drake_dcg.benchmarks import baseline as baseline_module
from drake_dcg.language import parser as parser_module
from drake_dcg.language.parser import load_grammar, parse, tokenize
from drake_dcg.lexicon import load_lexicon

# The instructions of shared/cases/freeform.jsonl (the development set).
FREEFORM = [
    "move near the red box and the blue crate", "go to the green box", "drive away from the yellow chair",
    "touch the red box", "face the yellow chair", "go to the biggest box", "approach the smallest box",
    "walk to the ball", "go to the red box near the table", "move behind the blue box",
    "drive to the front of the refrigerator", "go to the barrel and face the sink", "navigate to the orange cone",
    "go near the pipe while staying away from the green cone", "walk to the left of the green chair",
    "put your gripper near the table", "approach the blue box",
]
LONG = {
    20: ["go to the red box near the table and face the chair while avoiding the big cone near the sink",
         "approach the biggest red box that is behind the small chair near the sink to the left of the fridge",
         "touch the red box the blue crate and the green ball without touching the big chair near the red table"],
    40: ["go to the box near the table behind the chair next to the sink in front of the fridge "
         "to the left of the cone by the ball while avoiding the big barrel near the red couch and the pipe",
         "go to the red box near the table and face the chair while avoiding the cone and touch the ball "
         "that is behind the couch near the sink with your gripper without touching the big blue chair near the pipe",
         "go to the box " + " ".join(["near the red table"] * 9)],
}
# 40 tokens of which 8 are goal-free words the chart skips at a cost (SPEC 9.4, issue 21); the
# baseline, which has no such words, parses the same sentences without them.
FILLERS_40 = ["um go to the box " + " ".join(["like near the red table"] * 7),
              "um go to the red box near the table and uh face the chair while like avoiding the cone and "
              "um touch the ball that is behind the couch near the big sink with your gripper lol ngl okay so",
              "yo go to the box near um the table behind uh the chair next to the sink like in front of the "
              "fridge lol to the left of the cone by the ball ngl while avoiding the big pipe um"]


def _median_ms(fn, sentences, repeats: int) -> tuple[float, float]:
    """Median over repeats of the mean wall and CPU time per sentence (ms). CPU time is what the
    parse itself cost, which a loaded machine inflates less than the wall time."""
    for s in sentences:
        fn(s)
    walls, cpus = [], []
    for _ in range(repeats):
        t, c = time.perf_counter(), time.process_time()
        for s in sentences:
            fn(s)
        walls.append((time.perf_counter() - t) / len(sentences))
        cpus.append((time.process_time() - c) / len(sentences))
    return 1e3 * statistics.median(walls), 1e3 * statistics.median(cpus)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=20, help="timed passes over the sentences (default 20; the median is kept)")
    ap.add_argument("--baseline", type=Path, metavar="CHECKOUT",
                    help="also time this checkout's parser on the same sentences, taking turns (e.g. round 1: "
                         "git worktree add /tmp/r1 a4a4e20)")
    args = ap.parse_args(argv)
    lex = load_lexicon()
    t = time.perf_counter()
    parser_module._build_grammar(lex)
    built = time.perf_counter() - t
    load_grammar(lex)  # stored in derived_cache if it was not
    parser_module._CACHE.clear()
    t = time.perf_counter()
    load_grammar(lex)
    print(f"grammar: built in {1e3 * built:.1f} ms (once per lexicon and grammar), "
          f"read from derived_cache in {1e3 * (time.perf_counter() - t):.1f} ms (every other process)")
    for s in FREEFORM + LONG[20] + LONG[40]:
        parse(s)  # every benchmark sentence parses
    for n, sentences in [*LONG.items(), (40, FILLERS_40)]:
        assert all(len(tokenize(s)) == n for s in sentences), (n, [len(tokenize(s)) for s in sentences])
    for s in FILLERS_40:
        parse(s)
    print(f"{'set':<22}{'tokens':>7}{'parse ms':>10}{'cpu ms':>9}{'tokenize ms':>13}{'ratio':>9}")
    rows = [("freeform (17)", FREEFORM), ("20 tokens (3)", LONG[20]), ("40 tokens (3)", LONG[40]),
            ("40, 8 fillers (3)", FILLERS_40)]
    for name, sentences in rows:
        mean_len = statistics.mean(len(tokenize(s)) for s in sentences)
        p, p_cpu = _median_ms(parse, sentences, args.repeats)
        tk, _ = _median_ms(tokenize, sentences, args.repeats)
        print(f"{name:<22}{mean_len:>7.1f}{p:>10.2f}{p_cpu:>9.2f}{tk:>13.4f}{p / tk:>9.0f}x")
        if name.startswith("40"):
            verdict = "meets" if p <= TARGET_40_MS else "misses"
            print(f"{'':<22}40 tokens: {p:.2f} ms ({p_cpu:.2f} ms of CPU), {verdict} the target of {TARGET_40_MS:.0f} ms")
    if args.baseline is not None:
        compare(rows, args.baseline, args.repeats)
    return 0


TARGET_40_MS = 20.0


def compare(rows, checkout: Path, repeats: int) -> None:
    """Each set timed by this package and by `checkout` in worker processes taking turns."""
    workers = [baseline_module.Worker(None), baseline_module.Worker(checkout)]
    try:
        print(f"\nagainst {checkout} ({workers[1].package}), same run, the two taking turns "
              f"(median of {max(1, repeats // 5) * 5} passes each):")
        print(f"{'set':<22}{'this ms':>10}{'baseline ms':>13}{'ratio':>9}")
        from drake_dcg.language.normalize import goal_free_words

        goal_free = goal_free_words(load_lexicon())
        for name, sentences in rows:
            if "fillers" in name:  # the baseline reads the sentences without the words it does not know
                sentences = [" ".join(w for w in tokenize(s) if w not in goal_free) for s in sentences]
                (this,) = baseline_module.parse_medians(workers[:1], FILLERS_40, repeats)
                (base,) = baseline_module.parse_medians(workers[1:], sentences, repeats)
                print(f"{name:<22}{this:>10.2f}{base:>13.2f}{this / base:>8.2f}x  (baseline: the 32 other words)")
                continue
            this, base = baseline_module.parse_medians(workers, sentences, repeats)
            print(f"{name:<22}{this:>10.2f}{base:>13.2f}{this / base:>8.2f}x")
            if name.startswith("40"):
                verdict = "meets" if this <= TARGET_40_MS else "misses"
                print(f"{'':<22}40 tokens: {this:.2f} ms, {verdict} the target of {TARGET_40_MS:.0f} ms")
    finally:
        for w in workers:
            w.close()


if __name__ == "__main__":
    raise SystemExit(main())
