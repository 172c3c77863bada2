"""A relation defined in one module: `in_line(base, X)`, the base on X's own front-back centre line.

The worked example of docs/extending.md ("A new relation"). It holds when
the base origin is within IN_LINE_HALF_WIDTH_M of the line through X's centre
along X's own x axis (|y_X| <= 0.25 m); inverted, when it is off that band.
Everything the product needs is here: the sentence, the geometry (judge,
conflict grid, plots, replays) and the Drake constraints (planner).
Use it with `DRAKE_DCG_RELATIONS=tests/relations/in_line.py drake-dcg run
--constraints in_line.json --scene ...`.
"""
from __future__ import annotations

import math

import numpy as np
from pydrake.solvers import LinearConstraint, MathematicalProgram

from drake_dcg.relations import RelationSpec, register

IN_LINE_HALF_WIDTH_M = 0.25  # SPEC-style threshold: |y_X| <= this
PLANNING_INSET_M = 0.08      # planned this far inside it, so tracking error keeps the SPEC threshold


def _lateral_row(obj) -> tuple[np.ndarray, float]:
    """y_X of a world point p is row @ p + offset (X's own left axis through its centre)."""
    yaw = obj.pose[2]
    row = np.array([-math.sin(yaw), math.cos(yaw)])
    return row, -float(row @ np.asarray(obj.pose[:2], float))


def margin(c, P, obj, obj2, start_xy) -> np.ndarray:
    """SPEC margin at base points P (N, 2): >= 0 holds."""
    row, off = _lateral_row(obj)
    m = IN_LINE_HALF_WIDTH_M - np.abs(P @ row + off)
    return m if c.expression == "active" else -m


def drake_constraints(bm, c, world, margins, description) -> list:
    """Active: two linear inequalities on the base position; inverted: |y_X| beyond the band (smooth
    enough for SNOPT away from the line itself, which is where an inverted one must not end)."""
    row, off = _lateral_row(world.object(c.child))
    A, b = (row @ bm._jac_xy())[None, :], float(row @ bm.p0) + off  # y_X(q) = A q + b
    h = IN_LINE_HALF_WIDTH_M - PLANNING_INSET_M
    if c.expression == "active":
        lc = LinearConstraint(A, np.array([-h - b]), np.array([h - b]))
        lc.set_description(description)
        return [lc]

    def f(q):
        y = A @ q + b
        return y * y

    prog = MathematicalProgram()
    q = prog.NewContinuousVariables(bm.nq, "q")
    r = IN_LINE_HALF_WIDTH_M + PLANNING_INSET_M
    e = prog.AddConstraint(f, np.array([r * r]), np.array([np.inf]), q).evaluator()
    e.set_description(description)
    return [e]


def describe(c) -> str:
    return f"base in line with {c.child}" if c.expression == "active" else f"base off {c.child}'s centre line"


# dcg=True: the grounding model may ground a phrase to it, so `train` learns its words from cases
# (tests/data/relations/: "go in line with X", with the preposition of in_line_words.yaml).
# windows: "once" too (SPEC 9.3: at some time on the way, active only), e.g. "cross the table's line".
SPEC = register(RelationSpec(name="in_line", describe=describe, margin=margin, drake_constraints=drake_constraints,
                             windows=("terminal", "path", "once"), dcg=True))
