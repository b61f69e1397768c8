"""Command line: ``contactlcp solve``, ``check``, ``study``, ``demo``, ``verify``, ``--version``.

Exit codes (also in ``--help``): 0 solved (check: the model is valid; verify: every check
passed); 1 bad input (a model file or option that is wrong, loads or stage factors too
large to be solved for, pairs whose dense matrices exceed the machine's memory, a load
history that cannot start, or an output directory that cannot be written); 2 solved with
status mechanism (the LCP ended on a ray: the loads cannot be carried through the
contacts; a load history: a mechanism inside a closed stage, while an open-ended stage
that ends on its mechanism is 0); 3 no result: status "failed" (numerical trouble, e.g. a
path end that fails its checks, a state that is not finite, a stage whose load factor
stopped growing) or "max_steps" (step limit reached; a load history: a stage at its own
step limit), or an internal error; 4 verification failed. Library code never prints;
this module and :mod:`contactlcp.console` (what the commands print) do.
"""

from __future__ import annotations

import argparse
import contextlib
import signal
import sys
import textwrap
import time
from pathlib import Path

import numpy as np

from contactlcp import __version__
from contactlcp.analysis import ALGORITHMS, ContactResult, solve
from contactlcp.console import (_fmt_seconds, _interactive, _n, _print_history, _print_result,
                                _print_solve, _units_line, print_model)
from contactlcp.study.command import _check_study, cmd_study
from contactlcp.errors import Interrupted, ModelError
from contactlcp.examples import three_plates
from contactlcp.io import results as result_files
from contactlcp.stages import HistoryResult

EXIT_SOLVED, EXIT_BAD_INPUT, EXIT_NO_SOLUTION, EXIT_INTERNAL, EXIT_VERIFY_FAILED = 0, 1, 2, 3, 4

#: result status -> exit code of ``contactlcp solve``
STATUS_EXIT = {"solved": EXIT_SOLVED, "mechanism": EXIT_NO_SOLUTION, "ray": EXIT_NO_SOLUTION,
               "failed": EXIT_INTERNAL, "max_steps": EXIT_INTERNAL}

EXIT_CODES = (
    "exit codes:\n"
    "  0  solved (check: the model is valid; verify: every check passed)\n"
    "  1  bad input: the message names the file, table and field (or the option),\n"
    "     or an --out folder that cannot be used (a file, not writable); also loads\n"
    "     too large to solve for, a model too large for the machine's memory, a load\n"
    "     history that cannot start\n"
    "  2  solved with status mechanism (an LCP ray): the loads cannot be carried\n"
    "     through the contacts; the message says which body moves how (a load\n"
    "     history: a mechanism inside a closed stage; an open-ended stage that\n"
    "     ends on its mechanism, at the collapse load factor, is exit code 0)\n"
    "  3  no result: status failed (numerical trouble, e.g. a state that is not\n"
    "     finite) or max_steps (step limit; a load history: one stage at its own\n"
    "     limit), with the message; or an internal error\n"
    "  4  verification failed (verify)\n"
    "  130, 143  interrupted (SIGINT: Ctrl-C, SIGTERM): an --out folder keeps the\n"
    "     complete files of its earlier run (a study: the finished cases)"
)

#: the progress display appears only on runs longer than this [s]
PROGRESS_DELAY = 1.0

#: the units of the demo (the bundled three plates: N, m, Pa)
DEMO_UNITS = {"force": "N", "length": "m"}
#: contact.csv columns of the demo (N, m, Pa)
CSV_COLUMNS = result_files.contact_columns(DEMO_UNITS)


def _summary(result: ContactResult, seconds: float) -> dict:
    return result_files.summary(result, seconds=seconds)


