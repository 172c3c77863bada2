"""Training examples: a SPEC section 7 case plus phrase-level annotations.

JSON Lines, one example a line (the shape of a SPEC section 7 case, so
`drake-dcg eval` reads a corpus file too)::

    {"id": "gen-000001",
     "scene": "scenes/s1.yaml",            # path relative to the file, or an inline scene object
     "instruction": "go to the red box near the table",
     "constraints": [...],                  # the whole grounded set, implicit collisions included
     "phrases": [                           # phrase annotations, any order
       {"label": "VP", "span": [0, 8], "constraints": [{"relation": "proximity", "parent": "base",
                                                        "child": "red_box_a", "window": "terminal",
                                                        "expression": "active"}]},
       {"label": "PP", "span": [1, 8], "regions": [{"relation": "near", "child": "red_box_a"}]},
       {"label": "NP", "span": [2, 8], "objects": ["red_box_a"]},
       {"label": "NP", "span": [2, 5], "objects": ["red_box_a", "red_box_b"]},
       {"label": "PP", "span": [5, 8], "regions": [{"relation": "near", "child": "table_1"}]},
       {"label": "NP", "span": [6, 8], "objects": ["table_1"]}],
     "tree": "(S (VP (VB go) ...))"}        # optional: the parse the spans follow

- `span` is [start, end) over the tokens of `drake_dcg.language.parser.tokenize(instruction)`.
- NP `objects`: scene object names; a robot part as {"part": "gripper"} (or the bare names
  "gripper"/"base"). An NP that is not a referring expression of its own (the inner NP of a
  relational NP "the red box [near the table]", a conjunct's parent) lists every object its
  own words fit; a maximal NP lists its referent(s).
- PP `regions`: {"relation": near|far|front|back|left|right, "child": object}; a with-phrase
  ("with your gripper") lists none.
- VP / SBAR `constraints`: only the explicit constraints the phrase contributes (its child
  verb phrases' included), never the implicit collision constraints of SPEC section 5. An SBAR
  annotation (while/without clause) is given to its inner VP when that one is not annotated.
- Region relations are SPEC section 5's: "away from"/"far from" are `far`.

Phrases that are not annotated give no training rows; training aligns annotations to the first
of the parser's k-best parses holding every annotated (label, span), or to `tree` when given.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable, Iterator, Mapping

from drake_dcg.inference.errors import ExampleFormatError
from drake_dcg.jsonio import atomic_write_jsonl, iter_json_lines
from drake_dcg.language.phrase import Phrase, Token
from drake_dcg.scene.schema import Scene, SceneError, load_scene, parse_scene
from drake_dcg.symbols import (FLOOR, REGION_RELATIONS, ROBOT_PARTS, Constraint, ConstraintFormatError, Region,
                               constraints_from_json, sets_of)

LABELS = ("NP", "PP", "VP", "SBAR")


def tokenize(instruction: str) -> list[str]:
    """The parser's tokenizer (the spans of annotations index its tokens)."""
    try:
        from drake_dcg.language.parser import tokenize as tok
    except ImportError:
        try:
            from drake_dcg.language.tokenize import tokenize as tok
        except ImportError:  # pragma: no cover - language layer absent
            return instruction.lower().split()
    return list(tok(instruction))


@dataclass(frozen=True)
class PhraseAnnotation:
    label: str
    span: tuple[int, int]
    objects: tuple[str, ...] | None = None
    regions: tuple[Region, ...] | None = None
    constraints: tuple[Constraint, ...] | None = None

    def to_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {"label": self.label, "span": list(self.span)}
        if self.objects is not None:
            d["objects"] = [{"part": o} if o in ROBOT_PARTS else o for o in self.objects]
        if self.regions is not None:
            d["regions"] = [r.to_dict() for r in self.regions]
        if self.constraints is not None:
            d["constraints"] = [c.to_dict() for c in self.constraints]
        return d

    @staticmethod
    def from_dict(d: Mapping[str, Any], where: str) -> "PhraseAnnotation":
        if not isinstance(d, Mapping):
            raise ExampleFormatError(f"{where}: a phrase annotation must be an object")
        label = d.get("label")
        if label not in LABELS:
            raise ExampleFormatError(f"{where}: field 'label' must be one of {', '.join(LABELS)}, got {label!r}")
        span = d.get("span")
        if (not isinstance(span, (list, tuple)) or len(span) != 2 or not all(isinstance(s, int) for s in span)
                or not 0 <= span[0] < span[1]):
            raise ExampleFormatError(f"{where}: field 'span' must be [start, end) token indices, got {span!r}")
        objects = regions = constraints = None
        if "objects" in d:
            objects = tuple(_object_name(o, f"{where}.objects[{i}]") for i, o in enumerate(d["objects"]))
        if "regions" in d:
            regions = tuple(_region(r, f"{where}.regions[{i}]") for i, r in enumerate(d["regions"]))
        if "constraints" in d:
            try:
                constraints = tuple(constraints_from_json(d["constraints"], f"{where}.constraints"))
            except ConstraintFormatError as e:
                raise ExampleFormatError(str(e)) from None
        if objects is None and regions is None and constraints is None:
            raise ExampleFormatError(f"{where}: needs one of 'objects', 'regions', 'constraints'")
        return PhraseAnnotation(label, (span[0], span[1]), objects, regions, constraints)


