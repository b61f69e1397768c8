"""Likely mistakes in valid data: warnings printed with the result, with what to do.

A model can be valid and still not what was meant: a contact side given on the wrong
face of a body (the block "falls" through its own height to close a "gap"), Young's
modulus in MPa while the loads are in N (metres of displacement in a model a few metres
across), a reversed interface normal, gravity on bodies without density. None of these
is an error (each can be meant), so each is a warning: it names the interface or body,
says what looks wrong and what to check. :func:`side_warnings` is called by
:func:`contactlcp.contact.pairs.build_pairs`, which has the surface normals at hand.
"""

from __future__ import annotations

import numpy as np

from contactlcp.fem import Gravity
from contactlcp.fem.loads import combination

__all__ = ["side_warnings", "model_warnings", "result_warnings", "largest_displacement",
           "not_finite", "SMALL_DISPLACEMENT"]

#: the largest displacement, as a fraction of the model size, that small-displacement
#: theory (which the method assumes) is taken to cover before a warning
SMALL_DISPLACEMENT = 0.05


def side_warnings(iface, A, la, xa, na_out, na_norm, n, g, user_n, nb_geom) -> list[str]:
    """Likely mistakes on one interface (valid input, probably not what was meant), from
    the geometry :func:`contactlcp.contact.pairs.build_pairs` has at hand: side A's
    outward normals ``na_out`` (norms ``na_norm``; None for a frame), the pair normals
    ``n``, the initial gaps ``g``, the given normal ``user_n`` and side B's geometric
    normal at each pair ``nb_geom`` (None for a rigid base)."""
    out = []
    where = f"interface {iface.name!r}"
    if na_out is not None and np.all(na_norm > 0) and user_n is None:
        # side A's outward normal should face side B, i.e. point along −n (with a given
        # normal, the check of the normal below says what is wrong)
        facing = np.einsum("ij,ij->i", na_out / na_norm[:, None], n)
        if np.mean(facing) > 0.5:
            out.append(
                f"{where}: side A (body {A.name!r}) faces away from side B: its outward "
                f"normal points along the contact normal ({n[0, 0]:.3g}, {n[0, 1]:.3g}), "
                "so body A lies between its contact nodes and side B. Side A is probably "
                "the wrong face of the body (its top instead of its bottom?)")
    if user_n is not None:
        # the given normal against the geometry: B's outward normal, or A's inward one
        geom = nb_geom if nb_geom is not None else (
            -na_out / na_norm[:, None] if na_out is not None and np.all(na_norm > 0) else None)
        if geom is not None and np.all(np.isfinite(geom)):
            if np.mean(geom @ user_n) < -0.5:
                out.append(
                    f"{where}: the given normal ({user_n[0]:.3g}, {user_n[1]:.3g}) points "
                    "from side A into side B, against the geometry of the surfaces; the "
                    "contact normal points from side B into side A (e.g. normal = [0, 1] for "
                    "a body A resting on B). A reversed normal makes the contact pull "
                    "instead of push, and the model a mechanism")
    if g.size and np.all(g > 0):
        # the closest approach, not the farthest node: a curved side A (a roller's arc, a
        # disk) has nodes as far from B as the body is deep by its very shape, while a
        # side on the wrong face is far apart everywhere
        extent = float(np.ptp(A.mesh.nodes @ n.mean(axis=0))) if A.mesh.n_nodes > 1 else 0.0
        i = int(np.argmin(g))
        if extent > 0 and g[i] > 0.5 * extent:
            out.append(
                f"{where}: the smallest initial gap, at node {la[i]} of body {A.name!r} "
                f"({xa[i, 0]:.4g}, {xa[i, 1]:.4g}), is {g[i]:.4g}, more than half the depth "
                f"of the body itself ({extent:.4g}) along the normal: the two sides are far "
                "apart. Check the sides (side A on the face that touches side B) and the gap")
    return out


def model_warnings(system) -> list[str]:
    """Warnings on the assembled model: gravity on bodies that have no density."""
    model = system.model
    out = []
    by_name = {b.name: b for b in model.bodies}
    for case in combination(model, system.case or None):
        for load in model.load_cases.get(case, []):
            if not isinstance(load, Gravity):
                continue
            names = ([b.name for b in model.bodies] if load.bodies is None
                     else [load.bodies] if isinstance(load.bodies, str) else list(load.bodies))
            light = [n for n in names if n in by_name and not _has_weight(by_name[n])]
            if light:
                which = ", ".join(repr(n) for n in light)
                out.append(f"gravity (load case {case!r}) acts on {which}, which "
                           f"{'has' if len(light) == 1 else 'have'} no density, so "
                           f"{'its' if len(light) == 1 else 'their'} weight is zero; give "
                           "the material a density (e.g. 2500 kg/m3 for concrete)")
    return out


