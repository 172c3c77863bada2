"""The command line's shape (issue 14, Structure): a package with one module per
family of commands and a shared module, imports pointing one way, and the
entry point `drake_dcg.cli:main` intact."""
from __future__ import annotations

import ast
import importlib
import tomllib
from pathlib import Path

import drake_dcg

PACKAGE = Path(drake_dcg.__file__).parent
FAMILIES = ["scene", "language", "run", "evaluate", "workflow", "shell"]


def _module_name(path: Path) -> str:
    rel = path.relative_to(PACKAGE.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _imports(path: Path, modules: set[str]) -> set[str]:
    """Every drake_dcg module PATH imports, at the top or inside a function
    (`from package import submodule` counts as the submodule, not the package)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            subs = {f"{node.module}.{a.name}" for a in node.names} & modules
            found.update(subs)
            if len(subs) < len(node.names):
                found.add(node.module)
    return found & modules


def _graph() -> dict[str, set[str]]:
    modules = {_module_name(p): p for p in PACKAGE.rglob("*.py")}
    return {name: _imports(p, set(modules)) - {name} for name, p in modules.items()}


def test_nothing_outside_the_cli_imports_it():
    for name, deps in _graph().items():
        if not name.startswith("drake_dcg.cli") and name != "drake_dcg.__main__":
            assert not any(d.startswith("drake_dcg.cli") for d in deps), name


def test_cli_modules_import_one_way():
    graph = _graph()
    assert graph["drake_dcg.cli"] == {"drake_dcg.cli.app"}  # __init__ only forwards main, lazily
    assert not any(d.startswith("drake_dcg.cli") for d in graph["drake_dcg.cli.common"])
    for family in FAMILIES:
        deps = graph[f"drake_dcg.cli.{family}"]
        assert "drake_dcg.cli.app" not in deps and "drake_dcg.cli" not in deps, family
        assert "drake_dcg.cli.common" in deps, family


# The one lazy edge allowed back up: symbols asks the relation registry, inside a function and only
# for a name it does not know, for a relation a user's module registers (DRAKE_DCG_RELATIONS is read
# there, on first need); the registry is built on symbols. No other cycle, at the top or in a function.
LAZY_EDGES = {("drake_dcg.symbols", "drake_dcg.relations.registry")}


def test_the_package_has_no_import_cycle():
    graph = _graph()
    for a, b in LAZY_EDGES:
        assert b in graph[a], (a, b)  # the allowance names an edge that exists
        graph[a] = graph[a] - {b}
    state: dict[str, int] = {}

    def visit(node: str, stack: list[str]) -> None:
        state[node] = 1
        for dep in sorted(graph[node]):
            if state.get(dep) == 1:
                cycle = stack[stack.index(dep):] + [dep] if dep in stack else [node, dep]
                raise AssertionError("import cycle: " + " -> ".join(cycle))
            if dep not in state:
                visit(dep, stack + [dep])
        state[node] = 2

    for node in sorted(graph):
        if node not in state:
            visit(node, [node])


def test_every_command_lives_in_its_family_module():
    from drake_dcg.cli.app import build_parser

    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    where = {name: p.get_default("func").__module__ for name, p in sub.choices.items()
             if p.get_default("func") is not None}
    assert where == {
        "scene": "drake_dcg.cli.scene", "parse": "drake_dcg.cli.language", "ground": "drake_dcg.cli.language",
        "run": "drake_dcg.cli.run", "eval": "drake_dcg.cli.evaluate", "train": "drake_dcg.cli.workflow",
        "experiment": "drake_dcg.cli.workflow", "bench": "drake_dcg.cli.workflow", "shell": "drake_dcg.cli.shell",
    }


def test_entry_point_resolves_to_main():
    pyproject = tomllib.loads((PACKAGE.parent / "pyproject.toml").read_text())
    target = pyproject["project"]["scripts"]["drake-dcg"]
    module, _, attr = target.partition(":")
    assert callable(getattr(importlib.import_module(module), attr))
    assert "drake_dcg.cli" in pyproject["tool"]["setuptools"]["packages"]


def test_the_cli_names_the_robots_the_schema_knows():
    from drake_dcg.cli.common import ROBOTS
    from drake_dcg.scene.schema import ROBOTS as SCHEMA_ROBOTS

    assert ROBOTS == SCHEMA_ROBOTS


def _all_help() -> dict[str, str]:
    from drake_dcg.cli.app import build_parser

    parser = build_parser()
    out = {"drake-dcg": parser.format_help()}
    sub = next(a for a in parser._actions if a.dest == "command")
    for name, p in sub.choices.items():
        out[name] = p.format_help()
        for action in p._actions:
            if getattr(action, "choices", None) and hasattr(action.choices, "items"):
                out.update({f"{name} {k}": v.format_help() for k, v in action.choices.items()})
    return out


def test_help_cites_the_shipped_docs_not_the_spec():
    import re

    cited = set()
    for name, text in _all_help().items():
        assert "SPEC" not in text, name
        cited |= set(re.findall(r"docs/[a-z_]+\.md", text))
    assert cited >= {"docs/cli.md", "docs/scenes.md"}
    for doc in cited - PENDING_DOCS:
        assert (PACKAGE.parent / doc).is_file(), doc


# Cited by a command whose page is not written yet (none: every cited page exists).
PENDING_DOCS: set[str] = set()
