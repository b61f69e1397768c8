"""Nothing of the user's is touched, nothing half-written looks complete (issue 27):
an --out folder is contactlcp's only when it holds a manifest, a run removes only what
that manifest lists, writes into a temporary folder and moves the complete set into
place, and no output path may be an input or another output."""

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from contactlcp import cli
from contactlcp.cli import main
from contactlcp.io import outputs, results
from contactlcp.io.model_file import ModelFile

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"
BLOCK = EXAMPLES / "block_on_block.toml"


def contents(folder: Path) -> dict[str, bytes]:
    return {p.relative_to(folder).as_posix(): p.read_bytes() for p in folder.rglob("*")
            if p.is_file()}


@pytest.fixture
def nothing_solved(monkeypatch):
    def called(*args, **kwargs):
        raise AssertionError("solved although an output path is refused")
    monkeypatch.setattr(ModelFile, "solve", called)
    monkeypatch.setattr(cli, "solve", called)


def a_repository_folder(folder: Path) -> dict[str, bytes]:
    """A folder of somebody's with files named as contactlcp's (``--out docs`` in the
    repository: verification.md, verification.csv, figures/*.png) and no manifest."""
    files = {"method.md": b"# the method\n", "verification.md": b"# hand-written\n",
             "verification.csv": b"case,value\n", "figures/hertz_contact_stress.png": b"png",
             "report.html": b"<html>mine</html>", "contact_stage7.csv": b"mine\n"}
    for name, data in files.items():
        (folder / name).parent.mkdir(parents=True, exist_ok=True)
        (folder / name).write_bytes(data)
    return files


# ------------------------------------------------------------ whose folder it is
@pytest.mark.parametrize("command", [["solve", str(BLOCK)], ["demo"],
                                     ["verify", "--case", "beam"]])
def test_a_folder_of_the_users_without_a_manifest_is_refused(tmp_path, capsys, command,
                                                               nothing_solved, monkeypatch):
    import contactlcp.verify
    monkeypatch.setattr(contactlcp.verify, "run", lambda *a, **k: 1 / 0)
    files = a_repository_folder(tmp_path)
    assert main(command + ["--out", str(tmp_path)]) == 1
    err = capsys.readouterr().err
    assert "holds files that contactlcp did not write" in err
    assert "give a new or empty folder" in err
    assert contents(tmp_path) == files            # not one byte changed


def test_the_repositorys_docs_folder_keeps_its_own_files(tmp_path):
    """``verify --out docs`` works because docs/ holds verify's manifest, and it would
    remove only what that lists: the hand-written docs are not in it."""
    listed = outputs.listed_files(ROOT / "docs")
    assert listed is not None and "verification.json" in listed
    assert not {"method.md", "getting-started.md", "model-format.md",
                "large-models.md", "elements.md"} & set(listed)
    assert set(listed) <= set(results.VERIFY_FILES)


def test_an_empty_or_new_folder_is_taken(tmp_path):
    assert main(["solve", str(BLOCK), "--out", str(tmp_path / "new" / "deep"),
                 "--no-figures"]) == 0
    (tmp_path / "empty").mkdir()
    assert main(["solve", str(BLOCK), "--out", str(tmp_path / "empty"),
                 "--no-figures"]) == 0
    assert json.loads((tmp_path / "empty" / "summary.json").read_text())["status"] == "solved"


def test_only_what_the_manifest_lists_is_removed(tmp_path):
    assert main(["solve", str(BLOCK), "--out", str(tmp_path), "--no-figures"]) == 0
    (tmp_path / "contact_stage7.csv").write_text("mine")           # a tool-like name
    (tmp_path / "report.html").write_text("<html>mine</html>")
    assert main(["solve", str(BLOCK), "--out", str(tmp_path), "--no-figures"]) == 0
    assert (tmp_path / "contact_stage7.csv").read_text() == "mine"
    assert (tmp_path / "report.html").read_text() == "<html>mine</html>"


