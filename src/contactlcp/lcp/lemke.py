"""Lemke's complementary pivoting, in the two physical readings of method.md section 5.

Both solve the linear complementarity problem

    w = M z + q,   w >= 0,  z >= 0,  wᵀ z = 0

by following a path of almost-complementary bases of the extended system (method.md eq. 10)

    w = M z + q + c p,   p >= 0,

one pivot per step, each pivot switching one variable on and one off:

* :func:`lemke` -- artificial pre-compression: start with ``p`` just large enough that
  ``w = q + c p >= 0`` and drive ``p`` to zero (``c = e``, all ones, unless given).
* :func:`load_path` -- increasing load: follow ``w = M z + q_fixed + λ q_load`` from the
  solution at ``λ = 0`` to ``λ = 1``. This is Lemke with ``c = -q_load``, ``p = 1 - λ``;
  here the load factor ``λ`` is the driving variable itself and the path stops when it
  reaches 1. Each step is an event at a load factor ``λ_k``.

Implementation. A revised method on a dense basis inverse ``B⁻¹`` of the system
``I w - M z - a_drive · drive = b``: a step costs one matrix-vector product and one
rank-one update, O(n²) in BLAS, with no Python loop over rows or columns. ``B⁻¹`` is
recomputed from the basis every ``refactor_every`` steps (and whenever feasibility drifts),
and the final solution is solved again from its complementary basis with iterative
refinement (a fresh LU if that does not reach round-off).

Degeneracy. Ties in the ratio test are the normal case for contact (symmetric
structures; the fully degenerate start of the increasing-load algorithm). They are
broken by the lexicographic rule: the right-hand side is perturbed by
``B₀ (ε e + ε² e₁ + ε³ e₂ + …)`` (``B₀`` the starting basis), so that the rows
``[β, B⁻¹B₀e, B⁻¹B₀]`` stay lexicographically positive and no basis can repeat: the path
is finite. (The leading ``ε e`` term is an infinitesimal uniform pre-compression; see
:meth:`_Path.lexmin`.) When the driving variable ties
with other blocking variables it leaves first (the path ends there). Two structural rules
come on top, both for LCPs of the friction type (method.md eq. 8), where the columns of
``z_t⁺`` and ``z_t⁻`` of a pair are exact negatives of each other ("twins"):

* a tied ``w_j`` whose complement ``z_j`` has a basic twin is passed over when another
  tied row can leave: for an open pair the slip is free, and choosing it would stop the
  path on a spurious ray (``z_t⁺ = z_t⁻ = θ``) instead of opening the pair;
* if such a ray is reached anyway with the twin at zero, the twins swap places in a
  zero-length pivot and the path goes on.

A basic value within tolerance of zero is set to zero (never a negative step length on
a round-off ``-1e-12``); all tolerances are relative to the data, see :class:`Tolerances`.
"""

from __future__ import annotations

import contextlib
import functools

import warnings

import numpy as np
import scipy.linalg
from scipy.linalg.blas import dger
from threadpoolctl import ThreadpoolController

from contactlcp.lcp.result import (
    MAX_STEPS,
    NUMERICAL,
    RAY,
    RETURNED,
    SOLVED,
    LCPResult,
    Ray,
    Step,
    Tolerances,
)
from contactlcp.lcp.verdicts import confirmed, verified

__all__ = ["lemke", "load_path"]


# --------------------------------------------------------------------------- inputs
def _as_matrix(M) -> np.ndarray:
    try:
        M = np.array(M, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"M must be a square array of numbers: {exc}") from None
    if M.ndim != 2 or M.shape[0] != M.shape[1] or M.shape[0] == 0:
        raise ValueError(f"M must be a non-empty square matrix, got shape {M.shape}")
    if not np.all(np.isfinite(M)):
        i, j = np.argwhere(~np.isfinite(M))[0]
        raise ValueError(f"M[{i}, {j}] = {M[i, j]}: every entry of M must be finite")
    return M


def _as_vector(v, n: int, name: str) -> np.ndarray:
    try:
        v = np.array(v, dtype=float).reshape(-1)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a vector of numbers: {exc}") from None
    if v.size != n:
        raise ValueError(f"{name} has {v.size} entries; M is {n} x {n}, so it needs {n}")
    if not np.all(np.isfinite(v)):
        i = int(np.flatnonzero(~np.isfinite(v))[0])
        raise ValueError(f"{name}[{i}] = {v[i]}: every entry of {name} must be finite")
    return v


