# A hand-made fighter-like airplane for unit tests (not one of the paper's airplanes).
# Numbers: rough class-typical values; omega_theta ~ 2.4 rad/s, omega_psi ~ 1.8 rad/s.
name: T1
title: test fighter (hand-made, for unit tests only)
provenance: hand-made class-typical values for tests; not calibrated to anything
flight_condition: {speed_fps: 691.0, dynamic_pressure_psf: 197.0, alpha0_deg: 4.0}
inertia_slug_ft2: {Ix: 10976, Iy: 57100, Iz: 64975}
geometry: {wing_area_ft2: 400.0, span_ft: 38.0, chord_ft: 11.5, weight_lb: 25000.0}
derivatives:
  y_beta: -0.2
  y_dr: 0.03
  z_alpha: -0.51
  z_de: -0.05
  L_beta: -15.0
  L_p: -2.0
  L_r: 0.5
  L_da: 14.0
  L_dr: 2.0
  M_alpha: -8.0
  M_q: -0.8
  M_alphadot: -0.2
  M_de: -6.0
  N_beta: 2.3
  N_p: -0.05
  N_r: -0.3
  N_da: 0.3
  N_dr: -1.5
