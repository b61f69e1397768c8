"""Per-interface resultants of a solved contact state (issue 14): what an engineer asks
for first about each interface.

For every interface: the number of pairs and its zones (stick, slip, open; closed for
frictionless pairs in contact), the closed
length (the tributary lengths of the pairs that are not open), ``ΣN`` (the sum of the
normal forces, > 0 compression) and ``ΣT`` (of the tangential forces on side A, along
``t = (n_y, −n_x)``), the point where the normal resultant acts (the ``x_n``-weighted
mean of the pair positions) and its eccentricity from the interface's centre (signed,
along the mean tangent ``t``; the centre is the tributary-weighted mean of the pair
positions), and the mobilised friction: ``|ΣT| / (f ΣN)`` for Coulomb interfaces,
``|ΣT| / Σ limits`` for Tresca (1 means the whole interface slides, or would).

What an engineer checks on a foundation (issue 21), beside the computed distribution:

* ``width`` B, the extent of side A along ``t`` (its pairs' positions), and whether the
  resultant lies in the middle third, ``|e| ≤ B/6``;
* the equivalent rigid-footing pressures, per the thickness ``t`` of the interface
  (the continuum's thickness; 1 in plane strain: per metre): ``q = N / (B t) (1 ± 6e/B)``
  within the middle third; beyond it the triangular distribution
  ``q_max = 2N / (3 t (B/2 − |e|))`` over a contact length ``3 (B/2 − |e|)``, ``q_min = 0``;
  a resultant outside the base (``|e| ≥ B/2``) has none (it overturns on a rigid base).
  Only for a straight side A of a continuum (a curved side, a roller's arc, is no
  footing);
* the factor of safety against sliding ``f ΣN / |ΣT|`` for a Coulomb interface (one
  friction coefficient): the inverse of the mobilised friction;
* ``mean_sigma_n``, ``ΣN`` over the closed length times the thickness, beside the
  largest σn, which at an interface's end or at a corner of side A is a singular value
  (:func:`stress_place`) that grows as the mesh is refined.

Round-off is zero: ``ΣN``, ``ΣT`` within :data:`ROUND_OFF` of ``Σ|x_n| + Σ|x_t|``.
"""

from __future__ import annotations

import math

import numpy as np

from contactlcp.contact.interface import COULOMB, FRICTIONLESS, ROUGH, TRESCA

__all__ = ["interface_resultants", "stress_place", "ROUND_OFF", "END", "CORNER",
           "CORNER_ANGLE", "PLACE_WORDS", "SINGULAR"]

#: a sum of pair forces within this fraction of the sum of their magnitudes is round-off
ROUND_OFF = 1e-12
#: where a contact stress sits when it is singular: at an end of the interface, or at a
#: corner of side A (re-entrant for one of the two bodies)
END, CORNER = "end", "corner"
#: side A turns by more than this [degrees] at a corner
CORNER_ANGLE = 10.0
#: the words for a singular place, as the console and the report say it
PLACE_WORDS = {END: "at an end of the interface", CORNER: "at a corner of side A"}
SINGULAR = "a singular value (it grows as the mesh is refined)"


