"""One complementary pivoting path: its state, the loop that follows it, and the rules
that end it.

The loop (:func:`follow`) is the same for both algorithms: the entering variable's
direction, the ratio test (:mod:`contactlcp.lcp.ratio`), the degeneracy rules
(:mod:`contactlcp.lcp.degeneracy`), the pivot, the complement of the leaving variable
enters next. What ends the path is a *stop rule* object:

* :class:`DriveLeaves` (Lemke): the pre-compression ``p`` leaves the basis;
* :class:`FullLoad` (increasing load): the load factor ``λ`` reaches 1, or it leaves
  the basis (the path came back to ``λ = 0``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from contactlcp.lcp import kernels
from contactlcp.lcp.basis import Basis
from contactlcp.lcp.degeneracy import pass_over, twin_swap_row
from contactlcp.lcp.ratio import Lexicographic, min_ratio
from contactlcp.lcp.result import (MAX_STEPS, NUMERICAL, RAY, RETURNED, SOLVED, History, Ray,
                                   Status)

__all__ = ["Path", "End", "DriveLeaves", "FullLoad", "follow", "PROGRESS_BATCH"]

#: with a progress callback, the compiled loop reports after at most this many pivots
PROGRESS_BATCH = 64
#: unit round-off of the arithmetic
UNIT_ROUNDOFF = float(np.finfo(float).eps) / 2.0
#: in the confirming run, an entry of a direction is a pivot (and the load factor's rate
#: a rate) only above this many times its round-off estimate (:meth:`Path.roundoff`).
#: Measured (tools/lcp_campaign.py, 563 models; SPD problems of condition up to 1e12):
#: the pivots of solved paths are at least 5.7e4 times their estimate; the entries on
#: which the confirming run "solved" mechanisms by a step of 1e12 were 0.02 … 0.4 of it.
ROUNDOFF_FLOOR = 100.0


@dataclass
class End:
    """How :func:`follow` ended: the status, the variable entering at that moment (for a
    solution, the member of the missing complementary pair; for a ray, the one that
    nothing blocks) and, for a ray, its direction ``B⁻¹ a``."""

    status: Status
    entering: int | None = None
    d: np.ndarray | None = None


class Path:
    """State of one path of the system ``I w - M z - a_drive · drive = b``.

    ``var_tol`` is the zero tolerance of every variable (``w``, ``z``, drive), ``twin``
    the twin columns (``-1``: none). ``progress(steps, parameter)`` is called after every
    pivot taken in Python and after every batch of at most :data:`PROGRESS_BATCH`
    compiled ones; ``drive_unit`` converts the driving variable to the caller's units.
    ``reserves_first``: the lexicographic order takes the friction reserves first
    (:class:`~contactlcp.lcp.ratio.Lexicographic`)."""

    def __init__(self, M, b, drive_col, drive_name: str, tol, var_tol, twin,
                 refactor_every: int | None = None, keep_states: bool = False,
                 progress=None, drive_unit: float = 1.0, reserves_first: bool = False):
        n = M.shape[0]
        self.n = n
        self.drive = 2 * n
        self.drive_name = drive_name
        self.tol = tol
        self.var_tol = var_tol
        self.twin = twin
        self.basis = Basis(M, b, drive_col)
        # the friction reserves first in the lexicographic order: for twins given by the
        # builder of a friction LCP (eq. 8), not for twins found in a bare LCP
        self.reserves_first = reserves_first
        self.lex = Lexicographic(n, twin=twin if reserves_first else None)
        self.refactor_every = max(100, n // 4) if refactor_every is None else int(refactor_every)
        self.keep_states = keep_states
        self.progress = progress
        self.drive_unit = drive_unit
        self.steps = 0
        # the history: entering, leaving and the driving variable after each pivot
        cap = 4 * n + 64
        self._enter = np.zeros(cap, dtype=np.int64)
        self._leave = np.zeros(cap, dtype=np.int64)
        self._param = np.zeros(cap)
        self._states: dict[int, np.ndarray] = {}
        # the compiled loop takes the plain steps (kernels.plain_steps); the Python loop
        # takes every step when a state is wanted after each, or refined directions
        self.compiled = not keep_states and not tol.refine

    def record(self) -> History:
        """The pivots so far."""
        k = self.steps
        return History(self._enter[:k].copy(), self._leave[:k].copy(), self._param[:k].copy(),
                       self.n, self.drive_name, dict(self._states))

    def _grow_history(self) -> None:
        cap = 2 * self._enter.size
        for name in ("_enter", "_leave", "_param"):
            old = getattr(self, name)
            new = np.zeros(cap, dtype=old.dtype)
            new[: old.size] = old
            setattr(self, name, new)

    def repair(self) -> None:
        """Feasibility lost beyond tolerance: refactor; should that not restore it, clip
        the round-off (the final solve recomputes the solution from its basis and
        re-checks it)."""
        if not (self.basis.refactor() and self.clean()):
            np.maximum(self.basis.beta, 0.0, out=self.basis.beta)

    def complement(self, var: int) -> int:
        return var + self.n if var < self.n else var - self.n

    def drive_value(self) -> float:
        return self.basis.value(self.drive)

    def row_tol(self, rows=None) -> np.ndarray:
        vt = self.var_tol[self.basis.basis]
        return vt if rows is None else vt[rows]

    def clean(self) -> bool:
        """Zero the basic values within tolerance of zero (never a negative step length
        on a round-off ``-1e-12``); False if feasibility is lost beyond that."""
        beta = self.basis.beta
        beta[np.abs(beta) <= self.row_tol()] = 0.0
        return not (beta < 0.0).any()

    def start(self, basis: np.ndarray, max_condition: float = 1e12) -> bool:
        """Start from a given feasible basis, which becomes the lexicographic reference.
        Refused when it is singular or its condition number exceeds ``max_condition``
        (a start state that is not unique)."""
        B = self.basis.reset(basis, max_condition)
        if B is None:
            return False
        self.lex = Lexicographic(self.n, B, np.asarray(basis),
                                 self.twin if self.reserves_first else None)
        self.clean()
        return True

    def choose(self, tied: np.ndarray, d: np.ndarray, entering: int) -> int:
        """The leaving row among ``tied``: :func:`pass_over`, then lexicographic."""
        rows = pass_over(self.twin, self.basis.basis, self.basis.row_of, tied, entering)
        return self.lex.choose(self.basis, rows, d[rows], self.tol.lex)

    def pivot(self, row: int, entering: int, d: np.ndarray, t: float) -> int:
        """One pivot and its record; returns the leaving variable."""
        leaving = self.basis.pivot(row, entering, d, t)
        self.steps += 1
        if not self.clean():
            self.repair()
        if self.steps > self._enter.size:
            self._grow_history()
        i = self.steps - 1
        self._enter[i], self._leave[i], self._param[i] = entering, leaving, self.drive_value()
        if self.keep_states:
            self._states[self.steps] = self.basis.state_z()
        if self.progress is not None:
            self.progress(self.steps, self.drive_value() * self.drive_unit)
        return leaving

    def plain_steps(self, entering: int, mode: int, max_steps: int) -> tuple[int, int]:
        """The plain steps from ``entering`` in compiled code (:mod:`kernels`); returns
        why it stopped and the variable entering next."""
        b = self.basis
        n = self.n
        lex = self.lex
        while True:
            reason, entering, self.steps, b.since_refactor, b.k = kernels.plain_steps(
                entering, mode, max_steps, self.steps, b.since_refactor, self.refactor_every,
                n, b.k, b._X, b.Ct, b.R, b.row_blk, b.blk_pos, b.pos_blk, b.basis, b.row_of,
                b.beta, b.negMT, b.drive_col, self.var_tol, self.tol.zero, self.tol.pivot,
                self.tol.lex, self.twin, lex.has_B0, lex.B0, lex.B0e, lex.absB0e, lex.B0max,
                lex.order, self._enter, self._leave, self._param)
            if reason == kernels.EXIT_FULL:
                self._grow_history()
                continue
            if reason == kernels.EXIT_DIRTY:
                self.repair()
                continue
            return reason, int(entering)

    def roundoff(self, rows: np.ndarray, d: np.ndarray) -> np.ndarray:
        """Round-off estimate of the entries ``d[rows]`` of ``d = B⁻¹ a``: the
        component-wise bound ``u (|B⁻¹| |B| |d|)``, ``u`` the unit round-off."""
        b = self.basis
        ad = np.abs(d)
        g = np.zeros(self.n)
        isw = b.basis < self.n
        g[b.basis[isw]] += ad[isw]
        if b.k:
            g += ad[b.blk_pos[: b.k]] @ np.abs(b.Ct[: b.k])
        return UNIT_ROUNDOFF * (np.abs(b.inverse_rows(np.asarray(rows))) @ g)

    def blocking(self, d: np.ndarray):
        """The ratio test (:func:`~contactlcp.lcp.ratio.min_ratio`): ``(t, tied rows)`` or
        None. In the confirming run (``tol.refine``) a blocking entry must also exceed
        :data:`ROUNDOFF_FLOOR` times its round-off estimate (:meth:`roundoff`): with
        tolerances of 1e-14 the relative test alone admitted entries of pure round-off,
        and a step on one of them is a step of 1e12 along a ray (campaign). In the
        default run every pivot measured is 5.7e4 times its estimate or more."""
        block = min_ratio(self.basis.beta, d, self.row_tol(), self.tol.pivot)
        if not self.tol.refine:
            return block
        d = d.copy()
        while block is not None:
            t, tied = block
            real = d[tied] > ROUNDOFF_FLOOR * self.roundoff(tied, d)
            if real.all():
                return block
            if real.any():
                return t, tied[real]
            d[tied] = 0.0  # round-off: not a pivot; the test again without them
            block = min_ratio(self.basis.beta, d, self.row_tol(), self.tol.pivot)
        return None

    def real_rate(self, r: int, d: np.ndarray) -> bool:
        """The load factor's rate ``-d[r]`` is a rate, not round-off (the confirming run;
        see :meth:`blocking`): with a rate of round-off size the path would step
        ``(1 - λ) / rate``, 1e13, along a ray and call that full load."""
        return not self.tol.refine or -d[r] > ROUNDOFF_FLOOR * self.roundoff([r], d)[0]

    def ray(self, entering: int, d: np.ndarray) -> Ray:
        n = self.n
        dx = np.zeros(2 * n + 1)
        dx[self.basis.basis] = -d
        dx[entering] = 1.0
        return Ray(entering, dx[n:2 * n].copy(), dx[:n].copy(), float(dx[2 * n]),
                   self.drive_name)


class DriveLeaves:
    """Lemke's stop rule: the path ends when the pre-compression ``p`` leaves the basis
    (at zero within round-off it already solves the LCP). When ``p`` ties with other
    blocking rows it leaves first: the path ends at the first point where it can."""

    mode = 0  # for kernels.plain_steps

    def ends_before(self, path: Path, entering: int, d, block) -> End | None:
        if path.drive_value() <= path.var_tol[path.drive]:
            return End(SOLVED, entering)
        return None

    def forced_row(self, path: Path, tied: np.ndarray) -> int | None:
        r = path.basis.row_of[path.drive]
        return int(r) if r in tied else None

    def after(self, path: Path, leaving: int) -> End | None:
        return End(SOLVED) if leaving == path.drive else None


class FullLoad:
    """The increasing-load stop rule: the path ends when ``λ`` would pass 1 before (or
    with) the next event; ``λ`` leaving the basis means it came back to 0."""

    mode = 1  # for kernels.plain_steps

    def ends_before(self, path: Path, entering: int, d, block) -> End | None:
        r = path.basis.row_of[path.drive]
        if r < 0:  # λ itself enters: it moves at exactly rate 1
            lam0, rate = 0.0, 1.0
        else:
            lam0, rate = path.basis.beta[r], -d[r]
            if not (rate > path.tol.pivot * (np.abs(d).max() or 1.0)
                    and path.real_rate(r, d)):
                return None
        if block is None or lam0 + rate * block[0] >= 1.0 - path.tol.zero:
            return End(SOLVED, entering)
        return None

    def forced_row(self, path: Path, tied: np.ndarray) -> int | None:
        return None

    def after(self, path: Path, leaving: int) -> End | None:
        return End(RETURNED) if leaving == path.drive else None


def follow(path: Path, entering: int, stop, max_steps: int) -> End:
    """Pivot from ``entering`` until ``stop`` ends the path, a ray, or the step limit:
    the plain steps in the compiled loop (``path.compiled``), every other step here, with
    the rules of the path."""
    basis = path.basis
    while True:
        if path.compiled:
            if path.progress is None:
                entering = path.plain_steps(entering, stop.mode, max_steps)[1]
            else:  # in batches, with a progress call after each
                while True:
                    before = path.steps
                    reason, entering = path.plain_steps(
                        entering, stop.mode, min(max_steps, before + PROGRESS_BATCH))
                    if path.steps > before:
                        path.progress(path.steps, path.drive_value() * path.drive_unit)
                    if reason != kernels.EXIT_LIMIT or path.steps >= max_steps:
                        break
        if path.steps >= max_steps:
            return End(MAX_STEPS)
        if basis.since_refactor >= path.refactor_every:
            if not basis.refactor():
                return End(NUMERICAL)
            path.clean()
        d = basis.direction(entering, path.tol.refine)
        block = path.blocking(d)
        end = stop.ends_before(path, entering, d, block)
        if end is not None:
            return end
        if block is None:
            r = twin_swap_row(path.twin, basis.row_of, basis.beta, path.var_tol, entering)
            if r < 0:
                return End(RAY, entering, d)
            entering = path.complement(path.pivot(r, entering, d, 0.0))
            continue
        t, tied = block
        row = stop.forced_row(path, tied)
        if row is None:
            row = path.choose(tied, d, entering)
        leaving = path.pivot(row, entering, d, t)
        end = stop.after(path, leaving)
        if end is not None:
            return end
        entering = path.complement(leaving)