def cmd_demo(args: argparse.Namespace) -> int:
    out = (result_files.prepare_output_dir(args.out, result_files.DEMO_FILES) if args.out
           else None)
    model = three_plates()
    print("ContactLCP demo: the seed's three plates with gaps (method.md §8, example 3)")
    print("  three plates 2 m x 8 m, 0.01 m gaps, bases fixed, plane stress, E = 3.5e4 MPa, "
          "nu = 0.27, f = 0.19,")
    print("  1e5 kN horizontal force at the top of the left plate (units N, m, Pa)\n")
    results = {}
    for algorithm in ALGORITHMS:
        t0 = time.perf_counter()
        res = solve(model, algorithm=algorithm)
        res.units = dict(DEMO_UNITS)
        dt = time.perf_counter() - t0
        results[algorithm] = (res, dt)
        _print_result(res, dt)
        print()
    (a, _), (b, _) = (results[name] for name in list(ALGORITHMS)[:2])
    if a.success and b.success:
        scale = np.abs(a.table.x_n).max()
        same = list(a.table.state) == list(b.table.state)
        print(f"both algorithms agree: max |x_n diff| / max x_n = "
              f"{np.abs(a.table.x_n - b.table.x_n).max() / scale:.1e}, states "
              f"{'identical' if same else 'DIFFERENT'}; steps {a.steps} and {b.steps} "
              "(the seed's program: 142)")
    if out is not None:  # summary.json last, with the list of files
        steps = [lambda d, a=a, r=r: result_files.write_contact_csv(
            r, d / f"contact_{a}.csv") for a, (r, _) in results.items()]
        result_files.write_outputs(out, steps, {a: _summary(r, dt)
                                                for a, (r, dt) in results.items()})
        print(f"results written to {out}/ (contact_compression.csv, contact_load.csv, "
              "summary.json)")
    ok = all(r.success for r, _ in results.values())
    return EXIT_SOLVED if ok else EXIT_NO_SOLUTION


class _ProgressDisplay:
    """The progress callback of ``solve``: a transient rich display (steps, the path
    parameter) that starts only once the run has lasted ``delay`` seconds, and only on an
    interactive terminal outside CI. It never writes to a pipe or a log."""

    def __init__(self, algorithm: str, delay: float | None = None, history: bool = False):
        alg = ALGORITHMS[algorithm]
        # a load history reports (events, the stage parameter t): no bar, t as it grows
        self.load = alg.load_factor and not history
        self.what = "stage parameter t" if history else alg.parameter
        self.enabled = _interactive()
        self.delay = PROGRESS_DELAY if delay is None else delay
        self.start = time.perf_counter()
        self.progress = None
        self.task = None

    def __call__(self, steps: int, parameter: float) -> None:
        if not self.enabled:
            return
        if self.progress is None:
            if time.perf_counter() - self.start < self.delay:
                return
            self._begin()
        done = min(max(parameter, 0.0), 1.0) if self.load else None
        self.progress.update(self.task, completed=done, steps=steps,
                             value=f"{parameter:.6g}")

    def _begin(self) -> None:
        from rich.console import Console
        from rich.progress import (BarColumn, Progress, SpinnerColumn, TextColumn,
                                   TimeElapsedColumn)

        self.progress = Progress(
            SpinnerColumn(), TextColumn("solving"), BarColumn(),
            TextColumn("step {task.fields[steps]:>6}"),
            TextColumn(f"{self.what} = {{task.fields[value]}}"), TimeElapsedColumn(),
            console=Console(file=sys.stdout), transient=True)
        self.progress.start()
        self.task = self.progress.add_task("solve", total=1.0 if self.load else None,
                                           steps=0, value="")

    def close(self) -> None:
        if self.progress is not None:
            self.progress.stop()
            self.progress = None


def _load(path: str):
    from contactlcp.io import load_model
    return load_model(path)


def history_exit(history) -> int:
    """The exit code of a load history: 0 when it ran to its end (an open-ended stage
    ending on its mechanism is its end), 2 when a mechanism formed inside a closed stage
    (the loads cannot be carried), 3 when it has no result: a stage failed or stopped at
    its step limit (max_steps), or no stage ran."""
    if not history.stages or history.status in ("failed", "max_steps") or any(
            s.status in ("failed", "max_steps") for s in history.stages):
        return EXIT_INTERNAL
    last = history.stages[-1]
    if last.status == "mechanism" and not last.stage.open_ended:
        return EXIT_NO_SOLUTION
    return EXIT_SOLVED


