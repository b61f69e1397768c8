"""Mesh generators for curved bodies: disks, half disks, circular segments and ring
sectors, optionally graded towards a point of the boundary (a contact point).

Every generator returns a :class:`~contactlcp.fem.mesh.Mesh` of four-node
quadrilaterals (``element="quad"``, the default) or three-node triangles
(``element="tri"``: every quadrilateral split along its shorter diagonal), or their
second-order versions (``"quad8"``, ``"tri6"``: a node in the middle of every edge, on
the circle for an edge on an arc; :func:`~contactlcp.fem.mesh.quadratic`), counter-
clockwise like :func:`~contactlcp.fem.rectangle`, with named node and edge groups (edges
oriented counter-clockwise around the body). Nodes on an arc lie on the circle to the
rounding of ``cos`` and ``sin`` (about 1e-16 of the radius).

The meshes are block-structured. A disk is an O-grid: a central quadrilateral and four
blocks between its sides and the four quarters of the circle. A half disk or circular
segment is the same with three blocks along the arc and the central quadrilateral on
the flat side. A ring sector is a polar grid. The blocks along an arc are *ruled*: the
grid lines across them are straight segments from the arc nodes to the central block,
and the nodes on every such segment are spaced by the size field below, so that the
grading of the arc and the grading into the depth vary along the arc.

Size field and grading
----------------------
``n`` sets the coarse element size ``h = (length of the arc) / n`` (the outer arc of a
ring sector). Without ``refine`` every line is divided into cells of about ``h``. With
``refine = Refine(size=h_min, point=p, growth=g)`` (or a dict with these keys) the
target size at a point ``x`` is ``min(h, ln(g) (h_min / (g - 1) + |x - p|))``, the
density of the geometric progression ``h_min, h_min g, h_min g², …`` laid out from
``p``: elements of ``h_min`` at ``p``, growing by the factor ``g`` from one element to
the next, up to ``h``. Each line is divided by equal
increments of ``∫ ds / size``, with the number of cells rounded to an integer (or
imposed by the block on the other side), so the elements at ``p`` are ``h_min`` within
a few per cent in both directions (the tests check 20 %; at ``n = 40``, ``h_min =
R/500``, ``g = 1.2`` the arc edges at the point are within 3 % of ``h_min``). The point
``p`` is moved onto the nearest arc (it must be within 1e-3 of the radius of it) and is
always a node; its default is the lowest point of the arc (a roller's contact point;
the middle of the outer arc for a ring sector). A structured mesh cannot be fine in a
spot only: the fine spacing at ``p`` continues, fading, across the body along the grid
lines through it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from contactlcp.errors import ModelError
from contactlcp.fem.mesh import MAX_NODES, Mesh, cell_shape, quadratic

__all__ = ["Refine", "disk", "half_disk", "circular_segment", "ring_sector",
           "HALF_DISK_SIDES"]

#: the sides a half disk or circular segment can face, and the name its flat side gets
#: besides ``"flat"``
HALF_DISK_SIDES = {"lower": "top", "upper": "bottom", "left": "right", "right": "left"}
_SIDE_ANGLE = {"lower": 0.0, "right": 0.5 * math.pi, "upper": math.pi,
               "left": -0.5 * math.pi}       # rotation of the lower shape onto the side
#: the smallest refined size, as a fraction of the radius
MIN_REFINE = 1e-6
#: how far off the arc the refine point may be, as a fraction of the radius
POINT_TOL = 1e-3


@dataclass(frozen=True)
class Refine:
    """Grading towards a boundary point: element size ``size`` at ``point`` (default:
    the lowest point of the arc) and within ``uniform`` of it (a contact zone meshed
    evenly; default 0), growing by about ``growth`` per element beyond (1 < growth <= 4)
    up to the coarse size of ``n``."""

    size: float
    point: tuple[float, float] | None = None
    growth: float = 1.2
    uniform: float = 0.0


# -- input checks -------------------------------------------------------------------------

def _real(what: str, value) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ModelError(f"{what} must be a number, got {value!r:.80}") from None
    if not math.isfinite(v):
        raise ModelError(f"{what} must be a finite number, got {value!r}")
    return v


def _point(what: str, value) -> np.ndarray:
    try:
        p = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ModelError(f"{what} must be a point (x, y), got {value!r:.80}") from None
    if p.shape != (2,) or not np.all(np.isfinite(p)):
        raise ModelError(f"{what} must be a point (x, y) of two finite numbers, got "
                         f"{value!r:.80}")
    return p


def _positive(what: str, value) -> float:
    v = _real(what, value)
    if not v > 0:
        raise ModelError(f"{what} must be > 0, got {v:g}")
    return v


def _count(what: str, value, minimum: int = 1) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise ModelError(f"{what} must be an integer >= {minimum}, got {value!r:.80}")
    if value < minimum:
        raise ModelError(f"{what} must be an integer >= {minimum}, got {value}")
    if value > MAX_NODES:
        raise ModelError(f"{what} = {value:,} is too large: a generated mesh has at most "
                         f"{MAX_NODES:,} nodes")
    return int(value)


def _resolvable(what: str, c: np.ndarray, size: float, name: str = "radius") -> None:
    """The shape must be large against the rounding of its coordinates."""
    if size <= 1e-10 * float(np.max(np.abs(c))):
        raise ModelError(f"{what}: the {name} {size:g} is too small for the coordinates of "
                         f"the centre ({c[0]:g}, {c[1]:g}): the nodes could not be told "
                         "apart; move the origin closer to the body")


def _refine(refine, generator: str) -> Refine | None:
    if refine is None or isinstance(refine, Refine):
        r = refine
    elif isinstance(refine, Mapping):
        unknown = sorted(set(refine) - {"size", "point", "growth", "uniform"})
        if unknown:
            raise ModelError(f"{generator}: refine has unknown key {unknown[0]!r}; known "
                             "keys: size, point, growth, uniform")
        if "size" not in refine:
            raise ModelError(f"{generator}: refine needs size (the element size at the "
                             "point)")
        r = Refine(refine["size"], refine.get("point"), refine.get("growth", 1.2),
                   refine.get("uniform", 0.0))
    else:
        raise ModelError(f"{generator}: refine must be a Refine or a dict with size, point "
                         f"and growth, got {refine!r:.80}")
    if r is None:
        return None
    size = _positive(f"{generator}: refine size", r.size)
    growth = _real(f"{generator}: refine growth", r.growth)
    if not 1.0 < growth <= 4.0:
        raise ModelError(f"{generator}: refine growth must be > 1 and <= 4 (the ratio of "
                         f"neighbouring element sizes), got {growth:g}")
    point = None if r.point is None else tuple(_point(f"{generator}: refine point", r.point))
    uniform = _real(f"{generator}: refine uniform", r.uniform)
    if uniform < 0.0:
        raise ModelError(f"{generator}: refine uniform must be >= 0 (the distance from the "
                         f"point within which the elements keep size), got {uniform:g}")
    return Refine(size, point, growth, uniform)


def _element(element: str, generator: str) -> tuple[str, int]:
    """``(linear shape, order)`` of ``element`` (quad, tri, quad8, tri6)."""
    return cell_shape(element, generator)


def _second_order(mesh: Mesh, order: int, arcs) -> Mesh:
    """The mesh itself (order 1), or with midside nodes, on the circles ``arcs``
    (``(centre, radius, group name)``) for the edges on them."""
    if order == 1:
        return mesh
    return quadratic(mesh, [(c, R, mesh.edge_groups[name]) for c, R, name in arcs
                            if name in mesh.edge_groups])


# -- the size field and the division of lines ----------------------------------------------

class _Field:
    """Target element size ``min(h, h_min + ln(g) max(|x - p| - u, 0))`` (``u`` the
    refine's uniform distance; ``h`` alone unrefined)."""

    def __init__(self, h: float, refine: Refine | None, point: np.ndarray | None,
                 generator: str, radius: float):
        self.h = h
        self.p = point
        if refine is None:
            self.hmin, self.slope = h, 0.0
            return
        if refine.size < MIN_REFINE * radius:
            raise ModelError(f"{generator}: refine size {refine.size:g} is below "
                             f"{MIN_REFINE:g} of the radius ({MIN_REFINE * radius:g})")
        if refine.size > h * (1 + 1e-12):
            raise ModelError(f"{generator}: refine size {refine.size:g} is larger than the "
                             f"element size {h:g} that n gives (the arc length / n); give a "
                             "smaller size or a larger n")
        g = refine.growth
        self.hmin, self.slope = min(refine.size, h), math.log(g)
        # the density of a geometric progression h_min g^k: cell k spans [x_k, x_k+1]
        # with x_k = h_min (g^k - 1)/(g - 1), so the field at distance d is
        # ln(g) (h_min / (g - 1) + d), and the first cell is h_min
        self.h0 = self.hmin * self.slope / (g - 1.0)
        self.uniform = float(refine.uniform)

    def size(self, X: np.ndarray) -> np.ndarray:
        if self.slope == 0.0:
            return np.full(len(X), self.h)
        d = np.hypot(X[:, 0] - self.p[0], X[:, 1] - self.p[1])
        if self.uniform > 0.0:
            return np.where(d <= self.uniform, self.hmin,
                            np.minimum(self.h, self.h0 + self.slope * (d - self.uniform)))
        return np.minimum(self.h, self.h0 + self.slope * d)

    def divide(self, curve, length: float, n: int | None = None) -> tuple[np.ndarray, int]:
        """Parameters ``0 = s_0 < … < s_n = length`` of the nodes on ``curve(s)`` (points
        for an array of arc lengths): equal increments of ``∫ ds / size``; ``n`` cells,
        default the integral rounded (at least 1)."""
        if self.slope == 0.0:
            m = max(1, int(round(length / self.h))) if n is None else n
            return np.linspace(0.0, length, m + 1), m
        # samples: uniform, plus geometric ones about the point of the curve nearest p
        uniform = np.linspace(0.0, length, 2001)
        near = uniform[np.argmin(np.hypot(*(curve(uniform) - self.p).T))]
        k = self.hmin / 8.0 * (1.02 ** np.arange(int(math.log(8 * length / self.hmin + 2)
                                                         / math.log(1.02)) + 2) - 1.0)
        s = np.unique(np.clip(np.concatenate([uniform, near - k, near + k]), 0.0, length))
        inv = 1.0 / self.size(curve(s))
        phi = np.concatenate([[0.0], np.cumsum(0.5 * (inv[1:] + inv[:-1]) * np.diff(s))])
        m = max(1, int(round(phi[-1]))) if n is None else n
        pos = np.interp(np.linspace(0.0, phi[-1], m + 1), phi, s)
        pos[0], pos[-1] = 0.0, length
        return pos, m


def _segment(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    L = float(np.hypot(*(b - a)))
    return (lambda s: a + np.asarray(s, float)[:, None] / L * (b - a)), L


def _line_nodes(field: _Field, a, b, n: int | None = None) -> np.ndarray:
    curve, L = _segment(a, b)
    s, _ = field.divide(curve, L, n)
    X = curve(s)
    X[0], X[-1] = a, b
    return X


class _Arc:
    def __init__(self, c: np.ndarray, R: float, t0: float, t1: float):
        self.c, self.R, self.t0, self.t1 = c, R, t0, t1
        self.length = R * abs(t1 - t0)

    def angles(self, s):
        return self.t0 + np.sign(self.t1 - self.t0) * np.asarray(s, float) / self.R

    def points(self, t):
        t = np.asarray(t, float)
        return self.c + self.R * np.column_stack([np.cos(t), np.sin(t)])

    def curve(self, s):
        return self.points(self.angles(s))


def _arc_angles(field: _Field, c, R, t0, t1, tp=None, n=None) -> np.ndarray:
    """Node angles from ``t0`` to ``t1`` on the circle (c, R); ``tp`` strictly inside
    is made a node (the pieces on either side divided on their own); ``n`` imposes the
    count."""
    if n is None and tp is not None and min(t0, t1) + 1e-9 < tp < max(t0, t1) - 1e-9:
        a = _arc_angles(field, c, R, t0, tp)
        b = _arc_angles(field, c, R, tp, t1)
        return np.concatenate([a, b[1:]])
    arc = _Arc(c, R, t0, t1)
    s, _ = field.divide(arc.curve, arc.length, n)
    t = arc.angles(s)
    t[0], t[-1] = t0, t1
    return t


def _fractions(field: _Field, a, b, n: int | None = None) -> tuple[np.ndarray, int]:
    curve, L = _segment(a, b)
    s, m = field.divide(curve, L, n)
    return s / L, m


# -- assembling blocks ---------------------------------------------------------------------

def _ruled(field: _Field, B: np.ndarray, T: np.ndarray, n: int) -> np.ndarray:
    """Nodes ``(len(B), n + 1, 2)`` on the straight lines from ``B[i]`` to ``T[i]``,
    spaced by the field (from the B end), ``n`` cells each."""
    out = np.empty((len(B), n + 1, 2))
    for i in range(len(B)):
        f, _ = _fractions(field, B[i], T[i], n)
        out[i] = B[i] + f[:, None] * (T[i] - B[i])
        out[i, 0], out[i, -1] = B[i], T[i]
    return out


def _ruled_count(field: _Field, B: np.ndarray, T: np.ndarray, limit=None) -> int:
    """The most cells on any of the lines ``B[i]`` → ``T[i]``. With ``limit`` (a
    function of the count that raises when the mesh would be too large) a sample of
    the lines is counted first: a grading that makes far too many nodes is refused in a
    fraction of a second, not after a Python loop over every line (85,895 lines took
    56 s before the ring sector's node limit said no)."""
    if limit is not None and len(B) > 64:
        sample = np.unique(np.linspace(0, len(B) - 1, 64).round().astype(int))
        if field.p is not None:              # the finest lines are near the point
            near = np.argsort(np.hypot(*(B - field.p).T))[:8]
            sample = np.union1d(sample, near)
        limit(max(_fractions(field, B[i], T[i])[1] for i in sample))
    return max(_fractions(field, B[i], T[i])[1] for i in range(len(B)))


def _tfi(bottom, right, top, left) -> np.ndarray:
    """Transfinite interpolation of a four-sided block from its boundary nodes:
    ``bottom`` c0→c1, ``right`` c1→c2, ``top`` c3→c2, ``left`` c0→c3 (counts of
    opposite sides equal). Returns ``(nu + 1, nv + 1, 2)``."""
    def param(P):
        d = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(P, axis=0).T))])
        return d / d[-1]
    sb, st = param(bottom)[:, None], param(top)[:, None]
    tl, tr = param(left)[None, :], param(right)[None, :]
    c0, c1, c2, c3 = bottom[0], bottom[-1], top[-1], top[0]
    # (u, v) of node (i, j): the intersection of u = sb (1 - v) + st v, v = tl (1 - u) + tr u
    den = 1.0 - (st - sb) * (tr - tl)
    u = ((sb + tl * (st - sb)) / den)[..., None]
    v = ((tl + sb * (tr - tl)) / den)[..., None]
    out = ((1 - v) * bottom[:, None] + v * top[:, None] + (1 - u) * left[None, :]
           + u * right[None, :] - ((1 - u) * (1 - v) * c0 + u * (1 - v) * c1 + u * v * c2
                                   + (1 - u) * v * c3))
    out[:, 0], out[:, -1], out[0, :], out[-1, :] = bottom, top, left, right
    return out


