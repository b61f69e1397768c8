"""The output folder of ``solve``, ``demo`` and ``verify`` (``--out DIR``): checked before
anything is solved (a bad one is exit code 1 with a message naming it), and never a mix
of two runs: contactlcp's own files of an earlier run are removed, a user's files stay,
and ``summary.json`` lists the files of its run."""

import json
import os
from pathlib import Path

import pytest

import contactlcp.verify
from contactlcp import cli
from contactlcp.cli import main
from contactlcp.io import outputs, results
from contactlcp.io.model_file import ModelFile

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
BLOCK = EXAMPLES / "block_on_block.toml"
TOO_LARGE = EXAMPLES / "plate_on_plate_too_large.toml"
ALL_SOLVE = ["summary.json", "contact.csv", "interfaces.csv", "reactions.csv", "nodes.csv",
             "result.vtu", "contact_stress.png", "contact_zones.png", "stress_contour.png",
             "deformed_shape.png", "load_path.png"]
#: written only for models with frames (the block has none)
FRAME_FILES = ["beam_forces.csv", "beam_forces.png"]
#: a solve by pre-compression (block_on_block.toml) draws no path: its steps are no load
BLOCK_FILES = [f for f in ALL_SOLVE if f != "load_path.png"]


def names(folder: Path) -> set[str]:
    return {p.relative_to(folder).as_posix() for p in folder.rglob("*") if p.is_file()}


def contents(folder: Path) -> dict[str, bytes]:
    return {p.relative_to(folder).as_posix(): p.read_bytes() for p in folder.rglob("*")
            if p.is_file()}


def manifest(folder: Path) -> list[str]:
    return json.loads((folder / "summary.json").read_text())["files"]


def user_files(folder: Path) -> dict[str, str]:
    """Files a user keeps in the folder, some with names close to contactlcp's."""
    files = {"notes.txt": "my notes\n", "my_plot.png": "not a real png",
             "contact.csv.bak": "old copy", "summary.json.old": "{}",
             "figures/mine.png": "a figure of mine"}
    for name, text in files.items():
        (folder / name).parent.mkdir(parents=True, exist_ok=True)
        (folder / name).write_text(text)
    return files


@pytest.fixture
def nothing_solved(monkeypatch):
    """Fail the test if a command gets as far as solving (or running the suite)."""
    def called(*args, **kwargs):
        raise AssertionError("solved although --out is unusable")
    monkeypatch.setattr(ModelFile, "solve", called)
    monkeypatch.setattr(cli, "solve", called)            # demo
    monkeypatch.setattr(contactlcp.verify, "run", called)  # verify


def argv_of(command: str, out) -> list[str]:
    head = {"solve": ["solve", str(BLOCK)], "demo": ["demo"],
            "verify": ["verify", "--case", "beam"]}[command]
    return head + ["--out", str(out)]


# ----------------------------------------------------------- a bad --out, before solving
@pytest.mark.parametrize("command", ["solve", "demo", "verify"])
def test_out_that_is_a_file_fails_before_solving(tmp_path, monkeypatch, capsys,
                                                  nothing_solved, command):
    monkeypatch.chdir(tmp_path)
    Path("results.txt").write_text("keep me\n")
    assert main(argv_of(command, "results.txt")) == 1
    cap = capsys.readouterr()
    assert cap.err.strip() == ("error: --out results.txt: is a file, not a folder; give a "
                               "folder name")
    assert "Traceback" not in cap.err and cap.out == ""
    assert Path("results.txt").read_text() == "keep me\n"


@pytest.mark.parametrize("command", ["solve", "demo", "verify"])
def test_out_under_a_file_fails_before_solving(tmp_path, monkeypatch, capsys,
                                                nothing_solved, command):
    monkeypatch.chdir(tmp_path)
    Path("results.txt").write_text("keep me\n")
    assert main(argv_of(command, "results.txt/run1/a")) == 1
    assert capsys.readouterr().err.strip() == (
        "error: --out results.txt/run1/a: results.txt is a file, not a folder; give a "
        "folder name")
    assert Path("results.txt").read_text() == "keep me\n"


