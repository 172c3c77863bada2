"""SPEC 9.8's phrases read around the DCG: picking up, putting, bringing, and their refusals.

What this is (the honest design of this round): a documented rule layer like
inference.places. The DCG still grounds every noun phrase (each one as the model reads
"go to NP", so the model's referring expressions, colours, sizes and relations pick the
object) and every clause that is not a manipulation clause (motion, sides, stages). The
manipulation stages themselves are built here from the verb and the preposition:

- pick up / grab / take / lift / get / fetch / grasp / hold X (also "pick X up", "take X off
  Y" with Y X's support) -> a stage ending with holding(gripper, X, terminal, active);
- put / place / set / drop / leave / stack / stick / pop / set down X on / onto / on top of Y
  -> on(X, Y); X next to / near / by / beside Y -> proximity(X, Y); X left of / right of /
  behind / in front of Y -> proximity(X, Y) and side(X, Y) in SPEC 9.1's frames; X between Y
  and Z -> between(X, Y, Z); "put X down", "drop it", "let go", "put it down" -> on(X, the
  surface below it, else the floor). When X is not held, a pick-up stage comes first;
- bring / take / carry / move X to Y -> pick up X, then on(X, Y) for a surface Y, else
  proximity(X, Y); with a place phrase, as put;
- a held object stays held (holding(gripper, X, path, active)) in every stage between its
  pick-up and its put; "and" between manipulation verbs makes stages, "go to X and grab it"
  is one stage; "it" / "that" is the object the previous stage moved (the held one after a
  pick-up), else the object the previous clause named.

Refusals (exit 2, SPEC 9.7's kinds on `ManipulationError.kind`): not-graspable, too-high,
occupied, not-a-surface (messages from scene.graspability, the one source), container,
two-objects, no-person, cannot-do ("open your hand", swap, tidy up, clear), no-referent.

In a scene with a block-type object, "block" / "cube" name blocks (`block_words`); in one
without, they keep section 3's meaning (boxes), so earlier case files keep their answers.
An instruction with no manipulation clause is not touched: `ground_manipulation` returns None.

What the DCG grounds itself (issue 20) and what stays a rule:
- learned: the noun phrases of the new types in schema-3 scenes (corpus C trains the NP factors);
  holding(gripper, X) is a variable of the DCG's symbol space, only for objects the gripper can
  take (inference.space, pruning by scene.graspability) and only active, learned from corpus C's
  pick-up verb phrases; a verb the DCG is taught ("snag the cup", tutorial 10) grounds to it, and
  `_motion` reads such a grounding as a pick-up stage (held object, "it", held on the way).
- learned: on(X, Y) and proximity(X, Y) with the object placed as parent are variables of the
  symbol space too (`SpaceConfig.object_signatures`: X graspable, Y a landmark the words can name,
  only active; the verb phrase evaluates the pairs its object and place phrases grounded, so it
  stays linear in the scene), learned from corpus C's put verb phrases. A put clause "VERB X on /
  onto / on top of / next to / near / by / beside Y" is grounded by the DCG (`_dcg_place`: its
  verb phrase with X fixed to the object the stage reader found); its on() / proximity() is the
  stage's goal when it is the one the rule reads (the landmark the "go to Y" reading found), and
  `Grounding.extra["placed_by"]` says "dcg". Fallback, said as "rule": a model without those
  variables (saved before them, or another kind), a place word or verb corpus C does not write,
  the floor (no lexicon noun, so no symbol of the DCG), a DCG reading that differs from the rule's.
- rule: the parser (the words' lexicon and grammar, owned by the front end) refuses "pick up",
  "grab", "put X on Y" ... as out of scope for every model trained before schema 3, so the clauses
  are found here by their verbs; the stage structure (the implicit pick-up before a put, the held
  object kept held, "it" for the held object) is SPEC 9.8's fixed reading, not an ambiguity a
  factor should weigh; SPEC 9.1's sides and 9.3's between of an object placed (frames and their
  questions, as inference.places builds them for the base); and the refusals name exact
  measurements (widths, heights) that come from scene.graspability.
"""
from __future__ import annotations

import re
import time
from dataclasses import replace

from drake_dcg.inference.errors import ManipulationError  # noqa: F401 (defined there, imported from here too)
from drake_dcg.inference.result import Grounding
from drake_dcg.scene.graspability import grasp_problems, place_problems
from drake_dcg.scene.schema import SURFACE_TYPES
from drake_dcg.symbols import (FLOOR, MAX_STAGES, START, Constraint, find_conflicts, stages_of,
                               with_implicit_constraints)
from drake_dcg.world import WorldModel

PICK_VERBS = ("pick up", "pick", "grab", "take", "lift", "get", "fetch", "grasp", "hold", "grip", "snatch")
PUT_VERBS = ("set down", "put down", "put", "place", "set", "drop", "stack", "stick", "pop", "lay")
# "leave X" is section 5's "go away from X" ("leave the red box near the table"); it is a put verb
# only as "leave X on Y" with X an object the robot can pick up (`_leave_as_put`).
# Put verbs of other Englishes (issue 20): Indian English "keep X on Y" (keep = put; "keep away from
# X" stays SPEC 8.4's keep-away), French L1 "pose X on Y" (poser), Australian "chuck X on Y"; each is
# a put verb only before an object the robot can pick up (or "it") and a place (`_leave_as_put`).
PUT_ALIASES = ("keep", "pose", "chuck")
BRING_VERBS = ("bring", "take", "carry", "move", "fetch", "transport", "deliver")
NO_MEANING = ("swap", "tidy up", "tidy", "clear", "clean up", "sort", "organise", "organize", "arrange",
              "rearrange", "exchange", "switch")
_NP_START = r"(?:the|a|an|this|that|it|them|those|these|all|both|every|each|some|any|one|my)\b"
_ROBOT_PART = re.compile(r"^(?:your|its|the robot's|the robots)\b|^(?:the )?(?:gripper|hand|arm|base|robot|yourself)\b")
_PLACE = (r"(?P<prep>on top of|onto|on to|on|next to|near to|near|by|beside|close to|"
          r"to the left of|to the right of|left of|right of|on the left of|on the right of|behind|"
          r"in front of|between|in|into|inside|inside of|within)")
_SIDE_WORDS = {"to the left of": "left", "left of": "left", "on the left of": "left",
               "to the right of": "right", "right of": "right", "on the right of": "right",
               "behind": "back", "in front of": "front"}
_NEAR_WORDS = ("next to", "near to", "near", "by", "beside", "close to")
_ON_WORDS = ("on top of", "onto", "on to", "on")
_CONTAINER_WORDS = ("in", "into", "inside", "inside of", "within")
_STAGE_MARK = re.compile(r"\s*(?:,\s*(?:and\s+)?then|\band then\b|\bthen\b|\.(?=\s|$)|;|,\s*now\b|\bnow\b|"
                         r"(?:,\s*)?(?:and )?after that\b|(?:,\s*)?(?:and )?afterwards\b)\s*")
# letting go of a held object, not placing one ("drop the cup", "release it", "let go of the can")
_LETTING_GO = re.compile(r"^(?:drop|release|let go of) ")
_PRONOUN = re.compile(r"^(?:it|that|that one|this|this one)$")
_PLURAL_HINT = re.compile(r"\b(?:all|both|every|each|them|those|these|two|three|several)\b| and ")


