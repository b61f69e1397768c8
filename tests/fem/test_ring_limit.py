"""The ring sector's node limit names the parameter that caused it (issue 27): before,
every case said "ring_sector: n=40 would make about …" although n was small and the
grading or the wall made the nodes."""

import pytest

from contactlcp import fem
from contactlcp.errors import ModelError
from contactlcp.fem.curved import Refine

RING = dict(centre=(0.0, 0.0), r_inner=0.9, r_outer=1.0, angle_from=0.0, angle_to=90.0)


@pytest.mark.parametrize("given,said", [
    (dict(n=40, n_wall=10 ** 6), "ring_sector: n_wall=1000000 would make about 41,000,041"),
    (dict(n=4000, r_inner=1e-3, angle_to=10.0),
     "ring_sector: n=4000 with a wall 0.999 thick (about 22,895 square elements through it"),
    (dict(n=2_000_000), "ring_sector: n=2000000 would make about"),
])
def test_the_limit_names_its_cause(given, said):
    with pytest.raises(ModelError) as err:
        fem.ring_sector(**{**RING, **given})
    assert said in str(err.value)
    assert "a generated mesh has at most 10,000,000 nodes" in str(err.value)


def test_a_grading_that_makes_the_nodes_is_named(monkeypatch):
    """At the real limit (10 M nodes) such a grading takes a minute to count: the limit is
    lowered here, the rule is the same."""
    from contactlcp.fem import curved
    monkeypatch.setattr(curved, "MAX_NODES", 2000)
    with pytest.raises(ModelError) as err:
        fem.ring_sector(**RING, n=40, refine=Refine(size=1e-4, growth=1.02))
    assert ("ring_sector: refine (size=0.0001, growth=1.02) with 513 nodes along the arc "
            "would make about 79,515 nodes") in str(err.value)


def test_a_grading_far_over_the_limit_is_refused_from_a_sample_of_the_lines(monkeypatch):
    """Counting the cells through the wall along each of 85,895 arc nodes took 56 s
    before the limit said no; a sample of the lines (the finest, near the refine point,
    among them) bounds the count from below and refuses it after a few dozen."""
    from contactlcp.fem import curved
    calls = []
    real = curved._fractions
    monkeypatch.setattr(curved, "_fractions",
                        lambda *a, **k: calls.append(1) or real(*a, **k))
    with pytest.raises(ModelError) as err:
        fem.ring_sector(**RING, n=40, refine=Refine(size=1.1e-6, growth=1.0001))
    assert ("ring_sector: refine (size=1.1e-06, growth=1.0001) with 85,895 nodes along the "
            "arc would make about 1,985,806,505 nodes") in str(err.value)
    assert len(calls) <= 100
    calls.clear()                                   # a mesh within the limit: every line
    mesh = fem.ring_sector(**RING, n=40, refine=Refine(size=1e-4, growth=1.1))
    assert mesh.n_nodes == 7203 and len(calls) >= 200


@pytest.mark.parametrize("generator,given,count", [
    (fem.disk, dict(centre=(0.0, 0.0), radius=1.0, n=40), "9,041,630,798"),
    (fem.half_disk, dict(centre=(0.0, 1.0), radius=1.0, n=40), "1,308,206,716"),
])
def test_the_disks_refuse_a_grading_far_over_the_limit_quickly_and_name_it(
        monkeypatch, generator, given, count):
    """The disk took 113 s to say no to this grading, and blamed n=40."""
    from contactlcp.fem import curved
    calls = []
    real = curved._fractions
    monkeypatch.setattr(curved, "_fractions",
                        lambda *a, **k: calls.append(1) or real(*a, **k))
    with pytest.raises(ModelError) as err:
        generator(**given, refine=Refine(size=1.1e-6, growth=1.0001))
    name = generator.__name__
    assert (f"{name}: refine (size=1.1e-06, growth=1.0001) with n=40 would make about "
            f"{count} nodes") in str(err.value)
    assert len(calls) <= 100
