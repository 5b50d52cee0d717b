# Adapter of JSBSim's shipped f16 (NASA TP-1538 / Stevens & Lewis data) for pss (issue 13).
# surface = trim.gain * trim.property + da/de/dr gain * pss control (rad from trim).
# pss signs: da > 0 gives a positive rolling moment (L_da > 0), de > 0 is pitch-down (M_de < 0).
# The signs below are checked on import (pss import-jsbsim fails if L_da <= 0 or M_de >= 0).
aircraft: f16
title: General Dynamics F-16 (JSBSim f16, NASA TP-1538 / Stevens & Lewis aerodynamics), open loop
surfaces:
  fcs/aileron-pos-rad:
    trim: {property: [fcs/aileron-cmd-norm, fcs/roll-trim-cmd-norm], gain: 0.375}
    da: 1.0
    clip_rad: [-0.375, 0.375]
    note: the aerodynamics read fcs/aileron-pos-rad (21.5 deg stop); the Mach speed compensation
      of the shipped FCS acts only on left/right-aileron-pos-rad, which no coefficient reads
  fcs/elevator-pos-rad:
    trim: {property: [fcs/elevator-cmd-norm, fcs/pitch-trim-cmd-norm], gain: 0.436}
    de: 1.0
    clip_rad: [-0.436, 0.436]
  fcs/rudder-pos-rad:
    trim: {property: [fcs/rudder-cmd-norm, fcs/yaw-trim-cmd-norm], gain: 0.524}
    dr: 1.0
    clip_rad: [-0.524, 0.524]
  fcs/flaperon-mix-rad:
    value: 0.0
    note: patch flaperon_sum (see patches)
neutralised:
  fcs/roll-rate-pid: roll-rate PID (kp 3) on p; its output feeds fcs/aileron-pos-rad, overwritten
  fcs/g-load-pid: pitch-rate / g-load PID and the alpha limiter; output fcs/elevator-pos-rad, overwritten
  fcs/yaw-load-pid: yaw damper (yaw rate, lateral load); output fcs/rudder-pos-rad, overwritten
  fcs/elevator-position-normalized: actuator rate limits (0.3 s full travel) of the shipped FCS, bypassed
    as for the generated models (no actuator dynamics)
patches:
  flaperon_sum: the shipped fcs/flaperon-summer adds left (-tef - aileron) and right (tef - aileron)
    flaperons, so the trailing-edge flap cancels and the aileron moves the symmetric flaperon
    (-2.86 aileron norm), i.e. aileron changes lift and drag; the variant holds
    fcs/flaperon-mix-rad at 0 (the TEF is -0.0349 rad above Mach 0.9 and cancels in the shipped sum too)
experiment:
  extend_authority: [fcs/aileron-pos-rad]
  why: the stop is removed so that an onset past it can be found at all (the basic-branch fold of the
    f16 lies beyond the 21.5 deg stop at supersonic conditions); results with more than 21.5 deg of
    aileron are an experiment on the aerodynamic model, not the airplane.
