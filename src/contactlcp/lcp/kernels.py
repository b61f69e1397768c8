"""Compiled kernels of the engine (numba): the block-basis arithmetic and the plain step.

Every formula of :class:`~contactlcp.lcp.basis.Basis` (a direction, the four updates of
the block inverse ``X``) and of the minimum-ratio test lives here once; the Python
classes call these functions, and :func:`plain_steps` runs them in a compiled loop for
as long as a step is *plain*: exactly one row blocks, and nothing that a rule of the
path decides can happen at this step (a tie, a ray, the driving variable leaving or
ending the path, a refactorisation due, infeasibility beyond round-off). At the first
step that is not plain it returns without pivoting, and the Python loop
(:func:`contactlcp.lcp.path.follow`) takes that step with every rule. Both loops make
the same decisions (a test runs paths both ways and compares them).

Arguments are arrays of the basis (see :class:`~contactlcp.lcp.basis.Basis` for their
meaning); ``k`` is passed in and returned.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["block_solve", "min_ratio", "pivot", "plain_steps",
           "EXIT_LIMIT", "EXIT_REFACTOR", "EXIT_SPECIAL", "EXIT_DIRTY", "EXIT_FULL"]

_jit = njit(cache=True, nogil=True)

#: why :func:`plain_steps` returned
EXIT_LIMIT, EXIT_REFACTOR, EXIT_SPECIAL, EXIT_DIRTY, EXIT_FULL = 0, 1, 2, 3, 4


@_jit
def block_solve(col, unit, n, k, X, Ct, R, row_blk, blk_pos, basis, out, xz, y):
    """``out = B⁻¹ a`` for the column ``a = col`` (or ``e_unit`` when ``unit >= 0``):
    ``xz = X a_R`` on the block, ``a_W - C_W xz`` on the basic ``w``'s."""
    if unit >= 0:
        a = row_blk[unit]
        for b in range(k):
            xz[b] = X[b, a]
    else:
        for b in range(k):
            s = 0.0
            for a in range(k):
                s += X[b, a] * col[R[a]]
            xz[b] = s
    for j in range(n):
        y[j] = 0.0
    for b in range(k):
        xb = xz[b]
        if xb != 0.0:
            for j in range(n):
                y[j] += xb * Ct[b, j]
    for p in range(n):
        v = basis[p]
        if v < n:
            if unit >= 0:
                out[p] = (1.0 if v == unit else 0.0) - y[v]
            else:
                out[p] = col[v] - y[v]
    for b in range(k):
        out[blk_pos[b]] = xz[b]


@_jit
def min_ratio(beta, d, row_tol, pivot_tol, tied):
    """Minimum-ratio test for ``β - t d >= 0``: ``(t, number of tied rows)`` with the
    tied rows in ``tied``; ``(0, 0)`` when no row blocks. ``d_i <= pivot_tol · max|d|``
    is not a pivot; rows are tied when their values at the minimum step are within
    their ``row_tol`` of zero."""
    n = d.size
    dmax = 0.0
    for i in range(n):
        a = abs(d[i])
        if a > dmax:
            dmax = a
    piv = pivot_tol * (dmax if dmax > 0.0 else 1.0)
    t = np.inf
    arg = -1
    for i in range(n):
        if d[i] > piv:
            r = max(beta[i], 0.0) / d[i]
            if r < t:
                t, arg = r, i
    if arg < 0:
        return 0.0, 0
    m = 0
    for i in range(n):
        if d[i] > piv and max(beta[i], 0.0) - t * d[i] <= row_tol[i]:
            tied[m] = i
            m += 1
    if m == 0:  # only through round-off in the comparison above
        tied[0] = arg
        m = 1
    return t, m


@_jit
def _column(var, n, negMT, drive_col, out):
    if var < n:
        for j in range(n):
            out[j] = 0.0
        out[var] = 1.0
    elif var < 2 * n:
        for j in range(n):
            out[j] = negMT[var - n, j]
    else:
        for j in range(n):
            out[j] = drive_col[j]


