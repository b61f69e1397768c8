"""Compiled kernels of the engine (numba): the block-basis arithmetic, the ratio test,
the tie-break, and the plain step.

Every formula of :class:`~contactlcp.lcp.basis.Basis` (a direction, the four updates of
the block inverse ``X``), of the minimum-ratio test, of the pass-over rule and of the
lexicographic tie-break lives here once; the Python classes call these functions, and
:func:`plain_steps` runs them in a compiled loop for as long as a step is *plain*:
nothing that ends or redirects the path can happen at it (no row blocks, the driving
variable may leave or the path reach its end, a refactorisation is due, feasibility is
lost beyond round-off). At the first step that is not plain it returns without
pivoting, and the Python loop (:func:`contactlcp.lcp.path.follow`) takes that step with
every rule. Both loops make the same decisions (a test runs paths both ways and
compares them).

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
    if k > 0:
        y[:] = np.dot(xz[:k], Ct[:k])  # BLAS gemv
    else:
        y[:] = 0.0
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
def _rank_one(X, rows, cols, u, v, sign):
    """``X[:rows, :cols] += sign · u vᵀ``, in place, row by row."""
    for b in range(rows):
        ub = sign * u[b]
        for a in range(cols):
            X[b, a] += ub * v[a]


@_jit
def _row_times_X(Ct, i, X, k, v):
    """``v = (C_W)_i X``: row ``i`` of the block columns times ``X``, row by row of ``X``
    (contiguous access)."""
    for a in range(k):
        v[a] = 0.0
    for b in range(k):
        c = Ct[b, i]
        if c != 0.0:
            for a in range(k):
                v[a] += c * X[b, a]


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
        _row_times_X(Ct, i, X, k, v)
        _rank_one(X, k, k, u, v, 1.0)
        for b in range(k):
            X[b, k] = -u[b]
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
        _rank_one(X, k, k, u, v, -1.0)
        for a in range(k):
            X[j, a] = v[a]
        _column(entering, n, negMT, drive_col, Ct[j])
    elif leaving < n:
        # w_entering enters where w_leaving leaves: uncovered row `entering` becomes
        # row `leaving`
        a0 = row_blk[entering]
        _row_times_X(Ct, leaving, X, k, v)
        v[a0] -= 1.0
        den = -d[row]
        for b in range(k):
            u[b] = X[b, a0] / den
        _rank_one(X, k, k, u, v, -1.0)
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
            u[b] = X[b, last] / p
        for a in range(last):
            v[a] = X[last, a]
        _rank_one(X, last, last, u, v, -1.0)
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
                zero_tol, pivot_tol, lex_tol, twin, has_B0, B0, B0e, absB0e, B0max, order,
                hist_enter, hist_leave, hist_param):
    """Plain steps from ``entering`` (see the module docstring); ``mode`` 0: Lemke (the
    driving variable is ``p``), 1: increasing load (it is ``λ``). Ties are broken as
    :meth:`contactlcp.lcp.path.Path.choose` does (:func:`pass_over`, then
    :func:`lex_choose` against the reference ``B0``). Returns ``(reason, entering,
    steps, since, k)``; the history of the steps taken is in ``hist_*``."""
    drive = 2 * n
    d, xz, y, u, v = np.empty(n), np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    col, row_tol, denom, vals = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    tied = np.empty(n, dtype=np.int64)
    tied2 = np.empty(n, dtype=np.int64)
    keep = np.empty(n, dtype=np.int64)
    for p in range(n):  # the zero tolerance by position, kept up to date below
        row_tol[p] = var_tol[basis[p]]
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
        t, m = min_ratio(beta, d, row_tol, pivot_tol, tied)
        if m == 0:
            return EXIT_SPECIAL, entering, steps, since, k
        for r in range(m):
            if tied[r] == dr:  # the driving variable can leave: a stop rule decides
                return EXIT_SPECIAL, entering, steps, since, k
        if m == 1:
            row = tied[0]
        else:
            m = pass_over(twin, basis, row_of, tied, m, entering, tied2)
            for r in range(m):
                denom[r] = d[tied2[r]]
            row = lex_choose(tied2, m, denom, lex_tol, n, k, X, Ct, R, basis, pos_blk,
                             has_B0, B0, B0e, absB0e, B0max, order, np.empty((m, n)),
                             keep, vals)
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
        row_tol[row] = var_tol[entering]
        dirty = False
        for p in range(n):
            tol = row_tol[p]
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


@_jit
def pass_over(twin, basis, row_of, tied, m, entering, out):
    """The tied positions that may leave (into ``out``; returns their number): without
    the ``w_j`` whose ``z_j`` has a twin that is basic after this pivot (or is the
    entering variable), unless all are such (:func:`contactlcp.lcp.degeneracy.pass_over`)."""
    n = twin.size
    free = 0
    for r in range(m):
        v = basis[tied[r]]
        if v < n and twin[v] >= 0:
            tv = twin[v] + n
            if row_of[tv] >= 0 or tv == entering:
                free += 1
    keep = 0
    for r in range(m):
        v = basis[tied[r]]
        is_free = False
        if v < n and twin[v] >= 0:
            tv = twin[v] + n
            is_free = row_of[tv] >= 0 or tv == entering
        if free == 0 or free == m or not is_free:
            out[keep] = tied[r]
            keep += 1
    return keep


@_jit
def inverse_row(p, n, k, X, Ct, R, basis, pos_blk, out):
    """Row ``p`` (a position) of ``B⁻¹`` into ``out``: ``X[b]`` on the uncovered rows for
    a block variable, ``e_i - (C_W X)_i`` for a basic ``w_i``."""
    for j in range(n):
        out[j] = 0.0
    b = pos_blk[p]
    if b >= 0:
        for a in range(k):
            out[R[a]] = X[b, a]
    else:
        i = basis[p]
        out[i] = 1.0
        v = np.zeros(k)
        _row_times_X(Ct, i, X, k, v)
        for a in range(k):
            out[R[a]] = -v[a]


@_jit
def lex_choose(rows, m, denom, lex, n, k, X, Ct, R, basis, pos_blk, has_B0, B0, B0e,
               absB0e, B0max, order, W, keep, vals):
    """The position (of ``rows[:m]``, tied in ``β``) whose row of ``[B⁻¹B₀e, B⁻¹B₀]``
    divided by ``denom`` is lexicographically smallest (B₀ the identity unless
    ``has_B0``; ``absB0e = |B₀| e``, ``B0max = max|B₀|``), the columns of ``B₀`` compared
    in the order ``order`` (:class:`contactlcp.lcp.ratio.Lexicographic`).

    Entries equal up to round-off compare equal: each row's entries carry an error of
    ``lex`` times the size of that row of ``B⁻¹`` (times ``B₀``) over its own pivot, and
    two entries are equal when they differ by no more than both errors together. (One
    tolerance for all rows, from the largest entry times n over the smallest pivot,
    reached 6 where the entries were 1 … 1e5 in the Hertz models: every row then
    compared equal and the first by index was taken.) ``W`` (m × n), ``keep`` and
    ``vals`` (m) are scratch space."""
    if m == 1:
        return rows[0]
    err = np.empty(m)
    for r in range(m):
        inverse_row(rows[r], n, k, X, Ct, R, basis, pos_blk, W[r])
        a = 0.0
        for j in range(n):
            a += abs(W[r, j]) * (absB0e[j] if has_B0 else 1.0)
        # the first term's allowance, |B⁻¹| |B₀| e; the others' below
        vals[r] = lex * a / abs(denom[r])
    for r in range(m):
        keep[r] = r
    nk = m
    # the ε e column first, then the columns of B₀ in `order`
    for c in range(-1, n):
        if nk <= 1:
            break
        col = -1 if c < 0 else order[c]
        if c == 0:  # from here on each row's allowance for one column of B₀
            for s in range(nk):
                r = keep[s]
                a = 0.0
                for j in range(n):
                    a += abs(W[r, j])
                err[r] = lex * a * (B0max if has_B0 else 1.0) / abs(denom[r])
        low = -1
        lo = np.inf
        v_of = np.empty(nk)
        for s in range(nk):
            r = keep[s]
            acc = 0.0
            if col < 0:
                for j in range(n):
                    acc += W[r, j] * (B0e[j] if has_B0 else 1.0)
            elif has_B0:
                for j in range(n):
                    acc += W[r, j] * B0[j, col]
            else:
                acc = W[r, col]
            v = acc / denom[r]
            v_of[s] = v
            if v < lo:
                lo, low = v, s
        allowance = vals if col < 0 else err
        rl = keep[low]
        differ = False
        for s in range(nk):
            if v_of[s] - lo > allowance[keep[s]] + allowance[rl]:
                differ = True
                break
        if not differ:
            continue
        kept = 0
        for s in range(nk):
            if v_of[s] - lo <= allowance[keep[s]] + allowance[rl]:
                keep[kept] = keep[s]
                kept += 1
        nk = kept
    return rows[keep[0]]


@_jit
def basis_times(basis, x, n, negMT, drive_col, out):
    """``out = B x`` for the basis matrix of ``basis`` (any basis), without forming it."""
    for i in range(n):
        out[i] = 0.0
    for p in range(n):
        v = basis[p]
        xp = x[p]
        if xp == 0.0:
            continue
        if v < n:
            out[v] += xp
        elif v < 2 * n:
            for i in range(n):
                out[i] += xp * negMT[v - n, i]
        else:
            for i in range(n):
                out[i] += xp * drive_col[i]


@_jit
def opposite_columns(M, h, rtol, twin):
    """``twin[j] = k`` where column ``k`` of ``M`` is exactly ``-M[:, j]`` (``-1``
    otherwise), candidates found by the projections ``h = g M`` (sorted, then a binary
    search for ``-h_j``), each then checked entry by entry; zero columns have none, and
    only mutual pairs are kept (:func:`contactlcp.lcp.degeneracy.opposite_columns`)."""
    n = M.shape[1]
    scale = 0.0
    hmax = 0.0
    for i in range(M.shape[0]):
        for j in range(n):
            scale = max(scale, abs(M[i, j]))
    for j in range(n):
        twin[j] = -1
        hmax = max(hmax, abs(h[j]))
    if scale == 0.0:
        return
    order = np.argsort(h)
    hs = h[order]
    close = 1e-8 * hmax
    for j in range(n):
        pos = np.searchsorted(hs, -h[j] - close)
        while pos < n and hs[pos] <= -h[j] + close:
            k = order[pos]
            pos += 1
            if k == j:
                continue
            exact, nonzero = True, False
            for i in range(M.shape[0]):
                if abs(M[i, j] + M[i, k]) > rtol * scale:
                    exact = False
                    break
                if abs(M[i, j]) > rtol * scale:
                    nonzero = True
            if exact and nonzero:
                twin[j] = k
                break
    for j in range(n):
        k = twin[j]
        if k >= 0 and twin[k] != j:
            twin[j] = -1
