"""Materials, bodies with their meshes, and joints of a model file
(``[materials.<name>]``, ``[[bodies]]``, ``[[joints]]``; docs/model-format.md)."""

from __future__ import annotations

from pathlib import Path

from contactlcp import fem
from contactlcp.errors import ModelError
from contactlcp.fem.checks import check_geometry
from contactlcp.fem.mesh import MAX_NODES
from contactlcp.fem.elements import CONTINUUM, KINDS, default_kind
from contactlcp.io import selections
from contactlcp.io.fields import (REQUIRED, FileError, Table, describe, integer_text, listing,
                                  passing, quote, suggest)
from contactlcp.io.gmsh import SurfaceError, read_mesh
from contactlcp.io.shapes import grid, quadrilateral

__all__ = ["materials", "body", "joint", "ELEMENTS", "MESH_KINDS"]

#: the element names of model files: the registry's (contactlcp.fem.elements.KINDS)
ELEMENTS = tuple(KINDS)
MESH_KINDS = ("rectangle", "quadrilateral", "grid", "line", "disk", "half_disk",
              "circular_segment", "ring_sector", "file")
#: the generators of curved bodies (contactlcp.fem.curved) and their keys
CURVED = {
    "disk": ("centre", "radius", "n", "refine"),
    "half_disk": ("centre", "radius", "n", "side", "refine"),
    "circular_segment": ("centre", "radius", "height", "n", "side", "refine"),
    "ring_sector": ("centre", "r_inner", "r_outer", "angle_from", "angle_to", "n", "n_wall",
                    "refine"),
}


def materials(top: Table) -> dict[str, fem.Material]:
    """The materials of ``[materials.<name>]`` by name."""
    t = top.table("materials", None, "material tables [materials.<name>]")
    if t is None:
        return {}
    out = {}
    for name, value in t.data.items():
        if not isinstance(value, dict):
            raise t.error(name, "expected a material table [materials.<name>] with E, nu "
                                f"and density, got {describe(value)}")
        if not name.strip():
            raise t.error(name, "a material needs a name that is not empty or blank")
        m = t.child(name, value)
        m.allow(("E", "nu", "density"), "a material")
        out[name] = fem.Material(
            E=m.number("E", expected="Young's modulus E [stress] > 0"),
            nu=m.number("nu", 0.0, "Poisson's ratio nu, -1 < nu < 0.5"),
            density=m.number("density", 0.0, "a density [mass/length³] >= 0"), name=name)
    return out


