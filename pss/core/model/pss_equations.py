"""The pseudosteady-state (PSS) equations of Schy & Hannah (1977), Eqs. (1)-(17).

With the time derivatives of (A1)-(A5) set to zero and gravity dropped, four of the five
equations are linear in x = (q, r, beta, dalpha):  (p I - M) x = c + p b   (Eq. 5).
Cramer's rule gives x_i = N_i(p) / Q(p)  (Eq. 10), with Q = det(p I - M)  (Eq. 11), and the rolling
equation becomes the fifth-degree V(p)  (Eq. 16) or, with the q r term, the ninth-degree N(p)  (Eq. 15).

Generalisation beyond the paper: the cross derivatives N_q and L_q of the airplane file enter M and
the rolling equation, so M is general rather than sparse and Q has odd powers of p. The force rate
terms beyond the paper (zero by default) enter too: z_q in the alpha-dot row of M (1 + z_q), y_r in the
beta-dot row (cos alpha0 - y_r) and y_p in b (-sin alpha0 - y_p); z_alphadot multiplies alpha-dot,
which is zero at a PSS, so it changes only the Jacobian.

Everything is exact polynomial arithmetic (numpy.polynomial), never a fit. Because the equations
are linear in the controls, every numerator is stored as a sum over *sources*: the roll-rate term
(``p b``) and one term per control. Then for fixed (de, dr), V is affine in da and N is quadratic
in da, which the predictor uses to trace every branch explicitly.

Polynomial coefficient arrays are low-to-high (numpy.polynomial convention).
"""

from __future__ import annotations

import functools
import itertools
import math

import numpy as np
from numpy.polynomial import polynomial as npoly

from .airplane import Airplane

#: Sources of the right-hand side c + p b: the roll-rate vector b (times p), then each control.
SOURCES = ("p", "da", "de", "dr")
#: Order of the unknowns x of Eq. (5).
X_NAMES = ("q", "r", "beta", "dalpha")


def system_matrix(ap: Airplane) -> np.ndarray:
    """Eq. (6): the 4x4 matrix M, generalised with nhat_q in M[0, 0] (zero in the paper), and with
    the force rate terms: 1 + z_q in M[2, 0] ((A4) at a PSS: p beta = (1 + z_q) q +
    z_alpha dalpha + z_de de) and cos alpha0 - y_r in M[3, 1] ((A5): p dalpha = (cos alpha0 - y_r) r
    - y_beta beta - (sin alpha0 + y_p) p - y_c). Both are the paper's entries when zero.

    Parameters
    ----------
    ap : Airplane
        The airplane.

    Returns
    -------
    numpy.ndarray
        M, 4 x 4, unknowns ordered (q, r, beta, dalpha).
    """
    d = ap.derivatives
    return np.array([
        [ap.hat("N_q"), ap.hat("N_r"), ap.hat("N_beta"), 0.0],
        [-ap.hat("M_q"), 0.0, 0.0, -ap.hat("M_alpha")],
        [1.0 + d.z_q, 0.0, 0.0, d.z_alpha],
        [0.0, math.cos(ap.alpha0) - d.y_r, -d.y_beta, 0.0],
    ])


def control_matrix(ap: Airplane) -> np.ndarray:
    """Eq. (7) as a matrix: c = C @ (da, de, dr), with c = (nhat_c, -mhat_c, z_c, -y_c).

    Parameters
    ----------
    ap : Airplane
        The airplane.

    Returns
    -------
    numpy.ndarray
        C, 4 x 3, per rad of (da, de, dr).
    """
    d = ap.derivatives
    return np.array([
        [ap.hat("N_da"), 0.0, ap.hat("N_dr")],
        [0.0, -ap.hat("M_de"), 0.0],
        [0.0, d.z_de, 0.0],
        [-d.y_da, 0.0, -d.y_dr],
    ])


def control_vector(ap: Airplane, da: float, de: float, dr: float) -> np.ndarray:
    """Eq. (7): c = (nhat_c, -mhat_c, z_c, -y_c).

    Parameters
    ----------
    ap : Airplane
        The airplane.
    da, de, dr : float
        The controls, rad.

    Returns
    -------
    numpy.ndarray
        c, shape (4,).
    """
    return control_matrix(ap) @ np.array([da, de, dr])


