"""Campaign files (YAML), validated with pydantic; unknown keys are rejected.

A campaign names airplanes and control settings; the runner turns it into simulation jobs. Every error
names the file, the key path (``studies[2].de_deg``) and the offending value, and is raised before any
output folder exists.

Schema (angles in degrees, times in seconds; the units are in the key names)::

    name: my_campaign                # identifier: letters, digits, _ and -
    title: free text
    output: reports/my_campaign      # optional; default reports/<name>, relative to the current directory
    settings:                        # defaults for every study (each study may override any of them)
      checks: [appendix_a, gravity_free, jsbsim]
      input: {shape: constant}       # or {shape: pulse, duration_s: 1.0}: aileron held, then centred
      t_end_s: 10.0
      window: {time_s: 10.0, bank_deg: 360}   # manoeuvre window: a jump counts only if its onset is
                                     # inside it; it ends at the first of time_s and |phi| = bank_deg
                                     # (either may be omitted; none: the whole run). window_s: T is
                                     # the older spelling of window: {time_s: T}
      scan_step_deg: 1.0             # onset search: grid spacing of the first scan (pss.core.simulate.onset)
      bisection_tol_deg: 0.1
      degree: 5                      # PSS polynomial: 5 = Eq. (16), 9 = Eq. (15)
      dt_out_s: 0.02
      agreement_tol_deg: 2.0
    studies:
      - name: fig3_A
        airplane: A                  # built-in name or a path (relative to the campaign file)
        # or, instead of airplane, one of JSBSim's own aircraft, imported at plan time into
        # <out>/imported/ (cached; pss.import_jsbsim) with its open-loop original as check jsbsim_native:
        # jsbsim: {aircraft: f16, altitude_ft: 20000, mach: 1.2, adapter: FILE, alpha_deg: "-10:40:2"}
        # (any aircraft the generic import takes; also root: DIR, generic: true, surface_deg: {PROP: [MIN,
        # MAX]}, set: {PROP: VALUE}, trim: {gamma_deg, throttle, afterburner, fuel_pct, pointmass_lb})
        de_deg: 0.0                  # a number or a list
        dr_deg: 0.0
        da_range_deg: [-30, 30]      # aileron range for the PSS diagrams and the onset search
        cases_da_deg: [4, 5, 6]      # explicit time histories (optional)
        critical: true               # PSS candidates + onset search (scan + refinement) of every simulator
                                     # (critical: false and no cases: a PSS-only study, diagrams only)
        elevator_summary_de_deg: [0, 1, 2, 3]   # optional: Fig. 10-style summary over elevator
        boundary_de_deg: [-2, 4]     # optional: (de, da) critical boundary over this elevator range
        certified_envelope:          # optional: no-jump certificate (pss.certify) per elevator value
          de_deg: [0, 2]             #   elevator values (default: the study's de_deg)
          level: [basic, unique]     #   basic, unique or both (see `pss certify`); default basic
          da_max_deg: 30             #   largest |da| tried (default: the largest |da| of da_range_deg)
          tol_deg: 0.5               #   bisection tolerance on the certified |da|
          max_pieces: 300            #   proof budget per box; beyond it the box is "undecided"
        paper: "Fig. 3 ..."          # free text: what the paper shows for this study
        airplane_set: picks          # optional label: the report counts the claims of each set apart, side
                                     # by side (e.g. the shipped airplanes vs the cross-validated picks)
        claims:                      # optional: the paper's claims, structured (checked per simulator)
          - {da_deg: 5, jump: true, text: "...", assumption: "...", calibrated_by: []}
          - {critical_da_deg: [4.5, 5.5], text: "near 5 deg, rather than 6"}
          # a case claim names one of cases_da_deg (and de_deg when the study has several); a critical
          # claim bounds the first onset |da| of the simulators. calibrated_by names targets of the
          # airplane's calibration (its provenance) stating the same thing: such a claim is "fitted",
          # every other one "held_out".
    ensemble:                        # optional: ensembles of the calibrated airplanes (pss ensemble), run by
      - airplane: A                  # `pss run` on the same engine into <out>/ensembles/<name>/ (resumable)
        n: 4096                      #   samples (quasi-random, from the prior file)
        seed: 1
        jsbsim: 16                   #   JSBSim subsample: this many accepted members, chosen with the seed
        critical: 16                 #   simulated critical aileron on this many accepted members
        chunk: 32                    #   members per job
        prior: fighter_1970s         #   built-in prior name or a path (relative to the campaign file)
        workers: 2                   #   local processes for this ensemble (default: the run's --workers)
        name: A_4096                 #   folder name (default: <airplane>_n<n>_seed<seed>)
    jump_map:                        # optional (studies may then be left out): pss.campaign.jump_map
      - name: f16_envelope           #   tables/jump_map__<name>.*, folder <out>/jump_map/<name>/
        aircraft: f16                #   any JSBSim aircraft; the import keys of a jsbsim: study apply
        altitude_ft: 0:40000:5000    #   a list or LO:HI:STEP
        mach: [0.6, 0.9, 1.2]
        de_deg: [0]
        predictor: full              #   full (JSBSim's own model, default), file (the extracted file) or both
        da_max_deg: 40               #   the aileron side da > 0 up to this
        degree: 5
        gravity: true                #   gravity-dominance test, gravity_margin_deg (2) below the prediction
        check_every: 4               #   native onset search at every 4th condition (0: none) ...
        check: [[20000, 1.2]]        #   ... and at these conditions of the grid
        scan_step_deg: 4.0           #   the native onset search's scan and refinement, t_end_s
        bisection_tol_deg: 0.5
    import_table:                    # optional (studies may then be left out): pss.campaign.import_table
      aircraft: wheel                #   every aircraft of the installed jsbsim wheel, or a list of names
      conditions:                    #   optional overrides of pss.campaign.import_table.CONDITIONS
        c172p: {altitude_ft: 5000, mach: 0.15, options: ["--fuel-pct", "50"]}
      timeout_s: 60                  #   each import in its own process, killed (hung) after this
      step_check: true               #   false: --no-step-check on every import
      generic_too: true              #   the shipped-adapter aircraft also through the generic adapter
      follow_advice: true            #   a refusal advising --throttle 1 is retried once with it
      workers: 1                     #   imports at a time; tables/import_table.*, resumable per row
"""

from __future__ import annotations

import hashlib
import math
import re
import types
import typing
from pathlib import Path, PurePath
from typing import Any, Literal

from pydantic import (BaseModel, ConfigDict, Field, ValidationInfo, ValidationError, field_validator,
                      model_validator)

from ..core.errors import PssError
from ..suggest import did_you_mean
from ..airplane_file import AirplaneFileError, builtin_names, load_airplane
from ..core.simulate.onset import scan_grid
from ..simulators import DEFAULT_CHECKS, NAMES as SIMULATOR_NAMES
from ..yaml_io import excerpt, load_yaml