def _assemble(blocks: list[np.ndarray], scale: float, element: str, what: str) -> Mesh:
    """One mesh from structured blocks ``(nu + 1, nv + 1, 2)``: coincident nodes merged,
    quadrilaterals counter-clockwise (or split into triangles)."""
    from scipy.spatial import cKDTree

    total = sum(b.shape[0] * b.shape[1] for b in blocks)
    if total > 2 * MAX_NODES:
        raise ModelError(f"{what} would make about {total:,} nodes; a generated mesh has "
                         f"at most {MAX_NODES:,} nodes")
    X = np.concatenate([b.reshape(-1, 2) for b in blocks])
    pairs = cKDTree(X).query_pairs(1e-9 * scale, output_type="ndarray")
    parent = np.arange(len(X))
    while True:                                  # every node points to its lowest twin
        changed = False
        for a, b in ((pairs[:, 0], pairs[:, 1]), (pairs[:, 1], pairs[:, 0])):
            low = np.minimum(parent[a], parent[b])
            if np.any(low < parent[b]):
                np.minimum.at(parent, b, low)
                changed = True
        if not changed:
            break
    root = parent
    keep, new = np.unique(root, return_inverse=True)
    if len(keep) > MAX_NODES:
        raise ModelError(f"{what} would make {len(keep):,} nodes; a generated mesh has at "
                         f"most {MAX_NODES:,} nodes")
    nodes = X[keep]
    quads, start = [], 0
    for b in blocks:
        nu, nv = b.shape[0], b.shape[1]
        idx = new[start:start + nu * nv].reshape(nu, nv)
        start += nu * nv
        q = np.column_stack([idx[:-1, :-1].ravel(), idx[1:, :-1].ravel(),
                             idx[1:, 1:].ravel(), idx[:-1, 1:].ravel()])
        quads.append(q)
    q = np.concatenate(quads)
    P = nodes[q]
    area = 0.5 * np.sum(P[:, :, 0] * np.roll(P[:, :, 1], -1, axis=1)
                        - np.roll(P[:, :, 0], -1, axis=1) * P[:, :, 1], axis=1)
    q[area < 0] = q[area < 0][:, ::-1]
    if element == "tri":
        P = nodes[q]
        d02 = np.sum((P[:, 2] - P[:, 0]) ** 2, axis=1)
        d13 = np.sum((P[:, 3] - P[:, 1]) ** 2, axis=1)
        a = np.where(d02 <= d13)[0]
        b = np.where(d02 > d13)[0]
        tri = np.concatenate([q[a][:, [0, 1, 2]], q[a][:, [0, 2, 3]],
                              q[b][:, [0, 1, 3]], q[b][:, [1, 2, 3]]])
        return Mesh(nodes, tri)
    return Mesh(nodes, q)


