"""Load vectors: nodal loads, distributed edge and beam loads, self-weight, load cases.

Distributed loads become *consistent* nodal forces (work-equivalent for the element's
shape functions), computed by the element kind (:mod:`contactlcp.fem.elements`): the
edge's ``trace.load`` (for a linear intensity ``q₁ → q₂`` over a straight two-node edge
of length ``L``, ``F₁ = L(2q₁ + q₂)/6`` and ``F₂ = L(q₁ + 2q₂)/6``; a uniform pressure on
a three-node edge gives ``L (1/6, 4/6, 1/6)``), the kind's ``body_force``, and for frames
its ``member_load`` (beams add the fixed-end moments).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from contactlcp.errors import ModelError
from contactlcp.fem.checks import load_limits
from contactlcp.fem.elements import beam
from contactlcp.fem.dofs import element_dofs
from contactlcp.fem.model import BeamLoad, EdgeLoad, Gravity, NodalLoad

__all__ = ["load_vector", "combination", "member_loads", "member_intensities",
           "oriented_edges",
           "element_edges"]


def combination(model, case=None) -> dict[str, float]:
    """Load cases and factors: ``None`` → every case with factor 1; a name → that case;
    a mapping ``{name: factor}`` → a combination."""
    if case is None:
        return {name: 1.0 for name in model.load_cases}
    if isinstance(case, str):
        case = {case: 1.0}
    if not isinstance(case, Mapping):
        raise ModelError(f"a load case is a name or a mapping {{name: factor}}, got {case!r}")
    out = {}
    for name, factor in case.items():
        if name not in model.load_cases:
            raise ModelError(f"no load case {name!r}; cases: {sorted(model.load_cases)}")
        try:        # a bool is no factor: float(True) would read a mistake as 1
            out[str(name)] = (float("nan") if isinstance(factor, (bool, np.bool_))
                              else float(factor))
        except (TypeError, ValueError):
            out[str(name)] = float("nan")
        if not np.isfinite(out[str(name)]):
            raise ModelError(f"load case {name!r}: the factor must be a finite number, got "
                             f"{factor!r}")
    return out


def _loads(model, case):
    for name, factor in combination(model, case).items():
        for load in model.load_cases[name]:
            yield load, factor


def intensity(value, xa: np.ndarray, xb: np.ndarray, where: str) -> np.ndarray:
    """Values ``(m, 2)`` at the start and end of ``m`` edges or elements whose end
    coordinates are ``xa, xb (m, 2)`` (see :data:`~contactlcp.fem.model.Intensity`)."""
    m = len(xa)
    if callable(value):
        q = []
        for x in (xa, xb):
            try:
                qx = np.broadcast_to(np.asarray(value(x[:, 0], x[:, 1]), float), (m,))
            except (TypeError, ValueError):
                raise ModelError(f"{where}: the intensity function q(x, y) must return a "
                                 f"number or an array with one value per point (here {m})"
                                 ) from None
            q.append(qx)
        q = np.column_stack(q)
    else:
        try:
            v = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            v = np.full(1, np.nan)[:0]                      # falls through to the error
        if v.ndim == 0:
            q = np.full((m, 2), float(v))
        elif v.shape == (2,):
            q = np.broadcast_to(v, (m, 2)).copy()
        elif v.shape == (m, 2):
            q = v.copy()
        else:
            raise ModelError(f"{where}: a distributed intensity is a number, a (start, end) "
                             f"pair, an array of shape ({m}, 2) or a function q(x, y); got "
                             f"{value!r:.60}")
    if not np.all(np.isfinite(q)):
        raise ModelError(f"{where}: the intensity is not finite ({q[~np.isfinite(q)][0]}); "
                         "give finite values")
    return q


def element_edges(body) -> np.ndarray:
    """All element edges ``(ne·k, n_edge)`` in element (counter-clockwise) order, each
    the element kind's edge nodes (corner, [midside,] corner)."""
    el = body.mesh.elements
    edges = body.kind.edges
    if len({len(e) for e in edges}) != 1:  # pragma: no cover - kinds have uniform edges
        raise ModelError(f"element {body.element!r}: edges of different lengths")
    return el[:, np.array(edges)].reshape(-1, len(edges[0]))


