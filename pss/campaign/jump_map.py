"""A jump map over the flight envelope: the predicted critical aileron of a JSBSim aircraft over
altitude x Mach, run as a campaign's ``jump_map:`` block or by :func:`run_jump_map`.

Per condition (altitude, Mach) of the grid, one job (:func:`evaluate_condition`, on the campaign's
engine: process pool or Dask, persisted in a :class:`~pss.campaign.store.CaseStore` the moment it
finishes, so a killed map resumes where it stopped):

1. **Import.** The aircraft is trimmed and its Appendix-B file extracted (:func:`pss.import_jsbsim`
   through the campaign's import cache, :func:`pss.campaign.imports.cached_import`), into its own
   folder ``<out>/jump_map/<name>/<ref>/`` (each condition its own open-loop root, so that parallel
   workers never write the same file). A condition that does not trim is a result (``no_trim``, with
   the trim's reason: which axis failed and what would help), as is an aircraft the import refuses.
2. **Prediction**, per elevator value, on the aileron side da > 0 up to ``da_max_deg`` (the aircraft
   are near-symmetric; the map shows one side): by a *predictor*, a plain function
   ``predictor(ap, de_deg, da_max_deg, degree) -> dict``. The block's ``predictor`` key picks it:
   ``full`` (the default), :func:`full_model_predictor`, JSBSim's own model as the evaluator of the
   pseudosteady equations (:class:`~pss.jsbsim_bridge.full_model_predictor.FullModelPredictor`);
   ``file``, :func:`extracted_predictor`, the extracted Appendix-B file (:func:`pss.critical_controls`);
   ``both``, the full model's prediction with the file's beside it (columns ``file_*``). Any other
   function plugs in as the ``predictor`` argument; its qualified name enters the job keys and the
   table. The predicted critical aileron is the basic branch's fold, or, where the basic branch loses
   stability first (the full model: a Hopf point before the fold) or has no fold in the range, the
   aileron where it first loses stability; the first other stable branch stands beside it (where a
   jump becomes possible).
3. **Surface limit.** The aileron stop of the adapter (its primary da surface's range, the real
   airplane's even where the adapter extends the authority as an experiment): a critical aileron past
   it is *not reachable*, which is the answer for a pilot.
4. **Gravity dominance** (:func:`pss.gravity_dominance.gravity_dominance`): the gravity-free and
   Appendix-A runs of the imported file at one aileron below the prediction (``gravity_margin_deg``
   below the critical aileron, or at the stop when that is lower or no critical aileron exists) end
   apart: the weight drives the motion there, and no PSS verdict applies.

Then the **native check** at a sample of the conditions (every ``check_every``-th of the grid in
altitude-major order, and the explicit ``check`` list): the campaign's onset search
(:func:`pss.campaign.jobs.onset_spec`, scan ``scan_step_deg`` refined to ``bisection_tol_deg``) in
the original JSBSim model (``jsbsim_native``), on the same engine and store. With the full model's
prediction (``full``, ``both``) the jump rule's references and destinations are the full model's
states (:func:`pss.campaign.jobs.judge` with ``references="full"``), else the file's. The table gives
its first onset and ``native_minus_predicted_deg`` (and, with ``both``, ``native_minus_file_deg``).

Table ``tables/jump_map__<name>.{csv,parquet}``: one row per (condition, elevator value), the columns of
:data:`COLUMNS` (units in the names).

On Dask, the workers write the imports into the output folder as the local pool does: the native
checks (run by this process's engine) and the table's ``import_file`` need that folder shared.
"""

from __future__ import annotations

import math
import time
import traceback
from pathlib import Path
from typing import Callable

import numpy as np
import pandas as pd

from .jobs import airplane_fingerprint, code_fingerprint, job_key, onset_spec
from .schema import JSBSimSource, JumpMap
from .store import CaseStore

