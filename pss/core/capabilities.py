"""The optional capabilities of a PSS predictor, and their refusal written once.

:data:`CAPABILITIES` names what a predictor of the interface (:class:`pss.core.interface.Predictor`)
may lack; :class:`RefusesPolynomialCapabilities` is the one implementation of lacking them all, for
the predictors of aerodynamics without the polynomial structure of Eqs. (11), (15)-(16) (Appendix B,
the JSBSim full model). No I/O; imports nothing of pss.
"""

from __future__ import annotations

import numpy as np

#: The optional capabilities a predictor may lack (:meth:`pss.core.interface.Predictor.supports`).
CAPABILITIES = ("critical_boundary", "phillips_rates", "certify", "jacobian_eq17")


class RefusesPolynomialCapabilities:
    """The optional capabilities refused, written once, for a predictor of aerodynamics without the
    polynomial structure of Eqs. (11), (15)-(16) (the Appendix-B and the full-model predictors):
    :meth:`supports` says no to each and each raises :class:`pss.core.errors.NotSupported`, with the
    message of the predictor's ``_refuse(what)``, which says why for its airplane."""

    @staticmethod
    def supports(capability: str) -> bool:
        """None of the optional capabilities (:data:`CAPABILITIES`)."""
        return False

    def _refuse(self, what: str):
        raise NotImplementedError  # each predictor says why, for its airplane

    def critical_boundary(self, de_range, dr: float = 0.0, da_range=(-np.pi / 2, np.pi / 2), n: int = 4001):
        """Not provided (see :meth:`supports`): raises :class:`pss.core.errors.NotSupported`."""
        raise self._refuse("the critical boundary")

    def phillips_rates(self):
        """Not provided (see :meth:`supports`): raises :class:`pss.core.errors.NotSupported`."""
        raise self._refuse("Phillips' critical rates (Eq. 11)")

    def certify(self, *args, **kw):
        """Not provided (see :meth:`supports`): raises :class:`pss.core.errors.NotSupported`."""
        raise self._refuse("certify (the proof needs the polynomial structure of Eqs. 15-16)")
