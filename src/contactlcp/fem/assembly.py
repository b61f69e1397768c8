"""Sparse assembly of the stiffness matrix, the load vector and the supports.

Every body contributes a batch of element matrices ``Kₑ (ne, nd, nd)`` computed at once
(no Python loop over elements) and its element DOF table ``(ne, nd)``; all batches go
into one COO triplet list that is summed into CSR in one pass.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from contactlcp.errors import ModelError
from contactlcp.fem.checks import check_body_data, check_geometry
from contactlcp.fem.dofs import COMPONENTS, DofMap, element_dofs, number_dofs
from contactlcp.fem.loads import combination, load_vector

__all__ = ["LinearSystem", "assemble", "element_stiffness", "stiffness_matrix",
           "constraints", "check_model"]


@dataclass
class LinearSystem:
    """The assembled linear problem ``K u = f + r`` with ``u[fixed] = values``.

    ``K`` (CSR, ``n_dofs × n_dofs``, symmetric, unconstrained) [N/m], ``f`` the load
    vector [N], ``dofs`` the :class:`~contactlcp.fem.dofs.DofMap`, ``fixed`` the sorted
    constrained DOFs and ``values`` their prescribed displacements, ``case`` the load
    combination used. Unpacks as ``K, f, dofs = assemble(model)``.
    """

    K: sp.csr_matrix
    f: np.ndarray
    dofs: DofMap
    fixed: np.ndarray
    values: np.ndarray
    model: object = field(repr=False)
    case: dict[str, float] = field(default_factory=dict)
    #: the connected-part label of every node (:func:`contactlcp.fem.part_labels`),
    #: computed once: the mesh of a system does not change
    _part_labels: np.ndarray | None = field(default=None, init=False, repr=False,
                                            compare=False)

    def __iter__(self):
        return iter((self.K, self.f, self.dofs))

    @property
    def free(self) -> np.ndarray:
        """The unconstrained DOFs, sorted."""
        mask = np.ones(self.dofs.n_dofs, bool)
        mask[self.fixed] = False
        return np.flatnonzero(mask)


def check_model(model) -> None:
    """All input checks (parameters, connectivity, element shapes); raises ModelError."""
    for b in model.bodies:
        check_body_data(b)
        check_geometry(b)


def element_stiffness(body) -> np.ndarray:
    """Stiffness matrices of all elements of a body, global axes, ``(ne, nd, nd)``
    (the element kind's ``stiffness``)."""
    return body.kind.stiffness(body)


def stiffness_matrix(model, dofmap: DofMap) -> sp.csr_matrix:
    """Global stiffness ``K = Σₑ Aₑᵀ Kₑ Aₑ`` as CSR."""
    rows, cols, data = [], [], []
    idx = np.int32 if dofmap.n_dofs < 2**31 - 1 else np.int64
    for b in model.bodies:
        if b.mesh.n_elements == 0:
            continue
        Ke = element_stiffness(b)
        ed = element_dofs(b, dofmap).astype(idx)
        nd = ed.shape[1]
        rows.append(np.repeat(ed, nd, axis=1).ravel())
        cols.append(np.tile(ed, (1, nd)).ravel())
        data.append(Ke.ravel())
        del Ke
    n = dofmap.n_dofs
    if not data:
        return sp.csr_matrix((n, n))
    K = sp.coo_matrix((np.concatenate(data), (np.concatenate(rows), np.concatenate(cols))),
                      shape=(n, n)).tocsr()
    K.sum_duplicates()
    return K


def constraints(model, dofmap: DofMap, case=None) -> tuple[np.ndarray, np.ndarray]:
    """Constrained DOFs (sorted) and their prescribed values from ``model.supports``
    for a load case or combination (a support with a ``case`` is scaled by its factor,
    0 when that case is not applied).

    A DOF constrained twice must get the same value both times."""
    dofs, vals = [], []
    factors = combination(model, case) if any(
        getattr(s, "case", None) is not None for s in model.supports) else {}
    for s in model.supports:
        b = model.body(s.body)
        local = b.node_ids(s.nodes)
        comps = s.dofs.replace("θ", "t")
        if not comps or any(c not in COMPONENTS for c in comps):
            raise ModelError(f"support on body {b.name!r}: dofs must be a string of 'u', "
                             f"'v', 't' (rotation), got {s.dofs!r}")
        d = dofmap.dofs(b.name, local, comps)
        v = _support_values(s, b, local, comps)
        if getattr(s, "case", None) is not None:
            if s.case not in model.load_cases:
                raise ModelError(f"support on body {b.name!r}: no load case {s.case!r}; "
                                 f"cases: {sorted(model.load_cases)}")
            v = v * factors.get(s.case, 0.0)
        missing = np.argwhere(d < 0)
        if missing.size:
            raise ModelError(f"support on body {b.name!r}: node {local[missing[0][0]]} has "
                             "no rotation DOF (no beam attaches to it); fix only 'u', 'v'")
        dofs.append(d.ravel())
        vals.append(np.asarray(v, float).ravel())
    if not dofs:
        return np.zeros(0, np.int64), np.zeros(0)
    d, v = np.concatenate(dofs), np.concatenate(vals)
    order = np.lexsort((v, d))
    d, v = d[order], v[order]
    first = np.r_[True, d[1:] != d[:-1]]
    same = np.r_[False, d[1:] == d[:-1]]
    scale = max(float(np.abs(v).max()), 1e-300)
    clash = np.flatnonzero(same & (np.abs(np.diff(v, prepend=0.0)) > 1e-12 * scale))
    if clash.size:
        raise ModelError(f"{dofmap.describe_dof(int(d[clash[0]]))} is prescribed twice with "
                         f"different values ({v[clash[0] - 1]:g} and {v[clash[0]]:g}); "
                         "keep one support for it")
    return d[first], v[first]


def _support_values(s, b, local: np.ndarray, comps: str) -> np.ndarray:
    """Prescribed values ``(n_nodes, n_components)`` of a support."""
    n, k = len(local), len(comps)
    if callable(s.value):
        r = s.value(b.mesh.nodes[local, 0], b.mesh.nodes[local, 1])
        r = [r] if k == 1 else list(r)
        if len(r) != k:
            raise ModelError(f"support on body {b.name!r}: value(x, y) must return {k} "
                             f"arrays, one per component {comps!r}, got {len(r)}")
        try:
            v = np.column_stack([np.broadcast_to(np.asarray(ri, float), (n,)) for ri in r])
        except (TypeError, ValueError):
            raise ModelError(f"support on body {b.name!r}: value(x, y) must return numbers, "
                             f"one per node ({n} nodes), for each component {comps!r}") from None
    else:
        try:
            v = np.asarray(s.value, dtype=float)
        except (TypeError, ValueError):
            raise ModelError(f"support on body {b.name!r}: value must be numbers, got "
                             f"{s.value!r:.60}") from None
        if v.ndim == 0:
            v = np.full((n, k), float(v))
        elif v.shape == (k,):
            v = np.broadcast_to(v, (n, k))
        elif v.shape == (n,) and k == 1:
            v = v[:, None]
        elif v.shape != (n, k):
            raise ModelError(f"support on body {b.name!r}: value has shape {v.shape}, which "
                             f"does not fit {n} nodes × {k} components {comps!r}")
    if not np.all(np.isfinite(v)):
        i = int(np.argwhere(~np.isfinite(v))[0][0])
        raise ModelError(f"support on body {b.name!r}: the prescribed value at node "
                         f"{local[i]} is not finite; give finite displacements")
    return v


def assemble(model, case=None, check: bool = True) -> LinearSystem:
    """Assemble ``K``, ``f`` and the supports of a model for a load case (a name, a
    ``{name: factor}`` combination, or None for every case with factor 1).

    Rigid-body freedom is *not* an error here (the contact layer works with bodies
    held only by contact); :func:`~contactlcp.fem.solve.solve_linear` diagnoses it.
    """
    if check:
        check_model(model)
    dofmap = number_dofs(model)
    K = stiffness_matrix(model, dofmap)
    f = load_vector(model, dofmap, case)
    fixed, values = constraints(model, dofmap, case)
    return LinearSystem(K, f, dofmap, fixed, values, model, combination(model, case))