def _has_weight(body) -> bool:
    return bool(body.material.density)


def largest_displacement(solution) -> dict | None:
    """The largest nodal displacement ``|(u, v)|`` of a solution and where it is:
    ``{"value", "body", "node" (local), "global_node", "x", "y", "ux", "uy",
    "model_size"}``; None without nodes."""
    dm = solution.dofs
    coords = dm.coords
    nd = dm.node_dofs
    u = np.hypot(solution.u[nd[:, 0]], solution.u[nd[:, 1]])
    if not u.size:
        return None
    k = int(np.argmax(u))
    body, local = dm.owner(k)
    size = float(np.ptp(coords, axis=0).max()) if len(coords) > 1 else 0.0
    return {"value": float(u[k]), "body": body, "node": int(local), "global_node": k,
            "x": float(coords[k, 0]), "y": float(coords[k, 1]),
            "ux": float(solution.u[nd[k, 0]]), "uy": float(solution.u[nd[k, 1]]),
            "model_size": size}


def result_warnings(result) -> list[str]:
    """Warnings on a solution: displacements too large for small-displacement theory
    (typically E in MPa or GPa while the loads are in N, or a load in N given in kN)."""
    if result.solution is None:
        return []
    out = free_motion_warnings(result) + checkerboard_warnings(result)
    big = largest_displacement(result.solution)
    if big is None or big["model_size"] <= 0:
        return out
    umax, size = big["value"], big["model_size"]
    # the units warning said before solving already names the cause: once is enough
    if umax <= SMALL_DISPLACEMENT * size or _has_kind(result.warnings, UNITS):
        return out
    return out + [Said(
            f"the largest displacement, {umax:.4g} at node {big['node']} of body "
            f"{big['body']!r} ({big['x']:.4g}, {big['y']:.4g}), is {umax / size:.3g} times "
            f"the model size ({size:.4g}): small-displacement theory does not hold there. "
            "Check that Young's moduli, loads and lengths are in one consistent set of "
            "units (e.g. E in Pa with loads in N and lengths in m, not E in MPa)",
            LARGE_DISPLACEMENT)]


def checkerboard_warnings(result) -> list[str]:
    """A warning per mortar interface whose contact pressure alternates node to node
    inside the contact zone (issue 21, item 3: the pipe example's bedding read 0.9 / 5.1
    / 2.8 MPa from node to node, refined a smooth 1.4 to 1.6 MPa): multipliers on a side
    finer than the other one's trace, a discretisation artefact; the remedy named."""
    table, pairs = getattr(result, "table", None), getattr(result, "pairs", None)
    if table is None or pairs is None or pairs.b_nodes is None or not pairs.m:
        return []
    out = []
    for k, name in enumerate(pairs.names):
        sel = np.flatnonzero((pairs.interface == k) & (table.state != "open"))
        if sel.size < 6:
            continue
        t = pairs.tangent[sel].mean(axis=0)
        sel = sel[np.argsort(pairs.coords[sel] @ t)]
        s = np.asarray(table.sigma_n, float)[sel]
        if not np.all(np.isfinite(s)) or s.max() <= 0:
            continue
        d2 = np.diff(s, 2)
        big = np.abs(d2) > 0.5 * s.max()
        flips = big[1:] & big[:-1] & (np.sign(d2[1:]) != np.sign(d2[:-1]))
        if flips.sum() < 2:
            continue
        i = int(np.argmax(np.abs(d2))) + 1
        body = table.body_a[sel[i]] if hasattr(table, "body_a") else None
        on = f" (body {body!r})" if body is not None else ""
        out.append(f"interface {name!r}: the contact pressure alternates from node to node "
                   f"({s[i - 1]:.4g} / {s[i]:.4g} / {s[i + 1]:.4g} around x = "
                   f"{pairs.coords[sel[i], 0]:.4g}, y = {pairs.coords[sel[i], 1]:.4g}): a "
                   f"checkerboard, the pressure of a side{on} finer than the other side's "
                   "mesh, not the physical one. Make the coarser side side A (it carries the "
                   "contact pressures), or refine the other side to the same spacing")
    return out


def free_motion_warnings(result) -> list[str]:
    """A warning per part that its closed contacts hold against some rigid motions only
    (:attr:`~contactlcp.contact.recovery.PairTable.free_motions`): the forces are
    determined, its position along that motion is not."""
    table = getattr(result, "table", None)
    out = []
    for bodies, motion in getattr(table, "free_motions", ()) or ():
        who = ("body " if len(bodies) == 1 else "bodies ") + ", ".join(
            repr(b) for b in bodies)
        out.append(f"{who}: nothing holds it against {motion} (no support, and its closed "
                   f"contacts do not resist it): the contact forces are determined, but "
                   f"not its position along that motion, which costs no force; the "
                   f"displacements are given with the least such motion. Add a support "
                   f"against it (or a contact that does) if the displacements matter")
    return out


