"""A least-recently-used memo filled in batches.

:func:`functools.lru_cache` computes one key per call. The predictor's batched entry points
(:func:`pss.core.polynomial.bifurcations.prepared_curves`, :func:`pss.core.polynomial.bifurcations.bifurcations_many`) compute
several keys in one pass (the curves of several elevator values of one airplane share their root
finding, fold verification and Hopf refinement), so their memo takes a batch of keys, computes the
missing ones together, and keeps the single-key functions' caches and the batched ones one cache.
"""

from __future__ import annotations

from collections import OrderedDict
from typing import Callable, Hashable, Sequence


class BatchMemo:
    """Up to ``maxsize`` values by key, least recently used evicted first."""

    def __init__(self, maxsize: int):
        self.maxsize = int(maxsize)
        self._d: OrderedDict = OrderedDict()

    def get_many(self, keys: Sequence[Hashable], compute: Callable[[list], list]) -> list:
        """The values of ``keys``; ``compute(missing)`` returns the values of the distinct keys not held,
        in their order, in one call."""
        got = {}
        for k in keys:
            if k in self._d:
                self._d.move_to_end(k)
                got[k] = self._d[k]
        missing = [k for k in dict.fromkeys(keys) if k not in got]
        if missing:
            values = list(compute(missing))
            if len(values) != len(missing):
                raise RuntimeError(f"batch computed {len(values)} values for {len(missing)} keys")
            for k, v in zip(missing, values):
                got[k] = v
                self._d[k] = v
                self._d.move_to_end(k)
            while len(self._d) > self.maxsize:
                self._d.popitem(last=False)
        return [got[k] for k in keys]

    def cache_clear(self) -> None:
        """Forget every value (as ``functools.lru_cache``'s ``cache_clear``)."""
        self._d.clear()

    def __len__(self) -> int:
        return len(self._d)
