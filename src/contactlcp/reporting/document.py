"""The report document of a single-shot solve (:class:`~contactlcp.analysis.ContactResult`)
and of a load history (:class:`~contactlcp.stages.HistoryResult`): the sections of
:mod:`contactlcp.reporting.model` and :mod:`contactlcp.reporting.state` in reading order,
under a header that says what was solved, by which version, and with which verdict.
"""

from __future__ import annotations

import datetime
import html
import re
from pathlib import Path

from contactlcp import __version__
from contactlcp.algorithms import ALGORITHMS
from contactlcp.console import limit_line, status_words
from contactlcp.contact.reactions import reactions
from contactlcp.io.history_results import interface_resultants as stage_resultants
from contactlcp.io.history_results import round_off
from contactlcp.io.units import units_of
from contactlcp.reporting import state
from contactlcp.reporting.model import case_resultants, model_section
from contactlcp.reporting.page import Cell, Html, esc, items, num, page, section, table

__all__ = ["result_document", "history_document", "Context"]

UNIT_KEYS = ("force", "length", "stress")


class Context:
    """What the report knows besides the result: the title, the model file's path, its
    units (the ``[units]`` table: labels only, the tool is unit-agnostic; without them
    the report says "consistent units" and labels nothing), the interfaces as given, the
    date, and the figures: True to draw them, False for none, or the PNG files to
    embed."""

    def __init__(self, title=None, source=None, units=None, interfaces=None, date=None,
                 figures=True, seconds=None, stress_unit="auto"):
        self.title = title or "Contact analysis"
        self.source = source
        self.raw_units = dict(units or {})
        self.units = {k: str(self.raw_units[k]) for k in UNIT_KEYS if k in self.raw_units}
        if self.units and "stress" not in self.units and {"force", "length"} <= set(
                self.units):
            self.units["stress"] = units_of(self.units)["stress"]
        self.interfaces = interfaces
        self.date = date if date is not None else datetime.date.today().isoformat()
        self.figures = figures
        self.seconds = seconds
        #: the unit of the contact stresses in the tables and the figures drawn here
        #: (:func:`contactlcp.post.units.figure_units`; "auto" as the console)
        self.stress_unit = stress_unit

    def model_units(self) -> dict:
        """The unit names of the model's quantities: force, length, stress and, when the
        ``[units]`` table gives them, density and acceleration."""
        if not self.units:
            return {}
        extra = {k: str(self.raw_units[k]) for k in ("density", "acceleration")
                 if k in self.raw_units}
        return {**self.units, **extra}

    def units_line(self) -> str:
        if not self.units:
            return "consistent units (the model gives none)"
        text = ", ".join(f"{k} {v}" for k, v in self.units.items())
        others = [f"{k} {v}" for k, v in self.raw_units.items()
                  if k not in UNIT_KEYS and k != "note"]
        if others:
            text += ", " + ", ".join(others)
        if "note" in self.raw_units:
            text += f" ({self.raw_units['note']})"
        return text


def _header(ctx: Context, kind: str) -> Html:
    first = [kind] + ([f"model {ctx.source}"] if ctx.source else []) + [
        f"ContactLCP {__version__}", ctx.date]
    meta = [" · ".join(first), f"Units: {ctx.units_line()}"]
    return Html(f"<header><h1>{esc(ctx.title)}</h1>"
                + "".join(f'<p class="meta">{esc(m)}</p>' for m in meta) + "</header>")


def _footer(ctx: Context) -> Html:
    return Html(f"<footer>Written by ContactLCP {esc(__version__)} on {esc(ctx.date)}. Signs "
                "as in docs/method.md §2: x_n &gt; 0 compression, gap &gt; 0 open, x_t and "
                "slip on side A along t = (n_y, −n_x); stresses in the bodies positive in "
                "tension.</footer>")


def _toc(parts) -> list[tuple[str, str]]:
    """``(id, heading)`` of every section in ``parts`` (read back from the fragments)."""
    out = []
    for p in parts:
        m = re.match(r'<section id="([^"]+)"><h2>(.*?)</h2>', p)
        if m:
            out.append((m.group(1), html.unescape(m.group(2))))
    return out


def _zones(table) -> str:
    c = table.counts()
    return f"{c['stick']} stick, {c['slip']} slip, {c['open']} open"


