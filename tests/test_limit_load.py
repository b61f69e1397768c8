"""A planned collapse is the answer, not an alarm (issue 21, item 6): a load history whose
open-ended last stage (``until = "mechanism"``) reaches its collapse says "Limit load
reached: λ* = …" in the console and in the report, under no MECHANISM banner, with exit
code 0; a mechanism inside a closed stage stays the alarm it is (exit code 2).

examples/retaining_wall_staged.toml by hand: the base (f = 1) slides when the backfill
thrust λ* · 72,000 N reaches f W = 148,800 N: λ* = 2.0667 (the path: 2.06667)."""

import re
from pathlib import Path

import pytest

from contactlcp.cli import main
from contactlcp.io import load_model

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
WALL = EXAMPLES / "retaining_wall_staged.toml"
LAMBDA = 1.0 * 24_000 * 6.2 / 72_000                    # f W / P = 2.0667


@pytest.fixture(scope="module")
def wall(tmp_path_factory):
    """The wall solved by ``contactlcp solve --report``: exit code, console, page."""
    import contextlib
    import io
    folder = tmp_path_factory.mktemp("wall")
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(["solve", str(WALL), "--report", str(folder / "wall.html"),
                     "--no-figures"])
    page = (folder / "wall.html").read_text(encoding="utf-8")
    return code, out.getvalue(), err.getvalue(), page


def test_the_console_says_limit_load_reached_not_mechanism(wall):
    code, out, err, _ = wall
    assert code == 0 and err == ""
    assert re.search(r"^load history: limit load reached after 3 stages, \d+ events", out,
                     re.M), out
    assert re.search(r"^stage 3 \('overload'\): limit load reached, \d+ events", out, re.M)
    assert (f"\nLimit load reached: λ* = {LAMBDA:.4g} (backfill): body 'wall' slides "
            "along -x\n") in out
    assert "Limit load reached: λ* = 2.067 (backfill)" in out
    assert "mechanism after" not in out and "): mechanism, " not in out


def test_the_report_states_the_limit_load_under_no_mechanism_banner(wall):
    _, _, _, page = wall
    banner = re.search(r'<div class="verdict status-(\w+)"><p><span class="status">'
                       r'([^<]*)</span></p><p>([^<]*)</p>', page)
    assert banner is not None
    kind, label, message = banner.groups()
    assert (kind, label) == ("limit", "limit load reached")
    assert message == ("Limit load reached: λ* = 2.067 (backfill): body &#x27;wall&#x27; "
                       "slides along -x.")
    assert 'class="verdict status-mechanism"' not in page
    # the limit is shown like a solution (green), not like a warning (amber)
    assert re.search(r"\.status-solved,\.status-limit\{border-color:var\(--ok\)", page)
    # the stage that ends there, in the stages table
    assert "<td>limit load reached</td>" in page and "<td>mechanism</td>" not in page


def test_the_history_still_knows_it_ended_on_the_mechanism_of_its_last_stage():
    hist = load_model(WALL).solve()
    assert hist.status == "mechanism" and hist.success and hist.limit_reached
    assert hist.stages[-1].limit_reached and not hist.stages[0].limit_reached
    assert hist.load_factor == pytest.approx(LAMBDA, rel=1e-4)


def test_a_mechanism_inside_a_closed_stage_stays_an_alarm(tmp_path, capsys):
    # the wall's overload as a closed stage to 3 × the backfill: it slides at 2.0667
    text = WALL.read_text().replace('grow = { backfill = 1.0 }\nuntil = "mechanism"',
                                    "factors = { backfill = 3.0 }")
    path = tmp_path / "wall_closed.toml"
    path.write_text(text)
    assert main(["solve", str(path), "--report", str(tmp_path / "r.html"),
                 "--no-figures"]) == 2
    out = capsys.readouterr().out
    assert re.search(r"^load history: mechanism after 3 stages", out, re.M)
    assert "Mechanism in stage 3 ('overload') at t = 0.5333 " in out   # (2.0667 − 1) / 2
    assert "Limit load reached" not in out
    page = (tmp_path / "r.html").read_text(encoding="utf-8")
    assert 'class="verdict status-mechanism"' in page and "status-limit\"" not in page
