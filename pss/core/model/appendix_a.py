"""The equations of motion of Appendix A, (A1)-(A7), and their gravity-free form.

Each equation is one function, written with the un-hatted derivatives of the airplane file
(``L_beta = J_x * lhat_beta``), which is (A1)-(A3) multiplied out. All functions broadcast:
every state or control argument may be a float or a numpy array, so the same code serves a
single time step, a batch of cases, or a grid of PSS solutions.

State and unit conventions: rates p, q, r in rad/s (principal body axes); ``dalpha`` is
alpha - alpha0 and ``beta`` is sideslip, both rad; ``phi``, ``theta`` Euler angles, rad;
controls ``da``, ``de``, ``dr`` rad, measured from trim. ``de > 0`` is pitch-down (trailing edge
down). ``da > 0`` is the aileron deflection that gives a positive rolling moment (``L_da > 0``)
for every built-in airplane.

Aerodynamics nonlinear in alpha (Appendix B). Where the airplane has alpha-dependent
derivatives (:class:`~pss.core.model.airplane.AlphaPoly`, :class:`~pss.core.model.airplane.AlphaTable`),
every equation takes its derivatives at the current alpha = alpha0 + dalpha through
:func:`derivatives_at`; so (B1)-(B5) read, in the file's un-hatted derivatives,

- (B5) rolling:  l(alpha, da, dr) = L_da(alpha) da + L_dr(alpha) dr, and the l_beta, l_p, l_r (and L_q)
  terms with L_beta(alpha) etc.;
- (B2) pitching: m(alpha, de) = M_alpha(alpha) dalpha + M_de(alpha) de, m_q = M_q(alpha)
  (M_alphadot(alpha) multiplies alpha-dot, zero at a PSS);
- (B1) yawing:   n(alpha, da, dr) = N_da(alpha) da + N_dr(alpha) dr, with N_beta(alpha), N_p(alpha), ...;
- (B3) z(alpha, de) = z_alpha(alpha) dalpha + z_de(alpha) de;
- (B4) y(alpha, da, dr) = y_da(alpha) da + y_dr(alpha) dr, y_beta(alpha).

Force rate terms beyond the paper (zero by default, dimensionless, any of them may be a
function of alpha like the others): z_q q and z_alphadot alpha-dot in (A4), y_p p and y_r r in
(A5); see :func:`alpha_dot` and :func:`beta_dot`. They are added after the paper's terms, so with
zero values every equation is bit-for-bit the paper's.

All aerodynamic terms vanish at dalpha = 0 with zero inputs, so trim stays an equilibrium. The
kinematic terms keep the (A5) form -r cos alpha0 + p (sin alpha0 + dalpha), not (B4)'s
-r cos alpha + p sin alpha, so that constant derivatives give exactly the Appendix A model.
Every argument may be complex (complex-step derivatives in :mod:`pss.core.appendix_b.predictor`).

Speed without a change of arithmetic. A linear airplane runs every term of every equation, always
(the paper's airplanes give bit-identical results). For an alpha-dependent airplane,
:func:`rates5` (the Appendix-B predictor's one evaluation of (B1)-(B5)) skips the terms known to
be zero, a derivative that is the number 0 or a control that is 0 (:data:`~pss.core.model.airplane.ABSENT`),
instead of adding 0 * x: the same values but for the sign of a zero.

References: Schy & Hannah (1977), Appendices A and B; reading notes in ``shared/reference``.
"""

from __future__ import annotations

import numpy as np

from .airplane import ABSENT, Airplane

#: Order of the seven states of the Appendix A integrator.
STATE7 = ("p", "q", "r", "dalpha", "beta", "phi", "theta")
#: Order of the five gravity-free (PSS) states, as used for the residual.
STATE5 = ("p", "q", "r", "dalpha", "beta")


def derivatives_at(ap: Airplane, dalpha):
    """The airplane's derivatives at alpha = alpha0 + dalpha (rad): (B1)-(B5)'s coefficient functions.

    For a linear airplane this is ``ap.derivatives`` itself (no arithmetic), so the equations
    are bit-identical to the constant-derivative ones. An alpha-dependent airplane needs
    ``dalpha``; the functions below pass it.
    """
    if dalpha is None and not ap.is_linear:
        raise TypeError(f"airplane {ap.name!r} has alpha-dependent derivatives "
                        f"({', '.join(ap.derivatives.alpha_dependent)}): pass dalpha")
    return ap.derivatives_at(dalpha)


def gravity_alpha(ap: Airplane, phi, theta):
    """Weight term of (A4): (g/V)(cos theta cos phi - cos theta0)."""
    return ap.g_over_V * (np.cos(theta) * np.cos(phi) - np.cos(ap.theta0))


def gravity_beta(ap: Airplane, phi, theta):
    """Weight term of (A5): (g/V) cos theta sin phi."""
    return ap.g_over_V * np.cos(theta) * np.sin(phi)


