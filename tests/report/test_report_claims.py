"""The report's claims block on a hand-made manifest: counts per simulator (read from the data, so a
fourth check appears by itself), held out and fitted apart, disagreements linked to their anchors."""

from pss.report.claims import claims_block


def test_claims_block_counts_and_links():
    man = {"models": ["appendix_a", "jsbsim_native"],
           "claims_summary": {"appendix_a": {"held_out": {"k": 1, "n": 2}, "fitted": {"k": 0, "n": 1}},
                              "jsbsim_native": {"held_out": {"k": 2, "n": 2}, "fitted": {"k": 1, "n": 1}}},
           "claims": [
               {"study": "s", "case_id": "s__de0_dr0_da5", "claim_index": 0, "model": "appendix_a",
                "claim": "jumps", "paper_jump": True, "verdict": "no_jump", "matches": False,
                "role": "held_out", "assumption": "pulse 1 s assumed"},
               {"study": "s", "case_id": None, "claim_index": 1, "model": "appendix_a", "claim": "near 5",
                "paper_jump": None, "paper_critical_deg": [4.5, 5.5], "verdict": "first onset 6.00 deg",
                "matches": False, "role": "fitted", "assumption": ""},
               {"study": "s", "case_id": "s__de0_dr0_da4", "claim_index": 2, "model": "jsbsim_native",
                "claim": "no jump", "paper_jump": False, "verdict": "no_jump", "matches": True,
                "role": "held_out", "assumption": ""}]}
    html = claims_block(man)
    assert "<td class=t>jsbsim_native</td><td>2 of 2</td><td>1 of 1</td>" in html
    assert "<td class=t>appendix_a</td><td>1 of 2</td><td>0 of 1</td>" in html
    assert 'href="#case-s__de0_dr0_da5"' in html and 'href="#study-s"' in html
    assert "pulse 1 s assumed" in html and "4.5-5.5 deg" in html
    assert "s__de0_dr0_da4" not in html  # a reproduced claim is not listed as a disagreement
    assert claims_block({"claims_summary": {}}) == ""
