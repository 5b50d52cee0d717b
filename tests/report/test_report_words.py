"""What the report says about each case is what the tables hold, for every case of the paper campaign.

The paper campaign (campaigns/schy_hannah_1977.yaml: its studies, windows, cases and claims) is run as in
tests/campaign/test_campaign_paper.py (the two fast integrators, the studies that simulate, a coarse 4-deg scan:
the property does not depend on the resolution), the HTML report is built and parsed, and every cell of
the two summary tables is compared with the rows of tables/agreement, tables/cases and
tables/jump_sets: a cell says "no jump" exactly where the search found no interval, names the
number of intervals exactly where there are several, shows the table's onset and grade, and never says
two things ("no jump" beside "intervals"; "jump" beside "no jump").
"""

from html.parser import HTMLParser

import pandas as pd
import pytest

from pss.report import summary

MODELS = ["appendix_a", "gravity_free"]


@pytest.fixture(scope="module")
def run(paper_run_coarse):
    """The coarse paper run of tests/conftest.py, report included (shared with
    tests/campaign/test_campaign_paper.py)."""
    return paper_run_coarse[0]


class _Tables(HTMLParser):
    """{table id: [[(data-h, text, first href), ...] per row]} of every table with an id."""

    def __init__(self):
        super().__init__()
        self.tables, self._id, self._cell, self._row = {}, None, None, None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "table" and a.get("id"):
            self._id = a["id"]
            self.tables[self._id] = []
        elif tag == "tr" and self._id:
            self._row = []
        elif tag == "td" and self._row is not None:
            self._cell = [a.get("data-h", ""), "", None]
        elif tag == "a" and self._cell is not None and self._cell[2] is None:
            self._cell[2] = a.get("href")
        elif tag == "br" and self._cell is not None:
            self._cell[1] += "\n"

    def handle_endtag(self, tag):
        if tag == "td" and self._cell is not None:
            self._row.append(tuple(self._cell))
            self._cell = None
        elif tag == "tr" and self._row is not None:
            if self._row:
                self.tables[self._id].append(self._row)
            self._row = None
        elif tag == "table":
            self._id = None

    def handle_data(self, data):
        if self._cell is not None:
            self._cell[1] += data


def _parse(out):
    p = _Tables()
    p.feed((out / "index.html").read_text())
    return p.tables


def _says_two_things(text: str) -> bool:
    t = text.lower()
    return ("no jump" in t and "interval" in t) or ("no jump" in t and "jump at" in t.replace("no jump", ""))


def test_critical_cells_say_what_the_tables_hold(run):
    agr = pd.read_parquet(run / "tables" / "agreement.parquet")
    sets = pd.read_parquet(run / "tables" / "jump_sets.parquet")
    rows = _parse(run)["summary-critical"]
    assert len(rows) == len(agr) > 0
    checked = 0
    for cells, (_, r) in zip(rows, agr.iterrows()):
        assert cells[0][2] == f"#study-{r['study']}"
        by_head = {h: text for h, text, _ in cells}
        for m in MODELS:
            text = by_head[f"{summary.model_name(m)}: onset \u03b4a, deg; verdict"]
            sub = sets[(sets["study"] == r["study"]) & (sets["model"] == m) & (sets["de_deg"] == r["de_deg"])
                       & (sets["dr_deg"] == r["dr_deg"]) & (sets["side"] == r["side"])]
            assert not _says_two_things(text), text
            assert int(r[f"{m}_jump_intervals"]) == len(sub)
            if r[f"{m}_outcome"] == "no_jump":
                assert len(sub) == 0 and text.startswith("no jump"), text
                assert pd.isna(r[f"{m}_single_interval"])
            elif r[f"{m}_outcome"] == "jump":
                assert len(sub) >= 1 and text.startswith(summary.deg(r[f"{m}_onset_da_deg"])), text
                assert abs(sub["low_deg"].iloc[0] - r[f"{m}_onset_da_deg"]) < 1e-9
                assert (f"{len(sub)} separate intervals" in text) == (len(sub) > 1), text
                assert bool(r[f"{m}_single_interval"]) == (len(sub) == 1)
            g = r[f"{m}_grade"]
            assert f"PSS: {summary.GRADE_TEXT[g] if isinstance(g, str) else 'no verdict'}" in text, text
            mp = r[f"{m}_matches_paper"]
            if not pd.isna(mp):
                assert ("paper: matches" if mp else "paper: differs") in text, text
            checked += 1
    assert checked == len(agr) * len(MODELS)


def test_case_cells_say_what_the_tables_hold(run):
    cases = pd.read_parquet(run / "tables" / "cases.parquet")
    cases = cases[cases["role"] == "case"]
    rows = _parse(run)["summary-cases"]
    ids = list(dict.fromkeys(cases["case_id"]))
    assert len(rows) == len(ids) > 0
    checked = 0
    for cells in rows:
        cid = cells[0][2].removeprefix("#case-")
        by_head = {h: text for h, text, _ in cells}
        for m in MODELS:
            r = cases[(cases["case_id"] == cid) & (cases["model"] == m)].iloc[0]
            text = by_head[summary.model_name(m)]
            assert not _says_two_things(text), text
            o = r["outcome"]
            if o == "no_jump":
                assert text.startswith("no jump") and "jump at" not in text, text
            elif o == "jump":
                assert text.startswith(f"jump at {r['onset_s']:.1f}"), text
            elif o == "jump_after_window":
                assert text.startswith("jump after the window"), text
            else:
                assert text.startswith(o.replace("_", " ")), text
            if not pd.isna(r["matches_paper"]):
                assert ("paper: matches" if r["matches_paper"] else "paper: differs") in text, text
            checked += 1
    assert checked == len(ids) * len(MODELS)


def test_glossary_terms_are_linked_once_to_an_entry(run):
    page = (run / "index.html").read_text()
    assert "id=glossary" in page
    from pss.report.html import GLOSSARY

    for anchor, *_ in GLOSSARY:
        assert f'id="g-{anchor}"' in page
        assert page.count(f'<a class=gl href="#g-{anchor}">') <= 1  # the first use only
    for anchor in ("basic", "fold", "attractor", "grades", "held-out", "gravity"):
        assert f'<a class=gl href="#g-{anchor}">' in page, anchor