@_jit
def pivot(row, entering, d, t, n, k, X, Ct, R, row_blk, blk_pos, pos_blk, basis, row_of,
          beta, negMT, drive_col, u, v):
    """``entering`` takes position ``row`` at the value ``t`` (``d = B⁻¹ a_entering``).
    One of four updates of ``X``, O(k²); returns ``(leaving, new k)``."""
    leaving = basis[row]
    for i in range(n):
        beta[i] -= t * d[i]
    beta[row] = t
    if entering >= n and leaving < n:
        # grow: row i = leaving and the entering column join the block; bordered
        # inverse with the Schur complement s = d[row]
        i = leaving
        s = d[row]
        for b in range(k):
            u[b] = d[blk_pos[b]] / s
        for a in range(k):
            acc = 0.0
            for b in range(k):
                acc += Ct[b, i] * X[b, a]
            v[a] = acc
        for b in range(k):
            ub = u[b]
            for a in range(k):
                X[b, a] += ub * v[a]
            X[b, k] = -ub
        for a in range(k):
            X[k, a] = -v[a] / s
        X[k, k] = 1.0 / s
        _column(entering, n, negMT, drive_col, Ct[k])
        R[k] = i
        row_blk[i] = k
        blk_pos[k] = row
        pos_blk[row] = k
        k += 1
    elif entering >= n:
        # a block variable replaces another: rank one
        j = pos_blk[row]
        for b in range(k):
            u[b] = d[blk_pos[b]]
        uj = u[j]
        for a in range(k):
            v[a] = X[j, a] / uj
        for b in range(k):
            ub = u[b]
            for a in range(k):
                X[b, a] -= ub * v[a]
        for a in range(k):
            X[j, a] = v[a]
        _column(entering, n, negMT, drive_col, Ct[j])
    elif leaving < n:
        # w_entering enters where w_leaving leaves: uncovered row `entering` becomes
        # row `leaving`
        a0 = row_blk[entering]
        for a in range(k):
            acc = 0.0
            for b in range(k):
                acc += Ct[b, leaving] * X[b, a]
            v[a] = acc
        v[a0] -= 1.0
        den = -d[row]
        for b in range(k):
            u[b] = X[b, a0] / den
        for b in range(k):
            ub = u[b]
            for a in range(k):
                X[b, a] -= ub * v[a]
        R[a0] = leaving
        row_blk[leaving] = a0
        row_blk[entering] = -1
    else:
        # shrink: w_entering replaces block variable j; row and column moved last, then
        # the inverse of the smaller block
        last = k - 1
        j = pos_blk[row]
        a0 = row_blk[entering]
        if j != last:
            for a in range(k):
                X[j, a], X[last, a] = X[last, a], X[j, a]
            for c in range(n):
                Ct[j, c], Ct[last, c] = Ct[last, c], Ct[j, c]
            pj, pl = blk_pos[j], blk_pos[last]
            blk_pos[j], blk_pos[last] = pl, pj
            pos_blk[pl], pos_blk[pj] = j, last
        if a0 != last:
            for b in range(k):
                X[b, a0], X[b, last] = X[b, last], X[b, a0]
            ra, rl = R[a0], R[last]
            R[a0], R[last] = rl, ra
            row_blk[rl], row_blk[ra] = a0, last
        p = X[last, last]
        for b in range(last):
            ub = X[b, last] / p
            for a in range(last):
                X[b, a] -= ub * X[last, a]
        row_blk[entering] = -1
        pos_blk[row] = -1
        k = last
    basis[row] = entering
    row_of[leaving] = -1
    row_of[entering] = row
    return leaving, k


@_jit
def plain_steps(entering, mode, max_steps, steps, since, refactor_every, n, k, X, Ct, R,
                row_blk, blk_pos, pos_blk, basis, row_of, beta, negMT, drive_col, var_tol,
                zero_tol, pivot_tol, hist_enter, hist_leave, hist_param, d, tied, xz, y,
                u, v, col, row_tol):
    """Plain steps from ``entering`` (see the module docstring); ``mode`` 0: Lemke (the
    driving variable is ``p``), 1: increasing load (it is ``λ``). Returns ``(reason,
    entering, steps, since, k)``; the history of the steps taken is in ``hist_*``."""
    drive = 2 * n
    while True:
        if steps >= max_steps:
            return EXIT_LIMIT, entering, steps, since, k
        if since >= refactor_every:
            return EXIT_REFACTOR, entering, steps, since, k
        if steps >= hist_enter.size:
            return EXIT_FULL, entering, steps, since, k
        dr = row_of[drive]
        if dr < 0:  # the driving variable enters: a rule of the path decides
            return EXIT_SPECIAL, entering, steps, since, k
        if mode == 0 and beta[dr] <= var_tol[drive]:
            return EXIT_SPECIAL, entering, steps, since, k
        if entering < n:
            block_solve(col, entering, n, k, X, Ct, R, row_blk, blk_pos, basis, d, xz, y)
        else:
            _column(entering, n, negMT, drive_col, col)
            block_solve(col, -1, n, k, X, Ct, R, row_blk, blk_pos, basis, d, xz, y)
        for p in range(n):
            row_tol[p] = var_tol[basis[p]]
        t, m = min_ratio(beta, d, row_tol, pivot_tol, tied)
        if m != 1:
            return EXIT_SPECIAL, entering, steps, since, k
        row = tied[0]
        if row == dr:
            return EXIT_SPECIAL, entering, steps, since, k
        if mode == 1:
            dmax = 0.0
            for p in range(n):
                dmax = max(dmax, abs(d[p]))
            rate = -d[dr]
            if rate > pivot_tol * (dmax if dmax > 0.0 else 1.0) and \
                    beta[dr] + rate * t >= 1.0 - zero_tol:
                return EXIT_SPECIAL, entering, steps, since, k
        leaving, k = pivot(row, entering, d, t, n, k, X, Ct, R, row_blk, blk_pos, pos_blk,
                           basis, row_of, beta, negMT, drive_col, u, v)
        steps += 1
        since += 1
        dirty = False
        for p in range(n):
            tol = var_tol[basis[p]]
            if abs(beta[p]) <= tol:
                beta[p] = 0.0
            elif beta[p] < 0.0:
                dirty = True
        hist_enter[steps - 1] = entering
        hist_leave[steps - 1] = leaving
        dr = row_of[drive]
        hist_param[steps - 1] = beta[dr] if dr >= 0 else 0.0
        entering = leaving + n if leaving < n else leaving - n
        if dirty:
            return EXIT_DIRTY, entering, steps, since, k
