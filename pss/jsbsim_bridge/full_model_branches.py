"""Branches of the full model's pseudosteady states in da: pseudo-arclength continuation, folds, Hopf points.

The unknowns are y = (p, q, r, dalpha, beta, da) (rad/s, rad), the equations the five rates of
:class:`~pss.jsbsim_bridge.full_model.FullModel` at fixed (de, dr). Both are scaled to order one:
rates by ``Omega`` = 0.1 * 2V/b (a roll rate of p b/2V = 0.1), residuals by
:meth:`~pss.jsbsim_bridge.full_model.FullModel.residual_scale`. In scaled variables z:

- predictor z + ds t, t the unit null vector of the 5 x 6 Jacobian, oriented as the previous one;
- corrector: Newton on (F(z) = 0, t . (z - z_pred) = 0) with the Jacobian of the last point (chord);
- step: grown after an easy correction, halved after a failed one or a turn of the tangent by more
  than :data:`MAX_TURN` (so kinks at table breakpoints are passed with small steps);
- a kink that even the smallest step cannot cross (Newton cycles between its two sides) is crossed by
  :meth:`Continuation.cross_kink`: the corner point on the kink, and on with the far side's tangent. A
  corner where the branch turns back is a fold of kind "corner".

Test functions, each located by bisection in arclength between the two points where it changes sign
and then verified:

- fold: the tangent's da component. Verified when the located da is an extremum of da between the
  bracketing points (the branch turns). ``kind`` is "fold" where the tangent is continuous across the
  located point, "corner" where it jumps (a breakpoint of a table where the branch turns); a kink
  where the branch does not turn changes no sign and is no fold;
- Hopf: the largest real part of a complex pair of the stability matrix (with the alpha-dot terms).
  Verified when the pair is complex on both sides with real parts of opposite signs; ``kind`` is
  "smooth" where the real part tends to 0 at the located point, "kink" where it jumps across it (a
  pair that crosses the axis at a table breakpoint: a loss of stability all the same).

No pandas here; the result types have ``to_frame`` methods.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .full_model import FullModel

#: Largest turn of the tangent (rad) accepted in one step unless the step is already the smallest.
MAX_TURN = math.radians(20.0)
#: Step bounds (scaled arclength).
DS = {"min": 1e-4, "start": 0.01, "max": 0.1}
#: Newton tolerance on the scaled residual, and its iteration limit.
NEWTON_TOL = 1e-9
NEWTON_ITER = 8
#: Bisection of a test function stops when its arclength bracket is below this (scaled).
LOCATE_TOL = 1e-6
#: A branch is closed when a step passes this close (scaled) to its start: well above the chord's departure
#: from the curve (ds^2 kappa / 8 < 1e-3 at the largest step), far below the distance between branches.
CLOSED_TOL = 5e-3
#: How far ahead (scaled arclength) :meth:`Continuation.cross_kink` evaluates the far side's Jacobian: ten
#: times the smallest step, at which the corrector failed, so the kink lies inside it.
KINK_PROBE = 10 * DS["min"]
#: A kink is a jump of the scaled Jacobian (largest singular value of the difference) above this fraction
#: of its largest entry; forward differences away from a kink differ by ~1e-6 relative over KINK_PROBE.
KINK_JUMP = 1e-3
#: :meth:`Continuation.jumps`: halvings of the segment, and the difference of the scaled residual across
#: the last one above which F jumps (a step of a table or a switch, such as the f16's leading-edge flap).
JUMP_BISECT = 27
JUMP_TOL = 1e-6
#: A complex eigenvalue has |imag| above this (rad/s).
COMPLEX_IMAG = 1e-6


def _segment_distance(z, a, b) -> float:
    """Distance from z to the segment a-b (scaled units)."""
    d = b - a
    L2 = float(d @ d)
    u = 0.0 if L2 == 0 else min(1.0, max(0.0, float((z - a) @ d) / L2))
    return float(np.linalg.norm(a + u * d - z))


@dataclass(frozen=True)
class Box:
    """The region of states the branches are traced in (rad/s, rad); a branch ends where it leaves it.

    The defaults cover the tables of fighter models (alpha -20 .. 90 deg, |beta| <= 30 deg) with the
    roll rates of a violent roll; leaving it ends a branch, which the result says (``end``).
    """

    p_max: float = 12.0
    dalpha: tuple[float, float] = (math.radians(-20.0), math.radians(60.0))
    beta_max: float = math.radians(30.0)

    def inside(self, x) -> bool:
        return abs(x[0]) <= self.p_max and self.dalpha[0] <= x[3] <= self.dalpha[1] and abs(x[4]) <= self.beta_max


@dataclass(frozen=True)
class Branch:
    """One traced branch: points ordered along it.

    Attributes
    ----------
    da : (n,) aileron, rad.  x : (n, 5) states (p, q, r, dalpha, beta), rad/s and rad.
    eig : (n, 5) eigenvalues of the stability matrix (alpha-dot terms included), 1/s.
    stable : (n,) every eigenvalue with negative real part.
    basic : the branch through the solution at da = 0 nearest the trim.
    ends : how each end stopped ("range", "box", "closed", "steps", "newton", or "discontinuity" where the
        equations themselves jump: a step in a table, which no corrector crosses).
    """

    da: np.ndarray
    x: np.ndarray
    eig: np.ndarray
    stable: np.ndarray
    basic: bool = False
    ends: tuple = ("", "")

    @property
    def max_real_eig(self) -> np.ndarray:
        return self.eig.real.max(axis=1)


@dataclass(frozen=True)
class Fold:
    """A verified turning point of a branch.

    Attributes: ``da`` rad, ``x`` (5,) state, ``branch`` position in the branch set, ``kind`` "fold" or
    "corner", ``turn_rad`` the angle between the tangents on its two sides (0 for a smooth fold),
    ``residual`` the scaled residual there, ``side`` +1 where da has a maximum, -1 a minimum.
    """

    da: float
    x: np.ndarray
    branch: int
    kind: str
    turn_rad: float
    residual: float
    side: int
    index: int = 0  # it lies between the branch's points index - 1 and index


@dataclass(frozen=True)
class HopfPoint:
    """A verified crossing of the imaginary axis by a complex pair.

    Attributes: ``da`` rad, ``x`` (5,) state, ``branch`` index, ``omega`` the pair's imaginary part
    (rad/s), ``kind`` "smooth" or "kink", ``real_before``/``real_after`` the real parts (1/s) at the
    two ends of the final bracket, in the order of the branch's points.
    """

    da: float
    x: np.ndarray
    branch: int
    omega: float
    kind: str
    real_before: float
    real_after: float
    index: int = 0  # it lies between the branch's points index - 1 and index


@dataclass(frozen=True)
class BranchSet:
    """Every branch found for de, dr (rad) with aileron in ``da_range`` (rad), with folds and Hopf points."""

    de: float
    dr: float
    da_range: tuple
    branches: tuple
    folds: tuple
    hopf: tuple
    n_evaluations: int = 0
    seeds: dict = field(default_factory=dict)  # how many seeds of each kind, and how many were new

    def to_frame(self):
        import pandas as pd

        rows = []
        for i, b in enumerate(self.branches):
            rows.append(pd.DataFrame({
                "branch": i, "basic": b.basic, "da_deg": np.degrees(b.da), "p": b.x[:, 0], "q": b.x[:, 1],
                "r": b.x[:, 2], "dalpha_deg": np.degrees(b.x[:, 3]), "beta_deg": np.degrees(b.x[:, 4]),
                "stable": b.stable, "max_real_eig": b.max_real_eig}))
        return pd.concat(rows, ignore_index=True) if rows else pd.DataFrame()

    def bifurcation_frame(self):
        import pandas as pd

        rows = [dict(type=f.kind, branch=f.branch, da_deg=math.degrees(f.da), p=f.x[0], q=f.x[1], r=f.x[2],
                     dalpha_deg=math.degrees(f.x[3]), beta_deg=math.degrees(f.x[4]), omega=np.nan,
                     detail=f"turn {math.degrees(f.turn_rad):.2f} deg") for f in self.folds]
        rows += [dict(type=f"hopf-{h.kind}", branch=h.branch, da_deg=math.degrees(h.da), p=h.x[0], q=h.x[1],
                      r=h.x[2], dalpha_deg=math.degrees(h.x[3]), beta_deg=math.degrees(h.x[4]), omega=h.omega,
                      detail=f"real part {h.real_before:+.3g} -> {h.real_after:+.3g}") for h in self.hopf]
        return pd.DataFrame(rows)


class Continuation:
    """Pseudo-arclength continuation of the full model's PSS branches at fixed (de, dr)."""

    def __init__(self, model: FullModel, de: float, dr: float = 0.0, box: Box | None = None):
        self.model, self.de, self.dr = model, float(de), float(dr)
        self.box = box or Box()
        tr = model.trim
        self.omega = 0.1 * 2 * tr.V_fps / tr.span_ft
        self.w = np.array([self.omega, self.omega, self.omega, 1.0, 1.0, 1.0])  # y = w * z
        self.fscale = model.residual_scale()
        self._jscale = self.w[None, :] / self.fscale[:, None]
        bx = self.box
        # the box on the scaled unknowns (p, beta, dalpha), for the inner loops
        self._box_z = (bx.p_max / self.omega, bx.dalpha[0], bx.dalpha[1], bx.beta_max)
        #: corners crossed by :meth:`cross_kink`: z.tobytes() -> (tangent before, tangent after), scaled
        self.corners: dict = {}
        self.last_kink_failure = ""

    # --- scaled problem ------------------------------------------------------------------------
    def F(self, z) -> np.ndarray:
        y = z * self.w
        return self.model.rates(y[:5], (y[5], self.de, self.dr)) / self.fscale

    def jac(self, z, f0=None, stability: bool = True):
        """(Jz (5, 6) scaled, stability matrix (5, 5) unscaled, or None without ``stability``) at z, by
        forward differences; ``f0`` the unscaled rates at z if known."""
        y = z * self.w
        A, bad, dda = self.model.forward_jacobian(y[:5], (y[5], self.de, self.dr), f0)
        J = np.column_stack([A, dda]) * self._jscale
        return J, (self.model.stability_matrix(A, bad) if stability else None)

    @staticmethod
    def tangent(J, t_prev=None):
        _, _, vt = np.linalg.svd(J)
        t = vt[-1]
        if t_prev is not None and t @ t_prev < 0:
            t = -t
        return t / np.linalg.norm(t)

    def correct(self, z_pred, t, J, fixed_da: bool = False, update: bool = False):
        """Newton from ``z_pred`` on F = 0 and t.(z - z_pred) = 0 (or da fixed).

        Chord iterations with ``J`` (the last point's Jacobian), or with the Jacobian updated at every
        iterate (``update``: across a table breakpoint, where the chord converges slowly). Returns
        (z, iterations, unscaled rates at z), "box" when an iterate leaves the box, or None.
        """
        z = z_pred.copy()
        row = np.zeros(6)
        row[5] = 1.0
        last = row if fixed_da else t
        n_iter = 3 * NEWTON_ITER if update else NEWTON_ITER
        Kinv = None
        rhs = np.empty(6)
        _, a_lo, a_hi, bz = self._box_z
        for it in range(1, n_iter + 1):
            if Kinv is None or update:
                if update and it > 1:
                    J = self.jac(z, stability=False)[0]
                try:
                    Kinv = np.linalg.inv(np.vstack([J, last]))
                except np.linalg.LinAlgError:
                    return None
            rhs[:5] = self.F(z)
            rhs[5] = 0.0 if fixed_da else t @ (z - z_pred)
            dz = -(Kinv @ rhs)
            z = z + dz
            zl = z.tolist()
            if not all(map(math.isfinite, zl)):
                return None
            z0, z3, z4 = zl[0], zl[3], zl[4]
            # Box.inside on the unscaled state (p = z0 * omega; dalpha, beta unscaled)
            if not (abs(z0) * self.omega <= self.box.p_max and a_lo <= z3 <= a_hi and abs(z4) <= bz):
                return "box"
            if float(np.abs(dz).max()) < 1e-10:
                break
        f = self.F(z)
        return (z, it, f * self.fscale) if float(np.abs(f).max()) < NEWTON_TOL else None

    def solve_at(self, x0, da, iters: int = 30, known=None, patient: bool = False):
        """Damped Newton on the five states at fixed da from ``x0``: the converged state, or None.

        Gives up when the residual has not fallen tenfold after every four iterations (unless
        ``patient``: across a table breakpoint the damped iteration converges slowly), or, with
        ``known(z)`` (scaled z), as soon as an iterate lies on a branch already traced.
        """
        z = np.append(np.asarray(x0, float) / self.w[:5], da)
        if not self.box.inside(z[:5] * self.w[:5]):
            return None
        fz = self.F(z)
        fn = np.max(np.abs(fz))
        if fn < NEWTON_TOL:
            return z[:5] * self.w[:5]
        checkpoint = fn
        for it in range(1, iters + 1):
            J, _ = self.jac(z, fz * self.fscale, stability=False)
            try:
                dx = np.linalg.solve(J[:, :5], -fz)
            except np.linalg.LinAlgError:
                return None
            lam = 1.0
            while lam > 1e-3:
                zn = z.copy()
                zn[:5] += lam * dx
                if self.box.inside(zn[:5] * self.w[:5]):
                    fzn = self.F(zn)
                    fnn = np.max(np.abs(fzn))
                    if fnn < fn:
                        break
                lam *= 0.5
            else:
                return None
            z, fz, fn = zn, fzn, fnn
            if fn < NEWTON_TOL:
                return z[:5] * self.w[:5]
            if known is not None and known(z):
                return None
            if it % 4 == 0 and not patient:
                if fn > 0.1 * checkpoint:
                    return None
                checkpoint = fn
        return None

    # --- tracing -------------------------------------------------------------------------------
    def trace(self, x0, da0, da_range, direction: int = +1, max_steps: int = 2000):
        """Points (z list), tangents, stability matrices, the end reason and the scaled Jacobians (z list)
        at the points, from a solution (x0, da0)."""
        lo, hi = da_range
        margin = 1e-9
        z = np.append(np.asarray(x0, float) / self.w[:5], da0)
        J, S = self.jac(z)
        t = self.tangent(J)
        if t[5] * direction < 0:
            t = -t
        zs, ts, Ss, Js = [z], [t], [S], [J]
        ds = DS["start"]
        end = "steps"
        after_corner = False  # the last point is a corner of cross_kink: check the next step for a jump of F
        for _ in range(max_steps):
            res = self.correct(z + ds * t, t, J)
            if res is None and ds <= 4 * DS["min"]:
                res = self.correct(z + ds * t, t, J, update=True)
            stop = ""
            if isinstance(res, str):
                if ds <= DS["min"] * 1.01:
                    stop = "box"
                res = None
            if res is not None:
                zn, it, fn = res
                Jn, Sn = self.jac(zn, fn)
                tn = self.tangent(Jn, t)
                turn = math.acos(min(1.0, max(-1.0, float(tn @ t))))
                if turn > MAX_TURN and ds > DS["min"] * 1.01:
                    res = None
                elif (turn > MAX_TURN or after_corner) and self.jumps(z, zn):
                    # the step crossed a jump of F (a table's step or a switch next to the kink or the
                    # turn): it joins two pieces of the solution set, not one branch
                    end = "discontinuity"
                    break
            if res is None:
                if ds <= DS["min"] * 1.01:
                    # the smallest step failed: a kink of the equations just ahead, or the branch's end
                    kink = self.cross_kink(z, t, J)
                    if kink is None:
                        end = self.last_kink_failure or stop or "newton"
                        break
                    zn, tn, Jn, Sn = kink
                    ds = DS["start"]
                    after_corner = True
                    z, J, S, t = zn, Jn, Sn, tn
                    zs.append(z)
                    ts.append(t)
                    Ss.append(S)
                    Js.append(J)
                    if z[5] < lo - margin or z[5] > hi + margin:
                        end = "range"
                        break
                    continue
                ds = max(DS["min"], ds / 2)
                continue
            z, J, S, t = zn, Jn, Sn, tn
            after_corner = False
            zs.append(z)
            ts.append(t)
            Ss.append(S)
            Js.append(J)
            if it <= 2:
                ds = min(DS["max"], ds * 2.0)
            elif it <= 3:
                ds = min(DS["max"], ds * 1.5)
            elif it >= 6:
                ds = max(DS["min"], ds * 0.7)
            da = z[5]
            if da < lo - margin or da > hi + margin:
                end = "range"
                break
            if len(zs) > 10 and _segment_distance(zs[0], zs[-2], z) < CLOSED_TOL:
                end = "closed"  # the last step passed through the start: an isola
                break
        return zs, ts, Ss, end, Js

    def jumps(self, za, zb) -> bool:
        """Whether F jumps between za and zb (scaled): bisection on the segment, keeping the half whose
        ends differ more, :data:`JUMP_BISECT` times; F is continuous there (smooth or kinked) when the
        final difference is below :data:`JUMP_TOL` (a Lipschitz F changes by |J| * 1e-8 * |zb - za|)."""
        fa, fb = self.F(za), self.F(zb)
        lo, hi = 0.0, 1.0
        d = zb - za
        for _ in range(JUMP_BISECT):
            mid = 0.5 * (lo + hi)
            fm = self.F(za + mid * d)
            if float(np.abs(fm - fa).max()) >= float(np.abs(fb - fm).max()):
                hi, fb = mid, fm
            else:
                lo, fa = mid, fm
        return float(np.abs(fb - fa).max()) > JUMP_TOL

    def cross_kink(self, z, t, J):
        """The corner where the branch from z (tangent t, scaled Jacobian J) meets a kink of the equations
        just ahead (a table breakpoint, where the corrector cannot converge), and the branch's way on.

        The equations are piecewise smooth: across a kink surface the Jacobian jumps by a rank-one term
        c n^T, n the surface's normal. With J_R the Jacobian a step :data:`KINK_PROBE` ahead (beyond the
        kink), n is the leading right singular vector of J_R - J; the kink lies where the linear model of
        F on the far side, F(z + s t) = (s - s_k) J_R t, vanishes; the corner is the solution of F = 0 on
        the surface n . (z - z_k) = 0 (Newton there converges as on a smooth problem: the two sides'
        Jacobians differ only along n, which the extra row fixes). The branch leaves the corner along
        the null vector t_R of J_R, oriented into the far side (n . t_R of the sign of n . t). Returns
        (corner z, t_R, J_R, stability matrix beyond the corner), or None when nothing jumps (no kink)
        or the corner does not converge. Where t_R's da component has the sign opposite to t's, the
        branch turns at the corner (a fold at a table breakpoint, kind "corner"); either way the
        corner is recorded in :attr:`corners` with both tangents.
        """
        h = KINK_PROBE
        zr = z + h * t
        fr = self.F(zr)
        self.last_kink_failure = ""
        if self.jumps(z, zr):  # F itself jumps ahead (a step of a table, a switch): no kink to cross
            self.last_kink_failure = "discontinuity"
            return None
        JR, SR = self.jac(zr, fr * self.fscale)
        dJ = JR - J
        _, sv, vt = np.linalg.svd(dJ)
        if sv[0] < KINK_JUMP * max(1.0, float(np.abs(J).max())):
            return None
        n = vt[0]
        g = JR @ t
        s_k = h - float(g @ fr) / float(g @ g) if float(g @ g) > 0 else 0.0
        if not (-h <= s_k <= 2 * h):
            return None
        zk = z + s_k * t
        zc = zk.copy()
        for _ in range(NEWTON_ITER):
            f = self.F(zc)
            if float(np.abs(f).max()) < NEWTON_TOL:
                break
            Jc = self.jac(zc, f * self.fscale, stability=False)[0]
            try:
                zc = zc - np.linalg.solve(np.vstack([Jc, n]), np.append(f, n @ (zc - zk)))
            except np.linalg.LinAlgError:
                return None
        else:
            if float(np.abs(self.F(zc)).max()) >= NEWTON_TOL:
                return None
        if not self.box.inside(zc[:5] * self.w[:5]):
            return None
        tR = self.tangent(JR)
        if (n @ tR) * (n @ t) < 0:
            tR = -tR
        self.corners[zc.tobytes()] = (t.copy(), tR.copy())
        return zc, tR, JR, SR

    def branch_through(self, x0, da0, da_range):
        """Both directions from (x0, da0) joined into one ordered list (increasing da at the start point):
        (points, tangents, stability matrices, (end, end), scaled Jacobians)."""
        zb, tb, Sb, eb, Jb = self.trace(x0, da0, da_range, -1)
        zf, tf, Sf, ef, Jf = self.trace(x0, da0, da_range, +1)
        zs = zb[::-1] + zf[1:]
        ts = [-t for t in tb[::-1]] + tf[1:]
        Ss = Sb[::-1] + Sf[1:]
        Js = Jb[::-1] + Jf[1:]
        return zs, ts, Ss, (eb, ef), Js

    # --- test functions ------------------------------------------------------------------------
    def _point_at(self, z0, t0, J0, s):
        """The corrected point at arclength s along t0 from z0 (Newton with J0): (z, J, S, t) or None."""
        res = self.correct(z0 + s * t0, t0, J0)
        if res is None or isinstance(res, str):
            res = self.correct(z0 + s * t0, t0, J0, update=True)
        if res is None or isinstance(res, str):
            return None
        z = res[0]
        J, S = self.jac(z, res[2])
        return z, J, S, self.tangent(J, t0)

    def _bisect(self, z0, t0, J0, s_hi, test, v_lo):
        """Bisection on ``test(point)`` between s = 0 (value ``v_lo``) and ``s_hi``; (lo point, hi point)."""
        lo, hi = 0.0, s_hi
        p_lo = (z0, J0, None, t0)
        p_hi = self._point_at(z0, t0, J0, s_hi)
        if p_hi is None:
            return None
        while hi - lo > LOCATE_TOL:
            mid = 0.5 * (lo + hi)
            pm = self._point_at(z0, t0, J0, mid)
            if pm is None:
                return None
            if np.sign(test(pm)) == np.sign(v_lo):
                lo, p_lo = mid, pm
            else:
                hi, p_hi = mid, pm
        return p_lo, p_hi

    def locate_fold(self, zs, ts, k, J_prev):
        """The turning point between points k-1 and k (tangent da component changes sign), verified."""
        for j in (k, k - 1):  # a corner crossed by cross_kink where the branch turns: the fold is there
            c = self.corners.get(np.asarray(zs[j]).tobytes())
            if c is not None and c[0][5] * c[1][5] < 0:
                zc = np.asarray(zs[j])
                turn = math.acos(min(1.0, max(-1.0, float(c[0] @ c[1]))))
                side = 1 if ts[k - 1][5] > 0 else -1
                return zc[5] * 1.0, zc[:5] * self.w[:5], "corner", turn, float(np.max(np.abs(self.F(zc)))), side
        z0, t0 = zs[k - 1], ts[k - 1]
        s_hi = float(np.linalg.norm(zs[k] - z0)) * 1.05
        out = self._bisect(z0, t0, J_prev, s_hi, lambda pt: pt[3][5], t0[5])
        if out is None:
            return None
        (zl, _, _, tl), (zh, _, _, th) = out
        zf = 0.5 * (zl + zh)
        side = 1 if t0[5] > 0 else -1
        da_f = zf[5]
        # verified: the located da is an extremum of da between the two bracketing points of the branch
        if side * (da_f - zs[k - 1][5]) < -1e-12 or side * (da_f - zs[k][5]) < -1e-12:
            return None
        turn = math.acos(min(1.0, max(-1.0, float(tl @ th))))
        res = float(np.max(np.abs(self.F(zf))))
        kind = "fold" if turn < math.radians(1.0) else "corner"
        return da_f * 1.0, zf[:5] * self.w[:5], kind, turn, res, side

    @staticmethod
    def hopf_value(S, ev=None):
        """Largest real part of a complex pair of S (NaN without one) and its imaginary part (``ev``: the
        eigenvalues of S, if known)."""
        ev = np.linalg.eigvals(S) if ev is None else ev
        cx = ev[np.abs(ev.imag) > COMPLEX_IMAG]
        if cx.size == 0:
            return math.nan, math.nan
        i = int(np.argmax(cx.real))
        return float(cx[i].real), float(abs(cx[i].imag))

    def locate_hopf(self, zs, ts, k, J_prev, S_prev=None):
        """The crossing of the imaginary axis by a complex pair between points k-1 and k, verified
        (``J_prev``, ``S_prev``: the scaled Jacobian and stability matrix at point k-1)."""
        z0, t0 = zs[k - 1], ts[k - 1]
        s_hi = float(np.linalg.norm(zs[k] - z0)) * 1.0
        v0, _ = self.hopf_value(self.jac(z0)[1] if S_prev is None else S_prev)
        out = self._bisect(z0, t0, J_prev, s_hi, lambda pt: self.hopf_value(pt[2])[0], v0)
        if out is None:
            return None
        pl, ph = out
        Sl = pl[2] if pl[2] is not None else self.jac(pl[0])[1]
        (rl, wl), (rh, wh) = self.hopf_value(Sl), self.hopf_value(ph[2])
        if not (math.isfinite(rl) and math.isfinite(rh)) or np.sign(rl) == np.sign(rh):
            return None  # not a complex pair on both sides: a real eigenvalue, not a Hopf point
        zf = 0.5 * (pl[0] + ph[0])
        kind = "smooth" if max(abs(rl), abs(rh)) < 1e-3 else "kink"
        return zf[5], zf[:5] * self.w[:5], 0.5 * (wl + wh), kind, rl, rh
