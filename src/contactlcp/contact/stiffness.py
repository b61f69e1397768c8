"""The basic system, the contact stiffness matrix ``R`` and the load vector ``R_F``
(method.md section 3).

In the basic system every unilateral link of every pair (normal, and tangential where the
pair has friction) is a two-sided link. With the link operator ``B`` (``d = B u``, rows
``n·(u_a − u_b)`` then ``t·(u_a − u_b)``) the basic system is the saddle-point problem

    [ K  Bᵀ ] [  u ]   [ f ]
    [ B  0  ] [ -x ] = [ d ]

so ``x = R d + R_F`` with ``R = -S₂₂`` and ``R_F = -S₂₁ f`` (``S`` its inverse). It is
valid when a body is held only by the links (a block resting on another), where ``K`` is
singular. We factorize that sparse matrix once (prescribed displacements eliminated) and
obtain ``R`` column block by column block from solves with unit dislocations; no inverse
of ``K`` is ever formed.
"""

from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
from threadpoolctl import threadpool_limits
import scipy.sparse.linalg as spla
import scipy.linalg as la

from contactlcp.errors import ModelError
from contactlcp.fem import LinearSystem, describe_motions, rigid_motions
from contactlcp.fem.solve import _components as components
from contactlcp.contact.pairs import Pairs

__all__ = ["BasicSystem", "FloatingModes", "SaddleSolver", "link_operator", "basic_system"]

_BLOCK = 256  # right-hand sides per solve when R is computed


def link_operator(pairs: Pairs, dofmap) -> sp.csr_matrix:
    """Sparse ``B`` (links × DOFs): a normal row per pair, then a tangential row per pair
    with friction (``pairs.tangential``), each ``e·(u_a − u_b)``."""
    nd = dofmap.node_dofs
    tan = pairs.tangential
    dirs = np.concatenate([pairs.normal, pairs.tangent[tan]])
    a = np.concatenate([pairs.node_a, pairs.node_a[tan]])
    b = np.concatenate([pairs.node_b, pairs.node_b[tan]])
    k = np.arange(len(a))
    rows = [k, k]
    cols = [nd[a, 0], nd[a, 1]]
    vals = [dirs[:, 0], dirs[:, 1]]
    has_b = b >= 0
    rows += [k[has_b], k[has_b]]
    cols += [nd[b[has_b], 0], nd[b[has_b], 1]]
    vals += [-dirs[has_b, 0], -dirs[has_b, 1]]
    return sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                         shape=(len(a), dofmap.n_dofs))


