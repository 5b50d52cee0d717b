"""``pss run``: validate a campaign, run it (resumable), write tables, recordings and the HTML report.

Output folder layout (everything the report needs, nothing else)::

    <out>/campaign.yaml        copy of the campaign file as run
    <out>/cases/<key>.json     one finished job each (+ <key>.parquet time histories); resume skips these
    <out>/pss/*.parquet        PSS branches, candidates, elevator summaries, boundaries, states per case
    <out>/tables/agreement.{csv,parquet}, <out>/tables/cases.{csv,parquet},
    <out>/tables/jump_sets.{csv,parquet}   one row per interval of |da| where a simulator jumps
    <out>/recordings/*.rrd     one rerun recording per simulated case (open with ``rerun FILE.rrd``)
    <out>/manifest.json        what was run, for the report
    <out>/index.html, <out>/figures/*.png   the report
"""

from __future__ import annotations

import hashlib
import json
import math
import shutil
import time
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

import pandas as pd
from rich.console import Console

from .. import recording
from ..core.cycles.families import cpu_seconds as cycle_cpu_seconds
from ..calibration import shipped_report
from ..console_table import console_width, render
from ..paths import UnsafePathError, output_folder
from ..report import build_report
from ..report.summary import rates_in_degps  # p in deg/s, as every plot shows it
from . import adapters, blocks, imports
from .engine import check_scheduler, default_workers, execute, progress
from .plan import Plan, build_plan, paper_claims, setting_id
from .schema import SCHEMA_VERSION, CampaignError, LoadedCampaign, load_campaign
from .store import STORE_FORMAT, CaseStore, RunLock, StoreError, _atomic_write_bytes, _jsonable, atomic_write
from .tables import (agreement_table, cases_table, claims_list, claims_summary, claims_summary_by_set,
                     grade_counts, jump_sets_table, models_of, summary_rows, write_table)
from .envelope import check_envelopes, write_envelopes

DEFAULT_CAMPAIGN = Path("campaigns") / "schy_hannah_1977.yaml"


def find_default_campaign(cwd: Path | None = None) -> Path:
    """``campaigns/schy_hannah_1977.yaml`` under the current directory, else under the repository root
    (the folder holding the ``pss`` package, for a source checkout or an editable install)."""
    cwd = Path.cwd() if cwd is None else Path(cwd)
    repo = Path(__file__).resolve().parents[2]
    for base in (cwd, repo):
        if (base / DEFAULT_CAMPAIGN).is_file():
            return base / DEFAULT_CAMPAIGN
    raise CampaignError(f"no campaign file given and {DEFAULT_CAMPAIGN} found neither in {cwd} nor in {repo}")


def output_dir(lc: LoadedCampaign, out: str | Path | None) -> Path:
    what = "--out" if out is not None else "output"
    p = Path(out) if out is not None else Path(lc.campaign.output) if lc.campaign.output else Path("reports") / lc.name
    try:
        return output_folder(p, what)
    except UnsafePathError as err:
        raise CampaignError(str(err)) from None


def _pss_artifacts(lc: LoadedCampaign, plan: Plan, out: Path, console: Console, progress_cb=None) -> dict:
    """PSS tables for the report and the recordings; written atomically under <out>/pss/."""
    pss_dir = out / "pss"
    pss_dir.mkdir(parents=True, exist_ok=True)
    files: dict = {"branches": {}, "candidates": {}, "summary": {}, "boundary": {}, "solve": {}}

    def save(df: pd.DataFrame, name: str) -> str:
        data = pd.DataFrame(df).reset_index(drop=True)
        atomic_write(pss_dir / (name + ".parquet"), lambda p: data.to_parquet(p, index=False))
        return f"pss/{name}.parquet"

    for sid, cands in plan.candidates.items():
        files["candidates"][sid] = save(cands, f"candidates__{sid}")
    for sid, cands in plan.candidates_full.items():  # the full model's (predictor: [file, full])
        files.setdefault("candidates_full", {})[sid] = save(cands, f"candidates_full__{sid}")
    camp = lc.campaign
    for study in camp.studies:
        st = plan.settings[study.name]
        ap = lc.airplanes[study.airplane]
        for de in study.de_deg:
            for dr in study.dr_deg:
                sid = setting_id(study.name, de, dr)
                df = adapters.branches(ap, de, dr, study.da_range_deg, st.degree)
                files["branches"][sid] = save(df, f"branches__{sid}")
                if progress_cb:
                    progress_cb()
        if study.elevator_summary_de_deg:
            parts = []
            for de in study.elevator_summary_de_deg:
                b = adapters.branches(ap, de, study.dr_deg[0], study.da_range_deg, st.degree).copy()
                b.insert(0, "de_deg", de)
                parts.append(b)
            files["summary"][study.name] = save(pd.concat(parts, ignore_index=True), f"summary__{study.name}")
        if study.boundary_de_deg:
            files["boundary"][study.name] = save(
                adapters.critical_boundary(ap, study.boundary_de_deg, study.dr_deg[0]),
                f"boundary__{study.name}")
    _cycle_artifacts(lc, plan, out, files, save)
    for c in plan.cases:
        st = plan.settings[c.study]
        ap = lc.airplanes[c.airplane]
        parts = []
        ats = [("held", c.da_deg)] + ([("after pulse", 0.0)] if c.pulse_s is not None else [])
        for at, da in ats:
            # each solution with the numeral of its branch (pss.core.labels, as the branches tables)
            s = adapters.solve(ap, da, c.de_deg, c.dr_deg, st.degree, label=True)
            s.insert(0, "at", at)
            s.insert(1, "da_deg", da)
            parts.append(s)
        files["solve"][c.case_id] = save(pd.concat(parts, ignore_index=True), f"solve__{c.case_id}")
    return files


