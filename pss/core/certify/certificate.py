"""A no-jump certificate over a box of controls, proved in ball arithmetic (the paper's design use).

Statement certified, for a box B of (da, de, dr) (rad) and the rolling polynomial F of degree 5
(Eq. 16) or 9 (Eq. 15):

- level ``"basic"``: at every point of B the basic branch exists (the branch through the solution of
  smallest |p| at da = 0, the project's definition), it has no fold anywhere between da = 0 and the
  point, and it is an attractor by the project's rule (stable, or unstable only through complex
  pairs growing slower than ``growth``). So it cannot disappear under the pilot.
- level ``"unique"``: in addition it is the only real PSS solution at every point of B (at degree 9,
  the roots the predictor flags ``near_q0`` -- the paper's extra, divergent solutions next to a root
  of Q -- are ignored, as :func:`pss.core.predictor.critical_controls` does), so there is nothing
  to jump to.

Method (every step a proof in arb balls; see certify_poly, certify_stability):

1. Root bound. The Fujiwara bound on ball coefficients over the whole box gives R with every root p
   of every F(., u) in |p| < R. Outside, F has the sign of its leading term.
2. Pieces. The control box is split (branch and bound) into pieces U. For each piece the p-axis
   [-R, R] is cut into intervals, each *excluded* (F has a fixed sign on P x U), *monotone*
   (dF/dp has a fixed sign: a simple root at most, so no fold) or open. A run of non-excluded
   intervals between two excluded ones is a *cluster*; if all its intervals are monotone the same
   way, the signs of F at its two ends say whether it holds exactly one root for every u in U or
   none. The basic branch's cluster is the one-root cluster that continues the parent piece's.
3. Gluing. Neighbouring pieces (closed boxes that touch) must have overlapping basic clusters with
   the same crossing direction; then the roots agree on the shared faces and form one continuous
   branch over the box, with dF/dp != 0 on it (no fold). On the face da = 0 no other root is as
   close to p = 0, so that branch is the basic one.
4. Attractor. On each basic cluster interval x piece (pieces meeting B only) the states (Eq. 10),
   the exact Jacobian and its characteristic polynomial are enclosed and the Lienard-Chipart tests
   are certified (:mod:`pss.core.certify.stability_balls`).
5. Unique. Every other cluster of a piece holds no root.

The aileron range is extended to include 0 because the basic branch is defined from da = 0; the
statements above are claimed for B. A refutation is a point of B where :func:`predictor.solve`
(floating point) shows the failure: the basic branch missing, not an attractor, or more than one
solution. "undecided" means the budget ran out, with the pieces left open.

The coefficient arrays of :mod:`pss.core.model.pss_equations` (binary64) are taken as exact; everything
computed from them is enclosed. Linear aerodynamics only: for Appendix B airplanes the rolling
equation is not a polynomial in p with coefficients polynomial in the controls, so this method
does not apply (:class:`NotCertifiable`).
"""

from __future__ import annotations

import itertools
import math
from collections import deque
from dataclasses import dataclass, field

import numpy as np
from flint import arb, arb_poly

from ..model.airplane import Airplane
from .polynomial_balls import BoxPolynomial, ball, end_signs, fujiwara_bound, sign_of
from .stability_balls import StabilityBalls
from ..polynomial.curve import NEAR_Q0_TOL
from ..polynomial.solutions import basic_state, solve
from ..model.stability import DEFAULT_ATTRACTOR_GROWTH
from ..errors import ArgumentError, NotSupported
from ..model.pss_equations import polynomials

LEVELS = ("basic", "unique")


class NotCertifiable(NotSupported, ValueError):
    """The certificate's method does not apply to this airplane (alpha-dependent derivatives)."""


@dataclass
class Piece:
    """One control box of the proof (rad), and what was proved on it."""

    box: tuple  # ((da_lo, da_hi), (de_lo, de_hi), (dr_lo, dr_hi)), rad
    status: str  # "proved" | "open"
    in_box: bool  # meets the requested box (else only in the extension to da = 0)
    p_lo: float = float("nan")  # interval of p holding the basic root on this piece, rad/s
    p_hi: float = float("nan")
    direction: int = 0  # sign of dF/dp on the basic root
    fold_margin: float = float("nan")  # min over the basic cluster of |dF/dp|_low / |dF/dp|_up
    stability: str = ""  # "stable" | "attractor" (certified) or "" (not examined)
    stability_margin: float = float("nan")  # smallest relative Lienard-Chipart margin
    other_clusters: int = 0  # clusters proved to hold no root (unique level)
    note: str = ""


