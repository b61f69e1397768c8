"""The node-to-node contact pairs built from the contact interfaces
(:mod:`contactlcp.contact.interface`).

Sign conventions (method.md section 2, used everywhere in ContactLCP):

* pair ``i`` joins node ``a`` (body A) and node ``b`` (body B, or a fixed point of a
  rigid base); ``n`` is the unit normal pointing from B into A, the tangent is
  ``t = (n_y, -n_x)`` (for ``n = (0, 1)``, ``t = (1, 0)``);
* relative displacement ``δ = u_a - u_b``; gap ``z_n = g0 + n·δ`` (``> 0`` separated);
  slip of A relative to B ``z_t = t·δ``;
* the contact force on A is ``x_n n + x_t t`` (on B the opposite); ``x_n > 0`` is
  compression.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
from scipy.spatial import cKDTree

from contactlcp.contact.interface import (COULOMB, FRICTIONLESS, ROUGH, ROUGH_FRICTION,
                                          TRESCA, Interface, check_interface)
from contactlcp.contact.budget import check_fits, dense_bytes, mortar_bytes
from contactlcp.contact.mortar import mortar_weights, segment_projection
from contactlcp.fem.loads import oriented_edges
from contactlcp.contact.sanity import side_warnings
from contactlcp.errors import ModelError
from contactlcp.fem import selection

__all__ = ["Interface", "Pairs", "build_pairs", "without_fixed_pairs", "FRICTIONLESS",
           "COULOMB", "TRESCA"]

@dataclass
class Pairs:
    """All contact pairs of a model, as arrays (one entry per pair).

    ``node_a``, ``node_b`` global nodes (``-1`` for a rigid base), ``normal``, ``tangent``
    ``(m, 2)``, ``g0`` initial gaps [m], ``kind`` (0 frictionless, 1 Coulomb, 2 Tresca,
    3 rough: Coulomb with f = ROUGH_FRICTION), ``friction`` f, ``limit`` Tresca limit force [N], ``length`` tributary length [m],
    ``thickness`` [m], ``interface`` index into ``names``, ``local_a`` the local node of
    A. ``tangential`` lists the pairs with a tangential link (all but frictionless).
    """

    node_a: np.ndarray
    node_b: np.ndarray
    normal: np.ndarray
    tangent: np.ndarray
    g0: np.ndarray
    kind: np.ndarray
    friction: np.ndarray
    limit: np.ndarray
    length: np.ndarray
    thickness: np.ndarray
    interface: np.ndarray
    local_a: np.ndarray
    coords: np.ndarray
    names: tuple[str, ...]
    unmatched_b: dict[str, np.ndarray]
    #: likely mistakes in the interfaces (see :mod:`contactlcp.contact.sanity`)
    warnings: tuple[str, ...] = ()
    #: side B of every pair as weighted nodes (``m × k``; −1 and 0 where unused): a
    #: mortar or node-to-segment pair's B point is ``Σ w_k u_bk`` (the weights sum to 1);
    #: None where every pair faces one node (``node_b``) or a rigid base
    b_nodes: np.ndarray | None = None
    b_weights: np.ndarray | None = None
    #: the body whose nodes carry the contact pressures of each mortar interface (side A
    #: as given, or side B where that is the coarser: :data:`SWAP_RATIO`)
    multipliers: dict[str, str] | None = None
    #: notes on the tool's choices of sides (a mortar interface's multipliers on side B)
    side_notes: tuple[str, ...] = ()

    def b_side(self) -> tuple[np.ndarray, np.ndarray]:
        """``(nodes, weights)`` (``m × k``) of side B of every pair: ``node_b`` with weight
        1 for node-to-node pairs, no node for a rigid base."""
        if self.b_nodes is not None:
            return self.b_nodes, self.b_weights
        return self.node_b[:, None], (self.node_b >= 0)[:, None].astype(float)

    @property
    def m(self) -> int:
        return len(self.node_a)

    @property
    def tangential(self) -> np.ndarray:
        return np.flatnonzero(self.kind != FRICTIONLESS)

    def subset(self, keep: np.ndarray) -> "Pairs":
        """The pairs where ``keep`` is true (same interfaces)."""
        fields = {k: getattr(self, k)[keep] for k in (
            "node_a", "node_b", "normal", "tangent", "g0", "kind", "friction", "limit",
            "length", "thickness", "interface", "local_a", "coords")}
        if self.b_nodes is not None:
            fields["b_nodes"], fields["b_weights"] = self.b_nodes[keep], self.b_weights[keep]
        return Pairs(**fields, names=self.names, unmatched_b=self.unmatched_b,
                     warnings=self.warnings, multipliers=self.multipliers,
                     side_notes=self.side_notes)

    @classmethod
    def empty(cls) -> "Pairs":
        """No pairs: a model without contact interfaces (solved as a linear model)."""
        i, f = np.zeros(0, np.int64), np.zeros(0)
        return cls(node_a=i, node_b=i.copy(), normal=np.zeros((0, 2)),
                   tangent=np.zeros((0, 2)), g0=f, kind=i.copy(), friction=f.copy(),
                   limit=f.copy(), length=f.copy(), thickness=f.copy(), interface=i.copy(),
                   local_a=i.copy(), coords=np.zeros((0, 2)), names=(), unmatched_b={})

    def describe(self, i: int) -> str:
        x, y = self.coords[i]
        return f"pair {i} ({self.names[self.interface[i]]}, x = {x:.4g}, y = {y:.4g})"


def _unit(v: np.ndarray, what: str) -> np.ndarray:
    v = np.asarray(v, dtype=float)
    norm = np.hypot(v[..., 0], v[..., 1])
    if np.any(~np.isfinite(norm)) or np.any(norm == 0.0):
        raise ModelError(f"{what}: a normal must be a non-zero vector (nx, ny)")
    return v / norm[..., None]


def _side_edges(body, nodes: np.ndarray) -> np.ndarray:
    """Boundary edges (counter-clockwise) of ``body`` with both nodes on the side."""
    if not body.is_continuum:
        return np.zeros((0, 2), np.int64)
    mask = np.zeros(body.mesh.n_nodes, bool)
    mask[nodes] = True
    e = selection.boundary_edges(body)
    return e[mask[e[:, 0]] & mask[e[:, 1]]]


def _edge_normals_at(body, nodes: np.ndarray, edges: np.ndarray):
    """Outward normals at ``nodes`` (average of the adjacent side edges, weighted by
    length) and tributary lengths (half the adjacent edge lengths)."""
    X = body.mesh.nodes
    d = X[edges[:, 1]] - X[edges[:, 0]]
    L = np.hypot(d[:, 0], d[:, 1])
    out = np.column_stack([d[:, 1], -d[:, 0]])  # outward for a counter-clockwise boundary
    n_nodes = body.mesh.n_nodes
    acc = np.zeros((n_nodes, 2))
    trib = np.zeros(n_nodes)
    if edges.size and len(body.kind.edges[0]) > 2:
        # second-order edges: every node of an edge gets its chord's normal, and its
        # tributary length is the integral of its shape function (L/6, 2L/3, L/6)
        full = oriented_edges(body, edges, f"body {body.name!r}")[0]
        xi = np.array([-np.sqrt(0.6), 0.0, np.sqrt(0.6)])
        w = np.array([5.0, 8.0, 5.0]) / 9.0
        N, dN = body.kind.trace.shape(xi)
        for e in full:
            jac = np.hypot(*(dN @ X[e]).T)                   # ds / dξ
            np.add.at(trib, e, (N * (w * jac)[:, None]).sum(axis=0))
        for k in range(full.shape[1]):
            np.add.at(acc, full[:, k], out)
    else:
        for k in (0, 1):
            np.add.at(acc, edges[:, k], out)
            np.add.at(trib, edges[:, k], 0.5 * L)
    normals = acc[nodes]
    norm = np.hypot(normals[:, 0], normals[:, 1])
    return normals, norm, trib[nodes]


def _frame_tributary(body, nodes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Half the lengths of the frame elements at each node of the side (the beam length
    a node stands for), where the node belongs to a run of side nodes (an element joins
    it to another node of the side): a beam resting along its length has a contact force
    per unit length. An isolated node of the side (a point support: no element to
    another node of the side) has tributary length 0: its contact is a force, not a
    stress. Returns ``(tributary, stands_for)``: the second is the half-element length
    at every node, isolated ones included, over which a Tresca limit stress acts."""
    X = body.mesh.nodes
    el = body.mesh.elements[:, :2]
    L = np.hypot(*(X[el[:, 1]] - X[el[:, 0]]).T)
    on_side = np.zeros(body.mesh.n_nodes, bool)
    on_side[nodes] = True
    trib = np.zeros(body.mesh.n_nodes)
    linked = np.zeros(body.mesh.n_nodes, bool)
    inside = on_side[el[:, 0]] & on_side[el[:, 1]]
    for k in (0, 1):
        np.add.at(trib, el[:, k], 0.5 * L)
        linked[el[inside, k]] = True
    return np.where(linked, trib, 0.0)[nodes], trib[nodes]


