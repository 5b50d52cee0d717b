# JSBSim's own fighters (issue 13): the PSS prediction from each shipped model's own aerodynamics
# (imported on the fly into <out>/imported/ by pss.import_jsbsim), checked in that same original model
# (jsbsim_native: open loop through its adapter, speed held) and in the two pss integrators of the
# imported file. Nobody here chose these derivatives, so this is the test of the method we cannot tune.
#
# Sized to run in minutes: one side (da > 0), a 4 deg scan refined to 0.5 deg, no extra cases on the
# f16 (the onset search's own bracketing runs are the recordings). The f16 needs the adapter's
# authority extension past its 21.5 deg aileron stop (flagged as an EXPERIMENT in the run's notes).
# Cost (measured 2026-12-16, 2 shared cores): 179 simulations, 464 s wall from scratch at load 7-9
# before the rate terms, 1324 s at load ~8 with them (`pss run campaigns/jsbsim_fighters.yaml --out DIR`);
# a rerun reuses imports and runs.
# Result with the imported rate terms z_q, y_p, y_r, z_alphadot (first jumping |da|, deg; PSS basic fold
# beside it): f16 de = -2: fold 27.41, Appendix A 28.0, gravity-free 27.41, JSBSim native 30.5; de = 0:
# fold 29.72, 29.29 / 28.86 / 32.0; de = +2: fold 32.74, 31.0 / 30.5 / 34.37. Without the rate terms the
# folds were 27.96 / 30.36 / 33.47 (the move is z_q's alone): the terms bring the imported file closer
# to the original model's step responses but move the fold 0.6 deg further from its onset, so the
# remaining 1.6-3.1 deg lie in what the equations still cannot hold (Mach, beta nonlinearity, the
# flaperon's aileron-to-lift coupling). Every jump arrives at a stable PSS state of the imported file
# (p 6.8-7.6 rad/s). f104 and F4N: no jump predicted, none found.
name: jsbsim_fighters
title: "JSBSim's f16, f104 and F4N: predicted jumps against the original models"
settings:
  checks: [appendix_a, gravity_free, jsbsim_native]
  t_end_s: 10.0
  window: {time_s: 10.0}
  scan_step_deg: 4.0     # a jumping stretch narrower than 4 deg may be missed (the PSS candidates are added)
  bisection_tol_deg: 0.5
  degree: 9
studies:
  - name: f16_M1p2
    jsbsim: {aircraft: f16, altitude_ft: 20000, mach: 1.2}
    predictor: [file, full]
    error_budget: true
    de_deg: [-2, 0, 2]
    da_range_deg: [0, 40]
    bisection_tol_deg: 0.1
    paper: >-
      Not in the paper. The imported f16 (Appendix-B tables) has a basic-branch fold near 28-34 deg of
      aileron, past the real 21.5 deg stop: the adapter removes the stop (an experiment on the model).
  - name: f15_M1p2
    jsbsim: {aircraft: f15, altitude_ft: 20000, mach: 1.2, adapter: adapters/f15_aileron_extended.yaml}
    predictor: [file, full]
    error_budget: true
    de_deg: [0]
    da_range_deg: [0, 70]
    bisection_tol_deg: 0.1
    paper: >-
      Not in the paper. The imported f15 has a basic-branch fold near 52 deg of aileron (the full model:
      near 45 deg), past the real 20 deg stop: the campaign's adapter removes the stop (an experiment).
  - name: f104_M0p8
    jsbsim: {aircraft: f104, altitude_ft: 20000, mach: 0.8}
    da_range_deg: [0, 20]   # the aileron stop (0.35 rad = 20 deg)
    cases_da_deg: [20]
    paper: Not in the paper. Predicted "no jump" up to the 20 deg aileron stop.
  - name: F4N_M0p8
    jsbsim: {aircraft: F4N, altitude_ft: 20000, mach: 0.8}
    da_range_deg: [0, 20]
    cases_da_deg: [20]
    paper: Not in the paper. Predicted "no jump" up to the 20 deg aileron stop.
