# A jump map (pss.campaign.jump_map): JSBSim's f16 imported at 3 altitudes x 3 Mach numbers, its
# predicted critical aileron (the extracted file's basic fold, or where the basic branch loses
# stability without one) beside the 21.5 deg aileron stop, trim failures and gravity dominance marked,
# and the original model's onset checked at every second condition (5 of 9). The f16 adapter removes
# the aileron stop in the original model (an experiment, flagged in its import warnings), so that the
# native onset exists past the stop; the map still calls such a critical aileron "not reachable".
# Run: pss run campaigns/example_jump_map.yaml --out DIR  (the report draws the map; resumable).
# Measured 2026-12-22 (2 shared cores at load ~8, --workers 2, from scratch): 547 s wall, of which the 9
# conditions about 80 s and the 5 native onset searches (80 JSBSim runs) the rest. Result (de = 0,
# predicted critical aileron, deg; native onset beside it): all 9 trim; only 35,000 ft, Mach 0.6 (5.9)
# lies within the 21.5 deg stop; 5,000 ft, Mach 0.6 is gravity-dominated (native 8.5 against 33.2: no
# PSS verdict applies); native - predicted +3.7 (5,000 ft, M 1.2: native 40.0, the range's end), +3.7
# (20,000 ft, M 0.9), +1.9 (35,000 ft, M 1.2); at 35,000 ft, M 0.6 the jump detector ran out of memory
# (no verdict). Median |error| 3.7 deg over the 4 compared, 3.7 over the 3 not gravity-dominated.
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
