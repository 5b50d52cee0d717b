"""Simulation jobs: plain, picklable specs, a stable key per spec, and the functions workers run.

A job is a dict of plain values (JSON-able), so its key (a SHA-256 of its canonical JSON) is the same in
every process and on every machine. The airplane travels beside the spec; its parameters enter the key
through a fingerprint, so editing an airplane file invalidates its cached cases.

Two kinds of job:
- ``sim``: one time history of one simulator at one control setting;
- ``onset``: one simulator's jump set on one side: the onset search of :mod:`pss.core.simulate.onset` (a scan of
  the aileron range on a ``step_deg`` grid, every change of verdict refined to ``tol_deg``), reporting the
  intervals of |da| that jump within the manoeuvre window and the first onset (Issue 10).

A simulation that raises, or whose states become non-finite, or that the simulator itself reports as
failed, is recorded as ``diverged`` with its reason and the time of failure; it never stops the
campaign. Every run that produced a time history is judged by the one verdict,
:func:`pss.core.simulate.jump.verdict`, on its states in radians (a divergence inside the manoeuvre window is a
jump at its time there); the DataFrame in degrees is built once, for the store.
"""

from __future__ import annotations

import functools
import hashlib
import json
import math
import time
import traceback
import warnings
from importlib.metadata import version
from pathlib import Path

from dataclasses import replace

import numpy as np
import pandas as pd

from .. import simulation
from ..core.simulate import jump
from ..core.model.inputs import Schedule
from ..core.simulate.onset import DEPARTING, onset_scan
from ..core.cycles.families import reference_cycles
from ..core.errors import NotSupported
from ..core.interface import predictor_for

JOB_FORMAT = 3  # bump when the meaning of a job or of its result changes
#: Whose PSS states a verdict uses (:func:`judge`).
REFERENCES = ("file", "full")


def airplane_fingerprint(ap) -> str:
    """Stable hash of every parameter of an airplane (frozen dataclass repr: exact float reprs)."""
    return hashlib.sha256(repr(ap).encode()).hexdigest()[:16]


_CODE_FILES = ("core", "simulation.py", "jsbsim_bridge", "campaign/jobs.py", "campaign/adapters.py")


@functools.lru_cache(maxsize=1)
def code_fingerprint() -> str:
    """Hash of the source of everything a simulation result depends on (equations, integrators, JSBSim
    bridge, jump detector, this module), plus the jsbsim version: a cached case is reused only by the
    code that made it, so a resumed run can never mix results of two versions of the simulators."""
    root = Path(__file__).resolve().parents[1]
    h = hashlib.sha256()
    for name in _CODE_FILES:
        p = root / name
        if not p.exists():  # a renamed module must not silently drop out of the fingerprint
            raise FileNotFoundError(f"code_fingerprint: {p} does not exist; update _CODE_FILES")
        files = sorted(p.rglob("*.py")) if p.is_dir() else [p]
        for f in files:
            if f.is_file():
                h.update(f.relative_to(root).as_posix().encode())
                h.update(f.read_bytes())
    try:
        h.update(version("jsbsim").encode())
    except Exception:
        pass
    return h.hexdigest()[:16]


