"""Run `drake-dcg bench simspeed` from a checkout: see drake_dcg/benchmarks/simspeed.py."""
import sys

from drake_dcg.benchmarks.simspeed import main

sys.exit(main(sys.argv[1:]))
