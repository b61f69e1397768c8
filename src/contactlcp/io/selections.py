"""Node, edge and element selections of a model file, mapped onto
:mod:`contactlcp.fem.selection`.

A selection is a group name (kept as the name, as a script would pass it), an array of
local indices, or a table of one form::

    "bottom"  { group = "bottom" }             node or edge group
    [0, 4, 8]                                  node indices ([[0, 1], [1, 2]]: edges)
    { x = 2.0 }  { y = 0.0 }                   on a line          (nodes_on_line / edges_on_line)
    { segment = [[0, 0], [2, 0]] }             on a segment       (p0, p1)
    { box = [xmin, xmax, ymin, ymax] }         in a box           (nodes_in_box / edges_in_box)
    { near = [x, y] }                          the nearest node   (nearest_node; nodes only)
    { nodes = <node selection> }               edges only: the boundary edges of those nodes
    { all = [<sel>, <sel>, …] }                in every part      (intersect / intersect_edges)
    { any = [<sel>, <sel>, …] }                in any part        (union / union_edges)

Any table form may add ``within = <sel>`` (the form's nodes or edges that are also in
``sel``; for ``near``, the nearest node of ``sel``) and ``except = <sel>`` (without those
of ``sel``: minus / minus_edges), applied in that order; the parts are selections of the
same kind (nodes in a node selection, edges in an edge selection). ``tol`` (absolute, in
length units) may be added to the line, segment and box forms; the default is fem's (1e-8
of the body size). A selection that selects nothing is an error, and so are an empty
intersection (naming what each part selected) and an ``except`` that removes nothing.
"""

from __future__ import annotations

from contextlib import contextmanager

import numpy as np

from contactlcp.errors import ModelError
from contactlcp.fem import selection
from contactlcp.io.fields import (FileError, Table, describe, integer_text, listing, passing,
                                  quote, shorten, suggest)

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
    ids, _ = _nodes(owner, key, body, 0)
    if not isinstance(ids, str) and ids.size == 0:
        raise owner.error(key, f"selects no node of body {quote(body.name)} ({_span(body)})")
    return ids


def edges(owner: Table, key: str, body):
    """The edge selection ``owner[key]`` on ``body``: a group name (returned as is) or
    an ``(m, 2)`` int array of boundary edges."""
    e, _ = _edges(owner, key, body, 0)
    if not isinstance(e, str) and len(e) == 0:
        raise owner.error(key, f"selects no boundary edge of body {quote(body.name)} "
                               f"({_span(body)})")
    return e


def _nodes(owner: Table, key, body, depth: int):
    """A node selection and how a message names it (``group 'inner'``, ``the box
    [0, 1, 0, 1]``); a selection by coordinates may be empty (the caller says so)."""
    value = owner.raw(key, expected="a node selection: a group name, an array of node "
                                    "indices or a table such as { x = 0.0 }")
    if isinstance(value, str):
        return _group(owner, key, body, value, body.mesh.node_groups, "node"), _named(value)
    if isinstance(value, list):
        if not all(isinstance(v, int) and not isinstance(v, bool) for v in value):
            raise owner.error(key, f"expected node indices (integers), got {describe(value)}")
        ids = _indices(owner, key, value, body.mesh.n_nodes, "node", body)
        return ids, f"the node list {_short_list(value)}"
    if not isinstance(value, dict):
        raise owner.error(key, "expected a node selection: a group name, an array of node "
                               f"indices or a table such as {{ x = 0.0 }}, got {describe(value)}")
    t = owner.child(key, value)
    _deep(t, depth)
    t.allow(_NODE_FORMS + _MODIFIERS + ("tol",), "a node selection")
    form = _form(t, _NODE_FORMS, "a node selection")
    _tol_applies(t, form)
    within = _nodes(t, "within", body, depth + 1) if t.has("within") else None
    if form == "near":
        point = t.numbers("near", 2, expected="a point [x, y]")
        t.coordinates("near", point)
        with passing(t, "near"):
            ids = np.array([selection.nearest_node(
                body, point, None if within is None else within[0])])
        label = f"the node nearest ({point[0]:g}, {point[1]:g})"
        if within is not None:
            label, within = f"{label} of {within[1]}", None
    elif form == "group":
        name = t.string("group", expected="the name of a node group")
        ids, label = _group(t, "group", body, name, body.mesh.node_groups, "node"), _named(name)
    elif form in ("all", "any"):
        parts = [_nodes(o, k, body, depth + 1) for o, k in _parts(t, form)]
        fn = selection.intersect if form == "all" else selection.union
        with _composing(t, form, body):
            ids = fn(body, *(p for p, _ in parts), names=[lab for _, lab in parts])
        label = _combined(form, [lab for _, lab in parts])
    else:
        args = {**_coordinate_args(t, form), **_tol(t)}
        fn = selection.nodes_in_box if form == "box" else selection.nodes_on_line
        with passing(t, form):
            ids = fn(body, **args)
        label = _coordinate_label(form, args)
    return _modified(t, body, ids, label, within, depth, _nodes, selection.intersect,
                     selection.minus, "node")


