"""The output folder of a command (``--out DIR``): the names of the files contactlcp
writes, the check of the folder before anything is solved, and writing a run's files so
that nothing of the user's is touched and nothing half-written looks complete.

The rules (``docs/getting-started.md``, "The output folder"):

- A folder is contactlcp's when it holds a *manifest*: ``summary.json`` (``solve``,
  ``demo``), ``study.json`` (``study``) or ``verification.json`` (``verify``), whose
  ``"files"`` lists the files of the run that wrote it. A run removes only what the
  manifest lists; every other file and every folder stays. A folder that is not empty
  and holds no manifest is refused before anything is solved (``--out docs`` in a
  repository, ``--out .`` in a home folder): its files are somebody's.
- A run writes its files into a hidden temporary folder inside the output folder
  (``.contactlcp-partial-*``: the same file system, so moving is renaming), the
  manifest last. Only when every file is complete are the earlier run's files removed
  and the new ones moved into place, with SIGINT and SIGTERM held for those few
  renames: an interrupt or a failed write leaves the earlier complete set, or nothing,
  never a mix or a truncated file. A temporary folder left by a killed process is
  removed by the next run.
- Files are replaced by renaming, so a symbolic link of the user's at a result's name is
  replaced, never written through.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import re
import shutil
import signal
import tempfile
from pathlib import Path, PurePosixPath

import numpy as np

from contactlcp.errors import ModelError


#: the figures of ``contactlcp.post.save_figures`` (without a prefix): of a solved state
#: (``stress_contour.png`` when a body is a continuum), and ``load_path.png`` of the
#: increasing-load algorithm
FIGURE_FILES = ("contact_stress.png", "contact_zones.png", "stress_contour.png",
                "deformed_shape.png", "beam_forces.png", "load_path.png")
#: the figures of a load history (``contactlcp.post.save_history_figures``) that a
#: single-shot solve does not draw
HISTORY_FIGURE_FILES = ("load_displacement.png", "load_loop.png")
#: the files ``contactlcp solve --out`` writes (:func:`write_all` and the figures)
SOLVE_FILES = (("summary.json", "contact.csv", "interfaces.csv", "reactions.csv", "nodes.csv",
                "beam_forces.csv", "result.vtu") + FIGURE_FILES
               + ("report.html",))   # report.html: with --report
#: the files ``contactlcp solve --out`` writes for a load history besides those of
#: :data:`SOLVE_FILES` (and, with ``--all-stages``, ``contact_stage<k>.csv``: the names
#: of :data:`STAGE_CONTACT_FILE`)
HISTORY_FILES = ("history.csv",) + HISTORY_FIGURE_FILES
#: the per-stage contact files of ``--all-stages``, ``contact_stage1.csv`` …
STAGE_CONTACT_FILE = re.compile(r"contact_stage[1-9][0-9]*\.csv")
#: the files of ``contactlcp demo --out``
DEMO_FILES = ("summary.json", "contact_compression.csv", "contact_load.csv")
#: the files of ``contactlcp verify --out`` (its figures in ``figures/``)
VERIFY_FILES = (("verification.json", "verification.md", "verification.csv")
                + tuple(f"figures/three_plates_{a}_{f}" for a in ("compression", "load")
                        for f in FIGURE_FILES)
                + ("figures/two_bodies_zones.png", "figures/hertz_contact_stress.png"))
#: every file name contactlcp writes into an output folder, relative to it (with
#: :data:`OUTPUT_PATTERNS`): what a folder must not hold as a folder, and what
#: ``--report FILE`` may not name inside one
OUTPUT_FILES = tuple(dict.fromkeys(SOLVE_FILES + HISTORY_FILES + DEMO_FILES + VERIFY_FILES))
#: names of files contactlcp writes in a number not known in advance (whole-name matches)
OUTPUT_PATTERNS = (STAGE_CONTACT_FILE,)
#: the manifest entry of ``summary.json`` (and of the other manifests): the files of the
#: run that wrote it
MANIFEST = "files"
#: the files that hold a manifest, by command: ``solve``/``demo``, ``study``, ``verify``
MANIFEST_FILES = ("summary.json", "study.json", "verification.json")
#: the ``<meta name="generator">`` of every HTML page contactlcp writes: how ``--report
#: FILE`` knows a report of its own, which it may replace, from a user's file
GENERATOR = "contactlcp"
#: the temporary folder of a run being written (inside the output folder)
PARTIAL_PREFIX = ".contactlcp-partial-"


class OutputDirError(ModelError):
    """An output folder that cannot be used (bad input: exit code 1 of the command line)."""


def listed_files(out_dir) -> list[str] | None:
    """The files the manifests in ``out_dir`` list (names relative to it, the manifests
    themselves included), or None when the folder holds no manifest. A file of a
    manifest's name that is not one (not JSON, no ``"files"`` list) is the user's and
    is not read as one; a listed name that leaves the folder (absolute, ``..``) is
    ignored: a manifest never makes contactlcp remove anything outside it."""
    out = Path(out_dir)
    names: list[str] | None = None
    for manifest in MANIFEST_FILES:
        path = out / manifest
        if path.is_symlink() or not path.is_file():
            continue
        try:
            record = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, ValueError):
            continue
        files = record.get(MANIFEST) if isinstance(record, dict) else None
        if not isinstance(files, list):
            continue
        names = (names or []) + [manifest]
        names += [n for n in files if isinstance(n, str) and _inside(n)]
    return None if names is None else list(dict.fromkeys(names))


def _inside(name: str) -> bool:
    """``name`` is a relative path that stays inside the folder."""
    pure = PurePosixPath(name)
    return bool(name) and not pure.is_absolute() and ".." not in pure.parts \
        and "\\" not in name and not re.match(r"^[A-Za-z]:", name)


def _foreign(out: Path) -> list[Path]:
    """What ``out`` holds besides contactlcp's temporary folders."""
    return [p for p in out.iterdir() if not p.name.startswith(PARTIAL_PREFIX)]


