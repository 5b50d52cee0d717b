"""Airplane parameter files (YAML), validated with pydantic, turned into :class:`pss.core.airplane.Airplane`.

This is the only place that knows the file format. Degrees are converted to radians here.
Every error names the file, the key and the offending value.

A derivative is a number, or (Appendix B, aerodynamics nonlinear in alpha) a mapping:

- ``{poly_alpha: [c0, c1, ...]}``: c0 + c1 alpha + c2 alpha^2 + ..., alpha the *absolute* angle of
  attack in rad (:class:`~pss.core.airplane.AlphaPoly`);
- ``{alpha_deg: [...], value: [...]}``: linear interpolation in alpha, breakpoints in degrees,
  strictly increasing, end values held outside (:class:`~pss.core.airplane.AlphaTable`).
"""

from __future__ import annotations

import math
from importlib import resources
from pathlib import Path
from typing import Any

import yaml
from pydantic import (BaseModel, ConfigDict, Field, ValidationError, create_model, field_validator,
                      model_validator)

from .core.airplane import (DERIVATIVE_NAMES, AlphaPoly, AlphaTable, Airplane, Derivatives, Geometry,
                            check_inertia)


class AirplaneFileError(ValueError):
    """A parameter file that cannot be used; the message names file, key and value."""


_STRICT = ConfigDict(extra="forbid", allow_inf_nan=False)


def _finite(v: Any) -> Any:
    if v is None:
        return v
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ValueError(f"must be a number, got {v!r}")
    if not math.isfinite(v):
        raise ValueError(f"must be finite, got {v!r}")
    return float(v)


class _FlightCondition(BaseModel):
    model_config = _STRICT
    speed_fps: float = Field(gt=0)
    dynamic_pressure_psf: float = Field(gt=0)
    alpha0_deg: float
    theta0_deg: float | None = None

    _num = field_validator("*", mode="before")(_finite)


class _Inertia(BaseModel):
    model_config = _STRICT
    Ix: float
    Iy: float
    Iz: float

    _num = field_validator("*", mode="before")(_finite)

    @model_validator(mode="after")
    def _physical(self):
        why = check_inertia(self.Ix, self.Iy, self.Iz)
        if why:
            raise ValueError(f"non-physical inertia (Ix={self.Ix}, Iy={self.Iy}, Iz={self.Iz}): {why}")
        return self


class _Geometry(BaseModel):
    model_config = _STRICT
    wing_area_ft2: float = Field(gt=0)
    span_ft: float = Field(gt=0)
    chord_ft: float = Field(gt=0)
    weight_lb: float = Field(gt=0)

    _num = field_validator("*", mode="before")(_finite)


def _number_list(v: Any, what: str) -> list[float]:
    if not isinstance(v, (list, tuple)) or not v:
        raise ValueError(f"{what} must be a non-empty list of numbers, got {v!r}")
    out = []
    for i, x in enumerate(v):
        try:
            if x is None:
                raise ValueError("must be a number, got None")
            out.append(_finite(x))
        except ValueError as err:
            raise ValueError(f"{what}[{i}] {err}") from None
    return out


def _derivative(v: Any) -> Any:
    """A number, ``{poly_alpha: [...]}`` or ``{alpha_deg: [...], value: [...]}`` (see module docstring)."""
    if not isinstance(v, dict):
        return _finite(v)
    keys = set(v)
    if keys == {"poly_alpha"}:
        return AlphaPoly(tuple(_number_list(v["poly_alpha"], "poly_alpha")))
    if keys == {"alpha_deg", "value"}:
        a = _number_list(v["alpha_deg"], "alpha_deg")
        y = _number_list(v["value"], "value")
        if len(a) < 2:
            raise ValueError(f"an alpha table needs at least two breakpoints, got alpha_deg = {a!r}")
        if len(a) != len(y):
            raise ValueError(f"alpha_deg has {len(a)} entries but value has {len(y)} "
                             f"(alpha_deg = {a!r}, value = {y!r})")
        for i in range(1, len(a)):
            if not a[i] > a[i - 1]:
                raise ValueError(f"alpha_deg must be strictly increasing, but alpha_deg[{i}] = {a[i]!r} "
                                 f"follows {a[i - 1]!r} (alpha_deg = {a!r})")
        return AlphaTable(tuple(math.radians(x) for x in a), tuple(y))
    raise ValueError(f"must be a number, {{poly_alpha: [c0, c1, ...]}} or {{alpha_deg: [...], value: [...]}}; "
                     f"got a mapping with keys {sorted(map(str, keys))!r} (value: {v!r})")


_Derivatives = create_model(
    "_Derivatives",
    __config__=ConfigDict(extra="forbid", allow_inf_nan=False, arbitrary_types_allowed=True),
    __validators__={"_num": field_validator("*", mode="before")(_derivative)},
    **{n: (Any, 0.0) for n in DERIVATIVE_NAMES},
)