def _gaps_given(iface: Interface, xa: np.ndarray) -> np.ndarray | None:
    g = iface.gap
    if g is None:
        return None
    if callable(g):
        g = g(xa[:, 0], xa[:, 1])
    g = np.broadcast_to(np.asarray(g, dtype=float), (len(xa),)).copy() if np.ndim(g) == 0 \
        else np.asarray(g, dtype=float).ravel()
    if g.shape != (len(xa),):
        raise ModelError(f"interface {iface.name!r}: gap has {g.size} values for "
                         f"{len(xa)} nodes of side A; give one per node, a number or gap(x, y)")
    if np.any(~np.isfinite(g)) or np.any(g < 0.0):
        i = int(np.flatnonzero(~(np.isfinite(g) & (g >= 0.0)))[0])
        raise ModelError(f"interface {iface.name!r}: gap {float(g[i])!r} at x = {xa[i, 0]:.4g}, "
                         f"y = {xa[i, 1]:.4g} must be a finite number >= 0")
    return g


def _interface_pairs(model, dofmap, iface: Interface, index: int, size: float,
                     trim: bool = False):
    """Pairs of one interface as a dict of arrays (``trim``: a mortar side A's nodes
    that meet no segment of side B raise :class:`_Trim`, not a ModelError)."""
    check_interface(iface)
    if iface.tresca is not None and not (np.isfinite(iface.tresca) and iface.tresca >= 0):
        raise ModelError(f"interface {iface.name!r}: tresca = {iface.tresca!r}; expected a "
                         "limit shear stress >= 0")
    if iface.tresca is not None and iface.friction != "rough" and iface.friction > 0:
        raise ModelError(f"interface {iface.name!r}: give either friction (Coulomb) or "
                         "tresca (a limit shear stress), not both")
    A = model.body(iface.body_a)
    la = np.unique(A.node_ids(iface.nodes_a))
    if la.size == 0:
        raise ModelError(f"interface {iface.name!r}: side A (body {A.name!r}) has no nodes")
    xa = A.mesh.nodes[la]
    ea = _side_edges(A, la)
    if A.is_continuum:
        na_out, na_norm, trib = _edge_normals_at(A, la, ea)
        stands_for = trib
    else:
        (na_out, na_norm), (trib, stands_for) = (None, None), _frame_tributary(A, la)
    # contact stresses are per thickness of the continuum at the interface; a frame on a
    # frame has none (its "stresses" are forces per unit length)
    thick = A.thickness if A.is_continuum else None
    user_n = None if iface.normal is None else _unit(iface.normal, f"interface {iface.name!r}")

    if iface.body_b is None:  # rigid base
        if user_n is not None:
            n = np.broadcast_to(user_n, (la.size, 2)).copy()
        elif na_out is not None and np.all(na_norm > 0):
            n = -na_out / na_norm[:, None]  # from the base into A
        else:
            raise ModelError(f"interface {iface.name!r}: give the normal of the rigid base "
                             "(from the base into body A), e.g. normal = (0, 1); side A has "
                             "no edges to take it from")
        g = _gaps_given(iface, xa)
        if g is None:
            if iface.base_point is None:
                g = np.zeros(la.size)
            else:
                p0 = np.asarray(iface.base_point, dtype=float)
                g = np.einsum("ij,ij->i", xa - p0, n)
                if np.any(g < -1e-9 * size):
                    i = int(np.argmin(g))
                    raise ModelError(
                        f"interface {iface.name!r}: node {la[i]} of body {A.name!r} at "
                        f"x = {xa[i, 0]:.4g}, y = {xa[i, 1]:.4g} is {-g[i]:.3g} inside the "
                        "rigid base; move the base point or the node")
                g = np.maximum(g, 0.0)
        nb = np.full(la.size, -1)
        unmatched = np.zeros(0, np.int64)
        nb_geom = None
        extra_b = None
    else:
        extra_b = None
        B = model.body(iface.body_b)
        if B.name == A.name:
            raise ModelError(f"interface {iface.name!r}: both sides are on body {A.name!r}; "
                             "self-contact is not supported")
        lb = np.unique(B.node_ids(iface.nodes_b if iface.nodes_b is not None else []))
        if lb.size == 0:
            raise ModelError(f"interface {iface.name!r}: side B (body {B.name!r}) has no nodes")
        xb = B.mesh.nodes[lb]
        eb = _side_edges(B, lb)
        nb_geom = None
        if eb.size:
            nb_out, nb_norm, _ = _edge_normals_at(B, lb, eb)
            with np.errstate(invalid="ignore", divide="ignore"):
                nb_geom = nb_out / nb_norm[:, None]
        if user_n is not None:
            nb_dir = np.broadcast_to(user_n, (lb.size, 2)).copy()
        else:
            if eb.size == 0:
                raise ModelError(f"interface {iface.name!r}: side B of body {B.name!r} has no "
                                 "boundary edges to take the normal from; give normal = (nx, ny)")
            bad = nb_norm == 0       # nb_out, nb_norm from above (eb is not empty)
            if bad.any():
                raise ModelError(f"interface {iface.name!r}: node {lb[bad][0]} of side B "
                                 f"(body {B.name!r}) is on no edge of the side; give "
                                 "contiguous side nodes or normal = (nx, ny)")
            nb_dir = nb_out / nb_norm[:, None]
        # element size at each B node: shortest adjacent side edge (else nearest neighbour)
        tree_b = cKDTree(xb)
        if lb.size > 1:
            dnn, _ = tree_b.query(xb, k=2)
            h = dnn[:, 1]
        else:
            h = np.full(1, size)
        k = min(4, lb.size)
        dist, cand = tree_b.query(xa, k=k)
        dist, cand = dist.reshape(len(xa), k), cand.reshape(len(xa), k)
        rel = xa[:, None, :] - xb[cand]
        nc = nb_dir[cand]
        tc = np.stack([nc[..., 1], -nc[..., 0]], axis=-1)
        off = np.abs(np.einsum("ijk,ijk->ij", rel, tc))
        gap = np.einsum("ijk,ijk->ij", rel, nc)
        ok = (off <= iface.match_tol * h[cand]) & (gap >= -1e-9 * size)
        score = np.where(ok, off, np.inf)
        pick = np.argmin(score, axis=1)
        matched = np.isfinite(score[np.arange(len(xa)), pick])
        jb = cand[np.arange(len(xa)), pick]
        method = iface.method
        quadratic = any(b.is_continuum and len(b.kind.edges[0]) > 2 for b in (A, B))
        if method == "node-to-node" and quadratic:
            raise ModelError(f"interface {iface.name!r}: node-to-node contact on second-order "
                             "elements gives the wrong split of the contact force between "
                             "corner and midside nodes; use method = 'mortar' (or 'auto')")
        if method == "auto":
            one_each = matched.all() and np.unique(jb).size == jb.size
            method = "node-to-node" if one_each and not quadratic else "mortar"
        if method != "node-to-node":
            _check_weighted_size(iface, method, A, xa, B, xb)
            w = _weighted_side(iface, method, A, la, xa, B, lb, xb, eb, nb_dir[cand[:, 0]],
                               user_n, size, trim)
            n, g_w, weighted, trib_w, used_b = w
            g = _gaps_given(iface, xa)
            if g is None:
                g = g_w
            if A.is_continuum and trib_w is not None:
                trib = trib_w
            nb_geom = None if nb_geom is None else nb_geom[weighted[0][:, 0]]
            b_local, b_w = weighted
            b_global = np.where(b_local >= 0, dofmap.nodes(B.name, lb[np.maximum(b_local, 0)]),
                                -1)
            primary = b_global[np.arange(len(xa)), np.argmax(np.abs(b_w), axis=1)]
            nb = primary
            extra_b = (b_global, b_w)
            unmatched = lb[~used_b]
        else:
            if not matched.all():
                bad = la[~matched]
                pen = (~matched) & np.any((off <= iface.match_tol * h[cand])
                                          & (gap < -1e-9 * size), axis=1)
                extra = " (some are inside body B: initial penetration)" if pen.any() else ""
                raise ModelError(
                    f"interface {iface.name!r}: {bad.size} node(s) of side A (body {A.name!r}) "
                    f"face no node of side B (body {B.name!r}) along the normal{extra}: local "
                    f"nodes {bad[:20].tolist()}{' …' if bad.size > 20 else ''}; with method = "
                    "'node-to-node' both surfaces need matching nodes (method = 'auto' or "
                    "'mortar' links non-matching meshes), or widen side B")
            if np.unique(jb).size != jb.size:
                vals, cnt = np.unique(jb, return_counts=True)
                twice = lb[vals[cnt > 1]]
                raise ModelError(f"interface {iface.name!r}: node(s) {twice[:10].tolist()} of "
                                 f"side B (body {B.name!r}) face more than one node of side "
                                 "A; with method = 'node-to-node' the two meshes must match "
                                 "node to node (method = 'mortar' links them as they are)")
            n = nb_dir[jb]
            nb_geom = None if nb_geom is None else nb_geom[jb]
            g = _gaps_given(iface, xa)
            if g is None:
                g = np.maximum(gap[np.arange(len(xa)), pick], 0.0)
            nb = dofmap.nodes(B.name, lb[jb])
            used = np.zeros(lb.size, bool)
            used[jb] = True
            unmatched = lb[~used]
    if thick is None:
        other = model.body(iface.body_b) if iface.body_b is not None else None
        thick = other.thickness if other is not None and other.is_continuum else 1.0
    t = np.column_stack([n[:, 1], -n[:, 0]])
    kind = iface.kind
    m = la.size
    limit = np.zeros(m)
    if kind == TRESCA:
        limit = iface.tresca * stands_for * thick
    if A.is_continuum and la.size > 1 and np.any(trib <= 0.0):
        i = int(np.flatnonzero(trib <= 0.0)[0])
        raise ModelError(f"interface {iface.name!r}: node {la[i]} of side A (body {A.name!r}) "
                         "is on no boundary edge between nodes of the side; give side nodes "
                         "that form a contiguous surface")
    if kind == TRESCA and np.any(stands_for <= 0.0):
        i = int(np.flatnonzero(stands_for <= 0.0)[0])
        raise ModelError(f"interface {iface.name!r}: node {la[i]} of side A (body {A.name!r}) "
                         "lies on no edge of the side, so it has no tributary length for the "
                         "Tresca limit; give side nodes that form a contiguous surface")
    warnings = side_warnings(iface, A, la, xa, na_out, na_norm, n, g, user_n, nb_geom)
    out = dict(
        warnings=warnings,
        node_a=dofmap.nodes(A.name, la), node_b=np.asarray(nb), normal=n, tangent=t, g0=g,
        kind=np.full(m, kind), friction=np.full(m, float(iface.friction) if kind == COULOMB
                                                 else ROUGH_FRICTION if kind == ROUGH else 0.0),
        limit=limit, length=trib, thickness=np.full(m, float(thick)),
        interface=np.full(m, index), local_a=la, coords=xa,
    )
    if extra_b is not None:
        out["b_nodes"], out["b_weights"] = extra_b
    return out, unmatched