def test_out_that_cannot_be_written_fails_before_solving(tmp_path, monkeypatch, capsys,
                                                          nothing_solved):
    def denied(*args, **kwargs):   # as on a read-only folder (root ignores chmod)
        raise PermissionError(13, "Permission denied")
    monkeypatch.setattr(outputs.tempfile, "mkstemp", denied)
    assert main(argv_of("solve", tmp_path)) == 1
    assert capsys.readouterr().err.strip() == (
        f"error: --out {tmp_path}: cannot write in this folder (permission denied); give a "
        "folder you can write to")


def test_out_that_cannot_be_created_fails_before_solving(tmp_path, monkeypatch, capsys,
                                                          nothing_solved):
    def denied(self, *args, **kwargs):
        raise PermissionError(13, "Permission denied", str(self))
    monkeypatch.setattr(results.Path, "mkdir", denied)
    out = tmp_path / "new" / "run"
    assert main(argv_of("solve", out)) == 1
    assert capsys.readouterr().err.strip() == (
        f"error: --out {out}: cannot create the folder (permission denied); give a folder "
        "you can write to")


@pytest.mark.skipif(os.name != "posix" or os.geteuid() == 0,
                    reason="needs file permissions that apply (not root)")
def test_read_only_folder_fails_before_solving(tmp_path, capsys, nothing_solved):
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o500)
    try:
        assert main(argv_of("solve", locked)) == 1
        assert main(argv_of("solve", locked / "sub")) == 1
    finally:
        locked.chmod(0o700)
    err = capsys.readouterr().err
    assert "cannot write in this folder" in err and "cannot create the folder" in err


def test_a_folder_where_a_result_file_goes_fails_before_solving(tmp_path, capsys,
                                                                 nothing_solved):
    (tmp_path / "summary.json").mkdir()
    assert main(argv_of("solve", tmp_path)) == 1
    assert capsys.readouterr().err.strip() == (
        f"error: --out {tmp_path}: {tmp_path / 'summary.json'} is a folder, but contactlcp "
        "writes a file of that name; move it away or give another folder")


def test_a_file_where_verify_puts_its_figures_fails_before_running(tmp_path, capsys,
                                                                    nothing_solved):
    (tmp_path / "figures").write_text("not a folder")
    assert main(argv_of("verify", tmp_path)) == 1
    assert "figures is a file, but contactlcp writes into a folder of that name" in \
        capsys.readouterr().err


def test_a_missing_folder_is_created(tmp_path):
    out = tmp_path / "a" / "b" / "c"
    assert main(["solve", str(BLOCK), "--out", str(out), "--no-figures"]) == 0
    assert names(out) == {"summary.json", "contact.csv", "interfaces.csv", "reactions.csv",
                          "nodes.csv", "result.vtu"}


def test_help_says_a_bad_out_is_exit_code_1(capsys):
    with pytest.raises(SystemExit):
        main(["solve", "--help"])
    out = " ".join(capsys.readouterr().out.split())
    assert "1 bad input" in out and "an --out folder that cannot be used" in out


# --------------------------------------------------------- one run per folder, a manifest
def test_summary_lists_the_files_of_its_run(tmp_path):
    assert main(["solve", str(BLOCK), "--out", str(tmp_path)]) == 0
    assert manifest(tmp_path) == BLOCK_FILES
    assert names(tmp_path) == set(BLOCK_FILES)
    assert main(["solve", str(BLOCK), "--algorithm", "load", "--out", str(tmp_path)]) == 0
    assert manifest(tmp_path) == ALL_SOLVE


def test_mechanism_after_a_solved_run_leaves_only_its_own_files(tmp_path, capsys):
    assert main(["solve", str(BLOCK), "--out", str(tmp_path)]) == 0
    mine = user_files(tmp_path)
    assert main(["solve", str(TOO_LARGE), "--out", str(tmp_path)]) == 2
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["status"] == "mechanism"
    assert summary["files"] == ["summary.json"]   # no table, no field, no load path
    assert names(tmp_path) == set(summary["files"]) | set(mine)
    for name, text in mine.items():                                 # untouched
        assert (tmp_path / name).read_text() == text
    assert "written to" in capsys.readouterr().out


