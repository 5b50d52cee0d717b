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

from pss.campaign import run_campaign

from tests.test_campaign_helpers import tiny_campaign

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
        assert not urlparse(ref).scheme and not ref.startswith("/"), ref  # relative only
        assert (run_dir / unquote(ref)).is_file(), ref
    rrds = sorted(p.name for p in (run_dir / "recordings").glob("*.rrd"))
    assert rrds and all(any(r.endswith(n) for r in refs.links) for n in rrds)
    assert "rerun recordings/" in page  # the command that opens a recording
    # one time-history figure per explicit case, one branch diagram, the summary and the boundary
    pngs = {Path(r).name for r in refs.imgs}
    assert {"summary__t1.png", "boundary__t1.png", "branches__t1__de0_dr0.png"} <= pngs
    assert sum(n.startswith("th__") for n in pngs) == 2


@pytest.mark.skipif(not Path(CHROMIUM).exists(), reason="Debian chromium not installed (apt-get install chromium)")
def test_report_in_headless_chromium(run_dir):
    from playwright.sync_api import sync_playwright

    errors = []
    n_agree = len(pd.read_parquet(run_dir / "tables" / "agreement.parquet"))
    assert n_agree > 0
    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=ARGS, headless=True)
        try:
            page = browser.new_page()
            page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
            page.on("pageerror", lambda e: errors.append(str(e)))
            page.on("requestfailed", lambda r: errors.append(f"request failed: {r.url}"))
            page.goto((run_dir / "index.html").as_uri(), wait_until="load")
            imgs = page.eval_on_selector_all(
                "img", "els => els.map(e => [e.getAttribute('src'), e.complete, e.naturalWidth])")
            hrefs = page.eval_on_selector_all("a", "els => els.map(e => e.href)")
            rows = page.eval_on_selector_all("#agreement tbody tr", "els => els.length")
            heads = page.eval_on_selector_all("#agreement thead th", "els => els.map(e => e.textContent)")
        finally:
            browser.close()
    assert not errors, errors
    assert imgs and all(done and width > 0 for _, done, width in imgs), imgs
    for h in hrefs:
        u = urlparse(h)
        assert u.scheme == "file" and Path(unquote(u.path)).is_file(), h
    assert rows == n_agree
    for col in ("airplane", "de_deg", "dr_deg", "pss_fold_da_deg", "pss_multi_stable_da_deg",
                "appendix_a_onset_da_deg", "appendix_a_onset_s", "gravity_free_onset_da_deg", "agree"):
        assert col in heads
