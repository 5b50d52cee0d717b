# A hand-made table airplane whose basic branch ends at a table corner (Appendix B tests only):
# table_fighter.yaml with N_beta falling steeply above a breakpoint at alpha = 4.5 deg (from its
# value there, 2.69456, to -7.30544 at 6 deg). The basic branch climbs in alpha with the roll rate
# and, at the breakpoint, turns back in aileron: the kink of the table, not a zero eigenvalue. That
# turn is the basic branch's end (its critical aileron), a corner, not a fold.
name: NLT4
title: hand-made table airplane, basic branch ending at a corner (Appendix B tests only)
provenance: table_fighter.yaml with an invented N_beta kink at 4.5 deg; not calibrated to anything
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
    alpha_deg: [2.0, 4.5, 6.0]
    value:     [2.32845039453, 2.69455964624, -7.30544035376]
  N_p: -0.0466661679691
  N_r: -0.381467313099
  N_da: -0.45291050404
  N_dr: -3.62328403232