def _groups(mesh: Mesh, groups: dict[str, np.ndarray], order: dict[str, np.ndarray]) -> Mesh:
    """Node groups from boolean masks (ordered by ``order[name]``, a key per node), and
    the boundary edges with both nodes in a group as its edge group."""
    from contactlcp.fem.selection import boundary_edges

    edges = boundary_edges(mesh)
    for name, mask in groups.items():
        idx = np.flatnonzero(mask)
        mesh.node_groups[name] = idx[np.argsort(order[name][idx], kind="stable")]
        e = edges[mask[edges[:, 0]] & mask[edges[:, 1]]]
        if len(e):
            mesh.edge_groups[name] = _chain(e)
    return mesh


def _chain(e: np.ndarray) -> np.ndarray:
    """Edges of one open or closed chain in order along it."""
    nxt = {int(a): i for i, (a, _) in enumerate(e)}
    ends = set(int(b) for b in e[:, 1])
    starts = [i for i, (a, _) in enumerate(e) if int(a) not in ends] or [0]
    out, i, seen = [], starts[0], set()
    while i is not None and i not in seen:
        seen.add(i)
        out.append(e[i])
        i = nxt.get(int(e[i][1]))
    if len(out) != len(e):          # not one chain: keep the boundary order
        return e
    return np.array(out)


