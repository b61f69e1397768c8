"""Contact interfaces of a model file (``[[interfaces]]``; docs/model-format.md):
``contactlcp.Interface``, with the sign conventions of method.md §2 (the normal points
from side B into side A)."""

from __future__ import annotations

from contactlcp.contact.pairs import MAX_FRICTION, Interface, build_pairs
from contactlcp.io import selections
from contactlcp.io.expressions import ExpressionError, compile_expression
from contactlcp.io.fields import Table, passing

__all__ = ["interface", "INTERFACE_KEYS"]

INTERFACE_KEYS = ("name", "a", "b", "friction", "tresca", "gap", "normal", "base_point",
                  "match_tol")


def interface(t: Table, model, dofmap, earlier: list) -> Interface:
    """An interface of ``[[interfaces]]`` (names unique among ``earlier``), tried on the
    model: its pairs are built once here."""
    t.allow(INTERFACE_KEYS, "an interface")
    name = t.string("name", expected="a unique interface name (text)")
    if any(i.name == name for i in earlier):
        raise t.error("name", f"an interface named {name!r} is defined twice; give every "
                              "interface a unique name")
    a, nodes_a = selections.side(t, "a", model, nodes_required=True)
    b, nodes_b = (selections.side(t, "b", model, nodes_required=True) if t.has("b")
                  else (None, None))                  # no side b: a rigid base
    expected_f = (f"a friction coefficient 0 <= f <= {MAX_FRICTION:g} (0: frictionless), or "
                  "\"rough\" (no slip)")
    if t.raw("friction", None) == "rough":
        friction = "rough"
    else:
        friction = t.number("friction", 0.0, expected_f)
        if not 0.0 <= friction <= MAX_FRICTION:
            raise t.error("friction", f"{friction:g} is not {expected_f}" + (
                "; for contact without slip write friction = \"rough\""
                if friction > MAX_FRICTION else ""))
    tresca = t.number("tresca", None, "a limit shear stress [stress] >= 0")
    if isinstance(t.raw("gap", None), str):
        text = t.raw("gap")
        try:
            gap = compile_expression(text)
        except ExpressionError as exc:
            raise t.error("gap", f"{exc}; expected an expression of x and y such as "
                                 "\"x**2 / (2 * 0.1)\"") from None
    else:
        gap = t.number_or_numbers("gap", None, "an initial gap [length] >= 0: a number, one "
                                               "per node of side a, or an expression of x, y")
    normal = t.numbers("normal", 2, None, "a vector [nx, ny] pointing from side b into "
                                          "side a")
    base_point = t.numbers("base_point", 2, None, "a point [x, y] on the rigid base")
    if base_point is not None and b is not None:
        raise t.error("base_point", "base_point is for a rigid base (an interface without "
                                    "b); this interface has side b")
    match_tol = t.number("match_tol", 0.05, "a fraction of the element size > 0")
    iface = Interface(name, a.name, nodes_a, None if b is None else b.name, nodes_b,
                      friction=friction, tresca=tresca,
                      normal=None if normal is None else tuple(normal), gap=gap,
                      base_point=None if base_point is None else tuple(base_point),
                      match_tol=match_tol)
    with passing(t):
        build_pairs(model, dofmap, [iface])
    return iface
