"""The checks that every recovered result carries (method.md section 6): equilibrium of
the whole model and of every body, penetration, tension, the friction cone,
complementarity, and the consistency of the result with the LCP's own gaps and forces.

Each check is a relative value, measured in scales the data cannot inflate
(:class:`Scales`); ``contactlcp.analysis.CHECK_LIMITS`` says what passes. Sign
conventions as in :mod:`contactlcp.contact.recovery`: ``x_n > 0`` compression, ``x_t``
the tangential force on A along ``t``, gap ``> 0`` open.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from contactlcp.contact.pairs import COULOMB, FRICTIONLESS, ROUGH, TRESCA, Pairs
from contactlcp.fem import LinearSystem

if TYPE_CHECKING:
    from contactlcp.contact.recovery import PairTable

__all__ = ["Scales", "CheckInput", "checks"]


@dataclass(frozen=True)
class Scales:
    """The scales the checks are measured against, taken from what the data cannot
    inflate: ``force`` the applied loads and the support reactions (Σ|f| + Σ|r|), and
    ``displacement`` the largest displacement of the model (or initial gap). Neither
    involves the stiffness: a product such as max K × max u is 1e8 times the load for
    a stiff block on a soft one, and a check against it would pass any error."""

    force: float
    displacement: float
    size: float
    #: the force scale of a model whose forces are all round-off (else 0)
    round_off: float = 0.0

    @staticmethod
    def of(system, reactions: np.ndarray, u: np.ndarray, u_held: np.ndarray,
           pairs: Pairs) -> "Scales":
        """``u_held``: the displacements less the rigid motions of the parts held only by
        contact (those are unknowns of their own, not products with ``K``)."""
        dm = system.dofs
        coords = dm.coords
        size = float(np.ptp(coords, axis=0).max()) if len(coords) > 1 else 1.0
        force = float(np.abs(system.f).sum()) + float(np.abs(reactions).sum())
        # the round-off of a computed force: about 10 eps of stiffness × displacement,
        # body by body (the stiffness of one body never meets the displacement of
        # another). Forces within a thousand times that are noise: with nothing loaded
        # and nothing strained (a prescribed motion that reaches nothing) they are
        # measured against 1e8 times it, so that round-off passes. Larger forces are
        # measured against themselves, and where their round-off exceeds 1e-8 of them
        # (a block 1e8 stiffer than its base pushed by a prescribed displacement) the
        # checks say so: the result cannot be certified to that accuracy.
        diag = np.abs(system.K.diagonal())
        held = np.abs(u_held)
        ku = 0.0
        for b in system.model.bodies:
            dofs = dm.node_dofs[dm.nodes(b.name)]
            dofs = dofs[dofs >= 0]
            if dofs.size:
                ku = max(ku, float(diag[dofs].max()) * float(held[dofs].max()))
        noise = 10.0 * np.finfo(float).eps * ku
        round_off = 1e8 * noise if force <= 1e3 * noise else 0.0
        nd = dm.node_dofs
        disp = max(float(np.abs(u[nd[:, :2]]).max(initial=0.0)),
                   float(pairs.g0.max(initial=0.0)) if pairs.m else 0.0)
        # a gap is known to the round-off of the coordinates it comes from (eps × |x|):
        # where every displacement is below that (a beam lying on a rigid base at every
        # node, all of them sticking, moves by exactly nothing), the displacement scale
        # is that resolution, not the round-off of zero (a gap of −8e-34 was then
        # "penetration 1.0" of a displacement scale of 1e-33)
        resolution = 16.0 * np.finfo(float).eps * float(np.abs(coords).max(initial=0.0))
        return Scales(max(force, round_off, 1e-300), max(disp, resolution, 1e-300),
                      max(size, 1e-300), round_off)


@dataclass(frozen=True)
class CheckInput:
    """What the checks read of a recovered result.

    ``table`` the pair table, ``reactions`` the support reactions (all DOFs) [N],
    ``contact`` the nodal vector of the contact forces on the structure [N], ``x`` the
    link forces of the reported result and ``x_other`` the same forces computed the
    other way (the LCP's ``R d + R_F``, or the basic system's field) [N], ``gap_lcp``
    the LCP's gaps ``z_n`` [m], ``scales`` what the checks are measured against.
    """

    system: LinearSystem
    pairs: Pairs
    table: PairTable
    reactions: np.ndarray
    contact: np.ndarray
    x: np.ndarray
    x_other: np.ndarray
    gap_lcp: np.ndarray
    scales: Scales


def checks(state: CheckInput) -> dict[str, float]:
    """Every check of a recovered result, each relative to its scale: ``equilibrium``
    (the whole model), ``body equilibrium`` (the worst body, joined bodies as one),
    ``penetration``, ``tension``, ``cone violation``, ``gap consistency`` and ``force
    consistency`` (against the LCP's values: information), ``gap couple`` (the couple
    ``g0 x_t`` of pairs across an initial gap, left in the balance by node-to-node
    contact) and ``complementarity``."""
    system, pairs, table = state.system, state.pairs, state.table
    reactions, contact, scales = state.reactions, state.contact, state.scales
    dofmap = system.dofs
    f = system.f
    fscale, dscale, size = scales.force, scales.displacement, scales.size
    known = f + reactions
    # a part, or a direction, that carries less than 1e-4 of the model's load is
    # measured against that: its forces' round-off comes from the whole model's (the
    # x-reactions of a Hertz half-model, 6e-7 N of 1.7e6 N, balance to 4e-8 N)
    floor = max(1e-4 * fscale, scales.round_off)
    # the whole model: loads + support reactions + forces from rigid bases, plus the pair
    # forces between bodies. Those cancel in force, but across an initial gap g0 the two
    # halves of a pair act g0 apart: a couple g0 x_t that small-displacement node-to-node
    # contact leaves in the balance; it is reported on its own ("gap couple").
    everything = np.ones(dofmap.n_dofs, bool)
    eq = _balance(dofmap, everything, f + reactions + contact, known, floor, contact)
    between = pairs.node_b >= 0
    couple = abs(np.sum(pairs.g0[between] * table.x_t[between])) / (fscale * size)
    # every body on its own (bodies merged by joints as one): applied load + support
    # reactions + contact forces on it, against its own loads and reactions
    total = f + reactions + contact
    worst_body = 0.0
    for group in _joined_groups(system.model):
        mask = np.zeros(dofmap.n_dofs, bool)
        for name in group:
            dofs = dofmap.node_dofs[dofmap.nodes(name)]
            mask[dofs[dofs >= 0]] = True
        worst_body = max(worst_body, _balance(dofmap, mask, total, known, floor,
                                              np.where(mask, contact, 0.0)))
    coulomb = (pairs.kind == COULOMB) | (pairs.kind == ROUGH)
    cone = np.zeros(pairs.m)
    cone[coulomb] = np.abs(table.x_t[coulomb]) - pairs.friction[coulomb] * table.x_n[coulomb]
    tres = pairs.kind == TRESCA
    cone[tres] = np.abs(table.x_t[tres]) - pairs.limit[tres]
    return {
        "equilibrium": float(eq),
        "body equilibrium": float(worst_body),
        "penetration": float(max(0.0, -table.gap.min()) / dscale) if pairs.m else 0.0,
        "tension": float(max(0.0, -table.x_n.min()) / fscale) if pairs.m else 0.0,
        "cone violation": float(max(0.0, cone.max()) / fscale) if pairs.m else 0.0,
        "gap consistency": float(np.abs(table.gap - state.gap_lcp).max(initial=0.0) / dscale),
        "force consistency": float(np.abs(state.x - state.x_other).max(initial=0.0) / fscale),
        "gap couple": float(couple),
        "complementarity": _complementarity(pairs, table, scales),
    }


def _complementarity(pairs: Pairs, table: PairTable, scales: Scales) -> float:
    """Complementarity of the reported results, each condition in its own scale (gaps
    and slips in the displacement scale, forces in the force scale): a pair is open
    or pressed (``min(gap, x_n) = 0``); a pressed pair sticks or is on its limit
    (``min(|slip|, limit − |x_t|) = 0``, Tresca pairs whatever their gap), and a pair
    that slips is pushed against its slip (``x_t · slip ≤ 0``); the slip is the slip
    since the pair's reference (``table.since_reference``)."""
    ds, fs = scales.displacement, scales.force
    worst = float(np.abs(np.minimum(table.gap / ds, table.x_n / fs)).max(initial=0.0))
    friction = pairs.kind != FRICTIONLESS
    pressed = table.gap / ds <= table.x_n / fs
    rows = friction & (pressed | (pairs.kind == TRESCA))
    if rows.any():
        s, xt, lim = table.since_reference[rows], table.x_t[rows], table.limit[rows]
        reserve = np.where(np.isfinite(lim), lim - np.abs(xt), np.inf)
        worst = max(worst, float(np.abs(np.minimum(np.abs(s) / ds, reserve / fs)).max()))
        slipping = np.abs(s) / ds > 1e-9
        if slipping.any():
            worst = max(worst, float(np.maximum(0.0, np.sign(s[slipping]) * xt[slipping]).max()
                                     / fs))
    return worst


