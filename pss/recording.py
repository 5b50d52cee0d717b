"""Rerun recordings (.rrd) of simulated cases: one file per case, every simulator side by side.

Entity layout (time line ``time``, seconds from the start of the manoeuvre)::

    /plots/<var>/<simulator>      scalar series, var in p, q, r [deg/s, as the paper plots them; the
                                  histories and tables keep rad/s], alpha, beta, phi, theta [deg]
    /plots/<var>/pss/<label>      PSS state of every branch at the case's controls (flat reference line;
                                  label = branch, stability, and "held" or "after pulse"; one colour per
                                  branch label)
    /plots/controls/<da|de|dr>    the control inputs over time, deg
    /events/<simulator>           TextLog at the jump onset and at 90/180/270/360 deg of bank (the
                                  viewer shows them as marks on the timeline); also points on /plots/p
    /verdict                      the verdict of every simulator as text (static)
    /attitude/<simulator>         Transform3D: attitude from (phi, theta) with psi = 0 (the model has no
                                  heading state); its child ``airframe`` is a simple box body (Boxes3D)

A default blueprint opens on p, alpha, beta, the controls over time plus the 3D attitude, with the
camera framing every airframe. :func:`write_campaign` puts many cases into one file, each under
``/cases/<name>/`` with the same layout and one blueprint tab per case, to step from case to case. Data are logged in bulk with
``send_columns`` (one call per series), never per sample. Open with ``rerun FILE.rrd``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
from scipy.spatial.transform import Rotation

from .core.simulate.jump import bank_times
from .simulators import SIMULATORS, base_of

VARS = {"p": "p", "q": "q", "r": "r", "alpha": "alpha_deg", "beta": "beta_deg", "phi": "phi_deg",
        "theta": "theta_deg"}
UNITS = {"controls": "deg", "p": "deg/s", "q": "deg/s", "r": "deg/s", "alpha": "deg", "beta": "deg", "phi": "deg",
         "theta": "deg"}
# PSS columns for the reference lines (the PSS has no bank angle, and theta is not a PSS state)
PSS_VARS = {"p": "p", "q": "q", "r": "r", "alpha": "alpha_deg", "beta": "beta_deg"}
#: factor from the history column to the logged value: rates are shown in deg/s, as the paper plots them
SCALE = {"p": 180.0 / np.pi, "q": 180.0 / np.pi, "r": 180.0 / np.pi}
#: line colours (0-255) of the simulators (pss.simulators)
COLORS = {s.name: s.recording_rgb for s in SIMULATORS}
#: line widths (px): Appendix A wide, JSBSim narrow, so that where the two lie on top of each other both
#: stay visible (the report's figures do the same with a dashed JSBSim line)
WIDTHS = {s.name: s.rerun_width for s in SIMULATORS}


def _width(name: str) -> float:
    sim = base_of(name, sep="")
    return sim.rerun_width if sim is not None else 2.0


def _color(name: str) -> tuple[int, int, int]:
    sim = base_of(name, sep="")
    return sim.recording_rgb if sim is not None else (127, 127, 127)


def _attitude_quaternions(phi_rad: np.ndarray, theta_rad: np.ndarray) -> np.ndarray:
    """Body-to-local-level rotation, 3-2-1 Euler angles with psi = 0, as (x, y, z, w) quaternions."""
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


CONTROL_COLORS = {"da": (31, 119, 180), "de": (214, 39, 40), "dr": (44, 160, 44)}
BRANCH_COLORS = [(0, 0, 0), (230, 120, 0), (120, 60, 200), (0, 150, 150), (200, 0, 120), (120, 120, 0),
                 (90, 90, 90), (0, 90, 200)]
ROMAN = ["I", "II", "III", "IV", "V", "VI", "VII", "VIII", "IX", "X"]


def branch_color(label: str) -> tuple[int, int, int]:
    """A fixed colour per PSS branch label (I black, II orange, III purple, ...); unknown labels grey."""
    base = str(label).split("/")[0].strip()
    if base in ROMAN:
        return BRANCH_COLORS[ROMAN.index(base) % len(BRANCH_COLORS)]
    return (150, 150, 150)


def control_series(controls: dict, t_end: float) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """(t, value in deg) of da, de, dr: constant, or the aileron held for ``pulse_s`` then centred."""
    out = {}
    pulse = controls.get("pulse_s")
    for name in ("da", "de", "dr"):
        v = float(controls.get(f"{name}_deg", 0.0) or 0.0)
        if name == "da" and pulse is not None and 0 < float(pulse) < t_end:
            pz = float(pulse)
            out[name] = (np.array([0.0, pz, pz + 1e-6, t_end]), np.array([v, v, 0.0, 0.0]))
        else:
            out[name] = (np.array([0.0, t_end]), np.array([v, v]))
    return out


def write_case(path: str | Path, ap, histories: dict[str, pd.DataFrame], pss_states: pd.DataFrame | None,
               title: str = "", *, controls: dict | None = None, verdicts: dict | None = None) -> Path:
    """Write one case's recording.

    Parameters
    ----------
    path : output .rrd file (written to a temporary name, then moved into place).
    ap : the airplane (its name and span size the body).
    histories : simulator name -> DataFrame with t [s], p, q, r [rad/s], alpha_deg, beta_deg, phi_deg,
        theta_deg (the :func:`pss.simulate` columns).
    pss_states : PSS solutions at the case's controls (``pss.solve`` columns, plus optional ``at`` and
        ``branch``), or None.
    controls : ``da_deg``, ``de_deg``, ``dr_deg``, ``pulse_s`` (None = constant), logged as series.
    verdicts : simulator name -> {"text": verdict sentence, "onset_s": jump onset or NaN}.
    """
    import rerun as rr
    import rerun.blueprint as rrb

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.stem + ".tmp.rrd")
    rec = rr.RecordingStream("pss", recording_id=path.stem)
    rec.save(tmp, default_blueprint=rrb.Blueprint(_case_layout(rrb, "", list(histories), ap), collapse_panels=True))
    _log_case(rr, rec, "", ap, histories, pss_states, title, controls, verdicts)
    rec.flush()
    rec.disconnect()
    tmp.replace(path)
    return path


def write_campaign(path: str | Path, items: list[dict]) -> Path:
    """All cases of a run in one recording: case ``name`` under ``/cases/<name>/`` (same layout as
    :func:`write_case`), one blueprint tab per case, so that a user steps from case to case in one viewer.

    ``items``: dicts with the keys name, ap, histories, pss_states, title, controls, verdicts."""
    import rerun as rr
    import rerun.blueprint as rrb

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.stem + ".tmp.rrd")
    rec = rr.RecordingStream("pss", recording_id=path.stem)
    tabs = [rrb.Vertical(_case_layout(rrb, f"/cases/{it['name']}", list(it["histories"]), it["ap"]),
                         name=it["name"]) for it in items]
    index = "\n".join(f"- `{it['name']}`: {it.get('title', '')}" for it in items)
    rec.save(tmp, default_blueprint=rrb.Blueprint(rrb.Tabs(*tabs), collapse_panels=True))
    rec.log("/", rr.TextDocument(f"# Campaign recording\n\nOne tab per case:\n\n{index}",
                                 media_type="text/markdown"), static=True)
    for it in items:
        _log_case(rr, rec, f"/cases/{it['name']}", it["ap"], it["histories"], it.get("pss_states"),
                  it.get("title", ""), it.get("controls"), it.get("verdicts"))
    rec.flush()
    rec.disconnect()
    tmp.replace(path)
    return path


def _log_case(rr, rec, root: str, ap, histories, pss_states, title, controls, verdicts) -> None:
    verdicts = verdicts or {}
    lines = [f"# {title}", "", f"airplane {ap.name}; simulators: {', '.join(histories)}"]
    if controls:
        pulse = controls.get("pulse_s")
        lines.append(f"controls: da = {controls.get('da_deg', 0):g} deg "
                     f"({'constant' if pulse is None else f'pulse {float(pulse):g} s'}), "
                     f"de = {controls.get('de_deg', 0):g} deg, dr = {controls.get('dr_deg', 0):g} deg")
    if verdicts:
        lines += ["", "## Verdict"] + [f"- **{sim}**: {v.get('text', '')}" for sim, v in verdicts.items()]
    rec.log(f"{root}/verdict" if root else "/verdict", rr.TextDocument("\n".join(lines), media_type="text/markdown"),
            static=True)
    t_max = max([float(df["t"].iloc[-1]) for df in histories.values() if len(df)] or [1.0])
    span = float(getattr(getattr(ap, "geometry", None), "span_ft", None) or 36.0)
    for sim, df in histories.items():
        if not len(df):
            continue
        t = df["t"].to_numpy(float)
        idx = [rr.TimeColumn("time", duration=t)]
        for var, col in VARS.items():
            if col not in df:
                continue
            ent = f"{root}/plots/{var}/{sim}"
            rec.log(ent, rr.SeriesLines(colors=[_color(sim)], names=[f"{sim} [{UNITS[var]}]"], widths=[_width(sim)]),
                    static=True)
            rec.send_columns(ent, indexes=idx,
                             columns=rr.Scalars.columns(scalars=df[col].to_numpy(float) * SCALE.get(var, 1.0)))
        # events: bank-angle marks and the onset, on the timeline and as points on p
        ev_t, ev_text = [], []
        if "phi_deg" in df:
            for mark, tm in bank_times(t, np.radians(df["phi_deg"].to_numpy(float))).items():
                if np.isfinite(tm):
                    ev_t.append(float(tm))
                    ev_text.append(f"{sim}: bank {mark:g} deg")
        onset = verdicts.get(sim, {}).get("onset_s")
        if onset is not None and np.isfinite(onset):
            ev_t.append(float(onset))
            ev_text.append(f"{sim}: jump onset ({verdicts[sim].get('text', '')})")
        if ev_t:
            order = np.argsort(ev_t)
            et = np.asarray(ev_t)[order]
            etext = [ev_text[i] for i in order]
            rec.send_columns(f"{root}/events/{sim}", indexes=[rr.TimeColumn("time", duration=et)],
                             columns=rr.TextLog.columns(text=etext, level=["INFO"] * len(etext)))
            ent = f"{root}/plots/p/events/{sim}"
            rec.log(ent, rr.SeriesPoints(colors=[_color(sim)], names=[f"{sim} events"], markers=["diamond"],
                                         marker_sizes=[5.0]), static=True)
            rec.send_columns(ent, indexes=[rr.TimeColumn("time", duration=et)],
                             columns=rr.Scalars.columns(scalars=np.interp(et, t, df["p"].to_numpy(float)) * SCALE["p"]))
        quat = _attitude_quaternions(np.radians(df["phi_deg"].to_numpy(float)),
                                     np.radians(df["theta_deg"].to_numpy(float)))
        k = list(histories).index(sim)
        rec.log(f"{root}/attitude/{sim}", rr.Transform3D(translation=[0.0, 1.6 * span * k, 0.0]), static=True)
        rec.send_columns(f"{root}/attitude/{sim}/airframe", indexes=idx,
                         columns=rr.Transform3D.columns(quaternion=quat))
        rec.log(f"{root}/attitude/{sim}/airframe/body", _body(rr, span, _color(sim)), static=True)
    rec.log(f"{root}/attitude", rr.ViewCoordinates.RIGHT_HAND_Z_DOWN, static=True)  # x fwd, y right, z down
    if controls:
        for name, (tc, vc) in control_series(controls, t_max).items():
            ent = f"{root}/plots/controls/{name}"
            rec.log(ent, rr.SeriesLines(colors=[CONTROL_COLORS[name]], names=[f"{name} [deg]"], widths=[1.5]),
                    static=True)
            rec.send_columns(ent, indexes=[rr.TimeColumn("time", duration=tc)], columns=rr.Scalars.columns(scalars=vc))
    if pss_states is not None and len(pss_states):
        t_ref = np.array([0.0, t_max])
        for i, (_, row) in enumerate(pss_states.iterrows()):
            lab = _label(row, i)
            stable = bool(row.get("stable", False)) or bool(row.get("attractor", False))
            col_ = branch_color(row.get("branch", ""))
            for var, col in PSS_VARS.items():
                if col not in row:
                    continue
                ent = f"{root}/plots/{var}/pss/{i}"
                rec.log(ent, rr.SeriesLines(colors=[col_], names=[f"PSS {lab}"], widths=[1.5 if stable else 0.7]),
                        static=True)
                rec.send_columns(ent, indexes=[rr.TimeColumn("time", duration=t_ref)],
                                 columns=rr.Scalars.columns(scalars=np.full(2, float(row[col]) * SCALE.get(var, 1.0))))


def camera(n_airframes: int, span_ft: float) -> dict:
    """Eye position, target and up vector (body axes, z down) that frame every airframe of a case."""
    n = max(int(n_airframes), 1)
    L = 1.3 * span_ft
    width = 1.6 * span_ft * (n - 1) + span_ft
    centre = [0.0, 1.6 * span_ft * (n - 1) / 2.0, 0.0]
    dist = 1.2 * max(width, L) + L
    return {"position": [-0.9 * dist, centre[1] - 0.5 * dist, -0.6 * dist], "look_target": centre,
            "eye_up": [0.0, 0.0, -1.0]}


def _body(rr, span: float, color) -> object:
    """Fuselage, wing and fin as three boxes (body axes: x forward, y right, z down), in feet."""
    L = 1.3 * span
    return rr.Boxes3D(centers=[[0, 0, 0], [-0.05 * L, 0, 0], [-0.42 * L, 0, -0.08 * L]],
                      half_sizes=[[L / 2, 0.04 * L, 0.04 * L], [0.12 * L, span / 2, 0.01 * L],
                                  [0.06 * L, 0.01 * L, 0.08 * L]],
                      colors=[color, color, color], fill_mode="solid")


def _case_layout(rrb, root: str, sims: list[str], ap):
    def ts(var, name=None):
        return rrb.TimeSeriesView(origin=f"{root}/plots/{var}", name=name or f"{var} [{UNITS[var]}]")

    span = float(getattr(getattr(ap, "geometry", None), "span_ft", None) or 36.0)
    eye = rrb.EyeControls3D(**camera(len(sims), span))
    return rrb.Horizontal(
        rrb.Vertical(ts("p"), ts("alpha"), ts("beta"), ts("controls", "controls da, de, dr [deg]")),
        rrb.Vertical(rrb.Spatial3DView(origin=f"{root}/attitude", name="attitude (psi = 0)", eye_controls=eye),
                     rrb.Tabs(rrb.TextDocumentView(origin=f"{root}/verdict", name="verdict"),
                              rrb.TextLogView(origin=f"{root}/events", name="events"),
                              ts("q"), ts("r"), ts("phi"), ts("theta")), row_shares=[2, 1]),
        column_shares=[3, 2])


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