# a part of a surface ("the other end of the table", "the edge of the shelf"): not a SPEC 9.8 place
_SURFACE_WORDS = r"(?:table|desk|counter|bench|worktop|shelf|rack)s?"
_PART_OF = re.compile(r"\bthe (?:(?:far|other|opposite|near|left|right|front|back) )?(?:end|edge|middle|corner|centre|center)"
                      r"s? of the [a-z ]+"
                      # a side of a surface's top: "on the left side of the table", "the table's left side"
                      # (the DCG read it as the table, the side dropped); a side of any other object is
                      # SPEC 9.1's place beside it
                      r"|\bthe (?:(?:far|other|opposite|near|left|right|front|back|left hand|right hand) )?side of the "
                      r"(?:[a-z]+ ){0,2}?" + _SURFACE_WORDS + r"\b"
                      r"|\bthe (?:[a-z]+ )?" + _SURFACE_WORDS + r" ?'s (?:(?:far|other|near|left|right|front|back) )?"
                      r"(?:side|end|edge|middle|corner|centre|center|top)\b"
                      # after the surface: "on the shelf, at the left side", "on the table in the middle of it"
                      r"|\bon (?:the |its )?(?:[a-z]+ ){0,2}?" + _SURFACE_WORDS + r",? (?:at|on|in|to) (?:the|its) "
                      r"(?:(?:far|other|near|left|right|front|back|left hand|right hand) )?"
                      r"(?:side|end|edge|middle|corner|centre|center)\b(?: of it\b|(?! of\b))")

# "on the left side of Y" for an object Y that is no table or shelf: beside it (SPEC 9.1), never on
# it ("put the cup on the floor on the left side of the red box" was put on the box, the side dropped)
_ON_SIDE = re.compile(r"\bon (?:the |its )?(left|right|front|back|far) (?:hand )?side of\b")
_SIDE_AS = {"left": "left of", "right": "right of", "front": "in front of", "back": "behind", "far": "behind"}


def _verb_alt(verbs) -> str:
    return "|".join(re.escape(v) for v in sorted(verbs, key=len, reverse=True))


_PICK = re.compile(rf"^(?P<verb>{_verb_alt(PICK_VERBS)}) (?P<np>{_NP_START}.*?)(?: up)?"
                   r"(?: (?:off|from|off of) (?P<support>.+)| of (?P<support_of>(?:the )?(?:floor|ground)))?$")
_PICK_UP_AFTER = re.compile(rf"^(?:pick|lift) (?P<np>{_NP_START}.*?) up(?: (?:off|from|off of) (?P<support>.+))?$")
_PUT = re.compile(rf"^(?P<verb>{_verb_alt(PUT_VERBS)}) (?P<np>{_NP_START}.*?)(?: down)? {_PLACE} (?P<place>.+)$")
_PUT_DOWN = re.compile(rf"^(?:(?:put|set|lay) (?P<np1>{_NP_START}.*?) down|(?:put|set|lay) down (?P<np2>{_NP_START}.*)|"
                       rf"drop (?P<np3>{_NP_START}.*)|release (?P<np4>{_NP_START}.*)|let go(?: of (?P<np5>.+))?|"
                       r"let (?P<np6>it) go)$")
_PUT_BACK = re.compile(rf"^(?:put|set|place) (?P<np>{_NP_START}.*?) back(?: down)?(?: where (?:it|you found it|it was))?$")
_BRING = re.compile(rf"^(?P<verb>{_verb_alt(BRING_VERBS)}) (?P<np>{_NP_START}.*?)(?: over| back)? "
                    rf"(?:(?P<to>to|over to|up to|across to|toward|towards) (?P<dest>.+)|{_PLACE} (?P<place>.+))$")
_NO_PERSON = re.compile(r"^(?:bring|get|hand|give|fetch|pass|take|grab|carry) (?:me|us)\b|\bto (?:me|us)$|"
                        r"^(?:bring|give|hand|pass) (?:it|that|.+?) (?:to|over to) (?:me|us)\b")
_GRIPPER_ALONE = re.compile(r"^(?:open|close|shut|release|relax)(?: up)? (?:your |the |its )?(?:hand|gripper|fingers|claw)s?$")
# A trailing participle giving the moved object another place ("..., placing it next to the can").
_SECOND_PLACE = re.compile(r" (?P<part>(?:placing|putting|setting|leaving|laying|dropping|stacking|moving|bringing|"
                           r"carrying) (?:it|them|that|this)\b.*)$")
_PUT_NOWHERE = re.compile(rf"^(?:{_verb_alt(PUT_VERBS)}) (?P<np>{_NP_START}.*)$")


# Courtesy at either end that the front end keeps for the parser (it ignores them).
_COURTESY = re.compile(r"^(?:please|kindly)\s+|(?:,?\s*(?:please|kindly|thanks|thank you(?: very much)?|"
                       r"thanks a lot|cheers|for me|if you can|if you could))+$")
# A verb that starts a new sentence after the front end dropped its full stop ("grab the block. now put
# it on the box" reaches here as "grab the block put it on the box").
_SENTENCE_VERB = re.compile(r" (?=(?:put|place|pick|grab|bring|carry|stack|drop|lift|grasp|fetch|go|drive|"
                            r"head|come|let go|release|set|stick|pop|leave|take|get|hold|move|lay|keep|pose|chuck) )")


def refuse_gripper_alone(instruction: str) -> None:
    """SPEC 9.8: "open your hand" / "close the gripper" on its own is not modelled (checked before
    SPEC 9.4's "cannot open objects", which would call the hand an object)."""
    text = _COURTESY.sub("", re.sub(r"\s+", " ", instruction.strip().lower()).rstrip(".!? "))
    text = re.sub(r"^(?:can|could|would|will) you (?:please )?", "", text)
    if _GRIPPER_ALONE.match(text):
        raise ManipulationError("cannot-do", f"'{instruction.strip()}': opening or closing the gripper on its own is "
                                f"not modelled; say what to pick up or where to put it", instruction)


def block_words(text: str, world: WorldModel) -> str:
    """SPEC 9.8: in a scene with a block-type object, "block" / "cube" name blocks ("brick" is
    the lexicon's block word); without one they keep naming boxes (section 3)."""
    if not any(o.type == "block" for o in world.objects):
        return text
    return re.sub(r"\b(block|cube)(s?)\b", lambda m: "brick" + m.group(2), text)


def _clauses(text: str) -> list[str]:
    """Stage clauses: SPEC 8.2's markers, and "and" before a verb (SPEC 9.8: stages in order)."""
    out = []
    verbs = _verb_alt(set(PICK_VERBS + PUT_VERBS + BRING_VERBS + NO_MEANING + PUT_ALIASES) | {"go", "come", "drive", "head",
                                                                              "release", "let go", "let", "open",
                                                                              "close", "face", "turn", "touch"})
    for c in (p for q in _STAGE_MARK.split(text) for p in _split_sentences(q)):
        c = c.strip(" ,")
        if not c:
            continue
        parts = [p.strip(" ,") for p in re.split(rf",? and (?=(?:then )?(?:{verbs})\b)", c) if p.strip(" ,")]
        joined = parts[:1]
        for p in parts[1:]:
            # section 5's "and" is kept between motion verbs, and "go to X and grab it" is one stage
            if not _is_manipulation(_aliased(joined[-1])) and (not _is_manipulation(_aliased(p)) or _is_pick(p)):
                joined[-1] = f"{joined[-1]} and {p}"
            else:
                joined.append(p)
        out.extend(joined)
    return out


