"""One onset search: where, in |da|, a simulator jumps within the manoeuvre window.

Jumping is not monotonic in |da| (airplane C at de = 3 deg jumps at 4 deg, not at some larger
values, and again beyond), so a bisection from one bracket finds *a* transition, not the set. This
search finds the set, on one side of the aileron:

1. **Scan.** Evaluate every point of a grid over ``[lo, hi]`` with spacing ``step`` (plus any
   ``extra`` points, e.g. the PSS candidates and the explicit cases), all in one batch.
2. **Refine.** Wherever two neighbouring evaluated points have different verdicts and are more than
   ``tol`` apart, evaluate the ``per_round`` points that split the gap evenly; all gaps of a round
   form one batch. Repeat until every change of verdict is bracketed to ``tol``.
3. **Report** the maximal runs of jumping points as intervals ``(low, high)``: ``low`` is the
   smallest evaluated |da| of the run (within ``tol`` above the change, or ``lo`` itself), ``high``
   the largest. The first onset is the ``low`` of the first interval.

What the grid can and cannot see: a jumping (or non-jumping) stretch narrower than ``step`` that
contains no grid point is missed; every change of verdict *between* grid points is found, and each
is located to ``tol``. The step is the caller's choice (the campaign's ``scan_step_deg``).

The search is a generator and does no simulation itself: it yields lists of |da| values (rad) and
receives, for each, True (jump within the window), False (no jump within it), :data:`DEPARTING`
(the run left the basic state but arrived nowhere, even run three times as long: the verdict
"unresolved"; no jump was seen inside the window, so for the set it counts as no jump, and the
result lists it in ``departing``) or None (no verdict: the simulator failed; the point is left out
and the result says so). Drivers: the batched
integrator (:func:`pss.simulation.critical_da_deg`) and the campaign engine
(:func:`pss.campaign.jobs.onset_steps`, every simulation persisted). Radians throughout.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Generator, Sequence
from ..errors import ArgumentError

#: refusing grids with more points than this (a typo such as step = 0.001 deg over 60 deg)
MAX_GRID = 2000

#: the value a driver sends for a run whose verdict is "unresolved" (:class:`pss.core.simulate.jump.Outcome`)
DEPARTING = "unresolved"


@dataclass
class OnsetResult:
    """Result of :func:`onset_scan` (radians, magnitudes of da on the scanned side).

    Attributes
    ----------
    intervals : [(low, high), ...] where the simulator jumps within the window, ascending.
    first_onset : ``intervals[0][0]``, NaN when it never jumps in the range.
    single_interval : exactly one interval.
    brackets : [(no-jump value, jump value), ...] every located change of verdict (ascending).
    evaluations : [(|da|, verdict), ...] in the order asked (verdict True/False/None).
    unresolved : |da| values without a verdict (simulator failures), left out of the set.
    departing : |da| values whose run was unresolved (still departing at its end): counted as no
        jump within the window.
    """

    intervals: list[tuple[float, float]]
    first_onset: float
    single_interval: bool
    brackets: list[tuple[float, float]] = field(default_factory=list)
    evaluations: list[tuple[float, bool | None]] = field(default_factory=list)
    unresolved: list[float] = field(default_factory=list)
    departing: list[float] = field(default_factory=list)


def scan_grid(lo: float, hi: float, step: float, extra: Sequence[float] = ()) -> list[float]:
    """Sorted scan points: ``lo, lo + step, ..., hi`` (``hi`` always included) and the ``extra``
    points inside ``[lo, hi]``. Raises ``ValueError`` for a bad range or step, or a grid larger than
    :data:`MAX_GRID`."""
    lo, hi, step = float(lo), float(hi), float(step)
    if not (math.isfinite(lo) and math.isfinite(hi) and 0.0 <= lo < hi):
        raise ArgumentError(f"onset scan: need 0 <= lo < hi (magnitudes), got lo={lo!r}, hi={hi!r}")
    if not (math.isfinite(step) and step > 0):
        raise ArgumentError(f"onset scan: the grid step must be positive, got {step!r}")
    n = math.ceil((hi - lo) / step - 1e-9)
    if n + 1 > MAX_GRID:
        raise ArgumentError(f"onset scan: a step of {math.degrees(step):.4g} deg over "
                         f"[{math.degrees(lo):.4g}, {math.degrees(hi):.4g}] deg gives {n + 1} points "
                         f"(limit {MAX_GRID}); use a coarser step")
    pts = {round(min(lo + k * step, hi), 12) for k in range(n + 1)} | {round(hi, 12)}
    pts |= {round(abs(float(e)), 12) for e in extra if math.isfinite(e) and lo <= abs(e) <= hi}
    return sorted(pts)


def _intervals(known: list[tuple[float, bool]]) -> list[tuple[float, float]]:
    out, start, last = [], None, None
    for a, j in known:
        if j and start is None:
            start = a
        if not j and start is not None:
            out.append((start, last))
            start = None
        last = a
    if start is not None:
        out.append((start, last))
    return out


def onset_scan(lo: float, hi: float, step: float, tol: float, *, extra: Sequence[float] = (),
               per_round: int = 1) -> Generator[list[float], list, OnsetResult]:
    """The search of the module docstring, as a generator.

    Parameters
    ----------
    lo, hi : rad, the scanned magnitudes of da (``0 <= lo < hi``).
    step : rad, grid spacing of the first scan.
    tol : rad, every change of verdict is bracketed to ``tol`` (must be at least 1e-9 of ``hi``:
        a tolerance that rounds to zero would never finish).
    extra : rad, more points for the first scan (PSS candidates, explicit cases).
    per_round : points per gap and refinement round (1 = bisection; 3 quarters each gap, which
        suits a batched integrator whose batch of 3 costs little more than one run).

    Yields lists of |da| (rad); send back a list of verdicts of the same length (True, False,
    :data:`DEPARTING` or None). Returns an :class:`OnsetResult`.
    """
    tol = float(tol)
    if not (math.isfinite(tol) and tol > 1e-9 * max(abs(float(hi)), 1e-3)):
        raise ArgumentError(f"onset scan: the tolerance must be positive and not round to zero, got {tol!r}")
    if int(per_round) < 1:
        raise ArgumentError(f"onset scan: per_round must be at least 1, got {per_round!r}")
    verdict: dict[float, bool | None] = {}
    evaluations: list[tuple[float, bool | None]] = []
    departing: set[float] = set()

    def ask(points):
        points = [p for p in dict.fromkeys(round(p, 12) for p in points) if p not in verdict]
        if not points:
            return
        got = yield points
        got = list(got)
        if len(got) != len(points):
            raise ArgumentError(f"onset scan: asked {len(points)} verdicts, got {len(got)}")
        for p, v in zip(points, got):
            if isinstance(v, str) and v == DEPARTING:
                departing.add(p)
                v = False
            v = None if v is None else bool(v)
            verdict[p] = v
            evaluations.append((p, v))

    yield from ask(scan_grid(lo, hi, step, extra))
    while True:
        known = sorted((a, v) for a, v in verdict.items() if v is not None)
        todo = []
        for (a0, v0), (a1, v1) in zip(known, known[1:]):
            if v0 != v1 and a1 - a0 > tol * (1 + 1e-9):
                n = int(per_round)
                todo += [a0 + (a1 - a0) * (k + 1) / (n + 1) for k in range(n)]
        todo = [p for p in todo if round(p, 12) not in verdict]
        if not todo:
            break
        yield from ask(todo)
    known = sorted((a, v) for a, v in verdict.items() if v is not None)
    iv = _intervals(known)
    brackets = [(a0, a1) if v1 else (a1, a0)
                for (a0, v0), (a1, v1) in zip(known, known[1:]) if v0 != v1]
    return OnsetResult(iv, iv[0][0] if iv else math.nan, len(iv) == 1, brackets, evaluations,
                       sorted(a for a, v in verdict.items() if v is None), sorted(departing))


def run_scan(gen: Generator, evaluate) -> OnsetResult:
    """Drive :func:`onset_scan` with ``evaluate(list of |da|) -> list of verdicts``."""
    try:
        batch = next(gen)
        while True:
            batch = gen.send(evaluate(batch))
    except StopIteration as stop:
        return stop.value
