"""Input checks that raise :class:`~contactlcp.errors.ModelError` with a message naming
the body, element or node and saying what to do."""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass

import numpy as np

from contactlcp.errors import ModelError

__all__ = ["check_body_data", "check_geometry", "LoadLimits", "load_limits"]

#: how far below the largest double the squared sums of the solve stay. A load is bad
#: input when a number the solve forms from it would overflow: its squares summed over
#: the DOFs (the norms of the checks, ``|F|²`` of a reaction, a von Mises stress), the
#: displacement it causes (load × compliance, squared alike) and the stress it puts on
#: the shortest element edge. Each such magnitude ``s`` must satisfy
#: ``n s² ≤ 1.8e308 / MARGIN²``, with ``n`` the number of DOFs; the margin covers what
#: the scales leave out (a lever arm, the geometry of a slender body, a pivot's
#: products). These scales come from the data, so a model in any consistent units (N
#: or mN, m or mm) gets its own bound: about 1e147 N for a few dozen DOFs, far beyond
#: any load that is meant, and far below one that overflows (1e165 N squared is 1e330).
MARGIN = 1e6


@dataclass(frozen=True)
class LoadLimits:
    """The largest nodal force (``force``) and prescribed displacement
    (``displacement``) a model can be solved for without overflow, each with the reason
    that bounds it in words (:func:`load_limits`)."""

    force: float
    displacement: float
    why_force: str
    why_displacement: str

    def check_force(self, value: float, where: str, what: str, fix: str = "") -> None:
        """A :class:`ModelError` when the nodal force ``value`` of ``what`` (e.g.
        ``fx = 1e+165``) exceeds :attr:`force`; ``where`` names the load, ``fix`` says
        what to do (by default: check the load and its units)."""
        if not abs(value) <= self.force:
            raise ModelError(
                f"{where}: {what}: its nodal forces reach {abs(value):.3g}, more than the "
                f"largest this model can be solved for, {self.force:.3g} ({self.why_force}); "
                + (fix or "check the load and its units (forces in N with E in Pa and "
                   "lengths in m, say), or give the whole model in larger units (kN and "
                   "kPa, MN and MPa)"))

    def check_displacement(self, value: float, where: str, what: str, fix: str = "") -> None:
        """As :meth:`check_force`, for a prescribed displacement."""
        if not abs(value) <= self.displacement:
            raise ModelError(
                f"{where}: {what}: it prescribes displacements up to {abs(value):.3g}, more "
                f"than the largest this model can be solved for, {self.displacement:.3g} "
                f"({self.why_displacement}); " + (fix or "check the value and its units"))


#: the shortest element side of each mesh seen: ``id(mesh) -> (weak reference, value)``
#: (every load of a model file is tried on the model as it is read: one pass per mesh)
_SIDES: dict[int, tuple] = {}


def _shortest_side(body) -> float:
    """The shortest distance between consecutive nodes of an element of ``body`` (an
    element's side, or half of one for a midside node): the scale of its element size."""
    mesh = body.mesh
    seen = _SIDES.get(id(mesh))
    # (the arrays by identity: the mesh holds them while it lives, and the cache holds
    # neither, so a mesh given new nodes is measured again and a dead one frees them)
    key = (id(mesh.nodes), id(mesh.elements))
    if seen is not None and seen[0]() is mesh and seen[1] == key:
        return seen[2]
    el, x, y = mesh.elements, mesh.nodes[:, 0], mesh.nodes[:, 1]
    best = math.inf
    k = el.shape[1] if el.ndim == 2 else 0
    for j in range(k if k > 1 else 0):
        a, b = el[:, j], el[:, (j + 1) % k]
        d2 = (x[a] - x[b]) ** 2 + (y[a] - y[b]) ** 2
        d2 = d2[d2 > 0]
        if d2.size:
            best = min(best, float(d2.min()))
    out = math.sqrt(best) if math.isfinite(best) else 0.0
    if len(_SIDES) > 256:
        _SIDES.clear()
    _SIDES[id(mesh)] = (weakref.ref(mesh), key, out)
    return out


