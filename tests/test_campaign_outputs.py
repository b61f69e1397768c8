"""A seeded, bounded campaign over output folders (issue 27), in the manner of
``tools/fuzz_models.py`` for model files: random folders (new, empty, written by an earlier
run of any command and then used by hand, or a user's folder with no manifest), random
commands and options, and a failure or an interrupt injected at a random point of the
writing. After every run the rules of ``contactlcp.io.outputs`` must hold:

* nothing the tool did not write is touched: every file of the user's, and the target
  of a link the user put at a result's name, is byte for byte as before;
* a run that succeeds leaves exactly its manifest's files (all present, regular files,
  the manifest listing itself) plus the user's, and no temporary folder;
* a run that fails or is interrupted while writing leaves the folder byte for byte as it
  was (exit code 1, or 130), never a half set;
* a folder of the user's without a manifest is refused (exit code 1) and left alone, and so
  is a folder where a file of the user's has the name of one the run writes.

``CAMPAIGN_RUNS`` (default 24) and ``CAMPAIGN_SEED`` (default 27) choose the size and the
draw; a failing run prints its scenario, which reproduces it.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pytest

from contactlcp.cli import main
from contactlcp.io import history_results, outputs, results

ROOT = Path(__file__).resolve().parents[1]
EX = ROOT / "examples"
RUNS = int(os.environ.get("CAMPAIGN_RUNS", "24"))
SEED = int(os.environ.get("CAMPAIGN_SEED", "27"))

#: the commands drawn, each a function of the output folder (small and fast ones)
COMMANDS = {
    "solve": lambda out, opt: ["solve", str(EX / "block_on_block.toml"), "--out", out, *opt],
    "solve-load": lambda out, opt: ["solve", str(EX / "block_on_block.toml"), "--algorithm",
                                    "load", "--out", out, *opt],
    "history": lambda out, opt: ["solve", str(EX / "bar_load_unload.toml"), "--out", out,
                                 *opt],
    "study": lambda out, opt: ["study", str(EX / "block_on_block.toml"), "--vary",
                               "interfaces[0].friction=0.5,0.7", "--serial", "--out", out,
                               *[o for o in opt if o in ("--no-figures",)]],
    "verify": lambda out, opt: ["verify", "--case", "beam", "--out", out],
    "demo": lambda out, opt: ["demo", "--out", out],
}
#: names a user keeps in a result folder, many of them close to the tool's
USER_NAMES = ["notes.txt", "contact.csv.bak", "contact_stage9.csv", "report.html",
              "figures/mine.png", "study_9_mine.png", "summary.json.old", "my.vtu",
              "verification.md~", "sub/deeper/data.csv"]


def snapshot(folder: Path) -> dict[str, bytes]:
    out = {}
    for p in folder.rglob("*"):
        rel = p.relative_to(folder).as_posix()
        if p.is_symlink():
            out[rel] = b"-> " + os.readlink(p).encode()
        elif p.is_file():
            out[rel] = p.read_bytes()
    return out


def scenario(k: int) -> dict:
    rng = np.random.default_rng([SEED, k])
    command = str(rng.choice(list(COMMANDS)))
    options = [o for o in ("--no-figures", "--report") if rng.random() < 0.4]
    if command == "history" and rng.random() < 0.5:
        options.append("--all-stages")
    state = str(rng.choice(["new", "empty", "earlier", "earlier", "foreign"]))
    earlier = str(rng.choice(list(COMMANDS))) if state == "earlier" else None
    # files of the user's: none in a new or empty folder, at least one in a foreign one
    count = {"new": 0, "empty": 0, "earlier": int(rng.integers(0, 4)),
             "foreign": int(rng.integers(1, 4))}[state]
    users = sorted(rng.choice(USER_NAMES, size=count, replace=False))
    link = state == "earlier" and rng.random() < 0.4
    inject = str(rng.choice(["none", "none", "error", "interrupt"]))
    at = float(rng.random())
    return dict(case=k, command=command, options=options, state=state, earlier=earlier,
                users=[str(u) for u in users], link=link, inject=inject, at=at)


def inject_failure(monkeypatch, kind: str, at: float) -> None:
    """A step that fails (disk full) or is interrupted (Ctrl-C), put among a run's writing
    steps at the fraction ``at`` of them: some files are written before it."""
    real = outputs.write_outputs

    def failing(out_dir, steps, *args, **kwargs):
        steps = list(steps)

        def boom(d):
            (d / "half-written.csv").write_text("x_n,1.0\n0.")
            if kind == "error":
                raise OSError(28, "No space left on device", str(d / "half-written.csv"))
            raise KeyboardInterrupt
        steps.insert(int(round(at * len(steps))), boom)
        return real(out_dir, steps, *args, **kwargs)
    for module in (outputs, results, history_results):
        monkeypatch.setattr(module, "write_outputs", failing)


@pytest.mark.parametrize("k", range(RUNS))
def test_output_folder_campaign(k, tmp_path, monkeypatch, capsys):
    sc = scenario(k)
    out = tmp_path / "out" / "run"
    outside = tmp_path / "outside.csv"
    outside.write_text("the user's own table\n")
    if sc["state"] != "new":
        out.mkdir(parents=True)
    if sc["state"] == "earlier":
        assert main(COMMANDS[sc["earlier"]](str(out), ["--no-figures"])) == 0, sc
        capsys.readouterr()
    listed = set(outputs.listed_files(out) or ()) if out.exists() else set()
    for name in sc["users"]:
        if name in listed:
            continue
        (out / name).parent.mkdir(parents=True, exist_ok=True)
        (out / name).write_text(f"the user's {name}\n")
    if sc["link"]:
        victim = sorted(n for n in listed if n.endswith(".csv"))
        if victim:
            (out / victim[0]).unlink()
            (out / victim[0]).symlink_to(outside)
    before = snapshot(out) if out.exists() else {}
    users = {n: v for n, v in before.items() if n not in listed}
    if sc["inject"] != "none":
        inject_failure(monkeypatch, sc["inject"], sc["at"])

    rc = main(COMMANDS[sc["command"]](str(out), sc["options"]))
    err = capsys.readouterr().err
    after = snapshot(out) if out.exists() else {}

    assert outside.read_text() == "the user's own table\n", sc
    assert not [p for p in after if p.split("/")[0].startswith(outputs.PARTIAL_PREFIX)], sc
    if sc["state"] == "foreign":
        assert rc == 1 and "holds files that contactlcp did not write" in err, (sc, err)
        assert after == before, sc
        return
    if "report.html" in users and "--report" in sc["options"] and sc["command"] in (
            "solve", "solve-load", "history"):       # the user's report.html is in the way
        assert rc == 1 and "was not written by contactlcp" in err, (sc, err)
        assert after == before, sc
        return
    if sc["inject"] != "none":
        assert rc == (1 if sc["inject"] == "error" else 130), (sc, rc, err)
        assert "Traceback" not in err, sc
        assert after == before, sc                  # the earlier set, or nothing, intact
        return
    assert rc == 0, (sc, err)
    manifests = [m for m in outputs.MANIFEST_FILES if m in after]
    assert len(manifests) == 1, (sc, manifests)
    names = json.loads((out / manifests[0]).read_text())["files"]
    assert names[0] == manifests[0], sc
    for name in names:
        assert (out / name).is_file() and not (out / name).is_symlink(), (sc, name)
    for name, data in users.items():                 # the user's files, byte for byte
        assert after.get(name) == data, (sc, name)
    assert set(after) == set(names) | set(users), (sc, set(after) ^ (set(names) | set(users)))
