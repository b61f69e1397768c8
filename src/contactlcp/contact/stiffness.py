"""The basic system, the contact stiffness matrix ``R`` and the load vector ``R_F``
(method.md section 3).

In the basic system every unilateral link of every pair (normal, and tangential where the
pair has friction) is a two-sided link. With the link operator ``B`` (``d = B u``, rows
``n·(u_a − u_b)`` then ``t·(u_a − u_b)``) the basic system is the saddle-point problem

    [ K  Bᵀ ] [  u ]   [ f ]
    [ B  0  ] [ -x ] = [ d ]

so ``x = R d + R_F`` with ``R = -S₂₂`` and ``R_F = -S₂₁ f`` (``S`` its inverse). It is
valid when a body is held only by the links (a block resting on another), where ``K`` is
singular. We factorize that sparse matrix once (prescribed displacements eliminated),
in the floating-mode coordinates of :mod:`contactlcp.contact.saddle`, and obtain ``R``
column block by column block from solves with unit dislocations; no inverse of ``K`` is
ever formed.
"""

from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field, replace

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
from threadpoolctl import threadpool_limits

from contactlcp.contact.budget import check_fits, dense_bytes
from contactlcp.contact.pairs import Pairs, side_words
from contactlcp.contact.saddle import FloatingModes, SaddleSolver, prescribed_rigid_motion
from contactlcp.contact.schur import (SchurSpace, all_finite, has_pardiso, link_coordinates,
                                      schur_engine, schur_R)
from contactlcp.errors import ModelError
from contactlcp.fem import LinearSystem, describe_motions

__all__ = ["BasicSystem", "link_operator", "basic_system"]

_BLOCK = 256  # right-hand sides per solve when R is computed


def link_operator(pairs: Pairs, dofmap) -> sp.csr_matrix:
    """Sparse ``B`` (links × DOFs): a normal row per pair, then a tangential row per pair
    with friction (``pairs.tangential``), each ``e·(u_a − Σ_k w_k u_bk)`` (side B as
    weighted nodes: one node of weight 1 node to node, none on a rigid base)."""
    nd = dofmap.node_dofs
    tan = pairs.tangential
    dirs = np.concatenate([pairs.normal, pairs.tangent[tan]])
    a = np.concatenate([pairs.node_a, pairs.node_a[tan]])
    bn, bw = pairs.b_side()
    b = np.concatenate([bn, bn[tan]])
    w = np.concatenate([bw, bw[tan]])
    k = np.arange(len(a))
    rows = [k, k]
    cols = [nd[a, 0], nd[a, 1]]
    vals = [dirs[:, 0], dirs[:, 1]]
    for j in range(b.shape[1]):
        has_b = (b[:, j] >= 0) & (w[:, j] != 0.0)
        bj = b[has_b, j]
        rows += [k[has_b], k[has_b]]
        cols += [nd[bj, 0], nd[bj, 1]]
        vals += [-w[has_b, j] * dirs[has_b, 0], -w[has_b, j] * dirs[has_b, 1]]
    return sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                         shape=(len(a), dofmap.n_dofs))