def oriented_edges(body, edges: np.ndarray, where: str) -> tuple[np.ndarray, np.ndarray]:
    """Boundary edges, given by their end nodes ``(m, 2)``, as element edges oriented
    counter-clockwise (body on the left) ``(m, n_edge)`` (midside nodes included), and a
    flag telling which input edges were reversed. Raises for an edge of no element or an
    interior edge."""
    n = body.mesh.n_nodes
    all_e = element_edges(body)
    keys = all_e[:, 0] * n + all_e[:, -1]
    order = np.argsort(keys, kind="stable")
    skeys = keys[order]

    def find(a, b):
        k = a * n + b
        i = np.minimum(np.searchsorted(skeys, k), len(skeys) - 1)
        return skeys[i] == k, order[i]

    fwd, i_fwd = find(edges[:, 0], edges[:, 1])
    bwd, i_bwd = find(edges[:, 1], edges[:, 0])
    bad = np.flatnonzero(~fwd & ~bwd)
    if bad.size:
        a, b = edges[bad[0]]
        raise ModelError(f"{where}: nodes {a}, {b} of body {body.name!r} are not joined by "
                         "an element edge; select boundary edges (e.g. with "
                         "selection.edges_on_line)")
    both = np.flatnonzero(fwd & bwd)
    if both.size:
        a, b = edges[both[0]]
        raise ModelError(f"{where}: edge {a}–{b} of body {body.name!r} is inside the body "
                         "(shared by two elements); edge loads act on boundary edges")
    flip = bwd & ~fwd
    return all_e[np.where(fwd, i_fwd, i_bwd)], flip


def _edge_values(value, e_in: np.ndarray, full: np.ndarray, flip: np.ndarray,
                 X: np.ndarray, where: str) -> np.ndarray:
    """An intensity at the nodes of the oriented edges ``full (m, k)``: given at the
    ends of the input edges ``e_in`` (values follow the nodes when an edge is turned);
    at a midside node the mean of the ends, or the function of position there."""
    q = intensity(value, X[e_in[:, 0]], X[e_in[:, 1]], where)
    q[flip] = q[flip][:, ::-1]
    if full.shape[1] == 2:
        return q
    mids = full[:, 1:-1]
    if callable(value):
        qm = np.column_stack([intensity(value, X[mids[:, j]], X[mids[:, j]], where)[:, 0]
                              for j in range(mids.shape[1])])
    else:
        s = np.arange(1, full.shape[1] - 1) / (full.shape[1] - 1)
        qm = q[:, :1] * (1 - s) + q[:, 1:] * s
    return np.column_stack([q[:, :1], qm, q[:, 1:]])


def _edge_forces(body, load: EdgeLoad, where: str):
    e_in = body.edge_ids(load.edges)
    e, flip = oriented_edges(body, e_in, where)
    X = body.mesh.nodes
    p, s = (_edge_values(q, e_in, e, flip, X, where) for q in (load.pressure, load.shear))
    F = body.kind.trace.load(X[e], p, s, body.thickness)      # (m, k, 2)
    return e.T.ravel(), F.transpose(1, 0, 2).reshape(-1, 2)


def member_loads(model, body, case=None) -> np.ndarray:
    """Consistent member loads of a frame body for a load case: local ``(ne, 6)`` for
    beams (axes of :mod:`~contactlcp.fem.elements.beam`), global ``(ne, 4)`` for bars.
    Includes self-weight and :class:`~contactlcp.fem.model.BeamLoad`."""
    X = body.mesh.nodes[body.mesh.elements]
    L, c, s = beam.geometry(X)
    px, py = member_intensities(model, body, case)
    return body.kind.member_load(L, c, s, px, py)


