"""A study's certified no-jump envelope, computed once per campaign and cached.

For each elevator value of the study's ``certified_envelope`` key, :func:`pss.certified_envelope`
bisects on symmetric boxes |da| <= A to find the largest A for which ``pss.certify`` proves, in ball
arithmetic over the whole box, that the basic branch cannot be lost (``basic``) or is the only PSS
solution (``unique``). The table is written to ``<out>/pss/envelope__<study>.parquet`` with a small JSON
beside it (``envelope__<study>.json``) holding the key of what made it: airplane fingerprint, the
settings, and a fingerprint of the code. A rerun whose key, JSON and parquet checksum all match reuses
it; anything else recomputes it.

One row per (level, elevator value). Columns: de_deg, da_max_certified_deg (NaN: not even
|da| <= tol_deg certified), status ("certified": the whole |da| <= da_max_deg box is; else "refuted"
or "undecided", the verdict of the smallest box tried beyond the certified one), level, da_max_deg,
tol_deg, max_pieces, seconds.
"""

from __future__ import annotations

import hashlib
import json
import time
from pathlib import Path

import pandas as pd

from .. import api
from ..core.interface import predictor_for
from .engine import progress
from .jobs import airplane_fingerprint, code_fingerprint
from .schema import CampaignError
from .store import _atomic_write_bytes, _sha256_file, atomic_write

ENVELOPE_FORMAT = 1


def envelope_settings(study, degree: int) -> dict:
    """The resolved settings of a study's ``certified_envelope`` key (defaults filled in)."""
    env = study.certified_envelope
    da_max = env.da_max_deg if env.da_max_deg is not None else max(abs(x) for x in study.da_range_deg)
    return {"de_deg": [float(x) for x in (env.de_deg if env.de_deg is not None else study.de_deg)],
            "dr_deg": float(study.dr_deg[0]), "levels": list(env.level), "da_max_deg": float(da_max),
            "tol_deg": float(env.tol_deg), "max_pieces": int(env.max_pieces), "degree": int(degree)}


def _code_key() -> str:
    """The simulators' code fingerprint (it covers pss/core, hence the certificate) and pss/api.py,
    which holds the envelope's bisection: any edit there recomputes the envelope (conservative)."""
    h = hashlib.sha256(code_fingerprint().encode())
    h.update((Path(__file__).resolve().parents[1] / "api.py").read_bytes())
    return h.hexdigest()[:16]


def envelope_key(ap, settings: dict) -> str:
    text = json.dumps({"format": ENVELOPE_FORMAT, "airplane": airplane_fingerprint(ap), "code": _code_key(),
                       **settings}, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def _cached(pq: Path, meta: Path, key: str) -> bool:
    try:
        body = json.loads(meta.read_text())
        return body.get("key") == key and pq.is_file() and body.get("sha256") == _sha256_file(pq)
    except (OSError, ValueError, AttributeError):
        return False


def compute(ap, settings: dict, advance=None) -> pd.DataFrame:
    """The envelope table, one (level, elevator value) at a time (``advance(level, de_deg)`` after each)."""
    rows = []
    for level in settings["levels"]:
        for de in settings["de_deg"]:
            t0 = time.perf_counter()
            df = api.certified_envelope(ap, [de], da_max_deg=settings["da_max_deg"], level=level,
                                        degree=settings["degree"], dr_deg=settings["dr_deg"],
                                        tol_deg=settings["tol_deg"], max_pieces=settings["max_pieces"])
            r = df.iloc[0].to_dict()
            r.update(level=level, da_max_deg=settings["da_max_deg"], tol_deg=settings["tol_deg"],
                     max_pieces=settings["max_pieces"], seconds=time.perf_counter() - t0)
            rows.append(r)
            if advance:
                advance(level, de)
    return pd.DataFrame(rows, columns=["de_deg", "da_max_certified_deg", "status", "level", "da_max_deg",
                                       "tol_deg", "max_pieces", "seconds"])


def write_envelopes(lc, plan, out: Path, console) -> tuple[dict, dict]:
    """Every study's envelope under ``<out>/pss/``; returns ({study: relative parquet path},
    {"computed": n, "reused": n}). Reuses a cached table whose key matches (see the module doc)."""
    pss_dir = out / "pss"
    pss_dir.mkdir(parents=True, exist_ok=True)
    files, counts, todo = {}, {"computed": 0, "reused": 0}, []
    for study in lc.campaign.studies:
        if study.certified_envelope is None:
            continue
        ap = lc.airplanes[study.airplane]
        st = envelope_settings(study, plan.settings[study.name].degree)
        key = envelope_key(ap, st)
        pq, meta = pss_dir / f"envelope__{study.name}.parquet", pss_dir / f"envelope__{study.name}.json"
        files[study.name] = f"pss/{pq.name}"
        if _cached(pq, meta, key):
            counts["reused"] += 1
        else:
            todo.append((study, ap, st, key, pq, meta))
    if not todo:
        return files, counts
    with progress(console) as prog:
        task = prog.add_task("certify", total=sum(len(t[2]["de_deg"]) * len(t[2]["levels"]) for t in todo))
        for study, ap, st, key, pq, meta in todo:
            def advance(level, de, name=study.name):
                prog.update(task, advance=1, description=f"certify {name}: {level}, de = {de:g} deg done")

            prog.update(task, description=f"certify {study.name}")
            df = compute(ap, st, advance)
            atomic_write(pq, lambda p, d=df: d.to_parquet(p, index=False))
            body = {"format": ENVELOPE_FORMAT, "key": key, "settings": st, "sha256": _sha256_file(pq)}
            _atomic_write_bytes(meta, json.dumps(body, indent=1).encode())
            counts["computed"] += 1
    return files, counts


def check_envelopes(lc) -> None:
    """Refuse, before anything is written, a ``certified_envelope`` key on an airplane the
    certificate does not apply to (alpha-dependent derivatives, Appendix B)."""
    for i, study in enumerate(lc.campaign.studies):
        if study.certified_envelope is None:
            continue
        ap = lc.airplanes.get(study.airplane)
        if ap is None:  # a `jsbsim:` study: its airplane is imported later, with alpha tables
            raise CampaignError(
                f"{lc.source}: studies[{i}].certified_envelope: a study of a JSBSim aircraft is imported with "
                "alpha-dependent derivatives; the certificate needs linear aerodynamics (Eqs. 15-16), so "
                "remove the key from this study")
        if not predictor_for(ap).supports("certify"):
            raise CampaignError(
                f"{lc.source}: studies[{i}].certified_envelope: airplane {study.airplane!r} has alpha-dependent "
                f"derivatives ({', '.join(ap.derivatives.alpha_dependent)}); the certificate needs linear "
                "aerodynamics (Eqs. 15-16), so remove the key from this study")
