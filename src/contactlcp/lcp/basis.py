"""The basis of a complementary pivoting path: its factorisation, updates and solves.

The system is ``A x = b`` with the columns ``e_i`` (``w_i``), ``-M[:, j]`` (``z_j``) and
``a_drive`` (the driving variable), numbered ``0..n-1``, ``n..2n-1`` and ``2n``; a basis
is one variable per *position* ``0..n-1``, and ``β = B⁻¹ b`` holds the basic values by
position.

Most of a basis is identity columns: every basic ``w_i`` is ``e_i``. With the ``k``
other basic variables (``z``'s and the driving variable) in the columns ``C`` and ``R``
the ``k`` rows not covered by a basic ``w`` (the equation rows ``i`` whose ``w_i`` is
nonbasic), the basis is, rows and columns permuted,

    B = [ I  C_W ]      B⁻¹ = [ I  -C_W X ]      X = C_R⁻¹  (k × k),
        [ 0  C_R ],           [ 0     X   ],

so :class:`Basis` keeps only ``X`` and the columns ``C``: a direction ``B⁻¹ a`` costs
O(k² + nk) and a pivot one rank-one update of ``X`` (bordered when ``k`` grows or
shrinks), O(k²), instead of O(n²) for a dense ``B⁻¹``. ``X`` is recomputed from an LU of
``C_R`` on request (:meth:`Basis.refactor`, against accumulated round-off).
"""

from __future__ import annotations

import contextlib
import functools
import warnings

import numpy as np
import scipy.linalg
from threadpoolctl import ThreadpoolController

from contactlcp.lcp import kernels

__all__ = ["Basis", "one_blas_thread", "single_blas_thread"]


@functools.cache
def _blas_libs() -> list:
    """The BLAS libraries loaded (numpy's and scipy's) and their thread counts at
    start-up; found once, after numpy and scipy have loaded them."""
    try:
        libs = [lc for lc in ThreadpoolController().lib_controllers if lc.user_api == "blas"]
        return [(lc, lc.num_threads) for lc in libs]
    except Exception:  # no controllable BLAS: nothing to limit
        return []


@contextlib.contextmanager
def _blas_threads(count: int | None):
    """BLAS with ``count`` threads (None: as many as at start-up) inside the block.
    Direct calls to the libraries' controllers: a ``ThreadpoolController.limit`` queries
    every library again, ~20 µs, which counts in a solve of n = 100 taking 0.3 ms."""
    libs = _blas_libs()
    old = [lc.num_threads for lc, _ in libs]
    new = [start if count is None else count for _, start in libs]
    try:
        for (lc, _), o, n in zip(libs, old, new):
            if o != n:
                lc.set_num_threads(n)
        yield
    finally:
        for (lc, _), o, n in zip(libs, old, new):
            if o != n:
                lc.set_num_threads(o)


def one_blas_thread():
    """A step is level-2 work (memory-bound): more threads only add synchronisation
    (measured 5× slower at n = 1000 with two threads), and on a loaded machine a
    threaded call can take milliseconds instead of microseconds."""
    return _blas_threads(1)


def single_blas_thread(func):
    """Run ``func`` with BLAS limited to one thread (:func:`one_blas_thread`): the whole
    of a solve, whose every step and check is O(n²). Under a loaded machine a threaded
    level-2 call can take milliseconds instead of microseconds (measured: ``dger`` at
    n = 100, 7.6 ms with two threads, 2.8 µs with one)."""
    @functools.wraps(func)
    def wrapper(*args, **kwargs):
        with one_blas_thread():
            return func(*args, **kwargs)
    return wrapper


