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


class Loader(yaml.SafeLoader):
    """yaml.SafeLoader that resolves YAML 1.2 exponent floats to float and refuses repeated keys."""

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


Loader.add_implicit_resolver("tag:yaml.org,2002:float", _EXPONENT_FLOAT, list("-+0123456789."))


def load(stream: str | IO[str]) -> Any:
    """yaml.safe_load with YAML 1.2 exponent floats (see the module docstring)."""
    return yaml.load(stream, Loader=Loader)  # noqa: S506 - Loader is a SafeLoader