#: Columns of the jump-map table, in order.
COLUMNS = ("aircraft", "altitude_ft", "mach", "de_deg", "status", "reason", "critical_da_deg", "critical_kind",
           "basic_fold_da_deg", "stability_loss_da_deg", "first_other_stable_da_deg", "first_other_stable_branch",
           "trim_stable", "da_limit_deg", "reachable", "file_critical_da_deg", "file_critical_kind",
           "file_basic_fold_da_deg",
           "file_first_other_stable_da_deg", "file_reachable", "gravity_dominated", "gravity_da_deg",
           "gravity_reason", "checked", "native_status", "native_onset_da_deg", "native_minus_predicted_deg",
           "native_minus_file_deg", "native_reason", "predictor", "references", "import_file", "import_warnings",
           "condition_s", "condition_cpu_s")
#: The block's ``predictor`` key: (the map's predictor, the one beside it or None).
PREDICTOR_KEYS = ("full", "file", "both")
#: Status of a condition: the prediction stands; no trim; the import refused the aircraft; an
#: internal error (its type and message in ``reason``; a defect to report, never a verdict).
STATUSES = ("ok", "no_trim", "refused", "error")
JUMP_MAP_FORMAT = 2

Predictor = Callable[..., dict]


def extracted_predictor(ap, de_deg: float, da_max_deg: float, degree: int) -> dict:
    """The prediction from the extracted Appendix-B file (the default predictor of the map).

    Parameters
    ----------
    ap : the imported airplane. de_deg : elevator, deg. da_max_deg : the aileron range 0 .. this, deg.
    degree : PSS polynomial degree (5: Eq. 16, 9: Eq. 15).

    Returns
    -------
    dict: ``basic_fold_da_deg`` (NaN: no fold in the range), ``stability_loss_da_deg`` (the first
    aileron at which the basic branch is unstable, NaN: stable throughout; only looked for without a
    fold), ``first_other_stable_da_deg`` and ``first_other_stable_branch``, all deg and for da > 0, and
    ``trim_stable``: the basic state at da = 0 is stable (False: the airframe departs without aileron,
    e.g. the open-loop f16's pitch divergence at low altitude; :func:`critical_of`).
    """
    from .. import api

    cc = api.critical_controls(ap, de_deg=de_deg, da_deg=(0.0, da_max_deg), degree=degree, cycles=False)
    row = cc[cc["side"] == 1].iloc[0]
    zero = api.solve(ap, da_deg=0.0, de_deg=de_deg, dr_deg=0.0, degree=degree).to_frame()
    basic = zero[zero["basic"].astype(bool)]
    out = {"basic_fold_da_deg": float(row["basic_fold_da_deg"]), "stability_loss_da_deg": math.nan,
           "first_other_stable_da_deg": float(row["first_other_stable_da_deg"]),
           "first_other_stable_branch": str(row["first_other_stable_branch"] or ""),
           "trim_stable": bool(len(basic) and basic["stable"].astype(bool).iloc[0])}
    if not math.isfinite(out["basic_fold_da_deg"]):
        br = api.branches(ap, de_deg=de_deg, dr_deg=0.0, da_deg=(0.0, da_max_deg), degree=degree)
        basic = br[br["basic"].astype(bool) & (br["da_deg"] >= 0)].sort_values("da_deg")
        unstable = basic[~basic["stable"].astype(bool)]
        if len(unstable):
            out["stability_loss_da_deg"] = float(unstable["da_deg"].iloc[0])
    return out


#: The full model's kinds of critical aileron (:class:`~pss.jsbsim_bridge.full_model_predictor.CriticalControls`)
#: as the map names them.
FULL_KINDS = {"fold": "basic fold", "corner": "basic fold (corner)", "hopf-smooth": "loss of stability (Hopf)",
              "hopf-kink": "loss of stability (Hopf at a kink)", "unstable": "loss of stability"}


