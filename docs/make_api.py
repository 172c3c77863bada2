"""Write docs/api.md, the Python API reference, from the docstrings (inspect only, no new tool).

    python docs/make_api.py            # rewrite docs/api.md
    python docs/make_api.py --check    # exit 1 if docs/api.md differs from what it would write

Which modules: the ones a user of the library calls (MODULES, in reading order); in each,
the public names it defines itself (or lists in __all__), with their signatures and the
first paragraph of their docstrings. A module's own docstring opens its section.
"""
from __future__ import annotations

import argparse
import importlib
import inspect
import sys
from pathlib import Path

MODULES = [
    ("drake_dcg.resources", "shipped scenes and models"),
    ("drake_dcg.scene.schema", "scene files"),
    ("drake_dcg.world", "the symbolic world the model reads"),
    ("drake_dcg.lexicon", "the lexicon and your own word files"),
    ("drake_dcg.language.parser", "parsing"),
    ("drake_dcg.symbols", "constraints"),
    ("drake_dcg.inference", "grounding models"),
    ("drake_dcg.inference.alternatives", "stages and alternatives"),
    ("drake_dcg.planning.planner", "planning"),
    ("drake_dcg.execution", "simulate and judge"),
    ("drake_dcg.systems", "Drake systems and diagrams"),
    ("drake_dcg.viz", "plots and replays"),
    ("drake_dcg.regions", "goal and admissible regions"),
    ("drake_dcg.cases", "case files"),
    ("drake_dcg.corpus", "corpora and training"),
    ("drake_dcg.evaluation.runner", "end-to-end evaluation"),
    ("drake_dcg.workers", "local and Ray workers"),
    ("drake_dcg.jsonio", "file reading and atomic writing"),
]

OUT = Path(__file__).resolve().parent / "api.md"


def first_paragraph(obj) -> str:
    doc = inspect.getdoc(obj) or ""
    return doc.split("\n\n")[0].strip()


def signature(obj) -> str:
    """The signature with its annotations as written (`from __future__ import annotations` keeps
    them as strings: evaluated where possible, else shown without their quotes)."""
    try:
        return str(inspect.signature(obj, eval_str=True)).replace("drake_dcg.", "").replace("pathlib.", "")
    except Exception:  # an annotation naming what is imported only for type checkers
        pass
    try:
        sig = inspect.signature(obj)
    except (TypeError, ValueError):  # a builtin or an extension type without a signature
        return "(...)"
    params = [p.replace(annotation=p.annotation if not isinstance(p.annotation, str) else _Raw(p.annotation))
              for p in sig.parameters.values()]
    ret = sig.return_annotation
    return str(sig.replace(parameters=params, return_annotation=_Raw(ret) if isinstance(ret, str) else ret))


class _Raw:
    """An annotation printed as its text."""

    def __init__(self, text: str):
        self.text = text

    def __repr__(self) -> str:
        return self.text


def public_names(module) -> list[str]:
    names = getattr(module, "__all__", None)
    if names is None:
        names = [n for n, v in vars(module).items() if not n.startswith("_")
                 and (inspect.isclass(v) or inspect.isfunction(v)) and getattr(v, "__module__", "") == module.__name__]
    return sorted(names, key=lambda n: (not inspect.isclass(getattr(module, n, None)), n.lower()))


def class_members(cls) -> list[tuple[str, object]]:
    out = []
    for name, value in vars(cls).items():
        if name.startswith("_") and name != "__init__":
            continue
        if isinstance(value, (staticmethod, classmethod)):
            value = value.__func__
        if inspect.isfunction(value) or isinstance(value, property):
            out.append((name, value))
    return out


def render() -> str:
    lines = ["# Python API reference", "",
             "Generated from the docstrings by `python docs/make_api.py` (do not edit by hand; rerun it",
             "after changing a public function). The tour of the API is in the README; the meaning of the",
             "relations in docs/semantics.md.", ""]
    lines += [f"- [`{name}`](#{name.replace('.', '')}): {what}" for name, what in MODULES] + [""]
    for name, what in MODULES:
        module = importlib.import_module(name)
        lines += [f"## {name}", "", f"*{what}.* {first_paragraph(module)}", ""]
        for attr in public_names(module):
            obj = getattr(module, attr, None)
            if obj is None:
                continue
            if inspect.isclass(obj):
                lines += [f"### class `{attr}{signature(obj)}`", "", first_paragraph(obj) or "(no docstring)", ""]
                for member, value in class_members(obj):
                    if isinstance(value, property):
                        lines.append(f"- `{member}` (property): {first_paragraph(value) or '(no docstring)'}")
                    elif member != "__init__":
                        lines.append(f"- `{member}{signature(value)}`: {first_paragraph(value) or '(no docstring)'}")
                lines.append("")
            elif callable(obj):
                lines += [f"### `{attr}{signature(obj)}`", "", first_paragraph(obj) or "(no docstring)", ""]
    return "\n".join(lines).rstrip() + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="exit 1 if docs/api.md is not up to date")
    ap.add_argument("--out", type=Path, default=OUT, help="file to write (default docs/api.md)")
    args = ap.parse_args(argv)
    text = render()
    if args.check:
        same = args.out.is_file() and args.out.read_text(encoding="utf-8") == text
        print(f"{args.out}: {'up to date' if same else 'out of date: run python docs/make_api.py'}")
        return 0 if same else 1
    from drake_dcg.jsonio import atomic_write_text

    atomic_write_text(args.out, text)
    print(f"wrote {args.out} ({len(text.splitlines())} lines)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
