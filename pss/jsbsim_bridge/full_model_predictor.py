"""The PSS predictor of a JSBSim aircraft's full model: every branch, its folds and Hopf points, critical controls.

:class:`FullModelPredictor` answers with the names of the predictor interface (radians, rad/s):
``solve(da, de, dr)``, ``branches(de, dr, da_range)``, ``bifurcations(de, dr, da_range)`` and
``critical_controls(de, dr, da_range)``, returning the frozen dataclasses of
:mod:`pss.jsbsim_bridge.full_model_branches` and of this module.

So that no branch is missed, branches are traced (:class:`~pss.jsbsim_bridge.full_model_branches.Continuation`)
from three kinds of seed, each first corrected onto the full model at its aileron and skipped when it
lies on a branch already traced:

1. the basic state: the solution at da = 0 reached by Newton from the trim;
2. every solution of the extracted (Appendix-B) airplane file over the range (points of each of its
   branches, :func:`pss.core.appendix_b.branches`), when the predictor knows that file;
3. a multi-start over the box of states (:class:`~pss.jsbsim_bridge.full_model_branches.Box`): roll
   rates across it, alpha and sideslip at a few levels, q and r from the kinematics of a steady roll
   (r = p tan alpha, q = p beta), at the middle and the end of the aileron range.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..core import appendix_b
from .full_model import FullModel, construction_checks
from .full_model_branches import Box, Branch, BranchSet, Continuation, Fold, HopfPoint

#: A corrected seed within this scaled distance of a traced branch's polyline lies on that branch
#: (the chord of a step of at most 0.05 departs from the curve by ds^2 kappa / 8, below 1e-3 here).
SAME_BRANCH = 1e-2
#: Multi-start grid (fractions of the box): roll rates, alpha levels, sideslip levels.
MULTISTART = {"p": (-0.7, -0.45, -0.2, 0.2, 0.45, 0.7), "dalpha": (0.0, 0.15, 0.4), "beta": (-0.3, 0.0, 0.3),
              "da": (0.5, 1.0)}


@dataclass(frozen=True)
class Solutions:
    """Every solution found at one control setting.

    Attributes: ``da``, ``de``, ``dr`` rad; ``x`` (n, 5) states (p, q, r, dalpha, beta); ``eig`` (n, 5);
    ``stable`` (n,); ``branch`` (n,) the branch each lies on; ``basic`` (n,).
    """

    da: float
    de: float
    dr: float
    x: np.ndarray
    eig: np.ndarray
    stable: np.ndarray
    branch: np.ndarray
    basic: np.ndarray

    def to_frame(self):
        import pandas as pd

        return pd.DataFrame({"branch": self.branch, "basic": self.basic, "p": self.x[:, 0], "q": self.x[:, 1],
                             "r": self.x[:, 2], "dalpha_deg": np.degrees(self.x[:, 3]),
                             "beta_deg": np.degrees(self.x[:, 4]), "stable": self.stable,
                             "max_real_eig": self.eig.real.max(axis=1) if len(self.eig) else np.zeros(0)})


@dataclass(frozen=True)
class Bifurcations:
    """Folds and Hopf points of every branch (tuples of :class:`Fold`, :class:`HopfPoint`)."""

    folds: tuple
    hopf: tuple

    def to_frame(self):
        return BranchSet(0.0, 0.0, (0.0, 0.0), (), self.folds, self.hopf).bifurcation_frame()


@dataclass(frozen=True)
class CriticalControls:
    """Critical aileron of one side (rad): where the basic branch ends or loses stability.

    Attributes
    ----------
    side : +1 (da > 0) or -1.
    da_fold : first turning point of the basic branch from da = 0 (NaN if none in the range), and
        ``fold_kind`` ("fold", "corner" or "").
    da_loss_of_stability : first point of the basic branch from da = 0 where it is no longer stable
        (a fold or a Hopf point; NaN if it stays stable).
    da_critical : the first of the two (the predicted onset), with ``critical_kind`` ("fold", "corner",
        "hopf-smooth", "hopf-kink", "unstable") and the state ``x_critical`` (5,) there.
    da_other_stable : the smallest |da| on this side with a stable state off the basic branch (NaN if none).
    """

    side: int
    de: float
    dr: float
    da_fold: float
    fold_kind: str
    da_loss_of_stability: float
    da_critical: float
    critical_kind: str
    x_critical: np.ndarray
    da_other_stable: float

    @property
    def p_critical(self) -> float:
        return float(self.x_critical[0]) if len(self.x_critical) else math.nan

    def to_dict(self) -> dict:
        return dict(side=self.side, de_deg=math.degrees(self.de), dr_deg=math.degrees(self.dr),
                    da_fold_deg=math.degrees(self.da_fold), fold_kind=self.fold_kind,
                    da_loss_of_stability_deg=math.degrees(self.da_loss_of_stability),
                    da_critical_deg=math.degrees(self.da_critical), critical_kind=self.critical_kind,
                    p_critical=self.p_critical, da_other_stable_deg=math.degrees(self.da_other_stable))

    def to_frame(self):
        import pandas as pd

        return pd.DataFrame([self.to_dict()])


class FullModelPredictor:
    """PSS predictor of a JSBSim aircraft from JSBSim's own forces and moments (see the module docstring).

    Parameters
    ----------
    model : the evaluator (one FGFDMExec, reused).
    extracted : the imported airplane file of the same aircraft and condition, whose solutions seed the
        continuation (None: no such seeds).
    box : the region of states searched (default :class:`Box`).
    multistart : also seed from the grid :data:`MULTISTART` over the box.
    """

    def __init__(self, model: FullModel, extracted=None, box: Box | None = None, multistart: bool = True):
        self.model, self.extracted, self.box, self.multistart = model, extracted, box or Box(), multistart
        self._memo: dict = {}
        #: the construction's checks: trim residual, Jacobian at trim beside the extracted derivatives
        #: (None for another evaluator, e.g. the error budget's IngredientModel)
        self.checks = construction_checks(model, extracted) if isinstance(model, FullModel) else None

    @classmethod
    def from_airplane(cls, ap, **kw) -> "FullModelPredictor":
        """The predictor of an imported airplane file (its JSBSim model, seeded by the file itself)."""
        return cls(FullModel.from_airplane(ap), extracted=ap, **kw)

    # --- seeds ---------------------------------------------------------------------------------
    def _extracted_seeds(self, de, dr, lo, hi):
        if self.extracted is None:
            return []
        bs = appendix_b.branches(self.extracted, de, dr, (lo, hi), 9, 24)
        pts = bs.points
        out = []
        for seg in np.unique(pts["segment"]):
            idx = np.flatnonzero(pts["segment"] == seg)
            for j in sorted({idx[len(idx) // 6], idx[len(idx) // 2], idx[(5 * len(idx)) // 6]}):
                out.append((np.array([pts["p"][j], pts["q"][j], pts["r"][j], pts["dalpha"][j], pts["beta"][j]]),
                            float(pts["da"][j])))
        return out

    def _box_seeds(self, lo, hi):
        if not self.multistart:
            return []
        bx, a0 = self.box, self.model.trim.alpha0
        out = []
        for fda in MULTISTART["da"]:
            da = lo + fda * (hi - lo)
            for fp in MULTISTART["p"]:
                p = fp * bx.p_max
                for fa in MULTISTART["dalpha"]:
                    dal = bx.dalpha[0] + fa * (bx.dalpha[1] - bx.dalpha[0]) if fa else 0.0
                    for fb in MULTISTART["beta"]:
                        b = fb * bx.beta_max
                        out.append((np.array([p, p * b, p * math.tan(a0 + dal), dal, b]), da))
        return out

    # --- branches ------------------------------------------------------------------------------
    def branches(self, de: float, dr: float = 0.0, da_range: tuple[float, float] = (0.0, math.radians(45.0)),
                 **_ignored) -> BranchSet:
        """Every branch found for aileron in ``da_range`` (rad) at (de, dr) (rad), with verified folds and Hopf points."""
        lo, hi = (float(v) for v in da_range)
        if not lo < hi:
            raise ValueError(f"da_range must be (low, high) with low < high, got {da_range!r}")
        key = (float(de), float(dr), lo, hi)
        if key in self._memo:
            return self._memo[key]
        m = self.model
        n0 = m.n_evaluations
        with m.session():
            out = self._branches(float(de), float(dr), lo, hi)
        out = BranchSet(out.de, out.dr, out.da_range, out.branches, out.folds, out.hopf, m.n_evaluations - n0,
                        out.seeds)
        self._memo[key] = out
        return out

    def _branches(self, de, dr, lo, hi) -> BranchSet:
        cont = Continuation(self.model, de, dr, self.box)
        traced = []  # (zs, ts, Ss, ends, basic)
        counts = {"basic": 0, "extracted": 0, "box": 0, "new": 0, "failed": 0, "new_basic": 0, "new_extracted": 0,
                  "new_box": 0}

        segs = []  # (a, d) of every traced branch's polyline, stacked

        def known(z):
            if not segs:
                return False
            a, d, L2 = segs[-1]
            u = np.clip(np.einsum("ij,ij->i", z - a, d) / L2, 0.0, 1.0)
            return float(np.min(np.einsum("ij,ij->i", a + u[:, None] * d - z, a + u[:, None] * d - z))) < SAME_BRANCH ** 2

        def stack():
            pts = [np.array(t[0]) for t in traced]
            a = np.concatenate([q[:-1] if len(q) > 1 else q for q in pts])
            d = np.concatenate([np.diff(q, axis=0) if len(q) > 1 else np.zeros((1, 6)) for q in pts])
            L2 = np.einsum("ij,ij->i", d, d)
            segs.append((a, d, np.where(L2 > 0, L2, 1.0)))

        def add(x, da, basic, kind):
            counts[kind] += 1
            z = np.append(np.asarray(x, float) / cont.w[:5], da)
            if known(z):
                return
            xs = cont.solve_at(x, da, iters=30 if kind != "box" else 8, known=known)
            if xs is None:
                counts["failed"] += 1
                return
            z = np.append(xs / cont.w[:5], da)
            if known(z):
                return
            counts["new"] += 1
            counts["new_" + kind] += 1
            zs, ts, Ss, ends = cont.branch_through(xs, da, (min(lo, 0.0) if basic else lo, max(hi, 0.0) if basic else hi))
            traced.append((zs, ts, Ss, ends, basic))
            stack()

        add(np.zeros(5), 0.0, True, "basic")
        for x, da in self._extracted_seeds(de, dr, lo, hi):
            add(x, da, False, "extracted")
        for x, da in self._box_seeds(lo, hi):
            add(x, da, False, "box")
        branches, folds, hopf = [], [], []
        for i, (zs, ts, Ss, ends, basic) in enumerate(traced):
            Z = np.array(zs)
            X = Z[:, :5] * cont.w[:5]
            eig = np.array([np.linalg.eigvals(S) for S in Ss])
            stable = eig.real.max(axis=1) < 0
            branches.append(Branch(Z[:, 5].copy(), X, eig, stable, basic, ends))
            tda = np.array([t[5] for t in ts])
            hv = np.array([cont.hopf_value(S)[0] for S in Ss])
            for k in range(1, len(zs)):
                if np.sign(tda[k]) != np.sign(tda[k - 1]) and tda[k] != 0 and tda[k - 1] != 0:
                    J = cont.jac(zs[k - 1])[0]
                    f = cont.locate_fold(zs, ts, k, J)
                    if f is not None:
                        folds.append(Fold(f[0], f[1], i, f[2], f[3], f[4], f[5], k))
                if np.isfinite(hv[k]) and np.isfinite(hv[k - 1]) and np.sign(hv[k]) != np.sign(hv[k - 1]):
                    J = cont.jac(zs[k - 1])[0]
                    h = cont.locate_hopf(zs, ts, k, J)
                    if h is not None:
                        hopf.append(HopfPoint(h[0], h[1], i, h[2], h[3], h[4], h[5], k))
        return BranchSet(de, dr, (lo, hi), tuple(branches), tuple(folds), tuple(hopf), 0, counts)

    def bifurcations(self, de: float, dr: float = 0.0, da_range=(0.0, math.radians(45.0)), **_ignored) -> Bifurcations:
        """Folds (and corners) and Hopf points of every branch in ``da_range`` (rad)."""
        b = self.branches(de, dr, da_range)
        return Bifurcations(b.folds, b.hopf)

    def solve(self, da: float, de: float, dr: float = 0.0, **_ignored) -> Solutions:
        """Every solution found at (da, de, dr) (rad): where the branches over [min(0, da), max(0, da)] (widened
        by 1 deg) cross da, each corrected there by Newton."""
        lo, hi = min(0.0, da) - math.radians(1.0), max(0.0, da) + math.radians(1.0)
        bs = self.branches(de, dr, (lo, hi))
        cont = Continuation(self.model, de, dr, self.box)
        xs, eigs, stab, br, basic = [], [], [], [], []
        with self.model.session():
            for i, b in enumerate(bs.branches):
                s = b.da - da
                for k in np.flatnonzero(np.sign(s[:-1]) != np.sign(s[1:])):
                    w = s[k] / (s[k] - s[k + 1])
                    x = cont.solve_at((1 - w) * b.x[k] + w * b.x[k + 1], da)
                    if x is None or any(np.max(np.abs((x - y) / cont.w[:5])) < 1e-6 for y in xs):
                        continue
                    S = cont.jac(np.append(x / cont.w[:5], da))[1]
                    ev = np.linalg.eigvals(S)
                    xs.append(x)
                    eigs.append(ev)
                    stab.append(bool(ev.real.max() < 0))
                    br.append(i)
                    basic.append(b.basic)
        return Solutions(float(da), float(de), float(dr), np.array(xs).reshape(-1, 5), np.array(eigs).reshape(-1, 5),
                         np.array(stab, bool), np.array(br, int), np.array(basic, bool))

    def basic_state(self, da: float, de: float, dr: float = 0.0, **_ignored) -> np.ndarray | None:
        """(p, q, r, dalpha, beta) on the basic branch at (da, de, dr) (rad), or None beyond its fold."""
        s = self.solve(da, de, dr)
        return s.x[s.basic][0] if s.basic.any() else None

    @staticmethod
    def supports(capability: str) -> bool:
        """None of the predictor interface's optional capabilities (critical boundary, Phillips' rates,
        certificate, Eq. (17) Jacobian) is provided by the full model."""
        return False

    def critical_controls(self, de: float, dr: float = 0.0, da_range=(-math.radians(45.0), math.radians(45.0)),
                          **_ignored) -> list[CriticalControls]:
        """One :class:`CriticalControls` per side of ``da_range`` (rad) that holds aileron of that sign."""
        lo, hi = (float(v) for v in da_range)
        out = []
        for side, rng in ((+1, (0.0, hi)), (-1, (lo, 0.0))):
            if rng[1] - rng[0] <= 0:
                continue
            out.append(self._critical_side(side, float(de), float(dr), rng))
        return out

    def _critical_side(self, side, de, dr, rng) -> CriticalControls:
        bs = self.branches(de, dr, rng)
        nan = math.nan
        ib = next((i for i, b in enumerate(bs.branches) if b.basic), None)
        if ib is None:
            return CriticalControls(side, de, dr, nan, "", nan, nan, "", np.zeros(0), nan)
        b = bs.branches[ib]
        k0 = int(np.argmin(np.abs(b.da)))  # the point at da = 0 (the basic seed)
        step = 1 if side * (b.da[min(k0 + 1, len(b.da) - 1)] - b.da[k0]) > 0 or k0 == 0 else -1
        if k0 + step < 0 or k0 + step >= len(b.da) or side * (b.da[k0 + step] - b.da[k0]) <= 0:
            step = -step
        order = range(k0 + step, len(b.da) if step > 0 else -1, step)

        def first(events):  # the event met first walking from k0 in the direction of step
            ev = [e for e in events if e.branch == ib]
            ev = [e for e in ev if (e.index > k0 if step > 0 else e.index <= k0)]
            return min(ev, key=lambda e: step * e.index, default=None)

        fold = first(bs.folds)
        hopf = first(bs.hopf)
        k_unstable = next((k for k in order if not b.stable[k]), None)
        da_fold = fold.da if fold else nan
        # loss of stability: at the fold or Hopf point between the last stable and the first unstable point
        loss, loss_kind, x_loss = nan, "", np.zeros(0)
        if k_unstable is not None:
            kk = k_unstable if step > 0 else k_unstable + 1
            cands = [e for e in (fold, hopf) if e is not None and e.index == kk]
            if cands:
                e = cands[0]
                loss, x_loss = e.da, e.x
                loss_kind = e.kind if isinstance(e, Fold) else f"hopf-{e.kind}"
            else:
                loss, loss_kind, x_loss = b.da[k_unstable], "unstable", b.x[k_unstable]
        if fold is not None and (not math.isfinite(loss) or side * fold.da <= side * loss + 1e-12):
            crit, kind, xc = fold.da, fold.kind, fold.x
        else:
            crit, kind, xc = loss, loss_kind, x_loss
        # the first other stable state: stable points off the basic branch, or on it beyond its fold
        other = []
        for i, br in enumerate(bs.branches):
            lo_s, hi_s = sorted((0.0, side * max(abs(rng[0]), abs(rng[1]))))
            mask = br.stable & (br.da >= lo_s) & (br.da <= hi_s)
            if i == ib:
                if fold is None:
                    continue
                past = np.zeros(len(mask), bool)
                if step > 0:
                    past[fold.index:] = True
                else:
                    past[:fold.index] = True
                mask &= past
            if mask.any():
                other.append(np.min(side * br.da[mask]))
        da_other = side * min(other) if other else nan
        return CriticalControls(side, de, dr, da_fold, fold.kind if fold else "", loss, crit, kind, xc, da_other)
