"""A contact state in the report: the verdict, the checks with their limits, the
resultants of loads, reactions and contact forces, the per-interface tables, the
mechanism, the events, the figures, the warnings and notes, the time and memory.

Each function returns one :class:`~contactlcp.reporting.page.Html` section (or an empty
fragment when it does not apply). Signs as in ``docs/method.md`` §2: ``x_n > 0``
compression, ``x_t`` on side A along ``t = (n_y, −n_x)``, ``gap > 0`` open.
"""

from __future__ import annotations

import base64
import io

import numpy as np

from contactlcp.analysis import CHECK_LIMITS
from contactlcp.contact.reactions import RIGID_BASE, reactions
from contactlcp.contact.resultants import (PLACE_WORDS, SINGULAR, interface_resultants,
                                           stress_place)
from contactlcp.contact.sanity import largest_displacement
from contactlcp.reporting.page import Cell, Html, esc, facts, items, num, section, table

__all__ = ["internals", "verdict", "checks_section", "resultants_section",
           "interfaces_section", "mechanism_section", "events_table", "figures_section",
           "warnings_section", "run_section", "figure_uri", "MAX_PAIR_ROWS",
           "MAX_EVENT_ROWS"]

#: at most this many pairs per interface are listed (the rest is in contact.csv)
MAX_PAIR_ROWS = 200
#: at most this many events are listed (the first ones; all are in summary.json)
MAX_EVENT_ROWS = 300


def internals(result):
    """What the analysis keeps besides the flat result: ``basic`` (the basic system,
    its ``system`` the assembled model), ``lcp``, ``lcp_result``; one place to adapt
    when they move under ``result.internals``."""
    return getattr(result, "internals", result)


def _unit(units: dict, key: str) -> str:
    u = units.get(key, "")
    return f" [{u}]" if u else ""


def verdict(status: str, message: str, rows=(), label: str | None = None) -> Html:
    """The status box: the status in words (``label``, default the status), the
    message, a few facts; its colours are those of ``status`` (``limit``: a load
    history at the limit load it was run for, shown as an answer, not an alarm)."""
    label = status.replace("_", " ") if label is None else label
    return Html(f'<div class="verdict status-{esc(status)}"><p><span class="status">'
                f"{esc(label)}</span></p><p>{esc(message)}</p>"
                f"{facts(rows) if rows else ''}</div>")


def checks_section(result, ident: str = "checks", heading: str = "Checks") -> Html:
    """Every check with its value, its limit (``CHECK_LIMITS``; information only where
    there is none) and whether it passed; the LCP residual (absolute)."""
    if not result.checks:
        return section(ident, heading, "No checks: the result has no contact state "
                       "(status " + result.status + ").")
    rows = []
    for key, value in result.checks.items():
        limit = CHECK_LIMITS.get(key)
        if limit is None:
            mark = Cell("information", "info")
        elif value <= limit:
            mark = Cell("ok", "ok")
        else:
            mark = Cell("FAILED", "bad")
        rows.append([key, Cell(float(value), "n", ".2e"),
                     Cell(limit if limit is not None else "–", "n", ".0e"), mark])
    missing = [k for k in CHECK_LIMITS if k not in result.checks]
    for key in missing:
        rows.append([key, Cell("not computed", "n"), Cell(CHECK_LIMITS[key], "n", ".0e"),
                     Cell("FAILED", "bad")])
    parts = [table(["check (relative)", Cell("value", "n"), Cell("limit", "n"), ""], rows)]
    residual = getattr(getattr(internals(result), "lcp_result", None), "residual", None)
    verdict_text = ("Every check is within its limit." if result.checks_pass
                    else "At least one check is not within its limit: not a solution.")
    parts.append(verdict_text)
    if residual is not None:
        parts.append(f"LCP residual max |min(z, w)| = {num(residual, '.2e')} (absolute; "
                     "the relative one is the complementarity check).")
    return section(ident, heading, *parts)


