"""pss: pseudosteady-state (PSS) prediction of roll-coupling jumps, after Schy & Hannah (1977).

Public API (angles in degrees in argument names and columns, rates in rad/s)::

    import pss
    ap = pss.load_airplane("A")
    pss.solve(ap, da_deg=6.0, de_deg=0.0, dr_deg=0.0, degree=5)
    pss.branches(ap, de_deg=0.0, dr_deg=0.0, da_deg=(-30, 30), degree=5)
    pss.folds(ap, de_deg=0.0, dr_deg=0.0, da_deg=(-30, 30), degree=5)

They return result objects (:mod:`pss.results`: frozen dataclasses, ``.to_frame()`` for a
DataFrame); angles in degrees at this edge, radians inside.

The names are imported on first use (PEP 562 ``__getattr__``), so that ``import pss`` and the
command line's ``pss --help`` do not pay for scipy, pandas and pydantic
(``benchmarks/bench_startup.py`` measures it).
"""

from __future__ import annotations

import importlib
from importlib.util import find_spec

#: public name -> module that defines it (relative to this package)
_LAZY = {
    "AirplaneFileError": ".airplane_file",
    "branch_summary": ".api", "branches": ".api", "critical_boundary": ".api", "critical_controls": ".api",
    "folds": ".api", "hopf": ".api", "bifurcations": ".api", "certify": ".api", "CertifyResult": ".api",
    "certified_envelope": ".api", "cycles": ".api", "Cycles": ".api", "load_airplane": ".api", "phillips": ".api", "solve": ".api",
    "SolutionTable": ".results", "BranchTable": ".results", "FoldTable": ".results", "HopfTable": ".results",
    "Bifurcations": ".results", "CriticalControl": ".results", "CriticalControls": ".results",
    "predictor": ".predictors", "NotSupported": ".core.errors", "PssError": ".core.errors",
    "ArgumentError": ".core.errors",
    "detect_jump": ".simulation", "import_jsbsim": ".jsbsim_bridge.importer", "simulate": ".simulation", "simulate_batch": ".simulation",
}

__all__ = ["load_airplane", "AirplaneFileError", "solve", "branches", "bifurcations", "folds", "hopf",
           "critical_controls", "critical_boundary", "phillips", "branch_summary", "simulate",
           "simulate_batch", "detect_jump", "predictor", "certify", "CertifyResult", "certified_envelope", "cycles", "Cycles", "import_jsbsim",
           "SolutionTable", "BranchTable", "FoldTable", "HopfTable", "Bifurcations", "CriticalControl",
           "CriticalControls", "NotSupported", "PssError", "ArgumentError", "__version__"]


def _version() -> str:
    """The installed distribution's version (pyproject.toml is the one source); read on first use
    because importlib.metadata alone costs ~65 ms of start-up."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("pss")
    except PackageNotFoundError:  # a source tree on PYTHONPATH that was never installed
        return "0+unknown"


def __getattr__(name: str):
    if name == "__version__":
        globals()["__version__"] = v = _version()
        return v
    mod = _LAZY.get(name)
    if mod is None and not name.startswith("_"):
        if find_spec(f"{__name__}.{name}") is not None:
            # a submodule (``from pss import cli``): let the import system load it, not the API
            raise AttributeError(f"module 'pss' has no attribute {name!r}")
        mod = ".api"  # a public call added to pss/api.py later is found without editing this table
    if mod is None:
        raise AttributeError(f"module 'pss' has no attribute {name!r}")
    module = importlib.import_module(mod, __name__)
    if not hasattr(module, name):
        raise AttributeError(f"module 'pss' has no attribute {name!r}")
    value = getattr(module, name)
    globals()[name] = value  # later look-ups skip this function
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__))