def cmd_solve(args: argparse.Namespace) -> int:
    mf = _load(args.model)
    staged = bool(mf.contact_model.stages)
    if args.all_stages and not staged:
        raise ModelError(f"--all-stages: {mf.source} has no load history; it is for a "
                         "model with [[stages]] (leave the option out)")
    out = (result_files.prepare_output_dir(args.out, _solve_files(args, staged),
                                           inputs=mf.inputs) if args.out
           else None)  # checked before solving
    report_to = _report_path(args.report, out, mf.inputs)
    units = dict(result_files.units_of(mf.units), stress_unit=args.stress_unit)
    from contactlcp.post.units import figure_units
    figure_units(mf.units or None, args.stress_unit)  # a stress unit that does not fit: now
    if staged and args.algorithm:
        raise ModelError(f"--algorithm {args.algorithm}: {mf.source} has a load history "
                         "([[stages]]), which follows the exact quasi-static evolution of its "
                         "stages; --algorithm is for single-shot solves (leave it out)")
    algorithm = args.algorithm or mf.solver["algorithm"]
    max_steps = args.max_steps if args.max_steps is not None else mf.solver["max_steps"]
    t0 = time.perf_counter()
    # the model and the warnings on its data (E in MPa, a side on the wrong face), once,
    # before solving: ModelFile.solve reuses this prepared model
    print_model(mf, mf.prepare(), units)
    display = _ProgressDisplay(algorithm, history=staged)
    try:  # ModelFile.solve names the file in a ModelError raised while solving
        result = mf.solve(max_steps=max_steps, progress=display,
                          **({} if staged else {"algorithm": algorithm}))
    finally:
        display.close()
    seconds = time.perf_counter() - t0
    if isinstance(result, HistoryResult):
        return _finish_history(args, mf, result, seconds, units, out, report_to)
    _print_solve(mf, result, seconds, units, header=False)
    if out is not None:  # the earlier run's files go first; summary.json lists the new
        figures = None
        if not args.no_figures:
            from contactlcp.post import save_figures
            figures = lambda d: save_figures(result, d, stress_unit=args.stress_unit,
                                             units=mf.units or None)
        paths = result_files.write_all(result, out, mf.units,
                                       figures=_with_report(figures, report_to, out, result,
                                                            mf, seconds, args.stress_unit),
                                       source=str(mf.source), title=mf.title,
                                       seconds=seconds)
        print(f"written to {out}/: {', '.join(p.name for p in paths)}")
    _report_alone(report_to, out, result, mf, seconds, args.stress_unit)
    code = STATUS_EXIT.get(result.status, EXIT_INTERNAL)
    if code != EXIT_SOLVED:  # the message is in the summary above; say why the code
        print(f"contactlcp solve: status {result.status!r} (exit code {code})",
              file=sys.stderr)
    return code


def _solve_files(args, staged: bool) -> tuple[str, ...]:
    """The names ``solve --out`` may write with these options (checked before solving:
    none may be a file of the user's, a folder, or an input)."""
    figures = () if args.no_figures else result_files.FIGURE_FILES + (
        result_files.HISTORY_FIGURE_FILES if staged else ())
    report = (REPORT_FILE,) if args.report is True or (
        args.report is not None and args.out is not None
        and Path(args.report).resolve() == (Path(args.out) / REPORT_FILE).resolve()) else ()
    data = tuple(f for f in result_files.SOLVE_FILES
                 if f not in result_files.FIGURE_FILES and f != REPORT_FILE)
    return data + (("history.csv",) if staged else ()) + figures + report


def _finish_history(args, mf, history, seconds: float, units: dict, out,
                    report_to=None) -> int:
    from contactlcp.io import history_results

    _print_history(mf, history, seconds, units, header=False)
    if out is not None:
        figures = None
        if not args.no_figures:
            from contactlcp.post import save_history_figures
            figures = lambda d: save_history_figures(
                history, d, stress_unit=args.stress_unit, units=mf.units or None)
        paths = history_results.write_history_all(
            history, out, mf.units,
            figures=_with_report(figures, report_to, out, history, mf, seconds,
                                 args.stress_unit),
            all_stages=args.all_stages, source=str(mf.source), title=mf.title,
            seconds=seconds)
        print(f"written to {out}/: {', '.join(p.name for p in paths)}")
    _report_alone(report_to, out, history, mf, seconds, args.stress_unit)
    code = history_exit(history)
    if code != EXIT_SOLVED:
        print(f"contactlcp solve: load history {history.status!r} (exit code {code})",
              file=sys.stderr)
    return code


#: the report's name in an --out folder (``--report`` without a file)
REPORT_FILE = "report.html"