def test_a_manifest_never_reaches_outside_its_folder(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    victim = tmp_path / "precious.txt"
    victim.write_text("keep me")
    (out / "summary.json").write_text(json.dumps({"files": [
        "summary.json", "../precious.txt", str(victim), "..\\precious.txt"]}))
    assert outputs.listed_files(out) == ["summary.json"]
    assert main(["solve", str(BLOCK), "--out", str(out), "--no-figures"]) == 0
    assert victim.read_text() == "keep me"


def test_a_users_json_of_a_manifests_name_is_not_one(tmp_path):
    (tmp_path / "summary.json").write_text('{"my": "settings"}')
    assert outputs.listed_files(tmp_path) is None
    with pytest.raises(outputs.OutputDirError, match="did not write"):
        outputs.prepare_output_dir(tmp_path, results.SOLVE_FILES)


# ------------------------------------------------------------ inputs and outputs apart
def test_the_report_may_not_overwrite_the_model_file(tmp_path, capsys, nothing_solved):
    model = tmp_path / "block.toml"
    model.write_bytes(BLOCK.read_bytes())
    assert main(["solve", str(model), "--report", str(model)]) == 1
    assert "is an input of this run" in capsys.readouterr().err
    assert model.read_bytes() == BLOCK.read_bytes()


def test_the_report_may_not_replace_a_result_file(tmp_path, capsys, nothing_solved):
    out = tmp_path / "o"
    assert main(["solve", str(BLOCK), "--out", str(out), "--report",
                 str(out / "contact.csv")]) == 1
    assert "is a result file of the --out folder" in capsys.readouterr().err
    assert not out.exists() or not any(out.iterdir())


def test_the_report_may_not_overwrite_a_users_file(tmp_path, capsys, nothing_solved):
    notes = tmp_path / "notes.html"
    notes.write_text("<p>my notes</p>")
    assert main(["solve", str(BLOCK), "--report", str(notes)]) == 1
    assert "is not a report of contactlcp" in capsys.readouterr().err
    assert notes.read_text() == "<p>my notes</p>"


def test_a_report_of_contactlcp_is_replaced(tmp_path):
    page = tmp_path / "r.html"
    assert main(["solve", str(BLOCK), "--report", str(page)]) == 0
    assert outputs.written_by_contactlcp(page)
    first = page.stat().st_mtime_ns
    assert main(["solve", str(BLOCK), "--report", str(page)]) == 0
    assert page.stat().st_mtime_ns >= first and "<html" in page.read_text()


def test_an_output_folder_that_would_replace_an_input_is_refused(tmp_path, capsys,
                                                                 nothing_solved):
    """A model file kept (by mistake) under a result's name in a folder of contactlcp's."""
    (tmp_path / "summary.json").write_text(json.dumps({"files": ["summary.json",
                                                                 "nodes.csv"]}))
    model = tmp_path / "nodes.csv"
    model.write_bytes(BLOCK.read_bytes())
    assert main(["solve", str(model), "--out", str(tmp_path)]) == 1
    assert "is an input of this run" in capsys.readouterr().err
    assert model.read_bytes() == BLOCK.read_bytes()


def test_a_link_at_a_results_name_is_replaced_not_written_through(tmp_path):
    out = tmp_path / "out"
    assert main(["solve", str(BLOCK), "--out", str(out), "--no-figures"]) == 0
    target = tmp_path / "elsewhere.csv"
    target.write_text("the user's")
    (out / "contact.csv").unlink()
    (out / "contact.csv").symlink_to(target)
    assert main(["solve", str(BLOCK), "--out", str(out), "--no-figures"]) == 0
    assert target.read_text() == "the user's"
    assert not (out / "contact.csv").is_symlink()
    assert (out / "contact.csv").read_text().startswith("pair")


# ------------------------------------------------------------ atomic: all or the earlier
def test_ctrl_c_while_writing_keeps_the_earlier_set(tmp_path, monkeypatch, capsys):
    out = tmp_path / "out"
    assert main(["solve", str(BLOCK), "--out", str(out)]) == 0
    before = contents(out)
    real = results.write_nodes_csv

    def interrupted(result, path, units=None):
        real(result, path, units)
        Path(path).write_text(Path(path).read_text()[:100])   # a truncated nodes.csv
        raise KeyboardInterrupt
    monkeypatch.setattr(results, "write_nodes_csv", interrupted)
    assert main(["solve", str(BLOCK), "--algorithm", "load", "--out", str(out)]) == 130
    assert "interrupted (SIGINT)" in capsys.readouterr().err
    assert contents(out) == before                     # byte for byte, no partial folder
    assert not [p for p in out.iterdir() if p.name.startswith(outputs.PARTIAL_PREFIX)]


SIGTERM_RUN = """
import os, signal, sys
from pathlib import Path
from contactlcp.io import results
real = results.write_vtu
def killed(result, path):
    real(result, path)
    os.kill(os.getpid(), signal.SIGTERM)   # the process is told to stop while writing
    raise AssertionError("SIGTERM did not stop the run")
results.write_vtu = killed
from contactlcp.cli import main
sys.exit(main(["solve", sys.argv[1], "--out", sys.argv[2], "--algorithm", "load"]))
"""


@pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")
def test_sigterm_while_writing_keeps_the_earlier_set(tmp_path):
    out = tmp_path / "out"
    assert main(["solve", str(BLOCK), "--out", str(out), "--no-figures"]) == 0
    before = contents(out)
    run = subprocess.run([sys.executable, "-c", SIGTERM_RUN, str(BLOCK), str(out)],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 128 + signal.SIGTERM, run.stderr
    assert "interrupted (SIGTERM)" in run.stderr and "Traceback" not in run.stderr
    assert contents(out) == before


def test_a_killed_runs_temporary_folder_is_removed_by_the_next(tmp_path):
    assert main(["solve", str(BLOCK), "--out", str(tmp_path), "--no-figures"]) == 0
    stale = tmp_path / (outputs.PARTIAL_PREFIX + "abc123")
    stale.mkdir()
    (stale / "nodes.csv").write_text("half")
    assert main(["solve", str(BLOCK), "--out", str(tmp_path), "--no-figures"]) == 0
    assert not stale.exists()
    # a folder holding nothing but such a leftover counts as empty
    fresh = tmp_path / "fresh"
    (fresh / (outputs.PARTIAL_PREFIX + "x")).mkdir(parents=True)
    assert outputs.prepare_output_dir(fresh, results.SOLVE_FILES) == fresh


def test_signals_are_held_for_the_renames_and_delivered_after():
    if not hasattr(signal, "pthread_sigmask"):
        pytest.skip("no signal masks on this platform")
    order = []
    with pytest.raises(KeyboardInterrupt):
        with outputs.signals_held():
            os.kill(os.getpid(), signal.SIGINT)
            order.append("renames done")
        order.append("not reached")
    assert order == ["renames done"]


def test_write_outputs_moves_the_set_in_with_the_manifest_last(tmp_path, monkeypatch):
    moved = []
    real = os.replace
    monkeypatch.setattr(outputs.os, "replace",
                        lambda a, b: (moved.append(Path(b).name), real(a, b)))
    steps = [lambda d: [d / "a.csv"] if (d / "a.csv").write_text("a") else [],
             lambda d: (d / "sub").mkdir() or (d / "sub" / "b.png").write_text("b")
             and d / "sub" / "b.png"]
    paths = outputs.write_outputs(tmp_path, steps, {"status": "solved"})
    assert moved == ["a.csv", "b.png", "summary.json"]
    assert [p.relative_to(tmp_path).as_posix() for p in paths] == [
        "summary.json", "a.csv", "sub/b.png"]
    assert json.loads((tmp_path / "summary.json").read_text())["files"] == [
        "summary.json", "a.csv", "sub/b.png"]


def test_a_users_file_at_a_name_the_run_writes_is_refused_before_solving(
        tmp_path, capsys, nothing_solved):
    """Found by the campaign (tests/test_campaign_outputs.py): a folder of an earlier run,
    the user's own report.html added, then --report: it was replaced."""
    (tmp_path / "summary.json").write_text(json.dumps({"files": ["summary.json"]}))
    (tmp_path / "report.html").write_text("<html>mine</html>")
    assert main(["solve", str(BLOCK), "--out", str(tmp_path), "--report"]) == 1
    assert "report.html was not written by contactlcp" in capsys.readouterr().err
    assert (tmp_path / "report.html").read_text() == "<html>mine</html>"


def test_without_report_a_users_report_html_is_no_obstacle(tmp_path):
    (tmp_path / "summary.json").write_text(json.dumps({"files": ["summary.json"]}))
    (tmp_path / "report.html").write_text("<html>mine</html>")
    assert main(["solve", str(BLOCK), "--out", str(tmp_path), "--no-figures"]) == 0
    assert (tmp_path / "report.html").read_text() == "<html>mine</html>"


def test_the_last_guard_before_the_renames_keeps_a_users_file(tmp_path):
    """A name not known before solving (a figure of a study, a stage file) that a user's
    file holds: nothing is moved in, the earlier set stays."""
    (tmp_path / "summary.json").write_text(json.dumps({"files": ["summary.json", "a.csv"]}))
    (tmp_path / "a.csv").write_text("earlier run")
    (tmp_path / "b.png").write_text("the user's")
    before = contents(tmp_path)
    steps = [lambda d: (d / "a.csv").write_text("new") and d / "a.csv",
             lambda d: (d / "b.png").write_text("new") and d / "b.png"]
    with pytest.raises(outputs.OutputDirError, match="b.png was not written by contactlcp"):
        outputs.write_outputs(tmp_path, steps, {"status": "solved"})
    assert contents(tmp_path) == before