def _edges(owner: Table, key, body, depth: int):
    """An edge selection and how a message names it (as :func:`_nodes`)."""
    value = owner.raw(key, expected="an edge selection: a group name, an array of node "
                                    "pairs or a table such as { y = 1.0 }")
    if isinstance(value, str):
        return (_group(owner, key, body, value, body.mesh.edge_groups, "edge"),
                _named(value, "edge group"))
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
        return e, f"the edge list {_short_list(value)}"
    if not isinstance(value, dict):
        raise owner.error(key, "expected an edge selection: a group name, an array of node "
                               f"pairs or a table such as {{ y = 1.0 }}, got {describe(value)}")
    t = owner.child(key, value)
    _deep(t, depth)
    if t.has("near"):
        raise t.error("near", "'near' selects one node, not edges; use x, y, segment, box "
                              "or nodes")
    t.allow(_EDGE_FORMS + _MODIFIERS + ("tol",), "an edge selection")
    form = _form(t, _EDGE_FORMS, "an edge selection")
    _tol_applies(t, form)
    within = _edges(t, "within", body, depth + 1) if t.has("within") else None
    if form == "group":
        name = t.string("group", expected="the name of an edge group")
        e = _group(t, "group", body, name, body.mesh.edge_groups, "edge")
        label = _named(name, "edge group")
    elif form == "nodes":
        ids, lab = _nodes(t, "nodes", body, depth + 1)
        with passing(t, "nodes"):
            e = selection.edges_with_nodes(body, ids)
        label = f"the edge set of {lab}"
    elif form in ("all", "any"):
        parts = [_edges(o, k, body, depth + 1) for o, k in _parts(t, form)]
        fn = selection.intersect_edges if form == "all" else selection.union_edges
        with _composing(t, form, body):
            e = fn(body, *(p for p, _ in parts), names=[lab for _, lab in parts])
        label = _combined(form, [lab for _, lab in parts])
    else:
        args = {**_coordinate_args(t, form), **_tol(t)}
        fn = selection.edges_in_box if form == "box" else selection.edges_on_line
        with passing(t, form):
            e = fn(body, **args)
        label = _coordinate_label(form, args)
    return _modified(t, body, e, label, within, depth, _edges, selection.intersect_edges,
                     selection.minus_edges, "edge")


#: the forms of a selection table (one per table) and the keys that modify any of them
_NODE_FORMS = ("group",) + _BY_COORDINATES + ("near", "all", "any")
_EDGE_FORMS = ("group",) + _BY_COORDINATES + ("nodes", "all", "any")
_MODIFIERS = ("within", "except")
#: the deepest nesting of selections in selections, and the most parts of all / any
MAX_DEPTH = 8
MAX_PARTS = 1000