def prepare_output_dir(path, files: tuple[str, ...] = OUTPUT_FILES,
                       option: str | None = "--out", inputs=()) -> Path:
    """Check an output folder before a run computes anything: create it (and its parents)
    if missing, make sure it is a folder one can write in, that it is new, empty or
    contactlcp's (it holds a manifest, :func:`listed_files`), that none of ``files`` (the
    names the run will write, e.g. :data:`SOLVE_FILES`) is a folder, nor the folder of
    one a file or a link, nor a file of the user's (one no manifest lists: it would be
    replaced), and that no file of ``inputs`` (the model file, its meshes) is
    one the run would replace or remove. Nothing is removed here. Raises
    :class:`OutputDirError` naming ``option`` and the path as given, with what to do;
    returns the folder."""
    given = str(path)
    out = Path(path)

    def fail(what: str, todo: str = "give another folder name"):
        raise OutputDirError(f"{option + ' ' if option else ''}{given}: {what}; {todo}")

    if out.exists() and not out.is_dir():
        fail("is a file, not a folder", "give a folder name")
    if not out.is_dir():
        for parent in out.parents:
            if parent.exists():
                if not parent.is_dir():
                    fail(f"{parent} is a file, not a folder", "give a folder name")
                break
        try:
            out.mkdir(parents=True, exist_ok=True)
        except PermissionError:
            fail("cannot create the folder (permission denied)",
                 "give a folder you can write to")
        except OSError as exc:
            fail(f"cannot create the folder ({exc.strerror or exc})")
    try:  # os.access is not enough (root, read-only file systems, ACLs): try it
        fd, probe = tempfile.mkstemp(prefix=".contactlcp-", dir=out)
    except OSError as exc:
        why = "permission denied" if isinstance(exc, PermissionError) else (
            exc.strerror or str(exc))
        fail(f"cannot write in this folder ({why})", "give a folder you can write to")
    else:
        os.close(fd)
        os.unlink(probe)
    for name in files:
        target = out / name
        if target.is_dir() and not target.is_symlink():
            fail(f"{target} is a folder, but contactlcp writes a file of that name",
                 "move it away or give another folder")
        sub = target.parent
        if sub != out and (sub.is_symlink() or (sub.exists() and not sub.is_dir())):
            what = "a link" if sub.is_symlink() else "a file"
            fail(f"{sub} is {what}, but contactlcp writes into a folder of that name",
                 "move it away or give another folder")
    listed = listed_files(out)
    if listed is None:
        held = _foreign(out)
        if held:
            shown = ", ".join(sorted(p.name for p in held)[:4]) + (
                f" and {len(held) - 4} more" if len(held) > 4 else "")
            fail(f"the folder holds files that contactlcp did not write ({shown}) and no "
                 f"manifest of an earlier run ({' or '.join(MANIFEST_FILES)}); contactlcp "
                 "replaces only the files its own manifest lists",
                 "give a new or empty folder, or one an earlier contactlcp run wrote")
    for name in files:      # a file of the user's where this run writes one of its own
        target = out / name
        if (target.is_file() or target.is_symlink()) and name not in (listed or ()):
            fail(f"{target} was not written by contactlcp (no manifest in the folder lists "
                 "it), but this run writes a file of that name",
                 "move it away or give another folder")
    doomed = {(out / n).resolve() for n in (listed or ())} | {
        (out / n).resolve() for n in files}
    for item in inputs:
        if item is not None and Path(item).resolve() in doomed:
            fail(f"{item} is an input of this run, but contactlcp would replace it there "
                 "with a result file", "give another output folder")
    return out