def roll_rate_vector(ap: Airplane) -> np.ndarray:
    """Eq. (8): b = (nhat_p, 0, 0, -sin alpha0), generalised with the side force due to roll rate
    b[3] = -sin alpha0 - y_p ((A5); the paper's entry when y_p = 0).

    Parameters
    ----------
    ap : Airplane
        The airplane.

    Returns
    -------
    numpy.ndarray
        b, shape (4,).
    """
    return np.array([ap.hat("N_p"), 0.0, 0.0, -math.sin(ap.alpha0) - ap.derivatives.y_p])


def pss_state(ap: Airplane, p, da, de, dr) -> np.ndarray:
    """Eq. (9): x(p) = (p I - M)^-1 (c + p b), solved as a linear system for each p.

    Parameters
    ----------
    ap : Airplane
        The airplane.
    p : float or array
        Roll rate, rad/s.
    da, de, dr : float or array
        The controls, rad; all four broadcast.

    Returns
    -------
    numpy.ndarray
        x, shape (..., 4), ordered (q, r, beta, dalpha) (rad/s, rad); for arrays NaN where p is an
        eigenvalue of M (a root of Q), where a single p raises numpy.linalg.LinAlgError.
    """
    p, da, de, dr = (np.asarray(v, dtype=float) for v in (p, da, de, dr))
    shape = np.broadcast_shapes(p.shape, da.shape, de.shape, dr.shape)
    if p.shape != shape:
        p = np.broadcast_to(p, shape)
    u = np.empty(shape + (3,))  # the controls (da, de, dr) stacked, broadcast by assignment
    u[..., 0], u[..., 1], u[..., 2] = da, de, dr
    P = polynomials(ap)  # M, C and b of the airplane, built once (the same values)
    A = p[..., None, None] * _EYE4 - P.M
    rhs = (u @ P.C.T) + p[..., None] * P.b
    try:
        return np.linalg.solve(A, rhs[..., None])[..., 0]
    except np.linalg.LinAlgError:
        if p.ndim == 0:
            raise
    # some p is an exact eigenvalue of M (a root of Q): x is undefined there, NaN
    out = np.full(p.shape + (4,), np.nan)
    for idx in np.ndindex(p.shape):
        try:
            out[idx] = np.linalg.solve(A[idx], rhs[idx])
        except np.linalg.LinAlgError:
            pass
    return out


_EYE4 = np.eye(4)


# --- exact polynomial arithmetic --------------------------------------------------------------
def _pmul(a, b):
    # np.convolve is what numpy.polynomial.polymul computes (without its trailing-zero trim and
    # argument checks, a third of the predictor's set-up time); every result is _trim-med later
    return np.convolve(a, b)


def _add2(a, b):
    """a + b for coefficient arrays of any lengths (numpy.polynomial.polyadd's arithmetic)."""
    if len(a) < len(b):
        a, b = b, a
    out = np.array(a, dtype=float)
    out[: len(b)] += b
    return out


def _padd(*terms):
    out = np.zeros(1)
    for t in terms:
        out = _add2(out, t)
    return out


def _pdet(mat: list[list[np.ndarray]], memo: dict | None = None) -> np.ndarray:
    """Determinant of a small matrix of polynomials by Laplace expansion (exact arithmetic).

    ``memo`` (optional, one per set of entry arrays that stay alive while it is used) keeps each
    minor by the identities of its entries: Cramer's rule for the 16 numerators of Eq. (10)
    shares most minors with Q's, and a minor computed once is bit for bit the one computed again.
    """
    n = len(mat)
    if n == 1:
        return mat[0][0]
    key = None
    if memo is not None:
        key = tuple(map(id, itertools.chain.from_iterable(mat)))
        hit = memo.get(key)
        if hit is not None:
            return hit
    total = np.zeros(1)
    for j in range(n):
        if not mat[0][j].any():
            continue
        if n == 2:  # the 1x1 minor is the other row's other entry
            sub = mat[1][1 - j]
        else:
            sub = _pdet([row[:j] + row[j + 1:] for row in mat[1:]], memo)
        term = _pmul(mat[0][j], sub)
        total = _add2(total, term if j % 2 == 0 else -term)
    if key is not None:
        memo[key] = total
    return total


def _trim(c: np.ndarray, size: int) -> np.ndarray:
    out = np.zeros(size)
    c = np.atleast_1d(c)
    out[: min(size, len(c))] = c[:size]
    return out


