"""Likely mistakes in valid data: warnings printed with the result, with what to do.

A model can be valid and still not what was meant: a contact side given on the wrong
face of a body (the block "falls" through its own height to close a "gap"), Young's
modulus in MPa while the loads are in N (metres of displacement in a model a few metres
across), a reversed interface normal, gravity on bodies without density. None of these
is an error (each can be meant), so each is a warning: it names the interface or body,
says what looks wrong and what to check. The pair warnings come from
:func:`contactlcp.contact.pairs.build_pairs` (which has the surface normals at hand);
the others are here.
"""

from __future__ import annotations

import numpy as np

from contactlcp.fem import Gravity
from contactlcp.fem.loads import combination

__all__ = ["model_warnings", "result_warnings", "largest_displacement", "SMALL_DISPLACEMENT"]

#: the largest displacement, as a fraction of the model size, that small-displacement
#: theory (which the method assumes) is taken to cover before a warning
SMALL_DISPLACEMENT = 0.05


def model_warnings(system, pairs) -> list[str]:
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
    ``{"value", "body", "node" (local), "x", "y", "model_size"}``; None without nodes."""
    dm = solution.dofs
    coords = dm.coords
    nd = dm.node_dofs
    u = np.hypot(solution.u[nd[:, 0]], solution.u[nd[:, 1]])
    if not u.size:
        return None
    k = int(np.argmax(u))
    body, local = dm.owner(k)
    size = float(np.ptp(coords, axis=0).max()) if len(coords) > 1 else 0.0
    return {"value": float(u[k]), "body": body, "node": int(local),
            "x": float(coords[k, 0]), "y": float(coords[k, 1]), "model_size": size}


def result_warnings(result) -> list[str]:
    """Warnings on a solution: displacements too large for small-displacement theory
    (typically E in MPa or GPa while the loads are in N, or a load in N given in kN)."""
    if result.solution is None:
        return []
    big = largest_displacement(result.solution)
    if big is None or big["model_size"] <= 0:
        return []
    umax, size = big["value"], big["model_size"]
    if umax <= SMALL_DISPLACEMENT * size:
        return []
    return [f"the largest displacement, {umax:.4g} at node {big['node']} of body "
            f"{big['body']!r} ({big['x']:.4g}, {big['y']:.4g}), is {umax / size:.3g} times "
            f"the model size ({size:.4g}): small-displacement theory does not hold there. "
            "Check that Young's moduli, loads and lengths are in one consistent set of "
            "units (e.g. E in Pa with loads in N and lengths in m, not E in MPa)"]
