"""The HTML report in a real browser (headless Debian Chromium driven by Playwright).

Expected values come from the run folder itself: the number of agreement rows is the row count of
tables/agreement.parquet, the images and links are the files the page names (they must exist).
"""

from __future__ import annotations

from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlparse

import pandas as pd
import pytest

from pss.campaign.runner import run_campaign

from tests.campaign.test_campaign_helpers import tiny_campaign

CHROMIUM = "/usr/bin/chromium"
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync"]


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("report")
    camp = tiny_campaign(d / "tiny.yaml", n_cases=2,
                         extra_study={"elevator_summary_de_deg": [0, 2], "boundary_de_deg": [-2, 2]})
    man = run_campaign(camp, d / "out", workers=2)
    assert Path(man["report"]).name == "index.html"
    return d / "out"


class _Refs(HTMLParser):
    def __init__(self):
        super().__init__()
        self.imgs, self.links = [], []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "img":
            self.imgs.append(a["src"])
        if tag == "a":
            self.links.append(a["href"])


def test_report_is_self_contained(run_dir):
    page = (run_dir / "index.html").read_text()
    refs = _Refs()
    refs.feed(page)
    assert refs.imgs and refs.links
    for ref in refs.imgs + refs.links:
        if ref.startswith("#"):  # an in-page anchor must name an element of the page
            assert f'id="{ref[1:]}"' in page or f"id={ref[1:]}" in page, ref
            continue
        assert not urlparse(ref).scheme and not ref.startswith("/"), ref  # relative only
        assert (run_dir / unquote(ref)).is_file(), ref
    rrds = sorted(p.name for p in (run_dir / "recordings").glob("*.rrd"))
    assert rrds and all(any(r.endswith(n) for r in refs.links) for n in rrds)
    assert "rerun recordings/" in page  # the command that opens a recording
    # one time-history figure per explicit case, one branch diagram, the summary and the boundary
    pngs = {Path(r).name for r in refs.imgs}
    assert {"summary__t1.png", "boundary__t1.png", "branches__t1__de0_dr0.png"} <= pngs
    assert sum(n.startswith("th__") for n in pngs) == 2


def test_summary_uses_words_units_and_the_data_simulators(run_dir):
    """The summary's columns are words with units, one per simulator found in the agreement table."""
    from pss.report import summary

    agr = pd.read_parquet(run_dir / "tables" / "agreement.parquet")
    models = summary.models_of_agreement(agr)
    assert models  # the tiny campaign runs at least one simulator
    page = (run_dir / "index.html").read_text()
    head = page[page.index("id=summary-critical"):]
    head = head[:head.index("</thead>")]
    for m in models:
        assert f"{summary.model_name(m)}: onset" in head
    assert "_deg" not in head and "_s<" not in head  # no snake_case headers
    assert "reconstructed, not the paper" in page or "Provenance" in page
    assert (run_dir / "airplanes").is_dir() and any((run_dir / "airplanes").glob("*.yaml"))


def test_agree_window_matches_the_tables_rule():
    """The window the summary prints is the one pss.campaign.tables._agree applies (checked at its edges)."""
    from pss.campaign.tables import _agree
    from pss.report import summary

    r = pd.Series({"pss_fold_da_deg": 6.0, "pss_multi_stable_da_deg": 0.0, "autorotation": True,
                   "tolerance_deg": 2.0})
    lo, hi = summary.agree_window(r)
    assert (lo, hi) == (-2.0, 8.0)  # the stable autorotation at da = 0 opens the window at -tol
    assert summary.loosened_by_autorotation(r)
    for onset in (0.0, 1.0, 7.9):
        assert _agree(onset, "ok", 0.0, 6.0, True, 2.0)
    assert not _agree(8.1, "ok", 0.0, 6.0, True, 2.0)
    r2 = pd.Series({"pss_fold_da_deg": float("nan"), "pss_multi_stable_da_deg": 24.0, "autorotation": False,
                    "tolerance_deg": 2.0})
    lo2, hi2 = summary.agree_window(r2)
    assert lo2 == 22.0 and hi2 == float("inf")
    assert _agree(22.5, "ok", 24.0, float("nan"), False, 2.0) and not _agree(21.5, "ok", 24.0, float("nan"), False, 2.0)


def test_boundary_is_broken_at_a_pole():
    """A curve that runs out of the box and comes back from the far side is never joined across."""
    import numpy as np

    from pss.report.figures import break_at_jumps

    p = np.linspace(-1, 1, 9)
    da = np.array([1.0, 2.0, 3.0, 30.0, np.nan, -30.0, -3.0, -2.0, -1.0])  # steps below 40% of the box kept
    de = np.zeros(9)
    pieces = break_at_jumps(p, da, de, (-50.0, 50.0, -1.0, 1.0))
    assert [list(x) for x in pieces] == [[0, 1, 2, 3], [5, 6, 7, 8]]
    da2 = np.array([1.0, 2.0, 3.0, 30.0, -30.0, -3.0, -2.0, -1.0, 0.0])  # a pole between two samples
    pieces2 = break_at_jumps(p, da2, de, (-50.0, 50.0, -1.0, 1.0))
    assert [list(x) for x in pieces2] == [[0, 1, 2, 3], [4, 5, 6, 7, 8]]


