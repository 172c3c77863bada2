"""Run `drake-dcg bench build` from a checkout: see drake_dcg/benchmarks/build.py."""
import sys

from drake_dcg.benchmarks.build import main

sys.exit(main(sys.argv[1:]))