def _full_edges(iface: Interface, body, edges: np.ndarray, nodes: np.ndarray):
    """A side's edges (given by their end nodes) as rows of positions in ``nodes``:
    start, [midside,] end, with the element's edge shape functions (linear for frames
    and first-order elements)."""
    if not body.is_continuum or len(body.kind.edges[0]) == 2:
        return np.searchsorted(nodes, edges), None
    full = oriented_edges(body, edges, f"interface {iface.name!r}")[0]
    # keep each edge's direction as given (its end nodes as in ``edges``)
    flip = full[:, 0] != edges[:, 0]
    full[flip] = full[flip, ::-1]
    inside = np.isin(full, nodes)
    if not inside.all():
        k = int(full[~inside][0])
        raise ModelError(f"interface {iface.name!r}: node {k} of body {body.name!r} is the "
                         "midside node of an edge of the side but not in the side's nodes; "
                         "give the side as a node group that holds the midside nodes too")
    return np.searchsorted(nodes, full), body.kind.trace.shape


def _on_side_a_surface(iface: Interface, A, la, miss, pos_a) -> None:
    """A ModelError naming the nodes of a mortar side A (``la[miss]``, the ones without a
    link) that are on no edge of the side, and why: a second-order side that ends on a
    midside node, an interior node, or a boundary node with no neighbour on the side.
    Such a node has no surface to carry a contact stress, whatever side B is ("meet no
    segment of side B … widen side B" said the wrong thing)."""
    off = miss[~np.isin(miss, pos_a)]
    if off.size == 0:
        return
    X = A.mesh.nodes
    ends = selection.boundary_edges(A)
    full = (oriented_edges(A, ends, f"interface {iface.name!r}")[0]
            if len(A.kind.edges[0]) > 2 and ends.size else ends)
    side = set(int(n) for n in la)
    said = []
    for i in la[off][:6]:
        i = int(i)
        at = f"node {i} ({X[i, 0]:.6g}, {X[i, 1]:.6g})"
        mid = np.flatnonzero((full[:, 1:-1] == i).any(axis=1)) if full.shape[1] > 2 else []
        if len(mid):
            e = full[mid[0]]
            other = [int(n) for n in (e[0], e[-1]) if int(n) not in side]
            said.append(f"{at} is the midside node of an edge whose end node "
                        f"{' and '.join(map(str, other))} is not on side A: the side ends "
                        "on a midside node; add the edge's end node to side A or leave the "
                        "midside node out")
        elif not np.isin(i, ends):
            said.append(f"{at} is not on the boundary of body {A.name!r} (an interior "
                        "node): a contact side is a surface; leave it out")
        else:
            said.append(f"{at} has no neighbour on side A along the boundary, so no edge of "
                        "the side: add its neighbours or leave it out")
    more = f"; and {off.size - 6} more" if off.size > 6 else ""
    raise ModelError(f"interface {iface.name!r}: side A (body {A.name!r}) has "
                     f"{off.size} node(s) on no edge of the side (mortar contact lives on "
                     f"the side's edges): " + "; ".join(said) + more)