class Polynomials:
    """All polynomials of Eqs. (10)-(16) for one airplane, split by source.

    Attributes
    ----------
    Q : (5,) coefficients of Q(p) = det(p I - M), Eq. (11).
    numer : (4 sources, 4 unknowns, 5) coefficients: N_i(p) = sum_k u_k numer[k, i], with
        u = (1, da, de, dr); source 0 carries the p b term. Eq. (10).
    V : (4 sources, 6) coefficients: V(p) = sum_k u_k V[k], Eq. (16).
    N_lin : (4 sources, 10) and N_quad : (4, 4, 10): N(p) = sum_k u_k N_lin[k]
        - sum_kl u_k u_l N_quad[k, l], Eq. (15) (N_quad is the q r term f2, Eq. 14).
    """

    def __init__(self, ap: Airplane):
        M = system_matrix(ap)
        self.M = M  # Eq. (6), kept for pss_state (Eq. 9)
        # p I - M as a matrix of polynomials in p
        pim = [[np.array([-M[i, j], 1.0 if i == j else 0.0]) for j in range(4)] for i in range(4)]
        memo: dict = {}  # minors shared by Q and the numerators (entries alive until __init__ ends)
        self.Q = _trim(_pdet(pim, memo), 5)  # Eq. (11)
        # Right-hand-side columns per source: p b (degree 1), then the control columns (degree 0).
        b = roll_rate_vector(ap)
        C = control_matrix(ap)
        self.b, self.C = b, C  # Eqs. (8), (7)
        rhs = [[np.array([0.0, b[i]]) for i in range(4)]]
        rhs += [[np.array([C[i, k]]) for i in range(4)] for k in range(3)]
        numer = np.zeros((4, 4, 5))
        for k in range(4):
            for i in range(4):  # Cramer's rule: replace column i by the right-hand side, Eq. (10)
                m = [[rhs[k][r] if j == i else pim[r][j] for j in range(4)] for r in range(4)]
                numer[k, i] = _trim(_pdet(m, memo), 5)
        self.numer = numer
        lh = {n: ap.hat(n) for n in ("L_beta", "L_p", "L_q", "L_r", "L_da", "L_dr")}
        iq, ir, ib = X_NAMES.index("q"), X_NAMES.index("r"), X_NAMES.index("beta")
        # f1 / Q = lhat_beta beta + lhat_r r + lhat_q q, per source  (Eq. 13)
        f1 = lh["L_beta"] * numer[:, ib] + lh["L_r"] * numer[:, ir] + lh["L_q"] * numer[:, iq]
        # (lhat_c + lhat_p p) per source
        lin = [np.array([0.0, lh["L_p"]]), np.array([lh["L_da"]]), np.zeros(1), np.array([lh["L_dr"]])]
        self.V = np.array([_trim(_padd(_pmul(lin[k], self.Q), f1[k]), 6) for k in range(4)])  # Eq. (16)
        Q2 = _pmul(self.Q, self.Q)
        self.N_lin = np.array([_trim(_padd(_pmul(lin[k], Q2), _pmul(f1[k], self.Q)), 10)
                               for k in range(4)])
        self.N_quad = np.array([[_trim(_pmul(numer[k, iq], numer[m, ir]), 10) for m in range(4)]
                                for k in range(4)])  # f2 = q r Q^2 (Eq. 14), per pair of sources

    # -- the polynomials at given controls -----------------------------------------------------
    @staticmethod
    def _u(da, de, dr):
        return np.array([1.0, da, de, dr])

    def V5(self, da: float, de: float, dr: float) -> np.ndarray:
        """Eq. (16) coefficients at the controls (rad)."""
        return self._u(da, de, dr) @ self.V

    def N9(self, da: float, de: float, dr: float, qr: float = 1.0) -> np.ndarray:
        """Eq. (15) coefficients at the controls (rad); ``qr`` scales the q r term (1 = the paper's).

        With ``qr = 0`` this is exactly Q(p) V(p), so the ninth-degree roots are the fifth-degree
        roots plus the roots of Q; as qr grows they move continuously from there.
        """
        u = self._u(da, de, dr)
        return u @ self.N_lin - qr * np.einsum("k,l,klc->c", u, u, self.N_quad)

    def V5_affine(self, de: float, dr: float) -> tuple[np.ndarray, np.ndarray]:
        """V = A(p) + da B(p) for fixed (de, dr): returns (A, B)."""
        A = self.V[0] + de * self.V[2] + dr * self.V[3]
        return A, self.V[1].copy()

    def N9_quadratic(self, de: float, dr: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """N = N0(p) + da N1(p) + da^2 N2(p) for fixed (de, dr): returns (N0, N1, N2)."""
        w = np.array([1.0, 0.0, de, dr])  # source weights without da
        e = np.array([0.0, 1.0, 0.0, 0.0])
        quad = self.N_quad + np.swapaxes(self.N_quad, 0, 1)  # symmetrised
        N0 = w @ self.N_lin - 0.5 * np.einsum("k,l,klc->c", w, w, quad)
        N1 = e @ self.N_lin - np.einsum("k,l,klc->c", w, e, quad)
        N2 = -0.5 * np.einsum("k,l,klc->c", e, e, quad)
        return N0, N1, N2


@functools.lru_cache(maxsize=256)
def polynomials(ap: Airplane) -> Polynomials:
    """The cached :class:`Polynomials` of an airplane (airplanes are frozen, hence hashable).

    Parameters
    ----------
    ap : Airplane
        The airplane.

    Returns
    -------
    Polynomials
        Its polynomials of Eqs. (10)-(16).
    """
    return Polynomials(ap)


def Q_eq11(ap: Airplane) -> np.ndarray:
    """Eq. (11) exactly as printed (valid when nhat_q = 0).

    Parameters
    ----------
    ap : Airplane
        The airplane.

    Returns
    -------
    numpy.ndarray
        The coefficients of Q, low to high, shape (5,).
    """
    mh_a, mh_q = ap.hat("M_alpha"), ap.hat("M_q")
    nh_b, nh_r = ap.hat("N_beta"), ap.hat("N_r")
    za, yb, ca = ap.derivatives.z_alpha, ap.derivatives.y_beta, math.cos(ap.alpha0)
    c2 = mh_a * ca - nh_b + za * yb + mh_q * nh_r
    c0 = -(mh_a - za * mh_q) * (nh_b * ca + yb * nh_r)
    return np.array([c0, 0.0, c2, 0.0, 1.0])


def phillips_critical_rates(ap: Airplane) -> np.ndarray:
    """Phillips' critical roll rates: the positive real roots of Q (Eq. 11).

    Parameters
    ----------
    ap : Airplane
        The airplane.

    Returns
    -------
    numpy.ndarray
        The rates, rad/s, ascending (empty if Q has no positive real root).
    """
    roots = npoly.polyroots(polynomials(ap).Q)
    real = roots[np.abs(roots.imag) <= 1e-9 * np.maximum(1.0, np.abs(roots))].real
    return np.sort(real[real > 0])


def classical_critical_aileron(ap: Airplane, p_crit: float | None = None) -> float:
    """Classical critical-aileron estimate, rad: p_crit / (p/da), with p/da = -L_da/L_p.

    This is the single-degree-of-freedom roll response (p/da = (2V/b)(C_l_da / C_l_p) in coefficient
    form) reaching Phillips' lowest critical roll rate; the paper's text uses p_crit = omega_psi.

    Parameters
    ----------
    ap : Airplane
        The airplane.
    p_crit : float, optional
        The critical roll rate, rad/s (default: the lowest of :func:`phillips_critical_rates`).

    Returns
    -------
    float
        The aileron, rad (NaN when there is no critical rate).
    """
    d = ap.derivatives
    if p_crit is None:
        rates = phillips_critical_rates(ap)
        p_crit = float(rates[0]) if len(rates) else float("nan")
    return p_crit / abs(d.L_da / d.L_p)


def roll_residual(ap: Airplane, p, x, da, dr, qr: float = 1.0):
    """Eq. (12) before division: lhat_beta beta + lhat_r r + lhat_q q + lhat_p p - qr q r + lhat_c.

    Parameters
    ----------
    ap : Airplane
        The airplane.
    p : float or array
        Roll rate, rad/s.
    x : numpy.ndarray
        The state (..., 4) of :func:`pss_state`, ordered (q, r, beta, dalpha).
    da, dr : float or array
        Aileron and rudder, rad.
    qr : float, optional
        Factor of the q r term (1: the paper's).

    Returns
    -------
    float or numpy.ndarray
        The residual of the rolling equation in the hatted derivatives' units (zero at a PSS).
    """
    q, r, beta = x[..., 0], x[..., 1], x[..., 2]
    return (ap.hat("L_beta") * beta + ap.hat("L_r") * r + ap.hat("L_q") * q + ap.hat("L_p") * p
            - qr * q * r + ap.hat("L_da") * da + ap.hat("L_dr") * dr)


def jacobian_eq17(ap: Airplane, p, q, r, dalpha, beta) -> np.ndarray:
    """Eq. (17) as printed: the 5x5 stability matrix, states ordered (beta, alpha, p, q, r).

    Uses sin(alpha-bar) and -cos(alpha-bar) in the beta row and m_alphadot = 0, as the paper does;
    see :func:`jacobian_exact` for the exact Jacobian.

    Parameters
    ----------
    ap : Airplane
        The airplane.
    p, q, r, dalpha, beta : float or array
        The state, rad/s and rad; arrays broadcast.

    Returns
    -------
    numpy.ndarray
        Shape (..., 5, 5).
    """
    d = ap.derivatives
    p, q, r, dalpha, beta = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (p, q, r, dalpha, beta)))
    abar = ap.alpha0 + dalpha
    A = np.zeros(p.shape + (5, 5))
    A[..., 0, 0], A[..., 0, 1], A[..., 0, 2], A[..., 0, 4] = d.y_beta, p, np.sin(abar), -np.cos(abar)
    A[..., 1, 0], A[..., 1, 1], A[..., 1, 2], A[..., 1, 3] = -p, d.z_alpha, -beta, 1.0
    A[..., 2, 0], A[..., 2, 2], A[..., 2, 3], A[..., 2, 4] = d.L_beta, d.L_p, -ap.Jx * r, d.L_r - ap.Jx * q
    A[..., 3, 1], A[..., 3, 2], A[..., 3, 3], A[..., 3, 4] = d.M_alpha, ap.Jy * r, d.M_q, ap.Jy * p
    A[..., 4, 0], A[..., 4, 2], A[..., 4, 3], A[..., 4, 4] = d.N_beta, d.N_p - ap.Jz * q, -ap.Jz * p, d.N_r
    return A


