"""Data files the way every layer needs them: text reads and JSON Lines reads
whose errors name the file (and line), and atomic writes (an interrupted write
leaves the old file or none, never half of one)."""
from __future__ import annotations

import json
import os
import re
import shutil
import tempfile
from contextlib import contextmanager
from pathlib import Path
from typing import Any, BinaryIO, Callable, Iterable, Iterator


_SURROGATE_ESCAPE = re.compile(r"\\u[dD][89a-fA-F]")
MAX_TEXT_BYTES = 64 * 2**20  # a scene or constraints file; /dev/zero must not fill the memory


def read_text(path: str | Path, error: type[Exception], what: str) -> str:
    """A UTF-8 text file's contents; a missing, folder, binary, unreadable or endless (over
    MAX_TEXT_BYTES) file raises `error` with a one-line message naming it (`what` says what the
    file should have been)."""
    p = Path(path)
    try:
        with open(p, "rb") as f:
            data = f.read(MAX_TEXT_BYTES + 1)
        if len(data) > MAX_TEXT_BYTES:
            raise error(f"{p}: larger than {MAX_TEXT_BYTES // 2**20} MB; not a {what}")
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise error(f"{p}:{not_utf8(data, e)} (expected a {what})") from None
    except FileNotFoundError:
        raise error(f"{p}: {what} not found") from None
    except IsADirectoryError:
        raise error(f"{p}: is a folder, not a {what}") from None
    except OSError as e:
        raise error(f"{p}: cannot read {what}: {e.strerror}") from None


UTF8_HINT = "save it as UTF-8 (from Latin-1: iconv -f latin1 -t utf-8 FILE)"


def not_utf8(data: bytes, e: UnicodeDecodeError, line: int | None = None, offset: int = 0) -> str:
    """Where and what the first non-UTF-8 byte of DATA is: "LINE: not UTF-8 text: byte 0xf6 at
    column C (byte offset B of the file); save it as UTF-8 ...". DATA is the whole file (LINE
    None: counted here) or one line starting at byte OFFSET of the file."""
    if line is None:
        line = data.count(b"\n", 0, e.start) + 1
        column = e.start - (data.rfind(b"\n", 0, e.start) + 1) + 1
    else:
        column = e.start + 1
    return (f"{line}: not UTF-8 text: byte 0x{data[e.start]:02x} at column {column} (byte offset {offset + e.start} of the "
            f"file); {UTF8_HINT}")


def _surrogate_path(value: Any, path: str = "") -> tuple[str, str] | None:
    """(field path such as 'constraints[0].child', character) of the first string in VALUE
    holding a lone surrogate; the path is '' for VALUE itself."""
    if isinstance(value, str):
        bad = next((ch for ch in value if "\ud800" <= ch <= "\udfff"), None)
        return None if bad is None else (path, f"\\u{ord(bad):04x}")
    items = value.items() if isinstance(value, dict) else enumerate(value) if isinstance(value, list) else ()
    for key, item in items:
        sub = f"{path}[{key}]" if isinstance(key, int) else (f"{path}.{key}" if path else str(key))
        found = _surrogate_path(key, f"a key of {path or 'the record'}") if isinstance(key, str) else None
        if found or (found := _surrogate_path(item, sub)):
            return found
    return None


def refuse_lone_surrogates(value: Any, text: str, error: type[Exception], where: str) -> None:
    """JSON's \\ud800 escape without its pair is valid JSON but not text: no file can hold it
    and no terminal show it. Refuse it naming the field (and the record's id), instead of
    failing later wherever the string is printed or written."""
    if not _SURROGATE_ESCAPE.search(text):  # the common case: no \\uD800-\\uDFFF escape at all
        return
    found = _surrogate_path(value)
    if found is None:
        return
    field, char = found
    ident = value.get("id") if isinstance(value, dict) else None
    who = f" (id {ident!r})" if isinstance(ident, (str, int)) and not _surrogate_path(ident) else ""
    field = field if field.startswith("a key") else f"field '{field}'" if field else "the value"
    raise error(f"{where}{who}: {field} holds {char}, half of a UTF-16 surrogate pair without its other "
                f"half: not a character; remove it or give the whole pair")


def _umask_mode() -> int:
    """The mode a plain open() would give a new file (mkstemp makes 0600)."""
    return 0o666 & ~_umask()


def atomic_write(path: str | Path, write: Callable[[BinaryIO], None]) -> Path:
    """Call `write(f)` on a temporary file beside `path`, then os.replace it onto `path`.

    Readers see the old file or the whole new one, never a part: a full disk, an
    exception in `write` or Ctrl-C leaves the old file (or none) and no temporary.
    A symbolic link at `path` is written through (its target is replaced), as a
    shell redirection would; the link itself stays.
    """
    path = Path(path)
    if path.exists() and not path.is_file():  # /dev/null, /dev/stderr, a FIFO: write into it, never replace it
        with open(path, "wb") as f:
            write(f)
        return path
    path = Path(os.path.realpath(path))
    path.parent.mkdir(parents=True, exist_ok=True)
    import tempfile  # only when writing (its import is a few milliseconds of every start-up)

    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        os.chmod(tmp, _umask_mode())
        with os.fdopen(fd, "wb") as f:
            write(f)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException as e:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        if isinstance(e, OSError) and e.filename is None:  # a write or fsync: name the file it was for
            raise OSError(e.errno, e.strerror, str(path)) from None
        raise
    return path


class WriteError(OSError):
    """An output that could not be written (a full disk, a file-size limit); `filename` is the
    file it was for. The CLI exits 5 naming it (docs/cli.md); what was there before is intact."""


