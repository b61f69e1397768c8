"""A ray of the LCP read as a motion of the structure: which bodies move how (a rigid
motion fitted to each body's displacement along the ray), which pairs open or slide
along it, and what each moving body does relative to its contacts (:class:`Motion`):
it lifts off, tips about the edge of its contact, rocks, slides or rotates.

The reading is numbers (:class:`BodyMotion`: a kind, a direction, a point); the words
for it are made once, by :func:`motion_words`.

The ray is one free motion among many (a body pulled off its base may leave it along a
ray that keeps one corner in touch, a column at the load that lifts it may slide
sideways along a ray: its pairs carry nothing). A body whose loads pull it away from
every one of its contacts (the resultant ``F`` of its loads, just beyond the state of
the ray when a load rate is given, has ``F · n > f |F · t|`` at each of its pairs, ``n``
into the body; for a flat contact ``F · n > 0``), with no support or joint in that
direction, lifts off: nothing holds it against the pull, whatever the ray's own corner.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field

import numpy as np

from contactlcp.contact.formulation import ContactLCP
from contactlcp.contact.interface import FRICTIONLESS, TRESCA
from contactlcp.contact.stiffness import BasicSystem
from contactlcp.fem import rigid_fit

__all__ = ["Mechanism", "mechanism", "Motion", "BodyMotion", "motion_words", "pairs_words"]


class Motion(enum.IntEnum):
    """What a moving body does along a mechanism, relative to what it touches."""

    #: every pair of the body opens: it leaves its contacts
    LIFTS_OFF = 1
    #: it turns about a pair that stays in touch at the end of its contact
    TIPS = 2
    #: it turns about a pair that stays in touch inside its contact
    ROCKS = 3
    #: it moves along its contact, the pairs in touch sliding
    SLIDES = 4
    #: it turns about a point away from its contacts (a twist: its pairs slide)
    ROTATES = 5
    #: a rigid motion with no contact of its own to read it against
    MOVES = 6
    #: no rigid motion: it deforms without bound
    DEFORMS = 7


@dataclass(frozen=True)
class BodyMotion:
    """The reading of one moving body: ``kind``; ``direction`` the unit vector of its
    translation relative to its contacts (LIFTS_OFF: the way it leaves them; SLIDES,
    MOVES: the way it moves); ``point`` what it turns about (TIPS, ROCKS: the pair that
    stays in touch; ROTATES: the centre of rotation); ``turn`` +1 counter-clockwise, −1
    clockwise, 0 none; ``opening`` and ``sliding`` its pairs that open and slide."""

    kind: Motion
    direction: tuple[float, float] = (0.0, 0.0)
    point: tuple[float, float] | None = None
    turn: int = 0
    opening: tuple[int, ...] = ()
    sliding: tuple[int, ...] = ()


@dataclass
class Mechanism:
    """The free motion along an LCP ray: per body, a rigid motion ``(ux, uy, rotation)``
    about the body's centre (for a body that lifts off, its translation away from its
    contacts), the pairs that open or slip along it (``pairs``; ``opening`` and
    ``sliding`` apart), and each moving body's reading (``motions``,
    :class:`BodyMotion`). ``description`` is :func:`motion_words` of every moving body."""

    bodies: dict[str, tuple[float, float, float]]
    moving: list[str]
    pairs: np.ndarray
    description: str
    motions: dict[str, BodyMotion] = field(default_factory=dict)
    opening: np.ndarray = field(default_factory=lambda: np.zeros(0, int))
    sliding: np.ndarray = field(default_factory=lambda: np.zeros(0, int))


def _axes(v) -> str:
    """``+x``, ``-y``, ``+x and -y``: the components of ``v`` above 5 % of its largest."""
    big = max(abs(v[0]), abs(v[1]))
    return " and ".join(f"{'+' if c > 0 else '-'}{ax}" for c, ax in zip(v, "xy")
                        if abs(c) > 0.05 * big)


def _at(p) -> str:
    return f"({p[0]:.4g}, {p[1]:.4g})"


def motion_words(name: str, bm: BodyMotion) -> str:
    """The sentence for one body: ``body 'column' lifts off (moves along +y): nothing
    holds it against the pull``, ``body 'upper' tips about its edge at (2, 0): nothing
    holds it against the overturning moment``, ``body 'wall' slides along -x``, ``body
    'wheel' rotates about (0, 0.5), clockwise``."""
    who = f"body {name!r}"
    k = bm.kind
    if k == Motion.LIFTS_OFF:
        return f"{who} lifts off (moves along {_axes(bm.direction)}): nothing holds it against the pull"
    if k == Motion.TIPS:
        return (f"{who} tips about its edge at {_at(bm.point)}: nothing holds it against the "
                "overturning moment")
    if k == Motion.ROCKS:
        return f"{who} rocks about {_at(bm.point)}"
    if k == Motion.SLIDES:
        return f"{who} slides along {_axes(bm.direction)}"
    if k == Motion.ROTATES:
        sense = "counter-clockwise" if bm.turn > 0 else "clockwise"
        return f"{who} rotates about {_at(bm.point)}, {sense}"
    if k == Motion.MOVES:
        what = [f"slides along {_axes(bm.direction)}"] if any(bm.direction) else []
        if bm.turn:
            what.append("rotates " + ("counter-clockwise" if bm.turn > 0 else "clockwise"))
        return f"{who} " + " and ".join(what)
    return f"{who} deforms without bound"


def mechanism(basic: BasicSystem, lcp: ContactLCP, ray_z: np.ndarray,
              rate: np.ndarray | None = None) -> Mechanism:
    """Read a ray of the LCP as a motion of the structure. The loads are those of
    ``basic`` (``basic.system.f``); ``rate`` (a load vector, optional) the rate at which
    they grow at the ray (a stage's): a body whose loads are just balanced there (a
    column at the load that lifts it) is judged by the loads just beyond."""
    pairs = basic.pairs
    system = basic.system
    dofmap = system.dofs
    m, mt = lcp.m, lcp.mt
    d = np.concatenate([ray_z[:m], ray_z[m:m + mt] - ray_z[m + mt:]])  # a direction: no g0
    u, _ = basic.response(d, load=False)
    nd = dofmap.node_dofs
    motions, amplitude, centres = {}, {}, {}
    coords = dofmap.coords
    size = float(np.ptp(coords, axis=0).max()) if len(coords) else 1.0
    for b in system.model.bodies:
        nodes = dofmap.nodes(b.name)
        U = np.column_stack([u[nd[nodes, 0]], u[nd[nodes, 1]]])   # the body along the ray
        a, bb, theta, centre = rigid_fit(coords[nodes], U)
        motions[b.name] = (a, bb, theta)
        centres[b.name] = centre
        amplitude[b.name] = max(abs(a), abs(bb), abs(theta) * size)
    big = max(amplitude.values()) if amplitude else 0.0
    # a ray whose dislocations cancel (z_t⁺ = z_t⁻ on a pair: d = 0) moves nothing; its
    # "motion" is round-off, to be measured against the ray itself, not against the
    # largest of those round-off amplitudes
    if big <= 1e-6 * float(np.abs(ray_z).max(initial=0.0)):
        big = np.inf
    moving = [n for n, a in amplitude.items() if a > 1e-6 * big]
    scale = max(np.abs(ray_z).max(initial=0.0), 1e-300)
    opens = np.abs(ray_z[:m]) > 1e-9 * scale
    slides = np.zeros(m, bool)
    tan = pairs.tangential
    slides[tan] = np.abs(ray_z[m:m + mt] - ray_z[m + mt:]) > 1e-9 * scale
    # a frictionless pair in touch slides with any tangential motion (it has no slip
    # variable): read it from the displacements
    rel = _relative(u, nd, pairs)
    smooth = np.flatnonzero((pairs.kind == FRICTIONLESS) & ~opens)
    move_at = np.abs(np.einsum("ij,ij->i", rel[smooth], pairs.tangent[smooth]))
    slides[smooth] = move_at > 1e-6 * max(np.abs(rel).max(initial=0.0), 1e-300)
    slides &= ~opens
    readings, bodies = {}, dict(motions)
    for name in moving:
        reading = _reading(name, basic, motions, centres, amplitude, moving, opens, slides,
                           rate)
        readings[name] = reading
        if reading.kind == Motion.LIFTS_OFF and reading.turn == 0 and reading.opening:
            mine = np.array(reading.opening)
            if not np.all(opens[mine]):           # the pull, not the ray's own corner
                opens[mine], slides[mine] = True, False
                amp = amplitude[name]
                bodies[name] = (amp * reading.direction[0], amp * reading.direction[1], 0.0)
    words = [motion_words(name, readings[name]) for name in moving]
    opening, sliding = np.flatnonzero(opens), np.flatnonzero(slides)
    involved = np.flatnonzero(opens | slides)
    desc = "; ".join(words) if words else "no body moves (a degenerate ray)"
    return Mechanism(bodies, moving, involved, desc, readings, opening, sliding)


def _relative(u: np.ndarray, nd: np.ndarray, pairs) -> np.ndarray:
    """``(m, 2)``: the displacement of side A of every pair relative to its side B."""
    ua = np.column_stack([u[nd[pairs.node_a, 0]], u[nd[pairs.node_a, 1]]])
    bn, bw = pairs.b_side()
    safe = np.maximum(bn, 0)
    w = np.where(bn >= 0, bw, 0.0)
    ub = np.stack([np.sum(w * u[nd[safe, c]], axis=1) for c in (0, 1)], axis=1)
    return ua - ub


def _pairs_of(nodes: np.ndarray, pairs):
    """The pairs of a body (its nodes ``nodes``): a mask, the sign of each pair's
    normal into the body (+1 on side A, −1 on side B), and the node of the other side
    of each pair (−1: a rigid base)."""
    on_a = np.isin(pairs.node_a, nodes)
    bn, bw = pairs.b_side()
    on_b = (np.isin(bn, nodes) & (bw > 0)).any(axis=1) & ~on_a
    other = np.where(on_a, bn[:, 0], pairs.node_a)
    return on_a | on_b, np.where(on_a, 1.0, -1.0), other


def _at_origin(motion, centre):
    """A rigid motion ``(a, b, θ)`` about ``centre`` as ``(u₀, v₀, θ)``: the motion of
    the point at the origin, ``u = u₀ − θ y``, ``v = v₀ + θ x``."""
    a, b, th = motion
    return np.array([a + th * centre[1], b - th * centre[0], th])


def _reading(name, basic, motions, centres, amplitude, moving, opens, slides, rate):
    """The :class:`BodyMotion` of the moving body ``name``."""
    pairs, system = basic.pairs, basic.system
    dofmap = system.dofs
    nodes = dofmap.nodes(name)
    mine, sign, other = _pairs_of(nodes, pairs)
    idx = np.flatnonzero(mine)
    own = _at_origin(motions[name], centres[name])
    extent = dofmap.coords[nodes]
    L = float(np.ptp(extent, axis=0).max()) if len(nodes) > 1 else 1.0
    L = L if L > 0 else 1.0
    if not idx.size:                                   # nothing of its own to read against
        return _moves(own, centres[name], amplitude[name], L)
    lift = _pulled_off(name, basic, idx, sign[idx], rate)
    if lift is not None:
        return BodyMotion(Motion.LIFTS_OFF, lift, opening=tuple(int(i) for i in idx))
    # relative to what it touches: one other body (or the rigid base) is subtracted
    owners = {int(dofmap.owner_body[o]) if o >= 0 else -1 for o in other[idx]}
    rel = own
    if len(owners) == 1:
        (o,) = owners
        if o >= 0:
            oname = dofmap.body_names[o]
            if oname in moving:
                rel = own - _at_origin(motions[oname], centres[oname])
    at_pairs = pairs.coords[idx]
    vel = np.column_stack([rel[0] - rel[2] * at_pairs[:, 1], rel[1] + rel[2] * at_pairs[:, 0]])
    amp = max(float(np.abs(vel).max()), abs(rel[2]) * L)
    if not amp > 1e-6 * amplitude[name]:                # it moves with what it touches
        return _moves(own, centres[name], amplitude[name], L)
    turning = abs(rel[2]) * L > 0.05 * amp
    turn = int(np.sign(rel[2])) if turning else 0
    opening = tuple(int(i) for i in idx[opens[idx]])
    sliding = tuple(int(i) for i in idx[slides[idx]])
    touching = idx[~opens[idx]]
    mean = vel.mean(axis=0)
    if not touching.size:
        return BodyMotion(Motion.LIFTS_OFF, _unit(mean), turn=turn, opening=opening)
    if not turning:
        return BodyMotion(Motion.SLIDES, _unit(mean), opening=opening, sliding=sliding)
    centre = np.array([-rel[1] / rel[2], rel[0] / rel[2]])
    dist = np.hypot(*(pairs.coords[touching] - centre).T)
    j = int(touching[np.argmin(dist)])
    if dist.min() <= 0.02 * L:
        kind = Motion.TIPS if _at_end(j, idx, pairs, L) else Motion.ROCKS
        return BodyMotion(kind, point=tuple(float(c) for c in pairs.coords[j]), turn=turn,
                          opening=opening, sliding=sliding)
    # (a centre on an axis is computed to round-off of the body's size: 1e-17 is 0)
    centre[np.abs(centre) <= 1e-9 * L] = 0.0
    return BodyMotion(Motion.ROTATES, point=(float(centre[0]), float(centre[1])), turn=turn,
                      opening=opening, sliding=sliding)


def _moves(own, centre, amplitude, L) -> BodyMotion:
    """A rigid motion read as it is (about the body's centre)."""
    u0, v0, th = own
    a, b = u0 - th * centre[1], v0 + th * centre[0]
    amp = max(abs(a), abs(b), abs(th) * L, 1e-300)
    if max(abs(a), abs(b)) <= 0.05 * amp and abs(th) * L <= 0.05 * amp:
        return BodyMotion(Motion.DEFORMS)
    direction = _unit((a, b)) if max(abs(a), abs(b)) > 0.05 * amp else (0.0, 0.0)
    turn = int(np.sign(th)) if abs(th) * L > 0.05 * amp else 0
    return BodyMotion(Motion.MOVES, direction, turn=turn)


def _unit(v) -> tuple[float, float]:
    n = float(np.hypot(v[0], v[1]))
    return (float(v[0]) / n, float(v[1]) / n) if n > 0 else (0.0, 0.0)


def _at_end(j: int, idx: np.ndarray, pairs, L: float) -> bool:
    """Pair ``j`` is at an end of the body's contact on its interface: every other pair
    of the body there lies on one side of it along its tangent."""
    same = idx[pairs.interface[idx] == pairs.interface[j]]
    s = (pairs.coords[same] - pairs.coords[j]) @ pairs.tangent[j]
    tol = 1e-6 * L
    return bool(s.min() >= -tol or s.max() <= tol)


def _pulled_off(name, basic, idx, sign, rate):
    """The unit vector along which the loads of body ``name`` pull it off every one of
    its pairs ``idx`` (their normals into it: ``sign`` × normal), or None: a resultant
    ``F`` (just beyond the ray's state, along ``rate``) with ``F · n > 0`` on a flat
    contact, ``F · n > f |F · t|`` at every pair otherwise; no support of the body and
    no joint may hold it in that direction."""
    system, pairs = basic.system, basic.pairs
    model, dofmap = system.model, system.dofs
    if any(name in (j.body_a, j.body_b) for j in getattr(model, "joints", ())):
        return None
    nodes = dofmap.nodes(name)
    nd = dofmap.node_dofs[nodes]
    F = np.array([system.f[nd[:, 0]].sum(), system.f[nd[:, 1]].sum()])
    if rate is not None:
        R = np.array([rate[nd[:, 0]].sum(), rate[nd[:, 1]].sum()])
        r = float(np.hypot(*R))
        if r > 0:
            F = F + 1e-6 * max(float(np.hypot(*F)), r) / r * R
    size = float(np.hypot(*F))
    if not size > 0:
        return None
    n = sign[:, None] * pairs.normal[idx]
    t = sign[:, None] * pairs.tangent[idx]
    mean = _unit(n.mean(axis=0))
    if np.all(n @ np.array(mean) > 0.999):             # a flat contact
        if not np.array(mean) @ F > 1e-8 * size:
            return None
    else:
        f = np.where(pairs.kind[idx] == FRICTIONLESS, 0.0, pairs.friction[idx])
        if np.any(pairs.kind[idx] == TRESCA) or not np.all(
                n @ F > f * np.abs(t @ F) + 1e-8 * size):
            return None
    fixed = np.zeros(dofmap.n_dofs, bool)
    fixed[system.fixed] = True
    for c in (0, 1):
        if abs(mean[c]) > 0.05 and np.any(fixed[nd[:, c]]):
            return None                                 # a support holds it that way
    return mean


def pairs_words(mech: Mechanism, pairs, shown: int = 6) -> str:
    """``pairs that open: pair 9 (…), pair 10 (…); pairs that slide: …`` (at most
    ``shown`` of each named), or ``pairs involved: none``."""
    parts = []
    for what, sel in (("open", mech.opening), ("slide", mech.sliding)):
        if sel.size:
            names = ", ".join(pairs.describe(int(i)) for i in sel[:shown])
            if sel.size > shown:
                names += f" and {sel.size - shown} more"
            parts.append(f"pairs that {what}: {names}")
    return "; ".join(parts) or "pairs involved: none"
