# Prior ranges of the non-dimensional coefficients of a 1950s-70s jet fighter / attack airplane, for
# `pss ensemble` (uniform in each range). Per rad; rate derivatives in pb/2V, qc/2V. Read by
# pss.prior_file. Every range names its source and flight condition; a range that is only a guess says so.
#
# Sources read for this file (values quoted in each `source`):
#   JSBSIM-F104: jsbsim wheel 1.2, aircraft/f104/f104.xml (Lockheed F-104; 1-D tables in Mach, breakpoints
#                M = 0.257 and M = 1.8; low-alpha linear coefficients).
#   JSBSIM-F4N:  aircraft/F4N/F4N.xml (McDonnell F-4N; constants, Clda/Cmde tables in Mach 0..2).
#   JSBSIM-A4:   aircraft/A4/A4.xml (Douglas A-4; constants, Clda/Cmde tables in Mach 0..2).
#   JSBSIM-T38:  aircraft/T38/T38.xml (Northrop T-38; constants; Clb table in alpha 0..0.52 rad).
#   F4-HJ:       a public YAML model "Based on F4 aircraft from Heffley and Jewell 1972" (NASA CR-2144), seen
#                through the code search; only its c_Y_beta = -0.688 is used here (second-hand).
# Searched for and NOT obtained (issue 12, the search tool's docs/pages/code corpora, 2026-12-16): the fighter
# tables of NASA CR-2144 (F-104A, F-4C, A-4D, A-7A; only its title page, a Boeing 747 section and second-hand
# files crediting it turned up, no fighter table with its flight condition), Nelson's Appendix B, Roskam's and
# DATCOM examples. No range below is taken from them; each cites what it does rest on.
# Caveat for all of them: JSBSim files give body/stability-axis coefficients; this model uses principal axes.
# The inclination of the principal axis (a few degrees) mixes C_lbeta with C_nbeta sin(eps) and C_lr with
# C_np, C_nr; no such rotation is applied. C_malpha and C_nbeta are never sampled: they are solved from
# Table 1's omega_theta and omega_psi (pss.calibrate.build_airplane).
class: "1950s-70s jet fighter / attack airplane, subsonic (M 0.25-0.7)"
coefficients:
  CLa:  {lo: 3.5, hi: 5.0, source: "JSBSIM-F104 CLalpha 4.84 (M 0.6), 4.26 (M 0.8); JSBSIM-F4N and JSBSIM-A4 CL(alpha) slope 0.92/0.26 = 3.5 per rad (alpha 0..15 deg); F-104's 7.1 at M 0.4 (thin straight wing) left out"}
  CYb:  {lo: -1.2, hi: -0.65, source: "JSBSIM-F104 -1.18 (M 0.257), -1.045 (M 1.8); JSBSIM-F4N, -A4, -T38 -1.0; F4-HJ -0.688"}
  CLde: {lo: 0.15, hi: 0.45, source: "JSBSIM-F4N 0.25, JSBSIM-A4 0.2 per rad; upper end 0.45 is a guess (tail lift of a larger tail)"}
  CYdr: {lo: 0.08, hi: 0.33, source: "JSBSIM-F104 0.329 (M 0.257) .. 0.087 (M 1.8); no claim uses the rudder"}
  Clb:  {lo: -0.20, hi: -0.03, source: "JSBSIM-F104 -0.175 (M 0.257), -0.093 (M 1.8); JSBSIM-F4N -0.05; JSBSIM-A4 -0.1; JSBSIM-T38 -0.05 (alpha 0) .. -0.12 (alpha 30 deg); body axes"}
  Clp:  {lo: -0.45, hi: -0.22, source: "JSBSIM-F104 -0.285 (M 0.257), -0.272 (M 1.8); JSBSIM-F4N, -A4, -T38 -0.4; ends widened by ~0.05 (guess)"}
  Clr:  {lo: 0.05, hi: 0.27, source: "JSBSIM-F104 0.265 (M 0.257), 0.154 (M 1.8); JSBSIM-F4N 0.13; JSBSIM-A4 0.15; JSBSIM-T38 0.12; lower end 0.05 is a guess (low C_L cruise)"}
  Clda: {lo: 0.015, hi: 0.12, source: "JSBSIM-F104 0.0392 (M 0.257), 0.0173 (M 1.8); JSBSIM-F4N 0.12 (M 0) .. 0.04 (M 2); JSBSIM-A4 0.11 (M 0) .. 0.037 (M 2), per rad of aileron"}
  Cldr: {lo: 0.0, hi: 0.045, source: "JSBSIM-F104 0.0448 (M 0.257) .. 0.0079 (M 1.8); JSBSIM-F4N 0.005; JSBSIM-A4 0.01; no claim uses the rudder"}
  Cmq:  {lo: -18.0, hi: -3.0, source: "JSBSIM-F104 -5.84 (M 0.257), -4.83 (M 1.8); JSBSIM-A4 -3.6; JSBSIM-F4N and JSBSIM-T38 -18"}
  Cmad: {lo: -9.0, hi: -1.0, source: "JSBSIM-F104 -1.64 (M 0.257), -2.05 (M 1.8); JSBSIM-A4 -1.1; JSBSIM-F4N and JSBSIM-T38 -9"}
  Cmde: {lo: -1.0, hi: -0.2, source: "JSBSIM-F104 -0.8 (M 0) .. -0.2 (M 2); JSBSIM-F4N -0.7 .. -0.2; JSBSIM-A4 -0.5 .. -0.2; lower end -1.0 widened by 25% (guess)"}
  Cnp:  {lo: -0.15, hi: 0.02, source: "JSBSIM-F104 -0.144 (M 0.257), -0.093 (M 1.8); F4N/A4/T38 files carry none (0); upper end +0.02 is a guess"}
  Cnr:  {lo: -0.75, hi: -0.15, source: "JSBSIM-F104 -0.753 (M 0.257), -0.649 (M 1.8); JSBSIM-F4N, -A4, -T38 -0.15"}
  Cnda: {lo: -0.03, hi: 0.01, source: "JSBSIM-F104 +0.0042 (M 0.257), +0.0025 (M 1.8); JSBSIM-F4N, -A4 0; adverse end -0.03 is a guess (aileron yaw of a swept wing at high C_L)"}
  Cndr: {lo: -0.165, hi: -0.04, source: "JSBSIM-F104 -0.1645 (M 0.257) .. -0.0435 (M 1.8); JSBSIM-F4N -0.08; JSBSIM-A4 -0.1; no claim uses the rudder"}
