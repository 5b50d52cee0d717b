"""Table 1 of Schy & Hannah (1977), read from ``table1.csv`` beside this module (the data file, with its citation).

The row of each airplane is carried exactly: dynamic pressure, speed, principal inertias and the two
natural frequencies omega_theta, omega_psi the reconstruction imposes.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from importlib import resources

#: Where the numbers come from (also the comment lines of ``table1.csv``).
CITATION = ('Schy, A. A. and Hannah, M. E., "Prediction of Jump Phenomena in Roll-Coupled Maneuvers of '
            'Airplanes", Journal of Aircraft 14(4), 1977, Table 1')

#: The columns of ``table1.csv`` (units in the names) and the :class:`Table1` field each fills.
COLUMNS = {"qbar_psf": "qbar_psf", "speed_fps": "speed_fps", "Ix_slug_ft2": "Ix", "Iy_slug_ft2": "Iy",
           "Iz_slug_ft2": "Iz", "omega_theta_radps": "omega_theta", "omega_psi_radps": "omega_psi"}


@dataclass(frozen=True)
class Table1:
    """One row of Table 1.

    Attributes
    ----------
    qbar_psf : dynamic pressure, lb/ft^2.
    speed_fps : true airspeed, ft/s.
    Ix, Iy, Iz : principal moments of inertia, slug ft^2.
    omega_theta, omega_psi : natural frequencies of pitch and yaw (the paper's hatted scale), rad/s.
    """

    qbar_psf: float
    speed_fps: float
    Ix: float
    Iy: float
    Iz: float
    omega_theta: float
    omega_psi: float


def load_table1() -> dict[str, Table1]:
    """The rows of ``table1.csv``: {airplane name: :class:`Table1`}.

    Raises
    ------
    ValueError
        If the file's columns are not exactly ``airplane`` and :data:`COLUMNS`.
    """
    text = (resources.files(__package__) / "table1.csv").read_text(encoding="utf-8")
    rows = list(csv.DictReader(line for line in text.splitlines() if not line.startswith("#")))
    want = ["airplane", *COLUMNS]
    if not rows or list(rows[0]) != want:
        raise ValueError(f"pss/calibration/table1.csv: columns must be {want}, got {list(rows[0]) if rows else []}")
    return {r["airplane"]: Table1(**{f: float(r[c]) for c, f in COLUMNS.items()}) for r in rows}


TABLE1 = load_table1()