def _joined_groups(model) -> list[list[str]]:
    """Body names grouped by joints (joined bodies pass forces through shared nodes)."""
    parent = {b.name: b.name for b in model.bodies}

    def root(name):
        while parent[name] != name:
            name = parent[name]
        return name

    for j in getattr(model, "joints", []):
        parent[root(j.body_b)] = root(j.body_a)
    groups: dict[str, list[str]] = {}
    for b in model.bodies:
        groups.setdefault(root(b.name), []).append(b.name)
    return list(groups.values())


def _balance(dofmap, mask: np.ndarray, total: np.ndarray, known: np.ndarray,
             floor: float, contact: np.ndarray | None = None) -> float:
    """Largest relative imbalance of the nodes ``mask``: force in x, in y and moment
    about their centre, each against the loads and reactions on them in that direction
    (``known``: what the data give, not what the solution computed), at least
    ``floor``; the moment against those forces times the part's size."""
    nd = dofmap.node_dofs
    nodes = np.flatnonzero(mask[nd[:, 0]])
    if not nodes.size:
        return 0.0
    X = dofmap.coords[nodes]
    c = X.mean(axis=0)
    size = float(np.ptp(X, axis=0).max()) if nodes.size > 1 else 1.0
    x, y = (X - c).T
    d = nd[nodes]
    rot = d[:, 2] >= 0

    def parts(v):
        fx, fy = v[d[:, 0]], v[d[:, 1]]
        mz = np.where(rot, v[np.maximum(d[:, 2], 0)], 0.0)
        return fx, fy, x * fy - y * fx + mz, mz

    fx, fy, mz, _ = parts(total)
    kx, ky, _, km = parts(known)
    # a direction with no load is measured against the model's load (a millionth of
    # it) and, so that the round-off of large self-balancing contact forces (the x
    # components of pressure on a curved surface) passes, a millionth of those
    cx, cy = (np.zeros(1), np.zeros(1)) if contact is None else parts(contact)[:2]
    sx = max(float(np.abs(kx).sum()), floor, 1e-6 * float(np.abs(cx).sum()))
    sy = max(float(np.abs(ky).sum()), floor, 1e-6 * float(np.abs(cy).sum()))
    sc = 1e-6 * (float(np.abs(cx).sum()) + float(np.abs(cy).sum()))
    sm = max((float(np.abs(kx).sum()) + float(np.abs(ky).sum())) * max(size, 1e-300)
             + float(np.abs(km).sum()), max(floor, sc) * max(size, 1e-300))
    return max(abs(fx.sum()) / sx, abs(fy.sum()) / sy, abs(mz.sum()) / sm)
