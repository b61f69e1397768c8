"""``contactlcp study --out D`` keeps to the output-folder rules (issue 27): study.json is
its manifest, a re-run removes what the earlier one listed (figures, study_report.html),
files are replaced and never written through a link, a folder of the user's is refused,
and an interrupted study keeps its finished cases, marked incomplete, with exit 130."""

import csv
import json
from pathlib import Path

from contactlcp.cli import main
from contactlcp.study import runner

FOOTING = Path(__file__).resolve().parents[2] / "examples" / "footing" / "footing.toml"
VARY = ["--vary", "interfaces.base.friction=0.3:0.5:3"]


def study(out, *extra) -> int:
    return main(["study", str(FOOTING), *VARY, "--out", str(out), "--serial", *extra])


def rows_of(out: Path) -> list[dict]:
    with open(out / "study.csv") as fh:
        return list(csv.DictReader(fh))


def test_a_rerun_removes_the_figures_and_report_of_the_earlier(tmp_path):
    assert study(tmp_path, "--report") == 0
    first = json.loads((tmp_path / "study.json").read_text())
    assert "study_report.html" in first["files"] and first["complete"] is True
    pngs = [n for n in first["files"] if n.endswith(".png")]
    assert pngs and all((tmp_path / n).exists() for n in pngs)
    (tmp_path / "mine.png").write_text("the user's")
    assert study(tmp_path, "--no-figures") == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mine.png", "study.csv",
                                                          "study.json"]
    assert json.loads((tmp_path / "study.json").read_text())["files"] == ["study.json",
                                                                          "study.csv"]
    assert len(rows_of(tmp_path)) == 3


def test_a_link_at_study_csv_is_replaced_not_written_through(tmp_path):
    out = tmp_path / "out"
    assert study(out, "--no-figures") == 0
    target = tmp_path / "my_table.csv"
    target.write_text("the user's")
    (out / "study.csv").unlink()
    (out / "study.csv").symlink_to(target)
    assert study(out, "--no-figures") == 0
    assert target.read_text() == "the user's"
    assert not (out / "study.csv").is_symlink() and len(rows_of(out)) == 3


def test_a_folder_of_the_users_is_refused_before_any_case(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(runner, "solve_case", lambda *a, **k: 1 / 0)
    (tmp_path / "results.xlsx").write_text("the user's")
    assert study(tmp_path) == 1
    assert "holds files that contactlcp did not write" in capsys.readouterr().err
    assert [p.name for p in tmp_path.iterdir()] == ["results.xlsx"]


def test_ctrl_c_keeps_the_finished_cases_marked_incomplete(tmp_path, capsys, monkeypatch):
    real = runner.solve_case
    calls = []

    def interrupted_at_the_third(*args, **kwargs):
        calls.append(1)
        if len(calls) == 3:
            raise KeyboardInterrupt
        return real(*args, **kwargs)
    monkeypatch.setattr(runner, "solve_case", interrupted_at_the_third)
    assert main(["study", str(FOOTING), "--vary", "interfaces.base.friction=0.3:0.5:5",
                 "--out", str(tmp_path), "--serial"]) == 130
    err = capsys.readouterr().err
    assert "study interrupted (SIGINT) after 2 of 5 cases" in err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1
    rows = rows_of(tmp_path)
    assert [int(r["case"]) for r in rows] == [0, 1]
    assert {r["status"] for r in rows} == {"solved"}
    summary = json.loads((tmp_path / "study.json").read_text())
    assert summary["complete"] is False and summary["interrupted"] == "SIGINT"
    assert summary["cases_planned"] == 5 and summary["cases"] == 2
