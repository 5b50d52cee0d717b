"""The three grades of agreement (pss.campaign.tables.grade) and the one text of an outcome
(pss.report.summary.outcome_words).

Expected grades are worked out by hand from the rule's definition (module docstring of
pss.campaign.tables) on the paper's own numbers: airplane A folds near 6 deg and its time history jumps
near 5 deg (1 deg apart, inside the 2-deg tolerance: sharp); C at de = 3 deg folds near 4 deg and the
time history jumps at 6 deg (2 deg: the edge of sharp). The tolerance is the campaign's 2 deg.
"""

import math

import pandas as pd
import pytest

from pss.campaign.tables import _agree, agrees, band_width_deg, basic_loss_da_deg, grade, search_outcome
from pss.report import summary

NAN = math.nan


@pytest.mark.parametrize("outcome, onset, crit, band_lo, want", [
    ("jump", 5.0, 6.0, 4.0, "sharp"),          # the paper's A: 1 deg below the fold
    ("jump", 8.0, 6.0, 4.0, "sharp"),          # tol above the fold: still within tol of it
    ("jump", 8.1, 6.0, 4.0, "disagrees"),      # beyond fold + tol
    ("jump", 3.0, 6.0, 4.0, "inside_band"),    # band [4, 6] widened by tol below: 2 .. 4
    ("jump", 1.9, 6.0, 4.0, "disagrees"),      # below band_lo - tol
    ("jump", 1.0, 6.0, 0.0, "inside_band"),    # autorotation at da = 0: the band starts at 0
    ("no_jump", NAN, 6.0, 4.0, "disagrees"),   # a fold in the range: a jump must happen
    ("jump", -6.0, -4.0, -3.5, "sharp"),       # the paper's C at de = 3: 2 deg past the fold, signs mirrored
    ("jump", 24.4, NAN, 24.0, "inside_band"),  # no fold: a jump possible from the other stable branch on
    ("no_jump", NAN, NAN, 24.0, "inside_band"),
    ("jump", 21.0, NAN, 24.0, "disagrees"),
    ("no_jump", NAN, NAN, NAN, "sharp"),       # nothing predicted in the range, nothing found
    ("jump", 10.0, NAN, NAN, "disagrees"),
    ("jump", 5.0, 5.5, 5.0, "sharp"),          # sharp takes precedence where the band overlaps it
    ("unresolved", NAN, 6.0, 4.0, "unresolved"),
    ("unresolved", 5.0, 6.0, 4.0, "unresolved"),
    ("no_verdict", NAN, 6.0, 4.0, None),
    ("diverged", NAN, 6.0, 4.0, None),
])
def test_grade_by_hand(outcome, onset, crit, band_lo, want):
    assert grade(outcome, onset, crit, band_lo, 2.0) == want


def test_agrees_is_grade_not_disagrees_and_never_unresolved():
    assert agrees("sharp") is True and agrees("inside_band") is True and agrees("disagrees") is False
    assert agrees("unresolved") is None and agrees(None) is None
    # the flag the tables carried before the grades is the same function
    assert _agree(5.0, "ok", 4.0, 6.0, False, 2.0) and not _agree(9.0, "ok", 4.0, 6.0, False, 2.0)


def test_search_outcome():
    assert search_outcome({"status": "ok", "onset_da_deg": 6.2}) == "jump"
    assert search_outcome({"status": "no jump", "onset_da_deg": NAN}) == "no_jump"
    assert search_outcome({"status": "unresolved"}) == "unresolved"
    assert search_outcome({"status": "no verdict"}) == "no_verdict"