def _report_path(option, out, inputs=()) -> Path | None:
    """Where ``--report [FILE]`` writes: FILE, or ``report.html`` in the --out folder
    (without --out, in the current folder); None without the option. Found before
    solving, as bad input: a FILE whose folder does not exist; a FILE that is an input
    (the model file, a mesh); a FILE that is one of the --out folder's result files (it
    would replace one, or be removed by the next run); and a FILE that exists but is not
    a page contactlcp wrote (a user's file is never overwritten)."""
    if option is None:
        return None
    if option is True:
        path = (out if out is not None else Path(".")) / REPORT_FILE
        given = str(path)
    else:
        path, given = Path(option), option
        if path.is_dir():
            raise ModelError(f"--report {given}: is a folder; give a file name, e.g. "
                             f"{path / REPORT_FILE}")
        if not path.parent.is_dir():
            raise ModelError(f"--report {given}: the folder {path.parent} does not exist")
    here = path.resolve()
    if any(here == Path(f).resolve() for f in inputs if f is not None):
        raise ModelError(f"--report {given}: is an input of this run (the model file or "
                         "a mesh); give another file name, e.g. report.html")
    if out is not None and not _in_out(path, out) and out.resolve() in here.parents:
        rel = here.relative_to(out.resolve()).as_posix()
        listed = result_files.listed_files(out) or ()
        if rel in result_files.OUTPUT_FILES or rel in listed or any(
                r.fullmatch(rel) for r in result_files.OUTPUT_PATTERNS):
            raise ModelError(f"--report {given}: is a result file of the --out folder; "
                             "give --report without a file name (report.html in the "
                             "folder) or a name of your own")
    from contactlcp.io.outputs import written_by_contactlcp
    if path.exists() and not _in_out(path, out) and not written_by_contactlcp(path):
        raise ModelError(f"--report {given}: the file exists and is not a report of "
                         "contactlcp; it is left as it is: give a new file name, or move "
                         "the file away")
    return path


def _in_out(report_to, out) -> bool:
    """The report is one of the --out folder's files (listed in summary.json)."""
    return (report_to is not None and out is not None
            and report_to.resolve() == (out / REPORT_FILE).resolve())


def _with_report(figures, report_to, out, result, mf, seconds, stress_unit="auto"):
    """The figures step of the output folder, followed by the report when it goes into
    the folder (it embeds the PNG files just written, else draws the figures; its
    tables show the contact stresses in ``stress_unit``, as the console)."""
    if not _in_out(report_to, out):
        return figures

    def step(d: Path) -> list[Path]:
        from contactlcp.reporting import report
        drawn = list(figures(d)) if figures is not None else []
        return drawn + [report(result, d / REPORT_FILE, mf, seconds=seconds,
                               figures=drawn if drawn else True, stress_unit=stress_unit)]
    return step


def _report_alone(report_to, out, result, mf, seconds, stress_unit="auto") -> None:
    """``--report FILE`` outside the --out folder (or without one): written on its own."""
    if report_to is None or _in_out(report_to, out):
        return
    from contactlcp.reporting import report
    result_files.replace_file(report_to, lambda tmp: report(
        result, tmp, mf, seconds=seconds, stress_unit=stress_unit))
    print(f"report written to {report_to}")


def _body_line(b) -> str:
    if b.is_continuum:
        what = f"{b.element}, plane {b.plane}, thickness {b.thickness:g}"
    else:
        what = f"{b.element}, area {b.area:g}" + (f", inertia {b.inertia:g}"
                                                  if b.inertia is not None else "")
    return (f"    {b.name:<16} {what}: {b.mesh.n_nodes} nodes, {b.mesh.n_elements} "
            "elements")


def _interface_line(iface) -> str:
    from contactlcp.contact.pairs import COULOMB, ROUGH, TRESCA
    other = f"body {iface.body_b!r}" if iface.body_b is not None else "a rigid base"
    if iface.kind == ROUGH:
        law = "rough (no slip while closed)"
    elif iface.kind == COULOMB:
        law = f"Coulomb f = {iface.friction:g}"
    elif iface.kind == TRESCA:
        law = f"Tresca limit {iface.tresca:g}"
    else:
        law = "frictionless"
    return f"    {iface.name!r}: body {iface.body_a!r} on {other}, {law}"


def _given(value, per: str) -> str:
    """A load intensity as the user gave it: ``2.4e+06``, ``[1, 3]``, ``per edge``,
    ``q(x, y)``."""
    if callable(value):
        return "q(x, y)"
    v = np.asarray(value, dtype=float)
    if v.ndim == 0:
        return f"{float(v):g}"
    if v.shape == (2,) and per != "node":
        return f"[{v[0]:g}, {v[1]:g}]"
    return f"per {per}"


