"""Select nodes, edges and elements of a body without knowing their numbers.

Every function takes a :class:`~contactlcp.fem.model.Body` or a
:class:`~contactlcp.fem.mesh.Mesh` and returns *local* indices (sorted), ready for
supports and loads. The default tolerance is ``1e-8`` of the body's size.

Selections compose as sets (Abaqus' set booleans, ANSYS' reselect): :func:`intersect`,
:func:`union` and :func:`minus` of node selections, :func:`intersect_edges`,
:func:`union_edges` and :func:`minus_edges` of edge selections. A part is a group name or
an index array (what a load or support takes); an empty result is a
:class:`~contactlcp.errors.ModelError` that says what each part selected::

    inner_bottom = selection.intersect_edges(ring, "inner",
                                             selection.edges_in_box(ring, ymax=-0.4))
"""

from __future__ import annotations

import numpy as np

from contactlcp.errors import ModelError

__all__ = ["nodes_on_line", "nodes_in_box", "nearest_node", "nodes_where", "group",
           "boundary_edges", "edges_on_line", "edges_in_box", "edge_group",
           "edges_with_nodes", "elements_with_nodes",
           "intersect", "union", "minus", "intersect_edges", "union_edges", "minus_edges"]


def _mesh(obj):
    return getattr(obj, "mesh", obj)


def _name(obj) -> str:
    return repr(getattr(obj, "name", "mesh"))


def _tol(mesh, tol):
    if tol is not None:
        return float(tol)
    return 1e-8 * max(float(np.ptp(mesh.nodes, axis=0).max()) if mesh.n_nodes else 1.0, 1e-300)


def _on_line_mask(mesh, x, y, p0, p1, tol):
    X = mesh.nodes
    t = _tol(mesh, tol)
    given = [x is not None, y is not None, p0 is not None or p1 is not None]
    if sum(given) != 1 or (given[2] and (p0 is None or p1 is None)):
        raise ModelError("nodes_on_line: give exactly one of x=…, y=… or p0=…, p1=…")
    if x is not None:
        return np.abs(X[:, 0] - x) <= t
    if y is not None:
        return np.abs(X[:, 1] - y) <= t
    a, b = np.asarray(p0, float), np.asarray(p1, float)
    d = b - a
    L = np.hypot(*d)
    if L == 0:
        raise ModelError("nodes_on_line: p0 and p1 coincide")
    r = X - a
    s = r @ d / L                                        # distance along the segment
    h = np.abs(r[:, 0] * d[1] - r[:, 1] * d[0]) / L      # distance from the line
    return (h <= t) & (s >= -t) & (s <= L + t)


def nodes_on_line(obj, x: float | None = None, y: float | None = None, p0=None, p1=None,
                  tol: float | None = None) -> np.ndarray:
    """Nodes on the line ``x = const``, on ``y = const``, or on the segment ``p0 → p1``."""
    return np.flatnonzero(_on_line_mask(_mesh(obj), x, y, p0, p1, tol))


def nodes_in_box(obj, xmin=-np.inf, xmax=np.inf, ymin=-np.inf, ymax=np.inf,
                 tol: float | None = None) -> np.ndarray:
    """Nodes with ``xmin ≤ x ≤ xmax`` and ``ymin ≤ y ≤ ymax`` (boundaries included)."""
    m = _mesh(obj)
    t = _tol(m, tol)
    X = m.nodes
    return np.flatnonzero((X[:, 0] >= xmin - t) & (X[:, 0] <= xmax + t)
                          & (X[:, 1] >= ymin - t) & (X[:, 1] <= ymax + t))


def nearest_node(obj, point, among=None) -> int:
    """The node nearest to ``point = (x, y)`` (the lowest index on a tie); with
    ``among`` (a node selection: group name or indices) the nearest of those nodes."""
    m = _mesh(obj)
    if m.n_nodes == 0:
        raise ModelError(f"body {_name(obj)} has no nodes")
    ids = np.arange(m.n_nodes) if among is None else _node_set(obj, among)
    if ids.size == 0:
        raise ModelError(f"body {_name(obj)}: nearest_node among no node (the selection "
                         "given as among= is empty)")
    d = np.sum((m.nodes[ids] - np.asarray(point, float)) ** 2, axis=1)
    return int(ids[np.argmin(d)])


def nodes_where(obj, predicate) -> np.ndarray:
    """Nodes for which ``predicate(x, y)`` (vectorised, arrays in, booleans out) holds."""
    X = _mesh(obj).nodes
    return np.flatnonzero(np.broadcast_to(np.asarray(predicate(X[:, 0], X[:, 1]), bool),
                                          (len(X),)))


def group(obj, name: str) -> np.ndarray:
    """A named node group."""
    m = _mesh(obj)
    if name not in m.node_groups:
        raise ModelError(f"body {_name(obj)}: no node group {name!r}; known groups: "
                         f"{sorted(m.node_groups) or 'none'}")
    return np.sort(m.node_groups[name])