class FloatingModes:
    """The rigid motions that the supports leave free, as columns ``T`` over the free
    DOFs, and a set of ``k`` pinned free DOFs that fix them.

    The displacement of the free DOFs is written ``u = E u_k + T r``: a deformation
    ``u_k`` that is zero at the pinned DOFs, plus rigid motions ``r`` (one per free
    mode, in units of length: a rotation is scaled by its part's size). ``K T = 0``
    exactly for the element stiffness, so ``K`` acts on ``u_k`` alone and the equations
    of the modes, ``Tᵀ (f + contact) = 0``, are the balance of every part held only by
    contact written without ``K``. Computed as ``K u`` they would carry the round-off
    of a stiff body's stiffness times its rigid displacement (``eps × E_stiff/E_soft``
    of the load): the reason a stiff block on a soft one lost equilibrium.
    """

    def __init__(self, system: LinearSystem):
        dm = system.dofs
        free = system.free
        pos = np.full(dm.n_dofs, -1)
        pos[free] = np.arange(free.size)
        nd = dm.node_dofs
        cols, rows, vals, pinned = [], [], [], []
        k = 0
        #: (motion, first column, last column + 1) of every part with free modes
        self.parts = []
        for motion in rigid_motions(system):
            self.parts.append((motion, k, k + len(motion.basis)))
            X = dm.coords[motion.nodes]
            scale = max(float(np.ptp(X, axis=0).max()), 1e-300)
            xs, ys = (X - motion.centre).T / scale
            d = nd[motion.nodes]
            has_rot = d[:, 2] >= 0
            block_rows, block = [], []
            for a, b, c in motion.basis:
                parts = [(d[:, 0], a - c * ys), (d[:, 1], b + c * xs),
                         (d[has_rot, 2], np.full(int(has_rot.sum()), c / scale))]
                r = np.concatenate([p[0] for p in parts])
                v = np.concatenate([p[1] for p in parts])
                keep = pos[r] >= 0          # a free mode does not move supported DOFs
                block_rows.append(pos[r[keep]])
                block.append(v[keep])
            # pinned DOFs: where the modes are best determined (pivoted QR of Tᵀ)
            part_rows = np.unique(np.concatenate(block_rows))
            dense = np.zeros((len(block), part_rows.size))
            for j, (r, v) in enumerate(zip(block_rows, block)):
                dense[j, np.searchsorted(part_rows, r)] = v
            _, _, piv = la.qr(dense, mode="economic", pivoting=True)
            pinned.extend(part_rows[piv[:len(block)]])
            for r, v in zip(block_rows, block):
                nz = v != 0.0
                rows.append(r[nz])
                vals.append(v[nz])
                cols.append(np.full(int(nz.sum()), k))
                k += 1
        nf = free.size
        self.k = k
        self.T = sp.csr_matrix((np.concatenate(vals) if vals else np.zeros(0),
                                (np.concatenate(rows) if rows else np.zeros(0, int),
                                 np.concatenate(cols) if cols else np.zeros(0, int))),
                               shape=(nf, k))
        self.pinned = np.sort(np.array(pinned, dtype=int))
        mask = np.ones(nf, bool)
        mask[self.pinned] = False
        #: positions (in the free DOFs) of the deformation unknowns
        self.kept = np.flatnonzero(mask)


