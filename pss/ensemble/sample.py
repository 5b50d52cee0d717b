"""Derivative sets drawn from a prior: scrambled Sobol points (seeded) scaled to the prior's ranges.

Table 1 (qbar, V, inertias) and omega_theta, omega_psi are never sampled: :func:`member_airplane` builds each
member with :func:`pss.calibration.build_airplane`, which carries Table 1 and solves M_alpha and N_beta from the
two omegas exactly.
"""

from __future__ import annotations

import warnings
from dataclasses import replace

import numpy as np
import pandas as pd

from ..calibration import SPECS, build_airplane, coefficients
from ..core.model.airplane import Airplane
from ..prior_file import AirplanePrior


def sample(prior: AirplanePrior, n: int, seed: int) -> pd.DataFrame:
    """``n`` members: column ``member`` (0..n-1) and one column per sampled name (``alpha0_deg`` in deg).

    The same (prior, seed) always gives the same sequence: the first ``m`` rows of a larger ``n`` are the
    ``m`` rows of a smaller one (one scrambled Sobol sequence per seed).
    """
    from scipy.stats import qmc

    if n < 1:
        raise ValueError(f"--n must be a positive number of samples, got {n}")
    names = prior.names
    lo = np.array([prior.ranges[k].lo for k in names])
    hi = np.array([prior.ranges[k].hi for k in names])
    with warnings.catch_warnings():  # balance properties need n = 2^m; any n is still a valid draw
        warnings.simplefilter("ignore", UserWarning)
        u = qmc.Sobol(len(names), scramble=True, seed=seed).random(n)
    X = lo + u * (hi - lo)
    df = pd.DataFrame(X, columns=names)
    df.insert(0, "member", np.arange(n, dtype=np.int64))
    return df


def member_coefficients(airplane: str, row) -> dict:
    """The full coefficient dict of one member (sampled values, plus C_lda of the classical estimate for A)."""
    spec = SPECS[airplane]
    C = coefficients(spec)  # every coefficient present; the sampled ones replace them below
    for k, v in dict(row).items():
        if k in C or k == "alpha0_deg":
            C[k] = float(v)
    C["alpha0"] = float(dict(row)["alpha0_deg"])
    return C


def member_airplane(airplane: str, row, member_id: int | None = None) -> Airplane:
    """The :class:`Airplane` of one member (name ``A#17`` for member 17)."""
    spec = SPECS[airplane]
    C = member_coefficients(airplane, row)
    ap = build_airplane(replace(spec, alpha0_deg=C["alpha0"]), C)
    if member_id is not None:
        ap = replace(ap, name=f"{airplane}#{member_id}")
    return ap
