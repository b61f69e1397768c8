"""What the commands print: a result, a load history and its stages in words, with the
checks and their limits, the extreme contact stresses, the zones and resultants of each
interface and the reactions (:mod:`contactlcp.cli` calls these; library code never
prints)."""

from __future__ import annotations

import math
import os
import sys

import numpy as np

from contactlcp.analysis import CHECK_LIMITS, ContactResult, zones_phrase
from contactlcp.contact.resultants import PLACE_WORDS, SINGULAR
from contactlcp.contact.resultants import interface_resultants as interface_summary
from contactlcp.contact.sanity import largest_displacement, said_before
from contactlcp.io import results as result_files


#: what the checks printed for information (no limit) measure
CHECK_NOTES = {
    "gap consistency": "the gaps of the final scheme against the LCP's",
    "force consistency": "the forces of the final scheme against the LCP's",
    "gap couple": ("the couple g0 x_t of pairs across an initial gap, which node-to-node "
                   "contact leaves out of the balance"),
}


def _print_checks(result: ContactResult) -> None:
    print("  checks (relative to the forces and the largest displacement; limit, verdict):")
    for key, value in result.checks.items():
        limit = CHECK_LIMITS.get(key)
        if limit is None:
            note = CHECK_NOTES.get(key, "information")
            print(f"    {key:<20} {value:.2e}            (information: {note})")
        else:
            mark = "ok" if value <= limit else "FAILED"
            print(f"    {key:<20} {value:.2e}  {limit:.0e}  {mark}")
    residual = getattr(result.internals.lcp_result, "residual", None)
    if residual is not None and result.pairs.m:    # a linear model has no LCP
        print(f"  LCP residual max |min(z, w)| {residual:.2e}: absolute, in the LCP's own "
              "scaled unknowns (the relative measure is complementarity above)")


def _units_line(units: dict) -> str:
    """``force N, length m, stress Pa`` or ``consistent units (no [units] table)``."""
    if not (units["force"] or units["length"] or units["stress"]):
        return "consistent units (the model file has no [units] table)"
    return ", ".join(f"{k} {units[k]}" for k in ("force", "length", "stress") if units[k])


def _with(value: str, unit: str) -> str:
    """``1.5 kN`` or, in consistent units, ``1.5``."""
    return f"{value} {unit}" if unit else value


def _g4(v, unit): return _with(f"{v:.4g}", unit)          # noqa: E704


def _g4p(v, unit): return _with(f"{v:+.4g}", unit)        # noqa: E704


def _g6(v, unit): return _with(f"{v:.6g}", unit)          # noqa: E704


def _e4(v, unit): return _with(f"{v:.4e}", unit)          # noqa: E704


def _e4s(v, unit): return _with(f"{v: .4e}", unit)        # noqa: E704


def _print_extremes(result: ContactResult, stress: str = "", scale: float = 1.0,
                    force: str = "") -> None:
    """The largest |σn| and |τ| (no τ where every interface is frictionless), as reported
    (round-off below the checks' limits is zero), times ``scale`` (a display unit); the
    largest forces where some pair is a point contact (no tributary length: a force,
    not a stress)."""
    ext = result_files.extremes(result)
    points = bool(np.any(~(result.pairs.length > 0)))
    rows = [("sigma_n", "normal stress sigma_n", stress, scale),
            ("tau", "shear stress tau", stress, scale)]
    if points:
        rows += [("x_n", "normal force x_n", force, 1.0),
                 ("x_t", "tangential force x_t", force, 1.0)]
    for key, name, unit, factor in rows:
        e = ext.get(key)
        if e is not None:
            print(f"  largest {name:<22} {_e4s(factor * e['value'], unit)} at "
                  f"{result.pairs.describe(e['pair'])}{_singular(e, unit, factor)}")


def _singular(e: dict, unit: str, factor: float) -> str:
    """``, at an end of the interface: a singular value …; mean over the closed length
    …``: what the largest σn is beside the interface's mean (nothing for τ)."""
    out = ""
    if e.get("place") in PLACE_WORDS:
        out += f", {PLACE_WORDS[e['place']]}: {SINGULAR}"
    if e.get("mean") is not None:
        out += f"; mean over the closed length {_e4(factor * e['mean'], unit)}"
    return out