def full_model_predictor(ap, de_deg: float, da_max_deg: float, degree: int) -> dict:
    """The prediction from the full JSBSim model (the default predictor of the map).

    :meth:`~pss.jsbsim_bridge.full_model_predictor.FullModelPredictor.critical_controls` of this process's
    one predictor of ``ap`` (:meth:`~pss.jsbsim_bridge.full_model_predictor.FullModelPredictor.shared`:
    JSBSim loaded and trimmed once, the branches traced once, also for the native check's references).

    Parameters
    ----------
    ap : the imported airplane (its provenance names the JSBSim aircraft, condition and root).
    de_deg : elevator, deg. da_max_deg : the aileron range 0 .. this, deg.
    degree : ignored (the full model has no polynomial degree).

    Returns
    -------
    dict: the keys of :func:`extracted_predictor` (deg, da > 0) and ``critical_da_deg`` with
    ``critical_kind`` (:data:`FULL_KINDS`): the first of the basic fold and the basic branch's loss of
    stability (a Hopf point, or the first unstable point) walking out from da = 0; "trace stops at X
    deg" (no critical aileron: no prediction) where the basic branch's trace stopped inside the range
    before either (" (a step in the equations)" appended where they jump there: a switch or a step of a
    table, which no steady state crosses); ``trim_stable`` from
    the full model's own stability matrix at da = 0 (alpha-dot terms included).
    """
    from ..jsbsim_bridge.full_model_predictor import FullModelPredictor

    pr = FullModelPredictor.shared(ap)
    de, rng = math.radians(de_deg), (0.0, math.radians(da_max_deg))
    c = pr.critical_controls(de, 0.0, rng)[0]
    crit = math.degrees(c.da_critical)
    # the basic branch's point at da = 0 (its seed; the same trace as the critical controls)
    basic = next((b for b in pr.trace(de, 0.0, rng).branches if b.basic), None)
    trim_stable = basic is not None and bool(basic.stable[int(np.argmin(np.abs(basic.da)))])
    return {"basic_fold_da_deg": math.degrees(c.da_fold), "stability_loss_da_deg": math.degrees(c.da_loss_of_stability),
            "first_other_stable_da_deg": math.degrees(c.da_other_stable),
            "first_other_stable_branch": str(c.branch_other_stable or ""),
            "critical_da_deg": crit,
            "critical_kind": (FULL_KINDS.get(c.critical_kind, c.critical_kind) if math.isfinite(crit)
                              else f"trace stops at {math.degrees(c.da_end):.2f} deg"
                              + (" (a step in the equations)" if c.end_kind == "discontinuity" else "")
                              if c.end_kind
                              else "none in range"),
            "trim_stable": trim_stable}


def code_key() -> str:
    """The simulators' code fingerprint and this map's own code (the predictors, the gravity test, the
    import cache): an edit of any of them evaluates the conditions again."""
    import hashlib

    root = Path(__file__).resolve().parents[1]
    h = hashlib.sha256(code_fingerprint().encode())
    for name in ("campaign/jump_map.py", "campaign/imports.py", "api.py", "gravity_dominance.py",
                 "jsbsim_bridge/full_model.py", "jsbsim_bridge/full_model_branches.py",
                 "jsbsim_bridge/full_model_predictor.py"):
        h.update((root / name).read_bytes())
    return h.hexdigest()[:16]


def predictor_name(predictor: Predictor | None) -> str:
    return "" if predictor is None else f"{predictor.__module__}.{predictor.__qualname__}"


def predictors_of(block: JumpMap, predictor: Predictor | None = None) -> tuple[Predictor, Predictor | None]:
    """The map's predictor and the one beside it.

    Parameters
    ----------
    block : the jump_map block (its ``predictor`` key: ``full``, ``file``, ``both``).
    predictor : a predictor function that overrides the key (nothing beside it), or None.

    Returns
    -------
    (Predictor, Predictor | None): ``both`` is the full model with the file beside it.
    """
    if predictor is not None:
        return predictor, None
    key = getattr(block, "predictor", "full")
    return {"full": (full_model_predictor, None), "file": (extracted_predictor, None),
            "both": (full_model_predictor, extracted_predictor)}[key]


def references_of(predictor: Predictor) -> str:
    """Whose states the native check's jump rule compares with.

    Parameters
    ----------
    predictor : the map's predictor function.

    Returns
    -------
    str: "full" for :func:`full_model_predictor` (its states are the references), else "file".
    """
    return "full" if predictor is full_model_predictor else "file"


#: The kind of a condition whose basic state is unstable already at da = 0 (no onset: it departs without aileron).
UNSTABLE_AT_TRIM = "unstable at trim"