@dataclass
class BasicSystem:
    """The factorized basic system of a contact model.

    ``R`` (links × links) [N/m] and ``R_F`` (links) [N]; links are ordered as in
    :func:`link_operator`. :meth:`response` gives the displacement field and link forces
    for given dislocations.
    """

    system: LinearSystem
    pairs: Pairs
    B: sp.csr_matrix
    R: np.ndarray
    R_F: np.ndarray
    modes: FloatingModes = field(repr=False)
    #: the factorized saddle system, shared by the copies :meth:`with_loads` makes;
    #: factorized on first use where R came from the Schur complement
    _lazy: dict = field(repr=False)
    _rhs_u: np.ndarray = field(repr=False)
    _d_fixed: np.ndarray = field(repr=False)
    #: the rigid motion of each supported part that fits its prescribed displacements
    #: (all DOFs), and the prescribed values less it: the solve is for the rest
    _shift: np.ndarray = field(repr=False, default=None)
    _values: np.ndarray = field(repr=False, default=None)
    #: how R was computed: "pardiso", "superlu" (Schur complement) or "solves"
    route: str = "solves"
    #: the partial factorization of the Schur complement route, which also gives every
    #: response (None on the solves route: the saddle system gives them)
    _space: SchurSpace | None = field(repr=False, default=None)

    def _rigid_part(self, w: np.ndarray, rows: np.ndarray | None = None):
        """``(w − V α, α)``: the links' motion less the free rigid motions ``α`` (in the
        floating modes' coordinates) that fit it best on ``rows`` (all links by default).

        A free rigid motion costs no force (``R V = 0``), but computed, ``R (V α)`` is
        round-off of ``|R| |α|``: a block falling 5 m onto its support under a load of
        1e-3 Pa had its body balance off by 2e-2 of the load. Taken out first, the
        motion meets ``R`` with its elastic part alone, and the rigid part goes to the
        modes exactly."""
        k = self.modes.k
        if k == 0:
            return w, np.zeros(0)
        V = self._links_in_modes()
        sel = slice(None) if rows is None else rows
        if V[sel].size == 0 or not np.any(V[sel]):
            return w, np.zeros(k)
        alpha = np.linalg.lstsq(V[sel], w[sel], rcond=None)[0]
        return w - V @ alpha, alpha

    def _links_in_modes(self) -> np.ndarray:
        """``V = B T`` (links × floating modes), dense."""
        if self._lazy.get("V") is None:
            V = (self.B[:, self.system.free] @ self.modes.T).toarray()
            V.flags.writeable = False      # one array for every copy and result
            self._lazy["V"] = V
        return self._lazy["V"]

    def _from_links(self, w: np.ndarray, load: bool, alpha: np.ndarray | None = None):
        """``(u, u_def)`` with the links' motion ``w`` (less that of the prescribed
        displacements) and the floating modes moved by ``alpha`` on top, from the
        Schur space."""
        s = self.system
        if alpha is None:
            w, alpha = self._rigid_part(w)
        u_k, r = self._space.field(self.R, w, load)
        if alpha.size:
            r = r + alpha
        def_free = np.zeros(s.free.size)
        def_free[self.modes.kept] = u_k
        return self._assemble_u(def_free, self.modes.T @ r, load)

    def _scheme_in_links(self, active, d, follower, known):
        """:meth:`scheme_response` in the links' coordinates: the links that are not
        held get the relative displacements that give them their known (or follower)
        forces, from ``R`` (a dense solve on those links alone), then one solve for the
        field. Written in ``w = d − d₀`` (the motion less that of the prescribed
        displacements) with ``x = R w − g``, ``g`` the condensed load: where there is
        no load the free links' ``w`` is zero exactly, not the round-off of ``d₀``; the
        free rigid motions that the held links impose are taken out of ``w`` first
        (:meth:`_rigid_part`)."""
        m, nl = self.pairs.m, self.n_links
        tan = self.pairs.tangential
        R = self.R
        g = self._space.condensed_load()
        phi = np.zeros(nl) if follower is None else np.asarray(follower, float)
        kn = np.zeros(nl) if known is None else np.asarray(known, float)
        F = np.flatnonzero(~active)
        A = np.flatnonzero(active)
        w = np.zeros(nl)
        w[A] = np.asarray(d, float)[A] - self._d_fixed[A]
        w, alpha = self._rigid_part(w, A)
        w[F] = 0.0
        if F.size:
            # x_i − φ_i x_n(i) = known_i on the free links
            ref = np.arange(nl)
            ref[m:] = tan                            # each tangential link's normal one
            rows = R[F] - phi[F, None] * R[ref[F]]
            rhs = kn[F] + (g[F] - phi[F] * g[ref[F]]) - rows[:, A] @ w[A]
            try:
                lu, piv = la.lu_factor(rows[:, F], check_finite=True)
            except (ValueError, la.LinAlgError):
                return None
            dg = np.abs(np.diag(lu))
            if dg.size and not dg.min() > 1e-12 * dg.max():
                return None                         # a part the scheme leaves free
            w[F] = la.lu_solve((lu, piv), rhs)
        x = R @ w - g
        x[F] = kn[F]
        rows = np.flatnonzero(phi)
        x[rows] = phi[rows] * x[tan[rows - m]]
        u, u_def = self._from_links(w, True, alpha)
        return u, u_def, x

    @property
    def _solver(self) -> SaddleSolver:
        if self._lazy.get("solver") is None:
            s = self.system
            self._lazy["solver"] = _saddle(s, self.pairs, self.B,
                                           s.K[s.free][:, s.free], self.modes)
        return self._lazy["solver"]

    def _assemble_u(self, def_free, rigid_free, load: bool):
        """``(u, u_def)``: all DOFs, and the deformation alone (no rigid motion: neither
        the parts' floating modes nor the fitted prescribed motion), each computed
        without subtracting one large number from another."""
        s = self.system
        u_def = np.zeros(s.dofs.n_dofs)
        if load:
            u_def[s.fixed] = self._values
        u_def[s.free] = def_free
        u = u_def.copy()
        u[s.free] += rigid_free
        if load:
            u += self._shift
        return u, u_def

    @property
    def n_links(self) -> int:
        return self.B.shape[0]

    def response(self, d: np.ndarray, load: bool = True) -> tuple[np.ndarray, np.ndarray]:
        """Nodal displacements ``u`` (all DOFs) and link forces ``x`` of the basic system
        with dislocations ``d`` imposed (with the external loads when ``load``)."""
        u, _, x = self.response_parts(d, load)
        return u, x

    def scheme_response(self, active: np.ndarray, d: np.ndarray,
                        follower: np.ndarray | None = None, known: np.ndarray | None = None):
        """``(u, u_def, x)`` of the working scheme in which only the links ``active``
        (a boolean mask over the links) are held, with dislocations ``d`` on them and
        the external loads; the other links carry no force, or a known one. None when
        that scheme is singular (a part it leaves free).

        ``follower`` (links; 0 where unused) puts, on the tangential link of a slipping
        pair, the force ``follower × x_n`` of its normal link (Coulomb: ``x_t = ∓f x_n``)
        instead of holding it; ``known`` (links) are forces of links that are not held
        (a slipping Tresca pair: ``∓r``).

        This is the final state of the LCP solved again in the finite-element space: a
        pair that stays open has no link, instead of one dislocated by ``z_n − g0`` (a
        difference that loses the digits of the gap: with gaps far larger than the
        elastic displacements, ``R (z_n − g0)`` is round-off of ``R g0``), and a pair
        that slips is on its friction limit exactly."""
        if self._space is not None:
            return self._scheme_in_links(np.asarray(active, bool), d, follower, known)
        s = self.system
        m = self.pairs.m
        tan = self.pairs.tangential
        Bf = self.B[:, s.free]
        H = Bf[active]
        G = H
        if follower is not None and np.any(follower):
            # the normal link of a slipping pair also carries its tangential force
            rows = np.flatnonzero(follower)                 # tangential links
            normal = tan[rows - m]                          # their normal links
            pos = np.full(self.n_links, -1)
            pos[np.flatnonzero(active)] = np.arange(int(active.sum()))
            extra = sp.csr_matrix((follower[rows], (pos[normal], rows)),
                                  shape=(H.shape[0], self.n_links)) @ Bf
            G = H + extra
        # the known link forces are loads of the scheme
        f_known = Bf.T @ known if known is not None and np.any(known) else 0.0
        try:
            solver = SaddleSolver(s.K[s.free][:, s.free], self.modes, G.T, H)
        except RuntimeError:
            return None
        rhs = solver.rhs(self._rhs_u + f_known, d[active] - self._d_fixed[active],
                         self.modes.T.T @ (s.f[s.free] + f_known))
        uf, rigid_f, xa = solver.split(solver.solve(rhs), s.free.size)
        if not (np.all(np.isfinite(uf)) and np.all(np.isfinite(xa))):
            return None
        u, u_def = self._assemble_u(uf, rigid_f, True)
        x = np.zeros(self.n_links) if known is None else known.copy()
        x[active] = xa
        if follower is not None and np.any(follower):
            rows = np.flatnonzero(follower)
            x[rows] = follower[rows] * x[tan[rows - m]]
        return u, u_def, x

    def displacement_functional(self, c: np.ndarray) -> np.ndarray:
        """``g`` (links) with ``c · u = g · d`` for the displacements ``u`` (all DOFs) of
        :meth:`response` ``(d, load=False)``: one adjoint solve, after which a
        displacement functional costs a dot product per state."""
        s = self.system
        cf = np.asarray(c, float)[s.free]
        if self._space is not None:
            return self._space.functional(self.R, np.concatenate([cf[self.modes.kept],
                                                                  self.modes.T.T @ cf]))
        solver = self._solver
        top = np.concatenate([cf[self.modes.kept], self.modes.T.T @ cf,
                              np.zeros(solver.n_x)])
        return solver.solve_transposed(top)[solver.n_u + solver.n_r:]

    def with_loads(self, f: np.ndarray, values: np.ndarray) -> "BasicSystem":
        """This basic system under other loads: load vector ``f`` (all DOFs) and
        prescribed values ``values`` (on ``system.fixed``), with the same factorization
        (one solve for the new ``R_F``). The supports must be the same DOFs: a load
        history changes the factors of the load cases, never which DOFs are held."""
        s = self.system
        system = replace(s, f=np.asarray(f, float), values=np.asarray(values, float))
        shift = prescribed_rigid_motion(system)
        values = system.values - shift[s.fixed]
        rhs_u = system.f[s.free] - s.K[s.free][:, s.fixed] @ values
        d_fixed = self.B[:, s.fixed] @ values + self.B @ shift
        f_modes = self.modes.T.T @ system.f[s.free]
        space = self._space
        if space is not None:
            space, R_F = space.load(np.concatenate([rhs_u[self.modes.kept], f_modes]),
                                    self.R, d_fixed)
        else:
            rhs_f = self._solver.rhs(rhs_u, -d_fixed, f_modes)
            R_F = self._solver.split(self._solver.solve(rhs_f), s.free.size)[2]
        return replace(self, system=system, R_F=R_F, _rhs_u=rhs_u, _d_fixed=d_fixed,
                       _shift=shift, _values=values, _space=space)

    def response_parts(self, d: np.ndarray, load: bool = True):
        """``(u, u_def, x)``: as :meth:`response`, with the deformation alone (``u`` less
        every rigid motion: the floating modes and the fitted prescribed motion), for
        ``K u`` without the round-off of ``K`` times a rigid motion."""
        if self._space is not None:
            w = d - self._d_fixed if load else np.asarray(d, float)
            w, alpha = self._rigid_part(w)
            u, u_def = self._from_links(w, load, alpha)
            x = self.R @ w - (self._space.condensed_load() if load else 0.0)
            return u, u_def, x
        s = self.system
        rhs = self._solver.rhs(self._rhs_u if load else None,
                               d - (self._d_fixed if load else 0.0),
                               self.modes.T.T @ s.f[s.free] if load else None)
        uf, rigid_f, x = self._solver.split(self._solver.solve(rhs), s.free.size)
        u, u_def = self._assemble_u(uf, rigid_f, load)
        return u, u_def, x


