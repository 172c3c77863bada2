"""The generative grammar: goals to annotated verb phrases.

Each goal kind of `templates` has several surface forms (verbs of its
meaning, prepositions of its relation, robot parts as objects or in
with-phrases, phrasal verbs). The trees follow notes/trees.md so the spans
match what the parser produces; each phrase carries its true grounding.
"""
from __future__ import annotations

import random

from drake_dcg.corpus import wording
from drake_dcg.corpus.phrases import Node, Words, w
from drake_dcg.corpus.refer import Describer
from drake_dcg.corpus.templates import Goal, goal_constraints


class RealizeError(ValueError):
    """A goal that cannot be put into words in this scene (no unambiguous NP)."""


def _cdicts(goal: Goal) -> list[dict]:
    return [c.to_dict() for c in goal_constraints(goal)]


def _regions(region: str, targets) -> list[dict]:
    return [{"relation": region, "child": t} for t in targets]


# Verbs that read well with a robot part as their object ("move your hand to X").
_PART_MOVERS = ("move", "get", "bring", "put", "place", "raise", "hold", "steer")
# Subset of go verbs that read well before "away from" / "far from".
_AWAY_VERBS = ("go", "move", "walk", "drive", "run", "navigate", "travel", "head", "get", "roll", "steer",
               "proceed", "ride")
_SIDE_PREP_STARTS = ("to", "in", "behind", "on")  # "on": "get on the left side of X"
_NEAR_WEIGHTS = {"to": 5.0, "near": 3.0, "toward": 2.0, "towards": 2.0, "next to": 2.0, "close to": 2.0,
                 "by": 1.0, "beside": 1.0, "at": 0.4, "near to": 0.4, "over by": 0.5, "over near": 0.3,
                 "over next to": 0.3}


