"""Data files the way every layer needs them: text reads and JSON Lines reads
whose errors name the file (and line), and atomic writes (an interrupted write
leaves the old file or none, never half of one)."""
from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path
from typing import Any, Iterable, Iterator


def read_text(path: str | Path, error: type[Exception], what: str) -> str:
    """A UTF-8 text file's contents; a missing, folder, binary or unreadable file raises `error`
    with a one-line message naming it (`what` says what the file should have been)."""
    p = Path(path)
    try:
        return p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise error(f"{p}: {what} not found") from None
    except IsADirectoryError:
        raise error(f"{p}: is a folder, not a {what}") from None
    except UnicodeDecodeError:
        raise error(f"{p}: not UTF-8 text (expected a {what})") from None
    except OSError as e:
        raise error(f"{p}: cannot read {what}: {e.strerror}") from None


def _umask_mode() -> int:
    """The mode a plain open() would give a new file (mkstemp makes 0600)."""
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


def atomic_write_text(path: str | Path, text: str) -> Path:
    """Write `text` to `path` through a temporary file in the same folder and os.replace."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.chmod(tmp, _umask_mode())
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
    return path


def atomic_write_jsonl(path: str | Path, records: Iterable[Any]) -> Path:
    return atomic_write_text(path, "".join(json.dumps(r, separators=(",", ":")) + "\n" for r in records))


def iter_json_lines(path: str | Path, error: type[Exception], what: str = "file") -> Iterator[tuple[int, Any]]:
    """Yield (line number, value) for each non-blank line; bad JSON raises `error` naming path:line."""
    path = Path(path)
    try:
        f = open(path, encoding="utf-8")
    except FileNotFoundError:
        raise error(f"{path}: {what} not found") from None
    except IsADirectoryError:
        raise error(f"{path}: is a folder, not a {what}") from None
    with f:
        for n, line in _lines(f, path, error):
            if not line.strip():
                continue
            where = f"{path}:{n}"
            try:
                yield n, json.loads(line)
            except json.JSONDecodeError as e:
                raise error(f"{where}: not valid JSON ({e.msg} at column {e.colno})") from None


def _lines(f, path: Path, error: type[Exception]) -> Iterator[tuple[int, str]]:
    n = 0
    try:
        for n, line in enumerate(f, start=1):
            yield n, line
    except UnicodeDecodeError:
        raise error(f"{path}:{n + 1}: not UTF-8 text") from None
    except IsADirectoryError:
        raise error(f"{path}: is a folder, not a file") from None