MODELS = DEFAULT_CHECKS  # the checks of a study that names none
#: every check a campaign may name: a simulator of :data:`pss.simulators.SIMULATORS`
Check = Literal[SIMULATOR_NAMES]
SCHEMA_VERSION = 1        # campaign files may say `schema_version: 1`; any other value is refused
MAX_ANGLE_DEG = 90.0      # control deflections and aileron ranges, deg
MIN_ANGLE_STEP_DEG = 1e-3  # any *_tol_deg / *_step_deg: smaller rounds to nothing (keys round to 1e-9 deg)
MIN_DT_OUT_S = 1e-3       # output spacing: 600 s / 1e-3 s = 6e5 samples per case at most
DEFAULT_MAX_RUNS = 20_000  # declared cases + onset searches of one campaign (raise with max_runs:)


class CampaignError(PssError, ValueError):
    """A campaign that cannot be run; the message names the file, the key path and the value."""


_STRICT = ConfigDict(extra="forbid", allow_inf_nan=False, frozen=True)


def _number(v: Any) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ValueError(f"must be a number, got {v!r}")
    if not math.isfinite(v):
        raise ValueError(f"must be finite, got {v!r}")
    return float(v)


def _number_list(v: Any) -> tuple[float, ...]:
    items = v if isinstance(v, (list, tuple)) else [v]
    if not items:
        raise ValueError("must not be empty")
    return tuple(_number(x) for x in items)


def _scalar_kinds(annotation) -> set:
    """The scalar types a field accepts: {float}, {int}, {bool}, {str}, or empty (anything else)."""
    origin = typing.get_origin(annotation)
    if origin in (typing.Union, types.UnionType):
        out: set = set()
        for a in typing.get_args(annotation):
            if a is not type(None):
                k = _scalar_kinds(a)
                if not k:
                    return set()
                out |= k
        return out
    if origin is Literal:
        return {type(a) for a in typing.get_args(annotation)}
    return {annotation} if annotation in (float, int, bool, str) else set()


def _strict_scalar(cls, v, info: ValidationInfo):
    """No silent coercion: '2' is not a number, 5.0 is not an integer, 'no' is not a bool."""
    field = cls.model_fields.get(info.field_name)
    if v is None or field is None:
        return v
    kinds = _scalar_kinds(field.annotation)
    if not kinds:
        return v
    if kinds == {bool} and not isinstance(v, bool):
        raise ValueError(f"must be true or false, got {excerpt(v)}")
    if kinds == {str} and not isinstance(v, str):
        raise ValueError(f"must be text, got {excerpt(v)}")
    if kinds == {int} and (isinstance(v, bool) or not isinstance(v, int)):
        raise ValueError(f"must be a whole number, got {excerpt(v)}")
    if kinds <= {int, float} and float in kinds and (isinstance(v, bool) or not isinstance(v, (int, float))):
        raise ValueError(f"must be a number, got {excerpt(v)}")
    return v


def _check_steps(model: BaseModel) -> None:
    """Every ``*_tol_deg`` / ``*_step_deg`` has a physical lower bound (an onset search must end)."""
    for name in type(model).model_fields:
        v = getattr(model, name)
        if name.endswith(("_tol_deg", "_step_deg")) and isinstance(v, (int, float)) and v < MIN_ANGLE_STEP_DEG:
            raise ValueError(f"{name} must be at least {MIN_ANGLE_STEP_DEG:g} deg, got {v!r}")


class InputShape(BaseModel):
    """Aileron input shape; elevator and rudder are held constant from t = 0 (as in the paper)."""

    model_config = _STRICT
    shape: Literal["constant", "pulse"] = "constant"
    duration_s: float | None = Field(default=None, gt=0)

    _strict = field_validator("*", mode="before")(classmethod(_strict_scalar))

    @model_validator(mode="after")
    def _duration(self):
        if self.shape == "pulse" and self.duration_s is None:
            raise ValueError("a pulse needs duration_s")
        if self.shape == "constant" and self.duration_s is not None:
            raise ValueError("duration_s is only for shape: pulse")
        return self

    @property
    def pulse_s(self) -> float | None:
        return self.duration_s if self.shape == "pulse" else None


class CertifiedEnvelope(BaseModel):
    """A study's certified no-jump envelope: at each de the largest A with |da| <= A certified."""

    model_config = _STRICT
    de_deg: tuple[float, ...] | None = None
    level: tuple[Literal["basic", "unique"], ...] = ("basic",)
    da_max_deg: float | None = Field(default=None, gt=0, le=MAX_ANGLE_DEG)
    tol_deg: float = Field(default=0.5, gt=0, le=5)
    max_pieces: int = Field(default=300, ge=1, le=100_000)

    _lists = field_validator("de_deg", mode="before")(lambda v: v if v is None else _number_list(v))
    _strict = field_validator("*", mode="before")(classmethod(_strict_scalar))

    @field_validator("level", mode="before")
    @classmethod
    def _levels(cls, v):
        items = [v] if isinstance(v, str) else v
        if not isinstance(items, (list, tuple)) or not items:
            raise ValueError(f"must be basic, unique or a list of them, got {excerpt(v)}")
        for x in items:
            if x not in ("basic", "unique"):
                raise ValueError(f"must be basic, unique or a list of them, got {excerpt(x)}")
        if len(set(items)) != len(items):
            raise ValueError(f"duplicate levels in {excerpt(v)}")
        return tuple(items)

    @model_validator(mode="after")
    def _physical(self):
        _check_steps(self)
        for x in self.de_deg or ():
            if abs(x) > MAX_ANGLE_DEG:
                raise ValueError(f"de_deg: {x!r} deg is beyond the physical range "
                                 f"[-{MAX_ANGLE_DEG:g}, {MAX_ANGLE_DEG:g}] deg")
        if self.de_deg is not None and len(set(self.de_deg)) != len(self.de_deg):
            raise ValueError(f"de_deg: duplicate values in {list(self.de_deg)}")
        if self.da_max_deg is not None and self.tol_deg >= self.da_max_deg:
            raise ValueError(f"tol_deg ({self.tol_deg!r}) must be below da_max_deg ({self.da_max_deg!r})")
        return self

class Window(BaseModel):
    """Manoeuvre window: it ends at the first of ``time_s`` and |phi| reaching ``bank_deg``."""

    model_config = _STRICT
    time_s: float | None = Field(default=None, gt=0)
    bank_deg: float | None = Field(default=None, gt=0)

    _strict = field_validator("*", mode="before")(classmethod(_strict_scalar))


class Claim(BaseModel):
    """One claim of the paper about a study: a case's verdict, or the critical aileron's range."""

    model_config = _STRICT
    text: str = Field(min_length=1)
    da_deg: float | None = None
    de_deg: float | None = None
    jump: bool | None = None
    onset_s: tuple[float, float] | None = None
    critical_da_deg: tuple[float, float] | None = None
    calibrated_by: tuple[str, ...] = ()
    assumption: str = ""

    _strict = field_validator("*", mode="before")(classmethod(_strict_scalar))

    @field_validator("calibrated_by", mode="before")
    @classmethod
    def _names(cls, v):
        return [v] if isinstance(v, str) else v

    @field_validator("critical_da_deg", "onset_s", mode="before")
    @classmethod
    def _pair(cls, v):
        if v is None:
            return v
        if not isinstance(v, (list, tuple)) or len(v) != 2:
            raise ValueError(f"must be [LOW, HIGH], got {v!r}")
        lo, hi = (_number(x) for x in v)
        if not 0 <= lo <= hi:
            raise ValueError(f"must be 0 <= LOW <= HIGH, got {v!r}")
        return lo, hi

    @model_validator(mode="after")
    def _kind(self):
        case = self.da_deg is not None or self.jump is not None
        if case == (self.critical_da_deg is not None):
            raise ValueError("a claim is either a case claim (da_deg and jump) or a critical claim "
                             "(critical_da_deg), not both or neither")
        if case and (self.da_deg is None or self.jump is None):
            raise ValueError("a case claim needs both da_deg and jump")
        if self.onset_s is not None and not self.jump:
            raise ValueError("onset_s is only for a case claim with jump: true")
        return self

    @property
    def kind(self) -> str:
        return "case" if self.critical_da_deg is None else "critical"