def _aliased(clause: str) -> str:
    """A clause headed by a put verb of another English ("keep X on Y") as "put X on Y", to tell
    clauses apart (whether it is a put is decided later, `_leave_as_put`)."""
    verb = clause.split(" ", 1)[0]
    return "put" + clause[len(verb):] if verb in PUT_ALIASES else clause


def _motion_pick(clause: str) -> tuple[str, str] | None:
    """(motion, pick) of "go to the hammer and grab it", else None."""
    m = re.match(rf"^(?P<motion>.+?),? and (?P<pick>(?:{_verb_alt(PICK_VERBS)}) .+)$", clause)
    if m and not _is_manipulation(m.group("motion")) and _is_pick(m.group("pick")):
        return m.group("motion"), m.group("pick")
    return None


def _is_pick(clause: str) -> bool:
    m = _PICK.match(clause)
    return bool(m) and not _ROBOT_PART.match(m.group("np")) and not _BRING.match(clause) and not _PUT.match(clause)


def _split_sentences(text: str) -> list[str]:
    """At a sentence verb that does not follow "and" / "then" / another verb (those keep their reading)."""
    out, start = [], 0
    for m in _SENTENCE_VERB.finditer(text):
        before = text[start:m.start()].split()
        if before and before[-1] not in ("and", "then", "to", "and", "or", "you", "i", "not", "n't", "will",
                                         "please", "go", "come", "let"):
            out.append(text[start:m.start()])
            start = m.start() + 1
    out.append(text[start:])
    return out


def _leave_as_put(clause: str, reader) -> str:
    """ "leave X on Y" (and PUT_ALIASES' "keep X on / next to Y") as "put X ..." when X can be picked
    up; any other "leave" / "keep" clause as it is ("keep away from the chair")."""
    verb = clause.split(" ", 1)[0]
    if verb not in ("leave", *PUT_ALIASES) or " " not in clause:
        return clause
    rest = clause[len(verb) + 1:]
    if verb != "leave":  # "keep it side of the can" (Indian English): beside it
        rest = re.sub(r"^((?:it|that|this|the [a-z ]+?) )(?:on the |at the |by the )?side of ", r"\1beside ", rest)
    m = _PUT.match("put " + rest)
    if not m or _ROBOT_PART.match(m.group("np")) or (verb == "leave" and m.group("prep") not in _ON_WORDS):
        return clause
    if _PRONOUN.match(m.group("np")):  # "grab the cup and leave it on the box": the held object is put
        return "put " + rest
    try:
        x = reader.one(m.group("np"), None)
    except ValueError:
        return clause
    return "put " + rest if x != FLOOR and not grasp_problems(reader.world, x) else clause


_OBJECTLESS_PUT = re.compile(rf"^((?:{_verb_alt(PUT_VERBS + PUT_ALIASES)})(?: down)?) (?={_PLACE.replace('?P<prep>', '')} )")


def _held_put(clause: str) -> str:
    """A put verb with no object right before a place ("take the cup put on the shelf", "pick the
    block, keep on top of the box"): after a pick-up it puts the held object ("put it on ..."), as
    SPEC 9.8's "it" would; never read as the gripper touching the place."""
    clause = _OBJECTLESS_PUT.sub(r"\1 it ", clause)
    verb = clause.split(" ", 1)[0]
    return "put" + clause[len(verb):] if verb in PUT_ALIASES and clause.startswith(f"{verb} it ") else clause


_PUT_TO = re.compile(rf"^(?:{_verb_alt(PUT_VERBS + PUT_ALIASES)}) (?P<np>{_NP_START}.*?) (?:down )?to (?!the (?:left|right)\b)(?=.)")


def _put_to_as_move(clause: str) -> str:
    """ "put X to Y" (Mandarin / Spanish L1: 放到, poner en): as "move X to Y", SPEC 9.8's bring rule
    (on Y when Y is a surface, else next to it); "put X to the left of Y" stays a side place."""
    m = _PUT_TO.match(clause)
    return "move " + clause[clause.index(" ") + 1:] if m and not _ROBOT_PART.match(m.group("np")) else clause


def _fronted_object(clauses: list[str], lexicon) -> tuple[list[str], str | None]:
    """ "red cup, put it to shelf", "the blue block, put on top of the yellow block": an object phrase
    with no verb before a put / pick-up of "it" (or of nothing) is that verb's object (a Mandarin
    topic, 把-like fronting); a verbless object phrase is otherwise "go to" it (SPEC 9.4)."""
    if len(clauses) < 2 or not clauses[0]:
        return clauses, None
    first, second = clauses[0], clauses[1]
    head = first.split()[0]
    if "VB" in lexicon.tags(head) or _is_manipulation(first) or not re.match(r"^[a-z]", head):
        return clauses, None
    np_text = first if "DT" in lexicon.tags(head) else f"the {first}"
    verbs = _verb_alt(PUT_VERBS + PUT_ALIASES + PICK_VERBS + BRING_VERBS)
    m = re.match(rf"^({verbs})((?: up| down)?) (?:it|that) (.+)$", second) or \
        re.match(rf"^({_verb_alt(PUT_VERBS + PUT_ALIASES)})((?: down)?) (?=(?:{_PLACE.replace('?P<prep>', '?:')}) )(.+)$",
                 second)
    if m is None:
        return clauses, None
    verb = "put" if m.group(1) in PUT_ALIASES else m.group(1)
    return [f"{verb}{m.group(2)} it {m.group(3)}", *clauses[2:]], np_text


_NOT_TOUCHING = re.compile(r",? (?:and |but )?(?:do n't|don't|dont|do not|never|without) (?:go )?(?:touch|touching|hit|hitting|"
                           r"knock|knocking|bump|bumping)(?: into)? (?P<np>(?:the|that|this) [a-z ]+?)(?: over)?$")


def _not_touching(text: str) -> tuple[str, str | None]:
    """ "put the block on the shelf and don't touch the chair", "... and dont knock the can over": a
    trailing "don't touch / hit / knock (over) Y" means only Y's implicit constraint (SPEC 9.6:
    contact(robot, Y, path, inverted), which the set holds for every object not moved), so it is
    taken off the request and Y is checked to be an object the request does not move."""
    m = _NOT_TOUCHING.search(text)
    if m is None or m.start() == 0:
        return text, None
    return text[:m.start()], m.group("np")


_VERBLESS_ON = re.compile(r"^(?P<np>(?!(?:go|come|move|drive|head|turn|face|stop|stay|wait)\b)[a-z][a-z ]*?) "
                          r"(?:please )?(?P<prep>on top of|onto|on|to) (?P<place>[a-z][a-z ]*)$")


