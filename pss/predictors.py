"""The predictors a user can ask for by name: the airplane file's equations, or a JSBSim aircraft's full model.

:func:`pss.core.interface.predictor_for` picks the file's predictor (polynomial for linear aerodynamics,
Appendix B otherwise) and lives in the core, which cannot import JSBSim; the full model
(:mod:`pss.jsbsim_bridge.full_model_predictor`) sits above it, so the choice between the two is made here,
above both.
"""

from __future__ import annotations

from .api import load_airplane  # an Airplane passes through; a name or path is loaded
from .core.errors import NotSupported, PssError
from .core.interface import predictor_for


#: The models :func:`predictor` knows: the airplane file's equations, or a JSBSim aircraft's full model.
PREDICTOR_MODELS = ("file", "full")


def predictor(ap, model: str = "file"):
    """The PSS predictor of an airplane (a :class:`pss.core.interface.Predictor`, radians and rad/s).

    Parameters
    ----------
    ap : Airplane, str or os.PathLike
        The airplane: an :class:`~pss.core.model.airplane.Airplane`, a built-in name (``"A"``) or the path
        of an airplane YAML file.
    model : {"file", "full"}, default "file"
        "file": the equations of the airplane file (:func:`pss.core.interface.predictor_for`:
        polynomial for linear aerodynamics, Appendix B otherwise); "full": for an airplane imported from
        JSBSim (``pss import-jsbsim``), the pseudosteady equations with JSBSim's own forces and moments
        (:class:`pss.jsbsim_bridge.full_model_predictor.FullModelPredictor`, one per airplane and process).

    Returns
    -------
    Predictor
        A :class:`~pss.core.predictor.PolynomialPredictor` or
        :class:`~pss.core.appendix_b.predictor.AppendixBPredictor` (``"file"``), or the airplane's shared
        :class:`~pss.jsbsim_bridge.full_model_predictor.FullModelPredictor` (``"full"``). Its methods
        take and return radians and rad/s (no degrees: this is below the API's edge).

    Raises
    ------
    AirplaneFileError
        ``ap`` names no built-in airplane and no readable, valid airplane file.
    PssError
        An unknown ``model``.
    NotSupported
        ``model="full"`` for an airplane that was not imported from JSBSim.
    """
    ap = load_airplane(ap)
    if model == "file":
        return predictor_for(ap)
    if model != "full":
        raise PssError(f"predictor: model must be one of {', '.join(PREDICTOR_MODELS)}, got {model!r}")
    if "jsbsim-source: " not in (getattr(ap, "provenance", "") or ""):
        raise NotSupported(f"predictor: model 'full' needs an airplane imported from JSBSim (pss import-jsbsim); "
                           f"{ap.name!r} ({ap.source or 'no file'}) has no 'jsbsim-source:' line in its provenance")
    # JSBSim is loaded only when its full model is asked for: the file predictors never need it
    from .jsbsim_bridge.full_model_predictor import FullModelPredictor

    return FullModelPredictor.shared(ap)
