"""A seeded, bounded campaign over load histories through the command line (issue 27):
random stage sequences on the bar of ``examples/bar_load_unload.toml`` (pressed on a
rigid base with friction, pulled, unloaded, reversed: every stage makes events), random
step limits and an open-ended last stage. After every run the verdict and the exit code
must tell the truth:

* exit 0 only when every stage ran to its end (an open-ended stage may end on its
  mechanism, or reach its largest parameter without one: the clamped bar pulled);
* a stage stopped by its step limit is status max_steps and exit 3, and the stages after
  it did not run; a mechanism inside a closed stage is exit 2;
* the exit code is the one the summary's status implies, and every number written
  (history.csv, the summary's factors and stage results) is finite.

``CAMPAIGN_RUNS`` (default 16) and ``CAMPAIGN_SEED`` (default 27) choose the size and the
draw; a failing run prints its stages.
"""

from __future__ import annotations

import csv
import json
import math
import os
from pathlib import Path

import numpy as np
import pytest

from contactlcp.cli import main

ROOT = Path(__file__).resolve().parents[1]
BAR = (ROOT / "examples" / "bar_load_unload.toml").read_text()
RUNS = int(os.environ.get("CAMPAIGN_RUNS", "16"))
SEED = int(os.environ.get("CAMPAIGN_SEED", "27"))


def model_text(k: int) -> tuple[str, dict]:
    rng = np.random.default_rng([SEED, k])
    head = BAR[:BAR.index("\n[[stages]]") + 1]            # the tables, not the comments
    tail = BAR[BAR.index("\n[history]") + 1:]
    n = int(rng.integers(1, 7))
    stages = ['[[stages]]\nname = "press"\nfactors = { pressure = 1.0 }\n']
    pulls = []
    for i in range(n):
        pull = round(float(rng.uniform(-1.3, 1.3)), 3)
        pulls.append(pull)
        stages.append(f'[[stages]]\nname = "s{i + 1}"\nfactors = {{ pull = {pull} }}\n')
    open_ended = bool(rng.random() < 0.3)
    if open_ended:
        stages.append('[[stages]]\nname = "to collapse"\ngrow = { pull = 1.0 }\n'
                      'until = "mechanism"\n')
    max_steps = [None, 1, 2, 5, 200][int(rng.integers(5))]
    if max_steps is not None:        # the example's [solver] table gets the step limit
        head = head.replace("[solver]\n", f"[solver]\nmax_steps = {max_steps}\n", 1)
    text = head + "\n".join(stages) + "\n" + tail
    return text, dict(case=k, pulls=pulls, open_ended=open_ended, max_steps=max_steps)


def all_numbers(value):
    if isinstance(value, dict):
        for v in value.values():
            yield from all_numbers(v)
    elif isinstance(value, list):
        for v in value:
            yield from all_numbers(v)
    elif isinstance(value, float):
        yield value


@pytest.mark.parametrize("k", range(RUNS))
def test_stage_campaign(k, tmp_path, capsys):
    text, said = model_text(k)
    model = tmp_path / "bar.toml"
    model.write_text(text)
    out = tmp_path / "out"
    rc = main(["solve", str(model), "--out", str(out), "--no-figures"])
    err = capsys.readouterr().err
    assert "Traceback" not in err and "internal error" not in err, (said, err)
    summary = json.loads((out / "summary.json").read_text())
    stages = summary["stages"]
    statuses = [s["status"] for s in stages]
    said["statuses"] = statuses
    expected_stages = 1 + len(said["pulls"]) + said["open_ended"]
    if rc == 0:
        assert len(stages) == expected_stages, said          # every stage ran
        assert all(s == "solved" for s in statuses[:-1]), said
        if statuses[-1] != "solved":     # a planned collapse, or no collapse up to the end
            assert said["open_ended"] and statuses[-1] in ("mechanism", "no_limit"), said
    elif rc == 3:
        assert statuses[-1] in ("max_steps", "failed"), said
        if statuses[-1] == "max_steps":
            assert said["max_steps"] is not None, said
            assert stages[-1]["steps"] <= said["max_steps"] + 1, said
    elif rc == 2:
        assert statuses[-1] == "mechanism", said
        assert not (said["open_ended"] and len(stages) == expected_stages), said
    else:
        pytest.fail(f"exit code {rc}: {said} {err}")
    # the step limit is per stage: a limit no single stage reaches stops nothing
    if said["max_steps"] == 200:
        assert "max_steps" not in statuses, said
    assert all(math.isfinite(v) for v in all_numbers(summary)), said
    with open(out / "history.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert rows, said
    for row in rows:
        for key, cell in row.items():
            if key not in ("stage", "events") and cell != "":
                assert math.isfinite(float(cell)), (said, key, cell)
