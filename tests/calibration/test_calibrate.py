"""The reconstructed airplanes A-D (pss/airplanes/*.yaml) and their calibration (pss.calibration).

Expected values come from the paper (Schy & Hannah 1977: Table 1 and the PSS statements of the
'Results and Discussion' section, typed here from the text, not from our code), from exact
identities (the reading notes' omega_theta / omega_psi formulas, the force-derivative formulas),
or from regenerating the files. Each PSS assertion is made with the predictor directly, not with
the calibration's own target functions, so a wrong target function cannot hide a wrong file.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from pss import calibration as cal
from pss.calibration import measures
from pss.calibration.evidence import evidence_A
from pss.calibration.files import same_file
from pss.airplane_file import builtin_path, load_airplane
from pss.cli import main as cli_main
from pss.core import predictor as pr
from pss.core.model.airplane import G_FPS2
from pss.core.model.pss_equations import classical_critical_aileron

D2R = math.pi / 180.0
RANGE = (-85 * D2R, 85 * D2R)

#: Table 1 of the paper, typed from the text: qbar (lb/ft^2), V (ft/s), Ix, Iy, Iz (slug ft^2),
#: omega_theta, omega_psi (rad/s).
PAPER_TABLE1 = {
    "A": (197.0, 691.0, 10976.0, 57100.0, 64975.0, 2.417, 1.83),
    "B": (297.3, 500.0, 1700.0, 12400.0, 13600.0, 2.17, 4.44),
    "C": (86.0, 269.0, 12000.0, 171000.0, 180000.0, 1.661, 1.01),
    "D": (75.3, 317.0, 13476.0, 58966.0, 67719.0, 1.713, 1.65),
}


def test_table1_data_file_is_the_paper():
    """The data file pss/calibration/table1.csv holds Table 1 as typed here from the paper (equality),
    and names its source."""
    assert {k: tuple(vars(v).values()) for k, v in cal.TABLE1.items()} == PAPER_TABLE1
    assert "Schy" in cal.CITATION and "Table 1" in cal.CITATION
    text = (Path(cal.__file__).parent / "table1.csv").read_text()
    assert "Journal of Aircraft 14(4), 1977" in text


def test_target_names_a_measure_that_exists():
    """A target is data: a misspelt measure name is refused when the target is made, not when it is fitted."""
    with pytest.raises(ValueError, match="no_such_measure"):
        cal.Target("X.t", "a statement", "equal", "no_such_measure", goal=1.0, tol=0.1)
    for s in cal.SPECS.values():
        for t in s.targets:
            assert callable(getattr(measures, t.measure))


def test_measure_keys_carry_their_units():
    """The critical controls and the other stable branch are in deg and deg/s, and their keys say so:
    the same numbers as the predictor's radians times 180/pi (exact conversion)."""
    ap = load_airplane("A")
    row = pr.critical_controls(ap, 0.0, 0.0, RANGE)[0]
    c = measures.critical(ap, 0.0)
    assert c["basic_fold_da_deg"] == row["basic_fold_da"] * (180.0 / math.pi)
    assert c["basic_fold_p_degps"] == row["basic_fold_p"] * (180.0 / math.pi)
    o = measures.other_stable(ap, 8.0)
    s = pr.solve(ap, 8.0 * D2R, 0.0, 0.0)
    i = int(np.argmin(np.abs(s.p * (180.0 / math.pi) - o["p_degps"])))
    assert o["beta_deg"] == s.beta[i] * (180.0 / math.pi) and o["dalpha_deg"] == s.dalpha[i] * (180.0 / math.pi)


@pytest.fixture(scope="module", params=["A", "B", "C", "D"])
def shipped(request):
    return load_airplane(request.param)


def _crit(ap, de_deg):
    return pr.critical_controls(ap, de_deg * D2R, 0.0, RANGE)[0]


# --- Table 1 and the exact identities --------------------------------------------------------
def test_table1_values_carried_exactly(shipped):
    """Table 1 of the paper: the file carries qbar, V and the inertias exactly (equality)."""
    q, V, Ix, Iy, Iz, _, _ = PAPER_TABLE1[shipped.name]
    assert (shipped.qbar_psf, shipped.speed_fps, shipped.Ix, shipped.Iy, shipped.Iz) == (q, V, Ix, Iy, Iz)