def _load_what(row, b) -> str:
    """What a load is, with the numbers a hand check needs: ``edge load on body 'ring':
    pressure 2.4e+06 on 6 edges, loaded length 0.522934, thickness 0.02``."""
    from contactlcp import fem
    load, body = row.load, f"body {b.name!r}"
    if isinstance(load, fem.NodalLoad):
        given = ", ".join(f"{k} {_given(getattr(load, k), 'node')}" for k in ("fx", "fy", "m")
                          if np.any(np.asarray(getattr(load, k), dtype=float) != 0))
        return f"nodal load on {body}: {given or 'zero'} at {_n(row.count, 'node')}"
    if isinstance(load, fem.EdgeLoad):
        given = " and ".join(f"{k} {_given(getattr(load, k), 'edge')}"
                             for k in ("pressure", "shear")
                             if callable(getattr(load, k))
                             or np.any(np.asarray(getattr(load, k), dtype=float) != 0))
        return (f"edge load on {body}: {given or 'zero'} on {_n(row.count, 'edge')}, loaded "
                f"length {row.size:.6g}, thickness {b.thickness:g}")
    if isinstance(load, fem.Gravity):
        g = np.asarray(load.g, dtype=float)
        what = (f"area {row.size:.6g} ({_n(row.count, 'element')}), thickness "
                f"{b.thickness:g}" if b.is_continuum else
                f"section area {b.area:g}, length {row.size:.6g} "
                f"({_n(row.count, 'element')})")
        return (f"gravity on {body}: g ({g[0]:g}, {g[1]:g}), density "
                f"{b.material.density or 0:g}, {what}")
    given = ", ".join(f"{k} {_given(getattr(load, k), 'element')}" for k in ("qx", "qy")
                      if callable(getattr(load, k))
                      or np.any(np.asarray(getattr(load, k), dtype=float) != 0))
    return (f"beam load on {body}: {given or 'zero'} ({load.axes} axes) on "
            f"{_n(row.count, 'element')}, length {row.size:.6g}")


def _load_lines(rows, model) -> list[str]:
    """Two lines per load: what it is, then its resultant, its nominal value and their
    ratio (values below 1e-12 of the load's size shown as 0)."""
    lines = []
    for row in rows:
        force = max(row.gross, float(np.abs(row.resultant[:2]).max()),
                    float(np.abs(row.nominal[:2]).max()))
        moment = max(row.gross_moment, abs(float(row.resultant[2])),
                     abs(float(row.nominal[2])))

        def fmt(v):
            return "  ".join(f"{k} {(0.0 if abs(x) <= 1e-12 * scale else x): .6g}"
                             for k, x, scale in zip(("Fx", "Fy", "M"), v,
                                                    (force, force, moment)))
        ratio = row.ratio
        lines.append(f"    case {row.case!r}, load {row.index + 1}: "
                     f"{_load_what(row, model.body(row.body))}")
        lines.append(f"      resultant {fmt(row.resultant)}   nominal {fmt(row.nominal)}   "
                     f"ratio {ratio:.6g}" if np.isfinite(ratio) else
                     f"      resultant {fmt(row.resultant)}   nominal {fmt(row.nominal)}   "
                     "ratio – (the nominal value is zero)")
    return lines


