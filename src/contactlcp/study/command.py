"""``contactlcp study`` and the check of a ``[study]`` table (``contactlcp check``): the
command line of :mod:`contactlcp.study`."""

from __future__ import annotations

import argparse
import os
import signal
import sys
from pathlib import Path

from contactlcp.console import _fmt_seconds, _interactive, _n
from contactlcp.errors import ModelError
from contactlcp.io import results as result_files


class _StudyProgress:
    """The progress bar of ``contactlcp study``: cases done of all, on an interactive
    terminal outside CI only (transient: nothing is left in a log)."""

    def __init__(self, total: int):
        self.total = total
        self.enabled = _interactive()
        self.progress = None

    def __enter__(self):
        if self.enabled:
            from rich.console import Console
            from rich.progress import (BarColumn, MofNCompleteColumn, Progress, TextColumn,
                                       TimeElapsedColumn, TimeRemainingColumn)
            self.progress = Progress(TextColumn("  cases"), BarColumn(), MofNCompleteColumn(),
                                     TimeElapsedColumn(), TimeRemainingColumn(),
                                     console=Console(file=sys.stdout), transient=True)
            self.progress.start()
            self.task = self.progress.add_task("study", total=self.total)
        return self

    def advance(self, cases: int = 1) -> None:
        if self.progress is not None:
            self.progress.advance(self.task, cases)

    def case_done(self, _case: int) -> None:
        self.advance(1)

    def __exit__(self, *exc):
        if self.progress is not None:
            self.progress.stop()
            self.progress = None


def cmd_study(args: argparse.Namespace) -> int:
    """``contactlcp study``: every case of the study, one row each (contactlcp.study). By
    default on a Dask ``LocalCluster`` started and stopped here (``--workers``, one per
    core), on an existing cluster with ``--scheduler``, in this process with
    ``--serial``. Everything that can be wrong with the input is found before a cluster
    starts or a task is sent. Exit code 0 once the study ran (failed cases are rows)."""
    from contactlcp.cli import EXIT_SOLVED              # (cli imports this module)
    from contactlcp.io.model_file import build, read_document
    from contactlcp.study import files as study_files, make_study, run_study, study_table
    if args.serial and (args.workers is not None or args.scheduler):
        raise ModelError("--serial runs the cases in this process: leave out --workers "
                         "and --scheduler")
    if args.scheduler and args.workers is not None:
        raise ModelError("--workers starts a local cluster; with --scheduler the cluster "
                         "at that address has its own workers: give one of the two")
    if args.workers is not None and args.workers < 1:
        raise ModelError(f"--workers {args.workers}: give at least 1")
    doc = read_document(args.model)
    build(doc, args.model)                      # the model itself is valid, before any case
    table = study_table(doc, args.model)
    if args.vary:
        from contactlcp.study.spec import parse_vary_options
        vary = parse_vary_options(args.vary)
        zipped, where = args.zip, "--vary"
    elif table is not None:
        vary, zipped = table
        zipped, where = zipped or args.zip, "study.vary"
    else:
        raise ModelError(f"{args.model}: nothing to vary; give --vary PATH=VALUES (e.g. "
                         "interfaces.<name>.friction=0.2:0.6:9) or a [study] table")
    study = make_study(doc, vary, zipped, args.model, where)
    out = Path(args.out or "study")
    result_files.prepare_output_dir(
        out, study_files.STUDY_FILES + (("study_report.html",) if args.report else ()),
        option="--out", inputs=(args.model,))
    n = len(study.cases)
    print(f"study of {args.model}: {n} {'case' if n == 1 else 'cases'} "
          f"({'zipped' if study.zip else 'grid'}; "
          + ", ".join(f"{p.path}: {len(p.values)} values" for p in study.parameters) + ")")
    share = not args.no_share
    if args.serial:
        executor = "serial"
        with _StudyProgress(n) as bar:
            result = run_study(doc, args.model, study, share=share, map=map,
                               progress=bar.case_done)
    else:
        from contactlcp.study.cluster import DaskMap, connect
        # a remote cluster's workers read the model's files at the same (absolute) path
        file = os.path.abspath(args.model) if args.scheduler else args.model
        workers = None if args.scheduler else min(args.workers or os.cpu_count() or 1, n)
        with connect(args.scheduler, workers) as client:
            with _StudyProgress(n) as bar:
                dmap = DaskMap(client, progress=bar.advance)
                where_ = (f"the cluster at {args.scheduler}" if args.scheduler else
                          "a local cluster")
                executor = f"{where_}, {dmap.threads} worker threads"
                print(f"  on {executor}")
                result = run_study(doc, file, study, share=share, map=dmap,
                                   chunk=dmap.chunk(n))
        result.source = args.model
    def write(d: Path) -> list[Path]:  # into a temporary folder, moved in when complete
        paths = [study_files.write_csv(result, d / "study.csv")]
        if not args.no_figures and result.rows:
            from contactlcp.study.plots import save_figures
            paths += save_figures(result, d)
        if args.report:
            from contactlcp.study.report import study_report
            paths.append(study_report(result, d / "study_report.html",
                                      [p for p in paths if p.suffix == ".png"], executor))
        return paths
    from contactlcp.study.files import summary as study_summary
    paths = result_files.write_outputs(out, [write], study_summary(result, executor=executor),
                                       manifest="study.json")
    if result.interrupted:
        print(f"  study interrupted ({result.interrupted}) after {len(result.rows)} of {n} "
              f"cases: the finished cases are in {out}/ (study.csv, study.json marked "
              "incomplete)", file=sys.stderr)
        return 128 + int(getattr(signal, result.interrupted))
    counts = ", ".join(f"{k} {v}" for k, v in sorted(result.counts().items()))
    print(f"  {n} cases in {_fmt_seconds(result.seconds)} "
          f"({result.seconds / max(n, 1):.3g} s per case; {result.groups} prepared "
          f"{'model' if result.groups == 1 else 'models'}"
          f"{', shared' if share else ', not shared'}): {counts}")
    if result.failed:
        print(f"  {result.failed} of {n} cases have no solved state (mechanism, failed or "
              "error): they are rows of study.csv with their status and message")
    print(f"written to {out}/: {', '.join(p.name for p in paths)}")
    return EXIT_SOLVED


def _check_study(path: str) -> None:
    """The model file's ``[study]`` table, when it has one, checked as ``contactlcp
    study`` would (every path resolved, every value read) and described; a wrong one is
    a ModelError naming the field."""
    from contactlcp.io.model_file import read_document
    from contactlcp.study import make_study, study_table
    doc = read_document(path)
    table = study_table(doc, path)
    if table is None:
        return
    vary, zipped = table
    study = make_study(doc, vary, zipped, path, "study.vary")
    what = "pairs of values (zip)" if zipped else "grid of all combinations"
    print(f"  study: {_n(len(study.parameters), 'parameter')}, {what}, "
          f"{_n(len(study.cases), 'case')} (contactlcp study runs it)")
    for p in study.parameters:
        kind = (f"sample of {len(p.values)}" if p.sampled else _n(len(p.values), "value"))
        print(f"    {p.path} ({p.target.canonical}): {kind}, {p.target.sharing()}")