#: a surface segment shorter than this fraction of the longest one on its side is a sliver
#: (graded meshes reach 1e-2 to 1e-3; a collapsed element edge is 1e-6 and less)
SLIVER = 1e-5


def _no_sliver(iface: Interface, side: str, body, local, X, edges) -> None:
    """A ModelError where a surface segment of a weighted side (rows of ``edges``: start,
    [midside,] end, into ``X``) is a sliver: a 1e-8-wide element on side A of a mortar
    interface passed its checks with a peak σn of 1.3e7 MPa at one pair, a contact
    stress of no meaning over a length of no size."""
    if len(edges) < 2:
        return
    L = np.hypot(*(X[edges[:, -1]] - X[edges[:, 0]]).T)
    top = float(L.max())
    bad = np.flatnonzero(L < SLIVER * top)
    if bad.size == 0:
        return
    k = int(bad[np.argmin(L[bad])])
    i, j = (int(local[edges[k, 0]]), int(local[edges[k, -1]]))
    (xi, yi), (xj, yj) = X[edges[k, 0]], X[edges[k, -1]]
    more = f" ({bad.size - 1} more)" if bad.size > 1 else ""
    raise ModelError(
        f"interface {iface.name!r}: side {side} (body {body.name!r}) has a segment of "
        f"length {L[k]:.3g} between nodes {i} ({xi:.6g}, {yi:.6g}) and {j} ({xj:.6g}, "
        f"{yj:.6g}), {L[k] / top:.1e} of its longest ({top:.3g}){more}: a sliver element "
        "at the contact surface, whose contact stress would have no meaning; merge the two "
        "nodes or remesh that part of the surface")


