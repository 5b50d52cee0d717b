"""The numerical core: airplane parameters, the paper's equations, the PSS predictor, the integrators.

Nothing in this package does I/O or imports yaml, jsbsim, rerun, pandas or the report.
Angles are radians and time is seconds throughout.
"""
