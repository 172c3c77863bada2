"""What every `drake-dcg` command shares: exit codes, the CLI's own bad-input
error, shared options, and how outputs are checked and written.

This module imports nothing from the other CLI modules; they all import it.
"""
from __future__ import annotations

import argparse
import errno
import json
import os
import sys
from pathlib import Path
from typing import Callable

from drake_dcg.jsonio import atomic_write_text

EXIT_OK, EXIT_BAD_INPUT, EXIT_NO_PLAN, EXIT_UNSATISFIED = 0, 2, 3, 4
EXIT_OUTPUT_FAILED = 5  # the work finished but an output file could not be written (docs/cli.md)
EXIT_STOPPED = 6  # a run's engine failed (a Ray node lost) before the end; --resume continues (docs/cli.md)
EXIT_INTERRUPTED = 130
RAW = argparse.RawDescriptionHelpFormatter

ROBOTS = ("mobile_manipulator", "youbot")  # scene.schema.ROBOTS, named here so --help needs no scene import
SCENE_HELP = "scene YAML file or shipped scene name (default: the shipped default scene)"
MODEL_HELP = "model folder (default: the shipped model)"


class CliError(Exception):
    """Bad input found by the CLI itself; exit 2 with the message."""


# Every typed bad-input error of the library (all ValueError subclasses): exit 2 with the message.
_BAD_INPUT = [
    ("drake_dcg.scene.schema", "SceneError"), ("drake_dcg.lexicon", "LexiconError"),
    ("drake_dcg.symbols", "ConstraintFormatError"), ("drake_dcg.cases", "CaseFormatError"),
    ("drake_dcg.language.errors", "InstructionError"), ("drake_dcg.inference.errors", "GroundingError"),
    ("drake_dcg.inference.errors", "ExampleFormatError"), ("drake_dcg.inference.errors", "NotFittedError"),
    ("drake_dcg.factors", "ModelFormatError"), ("drake_dcg.planning.conflicts", "PlanningInputError"),
    ("drake_dcg.scene.sampler", "SamplerError"), ("drake_dcg.scene.build", "BuildError"),
    ("drake_dcg.scene.models", "ModelError"), ("drake_dcg.corpus.io", "CorpusFormatError"),
    ("drake_dcg.corpus.training", "TrainingError"), ("drake_dcg.corpus.splits", "SplitError"),
    ("drake_dcg.corpus.generator", "GenerationError"), ("drake_dcg.corpus.templates", "TemplateError"),
    ("drake_dcg.experiments.common", "ExperimentError"),
    ("drake_dcg.evaluation.log", "LogError"), ("drake_dcg.workers", "RayUnavailable"),
    ("drake_dcg.workers", "RayConnectError"),
]


def bad_input_types() -> tuple[type, ...]:
    """The exception types that mean "bad input" (exit 2), from the modules already loaded.

    Only modules already imported are consulted: an error type can only have been
    raised by a module that was loaded, and importing the rest here would pull
    pydrake into commands that never plan.
    """
    types: list[type] = [CliError]
    for module, name in _BAD_INPUT:
        loaded = sys.modules.get(module)
        if loaded is None:
            continue
        error = getattr(loaded, name, None)
        if isinstance(error, type):
            types.append(error)
    return tuple(types)


def is_bad_input(error: BaseException) -> bool:
    return isinstance(error, bad_input_types())


def file_error_message(e: OSError | UnicodeDecodeError) -> str:
    """A one-line message for a file that cannot be read or written."""
    if isinstance(e, UnicodeDecodeError):
        return "an input file is not UTF-8 text"
    if e.filename is None and e.errno in (errno.ENOSPC, errno.EIO, errno.EBADF, errno.EPIPE):
        return f"cannot write standard output: {e.strerror or e}"  # file errors carry their file name
    where = e.filename or "file"
    if isinstance(e, IsADirectoryError):
        return f"{where}: is a folder, not a file"
    return f"{where}: {e.strerror or e}"


