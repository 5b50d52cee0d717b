"""The calibrated airplane as a file: its provenance text, its YAML mapping, writing it and comparing it."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..airplane_file import airplane_to_dict, write_airplane_file
from ..yaml_io import load_yaml
from .airplanes import CLASS_SOURCES
from .fit import DIFF_STEP, MAX_NFEV, FitResult
from .measures import R2D
from .model import implied_coefficients
from .spec import is_fitted
from .table1 import TABLE1


def fmt_value(v) -> str:
    """A value as the provenance and the report print it (4 significant digits, true/false, none)."""
    if isinstance(v, (bool, np.bool_)):
        return "true" if v else "false"
    if v is None or not np.isfinite(v):
        return "none"
    return f"{float(v):.4g}"


def provenance_text(res: FitResult) -> str:
    """The provenance block of a calibrated airplane file (plain text, one statement a line)."""
    s, ap = res.spec, res.airplane
    t = TABLE1[s.name]
    imp = implied_coefficients(ap)
    n_fit = sum(1 for x in s.targets if is_fitted(x))
    lines = [
        f"Reconstructed by pss.calibrate (regenerate: pss calibrate {s.name}). Schy & Hannah (1977) print only "
        "Table 1 for this airplane; every other number below is reconstructed.",
        f"Class: {s.airplane_class}.",
        f"FIXED (Table 1, carried exactly): qbar = {t.qbar_psf} lb/ft^2, V = {t.speed_fps} ft/s, "
        f"Ix = {t.Ix}, Iy = {t.Iy}, Iz = {t.Iz} slug ft^2, omega_theta = {t.omega_theta} rad/s, "
        f"omega_psi = {t.omega_psi} rad/s.",
        "IMPOSED EXACTLY (not fitted): M_alpha from omega_theta^2 = -(M_alpha - z_alpha M_q)/Jy and N_beta from "
        "omega_psi^2 = (N_beta cos(alpha0) + y_beta N_r)/Jz (reading notes); achieved omega_theta = "
        f"{ap.omega_theta:.12g}, omega_psi = {ap.omega_psi:.12g} rad/s; implied C_malpha = {imp['Cma']:.4g} "
        f"(static margin -C_malpha/C_Lalpha = {-imp['Cma'] / imp['CLa']:.3g} chord), C_nbeta = {imp['Cnb']:.4g} "
        "per rad.",
        f"{'CALIBRATED' if 'alpha0' in s.free else 'CHOSEN'} alpha0 = {ap.alpha0 * R2D:.6g} deg (not in Table 1): "
        f"{s.alpha0_why}; theta0 = alpha0 (level flight).",
        f"CHOSEN geometry and weight: {s.geometry_why}; C_L,trim = W/(qbar S) = {imp['CL_trim']:.4g}; lift not "
        f"carried by C_Lalpha alpha0: C_L0 = C_L,trim - C_Lalpha alpha0 = {imp['CL0']:.3g}. "
        "z_alpha = -qbar S C_Lalpha/(m V), z_de = -qbar S C_Lde/(m V), y_beta = qbar S C_Ybeta/(m V), "
        "y_dr = qbar S C_Ydr/(m V) with the coefficients below, so forces, geometry and trim agree.",
        "Derivative formulas (principal body axes): L_x = qbar S b C_lx/Ix, M_x = qbar S c C_mx/Iy, "
        "N_x = qbar S b C_nx/Iz, rate derivatives with an extra b/2V (c/2V for pitch). Zero by choice "
        "(not in the paper's model): y_da, L_q, N_q.",
        f"PINNED class-typical values (ranges are engineering judgement for the class, informed by {CLASS_SOURCES}; "
        "no single airplane's numbers are copied):",
    ]
    for k, p in s.pinned.items():
        lines.append(f"  {k} = {p.value:g} (range {p.lo:g} .. {p.hi:g}): {p.why}")
    if s.classical is not None:
        pc, dac = s.classical
        lines.append(f"FIXED BY THE PAPER'S CLASSICAL ESTIMATE: C_lda = {res.coeffs['Clda']:.6g} so that "
                     f"L_da/|L_p| = {pc} rad/s / {dac} deg (the text: p = omega_psi = {pc} rad/s with "
                     f"p/da = (2V/b)(C_lda/C_lp) gives da ~ {dac} deg).")
    lines.append(f"CALIBRATED (free parameters: {len(s.free)}; fitted targets: {n_fit}; scipy least_squares, "
                 f"fixed start, max {MAX_NFEV} evaluations, diff_step {DIFF_STEP}; used {res.nfev}):")
    for k, f in s.free.items():
        v = res.coeffs[k]
        edge = " [AT ITS BOUND: the targets pull further]" if min(abs(v - f.lo), abs(v - f.hi)) < 1e-6 * (
            f.hi - f.lo) else ""
        lines.append(f"  {k} = {v:.6g} (start {f.start:g}, bounds {f.lo:g} .. {f.hi:g}){edge}: {f.why}")
    if s.extra_starts:
        lines.append(f"  (best of {1 + len(s.extra_starts)} fixed starts: "
                     + "; ".join(", ".join(f"{k}={v:g}" for k, v in st.items()) for st in s.extra_starts)
                     + " besides the listed starts)")
    lines.append("TARGETS (the paper's PSS statements only; fifth-degree PSS, Eq. 16) -> achieved:")
    for t_, v, ok in res.rows:
        tag = "fitted" if is_fitted(t_) else ("info" if t_.kind == "info" else "checked")
        lines.append(f"  [{'met' if ok else 'NOT MET'}; {tag}] {t_.key}: {t_.statement}; goal {t_.goal_text()}; "
                     f"achieved {fmt_value(v)}")
    lines.extend(s.notes)
    lines.append("NOT USED: the paper's time histories (Figs. 1, 3, 5, 7, 9, 12) were kept out of the fit; they are "
                 "the independent validation of the simulators.")
    return "\n".join(lines)


def _rounded(x: float) -> float:
    return float(f"{x:.12g}")


def airplane_dict(res: FitResult) -> dict:
    """The YAML mapping of a calibrated airplane (numbers rounded to 12 significant digits)."""
    ap = res.airplane
    out = airplane_to_dict(ap)
    out["title"] = res.spec.title
    out["provenance"] = provenance_text(res)
    out["flight_condition"] = {k: _rounded(v) for k, v in out["flight_condition"].items()}
    out["geometry"] = {k: _rounded(v) for k, v in out["geometry"].items()}
    out["derivatives"] = {k: _rounded(v) for k, v in out["derivatives"].items()}
    return out


def write_airplane(res: FitResult, out_dir: Path) -> Path:
    """Write ``<out_dir>/<name>.yaml`` atomically (:func:`pss.airplane_file.write_airplane_file`)."""
    header = (f"Airplane {res.spec.name} of Schy & Hannah (1977), reconstructed. Generated by "
              f"`pss calibrate {res.spec.name}`; do not edit by hand (see provenance).")
    return write_airplane_file(airplane_dict(res), Path(out_dir) / f"{res.spec.name}.yaml", header)


def default_dir() -> Path:
    """The package's folder of built-in airplane files (``pss/airplanes/``)."""
    return Path(__file__).resolve().parent.parent / "airplanes"