# Per airplane: the trim angle of attack in principal axes (not in Table 1: a guess around the shipped
# calibration), and ranges that replace the class range, each with its reason. Geometry, weight and Table 1
# come from pss.calibrate.SPECS; airplane A's C_lda is not sampled but set by the paper's classical estimate.
airplanes:
  A:
    alpha0_deg: {lo: 1.0, hi: 8.0, source: "guess: 1-g cruise at M ~ 0.7 (C_L,trim ~ 0.3) with an unknown principal-axis inclination; shipped A uses 4"}
    override:
      Clb: {lo: -0.15, hi: 0.06, source: "guess: the class range (all negative, body axes) widened past zero as in pss.calibrate; with C_lbeta < 0 no A met 'pitch-up lowers the critical aileron' (calibrate NOTE, issue 12)"}
  B:
    alpha0_deg: {lo: 0.0, hi: 5.0, source: "guess: 1-g trim at M ~ 0.45, sea level (C_L,trim ~ 0.15); shipped B uses 1.9"}
    override:
      Clda: {lo: 0.015, hi: 0.25, source: "guess: class range (upper end 0.12, F-4N/A-4 at M 0) widened to 0.25: B's statement 'fold at de = 2 deg near 4.5 deg' needs C_lda ~ 0.12 at the shipped set and more for weaker-rolling sets (in a 12-sample trial all fold roots lay above 0.12); pss.calibrate's bound is 0.2"}
  C:
    alpha0_deg: {lo: 2.0, hi: 11.0, source: "guess: low-speed flaps-down condition; clean-wing trim C_L/C_Lalpha ~ 10.5 deg, shipped C uses 3 (calibrated)"}
    override:
      Clb: {lo: -0.25, hi: -0.01, source: "guess: pss.calibrate's bounds for C (class data -0.20 .. -0.03 widened at both ends): in a 12-sample trial no root of 'branch III at 24 deg' lay in the class range"}
      Cmde: {lo: -1.5, hi: -0.2, source: "guess: pss.calibrate's lower bound -1.5 for C (low-speed condition, large elevator power at M 0.24); class data -0.8 .. -0.2"}
      Clda: {lo: 0.015, hi: 0.2, source: "guess: class range (upper end 0.12) widened to 0.2: C's statement 'basic p saturates for |da| > 5 deg' failed for 88 of the first 96 samples over the class range, and saturation grows with C_lda (shipped C: 0.119; pss.calibrate's bound 0.15)"}
  D:
    alpha0_deg: {lo: 6.0, hi: 12.0, source: "guess: 1-g trim at M ~ 0.3 (C_L,trim ~ 0.78); shipped D uses 9.92"}
