"""The ratio test: which basic variable blocks the entering one first.

:func:`min_ratio` finds the step length and the rows tied at it; :class:`Lexicographic`
breaks the tie. Together they are the ratio test of the right-hand side perturbed by
``B₀ (ε e + ε² e₁ + ε³ e₂ + …)`` (``B₀`` the starting basis, the *reference*), under which
every tie is strict, the rows ``[β, B⁻¹B₀e, B⁻¹B₀]`` stay lexicographically positive and
no basis can repeat: the path is finite (method.md §5).
"""

from __future__ import annotations

import functools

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


@functools.lru_cache(maxsize=8)
def _natural(n: int) -> np.ndarray:
    order = np.arange(n, dtype=np.int64)
    order.flags.writeable = False
    return order


class Lexicographic:
    """Lexicographic tie-break against a reference basis ``B₀`` (n × n, the matrix of the
    variables ``reference``; None: the identity, all ``w``), its columns taken in the
    order :attr:`order`: with ``twin``, those of the friction reserves (a ``w_j`` whose
    ``z_j`` has a twin) first, then the others; without, in their natural order.

    That order decides the tie that the rows of eq. (8) make exactly: for a pair slipping
    in ``-t`` (``x_t⁻ = 0``) they give ``x_t⁺ = 2a x_n + 2(1 − a) ε`` with
    ``a = f / max(1, f)``, so the ``ε e`` term opens the pair first for ``f < 1`` but
    ties for ``f ≥ 1``. The next term that differs between the two rows is the column of
    the pair's own reserve (coefficient +1: the normal force reaches zero first, the pair
    opens) or of its normal force (−2a: the reserve runs out first, and the pair's free
    slip is then a spurious ray). Reserves first makes the lexicographic rule itself open
    the pair; in the natural order the pass-over rule had to overrule it (measured on
    the load-path campaign: in 4256 of 12375 ties, each time leaving the lexicographic
    order; 7 with this order)."""

    def __init__(self, n: int, B0: np.ndarray | None = None,
                 reference: np.ndarray | None = None, twin: np.ndarray | None = None):
        if B0 is not None and np.array_equal(B0, np.eye(B0.shape[0])):
            B0 = None
        self.has_B0 = B0 is not None
        self.B0 = np.zeros((1, 1)) if B0 is None else np.ascontiguousarray(B0)
        self.B0e = np.zeros(1) if B0 is None else self.B0.sum(axis=1)
        self.absB0e = np.zeros(1) if B0 is None else np.abs(self.B0).sum(axis=1)
        self.B0max = 1.0 if B0 is None else float(np.abs(self.B0).max())
        if twin is None:
            self.order = _natural(n)
            return
        ref = np.arange(n) if reference is None else np.asarray(reference)
        reserve = ref < n
        reserve[reserve] = twin[ref[reserve]] >= 0
        self.order = np.concatenate([np.flatnonzero(reserve),
                                     np.flatnonzero(~reserve)]).astype(np.int64)

    def choose(self, basis, rows: np.ndarray, denom: np.ndarray, lex: float) -> int:
        """Position (of ``rows``, tied in ``β``) whose ``[B⁻¹B₀e, B⁻¹B₀]`` row divided by
        ``denom`` is lexicographically smallest (``basis`` a
        :class:`~contactlcp.lcp.basis.Basis`; :func:`~contactlcp.lcp.kernels.lex_choose`).

        The ``ε e`` column comes first: an infinitesimal uniform pre-compression of every
        row (physical: it opens a pair before its friction reserve runs out, and keeps
        the perturbed problem at zero load from having other solutions); then the
        classical terms, which make every tie strict. Entries equal up to round-off
        compare equal: ``lex`` relative to the size of the rows."""
        m = rows.size
        if m == 1:
            return int(rows[0])
        b = basis
        rows = np.ascontiguousarray(rows, dtype=np.int64)
        return int(kernels.lex_choose(
            rows, m, np.ascontiguousarray(denom, dtype=float), lex, b.n, b.k, b._X, b.Ct,
            b.R, b.basis, b.pos_blk, self.has_B0, self.B0, self.B0e, self.absB0e,
            self.B0max, self.order,
            np.empty((m, b.n)), np.empty(m, dtype=np.int64), np.empty(m)))
