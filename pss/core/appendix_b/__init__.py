"""Appendix B: aerodynamics nonlinear in alpha (polynomials or tables), its reduction and predictor."""