def p_dot(ap: Airplane, p, q, r, beta, da, dr, qr: float = 1.0, dalpha=None, d=None):
    """(A1) p-dot = Jx(-qr + lhat_beta beta + lhat_p p + lhat_r r + lhat_da da + lhat_dr dr), plus L_q q.

    ``qr`` multiplies the inertia-coupling term; 0 gives the truncated roll equation of Eq. (16).
    ``dalpha`` (rad) is needed only for alpha-dependent derivatives ((B5)).
    """
    d = derivatives_at(ap, dalpha) if d is None else d
    return (-qr * ap.Jx * q * r + d.L_beta * beta + d.L_p * p + d.L_q * q + d.L_r * r
            + d.L_da * da + d.L_dr * dr)


def alpha_dot(ap: Airplane, p, q, beta, dalpha, de, gravity=0.0, d=None):
    """(A4) alpha-dot = q - p beta + z_alpha dalpha + z_de de + (g/V)(cos theta cos phi - cos theta0),
    generalised with the lift due to pitch rate and to alpha-dot (zero by default):

        alpha-dot = q - p beta + z_alpha dalpha + z_de de + z_q q + z_alphadot alpha-dot + gravity,

    i.e. alpha-dot (1 - z_alphadot) = (1 + z_q) q - p beta + z_alpha dalpha + z_de de + gravity,
    with z_q = Z_q/(m V) and z_alphadot = Z_alphadot/(m V) (dimensionless, signs as z_alpha =
    Z_alpha/(m V): the force Z along the body z axis enters alpha-dot as Z/(m V)).

    ``gravity`` is the weight term (:func:`gravity_alpha`), or 0 for the gravity-free model.
    The new terms are added last and the quotient is by 1 - 0 = 1 exactly when they are zero,
    so the paper's airplanes give bit-identical results.
    """
    d = derivatives_at(ap, dalpha) if d is None else d
    return (q - p * beta + d.z_alpha * dalpha + d.z_de * de + gravity + d.z_q * q) / (1.0 - d.z_alphadot)


def q_dot(ap: Airplane, p, q, r, dalpha, alphadot, de, d=None):
    """(A2) q-dot = Jy(pr + mhat_alpha dalpha + mhat_alphadot alphadot + mhat_q q + mhat_de de).

    ``alphadot`` is (A4) evaluated at the same state (:func:`alpha_dot`, with its z_q and
    z_alphadot terms), so M_alphadot is honoured exactly.
    """
    d = derivatives_at(ap, dalpha) if d is None else d
    return (ap.Jy * p * r + d.M_alpha * dalpha + d.M_alphadot * alphadot + d.M_q * q
            + d.M_de * de)


def r_dot(ap: Airplane, p, q, r, beta, da, dr, dalpha=None, d=None):
    """(A3) r-dot = Jz(-pq + nhat_beta beta + nhat_p p + nhat_r r + nhat_da da + nhat_dr dr), plus N_q q.

    ``dalpha`` (rad) is needed only for alpha-dependent derivatives ((B1)).
    """
    d = derivatives_at(ap, dalpha) if d is None else d
    return (-ap.Jz * p * q + d.N_beta * beta + d.N_p * p + d.N_q * q + d.N_r * r
            + d.N_da * da + d.N_dr * dr)


def beta_dot(ap: Airplane, p, r, beta, dalpha, da, dr, gravity=0.0, d=None):
    """(A5) beta-dot = -r cos alpha0 + p(sin alpha0 + dalpha) + y_beta beta + y_da da + y_dr dr + (g/V) cos theta sin phi,
    generalised with the side force due to roll and yaw rate (zero by default):
    + y_p p + y_r r, with y_p = Y_p/(m V), y_r = Y_r/(m V) (dimensionless, signs as y_beta =
    Y_beta/(m V): the side force Y enters beta-dot as Y/(m V)). Added last, so zero terms leave the
    paper's arithmetic bit-identical.
    """
    d = derivatives_at(ap, dalpha) if d is None else d
    return (-r * ap.cos_alpha0 + p * (ap.sin_alpha0 + dalpha) + d.y_beta * beta
            + d.y_da * da + d.y_dr * dr + gravity + d.y_p * p + d.y_r * r)


def phi_dot(p, q, r, phi, theta):
    """(A6) phi-dot = p + q tan theta sin phi + r tan theta cos phi."""
    return p + np.tan(theta) * (q * np.sin(phi) + r * np.cos(phi))


def theta_dot(q, r, phi):
    """(A7) theta-dot = q cos phi - r sin phi."""
    return q * np.cos(phi) - r * np.sin(phi)


def _term(x):
    """A control that is the number 0 as an absent term (:data:`ABSENT`), else itself."""
    return ABSENT if isinstance(x, (float, int)) and x == 0 else x


