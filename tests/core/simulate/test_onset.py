"""The one onset search (pss.core.simulate.onset) on verdict functions whose jump set is known exactly."""

import math

import pytest

from pss.core.simulate.onset import onset_scan, run_scan, scan_grid

D = math.radians


def _scan(f, lo=0.0, hi=30.0, step=1.0, tol=0.1, **kw):
    return run_scan(onset_scan(D(lo), D(hi), D(step), D(tol), **kw), lambda das: [f(math.degrees(a)) for a in das])


def test_monotonic_onset_is_located_to_tolerance():
    r = _scan(lambda a: a >= 5.37)
    assert r.single_interval and len(r.intervals) == 1
    lo, hi = (math.degrees(v) for v in r.intervals[0])
    # the first jumping point lies within tol above the true change, the set runs to the range end
    assert 5.37 <= lo <= 5.37 + 0.1 + 1e-9
    assert hi == pytest.approx(30.0)
    assert math.degrees(r.first_onset) == pytest.approx(lo)
    nj, j = (math.degrees(v) for v in r.brackets[0])
    assert nj < 5.37 <= j and j - nj <= 0.1 + 1e-9


def test_non_monotonic_set_gives_every_interval():
    # jumps on [3.95, 4.62] and from 8.44 on: the two transitions a bisection would confuse
    f = lambda a: 3.95 <= a <= 4.62 or a >= 8.44
    r = _scan(f, per_round=3)
    assert not r.single_interval
    ivs = [(math.degrees(a), math.degrees(b)) for a, b in r.intervals]
    assert len(ivs) == 2
    assert 3.95 <= ivs[0][0] <= 4.05 + 1e-9 and 4.52 - 1e-9 <= ivs[0][1] <= 4.62
    assert 8.44 <= ivs[1][0] <= 8.54 + 1e-9 and ivs[1][1] == pytest.approx(30.0)
    # every evaluation agrees with the set it reports (no case outside its own jump set)
    for a, v in r.evaluations:
        inside = any(lo - 1e-12 <= a <= hi + 1e-12 for lo, hi in r.intervals)
        assert inside == v


def test_no_jump_and_jump_everywhere():
    r = _scan(lambda a: False)
    assert r.intervals == [] and math.isnan(r.first_onset) and not r.single_interval
    r = _scan(lambda a: True)
    assert [(math.degrees(a), math.degrees(b)) for a, b in r.intervals] == [pytest.approx((0.0, 30.0))]


def test_extra_points_find_a_narrow_island_the_grid_misses():
    f = lambda a: 12.2 <= a <= 12.6  # narrower than the 1-deg grid, between grid points
    assert _scan(f).intervals == []
    r = _scan(f, extra=[D(12.4)])
    lo, hi = (math.degrees(v) for v in r.intervals[0])
    assert 12.2 <= lo <= 12.3 + 1e-9 and 12.5 - 1e-9 <= hi <= 12.6


def test_failed_points_are_left_out_and_reported():
    r = _scan(lambda a: None if abs(a - 7.0) < 1e-9 else a >= 5.0)
    assert D(7.0) == pytest.approx(r.unresolved[0])
    assert len(r.intervals) == 1


def test_departing_points_count_as_no_jump_and_are_listed():
    """Planted: jumps from 5 deg on, except that 5-6 deg is 'still departing' (unresolved): those
    points count as no jump within the window, so the set starts at 6 deg (within tol), and every
    one of them is listed, none as a point without a verdict."""
    from pss.core.simulate.onset import DEPARTING

    r = _scan(lambda a: DEPARTING if 5.0 <= a < 6.0 else a >= 5.0)
    lo = math.degrees(r.intervals[0][0])
    assert 6.0 <= lo <= 6.1 + 1e-9 and r.unresolved == []
    assert r.departing and all(5.0 <= math.degrees(a) < 6.0 for a in r.departing)
    assert {round(math.degrees(a), 6) for a, v in r.evaluations if 5.0 <= math.degrees(a) < 6.0} == \
        {round(math.degrees(a), 6) for a in r.departing}


def test_batches_and_guards():
    gen = onset_scan(D(0), D(10), D(2), D(0.1))
    first = next(gen)
    assert [round(math.degrees(a), 9) for a in first] == [0, 2, 4, 6, 8, 10]
    with pytest.raises(ValueError, match="got 1"):
        gen.send([True])
    with pytest.raises(ValueError, match="round to zero"):
        next(onset_scan(D(0), D(10), D(1), 0.0))
    with pytest.raises(ValueError, match="limit"):
        scan_grid(0.0, D(60), D(0.001))
    with pytest.raises(ValueError, match="lo < hi"):
        scan_grid(D(5), D(5), D(1))
