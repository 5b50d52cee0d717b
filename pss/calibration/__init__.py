"""Calibration of the paper's airplanes A-D: reconstructed parameter sets with provenance.

Schy & Hannah (1977) print only Table 1 (dynamic pressure, speed, principal inertias, omega_theta,
omega_psi) for their four example airplanes, never the stability derivatives. This package rebuilds a
complete parameter set for each, honestly and reproducibly:

1. *Carried exactly*: the Table 1 values (:mod:`.table1`, from the data file ``table1.csv`` with its
   citation).
2. *Imposed exactly*: omega_theta and omega_psi are not fitted; M_alpha and N_beta are solved from
   them (:func:`.model.build_airplane`), so they hold to rounding.
3. *Class-typical (pinned)*: geometry, weight, trim alpha and most non-dimensional coefficients,
   each with the range it was taken from and why (:mod:`.airplanes`).
4. *Calibrated*: a few non-dimensional coefficients (and, for airplane C, alpha0), fitted by a
   deterministic optimiser (:mod:`.fit`) to the paper's own PSS statements (the targets, data in
   :mod:`.airplanes`, each naming its measure in :mod:`.measures`). Never more free parameters than
   fitted targets. Airplane A's roll-control ratio L_da/L_p is fixed by the paper's classical estimate
   (p = omega_psi = 1.83 rad/s reached at da ~ 15 deg).
5. *Checked*: qualitative statements (a stable branch beyond the fold, signs of beta and alpha on it,
   the effect of pitch-up elevator) are verified and reported, not fitted.

The paper's time histories (Figs. 1, 3, 5, 7, 9, 12) are *not* used: they are the independent
validation of the simulators. Every shipped file carries its targets and achieved values in its
provenance text (:mod:`.files`); ``pss calibrate --report`` prints the table, ``pss calibrate --check``
verifies that regeneration reproduces the shipped files (:func:`.command.run_calibrate`). The studies
behind the NOTES of A and B are :mod:`.evidence`. Aileron sign: L_da > 0 for every airplane (paper's
airplane C results with negative da appear mirrored, at positive da).
"""

from .airplanes import SPECS
from .command import CalibrationError, report_table, run_calibrate, shipped_report
from .fit import FitResult, evaluate, fit
from .model import COEFFICIENTS, build_airplane, classical_clda, coefficients, implied_coefficients
from .spec import Free, Pinned, Spec, Target, is_fitted
from .table1 import CITATION, TABLE1, Table1

__all__ = ["SPECS", "CalibrationError", "report_table", "run_calibrate", "shipped_report", "FitResult", "evaluate", "fit",
           "COEFFICIENTS", "build_airplane", "classical_clda", "coefficients", "implied_coefficients", "Free",
           "Pinned", "Spec", "Target", "is_fitted", "CITATION", "TABLE1", "Table1"]