def test_band_width_and_basic_loss():
    assert band_width_deg(6.0, 0.0, 30.0) == 6.0
    assert band_width_deg(NAN, 24.0, 40.0) == 16.0  # no critical control: to the end of the range
    assert math.isnan(band_width_deg(6.0, NAN, 30.0))
    b = pd.DataFrame({"branch": ["I"] * 5 + ["II"], "basic": [True] * 5 + [False],
                      "da_deg": [-2.0, 0.0, 1.0, 2.0, 3.0, 1.5],
                      "attractor": [False, True, True, False, False, False]})
    assert basic_loss_da_deg(b, +1) == 2.0   # the first sample of branch I on that side that is no attractor
    assert basic_loss_da_deg(b, -1) == -2.0
    assert math.isnan(basic_loss_da_deg(b[b["da_deg"] < 2.0].iloc[1:], +1))
    assert math.isnan(basic_loss_da_deg(None, +1))
    # the row at a fold: its zero eigenvalue is +-1e-15 by rounding, the fold is its own candidate (the
    # f15 import's basic fold at 51.7522 deg flipped between runs on this sign)
    f = pd.DataFrame({"branch": ["I"] * 3, "basic": [True] * 3, "da_deg": [51.0, 51.75, 51.7522],
                      "attractor": [True, True, False], "max_real_eig": [-0.25, -7e-3, 1.9e-15]})
    assert math.isnan(basic_loss_da_deg(f, +1))
    f.loc[2, "max_real_eig"] = 2e-3  # a real loss of stability at that sample still counts
    assert basic_loss_da_deg(f, +1) == 51.7522


def test_outcome_words_say_one_thing():
    no = summary.outcome_words("no_jump", n_intervals=0)
    assert "no jump" in no and "interval" not in no
    one = summary.outcome_words("jump", 6.1875, 9.04, 1)
    assert "6.2\u00b0" in one and "9.0\u00a0s" in one and "interval" not in one
    two = summary.outcome_words("jump", 22.0, 3.0, 2)
    assert "2 separate intervals" in two
    un = summary.outcome_words("unresolved", reason="still departing at 10 s")
    assert "unresolved" in un and "no jump" not in un and "still departing" in un
    case = summary.outcome_words("jump", onset_s=2.5, where="p=2.00 rad/s (not basic, stable)")
    assert case.startswith("jump at 2.5") and "115 deg/s" in case


def test_detector_text_carries_units():
    t = summary.rates_in_degps("none near (nearest p=1.75 rad/s, not basic, stable, distance 1.59, oscillating +-0.95)")
    assert "p = 100 deg/s" in t and "distance 1.59 units" in t and "oscillating +-0.95 units" in t
    assert summary.rates_in_degps(t) == t  # idempotent: a unit is never added twice


def test_grade_cell_and_headline_count():
    row = {"study": "s", "airplane": "A", "de_deg": 0.0, "dr_deg": 0.0, "side": 1, "pss_fold_da_deg": 6.0,
           "pss_multi_stable_da_deg": 0.0, "autorotation": True, "tolerance_deg": 2.0,
           "pss_critical_da_deg": 6.0, "pss_critical_kind": "fold", "pss_band_lo_da_deg": 0.0,
           "pss_band_width_deg": 6.0}
    rows = []
    for onset, g in ((6.2, "sharp"), (1.0, "inside_band"), (9.0, "disagrees"), (NAN, "unresolved")):
        rows.append(dict(row, appendix_a_onset_da_deg=onset, appendix_a_onset_s=9.0,
                         appendix_a_status="unresolved" if g == "unresolved" else "ok",
                         appendix_a_outcome="unresolved" if g == "unresolved" else "jump",
                         appendix_a_grade=g, appendix_a_agrees=agrees(g), appendix_a_jump_intervals=1))
    agr = pd.DataFrame(rows)
    page = summary.critical_table(agr, {})
    for word in ("sharp", "inside the band", "disagrees", "unresolved"):
        assert f">{word}</a>" in page
    assert "6.0\u00b0 wide" in page  # the band's width
    head = summary.grades_table(agr)
    cells = head[head.index("<tbody>"):].split("<td>")
    assert [c.split("<")[0] for c in cells[1:6]] == ["1", "1", "1", "1", "0"]