def side_words(x: np.ndarray) -> str:
    """``100,001 nodes spaced about 1e-05 over 1``: the mesh of a side's nodes ``x``."""
    p = len(x)
    extent = float(np.ptp(x, axis=0).max()) if p > 1 else 0.0
    spacing = f" spaced about {extent / (p - 1):.3g} over {extent:.3g}" if p > 1 else ""
    return f"{p:,} node{'s' * (p != 1)}{spacing}"


def _check_weighted_size(iface: Interface, method: str, A, xa, B, xb) -> None:
    """Before the mortar weights of an interface (a dense side A × side B matrix) are
    computed: they and the dense matrices of its pairs (one per side A node) must fit
    in the machine's memory (:mod:`contactlcp.contact.budget`), else a ModelError that
    names the interface, its sides' meshes and the memory."""
    p, q = len(xa), len(xb)
    tangential = iface.kind != FRICTIONLESS
    need = dense_bytes(p, p if tangential else 0)
    # (the names first: a message with quotes far apart is cut by the file layer)
    what = (f"interface {iface.name!r} (side A on body {A.name!r}, side B on body "
            f"{B.name!r}): its {p:,} pairs (one per node of side A)")
    if method == "mortar":
        need = max(need, mortar_bytes(p, q))
        what += f" and their mortar weights (a {p:,} × {q:,} matrix)"
    check_fits(need, what, f"The mesh along the interface bounds them: side A has "
               f"{side_words(xa)}, side B {side_words(xb)}. Mesh the interface more "
               f"coarsely (fewer nodes on side A), or give side A only the part that can "
               "touch.", tangential)


