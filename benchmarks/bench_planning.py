"""Run `drake-dcg bench planning` from a checkout: see drake_dcg/benchmarks/planning.py."""
import sys

from drake_dcg.benchmarks.planning import main

sys.exit(main(sys.argv[1:]))