def cmd_check(args: argparse.Namespace) -> int:
    """Validate a model file and describe it: everything up to the LCP is done (assembly,
    pairs, the factorization of the basic system and the contact stiffness matrix), so a
    model that passes can be solved; nothing is pivoted."""
    mf = _load(args.model)
    cm, model = mf.contact_model, mf.model
    t0 = time.perf_counter()
    prepared = mf.prepare()                     # names the file in a ModelError
    n_stages = 0
    if cm.stages:                               # and a history that cannot start
        from contactlcp.history import check_history
        try:
            n_stages = check_history(prepared, cm.stages, cm.monitor)
        except ModelError as e:
            raise ModelError(f"{mf.source}: {e}") from None
    seconds = time.perf_counter() - t0
    system, pairs, notes = prepared.system, prepared.pairs, prepared.notes
    all_pairs = prepared.all_pairs                 # with the pairs left out
    dofs = system.dofs
    units = result_files.units_of(mf.units)
    print(f"{mf.source}: {mf.title}" if mf.title else mf.source)
    print(f"  units: {_units_line(units)}"
          + (f" ({mf.units['note']})" if "note" in mf.units else ""))
    solver = mf.solver
    print(f"  solver: algorithm {solver['algorithm']!r}, max_steps "
          f"{solver['max_steps'] if solver['max_steps'] is not None else 'none'}")
    print(f"  bodies ({len(model.bodies)}):")
    for b in model.bodies:
        print(_body_line(b))
    n_el = sum(b.mesh.n_elements for b in model.bodies)
    print(f"  total: {_n(n_el, 'element')}, {_n(dofs.n_nodes, 'node')}, "
          f"{_n(dofs.n_dofs, 'DOF')} ({len(system.fixed)} supported), "
          f"{_n(len(model.joints), 'joint')}, {_n(len(model.supports), 'support')}")
    case = ", ".join(f"{k} x {v:g}" for k, v in system.case.items()) or "none"
    n_loads = sum(len(v) for v in model.load_cases.values())
    print(f"  loads: {n_loads} in {_n(len(model.load_cases), 'case')}; solved combination: "
          f"{case}")
    print(f"  interfaces ({len(cm.interfaces)}), {_n(pairs.m, 'contact pair')}:")
    for k, iface in enumerate(cm.interfaces):
        n_all = int(np.sum(all_pairs.interface == k))
        n = int(np.sum(pairs.interface == k))
        left = f" ({n_all - n} left out)" if n_all != n else ""
        print(_interface_line(iface) + f": {_n(n, 'pair')}{left}")
        un = all_pairs.unmatched_b.get(iface.name, np.zeros(0, int))
        if iface.body_b is not None:
            if un.size:
                X = model.body(iface.body_b).mesh.nodes[un]
                shown = ", ".join(f"{int(i)} ({x:.4g}, {y:.4g})"
                                  for i, (x, y) in zip(un[:8], X[:8]))
                more = f" and {un.size - 8} more" if un.size > 8 else ""
                print(f"      side B: {un.size} unmatched nodes of body "
                      f"{iface.body_b!r} (local node (x, y)): {shown}{more}")
            else:
                print("      side B: every node matched")
    in_units = (f"{units['force']}; moment about the origin, {units['force']}·{units['length']}"
                if units["force"] and units["length"] else
                "consistent units; moment about the origin")
    print(f"  load resultants ({in_units}):")
    for name, (fx, fy, mz) in prepared.load_resultants().items():
        label = "solved combination" if name == "combination" else f"case {name!r}"
        print(f"    {label:<24} Fx {fx: .6g}  Fy {fy: .6g}  M {mz: .6g}")
    from contactlcp.fem.nominal import load_resultants
    rows = load_resultants(model, dofs)
    if rows:
        print(f"  each load at factor 1, its resultant beside its nominal value by hand "
              f"({in_units}):")
        for line in _load_lines(rows, model):
            print(line)
    print(f"  basic system factorized and contact stiffness computed "
          f"({_n(prepared.basic.n_links, 'link')}) in {_fmt_seconds(seconds)}")
    if n_stages:
        print(f"  load history: {_n(n_stages, 'stage')}, within the load limits; its "
              "unloaded state is unique, so it can start")
    for note in notes:
        print(f"  note: {note}")
    for warning in prepared.warnings:
        print(f"  warning: {warning}")
    _check_study(args.model)
    if not cm.interfaces:
        print("  no contact interface: solve treats it as a linear model (the same "
              "outputs and checks, no contact)")
    print("the model is valid and ready to solve (not solved)")
    return EXIT_SOLVED


def cmd_verify(args: argparse.Namespace) -> int:
    from contactlcp.verify import run, to_csv, to_markdown
    from contactlcp.verify.suite import write_figures

    out = (result_files.prepare_output_dir(args.out, result_files.VERIFY_FILES) if args.out
           else None)
    try:
        rows, seconds = run(args.case)
    except ValueError as exc:  # an unknown case name
        if isinstance(exc, ModelError) or "unknown case" not in str(exc):
            raise
        raise ModelError(f"--case: {exc}") from None
    table = to_markdown(rows, seconds)
    print(table)
    failed = [r for r in rows if r.passed is False]
    checked = [r for r in rows if r.passed is not None]
    print(f"{len(checked) - len(failed)} passed, {len(failed)} failed "
          f"({len(rows) - len(checked)} rows for comparison only)")
    if out is not None:
        figures = []

        def write(d: Path) -> list[Path]:  # an earlier run's files go first
            figures[:] = write_figures(d, args.case)
            pictures = "".join(f"![{p.stem}](figures/{p.name})\n\n" for p in figures)
            (d / "verification.md").write_text(
                "# Verification\n\nGenerated by `contactlcp verify --out docs`. Each row "
                "compares a computed value with its reference; tolerances are relative "
                "(absolute for a zero reference). Rows marked *info* are shown for "
                "comparison (published values that are not the reference, step counts next "
                "to the seed's, zones).\n\n"
                + table + ("\n## Figures\n\n" + pictures if pictures else ""))
            to_csv(rows, d / "verification.csv")
            return [*figures, d / "verification.md", d / "verification.csv"]

        result_files.write_outputs(
            out, [write], {"command": "verify", "cases": sorted({r.case for r in rows}),
                           "passed": len(checked) - len(failed), "failed": len(failed),
                           "seconds": seconds}, manifest="verification.json")
        print(f"written {out}/verification.md, {out}/verification.csv, "
              f"{out}/verification.json (the list of files) and {len(figures)} figures in "
              f"{out}/figures")
    return EXIT_VERIFY_FAILED if failed else EXIT_SOLVED