@contextmanager
def atomic_folder(path: str | Path) -> Iterator[Path]:
    """Write a whole folder at once: yield an empty temporary folder beside PATH; when the block
    ends, it takes PATH's place. A failure in the block (or Ctrl-C) leaves PATH as it was and no
    temporary folder; an OSError becomes WriteError naming the file under PATH it was writing.

    Files of an old PATH that the block did not write (a corpus kept there, a README) are carried
    over (hard links where possible). The swap is one atomic renameat2(RENAME_EXCHANGE) on Linux;
    elsewhere two renames, between which PATH is briefly absent (the old folder is never lost:
    it is renamed back if the second rename fails).
    """
    path = Path(os.path.realpath(path))
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent))
    try:
        os.chmod(tmp, 0o777 & ~_umask())  # a plain mkdir's mode (mkdtemp makes 0700)
        try:
            yield tmp
            if path.is_dir():
                _carry_over(path, tmp)
            _swap_in(tmp, path)
        except OSError as e:
            name = str(e.filename or "")
            where = path / Path(name).relative_to(tmp) if name.startswith(str(tmp)) else (e.filename or path)
            raise WriteError(e.errno, e.strerror or str(e), str(where)) from None
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _carry_over(old: Path, new: Path) -> None:
    def link_or_copy(src, dst):
        try:
            os.link(src, dst)
        except OSError:
            shutil.copy2(src, dst)

    for entry in old.iterdir():
        target = new / entry.name
        if target.exists() or target.is_symlink():
            continue
        if entry.is_dir() and not entry.is_symlink():
            shutil.copytree(entry, target, symlinks=True, copy_function=link_or_copy)
        elif entry.is_symlink():
            os.symlink(os.readlink(entry), target)
        else:
            link_or_copy(entry, target)


def _swap_in(tmp: Path, path: Path) -> None:
    """Put folder TMP at PATH; the old PATH (if any) ends up at TMP, to be removed."""
    if not path.exists():
        os.rename(tmp, path)
        tmp.mkdir()  # the caller removes TMP
        return
    if _rename_exchange(tmp, path):
        return
    old = Path(tempfile.mkdtemp(prefix=f".{path.name}.", suffix=".old", dir=path.parent))
    os.rmdir(old)
    os.rename(path, old)
    try:
        os.rename(tmp, path)
    except OSError:
        os.rename(old, path)
        raise
    os.rename(old, tmp)


def _rename_exchange(a: Path, b: Path) -> bool:
    """Swap two paths atomically (Linux renameat2 RENAME_EXCHANGE); False where that is missing."""
    import ctypes
    import sys

    if not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        renameat2 = libc.renameat2
    except (OSError, AttributeError):
        return False
    at_fdcwd, rename_exchange = -100, 2
    if renameat2(at_fdcwd, os.fsencode(a), at_fdcwd, os.fsencode(b), rename_exchange) == 0:
        return True
    return False  # EINVAL (the file system cannot), ENOSYS: the two-rename fallback


def atomic_write_text(path: str | Path, text: str) -> Path:
    """Write `text` (UTF-8) to `path` atomically (see `atomic_write`)."""
    data = text.encode("utf-8")
    return atomic_write(path, lambda f: f.write(data))


def atomic_write_jsonl(path: str | Path, records: Iterable[Any]) -> Path:
    return atomic_write_text(path, "".join(json.dumps(r, separators=(",", ":")) + "\n" for r in records))


def iter_json_lines(path: str | Path, error: type[Exception], what: str = "file") -> Iterator[tuple[int, Any]]:
    """Yield (line number, value) for each non-blank line; bad JSON raises `error` naming path:line."""
    path = Path(path)
    try:
        f = open(path, "rb")  # decoded line by line, so a bad byte is named where it is
    except FileNotFoundError:
        raise error(f"{path}: {what} not found") from None
    except IsADirectoryError:
        raise error(f"{path}: is a folder, not a {what}") from None
    with f:
        for n, line in _lines(f, path, error):
            if not line.strip():
                continue
            yield n, loads(line, error, f"{path}:{n}", column=True)


def loads(text: str, error: type[Exception], where: str, column: bool = False) -> Any:
    """json.loads whose every failure raises `error` naming `where`: bad syntax, and also the
    inputs json.loads refuses with other errors (an integer of more than 4,300 digits,
    brackets nested deeper than the interpreter's recursion limit) or accepts although they
    are no text (a lone surrogate escape, refuse_lone_surrogates)."""
    try:
        value = json.loads(text)
    except json.JSONDecodeError as e:
        at = f"column {e.colno}" if column else f"line {e.lineno}"
        raise error(f"{where}: not valid JSON ({e.msg} at {at})") from None
    except RecursionError:
        raise error(f"{where}: JSON nested too deeply") from None
    except ValueError as e:  # int() digit limit: "Exceeds the limit (4300 digits) for integer string conversion"
        raise error(f"{where}: not usable JSON ({e})") from None
    refuse_lone_surrogates(value, text, error, where)
    return value


def _lines(f, path: Path, error: type[Exception]) -> Iterator[tuple[int, str]]:
    offset = 0
    try:
        for n, raw in enumerate(f, start=1):
            try:
                line = raw.decode("utf-8")
            except UnicodeDecodeError as e:
                raise error(f"{path}:{not_utf8(raw, e, n, offset)}") from None
            offset += len(raw)
            yield n, line
    except IsADirectoryError:
        raise error(f"{path}: is a folder, not a file") from None