class SaddleSolver:
    """The sparse system of a structure with force links, in the floating-mode
    coordinates of :class:`FloatingModes`::

        [ K_kk   0     G_k ] [ u_k ]   [ f_k  ]
        [ 0      0    Tᵀ G ] [  r  ] = [ Tᵀ f ]      K u = f + G x,   H u = d
        [ H_k   H T    0   ] [ −x  ]   [  d   ]

    ``G`` (free DOFs × links) maps link forces to nodal forces on the structure and
    ``H`` (links × free DOFs) gives the links' relative displacements; in the basic
    system both are ``B`` (``G = Bᵀ``). Rows and columns are scaled by the inverse
    square root of the stiffness diagonal (and the links and modes to unit size; Ruiz's
    equilibration where that leaves a tiny pivot), so that bodies of any stiffness
    ratio give pivots of one size, and each solve is
    refined iteratively against the unscaled matrix, whose mode rows hold no ``K``.
    Raises ``RuntimeError`` when the system is singular.
    """

    def __init__(self, K_ff: sp.spmatrix, modes: FloatingModes, G: sp.spmatrix,
                 H: sp.spmatrix):
        kept, T = modes.kept, modes.T
        K_kk = sp.csr_matrix(K_ff)[kept][:, kept]
        G = sp.csr_matrix(G)
        H = sp.csr_matrix(H)
        GT = sp.csr_matrix(T.T @ G)
        HT = sp.csr_matrix(H @ T)
        self.n_u, self.n_r, self.n_x = kept.size, modes.k, H.shape[0]
        self.modes = modes
        A = sp.bmat([[K_kk, None, G[kept]],
                     [None, sp.csr_matrix((modes.k, modes.k)), GT],
                     [H[:, kept], HT, sp.csr_matrix((self.n_x, self.n_x))]], format="csc")
        self.A = A
        for scaling in ("diagonal", "equilibrated"):
            if scaling == "diagonal":
                self.row_scale, self.col_scale = _diagonal_scaling(K_kk, G[kept], H[:, kept],
                                                                   GT, HT)
            else:
                # the fallback when the first gives a tiny pivot: Ruiz's equilibration
                # (a stiff block with a beam floating on it, moduli 1e10 apart, had a
                # pivot ratio of 3e-17 with the diagonal scaling and 7e-9 so); it fills
                # the factors more (1.3e7 against 1.1e7 nonzeros at 250 pairs)
                r, c = _equilibrate(A)
                m0, m1 = self.n_u, self.n_u + self.n_r
                r[m0:m1] *= 1e-2
                c[m0:m1] *= 1e-2
                self.row_scale, self.col_scale = r, c
            As = sp.csc_matrix(sp.diags(self.row_scale) @ A @ sp.diags(self.col_scale))
            with np.errstate(all="ignore"):
                # minimum degree on A + Aᵀ (the pattern is symmetric): half the fill of
                # COLAMD for the basic system (3.3e6 against 6.6e6 nonzeros at 1000 pairs)
                self.lu = spla.splu(As, permc_spec="MMD_AT_PLUS_A")
            piv = np.abs(self.lu.U.diagonal())
            if np.all(np.isfinite(piv)) and piv.size and piv.min() > 1e-13 * piv.max():
                return
        raise RuntimeError("singular")

    def solve(self, rhs: np.ndarray, refine: int = 2) -> np.ndarray:
        """``A⁻¹ rhs`` (one or several right-hand sides as columns), refined."""
        rs = self.row_scale if rhs.ndim == 1 else self.row_scale[:, None]
        cs = self.col_scale if rhs.ndim == 1 else self.col_scale[:, None]
        sol = cs * self.lu.solve(rs * rhs)
        for _ in range(refine):
            res = rhs - self.A @ sol
            sol = sol + cs * self.lu.solve(rs * res)
        return sol

    def rhs(self, f_free: np.ndarray | None, d: np.ndarray,
            f_modes: np.ndarray | None = None) -> np.ndarray:
        """Right-hand side for nodal forces ``f_free`` (free DOFs) and dislocations
        ``d``; ``f_modes`` replaces ``Tᵀ f_free`` (the load on the modes)."""
        if f_free is None:
            top = np.zeros(self.n_u + self.n_r)
        else:
            fm = self.modes.T.T @ f_free if f_modes is None else f_modes
            top = np.concatenate([f_free[self.modes.kept], fm])
        return np.concatenate([top, d])

    def split(self, sol: np.ndarray, nf: int):
        """``(deformation_free, rigid_free, x)`` from a solution vector: the free DOFs'
        displacement is their sum."""
        u = np.zeros(nf)
        u[self.modes.kept] = sol[:self.n_u]
        rigid = self.modes.T @ sol[self.n_u:self.n_u + self.n_r]
        return u, rigid, -sol[self.n_u + self.n_r:]


def prescribed_rigid_motion(system: LinearSystem) -> np.ndarray:
    """The rigid motion (all DOFs) of each connected part that best fits its prescribed
    displacements (least squares over its supported DOFs; zero on parts with none)."""
    dm = system.dofs
    out = np.zeros(dm.n_dofs)
    if not system.fixed.size or not np.any(system.values):
        return out
    value = np.zeros(dm.n_dofs)
    value[system.fixed] = system.values
    is_fixed = np.zeros(dm.n_dofs, bool)
    is_fixed[system.fixed] = True
    label = components(system)
    nd = dm.node_dofs
    for part in range(label.max() + 1):
        nodes = np.flatnonzero(label == part)
        d = nd[nodes]
        X = dm.coords[nodes]
        c = X.mean(axis=0)
        x, y = (X - c).T
        rows, rhs = [], []
        for k, coef in ((0, lambda i: [1.0, 0.0, -y[i]]), (1, lambda i: [0.0, 1.0, x[i]]),
                        (2, lambda i: [0.0, 0.0, 1.0])):
            dofs = d[:, k]
            sel = np.flatnonzero((dofs >= 0) & is_fixed[np.maximum(dofs, 0)])
            rows += [coef(i) for i in sel]
            rhs += list(value[dofs[sel]])
        if not rows or not np.any(rhs):
            continue
        abc = np.linalg.lstsq(np.array(rows), np.array(rhs), rcond=None)[0]
        a, b, th = abc
        out[d[:, 0]] = a - th * y
        out[d[:, 1]] = b + th * x
        rot = d[:, 2] >= 0
        out[d[rot, 2]] = th
    return out