def _weighted_side(iface: Interface, method: str, A, la, xa, B, lb, xb, eb, n_near, user_n,
                   size: float, trim: bool = False):
    """Side B as weighted nodes for every node of side A (mortar or node to segment):
    ``(normal, gap, (b_local, b_weights), tributary, used_b)``; a ModelError where a node
    of side A meets no segment of side B."""
    if eb.size == 0:
        raise ModelError(f"interface {iface.name!r}: side B (body {B.name!r}) has no "
                         "boundary edges between its nodes, so its surface is unknown; give "
                         "contiguous side nodes, or matching nodes (method = 'node-to-node')")
    pos_b, shape_b = _full_edges(iface, B, eb, lb)
    n = (np.broadcast_to(user_n, (la.size, 2)).copy() if user_n is not None
         else np.asarray(n_near, float))
    if method == "mortar":
        if A.is_continuum:
            ea = _side_edges(A, la)
        else:
            el = A.mesh.elements
            inside = np.isin(el[:, 0], la) & np.isin(el[:, 1], la)
            ea = el[inside][:, :2]
        if ea.size == 0:
            raise ModelError(f"interface {iface.name!r}: side A (body {A.name!r}) has no "
                             "edges between its nodes, so it has no surface for mortar "
                             "contact; give contiguous side nodes, or method = "
                             "'node-to-segment'")
        pos_a, shape_a = _full_edges(iface, A, ea, la)
        _no_sliver(iface, "A", A, la, xa, pos_a)
        _no_sliver(iface, "B", B, lb, xb, pos_b)
        w = mortar_weights(xa, pos_a, n, xb, pos_b, shape_a=shape_a, shape_b=shape_b)
        keep, b_loc, b_w, g, trib = w.keep, w.b_nodes, w.b_weights, w.gap, w.D
    else:
        _no_sliver(iface, "B", B, lb, xb, pos_b)
        w = segment_projection(xa, n, xb, pos_b, shape_b=shape_b)
        keep, b_loc, b_w, g, trib = w.keep, w.b_nodes, w.b_weights, w.gap, None
    if keep.size != la.size:
        miss = np.setdiff1d(np.arange(la.size), keep)
        if trim and method == "mortar" and keep.size:
            raise _Trim(la[keep])
        if method == "mortar" and A.is_continuum:
            _on_side_a_surface(iface, A, la, miss, pos_a)
        bad = la[miss]
        raise ModelError(
            f"interface {iface.name!r}: {bad.size} node(s) of side A (body {A.name!r}) meet "
            f"no segment of side B (body {B.name!r}) along the normal ({method}): local "
            f"nodes {bad[:20].tolist()}{' …' if bad.size > 20 else ''}; widen side B, or "
            "leave those nodes out of side A")
    if method == "mortar" and np.any(g < -1e-9 * size):
        # a mortar gap is weighted by the dual functions, which are negative over part of
        # each segment: a coarse side A on a finely meshed convex side B gets a weighted
        # gap slightly below 0 where the bodies touch (-4.9e-7 m at the contact point of
        # a steel roller on an aluminium block, A at a/h 10 on B at 22); only a node
        # whose own gap is negative is inside body B (then say so below), the weighted
        # gap is otherwise 0 there (the LCP starts from open gaps)
        own = segment_projection(xa[keep], n[keep], xb, pos_b, shape_b=shape_b)
        pointwise = np.full(keep.size, np.inf)
        pointwise[own.keep] = own.gap
        g = np.where(pointwise < -1e-9 * size, g, np.maximum(g, 0.0))
    if np.any(g < -1e-9 * size):
        i = int(np.argmin(g))
        raise ModelError(
            f"interface {iface.name!r}: node {la[i]} of side A (body {A.name!r}) at "
            f"x = {xa[i, 0]:.4g}, y = {xa[i, 1]:.4g} is {-g[i]:.3g} inside body B "
            f"(body {B.name!r}): initial penetration; move the bodies apart")
    g = np.maximum(g, 0.0)
    used_b = np.zeros(lb.size, bool)
    used_b[b_loc[(b_loc >= 0) & (b_w != 0.0)]] = True
    return n, g, (b_loc, b_w), trib, used_b


class _Trim(Exception):
    """The nodes of a mortar side A (local ids) that meet side B: the others are left out
    of a side A the tool chose (:func:`_multiplier_side`)."""

    def __init__(self, nodes):
        super().__init__("trim side A")
        self.nodes = np.asarray(nodes)