def positive_int(text: str) -> int:
    """argparse type: a whole number >= 1."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a whole number: {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {value}")
    return value


def say(args, *lines) -> None:
    """Human-readable output: to stdout unless quiet or JSON goes to stdout."""
    if getattr(args, "quiet", False) or getattr(args, "json", None) == "-":
        return
    for line in lines:
        print(line)


def add_grounding_options(p) -> None:
    """The options every grounding command shares: --scene, --model, --json, -q."""
    p.add_argument("--scene", help=SCENE_HELP)
    p.add_argument("--model", help=MODEL_HELP)
    p.add_argument("--robot", choices=ROBOTS, help="the robot to use instead of the scene's `robot:`")
    p.add_argument("--json", metavar="F", help="write the JSON record to F ('-' for stdout; keys in docs/cli.md)")
    p.add_argument("-q", "--quiet", action="store_true", help="print nothing but errors")
    p.add_argument("--answer", metavar="A",
                   help='the answer to the question the instruction raises (docs/cli.md): an option\'s number '
                        '("2") or words of it ("the red one", "the one by the table", "your left")')


def add_scale_options(p, default_workers: int = 1) -> None:
    """--workers / --ray: where the expensive per-item work runs (drake_dcg.workers)."""
    p.add_argument("--workers", type=positive_int, default=None, metavar="N",
                   help=f"worker processes on this machine (default {default_workers}); with --ray, "
                        f"Ray workers (default: one per CPU of the cluster)")
    p.add_argument("--ray", metavar="ADDRESS",
                   help="run on Ray: 'local' starts a private Ray here, 'auto' joins the running cluster "
                        "(ray start --head), or a cluster address; needs pip install 'drake_dcg[ray]'")
    p.set_defaults(default_workers=default_workers)


def scale_options(args) -> dict:
    """The keyword arguments `workers=`, `ray=` that the library functions take."""
    ray = getattr(args, "ray", None)
    if ray is not None and not ray.strip():
        raise CliError("--ray: empty address (use local, auto or a cluster address)")
    if ray:
        from drake_dcg.workers import import_ray

        import_ray()  # without the [ray] extra: exit 2 with the install hint, before any work
    workers = args.workers if args.workers is not None else (None if ray else args.default_workers)
    return {"workers": workers, "ray": ray}


# -- inputs ------------------------------------------------------------------
def scene_file(arg: str | None) -> Path:
    """The file a --scene argument names (a path, or a shipped scene's name)."""
    from drake_dcg.resources import default_scene_path, scene_path

    return scene_path(arg) if arg else default_scene_path()


def load_scene(arg: str | None, robot: str | None = None):
    """The scene a --scene argument names, validated (for ROBOT instead of its own, if given)."""
    from drake_dcg.scene.schema import load_scene as load

    return load(scene_file(arg), robot=robot)


def model_files(folder: str | None) -> list[Path]:
    """The files of a model folder (what an output must not overwrite)."""
    from drake_dcg.resources import default_model_dir

    path = Path(folder) if folder else default_model_dir()
    try:
        return sorted(p for p in path.iterdir() if p.is_file())
    except OSError:
        return []


def load_model(folder: str | None):
    """The model of a --model argument; its object types and colours become known to the rest of
    the command (use_model_words)."""
    from drake_dcg.inference import load_model as load
    from drake_dcg.resources import default_model_dir

    path = Path(folder) if folder else default_model_dir()
    if not path.exists():
        raise CliError(f"model folder not found: {path}")
    model = load(path)
    use_model_words(model)
    return model


_ENV = "DRAKE_DCG_LEXICON"
_saved_env: list[str | None] = []      # DRAKE_DCG_LEXICON before the command added to it
_model_word_files: list[Path] = []     # the temporary lexicon files added, removed at the end


def use_model_words(model) -> None:
    """Make the object types and colours a model carries in its lexicon (trained with a lexicon
    file, used without it) known to every loader of the command: the scene's validation, the
    case files, the plant's shapes, the plots. They go into a temporary lexicon file added to
    DRAKE_DCG_LEXICON until `forget_model_words` (app.main calls it when the command ends);
    types and colours of the lexicon in use are never replaced."""
    from drake_dcg.lexicon import load_lexicon

    lexicon = getattr(model, "lexicon_", None) or getattr(model, "lexicon", None)  # fitted or loaded
    raw = getattr(lexicon, "raw", None)
    if not isinstance(raw, dict):
        return
    current = load_lexicon()
    taken = {w for t in current.types.values() for w in t.words}
    types = {name: dict(entry, words=[w for w in entry.get("words", []) if w not in taken])
             for name, entry in (raw.get("types") or {}).items()
             if name not in current.types and isinstance(entry, dict)}
    types = {name: entry for name, entry in types.items() if entry["words"]}
    colors = {name: value for name, value in (raw.get("colors") or {}).items() if name not in current.colors}
    if not types and not colors:
        return
    import tempfile  # only when the model carries words the lexicon in use lacks (start-up, issue 24)

    import yaml

    fd, name = tempfile.mkstemp(prefix="drake_dcg_model_words.", suffix=".yaml")
    with os.fdopen(fd, "w", encoding="utf-8") as f:
        yaml.safe_dump({"format_version": raw.get("format_version", 1), "types": types, "colors": colors}, f)
    if not _saved_env:
        _saved_env.append(os.environ.get(_ENV))
    _model_word_files.append(Path(name))
    old = os.environ.get(_ENV)
    os.environ[_ENV] = name if not old else os.pathsep.join([old, name])


def forget_model_words() -> None:
    """Undo use_model_words: DRAKE_DCG_LEXICON as before the command, the temporary files removed."""
    if _saved_env:
        before = _saved_env.pop()
        if before is None:
            os.environ.pop(_ENV, None)
        else:
            os.environ[_ENV] = before
    while _model_word_files:
        _model_word_files.pop().unlink(missing_ok=True)


# -- outputs -----------------------------------------------------------------
def check_output_path(dest: str | None, what: str, suffixes: tuple[str, ...] = ()) -> None:
    """Refuse an output destination before any work is done (exit 2), so a long run
    does not end in a file that cannot be written."""
    if dest is None or dest == "-":
        return
    if dest == "":
        raise CliError(f"{what}: empty file name")
    path = Path(dest)
    if path.is_dir():
        raise CliError(f"{what} {dest}: is a folder, not a file")
    if suffixes and path.suffix.lower() not in suffixes:
        raise CliError(f"{what} {dest}: the file name must end in {' or '.join(suffixes)}")
    parent = path.parent
    while not parent.exists() and parent != parent.parent:
        parent = parent.parent
    if not parent.is_dir():
        raise CliError(f"{what} {dest}: {parent} is a file, not a folder")
    if not os.access(parent, os.W_OK) or str(parent).startswith("/proc"):
        raise CliError(f"{what} {dest}: cannot write in {parent}")


def _same_file(a: Path, b: Path) -> bool:
    """Whether two paths name one file: through symbolic links (realpath) and hard links (inode)."""
    try:
        return os.path.samefile(a, b)
    except OSError:  # one of them does not exist (yet)
        return os.path.realpath(a) == os.path.realpath(b)


def refuse_overwriting(outputs: dict[str, str | None], inputs: dict[str, object]) -> None:
    """Exit 2 before any work when an output would replace an input or another output.

    OUTPUTS maps an option ("--json") to its destination ('-' and None are skipped);
    INPUTS maps a description ("scene file") to a path or a list of paths. The
    lexicon files in use (shipped and DRAKE_DCG_LEXICON) are inputs of every command.
    """
    from drake_dcg.lexicon import lexicon_paths

    named: list[tuple[str, Path]] = []
    for what, value in {**inputs, "lexicon file": list(lexicon_paths())}.items():
        for path in (value if isinstance(value, (list, tuple)) else [value]):
            if path is not None and str(path) not in ("", "-"):
                named.append((what, Path(path)))
    written: list[tuple[str, Path]] = []
    for option, dest in outputs.items():
        if dest is None or dest in ("", "-"):
            continue
        out = Path(dest)
        for what, path in named:
            if _same_file(out, path):
                raise CliError(f"{option} {dest}: is the {what} {path} itself; writing it would destroy "
                               f"the input (choose another file name)")
        for other, path in written:
            if _same_file(out, path):
                raise CliError(f"{option} {dest}: is also the {other} output; give each output its own file")
        written.append((option, out))


def check_output_folder(dest: str, what: str) -> None:
    path = Path(dest)
    if path.exists() and not path.is_dir():
        raise CliError(f"{what} {dest}: is a file, not a folder")
    check_output_path(str(path / "x"), what)


def write_outputs(outputs: list[tuple[str, str | None, Callable[[], object]]]) -> list[str]:
    """Write each (option, destination, writer) in order; return one message per failure.

    One output that cannot be written (a full disk, a folder removed meanwhile)
    does not stop the others: the caller reports the failures after the rest are
    written. Every writer is atomic, so a failed one leaves no partial file.
    """
    failures = []
    for option, dest, writer in outputs:
        if dest is None:
            continue
        missing = missing_folder(dest)
        try:
            writer()
        except OSError as e:
            failures.append(f"could not write {option} {dest}: {e.strerror or e}")
        say_created(option, dest, missing)
    return failures


_SAID_CREATED: set[str] = set()


def missing_folder(dest: str | None) -> Path | None:
    """The outermost folder of DEST's that does not exist yet (writing DEST creates it), None if none."""
    if dest in (None, "", "-"):
        return None
    top = None
    parent = Path(dest).parent
    while not parent.exists() and parent != parent.parent:
        top, parent = parent, parent.parent
    return top


def say_created(option: str, dest: str, missing: Path | None) -> None:
    """A folder an output created is said on stderr (docs/cli.md), once: the user sees where files went."""
    if missing is None or not missing.is_dir() or str(missing) in _SAID_CREATED:
        return
    _SAID_CREATED.add(str(missing))
    print(f"drake-dcg: created the folder {missing} for {option} {dest}", file=sys.stderr)


def write_json(obj, dest: str | None, what: str = "--json") -> None:
    """Write JSON to a file atomically, or to stdout for '-' (folders DEST needs are created and said)."""
    if dest is None:
        return
    text = json.dumps(obj, indent=2) + "\n"
    if dest == "-":
        sys.stdout.write(text)
        return
    missing = missing_folder(dest)
    atomic_write_text(dest, text)  # creates missing folders, said below
    say_created(what, dest, missing)
