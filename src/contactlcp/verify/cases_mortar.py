"""Verification of non-matching interfaces (mortar, issue 13) against exact answers.

* ``mortar_patch``: the contact patch test. Two blocks of one material (E = 2e8 Pa,
  ν = 0.3, plane strain, t = 1 m, 1.4 m wide), meshed with different numbers of cells
  along the interface (ratios 1:1.7, 1:3.1, 3.1:1), the lower one on rollers, a uniform
  pressure p = 1e5 Pa on the upper one: the exact solution is a uniform stress, so every
  pair must carry p × its tributary length, with no friction force. Mortar to 1e-10;
  node-to-segment's error is reported next to it (it does not pass in general).
* ``mortar_matching``: where the meshes match, mortar is node to node (to 1e-12).
* ``hertz_mortar``: Hertz line contact (plane strain, identical bodies; the blocks and
  the gap x²/(2R) of ``examples/hertz.toml``) with the two blocks meshed 2.3 times apart
  at the contact, the coarser side at a/h = 10 and 20 (either side the coarser): a and p0
  within 0.5 % and 0.2 %, the total force exact; the same with the upper block replaced
  by a roller from the curved-body generator (its own geometry, meshed evenly over 1.5 a);
  and ``examples/roller_on_block.toml``
  (a roller from the curved-body generator on a block 2.3 times coarser, a/h = 5 on the
  block) against the same formulas, within 1 %; and the blocks in Q8 and T6 (mortar with
  quadratic traces, a/h = 5 and 11.5) within 0.5 %.
* ``three_plates_mortar``: the seed's three plates (method.md §8, example 3) with each
  plate meshed differently along its height (32 / 27 / 37 and 40 / 23 / 32 cells against
  32 / 32 / 32): each interface's resultants ΣN, ΣT within 1 % of the matching meshes'.

Rows as in the rest of the suite (:class:`~contactlcp.verify.common.Row`).
"""

from __future__ import annotations

import numpy as np

from contactlcp import fem
from contactlcp.analysis import ContactModel, solve
from contactlcp.contact import Interface
from contactlcp.fem.elements import KINDS
from contactlcp.io.shapes import grid
from contactlcp.verify import models as vm
from contactlcp.verify.common import Row, example_file

__all__ = ["MORTAR_CASES", "patch_blocks", "plates", "hertz_blocks", "roller_on_block",
           "case_mortar_patch",
           "case_mortar_matching", "case_hertz_mortar", "case_three_plates_mortar"]

P = 1.0e5            # Pa
WIDTH = 1.4          # m


def patch_blocks(n_upper: int, n_lower: int, method: str, element: str = "q4") -> ContactModel:
    """The patch-test model: upper block [0, 1.4] × [0, 0.6] with ``n_upper`` cells
    along the interface, lower block [0, 1.4] × [−1, 0] with ``n_lower`` (``element``
    in both)."""
    model = fem.Model()
    mat = fem.Material(E=2.0e8, nu=0.3)
    cells = KINDS[element].mesh
    model.add(fem.continuum("lower", fem.rectangle(0.0, WIDTH, -1.0, 0.0, n_lower, 4, cells),
                            mat, element=element, plane="strain"))
    model.add(fem.continuum("upper", fem.rectangle(0.0, WIDTH, 0.0, 0.6, n_upper, 3, cells),
                            mat, element=element, plane="strain"))
    model.fix("lower", "bottom", "v")
    model.fix("lower", fem.selection.nodes_in_box(model.body("lower"), xmax=1e-9,
                                                  ymax=-1.0 + 1e-9), "u")
    model.add_load(fem.EdgeLoad("upper", "top", pressure=P))
    iface = Interface("joint", "upper", "bottom", "lower", "top", friction=0.3,
                      method=method)
    return ContactModel(model, [iface])


def _worst_pressure(res) -> float:
    """The pair stress farthest from p."""
    sigma = res.table.x_n / (res.pairs.length * res.pairs.thickness)
    return float(sigma[np.argmax(np.abs(sigma - P))])