@dataclass
class Certificate:
    status: str  # "certified" | "refuted" | "undecided"
    level: str
    degree: int
    box: tuple  # requested box, rad
    box_examined: tuple  # with the aileron range extended to include 0
    witness: dict | None = None  # {"da", "de", "dr" (rad), "reason"} when refuted
    pieces: list = field(default_factory=list)
    root_bound: float = float("nan")
    cells_examined: int = 0
    reason: str = ""

    @property
    def open_pieces(self) -> list:
        return [pc for pc in self.pieces if pc.status == "open"]


# --- the p-axis of one piece ---------------------------------------------------------------
@dataclass
class _PCell:
    a: float
    b: float
    kind: int | None  # +-2 excluded (sign of F), +-1 monotone (sign of dF/dp), 0 open, None untested
    fp_lo: float = float("nan")
    fp_hi: float = float("nan")


def _refine(cp, cells: list, Rp: float, max_cells: int = 3000, sens: dict | None = None,
            mono_w: float | None = None) -> list:
    """Classify and split p-intervals of one piece; inherited excluded intervals stay excluded.

    Monotone intervals are split down to ``mono_w`` (default R/64) so that clusters are narrow."""
    min_w = 1e-13 * Rp
    mono_w = Rp / 64.0 if mono_w is None else mono_w
    out: list[_PCell] = []
    stack = list(reversed(cells))
    while stack:
        c = stack.pop()
        if c.kind is not None and abs(c.kind) == 2:
            out.append(c)
            continue
        F, Fp, p_part, u_part, s = cp.enclose(c.a, c.b)
        sf, sd = sign_of(F), sign_of(Fp)
        kind = 2 * sf if sf else sd
        fp_lo, fp_hi = float(Fp.abs_lower()), float(Fp.abs_upper())
        w = c.b - c.a
        crowded = len(out) + len(stack) > max_cells
        stuck = p_part < 0.25 * u_part  # the control box, not the p-interval, makes it wide
        if kind and (abs(kind) == 2 or w <= mono_w or stuck or crowded):
            out.append(_PCell(c.a, c.b, kind, fp_lo, fp_hi))
            continue
        if not kind and (w <= min_w or stuck or crowded):
            out.append(_PCell(c.a, c.b, 0, fp_lo, fp_hi))
            if sens is not None:
                for i, v in s.items():
                    sens[i] = max(sens.get(i, 0.0), v)
            continue
        m = 0.5 * (c.a + c.b)
        stack.append(_PCell(m, c.b, None))
        stack.append(_PCell(c.a, m, None))
    return out


def _merge_excluded(cells: list) -> list:
    """Cells for a child piece: excluded runs of one sign merged (F keeps that sign on the union),
    the others to be tested again."""
    out: list[_PCell] = []
    for x in cells:
        k = x.kind if x.kind and abs(x.kind) == 2 else None
        if k is not None and out and out[-1].kind == k and out[-1].b == x.a:
            out[-1] = _PCell(out[-1].a, x.b, k)
        else:
            out.append(_PCell(x.a, x.b, k))
    return out


@dataclass
class _Cluster:
    a: float
    b: float
    left: int
    right: int
    cells: list
    roots: str  # "one" | "zero" | "open"
    direction: int = 0


