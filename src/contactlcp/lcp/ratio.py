"""The ratio test: which basic variable blocks the entering one first.

:func:`min_ratio` finds the step length and the rows tied at it; :class:`Lexicographic`
breaks the tie. Together they are the ratio test of the right-hand side perturbed by
``B₀ (ε e + ε² e₁ + ε³ e₂ + …)`` (``B₀`` the starting basis, the *reference*), under which
every tie is strict, the rows ``[β, B⁻¹B₀e, B⁻¹B₀]`` stay lexicographically positive and
no basis can repeat: the path is finite (method.md §5).
"""

from __future__ import annotations

import numpy as np

from contactlcp.lcp import kernels

__all__ = ["min_ratio", "Lexicographic"]


def min_ratio(beta: np.ndarray, d: np.ndarray, row_tol: np.ndarray, pivot: float):
    """Minimum-ratio test for ``β - t d >= 0``: ``(t, tied rows)`` or None (no row blocks).

    Entries ``d_i <= pivot * max|d|`` are not pivots. Rows are tied when their values at
    the minimum step are all within their tolerance ``row_tol`` of zero
    (:func:`~contactlcp.lcp.kernels.min_ratio`)."""
    tied = np.empty(d.size, dtype=np.int64)
    t, m = kernels.min_ratio(beta, d, np.ascontiguousarray(row_tol, dtype=float), pivot, tied)
    return None if m == 0 else (float(t), tied[:m])


class Lexicographic:
    """Lexicographic tie-break against a reference basis ``B₀`` (None: the identity)."""

    def __init__(self, B0: np.ndarray | None = None):
        if B0 is not None and np.array_equal(B0, np.eye(B0.shape[0])):
            B0 = None
        self.B0 = B0
        self.B0e = None if B0 is None else B0.sum(axis=1)

    def choose(self, Binv_rows: np.ndarray, rows: np.ndarray, denom: np.ndarray,
               lex: float) -> int:
        """Row (of ``rows``, tied in ``β``) whose ``[B⁻¹B₀e, B⁻¹B₀]`` row divided by
        ``denom`` is lexicographically smallest; ``Binv_rows`` are those rows of ``B⁻¹``.

        The ``ε e`` column comes first: an infinitesimal uniform pre-compression of every
        row (physical: it opens a pair before its friction reserve runs out, and keeps
        the perturbed problem at zero load from having other solutions); then the
        classical terms, which make every tie strict. Entries equal up to round-off
        compare equal: ``lex`` relative to the size of the rows."""
        if rows.size == 1:
            return int(rows[0])
        n = Binv_rows.shape[1]
        B0 = self.B0
        size = np.abs(Binv_rows).max() * (1.0 if B0 is None else np.abs(B0).max())
        tol = lex * size * n / np.abs(denom).min()
        keep = np.arange(rows.size)
        first = Binv_rows @ (np.ones(n) if B0 is None else self.B0e) / denom
        keep = keep[first <= first.min() + tol]
        j0, block = 0, 64
        while keep.size > 1 and j0 < n:
            cols = slice(j0, min(j0 + block, n))
            X = (Binv_rows[keep, cols] if B0 is None else Binv_rows[keep] @ B0[:, cols])
            X = X / denom[keep, None]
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
