"""Durable per-job results: ``<out>/cases/<key>.json`` (+ ``<key>.parquet`` time histories).

Each finished job is written the moment it finishes: the time histories first, then the JSON, each to a
temporary name and moved into place with ``os.replace`` (atomic on POSIX). The JSON is the completion
marker: a job whose JSON exists is finished, so a restarted run skips it. A kill at any instant leaves
either a complete job or none (a stray ``*.tmp`` is ignored and overwritten).
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

import numpy as np
import pandas as pd


def _jsonable(x):
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, (np.bool_,)):
        return bool(x)
    if isinstance(x, (np.integer,)):
        return int(x)
    if isinstance(x, (float, np.floating)):
        x = float(x)
        return None if math.isnan(x) else x  # JSON has no NaN; None reads back as NaN via _unjson
    return x


def _atomic_write_bytes(path: Path, data: bytes) -> None:
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as fh:
        fh.write(data)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)


class CaseStore:
    """Finished jobs of one run folder."""

    def __init__(self, root: Path):
        self.root = Path(root) / "cases"

    def ensure(self) -> None:
        self.root.mkdir(parents=True, exist_ok=True)

    def done(self, key: str) -> bool:
        return (self.root / f"{key}.json").exists()

    def put(self, key: str, spec: dict, result: dict, histories: dict[str, pd.DataFrame]) -> None:
        self.ensure()
        if histories:
            frames = []
            for label, df in histories.items():
                d = pd.DataFrame(df).copy()
                d.attrs = {}
                d.insert(0, "label", label)
                frames.append(d)
            tmp = self.root / f"{key}.parquet.tmp"
            pd.concat(frames, ignore_index=True).to_parquet(tmp, index=False)
            os.replace(tmp, self.root / f"{key}.parquet")
        body = json.dumps({"key": key, "spec": spec, "result": _jsonable(result),
                           "histories": sorted(histories)}, sort_keys=True, indent=1)
        _atomic_write_bytes(self.root / f"{key}.json", body.encode())

    def get(self, key: str) -> dict:
        return json.loads((self.root / f"{key}.json").read_text())

    def histories(self, key: str) -> dict[str, pd.DataFrame]:
        path = self.root / f"{key}.parquet"
        if not path.exists():
            return {}
        df = pd.read_parquet(path)
        return {lab: g.drop(columns="label").reset_index(drop=True) for lab, g in df.groupby("label", sort=True)}