def _verbless_put(clause: str, reader) -> str:
    """ "red cup on floor", "the yellow block please on the counter", "blue block on top of yellow
    block": an object phrase and "on Y" with no verb is putting it on Y (a request of what should be
    where) when it can be picked up, Y is a surface and it does not rest on Y already (then "the cup
    on the table" describes the cup: SPEC 9.4's "go to" it). Any other clause as it is."""
    m = _VERBLESS_ON.match(clause)
    if m is None or "VB" in reader.lex.tags(m.group("np").split()[0]):
        return clause  # "walk to the ball": a verb, not an object phrase
    np_text, place = (t if re.match(rf"^{_NP_START}", t) else f"the {t}" for t in (m.group("np"), m.group("place")))
    floor_then = re.match(r"^(?:the )?(?:floor|ground) (?P<rest>.+)$", place)
    if m.group("prep") == "to" and floor_then:  # "yellow block to floor near red box": the floor's second place
        if not re.match(rf"^{_PLACE}\b", floor_then.group("rest")) or not _verbless_object(np_text, reader):
            return clause
        return f"move {np_text} to {place}"
    surface_word = re.match(r"^(?:the )?(?:floor|ground)$", place)
    head = re.sub(r"^(?:the )?", "", place).split()[0]
    if not surface_word and reader.lex.tags(head) and "NN" not in reader.lex.tags(head) and \
            "JJ" not in reader.lex.tags(head) and head not in {w for n in reader.world.names for w in n.split("_")}:
        return clause  # "the box on your left": no surface phrase
    if re.search(r"\b(?:next|near|by|beside|behind|left|right|front|between|close|from|of|at|in|away)\b", place):
        return clause  # a second place ("on the counter next to the can"): its verb reading has no verb to keep
    shown = len(reader.groundings)
    try:
        x = reader.one(np_text, None)
        y = FLOOR if surface_word else reader.one(place, None)
    except ValueError:
        return clause
    finally:
        del reader.groundings[shown:]
    w = reader.world
    if m.group("prep") == "to":  # "red cup to white counter": SPEC 9.8's bring rule (on a surface, else by it)
        return clause if x == FLOOR or y == x or grasp_problems(w, x) else f"move {np_text} to {place}"
    if x == FLOOR or y == x or grasp_problems(w, x) or (w.object(x).rests_on or FLOOR) == y or place_problems(w, y):
        return clause
    return f"put {np_text} {m.group('prep')} {place}"


def _verbless_object(np_text: str, reader) -> bool:
    """Does the phrase name one object the robot can pick up (grounded, never shown)?"""
    shown = len(reader.groundings)
    try:
        x = reader.one(np_text, None)
    except ValueError:
        return False
    finally:
        del reader.groundings[shown:]
    return x != FLOOR and not grasp_problems(reader.world, x)


def _plain_order(text: str) -> str:
    """Words that order or repeat what the stages say anyway (SPEC 8.2: stages are in order):
    "first bring X to Y, then Z also to Y" -> "bring X to Y, then Z to Y"; and an apposition that
    names the place again ("on the counter, the white one" -> "on the white counter")."""
    text = re.sub(r"^(?:first(?: of all)?|firstly|at first),? (?=(?:[a-z]+ )?(?:"
                  rf"{_verb_alt(PICK_VERBS + PUT_VERBS + BRING_VERBS + PUT_ALIASES)})\b)", "", text)
    text = re.sub(r"(?<=[a-z]) (?:also|too|as well)\b(?= (?:to|on|onto|put|place|keep|in|next|near|by|beside)\b|$)",
                  "", text)
    return re.sub(r"\bthe ([a-z]+),? the ([a-z]+) one\b", r"the \2 \1", text)


def _gapped(clauses: list[str]) -> list[str]:
    """ "bring the yellow block to the shelf, then the blue block to the shelf": the verb carries over
    to an object phrase and a place with none (SPEC 8.2), from a put or bring clause only."""
    out: list[str] = []
    for c in clauses:
        prev = out[-1].split(" ", 1)[0] if out else None
        if prev in PUT_VERBS + BRING_VERBS + PUT_ALIASES and re.match(r"^(?:the|a|an)\b", c) and \
                re.search(rf" (?:to|{_PLACE.replace('?P<prep>', '?:')}) ", c):
            c = f"{prev} {c}"
        out.append(c)
    return out


def _fronted_later(clauses: list[str], lexicon) -> list[str]:
    """A fronted object after the first clause ("..., then yellow block put on shelf"): the put's
    object, written in (only a plain object phrase: no place words in it)."""
    out: list[str] = []
    k = 0
    while k < len(clauses):
        if k + 1 < len(clauses) and k > 0 and not re.search(r"\b(?:on|of|at|in|near|by|next|from|to)\b", clauses[k]):
            merged, np_text = _fronted_object([clauses[k], clauses[k + 1]], lexicon)
            if np_text is not None:
                verb, rest = merged[0].split(" it ", 1)
                out.append(f"{verb} {np_text} {rest}")
                k += 2
                continue
        out.append(clauses[k])
        k += 1
    return out


def _is_manipulation(clause: str) -> bool:
    if _GRIPPER_ALONE.match(clause) or _NO_PERSON.search(clause) or _PUT_DOWN.match(clause) or _PUT_BACK.match(clause):
        return True
    if re.match(rf"^(?:{_verb_alt(NO_MEANING)})\b", clause):
        return True
    for rx in (_PICK_UP_AFTER, _PUT, _BRING, _PICK, _PUT_NOWHERE):
        m = rx.match(clause)
        if m and not _ROBOT_PART.match(m.group("np")):
            return True
    return False


class _Reader:
    """Finds the objects of noun phrases with the model (each as "go to NP")."""

    def __init__(self, model, world: WorldModel, ground_dcg, lexicon):
        self.model, self.world, self.ground_dcg, self.lex = model, world, ground_dcg, lexicon
        self.groundings: list[Grounding] = []
        self.np_trees: dict[str, str] = {}  # phrase as said -> its NP's bracketing (the "go to NP" parse)

    def one(self, np_text: str, antecedent: str | None) -> str:
        np_text = np_text.strip()
        if _PRONOUN.match(np_text):
            if antecedent is None:
                raise ManipulationError("no-referent", f"'{np_text}' refers to nothing said before it: name the object",
                                        np_text)
            return antecedent
        if np_text in ("the floor", "floor", "the ground", "ground"):
            return FLOOR
        if _PLURAL_HINT.search(" " + np_text + " ") or self._plural(np_text):
            raise ManipulationError("two-objects", f"'{np_text}' names more than one object; the gripper holds one "
                                    f"at a time: name one object per stage", np_text)
        said = block_words(np_text, self.world)
        chosen = _chosen(np_text, self.world) or _chosen(said, self.world)
        if chosen is not None:  # SPEC 9.7: an answered question fixed this phrase's object
            self._shown(said, chosen)
            return chosen
        try:
            g = self.ground_dcg(self.model, f"go to {said}", self.world)
        except ValueError as e:  # the message names the phrase as typed ("the block", not "the brick")
            if said != np_text and e.args:
                e.args = (str(e.args[0]).replace(said, np_text), *e.args[1:])
            raise
        if len(g.alternative_sets) > 1:  # "the cup or the can", "a brick" (two bricks): never one silently
            raise _choice_of_objects(np_text, g)
        names = list(dict.fromkeys(c.child for c, _ in g.constraints if c.relation == "proximity"
                                   and c.expression == "active" and c.child != START))
        if len(names) != 1:
            raise ManipulationError("no-referent", f"'{np_text}' names no one object", np_text)
        # only its noun phrases are shown: "go to" is how the object is found, not what was asked
        self.groundings.append(replace(g, phrases=tuple(pg for pg in g.phrases if pg.label == "NP")))
        np_tree = _np_of_go_to(g)
        if np_tree is not None:
            self.np_trees[np_text] = np_tree
        return names[0]

    def _shown(self, said: str, chosen: str) -> None:
        """The chosen object's phrase among the groundings shown, where the model reads it so."""
        try:
            g = self.ground_dcg(self.model, f"go to {said}", self.world)
        except ValueError:
            return
        if len(g.alternative_sets) == 1 and chosen in {c.child for c, _ in g.constraints}:
            self.groundings.append(replace(g, phrases=tuple(pg for pg in g.phrases if pg.label == "NP")))

    def _plural(self, np_text: str) -> bool:
        plurals = set(self.lex.plurals()) | {"blocks", "cubes", "bricks"}
        return any(w in plurals for w in np_text.split())


