"""An AUTO-07p model (Fortran) of the gravity-free rotational equations (A1)-(A5), from a pss airplane.

The model is exactly what :func:`pss.core.model.appendix_a.rates5` computes (gravity off):

    alpha-dot = (q - p beta + z_alpha dalpha + z_de de + z_q q) / (1 - z_alphadot)   (A4)
    p-dot = -qr Jx q r + L_beta beta + L_p p + L_q q + L_r r + L_da da + L_dr dr    (A1)
    q-dot = Jy p r + M_alpha dalpha + M_alphadot alpha-dot + M_q q + M_de de        (A2)
    r-dot = -Jz p q + N_beta beta + N_p p + N_q q + N_r r + N_da da + N_dr dr       (A3)
    beta-dot = -r cos alpha0 + p (sin alpha0 + dalpha) + y_beta beta + y_da da + y_dr dr
               + y_p p + y_r r                                                  (A5)

with the same order of operations as rates5 (so the Fortran and Python values agree to an ulp or
two), ``qr`` = 0 for degree 5 and 1 for degree 9. AUTO's state U = (p, q, r, dalpha, beta) (rad/s,
rad), PAR(1) = da (the continuation parameter), PAR(2) = de, PAR(3) = dr (rad, fixed).

Appendix B airplanes: every derivative is taken at the absolute angle of attack
alpha = alpha0 + dalpha: an :class:`~pss.core.model.airplane.AlphaPoly` is evaluated by Horner's rule
(as AlphaPoly.__call__ does), an :class:`~pss.core.model.airplane.AlphaTable` by the same
piecewise-linear interpolation (interval found as numpy's searchsorted(side="right") - 1, clipped;
end values held outside the table).

Every number (derivative, polynomial coefficient, table breakpoint, Jx, Jy, Jz, cos and sin of
alpha0) is written from Python's ``repr`` of the double, which reads back to the same double:
no rounding (peers.md: rounded coefficients in a hand-written model moved limit points by 4e-4).

Exact Jacobians: FUNC fills DFDU (IJAC >= 1) and DFDP (IJAC = 2) analytically, the alpha-dependence
of every derivative included (d/dalpha of a table: the slope of its interval, 0 outside, as
AlphaTable.derivative). :func:`check_model` compares both F and DFDU, evaluated by the compiled
Fortran, with rates5 and pss.core.appendix_b.predictor.jacobian (complex step) at random states.
"""

from __future__ import annotations

import math
import os
import subprocess

import numpy as np

from pss.core.model.airplane import DERIVATIVE_NAMES, AlphaPoly, AlphaTable, Airplane

#: The derivatives the template uses (every other derivative an Airplane may carry must be 0).
TEMPLATE_DERIVATIVES = DERIVATIVE_NAMES


def flit(x: float) -> str:
    """A Fortran double-precision literal that reads back to exactly the double ``x``."""
    x = float(x)
    if not math.isfinite(x):
        raise ValueError(f"non-finite coefficient {x!r}")
    s = repr(x)
    if "e" in s:
        m, e = s.split("e")
        if "." not in m:
            m += ".0"
        return f"{m}d{int(e)}"
    return s + "d0"


def _check_derivatives(ap: Airplane) -> None:
    d = ap.derivatives.as_dict()
    extra = {k: v for k, v in d.items() if k not in TEMPLATE_DERIVATIVES
             and not (isinstance(v, (int, float)) and v == 0.0)}
    if extra:
        raise NotImplementedError(
            f"airplane {ap.name!r}: derivative(s) {', '.join(sorted(extra))} are not in the AUTO model "
            "template (benchmarks/auto07p/model.py); add them to the template and to check_model")


