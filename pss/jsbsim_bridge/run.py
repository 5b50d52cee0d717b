"""Run an exported JSBSim model through an input schedule.

Integration: JSBSim's fixed-step integrators at ``rate_hz`` (default 200 Hz, dt = 5 ms), with
third-order Adams-Bashforth (AB3) for the body rates and velocities and AB3 for position and
attitude (JSBSim's default is first-order rectangular Euler for the rotational rates at 120 Hz).
Why: fighter modes of a few rad/s (Table 1's omega_theta, omega_psi <= 4.4 rad/s; roll
subsidence alike) give |lambda dt| of a few 1e-2, far inside AB3's stability region, and the
higher-order local error makes the integration error negligible next to the modelling
differences we want to measure (exact vs small-angle kinematics, speed hold). JSBSim evaluates
``aero/alphadot-rad_sec`` from the previous step's accelerations, a one-step lag of first order
in dt. Both errors together, measured against an AB4 run at 800 Hz, are ~1e-5 of the roll rate
for da = 0.5 deg (tests/test_jsbsim_run.py::test_200_hz_ab3_is_converged); Euler at 100 Hz is
~5e-3, 500 times worse, at half the cost. 200 Hz is also a whole multiple of the default
100 Hz output rate.

The FGFDMExec is built inside :func:`simulate_jsbsim` (it cannot be pickled, so each worker
process builds its own) and all JSBSim console output is captured, not printed.
"""

from __future__ import annotations

import math
import tempfile
import warnings
from pathlib import Path

import numpy as np

from ..core.model.airplane import Airplane
from ..core.model.inputs import Schedule
from ..core.simulate.integrate import DIVERGENCE_BOUND, Trajectory
from ..core.simulate.jump import bank_times
from ..airplane_file import safe_name
from ..paths import inside
from .common import (CONTROL_PROPS, DEFAULT_INTEGRATOR, DEFAULT_RATE_HZ, INTEGRATOR_CODES, PLANET_RADIUS_FT,
                     SPEED_HOLD_PROP, TRIM_PROPS, JSBSimError, quiet_jsbsim)
from .export import aircraft_xml

#: The committed JSBSim root of the built-in airplanes (repository checkout only).
COMMITTED_ROOT = Path(__file__).resolve().parents[2] / "jsbsim_models"

_OUT_PROPS = ("velocities/p-rad_sec", "velocities/q-rad_sec", "velocities/r-rad_sec",
              "aero/alpha-rad", "aero/beta-rad", "attitude/phi-rad", "attitude/theta-rad",
              "velocities/vt-fps", "position/h-sl-ft")
COLUMNS = ("t", "p", "q", "r", "alpha_deg", "beta_deg", "phi_deg", "theta_deg", "V_fps", "h_ft")


def _builtin_committed_root(ap: Airplane, text: str) -> Path | None:
    """The committed root if ``ap`` is a built-in airplane whose committed model is this text."""
    name = safe_name(ap.name)
    path = COMMITTED_ROOT / "aircraft" / name / f"{name}.xml"
    try:
        return COMMITTED_ROOT if path.read_bytes() == text.encode("utf-8") else None
    except OSError:
        return None


#: Generated roots of this process, by model text; removed when the process exits.
_GENERATED_ROOTS: dict[tuple[str, str], tempfile.TemporaryDirectory] = {}


def _model_root(ap: Airplane, text: str) -> Path:
    """A JSBSim root holding exactly ``text`` as the model of ``ap``.

    The committed root for an unchanged built-in airplane; otherwise a per-process temporary
    root (one per distinct model text, reused by later runs, deleted at exit).
    """
    root = _builtin_committed_root(ap, text)
    if root is not None:
        return root
    key = (ap.name, text)
    if key not in _GENERATED_ROOTS:
        tmp = tempfile.TemporaryDirectory(prefix="pss-jsbsim-")
        name = safe_name(ap.name)
        folder = inside(tmp.name, Path("aircraft", name))
        folder.mkdir(parents=True)
        (folder / f"{name}.xml").write_bytes(text.encode("utf-8"))
        _GENERATED_ROOTS[key] = tmp
    return Path(_GENERATED_ROOTS[key].name)