#: a mortar interface between two continua carries its contact pressures (the LCP's
#: unknowns, the multipliers) on the coarser side where side A's nodes are spaced this
#: many times closer than side B's at the contact (method.md §3, "Non-matching
#: interfaces"). Multipliers on the finer side overconstrain it: the fine surface is made
#: to follow the coarse side's piecewise-linear trace, and the pressure oscillates with
#: the coarse side's period. Measured on a steel roller (R 50 mm) on an aluminium block,
#: P = 35 kN/mm, node pressure over |x| < 0.8a against Hertz, one side 2.2 times finer:
#: multipliers on the finer side -5.4 .. +5.5 % (a/h 10 on the coarse side) and -2.9 ..
#: +2.8 % (a/h 20); on the coarser side -0.8 .. -0.03 % and -0.3 .. +0.05 %.
SWAP_RATIO = 1.2


def _spacing(x: np.ndarray) -> np.ndarray:
    """The distance from each node of a side to its nearest neighbour on the side."""
    if len(x) < 2:
        return np.full(len(x), np.inf)
    return cKDTree(x).query(x, k=2)[0][:, 1]


def _multiplier_side(model, iface: Interface) -> tuple[Interface, float] | None:
    """``(swapped, ratio)`` where the mortar interface ``iface`` between two continua
    should carry its multipliers on side B, the coarser one at the contact: ``ratio`` is
    the median over the closest quarter of side A's nodes (by the given gap, else the
    distance to side B) of side B's node spacing over side A's there. None where side
    A is kept (no coarser B, a frame or a rigid base, a gap given per node of side A)."""
    if iface.body_b is None or iface.nodes_b is None:
        return None
    A, B = model.body(iface.body_a), model.body(iface.body_b)
    if not (A.is_continuum and B.is_continuum):
        return None
    g = iface.gap
    if g is not None and not callable(g) and np.ndim(g) != 0:
        return None                  # one gap per node of side A: it cannot move to B
    la = np.unique(A.node_ids(iface.nodes_a))
    lb = np.unique(B.node_ids(iface.nodes_b))
    if la.size < 3 or lb.size < 3:
        return None
    xa, xb = A.mesh.nodes[la], B.mesh.nodes[lb]
    dist, near_b = cKDTree(xb).query(xa)
    if callable(g):
        dist = np.asarray(g(xa[:, 0], xa[:, 1]), float) * np.ones(len(xa))
    k = max(3, len(xa) // 4)
    close = np.argsort(dist, kind="stable")[:k]
    ratio = float(np.median(_spacing(xb)[near_b[close]] / _spacing(xa)[close]))
    if not ratio > SWAP_RATIO:
        return None
    n = None if iface.normal is None else tuple(-float(c) for c in iface.normal)
    swapped = replace(iface, body_a=iface.body_b, nodes_a=iface.nodes_b,
                      body_b=iface.body_a, nodes_b=iface.nodes_a, normal=n)
    return swapped, ratio


def _swapped_pairs(model, dofmap, iface: Interface, k: int, size: float, swap):
    """The pairs of ``iface`` with its multipliers on side B (``swap`` from
    :func:`_multiplier_side`): side B's nodes that meet side A are the contactors, the
    others are side B's unmatched nodes; a note says so."""
    swapped, ratio = swap
    B = model.body(swapped.body_a)
    given = np.unique(B.node_ids(swapped.nodes_a))
    try:
        p, _ = _interface_pairs(model, dofmap, swapped, k, size, trim=True)
        used = given
    except _Trim as t:
        used = t.nodes
        p, _ = _interface_pairs(model, dofmap, replace(swapped, nodes_a=used), k, size)
    note = (f"interface {iface.name!r} (mortar): the contact pressures are carried by side "
            f"B (body {iface.body_b!r}, its nodes the pairs' side A), whose nodes at the "
            f"contact are {ratio:.2g} times as far apart as side A's (body "
            f"{iface.body_a!r}): multipliers on the finer side would oscillate (method.md "
            "§3)")
    return p, np.setdiff1d(given, used), note


def build_pairs(model, dofmap, interfaces: Sequence[Interface]) -> Pairs:
    """Contact pairs of all interfaces, matched node to node (see :class:`Interface`)."""
    if not interfaces:          # a linear model: solved with the same outputs and checks
        return Pairs.empty()
    names = [i.name for i in interfaces]
    if len(set(names)) != len(names):
        raise ModelError(f"interface names must be unique, got {names}")
    coords = dofmap.coords
    size = float(np.ptp(coords, axis=0).max()) if len(coords) else 1.0
    parts, unmatched, warnings = [], {}, []
    multipliers, notes = {}, []
    for k, iface in enumerate(interfaces):
        p, un = _interface_pairs(model, dofmap, iface, k, size)
        swap = _multiplier_side(model, iface) if "b_nodes" in p and iface.method in (
            "mortar", "auto") else None
        if swap is not None:
            p, un, note = _swapped_pairs(model, dofmap, iface, k, size, swap)
            notes.append(note)
        if "b_nodes" in p and iface.method != "node-to-segment":
            multipliers[iface.name] = iface.body_b if swap is not None else iface.body_a
        warnings += p.pop("warnings")
        parts.append(p)
        unmatched[iface.name] = un
    weighted = [p.pop("b_nodes", None) for p in parts]
    weights = [p.pop("b_weights", None) for p in parts]
    cat = {key: np.concatenate([p[key] for p in parts]) for key in parts[0]}
    if any(w is not None for w in weighted):
        # side B as weighted nodes for every pair, padded to the widest interface
        cols = [np.asarray(p["node_b"])[:, None] if w is None else w
                for p, w in zip(parts, weighted)]
        vals = [(np.asarray(p["node_b"]) >= 0)[:, None].astype(float) if v is None else v
                for p, v in zip(parts, weights)]
        k = max(c.shape[1] for c in cols)
        cat["b_nodes"] = np.concatenate([np.pad(c, ((0, 0), (0, k - c.shape[1])),
                                                constant_values=-1) for c in cols])
        cat["b_weights"] = np.concatenate([np.pad(v, ((0, 0), (0, k - v.shape[1])))
                                           for v in vals])
    a = cat["node_a"]
    if np.unique(a).size != a.size:
        vals, cnt = np.unique(a, return_counts=True)
        g = int(vals[cnt > 1][0])
        body, local = dofmap.owner(g)
        raise ModelError(f"node {local} of body {body!r} is in two contact pairs as side A; "
                         "a node can be the contactor of one pair only")
    return Pairs(**cat, names=tuple(names), unmatched_b=unmatched, warnings=tuple(warnings),
                 multipliers=multipliers, side_notes=tuple(notes))


def without_fixed_pairs(pairs: Pairs, system) -> tuple[Pairs, list[str]]:
    """Links that can never move: a link ``e·(u_a − u_b)`` whose every component is
    supported at both nodes (a rigid base counts as supported). A pair whose normal link
    is such is left out; a pair whose tangential link only is such (a node on a symmetry
    line with ``u`` fixed, in a half-model) keeps its normal link and loses its friction.
    Returns the remaining pairs and a note for each change."""
    nd = system.dofs.node_dofs
    fixed = np.zeros(system.dofs.n_dofs, bool)
    fixed[system.fixed] = True

    def held(nodes, e):
        """Every component of direction e supported at the nodes (a base: always)."""
        ok = np.ones(len(nodes), bool)
        has = nodes >= 0
        n = np.maximum(nodes, 0)
        for k in (0, 1):
            needs = np.abs(e[:, k]) > 1e-12
            ok &= ~needs | ~has | fixed[nd[n, k]]
        return ok

    bn, bw = pairs.b_side()
    bn = np.where(bw != 0.0, bn, -1)          # a node of weight 0 is no part of the pair

    def held_b(e):
        return np.all([held(bn[:, j], e) for j in range(bn.shape[1])], axis=0)

    normal_fixed = held(pairs.node_a, pairs.normal) & held_b(pairs.normal)
    tangent_fixed = held(pairs.node_a, pairs.tangent) & held_b(pairs.tangent)
    def where(i):  # by interface and position: the pair numbers change when pairs go
        x, y = pairs.coords[i]
        return f"the pair of {pairs.names[pairs.interface[i]]} at x = {x:.4g}, y = {y:.4g}"

    # a pair whose relative motion has one free direction only (the other supported at
    # both nodes, or at the node facing a base): its normal and friction links act on
    # that one motion, so they are dependent (rollers at a contact on an incline); the
    # support carries the tangential force
    a = pairs.node_a
    free_u = ~fixed[nd[a, 0]]                                # relative motion in x
    free_v = ~fixed[nd[a, 1]]                                # and in y
    for j in range(bn.shape[1]):
        has_b = bn[:, j] >= 0
        bb = np.maximum(bn[:, j], 0)
        free_u |= has_b & ~fixed[nd[bb, 0]]
        free_v |= has_b & ~fixed[nd[bb, 1]]
    one_way = (free_u ^ free_v) & ~tangent_fixed & ~normal_fixed
    notes = [f"{where(i)} is left out: its normal link joins supported nodes, so it can "
             "never open" for i in np.flatnonzero(normal_fixed)]
    lose = (tangent_fixed | one_way) & ~normal_fixed & (pairs.kind != FRICTIONLESS)
    notes += [f"{where(i)} has no friction link: its tangential motion is supported (e.g. "
              "a node on a symmetry line)" for i in np.flatnonzero(lose & tangent_fixed)]
    notes += [f"{where(i)} has no friction link: its node can move in one direction only "
              "(the other is supported), on which its normal and friction links would "
              "both act; the support carries the tangential force there"
              for i in np.flatnonzero(lose & one_way)]
    if normal_fixed.size and normal_fixed.all():
        raise ModelError("every contact pair joins two supported nodes; nothing can change "
                         "in contact (check the supports and the interface sides)")
    if lose.any():
        pairs.kind = np.where(lose, FRICTIONLESS, pairs.kind)
        pairs.friction = np.where(lose, 0.0, pairs.friction)
        pairs.limit = np.where(lose, 0.0, pairs.limit)
    return (pairs.subset(~normal_fixed) if normal_fixed.any() else pairs), notes