def _derivative_code(name: str, v) -> list[str]:
    """Fortran lines setting D_<name> (value at ALPHA) and S_<name> (d/dalpha)."""
    D, S = f"D_{name}", f"S_{name}"
    if isinstance(v, AlphaPoly):
        c = v.coeffs
        out = [f"  {D} = {flit(c[-1])}"]
        for ck in c[-2::-1]:
            out.append(f"  {D} = {D}*ALPHA + {flit(ck)}")
        if len(c) == 1:
            out.append(f"  {S} = 0d0")
        else:
            dc = [k * c[k] for k in range(1, len(c))]
            out.append(f"  {S} = {flit(dc[-1])}")
            for ck in dc[-2::-1]:
                out.append(f"  {S} = {S}*ALPHA + {flit(ck)}")
        return out
    if isinstance(v, AlphaTable):
        a, y = v.alpha, v.values
        n = len(a)
        out = [f"  IF (ALPHA < {flit(a[0])}) THEN",
               f"    {D} = {flit(y[0])}",
               f"    {S} = 0d0",
               f"  ELSE IF (ALPHA > {flit(a[-1])}) THEN",
               f"    {D} = {flit(y[-1])}",
               f"    {S} = 0d0"]
        for i in range(n - 1):
            # interval i: a[i] <= ALPHA < a[i+1] (the last one also takes ALPHA = a[-1])
            cond = f"ALPHA < {flit(a[i + 1])}" if i < n - 2 else "ALPHA <= " + flit(a[-1])
            out += [f"  ELSE IF ({cond}) THEN",
                    f"    {S} = ({flit(y[i + 1])} - {flit(y[i])})/({flit(a[i + 1])} - {flit(a[i])})",
                    f"    {D} = {flit(y[i])} + {S}*(ALPHA - {flit(a[i])})"]
        out.append("  END IF")
        return out
    return [f"  {D} = {flit(v)}", f"  {S} = 0d0"]


