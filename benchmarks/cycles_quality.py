"""The quality of the periodic orbits of the 32 standard cases (A-D x degree 5, 9 x de -3, 0, 2, 3 deg;
da over +-40 deg): per family the orbits failing the trivial-multiplier self-test, the fold events,
where the family ends and why; and a comparison of two such runs (e.g. main's code and this one's).

Run:
    python benchmarks/cycles_quality.py --save FILE.json        # this checkout's code (or PYTHONPATH's)
    python benchmarks/cycles_quality.py --compare A.json B.json  # A the reference (e.g. main's)
    python benchmarks/cycles_quality.py --ntst 160 --save REF.json   # a refined mesh, as a reference
    python benchmarks/cycles_quality.py --reference --save FILE.json  # + each orbit judged by 600-bit flint
    (--uniform: no adaptation, as main; --ntst-max N, --flow-goal X: the mesh's growth)

``--save`` prints one line per family: case, Hopf da (deg), orbits, orbits failing the self-test
(trivial multiplier farther than TRIVIAL_TOL from 1) and the period ratio T/T_Hopf at the first of
them, the orbits whose flow residual (computed here from the orbit's transition matrices) exceeds
FLOW_TOL, fold / period-doubling / torus events, and the end (reason, da deg, T/T_Hopf). Only the API
that main has is used (``airplane_cycles``, the ``Orbit`` and ``Event`` fields), so the same file
runs against main's package with ``PYTHONPATH=/work/main``.

``--compare`` matches the families by case and Hopf point and reports: the largest difference of
the located events of each kind (da rad, period s), of the ends, the families whose event list
differs, and the stability along each family compared where both runs pass the self-test: each
orbit of B is compared with the stability of A's orbits on both sides of it in arclength order
(A's orbits bracketing its (da, T) point); an orbit of B between two A orbits of different
stability is not counted (an event lies between them).
"""

from __future__ import annotations

import argparse
import json
import math
import time

import numpy as np

import pss
from pss.core.cycles.families import TRIVIAL_TOL, airplane_cycles
from pss.core.interface import predictor_for

CASES = [(a, d, de) for a in "ABCD" for d in (5, 9) for de in (-3.0, 0.0, 2.0, 3.0)]
DA = (math.radians(-40.0), math.radians(40.0))


#: The flow residual counted as failing above this (a relative collocation error of one interval).
FLOW_TOL = 1e-8


