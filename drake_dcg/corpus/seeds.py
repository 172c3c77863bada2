"""Seeds derived from names, shared by every corpus generator (A and B in corpus.generator, C in
corpus.manipulation): a unit of work's seed depends only on what it is, never on the order or the
number of workers."""
from __future__ import annotations

import hashlib
from typing import Any


def derive_seed(*parts: Any) -> int:
    """A 63-bit seed from any parts (stable across processes and Python versions)."""
    h = hashlib.sha256("/".join(str(p) for p in parts).encode()).digest()
    return int.from_bytes(h[:8], "little") >> 1