def build_fdm(ap: Airplane, rate_hz: float = DEFAULT_RATE_HZ, integrator: str = DEFAULT_INTEGRATOR,
              speed_hold: bool = True, log=None):
    """Load the JSBSim model of ``ap`` and set integrator, rate and speed hold (IC: :func:`set_trim_ic`).

    Uses the committed model under ``jsbsim_models/`` when ``ap`` is a built-in airplane and
    unchanged (its generated XML equals the committed file byte for byte); otherwise the model
    is generated into a per-process temporary root (see :func:`_model_root`).
    Must be called inside :func:`quiet_jsbsim`.
    """
    import jsbsim

    if integrator not in INTEGRATOR_CODES:
        raise ValueError(f"integrator must be one of {sorted(INTEGRATOR_CODES)}, got {integrator!r}")
    if not rate_hz > 0:
        raise ValueError(f"rate_hz must be positive, got {rate_hz!r}")
    root = _model_root(ap, aircraft_xml(ap))
    fdm = jsbsim.FGFDMExec(str(root))
    fdm.set_debug_level(0)
    try:
        ok = fdm.load_model(safe_name(ap.name))
    except jsbsim.BaseError as err:
        raise JSBSimError(f"JSBSim could not load the model of airplane {ap.name!r}: {err}") from None
    if not ok:
        msg = log.errors() if log is not None else ""
        raise JSBSimError(f"JSBSim could not load the model of airplane {ap.name!r}:\n{msg}")
    fdm.set_dt(1.0 / rate_hz)
    code = INTEGRATOR_CODES[integrator]
    for prop in ("rate/rotational", "rate/translational", "position/rotational",
                 "position/translational"):
        fdm[f"simulation/integrator/{prop}"] = code
    fdm[SPEED_HOLD_PROP] = 1.0 if speed_hold else 0.0
    return fdm


def set_trim_ic(fdm, controls=(0.0, 0.0, 0.0)) -> None:
    """Initial condition: the model's stored trim (level flight at alpha0, V0, h0; phi = 0).

    Wings level, beta = 0, theta = theta0, heading north (JSBSim's default psi = 0) from
    latitude and longitude 0; p = r = 0 and
    q = -V cos(gamma0)/(R + h0), the pitch rate of level flight round the planet (3e-5 rad/s).
    """
    trim = {k: fdm[f"pss/trim/{k}"] for k in TRIM_PROPS}
    V, a, th = trim["vt-fps"], trim["alpha-rad"], trim["theta-rad"]
    # level flight along a great circle pitches the body at -V/r: start on that steady motion
    q0 = -V * math.cos(th - a) / (PLANET_RADIUS_FT + trim["h-sl-ft"])
    for name, value in (("ic/h-sl-ft", trim["h-sl-ft"]), ("ic/lat-gc-rad", 0.0),
                        ("ic/long-gc-rad", 0.0), ("ic/phi-rad", 0.0), ("ic/theta-rad", th),
                        ("ic/u-fps", V * math.cos(a)), ("ic/v-fps", 0.0), ("ic/w-fps", V * math.sin(a)),
                        ("ic/p-rad_sec", 0.0), ("ic/q-rad_sec", q0), ("ic/r-rad_sec", 0.0)):
        fdm[name] = value
    for prop, value in zip(CONTROL_PROPS.values(), controls):
        fdm[prop] = value
    fdm.run_ic()
    qbar = fdm["aero/qbar-psf"]
    if abs(qbar / trim["qbar-psf"] - 1.0) > 1e-6:
        raise JSBSimError(
            f"JSBSim's dynamic pressure at the trim altitude is {qbar!r} psf, the model was made "
            f"for {trim['qbar-psf']!r} psf: the model is stale for this JSBSim version; regenerate it "
            "with `pss export-jsbsim`")