def edge_group(obj, name: str) -> np.ndarray:
    """A named edge group ``(m, 2)``."""
    m = _mesh(obj)
    if name not in m.edge_groups:
        raise ModelError(f"body {_name(obj)}: no edge group {name!r}; known groups: "
                         f"{sorted(m.edge_groups) or 'none'}")
    return m.edge_groups[name]


def boundary_edges(obj) -> np.ndarray:
    """Edges ``(m, 2)`` that belong to one element only, oriented counter-clockwise
    around the body (the body on the left), in element order. An edge is given by its
    two end (corner) nodes, also on quadratic elements (the element kind knows the
    midside node between them); frames have no boundary edges."""
    from contactlcp.fem.elements import edges

    m = _mesh(obj)
    el = m.elements
    if el.ndim != 2 or el.shape[1] <= 2:
        return np.zeros((0, 2), np.int64)
    ends = np.array([(e[0], e[-1]) for e in edges(m, getattr(obj, "kind", None))])
    e = el[:, ends].reshape(-1, 2)
    key = np.sort(e, axis=1)
    _, inv, cnt = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    return e[cnt[inv.ravel()] == 1]


def _edges_with(obj, mask: np.ndarray) -> np.ndarray:
    e = boundary_edges(obj)
    return e[mask[e[:, 0]] & mask[e[:, 1]]]


def edges_on_line(obj, x: float | None = None, y: float | None = None, p0=None, p1=None,
                  tol: float | None = None) -> np.ndarray:
    """Boundary edges with both nodes on a line (arguments as :func:`nodes_on_line`)."""
    return _edges_with(obj, _on_line_mask(_mesh(obj), x, y, p0, p1, tol))


def edges_in_box(obj, xmin=-np.inf, xmax=np.inf, ymin=-np.inf, ymax=np.inf,
                 tol: float | None = None) -> np.ndarray:
    """Boundary edges with both nodes in a box."""
    mask = np.zeros(_mesh(obj).n_nodes, bool)
    mask[nodes_in_box(obj, xmin, xmax, ymin, ymax, tol)] = True
    return _edges_with(obj, mask)


def edges_with_nodes(obj, nodes) -> np.ndarray:
    """Boundary edges both of whose nodes are in ``nodes`` (a group name or indices)."""
    mask = np.zeros(_mesh(obj).n_nodes, bool)
    mask[_node_set(obj, nodes)] = True
    return _edges_with(obj, mask)


def elements_with_nodes(obj, nodes) -> np.ndarray:
    """Elements all of whose nodes are in ``nodes`` (e.g. the beam elements on a line)."""
    m = _mesh(obj)
    mask = np.zeros(m.n_nodes, bool)
    mask[np.asarray(nodes, dtype=np.int64)] = True
    return np.flatnonzero(mask[m.elements].all(axis=1))


# -- set operations ---------------------------------------------------------------------

def _node_set(obj, part) -> np.ndarray:
    """A node selection (group name or indices) as sorted unique local indices."""
    if isinstance(part, str):
        return np.unique(group(obj, part))
    ids = np.atleast_1d(np.asarray(part)).ravel()
    if ids.size == 0:
        return np.zeros(0, np.int64)
    if not np.issubdtype(ids.dtype, np.integer) or ids.dtype == bool:
        raise ModelError(f"body {_name(obj)}: a node selection is a group name or node "
                         f"indices (integers), got {ids[:5]!r}")
    n = _mesh(obj).n_nodes
    bad = ids[(ids < 0) | (ids >= n)]
    if bad.size:
        raise ModelError(f"body {_name(obj)}: node {int(bad[0])} is not a node of the body "
                         f"(it has nodes 0 … {n - 1})")
    return np.unique(ids.astype(np.int64))


def _edge_set(obj, part) -> np.ndarray:
    """An edge selection as edges ``(m, 2)``: an edge-group name, an ``(m, 2)`` array of
    edges (node pairs), or a 1-D array of nodes (the boundary edges with both nodes in
    it, :func:`edges_with_nodes`)."""
    if isinstance(part, str):
        return np.asarray(edge_group(obj, part), np.int64).reshape(-1, 2)
    a = np.asarray(part)
    if a.ndim <= 1:
        return edges_with_nodes(obj, a)
    if a.ndim != 2 or a.shape[1] != 2:
        raise ModelError(f"body {_name(obj)}: an edge selection is an edge-group name, "
                         f"edges (an (m, 2) array of node pairs) or nodes (a 1-D array), "
                         f"got an array of shape {a.shape}")
    _node_set(obj, a.ravel())                                # integers, in range
    return a.astype(np.int64)


def _labels(parts, names, what: str) -> list[str]:
    """How the messages name the parts: ``names`` when given, else ``group 'inner'``
    (``edge group 'inner'``) for a name and ``selection k`` for an array."""
    if names is not None:
        names = [str(n) for n in names]
        if len(names) != len(parts):
            raise ModelError(f"names: {len(names)} names for {len(parts)} selections; give "
                             "one name per selection")
        return names
    group_word = "edge group" if what == "edge" else "group"
    return [f"{group_word} {p!r}" if isinstance(p, str) else f"selection {k + 1}"
            for k, p in enumerate(parts)]


