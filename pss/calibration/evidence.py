"""Evidence behind the NOTES of A and B (reproducible; minutes, not part of the fit)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from scipy.stats import qmc

from .airplanes import SPECS
from .measures import basic_fold_deg, other_stable
from .model import build_airplane, classical_clda, coefficients


def _quasi_random_sets(dims: dict, n: int, seed: int) -> list[dict]:
    """n deterministic quasi-random points (scrambled Sobol with a fixed seed) in the box ``dims``."""
    keys = list(dims)
    lo = np.array([dims[k][0] for k in keys])
    hi = np.array([dims[k][1] for k in keys])
    X = qmc.scale(qmc.Sobol(len(keys), seed=seed).random(n), lo, hi)
    return [dict(zip(keys, map(float, x))) for x in X]


def evidence_A(n: int = 2048, seed: int = 2) -> dict:
    """A with C_lbeta < 0: does pitch-up elevator (de = -2 deg) ever lower the basic fold?

    Samples C_lbeta in [-0.2, -0.005] and eight other coefficients plus alpha0 over class ranges
    (C_lda from the classical estimate). Returns the number of sets with a basic fold below 20 deg at
    de = 0 and how many of those have a lower fold at de = -2 deg.
    """
    dims = dict(Clb=(-0.2, -0.005), Cnp=(-0.12, 0.06), Cnda=(-0.03, 0.02), Cmde=(-1.2, -0.3), Cnr=(-0.6, -0.1),
                Cmq=(-8, -2), Clr=(0.0, 0.25), CYb=(-1.2, -0.5), Clp=(-0.45, -0.2), a0=(0.0, 10.0))
    base = SPECS["A"]
    n_fold = n_lower = 0
    for kw in _quasi_random_sets(dims, n, seed):
        a0 = kw.pop("a0")
        sp = replace(base, alpha0_deg=a0)
        C = coefficients(sp)
        C.update(kw)
        C["Clda"] = classical_clda(sp, C["Clp"])
        ap = build_airplane(sp, C)
        f0 = basic_fold_deg(ap, 0.0)
        if not (np.isfinite(f0) and f0 <= 20):
            continue
        n_fold += 1
        fm = basic_fold_deg(ap, -2.0)
        n_lower += bool(np.isfinite(fm) and fm < f0)
    return dict(sets=n, fold_below_20deg=n_fold, pitch_up_lowers=n_lower)


def evidence_B(n: int = 2048, seed: int = 3) -> dict:
    """B: the largest total alpha on the other stable branch beyond the basic fold at de = 2 deg.

    Samples C_lda, C_lbeta, C_np, C_nda, C_mde, C_nr, C_mq, C_lr, C_Ybeta over class ranges; keeps the
    sets whose basic fold at de = 2 deg lies between 3 and 7 deg.
    """
    dims = dict(Clda=(0.02, 0.2), Clb=(-0.25, -0.02), Cnp=(-0.1, 0.06), Cnda=(-0.03, 0.02), Cmde=(-1.2, -0.1),
                Cnr=(-0.6, -0.1), Cmq=(-8, -2), Clr=(0.0, 0.25), CYb=(-1.2, -0.5))
    sp = SPECS["B"]
    kept, best = 0, -np.inf
    for kw in _quasi_random_sets(dims, n, seed):
        C = coefficients(sp)
        C.update(kw)
        ap = build_airplane(sp, C)
        f = basic_fold_deg(ap, 2.0)
        if not (np.isfinite(f) and 3 < f < 7):
            continue
        o = other_stable(ap, f + 1, 2.0)
        if o is None:
            continue
        kept += 1
        best = max(best, sp.alpha0_deg + o["dalpha_deg"])
    return dict(sets=n, kept=kept, max_total_alpha_deg=float(best))