def job_key(spec: dict) -> str:
    """Stable key of a job spec: the first 20 hex digits of the SHA-256 of its canonical JSON."""
    text = json.dumps({"format": JOB_FORMAT, **spec}, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def _clean(x: float) -> float:
    """Round control values so 5.0 and 5.000000000001 share a key (1e-9 deg is far below any tolerance)."""
    return float(round(float(x), 9)) + 0.0


def sim_spec(*, airplane: str, fingerprint: str, model: str, da_deg: float, de_deg: float,
             dr_deg: float, pulse_s: float | None, t_end_s: float, window_s: float, dt_out_s: float,
             degree: int = 5, window_bank_deg: float | None = None, references: str = "file") -> dict:
    # ``degree`` (the campaign's PSS degree) is accepted but not part of a simulation: the time
    # history and the detector (which uses its own degree) do not depend on it, so studies that
    # differ only in PSS degree share their simulations.
    # ``references``: whose PSS states the jump rule compares the run with ("file": the airplane file's
    # predictor; "full": the JSBSim full model's, :func:`judge`); in the spec only when not "file", so
    # the keys of every other run are those they always were.
    spec = {"kind": "sim", "airplane": airplane, "fingerprint": fingerprint, "code": code_fingerprint(),
            "model": model,
            "da_deg": _clean(da_deg), "de_deg": _clean(de_deg), "dr_deg": _clean(dr_deg),
            "pulse_s": None if pulse_s is None else _clean(pulse_s), "t_end_s": _clean(t_end_s),
            "window_s": _clean(window_s),
            "window_bank_deg": None if window_bank_deg is None else _clean(window_bank_deg),
            "dt_out_s": _clean(dt_out_s)}
    if references not in REFERENCES:
        raise ValueError(f"references must be one of {REFERENCES}, got {references!r}")
    if references != "file":
        spec["references"] = references
    return spec


def onset_spec(*, side: int, da_max_deg: float, tol_deg: float, step_deg: float,
               extra_deg=(), **sim_kwargs) -> dict:
    """An onset search on one side: scan [0, da_max_deg] every ``step_deg`` plus the ``extra_deg``
    magnitudes (PSS candidates, explicit cases), refine every change of verdict to ``tol_deg``."""
    base = sim_spec(da_deg=0.0, **sim_kwargs)
    base.pop("da_deg")
    extra = sorted({_clean(abs(x)) for x in extra_deg if x is not None and math.isfinite(x)
                    and abs(x) <= da_max_deg})
    base.update(kind="onset", side=int(side), da_max_deg=_clean(da_max_deg), tol_deg=_clean(tol_deg),
                step_deg=_clean(step_deg), extra_deg=extra)
    return base


# --- running --------------------------------------------------------------------------------------
def simulate(ap, schedule, t_end: float, model: str, dt_out: float):
    """One time history in radians (:func:`pss.simulation.run`, every simulator behind one call).
    Exceptions propagate; :func:`run_simulation` turns them into recorded divergences."""
    return simulation.run(ap, schedule, t_end, model, dt_out)


def judge(trajectory, schedule, window, ap, references: str = "file", cycles: tuple = ()):
    """The one verdict (:func:`pss.core.simulate.jump.verdict`) with the predictor's references.

    ``references`` "file": the airplane file's predictor (degree 9: the exact equilibria of the
    gravity-free model, whatever the campaign's PSS degree); "full": the full model of the JSBSim
    aircraft the file was imported from (its basic state, and its stable states as destinations; one
    predictor per airplane and process). Branch names are those of the file's diagrams, which the full
    model's states do not lie on, so the full model's references name none.

    ``cycles``: :class:`pss.core.cycles.families.ReferenceCycles` computed by the process that planned
    the run (:func:`reference_cycles_of`), used for the stable periodic orbits where they cover the
    controls (the predictor's own otherwise): the same orbits, without computing their families again."""
    if references == "full":
        # JSBSim's full model is loaded only for the runs that ask for it
        from ..jsbsim_bridge.full_model_budget import full_model_references
        from ..jsbsim_bridge.full_model_predictor import FullModelPredictor

        return jump.verdict(trajectory, schedule, window, full_model_references(ap, FullModelPredictor.shared(ap)))
    if cycles:
        return jump.verdict(trajectory, schedule, window, jump.References(ap, cycles_fn=_shipped(cycles)))
    return jump.verdict(trajectory, schedule, window, jump.References(ap))


def _shipped(cycles: tuple):
    """A References ``cycles_fn`` that answers from ``cycles`` where one covers the controls, else as
    the airplane's predictor does (:meth:`~pss.core.interface.Predictor.stable_cycles`)."""
    def fn(ap, da, de, dr, degree):
        for rc in cycles:
            if rc.covers(da, de, dr, degree):
                return rc.at(ap, da)
        try:
            return predictor_for(ap).stable_cycles(da, de, dr, degree=degree)
        except NotSupported:
            return []
    return fn


#: The degree of the references :func:`judge` uses (:class:`pss.core.simulate.jump.References`' default).
REFERENCE_DEGREE = 9


def reference_cycles_of(spec: dict, ap) -> tuple:
    """The stable-orbit references a ``sim`` spec's verdict will ask for, computed here (memoised per
    airplane and setting, so once per campaign in the process that plans it) to go with the job to a
    worker: one :class:`pss.core.cycles.families.ReferenceCycles` per distinct setting of its schedule.
    Empty for the full model's references and for airplanes whose predictor has no periodic orbits."""
    if spec.get("kind") != "sim" or spec.get("references", "file") != "file":
        return ()
    sched = Schedule.from_deg(spec["da_deg"], spec["de_deg"], spec["dr_deg"], spec["pulse_s"])
    bps = sched.breakpoints()
    da, de, dr = jump.settings(sched, np.array([0.0, (bps[-1] if bps else 0.0) + 1.0]))  # as the verdict asks
    pred = predictor_for(ap)
    out = []
    for a, e, r in sorted({(float(a), float(e), float(r)) for a, e, r in zip(da, de, dr)}):
        try:
            out.append(reference_cycles(pred, a, e, r, REFERENCE_DEGREE))
        except NotSupported:
            return ()
    return tuple(out)


def _checked(sim, t_end: float, dt_out: float) -> tuple[object, dict]:
    """A run as the store records it: cut before its first non-finite state, and marked failed (with
    the reason and time) when it has non-finite states, failed, or stopped before ``t_end``."""
    tr = sim.trajectory
    t, x = np.asarray(tr.t, dtype=float), np.asarray(tr.x, dtype=float)
    bad = ~np.isfinite(x).all(axis=0) if x.size else np.zeros(t.size, dtype=bool)
    t_last = float(t[-1]) if len(t) else 0.0
    fail: dict = {}
    if bad.any():
        i = int(np.argmax(bad))
        fail = {"reason": "non-finite state", "t_fail_s": float(t[i])}
        tr = replace(tr, t=t[:i], x=x[:, :i], success=False, t_diverged=float(t[i]))
    elif not tr.success or t_last < t_end - 0.5 * dt_out:
        reason = (tr.message if not tr.success else "") or "integration stopped early"
        t_fail = tr.t_diverged if not tr.success else t_last
        fail = {"reason": str(reason), "t_fail_s": float(t_fail)}
        tr = replace(tr, success=False, t_diverged=float(t_fail))
    return replace(sim, trajectory=tr), fail


def run_simulation(spec: dict, ap, cycles: tuple = ()) -> tuple[dict, pd.DataFrame | None]:
    """Run one ``sim`` spec. Returns (result, time history or None). Never raises for a failed run.

    The result's verdict fields are read off :class:`pss.core.simulate.jump.Verdict`: ``jumped`` (a jump
    inside the manoeuvre window; None for an unresolved run), ``verdict``, ``onset_s``, ``left_s``,
    ``arrived``, ``destination`` (its kind: steady, cycle, toward, beyond, diverged), ``branch`` (the
    PSS solution nearest the final state, or "diverged"),
    ``bank_at_onset_deg``, ``basic_exists`` and ``note`` (the verdict's reason). A run that is
    unresolved at ``t_end_s`` is run again up to :data:`pss.core.simulate.jump.EXTEND` times as long
    (:func:`pss.core.simulate.jump.extend_until_resolved`); ``judged_to_s`` is the length of the run judged
    and stored. ``cycles``: the verdict's stable-orbit references computed by the planning process
    (:func:`reference_cycles_of`; empty: the predictor's own)."""
    res = {"status": "ok", "reason": "", "t_fail_s": math.nan, "jumped": None, "verdict": "",
           "onset_s": math.nan, "left_s": math.nan, "arrived": "", "destination": "",
           "branch": "", "bank_at_onset_deg": math.nan, "basic_exists": None, "note": ""}
    res.update({"p_max": math.nan, "p_final": math.nan, "bank_360_s": math.nan})
    sched = Schedule.from_deg(spec["da_deg"], spec["de_deg"], spec["dr_deg"], spec["pulse_s"])
    t_end, dt_out = spec["t_end_s"], spec["dt_out_s"]

    def attempt(t_run):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # a divergence warning becomes this result's reason
            sim = simulate(ap, sched, t_run, spec["model"], dt_out)
        return _checked(sim, t_run, dt_out)

    try:
        first = attempt(t_end)
    except Exception as err:  # a simulator failure is a result, not a crash (JSBSim, overflow, ...)
        res.update(status="diverged", reason=f"{type(err).__name__}: {err}".strip(),
                   t_fail_s=float(getattr(err, "t", math.nan) or math.nan))
        res["note"] = traceback.format_exception_only(type(err), err)[-1].strip()
        return res, None

    def run_for(t_run):  # the requested run, then its extensions (an extension that fails is not used)
        if t_run == t_end:
            return first
        try:
            return attempt(t_run)
        except Exception:
            return None

    def verdict_of(run, window):
        sim, fail = run
        if not fail and len(sim.trajectory.t) < 2:
            return None
        refs = spec.get("references", "file")
        # judge with the file's references (stand-ins of judge take its four arguments and keywords)
        if refs == "file" and cycles:
            return judge(sim.trajectory, sched, window, ap, cycles=cycles)
        return judge(sim.trajectory, sched, window, ap) if refs == "file" else \
            judge(sim.trajectory, sched, window, ap, refs)

    run, v = first, None
    try:
        run, v = jump.extend_until_resolved(run_for, verdict_of, t_end,
                                            jump.Window(spec["window_s"], spec.get("window_bank_deg")))
    except Exception as err:
        res["note"] = f"jump detector failed: {type(err).__name__}: {err}"
    sim, fail = run
    if fail:
        res.update(status="diverged", **fail)
    tr = sim.trajectory
    if len(tr.t):
        res["p_max"] = float(np.nanmax(np.abs(tr.x[0])))
        res["p_final"] = float(tr.x[0, -1])
    v360 = jump.bank_times(tr.t, tr.x[5], (360.0,))[360.0] if len(tr.t) else math.nan
    if np.isfinite(v360):
        res["bank_360_s"] = float(v360)
    res["judged_to_s"] = float(tr.t[-1]) if len(tr.t) else math.nan
    if v is not None:
        res.update(jumped=None if v.outcome is jump.Outcome.UNRESOLVED else v.in_window, verdict=v.verdict,
                   onset_s=v.onset_s if v.jumped else math.nan, left_s=v.left_s, arrived=v.arrived,
                   destination=v.destination,
                   branch=v.final_state(),
                   bank_at_onset_deg=v.bank_at_onset_deg if v.jumped else math.nan,
                   basic_exists=not v.basic_missing, note=v.reason)
    res["basic_exists"] = None if res["basic_exists"] is None else bool(res["basic_exists"])
    return res, sim.to_frame()


def onset_steps(spec: dict):
    """One simulator's jump set on one side (``spec['side']`` = +1 or -1), as a generator of batches.

    It drives :func:`pss.core.simulate.onset.onset_scan` (the one onset search): it yields a *list* of ``sim``
    specs (one scan or refinement round, to run in parallel) and receives the list of their results,
    so the engine runs, persists and caches every simulation on its own; it returns the search's result:
    status ("ok" jumps somewhere, "no jump", "no verdict"), ``intervals_deg`` [[low, high], ...] (signed
    like the side), ``onset_da_deg`` (first onset, signed), ``single_interval``, the bracket of the first
    onset (lo/hi deg and keys) and every iterate.
    """
    side, da_max, tol, step = spec["side"], spec["da_max_deg"], spec["tol_deg"], spec["step_deg"]
    if not (isinstance(tol, (int, float)) and math.isfinite(tol) and tol >= 1e-3):  # else it never ends
        raise ValueError(f"onset search: tol_deg must be at least 1e-3 deg, got {tol!r}")
    base = {k: spec[k] for k in ("airplane", "fingerprint", "model", "de_deg", "dr_deg", "pulse_s",
                                 "t_end_s", "window_s", "window_bank_deg", "dt_out_s")}
    base["references"] = spec.get("references", "file")
    if spec.get("code") != code_fingerprint():
        raise RuntimeError("onset search planned with another version of the simulation code")
    iterates: list[dict] = []
    seen: dict[float, tuple[str, dict]] = {}
    gen = onset_scan(0.0, math.radians(da_max), math.radians(step), math.radians(tol),
                     extra=[math.radians(x) for x in spec.get("extra_deg", ())])
    value = None
    try:
        while True:
            mags = gen.send(value)
            degs = [_clean(math.degrees(a)) for a in mags]
            specs = [sim_spec(da_deg=side * m, **base) for m in degs]
            results = yield specs
            value = []
            for m, s, res in zip(degs, specs, results):
                seen[m] = (job_key(s), res)
                iterates.append({"key": job_key(s), "spec": s, **{k: v for k, v in res.items() if k != "wall_s"}})
                value.append(DEPARTING if res.get("verdict") == jump.Outcome.UNRESOLVED else
                             None if res.get("jumped") is None else bool(res["jumped"]))
    except StopIteration as stop:
        r = stop.value
    ivs = [[side * _clean(math.degrees(a)), side * _clean(math.degrees(b))] for a, b in r.intervals]
    out = {"status": "ok" if ivs else "no jump", "reason": "", "onset_da_deg": math.nan, "onset_s": math.nan,
           "branch": "", "destination": "", "arrived": "", "lo_deg": math.nan, "hi_deg": math.nan,
           "lo_key": None, "hi_key": None,
           "intervals_deg": ivs, "single_interval": bool(r.single_interval),
           "unresolved_deg": [side * _clean(math.degrees(a)) for a in r.unresolved],
           "departing_deg": [side * _clean(math.degrees(a)) for a in r.departing]}
    if ivs:
        first = _clean(math.degrees(r.first_onset))
        k, res = seen[first]
        out.update(onset_da_deg=side * first, hi_deg=side * first, hi_key=k, onset_s=res["onset_s"],
                   branch=res.get("branch") or "", destination=res.get("destination") or "",
                   arrived=res.get("arrived") or "")
        below = [b for b in r.brackets if _clean(math.degrees(b[1])) == first]
        if below:
            lo = _clean(math.degrees(below[0][0]))
            out.update(lo_deg=side * lo, lo_key=seen[lo][0])
        else:
            out["reason"] = "jumps already at the lower end of the range (da = 0: autorotation from trim)"
    else:
        out["reason"] = f"no jump within the window for |da| up to {da_max:g} deg"
    if not iterates or all(v is None for _, v in r.evaluations):
        out.update(status="no verdict", reason=next((it.get("reason") or it.get("note") for it in iterates
                                                      if it.get("reason") or it.get("note")), "no verdict"))
    elif r.unresolved:
        out["reason"] = (out["reason"] + "; " if out["reason"] else "") + (
            f"{len(r.unresolved)} point(s) without a verdict left out")
    if r.departing:
        out["reason"] = (out["reason"] + "; " if out["reason"] else "") + (
            f"{len(r.departing)} point(s) unresolved (still departing at {jump.EXTEND * spec['t_end_s']:g} s), "
            "counted as no jump within the window")
    out["n_sims"] = len(iterates)
    out["iterates"] = iterates
    return out


def run_onset(spec: dict, ap) -> dict:
    """Run a whole onset search in this process (no caching of its steps)."""
    gen = onset_steps(spec)
    value = None
    while True:
        try:
            need = gen.send(value)
        except StopIteration as stop:
            return stop.value
        value = [run_simulation(s, ap)[0] for s in need]


_AIRPLANES: dict[str, object] = {}


def _interned(ap):
    """This process's one object for an airplane equal to ``ap`` (same fingerprint: the same repr, so
    the same floats). Every job reaches a worker process with its own unpickled copy of the airplane,
    and the jump detector's memo of fold states (:func:`pss.core.simulate.jump._cached`) is keyed by object
    identity: without this, each job of a worker recomputed (31 predictor solves each) the fold states
    that the inline path computes once per campaign. Results are unchanged (the memo returns what the
    same computation on an equal airplane gives)."""
    fp = airplane_fingerprint(ap)
    kept = _AIRPLANES.get(fp)
    if kept is None:
        if len(_AIRPLANES) >= 64:
            _AIRPLANES.pop(next(iter(_AIRPLANES)))
        kept = _AIRPLANES[fp] = ap
    return kept


def run_job(job: tuple) -> tuple[str, dict, dict[str, pd.DataFrame]]:
    """Worker entry point (process pool or Dask): (key, sim spec, airplane[, reference cycles]) ->
    (key, result, histories). The reference cycles (:func:`reference_cycles_of`, computed once by the
    planning process) spare each worker computing the same families of periodic orbits again."""
    key, spec, ap, *more = job
    cycles = more[0] if more else ()
    ap = _interned(ap)
    t0 = time.perf_counter()
    if spec["kind"] != "sim":
        raise ValueError(f"workers run only 'sim' jobs, got {spec['kind']!r}")
    if spec.get("code") != code_fingerprint():  # e.g. a Dask worker with another pss version installed
        raise RuntimeError(f"this worker's simulation code ({code_fingerprint()}) differs from the one the "
                           f"run was planned with ({spec.get('code')}): the source changed during the run, or "
                           "a Dask worker has another pss version installed. Finished cases are kept; start "
                           "the run again (with the same pss on every worker).")
    res, df = run_simulation(spec, ap, cycles)
    res["wall_s"] = time.perf_counter() - t0
    return key, res, ({} if df is None else {"case": df})