def _opposite_columns(M: np.ndarray, rtol: float) -> np.ndarray:
    """``twin[j] = k`` where column ``k`` of ``M`` is exactly ``-M[:, j]`` (else -1).

    Found in O(n²) through a random projection of the columns, then checked entry by
    entry. Zero columns have no twin.
    """
    n = M.shape[1]
    twin = np.full(n, -1)
    scale = np.abs(M).max()
    if scale == 0.0:
        return twin
    h = np.random.default_rng(20261213).standard_normal(n) @ M
    order = np.argsort(h)
    pos = np.clip(np.searchsorted(h[order], -h), 0, n - 1)
    best = np.full(n, -1)
    for shift in (0, -1):  # the nearest of the two neighbours of -h_j in sorted h
        k = order[np.clip(pos + shift, 0, n - 1)]
        close = np.abs(h + h[k]) <= 1e-8 * np.abs(h).max()
        best = np.where((best < 0) & close & (k != np.arange(n)), k, best)
    j = np.flatnonzero(best >= 0)
    if j.size:
        k = best[j]
        exact = np.abs(M[:, j] + M[:, k]).max(axis=0) <= rtol * scale
        nonzero = np.abs(M[:, j]).max(axis=0) > rtol * scale
        ok = exact & nonzero
        twin[j[ok]] = k[ok]
    paired = np.flatnonzero(twin >= 0)
    twin[paired[twin[twin[paired]] != paired]] = -1  # keep mutual pairs only
    return twin


def _pow2(x: float) -> float:
    """The power of two nearest to ``x`` (1 for zero): dividing by it is exact."""
    return float(2.0 ** np.round(np.log2(x))) if x > 0.0 else 1.0


def _unscale(res: LCPResult, z_unit: float, w_unit: float, p_unit: float) -> LCPResult:
    """Result of a normalised solve in the caller's units."""
    if z_unit == 1.0 and w_unit == 1.0 and p_unit == 1.0:
        return res
    z, w = res.z * z_unit, res.w * w_unit
    res.z, res.w = z, w
    if res.status == SOLVED:
        res.residual = float(np.abs(np.minimum(z, w)).max())
    else:
        res.residual *= max(z_unit, w_unit)
    res.parameter *= p_unit
    res.history = [
        Step(s.index, s.parameter * p_unit, s.entering, s.leaving,
             None if s.z is None else s.z * z_unit)
        for s in res.history
    ]
    if res.ray is not None:
        r = res.ray
        res.ray = Ray(r.entering, r.z * z_unit, r.w * w_unit, r.parameter * p_unit)
    return res


def _support_basis(z: np.ndarray, ztol: float) -> np.ndarray:
    """Complementary basis of a solution: ``z_i`` where ``z_i > 0``, else ``w_i``."""
    n = z.size
    return np.where(z > ztol, np.arange(n) + n, np.arange(n))


@functools.cache
def _blas() -> ThreadpoolController:
    return ThreadpoolController()  # created after numpy and scipy have loaded their BLAS


def _one_blas_thread():
    """A step is two level-2 BLAS calls on an n × n array (O(n²), memory-bound): more
    threads only add synchronisation (measured 5× slower at n = 1000 with two threads).
    The O(n³) refactorisations get all threads back (:meth:`_Path.refactor`)."""
    try:
        return _blas().limit(limits=1, user_api="blas")
    except Exception:  # no controllable BLAS: nothing to limit
        return contextlib.nullcontext()


def _all_blas_threads():
    try:
        return _blas().limit(limits=None, user_api="blas")
    except Exception:
        return contextlib.nullcontext()