def _saddle_failure(system: LinearSystem, pairs: Pairs, B) -> str:
    """Why the basic system is singular, in words."""
    modes = FloatingModes(system)
    if modes.k:
        # the combinations of the parts' free rigid motions that no contact link
        # restrains: parts held only by each other (no support anywhere) move together
        BT = (B[:, system.free] @ modes.T).toarray() if B.shape[0] else np.zeros((0, modes.k))
        if BT.size and np.abs(BT).max() > 0:
            _, sv, vt = np.linalg.svd(BT)
            rank = int((sv > 1e-10 * sv[0]).sum())
            null = vt[rank:]
        else:
            null = np.eye(modes.k)
        if len(null):
            who, words = [], None
            for motion, c0, c1 in modes.parts:
                part = null[:, c0:c1] @ motion.basis        # each null vector's motion
                if np.abs(part).max() <= 1e-8:
                    continue
                who += list(motion.bodies)
                if words is None:
                    u, sv2, vt2 = np.linalg.svd(part, full_matrices=False)
                    span = vt2[:int((sv2 > 1e-8 * sv2[0]).sum())]
                    X = system.dofs.coords[motion.nodes]
                    scale = max(float(np.ptp(X, axis=0).max()), 1e-300)
                    words = ", ".join(describe_motions(span, motion.centre, scale))
            names = ("body " if len(who) == 1 else "bodies ") + ", ".join(repr(b) for b in who)
            move = "can move" if len(who) == 1 else "can move together"
            if not system.fixed.size and not np.any(pairs.node_b < 0):
                return (f"the system is a mechanism: the model has no support at all and no "
                        f"rigid base, so {names} {move} freely ({words}). Add supports "
                        "([[supports]], e.g. the base of the lowest body fixed in u and v)")
            if pairs.m == 0:          # a linear model: nothing but supports holds it
                return (f"the system is a mechanism: {names} {move} freely ({words}): the "
                        "model has no contact interface and its supports do not hold "
                        f"{'it' if len(who) == 1 else 'them'}. Add supports, or the "
                        "contact interface that carries it ([[interfaces]])")
            return (f"the system is a mechanism: {names} {move} freely ({words}) even "
                    "with every contact link closed. Add supports that hold it, or friction "
                    "on its contact (a frictionless contact has no tangential link)")
    Bf = B[:, system.free]
    empty = np.flatnonzero(np.asarray(abs(Bf).sum(axis=1)).ravel() == 0)
    if empty.size:
        i = int(empty[0])
        p = i if i < pairs.m else int(pairs.tangential[i - pairs.m])
        return (f"the link of {pairs.describe(p)} joins two fixed points (both nodes are "
                "supported in its direction); remove the support or the pair")
    diag = np.abs(system.K.diagonal())
    if diag.size and not np.all(np.isfinite(diag)) or (diag.size and diag.max() < 1e-200):
        return ("the stiffness matrix is not usable (its entries are not finite or "
                f"vanish: largest diagonal {diag.max():.3g}); check Young's moduli, "
                "thicknesses and areas")
    return ("the basic system (every contact link closed) is singular although every "
            "body is held by supports or links: two links act on the same motion, or the "
            "model has an internal mechanism; check duplicated pairs, normals and hinges")


