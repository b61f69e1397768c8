"""Checks of the solvers' inputs and the exact normalisation of their data."""

from __future__ import annotations

import numpy as np

from contactlcp.lcp.result import SOLVED, LCPResult, Ray

__all__ = ["as_matrix", "as_vector", "as_basis", "pow2", "unscale"]


def as_matrix(M) -> np.ndarray:
    """``M`` as a float array (not copied when it is one: the solvers never write to it),
    checked: square, non-empty, finite."""
    try:
        M = np.asarray(M, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"M must be a square array of numbers: {exc}") from None
    if M.ndim != 2 or M.shape[0] != M.shape[1] or M.shape[0] == 0:
        raise ValueError(f"M must be a non-empty square matrix, got shape {M.shape}")
    if not (np.isfinite(M.max()) and np.isfinite(M.min())):  # NaN and ±inf propagate
        i, j = np.argwhere(~np.isfinite(M))[0]
        raise ValueError(f"M[{i}, {j}] = {M[i, j]}: every entry of M must be finite")
    return M


def as_vector(v, n: int, name: str) -> np.ndarray:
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


def as_basis(start, n: int) -> np.ndarray | None:
    """A complementary basis: ``n`` variable numbers holding, for every ``i``, either
    ``i`` (``w_i``) or ``n + i`` (``z_i``), in any order (as :attr:`LCPResult.basis` of a
    solved result). Returned in the canonical order: entry ``i`` is ``i`` or ``n + i``."""
    if start is None:
        return None
    try:
        b = np.array(start, dtype=int).reshape(-1)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"start must be a basis of variable numbers: {exc}") from None
    if b.size != n:
        raise ValueError(f"start has {b.size} entries; a basis of this LCP has {n}")
    bad = (b < 0) | (b >= 2 * n)
    if bad.any():
        k = int(np.flatnonzero(bad)[0])
        raise ValueError(f"start[{k}] = {b[k]}: variable numbers of a complementary basis are "
                         f"0..{2 * n - 1} (w then z); pass the basis of a solved result")
    count = np.bincount(b % n, minlength=n)
    if count.max() > 1:
        i = int(np.argmax(count))
        raise ValueError(f"start holds both w[{i}] and z[{i}] (or one twice): a complementary "
                         "basis has one of each pair; pass the basis of a solved result")
    out = np.empty(n, dtype=int)
    out[b % n] = b
    return out


def pow2(x: float) -> float:
    """The power of two nearest to ``x`` (1 for zero): dividing by it is exact."""
    return float(2.0 ** np.round(np.log2(x))) if x > 0.0 else 1.0


def unscale(res: LCPResult, z_unit: float, w_unit: float, p_unit: float) -> LCPResult:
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
    if res.record is not None:
        res.record = res.record.scaled(z_unit, p_unit)
    if res.ray is not None:
        r = res.ray
        res.ray = Ray(r.entering, r.z * z_unit, r.w * w_unit, r.parameter * p_unit, r.drive)
    return res