def _browser_checks(page, width):
    page.set_viewport_size({"width": width, "height": 900})
    page.reload(wait_until="load")
    return page.evaluate("""() => {
        const s = [...document.querySelectorAll('table.summary')].map(t => {
            const r = t.getBoundingClientRect();
            return [t.id, t.scrollWidth, t.clientWidth, r.right];
        });
        const wraps = [...document.querySelectorAll('table.summary td')].map(td => {
            const c = getComputedStyle(td);
            return c.overflowWrap + ' ' + c.wordBreak;
        });
        return {doc: document.documentElement.scrollWidth, win: window.innerWidth, tables: s,
                wraps: [...new Set(wraps)]};
    }""")


@pytest.mark.skipif(not Path(CHROMIUM).exists(), reason="Debian chromium not installed (apt-get install chromium)")
def test_report_in_headless_chromium(run_dir):
    from playwright.sync_api import sync_playwright

    errors = []
    n_agree = len(pd.read_parquet(run_dir / "tables" / "agreement.parquet"))
    assert n_agree > 0
    widths = {}
    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=ARGS, headless=True)
        try:
            page = browser.new_page(viewport={"width": 1400, "height": 900})
            page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
            page.on("pageerror", lambda e: errors.append(str(e)))
            page.on("requestfailed", lambda r: errors.append(f"request failed: {r.url}"))
            page.goto((run_dir / "index.html").as_uri(), wait_until="load")
            imgs = page.eval_on_selector_all(
                "img", "els => els.map(e => [e.getAttribute('src'), e.complete, e.naturalWidth])")
            hrefs = page.eval_on_selector_all("a", "els => els.map(e => e.href)")
            rows = page.eval_on_selector_all("#summary-critical tbody tr", "els => els.length")
            for w in (1400, 1024, 800):
                widths[w] = _browser_checks(page, w)
        finally:
            browser.close()
    assert not errors, errors
    assert imgs and all(done and width > 0 for _, done, width in imgs), imgs
    for h in hrefs:
        u = urlparse(h)
        if u.fragment and u.path.endswith("index.html"):
            continue  # in-page anchors (#study-..., #case-...)
        assert u.scheme == "file" and Path(unquote(u.path)).is_file(), h
    assert rows == n_agree
    for w, m in widths.items():
        assert m["doc"] <= m["win"], (w, m)  # no horizontal scroll of the page
        assert {t[0] for t in m["tables"]} >= {"summary-critical", "summary-cases"}, m
        for tid, scroll_w, client_w, right in m["tables"]:
            assert scroll_w <= client_w and right <= w, (w, tid, scroll_w, client_w, right)
        # fitting by breaking words ("magnitu de") is not fitting: no cell may break inside a word
        assert m["wraps"] == ["normal normal"], (w, m["wraps"])


def test_summary_with_claim_columns_and_a_fourth_simulator():
    """With issue 10's claim columns and a fourth simulator the summary shows them; without them it says
    that no structured claim was given. Expected values are the synthetic inputs."""
    from pss.report import summary

    base = {"study": "s", "airplane": "A", "de_deg": 0.0, "dr_deg": 0.0, "side": 1, "pss_fold_da_deg": 6.0,
            "pss_multi_stable_da_deg": 3.0, "autorotation": False, "tolerance_deg": 2.0}
    for m, onset in (("appendix_a", 5.0), ("jsbsim_native", 9.5)):
        base.update({f"{m}_onset_da_deg": onset, f"{m}_onset_s": 2.0, f"{m}_status": "ok",
                     f"{m}_agrees": onset <= 8.0})
    plain = summary.critical_table(pd.DataFrame([base]), {"s": {"paper": "a jump near 6 deg"}})
    assert "no structured claim" in plain and "JSBSim native: onset" in plain and "Appendix A: onset" in plain
    assert "[1.0, 8.0]" in plain  # window: min(multi, fold) - tol .. fold + tol
    claims = dict(base, paper_claim="critical aileron 5-6 deg", appendix_a_matches_paper=True,
                  jsbsim_native_matches_paper=False)
    page = summary.critical_table(pd.DataFrame([claims]), {"s": {"paper": "ignored when a claim is given"}})
    assert "critical aileron 5-6 deg" in page and "ignored" not in page
    assert "1 of 2" in page and "no structured claim" not in page
    assert summary.header("jsbsim_native_onset_da_deg") == "JSBSim native: onset aileron, deg"
