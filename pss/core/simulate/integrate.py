"""Time histories of the Appendix A equations, (A1)-(A7): one case, or many cases at once.

Two models share one right-hand side, :func:`pss.core.model.appendix_a.rhs7`:

- ``"appendix_a"``: the seven equations with the weight terms g/V of (A4) and (A5);
- ``"gravity_free"``: the same with the g/V terms dropped, whose equilibria are the PSS solutions.

State ``x = (p, q, r, dalpha, beta, phi, theta)``: rad/s, rad (principal body axes, Euler angles).
Time in seconds. The initial state is straight level trimmed flight, ``(0, 0, 0, 0, 0, 0, theta0)``.

Controls. Every :class:`~pss.core.model.inputs.Channel` shape (constant, step, pulse, ramp) is piecewise
linear in time, and linear between two breakpoints. Both integrators stop at every breakpoint of
the schedule and, inside one stretch, evaluate steps and pulses at the middle of the stretch and
ramps at the stage time. So a stage evaluated exactly at the end of a pulse still sees the pulse
(its left limit); no integrator ever straddles a discontinuity.

References: Schy & Hannah (1977), Appendix A; Hairer, Norsett & Wanner, *Solving ODEs I*, II.5
(DOP853) and II.4 (step-size control).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Sequence

import numpy as np
from scipy.integrate import DOP853, solve_ivp

from ..model.airplane import Airplane
from ..model.appendix_a import STATE7, rhs7
from ..model.inputs import Schedule
from ..errors import ArgumentError

#: Simulator names understood by this module, and whether they carry the g/V terms.
MODELS = {"appendix_a": True, "gravity_free": False}

#: Defaults of both integrators. Chosen so a 10 s run with a jump agrees with a DOP853 reference
#: at rtol 1e-11 / atol 1e-14 to better than 1e-6 in every state (tests/test_integrate.py).
RTOL = 1e-10
ATOL = 1e-12

#: A state beyond this (rad/s or rad, any of p, q, r, dalpha, beta) is called divergent. The
#: linear-aerodynamics, small-incidence model is meaningless long before (|alpha| << 1 rad), and
#: beyond it the coupling terms (p beta, q r, ...) make the equations so fast that an explicit
#: integrator would crawl towards overflow instead of reporting.
DIVERGENCE_BOUND = 1e3

_SHAPE_CODE = {"constant": 0, "step": 1, "pulse": 2, "ramp": 3}


def gravity_of(model: str) -> bool:
    """``True`` for ``"appendix_a"``, ``False`` for ``"gravity_free"``; ``ValueError`` otherwise."""
    try:
        return MODELS[model]
    except KeyError:
        raise ArgumentError(f"model must be one of {tuple(MODELS)}, got {model!r}") from None


def initial_state(ap: Airplane, n: int | None = None, **override: float) -> np.ndarray:
    """Straight level trimmed flight, ``(p, q, r, dalpha, beta, phi, theta) = (0, 0, 0, 0, 0, 0, theta0)``.

    Parameters
    ----------
    ap : airplane (``theta0`` in rad).
    n : number of cases; ``None`` gives shape (7,), else (7, n).
    **override : state names of :data:`STATE7` with values in rad or rad/s (scalars or arrays of
        length n), e.g. ``phi=0.1``.
    """
    x = np.zeros(7)
    x[6] = ap.theta0
    if n is not None:
        x = np.repeat(x[:, None], n, axis=1)
    for name, value in override.items():
        if name not in STATE7:
            raise ArgumentError(f"unknown state {name!r}; expected one of {STATE7}")
        x[STATE7.index(name)] = value
    return x


#: Output samples of one run, and states held by one batch (7 x samples x cases): beyond these a
#: request is an error, not a MemoryError.
MAX_SAMPLES = 10_000_000
MAX_BATCH_VALUES = 200_000_000


def check_tolerances(rtol, atol) -> None:
    """Solver tolerances must be finite and positive (a NaN tolerance never accepts a step)."""
    for name, v in (("rtol", rtol), ("atol", atol)):
        if isinstance(v, bool) or not isinstance(v, (int, float, np.floating)) or not (0 < v < 1):
            raise ArgumentError(f"{name} must be a number in (0, 1), got {v!r}")
    if rtol < 1e-14:
        raise ArgumentError(f"rtol must be at least 1e-14 (double precision), got {rtol!r}")


def output_grid(t_end: float, dt_out: float) -> np.ndarray:
    """Uniform output times 0, dt_out, ..., t_end (s); t_end must be a multiple of dt_out to 1e-9."""
    if not (np.isfinite(t_end) and np.isfinite(dt_out) and t_end > 0 and dt_out > 0):
        raise ArgumentError(f"t_end and dt_out must be positive, got t_end={t_end!r}, dt_out={dt_out!r}")
    if t_end / dt_out > MAX_SAMPLES:
        raise ArgumentError(f"t_end={t_end} s with dt_out={dt_out} s asks for {t_end / dt_out:.3g} output samples; "
                         f"at most {MAX_SAMPLES:.0e}")
    n = int(round(t_end / dt_out))
    if abs(n * dt_out - t_end) > 1e-9 * max(1.0, t_end):
        raise ArgumentError(f"t_end={t_end} s is not a whole number of dt_out={dt_out} s steps")
    return np.arange(n + 1) * dt_out


class ControlTable:
    """The channels of many schedules as arrays, evaluated for many cases at once.

    ``values(s, t_mid)`` gives (da, de, dr), each of shape (n,), rad. ``s`` (s, shape (n,) or scalar)
    is the stage time; ``t_mid`` is a time strictly inside the same inter-breakpoint stretch, which
    decides whether steps and pulses are on (see the module docstring).
    """

    def __init__(self, schedules: Sequence[Schedule]):
        self.n = len(schedules)
        k = max([len(s.channels) for s in schedules] + [1])
        self.amp = np.zeros((3, k, self.n))
        self.code = np.zeros((3, k, self.n), dtype=int)
        self.start = np.zeros((3, k, self.n))
        self.dur = np.ones((3, k, self.n))
        fill = np.zeros((3, self.n), dtype=int)
        for j, sched in enumerate(schedules):
            for ch in sched.channels:
                c = ("da", "de", "dr").index(ch.control)
                i = fill[c, j]
                fill[c, j] += 1
                self.amp[c, i, j] = ch.amplitude
                self.code[c, i, j] = _SHAPE_CODE[ch.shape]
                self.start[c, i, j] = ch.start
                if ch.duration > 0:
                    self.dur[c, i, j] = ch.duration
        self.breakpoints = [np.array(s.breakpoints(), dtype=float) for s in schedules]
        #: per case: does any channel ramp (the only shape whose value changes inside a stretch)?
        self.has_ramp = np.any(self.code == _SHAPE_CODE["ramp"], axis=(0, 1))

    def values(self, s, t_mid, idx=None):
        """(da, de, dr) in rad for the cases ``idx`` (all if ``None``)."""
        sl = slice(None) if idx is None else idx
        amp, code, start, dur = self.amp[:, :, sl], self.code[:, :, sl], self.start[:, :, sl], self.dur[:, :, sl]
        on_step = t_mid >= start
        on_pulse = on_step & (t_mid < start + dur)
        ramp = np.clip((s - start) / dur, 0.0, 1.0)
        frac = np.where(code == 0, 1.0, np.where(code == 1, on_step,
                                                 np.where(code == 2, on_pulse, ramp)))
        u = (amp * frac).sum(axis=1)
        return u[0], u[1], u[2]


# --------------------------------------------------------------------------------------------
# Single case: scipy's DOP853, stopped at every breakpoint.
# --------------------------------------------------------------------------------------------
@dataclass
class Trajectory:
    """One time history.

    Attributes
    ----------
    t : (nt,) output times, s (uniform, up to the end or the divergence).
    x : (7, nt) states in the order of :data:`STATE7`, rad/s and rad.
    success : ``False`` if the run diverged or the solver failed.
    message : why not, or ``"ok"``.
    t_diverged : s, time of divergence (NaN if none).
    nfev : right-hand-side evaluations.
    """

    t: np.ndarray
    x: np.ndarray
    success: bool = True
    message: str = "ok"
    t_diverged: float = float("nan")
    nfev: int = 0
    model: str = "appendix_a"
    schedule: Schedule = field(default_factory=Schedule)


def _diverged(t, y):
    return DIVERGENCE_BOUND - np.max(np.abs(y[:5]))


_diverged.terminal = True


def integrate(ap: Airplane, schedule: Schedule, t_end: float = 10.0, model: str = "appendix_a",
              dt_out: float = 0.01, x0: np.ndarray | None = None, rtol: float = RTOL,
              atol: float = ATOL, method: str = "DOP853") -> Trajectory:
    """Integrate (A1)-(A7) for one control schedule with :func:`scipy.integrate.solve_ivp`.

    Parameters
    ----------
    ap : airplane.
    schedule : control inputs (rad, s).
    t_end : s, a whole number of ``dt_out``.
    model : ``"appendix_a"`` (with g/V) or ``"gravity_free"``.
    dt_out : s, output spacing.
    x0 : (7,) initial state; default :func:`initial_state` (straight level trimmed flight).
    rtol, atol : solver tolerances (defaults: see :data:`RTOL`).
    method : any explicit solve_ivp method (``"DOP853"`` is the tested default).

    Returns
    -------
    Trajectory
        On divergence (a state beyond :data:`DIVERGENCE_BOUND`, or a non-finite value, or a
        solver failure) ``success`` is ``False``, ``t_diverged`` is set and the output stops at
        the last grid time before it; nothing is raised.
    """
    gravity = gravity_of(model)
    check_tolerances(rtol, atol)
    t_out = output_grid(t_end, dt_out)
    table = ControlTable([schedule])
    x = initial_state(ap) if x0 is None else np.array(x0, dtype=float)
    # Speed, with the same numbers bit for bit: the state reaches rhs7 as Python floats (a list), not
    # numpy scalars; float arithmetic is the same IEEE double arithmetic, only without numpy's
    # per-operation overhead (rhs7 divides by no state, so no ZeroDivisionError is possible), and the
    # trigonometric functions are numpy's either way.
    bps = [b for b in table.breakpoints[0] if 0 < b < t_end]
    edges = [0.0] + bps + [float(t_out[-1])]
    xs, ts, nfev = [x[:, None]], [t_out[:1]], 0
    ramps = bool(table.has_ramp[0])
    for a, b in zip(edges[:-1], edges[1:]):
        t_mid = 0.5 * (a + b)
        if ramps:
            def f(t, y, t_mid=t_mid):
                da, de, dr = table.values(t, t_mid)
                return rhs7(ap, y.tolist(), float(da[0]), float(de[0]), float(dr[0]), gravity)
        else:
            # without a ramp the controls are constant inside a stretch: ControlTable.values does
            # not depend on the stage time there, so it is evaluated once per stretch, not per call
            da, de, dr = (float(u[0]) for u in table.values(t_mid, t_mid))

            def f(t, y, da=da, de=de, dr=dr):
                return rhs7(ap, y.tolist(), da, de, dr, gravity)

        # grid points strictly after a, up to and including b
        sel = (t_out > a + 1e-12) & (t_out <= b + 1e-12)
        t_eval = np.clip(t_out[sel], a, b)
        if not (t_eval.size and abs(t_eval[-1] - b) < 1e-12):
            t_eval = np.append(t_eval, b)  # to restart the next stretch from b exactly
        sol = solve_ivp(f, (a, b), x, method=method, t_eval=t_eval, rtol=rtol, atol=atol,
                        events=_diverged)
        nfev += sol.nfev
        # a run that stops before its first output time gives empty lists, not (7, 0) arrays
        sol_t = np.asarray(sol.t, dtype=float).reshape(-1)
        sol_y = np.asarray(sol.y, dtype=float).reshape(x.size, sol_t.size)
        on_grid = np.isin(sol_t, t_eval[:int(sel.sum())])
        good = np.all(np.isfinite(sol_y), axis=0)
        xs.append(sol_y[:, on_grid & good])
        ts.append(sol_t[on_grid & good])
        if sol.status != 0 or not good.all():
            t_div = float(sol.t_events[0][0]) if sol.status == 1 and sol.t_events[0].size else (
                float(sol_t[-1]) if sol_t.size else a)
            msg = "diverged" if sol.status == 1 else f"solver failed: {sol.message}"
            return Trajectory(np.concatenate(ts), np.concatenate(xs, axis=1), False,
                              f"{msg} at t = {t_div:.3f} s", t_div, nfev, model, schedule)
        x = sol_y[:, -1]
    return Trajectory(np.concatenate(ts), np.concatenate(xs, axis=1), True, "ok", float("nan"),
                      nfev, model, schedule)


# --------------------------------------------------------------------------------------------
# Many cases: a vectorised DOP853 with a step size per case.
# --------------------------------------------------------------------------------------------
@dataclass
class BatchTrajectory:
    """Time histories of many cases on one output grid.

    Attributes
    ----------
    t : (nt,) output times, s.
    x : (7, nt, n) states (rad/s, rad); NaN after a case diverged.
    success : (n,) bool.
    t_diverged : (n,) s, NaN where the case did not diverge.
    n_steps : (n,) accepted steps per case.
    """

    t: np.ndarray
    x: np.ndarray
    success: np.ndarray
    t_diverged: np.ndarray
    n_steps: np.ndarray
    model: str = "appendix_a"
    schedules: tuple = ()

    def case(self, j: int) -> Trajectory:
        """Case ``j`` as a :class:`Trajectory` (output cut at divergence)."""
        keep = np.all(np.isfinite(self.x[:, :, j]), axis=0)
        ok = bool(self.success[j])
        msg = "ok" if ok else f"diverged at t = {self.t_diverged[j]:.3f} s"
        return Trajectory(self.t[keep], self.x[:, keep, j], ok, msg, float(self.t_diverged[j]), 0,
                          self.model, self.schedules[j] if self.schedules else Schedule())


def integrate_batch(ap: Airplane, schedules: Sequence[Schedule], t_end: float = 10.0,
                    model: str = "appendix_a", dt_out: float = 0.01, x0: np.ndarray | None = None,
                    rtol: float = RTOL, atol: float = ATOL, max_iter: int = 1_000_000,
                    progress=None) -> BatchTrajectory:
    """Integrate (A1)-(A7) for many control schedules at once, one airplane.

    Why a hand-written integrator: ``solve_ivp(vectorized=True)`` only evaluates several *times*
    of one system per call, it does not integrate independent cases; stacking all cases into one
    (7 n)-state system makes every case take the step of the hardest one, mixes the error norms
    of all cases (one case's error is diluted by sqrt(n)), and lets one divergent case stop the
    rest. So this is scipy's own DOP853 (same Butcher tableau and dense output,
    ``scipy.integrate.DOP853.A/B/C/E3/E5/D/A_EXTRA/C_EXTRA``, same error norm and step controller:
    safety 0.9, factors 0.2-10) run on arrays of shape (7, n), with **its own step size,
    acceptance and divergence flag for each case**. Each case is controlled as a lone solve_ivp
    DOP853 run at the same tolerances would be; steps end on the breakpoints of the case's own
    schedule (never straddling a discontinuity) and output comes from DOP853's 7th-order dense
    output on the uniform grid. One iteration is one vectorised 12-stage step over the active
    cases (plus 3 stages for the dense output), so Python overhead is paid once per step for the
    whole batch instead of once per step per case.

    Parameters
    ----------
    ap : airplane.
    schedules : n control schedules (rad, s).
    t_end, dt_out : s; t_end a whole number of dt_out.
    model : ``"appendix_a"`` or ``"gravity_free"``.
    x0 : (7,) or (7, n) initial states; default straight level trimmed flight.
    rtol, atol : per-case tolerances (scipy's meaning).
    max_iter : safety cap on iterations (cases still running are reported as failed).
    progress : optional callable ``progress(fraction_done)``, called every 50 iterations.

    Returns
    -------
    BatchTrajectory
        Divergent cases (a state beyond :data:`DIVERGENCE_BOUND`, non-finite values, or a step
        below 1e-12 s) are flagged with their time and hold NaN from there on; the others carry on.
    """
    gravity = gravity_of(model)
    check_tolerances(rtol, atol)
    n = len(schedules)
    if n == 0:
        raise ArgumentError("integrate_batch needs at least one schedule, got none")
    t_out = output_grid(t_end, dt_out)
    nt = t_out.size
    if 7 * nt * n > MAX_BATCH_VALUES:
        raise ArgumentError(f"{n} cases x {nt} output samples is too large for one batch "
                         f"(7 x samples x cases must stay below {MAX_BATCH_VALUES:.0e}); split it or raise dt_out")
    T = float(t_out[-1])
    table = ControlTable(schedules)
    if x0 is None:
        y = initial_state(ap, n)
    else:
        y = np.array(x0, dtype=float)
        y = np.repeat(y[:, None], n, axis=1) if y.ndim == 1 else y.copy()
    A, B, C, E3, E5 = DOP853.A, DOP853.B, DOP853.C, DOP853.E3, DOP853.E5
    A_X, C_X, D = DOP853.A_EXTRA, DOP853.C_EXTRA, DOP853.D
    ns = DOP853.n_stages
    expo = -1.0 / (DOP853.error_estimator_order + 1)

    # Stretches of each case: 0, its own breakpoints, t_end. Steps end on every edge.
    edges = []
    for sched in schedules:
        bp = np.array(sched.breakpoints(), dtype=float)
        edges.append(np.concatenate([[0.0], bp[(bp > 0) & (bp < T)], [T]]))
    n_edge = max(len(e) for e in edges)
    edge_arr = np.full((n, n_edge + 1), np.inf)
    for j, e in enumerate(edges):
        edge_arr[j, :len(e)] = e
    k_edge = np.ones(n, dtype=int)  # index of the edge ending the current stretch

    # Controls are linear inside a stretch: u(s) = u0 + slope (s - t0), exact for every shape.
    u0 = np.zeros((3, n))
    slope = np.zeros((3, n))
    t0 = np.zeros(n)

    def enter_stretch(cases):
        a = edge_arr[cases, k_edge[cases] - 1]
        b = edge_arr[cases, k_edge[cases]]
        mid = 0.5 * (a + b)
        ta, tb = a + (b - a) / 3, a + 2 * (b - a) / 3
        ua = np.array(table.values(ta, mid, cases))
        ub = np.array(table.values(tb, mid, cases))
        t0[cases] = ta
        u0[:, cases] = ua
        slope[:, cases] = (ub - ua) / (tb - ta)

    all_cases = np.arange(n)
    enter_stretch(all_cases)

    def fun(s, yy, cases):
        u = u0[:, cases] + slope[:, cases] * (s - t0[cases])
        return rhs7(ap, yy, u[0], u[1], u[2], gravity)

    X = np.full((7, nt, n), np.nan)
    X[:, 0, :] = y
    t = np.zeros(n)
    k_out = np.ones(n, dtype=int)  # next grid index to fill
    h_nat = np.full(n, min(1e-3, dt_out))  # controller's step, not shortened by edges
    success = np.ones(n, dtype=bool)
    t_div = np.full(n, np.nan)
    n_steps = np.zeros(n, dtype=int)
    f = fun(t, y, all_cases)
    K = np.empty((ns + 4, 7, n))
    idx = all_cases
    it = 0
    while idx.size and it < max_iter:
        it += 1
        m = idx.size
        ti, yi = t[idx], y[:, idx]
        t_edge = edge_arr[idx, k_edge[idx]]
        clipped = h_nat[idx] >= t_edge - ti
        h = np.where(clipped, t_edge - ti, h_nat[idx])
        Ki = K[:, :, :m]
        Ki[0] = f[:, idx]
        for s in range(1, ns):
            dy = np.tensordot(A[s, :s], Ki[:s], axes=1) * h
            Ki[s] = fun(ti + C[s] * h, yi + dy, idx)
        y_new = yi + h * np.tensordot(B, Ki[:ns], axes=1)
        t_new = np.where(clipped, t_edge, ti + h)
        f_new = fun(t_new, y_new, idx)
        Ki[ns] = f_new
        scale = atol + np.maximum(np.abs(yi), np.abs(y_new)) * rtol
        e5 = np.sum((np.tensordot(E5, Ki[:ns + 1], axes=1) / scale) ** 2, axis=0)
        e3 = np.sum((np.tensordot(E3, Ki[:ns + 1], axes=1) / scale) ** 2, axis=0)
        denom = e5 + 0.01 * e3
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            err = np.where(denom > 0, h * e5 / np.sqrt(denom * 7), 0.0)
            finite = np.all(np.isfinite(y_new), axis=0) & np.isfinite(err)
            accept = finite & (err < 1.0)
            safe_err = np.where(finite & (err > 0), err, 1.0)
            grow = np.where(err == 0, 10.0, np.minimum(10.0, 0.9 * safe_err ** expo))
            shrink = np.where(finite, np.maximum(0.2, 0.9 * safe_err ** expo), 0.2)
        # a step cut short to land on an edge does not lower the controller's step
        h_acc = np.where(clipped, np.maximum(h_nat[idx], h * grow), h * grow)
        h_nat[idx] = np.where(accept, h_acc, h * shrink)

        if accept.any():
            a_loc = np.flatnonzero(accept)
            acc = idx[a_loc]
            # dense output on the grid points inside (t, t_new]
            k_hi = np.searchsorted(t_out, t_new[a_loc] + 1e-12, side="right") - 1
            n_pts = k_hi - k_out[acc] + 1
            has = n_pts > 0
            if has.any():
                dl, dc = a_loc[has], acc[has]
                hh, yo, yn = h[dl], yi[:, dl], y_new[:, dl]
                Kd = K[:, :, dl]  # fancy indexing copies: the stages of these cases only
                for s, (arow, c) in enumerate(zip(A_X, C_X), start=ns + 1):
                    dy = np.tensordot(arow[:s], Kd[:s], axes=1) * hh
                    Kd[s] = fun(ti[dl] + c * hh, yo + dy, dc)
                dY = yn - yo
                F = [dY, hh * Kd[0] - dY, 2 * dY - hh * (Kd[ns] + Kd[0])]
                F += list(hh * np.tensordot(D, Kd, axes=1))
                npt = n_pts[has]
                for q in range(int(npt.max())):
                    sel = np.flatnonzero(npt > q)
                    kq = k_out[dc[sel]] + q
                    x = (t_out[kq] - ti[dl[sel]]) / hh[sel]
                    yq = np.zeros((7, sel.size))
                    for i, Fi in enumerate(reversed(F)):
                        yq += Fi[:, sel]
                        yq *= x if i % 2 == 0 else 1 - x
                    yq += yo[:, sel]
                    on_end = np.abs(t_out[kq] - t_new[dl[sel]]) < 1e-12
                    yq[:, on_end] = yn[:, sel[on_end]]
                    X[:, kq, dc[sel]] = yq
                k_out[dc] += npt
            t[acc] = t_new[a_loc]
            y[:, acc] = y_new[:, a_loc]
            f[:, acc] = f_new[:, a_loc]
            n_steps[acc] += 1
            # landing on an edge starts a new stretch: new control line, f again from there
            landed = acc[clipped[a_loc]]
            if landed.size:
                k_edge[landed] += 1
                nb = landed[np.isfinite(edge_arr[landed, k_edge[landed]])]
                if nb.size:
                    enter_stretch(nb)
                    f[:, nb] = fun(t[nb], y[:, nb], nb)
        big = np.zeros(m, dtype=bool)
        big[accept] = np.max(np.abs(y_new[:5, accept]), axis=0) > DIVERGENCE_BOUND
        bad = idx[~finite | big | (h_nat[idx] < 1e-12)]
        if bad.size:
            success[bad] = False
            t_div[bad] = t[bad]
            X[:, :, bad] = np.where(np.arange(nt)[:, None] < k_out[bad], X[:, :, bad], np.nan)
        running = success[idx] & np.isfinite(edge_arr[idx, k_edge[idx]])
        idx = idx[running]
        if progress is not None and it % 50 == 0:
            progress(float(np.mean(t) / T))
    if idx.size:  # iteration cap reached
        success[idx] = False
        t_div[idx] = t[idx]
    return BatchTrajectory(t_out, X, success, t_div, n_steps, model, tuple(schedules))
