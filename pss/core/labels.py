"""Branch labels: the roman numerals I (basic), II, III, ... of the branches of any solution curve.

One labelling for every predictor. A curve it can label exposes (:class:`LabelledCurve`):

- ``basic_segment``: the segment of the basic branch I (the solution of smallest |p| at da = 0),
  or None;
- ``fold_links``: the folds (and, for Appendix B, the corners) that join two segments, as
  ``(da, segment_a, segment_b)`` (rad).

The caller gives the statistics of each segment (its roll-rate extent, or its sample points); the
numbering is the paper's: I for the basic branch, then the branches reached from I through folds
(II is the one I folds into, breadth first), then the rest, by the sign of their roll rate and
increasing |p|; mirror images (the same |p| extent with the opposite sign) share a numeral, as the
diagrams' odd symmetry has it.

Two statistics exist because two kinds of curve exist: the polynomial curve is exact (its segments'
p-extents over |da| <= :data:`LABEL_DA` are known, :func:`label_extents`, independent of the range
asked for), the Appendix-B curve is a traced polyline (its labels come from the sampled branches in
a range, :func:`label_points`).

All angles are radians, rates rad/s.
"""

from __future__ import annotations

import math
from typing import Callable, Iterable, Protocol

import numpy as np

ROMAN = ["I", "II", "III", "IV", "V", "VI", "VII", "VIII", "IX", "X", "XI", "XII", "XIII", "XIV", "XV",
         "XVI", "XVII", "XVIII", "XIX", "XX"]

#: Branch labels are assigned once per (airplane, de, dr, degree) over |da| <= LABEL_DA (rad) (or the
#: requested range if wider), then restricted, so that a branch keeps its numeral whatever range is
#: asked for. 90 degrees holds every aileron deflection a campaign uses.
LABEL_DA = math.pi / 2


class LabelledCurve(Protocol):
    """What the labelling reads of a solution curve (see the module docstring)."""

    basic_segment: int | None

    @property
    def fold_links(self) -> Iterable[tuple[float, int, int]]:
        """(da rad, segment_a, segment_b) of every fold joining two segments."""


def numeral(k: int) -> str:
    """The k-th label (0-based): I, II, ..., XX, then B21, B22, ..."""
    return ROMAN[k] if k < len(ROMAN) else f"B{k + 1}"


def fold_distance(curve: LabelledCurve, segs: list, counts: Callable[[float], bool]) -> dict:
    """Segment -> number of folds (those at a da for which ``counts(da)``) between it and the basic
    branch, by breadth-first search over fold adjacency (inf: not reached from branch I)."""
    adj: dict = {s: set() for s in segs}
    for da, sa, sb in curve.fold_links:
        if counts(da) and sa in adj and sb in adj:
            adj[sa].add(sb)
            adj[sb].add(sa)
    dist = {s: np.inf for s in segs}
    if curve.basic_segment is not None and curve.basic_segment in adj:
        dist[curve.basic_segment] = 0
        frontier = [curve.basic_segment]
        while frontier:
            nxt = []
            for s in frontier:
                for t in adj[s]:
                    if dist[t] == np.inf:
                        dist[t] = dist[s] + 1
                        nxt.append(t)
            frontier = nxt
    return dist


def numerals(order: list, partners: list, mirror: Callable[[int, int], bool]) -> dict:
    """Roman numerals in ``order``; each segment's first mirror image (``mirror(s, t)``) among
    ``partners`` that has none yet shares its numeral (the diagram's odd symmetry)."""
    labels: dict = {}
    k = 0
    for s in order:
        if s in labels:
            continue
        labels[s] = numeral(k)
        k += 1
        for t in partners:
            if t not in labels and mirror(s, t):
                labels[t] = labels[s]
                break
    return labels


def label_extents(curve: LabelledCurve, extents: Iterable[tuple[int, float, float]], da_max: float) -> dict:
    """Segment -> numeral from the p-extent of each segment over |da| <= ``da_max`` (rad).

    Order: fold distance from I (folds with |da| <= da_max), positive roll rate first, increasing
    mid-|p| of the extent.

    Parameters
    ----------
    curve : LabelledCurve
        Its ``basic_segment`` and ``fold_links``.
    extents : iterable of (int, float, float)
        (segment, p_a, p_b) rad/s for every in-range part of a segment (the ends of its monotone
        pieces, which do not depend on how rounding split a branch into pieces).
    da_max : float
        rad; folds with |da| <= da_max join their segments.

    Returns
    -------
    dict
        segment -> numeral ("I", "II", ...).
    """
    ext: dict = {}
    for seg, a, b in extents:
        lo_, hi_ = ext.get(seg, (np.inf, -np.inf))
        ext[seg] = (min(lo_, a), max(hi_, b))
    segs = sorted(ext)
    dist = fold_distance(curve, segs, lambda da: abs(da) <= da_max)
    stats = {}
    for s in segs:
        a, b = ext[s]
        amin = 0.0 if a <= 0 <= b else min(abs(a), abs(b))
        amax = max(abs(a), abs(b))
        stats[s] = (0.5 * (amin + amax), 0.5 * (a + b), amin, amax)
    order = sorted(segs, key=lambda s: (dist[s], 0 if stats[s][1] >= 0 else 1, stats[s][0]))

    def mirror(s, t):
        return (stats[t][1] * stats[s][1] < 0
                and abs(stats[t][2] - stats[s][2]) <= 1e-6 * (1 + stats[s][3])
                and abs(stats[t][3] - stats[s][3]) <= 1e-6 * (1 + stats[s][3]))

    return numerals(order, order, mirror)


def label_points(curve: LabelledCurve, segment: np.ndarray, p: np.ndarray, da_range: tuple[float, float]) -> dict:
    """Segment -> numeral from sample points of the branches in ``da_range``.

    Order: fold distance from I (folds inside the range), roll rate of the sign the range's aileron
    gives first, increasing mean |p|. Mirror images (the same mean |p|, opposite sign) share a numeral.

    Parameters
    ----------
    curve : LabelledCurve
        Its ``basic_segment`` and ``fold_links``.
    segment, p : ndarray
        The segment and roll rate (rad/s) of every sample point.
    da_range : (float, float)
        rad; folds inside it join their segments.

    Returns
    -------
    dict
        segment -> numeral ("I", "II", ...).
    """
    segs = [int(s) for s in np.unique(segment)]
    lo, hi = da_range
    side = 1.0 if (lo + hi) >= 0 else -1.0
    dist = fold_distance(curve, segs, lambda da: lo <= da <= hi)
    stats = {}
    for s in segs:
        m = segment == s
        stats[s] = (float(np.mean(np.abs(p[m]))), float(np.mean(p[m])))
    order = sorted(segs, key=lambda s: (dist[s], 0 if side * stats[s][1] >= 0 else 1, stats[s][0]))

    def mirror(s, t):
        return abs(stats[t][0] - stats[s][0]) <= 1e-6 * (1 + stats[s][0]) and stats[t][1] * stats[s][1] < 0

    return numerals(order, segs, mirror)


def label_of(labels: dict, segment: int, missing: str = "?") -> str:
    """The numeral of one segment (``missing`` where the segment has none, e.g. -1: on no piece)."""
    return labels.get(int(segment), missing)