def _np_of_go_to(g: Grounding) -> str | None:
    """The bracketed NP of a "go to NP" parse (the one place phrase's noun phrase), or None."""
    tree = getattr(g, "parse", None)
    if tree is None:
        return None
    pps = [p for p in tree.walk() if p.label == "PP"]
    if len(pps) != 1:
        return None
    nps = [c for c in pps[0].children if c.label == "NP"]
    return nps[0].bracketed() if len(nps) == 1 else None


# SPEC 9.8's put verbs and place words the DCG's verb-phrase factor learned from corpus C's put
# clauses (corpus.manipulation writes them with these tags): their on(X, Y) / proximity(X, Y) is the
# DCG's own grounding (`_dcg_place`).
_DCG_PUT_VERBS = ("put", "place", "set", "drop", "leave", "stack", "stick", "pop")
_DCG_PLACE_WORDS = {"on": "(IN on)", "onto": "(IN onto)", "on top of": "(IN on) (NN top) (IN of)",
                    "next to": "(JJ next) (TO to)", "near": "(IN near)", "by": "(IN by)", "beside": "(IN beside)"}


def _dcg_place(reader: "_Reader", x: str, verb: str, prep: str, place: str) -> Constraint | None:
    """The DCG's own grounding of the put clause "VERB X PREP PLACE": the verb-phrase factor's one
    on(X, Y) or proximity(X, Y) (SPEC 9.8's object-parent variables, inference.space), with X fixed
    to the object the stage reader found (it binds "it" to the held object) and PLACE's noun phrase
    as the "go to" parse read it. None when the model has no such variables, the clause is not of
    the shape corpus C taught, or the DCG's reading is not one such constraint: the rule's reading
    is the fallback (`_place`)."""
    from drake_dcg.inference.dcg import DCG
    from drake_dcg.inference.errors import GroundingError
    from drake_dcg.inference.examples import phrase_from_bracketed

    model = reader.model
    if not isinstance(model, DCG) or not getattr(model.space_config, "object_signatures", ()):
        return None
    y_np = reader.np_trees.get(place.strip())
    if prep not in _DCG_PLACE_WORDS or y_np is None:
        return None
    verb = verb if verb in _DCG_PUT_VERBS else "put"
    bracketed = f"(S (VP (VB {verb}) (NP (DT the) (NN thing)) (PP {_DCG_PLACE_WORDS[prep]} {y_np})))"
    try:
        tree = phrase_from_bracketed(bracketed)
        x_np = next(p for p in tree.walk() if p.label == "NP")
        g = model.ground(f"{verb} {x} {prep} {place}", reader.world, parses=[tree],
                         referents={("NP", x_np.span): x})
    except (GroundingError, ValueError):
        return None
    placed = [c for c, _ in g.constraints if not c.is_implicit_collision]
    if len(placed) != 1 or placed[0].parent != x or placed[0].relation != ("on" if prep in _ON_WORDS else "proximity"):
        return None
    return placed[0]


def _chosen(np_text: str, world: WorldModel) -> str | None:
    """The object an answer to a question (SPEC 9.7, inference.choices) fixed for this phrase."""
    from drake_dcg.inference.choices import current

    name = current().object_for(np_text)
    return name if name in world.names else None


def _choice_of_objects(np_text: str, g: Grounding):
    """A phrase that leaves the choice of object to the robot ("the cup or the can", "a brick" with
    two bricks): the gripper takes one, so it is a question (SPEC 9.7), each object an option."""
    from drake_dcg.inference.errors import AmbiguousReferenceError

    names = list(dict.fromkeys(c.child for s in g.alternatives or (g.constraints,) for c, _ in s
                               if c.relation == "proximity" and c.expression == "active" and c.child != START))
    return AmbiguousReferenceError(f"'{np_text}' leaves the choice of object to the robot; picking up and putting "
                                   f"take one object: say which one", np_text, tuple(names))


class _State:
    """What the clauses so far did: the stages, the held object, the last object moved or named."""

    def __init__(self, world: WorldModel):
        self.world = world
        self.stages: list[list[Constraint]] = []
        self.held: str | None = None
        self.last: str | None = None     # the object the previous stage moved, else the one it named
        self.since_pick_moved = False    # the base went somewhere since the pick-up
        self.base_at: str | None = None  # the landmark of the last motion stage
        self.brought: tuple[str, str] | None = None  # (X, S) when the last stage put X on S by "take X to S"
        self.refined: list[str] = []  # the surfaces S of such places a later put refined (refine_brought)
        self.placed_by: list[str] = []  # per on / next-to place: "dcg" (the DCG's own grounding) or "rule"

    def stage(self, cs: list[Constraint]) -> None:
        if self.held is not None and not any(c.relation in ("holding", "on") or c.parent == self.held for c in cs):
            cs = [Constraint("holding", "gripper", self.held, "path", "active"), *cs]
        self.stages.append(cs)
        self.brought = None

    def refine_brought(self, x: str, goal: list[Constraint]) -> None:
        """ "take the cup to the counter, put it near the can" (the can on the counter) is one placement:
        the put says where on S the carried X goes, so the on(X, S) stage and a second pick-up are not
        asked (SPEC 9.8 leaves the on() that the place implies unwritten; S stays used as the support
        of Y, SPEC 9.6). A place off S keeps the stages as said."""
        if self.brought is None or self.brought[0] != x or self.held is not None or not self.stages:
            return
        surface = self.brought[1]
        landmarks = [n for c in goal for n in (c.child, c.child2) if n]
        if not landmarks or any(c.relation == "on" for c in goal) or any(
                n not in self.world.names or self.world.object(n).rests_on != surface for n in landmarks):
            return
        if self.stages[-1] != [Constraint("on", x, surface, "terminal", "active")]:
            return
        self.stages.pop()
        self.held = x
        self.refined.append(surface)


def _check_pick(world: WorldModel, x: str, phrase: str) -> None:
    if x == FLOOR:
        raise ManipulationError("not-graspable", "the floor cannot be picked up", phrase)
    problems = grasp_problems(world, x)
    if problems:
        can = [o.name for o in world.objects if not grasp_problems(world, o.name)]
        hint = (f"objects that can be picked up here: {', '.join(can)}" if can
                else "nothing in this scene can be picked up")
        raise ManipulationError(problems[0].refusal, f"cannot pick up {x}: "
                                f"{'; '.join(p.message for p in problems)}; {hint}", phrase)


def _check_surface(world: WorldModel, y: str, x: str, phrase: str) -> None:
    if y == x:
        raise ManipulationError("not-a-surface", f"{x} cannot be put on itself", phrase)
    problems = place_problems(world, y)
    if problems:
        raise ManipulationError(problems[0].refusal, f"cannot put {x} on {y}: {problems[0].message}", phrase)


def _pick(state: _State, x: str, phrase: str) -> None:
    if state.held == x:
        return
    if state.held is not None:
        raise ManipulationError("two-objects", f"the gripper already holds {state.held}: put it down before "
                                f"picking up {x}", phrase)
    _check_pick(state.world, x, phrase)
    state.stage([Constraint("holding", "gripper", x, "terminal", "active")])
    state.held, state.last, state.since_pick_moved = x, x, False


