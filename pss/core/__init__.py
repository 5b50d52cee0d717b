"""The numerical core: airplane parameters, the paper's equations, the PSS predictors, the integrators.

Its parts, from the bottom: ``model`` (the airplane, (A1)-(A7), the PSS polynomial, Eq. 17),
``polynomial`` (the polynomial predictor's curve, roots, folds, branches), ``cycles`` (periodic
orbits), ``appendix_b`` (aerodynamics nonlinear in alpha), ``certify`` (the no-jump certificate),
the two predictors' faces ``predictor`` and ``interface``, and ``simulate`` (integrators, the onset
search, the jump verdict); ``errors``, ``labels`` and ``memo`` serve them all. Each part imports only
parts below it (tests/core/test_core_is_pure.py).

Nothing in this package does I/O or imports yaml, jsbsim, rerun, pandas or the report.
Angles are radians and time is seconds throughout.
"""
