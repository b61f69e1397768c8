"""Pairs whose dense matrices cannot fit in the machine's memory are bad input, found
before anything large is allocated (contact/budget.py, issue 27): a mortar interface of
100,001 × 100,000 nodes failed after 3 s with a MemoryError of 74.5 GiB."""

import pytest

import contactlcp
from contactlcp import fem, memory
from contactlcp.contact import Interface
from contactlcp.contact.budget import dense_bytes, largest_fitting, mortar_bytes
from contactlcp.errors import ModelError
from contactlcp.verify.models import bar_on_base


def test_the_estimates_match_what_was_measured():
    # docs/large-models.md: 6.1 GB measured at 4000 pairs with friction (R, the LCP
    # matrix and Lemke's basis), about 8000 pairs in 24 GB
    assert dense_bytes(4000, 4000) == 8 * (8000 ** 2 + 5 * 12000 ** 2)
    assert dense_bytes(4000, 4000) == pytest.approx(6.1e9, rel=0.05)
    assert largest_fitting(24e9) == pytest.approx(8000, rel=0.05)
    # the dense mortar matrix of the MemoryError: 100,001 × 100,000 doubles = 74.5 GiB
    assert mortar_bytes(100_001, 100_000) / 2 ** 30 == pytest.approx(74.5, abs=0.05)
    total, available = memory.machine_bytes()
    assert total is None or 0 < (available or 0) <= total


def blocks_mortar():
    """A block of 4 cells on one of 5 (non-matching: mortar), 2 m wide, f = 0.3. Side A
    (the block, nodes 0.5 m apart) is the coarser one, so it keeps the multipliers (a
    finer side A is swapped with B: contact/pairs.py)."""
    model = fem.Model()
    mat = fem.Material(1e9, 0.2)
    model.add(fem.continuum("lower", fem.rectangle(0.0, 2.0, -1.0, 0.0, 5, 1), mat))
    model.add(fem.continuum("upper", fem.rectangle(0.0, 2.0, 0.0, 1.0, 4, 1), mat))
    model.fix("lower", "bottom", "uv")
    model.add_load(fem.EdgeLoad("upper", "top", pressure=1e5))
    return contactlcp.ContactModel(model, [Interface("joint", "upper", "bottom", "lower",
                                                     "top", friction=0.3)])


def test_a_mortar_interface_too_large_for_the_memory_is_bad_input(monkeypatch):
    assert contactlcp.prepare(blocks_mortar()).pairs.m == 5          # it fits here
    # a machine of 9 kB: 5 pairs with friction need 8 (10² + 5 · 15²) = 9800 bytes
    monkeypatch.setattr(memory, "machine_bytes", lambda: (9_000, 6_000))
    assert dense_bytes(5, 5) == 9_800 and largest_fitting(9_000) == 4
    with pytest.raises(ModelError) as e:
        contactlcp.prepare(blocks_mortar())
    assert str(e.value) == (
        "interface 'joint' (side A on body 'upper', side B on body 'lower'): its 5 pairs "
        "(one per node of side A) and their mortar weights (a 5 × 6 matrix) need about "
        "9.8 kB of memory, more than this machine has (9 kB, 6 kB available now): the "
        "dense matrices grow as the square of the pairs, so about 4 pairs with friction "
        "fit in it. The mesh along the interface bounds them: side A has 5 nodes spaced "
        "about 0.5 over 2, side B 6 nodes spaced about 0.4 over 2. Mesh the interface more "
        "coarsely (fewer nodes on side A), or give side A only the part that can touch.")


def test_all_pairs_are_checked_before_the_factorization(monkeypatch):
    # the bar on its rigid base (node to node): 16 pairs need 8 (32² + 5 · 48²) bytes
    monkeypatch.setattr(memory, "machine_bytes", lambda: (50_000, None))
    import contactlcp.contact.stiffness as stiffness

    def never(*args, **kw):
        raise AssertionError("factorized before the size was checked")
    monkeypatch.setattr(stiffness, "link_operator", never)
    with pytest.raises(ModelError, match=(
            r"^the 16 contact pairs \('base': 16\) need about 100 kB of memory, more than "
            r"this machine has \(50 kB\): .* so about 11 pairs with friction fit in it\. The "
            r"meshes along the interfaces bound them: side A of interface 'base' has 16 "
            r"nodes spaced about 16\.2 over 244\.")):
        contactlcp.prepare(bar_on_base(16))
    # where the machine's memory cannot be read nothing is refused
    monkeypatch.undo()
    monkeypatch.setattr(memory, "machine_bytes", lambda: (None, None))
    assert contactlcp.prepare(bar_on_base(16)).pairs.m == 16


MORTAR_TOML = """
[materials.m]
E = 1e9
nu = 0.2
[[bodies]]
name = "lower"
material = "m"
element = "q4"
plane = "strain"
mesh = { rectangle = { x = [0.0, 2.0], y = [-1.0, 0.0], n = [4, 1] } }
[[bodies]]
name = "upper"
material = "m"
element = "q4"
plane = "strain"
mesh = { rectangle = { x = [0.0, 2.0], y = [0.0, 1.0], n = [5, 1] } }
[[supports]]
body = "lower"
nodes = "bottom"
dofs = "uv"
[[loads]]
type = "edge"
body = "upper"
edges = "top"
pressure = 1.0e5
[[interfaces]]
name = "joint"
a = { body = "upper", nodes = "bottom" }
b = { body = "lower", nodes = "top" }
friction = 0.3
"""


def test_the_command_line_says_it_as_bad_input_before_solving(tmp_path, capsys, monkeypatch):
    from contactlcp.cli import main
    path = tmp_path / "mortar.toml"
    path.write_text(MORTAR_TOML)
    monkeypatch.setattr(memory, "machine_bytes", lambda: (10_000, 6_000))
    for command in (["check", str(path)], ["solve", str(path), "--out", str(tmp_path / "o")]):
        assert main(command) == 1
        err = capsys.readouterr().err
        assert err.startswith(f"error: {path}: interfaces[0]: interface 'joint' (side A on "
                              "body 'upper', side B on body 'lower'): its 6 pairs")
        assert "need about 14.1 kB of memory, more than this machine has (10 kB" in err
    assert not (tmp_path / "o" / "summary.json").exists()
