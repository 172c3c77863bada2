"""SPEC 9.1's last rule for referring expressions: "the box behind the chair" picks the box in the
chair's back wedge, in the frame 9.1's rules give, measured at the box's centre.

The DCG picks the referent of "NP side-PP" with its learned factors, which were trained on section
4's half-planes through the landmark's centre in its own frame (and retraining them is not this
module's business). This rule layer checks its pick against the wedge after grounding: the
candidates are what the head noun phrase fits ("the box"), the landmark what the PP's noun phrase
grounds to; the frame is place phrases' (`places.side_of`: fronted types' front / back in their
own frame, the viewer's otherwise; a fronted object's left / right the object's when the robot
starts behind it, else both readings, a question when they pick differently). Then:

- the DCG's pick lies in the wedge: kept;
- exactly one candidate does: that one (the constraints' object replaced, and said so);
- none does: the model's pick stands (it lies on that side of the landmark's centre line, section
  4's reading; a refusal there would turn away what people-written probes meant);
- several do: a question among them.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from drake_dcg.inference.choices import current
from drake_dcg.inference.errors import AmbiguousReferenceError
from drake_dcg.inference.result import Grounding
from drake_dcg.symbols import Constraint, Region, find_conflicts
from drake_dcg.world import WorldModel

SIDES = ("front", "back", "left", "right")


def _top(pg, kind) -> tuple[str, ...]:
    """The names a phrase grounds to with probability at least one half."""
    return tuple(getattr(s, "name", None) or s.child for s, p in pg.symbols
                 if type(s).__name__ == kind and p >= 0.5)


def _in_wedge(world: WorldModel, names, landmark: str, side: str, frame: str) -> tuple[str, ...]:
    from drake_dcg.place_regions import side_axes

    axes = side_axes(world.object(landmark), side, frame, world.start_xy)
    pts = np.array([world.object(n).pose[:2] for n in names], dtype=float).reshape(-1, 2)
    return tuple(n for n, m in zip(names, axes.margin(pts)) if m > 0)


def _frames(world: WorldModel, landmark: str, side: str, text: str, lexicon) -> tuple[str, ...]:
    """The frame(s) 9.1 gives this side of `landmark` (two when both readings fit)."""
    from drake_dcg.inference.places import SIDE_HALF_PLANE, AmbiguousSideError, frame_hint, side_of

    relation, expression = SIDE_HALF_PLANE[side]
    c = Constraint(relation, "base", landmark, "terminal", expression)
    try:
        return (side_of(c, world, frame_hint(text)[0], lexicon, text).frame,)
    except AmbiguousSideError:
        return ("object", "viewer")


def select_by_wedges(g: Grounding, world: WorldModel, lexicon=None) -> Grounding:
    """`g` with each side-described referent checked against (and settled by) 9.1's wedges."""
    if not g.phrases or not any(isinstance(s, Region) and s.relation in SIDES
                                for pg in g.phrases if pg.label == "PP" for s, _ in pg.symbols):
        return g
    by_span = {(pg.label, pg.span): pg for pg in g.phrases}
    swaps: dict[str, str] = {}
    notes = []
    for pp in g.phrases:
        if pp.label != "PP" or not pp.symbols:
            continue
        region, _ = max(pp.symbols, key=lambda x: x[1])
        if not isinstance(region, Region) or region.relation not in SIDES:
            continue
        described = next((x for x in g.phrases if x.label == "NP" and x.span[1] == pp.span[1]
                          and x.span[0] < pp.span[0]), None)
        head = by_span.get(("NP", (described.span[0], pp.span[0]))) if described is not None else None
        if head is None:
            continue
        if current().object_for(described.text) is not None:
            continue  # an answer to a question fixed this phrase's object (SPEC 9.7)
        picked = _top(described, "Object")
        candidates = tuple(n for n in _top(head, "Object") if n != region.child)
        if len(picked) != 1 or not candidates:
            continue  # plurals and counts: the DCG's answer stands
        frames = (current().frame,) if current().frame else _frames(world, region.child, region.relation,
                                                                     described.text, lexicon)
        readings = {_in_wedge(world, candidates, region.child, region.relation, f) for f in frames}
        if len(readings) > 1:
            fits = tuple(sorted(set().union(*readings)))
            raise AmbiguousReferenceError(f"'{described.text}' depends on whose {region.relation} is meant: "
                                          f"{', '.join(fits)}; say which one", described.text, fits)
        (fits,) = readings
        if picked[0] in fits:
            continue
        if not fits:
            continue  # no candidate in the wedge: the model's pick (on that side of the centre line) stands
        if len(fits) > 1:
            raise AmbiguousReferenceError(f"'{described.text}' fits several objects: {', '.join(fits)}; say which one",
                                          described.text, fits)
        # another phrase that picked the same object keeps it: the two cannot be told apart here
        inside = lambda x: described.span[0] <= x.span[0] and x.span[1] <= described.span[1]  # noqa: E731
        around = lambda x: x.span[0] <= described.span[0] and described.span[1] <= x.span[1]  # noqa: E731
        if picked[0] in swaps or any(x.label == "NP" and not inside(x) and not around(x) and picked[0] in _top(x, "Object")
                                     for x in g.phrases):
            raise AmbiguousReferenceError(f"'{described.text}' is {fits[0]} by SPEC 9.1's wedges, but another phrase "
                                          f"names {picked[0]}: name the objects by colour or size", described.text,
                                          (fits[0],))
        swaps[picked[0]] = fits[0]
        notes.append({"phrase": described.text, "was": picked[0], "read": fits[0]})
    if not swaps:
        return g

    def swap(c):
        if not isinstance(c, Constraint) or c.is_implicit_collision:
            return c
        return replace(c, child=swaps.get(c.child, c.child), parent=swaps.get(c.parent, c.parent),
                       child2=swaps.get(c.child2, c.child2) if c.child2 else c.child2)

    def swap_symbol(x):  # the phrases' own groundings in the same words (SPEC 9.6 reads them)
        if isinstance(x, Constraint):
            return swap(x)
        if isinstance(x, Region):
            return replace(x, child=swaps.get(x.child, x.child))
        name = getattr(x, "name", None)
        return replace(x, name=swaps[name]) if name in swaps else x

    def keep_swapped(pg):
        if pg.label == "NP" and any(pg.text == n["phrase"] for n in notes) or pg.label != "NP":
            return replace(pg, symbols=tuple((swap_symbol(x), p) for x, p in pg.symbols))
        return pg  # the head noun phrase ("the box") still fits all its candidates

    cs = tuple((swap(c), p) for c, p in g.constraints)
    alts = tuple(tuple((swap(c), p) for c, p in a) for a in g.alternatives)
    return replace(g, constraints=cs, alternatives=alts, extra={**(g.extra or {}), "wedge_referents": notes},
                   phrases=tuple(keep_swapped(pg) for pg in g.phrases),
                   conflicts=tuple(tuple(x) for x in find_conflicts(c for c, _ in cs)))
