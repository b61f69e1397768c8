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

The pieces, one idea per module: the basis and its updates (:mod:`~contactlcp.lcp.basis`),
the ratio test with its lexicographic tie-break (:mod:`~contactlcp.lcp.ratio`), the rules
for twin columns (:mod:`~contactlcp.lcp.degeneracy`), the path loop and its stop rules
(:mod:`~contactlcp.lcp.path`), the verification of a verdict on the caller's data
(:mod:`~contactlcp.lcp.verdicts`). This module holds the two drivers: the start of each
path, and the result it ends with.

Both accept a warm start (``start=``, the complementary basis of a nearby solved problem,
e.g. the previous load stage) and the twin columns of a friction LCP (``twins=``).
"""

from __future__ import annotations

import numpy as np

from contactlcp.lcp.basis import single_blas_thread
from contactlcp.lcp.degeneracy import twin_array
from contactlcp.lcp.inputs import as_basis, as_matrix, as_vector, pow2, unscale
from contactlcp.lcp.path import DriveLeaves, End, FullLoad, Path, follow
from contactlcp.lcp.result import (MAX_STEPS, NUMERICAL, RAY, RETURNED, SOLVED, LCPResult,
                                   Tolerances, variable_name)
from contactlcp.lcp.verdicts import confirmed, verified

__all__ = ["lemke", "load_path"]

DEFAULT = Tolerances()


def _var_tol(n: int, tol: Tolerances, scale_q: float, scale_M: float, scale_drive: float):
    """Zero tolerance of every variable: ``w``, ``z``, then the driving variable."""
    return np.concatenate([np.full(n, scale_q), np.full(n, scale_q / scale_M),
                           [scale_drive]]) * tol.zero


def _support_basis(z: np.ndarray, ztol: float) -> np.ndarray:
    """Complementary basis of a solution: ``z_i`` where ``z_i > 0``, else ``w_i``."""
    n = z.size
    return np.where(z > ztol, np.arange(n) + n, np.arange(n))


def _solution(M, q_total, path: Path, basis, algorithm, status, message, parameter,
              load_factor=None, start_steps=0) -> LCPResult:
    """Solution from a complementary index set, solved again from its basis (method.md §5:
    the path decides which links are active; the values come from one solve)."""
    n = path.n
    basis = np.asarray(basis)
    z = np.zeros(n)
    x = path.basis.solve(basis, q_total)
    if x is None:
        status = NUMERICAL
        message += " The final basis is singular; the solution could not be recomputed."
    else:
        isz = basis >= n
        z[basis[isz] - n] = x[isz]
    # round-off below the zero tolerance of z is zero (the residual reports what is left)
    z[(z < 0.0) & (z >= -path.var_tol[n])] = 0.0
    w = M @ z + q_total
    canonical = np.empty(n, dtype=int)  # entry i: i (w_i) or n + i (z_i)
    canonical[basis % n] = basis
    return LCPResult(z=z, w=w, status=status, message=message, steps=path.steps,
                     residual=float(np.abs(np.minimum(z, w)).max()), algorithm=algorithm,
                     record=path.record(), parameter=float(parameter),
                     load_factor=load_factor, start_steps=start_steps, basis=canonical)


def _state(M, q_total, path: Path, algorithm, status, message, parameter, load_factor=None,
           ray=None, start_steps=0) -> LCPResult:
    """Result for a path that did not reach a solution: the current (almost
    complementary) state, with ``w = M z + q_total + (drive term)``."""
    z = path.basis.state_z()
    wq = M @ z + q_total
    w = wq if status == SOLVED else path.basis.state_w()
    return LCPResult(z=z, w=w, status=status, message=message, steps=path.steps,
                     residual=float(np.abs(np.minimum(z, wq)).max()), algorithm=algorithm,
                     record=path.record(), parameter=float(parameter),
                     load_factor=load_factor, ray=ray, start_steps=start_steps,
                     basis=path.basis.basis.copy())


def _closing_basis(path: Path, end: End) -> np.ndarray | None:
    """The complementary basis at the end of a path whose driving variable is zero:
    the driving variable's row (when it is still basic, at round-off) goes to the member
    of the missing pair that keeps the basis regular (largest pivot); None when neither
    can take it."""
    basis = path.basis.basis.copy()
    r = path.basis.row_of[path.drive]
    if r < 0:
        return basis
    if end.entering is None:
        return None
    pair = (end.entering, path.complement(end.entering))
    piv = [abs(path.basis.direction(v)[r]) for v in pair]
    if max(piv) <= 1e-12 * (np.abs(path.basis.inverse_rows(np.array([r]))).max() or 1.0):
        return None
    basis[r] = pair[int(np.argmax(piv))]
    return basis


# --------------------------------------------------------------------------- lemke
@single_blas_thread
def lemke(M, q, covering="ones", *, start=None, twins=None, max_steps: int | None = None,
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
    start : (n,) array_like of int, optional
        Warm start: a complementary basis (``basis`` of a solved result, e.g. of the
        previous load stage). When it solves this ``q`` the result takes no pivot;
        otherwise the path starts from it with the covering ``B e`` (``e`` in the
        coordinates of that basis) instead of ``c``. Should that path not solve the
        problem (or the basis be singular), the cold start follows.
    twins : optional
        The twin columns (pairs ``(j, k)`` with ``M[:, k] == -M[:, j]``, or an array
        ``twin[j] = k``, ``-1`` for none), as a friction LCP has them; found from ``M``
        when not given.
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
        Called with the step count and the path parameter (``p`` or the load factor)
        at least every 64 pivots and after the last, e.g. to drive a progress display.

    Returns
    -------
    LCPResult
        ``status`` is ``"solved"``, ``"ray"`` (``p`` cannot be reduced further: no
        solution on this path; ``ray`` holds the direction), ``"max_steps"`` or
        ``"numerical_failure"``. ``q >= 0`` gives ``z = 0`` in zero steps.
    """
    M = as_matrix(M)
    n = M.shape[0]
    q = as_vector(q, n, "q")
    tol = tolerances or DEFAULT
    if isinstance(covering, str):
        if covering != "ones":
            raise ValueError(f"covering = {covering!r}: expected 'ones' or a vector of {n} numbers")
        c = np.ones(n)
    else:
        c = as_vector(covering, n, "covering")
    start = as_basis(start, n)
    twin = twin_array(twins, M)
    max_steps = 50 * n if max_steps is None else int(max_steps)
    # solve on data normalised by powers of two (exact), so that no decision depends on
    # the units and denormal or huge data cannot overflow; results are scaled back
    sM, sq = pow2(max(M.max(), -M.min())), pow2(np.abs(q).max())
    Ms, qs = M / sM, q / sq

    def attempt(t: Tolerances, warm) -> LCPResult:
        path = Path(Ms, qs, -c, "p", t, _var_tol(n, t, 1.0, 1.0, 1.0 / (np.abs(c).max() or 1.0)),
                    twin, refactor_every, keep_states, progress, sq,
                    reserves_first=twins is not None)
        res = _lemke_on(path, Ms, qs, c, warm, max_steps)
        return verified(unscale(res, sq / sM, sq, sq), M, q, c)

    if start is not None:
        res = confirmed(lambda t: attempt(t, start), tol)
        if res.success:
            return res
        cold = confirmed(lambda t: attempt(t, None), tol)
        cold.message += (f" (A warm start from the given basis ended with status "
                         f"{res.status.value!r}; this is the cold start.)")
        return cold
    return confirmed(lambda t: attempt(t, None), tol)


