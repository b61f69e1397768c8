"""The model in the report: bodies, materials, load cases, supports and interfaces, as
the analysis saw them (the assembled ``fem`` model and the contact pairs), with the
resultant of every load case.

Signs as in ``docs/method.md`` §2 and :mod:`contactlcp.fem.model`: edge pressure pushes
into the body, edge shear is counter-clockwise around it; resultants are
``(ΣFx, ΣFy, M about the origin)``.
"""

from __future__ import annotations

import numpy as np

from contactlcp import fem
from contactlcp.contact.interface import COULOMB, FRICTIONLESS, ROUGH, TRESCA
from contactlcp.contact.reactions import ROUND_OFF, SHARED_RULE, SUPPORT, short_name
from contactlcp.io.units import derived_density, derived_stress
from contactlcp.reporting.page import Cell, Html, esc, facts, num, section, table

__all__ = ["case_resultants", "model_section"]


def _n(count: int, word: str, plural: str | None = None) -> str:
    return f"{count} {word}" if count == 1 else f"{count} {plural or word + 's'}"


def _nodes(ref, body=None, what: str = "node") -> str:
    """A node or edge reference as words: a group by name, else how many."""
    if ref is None:
        return "all"
    if isinstance(ref, str):
        return f"group '{ref}'"
    a = np.asarray(ref)
    count = a.shape[0] if a.ndim > 1 else a.size
    return _n(int(count), what)


def _intensity(value) -> str:
    """A load intensity (:data:`contactlcp.fem.model.Intensity`) in words."""
    if callable(value):
        return "a function of (x, y)"
    a = np.asarray(value, float)
    if a.ndim == 0:
        return num(float(a))
    if a.shape == (2,):
        return f"{num(a[0])} to {num(a[1])}"
    return f"varies ({num(np.nanmin(a))} … {num(np.nanmax(a))})"


class _Units:
    """The unit names of the model's quantities (empty in consistent units): force,
    length, stress, density, acceleration, and a value with its unit (:meth:`of`)."""

    def __init__(self, units: dict | None):
        u = units or {}
        self.F, self.L = u.get("force", ""), u.get("length", "")
        self.S = u.get("stress", "") or (derived_stress(self.F, self.L)
                                         if self.F and self.L else "")
        self.rho = u.get("density", "") or (derived_density(self.F, self.L)
                                            if self.F and self.L else "")
        self.g = u.get("acceleration", "") or (f"{self.L}/s²" if self.L else "")

    @staticmethod
    def of(text: str, unit: str) -> str:
        return f"{text} {unit}" if unit else text

    @staticmethod
    def head(title: str, unit: str) -> str:
        return f"{title} [{unit}]" if unit else title


def _load_row(load, u: _Units = _Units(None)) -> tuple[str, str, str, str]:
    """``(type, body, where, values)`` of one load, each value with its unit."""
    if isinstance(load, fem.NodalLoad):
        vals = [u.of(f"{k} = {num(v)}", unit) for k, v, unit in
                (("fx", load.fx, u.F), ("fy", load.fy, u.F),
                 ("m", load.m, f"{u.F}·{u.L}" if u.F else "")) if v]
        return "nodal", load.body, _nodes(load.nodes), ", ".join(vals) or "0"
    if isinstance(load, fem.EdgeLoad):
        vals = [u.of(f"{k} {_intensity(v)}", u.S) for k, v in (("pressure", load.pressure),
                                                               ("shear", load.shear))
                if callable(v) or np.any(np.asarray(v, float) != 0)]
        return "edge", load.body, _nodes(load.edges, what="edge"), ", ".join(vals) or "0"
    if isinstance(load, fem.BeamLoad):
        line = f"{u.F}/{u.L}" if u.F and u.L else ""
        vals = [u.of(f"{k} {_intensity(v)}", line) for k, v in (("qx", load.qx),
                                                                ("qy", load.qy))
                if callable(v) or np.any(np.asarray(v, float) != 0)]
        return ("beam", load.body, _nodes(load.elements, what="element"),
                ", ".join(vals) + f" ({load.axes} axes)")
    if isinstance(load, fem.Gravity):
        bodies = "all" if load.bodies is None else ", ".join(load.bodies)
        return ("gravity", bodies, "body force",
                u.of(f"g = ({num(load.g[0])}, {num(load.g[1])})", u.g))
    return type(load).__name__, getattr(load, "body", ""), "", ""


