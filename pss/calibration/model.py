"""From non-dimensional coefficients to an :class:`~pss.core.model.airplane.Airplane` (and back to the implied ones).

Dimensional derivatives are built from non-dimensional coefficients (principal body axes, per rad):
``L_x = qbar S b C_lx / Ix`` (rate derivatives with an extra b/2V), ``M_x = qbar S c C_mx / Iy``
(c/2V), ``N_x = qbar S b C_nx / Iz``, ``z_alpha = -qbar S C_Lalpha / (m V)``,
``y_beta = qbar S C_Ybeta / (m V)``. M_alpha and N_beta are solved from Table 1's omega_theta and
omega_psi (reading notes: omega_theta^2 = -(mhat_alpha - z_alpha mhat_q),
omega_psi^2 = nhat_beta cos(alpha0) + y_beta nhat_r), so they hold to rounding.
"""

from __future__ import annotations

import math

from ..core.model.airplane import G_FPS2, Airplane, Derivatives, Geometry
from .spec import Spec
from .table1 import TABLE1

D2R = math.pi / 180.0

#: Non-dimensional coefficients of the model (principal body axes, per rad; rates in pb/2V, qc/2V).
COEFFICIENTS = ("CLa", "CYb", "CLde", "CYdr",
                "Clb", "Clp", "Clr", "Clda", "Cldr",
                "Cmq", "Cmad", "Cmde",
                "Cnp", "Cnr", "Cnda", "Cndr")


def build_airplane(spec: Spec, coeffs: dict) -> Airplane:
    """The :class:`Airplane` for a full set of non-dimensional coefficients.

    Parameters
    ----------
    spec : the airplane's calibration spec (Table 1 row by its name, geometry, trim alpha in deg).
    coeffs : every name of :data:`COEFFICIENTS` (per rad), optionally ``alpha0`` (deg).

    Returns
    -------
    Airplane
        M_alpha and N_beta solved from Table 1's omega_theta and omega_psi (exact, not fitted). With
        ``spec.classical`` set, C_lda is set so that L_da/|L_p| = p_crit / da_classical.
    """
    t = TABLE1[spec.name]
    g = spec.geometry
    S, b, c, W = g["wing_area_ft2"], g["span_ft"], g["chord_ft"], g["weight_lb"]
    m = W / G_FPS2
    V, qS = t.speed_fps, t.qbar_psf * g["wing_area_ft2"]
    C = dict(coeffs)
    if spec.classical is not None:
        C["Clda"] = classical_clda(spec, C["Clp"])
    lat = qS * b * b / (2 * V)  # per unit pb/2V
    lon = qS * c * c / (2 * V)  # per unit qc/2V
    d = dict(
        y_beta=qS * C["CYb"] / (m * V), y_dr=qS * C["CYdr"] / (m * V),
        z_alpha=-qS * C["CLa"] / (m * V), z_de=-qS * C["CLde"] / (m * V),
        L_beta=qS * b * C["Clb"] / t.Ix, L_p=lat * C["Clp"] / t.Ix, L_r=lat * C["Clr"] / t.Ix,
        L_da=qS * b * C["Clda"] / t.Ix, L_dr=qS * b * C["Cldr"] / t.Ix,
        M_q=lon * C["Cmq"] / t.Iy, M_alphadot=lon * C["Cmad"] / t.Iy, M_de=qS * c * C["Cmde"] / t.Iy,
        N_p=lat * C["Cnp"] / t.Iz, N_r=lat * C["Cnr"] / t.Iz, N_da=qS * b * C["Cnda"] / t.Iz,
        N_dr=qS * b * C["Cndr"] / t.Iz,
    )
    Jy = (t.Iz - t.Ix) / t.Iy
    Jz = (t.Iy - t.Ix) / t.Iz
    a0 = C.get("alpha0", spec.alpha0_deg) * D2R  # alpha0 (deg) may be a calibrated parameter
    # omega_theta^2 = -(M_alpha - z_alpha M_q)/Jy  -> M_alpha   (reading notes, hatted scale)
    d["M_alpha"] = -t.omega_theta ** 2 * Jy + d["z_alpha"] * d["M_q"]
    # omega_psi^2 = (N_beta cos(alpha0) + y_beta N_r)/Jz  -> N_beta
    d["N_beta"] = (t.omega_psi ** 2 * Jz - d["y_beta"] * d["N_r"]) / math.cos(a0)
    return Airplane(name=spec.name, title=spec.title, speed_fps=t.speed_fps, qbar_psf=t.qbar_psf,
                    alpha0=a0, theta0=a0, Ix=t.Ix, Iy=t.Iy, Iz=t.Iz, derivatives=Derivatives(**d),
                    geometry=Geometry(S, b, c, W))


def classical_clda(spec: Spec, Clp: float) -> float:
    """C_lda (per rad) from the classical estimate: (2V/b)(C_lda/|C_lp|) = p_crit / da_classical."""
    p_crit, da_cl_deg = spec.classical
    return p_crit / (da_cl_deg * D2R) * spec.geometry["span_ft"] * abs(Clp) / (2 * TABLE1[spec.name].speed_fps)


def implied_coefficients(ap: Airplane) -> dict:
    """C_malpha, C_nbeta, C_lda, C_Lalpha (per rad), C_L,trim and C_L0 implied by an airplane's dimensional
    derivatives (for plausibility)."""
    g = ap.geometry
    qS = ap.qbar_psf * g.wing_area_ft2
    d = ap.derivatives
    cla = -d.z_alpha * g.mass_slug * ap.speed_fps / qS
    cl = g.weight_lb / qS
    return dict(Cma=d.M_alpha * ap.Iy / (qS * g.chord_ft), Cnb=d.N_beta * ap.Iz / (qS * g.span_ft),
                Clda=d.L_da * ap.Ix / (qS * g.span_ft), CLa=cla, CL_trim=cl, CL0=cl - cla * ap.alpha0)


def coefficients(spec: Spec, x=None) -> dict:
    """Pinned values plus the free ones (``x`` in the order of ``spec.free``; None: the starts)."""
    C = {k: p.value for k, p in spec.pinned.items()}
    names = list(spec.free)
    vals = [spec.free[n].start for n in names] if x is None else list(x)
    C.update(zip(names, (float(v) for v in vals)))
    if spec.classical is not None:
        C["Clda"] = classical_clda(spec, C["Clp"])
    missing = [k for k in COEFFICIENTS if k not in C]
    if missing:
        raise ValueError(f"airplane {spec.name}: coefficients neither pinned nor free: {missing}")
    return C


def trim_lift_coefficient(name: str, geometry: dict) -> float:
    """C_L,trim = W / (qbar S) at Table 1's dynamic pressure (1 g)."""
    return geometry["weight_lb"] / (TABLE1[name].qbar_psf * geometry["wing_area_ft2"])
