"""Each load's resultant beside its nominal value by hand (issue 21, item 4): the nominal
value is the hand formula (pressure × length × thickness along each edge's normal,
density × g × area × thickness, nodal force × nodes, q × length), and it equals the
resultant of the load vector on straight edges and cells."""

import numpy as np
import pytest

from contactlcp import fem
from contactlcp.fem import selection as sel
from contactlcp.fem.nominal import load_resultants


def rows_of(*loads, bodies):
    model = fem.Model(list(bodies), load_cases={"c": list(loads)})
    return load_resultants(model, fem.number_dofs(model))


def plate(element="quad", density=2000.0):
    """4 × 2 m at x 1 … 5, y 2 … 4, 0.1 m thick."""
    return fem.continuum("p", fem.rectangle(1, 5, 2, 4, 4, 2, element),
                         fem.Material(1e9, 0.3, density=density), thickness=0.1)


def test_an_edge_load_by_hand():
    # top y = 4, x 1 … 5 (the edges run right to left): pressure 1e5 → Fy = -1e5 · 4 · 0.1;
    # its centre x = 3: M = 3 · Fy; shear 2e4 counter-clockwise = along -x: Fx = -8000,
    # M = -(4 · Fx) about the origin (y = 4)
    (r,) = rows_of(fem.EdgeLoad("p", "top", pressure=1e5, shear=2e4), bodies=[plate()])
    assert (r.case, r.index, r.body, r.count, r.size) == ("c", 0, "p", 4, 4.0)
    np.testing.assert_allclose(r.nominal, [-8000.0, -40000.0, -120000.0 + 32000.0],
                               rtol=1e-12)
    np.testing.assert_allclose(r.resultant, r.nominal, rtol=1e-12)
    assert r.gross == pytest.approx(4 * 0.1 * np.hypot(1e5, 2e4), rel=1e-12)
    assert r.ratio == pytest.approx(1.0, rel=1e-12)


def test_a_linear_pressure_acts_at_the_trapezoid_s_centroid():
    # right side x = 5, y 2 … 4, q = 1000 y: 2000 → 4000 Pa; F = -0.1 · 2 · 3000 = -600 N
    # along x at y = 2 + 2 (2000 + 2 · 4000) / (3 · 6000) = 2 + 10/9: M = -y F_x
    (r,) = rows_of(fem.EdgeLoad("p", "right", pressure=lambda x, y: 1e3 * y),
                   bodies=[plate()])
    np.testing.assert_allclose(r.nominal, [-600.0, 0.0, 600.0 * (2 + 10 / 9)], rtol=1e-12)
    np.testing.assert_allclose(r.resultant, r.nominal, rtol=1e-12, atol=1e-9)


@pytest.mark.parametrize("element", ["quad", "tri", "quad8", "tri6"])
def test_gravity_by_hand(element):
    # 2000 kg/m³ · (0.3, -9.81) · 8 m² · 0.1 m at the centroid (3, 3)
    (r,) = rows_of(fem.Gravity((0.3, -9.81)), bodies=[plate(element)])
    W = 2000 * 8 * 0.1 * np.array([0.3, -9.81])
    np.testing.assert_allclose(r.nominal, [W[0], W[1], 3 * W[1] - 3 * W[0]], rtol=1e-12)
    np.testing.assert_allclose(r.resultant, r.nominal, rtol=1e-12)
    assert r.size == pytest.approx(8.0, rel=1e-12)