def _clusters(cells: list, s_lo: int, s_hi: int) -> list:
    out, run, last = [], [], s_lo

    def close(right):
        kinds = {c.kind for c in run}
        if 0 in kinds or kinds == {1, -1}:
            roots, d = "open", 0
        else:
            d = kinds.pop()
            if last == right:
                roots = "zero"
            elif right == d:
                roots = "one"
            else:  # monotone yet the end signs disagree with the slope: cannot be, keep it open
                roots = "open"
        out.append(_Cluster(run[0].a, run[-1].b, last, right, list(run), roots, d))

    for c in cells:
        if abs(c.kind) == 2:
            if run:
                close(c.kind // 2)
                run = []
            last = c.kind // 2
        else:
            run.append(c)
    if run:
        close(s_hi)
    return out


# --- pieces of the control box ---------------------------------------------------------------
@dataclass
class _Work:
    box: tuple
    cells: list
    hint: tuple  # p-interval expected to hold the basic root
    depth: int = 0
    why: str = ""  # why the parent piece was split


def _meets(box, B) -> bool:
    return all(lo <= Bhi and Blo <= hi for (lo, hi), (Blo, Bhi) in zip(box, B))


def _corners(box, B):
    """Corner and centre points of a box, clipped into the requested box B."""
    pts = []
    axes = [sorted({lo, hi, 0.5 * (lo + hi)}) for lo, hi in box]
    for pt in itertools.product(*axes):
        pts.append(tuple(min(max(v, Blo), Bhi) for v, (Blo, Bhi) in zip(pt, B)))
    return list(dict.fromkeys(pts))


def failure_at(ap: Airplane, da: float, de: float, dr: float, degree: int, level: str,
               growth: float = DEFAULT_ATTRACTOR_GROWTH) -> str:
    """Why the statement fails at one control point, by the predictor in floating point ("" if not)."""
    sol = solve(ap, da, de, dr, degree, growth)
    valid = ~np.asarray(sol.near_q0, bool)
    basic = np.asarray(sol.basic, bool) & valid
    if not basic.any():
        if len(sol.discarded_at_q0):
            ps = ", ".join(f"{v:.6g}" for v in sol.discarded_at_q0)
            return (f"no basic solution here: the root at p = {ps} rad/s lies on a root of Q, where "
                    "Eq. (10) is undefined, and is discarded as the paper prescribes")
        return "no solution on the basic branch here (beyond its fold)"
    idx = np.flatnonzero(basic)
    i = idx[np.argmin(np.abs(sol.p[idx]))]
    if not sol.attractor[i]:
        return (f"the basic branch (p = {sol.p[i]:.6g} rad/s) is not an attractor: "
                f"max Re(eigenvalue) = {sol.max_real_eig[i]:.4g} 1/s")
    if level == "unique" and valid.sum() > 1:
        ps = ", ".join(f"{v:.5g}" for v in sol.p[valid])
        return f"{int(valid.sum())} PSS solutions: p = {ps} rad/s"
    return ""


def _as_range(v, name: str) -> tuple[float, float]:
    if np.ndim(v) == 0:
        x = float(v)
        return x, x
    lo, hi = (float(x) for x in v)
    if not (math.isfinite(lo) and math.isfinite(hi)) or lo > hi:
        raise ArgumentError(f"{name}: expected (low, high) with low <= high, got {v!r}")
    return lo, hi


def certify(ap: Airplane, da, de=0.0, dr=0.0, degree: int = 5, level: str = "basic",
            growth: float = DEFAULT_ATTRACTOR_GROWTH, max_cells: int = 4000,
            min_width: float = 1e-10, prescan: bool = True, progress=None) -> Certificate:
    """Prove (or refute) the no-jump statement over the box da x de x dr (rad; each a (lo, hi)
    range or a single value). See the module docstring for the statement and the method.

    ``max_cells`` is the budget of control pieces examined; pieces narrower than ``min_width`` (rad)
    in every direction are not split further. ``progress(examined, waiting)``, if given, is called
    after each piece."""
    if not ap.is_linear:
        raise NotCertifiable(
            f"airplane {ap.name!r} has alpha-dependent derivatives "
            f"({', '.join(ap.derivatives.alpha_dependent)}): the certificate needs the polynomial "
            "structure of Eqs. (15)-(16), which holds for linear aerodynamics only")
    if level not in LEVELS:
        raise ArgumentError(f"level must be one of {LEVELS}, got {level!r}")
    if degree not in (5, 9):
        raise ArgumentError(f"degree must be 5 (Eq. 16) or 9 (Eq. 15), got {degree!r}")
    B = (_as_range(da, "da"), _as_range(de, "de"), _as_range(dr, "dr"))
    X = ((min(B[0][0], 0.0), max(B[0][1], 0.0)), B[1], B[2])
    cert = Certificate("undecided", level, degree, B, X)

    def refuted(pt, reason):
        cert.status = "refuted"
        cert.reason = "counterexample found"
        cert.witness = dict(da=pt[0], de=pt[1], dr=pt[2], reason=reason)
        return cert

    if prescan:  # cheap counterexamples first: the corners and centre of the box
        for pt in _corners(B, B):
            why = failure_at(ap, *pt, degree, level, growth)
            if why:
                return refuted(pt, why)

    fam = BoxPolynomial(ap, degree)
    stab = StabilityBalls(ap, degree, growth)
    coefs = fam.coefficients([ball(lo, hi) for lo, hi in X])
    try:
        R = fujiwara_bound(coefs)
    except ValueError as err:
        cert.reason = str(err)
        return cert
    cert.root_bound = R
    Rp = 1.01 * R + 1e-9
    s_lo, s_hi = end_signs(coefs)
    mid = [0.5 * (lo + hi) for lo, hi in X]
    b0 = basic_state(ap, 0.0, mid[1], mid[2], degree)
    p0 = float(b0[0]) if b0 is not None else 0.0
    queue = deque([_Work(X, [_PCell(-Rp, Rp, None)], (p0, p0))])
    widths0 = [hi - lo for lo, hi in X]
    leaves: list[tuple[Piece, _Cluster]] = []
    unique = level == "unique"
    Q = polynomials(ap).Q
    q_abs = arb_poly([arb(abs(float(c))) for c in Q])
    q_poly = arb_poly([arb(float(c)) for c in Q])

    def near_q0(c: _PCell) -> bool:
        amin = 0.0 if c.a <= 0.0 <= c.b else min(abs(c.a), abs(c.b))
        amax = max(abs(c.a), abs(c.b))
        return bool(q_poly(ball(c.a, c.b)).abs_upper() < NEAR_Q0_TOL * q_abs(ball(amin, amax)).abs_lower())

    def examine(w: _Work):
        """(piece, basic cluster, reason, cells, sensitivity) for one control box."""
        cp = fam.cell(w.box)
        sens: dict = {}
        cells = _refine(cp, w.cells, Rp, sens=sens)
        cl = _clusters(cells, s_lo, s_hi)
        ones = [c for c in cl if c.roots == "one"]
        hit = [c for c in ones if c.a <= w.hint[1] and w.hint[0] <= c.b]
        in_box = _meets(w.box, B)
        pc = Piece(w.box, "open", in_box)
        if not hit:  # re-anchor on the predictor's basic root at the centre of this piece
            cen = [0.5 * (lo + hi) for lo, hi in w.box]
            st = basic_state(ap, *cen, degree)
            if st is not None:
                hit = [c for c in ones if c.a <= st[0] <= c.b]
            elif _meets(tuple((v, v) for v in cen), B):  # no basic root here: a counterexample?
                return pc, None, "basic branch missing at the centre", cells, {"witness": tuple(cen)}
        if not hit:
            return pc, None, "basic root not isolated", cells, sens
        hm = 0.5 * (w.hint[0] + w.hint[1])
        c = min(hit, key=lambda c: abs(0.5 * (c.a + c.b) - hm))
        # narrow the basic cluster (its monotone intervals may become excluded): a tight p-range
        # for the attractor test and for the children's hint
        ids = {id(x) for x in c.cells}
        inner = _refine(cp, [_PCell(x.a, x.b, None) for x in c.cells], Rp, mono_w=1e-7 * Rp)
        cells = [y for x in cells for y in (inner if id(x) == id(c.cells[0]) else
                                            ([] if id(x) in ids else [x]))]
        cl = _clusters(cells, s_lo, s_hi)
        c2 = [o for o in cl if o.roots == "one" and o.a <= c.b and c.a <= o.b]
        if len(c2) != 1:
            return pc, None, "basic root not isolated", cells, sens
        c = c2[0]
        pc.p_lo, pc.p_hi, pc.direction = c.a, c.b, c.direction
        pc.fold_margin = min(x.fp_lo / x.fp_hi for x in c.cells)
        if in_box:
            if unique:
                others = [o for o in cl if o is not c]
                bad = [o for o in others if o.roots != "zero"
                       and not (degree == 9 and all(near_q0(x) for x in o.cells))]
                if bad:
                    return pc, c, "another solution not excluded", cells, sens
                pc.other_clusters = len(others)
            U = cp.U
            worst, margin = "stable", math.inf
            for x in c.cells:
                if not stab.q_excludes_zero(x.a, x.b):
                    return pc, c, "Q may vanish on the basic root (Eq. 10 undefined)", cells, {}
                verdict, m = stab.check(x.a, x.b, U)
                if verdict == "open":
                    return pc, c, "attractor rule not proved", cells, {}
                if verdict == "attractor":
                    worst = "attractor"
                margin = min(margin, m)
            pc.stability, pc.stability_margin = worst, margin
        if 0.0 >= w.box[0][0] and 0.0 <= w.box[0][1]:  # the basic root is the smallest |p| at da = 0
            cp0 = fam.cell(((0.0, 0.0), w.box[1], w.box[2]))
            M = max(abs(c.a), abs(c.b))
            segs = [(s, e) for s, e in ((-M, c.a), (c.b, M)) if e > s]
            for s, e in segs:
                chk = _refine(cp0, [_PCell(s, e, None)], Rp)
                if any(abs(x.kind) != 2 for x in chk):
                    return pc, c, "another root as close to p = 0 at da = 0", cells, {}
        pc.status = "proved"
        return pc, c, "", cells, sens

    n = 0
    while queue:
        if n >= max_cells:
            for w in queue:
                cert.pieces.append(Piece(w.box, "open", _meets(w.box, B),
                                         note=f"budget exhausted ({w.why})"))
            cert.reason = f"budget of {max_cells} pieces exhausted"
            break
        w = queue.popleft()
        n += 1
        if progress is not None:
            progress(n, len(queue))
        pc, c, why, cells, sens = examine(w)
        if "witness" in sens:
            pt = sens.pop("witness")
            reason = failure_at(ap, *pt, degree, level, growth)
            if reason:
                cert.pieces.append(Piece(w.box, "open", pc.in_box, note=why))
                cert.cells_examined = n
                return refuted(pt, reason)
        if pc.status == "proved":
            leaves.append((pc, c))
            cert.pieces.append(pc)
            continue
        act = [i for i in range(3) if w.box[i][1] - w.box[i][0] > min_width]
        if not act:
            for pt in _corners(w.box, B):
                reason = failure_at(ap, *pt, degree, level, growth)
                if reason:
                    cert.pieces.append(Piece(w.box, "open", pc.in_box, note=why))
                    cert.cells_examined = n
                    return refuted(pt, reason)
            pc.note = why
            cert.pieces.append(pc)
            continue
        if sens and any(i in sens for i in act):
            i = max((i for i in act if i in sens), key=lambda i: sens[i])
        else:
            i = max(act, key=lambda i: (w.box[i][1] - w.box[i][0]) / max(widths0[i], 1e-300))
        lo, hi = w.box[i]
        m = 0.5 * (lo + hi)
        hint = (c.a, c.b) if c is not None else w.hint
        inherited = _merge_excluded(cells)
        for half in ((lo, m), (m, hi)):
            box = tuple(half if j == i else w.box[j] for j in range(3))
            queue.append(_Work(box, inherited, hint, w.depth + 1, why))
    cert.cells_examined = n
    if cert.open_pieces:
        if not cert.reason:
            cert.reason = f"{len(cert.open_pieces)} pieces left open"
        for pc in cert.open_pieces[:50]:  # a last look for a counterexample where the proof stalled
            for pt in _corners(pc.box, B):
                reason = failure_at(ap, *pt, degree, level, growth)
                if reason:
                    return refuted(pt, reason)
        return cert
    why = _glue([pc for pc, _ in leaves])
    if why:
        cert.reason = why
        return cert
    cert.status = "certified"
    return cert


def _glue(pieces: list) -> str:
    """Check that the basic roots of touching pieces are one continuous branch ("" if so)."""
    if len({pc.direction for pc in pieces}) != 1:
        return "the basic root crosses with both slopes on different pieces"
    lo = np.array([[b[0] for b in pc.box] for pc in pieces])
    hi = np.array([[b[1] for b in pc.box] for pc in pieces])
    a = np.array([pc.p_lo for pc in pieces])
    b = np.array([pc.p_hi for pc in pieces])
    for k in range(len(pieces)):
        touch = np.all((lo <= hi[k]) & (lo[k] <= hi), axis=1)
        if np.any(touch & ~((a <= b[k]) & (a[k] <= b))):
            return "the basic roots of two touching pieces could not be matched"
    return ""