def _floating_null_space(R: np.ndarray, V: np.ndarray) -> np.ndarray:
    """``R`` with ``R V = 0`` exactly, ``V`` (links × k) the dislocations of the rigid
    motions the supports leave free (``B T``, one column per floating mode).

    A free rigid motion strains nothing, so it costs no link force: ``R V = 0`` in exact
    arithmetic. Computed, ``R V`` is round-off of the stiffest body's stiffness (measured
    ``|R V| / |R|`` from 5e-14 for the Hertz blocks to 1e-7 at a modulus ratio of 4e8),
    and the LCP sees it as data: the zero-load motions of a floating body (a roller
    rolling on its contact, a block dropping onto its support) get a load rate or a
    stiffness of that size, with a sign set by round-off, which the pivoting then obeys
    (the increasing-load path turned back at zero load, or ran to full load along a
    free motion of a body as if it were stiff). The orthogonal projection ``P R P``
    (``P = I − Q Qᵀ``, ``Q`` an orthonormal basis of ``V``) removes exactly that part:
    the exact ``R`` is unchanged by it, so the error is only reduced."""
    if V.size == 0 or not np.any(V):
        return R
    Q, _ = np.linalg.qr(V)
    # P R P = R − A Qᵀ − Q Aᵀ with A = R Q − ½ Q (Qᵀ R Q): symmetric as written, so the
    # two rank-k terms are one product and its transpose, applied in place
    RQ = R @ Q
    A = RQ - 0.5 * Q @ (Q.T @ RQ)
    C = A @ Q.T
    C += C.T.copy()         # exactly symmetric (a + b == b + a), so R stays so
    R -= C
    del C
    # entries within the projection's own round-off (a few eps of max|R|) are zeros: a
    # column one element wide standing on two pairs has a normal block that is zero in
    # exact arithmetic (both normal motions are rigid) and 8e-17 max|R| computed, which
    # a ray of length 1e8 turns into forces of the size of the loads (its tipping was
    # then "a numerical failure" instead of a mechanism, depending on the machine's
    # rounding)
    tiny = 4.0 * np.finfo(float).eps * max(-R.min(initial=0.0), R.max(initial=0.0))
    R[(R <= tiny) & (R >= -tiny)] = 0.0
    return R