def clear_outputs(out_dir) -> list[Path]:
    """Remove the files the manifests of ``out_dir`` list (:func:`listed_files`; the
    manifests last) and the folders that are empty after it; any other file, and every
    folder that still holds something, stays. Returns the paths removed."""
    out = Path(out_dir)
    listed = listed_files(out) or []
    manifests = [n for n in listed if n in MANIFEST_FILES]
    removed = []
    for name in [n for n in listed if n not in manifests] + manifests:
        target = out / name
        if target.is_symlink() or target.is_file():
            target.unlink()
            removed.append(target)
            _prune(target.parent, out)
    return removed


def _prune(folder: Path, out: Path) -> None:
    """Remove ``folder`` and its parents below ``out`` while they are empty."""
    while folder != out and out in folder.parents:
        try:
            folder.rmdir()
        except OSError:
            return
        folder = folder.parent


@contextlib.contextmanager
def signals_held():
    """SIGINT and SIGTERM held while a few renames that must not be cut in two run, and
    delivered to the handlers in force when the block ends (Ctrl-C's KeyboardInterrupt,
    the command line's :class:`~contactlcp.errors.Interrupted`, or the default action).
    The handlers are swapped, not the signal mask: a mask holds a signal for one thread
    only, and the solver's thread pools would take it. Only the main thread can set
    handlers; elsewhere the block runs as it is."""
    pending: list[int] = []

    def hold(signum, _frame):
        pending.append(signum)

    held = (signal.SIGINT, signal.SIGTERM)
    try:
        previous = {s: signal.signal(s, hold) for s in held}
    except ValueError:                               # not the main thread
        yield
        return
    try:
        yield
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
        if pending:
            handler = previous[pending[0]]
            if callable(handler):
                handler(pending[0], None)
            elif handler == signal.SIG_DFL:
                signal.raise_signal(pending[0])


def remove_partial(out_dir) -> None:
    """Remove the temporary folders of runs into ``out_dir`` that were killed while
    writing (``.contactlcp-partial-*``: contactlcp's by name, never complete)."""
    out = Path(out_dir)
    if out.is_dir():
        for p in out.iterdir():
            if p.name.startswith(PARTIAL_PREFIX) and p.is_dir() and not p.is_symlink():
                shutil.rmtree(p, ignore_errors=True)


