"""The four airplanes A-D: their class-typical pins, free coefficients and targets (the paper's PSS statements)
as data. Each target names its measure in :mod:`pss.calibration.measures`.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from .measures import R2D
from .model import trim_lift_coefficient
from .spec import Free, Pinned, Spec, Target

# --- the four airplanes -------------------------------------------------------------------------
#: Sources of the class-typical ranges (engineering judgement for the class, informed by published
#: example data sets; no single airplane's numbers are copied).
CLASS_SOURCES = ("Nelson, Flight Stability and Automatic Control (2nd ed., 1998), App. B "
                 "(F-104A fighter, A-4D attack airplane, jet trainer/business-jet data); "
                 "Roskam, Airplane Flight Dynamics and Automatic Flight Controls Part I (1995), App. B; "
                 "Etkin, Dynamics of Atmospheric Flight (1972) (the small-jet roll-coupling example of "
                 "the paper's Ref. 7); strip-theory estimates C_np ~ -C_L/8, C_lr ~ C_L/4 (wing terms)")


def _class_pins(cl: float, **over) -> dict:
    """Class-typical values for a 1950s-70s swept-wing jet in principal axes (per rad).

    ``cl`` is the trim lift coefficient; C_np and C_lr follow from it (wing strip-theory terms).
    """
    cnp, clr = round(-cl / 8, 4), round(cl / 4, 4)
    base = {
        "CLa": Pinned(4.2, 3.5, 4.8, "swept wing, aspect ratio ~ 4"),
        "CYb": Pinned(-0.9, -1.2, -0.5, "fuselage + fin side force of a fighter-size jet"),
        "CLde": Pinned(0.4, 0.2, 0.6, "horizontal-tail lift effectiveness"),
        "CYdr": Pinned(0.15, 0.1, 0.25, "rudder side force; no target uses the rudder"),
        "Clb": Pinned(-0.10, -0.20, -0.05, "dihedral effect of a swept wing at moderate lift"),
        "Clp": Pinned(-0.30, -0.45, -0.20, "roll damping, low/moderate aspect ratio"),
        "Clr": Pinned(clr, 0.0, 0.25, f"C_L/4 at C_L,trim = {cl:.3f}"),
        "Clda": Pinned(0.06, 0.02, 0.15, "aileron power"),
        "Cldr": Pinned(0.02, 0.0, 0.04, "rudder roll; no target uses the rudder"),
        "Cmq": Pinned(-4.0, -8.0, -2.0, "pitch damping of a tailed jet"),
        "Cmad": Pinned(-1.0, -3.0, 0.0, "downwash lag; enters only stability, not the PSS solutions"),
        "Cmde": Pinned(-0.5, -1.2, -0.3, "horizontal-tail pitch effectiveness"),
        "Cnp": Pinned(cnp, -0.12, 0.05, f"-C_L/8 at C_L,trim = {cl:.3f}"),
        "Cnr": Pinned(-0.30, -0.60, -0.10, "yaw damping of a fighter-size jet"),
        "Cnda": Pinned(-0.01, -0.03, 0.02, "aileron yaw, usually slightly adverse"),
        "Cndr": Pinned(-0.08, -0.12, -0.04, "rudder power; no target uses the rudder"),
    }
    base.update(over)
    return base


def _targets_A():
    return (
        Target("A.fold_de0", "de = 0: the basic branch disappears near da = 6 deg (Fig. 2)", "equal",
               "basic_fold_deg", dict(de_deg=0.0), goal=6.0, tol=0.5, unit="deg"),
        Target("A.classical", "classical estimate: p = omega_psi = 1.83 rad/s reached at da ~ 15 deg (imposed)",
               "range", "classical_critical_aileron_deg", dict(p_radps=1.83), lo=14.999, hi=15.001, unit="deg",
               fitted=False),
        Target("A.III_stable", "a stable branch (III) exists beyond the basic fold (1 deg past it)", "check",
               "has_stable_branch_beyond_fold", dict(de_deg=0.0), fitted=False),
        Target("A.III_p", "  ... with large p: p(III) / p(basic, at its fold)", "range",
               "beyond_fold_p_ratio", dict(de_deg=0.0), lo=1.3, hi=10.0, fitted=False),
        Target("A.III_beta", "  ... with large beta: |beta(III)|", "range",
               "beyond_fold_abs_beta_deg", dict(de_deg=0.0), lo=10.0, hi=90.0, unit="deg", fitted=False),
        Target("A.III_alpha", "  ... and a large negative alpha: dalpha(III)", "range",
               "beyond_fold_dalpha_deg", dict(de_deg=0.0), lo=-90.0, hi=-10.0, unit="deg", fitted=False),
        Target("A.pitch_up", "pitch-up elevator lowers the critical aileron: fold(de=-2) - fold(de=0)",
               "range", "pitch_effect_deg", dict(de_deg=-2.0, basic_only=True), lo=-30.0, hi=-0.01, unit="deg",
               fitted=False),
        Target("A.n_at_zero", "(information) number of PSS solutions at da = 0, de = 0", "info",
               "n_solutions_at_zero", dict(de_deg=0.0), fitted=False),
    )


_GEO_A = dict(wing_area_ft2=385.0, span_ft=38.8, chord_ft=11.5, weight_lb=22240.0)
SPEC_A = Spec(
    name="A",
    title="Airplane A of Schy & Hannah (1977): fighter (Ref. 5 condition), reconstructed",
    airplane_class="fighter (1950s swept-wing, about 22,000 lb; M ~ 0.7 near 32,000 ft from Table 1's qbar and V)",
    alpha0_deg=4.0,
    alpha0_why="class-typical 1-g cruise trim (the companion issue used 4 deg); the weight is set so that "
               "C_L,trim = W/(qbar S) = C_Lalpha alpha0",
    geometry=_GEO_A,
    geometry_why="F-100-class fighter: S ~ 385 ft^2, b ~ 39 ft, mean chord ~ 11.5 ft; weight from trim at alpha0",
    pinned=_class_pins(trim_lift_coefficient("A", _GEO_A),
                       CLa=Pinned(4.2, 3.5, 4.8, "swept wing, aspect ratio ~ 4, M ~ 0.7")),
    free={"Clb": Free(0.03, -0.15, 0.06,
                      "dihedral effect in principal axes; sets where the basic branch folds. The range is "
                      "widened past zero on purpose: with C_lbeta < 0 no tried set gave the paper's "
                      "'pitch-up lowers the critical aileron' (see the NOTE below)")},
    targets=_targets_A(),
    classical=(1.83, 15.0),
    notes=("NOTE: the fitted C_lbeta is slightly positive (an unstable dihedral effect in principal axes), "
           "atypical for a swept wing. In an exploratory grid search during calibration (768 sets: C_lbeta in "
           "{-0.1, -0.03, 0, 0.03}, C_np, C_nda, C_mq, C_lr, C_nr at two or three class-range values each, alpha0 in "
           "{-4, 0, 4, 8} deg) and a 2048-point quasi-random search (pss.calibrate.evidence_A) with C_lbeta in "
           "[-0.2, -0.005] (C_np, C_nda, "
           "C_mde, C_nr, C_mq, C_lr, C_Ybeta, C_lp over their class ranges, alpha0 in [0, 10] deg), the paper's "
           "statement that pitch-up elevator lowers A's critical aileron held only with C_lbeta >= 0; with "
           "C_lbeta < 0 pitch-up raised it in every case with a basic fold below 20 deg, as it does for airplane C.",
           "NOTE: branch III reaches da = 0 (stable solutions near p = +/-120 deg/s at da = 0, de = 0), i.e. the "
           "reconstructed A has a stable autorotation at zero aileron, which the text's 'jump into an autorotation' "
           "allows but does not state.",),
)


def _targets_B():
    return (
        Target("B.fold_de2", "de = +2 deg (pitch-down): the basic branch disappears for da above 4-5 deg (Fig. 4)",
               "equal", "basic_fold_deg", dict(de_deg=2.0), goal=4.5, tol=0.5, unit="deg"),
        Target("B.other_stable", "a stable branch exists beyond the basic fold (1 deg past it)", "check",
               "has_stable_branch_beyond_fold", dict(de_deg=2.0), fitted=False),
        Target("B.other_beta", "  ... the jump is to negative beta: beta(other)", "range",
               "beyond_fold_beta_deg", dict(de_deg=2.0), lo=-90.0, hi=-5.0, unit="deg", fitted=False),
        Target("B.alpha_jump", "  ... and to large positive alpha: dalpha(other) - dalpha(basic at fold)", "range",
               "alpha_jump_deg", dict(de_deg=2.0), lo=5.0, hi=90.0, unit="deg", fitted=False),
        Target("B.other_p", "  ... and to large p: p(other) / p(basic, at its fold)", "range",
               "beyond_fold_p_ratio", dict(de_deg=2.0), lo=1.3, hi=10.0, fitted=False),
        Target("B.alpha_total", "(information) total alpha0 + dalpha on the other branch", "info",
               "beyond_fold_total_alpha_deg", dict(de_deg=2.0), unit="deg", fitted=False),
        Target("B.n_at_zero", "(information) number of PSS solutions at da = 0, de = 0", "info",
               "n_solutions_at_zero", dict(de_deg=0.0), fitted=False),
    )


_GEO_B = dict(wing_area_ft2=180.0, span_ft=26.0, chord_ft=7.3, weight_lb=8000.0)
SPEC_B = Spec(
    name="B",
    title="Airplane B of Schy & Hannah (1977): Etkin's small jet, reconstructed",
    airplane_class="small jet (Etkin's example; about 8,000 lb; M ~ 0.45 at sea level from Table 1's qbar and V)",
    alpha0_deg=float("nan"),  # from trim, see _with_trim_alpha
    alpha0_why="",
    geometry=_GEO_B,
    geometry_why="small jet trainer/fighter class: S ~ 180 ft^2, b ~ 26 ft, chord ~ 7.3 ft, W ~ 8,000 lb",
    pinned=_class_pins(trim_lift_coefficient("B", _GEO_B),
                       CLa=Pinned(4.5, 4.0, 5.0, "moderately swept wing, aspect ratio ~ 3.8, M ~ 0.45"),
                       Clp=Pinned(-0.35, -0.45, -0.25, "roll damping, aspect ratio ~ 3.8"),
                       Clb=Pinned(-0.15, -0.20, -0.05, "dihedral effect, small jet")),
    free={"Clda": Free(0.08, 0.02, 0.2, "aileron power; sets where the basic branch folds at de = 2 deg")},
    targets=_targets_B(),
    notes=("NOTE: 'large positive alpha' is read as the jump in alpha from the basic branch to the other stable "
           "branch (the pitch-down elevator first makes alpha negative, then alpha rises); the total alpha on the "
           "other branch is given as information above and is NOT positive. In a 2048-point quasi-random search "
           "(pss.calibrate.evidence_B) "
           "over C_lda, C_lbeta, C_np, C_nda, C_mde, C_nr, C_mq, C_lr, C_Ybeta (class ranges; 647 sets with the "
           "basic fold at de = 2 deg between 3 and 7 deg), the largest total alpha on that branch was +1.1 deg: "
           "with linear aerodynamics and Table 1's omegas this branch does not reach large positive alpha.",),
)


def _targets_C():
    return (
        Target("C.single_de0", "de = 0: single solution at da = 0 (no autorotation)", "check",
               "single_solution_at_zero", dict(de_deg=0.0), fitted=False),
        Target("C.saturation", "de = 0: basic p 'saturates' for |da| > 5 deg: gain p/da at 20 deg / gain at 2 deg",
               "range", "saturation_ratio", dict(da_small_deg=2.0, da_big_deg=20.0), lo=0.0, hi=0.75, fitted=False),
        Target("C.III_onset", "de = 0: a new stable branch III appears at |da| = 24 deg (paper: -24; mirrored)",
               "equal", "first_other_stable_da_deg", dict(de_deg=0.0), goal=24.0, tol=1.0, unit="deg"),
        Target("C.basic_p", "  ... where the basic branch's p is near 60 deg/s", "equal",
               "basic_p_at_branch_onset_degps", dict(de_deg=0.0), goal=60.0, tol=6.0, unit="deg/s"),
        Target("C.III_ratio", "  ... and p on III is two to three times that", "range",
               "branch_onset_p_ratio", dict(de_deg=0.0), lo=2.0, hi=3.0),
        Target("C.autorot_de3", "de = +3 deg: multiple solutions at da = 0 (autorotation)", "check",
               "multiple_solutions_at_zero", dict(de_deg=3.0), fitted=False),
        Target("C.fold_de3", "de = +3 deg: the basic branch disappears near |da| = 4 deg (paper: -4; mirrored)",
               "equal", "basic_fold_deg", dict(de_deg=3.0), goal=4.0, tol=0.5, unit="deg"),
        Target("C.onset_de", "autorotational solutions first appear for de between 1 and 2 deg", "range",
               "autorotation_onset_de_deg", lo=1.0, hi=2.0, unit="deg"),
        Target("C.pitch_up", "pitch-up raises the critical aileron: crit(de=-2) - crit(de=0)", "range",
               "pitch_effect_deg", dict(de_deg=-2.0), lo=0.01, hi=90.0, unit="deg", fitted=False),
    )


_GEO_C = dict(wing_area_ft2=530.0, span_ft=38.4, chord_ft=16.0, weight_lb=30000.0)
SPEC_C = Spec(
    name="C",
    title="Airplane C of Schy & Hannah (1977): fighter, reconstructed",
    airplane_class="fighter (heavy, slender; about 30,000 lb; M ~ 0.24 at sea level from Table 1's qbar and V, "
                   "so a low-speed, flaps-down condition)",
    alpha0_deg=float("nan"),  # calibrated
    alpha0_why="calibrated (see below); with C_L,trim fixed by weight, the implied lift at zero principal-axis "
               "alpha, C_L0 = C_L,trim - C_Lalpha alpha0, must be a plausible flap/camber/incidence increment",
    geometry=_GEO_C,
    geometry_why="F-4-class fighter: S ~ 530 ft^2, b ~ 38 ft, chord ~ 16 ft, W ~ 30,000 lb",
    pinned=_class_pins(trim_lift_coefficient("C", _GEO_C),
                       CLa=Pinned(3.6, 3.0, 4.2, "low aspect ratio (~2.8) swept wing at low Mach"),
                       Cmq=Pinned(-3.0, -8.0, -2.0, "pitch damping, lower part of the fighter range at M ~ 0.24; "
                                                    "chosen over the default -4, with which the best fit left the "
                                                    "autorotation onset at de = 2.04 deg, just outside 1-2 deg")),
    free={
        "alpha0": Free(5.0, 3.0, 11.0, "trim alpha in principal axes (deg); the clean-wing value C_L/C_Lalpha "
                                       "= 10.5 deg could not meet the autorotation targets"),
        "Clda": Free(0.10, 0.02, 0.15, "aileron power: basic p near 60 deg/s at the jump"),
        "Cmde": Free(-1.0, -1.5, -0.3, "elevator power: autorotation onset in de"),
        "Clb": Free(-0.09, -0.25, -0.01, "dihedral effect: where branch III appears"),
        "Cnda": Free(-0.01, -0.03, 0.02, "aileron yaw: the p ratio of branch III to the basic branch"),
    },
    targets=_targets_C(),
    extra_starts=(dict(alpha0=3.5, Clda=0.12, Cmde=-1.4, Clb=-0.13, Cnda=0.005),
                  dict(alpha0=7.0, Clda=0.11, Cmde=-1.3, Clb=-0.2, Cnda=-0.01)),
    notes=("NOTE: C_L0 = C_L,trim - C_Lalpha alpha0 ~ 0.47 is large; it stands for flap lift at this low speed "
           "plus a nose-down inclination of the principal axis to the zero-lift line (each deg of inclination "
           "carries C_Lalpha/57.3 = 0.063). The clean value alpha0 = C_L,trim/C_Lalpha = 10.5 deg gave the "
           "autorotation onset at de ~ 3-8 deg, far from the paper's 1-2 deg.",
           "Sign convention: the paper's airplane C rolls positive for negative da; with L_da > 0 here, its "
           "da = -24 deg and da = -4 deg appear as +24 and +4 deg (the PSS diagram is odd-symmetric).",),
)


def _targets_D():
    return (
        Target("D.first_multiple", "de = 0: no multiple solutions below 56 deg; they first appear at da = 56 deg",
               "equal", "first_multiple_deg", dict(de_deg=0.0), goal=56.0, tol=1.0, unit="deg"),
        Target("D.single_de0", "de = 0: single solution at da = 0", "check",
               "single_solution_at_zero", dict(de_deg=0.0), fitted=False),
    )


_GEO_D = dict(wing_area_ft2=375.0, span_ft=38.7, chord_ft=10.8, weight_lb=22000.0)
SPEC_D = Spec(
    name="D",
    title="Airplane D of Schy & Hannah (1977): attack airplane, reconstructed",
    airplane_class="attack airplane (about 22,000 lb; M ~ 0.3 near 15,000 ft from Table 1's qbar and V)",
    alpha0_deg=float("nan"),
    alpha0_why="",
    geometry=_GEO_D,
    geometry_why="A-7-class attack airplane: S ~ 375 ft^2, b ~ 39 ft, chord ~ 10.8 ft, W ~ 22,000 lb",
    pinned=_class_pins(trim_lift_coefficient("D", _GEO_D),
                       CLa=Pinned(4.5, 4.0, 5.0, "moderately swept wing, aspect ratio ~ 4, low Mach"),
                       Clp=Pinned(-0.35, -0.45, -0.25, "roll damping, aspect ratio ~ 4")),
    free={"Clda": Free(0.05, 0.01, 0.15, "aileron power: where multiple solutions first appear")},
    targets=_targets_D(),
)


def _with_trim_alpha(spec: Spec) -> Spec:
    """alpha0 from trim: C_L,trim = W/(qbar S) = C_Lalpha alpha0 (zero lift at alpha = 0, principal axes)."""
    if np.isfinite(spec.alpha0_deg) or "alpha0" in spec.free:
        return spec
    cl = trim_lift_coefficient(spec.name, spec.geometry)
    a0 = round(cl / spec.pinned["CLa"].value * R2D, 2)
    return replace(spec, alpha0_deg=a0,
                   alpha0_why=f"from 1-g trim: C_L,trim = W/(qbar S) = {cl:.3f}, alpha0 = C_L,trim / C_Lalpha "
                              f"(zero-lift line taken along the principal x axis), rounded to 0.01 deg")


def _finalise(spec: Spec) -> Spec:
    """alpha0 from trim where not chosen, and no coefficient both pinned and free."""
    spec = _with_trim_alpha(spec)
    pinned = {k: v for k, v in spec.pinned.items() if k not in spec.free}
    if spec.classical is not None:
        pinned.pop("Clda", None)
    return replace(spec, pinned=pinned)


SPECS = {s.name: _finalise(s) for s in (SPEC_A, SPEC_B, SPEC_C, SPEC_D)}
