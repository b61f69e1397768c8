"""Result files of a contact analysis: ``contact.csv``, ``nodes.csv``, ``summary.json``,
``result.vtu`` (ParaView). The report figures are ``contactlcp.post.save_figures``.

Every writer takes a :class:`~contactlcp.analysis.ContactResult` and the model file's
``[units]`` table (``{"force": "N", "length": "m", "stress": "Pa"}``; missing names
default to N, m and Pa, or to force/length² when only those two are given). The units only
label the headers: the tool is unit-agnostic and writes the numbers as computed. Signs are
those of ``docs/method.md`` §2 (``x_n > 0`` compression, ``gap > 0`` open, ``slip`` and
``x_t`` along ``t = (n_y, -n_x)``); stresses are positive in tension. Floats are written
with ``repr`` (shortest text that reads back to the same number); a value that does not
exist (the rotation of a node without one, the stresses at a frame node) is an empty cell
in CSV, ``null`` in JSON and NaN in the VTU file.

Output folders (``--out``, :mod:`contactlcp.io.outputs`): :func:`prepare_output_dir`
checks (and creates) the folder before anything is computed (a folder that is not empty
and holds no manifest of an earlier run is refused); :func:`write_outputs` writes one
run's files into a temporary folder and moves them into place when complete, removing
only what the earlier run's manifest listed, and writes ``summary.json`` last, with
``"files"``: the names this run wrote. The files of a load history are
:mod:`contactlcp.io.history_results`.

Library code: nothing here prints; :func:`write_all` returns the paths it wrote.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np

from contactlcp import fem
from contactlcp.contact.reactions import reactions as reaction_groups
from contactlcp.contact.resultants import interface_resultants, stress_place
from contactlcp.contact.sanity import largest_displacement
from contactlcp.errors import ModelError
from contactlcp.io.units import label, units_of
# the output folder's file names and its management live in contactlcp.io.outputs; they
# are importable from here as well, where they were first
from contactlcp.io.outputs import (DEMO_FILES, FIGURE_FILES, HISTORY_FIGURE_FILES,  # noqa: F401
                                   HISTORY_FILES, OUTPUT_FILES, OUTPUT_PATTERNS, SOLVE_FILES,
                                   STAGE_CONTACT_FILE, VERIFY_FILES, OutputDirError, _finite,
                                   clear_outputs, listed_files, prepare_output_dir,
                                   replace_file, write_outputs)

__all__ = ["units_of", "pair_records", "RIGID_BASE", "contact_columns", "node_columns", "node_records", "summary",
           "write_contact_csv", "write_nodes_csv", "write_summary", "write_vtu",
           "write_all", "STATE_CODES", "OutputDirError", "prepare_output_dir",
           "clear_outputs", "write_outputs", "listed_files", "replace_file",
           "OUTPUT_FILES", "OUTPUT_PATTERNS",
           "FIGURE_FILES", "SOLVE_FILES", "HISTORY_FILES", "HISTORY_FIGURE_FILES",
           "STAGE_CONTACT_FILE", "DEMO_FILES", "VERIFY_FILES", "extremes",
           "mechanism_record", "write_reactions_csv", "reaction_columns",
           "write_beam_forces_csv", "beam_force_columns", "beam_force_records",
           "STATE_FIELD_DATA", "solution_steps"]

#: contact_state point data of the VTU file
STATE_CODES = {"none": 0, "open": 1, "stick": 2, "slip": 3, "closed": 4}
#: the VTU file's field data that names the codes: ``contact_state_open = 1``, …
STATE_FIELD_DATA = {f"contact_state_{name}": code for name, code in STATE_CODES.items()}


def moment_label(F: str, L: str) -> str:
    """`` [kN*m]`` (a moment's header suffix), nothing in consistent units."""
    return f" [{F}*{L}]" if F and L else ""


def of_result(result, units: dict | None) -> dict | None:
    """The units to label ``result`` with: ``units`` when given, else the ``[units]``
    the result was solved with (``result.units``, set by a model file's solve)."""
    return units if units is not None else getattr(result, "units", None)


#: what ``body_b`` says of a pair against a rigid base (it has no node: ``node_b`` empty)
RIGID_BASE = "rigid base"


def node_bodies(dofs, model) -> np.ndarray:
    """The body name of every global node (object array)."""
    out = np.empty(dofs.n_nodes, dtype=object)
    for b in model.bodies:
        out[dofs.nodes(b.name)] = b.name
    return out


def pair_records(result) -> list[dict]:
    """The per-pair table of ``result`` as records (for printing and CSV), as reported
    (:meth:`~contactlcp.contact.recovery.PairTable.reported`: round-off below the checks'
    limits written as zero): ``pair``, ``interface``, ``body_a``, ``node_a``,
    ``body_b`` (:data:`RIGID_BASE` for a rigid base), ``node_b`` (global; None for a
    rigid base), ``x``, ``y``, ``x_n``, ``x_t``, ``gap``, ``slip``, ``state``,
    ``direction``, ``sigma_n``, ``tau``. Empty without a table."""
    if result.table is None:
        return []
    p, t = result.pairs, result.table.reported()
    system = result.internals.basic.system
    body = node_bodies(system.dofs, system.model)
    return [
        {"pair": i, "interface": p.names[p.interface[i]], "body_a": body[p.node_a[i]],
         "node_a": int(p.node_a[i]),
         "body_b": RIGID_BASE if p.node_b[i] < 0 else body[p.node_b[i]],
         "node_b": None if p.node_b[i] < 0 else int(p.node_b[i]),
         "x": float(p.coords[i, 0]), "y": float(p.coords[i, 1]), "x_n": float(t.x_n[i]),
         "x_t": float(t.x_t[i]), "gap": float(t.gap[i]), "slip": float(t.slip[i]),
         "state": str(t.state[i]), "direction": int(t.direction[i]),
         "sigma_n": float(t.sigma_n[i]), "tau": float(t.tau[i])}
        for i in range(p.m)
    ]


def contact_columns(units: dict | None = None) -> list[tuple[str, str]]:
    """``(record key of pair_records(), CSV header with unit)`` of ``contact.csv``."""
    u = units_of(units)
    F, L, S = u["force"], u["length"], u["stress"]
    return [
        ("pair", "pair"), ("interface", "interface"), ("body_a", "body_a"),
        ("node_a", "node_a"), ("body_b", "body_b"), ("node_b", "node_b"),
        ("x", f"x{label(L)}"), ("y", f"y{label(L)}"), ("x_n", f"x_n{label(F)}"),
        ("x_t", f"x_t{label(F)}"), ("gap", f"gap{label(L)}"), ("slip", f"slip{label(L)}"),
        ("state", "state"), ("direction", "direction"), ("sigma_n", f"sigma_n{label(S)}"),
        ("tau", f"tau{label(S)}"),
    ]


def _cell(v) -> str:
    if v is None:
        return ""
    if isinstance(v, (float, np.floating)):
        return "" if math.isnan(v) else repr(float(v))
    return str(v)


def _write_csv(path: Path, header: list[str], rows) -> Path:
    path = Path(path)
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        for row in rows:
            w.writerow([_cell(v) for v in row])
    return path


def write_contact_csv(result, path, units: dict | None = None) -> Path:
    """One row per contact pair (:func:`pair_records`); ``node_a``/``node_b`` are
    global node numbers (``node_b`` empty and ``body_b`` "rigid base" against a rigid
    base). Only the header when the result has no table (a mechanism)."""
    cols = contact_columns(of_result(result, units))
    return _write_csv(path, [h for _, h in cols],
                      ([r[k] for k, _ in cols] for r in pair_records(result)))


def write_interfaces_csv(result, path, units: dict | None = None) -> Path:
    """One row per interface (:func:`~contactlcp.contact.resultants.interface_resultants`):
    pairs and zones (``closed (frictionless)``: frictionless pairs in contact; a pair
    with friction in contact sticks or slips), closed length, ΣN, ΣT, the point of the
    normal resultant, its eccentricity from the interface's centre, the mobilised
    friction; then what an engineer checks on a foundation: the mean σn over the closed
    length, the width B (side A along t), the thickness, B/6, whether the resultant is in
    the middle third (1 or 0), the rigid-footing pressures q_max and q_min over their
    contact length, the factor of safety against sliding f ΣN / |ΣT| (empty where a
    value does not apply)."""
    u = units_of(of_result(result, units))
    L, F, S = u["length"], u["force"], u["stress"]
    head = ["interface", "pairs", "stick", "slip", "closed (frictionless)", "open",
            f"closed length{label(L)}", f"sum N{label(F)}", f"sum T{label(F)}",
            f"x_N{label(L)}", f"y_N{label(L)}", f"eccentricity{label(L)}",
            "mobilised friction", f"mean sigma_n{label(S)}", f"B{label(L)}",
            f"thickness{label(L)}", f"B/6{label(L)}", "middle third", f"q_max{label(S)}",
            f"q_min{label(S)}", f"contact length{label(L)}", "FS sliding"]
    keys = ["name", "pairs", "stick", "slip", "closed", "open", "closed_length", "N", "T", "x", "y",
            "eccentricity", "mobilised", "mean_sigma_n", "width", "thickness", "e_limit",
            "middle_third", "q_max", "q_min", "contact_length", "sliding_fs"]
    cell = lambda v: "" if v is None else int(v) if isinstance(v, bool) else v  # noqa: E731
    rows = ([cell(r[k]) for k in keys] for r in interface_resultants(result))
    return _write_csv(path, head, rows)


def _has_rotation(result) -> bool:
    return bool((result.internals.basic.system.dofs.node_dofs[:, 2] >= 0).any())


def _has_continuum(result) -> bool:
    return any(b.is_continuum for b in result.internals.basic.system.model.bodies)


def _model(result):
    sol = result.solution
    return (sol.system if sol is not None else getattr(result, "internals", result).basic.system).model


def _has_frame(result) -> bool:
    return any(b.is_frame for b in _model(result).bodies)


def node_columns(result, units: dict | None = None) -> list[str]:
    """Headers of ``nodes.csv``: ``rotation`` only when the model has beam nodes, the
    stresses only when it has a continuum (``sx, sy, txy``, von Mises, ``sz`` (plane
    strain ν(σx + σy), plane stress 0), the in-plane principal stresses ``s1 ≥ s2`` and
    the angle of ``s1`` from the x axis, counter-clockwise, in degrees), the internal
    forces ``N, V, M`` only when it has a frame."""
    u = units_of(of_result(result, units))
    L, S, F = u["length"], u["stress"], u["force"]
    cols = ["node", "body", "local", f"x{label(L)}", f"y{label(L)}", f"ux{label(L)}",
            f"uy{label(L)}"]
    if _has_rotation(result):
        cols.append("rotation [rad]")
    if _has_continuum(result):
        cols += [f"sx{label(S)}", f"sy{label(S)}", f"txy{label(S)}", f"von_mises{label(S)}",
                 f"sz{label(S)}", f"s1{label(S)}", f"s2{label(S)}", "angle_s1 [deg]"]
    if _has_frame(result):
        cols += [f"N{label(F)}", f"V{label(F)}", f"M{moment_label(F, L)}"]
    return cols


def _stress_columns(s) -> np.ndarray:
    """``(n, 8)``: σx, σy, τxy, von Mises, σz, σ1, σ2, angle of σ1 [deg] of a
    :class:`~contactlcp.fem.stress.StressField` at its nodes."""
    s1, s2, phi = fem.principal(s.nodal)
    return np.column_stack([s.nodal, s.von_mises(), s.nodal_z, s1, s2, np.degrees(phi)])


def node_records(result) -> list[list]:
    """Rows of ``nodes.csv``: every local node of every body, in body order (a node that
    a joint shares between bodies appears once per body, with the same global number and
    displacement, and each body's own averaged stresses or internal forces). Needs a
    solution."""
    sol = _need_solution(result)
    dofs = sol.dofs
    rot, cont, frame = _has_rotation(result), _has_continuum(result), _has_frame(result)
    rows = []
    for b in sol.system.model.bodies:
        g = dofs.nodes(b.name)
        n = len(g)
        parts = [b.mesh.nodes, sol.displacements(b.name, "uvt" if rot else "uv")]
        if cont:
            parts.append(_stress_columns(fem.stresses(sol, b.name)) if b.is_continuum
                         else np.full((n, 8), np.nan))
        if frame:
            parts.append(fem.beam_nodal_forces(sol, b.name) if b.is_frame
                         else np.full((n, 3), np.nan))
        values = np.column_stack(parts).tolist()
        rows += [[int(g[k]), b.name, k, *values[k]] for k in range(n)]
    return rows


def write_nodes_csv(result, path, units: dict | None = None) -> Path:
    """One row per node of every body (:func:`node_columns`): global node, body, local
    node, position, displacements (and rotation for models with beams); for continuum
    nodes the averaged nodal stresses, von Mises, σz and the principal stresses with
    their angle; for frame nodes ``N, V, M`` averaged over the elements at the node
    (:func:`~contactlcp.fem.stress.beam_nodal_forces`; the exact element-end values are
    in ``beam_forces.csv``). A value a node does not have is an empty cell."""
    return _write_csv(path, node_columns(result, units), node_records(result))


def beam_force_columns(units: dict | None = None) -> list[str]:
    """Headers of ``beam_forces.csv``."""
    u = units_of(units)
    L, F = u["length"], u["force"]
    return ["body", "element", "end", "node", "local", f"x{label(L)}", f"y{label(L)}",
            f"N{label(F)}", f"V{label(F)}", f"M{moment_label(F, L)}"]


def beam_force_records(result) -> list[list]:
    """Rows of ``beam_forces.csv``: for every element of every frame body its two ends
    (``end`` 1 at its first node, 2 at its second) with the internal forces there
    (:func:`contactlcp.fem.beam_forces`; sign convention of
    :mod:`contactlcp.fem.elements.beam`: ``N`` > 0 tension, ``M`` > 0 compressing the
    fibres on the left of the element's axis (sagging for a beam drawn left to right),
    ``V = dM/ds`` along the axis)."""
    sol = _need_solution(result)
    rows = []
    for b in sol.system.model.bodies:
        if not b.is_frame:
            continue
        el = b.mesh.elements
        ne = len(el)
        F = fem.beam_forces(sol, b.name).reshape(-1, 3) + 0.0     # no -0.0 in the file
        local = el.ravel()
        X = b.mesh.nodes[local]
        g = sol.dofs.nodes(b.name)[local]
        element = np.repeat(np.arange(ne), 2)
        end = np.tile([1, 2], ne)
        values = np.column_stack([X, F]).tolist()
        rows += [[b.name, int(element[k]), int(end[k]), int(g[k]), int(local[k]), *values[k]]
                 for k in range(2 * ne)]
    return rows


def write_beam_forces_csv(result, path, units: dict | None = None) -> Path:
    """One row per element end of every frame body (:func:`beam_force_records`)."""
    return _write_csv(path, beam_force_columns(of_result(result, units)),
                      beam_force_records(result))


def reaction_columns(units: dict | None = None) -> list[str]:
    """Headers of ``reactions.csv``."""
    u = units_of(units)
    L, F = u["length"], u["force"]
    return ["group", "kind", "body", "nodes", "held DOFs", "shared nodes", f"Rx{label(F)}",
            f"Ry{label(F)}",
            f"M{moment_label(F, L)}", f"M_origin{moment_label(F, L)}", f"x{label(L)}",
            f"y{label(L)}"]


def write_reactions_csv(result, path, units: dict | None = None) -> Path:
    """One row per reaction group (:func:`contactlcp.contact.reactions.reactions`: every
    support, and every interface on a rigid base), then ``total``: their resultant, the
    sum of the rows above. ``nodes`` the group's nodes, ``held DOFs`` the supported DOFs
    whose reactions the row holds (empty for a rigid base), ``shared nodes`` how many of
    its nodes an earlier row has too: a DOF two supports hold is counted once, in the
    first of them (the total's ``nodes`` are the distinct ones, Σ nodes − Σ shared
    nodes; its held DOFs every supported DOF). ``M`` the nodal moment reactions
    (frames), ``M_origin`` the moment about the origin, ``x``, ``y`` the point of
    action (empty for a couple). Round-off is 0
    (:data:`contactlcp.contact.reactions.ROUND_OFF`)."""
    rec = reaction_groups(result)
    rows = []
    if rec is not None:
        keys = ("Rx", "Ry", "M", "M_origin", "x", "y")
        for g in rec["groups"]:
            rows.append([g["name"], g["kind"], g["body"], g["nodes"], g["dofs"], g["shared"],
                         *(g[k] for k in keys)])
        t = rec["resultant"]
        rows.append(["total", "resultant", "", t["nodes"], t["dofs"], None,
                     *(t[k] for k in keys)])
    return _write_csv(path, reaction_columns(of_result(result, units)), rows)


def _need_solution(result):
    if result.solution is None:
        raise ModelError(f"the result has no displacement field (status {result.status!r}: "
                         f"{result.message})")
    return result.solution


def summary(result, units: dict | None = None, **extra) -> dict:
    """What ``summary.json`` holds: status, message, algorithm, steps, timings per phase
    [s], the peak resident memory of the process per phase (``memory`` [MB]), the checks
    (relative), the LCP residual ``max |min(z, w)|`` (absolute), the model size, zone
    counts, extreme contact stresses, the largest displacement and where,
    the mechanism (if any), the algorithm that confirmed a verdict (or None), warnings
    of likely mistakes, events as text, notes, the units. ``extra`` entries (e.g.
    ``model=``, ``title=``, ``seconds=``) come first."""
    system = result.internals.basic.system
    dofs = system.dofs
    model = system.model
    pairs = result.pairs
    out = dict(extra)
    out.update({
        "status": result.status, "message": result.message, "algorithm": result.algorithm,
        "steps": result.steps, "load_factor": result.load_factor,
        "timings": dict(result.timings), "memory": dict(result.memory),
        "checks": dict(result.checks),
        "lcp_residual": getattr(result.internals.lcp_result, "residual", None),
        "model": {
            "bodies": [{"name": b.name, "element": b.element, "nodes": int(b.mesh.n_nodes),
                        "elements": int(b.mesh.n_elements)} for b in model.bodies],
            "nodes": int(dofs.n_nodes), "dofs": int(dofs.n_dofs),
            "fixed_dofs": int(len(system.fixed)), "pairs": int(pairs.m),
            "pairs_per_interface": {n: int(np.sum(pairs.interface == k))
                                    for k, n in enumerate(pairs.names)},
            # the body whose nodes carry each mortar interface's contact pressures
            "multipliers": dict(getattr(pairs, "multipliers", None) or {}),
        },
    })
    if result.table is not None:
        out["zones"] = result.table.counts()
        out["interfaces"] = interface_resultants(result)
        out["extremes"] = extremes(result)
    if result.mechanism is not None:
        out["mechanism"] = mechanism_record(result.mechanism)
    if result.solution is not None:
        out["max_displacement"] = largest_displacement(result.solution)
        out["reactions"] = reaction_groups(result)
    out["confirmed_by"] = result.confirmed_by
    out["warnings"] = list(result.warnings)
    out["events"] = [e.text for e in result.events]
    out["notes"] = list(result.notes)
    out["units"] = units_of(of_result(result, units))
    return _finite(out)


def extremes(result) -> dict:
    """The largest ``|σn|``, ``|τ|``, ``|x_n|`` and ``|x_t|`` of a result with a pair
    table: ``{"sigma_n": {"value", "pair", "interface", "x", "y"}, "tau": …, "x_n": …,
    "x_t": …}``; ``sigma_n`` also has ``place`` (``"end"``: at an end of its interface,
    ``"corner"``: at a corner of side A, where the value is singular and grows as the
    mesh is refined; None elsewhere) and ``mean`` (ΣN of its interface over the closed
    length × thickness) (a stress is NaN at a point contact, e.g. a support point of a beam: it
    is a force; a key is left out where every
    value is NaN, and ``tau`` where every interface is frictionless: it has no shear)."""
    t, pairs = result.table.reported(), result.pairs
    ext = {}
    keys = ("sigma_n", "x_n") if pairs.tangential.size == 0 else ("sigma_n", "tau", "x_n",
                                                                  "x_t")
    for key in keys:
        i = _largest(getattr(t, key))
        if i is not None:
            ext[key] = {"value": float(getattr(t, key)[i]), "pair": i,
                        "interface": pairs.names[pairs.interface[i]],
                        "x": float(pairs.coords[i, 0]), "y": float(pairs.coords[i, 1])}
    if "sigma_n" in ext:      # at an end or a corner it is singular: say so, with the mean
        i = ext["sigma_n"]["pair"]
        ext["sigma_n"]["place"] = stress_place(result, i)
        ext["sigma_n"]["mean"] = interface_resultants(result)[int(pairs.interface[i])][
            "mean_sigma_n"]
    return ext


def mechanism_record(mech) -> dict:
    """A :class:`~contactlcp.contact.recovery.Mechanism` for JSON: its description,
    the moving bodies, each body's rigid motion and the pairs that move (``opening``,
    ``sliding`` apart); per moving body its reading (``motions``: ``kind`` in the words
    of :class:`~contactlcp.contact.mechanism.Motion`, ``lifts_off``, ``tips``, …, the
    ``direction``, the ``point`` it turns about, ``turn`` +1 counter-clockwise, −1
    clockwise, and its pairs that open and slide)."""
    motions = {name: {"kind": bm.kind.name.lower(), "direction": list(bm.direction),
                      "point": list(bm.point) if bm.point is not None else None,
                      "turn": bm.turn, "opening": list(bm.opening),
                      "sliding": list(bm.sliding)}
               for name, bm in getattr(mech, "motions", {}).items()}
    return {"description": mech.description, "moving": list(mech.moving),
            "bodies": {k: list(v) for k, v in mech.bodies.items()},
            "pairs": [int(i) for i in mech.pairs],
            "opening": [int(i) for i in getattr(mech, "opening", ())],
            "sliding": [int(i) for i in getattr(mech, "sliding", ())],
            "motions": motions}


def _largest(values: np.ndarray) -> int | None:
    """The index of the largest magnitude (NaN ignored), None if there is none."""
    a = np.abs(np.asarray(values, float))
    if not np.isfinite(a).any():
        return None
    return int(np.nanargmax(a))


def write_summary(result, path, units: dict | None = None, **extra) -> Path:
    """``summary.json`` (see :func:`summary`)."""
    path = Path(path)
    path.write_text(json.dumps(summary(result, units, **extra), indent=2,
                               allow_nan=False) + "\n")
    return path


def _cells(model, dofs):
    """meshio cell blocks (global node numbers) and the body index of every cell."""
    blocks, body_ids = [], []
    for k, b in enumerate(model.bodies):
        conn = dofs.nodes(b.name)[b.mesh.elements]
        blocks.append((b.kind.cell, conn.astype(np.int64)))   # the meshio cell type
        body_ids.append(np.full(len(conn), k, np.int64))
    return blocks, body_ids


def write_vtu(result, path) -> Path:
    """``result.vtu`` for ParaView: the global nodes (joined nodes once) as points,
    continuum elements as cells of their element kind's meshio type (quad, triangle,
    quad8, triangle6) and frame elements as line cells.

    Point data: ``displacement`` (ux, uy, 0), ``rotation`` (models with beams; 0 at
    nodes without); models with continua: ``sx``, ``sy``, ``txy``, ``von_mises``, ``sz``
    averaged at the nodes over the continuum bodies that share them, and from those
    ``s1``, ``s2`` (in-plane principal stresses) and ``angle_s1`` (of ``s1`` from the x
    axis, degrees), NaN at frame-only nodes; models with frames: ``N``, ``V``, ``M``
    averaged over the frame elements at a node (NaN elsewhere); at the side-A nodes of
    the contact pairs ``contact_state`` (0 not a contact node, 1 open, 2 stick, 3 slip),
    ``x_n``, ``x_t``, ``gap``, ``slip``, ``sigma_n``, ``tau`` (0 at other nodes; σn and τ
    NaN at a pair without tributary length).

    Cell data: ``body`` (the body's index in model order); models with frames: the
    element-end forces ``N_start``, ``V_start``, ``M_start`` (at the element's first
    node) and ``N_end``, ``V_end``, ``M_end`` (NaN on continuum cells).

    Field data: the names of the state codes, one integer array per code
    (:data:`STATE_FIELD_DATA`: ``contact_state_open`` = 1, …). Needs a solution."""
    import meshio

    sol = _need_solution(result)
    dofs = sol.dofs
    model = sol.system.model
    n = dofs.n_nodes
    nd = dofs.node_dofs
    points = np.column_stack([dofs.coords, np.zeros(n)])
    disp = np.zeros((n, 3))
    disp[:, 0], disp[:, 1] = sol.u[nd[:, 0]], sol.u[nd[:, 1]]
    data = {"displacement": disp}
    if (nd[:, 2] >= 0).any():
        data["rotation"] = np.where(nd[:, 2] >= 0, sol.u[np.maximum(nd[:, 2], 0)], 0.0)
    stress_names = ("sx", "sy", "txy", "von_mises", "sz")
    force_names = ("N", "V", "M")
    acc = {"stress": np.zeros((n, 5)), "force": np.zeros((n, 3))}
    cnt = {"stress": np.zeros(n), "force": np.zeros(n)}
    ends = []
    for b in model.bodies:
        g = dofs.nodes(b.name)
        if b.is_continuum:
            st = fem.stresses(sol, b.name)
            what, vals = "stress", np.column_stack([st.nodal, st.von_mises(), st.nodal_z])
            ends.append(np.full((b.mesh.n_elements, 2, 3), np.nan))
        else:
            F = fem.beam_forces(sol, b.name)
            what, vals = "force", fem.beam_nodal_forces(sol, b.name, F)
            ends.append(F)
        ok = np.isfinite(vals).all(axis=1)
        np.add.at(acc[what], g[ok], vals[ok])
        np.add.at(cnt[what], g[ok], 1.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        avg = {k: acc[k] / cnt[k][:, None] for k in acc}
    if any(b.is_continuum for b in model.bodies):
        for j, name in enumerate(stress_names):
            data[name] = avg["stress"][:, j]
        s1, s2, phi = fem.principal(avg["stress"][:, :3])
        data["s1"], data["s2"], data["angle_s1"] = s1, s2, np.degrees(phi)
    frames = any(b.is_frame for b in model.bodies)
    if frames:
        for j, name in enumerate(force_names):
            data[name] = avg["force"][:, j]
    state = np.zeros(n, np.int64)
    contact_keys = ("x_n", "x_t", "gap", "slip", "sigma_n", "tau")
    for key in contact_keys:
        data[key] = np.zeros(n)
    t, p = result.table, result.pairs
    if t is not None:
        state[p.node_a] = [STATE_CODES[s] for s in t.state]
        for key in contact_keys:
            data[key][p.node_a] = getattr(t, key)
    data["contact_state"] = state
    blocks, body_ids = _cells(model, dofs)
    cell_data = {"body": body_ids}
    if frames:
        for j, name in enumerate(force_names):
            cell_data[f"{name}_start"] = [e[:, 0, j] for e in ends]
            cell_data[f"{name}_end"] = [e[:, 1, j] for e in ends]
    mesh = meshio.Mesh(points, blocks, point_data=data, cell_data=cell_data)
    path = Path(path)
    mesh.write(path, file_format="vtu")
    _add_field_data(path, STATE_FIELD_DATA)
    return path


def _add_field_data(path: Path, values: dict[str, int]) -> None:
    """Put integer field data (one single-value array per name) into a VTU file that
    meshio wrote: meshio 5 reads ``<FieldData>`` but does not write it."""
    arrays = "".join(
        f'<DataArray type="Int64" Name="{name}" NumberOfTuples="1" format="ascii">{int(v)}'
        "</DataArray>\n" for name, v in values.items())
    text = path.read_text()
    tag = "<UnstructuredGrid>"
    if tag not in text:      # pragma: no cover - meshio writes this tag
        raise RuntimeError(f"{path}: no {tag} to attach the field data to")
    path.write_text(text.replace(tag, f"{tag}\n<FieldData>\n{arrays}</FieldData>", 1))


def solution_steps(result, units: dict | None = None) -> list:
    """The writers of the files of a displacement field (for :func:`write_outputs`):
    ``reactions.csv``, ``nodes.csv``, ``beam_forces.csv`` (models with frames) and
    ``result.vtu``."""
    steps = [lambda d: write_reactions_csv(result, d / "reactions.csv", units),
             lambda d: write_nodes_csv(result, d / "nodes.csv", units)]
    if _has_frame(result):
        steps.append(lambda d: write_beam_forces_csv(result, d / "beam_forces.csv", units))
    steps.append(lambda d: write_vtu(result, d / "result.vtu"))
    return steps


def write_all(result, out_dir, units: dict | None = None, figures=None,
              **extra) -> list[Path]:
    """Every data file that applies into ``out_dir`` (created if needed): ``summary.json``
    always; ``contact.csv`` and ``interfaces.csv`` when there is a per-pair table;
    ``reactions.csv``, ``nodes.csv``, ``beam_forces.csv`` (models with frames) and
    ``result.vtu`` when there is a displacement field (:func:`solution_steps`) (not for a mechanism); then
    ``figures(out_dir)`` if given (e.g. :func:`contactlcp.post.save_figures`: ``io`` does
    not draw), which returns the paths it wrote. ``extra`` goes into the summary. Through
    :func:`write_outputs`: the files of an earlier run are removed first (a mechanism
    after a solved run leaves no stale ``contact.csv``), ``summary.json`` is written last
    and lists the files (``"files"``). Returns the paths written, ``summary.json``
    first."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    steps = []
    if result.table is not None and result.pairs.m:    # (a linear model has no pairs)
        steps.append(lambda d: write_contact_csv(result, d / "contact.csv", units))
        steps.append(lambda d: write_interfaces_csv(result, d / "interfaces.csv", units))
    if result.solution is not None:
        steps += solution_steps(result, units)
    if figures is not None:
        steps.append(figures)
    return write_outputs(out, steps, summary(result, units, **extra))