class JSBSimTrim(BaseModel):
    """Trim options of an import (:class:`pss.jsbsim_bridge.native.TrimOptions`; the same as ``pss
    import-jsbsim --gamma-deg/--throttle/--afterburner/--fuel-pct/--pointmass-lb``)."""

    model_config = _STRICT
    gamma_deg: float = Field(default=0.0, ge=-30, le=30)    # flight-path angle (negative: descending)
    throttle: float | None = Field(default=None, ge=0, le=2)  # fixed throttle, speed hold on (None: trimmed)
    afterburner: bool = False                                 # fixed at full afterburner (instead of throttle)
    fuel_pct: float | None = Field(default=None, ge=0, le=100)
    pointmass_lb: dict[int, float] = Field(default_factory=dict)  # point mass index -> weight, lb

    _strict = field_validator("gamma_deg", "throttle", "afterburner", "fuel_pct",
                              mode="before")(classmethod(_strict_scalar))

    @field_validator("pointmass_lb", mode="before")
    @classmethod
    def _masses(cls, v):
        if not isinstance(v, dict):
            raise ValueError(f"must map point mass indices to weights in lb ({{0: 180}}), got {excerpt(v)}")
        out = {}
        for k, w in v.items():
            if isinstance(k, str) and k.isdigit():  # a mapping read back from JSON
                k = int(k)
            if isinstance(k, bool) or not isinstance(k, int) or not 0 <= k < 1000:
                raise ValueError(f"point mass index must be a whole number 0 .. 999, got {excerpt(k)}")
            w = _number(w)
            if not 0 <= w < 1e7:
                raise ValueError(f"point mass {k}: weight must be 0 .. 1e7 lb, got {w!r}")
            out[k] = w
        return out

    @model_validator(mode="after")
    def _one_throttle(self):
        if self.afterburner and self.throttle is not None:
            raise ValueError("give throttle or afterburner: true, not both")
        return self

    def options(self, aircraft: str, root: str | None):
        """The import's :class:`~pss.jsbsim_bridge.native.TrimOptions` (afterburner resolved per aircraft)."""
        from ..jsbsim_bridge.native import TrimOptions
        from ..jsbsim_bridge.surfaces import afterburner_throttle

        throttle = afterburner_throttle(aircraft, root) if self.afterburner else self.throttle
        return TrimOptions(gamma_deg=self.gamma_deg, throttle=throttle, fuel_pct=self.fuel_pct,
                           pointmass_lb=tuple(sorted(self.pointmass_lb.items())))


class JSBSimImport(BaseModel):
    """How a JSBSim aircraft is imported (every key optional): the adapter or the generic import's
    surface ranges and inputs, a user's own JSBSim root, the Appendix-B grid and the trim options."""

    model_config = _STRICT
    adapter: str | None = None       # adapter name or YAML path (relative to the campaign file)
    alpha_deg: str = "-10:40:2"      # Appendix-B grid LO:HI:STEP, deg
    root: str | None = None          # a user's own JSBSim root (relative to the campaign file)
    generic: bool = False            # the generic adapter even where a shipped one exists
    surface_deg: dict[str, tuple[float, float]] = Field(default_factory=dict)  # PROP: [MIN, MAX] deg
    set: dict[str, float] = Field(default_factory=dict)  # PROP: VALUE set after loading (missing inputs)
    trim: JSBSimTrim = JSBSimTrim()

    _strict = field_validator("adapter", "alpha_deg", "root", "generic",
                              mode="before")(classmethod(_strict_scalar))

    @field_validator("alpha_deg")
    @classmethod
    def _grid(cls, v):
        from ..jsbsim_bridge.importer import _parse_grid

        try:
            _parse_grid(v)
        except (ValueError, TypeError) as err:
            raise ValueError(f"must be LO:HI:STEP in degrees ({err})") from None
        return v

    @field_validator("surface_deg", mode="before")
    @classmethod
    def _surfaces(cls, v):
        if not isinstance(v, dict):
            raise ValueError(f"must map surface properties to [MIN, MAX] in deg, got {excerpt(v)}")
        out = {}
        for prop, rng in v.items():
            if not isinstance(prop, str) or not re.fullmatch(r"[A-Za-z0-9_\-/\[\]\.]+", prop):
                raise ValueError(f"must name a JSBSim property (fcs/left-aileron-pos-norm), got {excerpt(prop)}")
            if not isinstance(rng, (list, tuple)) or len(rng) != 2:
                raise ValueError(f"{prop}: must be [MIN, MAX] in deg, got {excerpt(rng)}")
            lo, hi = (_number(x) for x in rng)
            if not -MAX_ANGLE_DEG <= lo < hi <= MAX_ANGLE_DEG:
                raise ValueError(f"{prop}: must be -90 <= MIN < MAX <= 90 deg, got {excerpt(rng)}")
            out[prop] = (lo, hi)
        return out

    @field_validator("set", mode="before")
    @classmethod
    def _props(cls, v):
        if not isinstance(v, dict):
            raise ValueError(f"must map JSBSim properties to numbers, got {excerpt(v)}")
        for prop in v:
            if not isinstance(prop, str) or not re.fullmatch(r"[A-Za-z0-9_\-/\[\]\.]+", prop):
                raise ValueError(f"must name a JSBSim property, got {excerpt(prop)}")
        return {k: _number(x) for k, x in v.items()}

    @model_validator(mode="after")
    def _generic_keys(self):
        if self.adapter is not None and (self.surface_deg or self.set or self.generic):
            raise ValueError("surface_deg, set and generic belong to the generic import; with an adapter file, "
                             "state surfaces and init_properties in it")
        return self

    def import_options(self, aircraft: str, base_dir: Path | None) -> dict:
        """Keywords of :func:`pss.import_jsbsim` beyond the condition (paths resolved against the
        campaign file's folder)."""
        root = None if self.root is None else str(_resolve(self.root, base_dir))
        return dict(jsbsim_root=root, generic=self.generic, surface_deg=dict(self.surface_deg) or None,
                    set_props=dict(self.set) or None, trim=self.trim.options(aircraft, root))

    def _extra_key(self) -> str:
        """'' for the defaults, else a hash of every import option (part of the imported file's name)."""
        d = self.model_dump(mode="json", include=set(JSBSimImport.model_fields))
        if d == JSBSimImport().model_dump(mode="json"):
            return ""
        import json

        legacy = {k: v for k, v in d.items() if k not in ("adapter", "alpha_deg")}
        if legacy == {k: v for k, v in JSBSimImport().model_dump(mode="json").items()
                      if k not in ("adapter", "alpha_deg")}:  # the names of files imported before these keys
            return hashlib.sha256(f"{self.adapter}|{self.alpha_deg}".encode()).hexdigest()[:8]
        return hashlib.sha256(json.dumps(d, sort_keys=True).encode()).hexdigest()[:8]