#: the pair table's columns that every pair has (the contact stresses are NaN by design
#: at a pair without tributary length, and follow from the forces elsewhere)
_TABLE_NUMBERS = (("x_n", "normal force x_n"), ("x_t", "tangential force x_t"),
                  ("gap", "gap"), ("slip", "slip"), ("since_reference", "slip since the "
                  "reference"), ("limit", "friction limit"))


def not_finite(result) -> list[str]:
    """The quantities of a recovered result (a ``ContactResult`` with a pair table) that
    are not finite, each named with its count and its first place, e.g. ``"the
    displacement u at 3 DOFs (first: u of node 16 of body 'bar')"``; empty when every
    number that is reported (pair table, displacements, reactions, checks, load factor)
    is finite. The stresses of the files follow linearly from the displacements."""
    out = []
    table, sol = result.table, result.solution
    pairs = result.pairs
    if table is not None:
        for key, what in _TABLE_NUMBERS:
            v = getattr(table, key, None)
            if v is None:
                continue
            bad = np.flatnonzero(~np.isfinite(np.asarray(v, dtype=float)))
            if bad.size:
                out.append(f"the {what} of {bad.size} pair{'s' * (bad.size != 1)} (first: "
                           f"{pairs.describe(int(bad[0]))})")
    if sol is not None:
        for v, what in ((sol.u, "displacement"), (sol.reactions, "support reaction")):
            bad = np.flatnonzero(~np.isfinite(v))
            if bad.size:
                out.append(f"the {what} at {bad.size} DOF{'s' * (bad.size != 1)} (first: "
                           f"{sol.dofs.describe_dof(int(bad[0]))})")
    for k, v in result.checks.items():
        if isinstance(v, (int, float, np.number)) and not np.isfinite(v):
            out.append(f"the check {k!r} ({v!r})")
    lam = getattr(result, "load_factor", None)
    if lam is not None and not np.isfinite(lam):
        out.append(f"the load factor ({lam!r})")
    return out


#: kinds of warning that a run says once, however many states (stages) show them: the
#: units of the data, and displacements too large for small-displacement theory
UNITS, LARGE_DISPLACEMENT = "units", "large displacement"
#: the softest Young's modulus [Pa] a structural material is taken to have (soft clay,
#: rubber: about 1 MPa); below it in a model with units, E was probably given in MPa
SOFTEST_E = 1.0e6


class Said(str):
    """A warning with its ``kind`` (:data:`UNITS`, :data:`LARGE_DISPLACEMENT`, or None):
    text like any other, but a load history says a kind once (:func:`said_before`),
    not at every stage with other numbers."""

    kind: str | None

    def __new__(cls, text: str, kind: str | None = None):
        out = super().__new__(cls, text)
        out.kind = kind
        return out

    def __reduce__(self):
        return (Said, (str(self), self.kind))


def _has_kind(warnings, kind: str) -> bool:
    return any(getattr(w, "kind", None) == kind for w in warnings)


def said_before(warning, warnings) -> bool:
    """Whether ``warning`` is in ``warnings`` already: the same text, or a warning of the
    same kind (:class:`Said`)."""
    kind = getattr(warning, "kind", None)
    return warning in warnings or (kind is not None and _has_kind(warnings, kind))


def modulus_warnings(model, pascal: float | None, unit: str = "Pa") -> list[str]:
    """Before solving: one warning naming every material of a continuum whose Young's
    modulus is softer than any structural material (:data:`SOFTEST_E`) in the model's
    stress unit ``unit`` (``pascal``: its size in Pa; None, a model in consistent units:
    nothing to say), typically E in MPa (30 000 for concrete) in a model in N and m."""
    if not pascal:
        return []
    soft, seen = [], []
    for b in model.bodies:
        m = b.material
        if not b.is_continuum or any(m is x for x in seen):
            continue
        seen.append(m)
        if m.E * pascal < SOFTEST_E:
            bodies = ", ".join(repr(x.name) for x in model.bodies if x.material is m)
            what = f"material {m.name!r}" if m.name else "the material"
            soft.append((m, f"E = {m.E:.6g} {unit} of {what} (bodies {bodies})"))
    if not soft:
        return []
    in_pa = "" if unit == "Pa" else f" ({soft[0][0].E * pascal:.3g} Pa)"
    first = soft[0][0].E
    return [Said(
        f"units: Young's modulus {'; '.join(t for _, t in soft)}{in_pa}: softer than any "
        "structural material (soft clay and rubber: about 1 MPa = 1e6 Pa and up). Is E in "
        "MPa? The tool does not convert units: E in MPa in a model in N and m makes the "
        f"displacements 1e6 times too large. Give E in {unit}, the model's stress unit "
        f"({first:.6g} MPa = {first * 1e6 / pascal:.6g} {unit})", UNITS)]