class Grammar:
    def __init__(self, words: Words, describer: Describer, rng: random.Random):
        self.words, self.d, self.rng = words, describer, rng

    def _np(self, targets) -> Node:
        said = getattr(self, "said", ())
        if said and tuple(targets) == tuple(said) and self.rng.random() < 0.85:  # named just before: a pronoun
            return Node("NP", [w("it" if len(targets) == 1 else "them", "PRP")], "objects", list(targets))
        node = self.d.conj_np(list(targets))
        if node is None:
            raise RealizeError(f"no unambiguous description of {', '.join(targets)}")
        return node

    def _verb(self, meaning: str, restrict: tuple[str, ...] | None = None) -> str:
        vs = list(self.words.verbs.get(meaning, ()))
        if restrict:
            vs = [v for v in vs if v in restrict] or vs
        # The meaning's own word is the most common choice (as in people's commands).
        if meaning in vs and self.rng.random() < 0.3:
            return meaning
        return self.rng.choice(vs)

    def _near_prep(self, exclude_starts: tuple[str, ...] = ("the",)) -> str:
        """A 'near' preposition, weighted towards the common ones ("to", "near", "next to")."""
        # "for" and "on" name the gripper's goals ("reach for X", "put your hand on X", corpus/wording.py)
        preps = self.words.preps_for("near", exclude_starts=(*exclude_starts, "for", "on"))
        weights = [_NEAR_WEIGHTS.get(p, 1.0) for p in preps]
        return self.rng.choices(preps, weights=weights, k=1)[0]

    def _pp(self, prep: str, np_node: Node, region: str, targets) -> Node:
        return Node("PP", [*self.words.prep_tokens(prep), np_node], "regions", _regions(region, targets))

    def _with_part(self, frame: str) -> Node:
        return Node("PP", [w("with", "IN"), self.d.part_np(frame)], "regions", [])

    # -- one goal -> one VP ------------------------------------------------
    def vp(self, goal: Goal) -> Node:
        r, words = self.rng, self.words
        round2 = wording.vp(self, goal)  # SPEC 8.1 / 8.4 goal kinds (corpus/wording.py)
        if round2 is not None:
            return round2
        k, xs = goal.kind, goal.targets
        cons = _cdicts(goal)
        if k == "go_near" or k == "approach":
            if k == "approach" or r.random() < 0.2:
                parts = [w(self._verb("approach"), "VB"), self._np(xs)]
            elif r.random() < 0.08:  # "bring yourself to X": a put verb with the base part
                prep = self._near_prep(("the", "toward", "towards", "at"))
                parts = [w(self._verb("put"), "VB"), self.d.part_np("base"), self._pp(prep, self._np(xs), "near", xs)]
            else:
                prep = self._near_prep()
                parts = [w(self._verb("go"), "VB")]
                if r.random() < 0.05:
                    parts.append(self.d.part_np("base"))
                parts.append(self._pp(prep, self._np(xs), "near", xs))
            return Node("VP", parts, "constraints", cons)
        if k == "go_side":
            prep = r.choice(words.preps_for(goal.side, starts=_SIDE_PREP_STARTS))
            parts = [w(self._verb("go"), "VB"), self._pp(prep, self._np(xs), goal.side, xs)]
            return Node("VP", parts, "constraints", cons)
        if k == "approach_side":
            prep = r.choice(words.preps_for(goal.side, starts=("the",)))
            verb = "approach" if r.random() < 0.6 else self._verb("approach")
            return Node("VP", [w(verb, "VB"), self._pp(prep, self._np(xs), goal.side, xs)], "constraints", cons)
        if k == "go_away":
            prep = r.choice(words.preps_for("far", exclude_starts=("clear", "your")))
            verb = self._verb("go", _AWAY_VERBS)
            parts = [w(verb, "VB")]
            if r.random() < 0.15:  # "move yourself away from X": the base part, as the gripper's twin
                parts.append(self.d.part_np("base"))
            parts.append(self._pp(prep, self._np(xs), "far", xs))
            return Node("VP", parts, "constraints", cons)
        if k == "leave":
            return Node("VP", [w(self._verb("leave"), "VB"), self._np(xs)], "constraints", cons)
        if k == "face":
            # "turn away from X" is facing away (SPEC 8.4, its own goal kind): not a way to say face X
            phrasal = [p for p in words.phrasal_for("face") if "away" not in p.split()]
            if phrasal and r.random() < 0.5:
                verb, *rest = r.choice(phrasal).split()
                prep = " ".join(rest)
                region = words.preps[prep][1] if prep in words.preps else "near"
                pp = self._pp(prep, self._np(xs), region, xs)
                parts = [w(verb, "VB")]
                if verb == "turn" and r.random() < 0.25:  # "turn your base toward X"
                    parts.append(self.d.part_np("base"))
                return Node("VP", [*parts, pp], "constraints", cons)
            return Node("VP", [w(self._verb("face"), "VB"), self._np(xs)], "constraints", cons)
        if k == "touch":
            parts = [w(self._verb("touch"), "VB"), self._np(xs)]
            if r.random() < 0.25:
                parts.append(self._with_part("gripper"))
            return Node("VP", parts, "constraints", cons)
        if k == "gripper_near":
            u = r.random()
            if u < 0.45:  # put your gripper near X
                verb = self._verb("put") if r.random() < 0.7 else r.choice(["move", "get"])
                prep = self._near_prep(("the", "toward", "towards", "at"))
                parts = [w(verb, "VB"), self.d.part_np("gripper"), self._pp(prep, self._np(xs), "near", xs)]
            elif u < 0.8:  # reach X with your hand
                verb = r.choice(["reach", "reach", "approach"])
                parts = [w(verb, "VB"), self._np(xs), self._with_part("gripper")]
            else:  # go to X with your gripper
                prep = self._near_prep(("the", "at"))
                parts = [w(self._verb("go", ("move", "go", "get")), "VB"),
                         self._pp(prep, self._np(xs), "near", xs), self._with_part("gripper")]
            return Node("VP", parts, "constraints", cons)
        if k == "gripper_away" and r.random() < 0.25:  # leave X with your hand
            parts = [w(self._verb("leave"), "VB"), self._np(xs), self._with_part("gripper")]
            return Node("VP", parts, "constraints", cons)
        if k == "gripper_stay_away" and r.random() < 0.3:  # avoid X with your gripper
            parts = [w(self._verb("stay_away"), "VB"), self._np(xs), self._with_part("gripper")]
            return Node("VP", parts, "constraints", cons)
        if k == "gripper_away":  # move your hand away from X
            prep = r.choice(words.preps_for("far", exclude_starts=("clear", "your")))
            verb = self._verb("go", ("move", "get", "move"))
            parts = [w(verb, "VB"), self.d.part_np("gripper"), self._pp(prep, self._np(xs), "far", xs)]
            return Node("VP", parts, "constraints", cons)
        if k == "gripper_stay_away":  # keep your gripper away from X
            phrasal = [p for p in words.phrasal_for("stay_away") if p.split()[0] == "keep"]
            verb, *rest = r.choice(phrasal or ["keep away from"]).split()
            parts = [w(verb, "VB"), self.d.part_np("gripper"), self._pp(" ".join(rest), self._np(xs), "far", xs)]
            return Node("VP", parts, "constraints", cons)
        if k == "stay_away":
            phrasal = words.phrasal_for("stay_away")
            if phrasal and r.random() < 0.5:
                verb, *rest = r.choice(phrasal).split()
                pp = self._pp(" ".join(rest), self._np(xs), "far", xs)
                return Node("VP", [w(verb, "VB"), pp], "constraints", cons)
            return Node("VP", [w(self._verb("stay_away"), "VB"), self._np(xs)], "constraints", cons)
        raise RealizeError(f"goal kind '{k}' is not a verb phrase goal")

    def sbar(self, goal: Goal) -> Node:
        r, words = self.rng, self.words
        round2 = wording.sbar(self, goal)
        if round2 is not None:
            return round2
        xs = goal.targets
        cons = _cdicts(goal)
        if goal.kind == "while_away":
            phrasal = words.phrasal_for("stay_away")
            if phrasal and r.random() < 0.7:
                verb, *rest = r.choice(phrasal).split()
                inner = Node("VP", [w(words.ing_form(verb), "VBG"),
                                    self._pp(" ".join(rest), self._np(xs), "far", xs)], "constraints", cons)
            else:
                inner = Node("VP", [w(words.ing_form(self._verb("stay_away")), "VBG"), self._np(xs)],
                             "constraints", cons)
            return Node("SBAR", [w("while", "IN"), inner], "constraints", cons)
        if goal.kind == "without_touching":
            verb = self._verb("touch", ("touch", "hit", "bump", "contact", "tap"))
            inner = Node("VP", [w(words.ing_form(verb), "VBG"), self._np(xs)], "constraints", cons)
            return Node("SBAR", [w("without", "IN"), inner], "constraints", cons)
        raise RealizeError(f"goal kind '{goal.kind}' is not a while/without modifier")

    def sentence(self, goals: list[Goal], modifier: Goal | None) -> Node:
        """S over one VP: a single goal, a VP conjunction, optionally with a while/without clause."""
        vps = []
        self.said = ()
        for g in goals:
            vps.append(self.vp(g))
            self.said = g.targets  # what a later pronoun may stand for
        if len(vps) == 1:
            top = vps[0]
        else:
            parts: list = []
            cons: list = []
            for i, v in enumerate(vps):
                if i:  # SPEC 8.4: "but" joins like "and" (mostly before a negated goal)
                    neg = goals[i].kind.startswith("dont")
                    parts.append(w("but" if self.rng.random() < (0.6 if neg else 0.05) else "and", "CC"))
                parts.append(v)
                cons.extend(v.value)
            top = Node("VP", parts, "constraints", cons)
        if modifier is not None:
            sb = self.sbar(modifier)
            if len(vps) == 1:
                top.parts.append(sb)
                top.value = [*top.value, *sb.value]
            else:
                top = Node("VP", [top, sb], "constraints", [*top.value, *sb.value])
        return Node("S", [top])