def load_limits(model, dofmap) -> LoadLimits:
    """The bounds of :data:`MARGIN` for ``model`` (numbered by ``dofmap``): the largest
    nodal force ``F`` with ``F``, the displacement ``F / k`` of the most compliant body
    (``k`` its stiffness scale: ``E t`` of a continuum, ``E A / L`` of a bar, ``E I /
    L³`` of a beam, ``L`` its size), the stress ``F / (t h)`` on the shortest element
    side ``h`` of a continuum and the moment ``F |x|`` about the origin each at most
    ``s = sqrt(1.8e308 / n) / MARGIN``; and the largest prescribed displacement ``u``
    with ``u`` and the force ``k u`` of the stiffest element (``E t``, ``E A / h``) within
    those."""
    n = max(int(dofmap.n_dofs), 1)
    s = math.sqrt(np.finfo(float).max / n) / MARGIN
    force = [(s, f"its squares summed over the model's {n} DOFs must stay finite in "
                 f"double precision with a margin of {MARGIN:.0e}")]
    stiff = []
    coords = dofmap.coords
    lever = float(np.abs(coords).max(initial=0.0)) if len(coords) else 0.0
    if lever > 1.0:
        force.append((s / lever, f"its moment about the origin, at up to {lever:.3g} from "
                                 "it, must stay within that too"))
    for b in model.bodies:
        E = float(b.material.E)
        h = _shortest_side(b)
        if b.is_continuum:
            k = E * b.thickness
            force.append((s * k, f"the displacement it gives body {b.name!r}, about "
                                 f"F / (E t) = F / {k:.3g}, must stay within that too"))
            if h > 0:
                a = b.thickness * h
                force.append((s * a, f"the stress it gives body {b.name!r} over its "
                                     f"shortest element side, F / (t h) = F / {a:.3g}, "
                                     "must stay within that too"))
            stiff.append((k, b.name, "E t"))
        else:
            size = float(np.ptp(b.mesh.nodes, axis=0).max()) if b.mesh.n_nodes > 1 else 0.0
            if size <= 0:
                continue
            k, how = E * b.area / size, "E A / L"
            if b.inertia is not None and b.kind.inertia:
                kb = E * b.inertia / size ** 3
                if kb < k:
                    k, how = kb, "E I / L³"
            force.append((s * k, f"the displacement it gives body {b.name!r}, about "
                                 f"F / ({how}) = F / {k:.3g} (L = {size:.3g}), must stay "
                                 "within that too"))
            if h > 0:
                stiff.append((E * b.area / h, b.name, "E A / h"))
    f_max, why_f = min(force, key=lambda p: p[0])
    disp = [(s, f"its squares summed over the model's {n} DOFs must stay finite in double "
                f"precision with a margin of {MARGIN:.0e}")]
    if stiff:
        k, name, how = max(stiff)
        disp.append((f_max / k, f"the force it takes to impose on body {name!r}, about "
                                f"{how} × u = {k:.3g} u, must stay below the largest "
                                f"force, {f_max:.3g}"))
    u_max, why_u = min(disp, key=lambda p: p[0])
    return LoadLimits(f_max, u_max, why_f, why_u)


def _is_number(value) -> bool:
    return (isinstance(value, (int, float, np.floating, np.integer))
            and not isinstance(value, bool) and math.isfinite(value))


def _positive(body, what: str, value) -> None:
    if not (_is_number(value) and value > 0):
        raise ModelError(f"body {body.name!r}: {what} must be a positive number, "
                         f"got {value!r}")