def _lemke_on(path: Path, M, q, c, start, max_steps) -> LCPResult:
    n = path.n
    wtol = path.var_tol[:n]
    warm = start is not None and path.start(start)
    if warm:
        # the covering B e: in the coordinates of the start basis every row is pressed
        # by p alike, the cold start's e
        beta = path.basis.beta
        path.basis.drive_col = -path.basis.times(start, np.ones(n))
        cover = np.ones(n)
        path.var_tol[2 * n] = path.tol.zero / (np.abs(path.basis.drive_col).max() or 1.0)
        if not (beta < -path.row_tol()).any():
            return _solution(M, q, path, start, "lemke", SOLVED,
                             "The start basis solves the problem (no pivot needed).", 0.0)
        neg = beta < -path.row_tol()
    else:
        beta, cover = q, c
        neg = q < -wtol
        if not neg.any():
            return _solution(M, q, path, np.arange(n), "lemke", SOLVED,
                             "q >= 0: z = 0 solves the problem (no pivot needed).", 0.0)
        bad = neg & (c <= 0.0)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise ValueError(
                f"covering vector: c[{i}] = {c[i]:g} but q[{i}] = {q[i]:g} < 0, so no p >= 0 "
                "makes the start q + c p >= 0 feasible; use c > 0 on every row where q < 0 "
                "(e.g. covering='ones')")
    p0 = float(np.max(-beta[neg] / cover[neg]))
    at_p0 = beta + cover * p0
    rtol = path.row_tol()
    infeasible = at_p0 < -rtol
    if infeasible.any():
        i = int(np.flatnonzero(infeasible)[0])
        raise ValueError(
            f"covering vector: at the smallest feasible start p = {p0:g}, "
            f"row {i} has q + c p = {at_p0[i]:g} < 0 (c[{i}] = {c[i]:g} is negative); "
            "use a covering vector that is positive where q < 0 and non-negative elsewhere")
    # first pivot: p enters at the row that becomes feasible last (lexicographically)
    cand = np.flatnonzero((cover > 0.0) & (at_p0 <= rtol))
    row = path.lex.choose(path.basis, cand, cover[cand], path.tol.lex)
    leaving = path.pivot(row, path.drive, -cover, p0)
    end = follow(path, path.complement(leaving), DriveLeaves(), max_steps)
    p = path.drive_value()
    p_shown = p * path.drive_unit
    if end.status == SOLVED:
        msg = f"Solved in {path.steps} pivots: the covering parameter p reached 0."
        basis = _closing_basis(path, end)
        if basis is None:
            return _state(M, q, path, "lemke", SOLVED, msg, 0.0)
        return _solution(M, q, path, basis, "lemke", SOLVED, msg, 0.0)
    if end.status == RAY:
        ray = path.ray(end.entering, end.d)
        msg = (f"Ray after {path.steps} pivots at p = {p_shown:.6g}: "
               f"{variable_name(end.entering, n, 'p')} can grow without bound and nothing "
               "blocks it, so p cannot be reduced further; the LCP has no solution "
               "reachable by this path.")
        return _state(M, q, path, "lemke", RAY, msg, p, ray=ray)
    if end.status == MAX_STEPS:
        msg = (f"Stopped at the step limit ({max_steps} pivots) before the path ended "
               f"(p = {p_shown:.6g}).")
        return _state(M, q, path, "lemke", MAX_STEPS, msg, p)
    msg = f"Numerical failure after {path.steps} pivots: the basis became singular."
    return _state(M, q, path, "lemke", NUMERICAL, msg, p)