def _order(pairs, sel: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The pairs ``sel`` (indices) in their order along the interface (by the position
    along its mean tangent), and that unit tangent."""
    t = pairs.tangent[sel].mean(axis=0)
    t = t / max(math.hypot(*t), 1e-300)
    return sel[np.argsort(pairs.coords[sel] @ t, kind="stable")], t


def stress_place(result, i: int) -> str | None:
    """Where pair ``i``'s contact stress is singular: :data:`END` at either end of its
    interface (the first or last pair along it: the edge of a footing, a punch's
    corner), :data:`CORNER` where side A turns by more than :data:`CORNER_ANGLE`
    between the pairs either side of it, else None. Only a continuum's stress is
    singular there (a frame's line load is not), and only a stress above its
    interface's mean (a uniform distribution has no peak)."""
    pairs = result.pairs
    sel = np.flatnonzero(pairs.interface == pairs.interface[i])
    if not _continuum_a(result, sel):
        return None
    xn, length = result.table.x_n[sel], pairs.length[sel]
    closed = result.table.state[sel] != "open"
    mean = float(xn.sum()) / float(length[closed].sum()) if length[closed].sum() > 0 else 0.0
    here = float(result.table.x_n[i]) / float(pairs.length[i]) if pairs.length[i] > 0 else 0.0
    if not abs(here) > 1.01 * abs(mean):
        return None
    if sel.size < 3:
        return END
    order, _ = _order(pairs, sel)
    k = int(np.flatnonzero(order == i)[0])
    if k in (0, order.size - 1):
        return END
    X = pairs.coords
    a, b = X[order[k]] - X[order[k - 1]], X[order[k + 1]] - X[order[k]]
    na, nb = math.hypot(*a), math.hypot(*b)
    if na > 0 and nb > 0:
        cos = float(np.clip(a @ b / (na * nb), -1.0, 1.0))
        if math.degrees(math.acos(cos)) > CORNER_ANGLE:
            return CORNER
    return None


def _continuum_a(result, sel: np.ndarray) -> bool:
    """Whether side A of the pairs ``sel`` is a continuum (a footing, not a frame)."""
    system = getattr(getattr(getattr(result, "internals", None), "basic", None), "system",
                     None)
    if system is None or not sel.size:
        return False
    body, _ = system.dofs.owner(int(result.pairs.node_a[sel[0]]))
    return bool(system.model.body(body).is_continuum)


def _foundation(rec: dict, X: np.ndarray, t: np.ndarray, n_mean: np.ndarray,
                thickness: float, tiny: float, footing: bool) -> None:
    """The middle-third check and the rigid-footing pressures of an interface record
    with its eccentricity (``X`` its pairs' positions along ``t``; ``footing``: a
    straight side A of a continuum)."""
    s = X @ t
    B = float(np.ptp(s)) if s.size else 0.0
    rec["width"] = B if B > tiny else 0.0
    N, e = rec["N"], rec["eccentricity"]
    if not (footing and B > tiny and N > 0 and e is not None):
        return
    straight = float(np.abs((X - X.mean(axis=0)) @ n_mean).max()) <= 1e-6 * B
    if not straight:
        return
    rec["thickness"] = thickness
    rec["e_limit"] = B / 6
    rec["middle_third"] = abs(e) <= B / 6 * (1 + 1e-12)
    mid = 0.5 * (s.min() + s.max())
    end = mid + (B / 2 if e >= 0 else -B / 2)          # the edge the resultant leans to
    p = X[int(np.argmin(np.abs(s - end)))]
    rec["q_max_at"] = [float(v) if abs(v) > tiny else 0.0 for v in p]
    if rec["middle_third"]:
        q = N / (B * thickness)
        rec["q_max"], rec["q_min"] = q * (1 + 6 * abs(e) / B), q * (1 - 6 * abs(e) / B)
        rec["contact_length"] = B
    elif abs(e) < B / 2:
        rec["contact_length"] = 3 * (B / 2 - abs(e))
        rec["q_max"] = 2 * N / (3 * thickness * (B / 2 - abs(e)))
        rec["q_min"] = 0.0
    else:                                              # outside the base: it overturns
        rec["contact_length"] = 0.0
        rec["q_max_at"] = None


def interface_resultants(result) -> list[dict]:
    """One record per interface of ``result`` (with a pair table): ``name``, ``pairs``,
    ``stick``, ``slip``, ``closed`` (frictionless pairs in contact), ``open``, ``closed_length``, ``N``, ``T``, ``x``, ``y`` (the
    point of the normal resultant; None without a normal force), ``eccentricity``,
    ``mobilised`` (None for a frictionless interface or without a normal force),
    ``mean_sigma_n`` (``N`` over the closed length × thickness; None without one),
    ``sliding_fs`` (``f N / |T|``, Coulomb; None without a shear force), ``width`` B and,
    for a straight side A of a continuum carrying a normal force: ``thickness``,
    ``e_limit`` (B/6), ``middle_third``, ``q_max``, ``q_min``, ``contact_length`` (of the
    rigid-footing distribution) and ``q_max_at`` (the end of B where q_max acts); None
    where they do not apply (see the module's text)."""
    pairs, table = result.pairs, result.table
    if table is None:
        return []
    table = table.reported()            # round-off below the checks' limits is zero
    size = float(np.ptp(pairs.coords, axis=0).max()) if pairs.m > 1 else 1.0
    tiny = 1e-9 * max(size, float(np.abs(pairs.coords).max(initial=0.0)), 1e-300)
    out = []
    for k, name in enumerate(pairs.names):
        sel = pairs.interface == k
        state = table.state[sel]
        xn, xt = table.x_n[sel], table.x_t[sel]
        X = pairs.coords[sel]
        length = pairs.length[sel]
        N, T = float(xn.sum()), float(xt.sum())
        floor = ROUND_OFF * float(np.abs(xn).sum() + np.abs(xt).sum())
        N, T = (0.0 if abs(v) <= floor else v for v in (N, T))
        rec = {"name": name, "pairs": int(sel.sum()),
               "stick": int(np.sum(state == "stick")), "slip": int(np.sum(state == "slip")),
               "closed": int(np.sum(state == "closed")), "open": int(np.sum(state == "open")),
               "closed_length": float(length[state != "open"].sum()), "N": N, "T": T,
               "x": None, "y": None, "eccentricity": None, "mobilised": None,
               "mean_sigma_n": None, "sliding_fs": None, "width": None, "thickness": None,
               "e_limit": None, "middle_third": None, "q_max": None, "q_min": None,
               "contact_length": None, "q_max_at": None}
        thick = float(pairs.thickness[sel][0]) if sel.any() else 1.0
        if rec["closed_length"] > 0 and np.all(np.isfinite(xn)):
            rec["mean_sigma_n"] = N / (rec["closed_length"] * thick)
        if N > 0 and np.all(np.isfinite(xn)):
            c = (xn @ X) / N
            w = length if length.sum() > 0 else np.ones(len(length))
            centre = (w @ X) / w.sum()
            t = pairs.tangent[sel].mean(axis=0)
            t = t / max(math.hypot(*t), 1e-300)
            e = float((c - centre) @ t)
            # a position within 1e-9 of the model's size of a point is that point
            rec["x"], rec["y"] = (float(v) if abs(v) > tiny else 0.0 for v in c)
            rec["eccentricity"] = e if abs(e) > tiny else 0.0
            kind = pairs.kind[sel]
            if np.all((kind == COULOMB) | (kind == ROUGH)):
                f = pairs.friction[sel]
                if np.all(f == f[0]) and f[0] > 0:
                    rec["mobilised"] = abs(T) / (f[0] * N)
                    if np.all(kind == COULOMB) and T != 0.0:
                        rec["sliding_fs"] = float(f[0] * N / abs(T))
            elif np.all(kind == TRESCA):
                lim = float(pairs.limit[sel].sum())
                if lim > 0:
                    rec["mobilised"] = abs(T) / lim
            elif np.all(kind == FRICTIONLESS):
                rec["mobilised"] = None
        idx = np.flatnonzero(sel)
        if idx.size:
            order, t_mean = _order(pairs, idx)
            n_mean = np.array([-t_mean[1], t_mean[0]])
            _foundation(rec, pairs.coords[order], t_mean, n_mean, thick, tiny,
                        _continuum_a(result, idx))
        out.append(rec)
    return out