def member_intensities(model, body, case=None) -> tuple[np.ndarray, np.ndarray]:
    """The distributed loads on the elements of a frame body for a load case, per unit
    length in local axes: ``px`` along the axis and ``py`` normal to it (90°
    counter-clockwise), each ``(ne, 2)`` at the element's first and second node (linear
    in between): self-weight and :class:`~contactlcp.fem.model.BeamLoad`."""
    X = body.mesh.nodes[body.mesh.elements]
    ne = len(X)
    L, c, s = beam.geometry(X)
    px = np.zeros((ne, 2))
    py = np.zeros((ne, 2))
    for load, factor in _loads(model, case):
        if isinstance(load, Gravity):
            if load.bodies is not None and body.name not in _names(load.bodies):
                continue
            w = body.material.density * body.area * _gravity(load)
            px += factor * (c * w[0] + s * w[1])[:, None]
            py += factor * (-s * w[0] + c * w[1])[:, None]
        elif isinstance(load, BeamLoad) and load.body == body.name:
            where = f"beam load on body {body.name!r}"
            idx = (np.arange(ne) if load.elements is None
                   else np.atleast_1d(np.asarray(load.elements)).ravel())
            if idx.size and not np.issubdtype(idx.dtype, np.integer):
                raise ModelError(f"{where}: element indices must be integers, got "
                                 f"{idx[:5]!r}")
            idx = idx.astype(np.int64)
            badel = idx[(idx < 0) | (idx >= ne)]
            if badel.size:
                raise ModelError(f"{where}: element {badel[0]} is not defined (the body has "
                                 f"elements 0 … {ne - 1})")
            ends = body.mesh.elements[idx]
            xa, xb = body.mesh.nodes[ends[:, 0]], body.mesh.nodes[ends[:, 1]]
            qx = intensity(load.qx, xa, xb, where)
            qy = intensity(load.qy, xa, xb, where)
            if load.axes == "global":
                ci, si = c[idx, None], s[idx, None]
                qx, qy = ci * qx + si * qy, -si * qx + ci * qy
            elif load.axes != "local":
                raise ModelError(f"{where}: axes must be 'local' or 'global', "
                                 f"got {load.axes!r}")
            np.add.at(px, idx, factor * qx)
            np.add.at(py, idx, factor * qy)
    return px, py


def _names(bodies) -> list[str]:
    return [bodies] if isinstance(bodies, str) else list(bodies)


def _gravity(load: Gravity) -> np.ndarray:
    """The acceleration ``(gx, gy)``, checked."""
    try:
        g = np.asarray(load.g, dtype=float)
    except (TypeError, ValueError):
        g = np.zeros(0)
    if g.shape != (2,) or not np.all(np.isfinite(g)):
        raise ModelError(f"gravity: g must be two finite numbers (gx, gy) [m/s²], e.g. "
                         f"(0, -9.81); got {load.g!r}")
    return g


def _nodal_values(load: NodalLoad, b, n: int) -> tuple[np.ndarray, ...]:
    """``fx, fy, m`` of a nodal load, each a number or one value per node."""
    out = []
    for what in ("fx", "fy", "m"):
        v = getattr(load, what)
        try:
            a = np.broadcast_to(np.asarray(v, dtype=float), (n,))
        except (TypeError, ValueError):
            raise ModelError(f"nodal load on body {b.name!r}: {what} must be a number or "
                             f"one number per node ({n} nodes), got {v!r:.60}") from None
        if not np.all(np.isfinite(a)):
            raise ModelError(f"nodal load on body {b.name!r}: {what} must be a finite "
                             f"number, got {v!r:.60}")
        out.append(a)
    return tuple(out)


