"""The basis of a complementary pivoting path: its factorisation, updates and solves.

The system is ``A x = b`` with the columns ``e_i`` (``w_i``), ``-M[:, j]`` (``z_j``) and
``a_drive`` (the driving variable), numbered ``0..n-1``, ``n..2n-1`` and ``2n``; a basis
is one variable per row. :class:`Basis` keeps the dense inverse ``B⁻¹`` and the basic
values ``β = B⁻¹ b``: a pivot is one rank-one update of ``B⁻¹`` (BLAS ``dger``, O(n²)),
a direction ``B⁻¹ a`` one matrix-vector product. ``B⁻¹`` is recomputed from an LU of
``B`` on request (:meth:`Basis.refactor`, against accumulated round-off).
"""

from __future__ import annotations

import contextlib
import functools
import warnings

import numpy as np
import scipy.linalg
from scipy.linalg.blas import dger
from threadpoolctl import ThreadpoolController

__all__ = ["Basis", "one_blas_thread", "all_blas_threads"]


@functools.cache
def _blas() -> ThreadpoolController:
    return ThreadpoolController()  # created after numpy and scipy have loaded their BLAS


def one_blas_thread():
    """A step is two level-2 BLAS calls on an n × n array (O(n²), memory-bound): more
    threads only add synchronisation (measured 5× slower at n = 1000 with two threads).
    The O(n³) refactorisations get all threads back (:func:`all_blas_threads`)."""
    try:
        return _blas().limit(limits=1, user_api="blas")
    except Exception:  # no controllable BLAS: nothing to limit
        return contextlib.nullcontext()


def all_blas_threads():
    try:
        return _blas().limit(limits=None, user_api="blas")
    except Exception:
        return contextlib.nullcontext()


class Basis:
    """A basis of ``[I, -M, a_drive]``, its inverse and the basic values ``β = B⁻¹ b``.

    ``basis[r]`` is the variable of row ``r``, ``row_of[v]`` the row of variable ``v``
    (``-1`` when nonbasic). Starts as the all-``w`` basis, ``B = I``."""

    def __init__(self, M: np.ndarray, b: np.ndarray, drive_col: np.ndarray):
        n = M.shape[0]
        self.n = n
        self.negMT = np.ascontiguousarray(-M.T)  # row j = column of z_j in A
        self.b = b
        self.drive_col = drive_col
        self.basis = np.arange(n)
        self.row_of = np.full(2 * n + 1, -1)
        self.row_of[:n] = np.arange(n)
        self.Binv = np.eye(n)
        self.beta = b.copy()
        self.since_refactor = 0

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
        """``B x`` for the basis matrix of ``basis`` without forming it (O(n²))."""
        n = self.n
        out = np.zeros(n)
        isw = basis < n
        out[basis[isw]] += x[isw]
        isz = (basis >= n) & (basis < 2 * n)
        if isz.any():
            out += self.negMT[basis[isz] - n].T @ x[isz]
        isd = basis == 2 * n
        if isd.any():
            out += self.drive_col * x[isd].sum()
        return out

    # -- solves with the current basis
    def direction(self, var: int) -> np.ndarray:
        """``d = B⁻¹ a_var``: basic values move as ``β - t d`` when ``var = t``."""
        if var < self.n:
            return np.array(self.Binv[:, var])
        return self.Binv @ self.column(var)

    def inverse_rows(self, rows: np.ndarray) -> np.ndarray:
        """Rows ``rows`` of ``B⁻¹`` (for the lexicographic ratio test)."""
        return self.Binv[rows, :]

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
        """``entering`` takes ``row`` at the value ``t`` (``d = B⁻¹ a_entering``); returns
        the variable that left."""
        leaving = int(self.basis[row])
        self.beta -= t * d
        self.beta[row] = t
        pivot_row = self.Binv[row, :] / d[row]
        dger(-1.0, pivot_row, d, a=self.Binv.T, overwrite_a=1)  # in place: Binv.T is F-ordered
        self.Binv[row, :] = pivot_row
        self.basis[row] = entering
        self.row_of[leaving] = -1
        self.row_of[entering] = row
        self.since_refactor += 1
        return leaving

    def _factor(self, basis):
        """LU factors of the basis matrix, or None when it is singular."""
        B = self.matrix(basis)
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

    def reset(self, basis: np.ndarray, max_condition: float = 1e12) -> np.ndarray | None:
        """Make ``basis`` the current basis; returns its matrix (None for the identity),
        or None and no change when it is singular or its condition number (1-norm)
        exceeds ``max_condition``."""
        basis = np.asarray(basis)
        if np.array_equal(basis, np.arange(self.n)):  # all w: nothing to factor
            self.basis = basis.copy()
            self.row_of[:] = -1
            self.row_of[self.basis] = np.arange(self.n)
            self.Binv = np.eye(self.n)
            self.beta = self.b.copy()
            self.since_refactor = 0
            return np.eye(self.n)
        lu, B = self._factor(basis)
        if lu is None:
            return None
        Binv = scipy.linalg.lu_solve(lu, np.eye(self.n))
        cond = np.abs(B).sum(axis=0).max() * np.abs(Binv).sum(axis=0).max()
        if not cond < max_condition:
            return None
        self._load(basis, lu, Binv)
        return B

    def refactor(self) -> bool:
        """Recompute ``B⁻¹`` and ``β`` from the basis (against accumulated round-off)."""
        with all_blas_threads():
            lu, _ = self._factor(self.basis)
            if lu is None:
                return False
            self._load(self.basis, lu)
        return True

    # -- a final solve
    def solve(self, basis: np.ndarray, rhs: np.ndarray) -> np.ndarray | None:
        """Solve ``B x = rhs`` for ``basis``, which may differ from the current one in one
        row: with ``B⁻¹`` (one eta update) and two steps of iterative refinement, O(n²);
        should that not reach round-off, with a fresh LU. None when singular."""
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
        Binv = self.Binv
        if diff.size == 1:
            r = int(diff[0])
            d = self.direction(int(basis[r]))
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
            x += apply(rhs - self.times(basis, x))
        res = np.abs(rhs - self.times(basis, x)).max()
        scale = np.abs(rhs).max() + np.abs(self.times(basis, np.abs(x))).max()
        return x if res <= 1e-12 * (scale or 1.0) else None
