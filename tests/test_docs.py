"""The Python on the documentation pages runs, and prints what the pages say.

The convention (also written at the top of docs/getting-started.md, in a comment):

* Every ```` ```python ```` block of a page runs, in page order, in one namespace per
  page, with a temporary folder as the working directory that holds a copy of
  ``examples/`` (so ``load_model("examples/...")`` works as on the page). A block that
  cannot run (``M`` and ``q`` stand for your data) has ``<!-- doc-test: skip -->`` on the
  line before its fence.
* A comment line ``# -> VALUE`` right after an expression is what the expression shows
  (its ``repr``); lines ``#    more`` (``#`` and at least three spaces) continue VALUE,
  joined with one space. The comparison is doctest-like but numeric: every number is
  compared with the tolerance its written digits give (half a unit in the last digit
  shown, and at least 1e-9 relative), ``...`` matches any text, runs of white space are
  one space, and numpy's scalar wrappers (``np.float64(632373.0)``) count as the bare
  number. Any other comment is a remark and is not compared.
* ```` ```text ```` blocks (console transcripts of ``contactlcp solve``, ``demo``, …) are
  illustrative and not compared whole: other work changes the console lines. Their key
  numbers are checked in ``test_key_numbers_of_*`` below, by a pattern that must match
  both the page and the command's output with the same captured values.

Pages: README.md, docs/getting-started.md, docs/model-format.md (its TOML is checked by
tests/io/test_docs.py).
"""

from __future__ import annotations

import ast
import contextlib
import io
import math
import os
import re
import shutil
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGES = ["README.md", "docs/getting-started.md", "docs/model-format.md"]
SKIP = "<!-- doc-test: skip -->"

FENCE = re.compile(r"^```python\n(.*?)^```", re.S | re.M)
NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
NP_SCALAR = re.compile(r"np\.(?:float|int|uint|bool_?|complex)\d*\(([^()]*)\)")


def blocks(page: str) -> list[tuple[int, str]]:
    """(line number, source) of the python blocks of a page that run."""
    text = (ROOT / page).read_text(encoding="utf-8")
    found = []
    for m in FENCE.finditer(text):
        before = text[:m.start()].rstrip("\n").rsplit("\n", 1)[-1].strip()
        if before != SKIP:
            found.append((text.count("\n", 0, m.start()) + 2, m.group(1)))
    return found


def expectations(source: str) -> dict[int, str]:
    """{line of the last line of an expression: the VALUE its ``# -> VALUE`` shows}"""
    lines = source.split("\n")
    tree = ast.parse(source)
    found = {}
    for node in tree.body:
        end = node.end_lineno  # 1-based; lines[end] is the line after the statement
        if end < len(lines) and lines[end].strip().startswith("# ->"):
            if not isinstance(node, ast.Expr):
                raise AssertionError(f"line {end + 1}: '# ->' after a statement that is "
                                     "not an expression")
            value = [lines[end].strip()[4:].strip()]
            k = end + 1
            while k < len(lines) and re.match(r"#\s{3,}\S", lines[k].strip()):
                value.append(lines[k].strip()[1:].strip())
                k += 1
            found[end] = " ".join(value)
    return found


def _tolerance(written: str) -> float:
    """Half a unit in the last digit of ``written`` (``0.39`` → 0.005, ``3.1e-15`` →
    5e-17, ``632373`` → 0.5)."""
    mantissa, _, exponent = written.lower().partition("e")
    decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
    return 0.5 * 10.0 ** (int(exponent or 0) - decimals)


def matches(expected: str, shown: str) -> bool:
    """``shown`` (a repr) against the page's ``expected``, as the module docstring says:
    the page becomes a pattern (text literal, ``...`` any text, a capture per number) that
    must match the whole of ``shown``; the captured numbers are then compared."""
    shown = re.sub(r"\s+", " ", NP_SCALAR.sub(r"\1", shown).strip())
    expected = re.sub(r"\s+", " ", expected.strip())
    texts, numbers = NUMBER.split(expected), NUMBER.findall(expected)
    pattern = "".join(".*?".join(re.escape(t) for t in text.split("..."))
                      + (f"({NUMBER.pattern})" if i < len(numbers) else "")
                      for i, text in enumerate(texts))
    m = re.fullmatch(pattern, shown, re.S)
    return m is not None and all(_close(e, s) for e, s in zip(numbers, m.groups()))


def _close(expected: str, shown: str) -> bool:
    e, s = float(expected), float(shown)
    if math.isnan(e) or math.isnan(s):
        return math.isnan(e) and math.isnan(s)
    return abs(e - s) <= max(_tolerance(expected), 1e-9 * abs(e)) * (1 + 1e-12)


# --- the comparison itself ---------------------------------------------------------