def test_gravity_reason_carries_units():
    t = summary.gravity_words("end apart: p 0.722 (gravity-free) vs 0.514 (Appendix A); "
                              "beta_deg 3.1 (gravity-free) vs -12 (Appendix A)")
    assert "p 41 deg/s (gravity-free) vs 29 deg/s (Appendix A)" in t  # 0.722 rad/s = 41.4 deg/s
    assert "beta 3.1 deg (gravity-free) vs -12 deg (Appendix A)" in t


def test_unresolved_claims_counted_apart():
    from pss.report.claims import claims_block

    man = {"models": ["appendix_a"], "claims_summary": {"appendix_a": {"held_out": {"k": 1, "n": 1},
                                                                       "fitted": {"k": 0, "n": 0}}},
           "claims": [{"study": "s", "case_id": "c1", "claim_index": 0, "model": "appendix_a", "claim": "jumps",
                       "paper_jump": True, "verdict": "jump", "matches": True, "role": "held_out",
                       "outcome": "jump"},
                      {"study": "s", "case_id": "c2", "claim_index": 1, "model": "appendix_a", "claim": "jumps",
                       "paper_jump": True, "verdict": "unresolved", "matches": None, "role": "held_out",
                       "outcome": "unresolved"}]}
    html = claims_block(man)
    assert "<td class=t>appendix_a</td><td>1 of 1</td><td>0 of 0</td><td>1</td>" in html
    assert "unresolved (not in k of n)" in html


def test_console_rows_carry_the_grade():
    from pss.campaign.tables import summary_rows

    agr = pd.DataFrame([{"airplane": "D", "de_deg": 0.0, "dr_deg": 0.0, "side": 1, "pss_fold_da_deg": NAN,
                         "pss_multi_stable_da_deg": 56.0, "agree": True, "appendix_a_onset_da_deg": NAN,
                         "appendix_a_outcome": "no_jump", "appendix_a_grade": "inside_band",
                         "appendix_a_jump_intervals": 0},
                        {"airplane": "C", "de_deg": 3.0, "dr_deg": 0.0, "side": 1, "pss_fold_da_deg": 3.96,
                         "pss_multi_stable_da_deg": 0.0, "agree": False, "appendix_a_onset_da_deg": 8.56,
                         "appendix_a_outcome": "jump", "appendix_a_grade": "disagrees",
                         "appendix_a_jump_intervals": 2, "appendix_a_matches_paper": False}])
    cols, rows = summary_rows(agr, ["appendix_a"])
    i = cols.index("appendi")
    assert rows[0][i] == "none B" and rows[0][cols.index("fold")] == "none"
    assert rows[1][i] == "8.6*x D"


def test_agree_window_and_pss_cell_for_a_subcritical_hopf_point():
    """C at de = 0 (fifth degree): the critical control is the subcritical Hopf point at 37.27 deg, the
    band starts at branch III (24.03 deg): the window the summary prints is grade's [22.03, 39.27]."""
    r = pd.Series({"pss_fold_da_deg": NAN, "pss_multi_stable_da_deg": 24.03, "autorotation": False,
                   "pss_critical_da_deg": 37.27, "pss_critical_kind": "hopf_subcritical",
                   "pss_cycle_da_deg": 34.53, "pss_cycle_kind": "homoclinic", "pss_band_lo_da_deg": 24.03,
                   "pss_band_width_deg": 13.24, "tolerance_deg": 2.0})
    lo, hi = summary.agree_window(r)
    assert (lo, hi) == pytest.approx((22.03, 39.27))
    for onset, g in ((22.1, "inside_band"), (39.2, "sharp"), (39.4, "disagrees"), (21.9, "disagrees")):
        assert grade("jump", onset, 37.27, 24.03, 2.0) == g
    cell = summary.pss_cell(r)
    assert "subcritical Hopf point" in cell and "homoclinic" in cell and "another stable branch" in cell
