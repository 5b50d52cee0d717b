"""Airplane parameter files (YAML), validated with pydantic, turned into :class:`pss.core.model.airplane.Airplane`.

This is the only place that knows the file format. Degrees are converted to radians here.
Every error names the file, the key and the offending value.

A derivative is a number, or (Appendix B, aerodynamics nonlinear in alpha) a mapping:

- ``{poly_alpha: [c0, c1, ...]}``: c0 + c1 alpha + c2 alpha^2 + ..., alpha the *absolute* angle of
  attack in rad (:class:`~pss.core.model.airplane.AlphaPoly`);
- ``{alpha_deg: [...], value: [...]}``: linear interpolation in alpha, breakpoints in degrees,
  strictly increasing, end values held outside (:class:`~pss.core.model.airplane.AlphaTable`).
"""

from __future__ import annotations

import hashlib
import math
import re
from importlib import resources
from pathlib import Path
from typing import Any

import yaml
from pydantic import (BaseModel, ConfigDict, Field, ValidationError, create_model, field_validator,
                      model_validator)

from .core.model.airplane import (DERIVATIVE_NAMES, AlphaPoly, AlphaTable, Airplane, Derivatives, Geometry,
                            check_inertia)
from .paths import atomic_write_text
from .core.errors import PssError
from .suggest import did_you_mean
from .yaml_io import excerpt, load_yaml


class AirplaneFileError(PssError, ValueError):
    """A parameter file that cannot be used; the message names file, key and value."""


_STRICT = ConfigDict(extra="forbid", allow_inf_nan=False)


#: Physical ranges. Dimensional derivatives of the shipped airplanes are below 20 (1/s,
#: 1/s^2); 1e4 is far beyond any airplane and far below where the equations overflow.
MAX_DERIVATIVE = 1.0e4
MAX_POLY_TERMS = 16        # poly_alpha: degree 15 at most
MAX_TABLE_POINTS = 1000    # alpha_deg / value breakpoints
MAX_NAME = 100             # characters of an airplane name


def _finite(v: Any, bound: float = 1.0e12) -> Any:
    if v is None:
        return v
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ValueError(f"must be a number, got {excerpt(v)}")
    if not math.isfinite(v):
        raise ValueError(f"must be finite, got {v!r}")
    if abs(v) > bound:
        raise ValueError(f"must be at most {bound:g} in magnitude, got {v!r}")
    return float(v)


def _required_number(v: Any) -> float:
    if v is None:
        raise ValueError("must be a number, got null")
    return _finite(v)


def safe_name(name: str) -> str:
    """A file-system-safe name for an airplane (``F/A-18`` -> ``F_A-18-<hash>``).

    Letters, digits, ``_``, ``-`` and inner ``.`` are kept; anything else becomes ``_``, and a name that
    had to change gets 8 hex digits of its SHA-256 so that two names never map to one file. The result
    is never empty, never starts with ``.`` and has at most 80 characters: it cannot name a folder
    other than the one it is joined to."""
    s = str(name)
    safe = re.sub(r"[^A-Za-z0-9_.\-]", "_", s)[:64].lstrip(".")
    if safe == s and safe:
        return safe
    return f"{safe or 'airplane'}-{hashlib.sha256(s.encode('utf-8', 'surrogatepass')).hexdigest()[:8]}"


class _FlightCondition(BaseModel):
    model_config = _STRICT
    speed_fps: float = Field(gt=0, le=1.0e5)            # ft/s (Mach ~ 90: beyond any airplane)
    dynamic_pressure_psf: float = Field(gt=0, le=1.0e5)  # lb/ft^2
    alpha0_deg: float = Field(ge=-45, le=60)  # trim angle of attack; linear derivatives mean nothing past it
    theta0_deg: float | None = Field(default=None, ge=-90, le=90)

    _num = field_validator("*", mode="before")(_finite)


class _Inertia(BaseModel):
    model_config = _STRICT
    Ix: float = Field(le=1.0e10)   # slug ft^2 (a large transport is ~1e7)
    Iy: float = Field(le=1.0e10)
    Iz: float = Field(le=1.0e10)

    _num = field_validator("*", mode="before")(_finite)

    @model_validator(mode="after")
    def _physical(self):
        why = check_inertia(self.Ix, self.Iy, self.Iz)
        if why:
            raise ValueError(f"non-physical inertia (Ix={self.Ix}, Iy={self.Iy}, Iz={self.Iz}): {why}")
        return self


