"""Out-of-scope readings found on the parse tree, where the token rules of the lexicon's
`out_of_scope` section cannot see them.

A put verb (bring, place, hold, raise ...) moves a robot part in SPEC section 5 ("put your
gripper near X", "bring yourself to X"). Given a scene object as its object instead ("bring
the red box", "hold the yellow chair") it asks to carry that object, which SPEC section 3
puts out of scope: the user hears that, not a do-nothing grounding.

A go verb (go, drive, roll, get, stop, wait ...) takes a place, never an object of its own:
"roll the barrel", "get the box" ask to move an object, "stop the crate" to stop one. Read
as "roll to the barrel" they would exit 0 with a goal the user did not give (the worst
defect), so they are refused with the words to type instead; so is a negated distance
("don't get closer than 40 cm to X"), whose negation and bound read against each other.
"""
from __future__ import annotations

from drake_dcg.language.errors import OutOfScopeError
from drake_dcg.language.phrase import Phrase
from drake_dcg.lexicon import Lexicon

CARRYING = "picking up or carrying objects"
MOVING_OBJECTS = "moving or stopping objects"
NEGATED = "negated commands"


def _carrying_rule(lex: Lexicon):
    for rule in lex.out_of_scope_rules():
        if rule.what == CARRYING:
            return rule
    return None


def out_of_scope_reading(tree: Phrase, lex: Lexicon) -> OutOfScopeError | None:
    """The first VP of `tree` that asks to move an object rather than the robot, None if none.

    A put verb whose object is a scene object and which names no robot part carries it; a go
    verb with any object but a robot part ("drive the robot to X" moves the robot) moves or
    stops that object.
    """
    put = set(lex.verbs("put"))
    go = set(lex.verbs("go"))
    parts = set(lex.robot_parts())
    for vp in tree.walk():
        if vp.label != "VP":
            continue
        negated = negated_distance(vp, lex)
        if negated is not None:
            return negated
        verb = next((t for t in vp.tokens if t.tag == "VB"), None)
        if verb is None or verb.word not in put | go:
            continue
        nps = [c for c in vp.children if c.label == "NP"]
        names_part = any(set(c.words) & parts for c in vp.children if c.label in ("NP", "PP"))
        if not nps or names_part:
            continue
        if verb.word in put:
            rule = _carrying_rule(lex)
            say = rule.say if rule else 'ask to reach or touch it instead (e.g. "touch the box")'
            return OutOfScopeError(f"{verb.word} {_head_np(nps[0]).text()}", verb.index, CARRYING, say)
        obj = _head_np(nps[0]).text()
        return OutOfScopeError(f"{verb.word} {obj}", verb.index, MOVING_OBJECTS,
                               f'the robot only moves itself; to move it there, name a place '
                               f'(e.g. "{verb.word} next to {obj}")')
    return None


def negated_distance(vp: Phrase, lex: Lexicon) -> OutOfScopeError | None:
    """A negated verb with a stated distance ("don't get closer than 40 cm to the fridge", "never go
    within 1 m of X"): SPEC 8.4 lists the negated places without distances, and "other negations
    exit 2". Grounded, the negation and the bound read against each other (a wrong answer), so
    the user hears the one way to say it."""
    particles = set(lex.function_words("negation_particles"))
    negation = particles | set(lex.function_words("negation_auxiliaries"))
    neg = [t for t in vp.tokens if t.word in negation]
    place = next((c for c in vp.children if c.label == "PP" and any(t.tag == "CD" for t in c.tokens)), None)
    if not any(t.word in particles for t in neg) or place is None:
        return None
    number = " ".join(t.word for t in place.tokens if t.tag in ("CD", "NN"))
    obj = place.children[0].text() if place.children else "it"
    phrase = " ".join(t.word for t in neg).replace(" n't", "n't")  # as typed: "don't", "do not", "never"
    return OutOfScopeError(phrase, neg[0].index, NEGATED,
                           f'say the distance to keep instead (e.g. "stay at least {number} from {obj}")')


def _head_np(np: Phrase) -> Phrase:
    """The object itself of a described NP ("the barrel" of "the barrel over to the crate")."""
    while np.children and np.children[0].label == "NP":
        np = np.children[0]
    return np


def carrying_in_words(words: list[str], index: list[int], lex: Lexicon) -> OutOfScopeError | None:
    """A put verb followed by an object's noun phrase in a sentence the grammar cannot take ("put
    the ball in the box", "put the red box up on the table"): carrying, said as such rather than as
    a grammar error, since no rewording of the place would make it a request the robot can do."""
    put = set(lex.verbs("put"))
    parts = set(lex.robot_parts())
    describing = set(lex.colors) | set(lex.size_adjectives()) | set(lex.function_words("determiners"))
    for i, word in enumerate(words):
        if word not in put:
            continue
        j = i + 1
        while j < len(words) and words[j] in describing:
            j += 1
        if j == i + 1 or j >= len(words) or words[j] in parts or lex.type_of_noun(words[j]) is None:
            continue
        rule = _carrying_rule(lex)
        say = rule.say if rule else 'ask to reach or touch it instead (e.g. "touch the box")'
        return OutOfScopeError(" ".join(words[i:j + 1]), index[i], CARRYING, say)
    return None