def case_mortar_patch() -> list[Row]:
    case = "mortar_patch"
    rows = []
    for n_upper, n_lower in ((12, 7), (22, 7), (7, 22)):
        label = f"{n_upper}:{n_lower} cells"
        mortar = solve(patch_blocks(n_upper, n_lower, "mortar"))
        if mortar.status != "solved":
            rows.append(Row(case, f"{label}: mortar solved", 1.0, 0.0, 0.0, mortar.message))
            continue
        rows.append(Row(case, f"{label}: mortar, pair stress farthest from p [Pa]", P,
                        _worst_pressure(mortar), 1e-10, "uniform p = 1e5 Pa exactly"))
        rows.append(Row(case, f"{label}: mortar, largest |x_t| [N]", 0.0,
                        float(np.abs(mortar.table.x_t).max()), 1e-10 * P,
                        "no friction force in a uniform state"))
        nts = solve(patch_blocks(n_upper, n_lower, "node-to-segment"))
        if nts.status == "solved":
            rows.append(Row(case, f"{label}: node-to-segment, pair stress farthest from p",
                            P, _worst_pressure(nts), None, "for comparison: not exact"))
    for element in ("q8", "t6"):
        res = solve(patch_blocks(7, 4, "mortar", element))
        if res.status != "solved":
            rows.append(Row(case, f"{element} 7:4 cells: mortar solved", 1.0, 0.0, 0.0,
                            res.message))
            continue
        rows.append(Row(case, f"{element} 7:4 cells: mortar, pair stress farthest from p [Pa]",
                        P, _worst_pressure(res), 1e-10,
                        "quadratic traces: corner and midside nodes"))
    return rows


def case_mortar_matching() -> list[Row]:
    case = "mortar_matching"
    a = solve(patch_blocks(14, 14, "node-to-node"))
    b = solve(patch_blocks(14, 14, "mortar"))
    if a.status != "solved" or b.status != "solved":
        return [Row(case, "both solved", 1.0, 0.0, 0.0, f"{a.status}/{b.status}")]
    i = int(np.argmax(np.abs(b.table.x_n - a.table.x_n)))
    return [Row(case, "matching meshes: x_n of the pair that differs most [N]",
                float(a.table.x_n[i]), float(b.table.x_n[i]), 1e-12,
                "mortar weights are node to node there")]


def plates(cells=(32, 32, 32), method: str = "auto", friction: float = 0.19) -> ContactModel:
    """The seed's three plates (2 m × 8 m, 0.01 m gaps, bases fixed, E = 3.5e10 Pa,
    ν = 0.27, plane stress, t = 1 m, a force of 1e8 N at the top of the left plate) with
    8 cells across each plate and ``cells`` along the heights of the three."""
    model = fem.Model()
    mat = fem.Material(E=3.5e10, nu=0.27)
    x0 = 0.0
    for name, ny in zip(("left", "middle", "right"), cells):
        model.add(fem.continuum(name, fem.rectangle(x0, x0 + 2.0, 0.0, 8.0, 8, ny), mat,
                                element="q4"))
        model.fix(name, "bottom", "uv")
        x0 += 2.01
    top_left = fem.selection.nearest_node(model.body("left"), (0.0, 8.0))
    model.add_load(fem.NodalLoad("left", [top_left], fx=1.0e8))
    faces = [Interface("left|middle", "left", "right", "middle", "left", friction=friction,
                       method=method),
             Interface("middle|right", "middle", "right", "right", "left",
                       friction=friction, method=method)]
    return ContactModel(model, faces)


def _resultants(res) -> dict[str, float]:
    out = {}
    for k, name in enumerate(res.pairs.names):
        sel = res.pairs.interface == k
        out[f"{name} ΣN"] = float(res.table.x_n[sel].sum())
        out[f"{name} ΣT"] = float(res.table.x_t[sel].sum())
    return out


