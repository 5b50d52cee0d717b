"""The paper campaign's tables never contradict themselves: every case verdict lies inside (jump) or
outside (no jump) its simulator's jump set, and the claims are counted from the same verdicts.

Run on the real campaign file (campaigns/schy_hannah_1977.yaml: its studies, windows, cases and
claims), restricted to the fast integrators, to the studies that simulate (the PSS-only diagrams of
Figs. 6 and 10 have no verdicts) and a coarse scan (4-deg grid, 0.5-deg tolerance) to stay within the
CI budget. The property does not depend on the resolution: whatever the grid, a case's
simulation is one of its onset search's evaluations (same job key, same window), and the jump set is
assembled from those evaluations; a window, sign or key mismatch between cases and scans, or a wrong
interval assembly, breaks it at any resolution.
"""


import pandas as pd
import pytest



@pytest.fixture(scope="module")
def run(paper_run_coarse):
    """The coarse paper run of tests/conftest.py (shared with tests/report/test_report_words.py)."""
    return paper_run_coarse


def _in_set(sets, row):
    sub = sets[(sets["study"] == row["study"]) & (sets["model"] == row["model"])
               & (sets["de_deg"] == row["de_deg"]) & (sets["dr_deg"] == row["dr_deg"])]
    a = abs(row["da_deg"])
    return bool(((sub["low_deg"].abs() - 1e-9 <= a) & (a <= sub["high_deg"].abs() + 1e-9)).any())


def test_case_verdicts_lie_in_their_jump_sets(run):
    out, man = run
    cases = pd.read_parquet(out / "tables" / "cases.parquet")
    sets = pd.read_parquet(out / "tables" / "jump_sets.parquet")
    critical = {s["name"] for s in man["studies"] if s["critical"]}
    checked = 0
    for _, r in cases[cases["study"].isin(critical) & cases["jumped"].notna()].iterrows():
        assert bool(r["jumped"]) == _in_set(sets, r), (r["role"], r["study"], r["model"], r["da_deg"], r["verdict"])
        checked += 1
    explicit = cases[(cases["role"] == "case") & cases["study"].isin(critical)]
    assert len(explicit) >= 2 * 11  # every explicit case of a critical study (x 2 checks) was checked
    assert checked > len(explicit)
    # three-way verdict: jumped means "jump within the window"
    assert set(cases["verdict"]) <= {"jump", "jump_after_window", "no_jump"}
    assert (cases["jumped"] == (cases["verdict"] == "jump")).all()


def test_claims_counted_from_the_case_verdicts(run):
    out, man = run
    cases = pd.read_parquet(out / "tables" / "cases.parquet")
    explicit = cases[(cases["role"] == "case") & cases["paper_jump"].notna()]
    summ = man["claims_summary"]
    assert set(summ) == {"appendix_a", "gravity_free"}  # the checks, read from the data
    for m in summ:
        sub = explicit[explicit["model"] == m]
        case_claims = [c for c in man["claims"] if c["model"] == m and c["case_id"]]
        assert len(case_claims) == len(sub)
        assert sum(bool(c["matches"]) for c in case_claims) == int(sub["matches_paper"].sum())
        n = summ[m]["held_out"]["n"] + summ[m]["fitted"]["n"]
        assert n == len([c for c in man["claims"] if c["model"] == m and c["matches"] is not None])
    agr = pd.read_parquet(out / "tables" / "agreement.parquet")
    assert {"paper_claim", "paper_critical_lo_deg", "paper_critical_hi_deg", "claim_role",
            "appendix_a_matches_paper", "gravity_free_single_interval"} <= set(agr.columns)
