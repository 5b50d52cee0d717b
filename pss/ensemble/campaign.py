"""A campaign's ``ensemble:`` block (pss.campaign.schema.Ensemble): ``pss run`` runs each declared ensemble
with :func:`pss.ensemble.run.run_ensemble` -- the same engine as the campaign's jobs (local process pool, or
the run's Dask scheduler), resumable chunk by chunk -- into ``<out>/ensembles/<name>/`` (members, claims and
separation tables, ``report.html``), and returns one summary per ensemble for the run's manifest
(``manifest["ensembles"]``), which the campaign report shows (:func:`pss.report.ensemble.campaign_block`).

Importing this module registers the block with the runner (:mod:`pss.campaign.blocks`), which stands below
the ensembles and so cannot import them; ``pss run`` imports it.
"""

from __future__ import annotations

from pathlib import Path

from ..campaign.blocks import Block, register
from ..campaign.schema import resolve_prior
from .run import check_identity, identity, run_ensemble

#: manifest fields per ensemble (the claims rows are those of the claims table, criterion "window" and the
#: PSS acceptance row)
SUMMARY_KEYS = ("name", "airplane", "n", "seed", "jsbsim", "critical", "n_accepted", "dir", "report", "claims")


def folder(out: Path, e) -> Path:
    return Path(out) / "ensembles" / e.folder


def check_ensembles(lc, out) -> None:
    """Before anything runs: a declared ensemble's folder must not hold another ensemble (ValueError)."""
    for i, e in enumerate(lc.campaign.ensemble):
        try:
            check_identity(folder(out, e), identity(e.airplane, e.n, e.seed, resolve_prior(e, lc.base_dir),
                                                    e.chunk, e.jsbsim, e.critical))
        except ValueError as err:
            raise ValueError(f"{lc.source}: ensemble[{i}] ({e.folder}): {err}") from None


def run_ensembles(lc, out, *, workers=None, scheduler=None, console=None) -> list[dict]:
    """Run every declared ensemble (resuming what is already in its folder); their summaries."""
    res = []
    for e in lc.campaign.ensemble:
        d = folder(out, e)
        if console is not None:
            console.print(f"[bold]ensemble[/bold] {e.airplane}: {e.n} samples (seed {e.seed}) -> {d}")
        r = run_ensemble(e.airplane, e.n, e.seed, d, workers=e.workers or workers,
                         scheduler=None if e.workers else scheduler, jsbsim=e.jsbsim, critical=e.critical,
                         chunk=e.chunk, prior=resolve_prior(e, lc.base_dir), report=True,
                         echo=(console.print if console is not None else print))
        c = r["claims"]
        rows = c[c["criterion"].isin(["window"]) | (c["model"] == "pss")]
        res.append(dict(name=e.folder, airplane=e.airplane, n=e.n, seed=e.seed, jsbsim=e.jsbsim,
                        critical=e.critical, n_accepted=int(r["manifest"]["n_accepted"]),
                        dir=f"ensembles/{e.folder}", report=f"ensembles/{e.folder}/report.html",
                        claims=rows.astype(object).where(rows.notna(), None).to_dict("records")))
    return res


register(Block("ensemble", check_ensembles, run_ensembles))