def _object_name(o: Any, where: str) -> str:
    if isinstance(o, str):
        return o
    if isinstance(o, Mapping):
        if "part" in o:
            if o["part"] not in ROBOT_PARTS:
                raise ExampleFormatError(f"{where}: robot part must be gripper or base, got {o['part']!r}")
            return str(o["part"])
        if "name" in o:
            return str(o["name"])
    raise ExampleFormatError(f"{where}: an object is a name or {{\"part\": gripper|base}}, got {o!r}")


def _region(r: Any, where: str) -> Region:
    if not isinstance(r, Mapping) or "relation" not in r or "child" not in r:
        raise ExampleFormatError(f"{where}: a region is {{\"relation\": ..., \"child\": ...}}, got {r!r}")
    if r["relation"] not in REGION_RELATIONS:
        raise ExampleFormatError(f"{where}: region relation must be one of {', '.join(REGION_RELATIONS)}, "
                                 f"got {r['relation']!r}")
    return Region(str(r["relation"]), str(r["child"]))


@dataclass(frozen=True)
class Example:
    id: str
    scene: Scene
    instruction: str
    constraints: tuple[Constraint, ...]
    phrases: tuple[PhraseAnnotation, ...] = ()
    tree: str | None = None
    scene_ref: Any = field(default=None, compare=False, repr=False)  # path string as read, if any
    # SPEC 8.3: a generated example of alternatives holds them all; `constraints` is the first
    alternatives: tuple[tuple[Constraint, ...], ...] = ()

    @property
    def expected_sets(self) -> frozenset[frozenset[Constraint]]:
        """The sets a grounding must produce (evaluate compares them as a set of sets)."""
        return sets_of(self.constraints, self.alternatives)

    def to_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {"id": self.id,
                             "scene": self.scene_ref if isinstance(self.scene_ref, str) else self.scene.to_dict(),
                             "instruction": self.instruction,
                             "constraints": [c.to_dict() for c in self.constraints],
                             "phrases": [p.to_dict() for p in self.phrases]}
        if self.tree is not None:
            d["tree"] = self.tree
        if self.alternatives:
            d["alternatives"] = [[c.to_dict() for c in a] for a in self.alternatives]
        return d

    @staticmethod
    def from_dict(d: Mapping[str, Any], base_dir: str | Path | None = None, where: str = "example",
                  _scenes: dict | None = None) -> "Example":
        if not isinstance(d, Mapping):
            raise ExampleFormatError(f"{where}: an example must be a JSON object")
        for key in ("id", "scene", "instruction", "constraints"):
            if key not in d:
                raise ExampleFormatError(f"{where}: field '{key}' is missing")
        try:
            if isinstance(d["scene"], str):
                path = (Path(base_dir) / d["scene"]) if base_dir is not None else Path(d["scene"])
                path = path.resolve()
                cache = _scenes if _scenes is not None else {}
                if path not in cache:
                    cache[path] = load_scene(path)
                scene = cache[path]
            elif isinstance(d["scene"], Scene):
                scene = d["scene"]
            else:
                scene = parse_scene(d["scene"], f"{where} (inline scene)")
            constraints = tuple(constraints_from_json(d["constraints"], f"{where}: constraints"))
            alternatives = tuple(tuple(constraints_from_json(a, f"{where}: alternatives[{i}]"))
                                 for i, a in enumerate(d.get("alternatives") or []))
        except (SceneError, ConstraintFormatError) as e:
            raise ExampleFormatError(f"{where}: {e}") from None
        phrases = tuple(PhraseAnnotation.from_dict(p, f"{where}: phrases[{i}]")
                        for i, p in enumerate(d.get("phrases") or []))
        names = set(scene.names)
        for i, p in enumerate(phrases):
            bad = [o for o in (p.objects or ()) if o not in names and o not in ROBOT_PARTS]
            bad += [r.child for r in (p.regions or ()) if r.child not in names]
            bad += [c.child for c in (p.constraints or ()) if c.child not in names and c.child != FLOOR]  # SPEC 9.8
            if bad:
                raise ExampleFormatError(f"{where}: phrases[{i}] names '{bad[0]}', which is not in the scene")
        tree = d.get("tree")
        return Example(str(d["id"]), scene, str(d["instruction"]), constraints, phrases,
                       str(tree) if tree is not None else None,
                       d["scene"] if isinstance(d["scene"], str) else None, alternatives)


