"""The paper's claims as data (pss.validation.paper_cases), read from the paper campaign.

Expected verdicts are typed here from the text of Schy & Hannah (1977) (the quotes in each case's
``claim``), not from the campaign file or the code: Fig. 1, 10-deg pulse jumps, 5-deg does not; Fig. 3,
"critical near 5 deg", so 4 no, 5 and 6 jump; Fig. 5, 4 and 5 deg jump; Fig. 7, -24 deg jumps
"between 3 and 4 sec", -10 and -20 do not; Fig. 9, -6 deg jumps "between 4 and 6 sec", -4 does not;
Fig. 12, no jump.
"""

from __future__ import annotations

from pss.validation import paper_cases as pc

#: (airplane, paper da deg, de deg, jump, onset interval s) per figure, from the paper's text
PAPER = {
    1: [("A", 5, 0, False, None), ("A", 10, 0, True, None)],
    3: [("A", 4, 0, False, None), ("A", 5, 0, True, None), ("A", 6, 0, True, None)],
    5: [("B", 4, 2, True, None), ("B", 5, 2, True, None)],
    7: [("C", -10, 0, False, None), ("C", -20, 0, False, None), ("C", -24, 0, True, (3.0, 4.0))],
    9: [("C", -4, 3, False, None), ("C", -6, 3, True, (4.0, 6.0))],
    12: [("D", 10, 0, False, None), ("D", 20, 0, False, None), ("D", 30, 0, False, None)],
}


def test_cases_are_the_papers_verdicts():
    """Every figure's cases, read from the campaign, carry the paper's verdicts and onset intervals."""
    got = {}
    for c in pc.CASES:
        got.setdefault(c.figure, []).append((c.airplane, c.paper_da_deg, c.de_deg, c.paper_jumped, c.paper_onset_s))
    assert got == PAPER


def test_case_ids_and_pulses():
    """The ids the ensemble tables use, our (mirrored) aileron, and Fig. 1's pulse (the campaign's 1-s
    assumption); every other case is a constant aileron."""
    assert [c.case for c in pc.CASES] == [
        "fig1_A_pulse5", "fig1_A_pulse10", "fig3_A_da4", "fig3_A_da5", "fig3_A_da6", "fig5_B_da4", "fig5_B_da5",
        "fig7_C_da10", "fig7_C_da20", "fig7_C_da24", "fig9_C_de3_da4", "fig9_C_de3_da6", "fig12_D_da10",
        "fig12_D_da20", "fig12_D_da30"]
    for c in pc.CASES:
        assert c.pulse_s == (1.0 if c.figure == 1 else None)
        # Fig. 9 alone ties its jump to a bank interval ("as the airplane banks from 180 deg to 360 deg")
        assert c.window_bank_deg == (360.0 if c.figure == 9 else None)
        assert c.da_deg == abs(c.paper_da_deg)
        assert c.study and c.text.startswith(f"Fig. {c.figure}")


def test_critical_claims_from_the_campaign():
    """The critical-aileron claims: Fig. 3 'near 5 deg, rather than 6', Fig. 4/5 'above 4 deg or 5 deg',
    Fig. 7 between -20 and -24 deg, Fig. 9 between -4 and -6 deg (our sign)."""
    got = {(c.airplane, c.de_deg): c.paper_range_deg for c in pc.critical_claims()}
    assert got == {("A", 0.0): (4.5, 5.5), ("B", 2.0): (4.0, 5.0), ("C", 0.0): (20.0, 24.0), ("C", 3.0): (4.0, 6.0)}
