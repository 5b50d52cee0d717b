"""``pss ensemble``: sample, accept, simulate, tabulate -- in persisted chunks, on a process pool or Dask.

Work is cut into chunks of members (``chunk`` members per job). A worker (:func:`run_chunk`) builds each
member, evaluates its PSS statements and, if it meets them all, runs every time-history claim of the
airplane in the Appendix-A and gravity-free models (batched integrator). The parent puts each chunk's rows
into the campaign store (:class:`pss.campaign.store.CaseStore`, ``OUT/cases/<key>.json`` and ``.parquet``,
checksummed; the key is that of the chunk's spec, :func:`chunk_spec`) the moment it returns, so a killed run
resumes where it stopped and a damaged entry is recomputed (the identity of a run -- airplane, seed, prior
file and its hash, chunk size, JSBSim subsample size -- is in ``OUT/ensemble.json`` and a different one in
the same directory is refused; the number of samples may change, and the chunks of the common prefix of the
seed's Sobol sequence are reused: their specs hold the same rows). Then JSBSim runs on a seeded random
subsample of the accepted members (``jsbsim`` of them; stage ``jsbsim``), the simulated critical aileron
(:func:`pss.ensemble.claims.simulated_critical`, Appendix A) on another seeded subsample (``critical`` of
them; stage ``critical``), and the tables and the report page are assembled from the store's entries, in
member order, whatever the executor.

Outputs: ``members.parquet`` (one row per sample), ``claims.csv``/``.parquet``, ``separation.csv``,
``ensemble.json`` (identity, timings, the facts the report page shows besides the tables), ``report.html``
with its PNG (:func:`pss.report.ensemble.write_report`, from these files).
"""

from __future__ import annotations

import copy
import functools
import hashlib
import json
import time
from pathlib import Path

import numpy as np
import pandas as pd
from rich.progress import Progress

from ..airplane_file import airplane_to_dict, load_airplane
from ..campaign.engine import check_scheduler, executor
from ..campaign.jobs import code_fingerprint, job_key
from ..campaign.store import CaseStore, _jsonable
from ..paths import atomic_write
from ..report.ensemble import write_report
from ..validation.paper_cases import critical_claims
from .accept import SAMPLERS_TRIED, SOLVE_FOR, accept, condition, critical_target
from .claims import CRITICAL_GRID, SIM_MODELS, claims_for, nan_columns, run_claims, run_claims_jsbsim, simulated_critical
from ..prior_file import DEFAULT_PRIORS, load_prior
from .sample import member_airplane, member_coefficients, sample
from .tables import add_run_end, claims_table, separation
from .xv import pick

DEFAULT_CHUNK = 32


def _dimensional(ap) -> dict:
    return {k: float(v) for k, v in airplane_to_dict(ap)["derivatives"].items() if isinstance(v, (int, float))}


def run_member(airplane: str, row: dict, claims, models=SIM_MODELS, prior=DEFAULT_PRIORS) -> dict:
    """One member: coefficients, dimensional derivatives (file names), PSS features, verdicts, timings."""
    t0 = time.perf_counter()
    mid = int(row["member"])
    name = SOLVE_FOR[airplane][0]
    rng = load_prior(airplane, prior).ranges[name]
    row, why = condition(airplane, row, rng.lo, rng.hi)
    C = member_coefficients(airplane, row)
    ap = member_airplane(airplane, row, mid)
    out = {"member": mid}
    out.update({k: float(v) for k, v in row.items() if k != "member"})
    if "Clda" not in row:
        out["Clda"] = float(C["Clda"])  # derived (A: classical estimate)
    out.update(_dimensional(ap))
    out.update(accept(airplane, ap))
    out["conditioning"] = why  # "" when the solved coefficient met its statement
    t1 = time.perf_counter()
    if out["accepted"]:
        out.update(run_claims(ap, claims, models))
    else:
        out.update(nan_columns(claims, models))
    t2 = time.perf_counter()
    out["t_accept_s"], out["t_simulate_s"] = t1 - t0, t2 - t1
    return out


def run_chunk(job: tuple) -> list[dict]:
    """Worker entry point: ``(airplane, chunk_id, rows)`` -> one dict per member."""
    airplane, _cid, rows, prior = job
    claims = claims_for(airplane)
    return [run_member(airplane, r, claims, prior=prior) for r in rows]


