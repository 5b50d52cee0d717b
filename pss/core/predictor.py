"""The PSS predictor (facade): every solution, its stability, every branch, folds, Hopf points,
critical controls. The implementation is split by concept; this module re-exports every name:

- :mod:`pss.core.curve`: the explicit solution curve da(p) for fixed (de, dr), its monotone pieces
  and segments (design: see that module's docstring);
- :mod:`pss.core.roots`: real roots of polynomials (batched), the Fujiwara root bound, bracketing;
- :mod:`pss.core.safety_net`: the sampled monotonicity check of every piece;
- :mod:`pss.core.spans`: the part of each piece inside an aileron range;
- :mod:`pss.core.bifurcations`: verified folds, Hopf points, :func:`bifurcations` (one computation);
- :mod:`pss.core.branches`: branches over an aileron range and their range-independent labels;
- :mod:`pss.core.solutions`: all solutions at one control setting (:func:`solve`, :func:`basic_state`);
- :mod:`pss.core.stability`: Jacobian, eigenvalue labels, characteristic polynomial, Hurwitz tests;
- :mod:`pss.core.critical`: critical controls and the critical boundary;
- :mod:`pss.core.grid`: :func:`solve_grid`.
"""

from __future__ import annotations

from .stability import (  # noqa: F401
    DEFAULT_ATTRACTOR_GROWTH, classify, jacobian, _states_on, _stability, charpoly, hurwitz_det, hopf_frequency, _shift, hurwitz_stable, charpoly_sparse, classify_hurwitz,
)
from .curve import (  # noqa: F401
    NEAR_Q0_TOL, _check_degree, _defined_at_q0, Piece, SolutionCurve, _mid,
)
from .roots import _hval, _poly_scale, real_roots, _sign_changes, illinois  # noqa: F401
from .safety_net import _split_nonmonotone  # noqa: F401
from .spans import _spans, _solve_on_piece  # noqa: F401
from .bifurcations import (  # noqa: F401
    Bifurcations, bifurcations, bifurcations_many, _folds, hopf_table,
    prepared_curve, prepared_curves, solution_labels, solution_curve,
)
from .labels import ROMAN, LABEL_DA  # noqa: F401
from .branches import BranchSet, branches  # noqa: F401
from .solutions import (  # noqa: F401
    Solutions, solve, basic_state,
)
from .critical import (  # noqa: F401
    critical_controls, _refine_onset, critical_boundary,
)
from .grid import (  # noqa: F401
    _brackets, _horner, _newton_affine, _state_from_numerators, solve_grid,
)
from .bifurcations import hopf_points  # noqa: F401
from .folds import FOLD_EIG_TOL, NODE_TOL, verified_folds  # noqa: F401
from .pss_equations import jacobian_eq17, jacobian_exact, jacobian_exact_entries, polynomials, pss_state  # noqa: F401
