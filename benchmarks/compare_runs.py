"""Compare the tables of two `pss run` folders: every case's verdict and onset, every jump set.

``python benchmarks/compare_runs.py BASELINE_DIR NEW_DIR [--tol 1e-9]``

Cases are matched on (study, model, role, case_id, de_deg, dr_deg, da_deg, pulse_s) (the job key
holds a hash of the code, so it differs between versions). Printed: cases only in one run; cases
whose status, verdict or `jumped` differ; onsets (``onset_s``, ``left_s``, s) that differ by more
than ``--tol``; then the jump sets (``jump_sets``: intervals of da, deg) and the agreement table's
onset columns (``*_onset_da_deg``, ``*_onset_s``) compared the same way. Exit status 1 when
anything differs, 0 when every verdict is equal and every onset is within the tolerance.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import pandas as pd

CASE_KEY = ["study", "model", "role", "case_id", "de_deg", "dr_deg", "da_deg", "pulse_s"]
CASE_EXACT = ["status", "verdict", "jumped"]
CASE_NUM = ["onset_s", "left_s"]


def _num_diff(a: pd.Series, b: pd.Series, tol: float) -> pd.Series:
    a, b = pd.to_numeric(a, errors="coerce"), pd.to_numeric(b, errors="coerce")
    both_nan = a.isna() & b.isna()
    return ~both_nan & ~((a - b).abs() <= tol)


def compare_cases(old: pd.DataFrame, new: pd.DataFrame, tol: float) -> list[str]:
    key = [k for k in CASE_KEY if k in old and k in new]
    o, n = old.copy(), new.copy()
    for d in (o, n):
        d["pulse_s"] = d["pulse_s"].fillna(-1.0)
        d["_k"] = d.groupby(key, dropna=False).cumcount()  # repeated scan points stay distinct
    m = o.merge(n, on=key + ["_k"], how="outer", suffixes=("_old", "_new"), indicator=True)
    lines = []
    for side, label in (("left_only", "only in the baseline"), ("right_only", "only in the new run")):
        for _, r in m[m["_merge"] == side].iterrows():
            lines.append(f"case {label}: " + ", ".join(f"{k}={r[k]}" for k in key))
    both = m[m["_merge"] == "both"]
    for col in CASE_EXACT:
        a, b = both[f"{col}_old"].astype(object).astype(str), both[f"{col}_new"].astype(object).astype(str)
        for _, r in both[(a != b) & ~(both[f"{col}_old"].isna() & both[f"{col}_new"].isna())].iterrows():
            lines.append(f"{col} differs: " + ", ".join(f"{k}={r[k]}" for k in key)
                         + f": {r[f'{col}_old']} -> {r[f'{col}_new']}")
    for col in CASE_NUM:
        bad = _num_diff(both[f"{col}_old"], both[f"{col}_new"], tol)
        for _, r in both[bad].iterrows():
            lines.append(f"{col} differs: " + ", ".join(f"{k}={r[k]}" for k in key)
                         + f": {r[f'{col}_old']} -> {r[f'{col}_new']}")
    return lines


def compare_table(old: pd.DataFrame, new: pd.DataFrame, key: list[str], name: str, tol: float) -> list[str]:
    lines = []
    if len(old) != len(new):
        lines.append(f"{name}: {len(old)} rows in the baseline, {len(new)} in the new run")
        return lines
    o = old.sort_values(key, kind="stable").reset_index(drop=True)
    n = new.sort_values(key, kind="stable").reset_index(drop=True)
    for col in o.columns:
        if col not in n:
            lines.append(f"{name}: column {col} missing in the new run")
            continue
        if pd.api.types.is_numeric_dtype(o[col]) and pd.api.types.is_numeric_dtype(n[col]) \
                and not pd.api.types.is_bool_dtype(o[col]):
            bad = _num_diff(o[col], n[col], tol)
        else:
            bad = ~(o[col].isna() & n[col].isna()) & (o[col].astype(object).astype(str)
                                                      != n[col].astype(object).astype(str))
        for i in np.flatnonzero(bad.to_numpy()):
            lines.append(f"{name}: {col} differs at " + ", ".join(f"{k}={o.loc[i, k]}" for k in key)
                         + f": {o.loc[i, col]} -> {n.loc[i, col]}")
    return lines


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("baseline", type=Path)
    ap.add_argument("new", type=Path)
    ap.add_argument("--tol", type=float, default=1e-9)
    a = ap.parse_args(argv)
    read = lambda d, n: pd.read_parquet(d / "tables" / f"{n}.parquet")  # noqa: E731
    lines = compare_cases(read(a.baseline, "cases"), read(a.new, "cases"), a.tol)
    lines += compare_table(read(a.baseline, "jump_sets"), read(a.new, "jump_sets"),
                           ["study", "de_deg", "dr_deg", "model", "side", "low_deg"], "jump_sets", a.tol)
    agr_old, agr_new = read(a.baseline, "agreement"), read(a.new, "agreement")
    lines += compare_table(agr_old, agr_new, ["study", "de_deg", "dr_deg", "candidate", "side"], "agreement", a.tol)
    n = len(read(a.new, "cases"))
    print(f"{a.baseline} vs {a.new}: {n} cases, tolerance {a.tol:g}")
    print("\n".join(lines) if lines else "every case's status, verdict and jumped equal; every onset_s and "
          "left_s within the tolerance; jump sets and agreement tables equal")
    return 1 if lines else 0


if __name__ == "__main__":
    sys.exit(main())