def jacobian_coefficients(ap: Airplane, number=float) -> dict:
    """The airplane's constants that enter the exact Jacobian of (A1)-(A5), in a number type.

    Parameters
    ----------
    ap : Airplane
        The airplane (linear aerodynamics: every derivative a constant).
    number : callable, optional
        Converts a binary64 value into the number type of the Jacobian: ``float`` (the default) for
        floats and numpy arrays, or ``flint.arb`` for ball arithmetic. The factor ``k`` of (A4) is
        computed in that type, so a ball encloses 1 / (1 - z_alphadot) exactly.

    Returns
    -------
    dict
        The derivatives by name (``y_beta``, ``z_alpha``, ``L_beta``, ... ``M_ad`` for M_alphadot),
        the inertia factors ``Jx``, ``Jy``, ``Jz``, ``sa`` = sin(alpha0), ``ca`` = cos(alpha0) and
        ``k`` = 1 / (1 - z_alphadot).
    """
    d = ap.derivatives
    c = {name: number(float(v)) for name, v in dict(
        y_beta=d.y_beta, z_alpha=d.z_alpha, L_beta=d.L_beta, L_p=d.L_p, L_q=d.L_q, L_r=d.L_r,
        M_alpha=d.M_alpha, M_q=d.M_q, M_ad=d.M_alphadot, N_beta=d.N_beta, N_p=d.N_p, N_q=d.N_q,
        N_r=d.N_r, Jx=ap.Jx, Jy=ap.Jy, Jz=ap.Jz, sa=np.sin(ap.alpha0), ca=np.cos(ap.alpha0),
        y_p=d.y_p, y_r=d.y_r, z_q=d.z_q, z_ad=d.z_alphadot).items()}
    # (A4): alpha-dot (1 - z_alphadot) = (1 + z_q) q - p beta + ...; exactly 1.0 when z_alphadot = 0
    c["k"] = number(1.0) / (number(1.0) - c["z_ad"])
    return c


