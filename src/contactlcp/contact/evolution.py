"""The exact quasi-static evolution of the friction LCP along a load history.

Within a stage the constant term of the LCP is linear in the stage parameter ``t``,

    w = M z + q_base + t Δq,

and the solution is piecewise linear in ``t``. :class:`Evolution` follows it event by
event with one complementary basis (:class:`~contactlcp.lcp.basis.Basis`, rank-one
updates) and no step to choose:

* The tangential unknowns ``z_t⁺, z_t⁻`` are the slip **since the pair's reference**
  ``s_ref``; the reference is part of the constant term (``q_base`` holds
  ``M_t s_ref``, the forces of the slip so far), so the tangential dislocation is
  ``d_t = s_ref + z_t⁺ − z_t⁻``.
* The tangential motion of an **open** Coulomb pair is not slip: one of its tangential
  ``z`` is basic and *free* (any sign, left out of the ratio test), which keeps its
  tangential force at zero. When the pair **closes**, its reference is reset to where it
  is (``s_ref := d_t``).
* At an event the variables at zero form the degenerate set ``D``; their rates are
  decided together by the *rate LCP* on ``D`` (the tableau of the current basis,
  restricted to ``D``, solved with :func:`~contactlcp.lcp.lemke`), and the basis takes
  its solution by one block exchange.
* A slipping pair whose slip would decrease **sticks** instead: its slip so far moves
  into the reference, the slip variable becomes zero and joins ``D``, and the rate LCP
  is solved again (the set only grows, so this ends). Unloading thus re-sticks pairs,
  and further unloading makes them slip the other way.
* The rate LCP without a solution (a ray) is a **mechanism**: the load cannot increase
  further; the ray is the free motion.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from contactlcp.contact.formulation import ContactLCP, _reserve_rows
from contactlcp.contact.pairs import COULOMB, ROUGH
from contactlcp.lcp import LCPResult, Status, lemke, load_path
from contactlcp.lcp.basis import Basis, one_blas_thread

__all__ = ["Evolution", "Change", "StageEnd"]

#: relative zero of values and rates (against the stage's force and displacement scales)
ZERO = 1e-10
#: the step in t across which a state without rates jumps (relative, at least 1 × it)
JUMP = 1e-6
#: the most jumps a stage may take
MAX_JUMPS = 20
#: a tableau entry (scaled LCP units, where M's entries are at most 1) below this is zero
SINGULAR = 1e-10
#: pivots between refactorisations of the basis
REFACTOR_EVERY = 50
#: events in a row at one stage parameter, with no change of state, after which a stage
#: has stalled: the step to the next event is below the resolution of ``t`` (a value
#: that is round-off, larger than the zero, keeps falling by nothing), so every further
#: event repeats the last one
STALL = 20

OPEN, STICK, SLIP_P, SLIP_M = 0, 1, 2, 3
STATE_WORDS = {OPEN: "open", STICK: "stick", SLIP_P: "slip +t", SLIP_M: "slip -t"}


@dataclass(frozen=True)
class Change:
    """A pair whose state changed at an event: ``before`` and ``after`` are state codes
    (``OPEN``, ``STICK``, ``SLIP_P``, ``SLIP_M``), ``t`` the stage parameter."""

    t: float
    pair: int
    before: int
    after: int
    #: the change is part of a jump of the state (no continuous path through it)
    jump: bool = False

    @property
    def words(self) -> str:
        if self.jump:
            if self.pair < 0:
                return "the state jumps to another solution (no rates continue it)"
            return (f"jumps from {STATE_WORDS[self.before]} to {STATE_WORDS[self.after]} (no "
                    "rates continue the state: it jumps to the solution just beyond)")
        b, a = self.before, self.after
        if a == OPEN:
            return "opens"
        if b == OPEN:
            return "closes" + ("" if a == STICK else f" and slips in {'+' if a == SLIP_P else '-'}t")
        if a == STICK:
            return "stops slipping (sticks)"
        sign = "+" if a == SLIP_P else "-"
        if b == STICK:
            return f"starts slipping in {sign}t"
        return f"reverses its slip (now {sign}t)"


@dataclass
class StageEnd:
    """How a stage ended: ``status`` ``"end"`` (its parameter reached ``t_end``),
    ``"mechanism"`` (the rate problem has no solution at ``t``: ``ray_z`` the free
    motion), ``"no_limit"`` (an open-ended stage reached its largest parameter),
    ``"failed"`` (``message`` why, e.g. a state that is not finite), ``"max_steps"``
    (the stage's own step limit), ``"stalled"`` (``t`` stopped growing: ``message``)."""

    status: str
    t: float
    events: int
    message: str = ""
    ray_z: np.ndarray | None = None


class Evolution:
    """The state of a load history on the LCP of ``lcp`` and the loop that advances it.

    ``q_zero``: the constant term with every case at factor 0 (gaps, Tresca limits, the
    prescribed displacements that belong to no case); ``q_cases``: ``{case: q}`` the
    constant term of each case at factor 1; ``force_scale`` the size of the forces, against
    which zero is measured (default: the largest entry of those terms). State: the basis, ``s_ref`` (per tangential
    pair, the tangential dislocation at its reference), ``slipped`` (per tangential
    pair, the slip accumulated before the current reference), the factors.
    """

    def __init__(self, lcp: ContactLCP, q_zero: np.ndarray, q_cases: dict[str, np.ndarray],
                 max_events: int | None = None, force_scale: float | None = None):
        self.lcp = lcp
        self.M = lcp.M
        self.n = n = lcp.M.shape[0]
        self.m, self.mt = m, mt = lcp.m, lcp.mt
        pairs = lcp.pairs
        self.tan = pairs.tangential
        kind_t = pairs.kind[self.tan]
        #: tangential pairs whose tangential motion is free while the pair is open
        self.free_when_open = (kind_t == COULOMB) | (kind_t == ROUGH)
        self.q_zero = q_zero
        self.q_cases = q_cases
        #: the most events of one stage (each stage has its own)
        self.max_events = max_events or 50 * max(n, 10)
        self.factors = {c: 0.0 for c in q_cases}
        self.s_ref = np.zeros(mt)
        self.slipped = np.zeros(mt)
        self.events = 0
        self.pivots = 0
        #: the stage parameters at which the state jumped (no rates continued it)
        self.jumps: list[float] = []
        # the force scale: of the loads, not of the gaps' forces R g0 in q_zero (with gaps
        # far larger than the elastic displacements those are far larger than any load,
        # and cancel in every state)
        scale_q = force_scale or max([np.abs(q_zero).max(initial=0.0)]
                                     + [np.abs(q).max(initial=0.0) for q in q_cases.values()]
                                     + [1e-300])
        scale_M = max(float(np.abs(self.M).max(initial=0.0)), 1e-300)
        self._scale_q, self._scale_M = scale_q, scale_M
        self._case_size = {c: float(np.abs(q).max(initial=0.0)) for c, q in q_cases.items()}
        # zero of a w (force) and of a z (displacement) variable; rates alike per unit t
        self.scale = np.concatenate([np.full(n, scale_q), np.full(n, scale_q / scale_M)])
        # tangential index k of rows m + k (t+) and m + mt + k (t−)
        self._k_of_row = np.concatenate([np.full(m, -1), np.arange(mt), np.arange(mt)])
        self._tangential_of_pair = np.full(m, -1)
        self._tangential_of_pair[self.tan] = np.arange(mt)
        self._b = _reserve_rows(pairs)[1]
        # no pairs (a linear model): no basis, and nothing changes along a stage
        self.basis = self._start_basis() if n else None
        if not n:
            self._beta = self._rho = np.zeros(0)
        self.open = lcp.pairs.g0 > self._tol_z()

    # ------------------------------------------------------------------ the LCP data
    def _rescale(self, factors: dict[str, float]) -> None:
        """The scales of zero for the loads at ``factors``: the force scale given (the
        loads at factor 1), or the largest force of a case at its factor when that is
        larger. The round-off of a state is relative to the forces it carries: with
        factors of 1e16 a value of 3e4 is round-off of 1e21 N, but 1.3e5 times the zero
        of the loads at factor 1, and the step to where it would reach zero (1e-17) was
        below the resolution of t: the stage stalled."""
        big = max([self._scale_q] + [abs(f) * self._case_size.get(c, 0.0)
                                     for c, f in factors.items() if f])
        if big != self.scale[0]:
            n = self.n
            self.scale[:n] = big
            self.scale[n:] = big / self._scale_M

    def _tol_z(self) -> float:
        return ZERO * self.scale[self.n] if self.n else 0.0

    def q_of(self, factors: dict[str, float]) -> np.ndarray:
        """The constant term for ``factors`` and the current references."""
        q = self.q_zero.copy()
        for c, f in factors.items():
            if f:
                q += f * self.q_cases[c]
        if self.mt and np.any(self.s_ref):
            q += self.M[:, self.m:self.m + self.mt] @ self.s_ref
        return q

    def rate_of(self, rates: dict[str, float]) -> np.ndarray:
        dq = np.zeros(self.n)
        for c, r in rates.items():
            if r:
                dq += r * self.q_cases[c]
        return dq

    def _start_basis(self) -> Basis:
        """The basis of the unloaded state ``z = (g0, 0, 0)``: ``z_n`` of every open pair
        and the free tangential ``z_t⁺`` of every open Coulomb pair basic; a touching
        pair's ``w``."""
        n, m, mt = self.n, self.m, self.mt
        g0 = self.lcp.pairs.g0
        basis = np.arange(n)
        is_open = g0 > self._tol_z()
        basis[np.flatnonzero(is_open)] += n
        k = np.flatnonzero(is_open[self.tan] & self.free_when_open)
        basis[m + k] += n
        B = Basis(self.M, self.q_of(self.factors), np.zeros(n))
        if not np.array_equal(basis, np.arange(n)) and B.reset(basis) is None:
            raise _Singular("the unloaded state is not unique: a body held only by contact "
                            "can move within its open gaps (it touches nowhere, or only at "
                            "one point it can rotate about). Close the gap where it rests "
                            "(g0 = 0) or support it")
        return B

    # ----------------------------------------------------------------- basis helpers
    def _values(self, q: np.ndarray) -> np.ndarray:
        self.basis.b = q
        return self.basis.apply_inverse(q)

    def z_of(self, beta: np.ndarray) -> np.ndarray:
        """The ``z`` vector of basic values ``beta`` (free tangential motions included,
        of either sign)."""
        n = self.n
        z = np.zeros(n)
        if not n:
            return z
        var = self.basis.basis
        isz = var >= n
        z[var[isz] - n] = beta[isz]
        return z

    def link_forces(self, beta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(x_n, x_t)`` per pair of the state with basic values ``beta``, read from the
        LCP's own complements (``w_n = x_n``; ``x_t = (w_t⁺ − w_t⁻) / (2 b)``, ``b`` the
        reserve rows' factor of ``x_t``): O(n), no product with ``R``."""
        n, m, mt = self.n, self.m, self.mt
        w = np.zeros(n)
        if not n:
            return np.zeros(0), np.zeros(0)
        var = self.basis.basis
        isw = var < n
        w[var[isw]] = beta[isw]
        x_t = np.zeros(m)
        x_t[self.tan] = (w[m:m + mt] - w[m + mt:]) / (2.0 * self._b)
        return w[:m].copy(), x_t

    def _free_positions(self) -> np.ndarray:
        """Mask over positions: the tangential variables of open Coulomb pairs."""
        n, m, mt = self.n, self.m, self.mt
        free_rows = np.zeros(n, bool)
        k = np.flatnonzero(self.open[self.tan] & self.free_when_open)
        free_rows[m + k] = True
        free_rows[m + mt + k] = True
        return free_rows[self.basis.basis % n]

    def _dependent_positions(self) -> np.ndarray:
        """Mask over positions: the reserve ``w_t∓`` of a Coulomb pair whose slip
        variable ``z_t±`` is basic. Its twin reserve is then nonbasic (zero), so
        ``w_t∓ = 2 f x_n / max(1, f)`` follows the normal force: it is never decided on its
        own (in the rate problem its complement is the negative of a basic column, a
        zero column of the tableau on which Lemke's method would stop)."""
        n, m, mt = self.n, self.m, self.mt
        row = self.basis.row_of
        out = np.zeros(n, bool)
        k = np.flatnonzero(self.free_when_open)
        plus = k[row[n + m + k] >= 0]
        minus = k[row[n + m + mt + k] >= 0]
        out[row[m + mt + plus]] = True
        out[row[m + minus]] = True
        return out

    def pair_states(self, beta: np.ndarray, rho: np.ndarray) -> np.ndarray:
        """State code per pair from the basis (for the rates just after an event)."""
        n, m, mt = self.n, self.m, self.mt
        st = np.full(m, STICK)
        st[self.open] = OPEN
        row = self.basis.row_of
        for sign, off, code in ((1, m, SLIP_P), (-1, m + mt, SLIP_M)):
            k = np.arange(mt)
            pos = row[n + off + k]
            basic = pos >= 0
            p = np.where(basic, pos, 0)
            val, rate = beta[p], rho[p]
            tol = ZERO * self.scale[n]
            moving = basic & ((val > tol) | (rate > tol))
            closed = ~self.open[self.tan]
            st[self.tan[moving & closed]] = code
        return st

    def _exchange(self, entering: list[int], leaving_pos: list[int]) -> bool:
        """Block exchange at zero: the variables ``entering`` take the positions
        ``leaving_pos`` (all at value zero), by single pivots with partial pivoting."""
        left = list(leaving_pos)
        for v in entering:
            d = self.basis.direction(v)
            # the entries in the units of the scaled LCP: a direction mixes forces per
            # displacement and pure numbers, so raw sizes depend on the units (the bar
            # in µN and µPa, every stiffness 1e6 times larger, had its release "singular")
            ds = np.abs(d) * (self.scale[v] / self.scale[self.basis.basis])
            cand = np.asarray(left)
            piv = ds[cand]
            j = int(np.argmax(piv))
            if not piv[j] > 1e-11 * max(ds.max(), 1e-300):
                return False
            p = int(cand[j])
            if not piv[j] > SINGULAR:
                return False                   # a pivot on round-off: a singular basis
            self.basis.pivot(p, v, d, self.basis.beta[p] / d[p])
            left.pop(j)
            self.pivots += 1
        if self.basis.since_refactor >= REFACTOR_EVERY:
            if not self.basis.refactor():
                return False
        return True

    # ------------------------------------------------------------------- an event
    def decide(self, t: float, q: np.ndarray, dq: np.ndarray, changes: list[Change]):
        """Settle the state at parameter ``t``: reset the references of closing pairs,
        solve the rate LCP on the degenerate set, re-stick pairs whose slip would
        decrease. Returns None, or ``("mechanism", ray_z)`` / ``("failed", why)``."""
        n, m, mt = self.n, self.m, self.mt
        beta = self._values(q)
        rho = self.basis.apply_inverse(dq)
        before = self.pair_states(beta, np.zeros(n))
        # pairs that were open and whose gap is now zero close: their reference is reset
        # to where they are (their tangential motion while open is no slip)
        row = self.basis.row_of
        zpos = row[n + np.arange(m)]
        gap = np.where(zpos >= 0, beta[np.maximum(zpos, 0)], 0.0)
        closing = self.open & (gap <= self._tol_z())
        if np.any(closing):
            z = self.z_of(beta)
            k = self._tangential_of_pair[np.flatnonzero(closing)]
            k = k[k >= 0]
            k = k[self.free_when_open[k]]
            self.s_ref[k] += z[m + k] - z[m + mt + k]
            self.open &= ~closing
            if k.size:
                q = q + self.M[:, m + k] @ (z[m + k] - z[m + mt + k])
            beta = self._values(q)
        expanded, kept = False, None
        for _ in range(2 * n + 2):
            free = self._free_positions()
            tol = ZERO * self.scale[self.basis.basis]
            # (a value below zero beyond the tolerance is drift, decided with the others
            # rather than stepped over: the ratio test would take zero steps on it)
            D = np.flatnonzero((beta <= tol) & ~free & ~self._dependent_positions())
            if D.size:
                out = self._rate_lcp(D, beta, rho, tol)
                if out is not None and out[0] == "mechanism" and not expanded:
                    # with the slipping pairs held to slipping on there may be no rates
                    # (they cannot all slip on once the load turns: a block sliding on
                    # every pair but one, lifted at one side); in rate form every pair on
                    # its limit may slip on or stick, so re-reference them all (their slip
                    # so far into the reference: the state does not change) and decide
                    # them with the others
                    expanded = True
                    slipping = np.flatnonzero((self.basis.basis >= n + m) & ~free
                                              & (beta > tol))
                    if slipping.size:
                        kept = (self.s_ref.copy(), self.slipped.copy(), q)
                        q = self._restick(slipping, beta, q)
                        beta = self._values(q)
                        continue
                if out is not None:
                    if expanded and kept is not None:
                        # a mechanism all the same: the slips were only re-referenced
                        # for the rate problem, so give them back (the state at the
                        # collapse reads as slipping on every pair that slips)
                        self.s_ref, self.slipped, q = kept
                        beta = self._values(q)
                    self._beta, self._rho = beta, rho
                    return out, q
                beta = self._values(q)
                rho = self.basis.apply_inverse(dq)
            # a slipping pair whose slip would decrease sticks: its slip moves into the
            # reference and its slip variable, now zero, is decided with the others
            var = self.basis.basis
            slip = (var >= n + m) & ~free
            tol = ZERO * self.scale[var]
            restick = np.flatnonzero(slip & (beta > tol) & (rho < -tol))
            if not restick.size:
                break
            q = self._restick(restick, beta, q)
            beta = self._values(q)
        # open pairs: a pressed pair whose gap opens; an open Coulomb pair keeps one
        # tangential z basic (free), so that its tangential force stays zero
        zpos = self.basis.row_of[n + np.arange(m)]
        has = zpos >= 0
        p = np.maximum(zpos, 0)
        tz = self._tol_z()
        self.open = has & ((beta[p] > tz) | (rho[p] > ZERO * self.scale[n]))
        k = np.flatnonzero(self.open[self.tan] & self.free_when_open)
        row = self.basis.row_of
        lacking = k[(row[n + m + k] < 0) & (row[n + m + mt + k] < 0)]
        for kk in lacking:
            for off in (m, m + mt):
                if self._exchange([n + off + int(kk)], [int(row[off + int(kk)])]):
                    break
            else:
                q, freed = self._free_by_resticking(int(kk), beta, q)
                if freed:
                    continue
                self._beta, self._rho = beta, rho
                return ("failed", f"the free tangential motion of open pair "
                                  f"{self.lcp.pairs.describe(int(self.tan[kk]))} cannot be "
                                  "made basic"), q
        if lacking.size:
            beta = self._values(q)
            rho = self.basis.apply_inverse(dq)
        after = self.pair_states(beta, rho)
        for i in np.flatnonzero(before != after):
            changes.append(Change(t, int(i), int(before[i]), int(after[i])))
        self._beta, self._rho = beta, rho
        return None, q

    def _free_by_resticking(self, kk: int, beta: np.ndarray, q: np.ndarray):
        """Make the free tangential motion of the open pair ``kk`` basic where the single
        exchange with its reserve is singular: the pair's tangential link was the last
        one holding a body whose other pairs all slip (a column about to lift off, its
        middle pair open and its edges slipping outward). One slipping pair of that
        body sticks instead (its slip so far into its reference: the state does not
        change; the next event decides whether it slips on), by the block exchange
        ``z_t(kk) ↔ z_slip(j)``, ``w_reserve(j) ↔ w_t(kk)``. Returns ``(q, done)``."""
        n, m, mt = self.n, self.m, self.mt
        var = self.basis.basis
        free = self._free_positions()
        slipping = np.flatnonzero((var >= n + m) & ~free)
        if not slipping.size:
            return q, False
        old, kept = var.copy(), (self.s_ref.copy(), self.slipped.copy())
        for off in (m, m + mt):
            v = n + off + kk
            d = self.basis.direction(v)
            ds = np.abs(d) * (self.scale[v] / self.scale[self.basis.basis])
            for p in slipping[np.argsort(-ds[slipping])]:
                if not ds[p] > SINGULAR:
                    break
                leaving = int(self.basis.basis[p])
                q_new = self._restick(np.array([p]), self._values(q), q)
                self._values(q_new)
                if (self._exchange([v], [int(p)])
                        and self._exchange([leaving - n], [int(self.basis.row_of[off + kk])])):
                    return q_new, True
                self.basis.reset(old)
                self.s_ref, self.slipped = kept[0].copy(), kept[1].copy()
        self._values(q)
        return q, False

    def _restick(self, positions: np.ndarray, beta: np.ndarray, q: np.ndarray) -> np.ndarray:
        """Move the slip of the slip variables at ``positions`` into their pairs'
        references (and accumulated slips); returns the new constant term, in which
        those variables are zero."""
        n, m, mt = self.n, self.m, self.mt
        var = self.basis.basis
        for p in positions:
            kk = int(self._k_of_row[var[p] % n])
            sgn = 1.0 if var[p] < n + m + mt else -1.0
            self.s_ref[kk] += sgn * beta[p]
            self.slipped[kk] += sgn * beta[p]
            q = q + self.M[:, var[p] - n] * beta[p]
        return q

    def _rate_lcp(self, D: np.ndarray, beta: np.ndarray, rho: np.ndarray, tol: np.ndarray):
        """Decide the rates of the degenerate positions ``D``; None when done, else
        ``("mechanism", ray_z)`` or ``("failed", why)``.

        The problem is solved on a growing subset ``S`` of ``D``: the positions whose
        rate is negative first, then those that the solution on ``S`` makes negative,
        until every other position of ``D`` keeps a rate ``≥ 0`` with its complement at
        zero (then the solution on ``S`` solves the problem on ``D``). Only ``S`` needs
        directions: in the bar unloaded at n = 512, ``D`` holds some 200 pairs that sit
        on their limit with zero rate, and ``S`` one or two."""
        n = self.n
        r = rho[D].copy()
        r[np.abs(r) <= tol[D]] = 0.0   # rates that are zero in exact arithmetic
        if np.all(r >= 0.0):
            return None                  # every degenerate variable can stay basic
        var = self.basis.basis[D]
        comp = np.where(var < n, var + n, var - n)
        # the tableau in the units of the scaled LCP (forces / max|q|, displacements /
        # (max|q| / max|M|)), where M's entries are at most 1: an entry below SINGULAR
        # there is the round-off of a zero (a free motion the basis carries only to
        # 1e-12 or so: a block about to slide), not a stiffness
        s_B = self.scale[var]
        s_N = self.scale[comp]
        rs = r / s_B
        cols: dict[int, np.ndarray] = {}

        def column(j: int) -> np.ndarray:
            if j not in cols:
                cols[j] = self.basis.direction(int(comp[j]))
            return cols[j]

        S = np.flatnonzero(rs < 0.0)
        growths = 0
        while True:
            dirs = np.column_stack([column(int(j)) for j in S])
            T = -dirs[D] * (s_N[S][None, :] / s_B[:, None])      # rows: all of D
            T[np.abs(T) <= SINGULAR] = 0.0
            with one_blas_thread():
                res = solve_rate_lcp(T[S], rs[S])
            if res.status == "ray" and S.size < D.size:
                S = np.arange(D.size)          # perhaps the others' complements help
                continue
            if not res.success:
                break
            rest = np.setdiff1d(np.arange(D.size), S)
            ahead = T[rest] @ res.z + rs[rest]
            # (a rate is zero within the round-off of its product, measured as the
            # rates of the scaled problem are: ZERO of the entries' size)
            noise = ZERO * (1.0 + np.abs(T[rest]) @ np.abs(res.z) + np.abs(rs[rest]))
            low = rest[ahead < -noise]
            if not low.size:
                break
            growths += 1
            # a chain (each pair re-sticking turns the next: the bar at the start of
            # unloading) would grow S one by one: after a few rounds take all of D
            S = np.union1d(S, low) if growths < 4 else np.arange(D.size)
        if res.status == "ray":
            if res.ray is None:
                return ("failed", "the rate problem ends on a ray without a direction")
            a = res.ray.z * s_N[S]
            delta = -(dirs @ a)                   # change of every basic value
            z = np.zeros(n)
            isz = self.basis.basis >= n
            z[self.basis.basis[isz] - n] = delta[isz]
            zc = comp[S] >= n
            z[comp[S][zc] - n] += a[zc]
            return ("mechanism", z)
        if not res.success:
            return ("failed", "the rate problem at this event could not be solved: "
                    + res.message)
        enter = S[np.flatnonzero(res.basis >= S.size)]
        # a slip variable at zero that keeps a zero rate: the pair neither slips nor
        # unloads its reserve. Sticking (its reserve basic) is the same state and the
        # physical reading: held on its limit instead, the pair would have to "un-slip"
        # as soon as a neighbour changes (the bar unloaded: every pair ahead of the
        # reversal front, each event deciding them all again)
        pred = np.zeros(D.size)
        pred[S] = T[S] @ res.z + rs[S]
        rest = np.setdiff1d(np.arange(D.size), S)
        pred[rest] = T[rest] @ res.z + rs[rest]
        idle = np.flatnonzero((var >= n + self.m) & (np.abs(pred) <= ZERO))
        idle = np.setdiff1d(idle, enter)
        if enter.size and not self._exchange([int(comp[j]) for j in enter],
                                             [int(D[j]) for j in enter]):
            return ("failed", "the basis after the rate problem is singular (the state "
                              "after this event is not unique: e.g. a body that can rock "
                              "or slide freely on its contacts)")
        for j in idle:
            p = int(self.basis.row_of[var[j]])
            if p >= 0:
                self._exchange([int(comp[j])], [p])    # skipped where it would be singular
        return None

    def _jump(self, q: np.ndarray, t: float, before_changes) -> list[Change]:
        """The LCP at ``t`` (constant term ``q``, references held) solved from scratch;
        when it has a solution, make it the state (its complementary basis) and return
        the pairs whose state changed (``jump=True``); else an empty list."""
        n, m = self.n, self.m
        before = self.pair_states(self._beta, self._rho)
        with one_blas_thread():
            res = lemke(self.M, q)
        if not res.success:
            return []
        old = self.basis.basis.copy()
        self.basis.b = q
        # (a rough pair's reserve rows are its normal row plus 1e-4 of its tangential
        # one, so a basis with such a pair open is some 1e4 times worse conditioned than
        # the model's stiffness: allow it; every state given is checked)
        if self.basis.reset(res.basis, max_condition=1e15) is None:
            self.basis.reset(old)
            return []
        beta = self._values(q)
        zpos = self.basis.row_of[n + np.arange(m)]
        self.open = (zpos >= 0) & (beta[np.maximum(zpos, 0)] > self._tol_z())
        self._beta, self._rho = beta, np.zeros(n)
        after = self.pair_states(beta, np.zeros(n))
        return [Change(t, int(i), int(before[i]), int(after[i]), jump=True)
                for i in np.flatnonzero(before != after)] or [Change(t, -1, 0, 0, jump=True)]

    # --------------------------------------------------------------------- a stage
    def run(self, start: dict[str, float], rates: dict[str, float], t_end: float,
            on_event=None) -> StageEnd:
        """Advance from the factors ``start`` along ``rates`` (factor per unit ``t``) up
        to ``t = t_end``; ``on_event(t, changes)`` after every event (``t = 0``
        included). The state at the end is the evolution's state."""
        n = self.n
        self.factors = dict(start)
        if n == 0:                    # a linear model: the stage ends where it is going
            self.factors = {c: start.get(c, 0.0) + t_end * rates.get(c, 0.0)
                            for c in set(start) | set(rates)}
            if on_event is not None:
                on_event(0.0, [])
                on_event(t_end, [])
            return StageEnd("end", t_end, self.events)
        q0 = self.q_of(start)
        dq = self.rate_of(rates)
        t = 0.0
        jumps = 0
        events_before = self.events
        still = 0                       # events in a row at this t with no change
        names = set(start) | set(rates)
        while True:
            changes: list[Change] = []
            q_t = q0 + t * dq
            self._rescale({c: start.get(c, 0.0) + t * rates.get(c, 0.0) for c in names})
            if not np.all(np.isfinite(q_t)):
                return StageEnd("failed", t, self.events, message=(
                    f"the constant term of the LCP is not finite at t = {t:.6g} "
                    f"({_count_bad(q_t)} of its {n} entries NaN or infinite)"))
            out, q_t = self.decide(t, q_t, dq, changes)
            q0 = q_t - t * dq           # references moved into the constant term
            self.factors = {c: start.get(c, 0.0) + t * rates.get(c, 0.0)
                            for c in set(start) | set(rates)}
            if on_event is not None:
                on_event(t, changes)
            if out is not None:
                kind, what = out
                if kind == "mechanism" and t < t_end and jumps < MAX_JUMPS:
                    # no rates, but perhaps a solution just beyond: a jump (a pair that
                    # snaps open under rough friction, a body that rocks): go on from it
                    t_next = min(t + JUMP * max(abs(t), 1.0), t_end)
                    jumped = self._jump(q0 + t_next * dq, t_next, changes)
                    if jumped:
                        jumps += 1
                        self.jumps.append(t)
                        t = t_next
                        if on_event is not None:
                            on_event(t, jumped)
                        continue
                if kind == "mechanism":
                    return StageEnd("mechanism", t, self.events, ray_z=what)
                return StageEnd("failed", t, self.events, message=what)
            bad = _count_bad(self._beta) + _count_bad(self._rho)
            if bad:
                return StageEnd("failed", t, self.events, message=(
                    f"the state is not finite at t = {t:.6g}: {bad} of the basic values "
                    "and their rates are NaN or infinite"))
            if t >= t_end:
                return StageEnd("end", t, self.events)
            if self.events - events_before >= self.max_events:
                return StageEnd("max_steps", t, self.events,
                                f"the step limit of {self.max_events} steps per stage "
                                "(max_steps) is reached")
            self.events += 1
            beta, rho = self._beta, self._rho
            free = self._free_positions()
            tol = ZERO * self.scale[self.basis.basis]
            falling = (rho < -tol) & ~free
            if np.any(falling):
                steps = np.maximum(beta[falling], 0.0) / -rho[falling]
                dt = float(steps.min())
            else:
                dt = np.inf
            t_next = t_end if t + dt >= t_end else t + dt
            still = still + 1 if (t_next == t and not changes) else 0
            if still >= STALL:
                return StageEnd("stalled", t, self.events, message=(
                    f"the load factor stopped growing at t = {t:.6g} after {still} events "
                    "with no change of state (the step to the next event, "
                    f"{dt:.3g}, is below the resolution of t: a value that is "
                    "round-off keeps reaching zero)"))
            t = t_next


def _count_bad(a: np.ndarray) -> int:
    """How many entries of ``a`` are NaN or infinite."""
    return int(a.size - np.count_nonzero(np.isfinite(a)))


#: the largest rate problem solved by enumeration when Lemke's method ends on a ray
ENUMERATE = 12


def solve_rate_lcp(T: np.ndarray, r: np.ndarray):
    """The rate problem ``w = T z + r``, ``0 ≤ z ⊥ w ≥ 0``. Lemke's method first; its ray
    is no proof that there is no solution (the tableau of a frictional basis is no
    P-matrix: a closing pair under rough friction gave a 2 × 2 problem with a solution on
    which Lemke's method and the parametric path both stop), so a ray is checked by
    trying every complementary set of a small problem (fewest changes first) and by the
    parametric path on a larger one. The result has Lemke's fields (``status``,
    ``basis``, ``ray``)."""
    res = lemke(T, r)
    if res.success:
        return res
    k = r.size
    if k <= ENUMERATE:
        found = _enumerate(T, r)
        if found is not None:
            z, J = found
            basis = np.arange(k)
            basis[J] += k
            return LCPResult(z=z, w=T @ z + r, status=Status.SOLVED,
                             message="solved by enumeration of the complementary sets",
                             steps=0, residual=0.0, algorithm="enumeration", basis=basis)
        return res
    alt = load_path(T, r)
    return alt if alt.success else res


def _enumerate(T: np.ndarray, r: np.ndarray):
    """The solution with the fewest basic ``z`` of a small LCP, by trying every
    complementary set (``2^k`` solves of at most ``k × k``); None when there is none."""
    k = r.size
    scale = max(float(np.abs(r).max(initial=0.0)), 1e-300)
    for size in range(k + 1):
        for J in itertools.combinations(range(k), size):
            J = np.array(J, dtype=int)
            z = np.zeros(k)
            if size:
                A = T[np.ix_(J, J)]
                if abs(np.linalg.det(A)) <= 1e-12 * max(np.abs(A).max(), 1e-300) ** size:
                    continue
                z[J] = np.linalg.solve(A, -r[J])
            w = T @ z + r
            tol = 1e-10 * max(scale, float((np.abs(T) @ np.abs(z)).max(initial=0.0)))
            if z.min(initial=0.0) >= -tol and w.min(initial=0.0) >= -tol:
                return np.maximum(z, 0.0), J
    return None


class _Singular(Exception):
    """The basis of a state is singular (the state is not unique)."""