def body(t: Table, known: dict[str, fem.Material], model: fem.Model) -> fem.Body:
    """A body of ``[[bodies]]``, its material one of ``known``; checked, geometry too."""
    t.allow(("name", "material", "element", "plane", "thickness", "area", "inertia", "mesh"),
            "a body")
    name = t.string("name", expected="a unique body name (text)")
    if not name:
        raise t.error("name", "a body needs a non-empty name")
    if any(b.name == name for b in model.bodies):
        raise t.error("name", f"a body named {quote(name)} is defined twice; give every body "
                              "a unique name")
    mat = t.string("material", expected="the name of a material of [materials]")
    if mat not in known:
        names = listing(known) or "none (add a [materials.<name>] table)"
        raise t.error("material", f"unknown material {quote(mat)}{suggest(mat, known)}; "
                                  f"known: {names}")
    element = t.string("element", None, "an element kind", choices=ELEMENTS)
    mt = t.table("mesh", expected="a mesh, e.g. { rectangle = { x = [0.0, 2.0], "
                                  "y = [0.0, 1.0], n = [8, 4] } }")
    mt.allow(MESH_KINDS, "a mesh")
    kind = mt.one_of(MESH_KINDS, "a mesh")
    file_mesh = None
    if kind == "file":
        if isinstance(mt.raw("file"), str):  # file = "mesh.msh": the path alone
            ft, where, surface = mt, Path(mt.raw("file")), None
            key = "file"
        else:
            ft = mt.table("file", expected="a path, or { path = \"mesh.msh\", "
                                           "surface = \"name\" }")
            ft.allow(("path", "surface"), "a mesh file")
            where = Path(ft.string("path", expected="the path of a Gmsh .msh file, "
                                                    "relative to the model file"))
            surface = ft.string("surface", None, "the name of a physical surface of the file")
            key = "path"
        if not str(ft.raw(key)).strip():
            raise ft.error(key, "the path is empty; give the path of a Gmsh .msh file, "
                                "relative to the model file")
        if not where.is_absolute():
            where = Path(t.file).parent / where
        try:
            file_mesh = read_mesh(where, surface)
        except ModelError as exc:  # a wrong or missing surface is an error of `surface`
            field = "surface" if isinstance(exc, SurfaceError) and ft is not mt else key
            raise ft.error(field, str(exc)) from None
    if element is None:
        if kind == "line":
            element = default_kind(2, "frame").name
        elif file_mesh is not None:
            element = default_kind(file_mesh.elements.shape[1]).name
        else:
            element = default_kind(4).name
    ek = KINDS[element]
    if kind == "line" and ek.is_continuum:
        raise t.error("element", f"{element!r} is a continuum element, but the mesh is a "
                                 "line; a line mesh takes "
                                 f"{' or '.join(repr(k) for k in KINDS if KINDS[k].is_frame)}")
    if kind != "line" and ek.is_frame:
        raise t.error("element", f"{element!r} is a frame element, but the mesh is a "
                                 f"{kind}; give a line mesh, or a continuum element "
                                 f"({', '.join(CONTINUUM)})")
    mesh = file_mesh if file_mesh is not None else _mesh(mt, kind, ek)
    material = known[mat]
    if ek.is_continuum:
        for k in ("area", "inertia"):
            if t.has(k):
                raise t.error(k, f"{k} is for frames (beam, truss); a {element!r} body has "
                                 "a thickness")
        thickness = t.number("thickness", 1.0, "the thickness [length] > 0")
        plane = t.string("plane", "stress", "'stress' or 'strain'",
                         choices=("stress", "strain"))
        with passing(t):
            made = fem.continuum(name, mesh, material, element=element,
                                 thickness=thickness, plane=plane)
    else:
        for k in ("thickness", "plane"):
            if t.has(k):
                raise t.error(k, f"{k} is for continua; a {element!r} body has a "
                                 "cross-section area" + (" and inertia" if ek.inertia
                                                         else ""))
        if not ek.inertia and t.has("inertia"):
            raise t.error("inertia", f"a {element} carries axial force only; inertia is for "
                                     f"{', '.join(k + 's' for k in KINDS if KINDS[k].inertia)}")
        area = t.number("area", expected="the cross-section area [length²] > 0")
        inertia = (t.number("inertia", expected="the second moment of area [length⁴] > 0")
                   if ek.inertia else None)
        with passing(t):
            made = fem.frame(name, mesh, material, area=area, inertia=inertia,
                             element=element)
    with passing(t):
        check_geometry(made)
    return made


def _interval(t: Table, key: str) -> list[float]:
    lo, hi = t.numbers(key, 2, expected=f"[{key}min, {key}max]")
    t.coordinates(key, (lo, hi))
    if not lo < hi:
        raise t.error(key, f"[{lo:g}, {hi:g}]: expected [{key}min, {key}max] with "
                           f"{key}min < {key}max")
    return [lo, hi]


def _nodes_limit(g: Table, key: str, what: str, nodes: int) -> None:
    """A generated mesh has at most MAX_NODES nodes (a typo such as n = [40000, 4000]
    would otherwise fill the memory)."""
    if nodes > MAX_NODES:
        shown = f"{nodes:,}" if nodes < 10 ** 30 else integer_text(nodes)
        raise g.error(key, f"{what} would make {shown} nodes; a generated mesh has at most "
                           f"{MAX_NODES:,} nodes")


