"""The external reactions of a solved contact state (issue 14): per support group and per
rigid base, their resultant, and the global balance against the applied loads.

Two kinds of reaction hold a model: the supports (``Model.supports``, reactions
``r = K u − f − contact`` on their DOFs: :mod:`contactlcp.fem.reactions`) and the rigid
bases of interfaces without side B, whose force on the structure is the contact force
``x_n n + x_t t`` of each pair (method.md §2), acting at its side-A node. Forces between
two bodies are internal and are no reactions.

The global check: loads + reactions = 0 in x, y and moment about the origin, each
relative to ``Σ|f| + Σ|reactions|`` (the moment to that times the model size). The pairs
between bodies across an initial gap ``g0`` form a couple ``g0 x_t`` that node-to-node
contact leaves in the balance (the ``gap couple`` check): it is counted, so that the
residual is round-off.

Each held DOF is reported once: a DOF two supports hold (a corner node of two support
groups, e.g. a soil block's bottom ``uv`` and its side ``u``) belongs to the first
support that holds it (:func:`contactlcp.fem.reactions.support_groups`), so the groups
add up to the total. The records say how many of a group's nodes an earlier group
shares (``shared``) and how many DOFs it reports (``dofs``).

Round-off is zero where it is reported: a reaction, load or couple within
:data:`ROUND_OFF` of the scale ``Σ|f| + Σ|reactions|`` (a moment: times the model size)
is 0, not ``-5.4e-8`` N on a model loaded by 3.5e6 N. The residual and the equilibrium
check are computed from the values as they are.
"""

from __future__ import annotations

import numpy as np

from contactlcp.contact.recovery import _pair_force_vector
from contactlcp.fem.reactions import group_reaction, point_of_action, support_groups
from contactlcp.fem.solve import resultant

__all__ = ["reactions", "short_name", "SUPPORT", "RIGID_BASE", "ROUND_OFF", "SHARED_RULE"]

#: the kinds of a reaction group
SUPPORT, RIGID_BASE = "support", "rigid base"
#: a reported reaction within this fraction of the scale is round-off, written as 0
ROUND_OFF = 1e-12
#: how a node two groups share is counted, in the words the outputs use
SHARED_RULE = ("a DOF that two supports hold (a node shared by two support groups, e.g. "
               "a corner) is counted once, in the first support that holds it")

_KEYS = ("Rx", "Ry", "M", "M_origin")


def _rigid(pairs) -> np.ndarray:
    bn, _ = pairs.b_side()
    return np.all(bn < 0, axis=1)


def short_name(rec: dict, index: int) -> str:
    """A group of ``rec["groups"]`` in few words: ``supports[1]`` (its field path: the
    supports come first, in the model's order) or ``rigid base 'base'``."""
    g = rec["groups"][index]
    return f"supports[{index}]" if g["kind"] == SUPPORT else f"rigid base {g['name']!r}"


