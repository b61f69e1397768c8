"""The linear solve ``K u = f + r`` with supports, and the diagnosis of free motions.

Prescribed DOFs ``p`` are eliminated: ``K_ff u_f = f_f − K_fp u_p``; reactions are
``r = K u − f`` on the constrained DOFs (zero elsewhere). Singular stiffness is
detected here, not in assembly, because the contact layer assembles bodies that only
contact holds. Before factorizing, every connected part of the model is checked for
rigid-body motions its supports leave free (translation x, translation y, rotation);
a singular factorization after that means an internal mechanism.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.sparse.csgraph import connected_components

from contactlcp.errors import ModelError
from contactlcp.fem.assembly import LinearSystem, assemble
from contactlcp.fem.dofs import element_dofs
from contactlcp.fem.rigid import rigid_rows

__all__ = ["Solution", "RigidMotion", "solve_linear", "rigid_motions", "describe_motions",
           "factorize", "resultant"]


@dataclass
class Solution:
    """Result of :func:`solve_linear`.

    ``u`` nodal displacements (all DOFs) [m, rad], ``reactions`` support reactions on the
    constrained DOFs, zero elsewhere [N, N·m], ``system`` what was solved.
    """

    u: np.ndarray
    reactions: np.ndarray
    system: LinearSystem = field(repr=False)

    @property
    def dofs(self):
        return self.system.dofs

    def displacements(self, body: str, components: str = "uv") -> np.ndarray:
        """Displacements ``(n_local, len(components))`` of the nodes of a body (NaN for a
        rotation the node does not have)."""
        d = self.dofs.dofs(body, None, components)
        out = np.where(d >= 0, self.u[np.maximum(d, 0)], np.nan)
        return out

    def node_reactions(self, body: str, components: str = "uv") -> np.ndarray:
        """Reactions ``(n_local, len(components))`` at the nodes of a body."""
        d = self.dofs.dofs(body, None, components)
        return np.where(d >= 0, self.reactions[np.maximum(d, 0)], 0.0)

    def resultant(self) -> np.ndarray:
        """Total reaction ``(Rx, Ry, M about the origin)``."""
        return resultant(self.dofs, self.reactions)


def resultant(dofmap, v: np.ndarray, round_off: float = 0.0) -> np.ndarray:
    """Resultant ``(Σ Fx, Σ Fy, Σ (x Fy − y Fx + M))`` of a nodal force vector ``v``
    (loads or reactions), moments about the origin. With ``round_off`` (e.g. 1e-12) a
    component within that fraction of ``Σ|v|`` (the moment: times the model size) is
    round-off and returned as 0 (the moment of a body's weight about its own centre
    line, 2.6e-13 N·m, is 0)."""
    nd = dofmap.node_dofs
    x, y = dofmap.coords[:, 0], dofmap.coords[:, 1]
    fx, fy = v[nd[:, 0]], v[nd[:, 1]]
    m = np.where(nd[:, 2] >= 0, v[np.maximum(nd[:, 2], 0)], 0.0)
    out = np.array([fx.sum(), fy.sum(), (x * fy - y * fx + m).sum()])
    if round_off > 0:
        size = float(np.ptp(dofmap.coords, axis=0).max()) if len(x) > 1 else 1.0
        floor = round_off * float(np.abs(v).sum()) * np.array([1.0, 1.0, size])
        out[np.abs(out) <= floor] = 0.0
    return out


@dataclass(frozen=True)
class RigidMotion:
    """A connected part of the model that its supports do not hold.

    ``bodies`` the body names in it, ``nodes`` its global nodes, ``basis (k, 3)`` the
    free rigid motions as ``(a, b, c)``: displacement ``(a − c (y − y₀), b + c (x − x₀))``
    about the centre ``(x₀, y₀)`` of the part, ``free`` a description of each.
    """

    bodies: tuple[str, ...]
    nodes: np.ndarray
    centre: np.ndarray
    basis: np.ndarray
    free: tuple[str, ...]

    def message(self) -> str:
        who = ", ".join(repr(b) for b in self.bodies)
        what = "body" if len(self.bodies) == 1 else "bodies"
        return (f"{what} {who} can move as a rigid body: free {', '.join(self.free)}; "
                "add supports (Model.fix) that hold it")


def part_labels(system: LinearSystem) -> np.ndarray:
    """Connected-part label of every global node (elements connect their nodes);
    computed once per system (its mesh does not change)."""
    if getattr(system, "_part_labels", None) is not None:
        return system._part_labels
    dm = system.dofs
    rows, cols = [], []
    for b in system.model.bodies:
        g = dm.nodes(b.name)[b.mesh.elements]
        if g.size:
            rows.append(np.repeat(g[:, :1], g.shape[1], axis=1).ravel())
            cols.append(g.ravel())
    r = np.concatenate(rows) if rows else np.zeros(0, np.int64)
    c = np.concatenate(cols) if cols else np.zeros(0, np.int64)
    A = sp.coo_matrix((np.ones(len(r)), (r, c)), shape=(dm.n_nodes, dm.n_nodes))
    labels = connected_components(A, directed=False)[1]
    labels.flags.writeable = False       # shared by every caller
    system._part_labels = labels
    return labels


def describe_motions(basis: np.ndarray, centre: np.ndarray, scale: float) -> tuple[str, ...]:
    """Words for the rigid motions spanned by ``basis (k, 3)`` (rows ``(a, b, c)``:
    displacement ``(a − c (y − y₀)/scale, b + c (x − x₀)/scale)``), e.g. "translation in x"."""
    k = len(basis)
    if k == 3:
        return ("translation in x", "translation in y", "rotation")
    P = basis.T @ basis                                  # projector on the free span
    free = []
    tx = np.linalg.norm(P @ [1.0, 0.0, 0.0] - [1.0, 0.0, 0.0]) < 1e-8
    ty = np.linalg.norm(P @ [0.0, 1.0, 0.0] - [0.0, 1.0, 0.0]) < 1e-8
    if tx:
        free.append("translation in x")
    if ty:
        free.append("translation in y")
    if len(free) < k:
        rot = basis[np.argmax(np.abs(basis[:, 2]))]
        if abs(rot[2]) < 1e-8:
            a, b = rot[:2] / np.hypot(*rot[:2])
            free.append(f"translation along ({a:.3g}, {b:.3g})")
        elif not (tx or ty):
            a, b, c = rot
            x0, y0 = centre + np.array([-b, a]) / c * scale
            free.append(f"rotation about ({x0:.6g}, {y0:.6g})")
        else:
            free.append("rotation")
    return tuple(free)


def rigid_motions(system: LinearSystem) -> list[RigidMotion]:
    """Rigid-body motions left free by the supports, per connected part of the model.

    A part is a set of nodes connected by elements (joined bodies form one part). A
    support of ``u`` at ``(x, y)`` restrains the rigid motion ``(a, b, c)`` by
    ``a − c (y − y₀) = 0``, of ``v`` by ``b + c (x − x₀) = 0``, of ``θ`` by ``c = 0``;
    the null space of these rows is what is free. Internal mechanisms (hinge chains)
    are not found here; the factorization in :func:`solve_linear` reports them.
    """
    dm = system.dofs
    label = part_labels(system)
    fixed = np.zeros(dm.n_dofs, bool)
    fixed[system.fixed] = True
    nd = dm.node_dofs
    out = []
    for part in range(label.max() + 1 if len(label) else 0):
        nodes = np.flatnonzero(label == part)
        X = dm.coords[nodes]
        centre = X.mean(axis=0)
        scale = max(float(np.ptp(X, axis=0).max()), 1e-300) if len(X) > 1 else 1.0
        d = nd[nodes]
        held = (d >= 0) & fixed[np.maximum(d, 0)]
        C = rigid_rows((X - centre) / scale, held)
        if len(nodes) == 1:
            continue                                     # a lone node: see _no_stiffness
        if len(C):
            # C is (held DOFs × 3): the thin SVD of C padded with three zero rows has
            # the whole 3 × 3 V, without the (held × held) U of the full one
            _, s, vt = np.linalg.svd(np.vstack([C, np.zeros((3, 3))]), full_matrices=False)
            rank = int((s > 1e-10 * max(s[0], 1e-300)).sum())
        else:
            vt, rank = np.eye(3), 0
        if rank == 3:
            continue
        basis = vt[rank:]
        bodies = tuple(dict.fromkeys(dm.body_names[i] for i in dm.owner_body[nodes]))
        out.append(RigidMotion(bodies, nodes, centre, basis, describe_motions(basis, centre, scale)))
    return out


def factorize(A: sp.spmatrix):
    """Sparse LU of a symmetric positive-definite matrix (SuperLU in symmetric mode with
    a minimum-degree ordering of ``A + Aᵀ``); returns the ``splu`` object, whose
    ``solve(b)`` gives ``A⁻¹ b``. Raises RuntimeError when ``A`` is exactly singular."""
    return spla.splu(sp.csc_matrix(A), permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                     options=dict(SymmetricMode=True))


def _no_stiffness(system: LinearSystem, free: np.ndarray) -> None:
    diag = system.K.diagonal()
    scale = float(np.abs(diag).max()) if diag.size else 0.0
    zero = free[np.abs(diag[free]) <= 1e-14 * scale]
    if zero.size:
        what = system.dofs.describe_dof(int(zero[0]))
        more = f" ({zero.size - 1} more DOFs have none either)" if zero.size > 1 else ""
        raise ModelError(f"{what} has no stiffness (no element resists it){more}; connect "
                         "the node to an element that does, remove the node, or fix that DOF")


def solve_linear(model_or_system, case=None) -> Solution:
    """Solve the linear model (a Model, assembled here for ``case``, or a LinearSystem).

    Raises :class:`~contactlcp.errors.ModelError` when the model cannot be solved:
    a DOF without stiffness, a body free as a rigid body (which one and which motion),
    or a mechanism.
    """
    system = (model_or_system if isinstance(model_or_system, LinearSystem)
              else assemble(model_or_system, case))
    K, f = system.K, system.f
    n = system.dofs.n_dofs
    free = system.free
    _no_stiffness(system, free)
    motions = rigid_motions(system)
    if motions:
        raise ModelError("; ".join(m.message() for m in motions))
    u = np.zeros(n)
    u[system.fixed] = system.values
    rhs = f[free] - K[free][:, system.fixed] @ system.values
    Kff = K[free][:, free]
    try:
        lu = factorize(Kff)
        uf = lu.solve(rhs)
    except RuntimeError:
        uf = None
    ok = uf is not None and np.all(np.isfinite(uf))
    if ok:
        # A mechanism shows as a pivot that kept almost none of the digits of its
        # diagonal entry (round-off, ~1e-16 relative, when it is not an exact zero).
        # Genuine ill-conditioning stays far above: a 512-element cantilever with a
        # slenderness of 80,000 has a smallest ratio of 4e-12.
        pivots = np.abs(lu.U.diagonal())
        ok = bool(np.all(pivots > 1e-13 * np.abs(Kff.diagonal()[lu.perm_c])))
    if ok:
        # safety net: the residual of an ill-conditioned but sound model is ~κ·eps
        # relative (1e-5 for that cantilever); a mechanism's is of order one
        res = np.linalg.norm(Kff @ uf - rhs)
        ok = res <= 1e-2 * np.linalg.norm(rhs) or not np.any(rhs)
    if not ok:
        raise ModelError(_mechanism_message(system, free))
    u[free] = uf
    r = K @ u - f
    reactions = np.zeros(n)
    reactions[system.fixed] = r[system.fixed]
    return Solution(u, reactions, system)


def _mechanism_message(system: LinearSystem, free: np.ndarray) -> str:
    """Name the bodies of a mechanism: those whose free DOFs carry a null vector."""
    hint = ("the stiffness matrix is singular although every part is supported against "
            "rigid-body motion: the model contains a mechanism")
    try:
        Kff = system.K[free][:, free]
        shift = 1e-8 * abs(Kff.diagonal()).max()
        lu = spla.splu(sp.csc_matrix(Kff + shift * sp.eye(len(free))))
        v = np.random.default_rng(0).standard_normal(len(free))
        for _ in range(3):                              # inverse iteration
            v = lu.solve(v)
            v /= np.linalg.norm(v)
        full = np.zeros(system.dofs.n_dofs)
        full[free] = v
        names = []
        for b in system.model.bodies:
            ed = element_dofs(b, system.dofs)
            if ed.size and np.abs(full[ed]).max() > 1e-3:
                names.append(b.name)
        big = system.dofs.describe_dof(int(free[np.argmax(np.abs(v))]))
        return (f"{hint} in body {', '.join(map(repr, names))} (largest motion: {big}); "
                "check hinges, bar-only nodes and joints")
    except Exception:                                    # diagnosis is best effort
        return hint + "; check hinges, bar-only nodes and joints"