def _cells(counts) -> str:
    return "[" + ", ".join(integer_text(c) for c in counts) + "]"


def _grid_lines(g: Table, key: str) -> list[float]:
    v = g.numbers(key, None, expected=f"the {key} coordinates of the grid lines, at least "
                                      "two, strictly increasing")
    if len(v) < 2:
        raise g.error(key, f"expected at least two grid lines, got {len(v)}")
    g.coordinates(key, v)
    for i in range(1, len(v)):
        if not v[i] > v[i - 1]:
            raise g.error(key, f"the grid lines must be strictly increasing; entry {i} "
                               f"({v[i]:g}) follows {v[i - 1]:g}")
    return v


def _mesh(mt: Table, kind: str, element) -> fem.Mesh:
    """The generated mesh of ``kind`` for an element kind ``element`` (its cell shape,
    ``element.mesh``: quad, tri, quad8, tri6)."""
    g = mt.table(kind, expected=f"a table with the {kind}'s data")
    cells = element.mesh
    counts = "two cell counts [n1, n2], integers >= 1"
    if kind == "rectangle":
        g.allow(("x", "y", "n"), "a rectangle mesh")
        (x0, x1), (y0, y1) = _interval(g, "x"), _interval(g, "y")
        nx, ny = g.integers("n", 2, expected=counts.replace("n1, n2", "nx, ny"), minimum=1)
        _nodes_limit(g, "n", f"{_cells([nx, ny])} cells", (nx + 1) * (ny + 1))
        with passing(g):
            return fem.rectangle(x0, x1, y0, y1, nx, ny, element=cells)
    if kind in CURVED:
        return _curved(g, kind, cells)
    if kind == "quadrilateral":
        g.allow(("corners", "n"), "a quadrilateral mesh")
        corners = g.points("corners", 4, expected="four corners [[x, y], …] in "
                                                  "counter-clockwise order")
        g.coordinates("corners", [c for p in corners for c in p])
        n1, n2 = g.integers("n", 2, expected=counts, minimum=1)
        _nodes_limit(g, "n", f"{_cells([n1, n2])} cells", (n1 + 1) * (n2 + 1))
        with passing(g, "corners"):
            return quadrilateral(corners, n1, n2, element=cells)
    if kind == "grid":
        g.allow(("x", "y"), "a grid mesh")
        xs, ys = _grid_lines(g, "x"), _grid_lines(g, "y")
        _nodes_limit(g, "y", f"{len(xs):,} × {len(ys):,} grid lines", len(xs) * len(ys))
        with passing(g):
            return grid(xs, ys, element=cells)
    g.allow(("from", "to", "n"), "a line mesh")
    p0 = g.numbers("from", 2, expected="a point [x, y]")
    g.coordinates("from", p0)
    p1 = g.numbers("to", 2, expected="a point [x, y]")
    g.coordinates("to", p1)
    if p0 == p1:
        raise g.error("to", f"the line ends where it starts ({p0}); give two distinct points")
    n = g.integer("n", expected="the number of elements, an integer >= 1", minimum=1)
    _nodes_limit(g, "n", f"{_cells([n])} elements", n + 1)
    with passing(g):
        return fem.line(p0, p1, n)


def _length(g: Table, key: str, default=REQUIRED) -> float:
    v = g.number(key, default, "a length [length] > 0")
    if v is not None:
        g.coordinates(key, [v])
        if not v > 0:
            raise g.error(key, f"expected a length [length] > 0, got {v:g}")
    return v