#: Columns of the run's cycles table (``tables/cycles``): one row per Hopf point of every setting.
CYCLE_TABLE_COLUMNS = ["study", "airplane", "de_deg", "dr_deg", "family", "hopf_da_deg", "p", "omega",
                       "lyapunov1", "criticality", "orbits", "stable_orbits", "da_min_deg", "da_max_deg",
                       "p_min", "p_max", "period_max_s", "folds", "period_doublings", "tori", "end", "end_da_deg"]


def _cycle_artifacts(lc: LoadedCampaign, plan: Plan, out: Path, files: dict, save) -> None:
    """The families of periodic orbits of every setting with a branch table (once per airplane, elevator
    and rudder value and range; the critical controls of the plan share the computation):
    ``pss/cycles__<sid>.parquet`` (orbits: da_deg, period_s, p_min, p_max, stable, ... in order along each
    family, read by the report's bifurcation diagrams), ``pss/cycle_events__<sid>.parquet``, and (in
    ``files["_cycle_table"]``, written to ``tables/cycles`` with the other tables) one row per Hopf point:
    its first Lyapunov coefficient, the family's extent and stability, its events and how it ends."""
    rows = []
    for study in lc.campaign.studies:
        st = plan.settings[study.name]
        ap = lc.airplanes[study.airplane]
        for de in study.de_deg:
            for dr in study.dr_deg:
                sid = setting_id(study.name, de, dr)
                orbits, events, hopf = adapters.cycles(ap, de, dr, study.da_range_deg, st.degree)
                files.setdefault("cycles", {})[sid] = save(orbits, f"cycles__{sid}")
                files.setdefault("cycle_events", {})[sid] = save(events, f"cycle_events__{sid}")
                for _, h in hopf.iterrows():
                    o = orbits[orbits["family"] == h["family"]]
                    e = events[events["family"] == h["family"]]
                    end = e[e["kind"] == "end"]
                    rows.append({"study": study.name, "airplane": ap.name, "de_deg": de, "dr_deg": dr,
                                 "family": int(h["family"]), "hopf_da_deg": h["hopf_da_deg"], "p": h["p"],
                                 "omega": h["omega"], "lyapunov1": h["lyapunov1"], "criticality": h["criticality"],
                                 "orbits": len(o), "stable_orbits": int(o["stable"].sum()),
                                 "da_min_deg": o["da_deg"].min(), "da_max_deg": o["da_deg"].max(),
                                 "p_min": o["p_min"].min(), "p_max": o["p_max"].max(),
                                 "period_max_s": o["period_s"].max(),
                                 "folds": int((e["kind"] == "fold").sum()),
                                 "period_doublings": int((e["kind"] == "period_doubling").sum()),
                                 "tori": int((e["kind"] == "torus").sum()),
                                 "end": str(end["reason"].iloc[-1]).split(" ")[0] if len(end) else "",
                                 "end_da_deg": float(end["da_deg"].iloc[-1]) if len(end) else float("nan")})
    # written with the other tables, after the simulations (a run killed midway leaves no tables)
    files["_cycle_table"] = pd.DataFrame(rows, columns=CYCLE_TABLE_COLUMNS)