def case_resultants(system) -> dict[str, np.ndarray]:
    """``{case: (Fx, Fy, M about the origin)}`` of every load case of the model at factor
    1 (the loads of a combination are the factors times these: the resultant is
    linear)."""
    model, dofs = system.model, system.dofs
    # round-off is 0 (contact.reactions.ROUND_OFF of the case's own size)
    return {name: fem.resultant(dofs, fem.load_vector(model, dofs, {name: 1.0}), ROUND_OFF)
            for name in model.load_cases}


def _law(kind: int, friction, tresca, stress: str = "") -> str:
    if kind == ROUGH:
        return "rough (no slip while closed)"
    if kind == COULOMB:
        return f"Coulomb, f = {num(friction)}"
    if kind == TRESCA:
        return (_Units.of(f"Tresca, limit {num(tresca)}", stress) if tresca is not None
                else "Tresca")
    if kind == FRICTIONLESS:
        return "frictionless"
    return str(kind)


def _interface_rows(pairs, interfaces, stress: str = ""):
    """``(name, side A, side B, friction law, method, pairs)`` per interface: from the
    :class:`~contactlcp.contact.Interface` objects when given, else from the pairs."""
    counts = {n: int(np.sum(pairs.interface == k)) for k, n in enumerate(pairs.names)}
    if interfaces:
        for i in interfaces:
            side_b = (f"{i.body_b}, {_nodes(i.nodes_b)}" if i.body_b is not None
                      else "rigid base")
            yield (i.name, f"{i.body_a}, {_nodes(i.nodes_a)}", side_b,
                   _law(i.kind, i.friction, i.tresca, stress), i.method,
                   counts.get(i.name, 0))
        return
    for k, name in enumerate(pairs.names):
        sel = np.flatnonzero(pairs.interface == k)
        if not sel.size:
            yield name, "–", "–", "–", "–", 0
            continue
        j = sel[0]
        rigid = bool(np.all(pairs.node_b[sel] < 0))
        yield (name, "–", "rigid base" if rigid else "–",
               _law(int(pairs.kind[j]), float(pairs.friction[j]), None), "–", int(sel.size))


def _supports_part(model, reactions, F: str, L: str) -> list:
    """The Supports table: every support with the reactions of the DOFs it holds, then
    their sum (the reactions of :func:`contactlcp.contact.reactions.reactions`, where a
    DOF two supports hold is counted once, as in the console and reactions.csv), and
    the sentence that says how shared nodes are counted."""
    groups = [g for g in (reactions or {}).get("groups", ()) if g["kind"] == SUPPORT]
    if reactions is not None and len(groups) != len(model.supports):
        groups = []                                   # cannot happen: say nothing wrong
    moment = any(g["rotational"] for g in groups)
    rows = []
    for k, s in enumerate(model.supports):
        g = groups[k] if groups else None
        rows.append([s.body, _nodes(s.nodes), s.dofs, _support_value(s.value, L),
                     s.case or "–", *((g["Rx"], g["Ry"]) if g else (None, None)),
                     *((g["M"] if g["rotational"] else None,) if moment else ())])
    if groups:
        t = reactions["supports"]
        rows.append([Cell("all supports", "info"), "", "", "", "", t["Rx"], t["Ry"],
                     *((t["M"],) if moment else ())])
    head = ["body", "nodes", "holds", "value", "case",
            Cell(f"reaction Rx [{F}]" if F else "reaction Rx", "n"),
            Cell(f"reaction Ry [{F}]" if F else "reaction Ry", "n")]
    if moment:
        head.append(Cell(f"reaction M [{F}·{L}]" if F else "reaction M", "n"))
    parts = [table(head, rows)]
    if groups:
        def row(k: int) -> str:        # a support as its row shows it
            s = model.supports[k]
            return f"{_nodes(s.nodes)} of {s.body} ({short_name(reactions, k)})"

        shared = [f"{row(k)} shares {_n(g['shared'], 'node')} with "
                  + ", ".join(row(j) if j < len(groups) else short_name(reactions, j)
                              for j in g["shared_with"])
                  for k, g in enumerate(groups) if g["shared"]]
        parts.append(Html(f"<p class=\"meta\">Reactions of the DOFs each support holds; "
                          f"{esc(SHARED_RULE)}"
                          + (f": {esc('; '.join(shared))}." if shared
                             else " (no node is shared here).") + "</p>"))
    return parts


