"""Node, edge and element selections of a model file, mapped onto
:mod:`contactlcp.fem.selection`.

A selection is a group name (kept as the name, as a script would pass it), an array of
local indices, or a table that selects by coordinates::

    "bottom"                                   node or edge group
    [0, 4, 8]                                  node indices ([[0, 1], [1, 2]]: edges)
    { x = 2.0 }  { y = 0.0 }                   on a line          (nodes_on_line / edges_on_line)
    { segment = [[0, 0], [2, 0]] }             on a segment       (p0, p1)
    { box = [xmin, xmax, ymin, ymax] }         in a box           (nodes_in_box / edges_in_box)
    { near = [x, y] }                          the nearest node   (nearest_node; nodes only)

``tol`` (absolute, in length units) may be added to the line, segment and box forms; the
default is fem's (1e-8 of the body size). A selection that selects nothing is an error.
"""

from __future__ import annotations

import numpy as np

from contactlcp.fem import selection
from contactlcp.io.fields import (Table, describe, integer_text, listing, passing,
                                  quote, suggest)

__all__ = ["body", "side", "nodes", "edges", "elements"]

_BY_COORDINATES = ("x", "y", "segment", "box")


def _span(body) -> str:
    X = body.mesh.nodes
    return (f"its nodes span x {X[:, 0].min():g} … {X[:, 0].max():g}, "
            f"y {X[:, 1].min():g} … {X[:, 1].max():g}")


def _coordinate_args(t: Table, form: str) -> dict:
    if form == "x" or form == "y":
        return {form: t.number(form, expected=f"the coordinate {form} of the line [length]")}
    if form == "segment":
        p0, p1 = t.points("segment", 2, expected="two points [[x0, y0], [x1, y1]]")
        t.coordinates("segment", p0 + p1)
        if p0 == p1:
            raise t.error("segment", f"the segment starts and ends at ({p0[0]:g}, {p0[1]:g}); "
                                     "give two distinct points")
        return {"p0": p0, "p1": p1}
    xmin, xmax, ymin, ymax = t.numbers(
        "box", 4, expected="[xmin, xmax, ymin, ymax] (inf and -inf allowed)", allow_inf=True)
    if xmin > xmax or ymin > ymax:
        raise t.error("box", f"[{xmin:g}, {xmax:g}, {ymin:g}, {ymax:g}] is empty; expected "
                             "[xmin, xmax, ymin, ymax] with xmin <= xmax and ymin <= ymax")
    return {"xmin": xmin, "xmax": xmax, "ymin": ymin, "ymax": ymax}


def _tol(t: Table) -> dict:
    if not t.has("tol"):
        return {}
    tol = t.number("tol", expected="a tolerance > 0 [length]")
    if tol <= 0:
        raise t.error("tol", f"expected a tolerance > 0 [length], got {tol:g}")
    return {"tol": tol}


def _group(owner: Table, key: str, body, name: str, groups: dict, kind: str) -> str:
    if name not in groups:
        known = listing(sorted(groups)) or "none"
        raise owner.error(key, f"body {quote(body.name)} has no {kind} group {quote(name)}"
                               f"{suggest(name, groups)}; known {kind} groups: {known}")
    return name


def _indices(owner: Table, key: str, values: list, count: int, what: str,
             body) -> np.ndarray:
    """Local indices (``what``: node or element) as an int array: each in
    ``0 … count - 1`` (checked before numpy sees them: an integer of any size is an
    error, not an overflow) and listed once."""
    _in_range(owner, key, values, count, what, body)
    ids = np.asarray(values, dtype=np.int64).ravel()
    _once(owner, key, ids, what)
    return ids


def _in_range(owner: Table, key: str, values, count: int, what: str, body) -> None:
    article = "an" if what[0] in "aeiou" else "a"
    for v in values:
        if not 0 <= v < count:
            raise owner.error(key, f"{what} {integer_text(v)} is not {article} {what} of body "
                                   f"{quote(body.name)} (it has {what}s 0 … {count - 1})")


def _once(owner: Table, key: str, ids: np.ndarray, what: str) -> None:
    """A list of indices in which one is repeated is an error (a node listed twice
    would, e.g., get a nodal load twice)."""
    u, first, counts = np.unique(ids, return_index=True, return_counts=True)
    if np.any(counts > 1):
        twice = u[counts > 1]
        k = int(twice[np.argmin(first[counts > 1])])   # the first repeated one in the list
        at = [int(i) for i in np.flatnonzero(ids == k)[:2]]
        more = f" ({twice.size} {what}s are repeated)" if twice.size > 1 else ""
        raise owner.error(key, f"{what} {k} is listed twice (entries {at[0]} and {at[1]})"
                               f"{more}; list every {what} once")


def body(t: Table, key: str, model):
    """The body named by ``t[key]``."""
    name = t.string(key, expected="the name of a body of [[bodies]]")
    names = [b.name for b in model.bodies]
    if name not in names:
        raise t.error(key, f"unknown body {quote(name)}{suggest(name, names)}; known: "
                           f"{listing(names)}")
    return model.body(name)


def side(t: Table, key: str, model, nodes_required: bool):
    """``{ body = <name>, nodes = <selection> }``: the body and the node selection."""
    s = t.table(key, expected="a side { body = \"<name>\", nodes = <selection> }")
    s.allow(("body", "nodes"), "a side")
    b = body(s, "body", model)
    if not nodes_required and not s.has("nodes"):
        return b, None
    return b, nodes(s, "nodes", b)