def same_file(path: Path, res: FitResult, rtol: float = 1e-9) -> list[str]:
    """Differences between a shipped file and a regenerated result (empty when they agree)."""
    if not path.is_file():
        return [f"{path}: missing"]
    old = load_yaml(path, what="airplane file")
    new = airplane_dict(res)
    diffs = []

    def walk(a, b, where):
        if isinstance(b, dict):
            if not isinstance(a, dict):
                diffs.append(f"{where}: not a mapping")
                return
            for k in sorted(set(a) | set(b)):
                if k not in a or k not in b:
                    diffs.append(f"{where}.{k}: only in {'shipped' if k in a else 'regenerated'} file")
                else:
                    walk(a[k], b[k], f"{where}.{k}")
        elif isinstance(b, float) and isinstance(a, (int, float)):
            if not math.isclose(a, b, rel_tol=rtol, abs_tol=1e-12):
                diffs.append(f"{where}: shipped {a!r}, regenerated {b!r}")
        elif where.endswith("provenance"):
            if a != b:  # provenance carries achieved values; compare line by line loosely
                la, lb = str(a).splitlines(), str(b).splitlines()
                if len(la) != len(lb) or any(x.split("achieved")[0] != y.split("achieved")[0] for x, y in zip(la, lb)):
                    diffs.append(f"{where}: text differs")
        elif a != b:
            diffs.append(f"{where}: shipped {a!r}, regenerated {b!r}")

    walk(old, new, path.stem)
    return diffs
