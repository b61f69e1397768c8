"""The checks that every recovered result carries (method.md section 6): the nodal
residual ``K u − f − f_contact`` of every body, equilibrium of the whole model and of
every body, penetration, tension, the friction cone,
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
import scipy.sparse as sp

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
    #: the displacement field (all DOFs) [m] and its deformation alone (``u`` less the
    #: floating modes and the fitted prescribed rigid motion); None: no nodal residual
    u: np.ndarray | None = None
    u_def: np.ndarray | None = None


def checks(state: CheckInput) -> dict[str, float]:
    """Every check of a recovered result, each relative to its scale: ``nodal
    residual`` (``K u − f − f_contact`` node by node on the free DOFs of every body,
    :func:`_nodal_residual`; 0 without a displacement field), on top of it the
    resultant balances ``equilibrium`` (the whole model) and ``body equilibrium`` (the
    worst body, joined bodies as one),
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
    absK, internal = (_internal_forces(system, state.u_def, contact)
                      if state.u_def is not None else (None, None))
    worst_body = 0.0
    for group in _joined_groups(system.model):
        mask = np.zeros(dofmap.n_dofs, bool)
        for name in group:
            dofs = dofmap.node_dofs[dofmap.nodes(name)]
            mask[dofs[dofs >= 0]] = True
        worst_body = max(worst_body, _balance(dofmap, mask, total, known, floor,
                                              np.where(mask, contact, 0.0), internal))
    coulomb = (pairs.kind == COULOMB) | (pairs.kind == ROUGH)
    cone = np.zeros(pairs.m)
    cone[coulomb] = np.abs(table.x_t[coulomb]) - pairs.friction[coulomb] * table.x_n[coulomb]
    tres = pairs.kind == TRESCA
    cone[tres] = np.abs(table.x_t[tres]) - pairs.limit[tres]
    residual = (_nodal_residual(system, state.u, state.u_def, contact, floor, absK,
                                internal)
                if state.u is not None else 0.0)
    return {
        "nodal residual": residual,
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
             floor: float, contact: np.ndarray | None = None,
             internal: np.ndarray | None = None) -> float:
    """Largest relative imbalance of the nodes ``mask``: force in x, in y and moment
    about their centre, each against the loads and reactions on them in that direction
    (``known``: what the data give, not what the solution computed), at least
    ``floor``; the moment against those forces times the part's size.

    ``internal`` (all DOFs: ``Σ_j |K_ij| |u_def,j| + |f_i| + |f_contact,i|``, the
    internal forces the nodal forces are sums of) bounds the round-off of a resultant:
    a sum of ``n`` nodal forces, each the difference of internal forces, carries about
    ``eps × Σ internal`` of round-off however well the system was solved. An imbalance
    within :data:`BALANCE_ROUND_OFF` times that is measured as round-off (against 1e8
    times it, as :class:`Scales` does for a model whose forces are all round-off): a
    roller held sideways by a soft truss balanced to 4.9e-7 N of 8.6e5 N, 2.3e-9 of the
    1e-4 floor at a/h 30 and more on finer meshes, where its 5,500 nodes' internal
    forces add up to 3.2e11 N (round-off 7e-5 N)."""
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
    if internal is None:
        nx = ny = 0.0
    else:
        eps = np.finfo(float).eps
        nx = 1e8 * BALANCE_ROUND_OFF * eps * float(internal[d[:, 0]].sum())
        ny = 1e8 * BALANCE_ROUND_OFF * eps * float(internal[d[:, 1]].sum())
    sx = max(float(np.abs(kx).sum()), floor, 1e-6 * float(np.abs(cx).sum()), nx)
    sy = max(float(np.abs(ky).sum()), floor, 1e-6 * float(np.abs(cy).sum()), ny)
    sc = 1e-6 * (float(np.abs(cx).sum()) + float(np.abs(cy).sum()))
    sm = max((float(np.abs(kx).sum()) + float(np.abs(ky).sum())) * max(size, 1e-300)
             + float(np.abs(km).sum()), max(floor, sc, nx + ny) * max(size, 1e-300))
    return max(abs(fx.sum()) / sx, abs(fy.sum()) / sy, abs(mz.sum()) / sm)