def test_table1_omegas_exact(shipped):
    """Table 1's omega_theta, omega_psi hold to 1e-9 rad/s (reading-notes formulas; files round the
    derivatives to 12 significant digits, which moves the omegas by ~1e-12)."""
    *_, wt, wp = PAPER_TABLE1[shipped.name]
    assert abs(shipped.omega_theta - wt) < 1e-9
    assert abs(shipped.omega_psi - wp) < 1e-9
    # and from the reading-notes formulas written out here, independently of Airplane.omega_*
    d = shipped.derivatives
    Jy = (shipped.Iz - shipped.Ix) / shipped.Iy
    Jz = (shipped.Iy - shipped.Ix) / shipped.Iz
    assert abs(-(d.M_alpha / Jy - d.z_alpha * d.M_q / Jy) - wt ** 2) < 1e-8
    assert abs(d.N_beta / Jz * math.cos(shipped.alpha0) + d.y_beta * d.N_r / Jz - wp ** 2) < 1e-8


def test_aileron_sign_convention(shipped):
    """Project convention: L_da > 0 for every airplane (so a positive da rolls positive)."""
    assert shipped.derivatives.L_da > 0


def test_geometry_consistent_with_force_derivatives_and_trim(shipped):
    """z_alpha = -qbar S C_Lalpha/(m V), y_beta = qbar S C_Ybeta/(m V) with class-typical coefficients,
    and C_L,trim = W/(qbar S) a plausible lift coefficient consistent with alpha0.

    Class ranges: C_Lalpha 3-5.5 /rad (swept, aspect ratio 2.5-5), C_Ybeta -1.5..-0.3 /rad,
    1-g trim C_L 0.1-1.0; C_L0 = C_L,trim - C_Lalpha alpha0 in [-0.01, 0.5] (flaps, camber,
    principal-axis inclination; -0.01 allows the 0.01-deg rounding of alpha0).
    """
    g, d = shipped.geometry, shipped.derivatives
    qS = shipped.qbar_psf * g.wing_area_ft2
    m = g.weight_lb / G_FPS2
    cla = -d.z_alpha * m * shipped.speed_fps / qS
    cyb = d.y_beta * m * shipped.speed_fps / qS
    cl = g.weight_lb / qS
    assert 3.0 <= cla <= 5.5
    assert -1.5 <= cyb <= -0.3
    assert 0.1 <= cl <= 1.0
    assert -0.01 <= cl - cla * shipped.alpha0 <= 0.5
    # plausible planform: aspect ratio 2.5-6, chord ~ S/b within 30 %
    ar = g.span_ft ** 2 / g.wing_area_ft2
    assert 2.5 <= ar <= 6.0
    assert abs(g.chord_ft / (g.wing_area_ft2 / g.span_ft) - 1) < 0.3


def test_imposed_moment_derivatives_plausible(shipped):
    """M_alpha and N_beta, solved from Table 1's omegas, must still be plausible: statically stable in
    pitch with a static margin of 1-30 % chord, and weathercock-stable with C_nbeta 0.02-0.3 per rad."""
    imp = cal.implied_coefficients(shipped)
    assert 0.01 <= -imp["Cma"] / imp["CLa"] <= 0.30
    assert 0.02 <= imp["Cnb"] <= 0.30


def test_provenance_states_targets_and_exclusions(shipped):
    """Every file says where its numbers come from and that the time histories were not fitted."""
    text = shipped.provenance
    for phrase in ("FIXED (Table 1", "IMPOSED EXACTLY", "PINNED", "CALIBRATED", "TARGETS", "achieved",
                   "Figs. 1, 3, 5, 7, 9, 12"):
        assert phrase in text, phrase


# --- the paper's PSS statements, checked on the shipped files -------------------------------
def test_airplane_a_classical_estimate_15deg():
    """Text: Phillips' p = omega_psi = 1.83 rad/s with p/da = (2V/b)(C_lda/C_lp) gives da ~ 15 deg
    (the calibration imposes this ratio; 1e-6 deg allows the files' 12-digit rounding)."""
    ap = load_airplane("A")
    assert abs(classical_critical_aileron(ap, 1.83) / D2R - 15.0) < 1e-6


def test_fig2_airplane_a_basic_fold_near_6deg_and_branch_iii():
    """Fig. 2 text: at de = 0 the basic branch disappears at around 6 deg (tolerance 0.5 deg: 'around');
    a stable branch III with large p, beta and a large negative alpha lies beyond it."""
    ap = load_airplane("A")
    c = _crit(ap, 0.0)
    assert abs(c["basic_fold_da"] / D2R - 6.0) <= 0.5
    s = pr.solve(ap, c["basic_fold_da"] + 1 * D2R, 0.0)
    other = s.attractor & ~s.basic & (s.p > 0)
    assert other.any()
    i = np.flatnonzero(other)[np.argmax(s.p[other])]
    assert s.p[i] > 1.3 * c["basic_fold_p"]          # 'large p': well above the basic branch's
    assert abs(s.beta[i]) > 10 * D2R                  # 'large beta'
    assert s.dalpha[i] < -10 * D2R                    # 'large negative alpha'


