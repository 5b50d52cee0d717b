"""``pss cycles A --de 0 --da=-30:30 [--degree 9] [--csv FILE]``: the limit cycles born at every Hopf point
of the range (orthogonal collocation, Floquet stability), their events, and each Hopf point's first
Lyapunov coefficient (sub- or supercritical)."""

from __future__ import annotations

from .common import emit, predictor_arguments, range_query

UNITS = {"p_min": "rad/s", "p_max": "rad/s", "p": "rad/s", "omega": "rad/s", "period_s": "s"}


def add_arguments(p) -> None:
    predictor_arguments(p)


def run(args) -> None:
    res = range_query(args, "cycles")
    if args.csv:  # every computed orbit, in order along its family
        emit(res.orbits, args.csv)
        return
    if not len(res.hopf):
        print(f"no Hopf point with da in {args.da} deg: no cycle is born there ({res.reason})")
        return
    print("Hopf points (lyapunov1 > 0: subcritical, an unstable cycle; < 0: supercritical, a stable one):")
    emit(res.hopf, None, units=UNITS)
    print("\nevents along each family (fold, period_doubling, torus, end with its reason):")
    emit(res.events, None, units=UNITS)
    o = res.orbits
    print(f"\n{len(o)} orbits in {o['family'].nunique()} families "
          f"({int(o['stable'].sum())} stable); all orbits: --csv FILE")
