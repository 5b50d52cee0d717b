"""The PSS predictor of a JSBSim aircraft's full model: every branch, its folds and Hopf points, critical controls.

:class:`FullModelPredictor` is a :class:`pss.core.interface.Predictor` (radians, rad/s): ``solve`` returns
a :class:`pss.core.polynomial.solutions.Solutions`, ``branches``/``bifurcations`` a :class:`FullBranchSet` whose
:class:`Curve` cuts every traced branch into segments at its folds and corners, so that
:mod:`pss.core.labels` numbers them as every other predictor's (I the basic branch, II the one it folds
into, ...), ``critical_controls`` one :class:`CriticalControls` mapping per side with the keys of
:func:`pss.core.polynomial.critical.critical_controls`; the polynomial capabilities raise
:class:`pss.core.errors.NotSupported`. :meth:`FullModelPredictor.trace` is the continuation's own
:class:`~pss.jsbsim_bridge.full_model_branches.BranchSet`. The public way in is
``pss.predictor(ap, model="full")`` (:mod:`pss.predictors`).

So that no branch is missed, branches are traced (:class:`~pss.jsbsim_bridge.full_model_branches.Continuation`)
from three kinds of seed, each first corrected onto the full model at its aileron and skipped when it
lies on a branch already traced:

1. the basic state: the solution at da = 0 reached by Newton from the trim;
2. every solution of the extracted (Appendix-B) airplane file over the range (points of each of its
   branches, :func:`pss.core.appendix_b.predictor.branches`), when the predictor knows that file;
3. a multi-start over the box of states (:class:`~pss.jsbsim_bridge.full_model_branches.Box`): roll
   rates across it, alpha and sideslip at a few levels, q and r from the kinematics of a steady roll
   (r = p tan alpha, q = p beta), at the middle and the end of the aileron range.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from ..core.appendix_b import predictor as appendix_b
from ..core.polynomial import solutions as core_solutions
from ..core.capabilities import RefusesPolynomialCapabilities
from ..core.errors import NotSupported
from ..core.labels import label_points
from ..core.model.stability import DEFAULT_ATTRACTOR_GROWTH, classify
from .full_model import FullModel, construction_checks
from .full_model_branches import Box, Branch, BranchSet, Continuation, Fold, HopfPoint

#: A corrected seed within this scaled distance of a traced branch's polyline lies on that branch
#: (the chord of a step of at most 0.05 departs from the curve by ds^2 kappa / 8, below 1e-3 here).
SAME_BRANCH = 1e-2
#: Multi-start grid (fractions of the box): roll rates, alpha levels, sideslip levels.
MULTISTART = {"p": (-0.7, -0.45, -0.2, 0.2, 0.45, 0.7), "dalpha": (0.0, 0.15, 0.4), "beta": (-0.3, 0.0, 0.3),
              "da": (0.5, 1.0)}
#: :meth:`FullModelPredictor.solve` and :meth:`FullModelPredictor.labels` read the branches traced over
#: |da| <= SOLVE_DA (rad; widened to the aileron asked for in steps of SOLVE_STEP), one trace per (de, dr): every solve at that
#: elevator reuses it, and a segment has one number (and one numeral) whatever aileron is solved for.
SOLVE_DA = math.radians(45.0)
SOLVE_STEP = math.radians(5.0)
#: :class:`CriticalControls`: how far past the end of a basic branch's trace (rad) Newton looks for the
#: basic state before the end counts as the end of the basic state (0.01 deg: 100 times the continuation's
#: smallest step in da near there, far below any aileron resolution the native search uses).
END_PROBE = math.radians(0.01)
#: :meth:`FullModelPredictor.shared`: one predictor per imported airplane and process.
_SHARED: dict = {}


@dataclass
class Solutions(core_solutions.Solutions):
    """Every solution found at one control setting: a :class:`pss.core.polynomial.solutions.Solutions` (arrays p, q,
    r, beta, dalpha, eig, stable, attractor, max_real_eig, near_q0, basic, segment; ``degree`` is 0, the
    full model has no polynomial degree) with ``branch``, the traced branch each lies on, and ``x``."""

    branch: np.ndarray = field(default_factory=lambda: np.zeros(0, int))

    @property
    def x(self) -> np.ndarray:
        """(n, 5) states (p, q, r, dalpha, beta), rad/s and rad."""
        return np.column_stack([self.p, self.q, self.r, self.dalpha, self.beta]).reshape(-1, 5)

    def to_frame(self):
        import pandas as pd

        return pd.DataFrame({"branch": self.branch, "basic": self.basic, "p": self.p, "q": self.q,
                             "r": self.r, "dalpha_deg": np.degrees(self.dalpha),
                             "beta_deg": np.degrees(self.beta), "stable": self.stable,
                             "max_real_eig": self.max_real_eig})


@dataclass(frozen=True)
class Curve:
    """The traced branches cut into segments at their turning points, as :mod:`pss.core.labels` reads a curve.

    Attributes
    ----------
    basic_segment : the segment holding the basic state at da = 0 (None without a basic branch).
    segments : (branch, start, stop) per segment: the slice of that traced branch's points it holds
        (a turning point's neighbours lie on the two segments it joins).
    links : (da rad, segment_a, segment_b) of every fold and corner, in the order of the traced folds.
    """

    basic_segment: int | None
    segments: tuple
    links: tuple

    @property
    def fold_links(self) -> list:
        """(da, segment_a, segment_b) of every fold and corner joining two segments (rad)."""
        return list(self.links)

    def segment_of(self, branch: int, index: int) -> int:
        """The segment of point ``index`` of traced branch ``branch`` (-1 if none)."""
        for s, (b, a, z) in enumerate(self.segments):
            if b == branch and a <= index < z:
                return s
        return -1


def curve_of(bs: BranchSet) -> Curve:
    """The segments of a traced branch set: each branch cut at its folds and corners (where da turns)."""
    segments, links, first = [], [], {}
    basic = None
    for i, b in enumerate(bs.branches):
        cuts = sorted({f.index for f in bs.folds if f.branch == i})
        bounds = [0] + cuts + [len(b.da)]
        first[i] = len(segments)
        for a, z in zip(bounds[:-1], bounds[1:]):
            segments.append((i, a, z))
        if b.basic and basic is None and len(b.da):
            k0 = int(np.argmin(np.abs(b.da)))  # the basic seed at da = 0, as the critical controls find it
            basic = first[i] + int(np.searchsorted(cuts, k0, side="right"))
    for f in bs.folds:
        cuts = sorted({g.index for g in bs.folds if g.branch == f.branch})
        j = first[f.branch] + cuts.index(f.index)
        links.append((float(f.da), j, j + 1))
    return Curve(basic, tuple(segments), tuple(links))


@dataclass(frozen=True)
class FullBranchSet:
    """Every branch in an aileron range with the fields of :class:`pss.core.polynomial.branches.BranchSet` (rad, rad/s).

    Attributes
    ----------
    curve : :class:`Curve` (``basic_segment``, ``fold_links``).
    da_range : (low, high) rad.
    labels : segment -> numeral (:func:`pss.core.labels.label_points`).
    points : columns segment, branch, da, p, q, r, beta, dalpha, stable, attractor, max_real_eig of the
        traced points inside the range.
    folds : arrays p, da, q, r, beta, dalpha, seg_a, seg_b, min_abs_eig (1/s, the smallest |eigenvalue| of
        the stability matrix there: a fold has a zero eigenvalue of the 5 x 5 Jacobian, not necessarily of
        the stability matrix with the alpha-dot terms), near_q0 (always False), kind ("fold", "corner").
    hopf : arrays p, da, segment, omega, q, r, beta, dalpha, kind ("smooth", "kink").
    traced : the continuation's own :class:`~pss.jsbsim_bridge.full_model_branches.BranchSet`.
    """

    curve: Curve
    da_range: tuple
    labels: dict
    points: dict
    folds: dict
    hopf: dict
    traced: BranchSet


@dataclass(frozen=True)
class CriticalControls(Mapping):
    """Critical aileron of one side (rad): where the basic branch ends or loses stability.

    A mapping with the keys of :func:`pss.core.polynomial.critical.critical_controls` (``side``, ``de``, ``dr``,
    ``degree``, ``autorotation``, ``n_solutions_at_zero``, ``other_attractor_at_zero``,
    ``basic_fold_da``, ``basic_fold_p``, ``first_other_stable_da``, ``first_other_stable_p``,
    ``first_other_stable_branch``, and Appendix B's ``basic_end``: "fold", "corner" or "") plus ``critical_da``, ``critical_kind``, ``critical_p`` and
    ``loss_of_stability_da``; the attributes below are the same numbers by their own names.

    Attributes
    ----------
    side : +1 (da > 0) or -1.
    da_fold : first turning point of the basic branch from da = 0 (NaN if none in the range), and
        ``fold_kind`` ("fold", "corner" or "").
    da_loss_of_stability : first point of the basic branch from da = 0 where it is no longer stable
        (a fold or a Hopf point; NaN if it stays stable).
    da_critical : the first of the two (the predicted onset), with ``critical_kind`` ("fold", "corner",
        "hopf-smooth", "hopf-kink", "unstable") and the state ``x_critical`` (5,) there.
    da_end : where the basic branch's trace stopped inside the range without a fold (its corrector found
        no point, and no kink of the equations was there to cross), NaN where it reached the range's end
        or the box: ``end_kind`` "discontinuity" where the equations themselves jump there (a step of a
        table or a switch, such as the f16's leading-edge flap at alpha 15 deg: no steady state of the
        near side goes on, and nothing in the equations says where the aircraft goes; no prediction),
        "stops" when a patient damped Newton from the last point finds no basic state :data:`END_PROBE`
        further on either (no prediction), "lost" when it finds one (the continuation failed; no
        prediction).
    da_other_stable : the smallest |da| on this side with a stable state off the basic branch (NaN if none),
        with its roll rate ``p_other_stable`` (rad/s) and branch numeral ``branch_other_stable``.
    n_at_zero : solutions found at da = 0, of which ``stable_other_at_zero`` are stable off the basic branch.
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
    p_other_stable: float = math.nan
    branch_other_stable: str = ""
    n_at_zero: int = 0
    stable_other_at_zero: int = 0
    p_fold: float = math.nan
    da_end: float = math.nan
    end_kind: str = ""

    @property
    def p_critical(self) -> float:
        return float(self.x_critical[0]) if len(self.x_critical) else math.nan

    def _row(self) -> dict:
        return dict(side=self.side, de=self.de, dr=self.dr, degree=0, autorotation=self.n_at_zero > 1,
                    n_solutions_at_zero=self.n_at_zero, other_attractor_at_zero=self.stable_other_at_zero > 0,
                    basic_fold_da=self.da_fold, basic_fold_p=self.p_fold, basic_end=self.fold_kind,
                    first_other_stable_da=self.da_other_stable, first_other_stable_p=self.p_other_stable,
                    first_other_stable_branch=self.branch_other_stable, critical_da=self.da_critical,
                    critical_kind=self.critical_kind, critical_p=self.p_critical,
                    loss_of_stability_da=self.da_loss_of_stability, basic_trace_end_da=self.da_end,
                    basic_trace_end=self.end_kind, **self._hopf_row())

    def _hopf_row(self) -> dict:
        """The keys of :data:`pss.core.cycles.families.HOPF_KEYS`: the Hopf point where the basic branch loses
        stability (its critical control when ``critical_kind`` is "hopf-smooth" or "hopf-kink"), with
        neither its Lyapunov coefficient nor its cycles computed (the full model has no periodic orbits
        yet): ``hopf_kind`` and ``cycle_kind`` "not computed" there, "none" without a Hopf point."""
        if self.critical_kind.startswith("hopf"):
            return dict(hopf_da=self.da_critical, hopf_p=self.p_critical, hopf_l1=math.nan,
                        hopf_kind="not computed", cycle_da=math.nan, cycle_kind="not computed")
        return dict(hopf_da=math.nan, hopf_p=math.nan, hopf_l1=math.nan, hopf_kind="none",
                    cycle_da=math.nan, cycle_kind="none")

    def __getitem__(self, key):
        return self._row()[key]

    def __iter__(self):
        return iter(self._row())

    def __len__(self) -> int:
        return len(self._row())

    def to_dict(self) -> dict:
        return dict(side=self.side, de_deg=math.degrees(self.de), dr_deg=math.degrees(self.dr),
                    da_fold_deg=math.degrees(self.da_fold), fold_kind=self.fold_kind,
                    da_loss_of_stability_deg=math.degrees(self.da_loss_of_stability),
                    da_critical_deg=math.degrees(self.da_critical), critical_kind=self.critical_kind,
                    p_critical=self.p_critical, da_other_stable_deg=math.degrees(self.da_other_stable),
                    da_end_deg=math.degrees(self.da_end), end_kind=self.end_kind)

    def to_frame(self):
        import pandas as pd

        return pd.DataFrame([self.to_dict()])


class FullModelPredictor(RefusesPolynomialCapabilities):
    """PSS predictor of a JSBSim aircraft from JSBSim's own forces and moments (see the module docstring).

    A :class:`pss.core.interface.Predictor`: ``solve`` returns a :class:`Solutions` (a
    :class:`pss.core.polynomial.solutions.Solutions`), ``branches``/``bifurcations`` a :class:`FullBranchSet`,
    ``critical_controls`` one :class:`CriticalControls` mapping per side; :meth:`trace` is the
    continuation's own branch set. ``degree`` and ``growth`` are accepted and ignored (no polynomial;
    stability is every eigenvalue with a negative real part, ``attractor`` uses the core's growth rule on
    the same eigenvalues). The optional capabilities raise :class:`pss.core.errors.NotSupported`.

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
        self._sets: dict = {}
        #: the construction's checks: trim residual, Jacobian at trim beside the extracted derivatives
        #: (None for another evaluator, e.g. the error budget's IngredientModel)
        self.checks = construction_checks(model, extracted) if isinstance(model, FullModel) else None

    @classmethod
    def from_airplane(cls, ap, **kw) -> "FullModelPredictor":
        """The predictor of an imported airplane file (its JSBSim model, seeded by the file itself)."""
        return cls(FullModel.from_airplane(ap), extracted=ap, **kw)

    @classmethod
    def shared(cls, ap) -> "FullModelPredictor":
        """This process's one predictor of an imported airplane file (:meth:`from_airplane`, default options),
        kept per airplane provenance and file: loading and trimming JSBSim, and every branch trace, happen
        once per process however many callers (the jump rule's references of every run) ask."""
        key = (getattr(ap, "provenance", ""), getattr(ap, "source", ""), repr(ap))
        hit = _SHARED.get(key)
        if hit is None:
            if len(_SHARED) >= 8:
                _SHARED.pop(next(iter(_SHARED))).model.close()
            hit = _SHARED[key] = cls.from_airplane(ap)
        return hit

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

    kind = "full_model"

    def __repr__(self) -> str:
        return f"FullModelPredictor({self.model.adapter.aircraft!r}, {self.model.altitude_ft:g} ft, M {self.model.mach:g})"

    @property
    def airplane(self):
        """The extracted airplane file (None when built without one)."""
        return self.extracted

    @property
    def trim_linear(self):
        """The extracted file's trim linearisation (None without a file)."""
        return self.extracted.linearised() if self.extracted is not None else None

    # --- branches ------------------------------------------------------------------------------
    def trace(self, de: float, dr: float = 0.0, da_range: tuple[float, float] = (0.0, math.radians(45.0))) -> BranchSet:
        """Every branch found for aileron in ``da_range`` (rad) at (de, dr) (rad), with verified folds and Hopf
        points: the continuation's own result (memoised per (de, dr, range))."""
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
        traced = []  # (zs, ts, Ss, ends, basic, Js)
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
            zs, ts, Ss, ends, Js = cont.branch_through(xs, da, (min(lo, 0.0) if basic else lo,
                                                                max(hi, 0.0) if basic else hi))
            traced.append((zs, ts, Ss, ends, basic, Js))
            stack()

        add(np.zeros(5), 0.0, True, "basic")
        for x, da in self._extracted_seeds(de, dr, lo, hi):
            add(x, da, False, "extracted")
        for x, da in self._box_seeds(lo, hi):
            add(x, da, False, "box")
        branches, folds, hopf = [], [], []
        for i, (zs, ts, Ss, ends, basic, Js) in enumerate(traced):
            Z = np.array(zs)
            X = Z[:, :5] * cont.w[:5]
            eig = np.linalg.eigvals(np.array(Ss))
            stable = eig.real.max(axis=1) < 0
            branches.append(Branch(Z[:, 5].copy(), X, eig, stable, basic, ends))
            tda = np.array([t[5] for t in ts])
            hv = np.array([cont.hopf_value(S, ev)[0] for S, ev in zip(Ss, eig)])
            for k in range(1, len(zs)):
                # the located points start from the Jacobian and stability matrix of point k - 1
                if np.sign(tda[k]) != np.sign(tda[k - 1]) and tda[k] != 0 and tda[k - 1] != 0:
                    f = cont.locate_fold(zs, ts, k, Js[k - 1])
                    if f is not None:
                        folds.append(Fold(f[0], f[1], i, f[2], f[3], f[4], f[5], k))
                if np.isfinite(hv[k]) and np.isfinite(hv[k - 1]) and np.sign(hv[k]) != np.sign(hv[k - 1]):
                    h = cont.locate_hopf(zs, ts, k, Js[k - 1], Ss[k - 1])
                    if h is not None:
                        hopf.append(HopfPoint(h[0], h[1], i, h[2], h[3], h[4], h[5], k))
        return BranchSet(de, dr, (lo, hi), tuple(branches), tuple(folds), tuple(hopf), 0, counts)

    def branches(self, de: float, dr: float = 0.0, da_range: tuple[float, float] = (0.0, math.radians(45.0)), *,
                 degree: int = 5, points_per_branch: int = 200, growth: float = DEFAULT_ATTRACTOR_GROWTH) -> FullBranchSet:
        """Every branch for aileron in ``da_range`` (rad) at (de, dr) (rad): the traced points (all of them:
        ``points_per_branch`` is ignored), stability, folds and Hopf points, segments numbered as every
        predictor's (:class:`FullBranchSet`)."""
        lo, hi = (float(v) for v in da_range)
        key = (float(de), float(dr), lo, hi, float(growth))
        if key not in self._sets:
            self._sets[key] = self._branch_set(self.trace(de, dr, (lo, hi)), float(de), float(dr), growth)
        return self._sets[key]

    def _branch_set(self, bs: BranchSet, de, dr, growth) -> FullBranchSet:
        lo, hi = bs.da_range
        curve = curve_of(bs)
        cols = {k: [] for k in ("segment", "branch", "da", "x", "eig")}
        for s, (i, a, z) in enumerate(curve.segments):
            b = bs.branches[i]
            # a segment holds its end points (a turning point's neighbours lie on both segments it joins)
            idx = np.arange(max(a - 1, 0) if a else 0, z)
            idx = idx[(b.da[idx] >= lo) & (b.da[idx] <= hi)]
            cols["segment"].append(np.full(len(idx), s))
            cols["branch"].append(np.full(len(idx), i))
            cols["da"].append(b.da[idx])
            cols["x"].append(b.x[idx])
            cols["eig"].append(b.eig[idx])
        cat = {k: (np.concatenate(v) if v else np.zeros(0)) for k, v in cols.items()}
        X = cat["x"].reshape(-1, 5)
        eig = cat["eig"].reshape(-1, 5)
        stable, attractor, max_re = classify(eig, growth) if len(eig) else (np.zeros(0, bool),) * 2 + (np.zeros(0),)
        pts = dict(segment=cat["segment"].astype(int), branch=cat["branch"].astype(int), da=cat["da"],
                   p=X[:, 0], q=X[:, 1], r=X[:, 2], dalpha=X[:, 3], beta=X[:, 4], stable=np.asarray(stable, bool),
                   attractor=np.asarray(attractor, bool), max_real_eig=np.asarray(max_re, float))
        labels = label_points(curve, pts["segment"], pts["p"], (lo, hi))
        fsel = [(f, curve.links[n]) for n, f in enumerate(bs.folds) if lo <= f.da <= hi]
        min_eig = []
        with self.model.session():
            for f, _ in fsel:
                S = Continuation(self.model, de, dr, self.box).jac(np.append(f.x / self._w(de, dr), f.da))[1]
                min_eig.append(float(np.abs(np.linalg.eigvals(S)).min()))
        FX = np.array([f.x for f, _ in fsel]).reshape(-1, 5)
        folds = dict(p=FX[:, 0], da=np.array([f.da for f, _ in fsel]), q=FX[:, 1], r=FX[:, 2], beta=FX[:, 4],
                     dalpha=FX[:, 3], seg_a=np.array([ln[1] for _, ln in fsel], int),
                     seg_b=np.array([ln[2] for _, ln in fsel], int), min_abs_eig=np.array(min_eig),
                     near_q0=np.zeros(len(fsel), bool), kind=np.array([f.kind for f, _ in fsel], dtype=object))
        hsel = [h for h in bs.hopf if lo <= h.da <= hi]
        HX = np.array([h.x for h in hsel]).reshape(-1, 5)
        hopf = dict(p=HX[:, 0], da=np.array([h.da for h in hsel]),
                    segment=np.array([curve.segment_of(h.branch, max(h.index - 1, 0)) for h in hsel], int),
                    omega=np.array([h.omega for h in hsel]), q=HX[:, 1], r=HX[:, 2], beta=HX[:, 4], dalpha=HX[:, 3],
                    kind=np.array([h.kind for h in hsel], dtype=object))
        return FullBranchSet(curve, (lo, hi), labels, pts, folds, hopf, bs)

    def _w(self, de, dr) -> np.ndarray:
        """The continuation's rate scaling of the five states (the same for every (de, dr))."""
        return Continuation(self.model, de, dr, self.box).w[:5]

    def bifurcations(self, de: float, dr: float = 0.0, da_range=(0.0, math.radians(45.0)), *,
                     degree: int = 5) -> FullBranchSet:
        """Folds (and corners) and Hopf points of every branch in ``da_range`` (rad): :meth:`branches`
        (``.folds``, ``.hopf``, ``.labels``)."""
        return self.branches(de, dr, da_range)

    def bifurcations_many(self, des, dr: float, da_range: tuple[float, float], *, degree: int = 5) -> list:
        """:meth:`bifurcations` for each elevator value (rad), in order."""
        return [self.bifurcations(de, dr, da_range) for de in des]

    def _solve_range(self, da: float) -> tuple[float, float]:
        # beyond SOLVE_DA the range grows in whole steps of SOLVE_STEP, so that the solves at nearby ailerons
        # (an onset search's) share one memoised trace instead of tracing the branches again at each
        m = max(SOLVE_DA, SOLVE_STEP * math.ceil((abs(float(da)) + math.radians(1.0)) / SOLVE_STEP))
        return (-m, m)

    def solve(self, da: float, de: float, dr: float = 0.0, *, degree: int = 5,
              growth: float = DEFAULT_ATTRACTOR_GROWTH, jacobian_kind: str = "exact") -> Solutions:
        """Every solution found at (da, de, dr) (rad): where the branches over |da| <= :data:`SOLVE_DA`
        (widened to this da) cross da, each corrected there by Newton, with the eigenvalues of its stability
        matrix (alpha-dot terms included); ``segment`` numbers as :meth:`labels`."""
        if jacobian_kind != "exact":
            raise NotSupported(f"{self!r}: option 'jacobian' {jacobian_kind!r} is available only for linear "
                               "aerodynamics (the full model has its own Jacobian)")
        fb = self.branches(de, dr, self._solve_range(da), growth=growth)
        return self._crossings(fb, float(da), float(de), float(dr), growth)

    def _crossings(self, fb: FullBranchSet, da, de, dr, growth) -> Solutions:
        bs, curve = fb.traced, fb.curve
        cont = Continuation(self.model, de, dr, self.box)
        xs, eigs, seg, br, basic = [], [], [], [], []
        with self.model.session():
            for i, b in enumerate(bs.branches):
                s = b.da - da
                # one crossing per sign change; a point exactly at da counts once (with the point after it)
                hits = np.flatnonzero(((s[:-1] <= 0) & (s[1:] > 0)) | ((s[:-1] > 0) & (s[1:] <= 0)))
                for k in hits:
                    w = s[k] / (s[k] - s[k + 1])
                    x = cont.solve_at((1 - w) * b.x[k] + w * b.x[k + 1], da)
                    if x is None or any(np.max(np.abs((x - y) / cont.w[:5])) < 1e-6 for y in xs):
                        continue
                    S = cont.jac(np.append(x / cont.w[:5], da))[1]
                    xs.append(x)
                    eigs.append(np.linalg.eigvals(S))
                    seg.append(curve.segment_of(i, int(k) + (1 if w > 0.5 else 0)))
                    br.append(i)
                    basic.append(b.basic and seg[-1] == curve.basic_segment)
        X = np.array(xs).reshape(-1, 5)
        E = np.array(eigs).reshape(-1, 5)
        stable, attractor, max_re = classify(E, growth) if len(E) else (np.zeros(0, bool),) * 2 + (np.zeros(0),)
        n = len(X)
        return Solutions(da, de, dr, 0, X[:, 0], X[:, 1], X[:, 2], X[:, 4], X[:, 3], E, np.asarray(stable, bool),
                         np.asarray(attractor, bool), np.asarray(max_re, float), np.zeros(n, bool),
                         np.array(basic, bool), np.array(seg, int), [], np.array(br, int))

    def basic_state(self, da: float, de: float, dr: float = 0.0, *, degree: int = 5) -> np.ndarray | None:
        """(p, q, r, dalpha, beta) on the basic branch at (da, de, dr) (rad), or None beyond its fold."""
        s = self.solve(da, de, dr)
        return s.x[s.basic][0] if s.basic.any() else None

    def grid(self, da, de, dr: float = 0.0, *, degree: int = 5, growth: float = DEFAULT_ATTRACTOR_GROWTH) -> dict:
        """Every solution on the grid da x de (rad): flat arrays i_da, i_de, da, de, p, q, r, beta, dalpha,
        stable, attractor, basic (:meth:`solve` at each point)."""
        da = np.atleast_1d(np.asarray(da, float))
        de = np.atleast_1d(np.asarray(de, float))
        keys = ("i_da", "i_de", "da", "de", "p", "q", "r", "beta", "dalpha", "stable", "attractor", "basic")
        cols = {k: [] for k in keys}
        for j, e in enumerate(de):
            for i, a in enumerate(da):
                s = self.solve(float(a), float(e), dr, growth=growth)
                n = len(s.p)
                for k, v in (("i_da", np.full(n, i)), ("i_de", np.full(n, j)), ("da", np.full(n, a)),
                             ("de", np.full(n, e)), ("p", s.p), ("q", s.q), ("r", s.r), ("beta", s.beta),
                             ("dalpha", s.dalpha), ("stable", s.stable), ("attractor", s.attractor),
                             ("basic", s.basic)):
                    cols[k].append(v)
        out = {k: np.concatenate(v) if v else np.zeros(0) for k, v in cols.items()}
        for k in ("i_da", "i_de"):
            out[k] = out[k].astype(int)
        for k in ("stable", "attractor", "basic"):
            out[k] = out[k].astype(bool)
        return out

    def labels(self, de: float, dr: float = 0.0, *, degree: int = 5) -> dict:
        """Segment -> numeral of the branches :meth:`solve` reports segments on (|da| <= :data:`SOLVE_DA`)."""
        return self.branches(de, dr, self._solve_range(0.0)).labels

    @staticmethod
    def naming_degrees(degree: int) -> tuple[int, ...]:
        """Only the degree asked for: the full model has no polynomial whose degree would add branches."""
        return (degree,)

    def _refuse(self, what: str) -> NotSupported:
        return NotSupported(f"{self!r}: {what} needs the polynomial structure of linear aerodynamics "
                            "(Eqs. 11, 15-16); the full model has none")

    def cycles(self, de: float, dr: float, da_range, *, degree: int = 5):
        """Not provided yet: the periodic orbits of the full model are not computed (raises
        :class:`~pss.core.errors.NotSupported`; the jump rule's references then hold steady states only)."""
        raise NotSupported(f"{self!r}: periodic orbits of the full model are not computed "
                           "(pss.cycles works on the imported file)")

    def stable_cycles(self, da: float, de: float, dr: float = 0.0, *, degree: int = 5) -> list:
        """Not provided yet (see :meth:`cycles`)."""
        return self.cycles(de, dr, (da, da), degree=degree)

    def critical_controls(self, de: float, dr: float = 0.0, da_range=(-math.radians(45.0), math.radians(45.0)), *,
                          degree: int = 5, growth: float = DEFAULT_ATTRACTOR_GROWTH,
                          use_attractors: bool = True) -> list[CriticalControls]:
        """One :class:`CriticalControls` per side of ``da_range`` (rad) that holds aileron of that sign (a
        mapping with the keys of :func:`pss.core.polynomial.critical.critical_controls`). The first other stable state
        is a stable one (every eigenvalue with negative real part) whatever ``use_attractors`` says."""
        lo, hi = (float(v) for v in da_range)
        out = []
        for side, rng in ((+1, (0.0, hi)), (-1, (lo, 0.0))):
            if rng[1] - rng[0] <= 0:
                continue
            out.append(self._critical_side(side, float(de), float(dr), rng))
        return out

    def _critical_side(self, side, de, dr, rng) -> CriticalControls:
        bs = self.trace(de, dr, rng)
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
        # where the trace stopped inside the range without a fold: the basic state ends there, or was lost
        da_end, end_kind = nan, ""
        k_end = len(b.da) - 1 if step > 0 else 0
        if fold is None and b.ends[1 if step > 0 else 0] in ("newton", "steps", "discontinuity") \
                and side * b.da[k_end] < max(abs(rng[0]), abs(rng[1])) - END_PROBE:
            da_end = float(b.da[k_end])
            cont = Continuation(self.model, de, dr, self.box)
            with self.model.session():
                beyond = cont.solve_at(b.x[k_end], da_end + side * END_PROBE, iters=200, patient=True)
            end_kind = "lost" if beyond is not None else \
                "discontinuity" if b.ends[1 if step > 0 else 0] == "discontinuity" else "stops"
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
                j = np.flatnonzero(mask)[np.argmin(side * br.da[mask])]
                other.append((float(side * br.da[j]), i, int(j)))
        fb = self.branches(de, dr, rng)
        da_other, p_other, name_other = nan, nan, ""
        if other:
            m, i, j = min(other)
            da_other, p_other = side * m, float(bs.branches[i].x[j, 0])
            name_other = fb.labels.get(fb.curve.segment_of(i, j), "")
        zero = self._crossings(fb, 0.0, de, dr, DEFAULT_ATTRACTOR_GROWTH)
        return CriticalControls(side, de, dr, da_fold, fold.kind if fold else "", loss, crit, kind, xc, da_other,
                                p_other, name_other, len(zero.p), int(np.sum(zero.stable & ~zero.basic)),
                                float(fold.x[0]) if fold else nan, da_end, end_kind)