def critical_of(pred: dict) -> tuple[float, str]:
    """The critical aileron of one prediction.

    Parameters
    ----------
    pred : a predictor's dict (:func:`extracted_predictor`, :func:`full_model_predictor`), deg.

    Returns
    -------
    (float, str): the critical aileron (deg, NaN: none) and its kind. NaN and :data:`UNSTABLE_AT_TRIM`
    where the predictor says the basic state at da = 0 is unstable (``trim_stable`` False: no aileron
    is critical, the airframe departs without one; the fold, if any, stays in ``basic_fold_da_deg``);
    else the predictor's own when it gives one (``critical_da_deg``), else the basic fold, else the
    basic branch's loss of stability.
    """
    if pred.get("trim_stable") is False:
        return math.nan, UNSTABLE_AT_TRIM
    if "critical_da_deg" in pred:
        crit = float(pred["critical_da_deg"])
        return crit, (str(pred.get("critical_kind") or "") or ("none in range" if math.isnan(crit) else ""))
    if math.isfinite(pred["basic_fold_da_deg"]):
        return pred["basic_fold_da_deg"], "basic fold"
    if math.isfinite(pred["stability_loss_da_deg"]):
        return pred["stability_loss_da_deg"], "loss of stability"
    return math.nan, "none in range"


def gravity_aileron_deg(critical_deg: float, limit_deg: float, margin_deg: float) -> float:
    """The aileron of the gravity-dominance test: ``margin_deg`` below the prediction (half of it when
    that leaves less than half), at most the stop; the stop (capped by the range) without a prediction."""
    if not math.isfinite(critical_deg):
        return limit_deg
    da = critical_deg - margin_deg if critical_deg - margin_deg >= 0.5 * critical_deg else 0.5 * critical_deg
    return min(da, limit_deg)


# --- planning -------------------------------------------------------------------------------------
def grid(block: JumpMap) -> list[tuple[float, float]]:
    """The conditions (altitude_ft, mach), altitude-major, each axis in ascending order."""
    return [(float(h), float(m)) for h in sorted(block.altitude_ft) for m in sorted(block.mach)]


def checked_conditions(block: JumpMap) -> set[tuple[float, float]]:
    """The conditions of the native check: every ``check_every``-th of :func:`grid` (from the first)
    and the explicit ``check`` list (each must be on the grid; the schema says so)."""
    conds = grid(block)
    out = set(conds[::block.check_every]) if block.check_every else set()
    return out | {(float(h), float(m)) for h, m in block.check}


def source_of(block: JumpMap, altitude_ft: float, mach: float, base_dir: Path | None) -> JSBSimSource:
    """The import of one condition, with the adapter file and root made absolute (a worker has no
    campaign folder)."""
    src = block.source(altitude_ft, mach)
    upd = {}
    if base_dir is not None and src.root is not None and not Path(src.root).is_absolute():
        upd["root"] = str((base_dir / src.root).resolve())
    if base_dir is not None and src.adapter is not None and src.adapter.endswith((".yaml", ".yml")) \
            and not Path(src.adapter).is_absolute():
        upd["adapter"] = str((base_dir / src.adapter).resolve())
    return src.model_copy(update=upd) if upd else src


def condition_spec(block: JumpMap, altitude_ft: float, mach: float, base_dir: Path | None,
                   predictor: Predictor, beside: Predictor | None = None) -> dict:
    """The job spec of one condition (plain values; its key names the cached result)."""
    src = source_of(block, altitude_ft, mach, base_dir)
    return {"kind": "jump_map_condition", "format": JUMP_MAP_FORMAT, "block": block.name,
            "source": src.model_dump(mode="json"), "de_deg": [float(x) for x in block.de_deg],
            "da_max_deg": float(block.da_max_deg), "degree": int(block.degree), "gravity": bool(block.gravity),
            "gravity_margin_deg": float(block.gravity_margin_deg), "t_end_s": float(block.t_end_s),
            "predictor": predictor_name(predictor), "beside": predictor_name(beside), "code": code_key()}