def _diagonal_scaling(K_kk, G_k, H_k, GT, HT):
    """Row and column scales of the saddle matrix: ``1/√K_ii`` on the deformation DOFs,
    then the links to unit size (by their deformation entries; by the modes only where
    a link touches no deformation DOF), then the modes to a hundredth of unit size:
    their rows and columns touch every link of their part, and at full size partial
    pivoting takes them early and fills the factors (2.3e6 against 1.1e6 nonzeros at
    250 pairs; 0.8e6 without the modes)."""
    diag = np.abs(K_kk.diagonal())
    du = 1.0 / np.sqrt(np.where(diag > 0, diag, 1.0))
    Hs = sp.csr_matrix(H_k @ sp.diags(du))
    Gs = sp.csc_matrix(sp.diags(du) @ G_k)
    hs, gs = _absmax(Hs, 1), _absmax(Gs, 0)
    dx_row = _inv_max(np.where(hs > 0, hs, _absmax(HT, 1)))
    dx_col = _inv_max(np.where(gs > 0, gs, _absmax(GT, 0)))
    dr_row = 1e-2 * _inv_max(_absmax(sp.diags(dx_col) @ GT.T, 0))
    dr_col = 1e-2 * _inv_max(_absmax(sp.diags(dx_row) @ HT, 0))
    return np.concatenate([du, dr_row, dx_row]), np.concatenate([du, dr_col, dx_col])


def _equilibrate(A: sp.spmatrix, sweeps: int = 12) -> tuple[np.ndarray, np.ndarray]:
    """Row and column scales ``r, c`` that make ``diag(r) A diag(c)`` have a largest
    entry of about 1 in every row and column (Ruiz's iteration), as powers of two."""
    r, c = np.ones(A.shape[0]), np.ones(A.shape[1])
    A = sp.csr_matrix(abs(A))
    for _ in range(sweeps):
        M = sp.diags(r) @ A @ sp.diags(c)
        rm, cm = _absmax(M, 1), _absmax(M, 0)
        r /= np.sqrt(np.where(rm > 0, rm, 1.0))
        c /= np.sqrt(np.where(cm > 0, cm, 1.0))
    return 2.0 ** np.round(np.log2(r)), 2.0 ** np.round(np.log2(c))


def _absmax(M: sp.spmatrix, axis: int) -> np.ndarray:
    """Largest absolute entry of each column (``axis=0``) or row (``axis=1``)."""
    n = M.shape[1 - axis]
    if M.shape[axis] == 0 or n == 0:
        return np.zeros(n)
    return abs(sp.csr_matrix(M)).max(axis=axis).toarray().ravel()


def _inv_max(*parts: np.ndarray) -> np.ndarray:
    """``1 / max`` of the arrays, element by element (1 where the maximum is zero)."""
    m = np.max(np.vstack(parts), axis=0) if len(parts) > 1 else parts[0]
    return 1.0 / np.where(m > 0, m, 1.0)