def _count(n: int, what: str) -> str:
    return f"{n} {what}" + ("" if n == 1 else "s")


def _at_least_one(parts, fn: str) -> None:
    if not parts:
        raise ModelError(f"{fn}: give at least one selection")


def _none_in_all(obj, labels, counts, what: str) -> ModelError:
    """``group 'inner' has 33 nodes, the box [...] has 12, none in both``."""
    first = f"{labels[0]} has {_count(counts[0], what)}"
    rest = ", ".join(f"{lab} has {c}" for lab, c in zip(labels[1:], counts[1:]))
    common = "both" if len(labels) == 2 else f"all {len(labels)}"
    return ModelError(f"body {_name(obj)}: {first}, {rest}, none in {common}")


def intersect(obj, *parts, names=None) -> np.ndarray:
    """The nodes in every one of ``parts`` (node selections: group names or index arrays),
    sorted. ``names`` describe the parts in the error raised when no node is in all of
    them (``group 'inner' has 33 nodes, the box has 12, none in both``)."""
    _at_least_one(parts, "intersect")
    sets = [_node_set(obj, p) for p in parts]
    out = sets[0]
    for s in sets[1:]:
        out = np.intersect1d(out, s, assume_unique=True)
    if out.size == 0:
        raise _none_in_all(obj, _labels(parts, names, "node"), [s.size for s in sets], "node")
    return out


def union(obj, *parts, names=None) -> np.ndarray:
    """The nodes in any of ``parts`` (node selections), sorted, each once."""
    _at_least_one(parts, "union")
    out = np.unique(np.concatenate([_node_set(obj, p) for p in parts]))
    if out.size == 0:
        labels = _labels(parts, names, "node")
        raise ModelError(f"body {_name(obj)}: none of {', '.join(labels)} selects a node")
    return out


def minus(obj, part, *removed, names=None) -> np.ndarray:
    """The nodes of ``part`` that are in none of ``removed`` (node selections), sorted.
    Raises when nothing is left."""
    base = _node_set(obj, part)
    out = base
    for r in removed:
        out = np.setdiff1d(out, _node_set(obj, r), assume_unique=True)
    if out.size == 0:
        labels = _labels((part,) + removed, names, "node")
        raise _nothing_left(obj, labels, base.size, "node")
    return out


def _nothing_left(obj, labels, n: int, what: str) -> ModelError:
    if n == 0:
        return ModelError(f"body {_name(obj)}: {labels[0]} has no {what}")
    where = " or ".join(labels[1:])
    every = "it is" if n == 1 else "all of them are"
    return ModelError(f"body {_name(obj)}: {labels[0]} has {_count(n, what)}, {every} in "
                      f"{where}: nothing is left")


def _edge_keys(obj, e: np.ndarray) -> np.ndarray:
    """One number per edge, the same in either direction."""
    k = np.sort(e, axis=1)
    return k[:, 0] * max(_mesh(obj).n_nodes, 1) + k[:, 1]


def intersect_edges(obj, *parts, names=None) -> np.ndarray:
    """The edges in every one of ``parts``, in the order and direction of the first.
    A part is an edge-group name, edges ``(m, 2)`` (either direction) or nodes (a 1-D
    array: the boundary edges with both nodes among them, e.g. ``nodes_in_box``).
    Raises, naming what each part selected, when no edge is in all of them."""
    _at_least_one(parts, "intersect_edges")
    sets = [_edge_set(obj, p) for p in parts]
    out = sets[0]
    for s in sets[1:]:
        out = out[np.isin(_edge_keys(obj, out), _edge_keys(obj, s))]
    if len(out) == 0:
        raise _none_in_all(obj, _labels(parts, names, "edge"), [len(s) for s in sets],
                           "edge")
    return out


def union_edges(obj, *parts, names=None) -> np.ndarray:
    """The edges in any of ``parts`` (as in :func:`intersect_edges`), each once, in the
    order (and direction) in which they first appear."""
    _at_least_one(parts, "union_edges")
    e = np.concatenate([_edge_set(obj, p) for p in parts]).reshape(-1, 2)
    _, first = np.unique(_edge_keys(obj, e), return_index=True)
    out = e[np.sort(first)]
    if len(out) == 0:
        labels = _labels(parts, names, "edge")
        raise ModelError(f"body {_name(obj)}: none of {', '.join(labels)} selects an edge")
    return out


def minus_edges(obj, part, *removed, names=None) -> np.ndarray:
    """The edges of ``part`` in none of ``removed`` (as in :func:`intersect_edges`), in
    the order of ``part``. Raises when nothing is left."""
    base = _edge_set(obj, part)
    out = base
    for r in removed:
        out = out[~np.isin(_edge_keys(obj, out), _edge_keys(obj, _edge_set(obj, r)))]
    if len(out) == 0:
        labels = _labels((part,) + removed, names, "edge")
        raise _nothing_left(obj, labels, len(base), "edge")
    return out
