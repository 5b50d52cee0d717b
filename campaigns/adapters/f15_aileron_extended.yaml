# The shipped f15 adapter (pss/jsbsim_bridge/adapters/f15.yaml) with its 20 deg aileron stop removed
# as a flagged experiment (campaigns/jsbsim_fighters.yaml). surface = trim part + gain * pss control (rad).
# pss signs: da > 0 gives L_da > 0, de > 0 is pitch-down; checked on import.
aircraft: f15
title: McDonnell Douglas F-15 (JSBSim f15), open loop
surfaces:
  fcs/left-aileron-pos-rad:
    trim: {property: [fcs/aileron-cmd-norm, fcs/roll-trim-cmd-norm], gain: 0.3490658503988659}
    da: 1.0
    clip_rad: [-0.3490658503988659, 0.3490658503988659]
  fcs/elevator-pos-rad:
    trim: {property: [fcs/elevator-cmd-norm, fcs/pitch-trim-cmd-norm], gain: 0.4537856055185257}
    de: 1.0
    clip_rad: [-0.4537856055185257, 0.2617993877991494]
    note: shipped range -26 .. +15 deg; fcs/mag-elevator-pos-rad follows (FGFCS computes it from this property)
  fcs/rudder-pos-rad:
    trim: {property: [fcs/rudder-cmd-norm, fcs/yaw-trim-cmd-norm], gain: 0.5235987755982988}
    dr: 1.0
    clip_rad: [-0.5235987755982988, 0.5235987755982988]
neutralised:
  fcs/yaw-damper-gain: yaw damper (gain on r) of the shipped FCS; output fcs/rudder-pos-rad, overwritten
experiment:
  extend_authority: [fcs/left-aileron-pos-rad]
  why: the basic-branch fold of the f15 at 20,000 ft, Mach 1.2 lies near 45-52 deg of aileron, past
    the 20 deg stop; the stop is removed so that the onset can be found at all. Results with more than
    20 deg of aileron are an experiment on the aerodynamic model, not the airplane.