def case_three_plates_mortar() -> list[Row]:
    case = "three_plates_mortar"
    ref = solve(plates())
    if ref.status != "solved":
        return [Row(case, "matching meshes solved", 1.0, 0.0, 0.0, ref.message)]
    r0 = _resultants(ref)
    scale = max(abs(v) for v in r0.values())
    rows = []
    for cells in ((32, 27, 37), (40, 23, 32)):
        res = solve(plates(cells, "mortar"))
        label = "/".join(map(str, cells))
        if res.status != "solved":
            rows.append(Row(case, f"{label}: solved", 1.0, 0.0, 0.0, res.message))
            continue
        for key, v0 in r0.items():
            # within 1 % of the largest resultant (the small ΣT are compared on that scale)
            rows.append(Row(case, f"{label} cells: ({key} − matching) / largest resultant", 0.0,
                            (_resultants(res)[key] - v0) / scale, 1e-2,
                            f"matching meshes: {v0:.6g} N; relative to {scale:.4g} N"))
    return rows


def hertz_blocks(n_upper: float, n_lower: float, element: str = "q4i") -> ContactModel:
    """The Hertz blocks of ``examples/hertz.toml`` (40a × 20a, plane strain,
    frictionless, gap x²/(2R); Q4i, or ``element``) with a/``n_upper`` and a/``n_lower``
    elements at the contact: the two meshes do not match."""
    p = vm.HERTZ
    a, R = p["a"], p["R"]
    _, P = vm.hertz_load()
    L = p["size"] * a

    def lines(n):
        xp = vm._graded(a / n, 1.5 * a, L, p["growth"])
        return np.concatenate([-xp[:0:-1], xp]), vm._graded(a / n, p["layer"] * a, L,
                                                            p["growth"])

    (xu, du), (xl, dl) = lines(n_upper), lines(n_lower)
    mat = fem.Material(p["E"], p["nu"])
    model = fem.Model()
    cells = KINDS[element].mesh
    model.add(fem.continuum("lower", grid(xl, -dl[::-1], element=cells), mat, element=element,
                            plane="strain"))
    model.add(fem.continuum("upper", grid(xu, du, element=cells), mat, element=element,
                            plane="strain"))
    model.fix("lower", "bottom", "uv")
    up = model.body("upper")
    model.fix("upper", np.flatnonzero(np.abs(up.mesh.nodes[:, 0]) < 1e-9 * L), "u")
    model.add_load(fem.EdgeLoad("upper", "top", pressure=P / (2 * L)))
    iface = Interface("hertz", "upper", "bottom", "lower", "top",
                      gap=lambda x, y: x ** 2 / (2 * R))
    return ContactModel(model, [iface])


def roller_on_block(n_roller: float, n_block: float, element: str = "q4i") -> ContactModel:
    """A roller from the curved-body generator (``fem.half_disk``, R = 0.1 m, a/``n_roller``
    elements within 1.5 a of its lowest point, growing by 1.1 beyond) pressed by P on its
    flat top onto the lower Hertz block (a/``n_block`` at the contact), both steel, plane
    strain, frictionless; u = 0 on the roller's axis. The roller's arc within 18a of the
    axis is side A; the gap is the geometry's (mortar's weighted gap)."""
    p = vm.HERTZ
    a, R = p["a"], p["R"]
    _, P = vm.hertz_load()
    L = p["size"] * a
    xp = vm._graded(a / n_block, 1.5 * a, L, p["growth"])
    xs = np.concatenate([-xp[:0:-1], xp])
    ys = -vm._graded(a / n_block, p["layer"] * a, L, p["growth"])[::-1]
    mat = fem.Material(p["E"], p["nu"])
    model = fem.Model()
    model.add(fem.continuum("block", grid(xs, ys), mat, element=element, plane="strain"))
    roller = fem.half_disk((0.0, R), R, n=40, refine=fem.Refine(a / n_roller, (0.0, 0.0),
                                                                1.1, 1.5 * a))
    model.add(fem.continuum("roller", roller, mat, element=element, plane="strain"))
    model.fix("block", "bottom", "uv")
    rb = model.body("roller")
    model.fix("roller", np.flatnonzero(np.abs(rb.mesh.nodes[:, 0]) < 1e-12), "u")
    model.add_load(fem.EdgeLoad("roller", "flat", pressure=P / (2 * R)))
    arc = np.asarray(rb.node_ids("arc"))
    side_a = arc[np.abs(rb.mesh.nodes[arc, 0]) <= 0.9 * L]
    iface = Interface("contact", "roller", side_a, "block", "top", normal=(0.0, 1.0))
    return ContactModel(model, [iface])