def fortran_source(ap: Airplane, degree: int) -> str:
    """The AUTO-07p equations file (free-form Fortran 90) for ``ap`` at PSS degree 5 or 9."""
    if degree not in (5, 9):
        raise ValueError(f"degree must be 5 or 9, got {degree!r}")
    _check_derivatives(ap)
    d = ap.derivatives.as_dict()
    names = TEMPLATE_DERIVATIVES
    decl = "\n".join(f"  DOUBLE PRECISION D_{n}, S_{n}" for n in names)
    lines = []
    for n in names:
        lines += _derivative_code(n, d[n])
    body = "\n".join(lines)
    qr = "1d0" if degree == 9 else "0d0"
    return f"""! AUTO-07p model of airplane {ap.name!r}, PSS degree {degree}: gravity-free (A1)-(A5), generated by
! benchmarks/auto07p/model.py from the pss airplane (every coefficient at full double precision).
! U = (p, q, r, dalpha, beta); PAR(1) = da, PAR(2) = de, PAR(3) = dr (rad). Exact DFDU, DFDP.
SUBROUTINE FUNC(NDIM, U, ICP, PAR, IJAC, F, DFDU, DFDP)
  IMPLICIT NONE
  INTEGER, INTENT(IN) :: NDIM, ICP(*), IJAC
  DOUBLE PRECISION, INTENT(IN) :: U(NDIM), PAR(*)
  DOUBLE PRECISION, INTENT(OUT) :: F(NDIM)
  DOUBLE PRECISION, INTENT(INOUT) :: DFDU(NDIM, NDIM), DFDP(NDIM, *)
  DOUBLE PRECISION, PARAMETER :: JX = {flit(ap.Jx)}, JY = {flit(ap.Jy)}, JZ = {flit(ap.Jz)}
  DOUBLE PRECISION, PARAMETER :: ALPHA0 = {flit(ap.alpha0)}
  DOUBLE PRECISION, PARAMETER :: CA0 = {flit(np.cos(ap.alpha0))}, SA0 = {flit(np.sin(ap.alpha0))}
  DOUBLE PRECISION, PARAMETER :: QR = {qr}
  DOUBLE PRECISION P, Q, R, DALPHA, BETA, DA, DE, DR, ALPHA, AD
  DOUBLE PRECISION DAD(5), DM, W
{decl}
  P = U(1)
  Q = U(2)
  R = U(3)
  DALPHA = U(4)
  BETA = U(5)
  DA = PAR(1)
  DE = PAR(2)
  DR = PAR(3)
  ALPHA = ALPHA0 + DALPHA
{body}
  ! (A4)
  AD = (Q - P*BETA + D_z_alpha*DALPHA + D_z_de*DE + D_z_q*Q)/(1d0 - D_z_alphadot)
  ! (A1)
  F(1) = -QR*JX*Q*R + D_L_beta*BETA + D_L_p*P + D_L_q*Q + D_L_r*R + D_L_da*DA + D_L_dr*DR
  ! (A2)
  F(2) = JY*P*R + D_M_alpha*DALPHA + D_M_alphadot*AD + D_M_q*Q + D_M_de*DE
  ! (A3)
  F(3) = -JZ*P*Q + D_N_beta*BETA + D_N_p*P + D_N_q*Q + D_N_r*R + D_N_da*DA + D_N_dr*DR
  F(4) = AD
  ! (A5)
  F(5) = -R*CA0 + P*(SA0 + DALPHA) + D_y_beta*BETA + D_y_da*DA + D_y_dr*DR + D_y_p*P + D_y_r*R
  IF (IJAC == 0) RETURN
  ! d(alpha-dot)/dU
  W = 1d0 - D_z_alphadot
  DAD(1) = -BETA/W
  DAD(2) = (1d0 + D_z_q)/W
  DAD(3) = 0d0
  DAD(4) = (D_z_alpha + S_z_alpha*DALPHA + S_z_de*DE + S_z_q*Q + AD*S_z_alphadot)/W
  DAD(5) = -P/W
  DFDU(1, 1) = D_L_p
  DFDU(1, 2) = -QR*JX*R + D_L_q
  DFDU(1, 3) = -QR*JX*Q + D_L_r
  DFDU(1, 4) = S_L_beta*BETA + S_L_p*P + S_L_q*Q + S_L_r*R + S_L_da*DA + S_L_dr*DR
  DFDU(1, 5) = D_L_beta
  DM = D_M_alphadot
  DFDU(2, 1) = JY*R + DM*DAD(1)
  DFDU(2, 2) = D_M_q + DM*DAD(2)
  DFDU(2, 3) = JY*P + DM*DAD(3)
  DFDU(2, 4) = D_M_alpha + S_M_alpha*DALPHA + S_M_alphadot*AD + S_M_q*Q + S_M_de*DE + DM*DAD(4)
  DFDU(2, 5) = DM*DAD(5)
  DFDU(3, 1) = -JZ*Q + D_N_p
  DFDU(3, 2) = -JZ*P + D_N_q
  DFDU(3, 3) = D_N_r
  DFDU(3, 4) = S_N_beta*BETA + S_N_p*P + S_N_q*Q + S_N_r*R + S_N_da*DA + S_N_dr*DR
  DFDU(3, 5) = D_N_beta
  DFDU(4, 1:5) = DAD
  DFDU(5, 1) = SA0 + DALPHA + D_y_p
  DFDU(5, 2) = 0d0
  DFDU(5, 3) = -CA0 + D_y_r
  DFDU(5, 4) = P + S_y_beta*BETA + S_y_da*DA + S_y_dr*DR + S_y_p*P + S_y_r*R
  DFDU(5, 5) = D_y_beta
  IF (IJAC == 1) RETURN
  ! d/d(da), d/d(de), d/d(dr)
  DFDP(1, 1) = D_L_da
  DFDP(2, 1) = 0d0
  DFDP(3, 1) = D_N_da
  DFDP(4, 1) = 0d0
  DFDP(5, 1) = D_y_da
  DFDP(1, 2) = 0d0
  DFDP(2, 2) = D_M_de + DM*D_z_de/W
  DFDP(3, 2) = 0d0
  DFDP(4, 2) = D_z_de/W
  DFDP(5, 2) = 0d0
  DFDP(1, 3) = D_L_dr
  DFDP(2, 3) = 0d0
  DFDP(3, 3) = D_N_dr
  DFDP(4, 3) = 0d0
  DFDP(5, 3) = D_y_dr
END SUBROUTINE FUNC

SUBROUTINE STPNT(NDIM, U, PAR, T)
  ! the starting point is given by the U and PAR constants of each run (from pss.solve)
  IMPLICIT NONE
  INTEGER, INTENT(IN) :: NDIM
  DOUBLE PRECISION, INTENT(INOUT) :: U(NDIM), PAR(*)
  DOUBLE PRECISION, INTENT(IN) :: T
  U(1:NDIM) = 0d0
  PAR(1:3) = 0d0
END SUBROUTINE STPNT

SUBROUTINE BCND
END SUBROUTINE BCND

SUBROUTINE ICND
END SUBROUTINE ICND

SUBROUTINE FOPT
END SUBROUTINE FOPT

SUBROUTINE PVLS(NDIM, U, PAR)
  ! PAR(4) = the absolute angle of attack alpha0 + dalpha (rad), for a UZSTOP on it
  IMPLICIT NONE
  INTEGER, INTENT(IN) :: NDIM
  DOUBLE PRECISION, INTENT(IN) :: U(NDIM)
  DOUBLE PRECISION, INTENT(INOUT) :: PAR(*)
  PAR(4) = {flit(ap.alpha0)} + U(4)
END SUBROUTINE PVLS
"""