def _foundation_line(r: dict, L: str, stress: str, scale: float) -> str | None:
    """What an engineer checks on a foundation (contact.resultants): the width B, the
    eccentricity against B/6, the rigid-footing pressures, the factor of safety against
    sliding; None where none applies."""
    parts = []
    if r["e_limit"] is not None:
        e, lim = r["eccentricity"], r["e_limit"]
        parts.append(f"foundation: B {_g4(r['width'], L)} (thickness "
                     f"{_g4(r['thickness'], L)})")
        q = lambda v: _g4(scale * v, stress)                       # noqa: E731
        at = r["q_max_at"]
        where = f" at ({at[0]:.4g}, {at[1]:.4g})" if at is not None else ""
        ecc = f"e {_g4p(e, L)}" if e else "e 0 (N at the centre)"
        if r["middle_third"]:
            parts.append(f"{ecc} within B/6 = {_g4(lim, L)} (the middle third); "
                         f"rigid-footing pressures q_max {q(r['q_max'])}{where}, "
                         f"q_min {q(r['q_min'])}")
        elif r["q_max"] is not None:
            parts.append(f"{ecc} outside B/6 = {_g4(lim, L)}: on a rigid footing "
                         f"the far edge lifts, q_max {q(r['q_max'])}{where} over a contact "
                         f"length {_g4(r['contact_length'], L)}, q_min 0")
        else:
            parts.append(f"{ecc} beyond B/2: the resultant lies outside the base "
                         "(a rigid footing overturns)")
    if r["sliding_fs"] is not None:
        parts.append(f"sliding: FS = f ΣN / |ΣT| = {r['sliding_fs']:.4g}")
    return "      " + "; ".join(parts) if parts else None


def _print_result(result: ContactResult, seconds: float) -> None:
    print(f"algorithm '{result.algorithm}': {result.status} in {result.steps} steps, "
          f"{seconds:.2f} s")
    print(f"  {result.message}")
    if result.table is not None:
        u = dict(result_files.units_of(result.units), stress_unit="auto")
        stress, scale = _display_stress(result, u)
        _print_extremes(result, stress, scale, force=u["force"])
        _print_checks(result)
    shown = result.events[:5]
    if shown:
        print(f"  first {len(shown)} of {len(result.events)} steps:")
        for e in shown:
            print(f"    {e.text}")


def _n(count: int, word: str) -> str:
    return f"{count} {word}" if count == 1 else f"{count} {word}s"


def _fmt_seconds(t: float) -> str:
    return f"{t:.3f} s" if t < 10 else f"{t:.1f} s"


def _memory_line(memory: dict) -> str | None:
    """``peak memory: assembly 120 MB, contact stiffness 480 MB, ...``: the peak resident
    memory of the process in each phase (None when none was measured)."""
    parts = [f"{k} {v:.0f} MB" for k, v in memory.items() if math.isfinite(v)]
    return "peak memory: " + ", ".join(parts) if parts else None


def print_model(mf, prepared, units: dict) -> None:
    """What ``solve`` prints before solving: the file and its title, the model's size
    and units, and the warnings on the data (``prepared.warnings``: a side on the wrong
    face, E in MPa, …), said here once and not again with the result."""
    model, dofs, pairs = mf.model, prepared.system.dofs, prepared.pairs
    print(f"{mf.source}: {mf.title}" if mf.title else mf.source)
    bodies = "1 body" if len(model.bodies) == 1 else f"{len(model.bodies)} bodies"
    print(f"  model: {bodies}, {_n(dofs.n_nodes, 'node')}, {_n(dofs.n_dofs, 'DOF')}, "
          f"{_n(pairs.m, 'contact pair')} on "
          f"{_n(len(pairs.names), 'interface')}; units: {_units_line(units)}")
    for warning in prepared.warnings:
        print(f"  warning: {warning}")
    sys.stdout.flush()              # seen before a long solve, also through a pipe


def _print_solve(mf, result: ContactResult, seconds: float, units: dict,
                 header: bool = True) -> None:
    """A single-shot solve; ``header`` False where :func:`print_model` printed the
    model before solving."""
    prepared = mf.prepare()          # the prepared model of this result (cached)
    if header:
        print_model(mf, prepared, units)
    phases = ", ".join(f"{k} {v:.3f}" for k, v in result.timings.items())
    how = (f"algorithm '{result.algorithm}': {result.status} in {_n(result.steps, 'step')}"
           if result.pairs.m else f"linear model (no contact): {result.status}")
    print(f"{how}, {_fmt_seconds(seconds)} ({phases} s)")
    memory = _memory_line(result.memory)
    if memory:
        print(f"  {memory}")
    print(f"  {result.message}")
    if result.table is not None:
        _print_state(result, units)
    for note in result.notes:
        print(f"  note: {note}")
    for warning in result.warnings:       # those on the data were said before solving
        if not said_before(warning, prepared.warnings):
            print(f"  warning: {warning}")


