"""AUTO-07p as a peer of pss (used by benchmarks/bench_auto07p.py; nothing in pss/ depends on it).

- :mod:`.model`: the AUTO model (Fortran FUNC with exact DFDU/DFDP) generated from a pss airplane,
  and the check of the compiled Fortran against pss.core.model.appendix_a.rates5;
- :mod:`.run`: compiling against AUTO's objects, one run per start and direction, reading fort.7;
- :mod:`.referee`: fold and Hopf points by Newton at 300 bits (python-flint) on pss's equations.
"""
