"""drake_dcg: natural-language planner interface for mobile manipulators on Drake.

Follows the Distributed Correspondence Graph of Howard, Tellex and Roy (ICRA 2014):
an instruction is parsed, grounded to a set of planning constraints, and Drake
plans and simulates a motion that satisfies them.
"""

__version__ = "0.1.0"