class AirplaneFile(BaseModel):
    """Schema of an airplane YAML file (see README, 'Airplane files')."""

    model_config = _STRICT
    name: str
    title: str = ""
    provenance: str = ""
    flight_condition: _FlightCondition
    inertia_slug_ft2: _Inertia
    geometry: _Geometry | None = None
    derivatives: _Derivatives  # type: ignore[valid-type]

    def to_airplane(self, source: str = "") -> Airplane:
        fc = self.flight_condition
        theta0 = fc.alpha0_deg if fc.theta0_deg is None else fc.theta0_deg
        g = self.geometry
        return Airplane(
            name=self.name,
            title=self.title,
            provenance=self.provenance,
            speed_fps=fc.speed_fps,
            qbar_psf=fc.dynamic_pressure_psf,
            alpha0=math.radians(fc.alpha0_deg),
            theta0=math.radians(theta0),
            Ix=self.inertia_slug_ft2.Ix,
            Iy=self.inertia_slug_ft2.Iy,
            Iz=self.inertia_slug_ft2.Iz,
            derivatives=Derivatives(**{n: getattr(self.derivatives, n) for n in DERIVATIVE_NAMES}),
            geometry=None if g is None else Geometry(**g.model_dump()),
            source=source,
        )


def _format_errors(path: str, err: ValidationError) -> str:
    lines = [f"{path}: invalid airplane file"]
    for e in err.errors():
        loc = ".".join(str(x) for x in e["loc"]) or "(top level)"
        value = e.get("input")
        if e["type"] == "extra_forbidden":
            msg = "unknown key"
        elif e["type"] == "missing":
            msg = "missing required key"
            value = None
        else:
            msg = e["msg"].removeprefix("Value error, ")
        shown = "" if value is None or isinstance(value, dict) else f" (value: {value!r})"
        lines.append(f"  key '{loc}': {msg}{shown}")
    return "\n".join(lines)


def parse_airplane(data: Any, source: str = "<memory>") -> Airplane:
    """Validate a mapping (as read from YAML) and build the :class:`Airplane`."""
    if not isinstance(data, dict):
        raise AirplaneFileError(f"{source}: an airplane file must be a mapping, got {type(data).__name__}")
    try:
        model = AirplaneFile.model_validate(data)
    except ValidationError as err:
        raise AirplaneFileError(_format_errors(source, err)) from None
    return model.to_airplane(source)


def builtin_names() -> list[str]:
    files = resources.files("pss.airplanes")
    return sorted(p.name[:-5] for p in files.iterdir() if p.name.endswith(".yaml"))


def builtin_path(name: str) -> Path:
    return Path(str(resources.files("pss.airplanes") / f"{name}.yaml"))


def load_airplane(name_or_path: str | Path) -> Airplane:
    """Load a built-in airplane by name (``"A"``) or any airplane YAML file by path."""
    s = str(name_or_path)
    if s in builtin_names():
        path = builtin_path(s)
    else:
        path = Path(s)
        if not path.is_file():
            raise AirplaneFileError(
                f"{s}: no such airplane file, and not a built-in airplane "
                f"(built-ins: {', '.join(builtin_names()) or 'none'})")
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as err:
        raise AirplaneFileError(f"{path}: not valid YAML: {err}") from None
    return parse_airplane(data, str(path))


def airplane_to_dict(ap: Airplane) -> dict:
    """The YAML mapping of an airplane (inverse of :func:`parse_airplane`)."""
    out: dict[str, Any] = {
        "name": ap.name,
        "title": ap.title,
        "provenance": ap.provenance,
        "flight_condition": {
            "speed_fps": ap.speed_fps,
            "dynamic_pressure_psf": ap.qbar_psf,
            "alpha0_deg": round(math.degrees(ap.alpha0), 12),
            "theta0_deg": round(math.degrees(ap.theta0), 12),
        },
        "inertia_slug_ft2": {"Ix": ap.Ix, "Iy": ap.Iy, "Iz": ap.Iz},
    }
    if ap.geometry is not None:
        g = ap.geometry
        out["geometry"] = {"wing_area_ft2": g.wing_area_ft2, "span_ft": g.span_ft,
                           "chord_ft": g.chord_ft, "weight_lb": g.weight_lb}
    out["derivatives"] = {k: _derivative_to_yaml(v) for k, v in ap.derivatives.as_dict().items()
                          if isinstance(v, (AlphaPoly, AlphaTable)) or v != 0.0}
    return out


def _derivative_to_yaml(v):
    if isinstance(v, AlphaPoly):
        return {"poly_alpha": list(v.coeffs)}
    if isinstance(v, AlphaTable):
        return {"alpha_deg": [round(math.degrees(a), 12) for a in v.alpha], "value": list(v.values)}
    return v
