"""Airplane parameters as the numerical core sees them.

Units: radians, seconds, feet, slugs, pounds. Angles are radians here; the file layer
(:mod:`pss.airplane_file`) converts the ``*_deg`` values of a YAML file on the way in.

Derivatives are the paper's *un-hatted* moment derivatives (moment divided by inertia), in
principal body axes, per radian, with time in seconds. The hatted derivatives of Appendix A
(e.g. ``l_beta = J_x * lhat_beta``) are derived from them by :func:`Airplane.hat`.

Appendix B (aerodynamics nonlinear in alpha). Any derivative may instead be a function of the
*absolute* angle of attack alpha = alpha0 + dalpha (rad): :class:`AlphaPoly` (a polynomial) or
:class:`AlphaTable` (linear interpolation). The equations keep their Appendix A form with every
derivative evaluated at the current alpha, e.g. the rolling moment/Ix is
L_beta(alpha) beta + L_p(alpha) p + ... + L_da(alpha) da, and the pitching moment/Iy is
M_alpha(alpha) dalpha + M_q(alpha) q + M_de(alpha) de: a derivative is the *secant* slope about
trim, so alpha0 stays an equilibrium at zero inputs. A plain float stays a float, so a linear
airplane (:attr:`Airplane.is_linear`) runs exactly the code and arithmetic it always did.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass, field, fields, replace
from functools import cached_property

import numpy as np

G_FPS2 = 32.174  # standard gravity, ft/s^2

#: Every derivative an airplane file may give, in the order of Appendix A.
DERIVATIVE_NAMES: tuple[str, ...] = (
    "y_beta", "y_da", "y_dr",                                # (A5), 1/s
    "y_p", "y_r",                                            # (A5), dimensionless
    "z_alpha", "z_de",                                       # (A4), 1/s
    "z_q", "z_alphadot",                                     # (A4), dimensionless
    "L_beta", "L_p", "L_q", "L_r", "L_da", "L_dr",           # (A1)
    "M_alpha", "M_alphadot", "M_q", "M_de",                  # (A2)
    "N_beta", "N_p", "N_q", "N_r", "N_da", "N_dr",           # (A3)
)


@dataclass(frozen=True)
class AlphaPoly:
    """A derivative polynomial in the absolute angle of attack: c0 + c1 alpha + c2 alpha^2 + ...

    ``coeffs`` low to high, per rad^k. Calls broadcast over arrays and accept complex alpha
    (complex-step differentiation of the equations).
    """

    coeffs: tuple[float, ...]

    def __post_init__(self):
        object.__setattr__(self, "coeffs", tuple(float(c) for c in self.coeffs))
        if not self.coeffs:
            raise ValueError("AlphaPoly needs at least one coefficient")

    def __call__(self, alpha):
        y = 0.0 * alpha + self.coeffs[-1]
        for c in self.coeffs[-2::-1]:  # Horner
            y = y * alpha + c
        return y

    def derivative(self, alpha):
        """d/dalpha, per rad."""
        n = len(self.coeffs)
        if n == 1:
            return 0.0 * alpha
        return AlphaPoly(tuple(k * self.coeffs[k] for k in range(1, n)))(alpha)

    # scaling by a number (used to non-dimensionalise, e.g. the JSBSim export): the same float
    # operations applied to every coefficient
    def __mul__(self, c: float) -> "AlphaPoly":
        return AlphaPoly(tuple(x * c for x in self.coeffs))

    __rmul__ = __mul__

    def __truediv__(self, c: float) -> "AlphaPoly":
        return AlphaPoly(tuple(x / c for x in self.coeffs))

    def __neg__(self) -> "AlphaPoly":
        return AlphaPoly(tuple(-x for x in self.coeffs))


@dataclass(frozen=True)
class AlphaTable:
    """A derivative tabulated against the absolute angle of attack, linear between breakpoints.

    ``alpha`` (rad, strictly increasing, at least two) and ``values``. Outside the table the end
    value is held (as a JSBSim ``<table>`` does). Calls broadcast and accept complex alpha
    (the real part picks the interval; the segment's straight line is then analytic).
    """

    alpha: tuple[float, ...]
    values: tuple[float, ...]

    def __post_init__(self):
        a = tuple(float(x) for x in self.alpha)
        v = tuple(float(x) for x in self.values)
        if len(a) < 2 or len(a) != len(v):
            raise ValueError("AlphaTable needs at least two breakpoints and one value per breakpoint")
        if any(b <= c for b, c in zip(a[1:], a[:-1])):
            raise ValueError("AlphaTable breakpoints must be strictly increasing")
        object.__setattr__(self, "alpha", a)
        object.__setattr__(self, "values", v)

    def _segment(self, alpha):
        a = np.asarray(self.alpha)
        v = np.asarray(self.values)
        x = np.real(alpha)
        i = np.clip(np.searchsorted(a, x, side="right") - 1, 0, len(a) - 2)
        slope = (v[i + 1] - v[i]) / (a[i + 1] - a[i])
        outside = (x < a[0]) | (x > a[-1])
        return a, v, i, np.where(outside, 0.0, slope), x

    @cached_property
    def _extended(self):
        """(anchor, base, slope) of each interval, with the two outside ones (slope 0) at the ends."""
        a, v = np.asarray(self.alpha), np.asarray(self.values)
        s = (v[1:] - v[:-1]) / (a[1:] - a[:-1])
        return (np.concatenate([a[:1], a[:-1], a[-1:]]), np.concatenate([v[:1], v[:-1], v[-1:]]),
                np.concatenate([[0.0], s, [0.0]]), a)

    def __call__(self, alpha):
        if type(alpha) is float or type(alpha) is np.float64:
            return self._scalar(float(alpha))
        anchor, base, slope, a = self._extended
        x = np.real(alpha)
        # the interval of x (0: below the table, len(a): above it; alpha[-1] itself is in the last)
        e = np.clip(np.searchsorted(a, x, side="right"), 1, len(a) - 1)
        e = np.where(x < a[0], 0, np.where(x > a[-1], len(a), e))
        y = base[e] + slope[e] * (alpha - anchor[e])
        return y if np.ndim(y) else y[()]

    def _scalar(self, x: float) -> np.float64:
        """The same IEEE operations as the array path, for one real alpha (the integrators call a
        table once per derivative and step; the array path costs ~50x more per call)."""
        a, v = self.alpha, self.values
        if x < a[0]:
            y = v[0] + 0.0 * (x - a[0])
        elif x > a[-1]:
            y = v[-1] + 0.0 * (x - a[-1])
        else:
            i = min(max(bisect.bisect_right(a, x) - 1, 0), len(a) - 2)
            slope = (v[i + 1] - v[i]) / (a[i + 1] - a[i])
            y = v[i] + slope * (x - a[i])
        return np.float64(y)

    def derivative(self, alpha):
        """d/dalpha, per rad (the slope of the interval; 0 outside the table)."""
        slope = self._segment(alpha)[3]
        return slope if np.ndim(slope) else float(slope)

    # scaling by a number (used to non-dimensionalise, e.g. the JSBSim export): the same float
    # operations applied to every value
    def __mul__(self, c: float) -> "AlphaTable":
        return AlphaTable(self.alpha, tuple(x * c for x in self.values))

    __rmul__ = __mul__

    def __truediv__(self, c: float) -> "AlphaTable":
        return AlphaTable(self.alpha, tuple(x / c for x in self.values))

    def __neg__(self) -> "AlphaTable":
        return AlphaTable(self.alpha, tuple(-x for x in self.values))


#: Types a derivative may have: a number, or a function of the absolute angle of attack.
ALPHA_FUNCTIONS = (AlphaPoly, AlphaTable)


class _Absent:
    """A term known to be zero in a sum of the equations: ``c * x`` and ``x * c`` are ABSENT, and
    ``x + ABSENT``, ``ABSENT + x`` and ``x - ABSENT`` are ``x`` itself, with no arithmetic (numpy
    defers to it: ``__array_ufunc__ = None``). Any other use raises ``TypeError``.

    :meth:`Derivatives._terms_at` gives it for the derivatives of an alpha-dependent airplane that
    are the number 0, so that :func:`pss.core.model.appendix_a.rates5` skips their terms: x + 0 * y
    is x but for the sign of a zero x and for a non-finite y.
    """

    __slots__ = ()
    __array_ufunc__ = None

    def __mul__(self, other):
        return self

    __rmul__ = __mul__

    def __add__(self, other):
        return other

    __radd__ = __add__

    def __rsub__(self, other):
        return other

    def __repr__(self) -> str:
        return "ABSENT"

    def __reduce__(self):
        return "ABSENT"  # pickled as the module's one instance


#: The absent term (:class:`_Absent`).
ABSENT = _Absent()


@dataclass(frozen=True)
class Derivatives:
    """Dimensional stability and control derivatives; a derivative not given is 0.

    ``L_*``, ``M_*``, ``N_*`` are moment/inertia (1/s^2 per rad, or 1/s for rate derivatives);
    ``y_*`` and ``z_*`` are the force terms of the beta-dot and alpha-dot equations (1/s).

    Generalisation beyond the paper (zero by default, so the paper's equations are
    unchanged): the rate terms of the aerodynamic forces, dimensionless,
    ``y_p = Y_p/(m V)``, ``y_r = Y_r/(m V)`` (beta-dot gains y_p p + y_r r, (A5)) and
    ``z_q = Z_q/(m V)``, ``z_alphadot = Z_alphadot/(m V)`` (alpha-dot gains z_q q + z_alphadot
    alpha-dot, (A4); so alpha-dot (1 - z_alphadot) = (1 + z_q) q - p beta + ...), with the sign
    convention of y_beta and z_alpha (``z_alpha = Z_alpha/(m V)``, Z the body z force, positive
    down: z_q = -qbar S C_Lq (c/2V)/(m V)).
    """

    y_beta: float = 0.0
    y_da: float = 0.0
    y_dr: float = 0.0
    y_p: float = 0.0
    y_r: float = 0.0
    z_alpha: float = 0.0
    z_de: float = 0.0
    z_q: float = 0.0
    z_alphadot: float = 0.0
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

    @cached_property
    def is_linear(self) -> bool:
        """``True`` when every derivative is a number (no alpha dependence)."""
        return not any(isinstance(v, ALPHA_FUNCTIONS) for v in self.as_dict().values())

    @cached_property
    def alpha_dependent(self) -> tuple[str, ...]:
        """Names of the derivatives that are functions of alpha."""
        return tuple(k for k, v in self.as_dict().items() if isinstance(v, ALPHA_FUNCTIONS))

    @cached_property
    def _split(self) -> tuple:
        """How :meth:`at` evaluates the derivatives: (the numbers by name; the alpha-dependent
        derivatives that are neither a plain AlphaPoly nor a plain AlphaTable, as (name, function)
        pairs; the plain polynomials stacked: (names, their coefficients (m, L) high to low, padded
        with leading zeros to the longest, L, the (name, polynomial) pairs), or ``None``; and the
        plain tables grouped by their breakpoints, per group (names, anchor, base and slope
        stacked (2, m, n + 1), the breakpoints with the last one moved up by one ulp)).

        The stacked forms run the same IEEE operations as :meth:`AlphaPoly.__call__` and
        :meth:`AlphaTable.__call__` (a leading zero coefficient gives y = 0 * alpha + 0 = +0 and
        then y alpha + c = c exactly, as the first step 0 * alpha + c does; the moved last
        breakpoint makes one ``searchsorted`` give the interval that the table's clip/where picks,
        alpha[-1] itself in the last interval).
        """
        d = self.as_dict()
        numbers = {k: v for k, v in d.items() if not isinstance(v, ALPHA_FUNCTIONS)}
        others = tuple((k, v) for k, v in d.items()
                       if isinstance(v, ALPHA_FUNCTIONS) and type(v) not in (AlphaPoly, AlphaTable))
        polys = [(k, v) for k, v in d.items() if type(v) is AlphaPoly]  # a subclass keeps its own __call__
        stacked_polys = None
        if polys:
            L = max(len(v.coeffs) for _, v in polys)
            C = np.zeros((len(polys), L))
            for i, (_, v) in enumerate(polys):
                C[i, L - len(v.coeffs):] = v.coeffs[::-1]
            stacked_polys = (tuple(k for k, _ in polys), C, L, tuple(polys))
        groups = {}
        for k, v in d.items():
            if type(v) is AlphaTable:
                groups.setdefault(v.alpha, []).append((k, v))
        tables = []
        for tabs in groups.values():
            ext = [t._extended for _, t in tabs]
            a = ext[0][3]
            search = a.copy()
            search[-1] = np.nextafter(a[-1], np.inf)
            tables.append((tuple(k for k, _ in tabs), ext[0][0],
                           np.array([[e[1] for e in ext], [e[2] for e in ext]]), search))
        return numbers, others, stacked_polys, tuple(tables)

    def at(self, alpha) -> "Derivatives":
        """Every derivative evaluated at the absolute angle of attack ``alpha`` (rad, broadcasts).

        Parameters
        ----------
        alpha : float, complex or array
            Absolute angle of attack, rad (complex for complex-step derivatives).

        Returns
        -------
        Derivatives
            ``self`` for a linear airplane; else a new instance whose numbers are the same float
            objects and whose alpha-dependent derivatives are their values at ``alpha`` (arrays
            of alpha's shape, or numpy scalars for a 0-d array), bit-identical to calling each
            :class:`AlphaPoly` / :class:`AlphaTable` itself.
        """
        if self.is_linear:
            return self
        numbers, others, polys, tables = self._split
        # the fields set directly (every one of them, as __init__ would: the equations evaluate
        # this once per call, and the keyword __init__ of ~35 fields was most of its cost)
        out = object.__new__(Derivatives)
        dct = out.__dict__
        dct.update(numbers)
        if type(alpha) is float or type(alpha) is np.float64:
            # one real alpha (the integrators' case): each function's scalar path
            dct.update({k: f(alpha) for k, f in self._functions})
            return out
        if others:
            dct.update({k: f(alpha) for k, f in others})
        if polys is not None:
            names, C, L, funcs = polys
            if np.ndim(alpha) == 0:  # a numpy scalar: each polynomial itself (numpy's scalar arithmetic)
                dct.update({k: f(alpha) for k, f in funcs})
            else:
                # Horner of every polynomial at once, in AlphaPoly.__call__'s operations
                cols = C.T.reshape((L, len(names)) + (1,) * np.ndim(alpha))
                y = 0.0 * alpha + cols[0]
                for c in cols[1:]:
                    y = y * alpha + c
                dct.update(zip(names, y))
        if tables:
            x = np.real(alpha)
            for names, anchor, bs, search in tables:
                # AlphaTable.__call__ for every table of these breakpoints at once (the same operations)
                e = np.searchsorted(search, x, side="right")
                g = bs.take(e, axis=2)
                y = g[0] + g[1] * (alpha - anchor.take(e))
                dct.update(zip(names, y))
        return out

    def _terms_at(self, alpha) -> "Derivatives":
        """:meth:`at`, with every derivative that is the number 0 replaced by :data:`ABSENT` (the
        equations then skip its term). For the equations of an alpha-dependent airplane only: the
        result is not a set of numbers."""
        out = self.at(alpha)
        out.__dict__.update(self._absent)
        return out

    @cached_property
    def _absent(self) -> dict:
        return {k: ABSENT for k, v in self._split[0].items() if v == 0}

    @cached_property
    def _functions(self) -> tuple:
        """The (name, function) pairs of the alpha-dependent derivatives."""
        return tuple((k, v) for k, v in self.as_dict().items() if isinstance(v, ALPHA_FUNCTIONS))

    def slopes_at(self, alpha) -> "Derivatives":
        """d/dalpha of every derivative at ``alpha`` (rad): 0.0 for numbers."""
        return Derivatives(**{k: (v.derivative(alpha) if isinstance(v, ALPHA_FUNCTIONS) else 0.0)
                              for k, v in self.as_dict().items()})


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

    @property
    def is_linear(self) -> bool:
        """``True`` for linear aerodynamics (every derivative a number): the polynomial predictor
        (:mod:`pss.core.predictor`) applies; otherwise Appendix B (:mod:`pss.core.appendix_b.predictor`)."""
        return self.derivatives.is_linear

    def derivatives_at(self, dalpha) -> Derivatives:
        """The derivatives at alpha = alpha0 + dalpha (rad, broadcasts); itself if linear."""
        d = self.derivatives
        if d.is_linear:
            return d
        return d.at(self.alpha0 + dalpha)

    def linearised(self) -> "Airplane":
        """A copy with every alpha-dependent derivative frozen at its trim value (alpha = alpha0)."""
        if self.is_linear:
            return self
        d = self.derivatives.at(self.alpha0)
        return replace(self, derivatives=Derivatives(**{k: float(v) for k, v in d.as_dict().items()}))

    # Inertia ratios of Appendix A / Eq. (17), computed once per airplane (the equations read them
    # on every evaluation)
    @cached_property
    def Jx(self) -> float:
        return (self.Iz - self.Iy) / self.Ix

    @cached_property
    def Jy(self) -> float:
        return (self.Iz - self.Ix) / self.Iy

    @cached_property
    def Jz(self) -> float:
        return (self.Iy - self.Ix) / self.Iz

    @cached_property
    def cos_alpha0(self) -> np.float64:
        """``np.cos(alpha0)``, computed once (the kinematic term of (A5) reads it on every evaluation)."""
        return np.cos(self.alpha0)

    @cached_property
    def sin_alpha0(self) -> np.float64:
        """``np.sin(alpha0)``, computed once (the kinematic term of (A5))."""
        return np.sin(self.alpha0)

    @property
    def g_over_V(self) -> float:
        return G_FPS2 / self.speed_fps

    def hat(self, name: str) -> float:
        """Hatted moment derivative of Appendix A: ``L_* / Jx``, ``M_* / Jy``, ``N_* / Jz``.

        An alpha-dependent derivative has no single value: ``TypeError`` (the polynomial
        predictor needs linear aerodynamics; see :mod:`pss.core.appendix_b.predictor`).
        """
        value = getattr(self.derivatives, name)
        if isinstance(value, ALPHA_FUNCTIONS):
            raise TypeError(f"airplane {self.name!r}: derivative {name} depends on alpha, so the "
                            "linear-aerodynamics predictor (Eqs. 9-16) does not apply; use "
                            "pss.core.appendix_b.predictor (or Airplane.linearised() for trim values)")
        if name.startswith("L_"):
            return value / self.Jx
        if name.startswith("M_"):
            return value / self.Jy
        if name.startswith("N_"):
            return value / self.Jz
        raise KeyError(f"{name} is a force derivative and has no hat")

    def with_derivatives(self, **changes: float) -> "Airplane":
        """A copy with some derivatives replaced (used by calibration and tests)."""
        return replace(self, derivatives=replace(self.derivatives, **changes))

    @property
    def omega_theta(self) -> float:
        """Table 1's omega_theta, rad/s: omega_theta^2 = -(mhat_alpha - z_alpha mhat_q) (reading notes)."""
        if not self.is_linear:  # trim-point values (Appendix B airplanes)
            return self.linearised().omega_theta
        w2 = -(self.hat("M_alpha") - self.derivatives.z_alpha * self.hat("M_q"))
        return math.sqrt(w2) if w2 >= 0 else float("nan")

    @property
    def omega_psi(self) -> float:
        """Table 1's omega_psi, rad/s: omega_psi^2 = nhat_beta cos(alpha0) + y_beta nhat_r (reading notes)."""
        if not self.is_linear:  # trim-point values (Appendix B airplanes)
            return self.linearised().omega_psi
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