def run_jsbsim_chunk(job: tuple) -> list[dict]:
    """Worker entry point for the JSBSim subsample: ``(airplane, chunk_id, rows)``."""
    airplane, _cid, rows, _prior = job
    claims = claims_for(airplane)
    out = []
    for r in rows:
        t0 = time.perf_counter()
        ap = member_airplane(airplane, r, int(r["member"]))
        d = {"member": int(r["member"]), "jsbsim_subsample": True}
        d.update(run_claims_jsbsim(ap, claims))
        d["t_jsbsim_s"] = time.perf_counter() - t0
        out.append(d)
    return out


def run_critical_chunk(job: tuple) -> list[dict]:
    """Worker entry point: the simulated critical aileron (Appendix A) of a subsample of members."""
    airplane, _cid, rows, _prior = job
    out = []
    for r in rows:
        t0 = time.perf_counter()
        ap = member_airplane(airplane, r, int(r["member"]))
        out.append({"member": int(r["member"]), "sim_critical_da_deg": simulated_critical(ap, airplane),
                    "t_critical_s": time.perf_counter() - t0})
    return out


# --- executors: the campaign engine's (one local pool / Dask implementation) -------------------------
def _executor(workers, scheduler):
    return executor(workers, scheduler)


def chunk_spec(stage: str, job: tuple, ranges_sha256: str) -> dict:
    """The spec of one chunk as the campaign store keeps it (:class:`pss.campaign.store.CaseStore`).

    Parameters
    ----------
    stage : ``"members"``, ``"jsbsim"`` or ``"critical"`` (the worker function that runs it).
    job : ``(airplane, chunk_id, rows, prior)`` as :func:`_chunks` makes it.
    ranges_sha256 : the prior's hash of what is sampled (``identity()["prior_ranges_sha256"]``).

    Returns
    -------
    dict
        What the chunk's result depends on: the stage, the airplane, the sampled rows exactly (member ids and
        values), the prior's ranges and the simulators' code (:func:`pss.campaign.jobs.code_fingerprint`), in
        the form JSON reads back (so that its key checks out when the entry is read).
    """
    airplane, cid, rows, _prior = job
    spec = {"kind": "ensemble_chunk", "stage": stage, "airplane": airplane, "chunk": int(cid),
            "prior_ranges_sha256": ranges_sha256, "code": code_fingerprint(), "rows": rows}
    return json.loads(json.dumps(_jsonable(spec)))


def _drive(ex, fn, jobs, stage: str, store: CaseStore, ranges_sha256: str, progress_cb) -> pd.DataFrame:
    """Run every job whose chunk is not in the store yet; put each result in the store as it returns (its
    rows as the entry's table, checksummed); return all chunks' rows in job order, read from the store."""
    keys, pending = [], {}
    for job in jobs:
        spec = chunk_spec(stage, job, ranges_sha256)
        key = job_key(spec)
        keys.append(key)
        if store.done(key):  # the same rows of the same prior by the same code: reused
            progress_cb(len(job[2]))
            continue
        pending[ex.submit(fn, job)] = (job, key, spec)
    while pending:
        for fut in ex.wait(set(pending)):
            job, key, spec = pending.pop(fut)
            df = pd.DataFrame(fut.result())
            store.put(key, spec, {"members": [int(r["member"]) for r in job[2]]}, {"rows": df})
            progress_cb(len(job[2]))
    return pd.concat([store.histories(k)["rows"] for k in keys], ignore_index=True)


