"""The campaign treats the basic branch's Hopf point and its cycle family as candidates: scanned by the
onset searches, graded like a fold (pss.campaign.tables.critical_of, band_lo_of), and the predicted
post-jump attractor (predicted_attractor). Expected values are worked out by hand from the rule's
definition (module docstring of pss.campaign.tables) on airplane C at de = 0 (fifth degree: subcritical
Hopf point at 37.27 deg, its unstable cycle born homoclinic at 34.53 deg, branch III from 24.03 deg)."""

import math

import pandas as pd

from pss.campaign.plan import _candidate_values
from pss.campaign.tables import band_lo_of, critical_of, grade, predicted_attractor

NAN = math.nan


def test_subcritical_hopf_point_is_the_critical_control_before_the_fold():
    # C, de = 0: no fold, subcritical Hopf point: the jump must happen there
    assert critical_of(NAN, NAN, 37.27, "subcritical", 34.53, "homoclinic") == (37.27, "hopf_subcritical")
    # a fold beyond the Hopf point does not matter (the Hopf point comes first from da = 0)
    assert critical_of(40.0, NAN, 37.27, "subcritical", 34.53, "homoclinic") == (37.27, "hopf_subcritical")
    # supercritical: the small stable cycle takes over; the jump comes where it ends
    assert critical_of(40.0, NAN, 30.0, "supercritical", 33.0, "fold") == (33.0, "cycle_fold")
    # supercritical with a family stable to the range's end: the fold, else the loss of attractor
    assert critical_of(40.0, NAN, 30.0, "supercritical", NAN, "range") == (40.0, "fold")
    assert critical_of(NAN, 12.0, NAN, "none", NAN, "none") == (12.0, "basic_not_attractor")
    none = critical_of(NAN, NAN, NAN, "none", NAN, "none")
    assert math.isnan(none[0]) and none[1] == ""


def test_band_starts_where_the_unstable_cycle_is_born_if_that_is_nearer_zero():
    assert band_lo_of(24.03, "subcritical", 34.53) == 24.03  # C: branch III comes first
    assert band_lo_of(NAN, "subcritical", 34.53) == 34.53  # no other stable branch: the cycle's birth
    assert band_lo_of(30.0, "subcritical", 20.0) == 20.0
    assert band_lo_of(30.0, "supercritical", 20.0) == 30.0  # a stable cycle bounds no basin
    assert band_lo_of(-24.03, "subcritical", -34.53) == -24.03  # signed like the side
    assert math.isnan(band_lo_of(NAN, "none", NAN))


def test_c_onset_near_branch_three_is_inside_the_band_up_to_the_hopf_point():
    # the paper run's simulators jump at 24.3-25.4 deg: inside [24.03 - 2, 37.27 + 2]
    crit, _ = critical_of(NAN, NAN, 37.27, "subcritical", 34.53, "homoclinic")
    band = band_lo_of(24.03, "subcritical", 34.53)
    assert grade("jump", 24.4, crit, band, 2.0) == "inside_band"
    assert grade("jump", 37.0, crit, band, 2.0) == "sharp"
    assert grade("no_jump", NAN, crit, band, 2.0) == "disagrees"  # the Hopf point is in the range


def test_hopf_and_cycle_values_are_scan_points():
    cands = pd.DataFrame({"side": [1, -1], "basic_fold_da_deg": [NAN, NAN], "first_other_stable_da_deg": [24.0, -24.0],
                          "hopf_da_deg": [37.27, -37.27], "cycle_da_deg": [34.53, -34.53]})
    assert sorted(_candidate_values(cands, 1)) == [24.0, 34.53, 37.27]


def test_predicted_attractor_reads_steady_states_and_stable_cycles():
    orbits = pd.DataFrame({"family": [0, 0, 0, 1, 1], "da_deg": [2.25, 2.24, 2.22, 30.0, 31.0],
                           "stable": [True, True, False, False, False]})
    assert predicted_attractor(2.245, NAN, NAN, orbits, 0.1) == "cycle"  # between two stable orbits
    assert predicted_attractor(2.23, NAN, NAN, orbits, 0.1) == "none"  # between a stable and an unstable one
    assert predicted_attractor(2.245, 0.0, 0.0, orbits, 0.1) == "steady+cycle"
    assert predicted_attractor(37.27, 24.03, 24.03, orbits, 2.0) == "steady"  # C: III exists at the Hopf point
    assert predicted_attractor(NAN, 56.0, 56.0, None, 2.0) == "steady"  # no critical: at the band's lower end
    assert predicted_attractor(NAN, NAN, NAN, None, 2.0) == ""