def basic_system(system: LinearSystem, pairs: Pairs, route: str | None = None) -> BasicSystem:
    """Factorize the basic system and compute ``R`` and ``R_F``.

    ``route`` chooses how (default :func:`~contactlcp.contact.schur.schur_engine`: MKL
    PARDISO's Schur complement where the ``mkl`` package is installed, else SuperLU's):
    "pardiso" or "superlu" compute ``R`` as the Schur complement of one partial
    factorization (:mod:`contactlcp.contact.schur`), "solves" from solves of the saddle
    system with unit dislocations. Where the Schur complement does not apply the solves
    are used; ``BasicSystem.route`` says which route was taken. Pairs whose dense
    matrices would not fit in the machine's memory are a ModelError, raised before the
    factorization (:mod:`contactlcp.contact.budget`)."""
    _check_size(pairs)
    dofmap = system.dofs
    B = link_operator(pairs, dofmap)
    free, fixed = system.free, system.fixed
    K = system.K
    Bf = B[:, free]
    # prescribed displacements: the rigid motion of each part that fits them is taken
    # out (K times it is zero), so that K meets only what is left of them. A stiff
    # block pushed by a prescribed translation otherwise gives K_stiff × u round-off in
    # every force (2e-5 of the reactions at a modulus ratio of 1e10)
    shift = prescribed_rigid_motion(system)
    values = system.values - shift[fixed]
    # the load on the free DOFs; for the modes only f itself counts, since
    # Tᵀ K_free,fixed = 0 (a free mode does not strain the supported DOFs)
    prescribed = np.zeros(dofmap.n_dofs)
    prescribed[fixed] = values
    rhs_u = (system.f - K @ prescribed)[free]
    # dislocation caused by the prescribed displacements (and their rigid part)
    d_fixed = B[:, fixed] @ values + B @ shift
    # pinned DOFs away from the contact, where the part allows it (schur.py)
    touched = np.zeros(free.size, bool)
    touched[np.unique(Bf.indices)] = True
    modes = FloatingModes(system, avoid=touched)
    f_modes = modes.T.T @ system.f[free]
    V = Bf @ modes.T                     # the links' motion in the floating modes
    schur = None
    engine = route or schur_engine()
    if engine not in ("pardiso", "superlu", "solves"):
        raise ValueError(f"route {engine!r}: expected 'pardiso', 'superlu' or 'solves'")
    if engine == "pardiso" and not has_pardiso():
        raise ModelError("route 'pardiso' needs MKL's runtime: pip install mkl")
    if engine != "solves" and pairs.m:     # no pairs (a linear model): no Schur block
        piv = link_coordinates(pairs, dofmap, free, modes.kept, K.diagonal()[free])
        if piv is not None:
            H = sp.hstack([Bf[:, modes.kept], V], format="csr")
            f_y = np.concatenate([rhs_u[modes.kept], f_modes])
            schur = schur_R(K, free[modes.kept], H, piv, pairs, f_y, d_fixed, engine)
            if schur is not None and schur.perturbed:
                schur = None     # PARDISO perturbed a pivot: not exact, use solves
    if schur is None:
        solver = _saddle(system, pairs, B, K[free][:, free], modes)
        R, R_F = _by_solves(solver, free.size, B.shape[0], rhs_u, d_fixed, f_modes)
        how = "solves"
    else:
        solver = None          # factorized when a response is asked for
        R, R_F, how = schur.R, schur.R_F, schur.engine
    R = _floating_null_space(R, V.toarray())
    if not (all_finite(R) and all_finite(R_F)):
        raise ModelError(_saddle_failure(system, pairs, B))
    return BasicSystem(system, pairs, B, R, R_F, modes, {"solver": solver}, rhs_u,
                       d_fixed, shift, values, how, None if schur is None else schur.space)