def _resolve(path: str, base_dir: Path | None) -> Path:
    p = Path(path)
    return p if p.is_absolute() or base_dir is None else base_dir / p


class JSBSimSource(JSBSimImport):
    """A JSBSim aircraft (the wheel's, or of ``root``) at one flight condition, imported at plan time:
    through its shipped adapter, the given ``adapter``, or else the generic import."""

    aircraft: str = Field(min_length=1)
    altitude_ft: float = Field(ge=-1000, le=100000)
    mach: float = Field(gt=0.05, lt=5)

    _strict2 = field_validator("aircraft", "altitude_ft", "mach", mode="before")(classmethod(_strict_scalar))

    @field_validator("aircraft")
    @classmethod
    def _aircraft(cls, v):
        if not re.fullmatch(r"[A-Za-z0-9_\-]+", v):
            raise ValueError(f"must be a JSBSim aircraft name (letters, digits, _ and -), got {excerpt(v)}")
        return v

    @property
    def uses_adapter(self) -> bool:
        """True when a shipped or given adapter file is used (else: the generic import)."""
        from ..jsbsim_bridge.native import adapter_names

        return self.adapter is not None or (not self.generic and self.root is None
                                            and self.aircraft in adapter_names())

    @property
    def ref(self) -> str:
        """The airplane reference this source stands for in a study (and its imported file's stem)."""
        stem = f"{self.aircraft}_h{self.altitude_ft:g}_M{self.mach:g}".replace(".", "p").replace("-", "m")
        extra = self._extra_key()
        return "jsbsim_" + stem + (f"_{extra}" if extra else "")


class Settings(BaseModel):
    """Run settings; every field may be overridden per study."""

    model_config = _STRICT
    checks: tuple[Check, ...] = MODELS
    input: InputShape = InputShape()
    t_end_s: float = Field(default=10.0, gt=0, le=600)
    window_s: float | None = Field(default=None, gt=0)
    window: Window | None = None
    scan_step_deg: float = Field(default=1.0, gt=0, le=30)
    # ge: a tolerance finer than 0.001 deg rounds towards the 1e-9-deg resolution of the job keys
    bisection_tol_deg: float = Field(default=0.1, gt=0, le=5)  # lower bound: _check_steps
    degree: Literal[5, 9] = 5
    dt_out_s: float = Field(default=0.02, gt=0, le=1)
    agreement_tol_deg: float = Field(default=2.0, gt=0)

    _strict = field_validator("*", mode="before")(classmethod(_strict_scalar))

    @model_validator(mode="after")
    def _physical(self):
        _check_steps(self)
        if self.dt_out_s < MIN_DT_OUT_S:
            raise ValueError(f"dt_out_s must be at least {MIN_DT_OUT_S:g} s, got {self.dt_out_s!r}")
        if self.agreement_tol_deg > MAX_ANGLE_DEG:
            raise ValueError(f"agreement_tol_deg must be at most {MAX_ANGLE_DEG:g} deg, "
                             f"got {self.agreement_tol_deg!r}")
        return self

    @field_validator("checks", mode="before")
    @classmethod
    def _checks(cls, v):
        if isinstance(v, str):
            v = [v]
        if isinstance(v, (list, tuple)) and not v:
            raise ValueError("must name at least one check")
        if isinstance(v, (list, tuple)) and len(set(v)) != len(v):
            raise ValueError(f"duplicate checks in {v!r}")
        return v

    @model_validator(mode="after")
    def _window(self):
        if self.window_s is not None and self.window is not None:
            raise ValueError(f"give window: {{time_s: ...}} or the older window_s, not both "
                             f"(window_s: {self.window_s}, window: {self.window.model_dump()})")
        if self.window_s is not None and self.window_s > self.t_end_s:
            raise ValueError(f"window_s ({self.window_s}) must not exceed t_end_s ({self.t_end_s})")
        if self.window is not None and self.window.time_s is not None and self.window.time_s > self.t_end_s:
            raise ValueError(f"window.time_s ({self.window.time_s}) must not exceed t_end_s ({self.t_end_s})")
        if self.bisection_tol_deg > self.scan_step_deg:
            raise ValueError(f"bisection_tol_deg ({self.bisection_tol_deg}) must not exceed scan_step_deg "
                             f"({self.scan_step_deg})")
        return self

    @property
    def window_time_s(self) -> float:
        """End of the manoeuvre window in time, s (the run's end when not given)."""
        if self.window is not None and self.window.time_s is not None:
            return self.window.time_s
        return self.t_end_s if self.window_s is None else self.window_s

    @property
    def window_bank_deg(self) -> float | None:
        """|phi| ending the manoeuvre window, deg, or None (not used)."""
        return None if self.window is None else self.window.bank_deg


_SETTING_KEYS = tuple(Settings.model_fields)


