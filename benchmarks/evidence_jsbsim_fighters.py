"""Evidence of issue 13 (not a test): JSBSim's own fighters, imported and checked in the same model.

    python benchmarks/evidence_jsbsim_fighters.py OUT_DIR [--predict]

1. imports f16 (20,000 ft, M 0.7 and 1.2), f104, F4N, f15 (20,000 ft, M 0.8) and prints each
   import-check table;
2. f16 at M 1.2, de = -2, 0, +2 deg: bisects the original model's onset (open loop, speed hold,
   10 s runs) with a direct criterion on the JSBSim output (mean alpha over the last 2 s more than
   4 deg above trim: the jump of this airplane goes from alpha ~ 1 to ~ 11 deg), and polishes the
   post-jump JSBSim state into a PSS of the imported file (Newton on (A1)-(A5)), with its
   eigenvalues; with --predict also pss.critical_controls (slow for Appendix-B airplanes today);
3. f104 and F4N at 20 deg of aileron (their stop): the JSBSim end state against the basic branch;
4. the gravity-dominance flag for the f16 at M 0.7 / 2.5 deg and at M 1.2 / 20 deg.
"""

from __future__ import annotations

import math
import sys
import warnings
from pathlib import Path

import numpy as np


def main(out: Path, predict: bool) -> None:
    import pss
    from pss.core.appendix_b import predictor as apb
    from pss.gravity_dominance import gravity_dominance
    from pss.jsbsim_bridge.importer import check_table, import_jsbsim
    from pss.jsbsim_bridge.native import NativeModel
    from pss.simulation import simulate

    warnings.simplefilter("ignore", RuntimeWarning)
    aps = {}
    for ac, h, m in (("f16", 20000, 0.7), ("f16", 20000, 1.2), ("f104", 20000, 0.8), ("F4N", 20000, 0.8),
                     ("f15", 20000, 0.8)):
        res = import_jsbsim(ac, h, m, out=out / f"{ac}_{h}_{m}.yaml")
        print(f"=== {ac} {h} ft M {m} ({res.seconds:.2f} s)\n{check_table(res)}")
        for w in res.warnings:
            print("warning:", w)
        aps[(ac, m)] = res.airplane
    ap = aps[("f16", 1.2)]
    nm = NativeModel.from_airplane(ap, out)
    a0 = math.degrees(ap.alpha0)

    def run(da, de):
        df = simulate(ap, da_deg=da, de_deg=de, t_end=10, model="jsbsim_native", native=nm)
        late = df[df.t > 8]
        return bool(late.alpha_deg.mean() - a0 > 4.0), late

    print("\n=== f16 20,000 ft M 1.2: original-model onset (direct criterion) and post-jump PSS")
    for de in (-2.0, 0.0, 2.0):
        lo, hi = 20.0, 40.0
        while hi - lo > 0.25:
            mid = 0.5 * (lo + hi)
            lo, hi = (lo, mid) if run(mid, de)[0] else (mid, hi)
        late = run(hi + 0.5, de)[1]
        x0 = np.array([late.p.mean(), late.q.mean(), late.r.mean(), math.radians(late.alpha_deg.mean()) - ap.alpha0,
                       math.radians(late.beta_deg.mean())])
        d, e = math.radians(hi + 0.5), math.radians(de)
        x = apb.polish(ap, x0, d, e, 0.0, iters=30)
        ev = np.linalg.eigvals(apb.jacobian(ap, *x, d, e, 0.0))
        print(f"de {de:+.0f}: onset in ({lo:.3f}, {hi:.3f}] deg; at {hi + 0.5:.2f} deg JSBSim late mean p {x0[0]:.3f} "
              f"r {x0[2]:.3f} alpha {late.alpha_deg.mean():.2f} beta {late.beta_deg.mean():.2f}; PSS p {x[0]:.3f} "
              f"r {x[2]:.3f} alpha {math.degrees(x[3] + ap.alpha0):.2f} beta {math.degrees(x[4]):.2f} "
              f"(residual {apb.scaled_residual(ap, x, d, e, 0.0):.0e}, max Re eig {ev.real.max():.3f})")
        if predict:
            cc = pss.critical_controls(ap, de_deg=de, da_deg=(-40, 40), degree=9)
            print(cc[["side", "basic_fold_da_deg", "first_other_stable_da_deg", "first_other_stable_branch"]].to_string())

    print("\n=== f104, F4N at 20 deg of aileron: JSBSim end state vs the basic branch")
    for ac in ("f104", "F4N"):
        a = aps[(ac, 0.8)]
        n = NativeModel.from_airplane(a, out)
        df = simulate(a, da_deg=20.0, t_end=10, model="jsbsim_native", native=n)
        late = df[df.t > 8]
        xb = np.zeros(5)
        for da in np.linspace(0, 20.0, 41)[1:]:
            xb = apb.polish(a, xb, math.radians(da), 0.0, 0.0, iters=12)
        print(f"{ac}: JSBSim late p {late.p.mean():.3f} alpha {late.alpha_deg.mean():.2f}; basic branch p {xb[0]:.3f} "
              f"alpha {math.degrees(xb[3] + a.alpha0):.2f}")

    print("\n=== gravity dominance")
    for key, da in ((("f16", 0.7), 2.5), (("f16", 1.2), 20.0)):
        g = gravity_dominance(aps[key], da, t_end=10)
        print(key, da, {k: g[k] for k in ("dominated", "why", "parting_s")})


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(Path(sys.argv[1]), "--predict" in sys.argv)
