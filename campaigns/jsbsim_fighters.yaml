# JSBSim's own fighters: the PSS prediction from each shipped model's own aerodynamics (imported on the fly
# into <out>/imported/ by pss.import_jsbsim), checked in that same original model (jsbsim_native: open loop
# through its adapter, speed held) and in the two pss integrators of the imported file. Nobody here chose
# these derivatives, so this is the test of the method we cannot tune.
#
# The f16 and the f15 (20,000 ft, Mach 1.2) have predictor: [file, full]: jsbsim_native is judged against
# the full model (JSBSim evaluating the pseudosteady equations itself), with the full model's states as the
# jump rule's references and destinations, and error_budget: true puts the error budget of each de in
# tables/error_budget.* and the report. Both need the aileron stop removed (the f16 by its shipped adapter,
# the f15 by adapters/f15_aileron_extended.yaml), flagged as an EXPERIMENT in the run's notes.
# One side (da > 0), a 4 deg scan refined to 0.1 deg (0.5 deg for the f104 and F4N).
# Cost (measured 2026-12-22, 2 shared cores at load 9-17): 280 simulations + 4 error budgets, 1328 s wall
# from scratch (`pss run campaigns/jsbsim_fighters.yaml --out DIR --workers 2`); a rerun reuses everything.
# Result (first jumping da, deg; native = jsbsim_native by the jump rule; full = the full model's critical
# aileron; the rule-free test, late roll rate above the full model's critical p + 1 rad/s, from the budget):
#   f16 de -2: file fold 27.41, full fold 29.71, native 30.14 (rule-free 30.12): native - full +0.43
#   f16 de  0: file fold 29.72, full fold 32.54, native 32.00 (rule-free 31.98): native - full -0.54
#   f16 de +2: file fold 32.74, full loses stability at 36.12 (Hopf at a table kink, no fold), native
#              34.01 (rule-free 34.00): -2.11; the budget puts it in the step's transient (-2.63: a step
#              leaves the basic state's basin before the Hopf point) less the weight terms (+0.44)
#   f15 de  0: file fold 51.75, full fold 45.08, native 45.81 (rule-free 45.80): +0.73; the beta
#              nonlinearity alone moves the file's fold by -6.67; the rest is the fold's ghost in the 10 s
#              window (the native departs at 45.1 deg given 30 s, after 14.8 s), step transient +1.91 and
#              weight terms -1.38
#   per aircraft |native - full| over the checked points: f16 median 0.54, worst 2.11; f15 0.73 (one point)
# The f15's jump rule and rule-free test agree with the full model's references: its runs past 45.8 deg
# settle on the upper branch (p 6.5 rad/s, beta -8 deg) that the full model calls stable. With the extracted
# file's references (no stable state there) the rule had fired only at 64 deg. The file's own integrators
# past the file's fold (51.75) oscillate about that branch, which the file calls unstable, and are judged
# unresolved up to 69 deg (a limit cycle is no destination of the rule). f104 and F4N: no jump predicted,
# none found.
name: jsbsim_fighters
title: "JSBSim's f16, f15, f104 and F4N: predicted jumps against the original models"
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