def _manifest(lc: LoadedCampaign, plan: Plan, pss_files: dict, recordings: dict, stats: dict,
              claims: list | None = None) -> dict:
    camp = lc.campaign
    claims = claims or []
    return {
        "models": models_of(plan), "claims": claims, "claims_summary": claims_summary(claims),
        "claims_summary_by_set": claims_summary_by_set(claims),
        "name": camp.name, "title": camp.title, "description": camp.description, "source": lc.source,
        "studies": [{"name": s.name, "airplane": s.airplane, "airplane_name": lc.airplanes[s.airplane].name,
                     "de_deg": list(s.de_deg), "dr_deg": list(s.dr_deg), "da_range_deg": list(s.da_range_deg),
                     "cases_da_deg": list(s.cases_da_deg), "critical": s.critical, "paper": s.paper,
                     "airplane_set": s.airplane_set,
                     "claims": [c.model_dump(mode="json") for c in s.claims],
                     "elevator_summary_de_deg": list(s.elevator_summary_de_deg),
                     "certified_envelope": (s.certified_envelope.model_dump(mode="json")
                                            if s.certified_envelope else None),
                     "settings": plan.settings[s.name].model_dump(mode="json")} for s in camp.studies],
        "cases": [{"case_id": c.case_id, "study": c.study, "airplane": c.airplane, "de_deg": c.de_deg,
                   "dr_deg": c.dr_deg, "da_deg": c.da_deg, "pulse_s": c.pulse_s, "t_end_s": c.t_end_s,
                   "keys": c.keys} for c in plan.cases],
        "searches": [{"study": s.study, "airplane": s.airplane, "de_deg": s.de_deg, "dr_deg": s.dr_deg,
                      "side": s.side, "model": s.model, "key": s.key} for s in plan.searches],
        "pss": pss_files, "recordings": recordings, "notes": plan.notes, "stats": stats,
        "schema_version": SCHEMA_VERSION, "store_format": STORE_FORMAT,
    }