def jacobian_entries(c: dict, p, q, r, dalpha, beta, qr=1.0, zero=0.0) -> list[list]:
    """The exact Jacobian of the gravity-free (A1)-(A5) as a 5x5 nested list, in any number type.

    The one statement of the Jacobian's entries: floats and numpy arrays (the predictor's
    stability, Hopf points and grids), or arb balls and their forward derivatives (the certificate).
    States ordered (beta, alpha, p, q, r) as Eq. (17). Honours L_q, N_q, M_alphadot (the alpha-dot
    of (A4) substituted into (A2)), z_q and z_alphadot ((A4)) and y_p, y_r ((A5)).

    Parameters
    ----------
    c : dict
        The constants of :func:`jacobian_coefficients`, in the number type. Values may also be
        arrays, one per point: with the derivatives evaluated at each point's alpha these are the
        frozen-coefficient entries, to which a model whose derivatives depend on alpha adds the
        alpha-derivative terms in the alpha column.
    p, q, r, dalpha, beta : number or array
        The state (rad, rad/s) at which the Jacobian is taken, in the same number type.
    qr : number, array or None, optional
        Factor of the q r term of (A1): 1 for the paper's model (degree 9), 0 for the model whose
        equilibria are the fifth-degree solutions; ``None`` omits the term (no arithmetic on it).
    zero : object, optional
        What a structural zero is: ``0.0`` for floats, ``None`` for the ball arithmetic (skipped
        by the certificate's characteristic polynomial, :mod:`pss.core.certify.stability_balls`).

    Returns
    -------
    list of list
        The 25 entries, rows (beta-dot, alpha-dot, p-dot, q-dot, r-dot).
    """
    mad, k = c["M_ad"], c["k"]
    # (A4) alpha-dot: d/d(beta, alpha, p, q, r) of ((1 + z_q) q - p beta + z_alpha dalpha + ...) k
    ad = [-p * k, c["z_alpha"] * k, -beta * k, (1.0 + c["z_q"]) * k, zero]
    ent = [
        # (A5) beta-dot, with y_p p + y_r r
        [c["y_beta"], p, c["sa"] + dalpha + c["y_p"], zero, -c["ca"] + c["y_r"]],
        ad,
        # (A1) p-dot, with the q r term scaled by qr
        [c["L_beta"], zero, c["L_p"],
         c["L_q"] if qr is None else c["L_q"] - qr * c["Jx"] * r,
         c["L_r"] if qr is None else c["L_r"] - qr * c["Jx"] * q],
        # (A2) q-dot, with M_alphadot times the alpha-dot row (A4)
        [mad * ad[0], c["M_alpha"] + mad * ad[1], c["Jy"] * r + mad * ad[2], c["M_q"] + mad * ad[3],
         c["Jy"] * p],
        # (A3) r-dot
        [c["N_beta"], zero, c["N_p"] - c["Jz"] * q, c["N_q"] - c["Jz"] * p, c["N_r"]],
    ]
    return ent


