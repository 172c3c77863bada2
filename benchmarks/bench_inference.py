"""Run `drake-dcg bench inference` from a checkout: see drake_dcg/benchmarks/inference.py."""
import sys

from drake_dcg.benchmarks.inference import main

sys.exit(main(sys.argv[1:]))
