# A hand-made fighter with aerodynamics nonlinear in alpha (Appendix B), for tests only.
# Base: the flight condition, inertias and constant derivatives of pss/airplanes/A.yaml (copied
# once; this file does not follow later recalibrations of A). Made nonlinear on purpose:
# - L_beta (dihedral effect) is a table, strongly alpha-dependent: equal to A's value at the trim
#   alpha0 = 4 deg, turning strongly stable (negative) at negative alpha, where A's branch III lives;
# - L_da (aileron power) is a polynomial, fading at large |alpha|;
# - N_beta (directional stability) is a polynomial, weakening at high alpha.
name: NL1
title: hand-made nonlinear-in-alpha fighter (Appendix B tests only)
provenance: hand-made from airplane A's values with invented alpha dependences; not calibrated to anything
flight_condition:
  speed_fps: 691.0
  dynamic_pressure_psf: 197.0
  alpha0_deg: 4.0
  theta0_deg: 4.0
inertia_slug_ft2: {Ix: 10976.0, Iy: 57100.0, Iz: 64975.0}
geometry: {wing_area_ft2: 385.0, span_ft: 38.8, chord_ft: 11.5, weight_lb: 22240.0}
derivatives:
  y_beta: -0.142909694986
  y_dr: 0.0238182824977
  z_alpha: -0.666911909937
  z_de: -0.063515419994
  L_beta:
    alpha_deg: [-40.0, -20.0, -10.0, 0.0, 4.0, 10.0, 20.0, 40.0]
    value:     [-30.0, -24.0, -12.0, 4.0, 10.108437023, 15.0, 18.0, 18.0]
  L_p: -2.25818500989
  L_r: 0.551749870751
  L_da:
    poly_alpha: [16.0, 0.0, -30.0]
  L_dr: 5.36221938776
  M_alpha: -5.18554261339
  M_alphadot: -0.12710963894
  M_q: -0.508438555762
  M_de: -7.63763134851
  N_beta:
    poly_alpha: [2.4, 0.0, -3.0]
  N_p: -0.0466661679691
  N_r: -0.381467313099
  N_da: -0.45291050404
  N_dr: -3.62328403232
