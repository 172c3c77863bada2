"""Run `drake-dcg bench parse` from a checkout: see drake_dcg/benchmarks/parse.py."""
import sys

from drake_dcg.benchmarks.parse import main

sys.exit(main(sys.argv[1:]))