def _support_value(value, length: str = "") -> str:
    if callable(value):
        return "prescribed, a function of (x, y)"
    a = np.asarray(value, float)
    if not np.any(a):
        return "fixed"
    return _Units.of(f"prescribed {_intensity(value)}", length)


def model_section(system, pairs, interfaces=None, reactions=None, factors=None,
                  units=None, heading: str = "Model") -> Html:
    """The model: its size, bodies, materials, load cases (each load, the factor it
    carries in ``factors`` and its resultant), supports (with their reactions:
    ``reactions`` the record of :func:`contactlcp.contact.reactions.reactions`, None
    without a solution) and interfaces (friction law and pair count)."""
    un = _Units(units)
    F, L = un.F, un.L
    model, dofs = system.model, system.dofs
    factors = dict(system.case if factors is None else factors)
    n_el = sum(b.mesh.n_elements for b in model.bodies)
    parts = [facts([
        ("size", f"{_n(len(model.bodies), 'body', 'bodies')}, {_n(n_el, 'element')}, "
                 f"{_n(dofs.n_nodes, 'node')}, {_n(dofs.n_dofs, 'DOF')} "
                 f"({len(system.fixed)} supported)"),
        ("contact", f"{_n(pairs.m, 'pair')} on {_n(len(pairs.names), 'interface')}"),
        ("joints", _n(len(model.joints), "joint") if model.joints else None),
    ])]

    # by name and value: two materials of the same values are two rows if named apart
    materials: list = []
    for b in model.bodies:
        if not any(m is b.material or (m == b.material and m.name == b.material.name)
                   for m in materials):
            materials.append(b.material)

    def which(mat) -> int:
        return next(k for k, m in enumerate(materials)
                    if m is mat or (m == mat and m.name == mat.name))

    names = [m.name or f"#{k + 1}" for k, m in enumerate(materials)]
    rows = []
    for b in model.bodies:
        if b.is_continuum:
            what = f"plane {b.plane}, thickness {un.of(num(b.thickness), L)}"
        else:
            what = f"area {un.of(num(b.area), f'{L}²' if L else '')}" + (
                f", inertia {un.of(num(b.inertia), f'{L}⁴' if L else '')}"
                if b.inertia is not None else "")
        rows.append([b.name, b.element, what, names[which(b.material)],
                     int(b.mesh.n_nodes), int(b.mesh.n_elements)])
    parts.append(Html("<h3>Bodies</h3>"))
    parts.append(table(["body", "element", "section", "material",
                        Cell("nodes", "n"), Cell("elements", "n")], rows))
    parts.append(Html("<h3>Materials</h3>"))
    parts.append(table(
        ["material", Cell(un.head("E", un.S), "n"), Cell("ν", "n"),
         Cell(un.head("density", un.rho), "n"), "bodies"],
        ([names[k], m.E, m.nu, m.density,
          ", ".join(b.name for b in model.bodies if which(b.material) == k)]
         for k, m in enumerate(materials))))

    parts.append(Html("<h3>Loads</h3>"))
    rows = []
    for case, loads in model.load_cases.items():
        for load in loads:
            rows.append([case, float(factors.get(case, 0.0)), *_load_row(load, un)])
    if rows:
        parts.append(table(["case", Cell("factor", "n"), "type", "body", "where", "values"],
                           rows))
    else:
        parts.append(Html("<p>No loads.</p>"))
    res = case_resultants(system)
    if res:
        total = sum((factors.get(c, 0.0) * r for c, r in res.items()), np.zeros(3))
        rows = [[f"case '{c}' (factor 1)", *r] for c, r in res.items()]
        rows.append([Cell("applied: Σ factor × case", "info"), *total])
        parts.append(table(["", Cell(f"Fx [{F}]" if F else "Fx", "n"),
                            Cell(f"Fy [{F}]" if F else "Fy", "n"),
                            Cell(f"M [{F}·{L}]" if F else "M", "n")], rows,
                           caption="Load resultants, moments about the origin"))

    parts.append(Html("<h3>Supports</h3>"))
    if model.supports:
        parts += _supports_part(model, reactions, F, L)
    else:
        parts.append(Html("<p>No supports: the model is held by its contacts alone.</p>"))

    parts.append(Html("<h3>Interfaces</h3>"))
    parts.append(table(["interface", "side A", "side B", "friction", "method",
                        Cell("pairs", "n")], _interface_rows(pairs, interfaces, un.S)))
    return section("model", heading, *parts)