def _transition(field, o) -> np.ndarray:
    """The orbit's interval transition matrices (computed here from its nodes, mesh, da and period)."""
    from pss.core.cycles.collocation import Mesh, transition_matrices
    mesh = getattr(o, "mesh", None) or Mesh(o.X.shape[0] // 4, 4, o.X.shape[1])
    J = field.jac(mesh.at_gauss(o.X).reshape(-1, o.X.shape[1]).T, o.lam)[1]
    return mesh, transition_matrices(mesh, J, o.T)


def _flow_residual(field, o) -> float:
    """max_j |M_j f(x_j) - f(x_{j+1})| / |f(x_{j+1})| of the orbit's interval transition matrices
    (computed here, so that main's orbits, without the attribute, get it too)."""
    mesh, Mj = _transition(field, o)
    F = field(o.X[mesh.G[:, 0]].T, o.lam).T
    Fn = np.roll(F, -1, axis=0)
    return float((np.linalg.norm(np.einsum("jab,jb->ja", Mj, F) - Fn, axis=1) / np.linalg.norm(Fn, axis=1)).max())


def _reference(field, o, prec: int = 600) -> dict:
    """The multipliers of the exact product of the orbit's (double-precision) transition matrices, by
    python-flint at ``prec`` bits: the trivial one (nearest 1) and the others' stability, to judge a
    run's ``stable`` and ``trivial_dev`` by (what the factors determine, free of the method's rounding)."""
    import flint
    _, Mj = _transition(field, o)
    old = flint.ctx.prec
    flint.ctx.prec = prec
    try:
        P = flint.arb_mat(np.eye(Mj.shape[1]).tolist())
        for M in Mj:
            P = flint.arb_mat([[float(x) for x in row] for row in M]) * P
        mu = np.array([complex(e) for e in flint.acb_mat(P).eig()])
    finally:
        flint.ctx.prec = old
    k = int(np.argmin(np.abs(mu - 1)))
    rest = np.abs(np.delete(mu, k))
    return dict(ref_dev=float(abs(mu[k] - 1)), ref_stable=bool(np.all(rest < 1)),
                ref_margin=float(np.min(np.abs(rest - 1))))


def run(path: str, reference: bool = False) -> None:
    planes = {a: pss.load_airplane(a) for a in "ABCD"}
    out = []
    t_all = 0.0
    tot = dict(orbits=0, failed=0, folds=0, flow=0)
    for a, d, de in CASES:
        ap = planes[a]
        t0 = time.process_time()
        hopf = predictor_for(ap).bifurcations(math.radians(de), 0.0, DA, degree=d).hopf
        res = airplane_cycles(ap, math.radians(de), 0.0, DA, d, hopf=hopf)
        t_all += time.process_time() - t0
        seen = set()
        for st, fam in zip(res.hopf, res.families):
            if id(fam) in seen:
                continue
            seen.add(id(fam))
            T0 = 2 * math.pi / fam.omega_h
            orbs = [dict(lam=o.lam, T=o.T, stable=bool(o.stable), dev=float(o.trivial_dev),
                         p_min=o.p_min, p_max=o.p_max, mu_max=o.floquet_max_abs,
                         flow=_flow_residual(res.field, o), **(_reference(res.field, o) if reference else {}))
                    for o in fam.orbits]
            evs = [dict(kind=e.kind, lam=e.lam, T=e.T, reason=e.reason) for e in fam.events]
            bad = [o for o in orbs if not o["dev"] < TRIVIAL_TOL]
            folds = [e for e in evs if e["kind"] == "fold"]
            other = [e for e in evs if e["kind"] in ("period_doubling", "torus")]
            end = evs[-1]
            first_bad = f"{bad[0]['T'] / T0:.2f}" if bad else "-"
            nflow = sum(not o["flow"] < FLOW_TOL for o in orbs)
            tot["flow"] += nflow
            print(f"{a} deg{d} de={de:+.0f} hopf {math.degrees(fam.lam_h):+9.4f}: {len(orbs):3d} orbits, "
                  f"{len(bad):3d} fail self-test (first at T/T0 {first_bad:>5}), {nflow:3d} flow res > {FLOW_TOL:g}, "
                  f"{len(folds):2d} folds, "
                  f"{len(other)} pd/torus, end {end['reason'].split(' ')[0]} at {math.degrees(end['lam']):+.6f} "
                  f"deg, T/T0 {end['T'] / T0:.2f}", flush=True)
            tot["orbits"] += len(orbs)
            tot["failed"] += len(bad)
            tot["folds"] += len(folds)
            out.append(dict(case=f"{a}{d}{de:+.0f}", lam_h=fam.lam_h, T0=T0, orbits=orbs, events=evs))
    if reference:
        orbs = [o for f in out for o in f["orbits"]]
        wrong = [o for o in orbs if o["stable"] != o["ref_stable"]]
        wrong_ok = [o for o in wrong if o["dev"] < TRIVIAL_TOL]
        rel = [abs(o["dev"] - o["ref_dev"]) / o["ref_dev"] for o in orbs if o["ref_dev"] > 1e-9]
        print(f"against the 600-bit reference on the same transition matrices: {len(wrong)} orbits with a "
              f"different stability ({len(wrong_ok)} of them passing the self-test), "
              f"{sum(not o['ref_dev'] < TRIVIAL_TOL for o in orbs)} whose exact trivial multiplier is farther "
              f"than TRIVIAL_TOL from 1; trivial distance from 1 against the reference's (where that is above "
              f"1e-9): relative difference median {np.median(rel):.1e}, max {max(rel):.1e}", flush=True)
        for o in wrong:
            print(f"  stable {o['stable']} (reference {o['ref_stable']}, nearest nontrivial |mu| - 1 "
                  f"{o['ref_margin']:.1e}) at da {math.degrees(o['lam']):+.5f} deg, T {o['T']:.3f} s, "
                  f"mu_max {o['mu_max']:.1e}, dev {o['dev']:.1e} (reference {o['ref_dev']:.1e})")
    fold_counts = [sum(e["kind"] == "fold" for e in f["events"]) for f in out]
    print(f"total: {len(out)} families, {tot['orbits']} orbits, {tot['failed']} failing the self-test, "
          f"{tot['flow']} with a flow residual above {FLOW_TOL:g}, {tot['folds']} fold events (per family max {max(fold_counts)}, histogram "
          f"{ {int(k): int(v) for k, v in zip(*np.unique(fold_counts, return_counts=True))} }), {t_all:.2f} CPU s")
    with open(path, "w") as fh:
        json.dump([{k: v for k, v in f.items()} for f in out], fh, default=float)


def _stability_along(fam):
    """(da, T, stable, trusted) arrays of a family's orbits."""
    o = fam["orbits"]
    return (np.array([x["lam"] for x in o]), np.array([x["T"] for x in o]),
            np.array([x["stable"] for x in o]), np.array([x["dev"] < TRIVIAL_TOL for x in o]))


def compare(pa: str, pb: str) -> None:
    A = {(f["case"], round(f["lam_h"], 9)): f for f in json.load(open(pa))}
    B = {(f["case"], round(f["lam_h"], 9)): f for f in json.load(open(pb))}
    print(f"families: A {len(A)}, B {len(B)}, common {len(set(A) & set(B))}")
    worst = {}
    differ = []
    st_same = st_diff = st_skip = 0
    for key in sorted(set(A) & set(B)):
        fa, fb = A[key], B[key]
        ea = [e for e in fa["events"]]
        eb = [e for e in fb["events"]]
        ka = [(e["kind"], e["reason"].split(" ")[0]) for e in ea]
        kb = [(e["kind"], e["reason"].split(" ")[0]) for e in eb]
        if ka != kb:
            differ.append((key, ka, kb))
        else:
            for x, y in zip(ea, eb):
                k = x["kind"] if x["kind"] != "end" else "end " + x["reason"].split(" ")[0]
                w = worst.setdefault(k, [0.0, 0.0, 0])
                w[0] = max(w[0], abs(x["lam"] - y["lam"]))
                w[1] = max(w[1], abs(x["T"] - y["T"]))
                w[2] += 1
        # stability: B's orbits against A's, in order along the family by the (da, T) curve
        la, Ta, sa, ta = _stability_along(fa)
        lb, Tb, sb, tb = _stability_along(fb)
        for i in range(len(lb)):
            if not tb[i]:
                continue
            d = np.hypot(la - lb[i], (Ta - Tb[i]) / fa["T0"])
            j = int(np.argmin(d))
            nb = [j + k for k in (-1, 0, 1) if 0 <= j + k < len(la) and ta[j + k]]
            if not nb or len({bool(sa[k]) for k in nb}) > 1:
                st_skip += 1
                continue
            if bool(sa[nb[0]]) == bool(sb[i]):
                st_same += 1
            else:
                st_diff += 1
    for k, (dl, dT, n) in sorted(worst.items()):
        print(f"  {k:22s}: {n:3d} events, max |d da| {dl:.2e} rad, max |d T| {dT:.2e} s")
    print(f"families with a different event list: {len(differ)}")
    for key, ka, kb in differ:
        fa, fb = A[key], B[key]
        fmt = lambda evs: ", ".join(f"{e['kind'] if e['kind'] != 'end' else e['reason'].split(' ')[0]}"
                                    f"@{math.degrees(e['lam']):.5f}" for e in evs)
        print(f"  {key[0]} hopf {math.degrees(key[1]):+.4f}:\n    A: {fmt(fa['events'])}\n    B: {fmt(fb['events'])}")
    print(f"stability of B's self-test-passing orbits against A's neighbours: {st_same} same, {st_diff} "
          f"different, {st_skip} not compared (next to an event in A, or A's neighbours fail the self-test)")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--save", metavar="FILE")
    p.add_argument("--compare", nargs=2, metavar=("A", "B"))
    p.add_argument("--ntst", type=int, help="mesh intervals (families.NTST) for a refinement reference")
    p.add_argument("--ntst-max", type=int, help="largest mesh (families.NTST_MAX) the mesh may grow to")
    p.add_argument("--flow-goal", type=float, help="families.FLOW_GOAL (when the mesh grows)")
    p.add_argument("--uniform", action="store_true", help="no mesh adaptation (families.ADAPT = False)")
    p.add_argument("--reference", action="store_true",
                   help="judge each orbit's stable and trivial multiplier by python-flint (600 bits) on the "
                        "same transition matrices")
    args = p.parse_args()
    import pss.core.cycles.families as fam_mod
    if args.ntst:
        fam_mod.NTST = args.ntst
    if args.ntst_max:
        fam_mod.NTST_MAX = args.ntst_max
    if args.flow_goal:
        fam_mod.FLOW_GOAL = args.flow_goal
    if args.uniform:
        fam_mod.ADAPT = False
    if args.compare:
        compare(*args.compare)
    else:
        run(args.save or "/dev/null", args.reference)


if __name__ == "__main__":
    main()
