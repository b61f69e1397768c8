"""The sparse saddle-point systems of a structure with force links (method.md §3), in
coordinates that keep their accuracy at any stiffness ratio.

:class:`FloatingModes` writes the displacement of every part that the supports leave
free as a deformation plus rigid motions of its own; :class:`SaddleSolver` factorizes

    [ K_kk   0     G_k ] [ u_k ]   [ f_k  ]
    [ 0      0    Tᵀ G ] [  r  ] = [ Tᵀ f ]      K u = f + G x,   H u = d
    [ H_k   H T    0   ] [ −x  ]   [  d   ]

scaled so that bodies of any stiffness give pivots of one size;
:func:`prescribed_rigid_motion` is the rigid motion that prescribed displacements carry,
which is taken out before ``K`` meets them. The basic system, ``R`` and ``R_F`` are
built on these in :mod:`contactlcp.contact.stiffness`.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from contactlcp.fem import LinearSystem, part_labels, rigid_fit, rigid_motions

__all__ = ["FloatingModes", "SaddleSolver", "prescribed_rigid_motion"]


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

    ``avoid`` (boolean over the free DOFs) are DOFs not to pin where the part has
    others that fix its modes as well: the contact DOFs, which the Schur complement of
    :mod:`contactlcp.contact.schur` needs as unknowns of their own.
    """

    def __init__(self, system: LinearSystem, avoid: np.ndarray | None = None):
        dm = system.dofs
        free = system.free
        pos = np.full(dm.n_dofs, -1)
        pos[free] = np.arange(free.size)
        nd = dm.node_dofs
        if avoid is None:
            avoid = np.zeros(free.size, bool)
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
            pinned.extend(part_rows[_pin(dense, avoid[part_rows])])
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
        # shared by every copy of the basic system and every result solved on it
        for a in (self.T.data, self.T.indices, self.T.indptr, self.pinned, self.kept):
            a.flags.writeable = False


def _pin(dense: np.ndarray, avoid: np.ndarray) -> np.ndarray:
    """The columns of ``dense`` (modes × DOFs of a part) to pin: where the modes are best
    determined (pivoted QR), among the DOFs not in ``avoid`` where those determine every
    mode well (a quarter of what the whole part allows), else among all."""
    k = dense.shape[0]
    _, r_all, piv = la.qr(dense, mode="economic", pivoting=True)
    keep = np.flatnonzero(~avoid)
    if keep.size >= k and keep.size < avoid.size:
        _, r_keep, piv_keep = la.qr(dense[:, keep], mode="economic", pivoting=True)
        if abs(r_keep[k - 1, k - 1]) >= 0.25 * abs(r_all[k - 1, k - 1]):
            return keep[piv_keep[:k]]
    return piv[:k]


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

    def solve_transposed(self, rhs: np.ndarray, refine: int = 2) -> np.ndarray:
        """``A⁻ᵀ rhs``, refined: the adjoint solve (one linear functional of the
        solution for every right-hand side at the cost of one solve)."""
        sol = self.row_scale * self.lu.solve(self.col_scale * rhs, trans="T")
        for _ in range(refine):
            res = rhs - self.A.T @ sol
            sol = sol + self.row_scale * self.lu.solve(self.col_scale * res, trans="T")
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
    label = part_labels(system)
    nd = dm.node_dofs
    for part in range(label.max() + 1):
        nodes = np.flatnonzero(label == part)
        d = nd[nodes]
        held = (d >= 0) & is_fixed[np.maximum(d, 0)]
        given = value[np.maximum(d, 0)]
        if not np.any(given[held]):
            continue
        X = dm.coords[nodes]
        a, b, th, centre = rigid_fit(X, given, held)
        x, y = (X - centre).T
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
