# A jump map (pss.campaign.jump_map): JSBSim's f16 imported at 3 altitudes x 3 Mach numbers, its
# predicted critical aileron by the full model (JSBSim evaluates the pseudosteady equations: the basic
# fold, or where the basic branch first loses stability) with the
# extracted file's beside it (predictor: both), the 21.5 deg aileron stop, trim failures, gravity dominance
# and a basic state unstable at trim marked, and the original model's onset checked at every second
# condition (5 of 9), judged with the full model's states as the jump rule's references. The f16 adapter
# removes the aileron stop in the original model (an experiment, flagged in its import warnings), so that
# the native onset exists past the stop; the map still calls such a critical aileron "not reachable".
# Run: pss run campaigns/example_jump_map.yaml --out DIR  (the report draws the map; resumable).
# Measured 2026-12-22 on main after the kink crossing (2 cores, --workers 2, from scratch): 40 s wall,
# 1.8-3.2 s of CPU per condition (import with step checks, both predictions, gravity test). Result (de = 0,
# full model / extracted file, deg; native onset): 35,000 ft M 1.2: Hopf 24.22 / fold 22.63, native 24.69
# (+0.47 / +2.05); 20,000 ft M 0.9: fold 30.10 / 29.82, native 33.50 (+3.40 / +3.68); 35,000 ft M 0.6:
# the full model's basic branch turns at a table kink (corner fold 6.64, body alpha 10 deg) / fold 5.92,
# native 22.0 (+15.4 / +16.1: in flight, with weight, the aircraft's alpha stays at 4-7 deg for da 6-8 and
# never reaches the kink; the gravity-free PSS is not what this condition needs); 5,000 ft M 1.2: no
# critical aileron up to 40 / fold 36.26, native 40.0 (the range's end; file +3.74); 5,000 ft M 0.6:
# gravity-dominated (trace stops at 17.12 at a step of the equations: the f16's leading-edge flap switch
# at alpha 5 deg / none), native 6.5 (no PSS verdict applies). Not checked: 20,000 ft M 1.2: 32.54 / 29.83;
# 20,000 ft M 0.6: trace stops at 8.40 (flap switch) / 14.12; 35,000 ft M 0.9: trace stops at 24.42 (flap
# switch at alpha 15 deg) / 30.91 (loss of stability). |native - full| 0.47, 3.40 and 15.36 deg over the 3
# compared (median 3.40); the file's median 3.71, worst 16.1 over its 4. Every check has a verdict (the
# detector's Appendix-B trace is bounded by the caps of pss/core/appendix_b/rows.py).
name: example_jump_map
title: "Jump map of JSBSim's f16: predicted critical aileron over altitude x Mach"
jump_map:
  - name: f16
    aircraft: f16
    altitude_ft: [5000, 20000, 35000]
    mach: [0.6, 0.9, 1.2]
    de_deg: [0]
    predictor: both         # the full model's prediction (JSBSim evaluates the PSS equations), the file's beside it
    da_max_deg: 40
    check_every: 2          # native onset search at conditions 1, 3, 5, 7, 9 (altitude-major order)
    scan_step_deg: 4.0      # the native search: a 4 deg scan refined to 0.5 deg (as jsbsim_fighters.yaml)
    bisection_tol_deg: 0.5