class Basis:
    """A basis of ``[I, -M, a_drive]`` in the block form of the module docstring, and
    the basic values ``β = B⁻¹ b``.

    ``basis[p]`` is the variable at position ``p``, ``row_of[v]`` the position of
    variable ``v`` (``-1`` when nonbasic). Block ``j < k``: the variable at position
    ``blk_pos[j]``, its column ``Ct[j]``; ``R[j]`` the ``j``-th uncovered row;
    ``X = C_R⁻¹`` with ``C_R[a, j] = Ct[j, R[a]]``. Starts as the all-``w`` basis, ``k = 0``.
    """

    def __init__(self, M: np.ndarray, b: np.ndarray, drive_col: np.ndarray):
        n = M.shape[0]
        self.n = n
        self.negMT = np.empty((n, n))  # row j = column of z_j in A
        np.negative(M.T, out=self.negMT)
        self.b = b
        self.drive_col = np.ascontiguousarray(drive_col, dtype=float)
        self.basis = np.arange(n)
        self.row_of = np.full(2 * n + 1, -1)
        self.row_of[:n] = np.arange(n)
        self.beta = b.copy()
        self.since_refactor = 0
        self.k = 0
        self._X = np.zeros((n, n))
        self.Ct = np.zeros((n, n))
        self.R = np.zeros(n, dtype=np.intp)
        self.blk_pos = np.zeros(n, dtype=np.intp)
        self.pos_blk = np.full(n, -1)  # position -> block index
        self.row_blk = np.full(n, -1)  # equation row -> index in R
        # scratch space of the kernels
        self._xz, self._y, self._u, self._v = (np.zeros(n) for _ in range(4))

    @property
    def X(self) -> np.ndarray:
        return self._X[: self.k, : self.k]

    # -- columns
    def column(self, var: int) -> np.ndarray:
        n = self.n
        if var < n:
            col = np.zeros(n)
            col[var] = 1.0
            return col
        if var < 2 * n:
            return self.negMT[var - n]
        return self.drive_col

    def matrix(self, basis) -> np.ndarray:
        """The basis matrix of ``basis`` (a list of variables), dense."""
        B = np.empty((self.n, self.n), order="F")
        for k, var in enumerate(basis):
            B[:, k] = self.column(var)
        return B

    def times(self, basis: np.ndarray, x: np.ndarray) -> np.ndarray:
        """``B x`` for the basis matrix of ``basis`` without forming it (O(nk))."""
        out = np.empty(self.n)
        kernels.basis_times(np.ascontiguousarray(basis, dtype=np.int64),
                            np.ascontiguousarray(x, dtype=float), self.n, self.negMT,
                            self.drive_col, out)
        return out

    # -- solves with the current basis
    def _solve(self, col: np.ndarray | None, unit: int = -1) -> np.ndarray:
        """``B⁻¹ col`` (or ``B⁻¹ e_unit``), :func:`~contactlcp.lcp.kernels.block_solve`."""
        out = np.empty(self.n)
        kernels.block_solve(self._y if col is None else col, unit, self.n, self.k, self._X,
                            self.Ct, self.R, self.row_blk, self.blk_pos, self.basis, out,
                            self._xz, self._y)
        return out

    def apply_inverse(self, v: np.ndarray) -> np.ndarray:
        """``B⁻¹ v``."""
        return self._solve(np.ascontiguousarray(v, dtype=float))

    def direction(self, var: int, refine: bool = False) -> np.ndarray:
        """``d = B⁻¹ a_var``: basic values move as ``β - t d`` when ``var = t``.
        ``refine``: one step of iterative refinement, ``d += B⁻¹ (a - B d)`` (about
        2.5 times the work; it makes the decisions of an ill-conditioned path those of
        exact arithmetic far more often)."""
        d = self._solve(None, var) if var < self.n else self._solve(self.column(var))
        if refine:
            d += self.apply_inverse(self.column(var) - self._times_current(d))
        return d

    def _times_current(self, x: np.ndarray) -> np.ndarray:
        """``B x`` for the current basis, O(nk) with the block columns."""
        k = self.k
        out = np.zeros(self.n)
        isw = self.basis < self.n
        out[self.basis[isw]] = x[isw]
        if k:
            out += x[self.blk_pos[:k]] @ self.Ct[:k]
        return out

    def inverse_rows(self, rows: np.ndarray) -> np.ndarray:
        """Rows ``rows`` (positions) of ``B⁻¹`` (for the lexicographic ratio test)."""
        k, n = self.k, self.n
        out = np.zeros((rows.size, n))
        var = self.basis[rows]
        isw = var < n
        if (~isw).any():
            out[np.ix_(~isw, self.R[:k])] = self.X[self.pos_blk[rows[~isw]]]
        if isw.any():
            i = np.flatnonzero(isw)
            out[i, var[isw]] = 1.0
            if k:
                out[np.ix_(i, self.R[:k])] = -(self.Ct[:k, var[isw]].T @ self.X)
        return out

    def value(self, var: int) -> float:
        r = self.row_of[var]
        return float(self.beta[r]) if r >= 0 else 0.0

    def state_z(self) -> np.ndarray:
        z = np.zeros(self.n)
        isz = (self.basis >= self.n) & (self.basis < 2 * self.n)
        z[self.basis[isz] - self.n] = self.beta[isz]
        return z

    def state_w(self) -> np.ndarray:
        w = np.zeros(self.n)
        isw = self.basis < self.n
        w[self.basis[isw]] = self.beta[isw]
        return w

    # -- changes
    def pivot(self, row: int, entering: int, d: np.ndarray, t: float) -> int:
        """``entering`` takes position ``row`` at the value ``t`` (``d = B⁻¹ a_entering``);
        returns the variable that left. One of four updates of ``X``, O(k²)
        (:func:`~contactlcp.lcp.kernels.pivot`)."""
        leaving, self.k = kernels.pivot(
            row, entering, d, t, self.n, self.k, self._X, self.Ct, self.R, self.row_blk,
            self.blk_pos, self.pos_blk, self.basis, self.row_of, self.beta, self.negMT,
            self.drive_col, self._u, self._v)
        self.since_refactor += 1
        return int(leaving)

    def _build(self, basis: np.ndarray) -> bool:
        """Block structure of ``basis`` and ``X`` from an LU of ``C_R``; False when
        singular."""
        n = self.n
        basis = np.asarray(basis)
        isw = basis < n
        covered = np.zeros(n, bool)
        covered[basis[isw]] = True
        R = np.flatnonzero(~covered)
        pos = np.flatnonzero(~isw)
        if R.size != pos.size:
            return False
        k = pos.size
        var = basis[pos]
        Ct = np.empty((k, n))
        isz = var < 2 * n
        Ct[isz] = self.negMT[var[isz] - n]
        Ct[~isz] = self.drive_col
        X = np.eye(0)
        if k:
            C_R = np.ascontiguousarray(Ct[:, R].T)
            with np.errstate(all="ignore"), warnings.catch_warnings():
                warnings.simplefilter("ignore", scipy.linalg.LinAlgWarning)  # judged below
                try:
                    lu = scipy.linalg.lu_factor(C_R, check_finite=False)
                except (ValueError, np.linalg.LinAlgError):
                    return False
                diag = np.abs(np.diag(lu[0]))
                if not np.all(np.isfinite(lu[0])) or diag.min() <= 1e-14 * diag.max():
                    return False
                X = scipy.linalg.lu_solve(lu, np.eye(k), check_finite=False)
        self.basis = basis.copy()
        self.row_of[:] = -1
        self.row_of[basis] = np.arange(n)
        self.k = k
        self._X[:k, :k] = X
        self.Ct[:k] = Ct
        self.R[:k] = R
        self.blk_pos[:k] = pos
        self.pos_blk[:] = -1
        self.pos_blk[pos] = np.arange(k)
        self.row_blk[:] = -1
        self.row_blk[R] = np.arange(k)
        self.beta = self.apply_inverse(self.b)
        self.since_refactor = 0
        return True

    def reset(self, basis: np.ndarray, max_condition: float = 1e12) -> np.ndarray | None:
        """Make ``basis`` the current basis; returns its matrix, or None and no change
        when it is singular or its condition number (1-norm) exceeds ``max_condition``."""
        basis = np.asarray(basis)
        B = self.matrix(basis)
        if not np.array_equal(basis, np.arange(self.n)):
            old = self.basis.copy()
            if not self._build(basis):
                return None
            cond = np.abs(B).sum(axis=0).max() * self._inverse_norm1()
            if not cond < max_condition:
                self._build(old)
                return None
            return B
        self._build(basis)
        return B

    def _inverse_norm1(self) -> float:
        """``‖B⁻¹‖₁`` (largest column sum of ``|B⁻¹|``), from the block form."""
        k, n = self.k, self.n
        if k == 0:
            return 1.0
        X = self.X
        CwX = self.Ct[:k].T @ X  # (n × k): rows at W rows are C_W X
        isw = self.basis < n
        wrows = self.basis[isw]
        # columns of B⁻¹ for uncovered rows R[a]: X[:, a] and -(C_W X)[:, a]
        col_R = np.abs(X).sum(axis=0) + np.abs(CwX[wrows]).sum(axis=0)
        return float(max(col_R.max(initial=0.0), 1.0))

    def refactor(self) -> bool:
        """Recompute ``X`` and ``β`` from the basis (against accumulated round-off). On
        one BLAS thread like the rest: under load a second thread made an LU of
        k = 300 take 0.18 s instead of 3 ms."""
        return self._build(self.basis.copy())

    # -- a final solve
    def solve(self, basis: np.ndarray, rhs: np.ndarray) -> np.ndarray | None:
        """Solve ``B x = rhs`` for ``basis``, which may differ from the current one in one
        position: with the block inverse (one eta update) and two steps of iterative
        refinement; should that not reach round-off, with a fresh LU. None when
        singular."""
        x = self._solve_near(basis, rhs)
        if x is not None:
            return x
        try:
            with warnings.catch_warnings():
                # an ill-conditioned basis is judged by the caller, on the solution's error
                warnings.simplefilter("ignore", scipy.linalg.LinAlgWarning)
                return scipy.linalg.solve(self.matrix(basis), rhs, check_finite=False)
        except (ValueError, np.linalg.LinAlgError):
            return None

    def _solve_near(self, basis: np.ndarray, rhs: np.ndarray) -> np.ndarray | None:
        diff = np.flatnonzero(basis != self.basis)
        if diff.size > 1:
            return None
        if diff.size == 1:
            r = int(diff[0])
            d = self.direction(int(basis[r]))
            if not abs(d[r]) > 1e-12 * (np.abs(d).max() or 1.0):
                return None

            def apply(v):
                y = self.apply_inverse(v)
                t = y[r] / d[r]
                y -= d * t
                y[r] = t
                return y
        else:
            apply = self.apply_inverse
        x = apply(rhs)
        scale = np.abs(rhs).max() + np.abs(self.times(basis, np.abs(x))).max() or 1.0
        for tol in (1e-15, 1e-12, 1e-12):  # refined to round-off, at most twice
            res = rhs - self.times(basis, x)
            if np.abs(res).max() <= tol * scale:
                return x
            x += apply(res)
        res = rhs - self.times(basis, x)
        return x if np.abs(res).max() <= 1e-12 * scale else None