def iter_examples(path: str | Path) -> Iterator[Example]:
    path = Path(path)
    scenes: dict = {}
    for n, d in iter_json_lines(path, ExampleFormatError, "examples file"):
        yield Example.from_dict(d, path.parent, f"{path}:{n}", scenes)


def load_examples(path: str | Path) -> list[Example]:
    return list(iter_examples(path))


def save_examples(path: str | Path, examples: Iterable[Example]) -> None:
    atomic_write_jsonl(path, (e.to_dict() for e in examples))


def phrase_from_bracketed(text: str) -> Phrase:
    """A Phrase tree from Penn Treebank brackets, "(S (VP (VB go) (PP (TO to) (NP (DT the) (NN box)))))"."""
    from nltk import Tree

    try:
        tree = Tree.fromstring(text)
    except ValueError as e:
        raise ExampleFormatError(f"tree {text!r}: not a bracketed tree ({e})") from None
    counter = [0]

    def convert(t) -> Phrase:
        tokens, children, order = [], [], []
        for sub in t:
            if isinstance(sub, Tree) and len(sub) == 1 and not isinstance(sub[0], Tree):
                order.append(("t", len(tokens)))
                tokens.append(Token(str(sub[0]).lower(), sub.label(), counter[0]))
                counter[0] += 1
            elif isinstance(sub, Tree):
                order.append(("c", len(children)))
                children.append(convert(sub))
            else:
                raise ExampleFormatError(f"tree {text!r}: a bare word '{sub}' without a tag")
        return Phrase(t.label(), tuple(tokens), tuple(children), tuple(order))

    return convert(tree)


def example_from_tree(id: str, scene: Scene, tree: str, groundings: Iterable[Any],
                      constraints: Iterable[Constraint] | None = None) -> Example:
    """An Example written by hand: `groundings` lists, in pre-order, one value per NP, PP and VP of
    `tree` (SBARs skipped): object names, Regions (or (relation, child) pairs), Constraints; None
    leaves a phrase unannotated. The case's set defaults to the VPs' union plus implicit collisions."""
    from drake_dcg.symbols import with_implicit_constraints

    root = phrase_from_bracketed(tree)
    order: list[Phrase] = []

    def pre(p: Phrase) -> None:
        if p.label in ("NP", "PP", "VP"):
            order.append(p)
        for c in p.children:
            pre(c)

    pre(root)
    values = list(groundings)
    if len(values) != len(order):
        raise ExampleFormatError(f"example {id}: {len(order)} NP/PP/VP phrases but {len(values)} groundings")
    anns, explicit = [], []
    for p, v in zip(order, values):
        if v is None:
            continue
        if p.label == "NP":
            anns.append(PhraseAnnotation("NP", p.span, objects=tuple(v)))
        elif p.label == "PP":
            anns.append(PhraseAnnotation("PP", p.span, regions=tuple(
                r if isinstance(r, Region) else Region(*r) for r in v)))
        else:
            anns.append(PhraseAnnotation("VP", p.span, constraints=tuple(v)))
            explicit.extend(v)
    if constraints is None:
        constraints = with_implicit_constraints(explicit, scene.names)
    instruction = root.text()
    return Example(id, scene, instruction, tuple(constraints), tuple(anns), tree)