def run_campaign(campaign: str | Path | LoadedCampaign, out: str | Path | None = None, *,
                 workers: int | None = None, scheduler: str | None = None, console: Console | None = None,
                 report: bool = True, recordings: bool = True) -> dict:
    """Run a campaign end to end; returns the manifest dict (also written to ``<out>/manifest.json``).

    Validation happens first: a bad campaign raises :class:`CampaignError` before anything is written.
    Finished jobs already in ``<out>/cases`` are not run again.
    """
    console = console or Console(stderr=False)
    t0 = time.perf_counter()
    lc = campaign if isinstance(campaign, LoadedCampaign) else load_campaign(campaign)
    out = output_dir(lc, out)
    if workers is not None and workers < 1:
        raise CampaignError(f"--workers: must be at least 1, got {workers}")
    if scheduler:
        try:
            check_scheduler(scheduler)
        except ConnectionError as err:
            raise CampaignError(str(err)) from None

    check_envelopes(lc)
    ensemble = blocks.block("ensemble", lc.source) if lc.campaign.ensemble else None  # pss.ensemble registers it
    if ensemble is not None:  # a declared ensemble's folder holding another ensemble: refused before any write
        try:
            ensemble.check(lc, out)
        except ValueError as err:
            raise CampaignError(str(err)) from None
    import_notes, lock = [], None
    if imports.sources(lc):  # studies naming a JSBSim aircraft: imported into <out>/imported first
        paper_claims(lc)  # the last check that needs no import, before anything is written
        lock = _lock(out)
        try:
            import_notes = imports.import_sources(lc, out, console)
        except BaseException:
            lock.release()
            raise
    cycles_cpu0 = cycle_cpu_seconds()
    with console.status("PSS: candidate critical controls"):
        plan = build_plan(lc)  # calls the predictor for candidates; writes nothing
    plan.notes[:0] = import_notes
    if lock is None:
        lock = _lock(out)
    src = Path(lc.source)
    if src.is_file():
        atomic_write(out / "campaign.yaml", lambda p: shutil.copyfile(src, p))
    console.print(f"[bold]pss run[/bold] {lc.name}: {len(plan.cases)} cases, {len(plan.searches)} onset "
                  f"searches -> {out}")
    for n in plan.notes:
        console.print(f"[yellow]note:[/yellow] {n}")
    with console.status("PSS: branches, summaries, boundaries, states of every case"):
        pss_files = _pss_artifacts(lc, plan, out, console)
    envelopes = {"computed": 0, "reused": 0}

    cycle_table = pss_files.pop("_cycle_table")
    pss_files["envelope"], envelopes = write_envelopes(lc, plan, out, console)
    store = CaseStore(out)
    stats = execute(plan.jobs, store, searches=plan.search_jobs, workers=workers, scheduler=scheduler,
                    console=console)
    for key, why in store.damaged.items():
        console.print(f"[yellow]note:[/yellow] cached result {key} was not used and was recomputed: {why}")
    stats["damaged_recomputed"] = len(store.damaged)
    # the families of periodic orbits computed in this process (critical controls and cycles tables)
    stats["cycles_cpu_s"] = cycle_cpu_seconds() - cycles_cpu0
    ensembles = []
    if ensemble is not None:  # the campaign's ensemble: block, on the same engine (pss.ensemble.campaign)
        ensembles = ensemble.run(lc, out, workers=workers, scheduler=scheduler, console=console)
    jump_maps = []
    if lc.campaign.jump_map:  # the campaign's jump_map: block, on the same engine (pss.campaign.jump_map)
        from .jump_map import run_jump_maps

        jump_maps = run_jump_maps(lc, out, workers=workers, scheduler=scheduler, console=console)
    import_tab = _import_table(lc, out, console) if lc.campaign.import_table is not None else None
    stats["envelopes_computed"], stats["envelopes_reused"] = envelopes["computed"], envelopes["reused"]
    names = {k: ap.name for k, ap in lc.airplanes.items()}
    try:  # every table is built (every entry checked) before any is written
        agreement = agreement_table(plan, store, lc.campaign, names,
                                    {sid: pd.read_parquet(out / rel) for sid, rel in pss_files["branches"].items()},
                                    {sid: pd.read_parquet(out / rel) for sid, rel in pss_files.get("cycles", {}).items()})
        cases = cases_table(plan, store, names)
    except StoreError as err:
        raise CampaignError(str(err)) from None
    write_table(agreement, out / "tables" / "agreement")
    write_table(cases, out / "tables" / "cases")
    write_table(jump_sets_table(plan, store, names), out / "tables" / "jump_sets")
    write_table(cycle_table, out / "tables" / "cycles")
    budgets = _error_budgets_up_to_date(lc, agreement, out, console)
    recs = _recordings_up_to_date(lc, plan, store, out, console) if recordings else {}
    stats["wall_s"] = time.perf_counter() - t0
    stats["workers"] = workers or (None if scheduler else default_workers())
    manifest = _manifest(lc, plan, pss_files, recs, stats, claims_list(plan, store))
    if ensembles:
        manifest["ensembles"] = ensembles
    cal = shipped_report([st["airplane"] for st in manifest["studies"]])  # the report only writes it out
    if cal:
        manifest["calibration_report"] = cal
    if jump_maps:
        manifest["jump_maps"] = jump_maps
    if budgets:
        manifest["error_budget"] = budgets
    if import_tab:
        manifest["import_table"] = import_tab
    _atomic_write_bytes(out / "manifest.json", json.dumps(_jsonable(manifest), indent=1).encode())
    if report:
        manifest["report"] = str(_report_up_to_date(out, manifest, console))
    stats["wall_s"] = time.perf_counter() - t0
    summary(console, out, manifest, cases)
    if import_tab:
        from .import_table import summary_line

        console.print(f"{summary_line(import_tab['summary'])} -> {out / import_tab['table']}", markup=False,
                      highlight=False)
    lock.release()
    return manifest


# --- resume: what is up to date is not rebuilt ------------------------------------------------------
# A resumed run of a finished campaign re-derives its tables (cheap), but the recordings and the report
# are rebuilt only when one of their inputs changed. The check is by content, never by time stamps:
# a stamp under <out>/.pss-uptodate/ records the SHA-256 of every input file (and of the plan or the
# manifest they were built from, and of the pss package's source and the versions of the libraries
# that draw them) and of every output written; the step is skipped only when the inputs hash the same
# AND every output still exists with the content it was written with (an edited or deleted figure,
# page or recording is rebuilt).
UPTODATE_DIR = ".pss-uptodate"