def load_vector(model, dofmap, case=None) -> np.ndarray:
    """Global load vector ``f (n_dofs,)`` [N, N·m] of a load case or combination."""
    f = np.zeros(dofmap.n_dofs)
    names = {b.name: b for b in model.bodies}

    def body_of(load):
        if load.body not in names:
            raise ModelError(f"{type(load).__name__} refers to body {load.body!r}, which "
                             f"does not exist; bodies: {sorted(names)}")
        return names[load.body]

    limits = load_limits(model, dofmap)
    factors = combination(model, case)
    case_of = {id(load): name for name in factors for load in model.load_cases[name]}

    def check(load, factor, forces, what, where):
        """A load whose nodal forces ``forces`` (at factor 1) the solve cannot hold is
        bad input (:func:`~contactlcp.fem.checks.load_limits`)."""
        big = float(np.abs(forces).max(initial=0.0)) * abs(factor)
        if factor != 1.0:
            what += f" × the factor {factor:g} of load case {case_of.get(id(load))!r}"
        limits.check_force(big, where, what)

    for load, factor in _loads(model, case):
        if isinstance(load, NodalLoad):
            b = body_of(load)
            local = b.node_ids(load.nodes)
            d = dofmap.dofs(b.name, local, "uvt")
            fx, fy, mz = _nodal_values(load, b, len(local))
            for v, what in ((fx, "fx"), (fy, "fy"), (mz, "m")):
                if v.size:
                    check(load, factor, v, f"{what} = {float(np.abs(v).max()):.3g}",
                          f"nodal load on body {b.name!r}")
            np.add.at(f, d[:, 0], factor * fx)
            np.add.at(f, d[:, 1], factor * fy)
            if np.any(mz != 0.0):
                missing = np.flatnonzero((d[:, 2] < 0) & (mz != 0.0))
                if missing.size:
                    raise ModelError(
                        f"nodal moment on node {local[missing[0]]} of body {b.name!r}: the "
                        "node has no rotation DOF (no beam attaches to it); apply a force "
                        "couple or attach a beam")
                has = mz != 0.0
                np.add.at(f, d[has, 2], factor * mz[has])
        elif isinstance(load, EdgeLoad):
            b = body_of(load)
            where = f"edge load on body {b.name!r}"
            if not b.is_continuum:
                raise ModelError(f"{where}: edge loads act on continua; use BeamLoad for "
                                 "beams and bars")
            nodes, F = _edge_forces(b, load, where)
            given = [k for k in ("pressure", "shear") if not _is_zero(getattr(load, k))]
            check(load, factor, F, " and ".join(given or ["pressure"]), where)
            d = dofmap.dofs(b.name, nodes, "uv")
            np.add.at(f, d[:, 0], factor * F[:, 0])
            np.add.at(f, d[:, 1], factor * F[:, 1])
        elif isinstance(load, Gravity):
            g = _gravity(load)
            targets = (model.bodies if load.bodies is None
                       else [names.get(n) for n in _names(load.bodies)])
            for b in targets:
                if b is None:
                    missing = [n for n in _names(load.bodies) if n not in names]
                    raise ModelError(f"gravity refers to bodies {missing}, which do not "
                                     f"exist; bodies: {sorted(names)}")
                if b.is_continuum and b.material.density:
                    fe = b.kind.body_force(b, b.material.density * g)
                    check(load, factor, fe, f"g = ({g[0]:g}, {g[1]:g}) on the density "
                          f"{b.material.density:g} of body {b.name!r}", "gravity")
                    _scatter(f, element_dofs(b, dofmap), factor * fe)
        elif isinstance(load, BeamLoad):
            b = body_of(load)
            if not b.is_frame:
                raise ModelError(f"beam load on body {b.name!r}: the body is a continuum; "
                                 "use EdgeLoad")
        else:
            raise ModelError(f"unknown load {load!r}")
    # frame member loads (self-weight and distributed loads) in one go per body
    for b in model.bodies:
        if not b.is_frame:
            continue
        fm = member_loads(model, b, case)
        if not np.any(fm):
            continue
        fm = b.kind.to_global(b.mesh.nodes[b.mesh.elements], fm)
        limits.check_force(float(np.abs(fm).max()), f"the loads on body {b.name!r}",
                           "the distributed load (qx, qy) with the self-weight")
        _scatter(f, element_dofs(b, dofmap), fm)
    bad = np.flatnonzero(~np.isfinite(f))           # a safety net: inputs are checked above
    if bad.size:
        raise ModelError(f"the load on {dofmap.describe_dof(int(bad[0]))} is not finite; "
                         "check the loads on that node")
    return f


def _is_zero(value) -> bool:
    """An intensity given as the number 0 (not a function, not per edge)."""
    return isinstance(value, (int, float)) and value == 0


def _scatter(f: np.ndarray, edofs: np.ndarray, fe: np.ndarray) -> None:
    np.add.at(f, edofs.ravel(), fe.ravel())