# --- evaluation of one condition (a worker's job) --------------------------------------------------
def evaluate_condition(job: tuple) -> tuple[str, dict, dict]:
    """Worker entry point: (key, spec, folder, predictor[, the predictor beside it]) -> (key, result, {}).
    Never raises for a condition: a trim failure, a refusal (by the import, or by the full model:
    :class:`~pss.core.errors.NotSupported`) or an internal error is the condition's result."""
    from ..airplane_file import load_airplane
    from ..core.errors import PssError
    from ..jsbsim_bridge.common import JSBSimError
    from ..jsbsim_bridge.native import TrimError
    from .imports import cached_import

    key, spec, folder, predictor = job[:4]
    beside = job[4] if len(job) > 4 else None
    t0, c0 = time.perf_counter(), time.process_time()
    src = JSBSimSource.model_validate(spec["source"])
    res = {"status": "ok", "reason": "", "import_file": "", "import_warnings": "", "da_limit_deg": math.nan,
           "rows": [], "seconds": math.nan, "cpu_s": math.nan}
    try:
        path, meta, _ = cached_import(src, None, Path(folder) / src.ref, src.ref)
    except TrimError as err:
        res.update(status="no_trim", reason=str(err))
    except (JSBSimError, PssError) as err:
        res.update(status="refused", reason=str(err))
    except Exception as err:  # noqa: BLE001 - an internal error is shown as one, the map goes on
        res.update(status="error", reason=traceback.format_exception_only(type(err), err)[-1].strip())
    if res["status"] != "ok":
        res["seconds"], res["cpu_s"] = time.perf_counter() - t0, time.process_time() - c0
        return key, res, {}
    res["import_file"] = str(path)
    res["import_warnings"] = "; ".join(meta["warnings"] + [f"self-checks failed: {c}" for c in meta["failed_checks"]])
    lim = meta.get("limits_rad", {}).get("da")
    res["da_limit_deg"] = float(np.degrees(max(abs(lim[0]), abs(lim[1])))) if lim else math.nan
    try:
        ap = load_airplane(str(path))
        for de in spec["de_deg"]:
            res["rows"].append(_predict_one(ap, de, spec, predictor, res["da_limit_deg"], beside))
    except PssError as err:  # e.g. the full model refuses an aircraft whose aerodynamics read beta-dot
        res.update(status="refused", reason="prediction refused: " + str(err), rows=[])
    except Exception as err:  # noqa: BLE001
        res.update(status="error", reason="prediction failed: " +
                   traceback.format_exception_only(type(err), err)[-1].strip(), rows=[])
    res["seconds"], res["cpu_s"] = time.perf_counter() - t0, time.process_time() - c0
    return key, res, {}


def _predict_one(ap, de: float, spec: dict, predictor: Predictor, limit_deg: float,
                 beside: Predictor | None = None) -> dict:
    from ..gravity_dominance import gravity_dominance

    pred = dict(predictor(ap, de, spec["da_max_deg"], spec["degree"]))
    crit, kind = critical_of(pred)
    row = {"de_deg": float(de), **pred, "critical_da_deg": crit, "critical_kind": kind,
           "gravity_dominated": None, "gravity_da_deg": math.nan, "gravity_reason": "not checked"}
    if beside is not None:
        other = dict(beside(ap, de, spec["da_max_deg"], spec["degree"]))
        fcrit, fkind = critical_of(other)
        row.update(file_critical_da_deg=fcrit, file_critical_kind=fkind,
                   file_basic_fold_da_deg=float(other["basic_fold_da_deg"]),
                   file_first_other_stable_da_deg=float(other["first_other_stable_da_deg"]))
    if spec["gravity"]:
        lim = min(limit_deg, spec["da_max_deg"]) if math.isfinite(limit_deg) else spec["da_max_deg"]
        da_g = gravity_aileron_deg(crit, lim, spec["gravity_margin_deg"])
        g = gravity_dominance(ap, da_g, de, 0.0, t_end=spec["t_end_s"])
        row.update(gravity_dominated=bool(g["dominated"]), gravity_da_deg=float(da_g),
                   gravity_reason=g["why"] or "the gravity-free and Appendix-A runs end together")
    return row