class Study(BaseModel):
    """One airplane at a set of (de, dr) settings."""

    model_config = _STRICT
    name: str
    airplane: str | None = None
    jsbsim: JSBSimSource | None = None
    de_deg: tuple[float, ...] = (0.0,)
    dr_deg: tuple[float, ...] = (0.0,)
    da_range_deg: tuple[float, float] = (-30.0, 30.0)
    cases_da_deg: tuple[float, ...] = ()
    critical: bool = True
    elevator_summary_de_deg: tuple[float, ...] = ()
    boundary_de_deg: tuple[float, float] | None = None
    certified_envelope: CertifiedEnvelope | None = None
    paper: str = ""
    claims: tuple[Claim, ...] = ()
    airplane_set: str | None = None  # label: claims are counted per set, side by side, in the report
    # the PSS predictions: "file" (the airplane file's equations, always) and, for an airplane imported from
    # JSBSim, "full" (its full model: pss.jsbsim_bridge.full_model_predictor), against which jsbsim_native is judged
    predictor: tuple[Literal["file", "full"], ...] = ("file",)
    # the error budget of each de (pss.jsbsim_bridge.full_model_budget, as `pss error-budget`): needs predictor full
    error_budget: bool = False
    # per-study overrides of Settings (None: use the campaign's settings)
    checks: tuple[Check, ...] | None = None
    input: InputShape | None = None
    t_end_s: float | None = Field(default=None, gt=0, le=600)
    window_s: float | None = Field(default=None, gt=0)
    window: Window | None = None
    scan_step_deg: float | None = Field(default=None, gt=0, le=30)
    bisection_tol_deg: float | None = Field(default=None, gt=0, le=5)
    degree: Literal[5, 9] | None = None
    dt_out_s: float | None = Field(default=None, gt=0, le=1)
    agreement_tol_deg: float | None = Field(default=None, gt=0)

    _lists = field_validator("de_deg", "dr_deg", "cases_da_deg", "elevator_summary_de_deg",
                             mode="before")(lambda v: () if v == [] else _number_list(v))
    _strict = field_validator("*", mode="before")(classmethod(_strict_scalar))

    @model_validator(mode="after")
    def _source(self):
        both = self.jsbsim is not None and self.airplane not in (None, self.jsbsim.ref)  # ref: a dumped study
        if both or (self.airplane is None and self.jsbsim is None):
            raise ValueError("give either airplane: (a file or built-in name) or jsbsim: {aircraft: ..., "
                             "altitude_ft: ..., mach: ...}, " + ("not both" if self.jsbsim else "got neither"))
        if self.jsbsim is not None:
            object.__setattr__(self, "airplane", self.jsbsim.ref)  # the key of the imported airplane
        return self

    @model_validator(mode="after")
    def _physical(self):
        _check_steps(self)
        if not self.de_deg or not self.dr_deg:
            raise ValueError("de_deg and dr_deg must each hold at least one value "
                             f"(got de_deg = {list(self.de_deg)}, dr_deg = {list(self.dr_deg)})")
        for key in ("de_deg", "dr_deg", "da_range_deg", "cases_da_deg", "elevator_summary_de_deg",
                    "boundary_de_deg"):
            for x in getattr(self, key) or ():
                if abs(x) > MAX_ANGLE_DEG:
                    raise ValueError(f"{key}: {x!r} deg is beyond the physical range "
                                     f"[-{MAX_ANGLE_DEG:g}, {MAX_ANGLE_DEG:g}] deg")
        return self

    def declared_runs(self, base: "Settings") -> int:
        """Cases (one per check) plus onset searches (one per side and check) this study asks for."""
        st = self.settings(base)
        sides = (1 if self.critical else 0) * 2
        return len(self.de_deg) * len(self.dr_deg) * (len(self.cases_da_deg) + sides) * len(st.checks)

    @field_validator("name", "airplane_set")
    @classmethod
    def _name(cls, v):
        if v is not None and not re.fullmatch(r"[A-Za-z0-9_\-]+", v):
            raise ValueError(f"must use only letters, digits, _ and -, got {v!r}")
        return v

    @field_validator("da_range_deg", "boundary_de_deg", mode="before")
    @classmethod
    def _range(cls, v):
        if v is None:
            return v
        if not isinstance(v, (list, tuple)) or len(v) != 2:
            raise ValueError(f"must be [LOW, HIGH] in degrees, got {v!r}")
        lo, hi = (_number(x) for x in v)
        if not lo < hi:
            raise ValueError(f"LOW must be below HIGH, got {v!r}")
        return lo, hi

    @field_validator("checks", mode="before")
    @classmethod
    def _checks(cls, v):
        return Settings._checks(v)

    @field_validator("predictor", mode="before")
    @classmethod
    def _predictor(cls, v):
        v = [v] if isinstance(v, str) else v
        if not isinstance(v, (list, tuple)) or "file" not in v or len(set(v)) != len(v):
            raise ValueError(f"must list \"file\" and optionally \"full\", each once (e.g. [file, full]), got {v!r}")
        return tuple(v)

    @model_validator(mode="after")
    def _cases_in_range(self):
        lo, hi = self.da_range_deg
        for da in self.cases_da_deg:
            if not lo <= da <= hi:
                raise ValueError(f"cases_da_deg value {da} is outside da_range_deg {list(self.da_range_deg)}")
        for i, c in enumerate(self.claims):
            if c.kind == "case":
                if c.da_deg not in self.cases_da_deg:
                    raise ValueError(f"claims[{i}]: da_deg {c.da_deg} is not one of cases_da_deg "
                                     f"{list(self.cases_da_deg)}")
                if c.de_deg is None and len(self.de_deg) > 1:
                    raise ValueError(f"claims[{i}]: the study has several de_deg; say which (de_deg)")
                if c.de_deg is not None and c.de_deg not in self.de_deg:
                    raise ValueError(f"claims[{i}]: de_deg {c.de_deg} is not one of de_deg {list(self.de_deg)}")
            elif not self.critical:
                raise ValueError(f"claims[{i}]: a critical claim needs critical: true (an onset search)")
        return self

    def check_scan(self, st: "Settings") -> None:
        """Raise ``ValueError`` if this study's onset scan grid would be enormous (pss.core.simulate.onset)."""
        if not self.critical:
            return

        lo, hi = self.da_range_deg
        step = math.radians(st.scan_step_deg)
        for mag in (hi, -lo):
            if mag > 0:
                scan_grid(0.0, math.radians(mag), step)

    def settings(self, base: Settings) -> Settings:
        """The campaign settings with this study's overrides applied (validated again as a whole)."""
        over = {k: getattr(self, k) for k in _SETTING_KEYS if getattr(self, k) is not None}
        merged = {**base.model_dump(), **over}
        if "window_s" in over and "window" not in over:  # a study's window_s replaces the base window
            merged["window"] = None
        if "window" in over and "window_s" not in over:
            merged["window_s"] = None
        return Settings.model_validate(merged)


class Ensemble(BaseModel):
    """An ensemble of one calibrated airplane (pss.ensemble.run.run_ensemble), declared by a campaign."""

    model_config = _STRICT
    airplane: str
    n: int = Field(ge=1, le=1_000_000)
    seed: int = Field(default=1, ge=0)
    jsbsim: int = Field(default=0, ge=0, le=100_000)
    critical: int = Field(default=0, ge=0, le=100_000)
    chunk: int = Field(default=32, ge=1, le=4096)
    prior: str = "fighter_1970s"
    workers: int | None = Field(default=None, ge=1, le=1024)
    name: str | None = None

    _strict = field_validator("*", mode="before")(classmethod(_strict_scalar))

    @field_validator("airplane")
    @classmethod
    def _calibrated(cls, v):
        from ..calibration import SPECS

        if v not in SPECS:
            raise ValueError(f"ensembles exist for the calibrated airplanes {', '.join(SPECS)}, got {excerpt(v)}")
        return v

    @field_validator("name")
    @classmethod
    def _folder(cls, v):
        return Study._name(v)

    @property
    def folder(self) -> str:
        return self.name or f"{self.airplane}_n{self.n}_seed{self.seed}"


def grid_values(v: Any, what: str = "a number") -> tuple[float, ...]:
    """A number, a list of numbers, or "LO:HI:STEP" (both ends included when on the step) -> sorted
    distinct values."""
    if isinstance(v, str):
        parts = v.split(":")
        try:
            lo, hi, step = (float(x) for x in parts) if len(parts) == 3 else (None, None, None)
        except ValueError:
            lo = None
        if lo is None or not all(math.isfinite(x) for x in (lo, hi, step)) or step <= 0 or hi < lo:
            raise ValueError(f"must be {what}, a list of them, or LO:HI:STEP with LO <= HI and STEP > 0, "
                             f"got {excerpt(v)}")
        n = int(math.floor((hi - lo) / step + 1e-9)) + 1
        if n > 1000:
            raise ValueError(f"{excerpt(v)} gives {n} values, more than 1000")
        vals = [round(lo + i * step, 9) for i in range(n)]
    else:
        vals = list(_number_list(v))
    if len(set(vals)) != len(vals):
        raise ValueError(f"duplicate values in {excerpt(v)}")
    return tuple(sorted(vals))


