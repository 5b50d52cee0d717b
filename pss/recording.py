"""Rerun recordings (.rrd) of simulated cases: one file per case, every simulator side by side.

Entity layout (time line ``time``, seconds from the start of the manoeuvre)::

    /plots/<var>/<simulator>      scalar series, var in p, q, r [rad/s], alpha, beta, phi, theta [deg]
    /plots/<var>/pss/<label>      PSS state of every branch at the case's controls (flat reference line;
                                  label = branch, stability, and "held" or "after pulse")
    /attitude/<simulator>         Transform3D: attitude from (phi, theta) with psi = 0 (the model has no
                                  heading state); its child ``airframe`` is a simple box body (Boxes3D)

A default blueprint opens on p, alpha, beta over time plus the 3D attitude. Data are logged in bulk with
``send_columns`` (one call per series), never per sample. Open with ``rerun FILE.rrd``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

VARS = {"p": "p", "q": "q", "r": "r", "alpha": "alpha_deg", "beta": "beta_deg", "phi": "phi_deg",
        "theta": "theta_deg"}
UNITS = {"p": "rad/s", "q": "rad/s", "r": "rad/s", "alpha": "deg", "beta": "deg", "phi": "deg",
         "theta": "deg"}
# PSS columns for the reference lines (the PSS has no bank angle, and theta is not a PSS state)
PSS_VARS = {"p": "p", "q": "q", "r": "r", "alpha": "alpha_deg", "beta": "beta_deg"}
COLORS = {"appendix_a": (31, 119, 180), "gravity_free": (44, 160, 44), "jsbsim": (214, 39, 40)}


def _color(name: str) -> tuple[int, int, int]:
    for k, c in COLORS.items():
        if name.startswith(k):
            return c
    return (127, 127, 127)


def _attitude_quaternions(phi_rad: np.ndarray, theta_rad: np.ndarray) -> np.ndarray:
    """Body-to-local-level rotation, 3-2-1 Euler angles with psi = 0, as (x, y, z, w) quaternions."""
    from scipy.spatial.transform import Rotation

    zeros = np.zeros_like(phi_rad)
    return Rotation.from_euler("ZYX", np.column_stack([zeros, theta_rad, phi_rad])).as_quat()


def _label(row: pd.Series, i: int) -> str:
    br = row.get("branch")
    name = str(br) if br is not None and str(br) not in ("", "nan", "None") else f"#{i}"
    if bool(row.get("stable", False)):
        stab = "stable"
    elif bool(row.get("attractor", False)):
        stab = "attractor"
    else:
        stab = "unstable"
    return f"{name} {stab} ({row.get('at', 'held')})"


def write_case(path: str | Path, ap, histories: dict[str, pd.DataFrame], pss_states: pd.DataFrame | None,
               title: str = "") -> Path:
    """Write one case's recording.

    Parameters
    ----------
    path : output .rrd file (written to a temporary name, then moved into place).
    ap : the airplane (its name and span size the body).
    histories : simulator name -> DataFrame with t [s], p, q, r [rad/s], alpha_deg, beta_deg, phi_deg,
        theta_deg (the :func:`pss.simulate` columns).
    pss_states : PSS solutions at the case's controls (``pss.solve`` columns, plus optional ``at`` and
        ``branch``), or None.
    """
    import rerun as rr
    import rerun.blueprint as rrb

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.stem + ".tmp.rrd")
    rec = rr.RecordingStream("pss", recording_id=path.stem)
    rec.save(tmp, default_blueprint=_blueprint(rrb, list(histories)))
    rec.log("/", rr.TextDocument(f"# {title}\n\nairplane {ap.name}; simulators: {', '.join(histories)}",
                                 media_type="text/markdown"), static=True)
    t_max = max([float(df["t"].iloc[-1]) for df in histories.values() if len(df)] or [1.0])
    for sim, df in histories.items():
        if not len(df):
            continue
        t = df["t"].to_numpy(float)
        idx = [rr.TimeColumn("time", duration=t)]
        for var, col in VARS.items():
            if col not in df:
                continue
            ent = f"/plots/{var}/{sim}"
            rec.log(ent, rr.SeriesLines(colors=[_color(sim)], names=[f"{sim} [{UNITS[var]}]"], widths=[2.0]),
                    static=True)
            rec.send_columns(ent, indexes=idx, columns=rr.Scalars.columns(scalars=df[col].to_numpy(float)))
        quat = _attitude_quaternions(np.radians(df["phi_deg"].to_numpy(float)),
                                     np.radians(df["theta_deg"].to_numpy(float)))
        k = list(histories).index(sim)
        span = float(getattr(getattr(ap, "geometry", None), "span_ft", None) or 36.0)
        rec.log(f"/attitude/{sim}", rr.Transform3D(translation=[0.0, 1.6 * span * k, 0.0]), static=True)
        rec.send_columns(f"/attitude/{sim}/airframe", indexes=idx,
                         columns=rr.Transform3D.columns(quaternion=quat))
        rec.log(f"/attitude/{sim}/airframe/body", _body(rr, span, _color(sim)), static=True)
    rec.log("/attitude", rr.ViewCoordinates.RIGHT_HAND_Z_DOWN, static=True)  # body axes x fwd, y right, z down
    if pss_states is not None and len(pss_states):
        t_ref = np.array([0.0, t_max])
        for i, (_, row) in enumerate(pss_states.iterrows()):
            lab = _label(row, i)
            stable = bool(row.get("stable", False)) or bool(row.get("attractor", False))
            for var, col in PSS_VARS.items():
                if col not in row:
                    continue
                ent = f"/plots/{var}/pss/{i}"
                rec.log(ent, rr.SeriesLines(colors=[(0, 0, 0) if stable else (150, 150, 150)],
                                            names=[f"PSS {lab}"], widths=[1.0]), static=True)
                rec.send_columns(ent, indexes=[rr.TimeColumn("time", duration=t_ref)],
                                 columns=rr.Scalars.columns(scalars=np.full(2, float(row[col]))))
    rec.flush()
    rec.disconnect()
    tmp.replace(path)
    return path


def _body(rr, span: float, color) -> object:
    """Fuselage, wing and fin as three boxes (body axes: x forward, y right, z down), in feet."""
    L = 1.3 * span
    return rr.Boxes3D(centers=[[0, 0, 0], [-0.05 * L, 0, 0], [-0.42 * L, 0, -0.08 * L]],
                      half_sizes=[[L / 2, 0.04 * L, 0.04 * L], [0.12 * L, span / 2, 0.01 * L],
                                  [0.06 * L, 0.01 * L, 0.08 * L]],
                      colors=[color, color, color], fill_mode="solid")


def _blueprint(rrb, sims: list[str]):
    def ts(var):
        return rrb.TimeSeriesView(origin=f"/plots/{var}", name=f"{var} [{UNITS[var]}]")

    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(ts("p"), ts("alpha"), ts("beta")),
            rrb.Vertical(rrb.Spatial3DView(origin="/attitude", name="attitude (psi = 0)"),
                         rrb.Tabs(ts("q"), ts("r"), ts("phi"), ts("theta")), row_shares=[2, 1]),
            column_shares=[3, 2]),
        collapse_panels=True)


def read_recording(path: str | Path) -> dict[str, pd.DataFrame]:
    """Read an .rrd back: entity path -> DataFrame of its columns (time in s where time-indexed).

    Used by the tests and by anyone checking a recording without the viewer.
    """
    import rerun as rr

    store = rr.chunk.RrdReader(str(path)).stream().collect()
    out: dict[str, list[pd.DataFrame]] = {}
    for ch in store.stream():
        tbl = ch.to_record_batch().to_pandas()
        tbl = tbl.drop(columns=[c for c in tbl.columns if c.startswith("rerun.controls")])
        if "time" in tbl:
            tbl["time"] = pd.to_timedelta(tbl["time"]).dt.total_seconds()
        out.setdefault(ch.entity_path, []).append(tbl)
    return {k: pd.concat(v, ignore_index=True) for k, v in out.items()}


def blueprint_count(path: str | Path) -> int:
    """Number of blueprint stores in the file (1 when a default blueprint was saved)."""
    import rerun as rr

    return len(rr.chunk.RrdReader(str(path)).blueprints())