def _below(state: _State, x: str) -> str:
    """The surface a held object is put down on: where the base last went when that is a surface,
    else where the object rested when the base has not moved since the pick-up, else the floor."""
    w = state.world
    if state.since_pick_moved:
        if state.base_at is not None and state.base_at != FLOOR:
            o = w.object(state.base_at)
            if o.type in SURFACE_TYPES and not place_problems(w, o.name):
                return o.name
        return FLOOR
    rests = w.object(x).rests_on
    return rests if rests is not None else FLOOR


def _place(state: _State, reader: _Reader, x: str, prep: str, place: str, phrase: str, hint, ambiguous) -> None:
    """The stages of putting x at a place phrase (a pick-up first when x is not held)."""
    from drake_dcg.inference.places import side_of

    prep = prep.strip()
    if prep in _CONTAINER_WORDS:
        raise ManipulationError("container", f"'{prep} {place}' uses {place} as a container, and containers are not "
                                f"modelled: nothing can be put in or inside an object; say where on a surface "
                                f"(e.g. \"on the counter\")", phrase)
    second = _second_place(state, reader, x, prep, place, phrase) if prep in _ON_WORDS else None
    if second is not None:
        goal = second
    elif prep == "between":
        if " and " not in place:
            raise ManipulationError("no-referent", f"'between {place}' needs two objects: 'between X and Y'", phrase)
        a, b = place.split(" and ", 1)
        y, z = reader.one(a, state.last), reader.one(b, state.last)
        goal = [Constraint("between", x, y, "terminal", "active", child2=z)]
    else:
        y = reader.one(place, state.last if state.last != x else None)
        if y == x:
            raise ManipulationError("no-referent", f"'{place}' is {x} itself: a pronoun never refers to the object "
                                    f"of its own clause", phrase)
        if prep in _ON_WORDS or prep in _NEAR_WORDS:
            if prep in _ON_WORDS:
                _check_surface(state.world, y, x, phrase)  # SPEC 9.8's refusal names the reason
            rule = Constraint("on" if prep in _ON_WORDS else "proximity", x, y, "terminal", "active")
            learned = _dcg_place(reader, x, phrase.split(" ", 1)[0], prep, place)
            # the DCG's own on() / proximity(object); where it reads another landmark than the stage
            # reader's noun phrase did, or none, the rule's reading (a documented fallback)
            goal = [learned if learned == rule else rule]
            state.placed_by.append("dcg" if learned == rule else "rule")
        else:
            which = _SIDE_WORDS[prep]
            rel, expr = {"left": ("half_plane_y", "active"), "right": ("half_plane_y", "inverted"),
                         "front": ("half_plane_x", "active"), "back": ("half_plane_x", "inverted")}[which]
            side = side_of(Constraint(rel, "base", y, "terminal", expr), state.world, hint, reader.lex, phrase,
                           ambiguous)
            side = replace(side, parent=x)  # the object placed is the point (SPEC 9.8)
            goal = [Constraint("proximity", x, y, "terminal", "active"), side]
    state.refine_brought(x, goal)
    _pick(state, x, phrase)
    state.held = None
    state.stage(goal)
    state.last = x


def _where_it_rests(state: _State, reader: _Reader, x: str, y: str, place: str, phrase: str) -> None:
    """ "put the cup to the table" (a learner's "put X to Y", read by the bring rule) with the cup
    already on a table and another table in the scene: the type's own noun ("table" for type table;
    not "counter", which a name may own) fits both, and the one it rests on is the one it need not
    be moved to, so the model's pick of that one is no answer; SPEC 9.7 asks which. ("put the cup on
    the table" keeps SPEC 9.8's reading: the model's pick.)"""
    from drake_dcg.inference.errors import AmbiguousReferenceError

    words = place.split()
    if not words or (words[0] in ("the", "a", "an") and len(words) != 2) or len(words) > 2:
        return
    noun = words[-1]
    kind = reader.lex.type_of_noun(noun)
    if _chosen(place, state.world) or _chosen(block_words(place, state.world), state.world):
        return  # an answer picked it
    if kind != noun or y != state.world.object(x).rests_on or any(x in (c.parent, c.child) for cs in state.stages
                                                                   for c in cs):
        return
    fits = [o.name for o in state.world.objects if o.type == kind and o.name != x and not place_problems(state.world, o.name)]
    if len(fits) > 1:
        raise AmbiguousReferenceError(f"'{place}' fits {', '.join(fits)}, and {x} already rests on {y}: say which "
                                      f"{noun} to put it on", place, tuple(fits))


def _second_place(state: _State, reader: _Reader, x: str, prep: str, place: str, phrase: str):
    """ "on the floor, at the left of Y", "on the table at least 20 cm from Y": a surface then a
    measured or second place (inference.manipulation_places); None when the place is one phrase."""
    from drake_dcg.inference import manipulation_places as mp

    rest = mp.floor_second_place(place)
    if rest is not None:
        rest = re.sub(r"^(?:on the |at the |by the )?side of\b", "beside", rest)  # "on the floor side of Y" (Indian English)
        if not (mp.measured_place(rest) or re.match(rf"^{_PLACE}\b", rest)) or re.match(
                rf"^(?!in front of)(?:{'|'.join(_ON_WORDS + _CONTAINER_WORDS)})\b", rest):
            return None  # "on the floor on the shelf": no second place of the floor
        surface, said = FLOOR, None
    else:
        split = mp.split_surface(place)
        if split is None:
            return None
        said, rest = split
        surface = reader.one(said, state.last if state.last != x else None)
        _check_surface(state.world, surface, x, phrase)
    cs = _measured(state, reader, x, rest, phrase)
    return ([Constraint("on", x, surface, "terminal", "active")] if mp.check_on(state.world, x, surface, cs, phrase)
            else []) + cs


def _measured(state: _State, reader: _Reader, x: str, text: str, phrase: str) -> list[Constraint]:
    """X's place from the base's place wording (inference.manipulation_places.object_place)."""
    from drake_dcg.inference.manipulation_places import object_place

    cs, g = object_place(reader.ground_dcg, reader.model, state.world, x, block_words(text, state.world), phrase)
    reader.groundings.append(replace(g, phrases=tuple(pg for pg in g.phrases if pg.label == "NP")))
    return cs


def _put_measured(state: _State, reader: _Reader, clause: str) -> bool:
    """ "put the cup 50 cm in front of the table", "move the block at the left of the box": a measured
    place right after the object (before any of SPEC 9.8's place words); False when there is none."""
    from drake_dcg.inference.manipulation_places import measured_place

    words = clause.split()
    if not words or words[0] not in PUT_VERBS + BRING_VERBS:
        return False
    first_prep = re.search(rf" {_PLACE} ", clause)
    for k in range(2, len(words)):
        rest = " ".join(words[k:])
        before = " ".join(words[:k])
        if first_prep is not None and len(before) >= first_prep.start():  # SPEC 9.8's own place word first
            return False
        if measured_place(rest) and re.match(rf"^{_NP_START}", " ".join(words[1:k])):
            np_text = re.sub(r" (?:down|over|back)$", "", " ".join(words[1:k]))
            if _ROBOT_PART.match(np_text):
                return False
            x = reader.one(np_text, state.held or state.last)
            goal = _measured(state, reader, x, rest, clause)
            _pick(state, x, clause)
            state.held = None
            state.stage(goal)
            state.last = x
            return True
    return False