class JumpMap(JSBSimImport):
    """A jump map (pss.campaign.jump_map): the predicted critical aileron of one JSBSim aircraft over
    altitude x Mach, the stop beside it, trim failures and gravity dominance marked, the native onset
    checked at a sample of the conditions. The import keys are those of a ``jsbsim:`` study."""

    name: str
    aircraft: str = Field(min_length=1)
    altitude_ft: tuple[float, ...]
    mach: tuple[float, ...]
    de_deg: tuple[float, ...] = (0.0,)
    predictor: Literal["full", "file", "both"] = "full"
    da_max_deg: float = Field(default=40.0, gt=0, le=MAX_ANGLE_DEG)
    degree: Literal[5, 9] = 5
    gravity: bool = True
    gravity_margin_deg: float = Field(default=2.0, ge=0, le=30)
    check_every: int = Field(default=0, ge=0, le=100_000)
    check: tuple[tuple[float, float], ...] = ()
    scan_step_deg: float = Field(default=4.0, gt=0, le=30)
    bisection_tol_deg: float = Field(default=0.5, gt=0, le=5)
    t_end_s: float = Field(default=10.0, gt=0, le=600)
    max_conditions: int = Field(default=2000, ge=1)

    _strict2 = field_validator("name", "aircraft", "predictor", "da_max_deg", "degree", "gravity", "gravity_margin_deg",
                               "check_every", "scan_step_deg", "bisection_tol_deg", "t_end_s", "max_conditions",
                               mode="before")(classmethod(_strict_scalar))

    @field_validator("name")
    @classmethod
    def _name(cls, v):
        return Study._name(v)

    @field_validator("aircraft")
    @classmethod
    def _aircraft(cls, v):
        return JSBSimSource._aircraft(v)

    @field_validator("altitude_ft", mode="before")
    @classmethod
    def _alts(cls, v):
        vals = grid_values(v, "an altitude in ft")
        bad = [x for x in vals if not -1000 <= x <= 100000]
        if bad:
            raise ValueError(f"altitudes must be -1000 .. 100000 ft, got {bad[0]!r}")
        return vals

    @field_validator("mach", mode="before")
    @classmethod
    def _machs(cls, v):
        vals = grid_values(v, "a Mach number")
        bad = [x for x in vals if not 0.05 < x < 5]
        if bad:
            raise ValueError(f"Mach numbers must be above 0.05 and below 5, got {bad[0]!r}")
        return vals

    @field_validator("de_deg", mode="before")
    @classmethod
    def _des(cls, v):
        vals = grid_values(v, "an elevator angle in deg")
        bad = [x for x in vals if abs(x) > MAX_ANGLE_DEG]
        if bad:
            raise ValueError(f"{bad[0]!r} deg is beyond the physical range [-90, 90] deg")
        return vals

    @field_validator("check", mode="before")
    @classmethod
    def _check(cls, v):
        if not isinstance(v, (list, tuple)):
            raise ValueError(f"must be a list of [ALTITUDE_FT, MACH] pairs, got {excerpt(v)}")
        out = []
        for item in v:
            if not isinstance(item, (list, tuple)) or len(item) != 2:
                raise ValueError(f"each entry must be [ALTITUDE_FT, MACH], got {excerpt(item)}")
            out.append((_number(item[0]), _number(item[1])))
        return tuple(out)

    @model_validator(mode="after")
    def _consistent(self):
        _check_steps(self)
        if self.bisection_tol_deg > self.scan_step_deg:
            raise ValueError(f"bisection_tol_deg ({self.bisection_tol_deg}) must not exceed scan_step_deg "
                             f"({self.scan_step_deg})")
        n = len(self.altitude_ft) * len(self.mach)
        if n > self.max_conditions:
            raise ValueError(f"the grid has {n} conditions (altitude x Mach), above max_conditions = "
                             f"{self.max_conditions}; set max_conditions: {n} if you mean it")
        for h, m in self.check:
            if h not in self.altitude_ft or m not in self.mach:
                raise ValueError(f"check: [{h:g}, {m:g}] is not a condition of the grid (altitude_ft "
                                 f"{list(self.altitude_ft)}, mach {list(self.mach)})")
        return self

    def source(self, altitude_ft: float, mach: float) -> JSBSimSource:
        """The ``jsbsim:`` source of one condition (paths as written, relative to the campaign file)."""
        d = self.model_dump(include=set(JSBSimImport.model_fields))
        return JSBSimSource.model_validate({**d, "aircraft": self.aircraft, "altitude_ft": altitude_ft,
                                            "mach": mach})


#: the options of ``pss import-jsbsim`` an ``import_table:`` condition may add (no output or input paths)
IMPORT_OPTIONS = ("--surface-deg", "--set", "--gamma-deg", "--throttle", "--afterburner", "--glide", "--fuel-pct",
                  "--pointmass-lb", "--no-step-check", "--linear", "--alpha-deg", "--without-rate-terms")


class ImportCondition(BaseModel):
    """The condition one aircraft of an ``import_table:`` block is imported at."""

    model_config = _STRICT
    altitude_ft: float = Field(ge=-1000, le=100000)
    mach: float = Field(gt=0, lt=5)
    options: tuple[str, ...] = ()

    _strict2 = field_validator("altitude_ft", "mach", mode="before")(classmethod(_strict_scalar))

    @field_validator("options", mode="before")
    @classmethod
    def _options(cls, v):
        if not isinstance(v, (list, tuple)) or not all(isinstance(x, str) for x in v):
            raise ValueError(f"must be a list of pss import-jsbsim options (strings), got {excerpt(v)}")
        for x in v:
            if x.startswith("--") and x.split("=", 1)[0] not in IMPORT_OPTIONS:
                raise ValueError(f"option {excerpt(x)} is not one a condition may give (allowed: "
                                 f"{', '.join(IMPORT_OPTIONS)})")
        if v and not v[0].startswith("--"):
            raise ValueError(f"must start with an option (--NAME), got {excerpt(v[0])}")
        return tuple(v)


class ImportTable(BaseModel):
    """The import table (pss.campaign.import_table): ``pss import-jsbsim`` on each aircraft, one process
    each, tabulated with its outcome."""

    model_config = _STRICT
    aircraft: Literal["wheel"] | tuple[str, ...] = "wheel"
    conditions: dict[str, ImportCondition] = {}
    timeout_s: float = Field(default=60.0, gt=0, le=3600)
    step_check: bool = True
    generic_too: bool = True
    follow_advice: bool = True
    workers: int = Field(default=1, ge=1, le=64)

    _strict2 = field_validator("timeout_s", "step_check", "generic_too", "follow_advice", "workers",
                               mode="before")(classmethod(_strict_scalar))

    @field_validator("aircraft", mode="before")
    @classmethod
    def _aircraft(cls, v):
        if v == "wheel":
            return v
        if not isinstance(v, (list, tuple)) or not v:
            raise ValueError(f"must be \"wheel\" or a non-empty list of JSBSim aircraft, got {excerpt(v)}")
        bad = [a for a in v if not isinstance(a, str)]
        if bad:
            raise ValueError(f"must be a list of JSBSim aircraft names, got {excerpt(bad[0])}")
        out = tuple(JSBSimSource._aircraft(a) for a in v)
        if len(set(out)) != len(out):
            raise ValueError(f"duplicate aircraft in {excerpt(v)}")
        return out