def resultants_section(result, factors=None, case_resultants=None, units=None,
                       ident: str = "resultants",
                       heading: str = "Resultants and reactions") -> Html:
    """The resultant ``(Fx, Fy, M)`` of the applied loads, of the support reactions,
    of every rigid base's reaction and of the gap couple (pairs across an initial gap),
    and their sum over the whole model (zero in equilibrium; the contact forces between
    bodies are internal and cancel): :func:`contactlcp.contact.reactions.reactions`,
    the one computation the console and reactions.csv show too. ``factors`` and
    ``case_resultants`` are not needed (the loads are those of the solved system)."""
    units = units or {}
    rec = reactions(result)
    if rec is None:
        return Html("")
    sol = result.solution
    F, L = units.get("force", ""), units.get("length", "")
    f, sup = rec["loads"], rec["supports"]
    rows = [["applied loads", f["Fx"], f["Fy"], f["M_origin"]],
            ["support reactions", sup["Rx"], sup["Ry"], sup["M_origin"]]]
    rows += [[f"rigid base '{g['name']}'", g["Rx"], g["Ry"], g["M_origin"]]
             for g in rec["groups"] if g["kind"] == RIGID_BASE]
    if rec["gap_couple"]["M_origin"]:
        rows.append(["gap couple (pairs across an initial gap, g0 x_t)", 0.0, 0.0,
                     rec["gap_couple"]["M_origin"]])
    b = rec["balance"]
    rows.append([Cell("loads + reactions", "info"), b["Fx"], b["Fy"], b["M_origin"]])
    head = ["", Cell("Fx" + (f" [{F}]" if F else ""), "n"),
            Cell("Fy" + (f" [{F}]" if F else ""), "n"),
            Cell("M" + (f" [{F}·{L}]" if F else ""), "n")]
    parts = [table(head, rows, caption="Moments about the origin; the last row is the sum "
                   "of those above (zero in equilibrium, round-off written as 0)")]
    big = largest_displacement(sol)
    if big is not None:
        parts.append(f"Largest displacement |u| = {num(big['value'], '.4e')}"
                     f"{' ' + L if L else ''} at node {big['node']} of body '{big['body']}' "
                     f"({num(big['x'], '.4g')}, {num(big['y'], '.4g')}); model size "
                     f"{num(big['model_size'], '.4g')}.")
    return section(ident, heading, *parts)


def _shown_stress(result, units, stress_unit):
    """The :class:`~contactlcp.post.units.FigureUnits` of the contact stresses shown
    (``stress_unit`` as for the figures: None the model's own unit, "auto" MPa or kPa
    for a model in Pa, ...), chosen by the largest |σn| and |τ| of the result."""
    from contactlcp.post.units import figure_units
    t = result.table
    a = np.abs(np.concatenate([np.asarray(t.sigma_n, float), np.asarray(t.tau, float)]))
    peak = float(np.nanmax(a)) if np.isfinite(a).any() else None
    return figure_units(units or None, stress_unit, peak)


def _extremes(result, units, fu) -> list[str]:
    out = []
    t, p = result.table, result.pairs
    recs = interface_resultants(result)
    for name, values in (("normal stress σn", t.sigma_n), ("shear stress τ", t.tau)):
        a = np.abs(np.asarray(values, float))
        if not np.isfinite(a).any():
            continue
        i = int(np.nanargmax(a))
        unit = f" {fu.unit('stress')}" if fu.stress else ""
        text = (f"Largest {name}: {num(fu.stress_values(values[i]), '.4e')}{unit} at "
                f"{p.describe(i)}")
        if values is t.sigma_n:
            place = stress_place(result, i)
            if place in PLACE_WORDS:
                text += f", {PLACE_WORDS[place]}: {SINGULAR}"
            mean = recs[int(p.interface[i])]["mean_sigma_n"]
            if mean is not None:
                text += (f"; mean over the closed length "
                         f"{num(fu.stress_values(mean), '.4e')}{unit}")
        out.append(text + ".")
    return out


def _foundation_table(recs, L: str, S: str, fu) -> list:
    """What an engineer checks on a foundation, per interface where it applies
    (:func:`~contactlcp.contact.resultants.interface_resultants`): B, the thickness,
    the eccentricity against B/6, the rigid-footing pressures, the factor of safety
    against sliding, the mean σn over the closed length."""
    rows = []
    for r in recs:
        if r["e_limit"] is None and r["sliding_fs"] is None:
            continue
        q = lambda v: None if v is None else fu.stress_values(v)      # noqa: E731
        third = (None if r["middle_third"] is None else
                 "yes" if r["middle_third"] else "no")
        rows.append([r["name"], r["width"] if r["e_limit"] is not None else None,
                     r["thickness"], r["eccentricity"] if r["e_limit"] is not None else None,
                     r["e_limit"], third, q(r["q_max"]), q(r["q_min"]), r["contact_length"],
                     Cell(r["sliding_fs"], "n", ".4g"), q(r["mean_sigma_n"])])
    if not rows:
        return []
    head = ["interface", Cell(f"B{L}", "n"), Cell(f"thickness{L}", "n"),
            Cell(f"e{L}", "n"), Cell(f"B/6{L}", "n"), "middle third",
            Cell(f"q_max{S}", "n"), Cell(f"q_min{S}", "n"), Cell(f"contact length{L}", "n"),
            Cell("FS sliding", "n"), Cell(f"mean σn{S}", "n")]
    return [table(head, rows, cls="foundation", caption="Foundation checks"),
            Html("<p class=\"meta\">B: the width of side A along t; e: the eccentricity of "
                 "ΣN, in the middle third when |e| ≤ B/6; q_max, q_min: the pressures under "
                 "a rigid footing, N / (B t) (1 ± 6e / B) per the thickness t, beyond the "
                 "middle third 2N / (3 t (B/2 − |e|)) over a contact length 3 (B/2 − |e|); "
                 "FS sliding: f ΣN / |ΣT| (Coulomb); mean σn: ΣN over the closed length "
                 "times t. Beside the computed distribution, not instead of it.</p>")]