class _Geometry(BaseModel):
    model_config = _STRICT
    wing_area_ft2: float = Field(gt=0, le=1.0e6)
    span_ft: float = Field(gt=0, le=1.0e4)
    chord_ft: float = Field(gt=0, le=1.0e4)
    weight_lb: float = Field(gt=0, le=1.0e8)

    _num = field_validator("*", mode="before")(_finite)


def _number_list(v: Any, what: str, max_len: int = MAX_TABLE_POINTS) -> list[float]:
    if not isinstance(v, (list, tuple)) or not v:
        raise ValueError(f"{what} must be a non-empty list of numbers, got {excerpt(v)}")
    if len(v) > max_len:
        raise ValueError(f"{what} has {len(v)} entries; at most {max_len} are allowed")
    out = []
    for i, x in enumerate(v):
        try:
            if x is None:
                raise ValueError("must be a number, got None")
            out.append(_finite(x, MAX_DERIVATIVE if what == "value" else 1.0e6))
        except ValueError as err:
            raise ValueError(f"{what}[{i}] {err}") from None
    return out


def _derivative(v: Any) -> Any:
    """A number, ``{poly_alpha: [...]}`` or ``{alpha_deg: [...], value: [...]}`` (see module docstring)."""
    if not isinstance(v, dict):
        if v is None:
            raise ValueError("must be a number, got null (leave the key out for zero)")
        return _finite(v, MAX_DERIVATIVE)
    keys = set(v)
    if keys == {"poly_alpha"}:
        return AlphaPoly(tuple(_number_list(v["poly_alpha"], "poly_alpha", MAX_POLY_TERMS)))
    if keys == {"alpha_deg", "value"}:
        a = _number_list(v["alpha_deg"], "alpha_deg")
        y = _number_list(v["value"], "value")
        if len(a) < 2:
            raise ValueError(f"an alpha table needs at least two breakpoints, got alpha_deg = {a!r}")
        if len(a) != len(y):
            raise ValueError(f"alpha_deg has {len(a)} entries but value has {len(y)}")
        for i in range(1, len(a)):
            if not a[i] > a[i - 1]:
                raise ValueError(f"alpha_deg must be strictly increasing, but alpha_deg[{i}] = {a[i]!r} "
                                 f"follows {a[i - 1]!r} (alpha_deg = {a!r})")
        return AlphaTable(tuple(math.radians(x) for x in a), tuple(y))
    raise ValueError(f"must be a number, {{poly_alpha: [c0, c1, ...]}} or {{alpha_deg: [...], value: [...]}}; "
                     f"got a mapping with keys {excerpt(sorted(map(str, keys)))}")


def _alphadot_factor(z: Any) -> Any:
    """z_alphadot < 1 at every alpha: (A4) reads alpha-dot (1 - z_alphadot) = ..., so at 1 the factor
    vanishes and beyond it flips the sign of alpha-dot (lift due to alpha-dot above m V)."""
    if isinstance(z, AlphaTable):
        bad = [(round(math.degrees(a), 9), y) for a, y in zip(z.alpha, z.values) if not y < 1.0]
    elif isinstance(z, AlphaPoly):
        grid = [math.radians(x) for x in range(-90, 91)]  # every degree of the searched alpha range
        bad = [(round(math.degrees(a)), float(z(a))) for a in grid if not z(a) < 1.0]
    else:
        bad = [] if z < 1.0 else [(None, z)]
    if bad:
        where = "" if bad[0][0] is None else f" at alpha {bad[0][0]} deg"
        raise ValueError(f"must be below 1 at every alpha (alpha-dot is divided by 1 - z_alphadot, Eq. A4), "
                         f"got {bad[0][1]!r}{where}")
    return z