class Campaign(BaseModel):
    model_config = _STRICT
    name: str
    title: str = ""
    description: str = ""
    output: str | None = None
    settings: Settings = Settings()
    studies: tuple[Study, ...] = ()
    ensemble: tuple[Ensemble, ...] = ()
    jump_map: tuple[JumpMap, ...] = ()
    import_table: ImportTable | None = None
    schema_version: int = SCHEMA_VERSION
    max_runs: int = Field(default=DEFAULT_MAX_RUNS, ge=1)

    _strict = field_validator("*", mode="before")(classmethod(_strict_scalar))

    @field_validator("name")
    @classmethod
    def _name(cls, v):
        return Study._name(v)

    @field_validator("schema_version")
    @classmethod
    def _version(cls, v):
        if v != SCHEMA_VERSION:
            raise ValueError(f"this pss reads campaign files of schema version {SCHEMA_VERSION}, got {v!r}; "
                             "see the README's campaign section for the current keys")
        return v

    @field_validator("output")
    @classmethod
    def _output(cls, v):
        if v is None:
            return v
        p = PurePath(v)
        if not v.strip() or p.is_absolute() or ".." in p.parts or "\x00" in v:
            raise ValueError("must be a relative folder below the current directory, without '..' "
                             f"(give another place with --out), got {excerpt(v)}")
        return v

    @model_validator(mode="after")
    def _size(self):
        try:
            n = sum(s.declared_runs(self.settings) for s in self.studies)
        except ValidationError:
            return self  # reported by _unique
        if n > self.max_runs:
            raise ValueError(f"the campaign declares {n} runs (cases x checks + onset searches), above "
                             f"max_runs = {self.max_runs}; set max_runs: {n} at the top of the file if "
                             "you mean it")
        return self

    @field_validator("ensemble", mode="before")
    @classmethod
    def _ensembles(cls, v):
        if isinstance(v, dict):  # one ensemble may be given as a mapping
            return [v]
        if not isinstance(v, (list, tuple)):
            raise ValueError(f"must be a list of ensembles ({{airplane: A, n: 64}}), got {excerpt(v)}")
        return v

    @field_validator("jump_map", mode="before")
    @classmethod
    def _maps(cls, v):
        if isinstance(v, dict):  # one map may be given as a mapping
            return [v]
        if not isinstance(v, (list, tuple)):
            raise ValueError(f"must be a list of jump maps ({{name: m, aircraft: f16, altitude_ft: ..., "
                             f"mach: ...}}), got {excerpt(v)}")
        return v

    @model_validator(mode="after")
    def _something(self):
        if not self.studies and not self.jump_map and self.import_table is None:
            raise ValueError("studies: the campaign needs at least one study (or a jump_map: or import_table: "
                             "block)")
        names = [m.name for m in self.jump_map]
        if len(set(names)) != len(names):
            raise ValueError(f"jump_map: duplicate names in {names}")
        return self

    @model_validator(mode="after")
    def _unique_ensembles(self):
        seen = set()
        for i, e in enumerate(self.ensemble):
            if e.folder in seen:
                raise ValueError(f"ensemble[{i}]: duplicate ensemble folder {e.folder!r} (give each a name:)")
            seen.add(e.folder)
        return self

    @model_validator(mode="after")
    def _unique(self):
        seen = set()
        for s in self.studies:
            if s.name in seen:
                raise ValueError(f"duplicate study name {s.name!r}")
            seen.add(s.name)
        for i, s in enumerate(self.studies):
            try:
                st = s.settings(self.settings)
            except ValidationError as err:
                e = err.errors()[0]
                raise ValueError(f"studies[{i}] ({s.name}): {e['msg'].removeprefix('Value error, ')}") from None
            try:
                s.check_scan(st)
            except ValueError as err:
                raise ValueError(f"studies[{i}] ({s.name}): scan_step_deg {st.scan_step_deg}: {err}") from None
        return self


def _key_path(loc: tuple) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        elif part in ("function-after", "function-before") or str(part).startswith(("function-", "literal[")):
            continue
        else:
            out += ("." if out else "") + str(part)
    return out or "(top level)"


def _lookup(data: Any, loc: tuple) -> Any:
    cur = data
    for part in loc:
        try:
            cur = cur[part]
        except (KeyError, IndexError, TypeError):
            return None
    return cur


def parse_campaign(data: Any, source: str = "<campaign>", base_dir: Path | None = None) -> "LoadedCampaign":
    """Validate a campaign mapping; resolve and load its airplanes. Raises :class:`CampaignError`."""
    if not isinstance(data, dict):
        raise CampaignError(f"{source}: the file must hold a mapping of keys, got {type(data).__name__}")
    if not {"studies", "settings", "jump_map", "import_table"} & set(data):
        # some other YAML file: say so, and print nothing of what it holds
        raise CampaignError(f"{source}: not a campaign file (it has none of 'studies', 'settings', 'jump_map', "
                            "'import_table')")
    try:
        camp = Campaign.model_validate(data)
    except ValidationError as err:
        msgs = []
        errs = err.errors()
        for e in errs:
            loc = tuple(e["loc"])
            if e["type"] == "too_short" and any(tuple(o["loc"])[:len(loc)] == loc and o is not e
                                                for o in errs):
                continue  # a list that is short only because its bad items were reported already
            # pydantic reports list items of a tuple[...] field with the index appended; keep the real value
            value = _lookup(data, loc)
            if value is None and loc and isinstance(loc[-1], int):
                value = _lookup(data, loc[:-1])
            text = e["msg"].removeprefix("Value error, ").removeprefix("Assertion failed, ")
            shown = excerpt(value)
            got = (f" (value: {shown})" if e["type"] != "missing"
                   and not isinstance(value, dict) and shown not in text else "")
            if not loc and text.startswith("studies["):
                loc = text.split(":", 1)[0],
                text = text.split(":", 1)[1].strip()
            if e["type"] == "extra_forbidden":
                msgs.append(f"{source}: {_key_path(loc)}: unknown key{did_you_mean(Campaign, loc)}{got}")
            else:
                msgs.append(f"{source}: {_key_path(loc)}: {text}{got}")
            if len(msgs) >= 20:
                msgs.append(f"{source}: ... and {len(errs) - 20} more errors")
                break
        raise CampaignError("\n".join(msgs)) from None
    airplanes = {}
    for i, s in enumerate(camp.studies):
        if s.boundary_de_deg is not None and s.settings(camp.settings).degree == 9:
            raise CampaignError(f"{source}: studies[{i}].boundary_de_deg: the (de, da) critical boundary is "
                                "fifth-degree by design, and this study asks for degree: 9; give the study "
                                "degree: 5 or drop boundary_de_deg")
        if "full" in s.predictor and s.jsbsim is None:
            raise CampaignError(f"{source}: studies[{i}].predictor: full needs an airplane imported from JSBSim "
                                f"(give jsbsim: {{aircraft: ...}}); study {excerpt(s.name)} names airplane "
                                f"{excerpt(s.airplane)}")
        if s.error_budget and "full" not in s.predictor:
            raise CampaignError(f"{source}: studies[{i}].error_budget: the error budget sets the extracted file "
                                "against the full model; give the study predictor: [file, full] (study "
                                f"{excerpt(s.name)})")
        if s.jsbsim is not None:
            _check_jsbsim(s.jsbsim, base_dir, f"{source}: studies[{i}].jsbsim")
            continue  # imported at plan time (pss.campaign.imports), into the run's output folder
        if s.airplane not in airplanes:
            airplanes[s.airplane] = _load_airplane(s.airplane, base_dir, f"{source}: studies[{i}].airplane")
        if "jsbsim_native" in s.settings(camp.settings).checks and \
                "jsbsim-source: " not in (getattr(airplanes[s.airplane], "provenance", "") or ""):
            raise CampaignError(f"{source}: studies[{i}].checks: jsbsim_native needs an airplane imported from a "
                                f"JSBSim aircraft (give jsbsim: {{aircraft: ...}}), and airplane "
                                f"{excerpt(s.airplane)} has no JSBSim source (no 'jsbsim-source:' provenance line)")
    for i, e in enumerate(camp.ensemble):
        _check_prior(e, base_dir, f"{source}: ensemble[{i}].prior")
    for i, m in enumerate(camp.jump_map):
        _check_jsbsim(m.source(m.altitude_ft[0], m.mach[0]), base_dir, f"{source}: jump_map[{i}]")
    if camp.import_table is not None:
        _check_import_table(camp.import_table, f"{source}: import_table")
    return LoadedCampaign(camp, airplanes, source, base_dir)