def _rotate(X: np.ndarray, c: np.ndarray, angle: float) -> np.ndarray:
    if angle == 0.0:
        return X
    ca, sa = math.cos(angle), math.sin(angle)
    d = X - c
    return c + np.column_stack([ca * d[:, 0] - sa * d[:, 1], sa * d[:, 0] + ca * d[:, 1]])


def _on_arc(what: str, p, c, R) -> float:
    """The angle of the refine point ``p`` on the circle (c, R); p within 1e-3 R of it."""
    d = np.asarray(p, float) - c
    r = float(np.hypot(*d))
    if abs(r - R) > POINT_TOL * R:
        raise ModelError(f"{what}: the refine point ({p[0]:g}, {p[1]:g}) is not on the arc: it "
                         f"is {abs(r - R):g} from it (at most {POINT_TOL:g} of the radius)")
    return math.atan2(d[1], d[0])


def _grading_cause(what: str, n: int, refine: Refine | None) -> str:
    """What a generator's node count comes from: the refine grading when there is one
    (its cells of ``size`` near the point make the nodes), else ``n``."""
    if refine is None:
        return f"{what}: n={n}"
    return f"{what}: refine (size={refine.size:g}, growth={refine.growth:g}) with n={n}"


def _node_limit(what: str, estimate: float) -> None:
    if estimate > MAX_NODES:
        raise ModelError(f"{what} would make about {estimate:,.0f} nodes; a generated mesh "
                         f"has at most {MAX_NODES:,} nodes")