#: A Fortran driver that evaluates FUNC (with DFDU) at the states read from stdin (for check_model).
CHECK_DRIVER = """PROGRAM CHECK
  IMPLICIT NONE
  DOUBLE PRECISION U(5), PAR(3), F(5), DFDU(5, 5), DFDP(5, 3)
  INTEGER ICP(1), IOS, I
  ICP(1) = 1
  DO
    READ(*, *, IOSTAT=IOS) U, PAR
    IF (IOS /= 0) EXIT
    DFDU = 0d0
    DFDP = 0d0
    CALL FUNC(5, U, ICP, PAR, 2, F, DFDU, DFDP)
    WRITE(*, '(5ES26.17E3)') F
    DO I = 1, 5
      WRITE(*, '(5ES26.17E3)') DFDU(I, :)
    END DO
    WRITE(*, '(5ES26.17E3)') DFDP(:, 1)
  END DO
END PROGRAM CHECK
"""


def fortran_flags() -> list[str]:
    """The compiler flags of AUTO-07p's own cmds.make (Debian build), without the debug ones."""
    return ["-O2", "-fPIC", "-fopenmp"]


def check_model(ap: Airplane, degree: int, workdir: str, n: int = 200, seed: int = 0) -> dict:
    """Compile the generated FUNC with a driver and compare it with pss at ``n`` random states.

    Returns the largest relative differences: ``f`` (F against rates5, relative to the sum of the
    absolute values of each equation's terms, pss.core.model.appendix_a.residual_scale5), ``dfdu``
    (DFDU against pss.core.appendix_b.predictor.jacobian, complex-step, relative to the largest |entry| of
    each row) and ``dfdp`` (DFDP's da column against the coefficients of da, taken by the
    same complex step on rates5). States: p, q, r up to 8 rad/s, dalpha, beta up to 1 rad,
    da, de, dr up to 0.7 rad (beyond the tables' range too).
    """
    from pss.core.model.appendix_a import rates5, residual_scale5
    from pss.core.appendix_b.predictor import jacobian

    os.makedirs(workdir, exist_ok=True)
    src = os.path.join(workdir, "model.f90")
    drv = os.path.join(workdir, "check.f90")
    exe = os.path.join(workdir, "check.exe")
    with open(src, "w") as fh:
        fh.write(fortran_source(ap, degree))
    with open(drv, "w") as fh:
        fh.write(CHECK_DRIVER)
    subprocess.run(["gfortran", *fortran_flags(), drv, src, "-o", exe], check=True, capture_output=True)
    rng = np.random.default_rng(seed)
    X = np.column_stack([rng.uniform(-8, 8, (n, 3)), rng.uniform(-1, 1, (n, 2)), rng.uniform(-0.7, 0.7, (n, 3))])
    # a few states exactly at table breakpoints (alpha = breakpoint), where the interval is chosen
    bps = [a for v in ap.derivatives.as_dict().values() if isinstance(v, AlphaTable) for a in v.alpha]
    for k, a in enumerate(bps[: n // 4]):
        X[k, 3] = a - ap.alpha0
    inp = "\n".join(" ".join(repr(float(v)) for v in row) for row in X) + "\n"
    out = subprocess.run([exe], input=inp, capture_output=True, text=True, check=True).stdout.split()
    vals = np.array([float(s) for s in out]).reshape(n, 7, 5)
    qr = 1.0 if degree == 9 else 0.0
    worst = {"f": 0.0, "dfdu": 0.0, "dfdp": 0.0}
    for k in range(n):
        p, q, r, dal, b, da, de, dr = X[k]
        F = np.array(rates5(ap, p, q, r, dal, b, da, de, dr, qr), float)
        sc = np.array(residual_scale5(ap, p, q, r, dal, b, da, de, dr, qr), float)
        worst["f"] = max(worst["f"], float(np.max(np.abs(vals[k, 0] - F) / sc)))
        J = jacobian(ap, p, q, r, dal, b, da, de, dr, qr)
        perm = [2, 3, 4, 1, 0]  # Eq. (17) order (beta, alpha, p, q, r) -> (p, q, r, dalpha, beta)
        J = J[np.ix_(perm, perm)]
        rowmax = np.max(np.abs(J), axis=1)
        worst["dfdu"] = max(worst["dfdu"], float(np.max(np.abs(vals[k, 1:6] - J) / rowmax[:, None])))
        h = 1e-30
        Fp = np.array(rates5(ap, p, q, r, dal, b, da + 1j * h, de, dr, qr))
        dfdp = np.imag(Fp) / h
        worst["dfdp"] = max(worst["dfdp"], float(np.max(np.abs(vals[k, 6] - dfdp)) / np.max(np.abs(dfdp))))
    return worst