# --------------------------------------------------------------------------- engine
class _Path:
    """State of one complementary pivoting path.

    Variables are numbered ``0..n-1`` for ``w``, ``n..2n-1`` for ``z`` and ``2n`` for
    the driving variable (``p`` or ``λ``). The system is ``A x = b`` with columns
    ``e_i`` (w_i), ``-M[:, j]`` (z_j) and ``drive_col``; nonbasic variables are zero.
    """

    def __init__(self, M, b, drive_col, drive_name, tol, scale_q, scale_drive, refactor_every):
        n = M.shape[0]
        self.n = n
        self.M = M
        self.negMT = np.ascontiguousarray(-M.T)  # row j = column of z_j in A
        self.b = b
        self.drive_col = drive_col
        self.drive = 2 * n
        self.drive_name = drive_name
        self.tol = tol
        scale_M = np.abs(M).max() or 1.0
        # scale of every variable, for the "is zero" test
        self.var_tol = np.concatenate(
            [np.full(n, scale_q), np.full(n, scale_q / scale_M), [scale_drive]]
        ) * tol.zero
        self.twin = _opposite_columns(M, 1e-12)
        self.refactor_every = max(100, n // 4) if refactor_every is None else int(refactor_every)
        self.basis = np.arange(n)  # all w basic
        self.row_of = np.full(2 * n + 1, -1)
        self.row_of[: n] = np.arange(n)
        self.Binv = np.eye(n)
        self.beta = b.copy()
        self.B0 = None  # starting basis matrix; None means the identity
        self.B0e = None  # B0 @ e
        self.steps = 0
        self.since_refactor = 0
        self.history: list[Step] = []
        self.p_unit = 1.0  # value of one unit of the driving variable, for messages
        self.progress = None  # callable(steps, parameter), e.g. for a progress display

    # -- names and columns
    def name(self, var: int) -> str:
        n = self.n
        if var < n:
            return f"w[{var}]"
        if var < 2 * n:
            return f"z[{var - n}]"
        return self.drive_name

    def complement(self, var: int) -> int:
        return var + self.n if var < self.n else var - self.n

    def column(self, var: int) -> np.ndarray:
        n = self.n
        if var < n:
            col = np.zeros(n)
            col[var] = 1.0
            return col
        if var < 2 * n:
            return self.negMT[var - n]
        return self.drive_col

    def direction(self, var: int) -> np.ndarray:
        """``d = B⁻¹ a_var``: basic values move as ``β - t d`` when ``var = t``."""
        if var < self.n:
            return np.array(self.Binv[:, var])
        return self.Binv @ self.column(var)

    def basis_matrix(self, basis) -> np.ndarray:
        B = np.empty((self.n, self.n), order="F")
        for k, var in enumerate(basis):
            B[:, k] = self.column(var)
        return B

    def _factor(self, basis):
        """LU factors of the basis matrix, or None when it is singular."""
        B = self.basis_matrix(basis)
        with np.errstate(all="ignore"), warnings.catch_warnings():
            warnings.simplefilter("ignore", scipy.linalg.LinAlgWarning)  # judged below
            try:
                lu = scipy.linalg.lu_factor(B, check_finite=False)
            except (ValueError, np.linalg.LinAlgError):
                return None, B
        diag = np.abs(np.diag(lu[0]))
        if not np.all(np.isfinite(lu[0])) or diag.min() <= 1e-14 * diag.max():
            return None, B
        return lu, B

    def _load(self, basis, lu, Binv=None) -> None:
        self.basis = np.array(basis)
        self.row_of[:] = -1
        self.row_of[self.basis] = np.arange(self.n)
        if Binv is None:
            Binv = scipy.linalg.lu_solve(lu, np.eye(self.n))
        self.Binv = np.ascontiguousarray(Binv)
        self.beta = scipy.linalg.lu_solve(lu, self.b)
        self.since_refactor = 0

    def set_start(self, basis: np.ndarray) -> bool:
        """Start from a given feasible basis (lexicographic reference ``B₀ = B``).

        Refused when the basis is singular or nearly so (condition number above 1e12):
        a start state that is not unique, e.g. a body free to rotate within its gaps."""
        basis = np.asarray(basis)
        if np.array_equal(basis, np.arange(self.n)):  # all w: the identity, nothing to factor
            self.basis = basis.copy()
            self.row_of[:] = -1
            self.row_of[self.basis] = np.arange(self.n)
            self.Binv = np.eye(self.n)
            self.beta = self.b.copy()
            self.since_refactor = 0
            self.B0 = self.B0e = None
            self.clean()
            return True
        lu, B = self._factor(basis)
        if lu is None:
            return False
        Binv = scipy.linalg.lu_solve(lu, np.eye(self.n))
        cond = np.abs(B).sum(axis=0).max() * np.abs(Binv).sum(axis=0).max()
        if not cond < 1e12:
            return False
        self._load(basis, lu, Binv)
        self.B0 = B
        self.B0e = B.sum(axis=1)
        self.clean()
        return True

    def refactor(self) -> bool:
        """Recompute ``B⁻¹`` and ``β`` from the basis (against accumulated round-off)."""
        with _all_blas_threads():
            lu, _ = self._factor(self.basis)
            if lu is None:
                return False
            self._load(self.basis, lu)
        return True

    def row_tol(self, rows=None) -> np.ndarray:
        vt = self.var_tol[self.basis]
        return vt if rows is None else vt[rows]

    def clean(self) -> bool:
        """Zero the basic values within tolerance of zero; False if feasibility is lost."""
        self.beta[np.abs(self.beta) <= self.row_tol()] = 0.0
        return not (self.beta < 0.0).any()

    # -- lexicographic choice among tied rows
    def lexmin(self, rows: np.ndarray, denom: np.ndarray) -> int:
        """Row (of ``rows``) whose ``[β, B⁻¹B₀e, B⁻¹B₀]`` row divided by ``denom`` is
        lexicographically smallest. The ``β`` entries are already tied.

        This is the ratio test of the right-hand side perturbed by
        ``B₀ (ε e + ε² e₁ + ε³ e₂ + …)``: first an infinitesimal uniform pre-compression of
        every row (which is physical: it opens a pair before its friction reserve runs
        out, and keeps the perturbed problem at zero load from having other solutions),
        then the classical lexicographic terms that make every tie strict."""
        if rows.size == 1:
            return int(rows[0])
        B0 = self.B0
        Binv = self.Binv[rows, :]
        # entries equal up to round-off must compare equal: a tolerance relative to the
        # size of the whole rows of [B⁻¹B₀e, B⁻¹B₀] / denom
        size = np.abs(Binv).max() * (1.0 if B0 is None else np.abs(B0).max())
        tol = self.tol.lex * size * self.n / np.abs(denom).min()
        keep = np.arange(rows.size)
        # the ε e column first: it almost always decides alone
        first = Binv @ (np.ones(self.n) if B0 is None else self.B0e) / denom
        keep = keep[first <= first.min() + tol]
        j0, block = 0, 64
        while keep.size > 1 and j0 < self.n:
            cols = slice(j0, min(j0 + block, self.n))
            X = (Binv[keep, cols] if B0 is None else Binv[keep] @ B0[:, cols]) / denom[keep, None]
            while keep.size > 1:
                spread = X.max(axis=0) - X.min(axis=0)
                differ = np.flatnonzero(spread > tol)
                if differ.size == 0:
                    break
                col = X[:, differ[0]]
                sel = col <= col.min() + tol
                keep, X = keep[sel], X[sel]
            j0 += block
        return int(rows[keep[0]])

    def choose(self, rows: np.ndarray, denom: np.ndarray, entering: int) -> int:
        """Tie-break among ``rows`` (all blocking at the same step) as ``entering`` enters.

        A ``w_j`` whose complement ``z_j`` has a twin that is basic after this pivot (or is
        the entering variable itself) is passed over when another tied row can leave:
        leaving it would make ``z_j`` enter next on the free slip of an open pair, a
        spurious ray, where the physics is that the pair opens."""
        if rows.size > 1:
            n = self.n
            leaving = self.basis[rows]
            tw = np.full(rows.size, -1)
            isw = leaving < n
            tw[isw] = self.twin[leaving[isw]]
            has = tw >= 0
            twin_var = tw[has] + n
            free = np.zeros(rows.size, bool)
            free[has] = (self.row_of[twin_var] >= 0) | (twin_var == entering)
            if free.any() and not free.all():
                rows, denom = rows[~free], denom[~free]
        return self.lexmin(rows, denom)

    # -- the pivot
    def pivot(self, row: int, entering: int, d: np.ndarray, t: float) -> int:
        leaving = int(self.basis[row])
        self.beta -= t * d
        self.beta[row] = t
        pivot_row = self.Binv[row, :] / d[row]
        dger(-1.0, pivot_row, d, a=self.Binv.T, overwrite_a=1)  # in place: Binv.T is F-ordered
        self.Binv[row, :] = pivot_row
        self.basis[row] = entering
        self.row_of[leaving] = -1
        self.row_of[entering] = row
        self.steps += 1
        self.since_refactor += 1
        return leaving

    def state_z(self) -> np.ndarray:
        z = np.zeros(self.n)
        isz = (self.basis >= self.n) & (self.basis < 2 * self.n)
        z[self.basis[isz] - self.n] = self.beta[isz]
        return z

    def drive_value(self) -> float:
        r = self.row_of[self.drive]
        return float(self.beta[r]) if r >= 0 else 0.0

    def record(self, entering: int, leaving: int, keep_states: bool, parameter=None) -> None:
        self.history.append(
            Step(
                index=self.steps,
                parameter=self.drive_value() if parameter is None else parameter,
                entering=self.name(entering),
                leaving=self.name(leaving),
                z=self.state_z() if keep_states else None,
            )
        )


def _blocking(path: _Path, d: np.ndarray):
    """Minimum-ratio test for ``β - t d >= 0``: (step, tied rows, their d) or None.

    Rows are tied when their values at the minimum step are all within tolerance of zero.
    """
    piv = path.tol.pivot * (np.abs(d).max() or 1.0)
    cand = np.flatnonzero(d > piv)
    if cand.size == 0:
        return None
    beta = np.maximum(path.beta[cand], 0.0)
    ratios = beta / d[cand]
    t = float(ratios.min())
    tied = cand[beta - t * d[cand] <= path.row_tol(cand)]
    if tied.size == 0:  # can only happen through round-off in the line above
        tied = cand[[int(np.argmin(ratios))]]
    return t, tied


def _follow(path: _Path, entering: int, mode: str, max_steps: int, keep_states: bool):
    """:func:`_follow_path` with BLAS limited to one thread (see :func:`_one_blas_thread`)."""
    with _one_blas_thread():
        return _follow_path(path, entering, mode, max_steps, keep_states)


def _follow_path(path: _Path, entering: int, mode: str, max_steps: int, keep_states: bool):
    """Pivot from ``entering`` until the driving variable leaves (lemke) or reaches 1
    (load), a ray, or the step limit. Returns ``(status, extra)``: for a ray the entering
    variable and its direction, for the load mode's end the variable entering at λ = 1."""
    drive = path.drive
    while True:
        if path.steps >= max_steps:
            return MAX_STEPS, None
        if path.since_refactor >= path.refactor_every:
            if not path.refactor():
                return NUMERICAL, None
            path.clean()
        drive_row = path.row_of[drive]
        if mode == "lemke" and path.beta[drive_row] <= path.var_tol[drive]:
            # p is zero within round-off: the current point already solves the LCP
            return SOLVED, entering
        d = path.direction(entering)
        block = _blocking(path, d)

        if mode == "load":
            # λ moves at rate `rate` per unit of the entering variable
            if drive_row < 0:  # λ itself enters: it moves at exactly rate 1
                lam0, rate, moves = 0.0, 1.0, True
            else:
                lam0, rate = path.beta[drive_row], -d[drive_row]
                moves = rate > path.tol.pivot * (np.abs(d).max() or 1.0)
            if moves:
                # λ reaches 1 before (or together with) the next event: the path ends
                if block is None or lam0 + rate * block[0] >= 1.0 - path.tol.zero:
                    return SOLVED, entering

        if block is None:
            # free slip of an open pair: the entering z has a basic twin at zero -> swap
            if entering >= path.n and entering < 2 * path.n:
                tw = path.twin[entering - path.n]
                r = path.row_of[tw + path.n] if tw >= 0 else -1
                if r >= 0 and path.beta[r] <= path.var_tol[tw + path.n]:
                    leaving = path.pivot(r, entering, d, 0.0)
                    path.record(entering, leaving, keep_states)
                    entering = path.complement(leaving)
                    continue
            return RAY, (entering, d)

        t, tied = block
        if mode == "lemke" and drive_row in tied:
            row = drive_row  # the pre-compression leaves first: the path ends here
        else:
            row = path.choose(tied, d[tied], entering)
        leaving = path.pivot(row, entering, d, t)
        if not path.clean() and not (path.refactor() and path.clean()):
            # feasibility lost beyond tolerance even after refactoring: clip the round-off
            # (the final solve recomputes the solution from its basis and re-checks it)
            np.maximum(path.beta, 0.0, out=path.beta)
        path.record(entering, leaving, keep_states)
        if path.progress is not None:
            path.progress(path.steps, path.drive_value() * path.p_unit)
        if leaving == drive:
            # lemke: p reached 0, solved; load: λ came back to 0, the path turned back
            return (SOLVED, None) if mode == "lemke" else (RETURNED, None)
        entering = path.complement(leaving)


def _basis_times(path: _Path, basis: np.ndarray, x: np.ndarray) -> np.ndarray:
    """``B x`` for the basis matrix of ``basis`` without forming it (O(n²))."""
    n = path.n
    out = np.zeros(n)
    isw = basis < n
    out[basis[isw]] += x[isw]
    isz = (basis >= n) & (basis < 2 * n)
    if isz.any():
        out += path.negMT[basis[isz] - n].T @ x[isz]
    isd = basis == path.drive
    if isd.any():
        out += path.drive_col * x[isd].sum()
    return out


def _solve_basis(path: _Path, basis: np.ndarray, rhs: np.ndarray) -> np.ndarray | None:
    """Solve ``B x = rhs`` for a complementary basis that differs from the path's basis
    in at most one row, with the path's ``B⁻¹`` (one eta update) and two steps of
    iterative refinement: O(n²) instead of a fresh O(n³) LU. None if that does not
    converge to round-off (the caller then factorises afresh)."""
    diff = np.flatnonzero(basis != path.basis)
    if diff.size > 1:
        return None
    Binv = path.Binv
    if diff.size == 1:
        r = int(diff[0])
        d = path.direction(int(basis[r]))
        if not abs(d[r]) > 1e-12 * (np.abs(d).max() or 1.0):
            return None

        def apply(v):
            y = Binv @ v
            t = y[r] / d[r]
            y -= d * t
            y[r] = t
            return y
    else:
        def apply(v):
            return Binv @ v
    x = apply(rhs)
    for _ in range(2):
        x += apply(rhs - _basis_times(path, basis, x))
    res = np.abs(rhs - _basis_times(path, basis, x)).max()
    scale = np.abs(rhs).max() + np.abs(_basis_times(path, basis, np.abs(x))).max()
    return x if res <= 1e-12 * (scale or 1.0) else None


def _finish(M, q_total, path: _Path, basis, algorithm, status, message, parameter,
            load_factor=None, start_steps=0) -> LCPResult:
    """Solution from a complementary index set: solved again with the basis inverse and
    iterative refinement (or, should that not reach round-off, a fresh LU)."""
    n = path.n
    z = np.zeros(n)
    x = _solve_basis(path, np.asarray(basis), q_total)
    if x is None:
        try:
            with warnings.catch_warnings():
                # an ill-conditioned basis is judged below, by the solution's own error
                warnings.simplefilter("ignore", scipy.linalg.LinAlgWarning)
                x = scipy.linalg.solve(path.basis_matrix(basis), q_total, check_finite=False)
        except (ValueError, np.linalg.LinAlgError):
            x = None
    if x is None:
        status = NUMERICAL
        message += " The final basis is singular; the solution could not be recomputed."
    else:
        isz = basis >= n
        z[basis[isz] - n] = x[isz]
    # round-off below the zero tolerance of z is zero (the residual reports what is left)
    z[(z < 0.0) & (z >= -path.var_tol[n])] = 0.0
    w = M @ z + q_total
    residual = float(np.abs(np.minimum(z, w)).max())
    return LCPResult(
        z=z, w=w, status=status, message=message, steps=path.steps, residual=residual,
        algorithm=algorithm, history=path.history, parameter=float(parameter),
        load_factor=load_factor, start_steps=start_steps, basis=np.array(basis),
    )


def _ray_of(path: _Path, entering: int, d: np.ndarray) -> Ray:
    n = path.n
    dx = np.zeros(2 * n + 1)
    dx[path.basis] = -d
    dx[entering] = 1.0
    return Ray(entering=path.name(entering), z=dx[n:2 * n].copy(), w=dx[:n].copy(),
               parameter=float(dx[2 * n]))


# --------------------------------------------------------------------------- public
def lemke(M, q, covering="ones", *, max_steps: int | None = None,
          tolerances: Tolerances | None = None, keep_states: bool = False,
          refactor_every: int | None = None, progress=None) -> LCPResult:
    """Solve ``w = M z + q, w >= 0, z >= 0, wᵀz = 0`` by Lemke's method (method.md eq. 10).

    Parameters
    ----------
    M : (n, n) array_like
    q : (n,) array_like
    covering : "ones" or (n,) array_like
        The covering vector ``c`` of ``w = M z + q + c p``. ``"ones"`` is the artificial
        pre-compression algorithm (every link pressed by the same force ``p``). A given
        ``c`` must make the start ``q + c p >= 0`` feasible for some ``p``: positive on
        every row where ``q < 0`` (else ``ValueError``).
    max_steps : int, default ``50 n``
    tolerances : Tolerances, optional
        Relative tolerances (see :class:`Tolerances`); the defaults rarely need changing.
    keep_states : bool
        Keep ``z`` after every pivot in ``history`` (for checking the path).
    refactor_every : int, default ``max(100, n // 4)``
        Recompute the basis inverse from the basis after this many pivots (one
        recomputation costs as much as about ``n / 10`` pivots; a loss of feasibility
        beyond round-off triggers one at once).
    progress : callable(steps, parameter), optional
        Called after every pivot with the step count and the path parameter (``p`` or the
        load factor), e.g. to drive a progress display; it must be cheap.

    Returns
    -------
    LCPResult
        ``status`` is ``"solved"``, ``"ray"`` (``p`` cannot be reduced further: no
        solution on this path; ``ray`` holds the direction) or ``"max_steps"``. ``q >= 0``
        gives ``z = 0`` in zero steps.
    """
    M = _as_matrix(M)
    n = M.shape[0]
    q = _as_vector(q, n, "q")
    tol = tolerances or Tolerances()
    if isinstance(covering, str):
        if covering != "ones":
            raise ValueError(f"covering = {covering!r}: expected 'ones' or a vector of {n} numbers")
        c = np.ones(n)
    else:
        c = _as_vector(covering, n, "covering")
    max_steps = 50 * n if max_steps is None else int(max_steps)
    # solve on data normalised by powers of two (exact), so that no decision depends on
    # the units and denormal or huge data cannot overflow; results are scaled back
    sM, sq = _pow2(np.abs(M).max()), _pow2(np.abs(q).max())
    Ms, qs = M / sM, q / sq
    scale_c = np.abs(c).max() or 1.0

    def attempt(t: Tolerances) -> LCPResult:
        path = _Path(Ms, qs, -c, "p", t, 1.0, 1.0 / scale_c, refactor_every)
        path.p_unit = sq
        path.progress = progress
        return verified(_unscale(_lemke_on(path, Ms, qs, c, max_steps, keep_states),
                                  sq / sM, sq, sq), M, q, c)

    return confirmed(attempt, tol)


def _lemke_on(path: _Path, M, q, c, max_steps, keep_states) -> LCPResult:
    n = path.n
    wtol = path.var_tol[:n]
    neg = q < -wtol
    if not neg.any():
        return _finish(M, q, path, np.arange(n), "lemke", SOLVED,
                       "q >= 0: z = 0 solves the problem (no pivot needed).", 0.0)
    bad = neg & (c <= 0.0)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise ValueError(
            f"covering vector: c[{i}] = {c[i]:g} but q[{i}] = {q[i]:g} < 0, so no p >= 0 "
            "makes the start q + c p >= 0 feasible; use c > 0 on every row where q < 0 "
            "(e.g. covering='ones')"
        )
    p0 = float(np.max(-q[neg] / c[neg]))
    start = q + c * p0
    infeasible = start < -wtol
    if infeasible.any():
        i = int(np.flatnonzero(infeasible)[0])
        raise ValueError(
            f"covering vector: at the smallest feasible start p = {p0:g}, "
            f"row {i} has q + c p = {start[i]:g} < 0 (c[{i}] = {c[i]:g} is negative); "
            "use a covering vector that is positive where q < 0 and non-negative elsewhere"
        )
    # first pivot: p enters at the row that becomes feasible last (lexicographically)
    cand = np.flatnonzero((c > 0.0) & (start <= wtol))
    row = path.lexmin(cand, c[cand])
    d = -c.copy()
    leaving = path.pivot(row, path.drive, d, p0)
    path.clean()
    path.record(path.drive, leaving, keep_states)
    if path.progress is not None:
        path.progress(path.steps, path.drive_value() * path.p_unit)
    status, extra = _follow(path, path.complement(leaving), "lemke", max_steps, keep_states)
    p = path.drive_value()
    p_shown = p * path.p_unit
    if status == SOLVED:
        msg = f"Solved in {path.steps} pivots: the pre-compression p reached 0."
        basis = path.basis.copy()
        r = path.row_of[path.drive]
        if r >= 0:
            # stopped with p basic at round-off: put a member of the missing pair in its
            # row, the one that keeps the basis regular (its pivot B⁻¹a[r] is largest)
            pair = (extra, path.complement(extra))
            piv = [abs(path.direction(v)[r]) for v in pair]
            basis[r] = pair[int(np.argmax(piv))]
            if max(piv) <= 1e-12 * (np.abs(path.Binv[r]).max() or 1.0):
                return _finish_state(M, q, path, "lemke", SOLVED, msg, 0.0)
        return _finish(M, q, path, basis, "lemke", SOLVED, msg, 0.0)
    if status == RAY:
        entering, d = extra
        ray = _ray_of(path, entering, d)
        msg = (
            f"Ray after {path.steps} pivots at p = {p_shown:.6g}: {path.name(entering)} can grow "
            "without bound and nothing blocks it, so p cannot be reduced further. The LCP "
            "has no solution reachable by this path (for a contact problem: lowering the "
            "pre-compression would turn the structure into a mechanism)."
        )
        return _finish_state(M, q, path, "lemke", RAY, msg, p, ray=ray)
    if status == MAX_STEPS:
        msg = f"Stopped at the step limit ({max_steps} pivots) with p = {p_shown:.6g} > 0."
        return _finish_state(M, q, path, "lemke", MAX_STEPS, msg, p)
    msg = f"Numerical failure after {path.steps} pivots: the basis became singular."
    return _finish_state(M, q, path, "lemke", NUMERICAL, msg, p)


def _finish_state(M, q_total, path, algorithm, status, message, parameter,
                  load_factor=None, ray=None, start_steps=0) -> LCPResult:
    """Result for a path that did not reach a solution: the current (almost
    complementary) state, with ``w = M z + q_total + (drive term)``."""
    z = path.state_z()
    wq = M @ z + q_total
    if status == SOLVED:  # p is zero within round-off: the state is the solution
        w = wq
    else:
        w = np.zeros(path.n)
        isw = path.basis < path.n
        w[path.basis[isw]] = path.beta[isw]
    residual = float(np.abs(np.minimum(z, wq)).max())
    return LCPResult(
        z=z, w=w, status=status, message=message, steps=path.steps, residual=residual,
        algorithm=algorithm, history=path.history, parameter=float(parameter),
        load_factor=load_factor, ray=ray, start_steps=start_steps, basis=path.basis.copy(),
    )


def load_path(M, q_load, q_fixed=None, *, z_start=None, max_steps: int | None = None,
              tolerances: Tolerances | None = None, keep_states: bool = False,
              refactor_every: int | None = None, progress=None) -> LCPResult:
    """Follow ``w = M z + q_fixed + λ q_load`` from ``λ = 0`` to ``λ = 1`` (method.md §5).

    The increasing-load algorithm: only ``q_load`` grows; ``q_fixed`` (e.g. from initial
    gaps) stays. The path starts from the solution at ``λ = 0``: for ``q_fixed = None``
    (zero) that is ``z = 0`` with every ``w = 0``, fully degenerate. Otherwise it is
    ``z_start`` when given (a solution of the LCP ``(M, q_fixed)``, e.g. every gap open by
    its initial value; checked; used when its basis is regular), or else found by
    :func:`lemke` on ``(M, q_fixed)`` or,
    should that fail, by following ``q_fixed`` itself as a load from zero (those pivots
    are ``start_steps``). Each pivot is an event at a load factor ``λ_k`` (``history``), and
    between events the solution is linear in ``λ``.

    Returns
    -------
    LCPResult
        ``status`` ``"solved"`` with ``load_factor == 1``; ``"ray"`` with the load factor
        at which the path became unbounded (physically, the load at which the structure
        becomes a mechanism) and the direction in ``ray``; or ``"max_steps"``.
    """
    M = _as_matrix(M)
    n = M.shape[0]
    q_load = _as_vector(q_load, n, "q_load")
    q_fixed = np.zeros(n) if q_fixed is None else _as_vector(q_fixed, n, "q_fixed")
    tol = tolerances or Tolerances()
    max_steps = 50 * n if max_steps is None else int(max_steps)
    sM = _pow2(np.abs(M).max())
    sq = _pow2(max(np.abs(q_load).max(), np.abs(q_fixed).max()))
    if z_start is not None:
        z_start = _as_vector(z_start, n, "z_start") * (sM / sq)

    def attempt(t: Tolerances) -> LCPResult:
        res = _load_path_scaled(M / sM, q_load / sq, q_fixed / sq, z_start, t, max_steps,
                                keep_states, refactor_every, progress)
        res = _unscale(res, sq / sM, sq, 1.0)
        lam = 1.0 if res.load_factor is None else res.load_factor
        return verified(res, M, q_fixed + lam * q_load, -q_load)

    return confirmed(attempt, tol)


def _load_path_scaled(M, q_load, q_fixed, z_start, tol, max_steps, keep_states,
                      refactor_every, progress=None) -> LCPResult:
    """:func:`load_path` on data normalised to ``max|M| ~ max|q| ~ 1``."""
    n = M.shape[0]
    q_total = q_fixed + q_load
    path = _Path(M, q_fixed, -q_load, "lambda", tol, 1.0, 1.0, refactor_every)
    path.progress = progress

    start_steps = 0
    started = False
    if z_start is not None:
        z0 = z_start
        w0 = M @ z0 + q_fixed
        ztol = path.var_tol[n]
        # judged with the default tolerance (not a confirming run's tight one) against
        # the size of the terms of M z0 + q_fixed: in a contact LCP w0 is R g0 − R g0,
        # zero up to round-off of R g0, which can exceed max|q| many times (large gaps)
        check = Tolerances().zero
        wscale = np.maximum(np.abs(M) @ np.abs(z0), np.abs(q_fixed).max(initial=0.0))
        zscale = max(float(np.abs(z0).max(initial=0.0)), 1.0)
        zbad, wbad = check * zscale, check * np.maximum(wscale, 1.0)
        if z0.min() < -zbad or np.any(w0 < -wbad) or np.any((z0 > zbad) & (w0 > wbad)):
            i = int(np.argmax(np.abs(np.minimum(z0, w0))))
            raise ValueError(
                f"z_start is not a solution of the LCP at load factor 0 (M, q_fixed): "
                f"row {i} has z = {z0[i]:g}, w = {w0[i]:g}; pass the state at zero load "
                "(e.g. every gap open by its initial value) or leave z_start out"
            )
        # its support basis is singular when the zero-load state is not unique (e.g. a
        # body floating in its gaps); then a start is searched as without z_start
        started = path.set_start(_support_basis(z0, ztol))
        if started:
            # the given state exactly, not B⁻¹ q_fixed: when the zero-load state is not
            # unique (a body that can move within its gaps) the basis is nearly singular
            # and the solve would return another member of that family, chosen by round-off
            x0 = np.concatenate([np.maximum(w0, 0.0), z0])
            path.beta = x0[path.basis].copy()
            path.clean()
    if started:
        pass
    elif np.any(q_fixed < -path.var_tol[:n]):
        # the state at zero load: Lemke on the fixed part; failing that, the fixed part
        # itself followed as a load from zero
        start = lemke(M, q_fixed, tolerances=tol, refactor_every=refactor_every)
        start_steps = start.steps
        if not start.success:
            start = load_path(M, q_fixed, tolerances=tol, refactor_every=refactor_every)
            start_steps += start.steps
        # start basis from the support of the solution (z basic where positive): Lemke's
        # own final basis may carry degenerate z's that make a poor reference
        if start.success and not path.set_start(_support_basis(start.z, path.var_tol[n])):
            path.set_start(start.basis)
        if not start.success or path.B0 is None:
            if not start.success:
                msg = ("No solution at load factor 0 (the fixed part q_fixed alone): "
                       + start.message)
            else:
                msg = ("The state at load factor 0 was found, but its basis is nearly "
                       "singular (condition above 1e12): the zero-load state is not "
                       "unique (for a contact problem: a body can move within its gaps "
                       "before any load), so the path cannot start from it reliably. "
                       "Use the pre-compression algorithm (lemke) instead.")
            return LCPResult(
                z=start.z, w=start.w, status=start.status if not start.success else NUMERICAL,
                steps=0, residual=start.residual, message=msg, algorithm="load_path",
                parameter=0.0, load_factor=0.0, start_steps=start_steps,
                ray=start.ray if not start.success else None,
            )
    else:
        path.clean()

    # When the path comes back to λ = 0 it stands on another solution at zero load (they
    # are not unique when pairs are open: their slip is free). Start again from there,
    # with that basis as the new lexicographic reference; a start seen before ends it.
    seen = {path.basis.tobytes()}
    while True:
        status, extra = _follow(path, path.drive, "load", max_steps, keep_states)
        if status != RETURNED or path.basis.tobytes() in seen:
            break
        seen.add(path.basis.tobytes())
        if not path.set_start(path.basis.copy()):
            break
    lam = path.drive_value()
    if status == SOLVED:
        entering = extra
        # the complementary set at λ = 1: the basis without λ, plus the entering variable
        basis = path.basis.copy()
        if entering != path.drive:
            basis[path.row_of[path.drive]] = entering
        msg = (f"Solved in {path.steps} pivots: the load factor reached 1"
               + (f" (after {start_steps} pivots for the fixed part)." if start_steps else "."))
        return _finish(M, q_total, path, basis, "load_path", SOLVED, msg, 1.0,
                       load_factor=1.0, start_steps=start_steps)
    if status == RAY:
        entering, d = extra
        ray = _ray_of(path, entering, d)
        msg = (
            f"Ray after {path.steps} pivots at load factor {lam:.6g}: {path.name(entering)} "
            f"can grow without bound while the load factor changes by {ray.parameter:.3g} "
            "per unit; the load cannot be increased further along this path (for a contact "
            f"problem: the structure becomes a mechanism at load factor {lam:.6g})."
        )
        return _finish_state(M, q_fixed + lam * q_load, path, "load_path", RAY, msg, lam,
                             load_factor=lam, ray=ray, start_steps=start_steps)
    if status == RETURNED:
        msg = (
            f"The path turned back and returned to load factor 0 after {path.steps} pivots "
            f"(largest load factor reached: {max((s.parameter for s in path.history), default=0.0):.6g}); "
            "there is no continuation of the solution to full load along this path "
            "(the LCP may have no solution, or several)."
        )
    elif status == MAX_STEPS:
        msg = f"Stopped at the step limit ({max_steps} pivots) at load factor {lam:.6g}."
    else:
        msg = f"Numerical failure after {path.steps} pivots at load factor {lam:.6g}."
    return _finish_state(M, q_fixed + lam * q_load, path, "load_path", status, msg, lam,
                         load_factor=lam, start_steps=start_steps)