def test_step_limit_after_a_solved_run_leaves_only_its_own_files(tmp_path):
    assert main(["solve", str(BLOCK), "--out", str(tmp_path)]) == 0
    assert main(["solve", str(BLOCK), "--out", str(tmp_path), "--max-steps", "2"]) == 3
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["status"] == "max_steps"
    assert names(tmp_path) == set(summary["files"])
    assert not {"contact.csv", "interfaces.csv", "reactions.csv", "nodes.csv",
                "result.vtu"} & names(tmp_path)


def test_no_figures_removes_the_figures_of_the_earlier_run(tmp_path):
    assert main(["solve", str(BLOCK), "--out", str(tmp_path)]) == 0
    assert main(["solve", str(BLOCK), "--out", str(tmp_path), "--no-figures"]) == 0
    assert manifest(tmp_path) == ["summary.json", "contact.csv", "interfaces.csv",
                                  "reactions.csv", "nodes.csv", "result.vtu"]
    assert names(tmp_path) == set(manifest(tmp_path))


def test_a_write_that_fails_part_way_leaves_the_earlier_set(tmp_path, monkeypatch, capsys):
    assert main(["solve", str(BLOCK), "--out", str(tmp_path)]) == 0
    before = contents(tmp_path)
    mine = user_files(tmp_path)

    def disk_full(result, path):
        Path(path).write_text("<VTKFile half")
        raise OSError(28, "No space left on device", str(path))
    monkeypatch.setattr(results, "write_vtu", disk_full)
    assert main(["solve", str(BLOCK), "--algorithm", "load", "--out", str(tmp_path)]) == 1
    assert "No space left on device" in capsys.readouterr().err
    # the earlier complete set, byte for byte, and nothing of the new half
    assert contents(tmp_path) == before | {n: t.encode() for n, t in mine.items()}


def test_demo_replaces_another_runs_files_and_lists_its_own(tmp_path):
    assert main(["solve", str(BLOCK), "--out", str(tmp_path), "--no-figures"]) == 0
    mine = user_files(tmp_path)
    assert main(["demo", "--out", str(tmp_path)]) == 0
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["files"] == ["summary.json", "contact_compression.csv",
                                "contact_load.csv"]
    assert summary["load"]["status"] == "solved"
    assert names(tmp_path) == set(summary["files"]) | set(mine)


def test_verify_removes_the_figures_of_an_earlier_run(tmp_path):
    (tmp_path / "figures").mkdir()
    (tmp_path / "figures" / "hertz_contact_stress.png").write_text("an earlier run's")
    (tmp_path / "verification.md").write_text("an earlier run's")
    (tmp_path / "contact.csv").write_text("not listed: the user's")
    (tmp_path / "verification.json").write_text(json.dumps({"files": [
        "verification.json", "verification.md", "figures/hertz_contact_stress.png"]}))
    mine = user_files(tmp_path)
    assert main(["verify", "--case", "beam", "--out", str(tmp_path)]) == 0
    assert names(tmp_path) == ({"verification.json", "verification.md", "verification.csv",
                                "contact.csv"} | set(mine))
    md = (tmp_path / "verification.md").read_text()
    assert "beam" in md and "hertz" not in md.lower()
    record = json.loads((tmp_path / "verification.json").read_text())
    assert record["files"] == ["verification.json", "verification.md", "verification.csv"]
    assert record["cases"] == ["beam"] and record["failed"] == 0 and record["passed"] > 0


def test_the_known_names_cover_what_the_tool_writes(tmp_path):
    """A figure name missing from the lists would survive the next run into the folder."""
    assert set(ALL_SOLVE + FRAME_FILES) | {"report.html"} == set(results.SOLVE_FILES)
    committed = {f"figures/{p.name}" for p in
                 (EXAMPLES.parent / "docs" / "figures").glob("*.png")}
    assert committed and committed <= set(results.VERIFY_FILES)  # verify --out docs
    assert set(results.OUTPUT_FILES) == (set(results.SOLVE_FILES) | set(results.DEMO_FILES)
                                        | set(results.VERIFY_FILES)
                                        | set(results.HISTORY_FILES))
    # what save_history_figures writes beyond the single-shot figures
    assert set(results.HISTORY_FIGURE_FILES) == {"load_displacement.png", "load_loop.png"}
    assert set(results.HISTORY_FIGURE_FILES) <= set(results.HISTORY_FILES)