def test_airplane_a_pitch_up_lowers_critical_aileron():
    """Text (after Fig. 10): for airplane A, pitch-up elevator decreased the critical aileron."""
    ap = load_airplane("A")
    assert _crit(ap, -2.0)["basic_fold_da"] < _crit(ap, 0.0)["basic_fold_da"]


def test_fig4_airplane_b_fold_4_to_5deg_and_jump_direction():
    """Fig. 4 text: with de = 2 deg the basic branch disappears for da above 4-5 deg; the jump is to
    negative beta, (an increase of) alpha and large p."""
    ap = load_airplane("B")
    c = _crit(ap, 2.0)
    fold = c["basic_fold_da"]
    assert 4.0 <= fold / D2R <= 5.0
    basic = pr.basic_state(ap, fold - 1e-6, 2 * D2R)
    s = pr.solve(ap, fold + 1 * D2R, 2 * D2R)
    other = s.attractor & ~s.basic & (s.p > 0)
    assert other.any()
    i = np.flatnonzero(other)[np.argmax(s.p[other])]
    assert s.beta[i] < -5 * D2R
    assert s.dalpha[i] - basic[3] > 5 * D2R
    assert s.p[i] > 1.3 * basic[0]


def test_fig6_airplane_c_no_autorotation_and_branch_iii_at_24deg():
    """Fig. 6 text (mirrored to L_da > 0): single solution at da = 0; a new stable branch III appears at
    24 deg (tolerance 1 deg: the text's integer degrees), where the basic p is near 60 deg/s (10 %)
    and p on III is two to three times that."""
    ap = load_airplane("C")
    assert len(pr.solve(ap, 0.0, 0.0).p) == 1
    c = _crit(ap, 0.0)
    onset = c["first_other_stable_da"]
    assert abs(onset / D2R - 24.0) <= 1.0
    pb = pr.basic_state(ap, onset + 1e-4, 0.0)[0]
    assert abs(pb / D2R - 60.0) <= 6.0
    s = pr.solve(ap, onset + 1e-4, 0.0)
    other = s.attractor & ~s.basic & (s.p > 0)
    assert 2.0 <= s.p[other].max() / pb <= 3.0


def test_fig6_airplane_c_basic_branch_saturates():
    """Fig. 6 text: the basic curve is very nonlinear (saturates) for |da| > 5 deg: the secant gain p/da at
    20 deg is well below the small-aileron gain (our reading of 'saturation': below 75 % of it)."""
    ap = load_airplane("C")
    g2 = pr.basic_state(ap, 2 * D2R, 0.0)[0] / 2
    g20 = pr.basic_state(ap, 20 * D2R, 0.0)[0] / 20
    assert g20 < 0.75 * g2


def test_fig8_airplane_c_autorotation_and_fold_near_4deg():
    """Fig. 8 text: with de = 3 deg there are multiple solutions at da = 0 and the basic branch
    disappears near 4 deg (mirrored from -4; tolerance 0.5 deg)."""
    ap = load_airplane("C")
    c = _crit(ap, 3.0)
    assert c["n_solutions_at_zero"] > 1
    assert abs(c["basic_fold_da"] / D2R - 4.0) <= 0.5


def test_fig10_airplane_c_autorotation_first_appears_between_1_and_2deg():
    """Fig. 10 text: autorotational solutions first appear for de between 1 and 2 deg. Counted directly:
    one solution at da = 0 for de = 1 deg, several for de = 2 deg."""
    ap = load_airplane("C")
    assert len(pr.solve(ap, 0.0, 1.0 * D2R).p) == 1
    assert len(pr.solve(ap, 0.0, 2.0 * D2R).p) > 1


def test_airplane_c_pitch_up_raises_critical_aileron():
    """Text: pitch-up elevator seems to increase the critical aileron value (airplane C)."""
    ap = load_airplane("C")

    def critical(de):
        c = _crit(ap, de)
        return np.nanmin([c["basic_fold_da"], c["first_other_stable_da"]])

    assert critical(-2.0) > critical(0.0)