@functools.lru_cache(maxsize=256)
def _float_coefficients(ap: Airplane) -> dict:
    return jacobian_coefficients(ap)


def jacobian_exact_entries(ap: Airplane, p, q, r, dalpha, beta, qr: float = 1.0) -> list[list]:
    """The entries of :func:`jacobian_exact` as a 5x5 nested list of arrays (or constants).

    For batches, keeping the entries as separate flat arrays avoids building and re-slicing an
    (n, 5, 5) stack (see :func:`pss.core.model.stability.charpoly_sparse`). Structural zeros are the float 0.0.

    Parameters
    ----------
    ap : Airplane
        The airplane.
    p, q, r, dalpha, beta : float or array
        The state, rad and rad/s; arrays broadcast.
    qr : float or array, optional
        Factor of the q r term of (A1) (see :func:`jacobian_entries`).

    Returns
    -------
    list of list
        The entries of :func:`jacobian_entries` in floats.
    """
    p, q, r, dalpha, beta = (np.asarray(v, dtype=float) for v in (p, q, r, dalpha, beta))
    return jacobian_entries(_float_coefficients(ap), p, q, r, dalpha, beta, qr=qr)


def jacobian_exact(ap: Airplane, p, q, r, dalpha, beta, qr: float = 1.0) -> np.ndarray:
    """Exact Jacobian of the gravity-free equations (A1)-(A5), states ordered (beta, alpha, p, q, r).

    Honours L_q, N_q, M_alphadot (alpha-dot of (A4) substituted into (A2)) and the rate terms
    z_q, z_alphadot ((A4)), y_p, y_r ((A5)); ``qr=0`` drops the
    q r term of (A1), the model whose equilibria are the fifth-degree solutions.

    Parameters
    ----------
    ap : Airplane
        The airplane.
    p, q, r, dalpha, beta : float or array
        The state, rad/s and rad; arrays broadcast.
    qr : float or array, optional
        Factor of the q r term of (A1).

    Returns
    -------
    numpy.ndarray
        Shape (..., 5, 5), the entries of :func:`jacobian_entries`.
    """
    shape = np.broadcast_shapes(*(np.shape(v) for v in (p, q, r, dalpha, beta)))
    ent = jacobian_exact_entries(ap, p, q, r, dalpha, beta, qr)
    A = np.empty(shape + (5, 5))
    for i in range(5):
        for j in range(5):
            A[..., i, j] = ent[i][j]
    return A