def result_document(result, ctx: Context) -> str:
    """The report of a :class:`~contactlcp.analysis.ContactResult`."""
    system = state.internals(result).basic.system
    alg = ALGORITHMS.get(result.algorithm)
    rows = [("algorithm", f"{result.algorithm}"
             + (f": {alg.description}" if alg is not None else "")),
            ("steps", str(result.steps)),
            ("load factor", num(result.load_factor) if result.load_factor is not None
             else None),
            ("zones", _zones(result.table) if result.table is not None else None),
            ("confirmed by", result.confirmed_by),
            ("checks", ("all within their limits" if result.checks_pass else
                        "NOT all within their limits") if result.checks else None),
            ("warnings", str(len(result.warnings)) if result.warnings else None)]
    res = case_resultants(system)
    parts = [
        _header(ctx, "Contact analysis"),
        state.verdict(result.status, result.message, rows),
        state.warnings_section(result.warnings, result.notes),
        model_section(system, result.pairs, ctx.interfaces, reactions(result), system.case,
                      ctx.model_units()),
        state.run_section(_algorithm_text(result), result.timings, result.memory,
                          ctx.seconds),
        state.checks_section(result),
        state.resultants_section(result, system.case, res, ctx.units),
        state.interfaces_section(result, ctx.units, stress_unit=ctx.stress_unit),
        state.mechanism_section(result.mechanism, units=ctx.units),
        state.figures_section(_figures_with_units(result, ctx)) if ctx.figures is not False
        else Html(""),
        _events_section(result, ctx.units),
        _footer(ctx),
    ]
    return page(ctx.title, parts, _toc(parts))


def _given(ctx: Context):
    """The figures as ``[(name, PNG bytes)]`` when the caller gave the files (already
    drawn: ``contactlcp solve --out`` writes them first), else None."""
    if isinstance(ctx.figures, bool):
        return None
    return [(Path(p).stem, Path(p).read_bytes()) for p in ctx.figures
            if Path(p).suffix.lower() == ".png"]


def _figures_with_units(result, ctx: Context):
    from contactlcp.post.plots import result_figures
    given = _given(ctx)
    if given is not None:
        return given
    return result_figures(result, ctx.stress_unit, ctx.raw_units or None)


def _algorithm_text(result) -> str:
    alg = ALGORITHMS.get(result.algorithm)
    what = f" ({alg.description}; path parameter: {alg.parameter})" if alg else ""
    text = (f"Algorithm '{result.algorithm}'{what}: status {result.status} after "
            f"{result.steps} steps.")
    if result.confirmed_by:
        text += f" The verdict was confirmed by the '{result.confirmed_by}' algorithm."
    return text


def _events_section(result, units: dict | None = None) -> Html:
    """The events of the path, the column of the path parameter named with its unit
    (the pre-compression p is a force; the load factor λ has none)."""
    if not result.events:
        return Html("")
    alg = ALGORITHMS.get(result.algorithm)
    force = (units or {}).get("force", "")
    name = "parameter" if alg is None else f"{alg.parameter}" + (
        f" [{force}]" if force and not alg.load_factor else "")
    cols = [(Cell("step", "n"), lambda e: int(e.step)),
            (Cell(name, "n"), lambda e: float(e.parameter)),
            (Cell("pair", "n"), lambda e: int(e.pair) if e.pair is not None and e.pair >= 0
             else Cell("–", "n")),
            ("event", lambda e: e.text)]
    return section("events", f"Events ({len(result.events)})",
                   "Each step of the path is one pair changing state.",
                   *state.events_table(result.events, cols))


# ----------------------------------------------------------------------------- history
def _factors(stage) -> str:
    """``push 0 → 2.108, column 1``: the cases the stage changed first, then those held."""
    changed, held = stage.factor_changes()
    return ", ".join([f"{c} {num(a)} → {num(b)}" for c, a, b in changed]
                     + [f"{c} {num(v)}" for c, v in held]) or "no load case"


def _stage_resultants(stage, names, floors) -> list:
    """ΣN, ΣT of every interface at the end of ``stage``, round-off 0
    (:func:`contactlcp.io.history_results.round_off`)."""
    got = stage_resultants(stage, floors)
    out = []
    for name in names:
        r = got.get(name, {})
        out += [r.get("N"), r.get("T")]
    return out