def run_loop(fdm, schedule: Schedule, t_end: float, dt_out: float, rate_hz: float):
    """Step ``fdm`` from t = 0 to ``t_end``.

    Returns ``(samples, t_diverged)``: samples (n, 10) in the order of :data:`COLUMNS` (angles in
    rad, phi wrapped as JSBSim gives it), cut after the first sample that is non-finite or has a
    body rate beyond :data:`pss.core.simulate.integrate.DIVERGENCE_BOUND`; ``t_diverged`` is that sample's
    time, or NaN. Controls are set before each step to the schedule's value at the step's start
    time. Property nodes are resolved once, so the loop does no name look-ups.
    """
    steps_per_out = dt_out * rate_hz
    k = int(round(steps_per_out))
    if k < 1 or abs(steps_per_out - k) > 1e-9:
        raise ValueError(f"dt_out ({dt_out!r} s) must be a whole number of JSBSim steps "
                         f"(rate {rate_hz!r} Hz)")
    if not t_end > 0:
        raise ValueError(f"t_end must be positive, got {t_end!r}")
    n_out = int(round(t_end / dt_out))
    n_steps = n_out * k
    dt = 1.0 / rate_hz
    t_steps = np.arange(n_steps) * dt
    da, de, dr = schedule.controls(t_steps)
    pm = fdm.get_property_manager()
    ctl_nodes, ctl_values = [], []
    for prop, values in zip(CONTROL_PROPS.values(), (da, de, dr)):
        if np.any(values != 0.0):  # untouched controls stay at their declared 0
            ctl_nodes.append(pm.get_node(prop))
            ctl_values.append(values.tolist())
    getters = [pm.get_node(p).get_double_value for p in _OUT_PROPS]
    setters = [node.set_double_value for node in ctl_nodes]
    bound = DIVERGENCE_BOUND
    # rates (p, q, r) finite and bounded, airspeed (vt-fps, index 7) positive; NaN fails every "<"
    return sample_run(fdm, setters, ctl_values, getters, n_out, k, dt_out,
                      lambda v: abs(v[0]) < bound and abs(v[1]) < bound and abs(v[2]) < bound and v[7] > 0.0)


def sample_run(fdm, setters, values, getters, n_out: int, k: int, dt_out: float, alive):
    """Step ``fdm`` ``n_out * k`` times, calling ``setters[j](values[j][i])`` before step ``i``, and
    sample ``getters`` every ``k`` steps into rows (t s, *values). The run stops at the first sample
    for which ``alive(values)`` is false.

    Returns
    -------
    (rows (n, 1 + len(getters)), t_diverged s or NaN)
    """
    run = fdm.run
    out = np.empty((n_out + 1, 1 + len(getters)))
    out[0, 0] = 0.0
    out[0, 1:] = [g() for g in getters]
    row = 1
    for i in range(n_out * k):
        for s, v in zip(setters, values):
            s(v[i])
        run()
        if (i + 1) % k == 0:
            vals = [g() for g in getters]
            out[row, 0] = row * dt_out
            out[row, 1:] = vals
            row += 1
            if not alive(vals):
                return out[:row], (row - 1) * dt_out
    return out, float("nan")


def jsbsim_trajectory(data: np.ndarray, ap: Airplane, model: str, schedule: Schedule,
                      t_div: float) -> tuple[Trajectory, dict]:
    """The one conversion of JSBSim rows (t, p, q, r, alpha, beta, phi, theta rad, V, h) to the
    integrators' states: a :class:`pss.core.simulate.integrate.Trajectory` (x in rad/s and rad, dalpha =
    alpha - ``ap.alpha0``, phi unwrapped so whole rolls count) and the extra outputs
    {"V_fps": ..., "h_ft": ...} (ft/s, ft)."""
    t = data[:, 0].copy()
    x = data[:, 1:8].T.copy()
    x[3] -= ap.alpha0
    x[5] = np.unwrap(x[5])
    ok = math.isnan(t_div)
    tr = Trajectory(t, x, ok, "ok" if ok else f"diverged at t = {t_div:.3f} s", float(t_div), 0, model, schedule)
    return tr, {"V_fps": data[:, 8].copy(), "h_ft": data[:, 9].copy()}