# -- the generators --------------------------------------------------------------------------

def disk(centre, radius: float, n: int = 32, refine=None, element: str = "quad") -> Mesh:
    """Mesh of the disk of ``radius`` about ``centre`` (an O-grid): about ``n`` cells
    along the circle (a multiple of 4 without ``refine``), graded towards ``refine``'s
    point (default the lowest point, which is then a node).

    Node group and edge group ``arc`` (the circle, counter-clockwise from the lowest
    point, or from the refine point). The central block is a square with its corners at
    half the radius on the diagonals.
    """
    what = "disk"
    c = _point(f"{what}: centre", centre)
    R = _positive(f"{what}: radius", radius)
    _resolvable(what, c, R)
    n = _count(f"{what}: n", n, 4)
    refine = _refine(refine, what)
    element, order = _element(element, what)
    _node_limit(f"{what}: n={n}", (n / 4 + 1) ** 2 * 3)
    h = 2 * math.pi * R / n
    tp = -0.5 * math.pi if refine is None or refine.point is None \
        else _on_arc(what, refine.point, c, R)
    rot = tp + 0.5 * math.pi               # built with the point at the bottom, then turned
    p = c + R * np.array([0.0, -1.0])
    field = _Field(h, refine, p, what, R)
    q = math.pi / 4
    corners = [-3 * q, -q, q, 3 * q]       # arc block ends: bottom -3q..-q, right -q..q, …
    inner = [c + 0.5 * R * np.array([math.cos(t), math.sin(t)]) for t in corners]
    bottom = _arc_angles(field, c, R, -3 * q, -q, tp=-2 * q)
    nb = len(bottom) - 1
    right = _arc_angles(field, c, R, -q, q)
    left = _arc_angles(field, c, R, 3 * q, 5 * q)
    ns = max(len(right), len(left)) - 1
    right = _arc_angles(field, c, R, -q, q, n=ns)
    left = _arc_angles(field, c, R, 3 * q, 5 * q, n=ns)
    top = _arc_angles(field, c, R, q, 3 * q, n=nb)
    arcs = [bottom, right, top, left]
    # the sides of the square, facing the arcs, in the same direction as the arcs
    sides = [(inner[0], inner[1], nb), (inner[1], inner[2], ns), (inner[2], inner[3], nb),
             (inner[3], inner[0], ns)]
    B = [_Arc(c, R, 0, 1).points(t) for t in arcs]
    T = [_line_nodes(field, a, b, m) for a, b, m in sides]
    size = lambda nr: (2 * nb + 2 * ns) * (nr + 1) + (nb + 1) * (ns + 1)   # noqa: E731
    cause = _grading_cause(what, n, refine)
    limit = lambda nr: _node_limit(cause, size(nr))                       # noqa: E731
    nr = max(_ruled_count(field, Bk, Tk, limit) for Bk, Tk in zip(B, T))
    _node_limit(cause, size(nr))
    blocks = [_ruled(field, Bk, Tk, nr) for Bk, Tk in zip(B, T)]
    blocks.append(_tfi(T[0], T[1], T[2][::-1], T[3][::-1]))
    mesh = _assemble([_rotate(b.reshape(-1, 2), c, rot).reshape(b.shape) for b in blocks],
                     R, element, f"{what}: n={n}")
    d = mesh.nodes - c
    r = np.hypot(d[:, 0], d[:, 1])
    on = np.abs(r - R) <= 1e-9 * R
    mesh.nodes[on] = c + R * d[on] / r[on, None]
    ang = np.mod(np.arctan2(d[:, 1], d[:, 0]) - tp, 2 * math.pi)
    return _second_order(_groups(mesh, {"arc": on}, {"arc": ang}), order, [(c, R, "arc")])