@dataclass
class BasicSystem:
    """The factorized basic system of a contact model.

    ``R`` (links × links) [N/m] and ``R_F`` (links) [N]; links are ordered as in
    :func:`link_operator`. :meth:`response` gives the displacement field and link forces
    for given dislocations.
    """

    system: LinearSystem
    pairs: Pairs
    B: sp.csr_matrix
    R: np.ndarray
    R_F: np.ndarray
    modes: FloatingModes = field(repr=False)
    _solver: SaddleSolver = field(repr=False)
    _rhs_u: np.ndarray = field(repr=False)
    _d_fixed: np.ndarray = field(repr=False)
    #: the rigid motion of each supported part that fits its prescribed displacements
    #: (all DOFs), and the prescribed values less it: the solve is for the rest
    _shift: np.ndarray = field(repr=False, default=None)
    _values: np.ndarray = field(repr=False, default=None)

    def _assemble_u(self, def_free, rigid_free, load: bool):
        """``(u, u_def)``: all DOFs, and the deformation alone (no rigid motion: neither
        the parts' floating modes nor the fitted prescribed motion), each computed
        without subtracting one large number from another."""
        s = self.system
        u_def = np.zeros(s.dofs.n_dofs)
        if load:
            u_def[s.fixed] = self._values
        u_def[s.free] = def_free
        u = u_def.copy()
        u[s.free] += rigid_free
        if load:
            u += self._shift
        return u, u_def

    @property
    def n_links(self) -> int:
        return self.B.shape[0]

    def response(self, d: np.ndarray, load: bool = True) -> tuple[np.ndarray, np.ndarray]:
        """Nodal displacements ``u`` (all DOFs) and link forces ``x`` of the basic system
        with dislocations ``d`` imposed (with the external loads when ``load``)."""
        u, _, x = self.response_parts(d, load)
        return u, x

    def scheme_response(self, active: np.ndarray, d: np.ndarray,
                        follower: np.ndarray | None = None, known: np.ndarray | None = None):
        """``(u, u_def, x)`` of the working scheme in which only the links ``active``
        (a boolean mask over the links) are held, with dislocations ``d`` on them and
        the external loads; the other links carry no force, or a known one. None when
        that scheme is singular (a part it leaves free).

        ``follower`` (links; 0 where unused) puts, on the tangential link of a slipping
        pair, the force ``follower × x_n`` of its normal link (Coulomb: ``x_t = ∓f x_n``)
        instead of holding it; ``known`` (links) are forces of links that are not held
        (a slipping Tresca pair: ``∓r``).

        This is the final state of the LCP solved again in the finite-element space: a
        pair that stays open has no link, instead of one dislocated by ``z_n − g0`` (a
        difference that loses the digits of the gap: with gaps far larger than the
        elastic displacements, ``R (z_n − g0)`` is round-off of ``R g0``), and a pair
        that slips is on its friction limit exactly."""
        s = self.system
        m = self.pairs.m
        tan = self.pairs.tangential
        Bf = self.B[:, s.free]
        H = Bf[active]
        G = H
        if follower is not None and np.any(follower):
            # the normal link of a slipping pair also carries its tangential force
            rows = np.flatnonzero(follower)                 # tangential links
            normal = tan[rows - m]                          # their normal links
            pos = np.full(self.n_links, -1)
            pos[np.flatnonzero(active)] = np.arange(int(active.sum()))
            extra = sp.csr_matrix((follower[rows], (pos[normal], rows)),
                                  shape=(H.shape[0], self.n_links)) @ Bf
            G = H + extra
        f_free = self._rhs_u
        if known is not None and np.any(known):
            f_free = f_free + Bf.T @ known
        try:
            solver = SaddleSolver(s.K[s.free][:, s.free], self.modes, G.T, H)
        except RuntimeError:
            return None
        f_all = s.f[s.free] + (Bf.T @ known if known is not None else 0.0)
        rhs = solver.rhs(f_free, d[active] - self._d_fixed[active], self.modes.T.T @ f_all)
        uf, rigid_f, xa = solver.split(solver.solve(rhs), s.free.size)
        if not (np.all(np.isfinite(uf)) and np.all(np.isfinite(xa))):
            return None
        u, u_def = self._assemble_u(uf, rigid_f, True)
        x = np.zeros(self.n_links) if known is None else known.copy()
        x[active] = xa
        if follower is not None and np.any(follower):
            rows = np.flatnonzero(follower)
            x[rows] = follower[rows] * x[tan[rows - m]]
        return u, u_def, x

    def response_parts(self, d: np.ndarray, load: bool = True):
        """``(u, u_def, x)``: as :meth:`response`, with the deformation alone (``u`` less
        every rigid motion: the floating modes and the fitted prescribed motion), for
        ``K u`` without the round-off of ``K`` times a rigid motion."""
        s = self.system
        rhs = self._solver.rhs(self._rhs_u if load else None,
                               d - (self._d_fixed if load else 0.0),
                               self.modes.T.T @ s.f[s.free] if load else None)
        uf, rigid_f, x = self._solver.split(self._solver.solve(rhs), s.free.size)
        u, u_def = self._assemble_u(uf, rigid_f, load)
        return u, u_def, x