_REFINING_PUT = re.compile(rf"^(?:{_verb_alt(PUT_VERBS)}) (?:it|that) (?!(?:{'|'.join(_ON_WORDS + _CONTAINER_WORDS)}) )")


def _refined(state: _State, reader: _Reader, clause: str, placed_on: tuple[str, str], hint, ambiguous) -> bool:
    """ "take the cup to the counter, put it near the can" (no "then" between): the second place says
    where on the counter, so the two are one placement: near the can, on the counter it stands on
    (SPEC 9.8: that on() is not written). Only where every object the place is measured from stands
    on that surface; else False and nothing is changed (the clause is read as its own stages)."""
    from drake_dcg.inference.manipulation_places import landmarks

    x, y = placed_on
    if not _REFINING_PUT.match(clause):
        return False
    saved = (list(state.stages), state.held, state.last, state.since_pick_moved, state.base_at)
    state.stages.pop()
    state.held, state.last = x, x
    try:
        _read_clause(state, reader, clause, hint, ambiguous)
        new = state.stages[-1]
        near = landmarks(new)
        ok = (len(state.stages) == len(saved[0]) and all(c.parent == x for c in new) and near
              and not any(c.relation == "on" for c in new)
              and all((state.world.object(z).rests_on or FLOOR) == y for z in near))
    except ValueError:
        ok = False
    if not ok:
        state.stages[:] = saved[0]
        state.held, state.last, state.since_pick_moved, state.base_at = saved[1:]
    return bool(ok)


def _put_down(state: _State, x: str, phrase: str) -> None:
    if state.held != x:
        _pick(state, x, phrase)
    y = _below(state, x)
    state.held = None
    state.stage([Constraint("on", x, y, "terminal", "active")])
    state.last = x


def _read_clause(state: _State, reader: _Reader, clause: str, hint, ambiguous, put_to: bool = False) -> bool:
    """Reads one manipulation clause into `state`; False when it is no manipulation clause."""
    ante = state.last
    second = _SECOND_PLACE.search(clause)
    if second:  # "move X to Y, placing it next to Z": the object phrase would swallow Z (SPEC 9.6: refused)
        raise ManipulationError("cannot-do", f"'{second.group('part')}': a second place for the object in the same "
                                f"clause is not modelled; give it as its own step (e.g. \"..., then put it next "
                                f"to ...\")", clause)
    if _GRIPPER_ALONE.match(clause):
        raise ManipulationError("cannot-do", f"'{clause}': opening or closing the gripper on its own is not "
                                f"modelled; say what to pick up or where to put it", clause)
    m = re.match(rf"^(?P<verb>{_verb_alt(NO_MEANING)})\b", clause)
    if m:
        raise ManipulationError("cannot-do", f"'{m.group('verb')}' has no meaning for this robot: say which object "
                                f"to pick up and where to put it (e.g. \"put the cup on the table\")", clause)
    if _NO_PERSON.search(clause):
        raise ManipulationError("no-person", f"'{clause}': the robot does not know where the person is; say where to "
                                f"bring it (e.g. \"bring the cup to the table\")", clause)
    m = _PUT_BACK.match(clause)
    if m:  # "put it back": where it rested when the instruction was given
        x = state.held if _PRONOUN.match(m.group("np")) and state.held else reader.one(m.group("np"), ante)
        _pick(state, x, clause)
        state.held = None
        state.stage([Constraint("on", x, state.world.object(x).rests_on or FLOOR, "terminal", "active")])
        state.last = x
        return True
    m = _PUT_DOWN.match(clause)
    m_put = _PUT.match(clause)
    if m and not (m_put and not _ROBOT_PART.match(m_put.group("np"))):
        np_text = next((g for g in m.groups() if g), None)
        if np_text is None or _PRONOUN.match(np_text):
            if state.held is None:
                raise ManipulationError("no-referent", f"'{clause}': nothing is held", clause)
            _put_down(state, state.held, clause)
        else:
            x = reader.one(np_text, ante)
            if state.held != x and _LETTING_GO.match(clause):
                # "drop the cup", "release the cup", "let go of the cup" let go of a held object (SPEC 9.8:
                # with nothing held they exit 2); read as "put it down" they would pick the cup up and set
                # it back where it rests, an answer that pretends (blind10 gamer-69). "put X down" keeps
                # its pick-up first.
                held = f"the gripper holds {state.held}" if state.held else "nothing is held"
                raise ManipulationError("no-referent", f"'{clause}': {x} is not held ({held}), so there is "
                                        f"nothing to let go of; say where to put it (e.g. \"put the cup on "
                                        f"the table\") or \"pick it up\" first", clause)
            _put_down(state, x, clause)
        return True
    if _put_measured(state, reader, clause):
        return True
    m = _PICK_UP_AFTER.match(clause) or None
    if m is None:
        m2 = _PUT.match(clause)
        if m2 and not _ROBOT_PART.match(m2.group("np")):
            if m2.group("prep") in _CONTAINER_WORDS:  # refused whatever the object ("put the ball in the box")
                _place(state, reader, None, m2.group("prep"), m2.group("place"), clause, hint, ambiguous)
            x = reader.one(m2.group("np"), state.held or ante)
            _place(state, reader, x, m2.group("prep"), m2.group("place"), clause, hint, ambiguous)
            return True
        m2 = _BRING.match(clause)
        if m2 and not _ROBOT_PART.match(m2.group("np")):
            x = reader.one(m2.group("np"), state.held or ante)
            dest = m2.group("dest")
            side = re.match(r"^(?:the )?(left|right|front|back)(?: side)? of (.+)$", dest or "")
            if side:  # "move X to the left of Y": a place phrase, as put
                prep = {"left": "left of", "right": "right of", "front": "in front of", "back": "behind"}[side.group(1)]
                _place(state, reader, x, prep, side.group(2), clause, hint, ambiguous)
            elif m2.group("to") and re.match(r"^(?:the )?(?:floor|ground),? .", dest):  # "to the floor by the box"
                _place(state, reader, x, "on", dest, clause, hint, ambiguous)
            elif m2.group("to"):
                y = reader.one(dest, state.last if state.last != x else None)
                surface = y == FLOOR or (state.world.object(y).type in SURFACE_TYPES)
                if put_to and y != FLOOR:
                    _where_it_rests(state, reader, x, y, dest, clause)
                _place(state, reader, x, "on" if surface else "next to", dest, clause, hint, ambiguous)
                if surface:
                    state.brought = (x, y)
            else:
                _place(state, reader, x, m2.group("prep"), m2.group("place"), clause, hint, ambiguous)
            return True
        m = _PICK.match(clause)
    if m and not _ROBOT_PART.match(m.group("np")):
        x = reader.one(m.group("np"), state.held or ante)
        support = m.group("support") or (m.groupdict().get("support_of"))  # "take X of the floor" (Spanish "del")
        if support:
            y = reader.one(support, ante if ante != x else None)
            rests = state.world.object(x).rests_on or FLOOR
            if y != rests:
                raise ManipulationError("no-referent", f"'{clause}': {x} does not rest on {y} (it rests on {rests})",
                                        clause)
        _pick(state, x, clause)
        return True
    m = _PUT_NOWHERE.match(clause)
    if m and not _ROBOT_PART.match(m.group("np")):
        reader.one(m.group("np"), ante)  # a plural ("stack the blocks") is refused as two objects first
        raise ManipulationError("no-referent", f"'{clause}': say where to put it (e.g. \"on the table\", \"next to "
                                f"the box\") or \"put it down\"", clause)
    return False