def _chunks(airplane, df: pd.DataFrame, size: int, prior=DEFAULT_PRIORS):
    recs = df.to_dict("records")
    return [(airplane, i // size, recs[i:i + size], str(prior)) for i in range(0, len(recs), size)]


def jsbsim_subsample(accepted_ids, k: int, seed: int) -> list[int]:
    """``k`` accepted member ids chosen at random with the seed (sorted); all of them if fewer."""
    ids = np.asarray(sorted(accepted_ids), dtype=np.int64)
    if k <= 0 or not len(ids):
        return []
    rng = np.random.default_rng([seed, 12])
    return sorted(int(i) for i in rng.choice(ids, size=min(k, len(ids)), replace=False))


def _write_table(df: pd.DataFrame, path: Path, csv: bool = True):
    atomic_write(path.with_suffix(".parquet"), lambda tmp: df.to_parquet(tmp, index=False))
    if csv:
        atomic_write(path.with_suffix(".csv"), lambda tmp: df.to_csv(tmp, index=False))


def identity(airplane: str, n: int, seed: int, prior=DEFAULT_PRIORS, chunk: int = DEFAULT_CHUNK, jsbsim: int = 0,
             critical: int = 16) -> dict:
    """What makes an ensemble run this one (``ensemble.json``'s ``identity``); the prior by name and by a hash of
    what is sampled (every range's bounds and every derived rule), so that editing a prior file's comments or
    sources does not orphan the ensembles already run from it, while changing a bound does."""
    pr = load_prior(airplane, prior)
    sampled = dict(ranges={k: [r.lo, r.hi] for k, r in pr.ranges.items()}, derived=pr.derived)
    digest = hashlib.sha256(json.dumps(sampled, sort_keys=True).encode()).hexdigest()[:16]
    return dict(airplane=airplane, n=int(n), seed=int(seed), prior=Path(pr.file).name,
                prior_ranges_sha256=digest, chunk=int(chunk), jsbsim=int(jsbsim), critical=int(critical))


def check_identity(out, ident: dict) -> None:
    """Raise ``ValueError`` if ``out`` holds another ensemble. n may differ: the Sobol sequence of a seed is one
    sequence, so chunks of the common prefix are reused (each chunk file is checked member by member)."""
    man_path = Path(out) / "ensemble.json"
    if man_path.is_file():
        old = dict(json.loads(man_path.read_text()).get("identity") or {})
        if {k: v for k, v in old.items() if k != "n"} != {k: v for k, v in ident.items() if k != "n"}:
            raise ValueError(f"{out}: holds a different ensemble ({old}); use another --out to run {ident}")


def run_ensemble(airplane: str, n: int, seed: int, out_dir, *, workers=None, scheduler=None, jsbsim: int = 0,
                 critical: int = 16,
                 chunk: int = DEFAULT_CHUNK, prior=DEFAULT_PRIORS, report: bool = True, echo=print,
                 show_progress: bool = True) -> dict:
    """The whole pipeline; returns a dict with the tables and the stage timings (s)."""
    out = Path(out_dir)
    pr = load_prior(airplane, prior)
    ident = identity(airplane, n, seed, prior, chunk, jsbsim, critical)
    check_identity(out, ident)
    man_path = out / "ensemble.json"
    out.mkdir(parents=True, exist_ok=True)
    store = CaseStore(out)
    man = {"identity": ident}
    man_path.write_text(json.dumps(man, indent=1))

    t0 = time.perf_counter()
    members0 = sample(pr, n, seed)
    t_sample = time.perf_counter() - t0
    claims = claims_for(airplane)
    jobs = _chunks(airplane, members0, chunk, pr.file)

    t1 = time.perf_counter()
    ex = _executor(workers, scheduler)
    try:
        with Progress(transient=True, disable=not show_progress) as bar:
            task = bar.add_task(f"ensemble {airplane}", total=n)
            members = _drive(ex, run_chunk, jobs, "members", store, ident["prior_ranges_sha256"],
                             lambda k: bar.advance(task, k))
            t2 = time.perf_counter()
            members = members.sort_values("member").reset_index(drop=True)

            def stage(fn, members_chosen, size, prefix, title):
                """Run ``fn`` on the chosen members (the solved coefficients as solved, not as drawn),
                chunk by chunk through the executor; their persisted results, one row per member."""
                rows = members.set_index("member").loc[members_chosen].reset_index()[["member"] + pr.names]
                cj = _chunks(airplane, rows, size, pr.file)
                tk = bar.add_task(title, total=len(members_chosen))
                return _drive(ex, fn, cj, prefix, store, ident["prior_ranges_sha256"], lambda k: bar.advance(tk, k))

            sub = jsbsim_subsample(members.loc[members["accepted"], "member"], jsbsim, seed)
            jmodels = list(SIM_MODELS)
            if sub:
                js = stage(run_jsbsim_chunk, sub, 4, "jsbsim", "JSBSim subsample")
                members = members.merge(js, on="member", how="left")
                members["jsbsim_subsample"] = members["jsbsim_subsample"].fillna(False).astype(bool)
                jmodels.append("jsbsim")
            else:
                members["jsbsim_subsample"] = False
            csub = jsbsim_subsample(members.loc[members["accepted"], "member"], critical, seed + 1)
            if csub:
                members = members.merge(stage(run_critical_chunk, csub, 8, "critical", "critical aileron"),
                                        on="member", how="left")
    finally:
        ex.close()
    t3 = time.perf_counter()
    members = add_run_end(members, claims, jmodels)
    ctab = claims_table(members, claims, jmodels)
    coeff_cols = [k for k in pr.names] + list(pr.derived)
    sep = separation(members, claims, coeff_cols)
    _write_table(members, out / "members", csv=False)
    _write_table(ctab, out / "claims")
    sep.to_csv(out / "separation.csv", index=False)
    t4 = time.perf_counter()
    acc = members["accepted"].astype(bool)
    timing = {"sample_s": t_sample, "members_wall_s": t2 - t1, "jsbsim_wall_s": t3 - t2, "tables_s": t4 - t3,
              "accept_cpu_s": float(members["t_accept_s"].sum()),
              "simulate_cpu_s": float(members["t_simulate_s"].sum()),
              "jsbsim_cpu_s": float(members["t_jsbsim_s"].sum()) if "t_jsbsim_s" in members else 0.0}
    man.update(prior_file=pr.file, solved=dict(zip(("coefficient", "statement"), SOLVE_FOR[airplane])), priors={k: vars(r) for k, r in pr.ranges.items()}, derived=pr.derived,
               claims=[c.id for c in claims], models=jmodels, n_accepted=int(acc.sum()),
               jsbsim_members=sub, critical_members=csub, timing=timing,
               critical_aileron=critical_aileron_facts(airplane), samplers_tried=SAMPLERS_TRIED.get(airplane, ""))
    man_path.write_text(json.dumps(man, indent=1, default=float))
    res = dict(members=members, claims=ctab, separation=sep, manifest=man, out=out)
    if report:
        res["report"] = write_report(out)
    return res


def critical_aileron_facts(airplane: str) -> dict:
    """What the report's critical-aileron plot shows besides the members, computed here for the manifest.

    The facts are computed once per process and shipped airplane (they depend on nothing else): a resumed
    or repeated ensemble of the same airplane does not simulate its grid again.

    Parameters
    ----------
    airplane : str
        The calibrated airplane (A-D).

    Returns
    -------
    dict
        ``de_deg`` and ``grid_deg`` (deg) of the simulated critical aileron
        (:data:`pss.ensemble.claims.CRITICAL_GRID`); the paper's PSS critical aileron (``paper_pss_da_deg``,
        deg: the goal of its calibration target, :func:`pss.ensemble.accept.critical_target`), its words and
        key; the range the paper's time histories allow at that elevator (``paper_time_history_range_deg``, deg, or None); and
        the shipped airplane's values of the same two quantities: ``shipped_pss_da_deg`` (the PSS statement,
        deg) and ``shipped_simulated_da_deg`` (Appendix A on the grid, deg; NaN: no jump on the grid).
    """
    return copy.deepcopy(_critical_aileron_facts(airplane, load_airplane(airplane)))


@functools.lru_cache(maxsize=8)
def _critical_aileron_facts(airplane: str, shipped) -> dict:
    """:func:`critical_aileron_facts` for the shipped airplane's current parameters (frozen, hashable)."""
    de, grid = CRITICAL_GRID[airplane]
    t = critical_target(airplane)
    rng = next((list(c.paper_range_deg) for c in critical_claims() if c.airplane == airplane and c.de_deg == de),
               None)
    return dict(de_deg=de, grid_deg=list(grid), paper_pss_da_deg=t.goal, paper_pss_text=t.statement,
                paper_pss_statement=t.key,
                paper_time_history_range_deg=rng, shipped_pss_da_deg=float(t.value(shipped)),
                shipped_simulated_da_deg=simulated_critical(shipped, airplane))