# ----------------------------------------------------------------------- load path
@single_blas_thread
def load_path(M, q_load, q_fixed=None, *, z_start=None, start=None, twins=None,
              max_steps: int | None = None, tolerances: Tolerances | None = None,
              keep_states: bool = False, refactor_every: int | None = None,
              progress=None) -> LCPResult:
    """Follow ``w = M z + q_fixed + λ q_load`` from ``λ = 0`` to ``λ = 1`` (method.md §5).

    The increasing-load algorithm: only ``q_load`` grows; ``q_fixed`` (e.g. from initial
    gaps) stays. The path starts from the solution at ``λ = 0``: for ``q_fixed = None``
    (zero) that is ``z = 0`` with every ``w = 0``, fully degenerate. Otherwise it is, in
    this order: the basis ``start`` (warm start: the complementary basis of the solution
    at ``λ = 0``, e.g. the end of the previous load stage, used when it is regular and
    feasible), the state ``z_start`` (a solution of the LCP ``(M, q_fixed)``, e.g. every
    gap open by its initial value; checked; used when its basis is regular), or else
    the solution found by :func:`lemke` on ``(M, q_fixed)`` or, should that fail, by
    following ``q_fixed`` itself as a load from zero (those pivots are ``start_steps``).
    Each pivot is an event at a load factor ``λ_k`` (``history``), and between events the
    solution is linear in ``λ``. ``twins`` and the other options as for :func:`lemke`.

    Returns
    -------
    LCPResult
        ``status`` ``"solved"`` with ``load_factor == 1``; ``"ray"`` with the load factor
        at which the path became unbounded and the direction in ``ray``; ``"returned"``
        (the path came back to ``λ = 0``); ``"max_steps"`` or ``"numerical_failure"``.
    """
    M = as_matrix(M)
    n = M.shape[0]
    q_load = as_vector(q_load, n, "q_load")
    q_fixed = np.zeros(n) if q_fixed is None else as_vector(q_fixed, n, "q_fixed")
    tol = tolerances or DEFAULT
    start = as_basis(start, n)
    twin = twin_array(twins, M)
    max_steps = 50 * n if max_steps is None else int(max_steps)
    sM = pow2(max(M.max(), -M.min()))
    sq = pow2(max(np.abs(q_load).max(), np.abs(q_fixed).max()))
    if z_start is not None:
        z_start = as_vector(z_start, n, "z_start") * (sM / sq)
        _check_z_start(M / sM, q_fixed / sq, z_start)

    def attempt(t: Tolerances) -> LCPResult:
        res = _load_path_scaled(M / sM, q_load / sq, q_fixed / sq, z_start, start, twin, t,
                                max_steps, keep_states, refactor_every, progress,
                                reserves_first=twins is not None)
        res = unscale(res, sq / sM, sq, 1.0)
        lam = 1.0 if res.load_factor is None else res.load_factor
        return verified(res, M, q_fixed + lam * q_load, -q_load)

    return confirmed(attempt, tol)


