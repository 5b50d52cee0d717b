# A hand-made table airplane for the trim-crossing defects of the Appendix B reduction (tests only):
# table_fighter.yaml with the aileron only in the rolling equation (N_da = 0, y_da = 0: the paper's
# 3x3 route), no yaw from roll rate (N_p = 0) and a trim alpha near zero, as JSBSim imports have
# them (F4N at 5,000 ft, Mach 0.9: alpha0 = -0.055085110246 deg). Then at de = 0 the right-hand
# sides of (B1)-(B3) vanish on the row alpha = alpha0, so the curve crosses that row only where the
# 3x3 determinant vanishes too (singular but consistent, 0/0 by Cramer's rule), and the basic branch
# touches it at the trim point (p = 0 a double root of that row).
name: NLT3
title: hand-made table airplane, trim-alpha crossing (Appendix B tests only)
provenance: table_fighter.yaml with N_da = N_p = 0 and F4N's trim alpha; not calibrated to anything
flight_condition:
  speed_fps: 691.0
  dynamic_pressure_psf: 197.0
  alpha0_deg: -0.055085110246
  theta0_deg: -0.055085110246
inertia_slug_ft2: {Ix: 10976.0, Iy: 57100.0, Iz: 64975.0}
geometry: {wing_area_ft2: 385.0, span_ft: 38.8, chord_ft: 11.5, weight_lb: 22240.0}
derivatives:
  y_beta: -0.142909694986
  y_dr: 0.0238182824977
  z_alpha: -0.666911909937
  z_de: -0.063515419994
  L_beta:
    alpha_deg: [2.0, 10.0, 20.0]
    value:     [10.108437023, 16.0, 4.0]
  L_p: -2.25818500989
  L_r: 0.551749870751
  L_da: 63.139621568
  L_dr: 5.36221938776
  M_alpha: -5.18554261339
  M_alphadot: -0.12710963894
  M_q: -0.508438555762
  M_de: -7.63763134851
  N_beta:
    alpha_deg: [2.0, 10.0, 20.0]
    value:     [2.32845039453, 3.5, 0.5]
  N_p: 0.0
  N_r: -0.381467313099
  N_da: 0.0
  N_dr: -3.62328403232
