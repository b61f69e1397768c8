"""Rules for LCPs of the friction type (method.md eq. 8), whose columns of ``z_t⁺`` and
``z_t⁻`` of a pair are exact negatives of each other: *twins*.

For an open pair the slip is free, and both rules keep the path from stopping on that
free slip (a spurious ray ``z_t⁺ = z_t⁻ = θ``) where the physics is that the pair opens:

* :func:`pass_over` -- a tied ``w_j`` whose complement ``z_j`` has a basic twin is passed
  over when another tied row can leave;
* :func:`twin_swap` -- should such a ray be reached anyway with the twin at zero, the
  twins swap places in a zero-length pivot and the path goes on.

The twins are known exactly by whoever built the LCP (``twins=`` of the solvers; the
contact layer builds them as ``±`` copies); :func:`opposite_columns` finds them in a bare
LCP.
"""

from __future__ import annotations

import functools

import numpy as np

from contactlcp.lcp import kernels

__all__ = ["twin_array", "opposite_columns", "pass_over", "twin_swap_row"]


def twin_array(twins, M: np.ndarray) -> np.ndarray:
    """``twin[j] = k`` (``-1``: none) from ``twins``: None (found by
    :func:`opposite_columns`), an array of ``n`` such entries, or ``(j, k)`` pairs.
    Given twins are checked: their columns must be exact negatives."""
    n = M.shape[0]
    if twins is None:
        return opposite_columns(M, 1e-12)
    arr = np.asarray(twins)
    if arr.ndim == 2 or (arr.ndim == 1 and arr.size == 0):
        pairs = arr.reshape(-1, 2).astype(int)
        twin = np.full(n, -1)
        if pairs.size:
            if pairs.min() < 0 or pairs.max() >= n:
                raise ValueError(f"twins: column numbers must be in 0..{n - 1}")
            twin[pairs[:, 0]], twin[pairs[:, 1]] = pairs[:, 1], pairs[:, 0]
    elif arr.ndim == 1 and arr.size == n:
        twin = arr.astype(int)
        if twin.max(initial=-1) >= n or twin.min(initial=-1) < -1:
            raise ValueError(f"twins: entries must be -1 or a column number in 0..{n - 1}")
    else:
        raise ValueError(f"twins: expected (j, k) pairs or an array of {n} entries "
                         f"(-1 for no twin), got shape {arr.shape}")
    j = np.flatnonzero(twin >= 0)
    if j.size:
        if np.any(twin[twin[j]] != j) or np.any(twin[j] == j):
            raise ValueError("twins: every twin relation must be mutual, between two columns")
        scale = np.abs(M).max() or 1.0
        bad = np.abs(M[:, j] + M[:, twin[j]]).max(axis=0) > 1e-12 * scale
        if bad.any():
            k = int(j[np.flatnonzero(bad)[0]])
            raise ValueError(f"twins: columns {k} and {twin[k]} of M are not exact negatives")
    return twin


def opposite_columns(M: np.ndarray, rtol: float) -> np.ndarray:
    """``twin[j] = k`` where column ``k`` of ``M`` is exactly ``-M[:, j]`` (else -1).

    Found in O(n²) through a random projection of the columns, then checked entry by
    entry (:func:`~contactlcp.lcp.kernels.opposite_columns`). Zero columns have no twin."""
    M = np.ascontiguousarray(M, dtype=float)
    twin = np.empty(M.shape[1], dtype=np.int64)
    kernels.opposite_columns(M, _projection(M.shape[0]) @ M, rtol, twin)
    return twin


@functools.lru_cache(maxsize=8)
def _projection(n: int) -> np.ndarray:
    """A fixed random vector of length ``n`` (the same on every run)."""
    v = np.random.default_rng(20261213).standard_normal(n)
    v.flags.writeable = False
    return v


def pass_over(twin: np.ndarray, basis: np.ndarray, row_of: np.ndarray, tied: np.ndarray,
              entering: int) -> np.ndarray:
    """The tied rows that may leave: without the ``w_j`` whose ``z_j`` has a twin that is
    basic after this pivot (or is the entering variable), unless all are such
    (:func:`~contactlcp.lcp.kernels.pass_over`)."""
    if tied.size < 2:
        return tied
    out = np.empty(tied.size, dtype=np.int64)
    m = kernels.pass_over(twin, basis, row_of, np.ascontiguousarray(tied, dtype=np.int64),
                          tied.size, entering, out)
    return out[:m]


def twin_swap_row(twin: np.ndarray, row_of: np.ndarray, beta: np.ndarray,
                  var_tol: np.ndarray, entering: int) -> int:
    """Row of the basic twin, at zero, of an entering ``z`` that nothing blocks (``-1``
    when there is none): there the twins swap places in a zero-length pivot."""
    n = twin.size
    if not n <= entering < 2 * n:
        return -1
    tw = twin[entering - n]
    if tw < 0:
        return -1
    r = row_of[tw + n]
    return int(r) if r >= 0 and beta[r] <= var_tol[tw + n] else -1