@pytest.mark.parametrize("expected, shown, ok", [
    ("(632373, -150000)", "(632373, -150000)", True),
    ("(632373.0, -150000.0)", "(np.float64(632372.9999999934), np.float64(-150000.0))",
     True),
    ("(632373.0, -150000.0)", "(np.float64(632372.9), np.float64(-150000.0))", False),
    ("7.5e-15", "3.1e-15", False),
    ("3.1e-15", "3.14e-15", True),
    ("('solved', 3, True)", "('solved', 3, True)", True),
    ("('solved', 3, True)", "('solved', 4, True)", False),
    ("('solved', 3, True)", "('failed', 3, True)", False),
    ("'Solved in 3 steps (...): 39 pairs stick'", "'Solved in 3 steps (x 1 y): 39 pairs stick'",
     True),
    ("'Solved in 3 steps (...): 39 pairs stick'", "'Solved in 3 steps (x 1 y): 38 pairs stick'",
     False),
    ("{'open': 0, 'stick': 39, 'slip': 2}", "{'open': 0, 'stick': 39,  'slip': 2}", True),
    ("[1, 2]", "[1, 2, 3]", False),
])
def test_the_comparison_is_numeric_with_the_digits_written(expected, shown, ok):
    assert matches(expected, shown) is ok


def test_expectations_are_read_after_expressions_with_continuation_lines():
    source = ("x = 2\nx + 1\n# -> 3\nmsg = 'a b'\nmsg\n# -> 'a\n#    b'\n"
              "x  # a remark, not compared\n")
    assert expectations(source) == {2: "3", 5: "'a b'"}


# --- the pages -----------------------------------------------------------------------

@pytest.fixture()
def workdir(tmp_path, monkeypatch):
    shutil.copytree(ROOT / "examples", tmp_path / "examples",
                    ignore=shutil.ignore_patterns("__pycache__"))
    monkeypatch.chdir(tmp_path)
    return tmp_path


def run_page(page: str) -> int:
    """Run the page's blocks; returns the number of compared values. An assertion names
    the page line."""
    import matplotlib
    matplotlib.use("Agg")
    namespace: dict = {"__name__": "__doc__"}
    compared = 0
    for start, source in blocks(page):
        expected = expectations(source)
        tree = ast.parse(source)
        for node in tree.body:
            line = start + node.lineno - 1
            code = ast.unparse(node)
            with contextlib.redirect_stdout(io.StringIO()):
                if node.end_lineno in expected:
                    value = eval(compile(ast.Expression(node.value), page, "eval"),
                                 namespace)
                    shown = repr(value)
                    assert matches(expected[node.end_lineno], shown), (
                        f"{page}, line {line}: {code}\n  the page shows: "
                        f"{expected[node.end_lineno]}\n  it gives:       {shown}")
                    compared += 1
                else:
                    exec(compile(ast.Module([node], []), page, "exec"), namespace)
    return compared


def test_getting_started_runs_and_shows_its_values(workdir):
    assert run_page("docs/getting-started.md") >= 8
    # the pictures of §6 and the files of write_results are where the page says
    assert {p.name for p in (workdir / "out").iterdir()} >= {
        "contact_stress.png", "deformed_shape.png", "load_path.png"}
    assert (workdir / "results" / "footing" / "contact.csv").is_file()


def test_readme_runs_and_shows_its_values(workdir):
    run_page("README.md")


def test_model_format_runs(workdir):
    run_page("docs/model-format.md")


def test_every_page_has_python_that_runs():
    # README: the analysis, the load history, the model file (the LCP engine's block is
    # skipped: M and q are yours); getting-started §3, §4, §5 (events, files), §6
    assert [len(blocks(p)) for p in PAGES] == [3, 5, 1]


# --- key numbers of the console transcripts (```text blocks) -------------------------

def _transcript(page: str, start: str) -> str:
    """The ```text block of the page that begins with ``start``."""
    text = (ROOT / page).read_text(encoding="utf-8")
    found = [b for b in re.findall(r"^```text\n(.*?)^```", text, re.S | re.M)
             if b.startswith(start)]
    assert len(found) == 1, f"{page}: {len(found)} transcripts begin with {start!r}"
    return found[0]


def _same_key_numbers(page_text: str, output: str, patterns: list[str]):
    """Each pattern must match the page's transcripts and the output, with the same
    captured values (numbers to the digits the page writes). Round-off values have
    their own checks."""
    for pattern in patterns:
        on_page = re.findall(pattern, page_text)
        got = re.findall(pattern, output)
        assert on_page, f"the page lost the line of {pattern!r}"
        assert got, f"the output has no line of {pattern!r}:\n{output[-3000:]}"
        first_page = on_page[0] if isinstance(on_page[0], tuple) else (on_page[0],)
        first_got = got[0] if isinstance(got[0], tuple) else (got[0],)
        for e, s in zip(first_page, first_got):
            ok = _close(e, s) if NUMBER.fullmatch(e) and NUMBER.fullmatch(s) else e == s
            assert ok, f"{pattern!r}: the page shows {e}, the output {s}"