def circular_segment(centre, radius: float, height: float, n: int = 32, side: str = "lower",
                     refine=None, element: str = "quad") -> Mesh:
    """Mesh of the part of the disk (``centre``, ``radius``) cut off by a chord at
    ``height`` (0 < height < 2 radius) from the arc's extreme point: for ``side="lower"``
    the part below the line ``y = centre_y - radius + height``, with a flat top; ``side``
    ``"upper"``, ``"left"`` or ``"right"`` turns it (the flat side faces the centre).
    About ``n`` cells along the arc, graded towards ``refine``'s point (default the
    arc's extreme point, the lowest one for ``"lower"``, which is then a node).

    Node and edge groups: ``arc`` (ordered counter-clockwise along the arc), ``flat``
    (the chord; also named ``top`` for a lower segment, ``bottom`` upper, ``right``
    left, ``left`` right), and node group ``corners`` (the two ends of the chord, the
    first one the end of the arc).
    """
    return _segment_mesh("circular_segment", centre, radius, height, n, side, refine,
                         element)


def half_disk(centre, radius: float, n: int = 32, side: str = "lower", refine=None,
              element: str = "quad") -> Mesh:
    """Mesh of half the disk (``centre``, ``radius``): for ``side="lower"`` (a roller
    with a flat top to load) the half below ``y = centre_y``; ``"upper"``, ``"left"``,
    ``"right"`` the other halves. :func:`circular_segment` with ``height = radius``:
    about ``n`` cells along the arc, ``refine``, groups ``arc``, ``flat`` (and ``top``
    for the lower half), ``corners``."""
    R = _positive("half_disk: radius", radius)
    return _segment_mesh("half_disk", centre, R, R, n, side, refine, element)