def _check_size(pairs: Pairs) -> None:
    """The dense matrices of all pairs (``R``, the LCP's) must fit in memory."""
    m, mt = pairs.m, pairs.tangential.size
    if m == 0:
        return
    count = np.bincount(pairs.interface, minlength=len(pairs.names))
    each = ", ".join(f"{name!r}: {int(k):,}" for name, k in zip(pairs.names, count))
    big = int(np.argmax(count)) if count.size else 0
    side = pairs.coords[pairs.interface == big]
    check_fits(dense_bytes(m, mt), f"the {m:,} contact pairs ({each})",
               f"The meshes along the interfaces bound them: side A of interface "
               f"{pairs.names[big]!r} has {side_words(side)}. Mesh the interfaces more "
               "coarsely (fewer nodes on side A), or give side A only the part that can "
               "touch.", tangential=mt > 0)


def _saddle(system, pairs, B, Kff, modes) -> SaddleSolver:
    """The factorized saddle system of the basic system; a ModelError that says why
    where it is singular."""
    try:
        return SaddleSolver(Kff, modes, B[:, system.free].T, B[:, system.free])
    except RuntimeError:
        raise ModelError(_saddle_failure(system, pairs, B)) from None


def _by_solves(solver: SaddleSolver, nf: int, nl: int, rhs_u, d_fixed, f_modes):
    """``(R, R_F)`` from solves of the saddle system: link forces of unit
    dislocations, in blocks of right-hand sides. The blocks are independent and
    SuperLU's solve releases the GIL, so they run on all cores, each with one BLAS
    thread (measured at 1001 pairs on two cores: 9.0 s serial, 4.7 s so). The route
    where the Schur complement does not apply (:mod:`contactlcp.contact.schur`)."""
    nu_r = solver.n_u + solver.n_r
    R = np.empty((nl, nl))

    def column_block(j0: int) -> None:
        j1 = min(j0 + _BLOCK, nl)
        E = np.zeros((nu_r + nl, j1 - j0))
        E[nu_r + np.arange(j0, j1), np.arange(j1 - j0)] = 1.0
        R[:, j0:j1] = -solver.solve(E, refine=0)[nu_r:]

    starts = range(0, nl, _BLOCK)
    workers = min(len(starts), os.cpu_count() or 1, 8)
    if workers > 1:
        with threadpool_limits(limits=1, user_api="blas"), ThreadPoolExecutor(workers) as pool:
            list(pool.map(column_block, starts))
    else:
        for j0 in starts:
            column_block(j0)
    R = 0.5 * (R + R.T)  # symmetric in exact arithmetic
    R_F = solver.split(solver.solve(solver.rhs(rhs_u, -d_fixed, f_modes)), nf)[2]
    return R, R_F