def _free_with_links(system: LinearSystem, B: sp.csr_matrix, motion) -> np.ndarray:
    """The rigid motions of a part (rows ``(a, b, c)``) that no contact link restrains."""
    dm = system.dofs
    nodes = motion.nodes
    X = dm.coords[nodes]
    scale = max(float(np.ptp(X, axis=0).max()), 1e-300) if len(X) > 1 else 1.0
    xs, ys = (X - motion.centre).T / scale
    nd = dm.node_dofs[nodes]
    U = np.zeros((dm.n_dofs, len(motion.basis)))
    for k, (a, b, c) in enumerate(motion.basis):
        U[nd[:, 0], k] = a - c * ys
        U[nd[:, 1], k] = b + c * xs
    D = B @ U
    if not D.size or not np.abs(D).max() > 0:
        return motion.basis
    _, s, vt = np.linalg.svd(D)
    rank = int((s > 1e-10 * s[0]).sum())
    return vt[rank:] @ motion.basis


def _saddle_failure(system: LinearSystem, pairs: Pairs, B) -> str:
    """Why the basic system is singular, in words."""
    modes = FloatingModes(system)
    if modes.k:
        # the combinations of the parts' free rigid motions that no contact link
        # restrains: parts held only by each other (no support anywhere) move together
        BT = (B[:, system.free] @ modes.T).toarray() if B.shape[0] else np.zeros((0, modes.k))
        if BT.size and np.abs(BT).max() > 0:
            _, sv, vt = np.linalg.svd(BT)
            rank = int((sv > 1e-10 * sv[0]).sum())
            null = vt[rank:]
        else:
            null = np.eye(modes.k)
        if len(null):
            who, words = [], None
            for motion, c0, c1 in modes.parts:
                part = null[:, c0:c1] @ motion.basis        # each null vector's motion
                if np.abs(part).max() <= 1e-8:
                    continue
                who += list(motion.bodies)
                if words is None:
                    u, sv2, vt2 = np.linalg.svd(part, full_matrices=False)
                    span = vt2[:int((sv2 > 1e-8 * sv2[0]).sum())]
                    X = system.dofs.coords[motion.nodes]
                    scale = max(float(np.ptp(X, axis=0).max()), 1e-300)
                    words = ", ".join(describe_motions(span, motion.centre, scale))
            names = ("body " if len(who) == 1 else "bodies ") + ", ".join(repr(b) for b in who)
            move = "can move" if len(who) == 1 else "can move together"
            if not system.fixed.size and not np.any(pairs.node_b < 0):
                return (f"the system is a mechanism: the model has no support at all and no "
                        f"rigid base, so {names} {move} freely ({words}). Add supports "
                        "([[supports]], e.g. the base of the lowest body fixed in u and v)")
            return (f"the system is a mechanism: {names} {move} freely ({words}) even "
                    "with every contact link closed. Add supports that hold it, or friction "
                    "on its contact (a frictionless contact has no tangential link)")
    Bf = B[:, system.free]
    empty = np.flatnonzero(np.asarray(abs(Bf).sum(axis=1)).ravel() == 0)
    if empty.size:
        i = int(empty[0])
        p = i if i < pairs.m else int(pairs.tangential[i - pairs.m])
        return (f"the link of {pairs.describe(p)} joins two fixed points (both nodes are "
                "supported in its direction); remove the support or the pair")
    diag = np.abs(system.K.diagonal())
    if diag.size and not np.all(np.isfinite(diag)) or (diag.size and diag.max() < 1e-200):
        return ("the stiffness matrix is not usable (its entries are not finite or "
                f"vanish: largest diagonal {diag.max():.3g}); check Young's moduli, "
                "thicknesses and areas")
    return ("the basic system (every contact link closed) is singular although every "
            "body is held by supports or links: two links act on the same motion, or the "
            "model has an internal mechanism; check duplicated pairs, normals and hinges")


