"""Surface forms of the round-2 goals (SPEC 8.1 distances, 8.4 wording) for the generator.

Kept apart from `corpus.grammar` so the round-1 realiser stays as it was: `Grammar.vp` and
`Grammar.sbar` hand these goal kinds here. The words come from the lexicon (qualifiers,
units, distance prepositions, verbs), so a user's additions reach the corpus.
"""
from __future__ import annotations

from drake_dcg.corpus.phrases import Node, w
from drake_dcg.corpus.templates import Goal, goal_constraints
from drake_dcg.language.distance import distance_leads
from drake_dcg.lexicon import load_lexicon

_UNIT_SPELLINGS = {"m": ("m", "m", "metres", "meters", "metre", "meter"), "cm": ("cm", "cm", "centimetres", "centimeters"),
                   "ft": ("ft", "feet", "feet")}
# qualifier meaning -> (words before the number, words joining to the landmark)
_FORMS = {
    "at_most": [(("within",), ("of",)), (("within",), ("of",)), (("less", "than"), ("from",)),
                (("no", "more", "than"), ("from",)), (("at", "most"), ("from",)), (("closer", "than"), ("to",)),
                (("no", "further", "than"), ("from",))],
    "at_least": [(("at", "least"), ("from",)), (("at", "least"), ("away", "from")), (("more", "than"), ("from",)),
                 (("further", "than"), ("from",)), (("farther", "than"), ("from",)), ((), ("or", "more", "from"))],
    "about": [(("about",), ("from",)), (("roughly",), ("from",)), (("around",), ("from",)),
              (("approximately",), ("from",)), ((), ("from",)), ((), ("away", "from")), (("about",), ("away", "from")),
              ((), ("away", "from"))],  # "go 2 m away from X" is about 2 m (SPEC 8.1), unlike "keep 2 m away"
}
_TAGS = {"of": "IN", "from": "IN", "to": "TO", "away": "RB"}


def _known(words: tuple[str, ...]) -> bool:
    lex = load_lexicon()
    return all(lex.is_known(x) for x in words)


# "get to about 1.5 m from X", "drive over to within 2 m of X": a go verb's lead words (lexicon
# `distance_leads`), drawn for this share of go-verb distances
_LEAD_SHARE = 0.12
# the way people say each side most often, drawn for half the distances with a side
_COMMON_SIDE = {"left": "to the left of", "right": "to the right of", "front": "in front of", "back": "behind"}


def _side_prep(g, side: str) -> str:
    """A side preposition as people say it: the common one half the time, else one starting with
    to / in / behind / on (not "toward the left of", "at the left of", rare with a distance)."""
    preps = g.words.preps_for(side, starts=("to", "in", "behind", "on"))
    common = _COMMON_SIDE[side]
    return common if common in preps and (g.rng.random() < 0.5 or not preps) else g.rng.choice(preps or [common])


def distance_pp(g, goal: Goal, np_node: Node, keep: bool = False, lead: bool = False) -> Node:
    """PP of a stated distance: "within 1.5 m of X", "at least 2 m away from X", "2 m from X";
    with a side (goal kind dist_side): "1 m to the left of X", "at least 2 m behind X"."""
    r = g.rng
    number, unit, _ = goal.distance
    forms = [f for f in _FORMS[goal.qualifier] if _known(f[0] + f[1])]
    if keep:  # "keep 2 m away from X": a stay verb with no qualifier already means at least
        forms = forms + [((), ("away", "from"))] * 3
    before, after = r.choice(forms)
    toks = []
    leads = list(distance_leads(load_lexicon()).items())
    if lead and leads and goal.side is None and r.random() < _LEAD_SHARE:
        words, tags = r.choice(leads)
        toks += [w(x, t) for x, t in zip(words, tags)]
    toks += [w(x, "RB") for x in before] + [w(number, "CD"), w(r.choice(_UNIT_SPELLINGS[unit]), "NN")]
    # "D away from X" reads "away" whatever the verb ("go 2 m away from X" is about D, "keep 2 m
    # away from X" at least D): the PP names the far region, the verb says which bound
    region = "far" if goal.qualifier == "at_least" or "away" in after else "near"
    if goal.side is not None:  # the side's preposition replaces the joining words
        toks += [w(x, t) for x, t in g.words.prep_tokens(_side_prep(g, goal.side))]
        region = goal.side
    else:
        toks += [w(x, "RB" if x in ("or", "more") else _TAGS.get(x, "IN")) for x in after]
    return Node("PP", [*toks, np_node], "regions", [{"relation": region, "child": t} for t in goal.targets])