def nodes(owner: Table, key: str, body):
    """The node selection ``owner[key]`` on ``body``: a group name (returned as is) or
    an int array of local node indices."""
    value = owner.raw(key, expected="a node selection: a group name, an array of node "
                                    "indices or a table such as { x = 0.0 }")
    if isinstance(value, str):
        return _group(owner, key, body, value, body.mesh.node_groups, "node")
    if isinstance(value, list):
        if not all(isinstance(v, int) and not isinstance(v, bool) for v in value):
            raise owner.error(key, f"expected node indices (integers), got {describe(value)}")
        ids = _indices(owner, key, value, body.mesh.n_nodes, "node", body)
    elif isinstance(value, dict):
        t = owner.child(key, value)
        forms = _BY_COORDINATES + ("near",)
        t.allow(forms + ("tol",), "a node selection")
        form = t.one_of(forms, "a node selection by coordinates")
        if form == "near":
            if t.has("tol"):
                raise t.error("tol", "a tolerance does not apply to 'near' (it takes the "
                                     "nearest node, however far)")
            point = t.numbers("near", 2, expected="a point [x, y]")
            t.coordinates("near", point)
            with passing(t, "near"):
                ids = np.array([selection.nearest_node(body, point)])
        else:
            args = {**_coordinate_args(t, form), **_tol(t)}
            fn = selection.nodes_in_box if form == "box" else selection.nodes_on_line
            with passing(t, form):
                ids = fn(body, **args)
    else:
        raise owner.error(key, "expected a node selection: a group name, an array of node "
                               f"indices or a table such as {{ x = 0.0 }}, got {describe(value)}")
    if ids.size == 0:
        raise owner.error(key, f"selects no node of body {quote(body.name)} ({_span(body)})")
    return ids


def edges(owner: Table, key: str, body):
    """The edge selection ``owner[key]`` on ``body``: a group name (returned as is) or
    an ``(m, 2)`` int array of boundary edges."""
    value = owner.raw(key, expected="an edge selection: a group name, an array of node "
                                    "pairs or a table such as { y = 1.0 }")
    if isinstance(value, str):
        return _group(owner, key, body, value, body.mesh.edge_groups, "edge")
    if isinstance(value, list):
        ok = all(isinstance(p, list) and len(p) == 2
                 and all(isinstance(v, int) and not isinstance(v, bool) for v in p)
                 for p in value)
        if not ok:
            raise owner.error(key, "expected edges as pairs of node indices [[a, b], …], got "
                                   f"{describe(value)}")
        _in_range(owner, key, (v for p in value for v in p), body.mesh.n_nodes, "node", body)
        e = np.asarray(value, dtype=np.int64).reshape(-1, 2)
        _edges_once(owner, key, e)
    elif isinstance(value, dict):
        t = owner.child(key, value)
        if t.has("near"):
            raise t.error("near", "'near' selects one node, not edges; use x, y, segment "
                                  "or box")
        t.allow(_BY_COORDINATES + ("tol",), "an edge selection")
        form = t.one_of(_BY_COORDINATES, "an edge selection by coordinates")
        args = {**_coordinate_args(t, form), **_tol(t)}
        fn = selection.edges_in_box if form == "box" else selection.edges_on_line
        with passing(t, form):
            e = fn(body, **args)
    else:
        raise owner.error(key, "expected an edge selection: a group name, an array of node "
                               f"pairs or a table such as {{ y = 1.0 }}, got {describe(value)}")
    if len(e) == 0:
        raise owner.error(key, f"selects no boundary edge of body {quote(body.name)} "
                               f"({_span(body)})")
    return e


def elements(owner: Table, key: str, body):
    """Elements of a frame body: ``None`` (absent: all), an array of element indices,
    or a node selection (the elements all of whose nodes it selects)."""
    if not owner.has(key):
        return None
    value = owner.raw(key)
    if isinstance(value, list) and all(isinstance(v, int) and not isinstance(v, bool)
                                       for v in value):
        ids = _indices(owner, key, value, body.mesh.n_elements, "element", body)
    elif isinstance(value, (str, dict)):
        sel = nodes(owner, key, body)
        with passing(owner, key):
            ids = selection.elements_with_nodes(body, body.node_ids(sel))
    else:
        raise owner.error(key, "expected element indices, a node group name or a node "
                               f"selection table, got {describe(value)}")
    if ids.size == 0:
        raise owner.error(key, f"selects no element of body {quote(body.name)}")
    return ids


def _edges_once(owner: Table, key: str, e: np.ndarray) -> None:
    """Edges listed twice (in either direction) are an error: the edge would be loaded
    twice."""
    if len(e) < 2:
        return
    key_of = np.sort(e, axis=1)
    u, first, inverse, counts = np.unique(key_of, axis=0, return_index=True,
                                          return_inverse=True, return_counts=True)
    if np.any(counts > 1):
        inverse = inverse.ravel()
        rep = np.flatnonzero(counts > 1)
        k = rep[np.argmin(first[rep])]
        i, j = (int(v) for v in np.flatnonzero(inverse == k)[:2])
        a, b = (int(v) for v in e[i])
        raise owner.error(key, f"edge [{a}, {b}] is listed twice (entries {i} and {j}, in "
                               "either direction); list every edge once")
