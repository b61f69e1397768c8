"""Verdicts of the LCP engine confirmed on the caller's own data.

A path that ends "solved" is verified on the original ``M`` and ``q`` (:func:`lcp_error`),
and a ray's direction likewise (:func:`ray_error`); otherwise the outcome is a numerical
failure. A ray or a failure is run once more with tight tolerances (:func:`confirmed`),
since a pivot below the default tolerance can be real in an ill-conditioned problem.
"""

from __future__ import annotations

import numpy as np

from contactlcp.lcp.result import NUMERICAL, RAY, SOLVED, LCPResult, Ray, Tolerances

__all__ = ["lcp_error", "ray_error", "verified", "confirmed", "VERIFY", "TIGHT"]

#: a "solved" result must satisfy the LCP on the caller's own ``M`` and ``q`` to this,
#: relative (see :func:`lcp_error`); a ray's direction likewise
VERIFY = 1e-8
#: a solution with a larger relative error is run once more (see :func:`confirmed`)
ACCURATE = 1e-12
#: the tolerances of the confirming second run after a ray, with refined directions
TIGHT = Tolerances(zero=1e-14, pivot=1e-14, lex=1e-14, refine=True)


def lcp_error(M: np.ndarray, q: np.ndarray, z: np.ndarray) -> float:
    """Relative error of ``z`` as a solution of ``w = M z + q ≥ 0, z ≥ 0, wᵀz = 0`` on
    the given data: the largest of the negative parts of ``z`` and ``w`` and of
    ``min(z, w)``, each against its scale (``w``: ``max(max|q|, max |M||z|)``, the size
    of the terms whose round-off it carries; ``z``: ``max(max|z|, max|q| / max|M|)``)."""
    w = M @ z + q
    sM = float(np.abs(M).max(initial=0.0))
    ws = max(float(np.abs(q).max(initial=0.0)), float((np.abs(M) @ np.abs(z)).max(initial=0.0)),
             1e-300)
    zs = max(float(np.abs(z).max(initial=0.0)), ws / sM if sM > 0 else 0.0, 1e-300)
    if not (np.all(np.isfinite(z)) and np.all(np.isfinite(w))):
        return np.inf
    return float(max(max(0.0, -z.min(initial=0.0)) / zs, max(0.0, -w.min(initial=0.0)) / ws,
                     np.abs(np.minimum(z / zs, w / ws)).max(initial=0.0)))


def ray_error(M: np.ndarray, c: np.ndarray, ray: Ray) -> float:
    """Relative error of a ray's direction on the given data: ``dz ≥ 0``, the basic
    ``w`` along it ``≥ 0``, and ``dw = M dz + c dp``."""
    dz, dw, dp = ray.z, ray.w, ray.parameter
    scale = max(float((np.abs(M) @ np.abs(dz)).max(initial=0.0))
                + float(np.abs(c).max(initial=0.0)) * abs(dp), 1e-300)
    zs = max(float(np.abs(dz).max(initial=0.0)), 1e-300)
    recomputed = M @ dz + c * dp
    return float(max(max(0.0, -dz.min(initial=0.0)) / zs,
                     max(0.0, -dw.min(initial=0.0)) / scale,
                     np.abs(recomputed - dw).max(initial=0.0) / scale))


def verified(res: LCPResult, M, q, c) -> LCPResult:
    """A "solved" that does not solve the caller's problem, or a ray whose direction
    does not hold on it, is a numerical failure: the data are numerically singular.
    ``res.error`` is set to the relative error of the solution (:func:`lcp_error`)."""
    if res.status == SOLVED:
        err = res.error = lcp_error(M, q, res.z)
        if not err <= VERIFY:
            res.status = NUMERICAL
            res.message = (f"The path ended, but its z does not solve the LCP on the given "
                           f"data (relative error {err:.2e} > {VERIFY:.0e}): the problem is "
                           "numerically singular or too ill-conditioned for its tolerances.")
    elif res.status == RAY and res.ray is not None:
        err = ray_error(M, c, res.ray)
        if not err <= VERIFY:
            res.status = NUMERICAL
            res.message = (f"The path ended on a ray whose direction does not hold on the "
                           f"given data (relative error {err:.2e}): a numerical failure, "
                           "not a proof that no solution exists.")
    return res


def confirmed(attempt, tol: Tolerances) -> LCPResult:
    """Run ``attempt(tol)``; a ray or a numerical failure is run once more with tight
    tolerances, and a solution found then (verified on the data) is taken: a pivot
    below the default tolerance can be real in an ill-conditioned problem (an SPD
    problem of condition 5e11 ended on a "ray" although it always has a solution).
    A solution whose error is above :data:`ACCURATE` is run once more too, and the
    more accurate of the two taken (the Hilbert matrix of order 8 with q = -M e: the
    load path ended on a neighbouring basis, error 8.6e-11 and z off by 1.0; the
    confirming run, 8e-17)."""
    res = attempt(tol)
    if res.status == SOLVED and tol != TIGHT and not res.error <= ACCURATE:
        again = attempt(TIGHT)
        return again if again.status == SOLVED and again.error < res.error else res
    if res.status in (RAY, NUMERICAL) and tol != TIGHT:
        again = attempt(TIGHT)
        if again.status == SOLVED:
            again.message += (f" (A first run with the default tolerances ended with status "
                              f"{res.status.value!r}; this one used tolerances of 1e-14 and refined directions.)")
            return again
        if res.status == NUMERICAL and again.status == RAY:
            return again
    return res