def _cli(*args) -> str:
    from contactlcp.cli import main
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        code = main(list(args))
    assert code == 0, out.getvalue()[-3000:]
    return out.getvalue()


def test_key_numbers_of_the_demo(workdir):
    output = _cli("demo", "--out", "demo")
    page = _transcript("docs/getting-started.md", "ContactLCP demo:")
    _same_key_numbers(page, output, [
        r"algorithm 'compression': solved in (\d+) steps",
        r"algorithm 'load': solved in (\d+) steps",
        r"\(Lemke, covering 1 on normal links\)\): (\d+) pairs stick, (\d+) slip, (\d+) are open",
        r"largest normal stress sigma_n\s+(\S+) (?:k|M)?Pa at pair (\d+)",
        r"steps (\d+) and (\d+) \(the seed's program: (\d+)\)",
        r"gap couple\s+(\S+)",
    ])
    # the agreement of the two algorithms is round-off: on the page and in the output
    pattern = r"max \|x_n diff\| / max x_n = (\S+),"
    assert float(re.search(pattern, page).group(1)) < 1e-13
    assert float(re.search(pattern, output).group(1)) < 1e-13
    assert sorted(p.name for p in (workdir / "demo").iterdir()) == [
        "contact_compression.csv", "contact_load.csv", "summary.json"]


def test_key_numbers_of_solve_and_of_a_load_history(workdir):
    page = _transcript("docs/getting-started.md",
                       "examples/footing/footing.toml: Strip footing on soil (Gmsh mesh)\n"
                       "  model:")
    output = _cli("solve", "examples/footing/footing.toml")
    _same_key_numbers(page, output, [
        r"algorithm 'compression': solved in (\d+) steps",
        r"(\d+) pairs stick, (\d+) slip, (\d+) are open",
        r"largest normal stress sigma_n\s+(\S+) (?:k|M)?Pa",
        r"zones: (\d+) pairs stick, (\d+) slip, (\d+) are open",
        r"ΣN (\d+) N, ΣT (-?\d+) N; N acts at \((\S+), 0\)",
    ])
    output = _cli("solve", "examples/footing/footing_sliding.toml")
    page = _transcript("docs/getting-started.md", "examples/footing/footing_sliding.toml:")
    _same_key_numbers(page, output, [
        r"load history: limit load reached after (\d+) stages, (\d+) events",
        r"Limit load reached: λ\* = (\S+) \(push\)",
        r"factors: push 0 → (\S+),",
        # the final state: the line of the interface that slides on every pair
        r"base +0 pairs stick, \d+ slip, 0 are open; closed length \S+ m; ΣN (\d+) N, "
        r"ΣT (-?\d+) N; .*friction mobilised 100\.0 %",
    ])


def test_the_verify_counts_on_the_pages_are_those_of_the_committed_verification():
    import csv
    with open(ROOT / "docs" / "verification.csv", encoding="utf-8") as fh:
        verdicts = [row["pass"] for row in csv.DictReader(fh)]
    passed, info = verdicts.count("yes"), verdicts.count("info")
    assert verdicts.count("no") == 0
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    guide = (ROOT / "docs" / "getting-started.md").read_text(encoding="utf-8")
    assert f"`contactlcp verify` ({passed} checks," in readme
    assert f"`{passed} passed, 0 failed ({info} rows for comparison only)`" in guide
    # and one time for a whole run on both pages
    assert re.search(r"contactlcp verify` \(\d+ checks, about (\d+) s\)", readme).group(1) \
        == re.search(r"contactlcp verify\s+# about (\d+) s", guide).group(1)


def test_model_format_lists_every_example_file_once():
    page = (ROOT / "docs" / "model-format.md").read_text(encoding="utf-8")
    listed = re.findall(r"^\| `([\w/]+\.toml)` \|", page, re.M)
    files = sorted(p.relative_to(ROOT / "examples").as_posix()
                   for p in (ROOT / "examples").rglob("*.toml"))
    assert sorted(listed) == files


def test_verify_help_names_every_case_and_the_figures(capsys):
    from contactlcp.cli import main
    from contactlcp.verify.suite import CASES
    with pytest.raises(SystemExit):
        main(["verify", "--help"])
    text = re.sub(r"\s+", " ", capsys.readouterr().out)
    assert "figures" in text and ".png" in text
    assert all(name in text for name in CASES), [n for n in CASES if n not in text]