def basic_system(system: LinearSystem, pairs: Pairs) -> BasicSystem:
    """Factorize the basic system and compute ``R`` and ``R_F``."""
    dofmap = system.dofs
    B = link_operator(pairs, dofmap)
    free, fixed = system.free, system.fixed
    K = system.K
    Kff = K[free][:, free]
    Bf = B[:, free]
    # prescribed displacements: the rigid motion of each part that fits them is taken
    # out (K times it is zero), so that K meets only what is left of them. A stiff
    # block pushed by a prescribed translation otherwise gives K_stiff × u round-off in
    # every force (2e-5 of the reactions at a modulus ratio of 1e10)
    shift = prescribed_rigid_motion(system)
    values = system.values - shift[fixed]
    # the load on the free DOFs; for the modes only f itself counts, since
    # Tᵀ K_free,fixed = 0 (a free mode does not strain the supported DOFs)
    rhs_u = system.f[free] - K[free][:, fixed] @ values
    # dislocation caused by the prescribed displacements (and their rigid part)
    d_fixed = B[:, fixed] @ values + B @ shift
    nl = B.shape[0]
    modes = FloatingModes(system)
    try:
        solver = SaddleSolver(Kff, modes, Bf.T, Bf)
    except RuntimeError:
        raise ModelError(_saddle_failure(system, pairs, B)) from None
    nf = free.size
    nu_r = solver.n_u + solver.n_r
    # R: link forces of unit dislocations, in blocks of right-hand sides. The blocks
    # are independent and SuperLU's solve releases the GIL, so they run on all cores,
    # each with one BLAS thread (measured at 1001 pairs on two cores: 9.0 s serial,
    # 4.7 s so; this is the dominant cost for large interfaces)
    R = np.empty((nl, nl))

    def column_block(j0: int) -> None:
        j1 = min(j0 + _BLOCK, nl)
        E = np.zeros((nu_r + nl, j1 - j0))
        E[nu_r + np.arange(j0, j1), np.arange(j1 - j0)] = 1.0
        R[:, j0:j1] = -solver.solve(E, refine=0)[nu_r:]

    starts = range(0, nl, _BLOCK)
    workers = min(len(starts), os.cpu_count() or 1, 8)
    if workers > 1:
        with threadpool_limits(limits=1, user_api="blas"), ThreadPoolExecutor(workers) as pool:
            list(pool.map(column_block, starts))
    else:
        for j0 in starts:
            column_block(j0)
    R = 0.5 * (R + R.T)  # symmetric in exact arithmetic
    rhs_f = solver.rhs(rhs_u, -d_fixed, modes.T.T @ system.f[free])
    R_F = solver.split(solver.solve(rhs_f), nf)[2]
    if not (np.all(np.isfinite(R)) and np.all(np.isfinite(R_F))):
        raise ModelError(_saddle_failure(system, pairs, B))
    return BasicSystem(system, pairs, B, R, R_F, modes, solver, rhs_u, d_fixed, shift, values)
