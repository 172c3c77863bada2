"""Prune a phrase's symbol space to the candidates its words and children allow, before factors run.

As the hierarchical and adaptive DCGs do (Paul, Arkin, Roy, Howard), a
phrase's factors are evaluated only on the symbols it can plausibly take:

- an NP that names a type or colours ("the red box"): the scene objects of
  that type and colours, the objects its child NPs grounded (a conjunction,
  a relative clause) and every robot part; an NP without such words
  ("it", "the thing" as '*' keeps every type) is not pruned;
- a PP: the regions of the objects its NP grounded (none grounded: no pruning);
- a VP: the constraint variables about the objects its NPs grounded, the
  landmarks of the regions its PPs grounded and the variables its child VPs
  set (no such object: no pruning); a holding variable only for an object the gripper can take
  (SPEC 9.8's graspability, `SymbolSpace.var_allowed`), whatever the words; an object-parent
  variable (SPEC 9.8's on(X, Y), proximity(X, Y)) only for X an object its object phrase grounded
  and Y one its place phrase's noun phrase grounded (none such: none), so a verb phrase evaluates
  a handful of them, never a scene-squared block.

Every other symbol takes the factor's "false" / "inactive" value with log
probability 0 and its alternatives PRUNED_LOGP: the features of the kept
rows are computed over the whole space first (superlatives and uniqueness
still see every object), so pruning changes a grounding only where the
unpruned model would have picked a symbol its words rule out. When the
words rule out every scene object the phrase is not pruned (a mistaken
colour still grounds). The effect on accuracy is measured on every case file
(`drake-dcg bench pruning`, docs/results.md). A grounding's
`factor_evaluations` still counts the phrase's whole symbol space (the
paper's Table I measure, which the runtime experiment reproduces).
"""
from __future__ import annotations

import numpy as np

PRUNED_LOGP = -1e6  # log p of a pruned symbol's non-default values (finite: set scores multiply by 0)


def candidate_rows(info, context, space, wf, place: np.ndarray | None = None) -> np.ndarray | None:
    """Boolean mask over the phrase's factor rows to evaluate, or None (keep every row).

    context: (child_objects, child_regions, child_values, has_np) as DCG._context returns it;
    place: for a VP, the scene objects its place phrases' noun phrases grounded (DCG._place_objects).
    """
    objs, regs, vals, has_np = context
    n = space.n_scene
    if info.kind == "NP":
        if info.noun_type is None and not info.colors:
            return None
        ok = np.ones(n, bool)
        if info.noun_type not in (None, "*"):
            ok &= wf.types == info.noun_type
        for c in info.colors:
            ok &= wf.colors == c
        if has_np:
            ok |= objs[:n]
        if not ok.any():
            return None
        keep = np.ones(len(space.objects), bool)
        keep[:n] = ok
        return keep
    if info.kind == "PP":
        if not objs[:n].any():
            return None
        return objs[space.region_child]
    if info.kind == "VP":
        allowed = getattr(space, "var_allowed", None)  # SPEC 9.8: holding only what the gripper can take
        parent = getattr(space, "var_parent", None)
        about = objs[:n].copy()
        if regs:
            about[space.region_child[sorted(regs)]] = True
        if not about.any() and parent is None:
            return None if allowed is None else allowed.copy()
        keep = about[space.var_child] if about.any() else np.ones(len(space.var_child), bool)
        keep |= vals != 0
        if parent is not None:
            # SPEC 9.8's object placed and its landmark: only the pairs of the objects this verb phrase's
            # object phrase grounded and those its place phrases' noun phrases grounded (a few rows, never
            # the scene squared)
            block = parent >= 0
            by = place[:n] if place is not None else np.zeros(n, bool)
            keep[block] = objs[:n][parent[block]] & by[space.var_child[block]]
        if allowed is not None:
            keep &= allowed
        return keep
    return None


def expand(logp_kept: np.ndarray, keep: np.ndarray) -> np.ndarray:
    """Full (rows x values) log-probabilities: kept rows as computed, pruned rows certain of value 0."""
    full = np.full((len(keep), logp_kept.shape[1]), PRUNED_LOGP)
    full[:, 0] = 0.0
    full[keep] = logp_kept
    return full
