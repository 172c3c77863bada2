"""Out-of-scope readings found on the parse tree, where the token rules of the lexicon's
`out_of_scope` section cannot see them.

A put verb (bring, place, hold, raise ...) moves a robot part in SPEC section 5 ("put your
gripper near X", "bring yourself to X"). Given a scene object as its object instead ("bring
the red box", "hold the yellow chair") it asks to carry that object, which SPEC section 3
puts out of scope: the user hears that, not a do-nothing grounding.
"""
from __future__ import annotations

from drake_dcg.language.errors import OutOfScopeError
from drake_dcg.language.phrase import Phrase
from drake_dcg.lexicon import Lexicon

CARRYING = "picking up or carrying objects"


def _carrying_rule(lex: Lexicon):
    for rule in lex.out_of_scope_rules():
        if rule.what == CARRYING:
            return rule
    return None


def carrying_request(tree: Phrase, lex: Lexicon) -> OutOfScopeError | None:
    """The first VP of `tree` whose put verb has a scene object as its object and names no robot part."""
    put = set(lex.verbs("put"))
    parts = set(lex.robot_parts())
    for vp in tree.walk():
        if vp.label != "VP":
            continue
        verb = next((t for t in vp.tokens if t.tag == "VB"), None)
        if verb is None or verb.word not in put:
            continue
        nps = [c for c in vp.children if c.label == "NP"]
        names_part = any(set(c.words) & parts for c in vp.children if c.label in ("NP", "PP"))
        if nps and not names_part:
            rule = _carrying_rule(lex)
            say = rule.say if rule else 'ask to reach or touch it instead (e.g. "touch the box")'
            return OutOfScopeError(f"{verb.word} {nps[0].text()}", verb.index, CARRYING, say)
    return None