def interfaces_section(result, units=None, ident: str = "interfaces",
                       heading: str = "Interfaces", max_rows: int = MAX_PAIR_ROWS,
                       stress_unit=None) -> Html:
    """The resultants of every interface (zones, closed length, ΣN, ΣT, where N acts,
    its eccentricity, the mobilised friction: :func:`~contactlcp.contact.resultants.
    interface_resultants`), the largest contact stresses, and a table of the pairs of
    each interface (sorted along it, at most ``max_rows``). The contact stresses are
    shown in ``stress_unit`` (as the figures: :func:`~contactlcp.post.units.
    figure_units`; None: the model's own)."""
    units = units or {}
    if result.table is None:
        return Html("")
    F, L = (_unit(units, k) for k in ("force", "length"))
    fu = _shown_stress(result, units, stress_unit)
    S = f" [{fu.unit('stress')}]" if fu.stress else ""
    recs = interface_resultants(result)
    rows = [[r["name"], r["pairs"], r["stick"], r["slip"], r["closed"], r["open"],
             r["closed_length"], r["N"], r["T"], r["x"], r["y"], r["eccentricity"],
             Cell("–" if r["mobilised"] is None else f"{100 * r['mobilised']:.1f} %", "n")]
            for r in recs]
    parts = [table(["interface", Cell("pairs", "n"), Cell("stick", "n"), Cell("slip", "n"),
                    Cell("closed (frictionless)", "n"), Cell("open", "n"),
                    Cell(f"closed length{L}", "n"), Cell(f"ΣN{F}", "n"),
                    Cell(f"ΣT{F}", "n"), Cell(f"x of N{L}", "n"), Cell(f"y of N{L}", "n"),
                    Cell(f"eccentricity{L}", "n"), Cell("friction mobilised", "n")], rows,
                   cls="resultants"),
             Html("<p class=\"meta\">ΣN: the sum of the normal forces (&gt; 0 compression); "
                  "ΣT: of the tangential forces on side A along t; closed (frictionless): "
                  "the frictionless pairs in contact (a pair with friction in contact "
                  "sticks or slips); N acts at the "
                  "x_n-weighted mean of the pair positions, its eccentricity measured from "
                  "the interface's centre along t; friction mobilised |ΣT| / (f ΣN).</p>")]
    parts += _foundation_table(recs, L, S, fu)
    parts += _extremes(result, units, fu)
    t, p = result.table, result.pairs
    for k, name in enumerate(p.names):
        sel = np.flatnonzero(p.interface == k)
        if not sel.size:
            continue
        # along the interface: by the position along its mean tangent
        tan = p.tangent[sel].mean(axis=0)
        order = sel[np.argsort(p.coords[sel] @ tan, kind="stable")]
        shown = order[:max_rows]
        rows = [[int(i), p.coords[i, 0], p.coords[i, 1], t.x_n[i], t.x_t[i], t.gap[i],
                 t.slip[i], str(t.state[i]), fu.stress_values(t.sigma_n[i]),
                 fu.stress_values(t.tau[i])] for i in shown]
        parts.append(Html(f"<h3>Interface '{esc(name)}': {sel.size} pairs</h3>"))
        parts.append(table([Cell("pair", "n"), Cell(f"x{L}", "n"), Cell(f"y{L}", "n"),
                            Cell(f"x_n{F}", "n"), Cell(f"x_t{F}", "n"), Cell(f"gap{L}", "n"),
                            Cell(f"slip{L}", "n"), "state", Cell(f"σn{S}", "n"),
                            Cell(f"τ{S}", "n")], rows, cls="pairs"))
        if sel.size > max_rows:
            parts.append(f"The first {max_rows} of {sel.size} pairs along the interface; "
                         "every pair is in contact.csv.")
    return section(ident, heading, *parts)