def reactions(result) -> dict | None:
    """The reactions of ``result`` (None without a displacement field):

    ``groups``: one record per support (``kind`` "support", ``name`` its label, e.g.
    ``supports[0] (nodes 'bottom' of body 'base', uv)``) and per interface on a rigid base
    (``kind`` "rigid base", ``name`` the interface), each with ``body``, ``nodes``,
    ``Rx``, ``Ry``, ``M`` (nodal moment reactions, frames; 0 otherwise), ``M_origin``
    (about the origin), ``x``, ``y`` (the point of action nearest the group's nodes; None
    for a couple) and ``rotational`` (whether it holds rotations);
    ``dofs`` (the held DOFs whose reactions it reports, each DOF in one group only;
    None for a rigid base), ``shared`` (how many of its nodes an earlier group has too)
    and ``shared_with`` (the indices of those groups in ``groups``: :func:`short_name`);
    ``resultant``: the same for all of them (``x``, ``y`` nearest the mean of every
    reaction node; ``nodes`` the distinct nodes, ``dofs`` the held DOFs);
    ``supports``: ``Rx``, ``Ry``, ``M``, ``M_origin`` of the supports alone;
    ``loads``: ``Fx``, ``Fy``, ``M_origin`` of the applied loads;
    ``gap_couple``: ``M_origin``, the couple ``g0 x_t`` of the pairs between bodies across
    an initial gap (0 for touching sides): loads + resultant + gap couple = 0;
    ``balance``: ``Fx``, ``Fy``, ``M_origin`` of loads + resultant + gap couple as
    reported (the sum of those rows: 0 in equilibrium);
    ``residual``: ``Fx``, ``Fy``, ``M_origin`` of loads + reactions (+ the gap couple),
    from the values as they are;
    ``equilibrium``: the largest relative residual; ``kinds``: the kinds present. Values
    within :data:`ROUND_OFF` of the scale are 0."""
    sol = result.solution
    if sol is None:
        return None
    system = sol.system
    dm = system.dofs
    coords = dm.coords
    f = system.f
    scale = float(np.abs(f).sum() + np.abs(sol.reactions).sum())
    size = float(np.ptp(coords, axis=0).max()) if len(coords) > 1 else 1.0
    groups, ref_nodes = [], []
    for g in support_groups(system):
        rec = group_reaction(dm, sol.reactions, g.dofs)
        groups.append({"name": g.label, "kind": SUPPORT, "body": g.body,
                       "nodes": int(len(g.nodes)), **rec, "rotational": g.rotational,
                       "dofs": int(len(g.dofs)), "_nodes": g.nodes})
    pairs, table = result.pairs, result.table
    contact = np.zeros(dm.n_dofs)
    gap_moment = 0.0
    if table is not None and pairs.m:
        rigid = _rigid(pairs)
        contact = _pair_force_vector(pairs, dm, table.x_n, table.x_t, np.ones(pairs.m, bool))
        if (~rigid).any():       # between bodies the forces cancel, but for the gap couple
            gap_moment = float(resultant(dm, _pair_force_vector(
                pairs, dm, table.x_n, table.x_t, ~rigid))[2])
        for k, name in enumerate(pairs.names):
            sel = rigid & (pairs.interface == k)
            if not sel.any():
                continue
            v = _pair_force_vector(pairs, dm, table.x_n, table.x_t, sel)
            scale += float(np.abs(v).sum())
            rx, ry, mo = resultant(dm, v)
            nodes = np.unique(pairs.node_a[sel])
            groups.append({"name": name, "kind": RIGID_BASE,
                           "body": dm.owner(int(nodes[0]))[0], "nodes": int(len(nodes)),
                           "Rx": float(rx), "Ry": float(ry), "M": 0.0, "M_origin": float(mo),
                           "rotational": False, "dofs": None, "_nodes": nodes})
    scale = max(scale, 1e-300)
    floor = {"Rx": ROUND_OFF * scale, "Ry": ROUND_OFF * scale,
             "M": ROUND_OFF * scale * size, "M_origin": ROUND_OFF * scale * size}

    def reported(values: dict, keys=_KEYS, like=None) -> dict:
        like = like or dict(zip(keys, keys))
        return {k: (0.0 if abs(values[k]) <= floor[like[k]] else float(values[k]))
                for k in keys}

    seen = np.zeros(dm.n_nodes, bool)
    owner = np.full(dm.n_nodes, -1)
    for i, g in enumerate(groups):
        nodes = g.pop("_nodes")
        ref_nodes.append(nodes)
        earlier = nodes[seen[nodes]]
        g["shared"] = int(earlier.size)
        g["shared_with"] = sorted(set(owner[earlier].tolist()))
        owner[nodes[~seen[nodes]]] = i
        seen[nodes] = True
        g.update(reported(g))
        p = point_of_action(np.array([g["Rx"], g["Ry"]]), g["M_origin"],
                            coords[nodes].mean(axis=0), scale)
        g["x"], g["y"] = (None, None) if p is None else (float(p[0]), float(p[1]))
    total = reported({k: float(sum(g[k] for g in groups)) for k in _KEYS})
    supports = reported({k: float(sum(g[k] for g in groups if g["kind"] == SUPPORT))
                         for k in _KEYS})
    all_nodes = np.unique(np.concatenate(ref_nodes)) if ref_nodes else np.zeros(0, int)
    total["nodes"] = int(all_nodes.size)
    total["dofs"] = int(sum(g["dofs"] for g in groups if g["dofs"] is not None))
    ref = coords[all_nodes].mean(axis=0) if all_nodes.size else np.zeros(2)
    p = point_of_action(np.array([total["Rx"], total["Ry"]]), total["M_origin"], ref, scale)
    total["x"], total["y"] = (None, None) if p is None else (float(p[0]), float(p[1]))
    fx, fy, fm = resultant(dm, f)
    # loads + support reactions + every contact force: the rigid bases' are reactions,
    # those between bodies cancel but for the gap couple
    rx, ry, rm = resultant(dm, f + sol.reactions + contact)
    residual = {"Fx": float(rx), "Fy": float(ry), "M_origin": float(rm)}
    equilibrium = max(abs(rx) / scale, abs(ry) / scale, abs(rm) / (scale * max(size, 1e-300)))
    loads = reported({"Fx": fx, "Fy": fy, "M_origin": fm}, ("Fx", "Fy", "M_origin"),
                     {"Fx": "Rx", "Fy": "Ry", "M_origin": "M_origin"})
    gap = reported({"M_origin": gap_moment}, ("M_origin",))
    balance = reported({"Fx": loads["Fx"] + total["Rx"], "Fy": loads["Fy"] + total["Ry"],
                        "M_origin": loads["M_origin"] + total["M_origin"] + gap["M_origin"]},
                       ("Fx", "Fy", "M_origin"), {"Fx": "Rx", "Fy": "Ry", "M_origin": "M_origin"})
    return {"groups": groups, "resultant": total, "supports": supports,
            "loads": loads, "gap_couple": gap, "balance": balance,
            "residual": residual, "equilibrium": float(equilibrium),
            "kinds": sorted({g["kind"] for g in groups})}
