"""pss: pseudosteady-state (PSS) prediction of roll-coupling jumps, after Schy & Hannah (1977).

Public API (angles in degrees in argument names and columns, rates in rad/s)::

    import pss
    ap = pss.load_airplane("A")
    pss.solve(ap, da_deg=6.0, de_deg=0.0, dr_deg=0.0, degree=5)
    pss.branches(ap, de_deg=0.0, dr_deg=0.0, da_deg=(-30, 30), degree=5)
    pss.folds(ap, de_deg=0.0, dr_deg=0.0, da_deg=(-30, 30), degree=5)
"""

from .airplane_file import AirplaneFileError, load_airplane

__all__ = ["load_airplane", "AirplaneFileError"]