# --- the native check ------------------------------------------------------------------------------
def native_search(block: JumpMap, ap, ref: str, de: float, pred_row: dict,
                  references: str = "file") -> tuple[str, dict, object]:
    """The onset search of the original model at one checked condition and elevator (side da > 0), its
    scan with the predicted ailerons added, judged with ``references`` ("file", "full": whose states the
    jump rule compares the runs with)."""
    extra = [pred_row.get(k) for k in ("critical_da_deg", "first_other_stable_da_deg", "file_critical_da_deg")]
    extra = [x for x in extra if x is not None and math.isfinite(x)]
    spec = onset_spec(side=1, da_max_deg=block.da_max_deg, tol_deg=block.bisection_tol_deg,
                      step_deg=block.scan_step_deg, extra_deg=extra, model="jsbsim_native", de_deg=de, dr_deg=0.0,
                      airplane=ref, fingerprint=airplane_fingerprint(ap), t_end_s=block.t_end_s,
                      window_s=block.t_end_s, window_bank_deg=None, dt_out_s=0.02, degree=block.degree,
                      pulse_s=None, references=references)
    return job_key(spec), spec, ap


# --- the whole map ---------------------------------------------------------------------------------
def run_block(block: JumpMap, out: Path, *, base_dir: Path | None = None, workers: int | None = None,
              scheduler=None, console=None, predictor: Predictor | None = None) -> pd.DataFrame:
    """Evaluate (or reuse) every condition of ``block`` and its native checks; returns the table.

    Everything lives under ``out/jump_map/<name>/`` (imports, ``cases/`` of the store); the caller
    writes the table. ``workers``/``scheduler`` as for :func:`pss.campaign.engine.execute`;
    ``predictor`` (default: the block's ``predictor`` key, :func:`predictors_of`) the map's predictor.
    """
    from ..airplane_file import load_airplane
    from .engine import execute, executor, progress

    folder = (Path(out) / "jump_map" / block.name).resolve()
    store = CaseStore(folder)
    store.ensure()
    conds = grid(block)
    predictor, beside = predictors_of(block, predictor)
    refs = references_of(predictor)
    specs = [(h, m, condition_spec(block, h, m, base_dir, predictor, beside)) for h, m in conds]
    keys = [job_key(s) for _, _, s in specs]
    todo = [(k, s) for k, (_, _, s) in zip(keys, specs) if not store.done(k)]
    if todo:
        ex = executor(workers if scheduler is None else None, scheduler)
        try:
            with progress(console) as prog:
                task = prog.add_task(f"jump map {block.name}", total=len(conds), completed=len(conds) - len(todo))
                inflight = {ex.submit(evaluate_condition, (k, s, str(folder), predictor, beside)): (k, s)
                            for k, s in todo}
                while inflight:
                    for fut in ex.wait(list(inflight)):
                        k, s = inflight.pop(fut)
                        _, res, _ = fut.result()
                        store.put(k, s, res, {})
                        prog.advance(task)
        finally:
            ex.close()
    results = {k: store.get(k)["result"] for k in keys}
    # native checks: one onset search per checked, predicted condition and elevator value
    checked = checked_conditions(block)
    searches, where = [], {}
    for (h, m, s), k in zip(specs, keys):
        r = results[k]
        if (h, m) not in checked or r["status"] != "ok":
            continue
        ap = load_airplane(r["import_file"])
        ref = JSBSimSource.model_validate(s["source"]).ref
        for row in r["rows"]:
            sk, sspec, sap = native_search(block, ap, ref, row["de_deg"], row, refs)
            searches.append((sk, sspec, sap))
            where[(h, m, row["de_deg"])] = sk
    if searches:
        execute([], store, searches=searches, workers=workers, scheduler=scheduler, console=console)
    rows = []
    for (h, m, s), k in zip(specs, keys):
        r = results[k]
        base = {"aircraft": block.aircraft, "altitude_ft": h, "mach": m, "status": r["status"],
                "reason": r["reason"], "da_limit_deg": r["da_limit_deg"], "predictor": s["predictor"],
                "references": refs,
                "import_file": _rel(r["import_file"], out), "import_warnings": r["import_warnings"],
                "condition_s": r["seconds"], "condition_cpu_s": _num(r.get("cpu_s"))}
        per_de = r["rows"] or [{"de_deg": float(de)} for de in block.de_deg]
        for row in per_de:
            d = {**base, **row}
            crit, limit = _num(d.get("critical_da_deg")), _num(r["da_limit_deg"])
            d["reachable"] = (None if r["status"] != "ok" or d.get("critical_kind") == UNSTABLE_AT_TRIM
                              or str(d.get("critical_kind", "")).startswith("trace stops") else
                              bool(math.isfinite(crit) and not (crit > limit)))
            fcrit = _num(d.get("file_critical_da_deg"))
            d["file_reachable"] = (None if r["status"] != "ok" or beside is None
                                   or d.get("file_critical_kind") == UNSTABLE_AT_TRIM else
                                   bool(math.isfinite(fcrit) and not (fcrit > limit)))
            d["checked"] = (h, m, d["de_deg"]) in where
            d.update(native_status="", native_onset_da_deg=math.nan, native_minus_predicted_deg=math.nan,
                     native_minus_file_deg=math.nan, native_reason="")
            if d["checked"]:
                nr = store.get(where[(h, m, d["de_deg"])])["result"]
                onset = _num(nr["onset_da_deg"])
                d.update(native_status=nr["status"], native_onset_da_deg=onset,
                         native_minus_predicted_deg=float(onset - crit) if math.isfinite(crit) else math.nan,
                         native_minus_file_deg=float(onset - fcrit) if math.isfinite(fcrit) else math.nan,
                         native_reason=nr["reason"])
            rows.append(d)
    df = pd.DataFrame(rows)
    for c in COLUMNS:
        if c not in df:
            df[c] = math.nan
    df = df[list(COLUMNS)]
    for c in COLUMNS:
        if c.endswith(("_deg", "_ft", "_s")) or c == "mach":  # JSON keeps NaN as null
            df[c] = pd.to_numeric(df[c], errors="coerce").astype(float)
    for c in ("trim_stable", "reachable", "file_reachable", "gravity_dominated"):
        df[c] = df[c].astype("boolean")
    for c in ("critical_kind", "file_critical_kind", "first_other_stable_branch", "references"):
        df[c] = df[c].astype(object).where(df[c].notna(), "").astype(str)
    df["checked"] = df["checked"].astype(bool)
    return df