def ground_manipulation(model, instruction: str, world: WorldModel, ground_dcg, lexicon,
                        ambiguous: str | None = None, learned: bool = False) -> Grounding | None:
    """SPEC 9.8's reading of `instruction` (module docstring), or None when it has no
    manipulation clause. `ground_dcg(model, text, world)` grounds the other clauses (with
    SPEC 9.1-9.3's readings). `learned`: the DCG grounded a pick-up in the instruction itself (a
    verb it was taught), so its clauses are read here too, to keep the held object held."""
    from drake_dcg.inference.choices import current
    from drake_dcg.inference.places import frame_hint

    ambiguous = ambiguous or current().frame  # SPEC 9.7: the frame an answer picked
    t0 = time.perf_counter()
    text = _COURTESY.sub("", re.sub(r"\s+", " ", instruction.strip().lower()).rstrip(".!? "))
    part = _PART_OF.search(text)
    if part is None:  # "put X on the left side of Y" (Y no table or shelf): SPEC 9.1's "left of Y"
        text = _ON_SIDE.sub(lambda m: _SIDE_AS[m.group(1)], text)
    hint, text = frame_hint(text)
    text, untouched = _not_touching(_plain_order(text))
    clauses = _clauses(text)
    reader = _Reader(model, world, ground_dcg, lexicon)
    clauses, topic = _fronted_object(clauses, lexicon)
    clauses = _gapped(_fronted_later(clauses, lexicon))
    clauses = [_leave_as_put(c, reader) for c in clauses]
    if len(clauses) == 1 and topic is None and not _is_manipulation(clauses[0]):
        clauses = [_verbless_put(clauses[0], reader)]
    if not learned and not any(_is_manipulation(c) or _motion_pick(c) for c in clauses):
        return None
    if part is not None and any(_is_manipulation(c) for c in clauses):
        # "move the cup to the other end of the table": a part of a surface is no place SPEC 9.8
        # models; read as the base's "far side" it would set the cup on the floor behind the table
        raise ManipulationError("cannot-do", f"'{part.group(0)}' names a part of an object, and placing "
                                f"at a part of a surface is not supported: say 'on the ...' for its top, or "
                                f"'next to' / 'left of' / 'behind' another object", part.group(0))
    reader.groundings.clear()
    state = _State(world)
    if topic is not None:  # "red cup, put it to shelf": "it" is the fronted object
        state.last = reader.one(topic, None)
    avoid = None
    if untouched is not None:  # grounded, never shown as a phrase to use: its meaning is the implicit constraint
        shown = len(reader.groundings)
        avoid = reader.one(untouched, None)
        del reader.groundings[shown:]
    marked, n = set(), 0  # the clauses that follow a stage marker ("then", ".", ";")
    for q in _STAGE_MARK.split(text):
        marked.add(n - (topic is not None))
        n += len(_clauses(q))
    placed_on = None  # (x, y) when the last stage put x on y (a refinement may follow, `_refined`)
    for k, clause in enumerate(clauses):
        if k in marked:  # "take X to S, then put it near Y": two placements as said (SPEC 8.2), never refined
            state.brought = None
        if state.held is not None:  # "take the cup, put on the shelf": the held object is put
            clause = _held_put(clause)
        moved = _put_to_as_move(clause)
        put_to, clause = moved != clause, moved
        if _is_manipulation(clause):
            if not (placed_on and k not in marked and _refined(state, reader, clause, placed_on, hint, ambiguous)):
                _read_clause(state, reader, clause, hint, ambiguous, put_to)
            last = state.stages[-1] if state.stages else []
            placed_on = ((last[0].parent, last[0].child) if len(last) == 1 and last[0].relation == "on"
                         and last[0].parent in world.names else None)
            continue
        placed_on = None
        _motion(state, reader, clause)
    if avoid is not None and avoid in {c.child for cs in state.stages for c in cs if c.relation in ("holding", "contact")
                                       and c.expression == "active"} | {c.parent for cs in state.stages for c in cs}:
        # SPEC 9.8: what is held, placed or touched has no implicit contact(robot, X); a landmark keeps it
        raise ManipulationError("conflict", f"'{untouched}' is {avoid}, which this instruction moves or touches: "
                                f"it cannot also be left untouched", untouched)
    if len(state.stages) > MAX_STAGES:
        from drake_dcg.language.structure import TooManyStagesError

        raise TooManyStagesError(len(state.stages), MAX_STAGES)
    staged = len(state.stages) > 1
    explicit = list(dict.fromkeys(c.with_stage(k) if staged else c
                                  for k, cs in enumerate(state.stages, 1) for c in cs))
    full = with_implicit_constraints(explicit, world.names)
    cs = tuple((c, 1.0) for c in full)
    return Grounding(instruction, cs, tuple(p for g in reader.groundings for p in g.phrases), None,
                     sum(g.parse_ms or 0.0 for g in reader.groundings), (time.perf_counter() - t0) * 1e3,
                     tuple(tuple(x) for x in find_conflicts(full)),
                     sum(g.log_probability for g in reader.groundings), getattr(model, "kind", "dcg"), 1, (),
                     extra={"manipulation": clauses, "stages": len(state.stages),
                            **({"placed_by": state.placed_by} if state.placed_by else {}),
                            **({"carried_to": state.refined} if state.refined else {})})


def _motion(state: _State, reader: _Reader, clause: str) -> None:
    """A clause that is no manipulation: grounded by the DCG (with SPEC 9.1-9.3); a pick-up joined
    to it by "and" ("go to the hammer and grab it") is one stage holding both."""
    pick = None
    joined = _motion_pick(clause)
    if joined:
        clause, pick = joined
    g = reader.ground_dcg(reader.model, block_words(clause, state.world), state.world)
    reader.groundings.append(g)
    explicit = [c for c, _ in g.constraints if not c.is_implicit_collision]
    K = stages_of(explicit)
    for k in range(1, K + 1):
        cs = [c.with_stage(None) for c in explicit if (c.stage or 1) == k]
        named = [c.child for c in cs if c.child not in (START, FLOOR) and c.child in state.world.names]
        if pick is not None and k == K:
            pm = _PICK.match(pick)
            x = reader.one(pm.group("np"), named[-1] if named else state.last)
            if state.held is not None and state.held != x:
                raise ManipulationError("two-objects", f"the gripper already holds {state.held}", pick)
            _check_pick(state.world, x, pick)
            cs = cs + [Constraint("holding", "gripper", x, "terminal", "active")]
            state.held, state.since_pick_moved = x, False
            state.stages.append(cs)
            state.last = x
        else:
            learned = [c for c in cs if c.relation == "holding" and c.window == "terminal"]
            if learned:  # a pick-up the DCG grounded itself (a verb it was taught: "snag the cup")
                x = learned[-1].child
                if state.held is not None and state.held != x:
                    raise ManipulationError("two-objects", f"the gripper already holds {state.held}: put it down "
                                            f"before picking up {x}", clause)
                _check_pick(state.world, x, clause)
                state.stages.append(cs)
                state.held, state.last, state.since_pick_moved = x, x, False
                continue
            state.stage(cs)
            state.since_pick_moved = True
            if named:
                state.last = state.last if state.held else named[-1]
                state.base_at = named[-1]
