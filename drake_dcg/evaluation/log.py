"""The JSON Lines log an end-to-end run streams its results to, and what `--resume` reads back.

Line 1 is a header naming what the results belong to (the cases file's and
the model's digests, and the case count); every further line is one finished
case (`index` in the cases file, `id`, the verdict and its times), in the
order the cases finished. Each line goes out in one write and is flushed
and fsynced before the next case is reported, so an interrupted run (Ctrl-C,
a killed driver, a lost machine) leaves whole lines and at most one torn
last line, which `resume` drops (that case is run again).

A log that cannot be written (a full disk, a file-size limit) does not stop
the run: the failure is kept in `RunLog.failure` (the CLI reports it at the
end with exit 5, after every other output is written), no more lines are
attempted, and a log whose header could not be written is removed, so no
empty file is left for `--resume` or a new `--log` to refuse.

Why the digests: resuming with another cases file, other scene files or
another model would mix two runs into one report; `resume` refuses that,
naming what differs.
"""
from __future__ import annotations

import hashlib
import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

FORMAT = "drake-dcg eval --run log"
VERSION = 1


class LogError(ValueError):
    """A log that cannot be written or resumed (exists already, belongs to another run, not a log)."""


def file_digest(path: str | Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()[:16]


def files_digest(paths) -> str:
    """One digest over several files (the scene files a cases file names), in the order given."""
    h = hashlib.sha256()
    for p in paths:
        h.update(str(p).encode())
        h.update(file_digest(p).encode())
    return h.hexdigest()[:16]


def make_header(cases: str | Path, cases_digest: str, model: str, model_digest: str, n: int,
                scenes_digest: str = "") -> dict[str, Any]:
    return {"format": FORMAT, "version": VERSION, "cases": str(cases), "cases_sha256": cases_digest,
            "scenes_sha256": scenes_digest, "model": str(model), "model_sha256": model_digest, "n": int(n)}


@dataclass
class RunLog:
    """An open log: `append` one finished case at a time."""

    path: Path
    header: dict[str, Any]
    done: dict[int, dict[str, Any]]   # index -> record, from an earlier run (resume)
    failure: str | None = None        # why the log could not be written (then nothing more is tried)
    written: int = 0                  # case records this run wrote to it

    @classmethod
    def create(cls, path: str | Path, header: dict[str, Any]) -> "RunLog":
        """A new log; refuses to replace an existing file (continue it with resume)."""
        path = Path(path)
        if path.exists():
            raise LogError(f"{path}: the log exists already; continue it with --resume {path} "
                           f"or choose another --log")
        log = cls(path, header, {})
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            with open(path, "x", encoding="utf-8") as f:
                _write_line(f, header)
        except FileExistsError:
            raise LogError(f"{path}: the log exists already; continue it with --resume {path} "
                           f"or choose another --log") from None
        except OSError as e:
            _remove(path)  # no empty or headless log: --resume and a new --log would refuse it
            log.failure = f"{path}: {e.strerror or e} (nothing was logged; the log was not created)"
        return log

    @classmethod
    def resume(cls, path: str | Path, header: dict[str, Any]) -> "RunLog":
        """The finished cases of an existing log of the same run; a torn last line is cut off."""
        path = Path(path)
        if not path.is_file():
            raise LogError(f"{path}: no log to resume (--resume needs the --log file of an earlier run)")
        with open(path, "rb") as f:
            data = f.read()
        keep = len(data) if data.endswith(b"\n") else data.rfind(b"\n") + 1
        whole = data[:keep].split(b"\n")[:-1]
        if not whole:
            raise LogError(f"{path}: empty, not a drake-dcg eval log")
        try:
            first = json.loads(whole[0])
        except ValueError:
            raise LogError(f"{path}:1: not a drake-dcg eval log (the header is not JSON)") from None
        if not isinstance(first, dict) or first.get("format") != FORMAT:
            raise LogError(f"{path}:1: not a drake-dcg eval log")
        for key, what in (("cases_sha256", "cases file"), ("scenes_sha256", "set of scene files"),
                          ("model_sha256", "model")):
            if first.get(key) != header[key]:
                name = first.get("model" if key == "model_sha256" else "cases")
                raise LogError(f"{path}: this log belongs to another {what} ({name}, {key} {first.get(key)}; "
                               f"now {header[key]}): resume with the same {what}")
        done: dict[int, dict[str, Any]] = {}
        for n, raw in enumerate(whole[1:], start=2):
            if not raw.strip():
                continue
            try:
                rec = json.loads(raw)
                done[int(rec["index"])] = rec
            except (ValueError, KeyError, TypeError):
                raise LogError(f"{path}:{n}: not a case record of this log") from None
        if keep < len(data):
            with open(path, "r+b") as f:  # the torn last line of an interrupted write
                f.truncate(keep)
        return cls(path, first, done)

    def append(self, record: dict[str, Any]) -> None:
        """Write one record; after a failed write, nothing more (see the module's docstring)."""
        if self.failure is not None:
            return
        try:
            with open(self.path, "a", encoding="utf-8") as f:
                _write_line(f, record)
        except OSError as e:
            kept = len(self.done) + self.written
            self.failure = (f"{self.path}: {e.strerror or e} (it holds the first {kept} finished case(s); "
                            f"--resume {self.path} continues from them)")
            return
        self.written += 1


def _remove(path: Path) -> None:
    try:
        path.unlink()
    except OSError:
        pass


def _write_line(f, obj: dict[str, Any]) -> None:
    f.write(json.dumps(obj, separators=(",", ":")) + "\n")
    f.flush()
    os.fsync(f.fileno())