def test_fig11_airplane_d_multiple_solutions_first_at_56deg():
    """Fig. 11 text: no multiple solutions in the normal aileron range; they appear at 56 deg (tolerance
    1 deg). Counted directly at 55 and 57 deg, and nowhere below (sampled every deg)."""
    ap = load_airplane("D")
    counts = [len(pr.solve(ap, da * D2R, 0.0).p) for da in range(0, 56)]
    assert max(counts) == 1
    assert len(pr.solve(ap, 57 * D2R, 0.0).p) > 1


# --- the calibration itself -----------------------------------------------------------------
def test_free_and_pinned_parameters_disjoint_and_complete():
    """Every coefficient is either pinned or free (or, for A, set by the classical estimate), never both."""
    for s in cal.SPECS.values():
        assert not set(s.pinned) & set(s.free)
        C = cal.coefficients(s)
        assert set(cal.COEFFICIENTS) <= set(C)
        n_fit = sum(1 for t in s.targets if cal.is_fitted(t))
        assert len(s.free) <= n_fit, f"{s.name}: more free parameters than fitted targets"


@pytest.mark.parametrize("name", ["A", "B", "D"])
def test_regeneration_reproduces_shipped_file(name):
    """Regenerating the cheap airplanes (about 1 s each) reproduces the shipped files to 1e-9 relative."""
    res = cal.fit(cal.SPECS[name])
    assert same_file(builtin_path(name), res) == []
    assert all(ok for _, _, ok in res.rows)


def test_regeneration_deterministic():
    """Two fits of the same spec give bit-identical coefficients (no randomness anywhere)."""
    a = cal.fit(cal.SPECS["D"]).coeffs
    b = cal.fit(cal.SPECS["D"]).coeffs
    assert a == b


@pytest.mark.slow
def test_regeneration_reproduces_shipped_file_c():
    """Airplane C has five free parameters and three optimiser starts (about 30 s)."""
    res = cal.fit(cal.SPECS["C"])
    assert same_file(builtin_path("C"), res) == []


def test_cli_calibrate_writes_loadable_file(tmp_path: Path, capsys):
    """`pss calibrate D --out DIR` writes D.yaml that loads and equals the shipped derivatives."""
    assert cli_main(["calibrate", "D", "--out", str(tmp_path)]) == 0
    new = load_airplane(tmp_path / "D.yaml")
    old = load_airplane("D")
    assert new.derivatives == old.derivatives
    out = capsys.readouterr().out
    assert "D.first_multiple" in out and "free parameters: 1" in out


def test_cli_calibrate_check_and_report(capsys):
    assert cli_main(["calibrate", "D", "--check"]) == 0
    assert "matches" in capsys.readouterr().out
    assert cli_main(["calibrate", "A", "--report"]) == 0
    assert "A.fold_de0" in capsys.readouterr().out


def test_cli_calibrate_check_detects_edit(tmp_path: Path, capsys):
    """--check fails (exit 1) when a shipped file has been edited by hand."""
    data = yaml.safe_load(builtin_path("D").read_text())
    data["derivatives"]["L_da"] *= 1.01
    (tmp_path / "D.yaml").write_text(yaml.safe_dump(data))
    with pytest.raises(SystemExit) as exc:
        cli_main(["calibrate", "D", "--check", "--out", str(tmp_path)])
    assert exc.value.code == 1
    assert "L_da" in capsys.readouterr().out


def test_cli_calibrate_unknown_airplane_exit_2(capsys):
    assert cli_main(["calibrate", "Z"]) == 2
    err = capsys.readouterr().err
    assert "Z" in err and "A, B, C, D" in err


def test_autorotation_onset_matches_direct_count():
    """The analytic onset of multiple solutions at da = 0 (extremum of de(p) = -V0/Ve) agrees with
    bisection on the direct solution count to 1e-6 deg (bisection resolution 1e-9 deg)."""
    ap = load_airplane("C")
    lo, hi = 0.0, 10.0
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        if len(pr.solve(ap, 0.0, mid * D2R).p) > 1:
            hi = mid
        else:
            lo = mid
    assert abs(measures.autorotation_onset_de_deg(ap) - hi) < 1e-6
    assert measures.autorotation_onset_de_deg(load_airplane("A")) == 0.0  # A autorotates at de = 0 already


def test_evidence_a_pitch_up_needs_positive_dihedral_subset():
    """The NOTE in A's provenance (no C_lbeta < 0 set lets pitch-up lower the critical aileron), re-checked
    on the first 128 points of the same deterministic quasi-random design (the full 2048 take minutes)."""
    ev = evidence_A(n=128)
    assert ev["fold_below_20deg"] > 0  # the subset does contain candidate airplanes (3 of 128)
    assert ev["pitch_up_lowers"] == 0