def vp(g, goal: Goal) -> Node | None:
    """VPs of the round-2 goal kinds; None for any other kind."""
    r, k, xs = g.rng, goal.kind, goal.targets
    cons = [c.to_dict() for c in goal_constraints(goal)]
    if k in ("dist_go", "dist_side"):
        verb = g._verb("go")
        return Node("VP", [w(verb, "VB"), distance_pp(g, goal, g._np(xs), lead=True)], "constraints", cons)
    if k == "dist_gripper":
        verb = r.choice(["put", "move", "bring", "get", "put"])
        return Node("VP", [w(verb, "VB"), g.d.part_np("gripper"), distance_pp(g, goal, g._np(xs))],
                    "constraints", cons)
    if k == "dist_keep":
        verb = r.choice(["keep", "stay", "stay"])
        return Node("VP", [w(verb, "VB"), distance_pp(g, goal, g._np(xs), keep=True)], "constraints", cons)
    if k == "touch_body":
        verb = g._verb("touch")
        frame_np = g.d.part_np("base")
        return Node("VP", [w(verb, "VB"), g._np(xs), Node("PP", [w("with", "IN"), frame_np], "regions", [])],
                    "constraints", cons)
    if k == "approach_prep":  # the base, like "approach X": keeps "reach for X" the gripper's own
        verb = g._verb("approach")
        return Node("VP", [w(verb, "VB"), g._pp(g._near_prep(("the",)), g._np(xs), "near", xs)], "constraints", cons)
    if k == "reach_for":
        return Node("VP", [w("reach", "VB"), g._pp("for", g._np(xs), "near", xs)], "constraints", cons)
    if k == "hand_on":
        verb = r.choice(["put", "put", "place", "lay"] if _known(("lay",)) else ["put", "put", "place"])
        return Node("VP", [w(verb, "VB"), g.d.part_np("gripper"), g._pp("on", g._np(xs), "near", xs)],
                    "constraints", cons)
    if k in ("dont_near", "dont_touch"):
        neg = r.choice([[w("do", "MD"), w("n't", "RB")], [w("do", "MD"), w("n't", "RB")], [w("do", "MD"), w("not", "RB")],
                        [w("never", "RB")]])
        if k == "dont_touch":
            verb = r.choice(["touch", "touch", "bump", "hit"])
            return Node("VP", [*neg, w(verb, "VB"), g._np(xs)], "constraints", cons)
        u = r.random()
        if u < 0.2:
            return Node("VP", [*neg, w("approach", "VB"), g._np(xs)], "constraints", cons)
        verb = r.choice(["go", "go", "get", "come", "move", "drive"])
        prep = r.choice(["near", "near", "close to", "next to", "near to", "by"])
        return Node("VP", [*neg, w(verb, "VB"), g._pp(prep, g._np(xs), "near", xs)], "constraints", cons)
    if k == "keep_near":  # "keep near X (while ...)", "stay close to X"
        verb = r.choice(["keep", "stay", "keep"])
        prep = r.choice(["near", "near", "close to", "next to", "by"])
        return Node("VP", [w(verb, "VB"), g._pp(prep, g._np(xs), "near", xs)], "constraints", cons)
    if k == "face_away":
        verb = r.choice(["face", "face", "turn", "look", "turn"])
        prep = "your back to" if verb == "turn" and r.random() < 0.4 else "away from"
        return Node("VP", [w(verb, "VB"), g._pp(prep, g._np(xs), "far", xs)], "constraints", cons)
    return None


def sbar(g, goal: Goal) -> Node | None:
    """while-clauses of the round-2 modifier kinds; None for any other kind."""
    r, xs = g.rng, goal.targets
    cons = [c.to_dict() for c in goal_constraints(goal)]
    if goal.kind == "while_near":
        prep = r.choice(["near", "near", "close to", "next to", "by", "beside", "near to"])
        verb = r.choice(["staying", "staying", "keeping", "remaining"] if _known(("remaining",)) else
                        ["staying", "staying", "keeping"])
        inner = Node("VP", [w(verb, "VBG"), g._pp(prep, g._np(xs), "near", xs)], "constraints", cons)
        return Node("SBAR", [w("while", "IN"), inner], "constraints", cons)
    if goal.kind == "while_going":
        verb = r.choice(["going", "going", "moving", "driving", "heading", "walking"])
        prep = r.choice(["to", "to", "toward", "towards"])
        inner = Node("VP", [w(verb, "VBG"), g._pp(prep, g._np(xs), "near", xs)], "constraints", cons)
        return Node("SBAR", [w("while", "IN"), inner], "constraints", cons)
    if goal.kind == "while_side":
        verb = r.choice(["staying", "staying", "keeping"])
        inner = Node("VP", [w(verb, "VBG"), g._pp(_side_prep(g, goal.side), g._np(xs), goal.side, xs)],
                     "constraints", cons)
        return Node("SBAR", [w("while", "IN"), inner], "constraints", cons)
    if goal.kind == "while_dist":
        verb = r.choice(["staying", "staying", "keeping"])
        inner = Node("VP", [w(verb, "VBG"), distance_pp(g, goal, g._np(xs), keep=goal.qualifier == "at_least")],
                     "constraints", cons)
        return Node("SBAR", [w("while", "IN"), inner], "constraints", cons)
    return None
