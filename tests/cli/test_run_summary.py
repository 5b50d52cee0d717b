"""``pss run``'s console summary never cuts a value: its agreement table goes through the console-table
renderer of the command line (pss.console_table). Checked on the agreement table of a real paper run
(tests/cli/data/paper_run) at COLUMNS=80 (key/value blocks), COLUMNS=200 (one table) and with the
output piped as in a CI log, through the console ``pss run`` makes (:func:`pss.cli.common.run_console`)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from pss.campaign.tables import summary_rows

ROOT = Path(__file__).resolve().parents[2]
RUN = Path(__file__).parent / "data" / "paper_run"
MODELS = ["appendix_a", "gravity_free", "jsbsim"]

SETTINGS = ["80", "200", None]  # COLUMNS of each summary; None: unset (piped: the log width)
MARK = "=== COLUMNS "

# One interpreter prints the three summaries (importing the runner costs seconds; a summary, a few ms):
# before each, COLUMNS is set or removed and a new console is made, as ``pss run`` makes it at start.
SCRIPT = f"""
import os, sys
import pandas as pd
from pathlib import Path
from pss.campaign.runner import summary
from pss.cli.common import run_console
run = Path({str(RUN)!r})
manifest = {{"name": "paper", "models": {MODELS!r},
            "stats": {{"total": 63, "ran": 63, "skipped": 0, "wall_s": 18.4}}}}
cases = pd.read_parquet(run / "tables" / "cases.parquet")
for columns in {SETTINGS!r}:
    os.environ.pop("COLUMNS", None)
    if columns:
        os.environ["COLUMNS"] = columns
    sys.stdout.write({MARK!r} + str(columns) + "\\n")
    sys.stdout.flush()
    summary(run_console(), run, manifest, cases)
    sys.stdout.flush()
"""


@pytest.fixture(scope="module")
def summaries() -> dict:
    """The summary printed with each COLUMNS setting, stdout piped."""
    env = {k: v for k, v in os.environ.items() if k != "COLUMNS"}
    env["PYTHONPATH"] = str(ROOT)
    r = subprocess.run([sys.executable, "-c", SCRIPT], cwd=ROOT, env=env, capture_output=True, text=True,
                       check=True)  # stdout piped
    parts = r.stdout.split(MARK)[1:]
    out = {}
    for part in parts:
        key, _, text = part.partition("\n")
        out[None if key == "None" else key] = text
    assert list(out) == SETTINGS
    return out


def _cells() -> list[list[str]]:
    agr = pd.read_parquet(RUN / "tables" / "agreement.parquet")
    return summary_rows(agr.head(20), MODELS)[1]


@pytest.mark.parametrize("columns", SETTINGS)
def test_run_summary_never_cuts_a_value(columns, summaries):
    out = summaries[columns]
    assert "…" not in out and "..." not in out  # rich's ellipsis, and the three-dot form
    lines = out.splitlines()
    if columns:
        assert all(len(line) <= int(columns) for line in lines)
    cells = _cells()
    assert len(cells) == 5  # the run's five agreement rows
    if columns == "80":  # key/value blocks: one per row, each value whole after its key
        values = [line.split(" : ", 1)[1].strip() for line in lines if " : " in line]
        blocks = [values[i:i + len(cells[0])] for i in range(0, len(values), len(cells[0]))]
        assert blocks == cells
    else:  # one aligned table: a header naming every simulator in full, then each row's cells
        header = next(i for i, line in enumerate(lines) if line.startswith("airplane"))
        assert lines[header].split() == ["airplane", "de", "dr", "side", "fold", "multi", "paper", *MODELS,
                                         "agree", "gravity"]
        for row, line in zip(cells, lines[header + 1:header + 1 + len(cells)]):
            assert line.split() == " ".join(row).split()