def _segment_mesh(what, centre, radius, height, n, side, refine, element) -> Mesh:
    c = _point(f"{what}: centre", centre)
    R = _positive(f"{what}: radius", radius)
    _resolvable(what, c, R)
    H = _positive(f"{what}: height", height)
    if not H < 2 * R:
        raise ModelError(f"{what}: height must be < 2 radius ({2 * R:g}), got {H:g} (a full "
                         "disk is fem.disk)")
    n = _count(f"{what}: n", n, 3)
    if side not in HALF_DISK_SIDES:
        raise ModelError(f"{what}: side must be one of {', '.join(HALF_DISK_SIDES)}, got "
                         f"{side!r}")
    refine = _refine(refine, what)
    element, order = _element(element, what)
    rot = _SIDE_ANGLE[side]
    yc = -R + H                                       # the chord, relative to the centre
    half = math.asin(max(-1.0, min(1.0, yc / R)))
    t0, t1 = math.pi - half, 2 * math.pi + half        # the arc, counter-clockwise
    span = t1 - t0
    h = R * span / n
    _node_limit(f"{what}: n={n}", (n + 1) * (n / 3 + 1) * 3)
    if refine is None or refine.point is None:
        tp = 1.5 * math.pi
    else:
        _on_arc(what, refine.point, c, R)
        p_local = _rotate(np.asarray([refine.point], float), c, -rot)[0]
        tp = math.atan2(p_local[1] - c[1], p_local[0] - c[0]) % (2 * math.pi)
        if tp < 0.5 * math.pi:
            tp += 2 * math.pi
        if not t0 - 1e-9 <= tp <= t1 + 1e-9:
            raise ModelError(f"{what}: the refine point ({refine.point[0]:g}, "
                             f"{refine.point[1]:g}) is on the circle but not on the arc "
                             "of the segment")
        tp = min(max(tp, t0), t1)
    p = c + R * np.array([math.cos(tp), math.sin(tp)])
    field = _Field(h, refine, p, what, R)
    ta, tb = t0 + span / 4, t1 - span / 4              # ends of the bottom block's arc
    A, Bp = (c + R * np.array([math.cos(t), math.sin(t)]) for t in (ta, tb))
    w = R * math.cos(half)                             # half the chord
    M = c + np.array([0.0, min(yc, 0.0)])              # inner corners: half-way to M
    Pa, Pb = A + 0.5 * (M - A), Bp + 0.5 * (M - Bp)
    Qa, Qb = c + np.array([-0.5 * w, yc]), c + np.array([0.5 * w, yc])
    EL, ER = c + np.array([-w, yc]), c + np.array([w, yc])
    bottom = _arc_angles(field, c, R, ta, tb, tp=tp if ta < tp < tb else None)
    left = _arc_angles(field, c, R, t0, ta, tp=tp if t0 < tp < ta else None)
    right = _arc_angles(field, c, R, tb, t1, tp=tp if tb < tp < t1 else None)
    nb = len(bottom) - 1
    ns = max(len(left), len(right)) - 1
    if len(left) - 1 != ns:
        left = _arc_angles(field, c, R, t0, ta, n=ns)
    if len(right) - 1 != ns:
        right = _arc_angles(field, c, R, tb, t1, n=ns)
    circle = _Arc(c, R, 0, 1)
    Bl, Bb, Br = circle.points(left), circle.points(bottom), circle.points(right)
    Bl[0], Br[-1] = EL, ER                             # the chord ends exactly on the chord
    Tl = _line_nodes(field, Qa, Pa, ns)
    Tb = _line_nodes(field, Pa, Pb, nb)
    Tr = _line_nodes(field, Pb, Qb, ns)
    size = lambda nr: (nb + 2 * ns) * (nr + 1) + (nb + 1) * (ns + 1)      # noqa: E731
    cause = _grading_cause(what, n, refine)
    limit = lambda nr: _node_limit(cause, size(nr))                       # noqa: E731
    nr = max(_ruled_count(field, Bk, Tk, limit)
             for Bk, Tk in ((Bl, Tl), (Bb, Tb), (Br, Tr)))
    _node_limit(cause, size(nr))
    top = _line_nodes(field, Qa, Qb, nb)
    blocks = [_ruled(field, Bl, Tl, nr), _ruled(field, Bb, Tb, nr), _ruled(field, Br, Tr, nr),
              _tfi(Tb, Tr, top, Tl[::-1])]
    mesh = _assemble(blocks, R, element, f"{what}: n={n}")
    X = mesh.nodes
    d = X - c
    r = np.hypot(d[:, 0], d[:, 1])
    arc = (np.abs(r - R) <= 1e-9 * R) & (d[:, 1] <= yc + 1e-9 * R)
    flat = np.abs(d[:, 1] - yc) <= 1e-9 * R
    X[arc] = c + R * d[arc] / r[arc, None]
    X[flat, 1] = c[1] + yc
    ang = np.mod(np.arctan2(d[:, 1], d[:, 0]) - 0.5 * math.pi, 2 * math.pi)
    mesh.nodes = _rotate(X, c, rot)
    corners = arc & flat
    groups = {"arc": arc, "flat": flat, HALF_DISK_SIDES[side]: flat, "corners": corners}
    keys = {"arc": ang, "flat": -d[:, 0], HALF_DISK_SIDES[side]: -d[:, 0],
            "corners": -d[:, 0]}
    return _second_order(_groups(mesh, groups, keys), order, [(c, R, "arc")])


