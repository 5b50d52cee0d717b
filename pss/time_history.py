"""A time history as a table: the integrator's radians and seconds in, the DataFrame in degrees that
runs are stored and shown as (:data:`COLUMNS`), and back.

It sits below the simulators and the JSBSim bridge, which both build it.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .core.simulate import jump as _jump
from .core.model.airplane import Airplane

#: the columns of a run's table: time (s), rates (rad/s), angles (deg)
COLUMNS = ("t", "p", "q", "r", "alpha_deg", "beta_deg", "phi_deg", "theta_deg")


def frame(ap: Airplane, t: np.ndarray, x: np.ndarray, **attrs) -> pd.DataFrame:
    """DataFrame of :data:`COLUMNS` from times (s) and states (7, nt) in rad/s and rad."""
    df = pd.DataFrame({
        "t": t, "p": x[0], "q": x[1], "r": x[2],
        "alpha_deg": np.degrees(ap.alpha0 + x[3]), "beta_deg": np.degrees(x[4]),
        "phi_deg": np.degrees(x[5]), "theta_deg": np.degrees(x[6]),
    })
    df.attrs.update(attrs)
    df.attrs["airplane"] = ap.name
    df.attrs["airplane_object"] = ap  # so detect_jump(df) needs no file look-up
    df.attrs["bank_times"] = _jump.bank_times(np.asarray(t), np.asarray(x[5]))
    return df


def states_of(df: pd.DataFrame, ap: Airplane) -> tuple[np.ndarray, np.ndarray]:
    """Inverse of :func:`frame`: (t, x) with x (7, nt) in rad/s and rad."""
    x = np.array([df["p"], df["q"], df["r"], np.radians(df["alpha_deg"]) - ap.alpha0,
                  np.radians(df["beta_deg"]), np.radians(df["phi_deg"]), np.radians(df["theta_deg"])])
    return df["t"].to_numpy(float), x
