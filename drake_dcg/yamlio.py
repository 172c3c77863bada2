"""YAML as a robotics user writes it: PyYAML's safe loader with YAML 1.2's
floats, so `1e6`, `2.5e-3` and `1.0e6` are numbers (PyYAML follows YAML 1.1,
which reads them as strings because the exponent has no sign or the mantissa
no dot), and a key given twice in one mapping is an error (`yaml.safe_load`
silently keeps the last: `robot_pose` written twice would move the robot
without a word). Nothing else differs from `yaml.safe_load`."""
from __future__ import annotations

import re
from typing import IO, Any

import yaml

YAMLError = yaml.YAMLError

# A decimal number with an exponent, which YAML 1.1's float pattern misses ("1e6", "1.0e6", ".5E3").
_EXPONENT_FLOAT = re.compile(r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9_]+)[eE][-+]?[0-9]+$")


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
for _cls in {PyLoader, Loader}:
    _cls.add_implicit_resolver("tag:yaml.org,2002:float", _EXPONENT_FLOAT, list("-+0123456789."))


def load(stream: str | IO[str]) -> Any:
    """yaml.safe_load with YAML 1.2 exponent floats and repeated keys refused (see the module
    docstring). A file that does not parse is read again by the pure-Python parser, whose
    messages point at the first offending character."""
    text = stream if isinstance(stream, str) else stream.read()
    try:
        return yaml.load(text, Loader=Loader)  # noqa: S506 - a SafeLoader
    except yaml.YAMLError:
        if Loader is PyLoader:
            raise
    return yaml.load(text, Loader=PyLoader)  # noqa: S506 - raises the same error, worded by PyYAML