_Derivatives = create_model(
    "_Derivatives",
    __config__=ConfigDict(extra="forbid", allow_inf_nan=False, arbitrary_types_allowed=True),
    __validators__={"_num": field_validator("*", mode="before")(_derivative),
                    "_zad": field_validator("z_alphadot", mode="after")(_alphadot_factor)},
    **{n: (Any, 0.0) for n in DERIVATIVE_NAMES},
)


class AirplaneFile(BaseModel):
    """Schema of an airplane YAML file (see README, 'Airplane files')."""

    model_config = _STRICT
    name: str = Field(min_length=1, max_length=MAX_NAME)
    title: str = Field(default="", max_length=1000)
    provenance: str = Field(default="", max_length=100_000)
    flight_condition: _FlightCondition
    inertia_slug_ft2: _Inertia
    geometry: _Geometry | None = None
    derivatives: _Derivatives  # type: ignore[valid-type]

    @field_validator("name", "title", "provenance", mode="before")
    @classmethod
    def _text(cls, v):
        if not isinstance(v, str):  # a name is text: 5, true or a list are not coerced
            raise ValueError(f"must be text, got {excerpt(v)}")
        return v

    @field_validator("name")
    @classmethod
    def _name(cls, v):
        if v != v.strip() or any(ord(c) < 32 or c == "\x7f" for c in v):
            raise ValueError(f"must be printable text without leading or trailing spaces, got {excerpt(v)}")
        return v

    @field_validator("derivatives")
    @classmethod
    def _aileron(cls, v):
        if all(getattr(v, n) == 0.0 for n in ("L_da", "N_da", "y_da")):
            raise ValueError("the aileron has no effect (L_da, N_da and y_da are all zero or missing): "
                             "there is no roll-coupling problem to solve")
        return v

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
            # (a file that is not an airplane file never gets here: parse_airplane)
            msg = "unknown key" + did_you_mean(AirplaneFile, tuple(e["loc"]))
        elif e["type"] == "missing":
            msg = "missing required key"
            value = None
        else:
            msg = e["msg"].removeprefix("Value error, ")
        shown = "" if value is None or isinstance(value, dict) else f" (value: {excerpt(value)})"
        lines.append(f"  key '{loc}': {msg}{shown}")
    return "\n".join(lines)


_SECTIONS = ("flight_condition", "inertia_slug_ft2", "derivatives")


def parse_airplane(data: Any, source: str = "<memory>") -> Airplane:
    """Validate a mapping (as read from YAML) and build the :class:`Airplane`."""
    if not isinstance(data, dict):
        raise AirplaneFileError(f"{source}: an airplane file must be a mapping, got {type(data).__name__}")
    if not any(k in data for k in _SECTIONS):
        # some other YAML file: say so, and print nothing of what it holds
        raise AirplaneFileError(f"{source}: not an airplane file (it has none of the keys "
                                f"{', '.join(_SECTIONS)})")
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
    data = load_yaml(path, what="airplane file", error=AirplaneFileError)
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


class _LiteralDumper(yaml.SafeDumper):
    """The safe dumper, writing multi-line strings (the provenance) as readable literal blocks."""


_LiteralDumper.add_representer(
    str, lambda dumper, text: dumper.represent_scalar("tag:yaml.org,2002:str", text,
                                                      style="|" if "\n" in text else None))


def write_airplane_file(data: dict, path: str | Path, header: str = "", *, literal_blocks: bool = True,
                        width: int = 110, allow_unicode: bool = False) -> Path:
    """Write an airplane mapping (:func:`airplane_to_dict`, or one built like it) as YAML, atomically.

    The one writer of airplane files: the calibration, the ensemble's picks and the JSBSim importer
    call it. Keys keep their order.

    Parameters
    ----------
    data : the mapping to write.
    path : the file; its folder is created.
    header : one comment line written first (without ``#``); empty: none.
    literal_blocks : multi-line strings as ``|`` blocks (else PyYAML's default quoting).
    width : PyYAML's preferred line width, characters.
    allow_unicode : write non-ASCII characters as they are (else escaped).

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    text = yaml.dump(data, Dumper=_LiteralDumper if literal_blocks else yaml.SafeDumper, sort_keys=False,
                     width=width, allow_unicode=allow_unicode)
    atomic_write_text(path, (f"# {header}\n" if header else "") + text)
    return path
