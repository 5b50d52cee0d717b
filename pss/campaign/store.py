"""Durable per-job results: ``<out>/cases/<key>.json`` (+ ``<key>.parquet`` time histories).

Each finished job is written the moment it finishes: the time histories first, then the JSON, each to a
temporary name unique to the writing process and moved into place with ``os.replace`` (atomic on
POSIX). The JSON is the completion marker: a job whose JSON exists *and checks out* is finished, so a
restarted run skips it. A kill at any instant leaves either a complete job or none (a stray ``*.tmp``
is ignored).

A cache that cannot lie: each JSON holds the job's spec, its result, the store format
(:data:`STORE_FORMAT`), the SHA-256 of its Parquet file and a SHA-256 of all of that. An entry is
used only if it parses, its format is this one, its key is the key of its spec, its checksum matches
and its Parquet file (if it has time histories) exists with the recorded hash. Anything else (a
truncated or edited file, a deleted Parquet, an entry written by an older pss) is *damaged*: it is
listed in :attr:`CaseStore.damaged` with the reason, treated as not done, and recomputed.

:class:`RunLock` keeps a second run out of an output folder that a run is using, with a clear message.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
from pathlib import Path

import numpy as np
import pandas as pd

from ..core.errors import PssError
from ..paths import atomic_write, temp_name  # noqa: F401  (atomic_write: re-exported for the campaign modules)

STORE_FORMAT = 2  # 1: no checksums; entries of other formats are recomputed


class StoreError(PssError, ValueError):
    """A cached entry needed now is damaged, or the output folder is in use by another run."""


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
        return None if not math.isfinite(x) else x  # JSON has no NaN; None reads back as NaN via _unjson
    return x


def _atomic_write_bytes(path: Path, data: bytes) -> None:
    tmp = temp_name(path)
    try:
        with open(tmp, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def _sha256_file(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _checksum(body: dict) -> str:
    payload = {k: v for k, v in body.items() if k != "checksum"}
    return hashlib.sha256(json.dumps(payload, sort_keys=True, separators=(",", ":")).encode()).hexdigest()


class CaseStore:
    """Finished jobs of one run folder."""

    def __init__(self, root: Path):
        self.root = Path(root) / "cases"
        self.damaged: dict[str, str] = {}   # key -> why its entry was not used (recomputed)
        self._good: dict[str, tuple] = {}   # key -> file stamps of an entry that checked out

    def ensure(self) -> None:
        self.root.mkdir(parents=True, exist_ok=True)

    def _stamp(self, key: str) -> tuple:
        out = []
        for ext in (".json", ".parquet"):
            try:
                st = (self.root / f"{key}{ext}").stat()
                out.append((st.st_mtime_ns, st.st_size, st.st_ino))
            except OSError:
                out.append(None)
        return tuple(out)

    def check(self, key: str) -> str:
        """'' if the entry of ``key`` exists and checks out, else why not ('missing' if absent)."""
        path = self.root / f"{key}.json"
        if not path.exists():
            return "missing"
        stamp = self._stamp(key)
        if self._good.get(key) == stamp:
            return ""
        try:
            body = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, ValueError) as err:
            return f"unreadable ({type(err).__name__})"
        if not isinstance(body, dict):
            return "not a cache entry"
        if body.get("store_format") != STORE_FORMAT:
            return f"written by another pss version (cache format {body.get('store_format', 1)!r}, " \
                   f"this pss writes {STORE_FORMAT})"
        if body.get("checksum") != _checksum(body):
            return "checksum mismatch (the file was edited or damaged)"
        spec = body.get("spec")
        from .jobs import job_key

        if not isinstance(spec, dict) or body.get("key") != key or job_key(spec) != key:
            return "its spec does not match its key (the file was edited or renamed)"
        if body.get("histories"):
            pq = self.root / f"{key}.parquet"
            if not pq.exists():
                return "its time-history file is missing"
            if _sha256_file(pq) != body.get("parquet_sha256"):
                return "its time-history file does not match its checksum"
        self._good[key] = stamp
        return ""

    def done(self, key: str) -> bool:
        """True if ``key`` finished and its entry checks out; a damaged entry is noted and is not done."""
        why = self.check(key)
        if why and why != "missing":
            self.damaged.setdefault(key, why)
        return not why

    def put(self, key: str, spec: dict, result: dict, histories: dict[str, pd.DataFrame]) -> None:
        self.ensure()
        pq_hash = None
        if histories:
            frames = []
            for label, df in histories.items():
                d = pd.DataFrame(df).copy()
                d.attrs = {}
                d.insert(0, "label", label)
                frames.append(d)
            path = self.root / f"{key}.parquet"
            data = pd.concat(frames, ignore_index=True)
            atomic_write(path, lambda p: data.to_parquet(p, index=False))
            pq_hash = _sha256_file(path)
        body = {"key": key, "spec": _jsonable(spec), "result": _jsonable(result),
                "histories": sorted(histories), "parquet_sha256": pq_hash, "store_format": STORE_FORMAT}
        body["checksum"] = _checksum(json.loads(json.dumps(body)))
        _atomic_write_bytes(self.root / f"{key}.json", json.dumps(body, sort_keys=True, indent=1).encode())
        self._good.pop(key, None)

    def get(self, key: str) -> dict:
        why = self.check(key)
        if why:
            raise StoreError(f"{self.root / (key + '.json')}: cached result {why}; run again to recompute it")
        return json.loads((self.root / f"{key}.json").read_text(encoding="utf-8"))

    def histories(self, key: str) -> dict[str, pd.DataFrame]:
        path = self.root / f"{key}.parquet"
        if not path.exists():
            return {}
        df = pd.read_parquet(path)
        return {lab: g.drop(columns="label").reset_index(drop=True) for lab, g in df.groupby("label", sort=True)}


class RunLock:
    """An exclusive lock on an output folder (``<out>/.pss-run.lock``) held for a whole run.

    A second run on the same folder gets :class:`StoreError` at once, naming the folder and the
    process holding it, instead of two runs overwriting each other's files. Released by
    :meth:`release`, on garbage collection, and by the operating system when the process ends (so a
    killed run never leaves a stale lock). Without ``fcntl`` (Windows) nothing is locked."""

    def __init__(self, out: Path):
        self.path = Path(out) / ".pss-run.lock"
        self.fh = None

    def acquire(self) -> "RunLock":
        try:
            import fcntl
        except ImportError:  # pragma: no cover - Windows
            return self
        self.path.parent.mkdir(parents=True, exist_ok=True)
        fh = open(self.path, "a+")
        try:
            fcntl.flock(fh.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            fh.seek(0)
            holder = fh.read().strip() or "another process"
            fh.close()
            raise StoreError(f"{self.path.parent}: another pss run ({holder}) is writing into this folder; "
                             "wait for it to finish or choose another --out") from None
        fh.seek(0)
        fh.truncate()
        fh.write(f"pid {os.getpid()}")
        fh.flush()
        self.fh = fh
        return self

    def release(self) -> None:
        if self.fh is not None:
            self.fh.close()  # closing the file releases the flock
            self.fh = None

    def __enter__(self):
        return self.acquire()

    def __exit__(self, *exc):
        self.release()

    def __del__(self):
        self.release()
