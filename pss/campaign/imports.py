"""Studies that name one of JSBSim's own aircraft (``jsbsim: {aircraft, altitude_ft, mach}``).

At plan time, after the whole campaign is valid and the run folder is locked, every such source is
imported by :func:`pss.import_jsbsim` into ``<out>/imported/<ref>.yaml``; the private open-loop JSBSim
root of its ``jsbsim_native`` check lives beside it (``<out>/imported/jsbsim_root``), where
:meth:`pss.jsbsim_bridge.native.NativeModel.from_airplane` finds it through the file's folder.

Cache: ``<ref>.import.json`` beside the file records the import key (aircraft, condition, alpha grid,
adapter file hash, jsbsim version, hash of the import code) and the import's self-check warnings; a
rerun whose key matches reuses the file (and reports the same warnings) instead of importing again.
"""

from __future__ import annotations

import hashlib
import json
import time
from importlib.metadata import version
from pathlib import Path

from ..airplane_file import load_airplane
from ..core.errors import PssError
from .schema import CampaignError, JSBSimImport, JSBSimSource, LoadedCampaign, resolve_adapter
from .store import _atomic_write_bytes

IMPORT_DIR = "imported"
_IMPORT_CODE = ("jsbsim_bridge", "airplane_file.py", "core/model/airplane.py")


def _code_hash() -> str:
    root = Path(__file__).resolve().parents[1]
    h = hashlib.sha256()
    for name in _IMPORT_CODE:
        p = root / name
        for f in (sorted(p.rglob("*")) if p.is_dir() else [p]):
            if f.is_file() and f.suffix in (".py", ".yaml"):
                h.update(f.relative_to(root).as_posix().encode())
                h.update(f.read_bytes())
    return h.hexdigest()[:16]


def import_key(src: JSBSimSource, base_dir: Path | None) -> dict:
    """What an imported file depends on (a change of any of these imports again)."""
    from ..jsbsim_bridge.native import load_adapter

    adapter = resolve_adapter(src, base_dir)
    key = {"aircraft": src.aircraft, "altitude_ft": src.altitude_ft, "mach": src.mach,
           "alpha_deg": src.alpha_deg, "jsbsim": version("jsbsim"), "code": _code_hash()}
    if adapter is not None:
        key["adapter_sha256"] = hashlib.sha256(Path(load_adapter(adapter).source).read_bytes()).hexdigest()
    extra = src.model_dump(mode="json", exclude={"aircraft", "altitude_ft", "mach", "alpha_deg", "adapter"})
    if extra != JSBSimImport().model_dump(mode="json", exclude={"alpha_deg", "adapter"}):
        key["options"] = extra  # generic import and trim options (absent: the key of earlier imports)
    return key


def sources(lc: LoadedCampaign) -> dict[str, JSBSimSource]:
    """Airplane reference -> JSBSim source, for every study that names one (first study wins)."""
    out: dict[str, JSBSimSource] = {}
    for s in lc.campaign.studies:
        if s.jsbsim is not None:
            out.setdefault(s.airplane, s.jsbsim)
    return out


def describe(src: JSBSimSource) -> str:
    return f"JSBSim {src.aircraft} at {src.altitude_ft:g} ft, Mach {src.mach:g}"


def cached_import(src: JSBSimSource, base_dir: Path | None, folder: Path, ref: str, status=None) -> tuple[Path, dict, bool]:
    """Import ``src`` into ``folder/<ref>.yaml`` (its open-loop root in ``folder/jsbsim_root``), or reuse
    the file there whose recorded key matches. Returns (path, meta, reused). The import's own errors
    (``JSBSimError``, ``PssError``: no trim, refused aircraft, failed checks) pass through.
    ``status(text)`` is a context manager shown while importing (default none)."""
    from contextlib import nullcontext

    from ..jsbsim_bridge.importer import check_table, import_jsbsim

    path = folder / f"{ref}.yaml"
    meta_path = folder / f"{ref}.import.json"
    key = import_key(src, base_dir)
    try:
        meta = json.loads(meta_path.read_text())
    except (OSError, ValueError):
        meta = None
    if isinstance(meta, dict) and meta.get("key") == key and path.is_file():
        return path, meta, True
    t0 = time.perf_counter()
    with (status or (lambda _t: nullcontext()))(f"importing {describe(src)} (trim, derivatives on alpha "
                                                f"{src.alpha_deg} deg, step checks)"):
        res = import_jsbsim(src.aircraft, src.altitude_ft, src.mach, adapter=resolve_adapter(src, base_dir),
                            alpha_deg=src.alpha_deg, out=path, root_dir=folder, name=ref,
                            **src.import_options(src.aircraft, base_dir))
    failed = [c.name for c in res.checks if not c.ok]
    meta = {"key": key, "warnings": list(res.warnings), "failed_checks": failed,
            "checks": check_table(res), "seconds": time.perf_counter() - t0,
            "limits_rad": {k: list(v) for k, v in res.adapter.limits_rad.items()},
            "adapter": str(res.adapter.source), "experiment": res.adapter.experiment}
    _atomic_write_bytes(meta_path, json.dumps(meta, indent=1).encode())
    return path, meta, False


def import_sources(lc: LoadedCampaign, out: Path, console) -> list[str]:
    """Import (or reuse) every JSBSim source of the campaign into ``out/imported`` and put the loaded
    airplanes into ``lc.airplanes``. Returns the run's notes (the imports' self-check warnings)."""
    from ..jsbsim_bridge.common import JSBSimError  # jsbsim only for campaigns with JSBSim sources

    notes = []
    folder = out / IMPORT_DIR
    for ref, src in sources(lc).items():
        what = describe(src)
        try:
            path, meta, reused = cached_import(src, lc.base_dir, folder, ref, console.status)
        except (JSBSimError, PssError, ValueError) as err:
            raise CampaignError(f"{lc.source}: import of {what} failed: {err}") from None
        console.print(f"import: {what}: reusing {path}" if reused else
                      f"import: {what} -> {path} ({meta['seconds']:.1f} s)")
        lc.airplanes[ref] = load_airplane(str(path))
        for w in meta["warnings"]:
            notes.append(f"{ref} (import of {what}): {w}")
        if meta["failed_checks"]:
            notes.append(f"{ref} (import of {what}): self-checks failed: {'; '.join(meta['failed_checks'])} "
                         f"({path.with_suffix('').name}.import.json)")
    return notes