def _form(t: Table, forms: tuple, what: str) -> str:
    """The one form of a selection table; two forms (``{ x = 0, y = 0 }``) are an error
    that says how forms combine."""
    given = [k for k in forms if t.has(k)]
    if len(given) > 1:
        raise t.error(None, f"{what}: give exactly one of {', '.join(forms)} (got "
                            f"{', '.join(given)}); to combine forms write all = [...] "
                            "(in every one), any = [...] (in any) or add within = ... or "
                            "except = ...")
    return t.one_of(forms, what)


def _deep(t: Table, depth: int) -> None:
    if depth >= MAX_DEPTH:
        raise t.error(None, f"selections are nested more than {MAX_DEPTH} deep; write the "
                            "selection flatter (all = [...] takes any number of parts)")


def _tol_applies(t: Table, form: str) -> None:
    if t.has("tol") and form not in _BY_COORDINATES:
        why = ("it takes the nearest node, however far" if form == "near"
               else "give it inside the part it is for")
        raise t.error("tol", f"a tolerance does not apply to {quote(form)} ({why}); it "
                             f"applies to {', '.join(_BY_COORDINATES)}")


def _parts(t: Table, form: str):
    """The parts of ``all = [...]`` / ``any = [...]`` as (owner, key) pairs, so each part
    is read (and its errors named, ``all[1].box``) like any selection."""
    value = t.raw(form, most=MAX_PARTS)
    word = "intersection" if form == "all" else "union"
    if not isinstance(value, list) or not value:
        raise t.error(form, f"expected an array of selections (their {word}), e.g. "
                            f"{form} = [\"inner\", {{ box = [0.0, 1.0, 0.0, 1.0] }}], "
                            f"got {describe(value)}")
    holder = Table(dict(enumerate(value)), t.at(form), t.file)
    return [(holder, k) for k in range(len(value))]


def _modified(t: Table, body, sel, label: str, within, depth: int, read, meet, remove,
              what: str):
    """``sel`` within ``t["within"]`` (already read) and without ``t["except"]``; an
    ``except`` that removes nothing is an error (a selection that misses its target)."""
    if within is not None:
        w, wl = within
        with _composing(t, "within", body):
            sel = meet(body, sel, w, names=[label, wl])
        label = f"{label} within {wl}"
    if t.has("except"):
        x, xl = read(t, "except", body, depth + 1)
        n = _size(sel, body, what)
        if n == 0:                     # nothing to remove from: the caller says so
            return sel, label
        with passing(t, "except"):
            left = remove(body, sel, x, names=[label, xl])
        if _size(left, body, what) == n:
            raise t.error("except", f"{xl} has no {what} in {label}: except removes nothing")
        sel, label = left, f"{label} except {xl}"
    return sel, label


def _size(sel, body, what: str) -> int:
    if isinstance(sel, str):
        groups = body.mesh.node_groups if what == "node" else body.mesh.edge_groups
        return len(np.unique(groups[sel], axis=0)) if what == "node" else len(groups[sel])
    return len(sel)


@contextmanager
def _composing(t: Table, key: str, body):
    """An empty intersection or union is an error naming the parts (fem's message) and
    where the body's nodes are."""
    try:
        yield
    except FileError:
        raise
    except ModelError as e:
        raise t.error(key, f"{e} ({_span(body)})") from None


def _named(name: str, kind: str = "group") -> str:
    return f"{kind} {quote(name)}"


def _short_list(value: list) -> str:
    return shorten(_flat(value), 40)


def _flat(value) -> str:
    if isinstance(value, list):
        return "[" + ", ".join(_flat(v) for v in value) + "]"
    return str(value)


def _coordinate_label(form: str, args: dict) -> str:
    if form in ("x", "y"):
        return f"the line {form} = {args[form]:g}"
    if form == "segment":
        (x0, y0), (x1, y1) = args["p0"], args["p1"]
        return f"the segment ({x0:g}, {y0:g})–({x1:g}, {y1:g})"
    return (f"the box [{args['xmin']:g}, {args['xmax']:g}, {args['ymin']:g}, "
            f"{args['ymax']:g}]")


def _combined(form: str, labels: list[str]) -> str:
    word = "the intersection" if form == "all" else "the union"
    return shorten(f"{word} of ({'; '.join(labels)})", 120)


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