def _text(description: str) -> str:
    """Wrapped by hand: the raw formatter keeps the exit-code table's lines as written."""
    return textwrap.fill(description, 88)


class _Parser(argparse.ArgumentParser):
    """argparse exits with 2 on a usage error; here 2 means "mechanism", so 1."""

    def error(self, message: str):
        self.print_usage(sys.stderr)
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    fmt = argparse.RawDescriptionHelpFormatter
    parser = _Parser(
        prog="contactlcp", formatter_class=fmt,
        description=_text("Plane contact analysis with Coulomb friction as a linear "
        "complementarity problem, solved by Lemke pivoting."),
        epilog=EXIT_CODES,
    )
    parser.add_argument("--version", action="version", version=f"contactlcp {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")

    solve_p = sub.add_parser(
        "solve", help="solve a model file and write the results", formatter_class=fmt,
        description=_text("Solve a model file (docs/model-format.md) and print the "
        "status, steps, time, checks, the largest contact stresses and the zones. With --out, write "
        "contact.csv (one row per pair), nodes.csv (displacements and nodal stresses), "
        "summary.json, result.vtu (ParaView) and the figures (PNG). A model with "
        "[[stages]] follows its load history and prints every stage's end state and the "
        "collapse load factor; --out then writes the final state, history.csv (one row "
        "per event) and the load-displacement figures."),
        epilog=EXIT_CODES)
    solve_p.add_argument("model", metavar="MODEL.toml", help="the model file")
    solve_p.add_argument("--algorithm", choices=sorted(ALGORITHMS),
                         help="compression: artificial pre-compression; load: increasing "
                         "load (default: the file's [solver] algorithm)")
    solve_p.add_argument("--max-steps", type=int, metavar="N",
                         help="step limit (default: the file's [solver] max_steps); for "
                         "a load history, the most events of each stage")
    solve_p.add_argument("--out", metavar="DIR", help="write the result files here "
                         "(created if missing; a new or empty folder, or one an earlier "
                         "run wrote: the files its summary.json lists are replaced, "
                         "every other file stays)")
    solve_p.add_argument("--no-figures", action="store_true",
                         help="with --out: leave out the PNG figures")
    solve_p.add_argument("--stress-unit", default="auto", metavar="UNIT|auto",
                         help="stress unit of the console and the figures: auto (default: Pa, kPa or MPa "
                         "by the largest stress, when the model's stresses are in a unit "
                         "of pascals), Pa, kPa, MPa, GPa, or the model's own stress unit")
    solve_p.add_argument("--report", nargs="?", const=True, metavar="FILE",
                         help="write the HTML report (one self-contained file: the model, "
                         "checks, resultants, interfaces, figures, warnings) to FILE "
                         "(default: report.html in the --out folder, or in the current "
                         "folder without --out)")
    solve_p.add_argument("--all-stages", action="store_true",
                         help="with --out, for a model with [[stages]]: also the pair "
                         "table at the end of every stage (contact_stage1.csv, …)")
    solve_p.set_defaults(func=cmd_solve)

    study_p = sub.add_parser(
        "study", help="solve a model over a range of its inputs (a parameter study)",
        formatter_class=fmt,
        description=_text("Solve a model file for every case of a parameter study and "
        "write study.csv (one row per case: the parameters, then status, steps, the "
        "load factor of an open-ended stage, per interface sum N, sum T, zones, mobilised "
        "friction and eccentricity, the peak contact stresses, max |u| and the checks), "
        "study.json and a figure per varied parameter. A parameter is any scalar of the "
        "model file by its path: interfaces[0].friction or interfaces.<name>.friction, "
        "materials.<name>.E, loads[2].fx, loads.<case>.factor (multiplies a load case). "
        "Values: a:b:n (n points), v1,v2,... or {normal = [mean, sd], n = 500, seed = 1} "
        "(also uniform = [lo, hi]). Without --vary, the file's [study] table. A case "
        "that fails is a row with its status and message; the exit code is 0 when the "
        "study ran."), epilog=EXIT_CODES)
    study_p.add_argument("model", metavar="MODEL.toml", help="the model file")
    study_p.add_argument("--vary", action="append", metavar="PATH=VALUES",
                         help="a parameter and its values (repeatable; replaces the "
                         "file's [study.vary])")
    study_p.add_argument("--zip", action="store_true",
                         help="pair the parameters' values (equal lengths) instead of the "
                         "grid of all combinations")
    study_p.add_argument("--out", metavar="DIR", help="write the files here (default: "
                         "./study; a new or empty folder, or one an earlier run wrote: "
                         "only the files its study.json lists are replaced)")
    study_p.add_argument("--no-figures", action="store_true", help="leave out the figures")
    study_p.add_argument("--report", action="store_true",
                         help="also write study_report.html: one self-contained page with "
                         "the parameters, how the cases ran, the outputs' statistics, the "
                         "probabilities of a sample, the errors, the figures and the table "
                         "of cases")
    study_p.add_argument("--no-share", action="store_true",
                         help="prepare every case on its own (by default cases of the same "
                         "geometry share the factorization and R)")
    study_p.add_argument("--serial", action="store_true",
                         help="run the cases in this process, one after the other (by "
                         "default on a local Dask cluster)")
    study_p.add_argument("--workers", type=int, metavar="N",
                         help="worker processes of the local Dask cluster the command "
                         "starts and stops (default: one per core, at most one per case)")
    study_p.add_argument("--scheduler", metavar="ADDRESS",
                         help="run on an existing Dask cluster, e.g. tcp://HOST:8786 (its "
                         "workers need contactlcp and must read the model's files at "
                         "the same path)")
    study_p.set_defaults(func=cmd_study)

    check = sub.add_parser(
        "check", help="validate a model file and describe it, without solving",
        formatter_class=fmt,
        description=_text("Read a model file, assemble it and build its contact pairs "
        "(no contact stiffness, no solve); print the bodies with element kind and counts, the DOFs, "
        "the pairs per interface, the nodes of side B that face no node of side A, and "
        "the notes (e.g. pairs left out)."), epilog=EXIT_CODES)
    check.add_argument("model", metavar="MODEL.toml", help="the model file")
    check.set_defaults(func=cmd_check)

    demo = sub.add_parser("demo", help="solve a bundled example with both algorithms",
                          formatter_class=fmt,
                          description=_text("Solve the seed's three plates with both "
                          "algorithms, print the checks, zones and first steps, and write "
                          "the results."),
                          epilog=EXIT_CODES)
    demo.add_argument("--out", metavar="DIR", help="write contact_<algorithm>.csv and "
                      "summary.json here (a new or empty folder, or one an earlier run "
                      "wrote: only the files its manifest lists are replaced)")
    demo.set_defaults(func=cmd_demo)
    verify = sub.add_parser("verify", help="run the verification suite and print its table",
                            formatter_class=fmt,
                            description=_text("Solve the verification cases (the model "
                            "files of examples/, shipped with the package) and compare "
                            "with their reference values: print one row per value and the "
                            "time per case; exit code 4 if any check fails. With --out, "
                            "also write the table as verification.md and verification.csv "
                            "and the figures as PNG files in DIR/figures/, linked from "
                            "verification.md: the three plates' contact stresses, deformed "
                            "shape and path for each algorithm, the zones of the two bodies "
                            "against f, and the Hertz pressure profile."),
                            epilog=EXIT_CODES)
    from contactlcp.verify.suite import CASES  # the names, without running anything
    verify.add_argument("--case", action="append", metavar="NAME",
                        help="run only this case (repeatable): " + ", ".join(CASES))
    verify.add_argument("--out", metavar="DIR", help="write verification.md, "
                        "verification.csv, verification.json (the list of files) and the "
                        "figures (figures/*.png) here (a new or empty folder, or one an "
                        "earlier run wrote: only the files its manifest lists are "
                        "replaced)")
    verify.set_defaults(func=cmd_verify)
    return parser


def _on_signal(signum, _frame):
    raise Interrupted(signum)


@contextlib.contextmanager
def _terminate_as_interrupt():
    """SIGTERM raises :class:`Interrupted` while a command runs (main thread only)."""
    try:
        previous = signal.signal(signal.SIGTERM, _on_signal)
    except (ValueError, AttributeError):     # not the main thread
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return EXIT_BAD_INPUT
    try:
        with _terminate_as_interrupt():
            return args.func(args)
    except (KeyboardInterrupt, Interrupted) as exc:
        signum = getattr(exc, "signum", signal.SIGINT)
        name = signal.Signals(signum).name
        print(f"contactlcp {args.command}: interrupted ({name}); no result file was "
              "written or changed (an --out folder keeps the files of its earlier run)",
              file=sys.stderr)
        return 128 + int(signum)
    except ModelError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except OSError as exc:  # e.g. an output directory that cannot be written
        print(f"error: {exc.filename or ''}: {exc.strerror or exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except Exception as exc:  # the last line of defence: a bug, not bad input
        print(f"internal error: {type(exc).__name__}: {exc}", file=sys.stderr)
        return EXIT_INTERNAL


if __name__ == "__main__":
    sys.exit(main())