def _check_z_start(M, q_fixed, z0) -> None:
    """``z_start`` must solve the LCP at zero load, judged with the default tolerance
    against the size of the terms of ``M z0 + q_fixed``: in a contact LCP ``w0`` is
    ``R g0 − R g0``, zero up to the round-off of ``R g0``, which can exceed ``max|q|``
    many times (large gaps)."""
    w0 = M @ z0 + q_fixed
    check = DEFAULT.zero
    wscale = np.maximum(np.abs(M) @ np.abs(z0), np.abs(q_fixed).max(initial=0.0))
    zscale = max(float(np.abs(z0).max(initial=0.0)), 1.0)
    zbad, wbad = check * zscale, check * np.maximum(wscale, 1.0)
    if z0.min() < -zbad or np.any(w0 < -wbad) or np.any((z0 > zbad) & (w0 > wbad)):
        i = int(np.argmax(np.abs(np.minimum(z0, w0))))
        raise ValueError(
            f"z_start is not a solution of the LCP at load factor 0 (M, q_fixed): "
            f"row {i} has z = {z0[i]:g}, w = {w0[i]:g}; pass the state at zero load "
            "(e.g. every gap open by its initial value) or leave z_start out")


def _start_load_path(path: Path, M, q_fixed, z_start, start, tol, refactor_every):
    """Put the path on the solution at ``λ = 0``. Returns ``(start_steps, None)``, or
    ``(start_steps, result)`` when there is no usable start."""
    n = path.n
    if start is not None and path.start(start):
        if path.clean():
            return 0, None
    if z_start is not None and path.start(_support_basis(z_start, path.var_tol[n])):
        # the given state exactly, not B⁻¹ q_fixed: when the zero-load state is not
        # unique (a body that can move within its gaps) the basis is nearly singular
        # and the solve would return another member of that family, chosen by round-off
        x0 = np.concatenate([np.maximum(M @ z_start + q_fixed, 0.0), z_start])
        path.basis.beta = x0[path.basis.basis].copy()
        path.clean()
        return 0, None
    if not np.any(q_fixed < -path.var_tol[:n]):
        path.start(np.arange(n))
        return 0, None
    # the state at zero load: Lemke on the fixed part; failing that, the fixed part
    # itself followed as a load from zero
    given = path.twin if path.reserves_first else None  # found again, as the caller's were
    found = lemke(M, q_fixed, tolerances=tol, refactor_every=refactor_every, twins=given)
    steps = found.steps
    if not found.success:
        found = load_path(M, q_fixed, tolerances=tol, refactor_every=refactor_every,
                          twins=given)
        steps += found.steps
    # start basis from the support of the solution (z basic where positive): Lemke's
    # own final basis may carry degenerate z's that make a poor reference
    if found.success and (path.start(_support_basis(found.z, path.var_tol[n]))
                          or path.start(found.basis)):
        return steps, None
    if not found.success:
        msg = "No solution at load factor 0 (the fixed part q_fixed alone): " + found.message
        status, ray = found.status, found.ray
    else:
        msg = ("The state at load factor 0 was found, but its basis is nearly singular "
               "(condition above 1e12): the solution at zero load is not unique, so the "
               "path cannot start from it reliably.")
        status, ray = NUMERICAL, None
    return steps, LCPResult(z=found.z, w=found.w, status=status, steps=0,
                            residual=found.residual, message=msg, algorithm="load_path",
                            parameter=0.0, load_factor=0.0, start_steps=steps, ray=ray)