def _sha_file(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _code_digest() -> str:
    """SHA-256 of every .py file of the pss package and the versions of the libraries that write the
    recordings and the report (rerun-sdk, matplotlib, pandas)."""
    root = Path(__file__).resolve().parents[1]
    h = hashlib.sha256()
    for f in sorted(root.rglob("*.py")):
        h.update(f.relative_to(root).as_posix().encode())
        h.update(f.read_bytes())
    for lib in ("rerun-sdk", "matplotlib", "pandas"):
        try:
            h.update(f"{lib}={version(lib)}".encode())
        except PackageNotFoundError:
            h.update(f"{lib}=none".encode())
    return h.hexdigest()


def inputs_digest(out: Path, patterns: list[str], extra) -> str:
    """SHA-256 over the code (:func:`_code_digest`), ``extra`` (JSON) and every file of ``out`` matching
    ``patterns`` (names relative to ``out`` and contents)."""
    h = hashlib.sha256(_code_digest().encode())
    h.update(json.dumps(_jsonable(extra), sort_keys=True, default=str).encode())
    files = sorted({f for pat in patterns for f in out.glob(pat) if f.is_file()})
    for f in files:
        h.update(f.relative_to(out).as_posix().encode())
        h.update(_sha_file(f).encode())
    return h.hexdigest()


def _stamp_path(out: Path, name: str) -> Path:
    return out / UPTODATE_DIR / f"{name}.json"


def up_to_date(out: Path, name: str, inputs: str):
    """The recorded result of step ``name`` when its inputs hash to ``inputs`` and every output it wrote
    is still there with the same content; else None (the step must run)."""
    try:
        st = json.loads(_stamp_path(out, name).read_text())
    except (OSError, ValueError):
        return None
    if not isinstance(st, dict) or st.get("inputs") != inputs or not isinstance(st.get("outputs"), dict):
        return None
    for rel, sha in st["outputs"].items():
        p = out / rel
        if not p.is_file() or _sha_file(p) != sha:
            return None
    return st.get("result")


def stamp(out: Path, name: str, inputs: str, outputs: list[Path], result) -> None:
    """Record that step ``name`` ran on ``inputs`` and wrote ``outputs`` (checksummed) with ``result``."""
    body = {"inputs": inputs, "result": result,
            "outputs": {p.relative_to(out).as_posix(): _sha_file(p) for p in sorted(set(outputs)) if p.is_file()}}
    _stamp_path(out, name).parent.mkdir(parents=True, exist_ok=True)
    _atomic_write_bytes(_stamp_path(out, name), json.dumps(_jsonable(body), indent=1).encode())


def _recordings_inputs(lc: LoadedCampaign, plan: Plan, out: Path) -> str:
    extra = {"cases": [(c.case_id, c.study, c.airplane, c.de_deg, c.dr_deg, c.da_deg, c.pulse_s, c.keys)
                       for c in plan.cases],
             "searches": [(s.study, s.airplane, s.de_deg, s.dr_deg, s.side, s.model, s.key) for s in plan.searches],
             "airplanes": {k: repr(ap) for k, ap in lc.airplanes.items()}}
    return inputs_digest(out, ["cases/*", "pss/solve__*.parquet"], extra)


def _recordings_up_to_date(lc: LoadedCampaign, plan: Plan, store: CaseStore, out: Path, console: Console) -> dict:
    """:func:`write_recordings`, skipped (its result reused) when nothing it reads has changed."""
    inputs = _recordings_inputs(lc, plan, out)
    done = up_to_date(out, "recordings", inputs)
    if isinstance(done, dict):
        console.print(f"recordings: up to date ({len(done)} files; inputs unchanged), not rebuilt")
        return done
    done = write_recordings(lc, plan, store, out, console)
    stamp(out, "recordings", inputs, [out / rel for rel in done.values()], done)
    return done


def _error_budgets_up_to_date(lc: LoadedCampaign, agreement: pd.DataFrame, out: Path, console: Console) -> dict:
    """The studies' error budgets (:mod:`pss.campaign.error_budget`) in ``tables/error_budget.*``, skipped
    (the table reused) when the requests and the imported files are unchanged; {} when none is asked."""
    from . import error_budget

    reqs = error_budget.requests(lc, agreement)
    if not reqs:
        return {}
    inputs = inputs_digest(out, ["imported/*.yaml"], {"error_budget": reqs})
    done = up_to_date(out, "error_budget", inputs)
    if isinstance(done, dict):
        console.print(f"error budget: up to date ({len(reqs)} elevators; inputs unchanged), not recomputed")
        return done
    with console.status("error budget") as status:
        df = error_budget.compute(lc, reqs, progress=lambda msg: status.update(f"error budget: {msg}"))
    write_table(df, out / "tables" / "error_budget")
    done = {"table": "tables/error_budget.parquet", "settings": len(reqs)}
    stamp(out, "error_budget", inputs, [out / "tables" / "error_budget.parquet", out / "tables" / "error_budget.csv"],
          done)
    return done


def _import_table(lc: LoadedCampaign, out: Path, console: Console) -> dict:
    """The campaign's ``import_table:`` block (:mod:`pss.campaign.import_table`) into
    ``tables/import_table.*``; its finished rows are reused (keyed by the attempt and the code)."""
    from .import_table import run_table

    df, s = run_table(lc.campaign.import_table, out, _code_digest(), console=console)
    write_table(df, out / "tables" / "import_table")
    return {"table": "tables/import_table.parquet", "summary": s,
            "settings": lc.campaign.import_table.model_dump(mode="json")}


def _report_inputs(out: Path, manifest: dict) -> str:
    # the manifest without the statistics of this invocation (the page shows those of the invocation
    # that built it, and says so)
    body = {k: v for k, v in manifest.items() if k not in ("stats", "report")}
    return inputs_digest(out, ["tables/*.parquet", "pss/*", "cases/*.parquet", "campaign.yaml",
                               "ensembles/**/*"], body)


def _report_up_to_date(out: Path, manifest: dict, console: Console) -> Path:
    """The HTML report (:func:`pss.report.build_report`), skipped when nothing it reads has changed."""
    inputs = _report_inputs(out, manifest)
    if up_to_date(out, "report", inputs) is not None:
        console.print("report: up to date (inputs unchanged), not rebuilt")
        return out / "index.html"
    page = build_report(out)
    outputs = [page, out / "tables" / "columns.csv"] + [p for d in ("figures", "airplanes")
                                                       for p in (out / d).glob("*") if p.is_file()]
    stamp(out, "report", inputs, outputs, str(page.relative_to(out)))
    return page


def _lock(out: Path) -> RunLock:
    try:
        return RunLock(out).acquire()  # creates <out>; a second run on it stops here, with a message
    except StoreError as err:
        raise CampaignError(str(err)) from None


def write_recordings(lc: LoadedCampaign, plan: Plan, store: CaseStore, out: Path, console: Console) -> dict:
    """One .rrd per explicit case (every simulator), per onset search (its bracketing cases, named by the
    aileron values they hold), and ``campaign.rrd`` with every explicit case, one viewer tab each."""
    rec_dir = out / "recordings"
    rec_dir.mkdir(parents=True, exist_ok=True)
    done = {}
    items = []
    with progress(console) as prog:
        task = prog.add_task("recordings", total=len(plan.cases) + len(plan.searches) + 1)
        for c in plan.cases:
            items.append(_record_case(lc, c, store, out, rec_dir, done))
            prog.advance(task)
        for s in plan.searches:
            _record_search(lc, s, store, rec_dir, done)
            prog.advance(task)
        if items:
            path = recording.write_campaign(rec_dir / "campaign.rrd", items)
            done["campaign"] = f"recordings/{path.name}"
        prog.advance(task)
    return done


def _verdict_text(res: dict) -> dict:
    """A simulator's verdict for the recording: one sentence and the onset time (NaN if none)."""
    status = res.get("status", "")
    onset = res.get("onset_s")
    onset = float(onset) if onset is not None else math.nan
    if status not in ("ok", "no jump"):
        text = f"{status}: {res.get('reason') or ''}".strip(": ")
    else:
        v = res.get("verdict") or ("jump" if res.get("jumped") else "no_jump")
        text = {"jump": "jump", "jump_after_window": "jump after the window", "no_jump": "no jump"}.get(v, v)
        if v != "no_jump" and math.isfinite(onset):
            text += f" at {onset:.2f} s"
        where = res.get("arrived") or (res.get("branch") if v != "no_jump" else "")
        if where:
            text += f" -> {rates_in_degps(where)}"
    return {"text": text, "onset_s": onset}


def _record_case(lc, c, store, out, rec_dir, done) -> dict:
    hist, verdicts = {}, {}
    for model, key in c.keys.items():
        h = store.histories(key).get("case")
        if h is not None:
            hist[model] = h
        rec = store.get(key)
        if rec is not None:
            verdicts[model] = _verdict_text(rec["result"])
    sol = out / "pss" / f"solve__{c.case_id}.parquet"
    pss_states = pd.read_parquet(sol) if sol.exists() else None
    path = rec_dir / f"{c.case_id}.rrd"
    ap = lc.airplanes[c.airplane]
    title = f"{c.study}: {ap.name} da={c.da_deg:g} de={c.de_deg:g} dr={c.dr_deg:g} deg"
    controls = {"da_deg": c.da_deg, "de_deg": c.de_deg, "dr_deg": c.dr_deg, "pulse_s": c.pulse_s}
    recording.write_case(path, ap, hist, pss_states, title=title, controls=controls, verdicts=verdicts)
    done[c.case_id] = f"recordings/{path.name}"
    return {"name": c.case_id, "ap": ap, "histories": hist, "pss_states": pss_states, "title": title,
            "controls": controls, "verdicts": verdicts}


def _record_search(lc, s, store, rec_dir, done):
    res = store.get(s.key)["result"]
    hist, verdicts, held = {}, {}, {}
    for lab, k in (("below", res.get("lo_key")), ("onset", res.get("hi_key"))):
        h = store.histories(k).get("case") if k else None
        if h is not None:
            name = f"{s.model}_{lab}"
            hist[name] = h
            r = store.get(k)
            spec = (r or {}).get("spec", {})
            if r is not None:
                verdicts[name] = _verdict_text(r["result"])
            if spec.get("da_deg") is not None:
                held[lab] = float(spec["da_deg"])
    if not hist:
        return
    vals = "_".join(f"{lab}{'m' if v < 0 else ''}{abs(v):.2f}".replace(".", "p") for lab, v in held.items())
    name = f"onset__{setting_id(s.study, s.de_deg, s.dr_deg)}_side{'p' if s.side > 0 else 'm'}_{s.model}" + (
        f"__da_{vals}" if vals else "")
    path = rec_dir / f"{name}.rrd"
    what = ", ".join(f"{lab} da = {v:g} deg" for lab, v in held.items())
    for lab, v in held.items():
        if f"{s.model}_{lab}" in verdicts:
            verdicts[f"{s.model}_{lab}"]["text"] = f"da = {v:g} deg: " + verdicts[f"{s.model}_{lab}"]["text"]
    recording.write_case(path, lc.airplanes[s.airplane], hist, None,
                         title=f"{s.study}: onset search {s.model}, side {s.side:+d}; {what}",
                         controls={"da_deg": held.get("onset", math.nan), "de_deg": s.de_deg, "dr_deg": s.dr_deg,
                                   "pulse_s": None} if "onset" in held else None,
                         verdicts=verdicts)
    done[name] = f"recordings/{path.name}"


def claims_lines(manifest: dict) -> list[str]:
    """ "the paper's claims reproduced: k of n" per simulator, held-out and fitted counted apart."""
    summ = manifest.get("claims_summary") or {}
    if not summ:
        return []
    lines = ["the paper's claims reproduced (held out = not used to calibrate the airplane):"]
    by_set = manifest.get("claims_summary_by_set") or {}
    for name, ss in by_set.items():  # studies labelled airplane_set: each set apart, not their sum
        lines.append(f"  set {name or '(none)'}:")
        lines += [f"    {m}: {ss[m]['held_out']['k']} of {ss[m]['held_out']['n']} held out, {ss[m]['fitted']['k']} "
                  f"of {ss[m]['fitted']['n']} fitted" for m in manifest.get("models", list(ss)) if m in ss]
    for m in ([] if by_set else manifest.get("models", list(summ))):
        d = summ.get(m)
        if d is None:
            continue
        h, f = d["held_out"], d["fitted"]
        lines.append(f"  {m}: {h['k']} of {h['n']} held out, {f['k']} of {f['n']} fitted")
    bad = [c for c in manifest.get("claims", []) if c.get("matches") is False]
    groups: dict = {}  # one line per claim: the simulators that differ from it
    for c in bad:
        groups.setdefault((c["study"], c.get("claim_index"), c.get("case_id")), []).append(c)
    for (study, _, case_id), cs in list(groups.items())[:12]:
        c = cs[0]
        paper = (("jump" if c["paper_jump"] else "no jump") if c["paper_jump"] is not None else
                 "critical |da| " + "-".join(f"{v:g}" for v in c.get("paper_critical_deg", [])) + " deg")
        ours = "; ".join(f"{x['model']} {x['verdict']}" for x in cs)
        lines.append(f"  [red]differs[/red] {case_id or study + ' (critical aileron)'} ({c['role']}): "
                     f"paper {paper}; {ours}")
    if len(groups) > 12:
        lines.append(f"  ... {len(groups) - 12} more claims differ: manifest.json (claims)")
    return lines


def summary(console: Console, out: Path, manifest: dict, cases: pd.DataFrame) -> None:
    """One screen: counts, divergences, the agreement table (its first 20 rows, every value whole:
    :func:`pss.console_table.render` at the console's width, none when piped), where the outputs are."""
    st = manifest["stats"]
    agr = pd.read_parquet(out / "tables" / "agreement.parquet") if (out / "tables" / "agreement.parquet").exists() else pd.DataFrame()
    console.rule(f"[bold]{manifest['name']}[/bold]")
    for line in claims_lines(manifest):
        console.print(line)
    n_div = int((cases["status"] == "diverged").sum()) if len(cases) else 0
    console.print(f"cases + onset searches {st['total']} (finished now {st['ran']}, before {st['skipped']}); "
                  f"simulations run {st.get('sims_run', 0)} on {st.get('engine', '?')}; simulated cases "
                  f"{len(cases)}, diverged {n_div}; wall {st['wall_s']:.1f} s")
    if len(agr):
        models = [m for m in manifest.get("models", []) if f"{m}_onset_da_deg" in agr]
        grav = "gravity_dominated" in agr
        cols, rows = summary_rows(agr.head(20), models)
        # the simulators' columns by their full names: the table is never cut, and two shortened names
        # can coincide ("gravity" of gravity_free and of the gravity column)
        n0 = cols.index("paper") + 1
        cols = cols[:n0] + models + cols[n0 + len(models):]
        table = {c: [r[i] for r in rows] for i, c in enumerate(cols)}
        # every value whole: one aligned table when it fits (always when piped into a log), column
        # groups from 100 columns, key/value blocks below; printed as is (rich neither wraps nor crops it)
        console.print(render(table, width=console_width(console.file)), markup=False, highlight=False,
                      soft_wrap=True)
        for m, d in grade_counts(agr, models).items():
            console.print(f"  {m}: {d['sharp']} sharp, {d['inside_band']} inside the band, {d['disagrees']} "
                          f"disagree" + (f", {d['unresolved']} unresolved" if d["unresolved"] else "")
                          + (f", {d['no_verdict']} without a verdict" if d["no_verdict"] else "")
                          + (f"; paper's critical range met {d['paper']['k']} of {d['paper']['n']}"
                             if d["paper"]["n"] else "; no critical claim of the paper"))
        console.print("onset: first |da| jumping within the window (none: no jump); * the jump set has several "
                      "intervals (tables/jump_sets.csv); grade against PSS: S sharp (at the critical control), "
                      "B inside the band (PSS allows a jump there without pinning it), D disagrees, U unresolved; "
                      "paper: the paper's critical range, x where a simulator's onset lies outside it" + ("; gravity: |da| from which the gravity-free and Appendix-A "
                                                "runs end apart below the PSS jump region (the PSS method does "
                                                "not apply there)" if grav else ""))
        if len(agr) > 20:
            console.print(f"... {len(agr) - 20} more rows in {out / 'tables' / 'agreement.csv'}")
    if n_div:
        d = cases[cases["status"] == "diverged"].head(5)
        for _, r in d.iterrows():
            console.print(f"[red]diverged[/red] {r['airplane']} {r['model']} da={r['da_deg']:g}: {r['reason']} "
                          f"at t={r['t_fail_s']:.2f} s")
    console.print(f"tables: {out / 'tables'}   recordings: {out / 'recordings'} (open: rerun FILE.rrd)")
    if manifest.get("report"):
        console.print(f"report: {manifest['report']}")


def restrict(lc: LoadedCampaign, checks=None, studies=None) -> LoadedCampaign:
    """The same campaign with only the given checks (simulators) and studies (by name).

    Raises :class:`CampaignError` naming an unknown check or study."""
    camp = lc.campaign
    if checks is not None:
        checks = tuple(checks)
        known = sorted({m for s in camp.studies for m in (s.checks or ())} | set(camp.settings.checks))
        bad = [m for m in checks if m not in known]
        if bad or not checks:
            raise CampaignError(f"{lc.source}: checks {bad or list(checks)} not in the campaign's checks {known}")
        studies_ = tuple(s.model_copy(update={"checks": tuple(m for m in s.checks if m in checks) or checks})
                         if s.checks else s for s in camp.studies)
        camp = camp.model_copy(update={"settings": camp.settings.model_copy(update={"checks": checks}),
                                       "studies": studies_})
    if studies is not None:
        names = [s.name for s in camp.studies]
        bad = [n for n in studies if n not in names]
        if bad or not studies:
            raise CampaignError(f"{lc.source}: unknown studies {bad or list(studies)}; known: {names}")
        camp = camp.model_copy(update={"studies": tuple(s for s in camp.studies if s.name in studies)})
    return LoadedCampaign(camp, lc.airplanes, lc.source, lc.base_dir)
