"""`python -m drake_dcg` is the `drake-dcg` command."""
import sys

from drake_dcg.cli import main

sys.exit(main())