def _check_import_table(block: "ImportTable", where: str) -> None:
    """Every named aircraft (and every aircraft of conditions:) is one the jsbsim wheel ships."""
    from ..jsbsim_bridge.native import shipped_root

    root = shipped_root() / "aircraft"
    for i, a in enumerate(() if block.aircraft == "wheel" else block.aircraft):
        if not (root / a / f"{a}.xml").is_file():
            raise CampaignError(f"{where}.aircraft[{i}]: JSBSim ships no aircraft {excerpt(a)} (no "
                                f"aircraft/{a}/{a}.xml){_near_name(a, root)}")
    for a in block.conditions:
        if block.aircraft != "wheel" and a not in block.aircraft:
            raise CampaignError(f"{where}.conditions.{a}: not one of the block's aircraft {list(block.aircraft)}")
        if not (root / a / f"{a}.xml").is_file():
            raise CampaignError(f"{where}.conditions.{a}: JSBSim ships no aircraft {excerpt(a)} (no "
                                f"aircraft/{a}/{a}.xml)")


def _near_name(name: str, root: Path) -> str:
    import difflib

    near = difflib.get_close_matches(name, [p.name for p in root.iterdir() if p.is_dir()], n=1)
    return f"; did you mean {near[0]!r}?" if near else ""


def resolve_prior(e: "Ensemble", base_dir: Path | None) -> str:
    """A built-in prior name as it is; a path relative to the campaign file's folder."""
    p = Path(e.prior)
    if e.prior.endswith((".yaml", ".yml")) and not p.is_absolute() and base_dir is not None:
        return str(base_dir / p)
    return e.prior


def _check_prior(e: "Ensemble", base_dir: Path | None, where: str) -> None:
    from ..prior_file import PriorError, load_prior

    try:
        load_prior(e.airplane, resolve_prior(e, base_dir))
    except (PriorError, OSError) as err:
        raise CampaignError(f"{where}: cannot load prior (value: {excerpt(e.prior)}): {err}") from None


def _check_jsbsim(src: JSBSimSource, base_dir: Path | None, where: str) -> None:
    """The aircraft exists and, through an adapter, the adapter loads and is for that aircraft; through
    the generic import, its XML passes the safety checks and its aerodynamics define all six axes; the
    trim options resolve (an afterburner exists). Reads files only (nothing is written before the whole
    campaign is valid)."""
    from ..core.errors import PssError
    from ..jsbsim_bridge.native import AdapterError, load_adapter, shipped_root

    if src.root is not None and not _resolve(src.root, base_dir).is_dir():
        raise CampaignError(f"{where}.root: no such JSBSim root folder (value: {excerpt(src.root)})")
    root = shipped_root() if src.root is None else _resolve(src.root, base_dir)
    if not (root / "aircraft" / src.aircraft / f"{src.aircraft}.xml").is_file():
        raise CampaignError(f"{where}.aircraft: {'JSBSim ships' if src.root is None else 'the root holds'} no "
                            f"aircraft {excerpt(src.aircraft)} (no aircraft/{src.aircraft}/{src.aircraft}.xml)")
    if src.uses_adapter:
        try:
            ad = load_adapter(resolve_adapter(src, base_dir))
        except (AdapterError, OSError, ValueError) as err:
            raise CampaignError(f"{where}.adapter: cannot load adapter (value: "
                                f"{excerpt(src.adapter or src.aircraft)}): {err}") from None
        if ad.aircraft != src.aircraft:
            raise CampaignError(f"{where}.adapter: the adapter is for {ad.aircraft!r}, not aircraft "
                                f"{src.aircraft!r} (value: {excerpt(src.adapter)})")
    else:
        from ..jsbsim_bridge.surfaces import require_axes

        try:
            require_axes(src.aircraft, None if src.root is None else root)
        except (PssError, OSError) as err:
            raise CampaignError(f"{where}.aircraft: {excerpt(src.aircraft)} cannot be imported without an adapter: "
                                f"{err}") from None
    try:
        src.trim.options(src.aircraft, None if src.root is None else str(root))
    except (PssError, OSError) as err:
        raise CampaignError(f"{where}.trim: {err}") from None


def resolve_adapter(src: JSBSimSource, base_dir: Path | None) -> str | None:
    """The adapter to load: a shipped name, or a path (relative to the campaign file's folder); None: the
    generic import."""
    from ..jsbsim_bridge.native import adapter_names

    if src.adapter is None:
        return None if not src.uses_adapter else src.aircraft
    if src.adapter in adapter_names():
        return src.adapter
    p = Path(src.adapter)
    return str(p if p.is_absolute() or base_dir is None else base_dir / p)


def _load_airplane(name: str, base_dir: Path | None, where: str):
    """A built-in name, else a path: absolute, or relative to the campaign file's folder (the current
    directory for an in-memory campaign). The loader refuses, without quoting it, a file that is not an
    airplane file."""
    if name in builtin_names():
        target = name
    else:
        p = Path(name)
        target = str(p if p.is_absolute() or base_dir is None else base_dir / p)
    try:
        return load_airplane(target)
    except (AirplaneFileError, OSError, ValueError) as err:  # OSError/ValueError: a name no file can have
        raise CampaignError(f"{where}: cannot load airplane (value: {excerpt(name)}): {err}") from None


class LoadedCampaign:
    """A validated campaign with its airplanes loaded (``airplanes[name]`` is a core ``Airplane``)."""

    def __init__(self, campaign: Campaign, airplanes: dict, source: str, base_dir: Path | None = None):
        self.campaign = campaign
        self.airplanes = airplanes
        self.source = source
        self.base_dir = base_dir

    @property
    def name(self) -> str:
        return self.campaign.name


def load_campaign(path: str | Path) -> LoadedCampaign:
    """Read and validate a campaign YAML file. Raises :class:`CampaignError` naming file, key and value."""
    path = Path(path)
    data = _read_yaml(path)
    return parse_campaign(data, str(path), path.parent)


def _read_yaml(path: Path):
    """The campaign file's data, through pss's one safe YAML reader (:mod:`pss.yaml_io`)."""
    return load_yaml(path, what="campaign file", error=CampaignError)