def jsbsim_frame(data: np.ndarray, name: str, ap, model: str, schedule: Schedule, t_div: float,
                 speed_hold: bool) -> pd.DataFrame:
    """The simulators' common frame from JSBSim rows (t, p, q, r, alpha, beta, phi, theta rad, V, h):
    phi unwrapped (whole rolls count), angles in degrees, and the attrs every simulator sets."""
    import pandas as pd  # lazy, as in simulate_jsbsim (start-up time of the command line)

    data[:, 6] = np.unwrap(data[:, 6])
    bt = bank_times(data[:, 0], data[:, 6])
    data[:, 4:8] = np.degrees(data[:, 4:8])
    df = pd.DataFrame(data, columns=list(COLUMNS), copy=False)
    df.attrs["bank_times"] = bt
    df.attrs["airplane"] = name
    if ap is not None:
        df.attrs["airplane_object"] = ap  # so detect_jump(df) judges this airplane, not a reloaded one
    df.attrs["model"] = model
    df.attrs["schedule"] = schedule
    ok = math.isnan(t_div)
    df.attrs["success"] = ok
    df.attrs["message"] = "ok" if ok else f"diverged at t = {t_div:.3f} s"
    df.attrs["t_diverged"] = t_div
    if not ok:
        warnings.warn(f"{name}, {model}: diverged at t = {t_div:.3f} s", RuntimeWarning, stacklevel=3)
    df.attrs["speed_hold"] = bool(speed_hold)
    return df


def run_jsbsim(ap: Airplane, schedule: Schedule, t_end: float, dt_out: float = 0.01,
               speed_hold: bool = True, rate_hz: float = DEFAULT_RATE_HZ,
               integrator: str = DEFAULT_INTEGRATOR) -> tuple[np.ndarray, float]:
    """The JSBSim run of :func:`simulate_jsbsim`, as rows (t s, p, q, r rad/s, alpha, beta, phi,
    theta rad with phi wrapped as JSBSim gives it, V ft/s, h ft) and the divergence time (s, NaN)."""
    with quiet_jsbsim() as log:
        fdm = build_fdm(ap, rate_hz, integrator, speed_hold, log)
        da0, de0, dr0 = (float(x) for x in schedule.controls(0.0))
        set_trim_ic(fdm, (da0, de0, dr0))
        data, t_div = run_loop(fdm, schedule, t_end, dt_out, rate_hz)
        del fdm
    return data, t_div


def simulate_jsbsim(ap: Airplane, schedule: Schedule, t_end: float, dt_out: float = 0.01,
                    speed_hold: bool = True, rate_hz: float = DEFAULT_RATE_HZ,
                    integrator: str = DEFAULT_INTEGRATOR):
    """Time history of the full 6-DOF JSBSim model of ``ap`` under ``schedule``.

    Parameters
    ----------
    ap : airplane (needs geometry).
    schedule : control inputs, rad, from trim (same schedules as the Appendix A integrators).
    t_end : s. dt_out : output interval, s (a whole number of JSBSim steps).
    speed_hold : hold V with a force along the velocity (default) or let the airplane slow down.
    rate_hz : JSBSim integration rate, Hz. integrator : "ab3" (default), "ab4", "ab2",
        "trapezoidal" or "euler", used for rates and positions alike.

    Returns
    -------
    pandas.DataFrame with columns t (s), p, q, r (rad/s, body axes), alpha_deg, beta_deg,
    phi_deg, theta_deg (deg; alpha is the total, principal-axis angle of attack; phi is
    unwrapped so whole rolls count), V_fps (true airspeed) and h_ft (altitude above sea level);
    ``df.attrs["bank_times"]`` maps 90, 180, 270, 360 to the first time |phi| reaches that many
    degrees, NaN if never (:func:`pss.core.simulate.jump.bank_times`, the integrators' definition).
    """
    data, t_div = run_jsbsim(ap, schedule, t_end, dt_out, speed_hold, rate_hz, integrator)
    # JSBSim wraps phi to (-180, 180]; unwrap it so that whole rolls count, as the integrators do
    df = jsbsim_frame(data, ap.name, ap, "jsbsim", schedule, t_div, speed_hold)
    df.attrs["rate_hz"] = float(rate_hz)
    df.attrs["integrator"] = integrator
    return df