def _display_stress(result: ContactResult, units: dict) -> tuple[str, float]:
    """The stress unit the console shows (``--stress-unit``, as on the figures) and the
    factor from the model's stress unit to it."""
    from contactlcp.post.units import figure_units
    peak = result_files.extremes(result).get("sigma_n", {}).get("value")
    fu = figure_units(result.units or None, units.get("stress_unit"), peak)
    return (fu.stress or ""), 1.0 / fu.stress_factor


def _print_state(result: ContactResult, units: dict) -> None:
    """The checks, the largest stresses and displacement, and the zones of a result
    with a pair table (a single-shot solve, or the end of a stage)."""
    _print_checks(result)
    stress, scale = _display_stress(result, units)
    _print_extremes(result, stress, scale, force=units["force"])
    big = largest_displacement(result.solution)
    if big is not None:
        print(f"  largest displacement |u| {_e4(big['value'], units['length'])} at node "
              f"{big['node']} of body {big['body']!r} ({big['x']:.4g}, {big['y']:.4g}): "
              f"ux {big['ux']:.4e}, uy {big['uy']:.4e}; model size {big['model_size']:.4g}")
    if result.pairs.m:
        print(f"  zones: {zones_phrase(result.table.counts())}")
    L, F = units["length"], units["force"]
    for r in interface_summary(result):
        counts = {k: r[k] for k in ("stick", "slip", "closed", "open")}
        closed = (f"closed length {_g4(r['closed_length'], L)}" if r["closed_length"] > 0
                  or r["pairs"] == r["open"] else "point contacts")
        line = f"    {r['name']:<20} {zones_phrase(counts)}; {closed}; ΣN {_g6(r['N'], F)}"
        if r["mobilised"] is not None or r["T"] != 0.0:
            line += f", ΣT {_g6(r['T'], F)}"
        if r["eccentricity"] is not None:
            line += f"; N acts at ({r['x']:.4g}, {r['y']:.4g}), " + (
                f"{_g4p(r['eccentricity'], L)} from the centre" if r["eccentricity"]
                else "at the centre")
        if r["mobilised"] is not None:
            line += f"; friction mobilised {100 * r['mobilised']:.1f} %"
        print(line)
        found = _foundation_line(r, L, stress, scale)
        if found:
            print(found)
    _print_reactions(result, units)


def _print_reactions(result: ContactResult, units: dict) -> None:
    """The reactions block: one line per support and rigid base, their resultant and
    where it acts, the applied loads and the balance (:mod:`contactlcp.contact.reactions`)."""
    from contactlcp.contact.reactions import RIGID_BASE, reactions, short_name

    rec = reactions(result)
    if rec is None:
        return
    F, L = units["force"], units["length"]
    groups = rec["groups"]
    n_sup = sum(g["kind"] != RIGID_BASE for g in groups)
    n_base = len(groups) - n_sup
    which = f"{_n(n_sup, 'support')}, {_n(n_base, 'rigid base') if n_base else 'no rigid base'}"
    in_units = f"forces in {F}, moments in {F}·{L}" if F and L else "consistent units"
    print(f"  reactions ({which}; {in_units}, M_O about the origin):")

    def at(r):
        return "" if r["x"] is None else f"; acts at ({r['x']:.4g}, {r['y']:.4g})"

    for g in groups:
        name = g["name"] if g["kind"] != RIGID_BASE else f"rigid base {g['name']!r}"
        moment = f", M {g['M']:.6g}" if g["rotational"] else ""
        shared = ""
        if g["shared"]:    # one computation for every output: contact.reactions
            shared = (f"; {_n(g['shared'], 'node')} shared with "
                      f"{', '.join(short_name(rec, j) for j in g['shared_with'])}, "
                      "a DOF both hold counted there")
        print(f"    {name}: Rx {g['Rx']:.6g}, Ry {g['Ry']:.6g}{moment}, "
              f"M_O {g['M_origin']:.6g}{at(g)}{shared}")
    t, f = rec["resultant"], rec["loads"]
    print(f"    total: Rx {t['Rx']:.6g}, Ry {t['Ry']:.6g}, M_O {t['M_origin']:.6g}{at(t)}")
    gap = rec["gap_couple"]["M_origin"]
    if gap:
        print(f"    gap couple: M_O {gap:.6g} (the pairs across an initial gap, g0 x_t)")
    print(f"    applied loads: Fx {f['Fx']:.6g}, Fy {f['Fy']:.6g}, M_O {f['M_origin']:.6g}; "
          f"Σ reactions + Σ loads{' + gap couple' if gap else ''} = 0 to "
          f"{rec['equilibrium']:.1e} (relative)")


