"""Prior files: ranges of the non-dimensional coefficients, read from a file shipped in ``pss/priors/``
(or any path). The one reader of prior files, below both the campaign schema (which checks a
campaign's ``ensemble:`` prior when it loads) and the ensembles that sample from it.

A prior file lists, per coefficient of :data:`pss.calibration.COEFFICIENTS`, a range ``lo``..``hi`` and its
``source``; per airplane, the range of the trim angle ``alpha0_deg`` and overrides of class ranges. Sampling is
uniform in each range (:mod:`pss.ensemble.sample`).
"""

from __future__ import annotations

from dataclasses import dataclass
from importlib import resources
from functools import lru_cache
from pathlib import Path

from .calibration import COEFFICIENTS, SPECS
from .yaml_io import load_yaml
from .core.errors import PssError

DEFAULT_PRIORS = "fighter_1970s"


class PriorError(PssError, ValueError):
    """A malformed prior file: the message names the file, the key and the value."""


@dataclass(frozen=True)
class Range:
    lo: float
    hi: float
    source: str


@dataclass(frozen=True)
class AirplanePrior:
    """The ranges sampled for one airplane (``alpha0_deg`` in degrees, the rest per rad)."""

    airplane: str
    ranges: dict  # name -> Range, including "alpha0_deg"
    derived: dict  # name -> how it is set instead of sampled
    file: str

    @property
    def names(self) -> list[str]:
        return list(self.ranges)


def _read_yaml(path: Path):
    """Prior files are read by the project's safe YAML reader (pss.yaml_io)."""
    return load_yaml(path, what="prior file", error=PriorError)


def prior_path(name_or_path: str | Path) -> Path:
    s = str(name_or_path)
    if not s.endswith((".yaml", ".yml")):
        p = Path(str(resources.files("pss.priors") / f"{s}.yaml"))
        if p.is_file():
            return p
    p = Path(s)
    if not p.is_file():
        raise PriorError(f"{s}: no such prior file (built-in: {DEFAULT_PRIORS})")
    return p


def _range(path: Path, key: str, v) -> Range:
    if not isinstance(v, dict) or set(v) != {"lo", "hi", "source"}:
        raise PriorError(f"{path}: {key}: expected {{lo, hi, source}}, got {v!r}")
    lo, hi, src = v["lo"], v["hi"], v["source"]
    ok = all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in (lo, hi))
    if not ok or not lo <= hi:
        raise PriorError(f"{path}: {key}: lo and hi must be numbers with lo <= hi, got lo={lo!r}, hi={hi!r}")
    if not isinstance(src, str) or not src.strip():
        raise PriorError(f"{path}: {key}.source: every range needs its source, got {src!r}")
    return Range(float(lo), float(hi), src)


def load_prior(airplane: str, name_or_path: str | Path = DEFAULT_PRIORS) -> AirplanePrior:
    """The prior of one calibrated airplane (A-D) (cached per file and modification time)."""
    path = prior_path(name_or_path)
    return _load_prior(airplane, str(path), path.stat().st_mtime_ns)


@lru_cache(maxsize=32)
def _load_prior(airplane: str, name_or_path: str, _mtime: int) -> AirplanePrior:
    if airplane not in SPECS:
        raise PriorError(f"airplane {airplane!r}: ensembles exist for the calibrated airplanes {', '.join(SPECS)}")
    path = prior_path(name_or_path)
    data = _read_yaml(path)
    if not isinstance(data, dict) or "coefficients" not in data:
        raise PriorError(f"{path}: expected a mapping with 'coefficients' and 'airplanes'")
    coeffs = data["coefficients"]
    missing = [k for k in COEFFICIENTS if k not in coeffs]
    unknown = [k for k in coeffs if k not in COEFFICIENTS]
    if missing or unknown:
        raise PriorError(f"{path}: coefficients: missing {missing}, unknown {unknown}")
    ranges = {k: _range(path, f"coefficients.{k}", coeffs[k]) for k in COEFFICIENTS}
    aps = data.get("airplanes") or {}
    if airplane not in aps:
        raise PriorError(f"{path}: airplanes.{airplane}: missing (needs at least alpha0_deg)")
    a = aps[airplane]
    if not isinstance(a, dict) or "alpha0_deg" not in a:
        raise PriorError(f"{path}: airplanes.{airplane}.alpha0_deg: missing")
    for k, v in (a.get("override") or {}).items():
        if k not in COEFFICIENTS:
            raise PriorError(f"{path}: airplanes.{airplane}.override.{k}: unknown coefficient")
        ranges[k] = _range(path, f"airplanes.{airplane}.override.{k}", v)
    ranges["alpha0_deg"] = _range(path, f"airplanes.{airplane}.alpha0_deg", a["alpha0_deg"])
    derived = {}
    spec = SPECS[airplane]
    if spec.classical is not None:  # A: C_lda from the paper's classical estimate, not sampled
        ranges.pop("Clda")
        derived["Clda"] = "classical estimate p = %g rad/s at da = %g deg (pss.calibrate.classical_clda)" % spec.classical
    return AirplanePrior(airplane, ranges, derived, str(path))