def written_by_contactlcp(path) -> bool:
    """``path`` is an HTML page contactlcp wrote (its generator tag; for the pages of
    versions before the tag, a ``<!DOCTYPE html>`` page whose head names contactlcp)."""
    try:
        with open(path, "rb") as fh:
            head = fh.read(65536).decode("utf-8", "replace")
    except OSError:
        return False
    if f'<meta name="generator" content="{GENERATOR}">' in head:
        return True
    return head.startswith("<!DOCTYPE html>") and "contactlcp" in head.lower()


def write_outputs(out_dir, steps, summary: dict | None = None,
                  manifest: str = "summary.json") -> list[Path]:
    """Write one run's files into ``out_dir`` (an existing folder, see
    :func:`prepare_output_dir`) so that it holds that run's files only, and never a half
    set: every ``step(folder)`` (it writes and returns a path or a list of paths) writes
    into a temporary folder inside ``out_dir``; then ``manifest`` (``summary.json``, or
    the command's own, :data:`MANIFEST_FILES`) is written there: ``summary`` plus
    ``"files"``, the names written (relative to the folder, the manifest first). Only
    then, with SIGINT and SIGTERM held, the earlier run's files (those its manifest
    lists: :func:`clear_outputs`) are removed and the new ones renamed into place, the
    manifest last. If a step fails or the run is interrupted before that, the temporary
    folder goes and the earlier run's files stay as they were. Returns the final paths,
    the manifest first."""
    if manifest not in MANIFEST_FILES:
        raise ValueError(f"{manifest!r} is not one of the manifests {MANIFEST_FILES}")
    out = Path(out_dir)
    remove_partial(out)
    tmp = Path(tempfile.mkdtemp(prefix=PARTIAL_PREFIX, dir=out))
    try:
        paths: list[Path] = []
        for step in steps:
            written = step(tmp)
            paths += [Path(written)] if isinstance(written, (str, os.PathLike)) else [
                Path(p) for p in written]
        names = [manifest] + [n for n in dict.fromkeys(_relative(p, tmp) for p in paths)
                              if n != manifest]
        outside = [n for n in names if not _inside(n)]
        if outside:
            raise RuntimeError(f"a result file was written outside the output folder: "
                               f"{outside[0]}")
        listed = set(listed_files(out) or ())
        taken = [n for n in names if n not in listed
                 and ((out / n).is_file() or (out / n).is_symlink())]
        if taken:                # the user's file: never replaced (checked before solving
            raise OutputDirError(   # for the names known then; here for every name)
                f"{out / taken[0]} was not written by contactlcp (no manifest in the folder "
                "lists it), but this run writes a file of that name; move it away or give "
                "another folder (nothing was written)")
        record = dict(summary or {})
        record[MANIFEST] = names
        text = json.dumps(_finite(record), indent=2, allow_nan=False) + "\n"
        (tmp / manifest).write_text(text, encoding="utf-8")
        with signals_held():
            clear_outputs(out)
            for name in names[1:] + names[:1]:        # the manifest last
                target = out / name
                target.parent.mkdir(parents=True, exist_ok=True)
                os.replace(tmp / name, target)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return [out / n for n in names]


def replace_file(path, write) -> Path:
    """Write one file of the user's choosing (``--report FILE``) atomically: ``write(tmp)``
    writes a temporary file beside ``path``, which is then renamed onto it (a link at
    ``path`` is replaced, not written through; an interrupted write leaves the file as
    it was). Returns ``path``."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        write(Path(tmp))
        with signals_held():
            os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return path


def _relative(path: Path, out: Path) -> str:
    try:
        return path.relative_to(out).as_posix()
    except ValueError:
        return str(path)


def _finite(v):
    """JSON has no NaN or infinity: ``null`` instead."""
    if isinstance(v, dict):
        return {k: _finite(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_finite(x) for x in v]
    if isinstance(v, np.ndarray):
        return _finite(v.tolist())
    if isinstance(v, np.bool_):
        return bool(v)
    if isinstance(v, (np.integer,)):
        return int(v)
    if isinstance(v, (float, np.floating)):
        return float(v) if math.isfinite(v) else None
    return v
