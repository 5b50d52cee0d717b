"""Airplane parameters as the numerical core sees them.

Units: radians, seconds, feet, slugs, pounds. Angles are radians here; the file layer
(:mod:`pss.airplane_file`) converts the ``*_deg`` values of a YAML file on the way in.

Derivatives are the paper's *un-hatted* moment derivatives (moment divided by inertia), in
principal body axes, per radian, with time in seconds. The hatted derivatives of Appendix A
(e.g. ``l_beta = J_x * lhat_beta``) are derived from them by :func:`Airplane.hat`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields

G_FPS2 = 32.174  # standard gravity, ft/s^2

#: Every derivative an airplane file may give, in the order of Appendix A.
DERIVATIVE_NAMES: tuple[str, ...] = (
    "y_beta", "y_da", "y_dr",                                # (A5), 1/s
    "z_alpha", "z_de",                                       # (A4), 1/s
    "L_beta", "L_p", "L_q", "L_r", "L_da", "L_dr",           # (A1)
    "M_alpha", "M_alphadot", "M_q", "M_de",                  # (A2)
    "N_beta", "N_p", "N_q", "N_r", "N_da", "N_dr",           # (A3)
)


@dataclass(frozen=True)
class Derivatives:
    """Dimensional stability and control derivatives; a derivative not given is 0.

    ``L_*``, ``M_*``, ``N_*`` are moment/inertia (1/s^2 per rad, or 1/s for rate derivatives);
    ``y_*`` and ``z_*`` are the force terms of the beta-dot and alpha-dot equations (1/s).
    """

    y_beta: float = 0.0
    y_da: float = 0.0
    y_dr: float = 0.0
    z_alpha: float = 0.0
    z_de: float = 0.0
    L_beta: float = 0.0
    L_p: float = 0.0
    L_q: float = 0.0
    L_r: float = 0.0
    L_da: float = 0.0
    L_dr: float = 0.0
    M_alpha: float = 0.0
    M_alphadot: float = 0.0
    M_q: float = 0.0
    M_de: float = 0.0
    N_beta: float = 0.0
    N_p: float = 0.0
    N_q: float = 0.0
    N_r: float = 0.0
    N_da: float = 0.0
    N_dr: float = 0.0

    def as_dict(self) -> dict[str, float]:
        return {f.name: getattr(self, f.name) for f in fields(self)}


@dataclass(frozen=True)
class Geometry:
    """Reference geometry and weight; needed only to build a 6-DOF (JSBSim) model."""

    wing_area_ft2: float
    span_ft: float
    chord_ft: float
    weight_lb: float

    @property
    def mass_slug(self) -> float:
        return self.weight_lb / G_FPS2


@dataclass(frozen=True)
class Airplane:
    """One airplane at one flight condition, in principal body axes.

    Parameters
    ----------
    name : short name (``"A"``).
    speed_fps : true airspeed V, ft/s (held constant by the Appendix A model).
    qbar_psf : dynamic pressure, lb/ft^2.
    alpha0 : trim angle of attack, rad (principal-axis angle of attack).
    theta0 : trim pitch attitude, rad.
    Ix, Iy, Iz : principal moments of inertia, slug ft^2.
    derivatives : :class:`Derivatives`.
    geometry : :class:`Geometry` or ``None``.
    """

    name: str
    speed_fps: float
    qbar_psf: float
    alpha0: float
    theta0: float
    Ix: float
    Iy: float
    Iz: float
    derivatives: Derivatives = field(default_factory=Derivatives)
    geometry: Geometry | None = None
    title: str = ""
    provenance: str = ""
    source: str = ""

    # Inertia ratios of Appendix A / Eq. (17)
    @property
    def Jx(self) -> float:
        return (self.Iz - self.Iy) / self.Ix

    @property
    def Jy(self) -> float:
        return (self.Iz - self.Ix) / self.Iy

    @property
    def Jz(self) -> float:
        return (self.Iy - self.Ix) / self.Iz

    @property
    def g_over_V(self) -> float:
        return G_FPS2 / self.speed_fps

    def hat(self, name: str) -> float:
        """Hatted moment derivative of Appendix A: ``L_* / Jx``, ``M_* / Jy``, ``N_* / Jz``."""
        value = getattr(self.derivatives, name)
        if name.startswith("L_"):
            return value / self.Jx
        if name.startswith("M_"):
            return value / self.Jy
        if name.startswith("N_"):
            return value / self.Jz
        raise KeyError(f"{name} is a force derivative and has no hat")

    def with_derivatives(self, **changes: float) -> "Airplane":
        """A copy with some derivatives replaced (used by calibration and tests)."""
        from dataclasses import replace

        return replace(self, derivatives=replace(self.derivatives, **changes))

    @property
    def omega_theta(self) -> float:
        """Table 1's omega_theta, rad/s: omega_theta^2 = -(mhat_alpha - z_alpha mhat_q) (reading notes)."""
        w2 = -(self.hat("M_alpha") - self.derivatives.z_alpha * self.hat("M_q"))
        return math.sqrt(w2) if w2 >= 0 else float("nan")

    @property
    def omega_psi(self) -> float:
        """Table 1's omega_psi, rad/s: omega_psi^2 = nhat_beta cos(alpha0) + y_beta nhat_r (reading notes)."""
        w2 = self.hat("N_beta") * math.cos(self.alpha0) + self.derivatives.y_beta * self.hat("N_r")
        return math.sqrt(w2) if w2 >= 0 else float("nan")


def check_inertia(Ix: float, Iy: float, Iz: float) -> str | None:
    """Return why a set of principal inertias is not physical (or usable), else ``None``."""
    if min(Ix, Iy, Iz) <= 0:
        return "principal inertias must be positive"
    for a, b, c, names in ((Ix, Iy, Iz, "Ix + Iy < Iz"), (Iy, Iz, Ix, "Iy + Iz < Ix"),
                           (Iz, Ix, Iy, "Iz + Ix < Iy")):
        if a + b < c * (1 - 1e-12):
            return f"violates the triangle inequality of a rigid body ({names})"
    if Iz == Iy or Iz == Ix or Iy == Ix:
        return "two equal principal inertias make an inertia ratio J zero, so the hatted derivatives are undefined"
    return None