#: a resultant balances to about this many times ``eps × Σ internal forces`` of its
#: nodes (see :func:`_balance`): what a correct solve in double precision delivers
BALANCE_ROUND_OFF = 10.0
#: the nodal residual counts ``K`` times a rigid motion (zero strain in exact arithmetic)
#: at this fraction of ``|K| |motion|``: its round-off, measured at up to 2e-16 of that
#: (a block 1e12 stiffer than its base, floating on it or pushed into it), then weighs
#: 2e-13, the size of the round-off of every other residual (see :func:`_nodal_residual`)
RIGID_ROUND_OFF = 1e-3
#: a body whose forces are below this fraction of the largest internal force of the
#: model is measured against that: its residual is round-off of the whole model's solve
#: (the middle of three plates, untouched at a stage: 2.5e-7 N, 1.7e-16 of the model's
#: 1.5e9 N), weighed like the rigid motions' round-off
NODAL_FLOOR = 1e-3


def _internal_forces(system: LinearSystem, u_def: np.ndarray,
                     contact: np.ndarray):
    """``(|K|, internal)``: ``|K|`` (sparse) and, for every DOF, ``Σ_j |K_ij| |u_def,j| +
    |f_i| + |f_contact,i|``, the size of the internal forces a nodal force is the sum of
    (``u_def`` the deformation alone, so that a stiff body's rigid motion does not
    count); one product with ``|K|``, shared by the body balances and the nodal
    residual."""
    K = sp.csr_matrix(system.K)
    absK = sp.csr_matrix((np.abs(K.data), K.indices, K.indptr), shape=K.shape)
    return absK, absK @ np.abs(u_def) + np.abs(system.f) + np.abs(contact)


def _nodal_residual(system: LinearSystem, u: np.ndarray, u_def: np.ndarray,
                    contact: np.ndarray, floor: float,
                    absK=None, internal=None) -> float:
    """The nodal equilibrium of every body: the largest ``|K u − f − f_contact|`` on
    its free DOFs (neither supported nor prescribed) relative to its scale, of the
    worst body; translations (N) and rotations (N·m) each in their own scale.

    ``r`` is formed from the reported field ``u`` itself, so an error in how ``u`` was
    put together (a deformation, the floating modes, the fitted prescribed rigid motion)
    shows, and ``contact`` holds the pair forces as the formulation distributes them
    (node to node, mortar and node-to-segment weights on side B). The scale of a body is
    the largest, over its free DOFs, of ``Σ_j |K_ij| |u_def,j| + |f_i| + |f_contact,i|``
    with ``u_def`` the deformation alone (what the internal forces are made of: loads
    1e10 times larger scale it and the residual alike), plus ``RIGID_ROUND_OFF × Σ_j
    |K_ij| |u_j − u_def,j|`` for the rigid motions. ``|K|`` times a stiff body's motion
    is not a force it carries (2e8 times its forces for a block 1e8 stiffer than the
    base it floats on: against it any error would pass), only what bounds the round-off
    of ``K u``: counted at 1e-3, a non-rigid error of a body's motion is seen from 1e-13
    of the motion on (500 times the resolution of the field itself, eps × motion). At
    least ``NODAL_FLOOR`` of the model's largest internal force and ``floor`` (the
    balances' floor). Sparse and vectorised: one product with ``K``, two with ``|K|``
    (0.06–0.12 s at 460k DOFs, about 1 % of the solve)."""
    dm = system.dofs
    n = dm.n_dofs
    free = np.ones(n, bool)
    free[system.fixed] = False
    if absK is None or internal is None:        # (given by checks(): one |K| product)
        absK, internal = _internal_forces(system, u_def, contact)
    # one more entry, zero, for index −1 (a node without that DOF); supported DOFs zero
    r = np.zeros(n + 1)
    r[:n] = np.where(free, np.abs(system.K @ u - system.f - contact), 0.0)
    s_def = np.zeros(n + 1)
    s_def[:n] = np.where(free, internal, 0.0)
    s = s_def.copy()
    s[:n] += RIGID_ROUND_OFF * np.where(free, absK @ np.abs(u - u_def), 0.0)
    nd = dm.node_dofs
    kinds = (slice(0, 2), slice(2, 3))               # translations, rotations
    least = [max(NODAL_FLOOR * float(s_def[nd[:, k]].max(initial=0.0)), floor, 1e-300)
             for k in kinds]
    worst = 0.0
    for b in system.model.bodies:
        body = nd[dm.nodes(b.name)]
        for k, low in zip(kinds, least):
            dofs = body[:, k]
            if dofs.size:
                worst = max(worst, float(r[dofs].max()) / max(float(s[dofs].max()), low))
    return worst
