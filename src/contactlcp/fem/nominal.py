"""Each load's resultant beside its nominal value by hand formula (issue 21).

The *resultant* ``(Fx, Fy, M)`` of a load is the sum of the nodal forces it puts into the
load vector (:func:`~contactlcp.fem.loads.load_vector`, the load alone at factor 1; ``M``
about the origin, counter-clockwise). The *nominal* value is computed from the load's
data and the corner coordinates alone, as one would by hand, without shape functions or
quadrature:

* nodal load: ``(Σ fx, Σ fy)`` (``fx`` × the number of nodes), ``M = Σ (x fy − y fx + m)``;
* edge load: each straight edge between its end nodes, of length ``L``, inner normal
  ``n`` and direction ``τ`` (counter-clockwise, the body on the left), carries
  ``t L (p̄ n + s̄ τ)`` (``p̄``, ``s̄`` the means of the end values); a linear
  ``q₁ → q₂`` acts at ``L (q₁ + 2 q₂) / (3 (q₁ + q₂))`` from the start;
* gravity: each element ``ρ g A t`` at the centroid of its corner polygon (``A`` by the
  shoelace formula); a frame element ``ρ g A_s L`` at its middle;
* beam load: each element ``L (q̄x, q̄y)`` in its axes, placed as an edge load's.

On straight edges and straight-sided elements the two agree to round-off (the consistent
loads are exact for linear intensities); a curved quadratic edge or cell differs by its
chord's error, O(h²). A wrong selection shows in the count and the loaded length, which
the user knows; the ratio shows a load vector that does not carry the load's data.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from contactlcp.fem.loads import (_edge_values, _gravity, _names, _nodal_values, intensity,
                                  load_vector, oriented_edges)
from contactlcp.fem.model import BeamLoad, EdgeLoad, Gravity, Model, NodalLoad
from contactlcp.fem.solve import resultant

__all__ = ["LoadResultant", "load_resultants"]


@dataclass(frozen=True)
class LoadResultant:
    """One load of a load case (``index`` its place in the case, from 0), on ``body``
    (a gravity load gets one row per body): ``count`` the nodes, edges or elements it
    acts on; ``size`` the loaded length (edge and beam loads; gravity on a frame) or area
    (gravity on a continuum), ``nan`` for nodal loads; ``gross`` the sum of the force
    magnitudes of its pieces (a uniform pressure: pressure × loaded length × thickness)
    and ``gross_moment`` that times the farthest loaded point's distance from the origin,
    plus the nodal moments' magnitudes (the scales of round-off); ``resultant`` and
    ``nominal`` ``(Fx, Fy, M about the origin)`` at factor 1."""

    case: str
    index: int
    load: object
    body: str
    count: int
    size: float
    gross: float
    gross_moment: float
    resultant: np.ndarray
    nominal: np.ndarray

    @property
    def ratio(self) -> float:
        """The resultant over the nominal value: of the forces (the resultant's force
        projected on the nominal one) or, for a nominal couple, of the moments; ``nan``
        when the nominal value is zero (a pressure all round a ring)."""
        r, n = self.resultant, self.nominal
        nn = float(n[0] ** 2 + n[1] ** 2)
        if nn > 0 and np.sqrt(nn) > 1e-9 * self.gross:
            return float((r[0] * n[0] + r[1] * n[1]) / nn)
        if n[2] != 0 and abs(n[2]) > 1e-9 * self.gross_moment:
            return float(r[2] / n[2])
        return float("nan")


def load_resultants(model, dofmap) -> list[LoadResultant]:
    """Every load of every load case of ``model`` (numbered by ``dofmap``), its resultant
    beside its nominal value (module docstring)."""
    rows = []
    names = {b.name: b for b in model.bodies}
    for case, case_loads in model.load_cases.items():
        for index, load in enumerate(case_loads):
            if isinstance(load, Gravity):
                targets = (model.bodies if load.bodies is None
                           else [names[n] for n in _names(load.bodies)])
                pieces = [(b, Gravity(load.g, [b.name])) for b in targets]
            else:
                pieces = [(names[load.body], load)]
            for body, alone in pieces:
                f = load_vector(Model(model.bodies, model.joints, [], {case: [alone]}),
                                dofmap, case)
                count, size, forces, moments, couples = _by_hand(body, alone)
                nominal = np.array([forces[:, 0].sum(), forces[:, 1].sum(), moments.sum()])
                gross = float(np.hypot(forces[:, 0], forces[:, 1]).sum())
                reach = float(np.hypot(*body.mesh.nodes.T).max(initial=0.0))
                rows.append(LoadResultant(
                    case, index, load, body.name, count, size, gross,
                    gross * reach + float(np.abs(couples).sum()), resultant(dofmap, f),
                    nominal))
    return rows


def _by_hand(body, load):
    """``count, size, forces (k, 2), moments (k,)`` of the pieces of one load on one body
    and the nodal moments among those moments."""
    X = body.mesh.nodes
    if isinstance(load, NodalLoad):
        ids = body.node_ids(load.nodes)
        fx, fy, m = _nodal_values(load, body, len(ids))
        x, y = X[ids, 0], X[ids, 1]
        return len(ids), float("nan"), np.column_stack([fx, fy]), x * fy - y * fx + m, m
    if isinstance(load, EdgeLoad):
        where = f"edge load on body {body.name!r}"
        e_in = body.edge_ids(load.edges)
        full, flip = oriented_edges(body, e_in, where)
        ends = full[:, [0, -1]]
        a, b = X[ends[:, 0]], X[ends[:, 1]]
        p, s = (_edge_values(q, e_in, ends, flip, X, where) for q in (load.pressure,
                                                                       load.shear))
        L, tau = _axes(a, b)
        normal = np.column_stack([-tau[:, 1], tau[:, 0]])
        F1, M1 = _linear(a, tau, L, normal, p)
        F2, M2 = _linear(a, tau, L, tau, s)
        t = body.thickness
        return len(e_in), float(L.sum()), t * (F1 + F2), t * (M1 + M2), 0.0
    if isinstance(load, Gravity):
        g = _gravity(load)
        rho = body.material.density or 0.0
        el = body.mesh.elements
        if body.is_frame:
            a, b = X[el[:, 0]], X[el[:, 1]]
            L, _ = _axes(a, b)
            w = rho * body.area * L
            centre = 0.5 * (a + b)
            size = float(L.sum())
        else:
            P = X[el[:, :body.kind.corners]]                     # corner polygons, ccw
            x, y = P[..., 0], P[..., 1]
            xn, yn = np.roll(x, -1, axis=1), np.roll(y, -1, axis=1)
            cross = x * yn - xn * y
            A = 0.5 * cross.sum(axis=1)
            centre = np.column_stack([((x + xn) * cross).sum(axis=1),
                                      ((y + yn) * cross).sum(axis=1)]) / (6 * A[:, None])
            w = rho * A * body.thickness
            size = float(A.sum())
        F = w[:, None] * g
        return len(el), size, F, centre[:, 0] * F[:, 1] - centre[:, 1] * F[:, 0], 0.0
    if isinstance(load, BeamLoad):
        where = f"beam load on body {body.name!r}"
        n_el = body.mesh.n_elements
        idx = (np.arange(n_el) if load.elements is None
               else np.atleast_1d(np.asarray(load.elements)).ravel().astype(np.int64))
        ends = body.mesh.elements[idx]
        a, b = X[ends[:, 0]], X[ends[:, 1]]
        L, tau = _axes(a, b)
        qx, qy = (intensity(q, a, b, where) for q in (load.qx, load.qy))
        if load.axes == "global":
            dx = np.broadcast_to([1.0, 0.0], a.shape)
            dy = np.broadcast_to([0.0, 1.0], a.shape)
        else:
            dx, dy = tau, np.column_stack([-tau[:, 1], tau[:, 0]])
        F1, M1 = _linear(a, tau, L, dx, qx)
        F2, M2 = _linear(a, tau, L, dy, qy)
        return len(idx), float(L.sum()), F1 + F2, M1 + M2, 0.0
    raise TypeError(f"unknown load {load!r}")   # pragma: no cover - load_vector refused it


def _axes(a: np.ndarray, b: np.ndarray):
    d = b - a
    L = np.hypot(d[:, 0], d[:, 1])
    return L, d / np.where(L > 0, L, 1.0)[:, None]


def _linear(a, tau, L, d, q):
    """Force ``(m, 2)`` and moment about the origin ``(m,)`` of a load per unit length
    along the unit direction ``d``, linear from ``q[:, 0]`` at ``a`` to ``q[:, 1]`` over
    a straight length ``L`` along ``tau``: ``F = d L (q₁ + q₂)/2``, ``M = (a × d) L (q₁ +
    q₂)/2 + (τ × d) L² (q₁ + 2 q₂)/6``."""
    total = L * (q[:, 0] + q[:, 1]) / 2
    first = L ** 2 * (q[:, 0] + 2 * q[:, 1]) / 6
    a_x_d = a[:, 0] * d[:, 1] - a[:, 1] * d[:, 0]
    t_x_d = tau[:, 0] * d[:, 1] - tau[:, 1] * d[:, 0]
    return d * total[:, None], a_x_d * total + t_x_d * first
