"""Relations beyond the built-in ones, one module each (docs/extending.md, "A new relation").

`register(RelationSpec(...))` makes a relation known to the constraint parser,
`describe()`, the planner, the conflict checks, the judge and the plots.
"""
from drake_dcg.relations.registry import (ENV, RegisteredNames, RelationSpec, RelationSpecError, get,
                                          load_plugins, names, register, unregister)

__all__ = ["ENV", "RegisteredNames", "RelationSpec", "RelationSpecError", "get", "load_plugins", "names",
           "register", "unregister"]