def rates5(ap: Airplane, p, q, r, dalpha, beta, da, de, dr, qr: float = 1.0):
    """Gravity-free rotational equations (A1)-(A5): (p-dot, q-dot, r-dot, dalpha-dot, beta-dot).

    Their zeros are the pseudosteady states. ``qr=0`` drops the -Jx q r term (fifth-degree PSS).
    The derivatives at alpha are evaluated once and passed to each equation (``d``).

    A linear airplane runs every term of every equation: the paper's arithmetic, bit for bit. For an
    alpha-dependent airplane the terms known to be zero (a derivative that is the number 0, a
    control ``da``, ``de`` or ``dr`` that is the number 0, the gravity terms) are skipped rather
    than added as 0 * x (:data:`pss.core.model.airplane.ABSENT`): the same values but for the sign
    of a zero and for non-finite states, with fewer array operations.

    Parameters
    ----------
    ap : Airplane
    p, q, r, dalpha, beta : float, complex or array
        State (rad/s, rad), broadcasting together.
    da, de, dr : float or array
        Controls, rad.
    qr : float
        Factor of the -Jx q r term of (A1).

    Returns
    -------
    tuple of 5
        (p-dot, q-dot, r-dot, dalpha-dot, beta-dot), rad/s^2 and rad/s, of the broadcast shape.
    """
    if ap.is_linear:
        d, g = ap.derivatives, 0.0
    else:
        d, g = ap.derivatives._terms_at(ap.alpha0 + dalpha), ABSENT
        da, de, dr = _term(da), _term(de), _term(dr)
    ad = alpha_dot(ap, p, q, beta, dalpha, de, g, d=d)
    return (
        p_dot(ap, p, q, r, beta, da, dr, qr, dalpha, d=d),
        q_dot(ap, p, q, r, dalpha, ad, de, d=d),
        r_dot(ap, p, q, r, beta, da, dr, dalpha, d=d),
        ad,
        beta_dot(ap, p, r, beta, dalpha, da, dr, g, d=d),
    )


def rhs7(ap: Airplane, x, da, de, dr, gravity: bool = True):
    """Right-hand side of (A1)-(A7) for the state ``x = (p, q, r, dalpha, beta, phi, theta)``.

    ``x`` has shape (7, ...) and the result has the same shape. With ``gravity=False`` the g/V
    terms of (A4) and (A5) are dropped (the gravity-free variant); phi and theta are still
    integrated so that bank angle can be reported.
    """
    p, q, r, dalpha, beta, phi, theta = x
    ga = gravity_alpha(ap, phi, theta) if gravity else 0.0
    gb = gravity_beta(ap, phi, theta) if gravity else 0.0
    d = derivatives_at(ap, dalpha)
    ad = alpha_dot(ap, p, q, beta, dalpha, de, ga, d=d)
    return np.array([
        p_dot(ap, p, q, r, beta, da, dr, 1.0, dalpha, d=d),
        q_dot(ap, p, q, r, dalpha, ad, de, d=d),
        r_dot(ap, p, q, r, beta, da, dr, dalpha, d=d),
        ad,
        beta_dot(ap, p, r, beta, dalpha, da, dr, gb, d=d),
        phi_dot(p, q, r, phi, theta),
        theta_dot(q, r, phi),
    ])


def residual_scale5(ap: Airplane, p, q, r, dalpha, beta, da, de, dr, qr: float = 1.0):
    """Sum of the absolute values of the terms of each of the five PSS equations.

    Dividing :func:`rates5` by this gives a residual that is scale-free (used to check solutions).
    """
    d = derivatives_at(ap, dalpha)
    a = np.abs
    sp = (a(qr * ap.Jx * q * r) + a(d.L_beta * beta) + a(d.L_p * p) + a(d.L_q * q)
          + a(d.L_r * r) + a(d.L_da * da) + a(d.L_dr * dr))
    # (A4): the terms of the numerator of alpha-dot, divided by |1 - z_alphadot| as alpha-dot is
    sa = (a(q) + a(p * beta) + a(d.z_alpha * dalpha) + a(d.z_de * de) + a(d.z_q * q)) / a(1.0 - d.z_alphadot)
    sq = (a(ap.Jy * p * r) + a(d.M_alpha * dalpha) + a(d.M_alphadot) * sa + a(d.M_q * q)
          + a(d.M_de * de))
    sr = (a(ap.Jz * p * q) + a(d.N_beta * beta) + a(d.N_p * p) + a(d.N_q * q) + a(d.N_r * r)
          + a(d.N_da * da) + a(d.N_dr * dr))
    sb = (a(r * ap.cos_alpha0) + a(p * (ap.sin_alpha0 + dalpha)) + a(d.y_beta * beta)
          + a(d.y_da * da) + a(d.y_dr * dr) + a(d.y_p * p) + a(d.y_r * r))
    tiny = 1e-300
    return (sp + tiny, sq + tiny, sr + tiny, sa + tiny, sb + tiny)
