"""The paper campaign on the cross-validated picks (campaigns/schy_hannah_1977_xv.yaml): every claim's role
follows its own airplane's provenance, the shipped set is the paper campaign unchanged, and the report counts
the two sets apart, side by side. Plan level only (no simulation): the roles are decided before any run."""

from pathlib import Path

import pytest

from pss.campaign.plan import fitted_targets, paper_claims
from pss.campaign.schema import CampaignError, load_campaign, parse_campaign
from pss.campaign.tables import claims_summary_by_set
from pss.report.claims import claims_block
from pss.yaml_io import load_yaml

REPO = Path(__file__).resolve().parents[2]
XV = REPO / "campaigns" / "schy_hannah_1977_xv.yaml"
PAPER = REPO / "campaigns" / "schy_hannah_1977.yaml"


def _roles(lc):
    return {(c.study, c.index): (c.role, c.airplane_set) for c in paper_claims(lc)}


def test_roles_follow_each_airplanes_provenance():
    lc = load_campaign(XV)
    roles = _roles(lc)
    # A_xv was chosen on Fig. 3 (its provenance: [met; fitted] A.fig3); the shipped A was not
    assert "A.fig3" in fitted_targets(lc.airplanes["A_xv"].provenance)
    assert "A.fig3" not in fitted_targets(lc.airplanes["A"].provenance)
    for k in range(4):  # three Fig. 3 cases and the critical range
        assert roles[("fig2_3_A", k)] == ("held_out", "shipped")
        assert roles[("fig2_3_A_xv", k)] == ("fitted", "picks")
    for k in range(2):  # Fig. 1 is held out of both
        assert roles[("fig1_A_pulse", k)][0] == roles[("fig1_A_pulse_xv", k)][0] == "held_out"
    assert "B.fig5" in fitted_targets(lc.airplanes["B_xv"].provenance)
    assert all(roles[("fig4_5_B_xv", k)] == ("fitted", "picks") for k in range(3))
    # C has no pick: the picks set carries the shipped C with the same roles
    assert [roles[("fig8_9_C", k)][0] for k in range(3)] == [roles[("fig8_9_C_xv", k)][0] for k in range(3)]


def test_shipped_set_is_the_paper_campaign():
    """The shipped studies of the xv campaign state the paper campaign's claims with the same roles (the
    'shipped' counts are then those of `pss run` on the paper campaign)."""
    xv, paper = load_campaign(XV), load_campaign(PAPER)
    mine = [(c.study, c.text, c.role, c.da_deg, c.jump, c.critical_lo_deg, c.critical_hi_deg)
            for c in paper_claims(xv) if c.airplane_set == "shipped"]
    theirs = [(c.study, c.text, c.role, c.da_deg, c.jump, c.critical_lo_deg, c.critical_hi_deg)
              for c in paper_claims(paper)]
    assert mine == theirs
    xs = {s.name: s for s in xv.campaign.studies}
    for s in paper.campaign.studies:
        if s.claims:  # same cases and settings as the paper campaign, so the same jobs
            assert xs[s.name].cases_da_deg == s.cases_da_deg and xs[s.name].de_deg == s.de_deg
            assert xs[s.name].settings(xv.campaign.settings) == s.settings(paper.campaign.settings)


def test_a_pick_target_named_on_the_shipped_airplane_is_refused():
    data = load_yaml(XV)
    st = next(s for s in data["studies"] if s["name"] == "fig2_3_A")
    st["claims"][1]["calibrated_by"] = ["A.fig3"]  # the shipped A was not fitted on Fig. 3
    with pytest.raises(CampaignError, match=r"studies\[1\]\.claims\[1\]\.calibrated_by: \['A.fig3'\] not among"):
        paper_claims(parse_campaign(data, "xv.yaml", XV.parent))


def test_bad_airplane_set_names_file_key_and_value():
    data = load_yaml(XV)
    data["studies"][0]["airplane_set"] = "two words"
    with pytest.raises(CampaignError, match=r"xv\.yaml: studies\[0\]\.airplane_set: .*two words"):
        parse_campaign(data, "xv.yaml", XV.parent)


def test_report_counts_sets_apart_side_by_side():
    """Hand-made claims: set 'shipped' 1 of 2 held out; set 'picks' 1 of 1 fitted, 0 of 1 held out."""
    def c(s, text, role, ok):
        return {"study": s, "case_id": f"{s}__da5", "claim_index": 0, "model": "appendix_a", "claim": text,
                "paper_jump": True, "verdict": "jump" if ok else "no_jump", "matches": ok, "role": role,
                "assumption": "", "airplane_set": "shipped" if not s.endswith("_xv") else "picks"}

    claims = [c("f3", "Fig. 3", "held_out", False), c("f1", "Fig. 1", "held_out", True),
              c("f3_xv", "Fig. 3", "fitted", True), c("f1_xv", "Fig. 1", "held_out", False)]
    by = claims_summary_by_set(claims)
    assert list(by) == ["shipped", "picks"]
    assert by["shipped"]["appendix_a"] == {"held_out": {"k": 1, "n": 2}, "fitted": {"k": 0, "n": 0}}
    assert by["picks"]["appendix_a"] == {"held_out": {"k": 0, "n": 1}, "fitted": {"k": 1, "n": 1}}
    html = claims_block({"models": ["appendix_a"], "claims": claims, "claims_summary_by_set": by,
                         "claims_summary": {"appendix_a": {"held_out": {"k": 1, "n": 3},
                                                           "fitted": {"k": 1, "n": 1}}}})
    assert "<td class=t>appendix_a</td><td>1 of 2</td><td>0 of 0</td><td>0 of 1</td><td>1 of 1</td>" in html
    assert "id=claims-summary" not in html  # not the sum of the sets
    # one row per claim with both sets' verdicts: Fig. 3 differs on shipped, reproduced (fitted) on picks
    row = html.split("<td class=t>Fig. 3</td>")[1].split("</tr>")[0]
    assert row.index("differs") < row.index("reproduced") and "(fitted)" in row
    assert claims_summary_by_set([{**x, "airplane_set": ""} for x in claims]) == {}


def test_a_fitted_figure_no_claim_names_is_noted():
    """A_xv was fitted on Fig. 3; a campaign whose Fig. 3 claims on A_xv forget calibrated_by gets a note (those
    claims would count as held out). The shipped xv campaign names every fitted figure."""
    from pss.campaign.plan import unnamed_fitted_figures

    assert unnamed_fitted_figures(load_campaign(XV)) == []
    data = load_yaml(XV)
    st = next(s for s in data["studies"] if s["name"] == "fig2_3_A_xv")
    for c in st["claims"]:
        c.pop("calibrated_by", None)
    notes = unnamed_fitted_figures(parse_campaign(data, "xv.yaml", XV.parent))
    assert len(notes) == 1 and "A_xv" in notes[0] and "A.fig3" in notes[0]