def test_nodal_beam_and_frame_gravity_loads_by_hand():
    beam = fem.frame("b", fem.line((0, 0), (3, 1), 3), fem.Material(1e9, density=7850.0),
                     0.01, 1e-5)
    bar = fem.frame("t", fem.line((0, 5), (3, 6), 3), fem.Material(1e9, density=7850.0),
                    0.01, element="truss")
    rows = rows_of(fem.NodalLoad("b", [1, 2], fy=-1.0, m=5.0),
                   fem.BeamLoad("b", None, qx=(1, 2), qy=(-3, 5)),
                   fem.BeamLoad("t", [1], qx=(1, 2), qy=(-3, 5), axes="global"),
                   fem.Gravity(), bodies=[beam, bar])
    nodal, local, glob, g_beam, g_bar = rows
    # nodes (1, 1/3) and (2, 2/3): M = Σ x fy + m = -1 - 2 + 10
    np.testing.assert_allclose(nodal.nominal, [0.0, -2.0, 7.0], rtol=1e-12)
    L = np.hypot(3, 1)
    c, s = 3 / L, 1 / L
    # local qx 1 → 2 along the axis, qy -3 → 5 across: per element L/3 · (1.5, 1)
    np.testing.assert_allclose(local.nominal[:2], [L * (1.5 * c - s), L * (1.5 * s + c)],
                               rtol=1e-12)
    np.testing.assert_allclose(glob.nominal[:2], [L / 3 * 1.5, L / 3 * 1.0], rtol=1e-12)
    for r in (g_beam, g_bar):
        np.testing.assert_allclose(r.nominal[:2], [0.0, -7850 * 0.01 * L * 9.81], rtol=1e-12)
        assert r.size == pytest.approx(L, rel=1e-12)
    np.testing.assert_allclose(g_beam.nominal[2], -7850 * 0.01 * L * 9.81 * 1.5, rtol=1e-12)
    for r in rows:
        np.testing.assert_allclose(r.resultant, r.nominal, rtol=1e-12, atol=1e-12)
        assert r.ratio == pytest.approx(1.0, rel=1e-12)


def test_the_ring_s_inner_arc_within_a_box_by_hand():
    """-24,000 N, as tests/fem/test_selection.py explains; the loaded length is the
    polygon's, 6 · 2 · 0.5 sin 5° = 0.522934 m, and pressure × it × thickness is the gross
    25,100.9 N, more than the resultant (the forces of the edges partly cancel sideways).
    On quadratic cells the pressure's resultant is the same (the chord's, exactly), the
    weight differs by the cells' curved sides: +0.51 % at 10° per cell."""
    for element in ("quad", "quad8"):
        mesh = fem.ring_sector((0.0, 0.0), 0.5, 0.6, 180.0, 360.0, n=18, n_wall=2,
                               element=element)
        ring = fem.continuum("ring", mesh, fem.Material(2e11, 0.3, density=7850.0),
                             thickness=0.02)
        e = sel.intersect_edges(ring, "inner", sel.nodes_in_box(ring, -0.26, 0.26,
                                                                -np.inf, -0.4))
        pressure, weight = rows_of(fem.EdgeLoad("ring", e, 2.4e6), fem.Gravity(),
                                   bodies=[ring])
        assert pressure.nominal[1] == pytest.approx(-24_000.0, rel=1e-9)
        assert pressure.resultant[1] == pytest.approx(-24_000.0, rel=1e-9)
        assert pressure.ratio == pytest.approx(1.0, rel=1e-12)
        assert pressure.size == pytest.approx(6 * np.sin(np.radians(5)), rel=1e-12)
        assert pressure.gross == pytest.approx(2.4e6 * 0.02 * 6 * np.sin(np.radians(5)),
                                               rel=1e-12)
        # the polygon of 18 corner points on each arc: (n/2) sin(2π/n) (ro² - ri²) / 2
        area = 18 * np.sin(np.radians(10)) * (0.36 - 0.25) / 2
        assert weight.nominal[1] == pytest.approx(-7850 * 9.81 * area * 0.02, rel=1e-12)
        expected = 1.0 if element == "quad" else 1.0050931
        assert weight.ratio == pytest.approx(expected, rel=1e-7)


def test_the_ratio_of_a_couple_and_of_a_load_that_cancels():
    ring = fem.continuum("ring", fem.ring_sector((0.0, 0.0), 0.5, 0.6, n=18, n_wall=2),
                         fem.Material(2e11, 0.3), thickness=0.02)
    p = plate()
    # a pressure all round the inner circle sums to nothing: no ratio
    (r,) = rows_of(fem.EdgeLoad("ring", "inner", 2.4e6), bodies=[ring])
    assert np.isnan(r.ratio) and abs(r.nominal[:2]).max() < 1e-9 * r.gross
    # ±1 N at x = 1 and x = 5 (nodes 0 and 4): a couple of -4 N·m, compared by its moment
    (r,) = rows_of(fem.NodalLoad("p", [0, 4], fy=[1.0, -1.0]), bodies=[p])
    np.testing.assert_allclose(r.nominal, [0.0, 0.0, -4.0], atol=1e-15)
    assert r.ratio == pytest.approx(1.0, rel=1e-12)