def _num(x) -> float:
    """A number read back from the store (JSON keeps NaN as null)."""
    return math.nan if x is None else float(x)


def _rel(path: str, out) -> str:
    if not path:
        return ""
    try:
        return str(Path(path).resolve().relative_to(Path(out).resolve()))
    except ValueError:
        return str(path)


def summary(df: pd.DataFrame) -> dict:
    """Counts of a map (conditions = altitude x Mach; rows = conditions x elevator values) and the native
    check's |native - predicted| median and worst over the checked rows where both exist, over all of
    them (``native_abs_error_*``) and over those where gravity does not dominate (``pss_abs_error_*``:
    where a PSS verdict applies at all); with the file's prediction beside the map's, its counts
    (``file_predicted``, ``file_reachable``, ``file_compared``) and ``file_abs_error_*``."""
    cond = df.drop_duplicates(["altitude_ft", "mach"])
    both = df[df["checked"] & df["native_minus_predicted_deg"].notna()]
    err = both["native_minus_predicted_deg"].abs()
    err_pss = both.loc[~both["gravity_dominated"].fillna(False).astype(bool), "native_minus_predicted_deg"].abs()
    ok = df[df["status"] == "ok"]
    out = {"conditions": int(len(cond)), "trimmed": int((cond["status"] == "ok").sum()),
           "no_trim": int((cond["status"] == "no_trim").sum()), "refused": int((cond["status"] == "refused").sum()),
           "errors": int((cond["status"] == "error").sum()), "rows": int(len(df)),
           "predicted": int(ok["critical_da_deg"].notna().sum()),
           "unstable_at_trim": int((ok["critical_kind"] == UNSTABLE_AT_TRIM).sum()),
           "reachable": int(ok["reachable"].fillna(False).astype(bool).sum()),
           "gravity_dominated": int(ok["gravity_dominated"].fillna(False).astype(bool).sum()),
           "checked": int(df["checked"].sum()), "native_compared": int(len(err)), "pss_compared": int(len(err_pss))}
    file_err = df.loc[df["checked"] & df["native_minus_file_deg"].notna(), "native_minus_file_deg"].abs() \
        if "native_minus_file_deg" in df else pd.Series(dtype=float)
    if "file_critical_da_deg" in df and df["file_critical_da_deg"].notna().any():
        out["file_predicted"] = int(ok["file_critical_da_deg"].notna().sum())
        out["file_reachable"] = int(ok["file_reachable"].fillna(False).astype(bool).sum())
        out["file_compared"] = int(len(file_err))
    for name, e in (("native", err), ("pss", err_pss), ("file", file_err)):
        out[f"{name}_abs_error_median_deg"] = float(e.median()) if len(e) else math.nan
        out[f"{name}_abs_error_worst_deg"] = float(e.max()) if len(e) else math.nan
    return out