def ring_sector(centre, r_inner: float, r_outer: float, angle_from: float = 0.0,
                angle_to: float = 360.0, n: int = 32, n_wall: int | None = None,
                refine=None, element: str = "quad") -> Mesh:
    """Mesh of the ring sector ``r_inner <= |x - centre| <= r_outer``, polar angle from
    ``angle_from`` to ``angle_to`` (degrees, counter-clockwise, ``0 < angle_to -
    angle_from <= 360``; 360 is a whole ring): a pipe wall, a culvert segment. About
    ``n`` cells along the outer arc; ``n_wall`` cells through the wall (default: the
    wall thickness over the cell size along the outer arc, at least 1; with ``refine``
    at least this many). ``refine``'s point is on the outer or the inner arc (default
    the middle of the outer arc); the wall is graded from that arc.

    Node and edge groups ``outer``, ``inner`` (ordered by angle), and, unless the ring is
    whole, ``start`` (the radial side at ``angle_from``) and ``end`` (at ``angle_to``),
    ordered from the inner arc outwards.
    """
    what = "ring_sector"
    c = _point(f"{what}: centre", centre)
    ri = _positive(f"{what}: r_inner", r_inner)
    ro = _positive(f"{what}: r_outer", r_outer)
    if not ri < ro:
        raise ModelError(f"{what}: r_inner must be < r_outer, got r_inner={ri:g}, "
                         f"r_outer={ro:g}")
    _resolvable(what, c, ro - ri, "wall thickness")
    a0 = _real(f"{what}: angle_from", angle_from)
    a1 = _real(f"{what}: angle_to", angle_to)
    if not 0 < a1 - a0 <= 360 + 1e-9:
        raise ModelError(f"{what}: need angle_from < angle_to <= angle_from + 360 (degrees),"
                         f" got angle_from={a0:g}, angle_to={a1:g}")
    full = abs(a1 - a0 - 360) <= 1e-9
    n = _count(f"{what}: n", n, 3 if full else 1)
    if n_wall is not None:
        n_wall = _count(f"{what}: n_wall", n_wall, 1)
    refine = _refine(refine, what)
    element, order = _element(element, what)
    t0, t1 = math.radians(a0), math.radians(a1)
    if full:
        t1 = t0 + 2 * math.pi
    h = ro * (t1 - t0) / n
    across = n_wall or (ro - ri) / h             # square elements through the wall
    if n_wall is not None and n_wall > n:
        cause = f"{what}: n_wall={n_wall}"
    elif n_wall is None and across > n:
        cause = (f"{what}: n={n} with a wall {ro - ri:g} thick (about {across:,.0f} square "
                 f"elements through it at the arc's spacing {h:.3g}; give n_wall)")
    else:
        cause = f"{what}: n={n}"
    _node_limit(cause, (n + 1) * (across + 1))
    if refine is None or refine.point is None:
        rp, tp = ro, 0.5 * (t0 + t1)
    else:
        pnt = np.asarray(refine.point, float)
        dist = float(np.hypot(*(pnt - c)))
        rp = ro if abs(dist - ro) <= abs(dist - ri) else ri
        tp = _on_arc(what, pnt, c, rp)
        tp = t0 + (tp - t0) % (2 * math.pi)
        if tp > t1 + 1e-9:
            raise ModelError(f"{what}: the refine point ({pnt[0]:g}, {pnt[1]:g}) is on the "
                             "circle but outside the sector's angles")
        tp = min(tp, t1)
    p = c + rp * np.array([math.cos(tp), math.sin(tp)])
    field = _Field(h, refine, p, what, ro)
    if full:                     # start the ring at the point: a node, fine at both ends
        t0, t1 = tp, tp + 2 * math.pi
        angles = _arc_angles(field, c, rp, t0, t1)
    else:
        angles = _arc_angles(field, c, rp, t0, t1, tp=tp)
    other = ri if rp == ro else ro
    circle = _Arc(c, 1.0, 0, 1)
    Bp = c + rp * (circle.points(angles) - c)
    Bo = c + other * (circle.points(angles) - c)
    def at_most(nr_seen: int) -> None:        # a sample's count bounds the nodes below
        _node_limit(cause_of(nr_seen), len(angles) * (max(nr_seen, n_wall or 0) + 1))

    def cause_of(nr: int) -> str:
        if refine is not None and len(angles) > max(n + 1, nr + 1):
            return (f"{what}: refine (size={refine.size:g}, growth={refine.growth:g}) "
                    f"with {len(angles):,} nodes along the arc")
        if nr + 1 > len(angles):
            return (f"{what}: n_wall={n_wall}" if n_wall is not None and nr == n_wall else
                    f"{what}: refine (size={refine.size:g}) with {nr + 1:,} nodes through "
                    "the wall" if refine is not None else f"{what}: n={n}")
        return f"{what}: n={n}"

    nr = _ruled_count(field, Bp, Bo, limit=at_most)
    if n_wall is not None and (refine is None or n_wall > nr):
        nr = n_wall
    _node_limit(cause_of(nr), len(angles) * (nr + 1))
    block = _ruled(field, Bp, Bo, nr)
    mesh = _assemble([block], ro, element, f"{what}: n={n}")
    d = mesh.nodes - c
    r = np.hypot(d[:, 0], d[:, 1])
    outer = np.abs(r - ro) <= 1e-9 * ro
    inner = np.abs(r - ri) <= 1e-9 * ro
    mesh.nodes[outer] = c + ro * d[outer] / r[outer, None]
    mesh.nodes[inner] = c + ri * d[inner] / r[inner, None]
    ang = np.mod(np.arctan2(d[:, 1], d[:, 0]) - t0 + 1e-12, 2 * math.pi)
    groups = {"outer": outer, "inner": inner}
    keys = {"outer": ang, "inner": ang}
    if not full:
        e0 = c + np.array([math.cos(t0), math.sin(t0)])
        e1 = c + np.array([math.cos(t1), math.sin(t1)])
        for name, e in (("start", e0), ("end", e1)):
            u = e - c
            groups[name] = np.abs(d[:, 0] * u[1] - d[:, 1] * u[0]) <= 1e-9 * ro
            groups[name] &= d @ u > 0
            keys[name] = r
    return _second_order(_groups(mesh, groups, keys), order,
                         [(c, ro, "outer"), (c, ri, "inner")])