def _factors_line(stage) -> str:
    """``push 0 → 2.108, column 1, self-weight 1``: the cases the stage changed first."""
    changed, held = stage.factor_changes()
    return ", ".join([f"{c} {a:.6g} → {b:.6g}" for c, a, b in changed]
                     + [f"{c} {v:.6g}" for c, v in held]) or "no load case"


def limit_line(history) -> str | None:
    """The sentence on how the history ended, when it ended on a mechanism or without
    one: an open-ended stage at its collapse is the answer it was run for, ``Limit load
    reached: λ* = 2.108 (push): body 'footing' slides along +x``; a mechanism inside a
    closed stage, ``Mechanism in stage 2 ('pull') at t = 0.4905 (…): body 'column' lifts
    off …``."""
    if not history.stages:
        return None
    last = history.stages[-1]
    what = last.mechanism.description if last.mechanism is not None else "a mechanism"
    if last.limit_reached and last.load_factor is not None:
        (case,) = last.stage.grow
        return f"Limit load reached: λ* = {last.load_factor:.4g} ({case}): {what}"
    if last.status == "mechanism":
        label = last.stage.label(last.index)
        head = "Limit load reached in" if last.limit_reached else "Mechanism in"
        return (f"{head} {label} at t = {last.limit:.4g} "
                f"({_factors_line(last)}): {what}")
    if last.status == "no_limit":
        return (f"No mechanism in {last.stage.label(last.index)} up to t = "
                f"{last.stage.max_parameter:g} ({_factors_line(last)}): the loads can grow "
                "further")
    return None


def status_words(result) -> str:
    """The status of a history or a stage as shown: ``limit load reached`` where an
    open-ended stage reached its collapse (the answer it was run for, not an alarm),
    else the status (``mechanism``, ``max_steps``, …)."""
    if getattr(result, "limit_reached", False):
        return "limit load reached"
    return str(result.status)


def _print_history(mf, history, seconds: float, units: dict, header: bool = True) -> None:
    """A load history: the model (``header`` False where :func:`print_model` printed it
    before solving), then per stage its end state, then λ*."""
    prepared = mf.prepare()          # the prepared model of this history (cached)
    if header:
        print_model(mf, prepared, units)
    phases = ", ".join(f"{k} {v:.3f}" for k, v in history.timings.items())
    n_events = len(history.events)
    print(f"load history: {status_words(history)} after {_n(len(history.stages), 'stage')}, "
          f"{_n(n_events, 'event')}, {_fmt_seconds(seconds)} ({phases} s)")
    if not history.stages and history.message:   # no stage says why: the history does
        print(f"  {history.message}")
    memory = _memory_line(history.memory)
    if memory:
        print(f"  {memory}")
    monitor = history.monitor.label() if history.monitor is not None else None
    if monitor:
        print(f"  monitored displacement: {monitor}")
    for st in history.stages:
        res = st.result
        print(f"{st.stage.label(st.index)}: {status_words(st)}, {_n(len(st.events), 'event')} in "
              f"{_n(st.steps, 'step')}, {_fmt_seconds(st.seconds)}")
        print(f"  factors: {_factors_line(st)}")
        print(f"  {res.message if res is not None else st.message}")
        if res is None or res.table is None:
            continue
        _print_state(res, units)
        disp = st.curve.get("displacement", ())
        if monitor and len(disp):
            print(f"  {monitor} at the end: {_g6(disp[-1], units['length'])}")
        for warning in res.warnings:      # a kind once: at the end, with the history's
            if not said_before(warning, history.warnings):
                print(f"  warning: {warning}")
    line = limit_line(history)
    if line:
        print(line)
    for note in history.notes:
        print(f"  note: {note}")
    for warning in history.warnings:      # those on the data were said before solving
        if not said_before(warning, prepared.warnings):
            print(f"  warning: {warning}")


def _interactive() -> bool:
    """Standard output is a terminal and this is not CI: progress displays show."""
    isatty = getattr(sys.stdout, "isatty", None)
    return bool(isatty and isatty()) and not os.environ.get("CI")
