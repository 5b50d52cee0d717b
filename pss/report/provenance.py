"""Where each airplane's numbers come from, written into the report folder.

For every airplane of the run: a copy of its file (``airplanes/<name>.yaml``, provenance included) and,
for the built-in reconstructions A-D, the ``pss calibrate --report`` table
(``airplanes/calibration_report.txt``: every target, its goal and the value achieved). The table is
the run's: ``pss run`` evaluates it on the shipped airplane files (:func:`pss.calibration.shipped_report`)
and keeps it in the manifest (``calibration_report``); this module only writes it out.
"""

from __future__ import annotations

import shutil
from pathlib import Path

from ..airplane_file import builtin_names, builtin_path


def _resolve(ref: str, source: str | None) -> Path | None:
    if ref in builtin_names():
        return builtin_path(ref)
    p = Path(ref)
    if not p.is_absolute() and source:
        q = Path(source).parent / p
        if q.is_file():
            return q
    return p if p.is_file() else None


def write_provenance(out: Path, man: dict) -> dict:
    """Copy the airplane files and write the run's calibration table; returns
    ``{airplane_name: {"file": rel, "builtin": bool}, "_calibration": rel or None}``."""
    adir = out / "airplanes"
    adir.mkdir(exist_ok=True)
    links: dict = {}
    for s in man.get("studies", []):
        name, ref = s["airplane_name"], s["airplane"]
        if name in links:
            continue
        path = _resolve(ref, man.get("source"))
        if path is None:
            continue
        dst = adir / f"{Path(path).stem}.yaml"
        shutil.copyfile(path, dst)
        links[name] = {"file": f"airplanes/{dst.name}", "builtin": ref in builtin_names()}
    links["_calibration"] = None
    text = man.get("calibration_report")
    if text:
        (adir / "calibration_report.txt").write_text(text)
        links["_calibration"] = "airplanes/calibration_report.txt"
    return links
