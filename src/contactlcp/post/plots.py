"""Report figures of a contact analysis (:class:`contactlcp.analysis.ContactResult`).

Sign conventions are those of method.md section 2 (see ``contactlcp.contact.pairs``):
``σn > 0`` is compression; ``n`` points from side B into side A and ``τ`` is the shear
stress on body A along the pair tangent ``t = (n_y, -n_x)``; the friction limit is
``±f·σn`` (Coulomb) or ``±τ0`` (Tresca). Stresses in the bodies (the contour figure,
:mod:`contactlcp.post.contour`) are tension positive.

The figures of a solved state: :func:`contact_stress_figure` (σn and τ along each
interface, zones as background), :func:`contact_zones_figure` (all interfaces in one
picture: the zones as strips, σn and τ, the resultants),
:func:`~contactlcp.post.contour.stress_contour_figure` (a stress component on the
deformed mesh) and :func:`deformed_shape_figure`; :func:`load_path_figure` draws the
events of the increasing-load algorithm against the load factor. Every function returns
a :class:`matplotlib.figure.Figure` built without pyplot; :func:`save_figures` writes
PNGs. Units: ``units`` is a model's ``[units]`` table (None: "consistent units") and
``stress_unit`` the stress unit shown (:mod:`contactlcp.post.units`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch, Rectangle
from matplotlib.ticker import MaxNLocator

from contactlcp.algorithms import algorithm as registered
from contactlcp.contact.events import EventKind
from contactlcp.contact.pairs import COULOMB, FRICTIONLESS, ROUGH, TRESCA
from contactlcp.errors import ModelError
from contactlcp.post.interfaces import (interface_positions, interface_sides,
                                        present_interfaces, zone_runs, zone_states)
from contactlcp.post.mesh_lines import boundary_edges, element_edges, is_dense
from contactlcp.post.style import (CLOSED_COLOUR, DPI, FIGURE_WIDTH_CM, STATE_COLOURS,
                                   STATE_MARKERS, figure, heading, mm_per_unit,
                                   need_table, style)
from contactlcp.post.units import figure_units

__all__ = ["contact_stress_figure", "deformed_shape_figure", "load_path_figure",
           "save_figures", "state_figures", "write_figures", "auto_scale",
           "interface_positions", "translations", "draw_bodies", "frame_limits",
           "STATE_COLOURS", "ZONE_COLOURS", "EVENT_KINDS", "FIGURE_WIDTH_CM", "DPI",
           "MIN_ASPECT"]

#: background of each zone: the pair states, and ``closed`` on a frictionless interface
ZONE_COLOURS = STATE_COLOURS | {"closed": CLOSED_COLOUR}

#: marker colour of the pairs of each zone in the pictures of the model
PAIR_COLOURS = STATE_MARKERS | {"closed": "#3a7dc9"}

#: event kind -> (label, marker colour, marker)
EVENT_KINDS = {
    EventKind.OPENS: ("opens", "#1f77b4", "o"),
    EventKind.CLOSES: ("closes", "#2ca02c", "s"),
    EventKind.STARTS_SLIPPING: ("starts slipping", "#d62728", "^"),
    EventKind.STOPS_SLIPPING: ("stops slipping", "#9467bd", "v"),
    EventKind.SLIDES_FREELY: ("slides freely while open", "#9a9a9a", "."),
    EventKind.END: ("end of path", "#000000", "*"),
}

#: a picture of the model is at least this high for its width (a beam drawn with equal
#: aspect would otherwise be a strip with its tick labels on top of each other)
MIN_ASPECT = 0.25

#: height of an interface panel of :func:`contact_stress_figure` [cm]: a title and a
#: legend, and per axes (σn; τ where there is friction)
PANEL_CM, AXES_CM = 3.0, 3.5

# kept for code that imported them from here
_style, _figure, _need_table, _heading = style, figure, need_table, heading


def _has_friction(kind: np.ndarray) -> bool:
    return bool(np.any(kind != FRICTIONLESS))


def _peak_contact_stress(result, interfaces) -> float:
    sel = np.isin(result.pairs.interface, interfaces)
    vals = np.concatenate([result.table.sigma_n[sel], result.table.tau[sel]])
    vals = vals[np.isfinite(vals)]
    return float(np.abs(vals).max(initial=0.0))


# ------------------------------------------------------------------ contact stresses
def _zone_spans(ax, s, zone, fallback):
    """Background spans of the runs of pairs in the same zone (gid ``zone:<zone>``)."""
    runs = zone_runs(s, zone, fallback)
    if not runs[-1][2] > runs[0][1]:       # one point: a span of unit width around it
        runs = [(st, lo - 0.5, hi + 0.5) for st, lo, hi in runs]
    for st, lo, hi in runs:
        ax.add_patch(Rectangle((lo, 0.0), hi - lo, 1.0, transform=ax.get_xaxis_transform(),
                               facecolor=ZONE_COLOURS.get(st, "white"), edgecolor="none",
                               zorder=0, gid=f"zone:{st}"))
    ax.set_xlim(runs[0][1], runs[-1][2])
    return runs


def _zone_handles(zone) -> list[Patch]:
    """Legend patches of the zones, with their pair counts (closed/open on a
    frictionless interface, stick/slip/open otherwise)."""
    names = (("closed", "open") if np.all((zone == "closed") | (zone == "open"))
             and np.any(zone == "closed") else ("stick", "slip", "open"))
    return [Patch(facecolor=ZONE_COLOURS[z], label=f"{z} ({int(np.sum(zone == z))})")
            for z in names]


def _stress_panel(sub, result, index, fu):
    pairs, table = result.pairs, result.table
    idx, s, label = interface_positions(pairs, index, fu.length)
    kind = pairs.kind[idx]
    friction = _has_friction(kind)
    area = pairs.length[idx] * pairs.thickness[idx]
    sigma = fu.stress_values(table.sigma_n[idx])
    tau = fu.stress_values(table.tau[idx])
    zone = zone_states(table.state[idx], kind)
    fallback = float(pairs.length[idx].max()) if idx.size else 1.0
    sides = interface_sides(result, index)

    axes = sub.subplots(2 if friction else 1, 1, sharex=True, squeeze=False)[:, 0]
    for ax in axes:
        ax.ticklabel_format(axis="y", useMathText=True)  # "×10⁸" rather than "1e8"
        ax.yaxis.set_major_locator(MaxNLocator(nbins=5))
        _zone_spans(ax, s, zone, fallback)
        ax.axhline(0.0, color="0.3", lw=0.6, zorder=1)
    ax_n = axes[0]
    ax_n.plot(s, sigma, "-o", color="#1f4e9c", ms=3.5, lw=1.2, zorder=3, gid="sigma_n")
    ax_n.set_ylabel(fu.label("$\\sigma_n$", "stress"))
    handles = [Line2D([], [], color="#1f4e9c", marker="o", ms=3.5,
                      label="$\\sigma_n$ (> 0 compression)")]
    if friction:
        ax_t = axes[1]
        ax_t.plot(s, tau, "-o", color="#b2182b", ms=3.5, lw=1.2, zorder=3, gid="tau")
        handles.append(Line2D([], [], color="#b2182b", marker="o", ms=3.5,
                              label="$\\tau$ (on A along t)"))
        limited = (kind != FRICTIONLESS) & (kind != ROUGH)
        if np.any(limited):
            with np.errstate(divide="ignore", invalid="ignore"):
                limit = fu.stress_values(np.where(area > 0, table.limit[idx] / area, np.nan))
            limit[~limited] = np.nan  # none, or unbounded
            what = ("limit $\\pm f\\,\\sigma_n$" if np.all(kind[limited] == COULOMB)
                    else "limit $\\pm\\tau_0$" if np.all(kind[limited] == TRESCA)
                    else "friction limit")
            for sign, gid in ((1.0, "limit+"), (-1.0, "limit-")):
                # on top: where a pair slips, τ is on the limit line
                ax_t.plot(s, sign * limit, "--", color="0.1", lw=1.0, zorder=4, gid=gid)
            handles.append(Line2D([], [], color="0.1", ls="--", label=what))
        ax_t.set_ylabel(fu.label("$\\tau$", "stress"))
    axes[-1].set_xlabel(label)
    axes[-1].xaxis.set_major_locator(MaxNLocator(nbins=8))
    handles += _zone_handles(zone)
    # below the axes, where it hides no data and no offset text ("1e8") of the y axes;
    # its title says which body is side A and which way t points
    sub.legend(handles=handles, loc="outside lower center", ncol=min(4, len(handles)),
               frameon=False, handlelength=1.8, columnspacing=1.5, title=sides["text"],
               title_fontsize=9)
    sub.suptitle(f"Contact stresses, interface {pairs.names[index]!r} ({heading(result)})")
    return tuple(axes)


def contact_stress_figure(result, interface: str | None = None, stress_unit=None,
                          units: dict | None = None) -> Figure:
    """Normal and shear contact stresses along each interface (or the one named).

    One panel per interface, axes sharing the position along it: σn on top, τ below
    with the friction limit ±f·σn (Coulomb) or ±τ0 (Tresca) dashed; a frictionless
    interface has no τ axis. The open / stick / slip zones (closed / open without
    friction) are background spans, a marker at every pair; the legend says which body
    is side A and which way ``t`` points. ``units`` a model's ``[units]`` table (None:
    consistent units), ``stress_unit`` the stress unit shown (``"auto"``, ``"MPa"``, a
    pair ``(name, factor)``, … see :mod:`contactlcp.post.units`). Raises
    :class:`ModelError` when the result has no solution or there is no such interface."""
    need_table(result)
    present = present_interfaces(result.pairs, interface)
    fu = figure_units(units, stress_unit, _peak_contact_stress(result, present))
    # per panel: the title and the legend, and 3.5 cm per axes
    heights = [PANEL_CM + AXES_CM * (2 if _has_friction(result.pairs.kind[
        result.pairs.interface == k]) else 1) for k in present]
    with style():
        fig = figure(sum(heights))
        subs = fig.subfigures(len(present), 1, squeeze=False, height_ratios=heights)[:, 0]
        for sub, k in zip(subs, present):
            _stress_panel(sub, result, k, fu)
    return fig


# -------------------------------------------------------------------- deformed shape
def translations(solution) -> np.ndarray:
    """Nodal displacements (N, 2) of every global node (rotations left out)."""
    nd = solution.dofs.node_dofs[:, :2]
    return np.where(nd >= 0, solution.u[np.maximum(nd, 0)], 0.0)


_translations = translations


def auto_scale(result, fraction: float = 0.05) -> float:
    """Displacement magnification that draws the largest displacement as about
    ``fraction`` of the model size: ``fraction × size / max |u|`` rounded down to
    1, 2 or 5 × 10^k, so the drawn displacement is between 0.4 and 1 times ``fraction``
    of the size (never more: bodies in contact drawn to overlap more than needed
    mislead); 1 when nothing moves."""
    need_table(result)
    coords = result.solution.dofs.coords
    size = float(np.ptp(coords, axis=0).max()) if len(coords) else 1.0
    umax = float(np.hypot(*translations(result.solution).T).max(initial=0.0))
    if umax <= 0.0 or size <= 0.0:
        return 1.0
    raw = fraction * size / umax
    k = np.floor(np.log10(raw))
    cand = np.array([1.0, 2.0, 5.0, 10.0]) * 10.0 ** k
    return float(cand[cand <= raw * (1 + 1e-12)].max())


def _fmt_scale(scale: float) -> str:
    return f"{scale:g}" if 1e-3 <= scale < 1e7 else f"{scale:.0e}"


def _check_scale(result, scale) -> float:
    scale = auto_scale(result) if scale is None else float(scale)
    if not np.isfinite(scale):
        raise ModelError(f"scale = {scale!r}: expected a finite number")
    return scale


def frame_limits(points: np.ndarray, min_aspect: float = MIN_ASPECT, margin: float = 0.04):
    """``(xlim, ylim, height / width)`` of a picture of ``points`` drawn with equal
    aspect: the extent plus ``margin`` on each side, the shorter direction widened about
    its centre to at least ``min_aspect`` of the longer one."""
    lo, hi = points.min(axis=0), points.max(axis=0)
    ext = np.maximum(hi - lo, 1e-300)
    big = float(ext.max())
    ext = np.maximum(ext, min_aspect * big) * (1 + 2 * margin)
    ext = np.where(ext > 0, ext, 1.0)
    c = 0.5 * (lo + hi)
    return ((c[0] - ext[0] / 2, c[0] + ext[0] / 2), (c[1] - ext[1] / 2, c[1] + ext[1] / 2),
            float(ext[1] / ext[0]))


def _height_cm(aspect: float, extra: float, width_cm: float = FIGURE_WIDTH_CM - 2.5,
               most: float = 16.0) -> float:
    """Figure height for an axes of ``aspect`` (height / width) ``width_cm`` wide, with
    ``extra`` cm for the title, labels and legend; at most ``most`` cm (a tall model is
    then drawn narrower)."""
    return float(np.clip(width_cm * aspect + extra, 6.0, most))


def draw_bodies(ax, model, dofs, X, Xd=None, mm: float = 1.0, faces: bool = False) -> dict:
    """Draw every body's lines on ``ax``: undeformed at ``X`` (light grey, when ``Xd``
    is given) and deformed at ``Xd`` (dark); a dense body (:func:`is_dense` at ``mm``
    mm per unit) by its outline only, a frame as thicker lines. Collections have gid
    ``undeformed:<body>`` and ``deformed:<body>``. Returns ``{body: "edges" |
    "outline" | "frame"}``."""
    how = {}
    for body in model.bodies:
        g_all = dofs.nodes(body.name)
        dense = is_dense(body, X[g_all], mm)
        g = g_all[boundary_edges(body) if dense else element_edges(body)]
        how[body.name] = "frame" if body.is_frame else "outline" if dense else "edges"
        lw = 1.6 if body.is_frame else 0.8 if dense else 0.5
        if Xd is not None:
            ax.add_collection(LineCollection(X[g], colors="#c8c8c8", linewidths=lw + 0.1,
                                             zorder=1, gid=f"undeformed:{body.name}"))
        pts = X if Xd is None else Xd
        ax.add_collection(LineCollection(pts[g], colors="#1a1a1a", linewidths=lw,
                                         zorder=2, gid=f"deformed:{body.name}"))
    return how


def _pair_markers(ax, result, P) -> list[Line2D]:
    """The pairs (node A at ``P``) coloured by zone (gid ``pairs:<zone>``): stick, slip,
    open where any interface has friction, closed where one has none; legend handles."""
    zone = zone_states(result.table.state, result.pairs.kind)
    friction = _has_friction(result.pairs.kind)
    shown = ((("stick", "slip") if friction else ()) + (("closed",) if np.any(zone == "closed")
             or not friction else ()) + ("open",))
    handles = []
    for st in shown:
        colour = PAIR_COLOURS[st]
        sel = zone == st
        ax.plot(P[sel, 0], P[sel, 1], "o", ms=3.5, color=colour, mec="none", zorder=4,
                gid=f"pairs:{st}")
        handles.append(Line2D([], [], ls="none", marker="o", ms=4, color=colour,
                              label=f"{st} pairs ({int(sel.sum())})"))
    return handles


def _axes_of_model(ax, fu, lims):
    ax.grid(False)
    ax.set_aspect("equal")
    ax.set_xlim(*lims[0])
    ax.set_ylim(*lims[1])
    ax.xaxis.set_major_locator(MaxNLocator(nbins=7))
    ax.yaxis.set_major_locator(MaxNLocator(nbins=5))
    ax.set_xlabel(fu.label("x", "length"))
    ax.set_ylabel(fu.label("y", "length"))


def deformed_shape_figure(result, scale: float | None = None, units: dict | None = None) -> Figure:
    """Element edges of every body undeformed (light grey) and deformed with the
    displacements × ``scale`` (default :func:`auto_scale`), and the contact pairs (node
    A, deformed) coloured by state. A body too dense to show its edges (more than
    :data:`~contactlcp.post.mesh_lines.DENSE_EDGES`, or edges shorter than about a
    millimetre on paper) is drawn by its outline. Equal aspect, at least
    :data:`MIN_ASPECT` high for its width; the scale is in the title."""
    need_table(result)
    sol = result.solution
    scale = _check_scale(result, scale)
    fu = figure_units(units)
    dofs = sol.dofs
    X = dofs.coords
    U = translations(sol)
    Xd = X + scale * U
    allx = np.vstack([X, Xd]) if len(X) else np.zeros((1, 2))
    lims = frame_limits(allx)
    with style():
        fig = figure(_height_cm(lims[2], 4.2))
        ax = fig.add_subplot()
        how = draw_bodies(ax, sol.system.model, dofs, X, Xd,
                          mm=mm_per_unit(np.ptp(allx, axis=0)))
        outline = [b for b, h in how.items() if h == "outline"]
        handles = [Line2D([], [], color="#c8c8c8", lw=1.2, label="undeformed"),
                   Line2D([], [], color="#1a1a1a", lw=1.0,
                          label=f"deformed (× {_fmt_scale(scale)})")]
        handles += _pair_markers(ax, result, Xd[result.pairs.node_a])
        _axes_of_model(ax, fu, lims)
        ncol = 3 if len(handles) <= 6 else 4
        fig.legend(handles=handles, loc="outside lower center", ncol=ncol, frameon=False)
        umax = float(np.hypot(*U.T).max(initial=0.0))
        note = f"; outline of {', '.join(map(repr, outline))}" if outline else ""
        ax.set_title(f"Deformed shape, displacements × {_fmt_scale(scale)}\n"
                     f"(max |u| = {umax:.3g} {fu.unit('length')}; {heading(result)}{note})")
    return fig


# ------------------------------------------------------------------------- load path
def load_path_figure(result, units: dict | None = None) -> Figure:
    """The path of the solve, one marker per event, coloured by what happened.

    ``algorithm="load"``: the load factor λ at each step. ``"compression"``: the
    pre-compression p (a force) on a log scale (the steps at p = 0, the end of the
    path, are left out)."""
    fu = figure_units(units)
    evs = list(result.events)
    alg = registered(result.algorithm)
    load = alg.load_factor
    steps = np.array([e.step for e in evs], dtype=float)
    par = np.array([e.parameter for e in evs], dtype=float)
    kinds = np.array([e.kind for e in evs], dtype=object)
    keep = np.ones(len(evs), bool) if load else par > 0
    with style():
        fig = figure(10.0)
        ax = fig.add_subplot()
        if keep.any():
            ax.plot(steps[keep], par[keep], "-", color="0.75", lw=0.8, zorder=1)
        for kind, (label, colour, marker) in EVENT_KINDS.items():
            sel = keep & (kinds == kind)
            if sel.any():
                ax.plot(steps[sel], par[sel], ls="none", marker=marker, color=colour,
                        ms=9 if marker in ".*" else 5, zorder=3, gid=f"events:{label}",
                        label=f"{label} ({int(sel.sum())})")
        if load:
            ax.axhline(1.0, color="0.3", ls="--", lw=0.8, zorder=0, label=f"full load ({alg.symbol} = 1)")
            if result.status == "mechanism" and result.load_factor is not None:
                ax.axhline(result.load_factor, color="#d62728", ls=":", lw=1.0,
                           label=f"mechanism at {alg.symbol} = {result.load_factor:.4g}")
            ax.set_ylabel(f"{alg.parameter} {alg.symbol}")
        else:
            ax.set_yscale("log")
            ax.set_ylabel(fu.label(alg.parameter, "force"))
            if (~keep).any():
                ax.text(0.99, 0.98, f"not shown: {int((~keep).sum())} step(s) at {alg.symbol} = 0",
                        transform=ax.transAxes, ha="right", va="top", fontsize=9)
        ax.set_xlabel("step")
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))
        fig.legend(*ax.get_legend_handles_labels(), loc="outside lower center", ncol=3,
                   frameon=False)
        ax.set_title(f"Path of the solve: {len(evs)} events ({heading(result)})")
    return fig


# ---------------------------------------------------------------------------- files
def save_figures(result, out_dir, prefix: str = "", stress_unit=None,
                 units: dict | None = None, component: str = "von_mises") -> list[Path]:
    """Write the figures that apply to ``result`` as PNG (150 dpi) into ``out_dir``
    (created if needed), names starting with ``prefix``: with a solution
    ``contact_stress.png``, ``contact_zones.png``, ``stress_contour.png`` (of
    ``component``, when a body is a continuum), ``deformed_shape.png``,
    ``beam_forces.png`` (N, V, M, when a body is a frame)
    (:func:`state_figures`); ``load_path.png`` for the increasing-load algorithm when
    there are events (the load factor at which each pair opens, closes or slips; the
    pre-compression path of ``"compression"`` is no engineering quantity and is not
    drawn, :func:`load_path_figure` still draws it). Returns the paths written."""
    return write_figures(result_figures(result, stress_unit, units, component), out_dir,
                         prefix)


def result_figures(result, stress_unit=None, units: dict | None = None,
                   component: str = "von_mises") -> list[tuple[str, Figure]]:
    """``[(name, figure)]`` that :func:`save_figures` writes (the HTML report embeds the
    same): :func:`state_figures`, and the load path of the increasing-load algorithm."""
    if units is None:
        units = getattr(result, "units", None) or None
    figures = state_figures(result, stress_unit, units, component)
    if result.events and registered(result.algorithm).load_factor:
        figures.append(("load_path", load_path_figure(result, units)))
    return figures


def state_figures(result, stress_unit=None, units: dict | None = None,
                  component: str = "von_mises") -> list[tuple[str, Figure]]:
    """``[(name, figure)]`` of a solved state: its contact stresses, contact zones,
    stress contour (when a body is a continuum) and deformed shape (none without a
    solution)."""
    from contactlcp.post.contour import stress_contour_figure
    from contactlcp.post.zones import contact_zones_figure

    if result is None or result.table is None or result.solution is None:
        return []
    if units is None:            # the [units] the result was solved with, if any
        units = getattr(result, "units", None) or None
    # point contacts only (the supports of a beam) have forces, no stresses to draw
    stresses = bool(np.isfinite(result.table.sigma_n).any())
    out = ([("contact_stress", contact_stress_figure(result, stress_unit=stress_unit,
                                                     units=units))] if stresses else [])
    if result.pairs is not None and result.pairs.m:     # a linear model has no zones
        out += [("contact_zones", contact_zones_figure(result, stress_unit=stress_unit,
                                                      units=units))]
    if any(b.is_continuum for b in result.solution.system.model.bodies):
        out.append(("stress_contour", stress_contour_figure(
            result, component, stress_unit=stress_unit, units=units)))
    out.append(("deformed_shape", deformed_shape_figure(result, units=units)))
    if any(b.is_frame for b in result.solution.system.model.bodies):
        from contactlcp.post.beam_plots import beam_forces_figure
        out.append(("beam_forces", beam_forces_figure(result, units=units)))
    return out


def write_figures(figures, out_dir, prefix: str = "") -> list[Path]:
    """Save ``[(name, figure)]`` as ``<prefix><name>.png`` (150 dpi) in ``out_dir``
    (created if needed); returns the paths."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, fig in figures:
        path = out / f"{prefix}{name}.png"
        fig.savefig(path, dpi=DPI)
        paths.append(path)
    return paths