def _load_path_scaled(M, q_load, q_fixed, z_start, start, twin, tol, max_steps,
                      keep_states, refactor_every, progress=None,
                      reserves_first=False) -> LCPResult:
    """:func:`load_path` on data normalised to ``max|M| ~ max|q| ~ 1``."""
    n = M.shape[0]
    path = Path(M, q_fixed, -q_load, "lambda", tol, _var_tol(n, tol, 1.0, 1.0, 1.0), twin,
                refactor_every, keep_states, progress, reserves_first=reserves_first)
    start_steps, failed = _start_load_path(path, M, q_fixed, z_start, start, tol,
                                           refactor_every)
    if failed is not None:
        return failed
    # When the path comes back to λ = 0 it stands on another solution at zero load (they
    # are not unique when pairs are open: their slip is free). Start again from there,
    # with that basis as the new lexicographic reference; a start seen before ends it.
    seen = {path.basis.basis.tobytes()}
    while True:
        end = follow(path, path.drive, FullLoad(), max_steps)
        if end.status != RETURNED or path.basis.basis.tobytes() in seen:
            break
        seen.add(path.basis.basis.tobytes())
        if not path.start(path.basis.basis.copy()):
            break
    lam = path.drive_value()
    q_now = q_fixed + lam * q_load
    if end.status == SOLVED:
        # the complementary set at λ = 1: the basis without λ, plus the entering variable
        basis = path.basis.basis.copy()
        if end.entering != path.drive:
            basis[path.basis.row_of[path.drive]] = end.entering
        msg = (f"Solved in {path.steps} pivots: the load factor reached 1"
               + (f" (after {start_steps} pivots for the fixed part)." if start_steps else "."))
        return _solution(M, q_fixed + q_load, path, basis, "load_path", SOLVED, msg, 1.0,
                         load_factor=1.0, start_steps=start_steps)
    if end.status == RAY:
        ray = path.ray(end.entering, end.d)
        msg = (f"Ray after {path.steps} pivots at load factor {lam:.6g}: "
               f"{variable_name(end.entering, n, 'lambda')} can grow without bound while the "
               f"load factor changes by {ray.parameter:.3g} per unit; the load factor cannot "
               "be increased further along this path.")
        return _state(M, q_now, path, "load_path", RAY, msg, lam, load_factor=lam, ray=ray,
                      start_steps=start_steps)
    if end.status == RETURNED:
        top = float(path.record().parameter.max(initial=0.0))
        msg = (f"The path turned back and returned to load factor 0 after {path.steps} "
               f"pivots (largest load factor reached: {top:.6g}); there is no continuation "
               "to full load along this path (the LCP may have no solution, or several).")
    elif end.status == MAX_STEPS:
        msg = f"Stopped at the step limit ({max_steps} pivots) at load factor {lam:.6g}."
    else:
        msg = f"Numerical failure after {path.steps} pivots at load factor {lam:.6g}."
    return _state(M, q_now, path, "load_path", end.status, msg, lam, load_factor=lam,
                  start_steps=start_steps)
