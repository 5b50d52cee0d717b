"""Resuming a finished campaign rebuilds neither its recordings nor its report, and the up-to-date
check is by content: a changed input, or an output edited or deleted since, makes the step run again.

Each check reads what the run wrote (file contents and the stamps under .pss-uptodate/), not timings.
"""

import json

import pytest
from rich.console import Console

from pss.campaign.runner import run_campaign
from pss.campaign.runner import UPTODATE_DIR

from tests.campaign.test_campaign_helpers import tiny_campaign


def _run(camp, out):
    console = Console(record=True, width=200)
    run_campaign(camp, out, workers=1, console=console)
    return console.export_text()


def _snapshot(out):
    files = [out / "index.html", *sorted((out / "recordings").glob("*.rrd")), *sorted((out / "figures").glob("*.png"))]
    return {p.relative_to(out).as_posix(): (p.stat().st_mtime_ns, p.read_bytes()) for p in files}


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    d = tmp_path_factory.mktemp("resume")
    camp = tiny_campaign(d / "tiny.yaml", n_cases=2)
    text = _run(camp, d / "out")
    assert "up to date" not in text  # the first run builds everything
    return camp, d / "out"


def test_resume_rebuilds_nothing(finished):
    camp, out = finished
    before = _snapshot(out)
    assert before and any(k.endswith(".rrd") for k in before)
    text = _run(camp, out)
    assert "recordings: up to date" in text and "report: up to date" in text
    assert _snapshot(out) == before  # not rewritten: same bytes and same modification times
    st = json.loads((out / UPTODATE_DIR / "report.json").read_text())
    assert "index.html" in st["outputs"] and len(st["inputs"]) == 64


def test_a_deleted_or_edited_output_is_rebuilt(finished):
    camp, out = finished
    fig = sorted((out / "figures").glob("th__*.png"))[0]
    fig.unlink()
    rec = sorted((out / "recordings").glob("*.rrd"))[0]
    good = rec.read_bytes()
    rec.write_bytes(good[: len(good) // 2])
    text = _run(camp, out)
    assert "report: up to date" not in text and "recordings: up to date" not in text
    assert fig.is_file() and rec.read_bytes() != good[: len(good) // 2]
    assert "report: up to date" in _run(camp, out)  # and then it is up to date again


def test_a_changed_input_rebuilds(finished):
    camp, out = finished
    solve = sorted((out / "pss").glob("solve__*.parquet"))[0]
    extra = out / "pss" / "extra_input.parquet"  # a new file among the report's inputs (pss/*)
    extra.write_bytes(solve.read_bytes())
    try:
        text = _run(camp, out)
        assert "report: up to date" not in text
        assert "recordings: up to date" in text  # the recordings read pss/solve__*, not this file
    finally:
        extra.unlink()