def mechanism_section(mech, ident: str = "mechanism", heading: str = "Mechanism",
                      units: dict | None = None) -> Html:
    """A mechanism: its description, the rigid motion of every body along the ray
    (about the body's centre; ux, uy in the model's length unit, the rotation in rad;
    a direction: round-off below 1e-12 of its largest component is 0) and the pairs that
    open or slip along it."""
    if mech is None:
        return Html("")
    L = (units or {}).get("length", "")
    big = max((abs(float(v)) for m in mech.bodies.values() for v in m), default=0.0)
    rows = [[name, *(0.0 if abs(float(v)) <= 1e-12 * big else float(v) for v in motion),
             Cell("moves" if name in mech.moving else "–")]
            for name, motion in mech.bodies.items()]
    pairs = ", ".join(str(int(i)) for i in mech.pairs[:60])
    if mech.pairs.size > 60:
        pairs += f" and {mech.pairs.size - 60} more"
    return section(ident, heading, mech.description[:1].upper() + mech.description[1:] + ".",
                   table(["body", Cell(f"ux [{L}]" if L else "ux", "n"),
                          Cell(f"uy [{L}]" if L else "uy", "n"), Cell("rotation [rad]", "n"),
                          ""],
                         rows, caption="Rigid motion of each body along the ray (a "
                         "direction: its scale is arbitrary)"),
                   f"Pairs that open or slip along it: {pairs or 'none'}.")


def events_table(events, columns, max_rows: int = MAX_EVENT_ROWS) -> list[Html]:
    """A table of events, ``columns`` ``[(title, function of the event)]``; at most
    ``max_rows`` rows, with a sentence on the rest."""
    events = list(events)
    rows = [[f(e) for _, f in columns] for e in events[:max_rows]]
    out = [table([t for t, _ in columns], rows, cls="events")]
    if len(events) > max_rows:
        out.append(Html(f"<p>The first {max_rows} of {len(events)} events; every one is in "
                        "summary.json.</p>"))
    return out


def figure_uri(fig, dpi: int = 150) -> str:
    """A matplotlib figure (or the bytes of a PNG file) as a ``data:image/png;base64``
    URI."""
    if isinstance(fig, (bytes, bytearray)):
        data = bytes(fig)
    else:
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=dpi)
        data = buf.getvalue()
    return "data:image/png;base64," + base64.b64encode(data).decode("ascii")


#: captions of the figures, by the names of ``contactlcp.post``
CAPTIONS = {
    "contact_stress": "Contact stresses along every interface: σn (> 0 compression) and τ "
                      "with the friction limit ±f·σn dashed; background shaded by zone "
                      "(green stick, orange slip, grey open).",
    "deformed_shape": "Deformed shape (black; undeformed grey, displacements scaled as in "
                      "the title), contact pairs coloured by state.",
    "load_path": "Path of the solve: the events against the step number, with the path "
                 "parameter.",
    "load_displacement": "Load factors against the monitored displacement, with the "
                         "events of every stage.",
    "load_loop": "Load–displacement loop of the cases that are unloaded or reversed.",
}


def figures_section(figures, dpi: int = 150, ident: str = "figures",
                    heading: str = "Figures") -> Html:
    """``[(name, figure)]`` embedded as PNG data URIs, each with its caption (a figure:
    a matplotlib figure or the bytes of a PNG file)."""
    parts = []
    for name, fig in figures:
        caption = CAPTIONS.get(name, name.replace("_", " "))
        parts.append(Html(f'<figure><img src="{figure_uri(fig, dpi)}" alt="{esc(name)}">'
                          f"<figcaption>{esc(caption)}</figcaption></figure>"))
    if not parts:
        return Html("")
    return section(ident, heading, *parts)


def warnings_section(warnings, notes, ident: str = "warnings",
                     heading: str = "Warnings and notes") -> Html:
    """Likely mistakes in the data (warnings) and remarks on the model (notes)."""
    if not warnings and not notes:
        return section(ident, heading, "No warnings and no notes.")
    parts = []
    if warnings:
        parts.append(Html(f"<h3>Warnings ({len(warnings)})</h3>"))
        parts.append(items(warnings, "warnings"))
    else:
        parts.append("No warnings.")
    if notes:
        parts.append(Html(f"<h3>Notes ({len(notes)})</h3>"))
        parts.append(items(notes, "notes"))
    return section(ident, heading, *parts)


def run_section(description: str, timings: dict, memory: dict, seconds=None,
                ident: str = "run", heading: str = "Algorithm, time and memory") -> Html:
    """The algorithm in words and the seconds and peak memory of every phase."""
    rows = [[phase, Cell(num(t, ".3f"), "n"),
             Cell(num(memory.get(phase), ".0f") if phase in memory else "–", "n")]
            for phase, t in timings.items()]
    parts = [description]
    if rows:
        parts.append(table(["phase", Cell("time [s]", "n"), Cell("peak memory [MB]", "n")],
                           rows, caption="Peak memory: the largest resident memory of the "
                           "whole process during the phase"))
    if seconds is not None:
        parts.append(f"Total {num(seconds, '.3f')} s.")
    return section(ident, heading, *parts)