def _curved(g: Table, kind: str, cells: str) -> fem.Mesh:
    """A disk, half disk, circular segment or ring sector (contactlcp.fem.curved)."""
    from contactlcp.fem.curved import HALF_DISK_SIDES

    g.allow(CURVED[kind], f"a {kind} mesh")
    centre = g.numbers("centre", 2, expected="the centre of the circle [x, y]")
    g.coordinates("centre", centre)
    args: dict = {"centre": centre, "element": cells}
    if kind == "ring_sector":
        args["r_inner"] = _length(g, "r_inner")
        args["r_outer"] = _length(g, "r_outer")
        if not args["r_inner"] < args["r_outer"]:
            raise g.error("r_outer", f"r_outer ({args['r_outer']:g}) must be larger than "
                                     f"r_inner ({args['r_inner']:g})")
        a0 = g.number("angle_from", 0.0, "an angle in degrees")
        a1 = g.number("angle_to", 360.0, "an angle in degrees")
        if not 0 < a1 - a0 <= 360:
            raise g.error("angle_to", f"{a1:g}: expected angle_from < angle_to <= "
                                      f"angle_from + 360 (degrees; angle_from = {a0:g})")
        args["angle_from"], args["angle_to"] = a0, a1
        if g.has("n_wall"):
            args["n_wall"] = g.integer("n_wall", expected="the number of cells through "
                                       "the wall, an integer >= 1", minimum=1,
                                       maximum=MAX_NODES)
    else:
        args["radius"] = _length(g, "radius")
    if kind == "circular_segment":
        args["height"] = _length(g, "height")
        if not args["height"] < 2 * args["radius"]:
            raise g.error("height", f"{args['height']:g}: the height of a segment is < 2 "
                                    f"radius ({2 * args['radius']:g}); a whole disk is "
                                    "mesh = { disk = {...} }")
    if "side" in CURVED[kind]:
        args["side"] = g.string("side", "lower", "the side the arc faces",
                                choices=tuple(HALF_DISK_SIDES))
    least = 4 if kind == "disk" else 3 if kind != "ring_sector" else 1
    args["n"] = g.integer("n", 32, f"the number of cells along the arc, an integer >= "
                                   f"{least}", minimum=least, maximum=MAX_NODES)
    rt = g.table("refine", None, "a table { size = h_min, point = [x, y], growth = 1.2 }")
    if rt is not None:
        rt.allow(("size", "point", "growth", "uniform"), "a refine table")
        size = _length(rt, "size")
        point = rt.numbers("point", 2, None, "a point [x, y] on the arc")
        if point is not None:
            rt.coordinates("point", point)
        growth = rt.number("growth", 1.2, "the ratio of neighbouring element sizes, "
                                          "1 < growth <= 4")
        if not 1 < growth <= 4:
            raise rt.error("growth", f"{growth:g}: expected the ratio of neighbouring "
                                     "element sizes, 1 < growth <= 4")
        uniform = rt.number("uniform", 0.0, "the distance [length] from the point within "
                                            "which the elements keep size, >= 0")
        if uniform < 0:
            raise rt.error("uniform", f"{uniform:g}: expected a distance >= 0")
        args["refine"] = fem.Refine(size, None if point is None else tuple(point), growth,
                                    uniform)
    try:
        return getattr(fem, kind)(**args)
    except FileError:
        raise
    except ModelError as e:
        text = str(e).removeprefix(f"{kind}: ")
        if rt is not None and "refine point" in text:
            raise rt.error("point", text) from None
        if rt is not None and "refine size" in text:
            raise rt.error("size", text) from None
        raise g.error(None, text) from None


def joint(t: Table, model: fem.Model) -> fem.Joint:
    t.allow(("a", "b", "tol"), "a joint")
    a, nodes_a = selections.side(t, "a", model, nodes_required=False)
    b, nodes_b = selections.side(t, "b", model, nodes_required=False)
    if a is b:
        raise t.error("b", f"a joint joins two different bodies; both sides are "
                           f"{quote(a.name)}")
    tol = t.number("tol", None, "a distance > 0 [length]")
    if tol is not None and tol <= 0:
        raise t.error("tol", f"expected a distance > 0 [length], got {tol:g}")
    joint = fem.Joint(a.name, b.name, nodes_a, nodes_b, tol)
    with passing(t):
        fem.number_dofs(fem.Model(model.bodies, [joint]))
    return joint
