"""Airplanes A-D as ensembles: sample derivative sets from sourced priors, keep those that meet
the paper's PSS statements, run every time-history claim on them, and tabulate what fraction reproduces it.

Modules (the prior files are read by :mod:`pss.prior_file`): :mod:`.sample`, :mod:`.accept` (PSS statements),
:mod:`.claims` (time-history claims), :mod:`.run` (chunks, pool, Dask, resume), :mod:`.tables`
(claims and separation tables), :mod:`.xv` (the cross-validated pick), :mod:`.campaign` (a campaign's
``ensemble:`` block, run by ``pss run``).
"""
