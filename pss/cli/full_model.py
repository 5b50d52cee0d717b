"""``pss full-model AIRPLANE.yaml --de 0 --da=0:45``: the PSS of a JSBSim aircraft's full model (its own
forces and moments, evaluated by JSBSim): construction checks (trim residual, Jacobian at trim against the
extracted derivatives), branches, folds and Hopf points, and the critical controls
(:func:`pss.jsbsim_bridge.full_model_summary.run_full_model`)."""

from __future__ import annotations

from .common import parse_range


def add_arguments(p) -> None:
    p.add_argument("airplane", help="an airplane file made by `pss import-jsbsim` (the open-loop root beside it)")
    p.add_argument("--de", type=float, action="append", default=None,
                   help="elevator, deg from trim (repeatable; default 0)")
    p.add_argument("--da", default="0:45", help="aileron range LO:HI, deg (default 0:45)")
    p.add_argument("--no-multistart", action="store_true",
                   help="seed the continuation from the extracted file's solutions only (faster, may miss branches)")


def run(args) -> None:
    from ..jsbsim_bridge.full_model_summary import run_full_model

    run_full_model(args.airplane, de_deg=args.de or [0.0], da_deg=parse_range(args.da),
                   multistart=not args.no_multistart)