#: CGS-1 type roller (issue 21, item 2): a steel roller D 100 mm on an aluminium block,
#: P = 35 kN/mm, plane strain, frictionless
CGS = dict(R=0.05, P=3.5e7, E1=2.1e11, nu1=0.3, E2=7.0e10, nu2=0.33)


def cgs_hertz() -> tuple[float, float]:
    """(a, p0) of :data:`CGS`: 1/E* = (1 − ν1²)/E1 + (1 − ν2²)/E2."""
    c = CGS
    E_star = 1.0 / ((1 - c["nu1"] ** 2) / c["E1"] + (1 - c["nu2"] ** 2) / c["E2"])
    return vm.hertz_closed_form(c["P"], c["R"], E_star)


def cgs_roller(n_roller: float, n_block: float, roller_a: bool = True) -> ContactModel:
    """:data:`CGS`: a half-disk roller (a/``n_roller`` within 1.5a of its lowest point,
    growing by 1.2) pressed by P on its flat top onto a block 40a × 20a (a/``n_block``
    within 1.5a, growing by 1.25), u = 0 on the roller's axis; side A the roller's arc
    (``roller_a``) or the block's top under the roller (normal (0, ∓1) given)."""
    c = CGS
    a, _ = cgs_hertz()
    R, L = c["R"], 20 * a
    xp = vm._graded(a / n_block, 1.5 * a, L, 1.25)
    model = fem.Model()
    model.add(fem.continuum("block", grid(np.concatenate([-xp[:0:-1], xp]),
                                          -vm._graded(a / n_block, 0.5 * a, L, 1.25)[::-1]),
                            fem.Material(c["E2"], c["nu2"]), element="q4i", plane="strain"))
    roller = fem.half_disk((0.0, R), R, n=24,
                           refine=fem.Refine(a / n_roller, (0.0, 0.0), 1.2, 1.5 * a))
    model.add(fem.continuum("roller", roller, fem.Material(c["E1"], c["nu1"]),
                            element="q4i", plane="strain"))
    model.fix("block", "bottom", "uv")
    rb, bl = model.body("roller"), model.body("block")
    model.fix("roller", np.flatnonzero(np.abs(rb.mesh.nodes[:, 0]) < 1e-12), "u")
    model.add_load(fem.EdgeLoad("roller", "flat", pressure=c["P"] / (2 * R)))
    arc = np.asarray(rb.node_ids("arc"))
    top = np.asarray(bl.node_ids("top"))
    if roller_a:       # side A within 0.6 R of the axis, side B all of the other surface
        arc = arc[np.abs(rb.mesh.nodes[arc, 0]) <= 0.6 * R]
        iface = Interface("contact", "roller", arc, "block", top, normal=(0.0, 1.0))
    else:
        top = top[np.abs(bl.mesh.nodes[top, 0]) <= 0.6 * R]
        iface = Interface("contact", "block", top, "roller", arc, normal=(0.0, -1.0))
    return ContactModel(model, [iface])


def cgs_profile(res) -> tuple[float, float]:
    """The node pressures' largest deviations below and above the smooth Hertz profile
    over |x| < 0.8a, relative to p0."""
    a, p0 = cgs_hertz()
    x = res.pairs.coords[:, 0]
    inner = np.abs(x) < 0.8 * a
    dev = (res.table.sigma_n[inner] - p0 * np.sqrt(1 - (x[inner] / a) ** 2)) / p0
    return float(dev.min()), float(dev.max())


