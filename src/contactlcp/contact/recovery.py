"""From the LCP solution back to mechanics (method.md section 6): forces and pair states.

``z`` → dislocations ``d`` → link forces ``x = R d + R_F`` → the displacement field of
the basic system with ``d`` imposed (the final working scheme) → gaps, slips, states,
stresses, reactions. Signs: ``x_n > 0`` compression, ``x_t`` the tangential force on A
along ``t``, gap ``> 0`` open, slip of A relative to B along ``t``.

The checks each result carries are in :mod:`contactlcp.contact.checks`, the step history
in words in :mod:`contactlcp.contact.events`, the reading of a ray in
:mod:`contactlcp.contact.mechanism`; their names are importable from here as well.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from contactlcp.contact.checks import CheckInput, Scales, checks as _all_checks
from contactlcp.contact.formulation import ContactLCP
from contactlcp.contact.pairs import COULOMB, FRICTIONLESS, ROUGH, TRESCA, Pairs
from contactlcp.contact.stiffness import BasicSystem
# the checks, the events and the mechanism lived here before they had modules of their
# own: their names are still importable from here
from contactlcp.contact.checks import _balance, _complementarity, _joined_groups  # noqa: F401
from contactlcp.contact.events import _LEAVE, Event, EventKind, events  # noqa: F401
from contactlcp.contact.mechanism import Mechanism, mechanism  # noqa: F401

__all__ = ["PairTable", "recover", "Event", "EventKind", "events", "Mechanism", "mechanism"]

OPEN, STICK, SLIP, CLOSED = "open", "stick", "slip", "closed"
#: the limits of the tension and penetration checks (analysis.CHECK_LIMITS), below which
#: a reported force or gap is round-off
TENSION_LIMIT, PENETRATION_LIMIT = 1e-8, 1e-9


@dataclass
class PairTable:
    """Per-pair results (arrays of length m; units N, m, Pa).

    ``x_n`` normal force (> 0 compression), ``x_t`` tangential force on A along ``t``,
    ``gap`` (> 0 open), ``slip`` of A relative to B along ``t``, ``state`` open / stick /
    slip / closed (a frictionless pair in contact), ``direction`` of the slip (+1 along +t, −1 along −t, 0), ``sigma_n`` and
    ``tau`` contact stresses (force / (tributary length × thickness); NaN at a pair
    without tributary length, e.g. a single-node side of a continuum), ``limit`` the
    friction limit force (f x_n or the Tresca limit; 0 for frictionless pairs; a rough
    pair has f = 1e4). ``since_reference`` the slip since the pair's slip reference
    (``δ·t`` less the reference; equal to ``slip`` when no reference is given): the state,
    the direction and the complementarity check read this one, ``slip`` is what is
    reported (by default ``δ·t``, the slip from the unloaded state).
    """

    x_n: np.ndarray
    x_t: np.ndarray
    gap: np.ndarray
    slip: np.ndarray
    state: np.ndarray
    direction: np.ndarray
    sigma_n: np.ndarray
    tau: np.ndarray
    limit: np.ndarray
    since_reference: np.ndarray | None = None
    #: the scales the checks measured this table against (:class:`Scales`: the applied
    #: loads and reactions, the largest displacement); 0 when unknown
    force_scale: float = 0.0
    displacement_scale: float = 0.0
    #: the pairs whose friction limit is a given force (Tresca), open or closed; None
    #: when unknown (then a limit below the reported zeros counts as none)
    given_limit: np.ndarray | None = None
    #: the rigid motions the closed pairs leave undetermined (a disk on one contact point
    #: can roll about it at no cost), one ``(bodies, motion)`` each, e.g.
    #: ``(("disk",), "rotation about (0, 0)")``: the displacements are given with the
    #: least such motion (:func:`least_free_motion`)
    free_motions: tuple = ()

    def __post_init__(self):
        if self.since_reference is None:
            self.since_reference = np.array(self.slip, dtype=float)   # no reference

    def counts(self) -> dict[str, int]:
        """Pairs per state: ``open``, ``stick``, ``slip``, and ``closed`` (frictionless
        pairs in contact: they neither stick nor slip) where there are any."""
        out = {s: int(np.sum(self.state == s)) for s in (OPEN, STICK, SLIP)}
        closed = int(np.sum(self.state == CLOSED))
        if closed:
            out[CLOSED] = closed
        return out

    def reported(self) -> "PairTable":
        """This table as it is reported: round-off below what the checks resolve written
        as zero, where the state says what the value is. An open pair carries nothing
        (but a Tresca pair's shear): its forces within ``1e-8`` of the force scale (the
        limit of the tension check) are 0, not ``-1.4e-8``; a pair in contact has no gap: its gap within ``1e-9`` of
        the displacement scale (the limit of the penetration check) is 0, not
        ``-8.5e-22``; slips within that are 0. Forces of pairs in contact are kept as
        they are (small ones balance small loads)."""
        f_floor = TENSION_LIMIT * self.force_scale
        d_floor = PENETRATION_LIMIT * self.displacement_scale
        opened = self.state == OPEN

        def floor(v, eps, where):
            v = np.array(v, dtype=float)
            v[where & (np.abs(v) <= eps)] = 0.0
            return v

        everywhere = np.ones(len(self.x_n), bool)
        # an open pair carries no normal force, and no tangential one unless it has a
        # friction limit of its own (Tresca: the limit holds open or closed, however
        # small: 9e-4 N on a light block whose base weighs 5e5 N is its shear, not
        # round-off of the base's forces)
        no_limit = opened & (np.abs(self.limit) <= f_floor)
        if self.given_limit is not None:
            no_limit &= ~np.asarray(self.given_limit, bool)
        x_n, x_t = floor(self.x_n, f_floor, opened), floor(self.x_t, f_floor, no_limit)
        sigma_n = np.where((x_n == 0.0) & ~np.isnan(self.sigma_n), 0.0, self.sigma_n)
        tau = np.where((x_t == 0.0) & ~np.isnan(self.tau), 0.0, self.tau)
        return replace(self, x_n=x_n, x_t=x_t, gap=floor(self.gap, d_floor, ~opened),
                       slip=floor(self.slip, d_floor, everywhere), sigma_n=sigma_n, tau=tau,
                       limit=floor(self.limit, f_floor, no_limit),
                       since_reference=floor(self.since_reference, d_floor, everywhere))


#: the checks of a model without contact pairs (a linear model)
LINEAR_CHECKS = ("nodal residual", "equilibrium", "body equilibrium")


def least_free_motion(basic: BasicSystem, held: np.ndarray, u: np.ndarray,
                      gap: np.ndarray) -> tuple[np.ndarray, tuple]:
    """``(u, motions)``: the displacement ``u`` (all DOFs) with the rigid motions that the
    ``held`` links (a mask over the links: the closed pairs' normal and tangential links)
    leave undetermined set to the least displacement, and the words for them.

    A part held by its supports against none of its rigid motions and by its closed
    pairs against only some (a disk on one contact point, a roller on a line of pairs
    that meets one point) can move along the others at no cost: no force and no closed
    gap changes. The LCP's forces are the answer; its displacements carry an arbitrary
    multiple of such a motion (a disk on a flat showed a rolling rotation of 8.8e-3 rad
    under a load through its contact). The motion ``T N β`` (``N`` the null space of the
    held links' ``V = B T``) is taken with ``β`` minimising ``|u + T N β|`` over the free
    DOFs (for a symmetric body and load: the symmetric answer), and shortened where it
    would close an open gap (``gap`` of every pair, before). ``motions`` is one
    ``(bodies, words)`` per part that has such a motion, as
    :func:`contactlcp.fem.describe_motions` says them ("rotation about (x, y)")."""
    modes = basic.modes
    if modes.k == 0:
        return u, ()
    V = basic._links_in_modes()
    VA = V[np.asarray(held, bool)]
    if VA.shape[0]:
        _, sv, vt = np.linalg.svd(VA, full_matrices=True)
        rank = int((sv > 1e-9 * max(float(sv[0]) if sv.size else 0.0, 1e-300)).sum())
        N = vt[rank:].T
    else:
        N = np.eye(modes.k)
    if N.shape[1] == 0:
        return u, ()
    s = basic.system
    TN = modes.T @ N                                     # free DOFs × free motions
    beta = np.linalg.lstsq(TN, -u[s.free], rcond=None)[0]
    m = basic.pairs.m
    dgap = (V @ (N @ beta))[:m]                          # the gaps' change (link rows n·δ)
    step = 1.0
    closing = (dgap < 0) & ~np.asarray(held, bool)[:m]   # held gaps move by round-off
    if np.any(closing):
        room = np.maximum(gap[closing], 0.0) / -dgap[closing]
        step = float(min(1.0, room.min()))
    out = u.copy()
    out[s.free] += TN @ (step * beta)
    words = []
    for motion, k0, k1 in modes.parts:
        block = N[k0:k1]
        if not np.any(np.abs(block) > 1e-12):
            continue
        rows = np.linalg.svd(block.T @ np.asarray(motion.basis), full_matrices=False)[2]
        rows = rows[:np.linalg.matrix_rank(block)]
        X = s.dofs.coords[motion.nodes]
        scale = max(float(np.ptp(X, axis=0).max()), 1e-300)
        from contactlcp.fem import describe_motions
        words.append((tuple(motion.bodies), ", ".join(
            describe_motions(rows, np.asarray(motion.centre), scale))))
    return out, tuple(words)


def _relative_motion(pairs: Pairs, dofmap, u: np.ndarray) -> np.ndarray:
    """``δ = u_a − u_b`` (m, 2) of every pair from nodal displacements (``u_b`` the
    weighted B point of a mortar or node-to-segment pair)."""
    nd = dofmap.node_dofs
    ua = u[nd[pairs.node_a][:, :2]]
    bn, bw = pairs.b_side()
    ub = np.zeros_like(ua)
    for j in range(bn.shape[1]):
        has_b = bn[:, j] >= 0
        ub[has_b] += bw[has_b, j, None] * u[nd[bn[has_b, j]][:, :2]]
    return ua - ub


def _pair_force_vector(pairs: Pairs, dofmap, fn: np.ndarray, ft: np.ndarray,
                       which: np.ndarray) -> np.ndarray:
    """Nodal force vector of the contact forces of the pairs ``which`` on the structure
    (on A: ``x_n n + x_t t``; on B the opposite, shared by the B nodes' weights)."""
    v = np.zeros(dofmap.n_dofs)
    force = fn[:, None] * pairs.normal + ft[:, None] * pairs.tangent
    nd = dofmap.node_dofs
    idx = np.flatnonzero(which)
    np.add.at(v, nd[pairs.node_a[idx], 0], force[idx, 0])
    np.add.at(v, nd[pairs.node_a[idx], 1], force[idx, 1])
    bn, bw = pairs.b_side()
    for j in range(bn.shape[1]):
        b, w = bn[idx, j], bw[idx, j]
        inb = b >= 0
        np.add.at(v, nd[b[inb], 0], -w[inb] * force[idx[inb], 0])
        np.add.at(v, nd[b[inb], 1], -w[inb] * force[idx[inb], 1])
    return v


def recover(basic: BasicSystem, lcp: ContactLCP, z: np.ndarray, residual: float, *,
            d: np.ndarray | None = None, slip_reference: np.ndarray | None = None,
            slip_total: np.ndarray | None = None):
    """Pair table, displacements, support reactions and checks for an LCP solution ``z``.

    Returns ``(table, u, reactions, checks)``. The checks are independent recomputations:
    the gaps from the displacement field (not from ``z``), equilibrium of every body and
    of the whole model from the stiffness matrix, the friction cone from the forces.

    A load history passes what one LCP does not know (the defaults read the LCP alone,
    slip measured from the unloaded state):

    ``d`` the link dislocations (m + m_t, the links' order: every pair's normal link,
    then the tangential links of ``pairs.tangential``; m); default
    ``lcp.dislocations(z)``. Which pairs are closed is still read from ``z``, and the
    gaps are checked against ``z_n``.

    ``slip_reference`` (m,) the tangential dislocation at each pair's slip reference
    (m); default zeros. A pair slips when its slip *since the reference*
    (``d_t − slip_reference``) is not zero: that decides the friction force of a
    slipping pair, the pair's state and direction, and the complementarity check (a
    pair that slipped, then stuck again, has a total slip and a friction reserve).

    ``slip_total`` (m,) the slip to report as ``table.slip`` (m); default ``δ·t`` from
    the displacement field.
    """
    pairs = basic.pairs
    system = basic.system
    dofmap = system.dofs
    m, tan = pairs.m, pairs.tangential
    if d is None:
        d = lcp.dislocations(z)
    reference = np.zeros(m) if slip_reference is None else np.asarray(slip_reference, float)
    x_lcp = basic.R @ d + basic.R_F
    # the final working scheme solved in the finite-element space: open pairs have no
    # link (their force is zero exactly), closed ones hold their gap at zero and their
    # slip at the LCP's value; the LCP's own forces are kept for comparison
    zs = 1e-12 * max(float(np.abs(z).max(initial=0.0)), float(pairs.g0.max(initial=0.0)),
                     1e-300)
    closed = z[:m] <= zs
    active = np.concatenate([closed, closed[tan] | (pairs.kind[tan] == TRESCA)])
    # a pair that slips is on its limit: x_t = −sign(slip) f x_n (Coulomb, rough) or
    # −sign(slip) r (Tresca), a force, not a held slip
    mt = tan.size
    dt = d[m:] - reference[tan]         # the slip since the reference
    slipping = active[m:] & (np.abs(dt) > zs)
    kind_t = pairs.kind[tan]
    coulomb_t = (kind_t == COULOMB) | (kind_t == ROUGH)
    follower = np.zeros(m + mt)
    known = np.zeros(m + mt)
    sign = -np.sign(dt)
    follower[m:] = np.where(slipping & coulomb_t, sign * pairs.friction[tan], 0.0)
    known[m:] = np.where(slipping & (kind_t == TRESCA), sign * pairs.limit[tan], 0.0)
    on_limit = active.copy()
    on_limit[m:] &= ~slipping
    scheme = basic.scheme_response(on_limit, d, follower, known)
    if scheme is None:       # sliding undetermined (a body that slides on every pair)
        scheme = basic.scheme_response(active, d)
    if scheme is None:       # a part the scheme leaves free: the basic system's field
        u, u_def, x_field = basic.response_parts(d)
        x = x_lcp
    else:
        u, u_def, x = scheme
        x_field = x_lcp
    delta = _relative_motion(pairs, dofmap, u)
    gap = pairs.g0 + np.einsum("ij,ij->i", delta, pairs.normal)
    u, free_motions = least_free_motion(basic, active, u, gap)
    if free_motions:
        delta = _relative_motion(pairs, dofmap, u)
        gap = pairs.g0 + np.einsum("ij,ij->i", delta, pairs.normal)
    slip = np.einsum("ij,ij->i", delta, pairs.tangent)
    since = slip - reference
    if slip_total is not None:
        slip = np.asarray(slip_total, float).copy()
    x_n = x[:m].copy()
    x_t = np.zeros(m)
    x_t[tan] = x[m:]
    coulomb = (pairs.kind == COULOMB) | (pairs.kind == ROUGH)   # rough: f = 1e4
    limit = pairs.limit.copy()
    limit[coulomb] = pairs.friction[coulomb] * np.maximum(x_n[coulomb], 0.0)
    limit[pairs.kind == FRICTIONLESS] = 0.0

    # reactions at supports: K u − f − (contact forces on the structure), with K acting
    # on the deformation alone (K times a rigid motion is zero; in floating point it is
    # round-off of a stiff body's stiffness times the motion)
    contact = _pair_force_vector(pairs, dofmap, x_n, x_t, np.ones(m, bool))
    r_all = system.K @ u_def - system.f - contact
    reactions = np.zeros(dofmap.n_dofs)
    reactions[system.fixed] = r_all[system.fixed]
    scales = Scales.of(system, reactions, u, u_def, pairs)
    fscale, dscale = scales.force, scales.displacement
    # open: separated, or touching without any normal force (the pair carries nothing)
    is_open = (gap / dscale > x_n / fscale) | (x_n <= 1e-12 * fscale)
    reserve = np.full(m, np.inf)
    reserve[tan] = limit[tan] - np.abs(x_t[tan])
    # a pair slips when its slip since the reference outweighs its friction reserve. A
    # pair held at its reference is there up to the round-off of the field's δ·t less
    # the reference (~1e-16 of it; a pair that slipped and stuck again sits on its
    # limit, where that round-off alone would decide): below 1e-9 of the reference the
    # slip since it is none (no reference, no floor: 0 > 0 is false anyway)
    moved = np.abs(since) > 1e-9 * np.abs(reference)
    sliding = moved & (np.abs(since) / dscale > np.maximum(reserve, 0.0) / fscale)
    frictionless = pairs.kind == FRICTIONLESS
    sliding[frictionless] = moved[frictionless] & (np.abs(since[frictionless]) / dscale > 1e-9)
    state = np.where(is_open, OPEN, np.where(sliding, SLIP, STICK)).astype(object)
    # a frictionless pair in contact carries no tangential force: it is closed, it does
    # not stick (its tangential motion is free and is not reported as slip either)
    state[frictionless & ~is_open] = CLOSED
    direction = np.where(state == SLIP, np.sign(since), 0.0).astype(int)
    area = pairs.length * pairs.thickness
    with np.errstate(divide="ignore", invalid="ignore"):  # a point support has no area
        sigma_n = np.where(area > 0, x_n / area, np.nan)
        tau = np.where(area > 0, x_t / area, np.nan)
    table = PairTable(x_n=x_n, x_t=x_t, gap=gap, slip=slip, state=state, direction=direction,
                      sigma_n=sigma_n, tau=tau, limit=limit, since_reference=since,
                      force_scale=fscale, displacement_scale=dscale,
                      given_limit=pairs.kind == TRESCA, free_motions=free_motions)

    checks = _all_checks(CheckInput(system, pairs, table, reactions, contact, x, x_field,
                                    z[:m], scales, u, u_def))
    if m == 0:                 # a linear model: the checks of contact have nothing to check
        checks = {k: v for k, v in checks.items() if k in LINEAR_CHECKS}
    return table, u, reactions, checks

