"""YAML as a robotics user writes it: PyYAML's safe loader with YAML 1.2's
floats, so `1e6`, `2.5e-3` and `1.0e6` are numbers (PyYAML follows YAML 1.1,
which reads them as strings because the exponent has no sign or the mantissa
no dot), and a key given twice in one mapping is an error (`yaml.safe_load`
silently keeps the last: `robot_pose` written twice would move the robot
without a word). Nothing else differs from `yaml.safe_load`."""
from __future__ import annotations

import functools
import re
from typing import IO, Any

# PyYAML is imported when a file is first parsed (its import is a large part of a `drake-dcg`
# start-up, and the shipped files are read through `load_cached`'s JSON cache instead).

# A decimal number with an exponent, which YAML 1.1's float pattern misses ("1e6", "1.0e6", ".5E3").
_EXPONENT_FLOAT = re.compile(r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9_]+)[eE][-+]?[0-9]+$")


@functools.lru_cache(maxsize=1)
def _loaders() -> tuple[type, type]:
    """(PyLoader, Loader): the pure-Python loader and the fastest one PyYAML has, both checked."""
    import yaml

    class _Checks:
        """What both loaders add to PyYAML's safe loading: repeated keys refused."""

        def construct_mapping(self, node, deep=False):
            if isinstance(node, yaml.MappingNode):
                self.flatten_mapping(node)
                seen = set()
                for key_node, _ in node.value:
                    key = self.construct_object(key_node, deep=True)
                    try:
                        repeated = key in seen
                        seen.add(key)
                    except TypeError:  # an unhashable key: the base class reports it
                        continue
                    if repeated:
                        raise yaml.constructor.ConstructorError(
                            "while reading a mapping", node.start_mark, f"the key {key!r} is given twice",
                            key_node.start_mark)
            return super().construct_mapping(node, deep=deep)

    class PyLoader(_Checks, yaml.SafeLoader):
        """yaml.SafeLoader with YAML 1.2 exponent floats and repeated keys refused."""

    # libyaml's parser when PyYAML was built with it (about 10x faster: a 2,000-object scene reads in
    # a fraction of a second instead of seconds); same constructor and resolvers.
    Loader = type("Loader", (_Checks, yaml.CSafeLoader), {}) if hasattr(yaml, "CSafeLoader") else PyLoader
    for cls in {PyLoader, Loader}:
        cls.add_implicit_resolver("tag:yaml.org,2002:float", _EXPONENT_FLOAT, list("-+0123456789."))
    return PyLoader, Loader


def __getattr__(name: str):
    if name == "YAMLError":
        import yaml

        return yaml.YAMLError
    if name in ("PyLoader", "Loader"):
        return _loaders()[name == "Loader"]
    raise AttributeError(name)


def load(stream: str | IO[str]) -> Any:
    """yaml.safe_load with YAML 1.2 exponent floats and repeated keys refused (see the module
    docstring). A file that does not parse is read again by the pure-Python parser, whose
    messages point at the first offending character."""
    import yaml

    PyLoader, Loader = _loaders()
    text = stream if isinstance(stream, str) else stream.read()
    try:
        return yaml.load(text, Loader=Loader)  # noqa: S506 - a SafeLoader
    except yaml.YAMLError:
        if Loader is PyLoader:
            raise
    return yaml.load(text, Loader=PyLoader)  # noqa: S506 - raises the same error, worded by PyYAML


def load_cached(text: str, kind: str = "yaml", beside=None) -> Any:
    """`load(text)`, through derived_cache's JSON entries keyed by the text (and this module's
    and PyYAML's code): a file read before is not parsed again, nor PyYAML imported. Only data
    JSON gives back exactly is stored; a text that does not parse raises as `load` does."""
    from drake_dcg import derived_cache

    key = derived_cache.digest(text, _code_digest())
    hit = derived_cache.load(kind, key, beside)
    if hit is not derived_cache._MISSING:
        return hit
    data = load(text)
    if derived_cache.json_exact(data):
        derived_cache.store(kind, key, data, beside)
    return data


@functools.lru_cache(maxsize=1)
def _code_digest() -> str:
    """This module's source and PyYAML's (its package file, which names its version), found
    without importing PyYAML."""
    import importlib.util
    import sys

    from drake_dcg import derived_cache

    spec = importlib.util.find_spec("yaml")
    pyyaml = [spec.origin] if spec is not None and spec.origin else []
    return derived_cache.source_digest([sys.modules[__name__], *pyyaml])
