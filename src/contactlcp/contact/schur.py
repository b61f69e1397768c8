"""``R`` and ``R_F`` as the Schur complement of one sparse factorization (method.md §3).

The link forces of the basic system are ``x = R d + R_F``: ``R`` is the stiffness the
structure shows to the links' relative displacements ``d`` (normal and tangential, pair
by pair). Write the unknowns so that the links' relative displacements *are* unknowns:
for every pair, the two displacement components of one of its nodes (the *pivot* node)
are replaced by ``w = (n·δ, t·δ)``, ``δ = u_a − u_b`` (a rotation of those components,
shifted by the other node's displacement). In these coordinates ``z = (y_o, w)`` the
stiffness matrix is ``K'' = Pᵀ K P`` (sparse: each pivot node is coupled to its partner
node as well as to its own element neighbours) and holding the links at ``d`` is holding
``w = d``. Minimising the energy over ``y_o`` with ``w`` held gives

    R = K''_ww − K''_wo K''_oo⁻¹ K''_ow,     R_F = −(f''_w − K''_wo K''_oo⁻¹ f''_o) − R d₀

the Schur complement onto ``w``: the trailing block of one partial factorization with
``w`` ordered last, no solve per link and no inverse of ``K``.

The coordinates are those of :class:`~contactlcp.contact.saddle.FloatingModes`: a part
held only by contact has its rigid motions ``r`` as unknowns (they have no stiffness of
their own, and ``K`` never multiplies them), so a stiff block floating on a soft one is
as well conditioned as a supported one. ``K''_oo`` is then the stiffness of the structure
with every link held at zero (positive definite exactly when the basic system is
non-singular), and the pivot node of each pair is taken on its *softer* side: ``K''_ww``
is that side's stiffness, so the subtraction above never cancels a stiff body's stiffness
down to a soft one's.

Two engines compute the Schur complement, chosen by :func:`schur_engine`:

* ``"pardiso"``: MKL PARDISO's Schur-complement mode (Cholesky, METIS ordering), through
  ``ctypes`` on ``libmkl_rt`` where the ``mkl`` package is installed;
* ``"superlu"``: SciPy's SuperLU on the matrix permuted with ``w`` last, no pivoting
  (``K''`` is positive definite), the trailing block of ``L U`` read off the factors.

Where a pivot node cannot be found for every pair (a node in two pairs, a pair whose
nodes are both supported), :func:`schur_R` returns None and the basic system computes
``R`` from solves, as before.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from contactlcp import pardiso
from contactlcp.errors import ModelError

__all__ = ["schur_R", "schur_engine", "has_pardiso", "SchurResult", "link_coordinates"]


@dataclass
class SchurResult:
    """``R`` (links × links, symmetric) and ``R_F`` (links), and how they were computed:
    ``engine`` ("pardiso" or "superlu"), ``perturbed`` the pivots PARDISO perturbed (0
    is the only acceptable value; the caller falls back otherwise), ``space`` the
    factorization kept for responses."""

    R: np.ndarray
    R_F: np.ndarray
    engine: str
    perturbed: int = 0
    space: "SchurSpace | None" = None


def link_coordinates(pairs, dofmap, free: np.ndarray, kept: np.ndarray,
                     K_diag: np.ndarray) -> np.ndarray | None:
    """The pivot column (a position in the deformation unknowns ``kept``) of every link,
    in link order (normal links, then tangential), or None where some pair has no
    usable pivot node.

    A node is usable for a pair when no other pair uses it and every DOF the pair's
    links need is a deformation unknown (free and not pinned to a floating mode): both
    in-plane DOFs for a pair with friction, for a frictionless pair the one its normal
    leans on most. Of two usable nodes the softer one is taken (the smaller stiffness
    diagonal); a rigid base has only node ``a``."""
    m = pairs.m
    if m == 0:
        return np.zeros(0, int)
    nd = dofmap.node_dofs
    kpos = np.full(dofmap.n_dofs, -1)
    kpos[free[kept]] = np.arange(kept.size)
    kdiag = np.zeros(dofmap.n_dofs)
    kdiag[free] = np.abs(K_diag)
    a = pairs.node_a
    bn, bw = pairs.b_side()
    used = bn[(bn >= 0) & (bw != 0.0)]
    count = np.bincount(np.concatenate([a, used]), minlength=nd.shape[0])
    # side B can hold the pivot only where it is one node (node to node)
    single = ((bn >= 0) & (bw != 0.0)).sum(axis=1) == 1
    b = np.where(single, pairs.node_b, -1)
    has_t = np.zeros(m, bool)
    has_t[pairs.tangential] = True
    # the DOF a frictionless pair's normal leans on most
    lean = (np.abs(pairs.normal[:, 1]) > np.abs(pairs.normal[:, 0])).astype(int)

    def usable(nodes):
        ok = nodes >= 0
        n = np.maximum(nodes, 0)
        ok &= count[n] == 1
        k0, k1 = kpos[np.maximum(nd[n, 0], 0)], kpos[np.maximum(nd[n, 1], 0)]
        k0 = np.where(nd[n, 0] >= 0, k0, -1)
        k1 = np.where(nd[n, 1] >= 0, k1, -1)
        both = (k0 >= 0) & (k1 >= 0)
        one = np.where(lean == 1, k1, k0) >= 0
        ok &= np.where(has_t, both, one)
        stiff = kdiag[np.maximum(nd[n, 0], 0)] + kdiag[np.maximum(nd[n, 1], 0)]
        return ok, k0, k1, stiff

    ok_a, a0, a1, sa = usable(a)
    ok_b, b0, b1, sb = usable(b)
    take_b = ok_b & (~ok_a | (sb < sa))
    if not np.all(ok_a | ok_b):
        return None
    # a pivot on the stiffer side of a pair (the softer node is supported or pinned)
    # puts that side's stiffness in K''_ww, and the Schur complement cancels it down to
    # the soft one's: the error is eps times the ratio (a block 5e9 times softer than its
    # base, held by a roller at a corner pair, lost 1.8e-8 of its body balance; a concrete
    # pipe on sand, 600 times softer, linked by mortar, which puts every pivot on side A,
    # 1.1e-8 against 2.9e-9 with solves). Beyond a ratio of 100 the solves are used
    # side B's stiffness: its nodes', by their weights (0 for a rigid base)
    sb_all = np.zeros(pairs.m)
    for j in range(bn.shape[1]):
        nj = np.maximum(bn[:, j], 0)
        sj = kdiag[np.maximum(nd[nj, 0], 0)] + kdiag[np.maximum(nd[nj, 1], 0)]
        sb_all += np.where(bn[:, j] >= 0, np.abs(bw[:, j]) * sj, 0.0)
    chosen = np.where(take_b, sb, sa)
    other = np.where(take_b, sa, sb_all)
    # (a supported node, stiffness 0 here, is a rigid side: nothing to cancel)
    if np.any((other > 0) & (chosen > 1e2 * other)):
        return None
    c0 = np.where(take_b, b0, a0)
    c1 = np.where(take_b, b1, a1)
    # a pair with friction holds both DOFs of its pivot node (its normal and tangential
    # rows there are a rotation); a frictionless pair the one its normal leans on most
    normal_col = np.where(has_t, c0, np.where(lean == 1, c1, c0))
    tangent_col = c1[pairs.tangential]
    return np.concatenate([normal_col, tangent_col])


def _transform(H: sp.csr_matrix, piv: np.ndarray, n_y: int, m: int,
               tangential: np.ndarray):
    """``P`` (sparse, ``n_y × n_y``) with ``y = P z``, ``z = (y_o, w)`` and ``H P =
    [0, I]``: the link rows of ``H`` restricted to the pivot columns are a block diagonal
    of rotations (one block per pair), inverted block by block. Returns ``(P, others,
    G)``, ``G = P[piv]`` (the pivot rows, in link order), or None when ``H`` is not of
    that form (a link touching another pair's pivot)."""
    nl = H.shape[0]
    Hp = sp.coo_matrix(H[:, piv])
    # the links of one pair share a block (normal link i, tangential link m + j)
    block = np.concatenate([np.arange(m), tangential])
    if np.any(block[Hp.row] != block[Hp.col]):
        return None          # a link touches another pair's pivot DOF
    # invert the blocks: 1 × 1 (frictionless) or 2 × 2 (a rotation, up to sign)
    inv_rows, inv_cols, inv_vals = [], [], []
    one = np.setdiff1d(np.arange(m), tangential)
    Hc = sp.csr_matrix(Hp)
    if one.size:
        v = np.asarray(Hc[one, one]).ravel()
        if np.any(np.abs(v) < 0.5):
            return None
        inv_rows.append(one), inv_cols.append(one), inv_vals.append(1.0 / v)
    if tangential.size:
        i, j = tangential, m + np.arange(tangential.size)
        a11 = np.asarray(Hc[i, i]).ravel(); a12 = np.asarray(Hc[i, j]).ravel()
        a21 = np.asarray(Hc[j, i]).ravel(); a22 = np.asarray(Hc[j, j]).ravel()
        det = a11 * a22 - a12 * a21
        if np.any(np.abs(det) < 0.5):
            return None
        for r, c, v in ((i, i, a22), (i, j, -a12), (j, i, -a21), (j, j, a11)):
            inv_rows.append(r), inv_cols.append(c), inv_vals.append(v / det)
    Hp_inv = sp.csr_matrix((np.concatenate(inv_vals), (np.concatenate(inv_rows),
                                                        np.concatenate(inv_cols))),
                           shape=(nl, nl))
    if abs(Hc @ Hp_inv - sp.identity(nl)).max() > 1e-12:
        return None
    mask = np.ones(n_y, bool)
    mask[piv] = False
    others = np.flatnonzero(mask)
    no = others.size
    # y[others] = y_o;  y[piv] = Hp⁻¹ (w − H_o y_o): G = [−Hp⁻¹ H_o, Hp⁻¹]
    G = sp.hstack([-(Hp_inv @ sp.csc_matrix(H[:, others])), Hp_inv], format="csr")
    top = sp.csr_matrix((np.ones(no), (others, np.arange(no))), shape=(n_y, no + nl))
    place = sp.csr_matrix((np.ones(nl), (piv, np.arange(nl))), shape=(n_y, nl))
    P = sp.csr_matrix(top + place @ G)
    return P, others, G


def _padded(A: sp.csr_matrix, rows: int, cols: int | None = None) -> sp.csr_matrix:
    """``A`` (CSR) with zero rows added at the bottom up to ``rows`` rows, and ``cols``
    columns (default ``rows``; at least ``A``'s): no copy of its entries."""
    indptr = np.concatenate([A.indptr, np.full(rows - A.shape[0], A.indptr[-1])])
    return sp.csr_matrix((A.data, A.indices, indptr),
                         shape=(rows, rows if cols is None else cols))


def all_finite(a: np.ndarray) -> bool:
    """Whether every entry of ``a`` is finite: its sum is (a NaN or an infinity makes it
    NaN or infinite) without a boolean array of ``a``'s size; the entries are looked at
    one by one only when the sum is not (it could also have overflowed)."""
    return bool(np.isfinite(a.sum()) or np.all(np.isfinite(a)))


def _link_stiffness(K: sp.csr_matrix, g: np.ndarray, others: np.ndarray, piv: np.ndarray,
                    G: sp.csr_matrix, n_u: int) -> sp.csr_matrix:
    """``K'' = Pᵀ K_kk P`` (``n_y × n_y``, CSR) without the two products on the whole
    matrix: with ``P = E + F``, ``E`` the identity on the other unknowns and ``F`` the
    pivot rows ``G``, ``K'' = Eᵀ K E + (Eᵀ K F + Fᵀ K E) + Fᵀ K F``. The first term is
    ``K`` on the other deformation unknowns (one slice of ``K``; they come first in
    ``z``), the others involve only the pivot rows of ``K``. ``g`` are the global DOFs
    of the deformation unknowns (``K_kk = K[g][:, g]``)."""
    n_y = G.shape[1]
    n_ou = int(np.searchsorted(others, n_u))      # deformation unknowns among others
    go, gp = g[others[:n_ou]], g[piv]
    Kp = K[gp]                                     # the pivot rows (links × all DOFs)
    Koo = K[go][:, go]
    # Eᵀ K F: the other deformation unknowns' rows of K at the pivot columns (K is
    # symmetric: the transpose of the pivot rows there), padded to n_y rows, times G
    EKF = _padded(sp.csr_matrix(Kp[:, go].T), n_y, piv.size) @ G
    FKF = G.T @ (Kp[:, gp] @ G)
    K2 = _padded(Koo, n_y) + sp.csr_matrix(EKF + EKF.T + FKF)
    K2.sort_indices()            # (a sum of CSR matrices has no duplicates)
    return K2


def has_pardiso() -> bool:
    """Whether MKL PARDISO can be used here (the ``mkl`` package is installed)."""
    return pardiso.available()


def schur_engine() -> str:
    """``"pardiso"`` where MKL's runtime library loads, else ``"superlu"``; the
    environment variable ``CONTACTLCP_SCHUR`` (pardiso, superlu, solves) chooses one."""
    want = os.environ.get("CONTACTLCP_SCHUR", "").strip().lower()
    if want in ("pardiso", "superlu", "solves"):
        return want
    if want:
        raise ModelError(f"CONTACTLCP_SCHUR={want!r}: expected pardiso, superlu or solves "
                         "(or unset: PARDISO where the mkl package is installed)")
    return "pardiso" if has_pardiso() else "superlu"


class SchurSpace:
    """What the partial factorization leaves behind for responses: the basic system
    solved in the links' coordinates. ``P`` maps ``z = (y_o, w)`` to the unknowns ``y``
    (deformation ``n_u``, then floating modes), ``s`` scales ``z`` (``K''`` was scaled to
    a unit diagonal), ``solve`` applies the inverse of the factorized matrix ``M`` (the
    scaled ``K''`` with its trailing diagonal raised by one), ``b`` is the scaled load
    and ``g_s`` its condensed part ``(S_s + I) ζ_w``.

    Every response is one solve with ``M``: with the links' relative displacements
    ``w`` given, the right-hand side ``(b_o, (S_s + I) w_s + b_w − g_s)`` has the
    solution ``ζ = (K''_oo⁻¹ (b_o − K''_ow w_s), w_s)``. ``S_s w_s`` is taken from ``R``
    (``S_s = s_w R s_w``), so that nothing but ``R`` and the factorization is kept."""

    def __init__(self, P: sp.csr_matrix, n_u: int, no: int, s: np.ndarray, solve, b,
                 partial=None):
        self.P, self.n_u, self.no, self.s, self._solve = P, n_u, no, s, solve
        self.sw = s[no:]
        self.b = b
        self.g_s = None
        #: an engine with partial solves (``reduce``, ``complete``: PARDISO with the
        #: Schur block left unfactorized); None: ``solve`` solves with the whole matrix
        self._partial = partial

    def _condensed(self, rhs: np.ndarray, R: np.ndarray) -> np.ndarray:
        """``rhs_w − M_wo M_oo⁻¹ rhs_o``: the right-hand side condensed on the links
        (``(S_s + I)`` times the trailing part of ``M⁻¹ rhs``)."""
        if self._partial is not None:
            return self._partial.reduce(rhs)
        zw = self._solve(rhs)[self.no:]
        return self.sw * (R @ (self.sw * zw)) + zw

    def load(self, f_y: np.ndarray, R: np.ndarray, d0: np.ndarray):
        """``(space, R_F)`` for the load ``f_y`` on the unknowns and the dislocation
        ``d0`` of the prescribed displacements: one solve."""
        b = self.s * (self.P.T @ f_y)
        g_s = self._condensed(b, R)
        other = SchurSpace(self.P, self.n_u, self.no, self.s, self._solve, b, self._partial)
        other.g_s = g_s
        return other, -(g_s / self.sw) - R @ d0

    def condensed_load(self) -> np.ndarray:
        """``g`` (links): the link forces are ``x = R w − g`` (zero where nothing is
        loaded, exactly)."""
        return self.g_s / self.sw

    def field(self, R: np.ndarray, w: np.ndarray, load: bool = True):
        """``(u_k, r)``: the deformation unknowns and the floating modes' motions with
        the links' relative displacements held at ``w`` (and the loads, when ``load``)."""
        no, sw = self.no, self.sw
        ws = w / sw
        top = self.b[:no] if load else np.zeros(no)
        if self._partial is not None:
            zeta = self._partial.complete(top, ws)
        else:
            c = sw * (R @ w) + ws
            if load:
                c += self.b[no:] - self.g_s
            zeta = self._solve(np.concatenate([top, c]))
        zeta[no:] = ws
        y = self.P @ (self.s * zeta)
        return y[:self.n_u], y[self.n_u:]

    def functional(self, R: np.ndarray, c_y: np.ndarray) -> np.ndarray:
        """``γ`` (links) with ``c_y · y = γ · w`` for the unloaded response
        :meth:`field` ``(R, w, load=False)``: one solve (the adjoint)."""
        no, sw = self.no, self.sw
        a = self.s * (self.P.T @ c_y)
        rhs = a.copy()
        rhs[no:] = 0.0
        return (self._condensed(rhs, R) + a[no:]) / sw


def schur_R(K: sp.csr_matrix, g: np.ndarray, H: sp.csr_matrix, piv: np.ndarray, pairs,
            f_y: np.ndarray, d0: np.ndarray, engine: str | None = None) -> SchurResult | None:
    """``R`` and ``R_F`` of the basic system from one partial factorization, and the
    factorization kept for responses (:class:`SchurSpace`).

    ``K`` the stiffness matrix (all DOFs, symmetric) and ``g`` the DOFs of the
    deformation unknowns (the stiffness on them is ``K[g][:, g]``), ``H`` (links ×
    (deformation + modes)) the links' relative displacements in those unknowns and the
    floating modes', ``piv`` the pivot columns (:func:`link_coordinates`) of the links
    of ``pairs``, ``f_y`` the load on the unknowns (deformation, then modes), ``d0``
    the dislocation the prescribed displacements cause. None when the transformation
    does not apply or the factorization finds ``K''_oo`` not positive definite (the
    caller then uses solves, and explains a singular basic system)."""
    engine = engine or schur_engine()
    n_u = g.size
    n_y = H.shape[1]
    nl = H.shape[0]
    if np.unique(piv).size != nl:
        return None
    out = _transform(H, piv, n_y, pairs.m, pairs.tangential)
    if out is None:
        return None
    P, others, G = out
    no = others.size
    K2 = _link_stiffness(K, g, others, piv, G, n_u)
    diag = K2.diagonal()
    if not np.all(np.isfinite(diag)) or np.any(diag <= 0):
        return None
    s = 1.0 / np.sqrt(diag)
    # the scaled matrix with its trailing diagonal raised by one: R is singular where a
    # body floats, S_s + I is not, and the whole matrix is then positive definite.
    # PARDISO reads the upper triangle alone (taken here, and scaled on the way);
    # SuperLU gets the whole matrix, symmetrized. Every diagonal entry is stored
    # (diag > 0 above)
    M = _scaled(K2, s, no, upper=engine == "pardiso")
    del K2
    res = _pardiso_schur(M, no) if engine == "pardiso" else _superlu_schur(M, no)
    if res is None:
        return None
    S_s, solve, perturbed = res            # S_s: the Schur complement of M (shifted)
    sw = s[no:]
    # unscale in place: R = (S_s − I) / (s_w s_wᵀ), symmetric as S_s is (each engine
    # returns a symmetric S)
    R = np.ascontiguousarray(S_s)
    del S_s
    R[np.diag_indices(nl)] -= 1.0
    isw = 1.0 / sw
    for i0 in range(0, nl, 512):          # by rows: no temporary of R's size
        i1 = min(i0 + 512, nl)
        # a symmetric factor (isw_i isw_j == isw_j isw_i): R stays exactly symmetric
        R[i0:i1] *= isw[i0:i1, None] * isw[None, :]
    if not all_finite(R):
        return None
    # PARDISO's engine solves the partial problems (the Schur block is not factorized:
    # no response needs it), SuperLU's solves with the whole matrix
    partial = solve if hasattr(solve, "reduce") else None
    space = SchurSpace(P, n_u, no, s, None if partial is not None else solve, None, partial)
    space, R_F = space.load(f_y, R, d0)
    if not np.all(np.isfinite(R_F)):
        return None
    return SchurResult(R, R_F, engine, perturbed, space)


def _scaled(K2: sp.csr_matrix, s: np.ndarray, no: int, upper: bool) -> sp.csr_matrix:
    """``diag(s) K'' diag(s)`` with one added to the diagonal of the trailing unknowns
    (from ``no`` on): its upper triangle (CSR, sorted) when ``upper``, else the whole
    matrix made exactly symmetric."""
    n = K2.shape[0]
    if not upper:
        K2 = sp.csr_matrix(0.5 * (K2 + K2.T))
        K2.sort_indices()
    row = np.repeat(np.arange(n), np.diff(K2.indptr))
    if upper:
        keep = K2.indices >= row
        row, col, data = row[keep], K2.indices[keep], K2.data[keep]
        indptr = np.zeros(n + 1, np.int64)
        np.cumsum(np.bincount(row, minlength=n), out=indptr[1:])
    else:
        col, data, indptr = K2.indices, K2.data, K2.indptr
    data *= s[row] * s[col]
    data[(col == row) & (row >= no)] += 1.0
    return sp.csr_matrix((data, col, indptr), shape=(n, n))


def _superlu_schur(M: sp.csr_matrix, no: int):
    """``(S, solve, 0)``: the Schur complement of ``M`` onto its trailing block, and
    solves with ``M``, from SuperLU's factors of ``M`` with the interior in a
    fill-reducing order and the trailing block last, without pivoting (``M`` is
    positive definite): ``S = L₂₂ U₂₂``."""
    n = M.shape[0]
    nl = n - no
    order = _interior_order(M[:no][:, :no])
    perm = np.concatenate([order, np.arange(no, n)])
    Mp = sp.csc_matrix(M[perm][:, perm])
    try:
        with np.errstate(all="ignore"):
            lu = spla.splu(Mp, permc_spec="NATURAL", diag_pivot_thresh=0.0,
                           options=dict(SymmetricMode=True))
    except RuntimeError:
        return None
    if not (np.array_equal(lu.perm_r, np.arange(n)) and np.array_equal(lu.perm_c,
                                                                       np.arange(n))):
        return None
    piv = lu.U.diagonal()
    if not np.all(np.isfinite(piv)) or piv.min() <= 1e-12 * piv.max():
        return None
    L22 = lu.L.tocsc()[no:, no:].toarray()
    U22 = lu.U.tocsc()[no:, no:].toarray()
    S = la.blas.dtrmm(1.0, L22, U22, side=0, lower=1, diag=1)
    del L22, U22
    S += S.T.copy()        # symmetric in exact arithmetic; L₂₂ U₂₂ is so to round-off
    S *= 0.5               # (a + b == b + a exactly: S is now symmetric to the bit)

    def solve(rhs: np.ndarray) -> np.ndarray:
        out = np.empty_like(rhs)
        out[perm] = lu.solve(rhs[perm])
        return out

    return S, solve, 0


def _interior_order(Koo: sp.csr_matrix) -> np.ndarray:
    """A fill-reducing order of the interior unknowns: SuperLU's minimum degree on
    ``A + Aᵀ``, read off a factorization of a diagonally dominant matrix with ``Koo``'s
    pattern (SciPy has no ordering on its own). That factorization costs about as much
    as the one it orders: part of why this route is 2–3 times slower than PARDISO's."""
    n = Koo.shape[0]
    if n == 0:
        return np.zeros(0, int)
    pattern = sp.csc_matrix((np.ones(Koo.nnz), Koo.indices, Koo.indptr), shape=Koo.shape)
    # a diagonally dominant matrix with Koo's pattern: its factorization does not pivot
    deg = np.asarray(pattern.sum(axis=1)).ravel()
    A = sp.csc_matrix(-pattern + sp.diags(2.0 * deg + 1.0))
    lu = spla.splu(A, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                   options=dict(SymmetricMode=True))
    return np.argsort(lu.perm_c)


# --------------------------------------------------------------------------- PARDISO

def _pardiso_schur(U: sp.csr_matrix, no: int):
    """``(S, engine, perturbed)`` from MKL PARDISO's Schur-complement mode on the matrix
    whose upper triangle is ``U`` (CSR, sorted, every diagonal entry stored): a Cholesky
    factorization (METIS ordering of the interior, ``mtype`` 2) of the interior and the
    Schur complement of the trailing unknowns, the trailing block left unfactorized
    (``iparm[35] = 1``: half the time where it is thousands wide); ``engine`` solves the
    partial problems every response needs (:meth:`~contactlcp.pardiso.SchurCholesky.reduce`,
    :meth:`~contactlcp.pardiso.SchurCholesky.complete`). None where PARDISO reports an
    error (``K''_oo`` not positive definite: a mechanism)."""
    try:
        out = pardiso.SchurCholesky(U, U.shape[0] - no, factor_schur=False)
    except RuntimeError:
        return None
    return out.S, out, out.perturbed
