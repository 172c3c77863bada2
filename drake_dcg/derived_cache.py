"""A cache of data derived from the package's own files (the compiled grammar, parsed YAML),
so a `drake-dcg` process loads them instead of building them again (issue 24: start-up).

Entries are JSON (never pickle), one file per entry, named by kind and by a digest of
everything the data was derived from (the lexicon, the grammar file, the source of the
code that builds it): a changed input gives another name, so a stale entry is never
read, only rebuilt; each file also holds its full key and is checked against it. Where:

- `DRAKE_DCG_CACHE_DIR` if set (that folder only); otherwise
- `<folder>/.cache` beside the model the data belong to (the shipped model for the
  grammar and the lexicon), then the per-user cache folder (`$XDG_CACHE_HOME/drake_dcg`,
  else `~/.cache/drake_dcg`), the first that can be written;
- `DRAKE_DCG_CACHE=off` reads and writes none (everything built in memory).

A folder that cannot be written (an installed wheel) or a damaged entry is skipped and
the data built in memory: the cache can make a command faster, never make it fail.
"""
from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path
from typing import Any, Callable, Iterable

FORMAT = 1
KEEP_PER_KIND = 8  # entries of one kind kept per folder (others: lexicons and grammars edited since)
_MISSING = object()


def enabled() -> bool:
    return os.environ.get("DRAKE_DCG_CACHE", "").strip().lower() not in ("off", "0", "no", "false")


def user_cache_dir() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "drake_dcg"


def cache_dirs(beside: str | Path | None = None) -> list[Path]:
    """The folders an entry is looked up in and written to, in order."""
    override = os.environ.get("DRAKE_DCG_CACHE_DIR")
    if override:
        return [Path(override)]
    out = [Path(beside) / ".cache"] if beside is not None else []
    return out + [user_cache_dir()]


def digest(*parts: str | bytes) -> str:
    """sha256 over the parts (each length-prefixed, so ("ab", "c") and ("a", "bc") differ)."""
    h = hashlib.sha256()
    for p in parts:
        b = p.encode("utf-8") if isinstance(p, str) else bytes(p)
        h.update(len(b).to_bytes(8, "little"))
        h.update(b)
    return h.hexdigest()


def source_digest(sources: Iterable[Any]) -> str:
    """A digest of source files (modules, or paths): code that derives data is part of its key,
    so an edit to it (not only to its inputs) makes the old entries stale."""
    parts = []
    for m in sources:
        path = m if isinstance(m, (str, Path)) else getattr(m, "__file__", None)
        try:
            parts.append(Path(path).read_bytes() if path else repr(m).encode())
        except OSError:
            parts.append(repr(m).encode())
    return digest(*parts)


def _path(folder: Path, kind: str, key: str) -> Path:
    return folder / f"{kind}-{key[:40]}.json"


def load(kind: str, key: str, beside: str | Path | None = None) -> Any:
    """The data stored under (kind, key), or `_MISSING`."""
    if not enabled():
        return _MISSING
    for folder in cache_dirs(beside):
        try:
            with open(_path(folder, kind, key), encoding="utf-8") as f:
                doc = json.load(f)
        except (OSError, ValueError):  # absent, unreadable or damaged: try the next, else rebuild
            continue
        if isinstance(doc, dict) and doc.get("format") == FORMAT and doc.get("kind") == kind \
                and doc.get("key") == key and "data" in doc:
            return doc["data"]
    return _MISSING


def store(kind: str, key: str, data: Any, beside: str | Path | None = None) -> Path | None:
    """Write the entry into the first folder that takes it; None if none does (or caching is off)."""
    if not enabled():
        return None
    text = json.dumps({"format": FORMAT, "kind": kind, "key": key, "data": data},
                      separators=(",", ":"), allow_nan=False)
    for folder in cache_dirs(beside):
        path = _path(folder, kind, key)
        tmp = folder / f".{path.name}.{os.getpid()}.tmp"
        try:
            folder.mkdir(parents=True, exist_ok=True)
            tmp.write_text(text, encoding="utf-8")
            os.replace(tmp, path)  # readers see the old entry or the whole new one
        except OSError:  # not writable here (a read-only install, a full disk): the next folder
            try:
                tmp.unlink()
            except OSError:
                pass
            continue
        _prune(folder, kind, keep=path)
        return path
    return None


def _prune(folder: Path, kind: str, keep: Path) -> None:
    """Drop the oldest entries of `kind` beyond KEEP_PER_KIND (best effort)."""
    try:
        entries = sorted(folder.glob(f"{kind}-*.json"), key=lambda p: p.stat().st_mtime, reverse=True)
    except OSError:
        return
    for p in entries[KEEP_PER_KIND:]:
        if p != keep:
            try:
                p.unlink()
            except OSError:
                pass


def cached(kind: str, key: str, build: Callable[[], Any], *, encode: Callable[[Any], Any] = lambda x: x,
           decode: Callable[[Any], Any] = lambda x: x, beside: str | Path | None = None) -> Any:
    """decode(the stored entry) if there is one, else build() (stored as encode(value))."""
    hit = load(kind, key, beside)
    if hit is not _MISSING:
        try:
            return decode(hit)
        except (KeyError, TypeError, ValueError, IndexError, AttributeError):  # damaged or another layout: rebuild
            pass
    value = build()
    try:
        store(kind, key, encode(value), beside)
    except (TypeError, ValueError):  # not JSON data (a YAML date, say): kept in memory only
        pass
    return value


def json_exact(value: Any) -> bool:
    """Whether JSON gives `value` back as it is (str keys, no NaN, no dates or other objects)."""
    try:
        return json.loads(json.dumps(value, allow_nan=False)) == value
    except (TypeError, ValueError):
        return False
