"""Where each airplane's numbers come from, written into the report folder.

For every airplane of the run: a copy of its file (``airplanes/<name>.yaml``, provenance included) and,
for the built-in reconstructions A-D, the ``pss calibrate --report`` table
(``airplanes/calibration_report.txt``: every target, its goal and the value achieved).

Choice: the table is *evaluated on the shipped airplane files* (each target's quantity computed from the
file, about 1 s for all four) rather than re-fitted, because a re-fit takes minutes (``pss calibrate``,
135-172 s measured) and ``pss calibrate --check`` already verifies that a re-fit reproduces the files.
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
    """Copy the airplane files and write the calibration table; returns
    ``{airplane_name: {"file": rel, "builtin": bool}, "_calibration": rel or None}``."""
    from .. import calibration as calibrate
    from ..airplane_file import load_airplane

    adir = out / "airplanes"
    adir.mkdir(exist_ok=True)
    links: dict = {}
    results = []
    for s in man.get("studies", []):
        name, ref = s["airplane_name"], s["airplane"]
        if name in links:
            continue
        path = _resolve(ref, man.get("source"))
        if path is None:
            continue
        dst = adir / f"{Path(path).stem}.yaml"
        shutil.copyfile(path, dst)
        builtin = ref in builtin_names()
        links[name] = {"file": f"airplanes/{dst.name}", "builtin": builtin}
        if builtin and ref in calibrate.SPECS:
            spec = calibrate.SPECS[ref]
            ap = load_airplane(ref)
            results.append(calibrate.FitResult(spec, {}, ap, calibrate.evaluate(spec, ap), 0, 0.0))
    links["_calibration"] = None
    if results:
        text = ("Targets of the reconstruction (the paper's own PSS statements) against the values achieved by\n"
                "the shipped airplane files, evaluated now without re-fitting (as `pss calibrate --report`\n"
                "prints them after a re-fit; `optimiser evaluations: 0` because nothing was fitted here).\n\n"
                + calibrate.report_table(results))
        (adir / "calibration_report.txt").write_text(text)
        links["_calibration"] = "airplanes/calibration_report.txt"
    return links
