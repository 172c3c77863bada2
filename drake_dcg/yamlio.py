"""YAML as a robotics user writes it: PyYAML's safe loader with YAML 1.2's
floats, so `1e6`, `2.5e-3` and `1.0e6` are numbers (PyYAML follows YAML 1.1,
which reads them as strings because the exponent has no sign or the mantissa
no dot). Nothing else differs from `yaml.safe_load`."""
from __future__ import annotations

import re
from typing import IO, Any

import yaml

YAMLError = yaml.YAMLError

# A decimal number with an exponent, which YAML 1.1's float pattern misses ("1e6", "1.0e6", ".5E3").
_EXPONENT_FLOAT = re.compile(r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9_]+)[eE][-+]?[0-9]+$")


class Loader(yaml.SafeLoader):
    """yaml.SafeLoader that resolves YAML 1.2 exponent floats to float."""


Loader.add_implicit_resolver("tag:yaml.org,2002:float", _EXPONENT_FLOAT, list("-+0123456789."))


def load(stream: str | IO[str]) -> Any:
    """yaml.safe_load with YAML 1.2 exponent floats (see the module docstring)."""
    return yaml.load(stream, Loader=Loader)  # noqa: S506 - Loader is a SafeLoader