def check_body_data(body) -> None:
    """Parameters and connectivity (cheap; run when the body is created)."""
    from contactlcp.fem.elements import KINDS

    if not isinstance(body.name, str) or not body.name:
        raise ModelError(f"a body needs a non-empty name, got {body.name!r}")
    if not isinstance(body.element, str) or body.element not in KINDS:
        raise ModelError(f"body {body.name!r}: unknown element {body.element!r}; "
                         f"use one of {sorted(KINDS)}")
    kind = KINDS[body.element]
    m = body.material
    _positive(body, "Young's modulus E", m.E)
    if not (_is_number(m.density) and m.density >= 0):
        raise ModelError(f"body {body.name!r}: density must be >= 0, got {m.density!r}")
    k = kind.nodes
    el = body.mesh.elements
    if body.mesh.n_elements == 0:
        raise ModelError(f"body {body.name!r}: the mesh has no elements; a body needs at "
                         "least one element")
    if el.ndim != 2 or el.shape[1] != k:
        raise ModelError(f"body {body.name!r}: element {body.element!r} has {k} nodes "
                         f"but the mesh elements have {el.shape[-1]} columns; "
                         "choose the element kind that matches the mesh")
    if kind.is_continuum:
        if body.plane not in ("stress", "strain"):
            raise ModelError(f"body {body.name!r}: plane must be 'stress' or 'strain', "
                             f"got {body.plane!r}")
        if body.plane == "strain" and _is_number(m.nu) and m.nu == 0.5:
            raise ModelError(f"body {body.name!r}: ν = 0.5 (incompressible) is not "
                             "allowed in plane strain (the elasticity matrix is infinite);"
                             " use ν < 0.5, e.g. 0.49")
        if not (_is_number(m.nu) and -1.0 < m.nu < 0.5):
            raise ModelError(f"body {body.name!r}: Poisson's ratio ν = {m.nu!r} is "
                             "outside (−1, 0.5); give a number with −1 < ν < 0.5")
        _positive(body, "thickness t", body.thickness)
    else:
        _positive(body, "cross-section area A", body.area)
        if kind.inertia:
            _positive(body, "second moment of area I (inertia)", body.inertia)
    X = body.mesh.nodes
    if not np.all(np.isfinite(X)):
        bad = int(np.flatnonzero(~np.isfinite(X).all(axis=1))[0])
        raise ModelError(f"body {body.name!r}: node {bad} has non-finite coordinates "
                         f"{X[bad].tolist()}")
    if el.size:
        bad = (el < 0) | (el >= len(X))
        if bad.any():
            e, j = np.argwhere(bad)[0]
            raise ModelError(
                f"body {body.name!r}: element {e} references node {el[e, j]}, which is "
                f"not defined (the body has nodes 0 … {len(X) - 1})")
        s = np.sort(el, axis=1)
        rep = np.flatnonzero((s[:, 1:] == s[:, :-1]).any(axis=1))
        if rep.size:
            e = int(rep[0])
            raise ModelError(f"body {body.name!r}: element {e} uses a node twice "
                             f"(nodes {', '.join(map(str, el[e]))}); every element needs "
                             "distinct nodes")


def check_geometry(body) -> None:
    """Element shapes: positive area, counter-clockwise, convex; non-zero frame length."""
    from contactlcp.fem.elements import beam

    X = body.mesh.nodes[body.mesh.elements]
    if X.size == 0:
        return
    kind = body.kind
    if kind.is_continuum:
        dets = kind.node_jacobians(X)
        h2 = np.max(np.sum((X - X.mean(axis=1, keepdims=True)) ** 2, axis=2), axis=1)
        tol = 1e-12 * h2
        bad = np.flatnonzero((dets <= tol[:, None]).any(axis=1))
        if bad.size == 0:
            return
        e = int(bad[0])
        nodes = ", ".join(map(str, body.mesh.elements[e]))
        more = f" ({bad.size - 1} more elements are bad too)" if bad.size > 1 else ""
        d = dets[e]
        if np.all(d < -tol[e]):
            raise ModelError(
                f"body {body.name!r}: element {e} has negative area (nodes {nodes} are "
                f"ordered clockwise); order them counter-clockwise{more}")
        if np.all(np.abs(d) <= tol[e]) or kind.constant_jacobian:
            raise ModelError(f"body {body.name!r}: element {e} (nodes {nodes}) has zero "
                             f"area; remove it or fix its node coordinates{more}")
        corner = int(body.mesh.elements[e][int(np.argmin(d))])
        raise ModelError(
            f"body {body.name!r}: element {e} (nodes {nodes}) is inverted, degenerate "
            f"or not convex at node {corner}; fix the node coordinates or order{more}")
    L, _, _ = beam.geometry(X)
    scale = max(float(np.ptp(body.mesh.nodes, axis=0).max()), 1.0e-300)
    bad = np.flatnonzero(~(L > 1e-12 * scale))
    if bad.size:
        e = int(bad[0])
        raise ModelError(f"body {body.name!r}: element {e} (nodes "
                         f"{', '.join(map(str, body.mesh.elements[e]))}) has zero length; "
                         "remove it or fix its node coordinates")