def case_mortar_sides() -> list[Row]:
    case = "mortar_sides"
    rows = []
    for n in (10, 20):
        for fine_roller in (True, False):
            nr, nb = (2.2 * n, n) if fine_roller else (n, 2.2 * n)
            for roller_a in (True, False):
                label = (f"roller a/h {nr:g}, block {nb:g}, side A the "
                         f"{'roller' if roller_a else 'block'}")
                res = solve(cgs_roller(nr, nb, roller_a))
                if res.status != "solved":
                    rows.append(Row(case, f"{label}: solved", 1.0, 0.0, 0.0, res.message))
                    continue
                lo, hi = cgs_profile(res)
                worst = lo if -lo > hi else hi
                coarse = "roller" if not fine_roller else "block"
                rows.append(Row(case, f"{label}: node pressure − Hertz over |x| < 0.8a, "
                                "farthest / p0", 0.0, worst, 1e-2,
                                f"multipliers on {res.pairs.multipliers.get('contact')} "
                                f"(the coarser side: {coarse})"))
    return rows


def _hertz_rows(case: str, label: str, res, tol: float) -> list[Row]:
    E_star, P = vm.hertz_load()
    a, p0 = vm.hertz_closed_form(P, vm.HERTZ["R"], E_star)
    if res.status != "solved" or res.pairs.b_nodes is None:
        return [Row(case, f"{label}: solved with mortar", 1.0, 0.0, 0.0, res.message)]
    closed = res.table.state != "open"
    a_fit, p0_fit = vm.fit_hertz(res.pairs.coords[closed, 0], res.table.sigma_n[closed])
    return [Row(case, f"{label}: half-width a [m] (least-squares fit)", a, a_fit, tol,
                "Hertz"),
            Row(case, f"{label}: peak pressure p0 [Pa] (least-squares fit)", p0, p0_fit, tol,
                "Hertz"),
            Row(case, f"{label}: total normal force [N/m]", P, float(res.table.x_n.sum()),
                1e-8, "statics")]


def case_hertz_mortar() -> list[Row]:
    case = "hertz_mortar"
    rows = []
    for n, tol in ((10, 5e-3), (20, 2e-3)):
        rows += _hertz_rows(case, f"a/h = {n} above, {2.3 * n:g} below",
                            solve(hertz_blocks(n, 2.3 * n)), tol)
        rows += _hertz_rows(case, f"a/h = {2.3 * n:g} above, {n} below",
                            solve(hertz_blocks(2.3 * n, n)), tol)
    for n, tol in ((10, 5e-3), (20, 2e-3)):
        # a roller from the curved-body generator on the block, either side the coarser
        rows += _hertz_rows(case, f"generated roller a/h = {n}, block {2.3 * n:g}",
                            solve(roller_on_block(n, 2.3 * n)), tol)
        rows += _hertz_rows(case, f"generated roller a/h = {2.3 * n:g}, block {n}",
                            solve(roller_on_block(2.3 * n, n)), tol)
    for element in ("q8", "t6"):
        # second-order elements: mortar with quadratic traces, 5 elements across a
        rows += _hertz_rows(case, f"{element}, a/h = 5 above, 11.5 below",
                            solve(hertz_blocks(5, 11.5, element)), 5e-3)
    rows += _hertz_rows(case, "roller_on_block.toml (a/h = 11.5 roller, 5 block)",
                        example_file("roller_on_block.toml").solve(), 1e-2)
    return rows


MORTAR_CASES = {
    "mortar_patch": case_mortar_patch,
    "mortar_matching": case_mortar_matching,
    "hertz_mortar": case_hertz_mortar,
    "three_plates_mortar": case_three_plates_mortar,
    "mortar_sides": case_mortar_sides,
}