def _stages_section(history, ctx: Context) -> Html:
    names = list(dict.fromkeys(n for s in history.stages for n in s.curve.get("normal", {})))
    floors = round_off(history)
    F, L = (f" [{ctx.units[k]}]" if k in ctx.units else "" for k in ("force", "length"))
    head = [Cell("stage", "n"), "name", "status", "factors", Cell("events", "n"),
            Cell("steps", "n"), Cell("λ*", "n"), Cell(f"displacement{L}", "n")]
    for name in names:
        head += [Cell(f"ΣN {name}{F}", "n"), Cell(f"ΣT {name}{F}", "n")]
    rows = []
    for s in history.stages:
        disp = s.curve.get("displacement", ())
        rows.append([s.index + 1, s.stage.name or "–", status_words(s), _factors(s), len(s.events),
                     int(s.steps), s.load_factor,
                     float(disp[-1]) if len(disp) else None,
                     *_stage_resultants(s, names, floors)])
    monitor = history.monitor.label() if history.monitor is not None else None
    parts = [table(head, rows, cls="stages", caption="At the end of every stage")]
    if monitor:
        parts.append(f"Monitored displacement: {monitor}.")
    parts.append(items([s.message for s in history.stages]))
    return section("stages", f"Stages ({len(history.stages)})", *parts)


def _history_events(history) -> Html:
    events = history.events
    if not events:
        return section("events", "Events (0)", "No pair changed state along the history.")
    cols = [(Cell("stage", "n"), lambda e: e.stage + 1),
            (Cell("t", "n"), lambda e: float(e.parameter)),
            (Cell("pair", "n"), lambda e: int(e.pair) if e.pair >= 0 else Cell("–", "n")),
            ("change", lambda e: str(e.kind)),
            ("event", lambda e: e.text)]
    return section("events", f"Events ({len(events)})",
                   "Every pair change along the exact quasi-static evolution, with the "
                   "stage parameter t and the load factors at which it happens.",
                   *state.events_table(events, cols))


def _history_figures(history, ctx: Context):
    from contactlcp.post.history_plots import history_figures
    given = _given(ctx)
    if given is not None:
        return given
    return history_figures(history, ctx.stress_unit, ctx.raw_units or None)


def _limit_text(history) -> str | None:
    last = history.stages[-1] if history.stages else None
    if last is None:
        return None
    if last.load_factor is not None:
        (case,) = last.stage.grow
        what = last.mechanism.description if last.mechanism is not None else "a mechanism"
        return f"λ* = {num(last.load_factor, '.6g')} ({case}): {what}"
    return None


def history_document(history, ctx: Context) -> str:
    """The report of a :class:`~contactlcp.stages.HistoryResult`: the stages and their
    end states, every event, and the final state in full."""
    final = history.final
    last = history.stages[-1] if history.stages else None
    rows = [("stages", str(len(history.stages))), ("events", str(len(history.events))),
            ("collapse load factor", _limit_text(history)),
            ("monitored displacement", history.monitor.label()
             if history.monitor is not None else None),
            ("warnings", str(len(history.warnings)) if history.warnings else None)]
    message = last.message if last is not None else history.message
    status, label = history.status, None
    if history.limit_reached:     # the answer the open-ended stage was run for
        status, label, message = "limit", status_words(history), limit_line(history) + "."
    parts = [_header(ctx, "Load history"), state.verdict(status, message, rows, label),
             state.warnings_section(history.warnings, history.notes)]
    if final is not None:
        system = state.internals(final).basic.system
        factors = last.factors_end if last is not None else system.case
        res = case_resultants(system)
        parts += [model_section(system, final.pairs, ctx.interfaces, reactions(final),
                                factors, ctx.model_units()),
                  _stages_section(history, ctx),
                  state.run_section("The load history is followed event by event along "
                                    "the exact quasi-static evolution of the discrete "
                                    "problem (docs/method.md §9).", history.timings,
                                    history.memory, ctx.seconds),
                  state.checks_section(final, heading="Checks of the final state"),
                  state.resultants_section(final, factors, res, ctx.units,
                                           heading="Resultants and reactions, final state"),
                  state.interfaces_section(final, ctx.units,
                                           heading="Interfaces, final state",
                                           stress_unit=ctx.stress_unit),
                  state.mechanism_section(last.mechanism if last is not None else None,
                                          units=ctx.units)]
    else:
        parts.append(_stages_section(history, ctx))
    if ctx.figures is not False:
        parts.append(state.figures_section(_history_figures(history, ctx)))
    parts += [_history_events(history), _footer(ctx)]
    return page(ctx.title, parts, _toc(parts))