def write_block(block: JumpMap, df: pd.DataFrame, out: Path) -> str:
    """Write ``tables/jump_map__<name>.{csv,parquet}``; returns the Parquet path relative to ``out``."""
    from .tables import write_table

    write_table(df, Path(out) / "tables" / f"jump_map__{block.name}")
    return f"tables/jump_map__{block.name}.parquet"


def run_jump_maps(lc, out: Path, *, workers=None, scheduler=None, console=None,
                  predictor: Predictor | None = None) -> list[dict]:
    """Every ``jump_map:`` block of a campaign; returns the manifest's entries (name, aircraft, table,
    summary, the block's settings, the predictor's name)."""
    entries = []
    for block in lc.campaign.jump_map:
        df = run_block(block, out, base_dir=lc.base_dir, workers=workers, scheduler=scheduler, console=console,
                       predictor=predictor)
        s = summary(df)
        entries.append({"name": block.name, "aircraft": block.aircraft, "table": write_block(block, df, out),
                        "summary": s, "settings": block.model_dump(mode="json"),
                        "predictor": predictor_name(predictors_of(block, predictor)[0])})
        if console is not None:
            console.print(f"jump map {block.name} ({block.aircraft}): {s['conditions']} conditions, {s['trimmed']} "
                          f"trimmed, {s['checked']} native checks -> {entries[-1]['table']}")
    return entries


def run_jump_map(aircraft: str, altitude_ft, mach, de_deg=(0.0,), out: str | Path = "reports/jump_map", *,
                 name: str | None = None, workers: int | None = None, scheduler=None, console=None,
                 predictor: Predictor | None = None, draw: bool = True, **keys) -> tuple[pd.DataFrame, dict]:
    """A jump map without a campaign file (``pss jump-map``): the block ``{aircraft, altitude_ft, mach,
    de_deg, **keys}`` (keys and defaults of :class:`~pss.campaign.schema.JumpMap`, its ``predictor`` key
    spelled ``predictor_key`` here beside the ``predictor`` function; axes as lists or
    ``"LO:HI:STEP"``) into ``out`` (``tables/jump_map__<name>.*``, ``figures/jump_map__<name>.png``,
    the imports and the store under ``jump_map/<name>/``; resumable, locked while it runs).

    Returns (the table, its :func:`summary`). Bad input raises
    :class:`~pss.campaign.schema.CampaignError` naming the option and the value, before anything is written.
    """
    import re

    from .schema import parse_campaign
    from .store import RunLock

    name = name or re.sub(r"[^A-Za-z0-9_\-]", "_", str(aircraft)) or "map"
    if "predictor_key" in keys:  # the block's predictor key (full, file, both), beside the callable
        keys["predictor"] = keys.pop("predictor_key")
    block = {"name": name, "aircraft": aircraft, "altitude_ft": _plain(altitude_ft), "mach": _plain(mach),
             "de_deg": _plain(de_deg), **{k: v for k, v in keys.items() if v is not None}}
    lc = parse_campaign({"name": name, "jump_map": [block]}, source="pss jump-map", base_dir=Path.cwd())
    blk = lc.campaign.jump_map[0]
    out = Path(out)
    with RunLock(out):
        t0 = time.perf_counter()
        df = run_block(blk, out, base_dir=Path.cwd(), workers=workers, scheduler=scheduler, console=console,
                       predictor=predictor)
        write_block(blk, df, out)
        s = summary(df)
        s["wall_s"] = time.perf_counter() - t0
        if draw:
            from ..report.jump_map import figure

            figure(df, out / "figures" / f"jump_map__{blk.name}.png",
                   f"{aircraft}: predicted critical aileron over the flight envelope")
    return df, s


def _plain(v):
    """Tuples (from a caller) as lists, the schema's spelling."""
    return list(v) if isinstance(v, tuple) else v
