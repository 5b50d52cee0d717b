"""The generic adapter: a JSBSim aircraft's control surfaces found from its own aerodynamics.

:func:`generic_adapter` writes, for any aircraft of the wheel or of a user's own JSBSim root, the
adapter file (:mod:`pss.jsbsim_bridge.native`) that would otherwise be written by hand:

1. **Which surfaces.** Every property the ``<aerodynamics>`` read (``<property>``,
   ``<independentVar>``, in the aircraft file and its includes) that names a surface position
   ``fcs/<name>-pos-rad``, ``-pos-deg`` or ``-pos-norm``; ``aileron``/``flaperon`` in the name
   drives da, ``elevator``/``stabilator``/``canard`` de, ``rudder`` dr (``mag-`` properties are
   JSBSim's own magnitudes of the same surface and follow it). The other surfaces (flaps, speed
   brakes, spoilers, leading-edge flaps, thrust vectoring) are left where the shipped FCS puts
   them, and named in the adapter.
2. **How many radians.** A ``-pos-rad`` surface takes the pss control as it is, a ``-pos-deg``
   one times 180/pi. A ``-pos-norm`` surface needs its deflection per unit: from the FCS where it
   is stated (an ``aerosurface_scale`` or ``<clipto>`` whose output is the ``-pos-rad`` sibling,
   or one that maps a ``<domain>`` in rad onto the norm), otherwise from the command line
   (``surface_deg``: property -> (min, max) deg); with neither the import is refused, saying so.
   The unit per rad is the mean half range, 2 / (max - min); a zero-centred ``aerosurface_scale``
   with an asymmetric range is only approximated by it, which the adapter's note says.
   The stop (the FCS range of the surface) is kept as the surface's clip.
3. **Which sign.** pss needs L_da > 0, M_de < 0 and N_dr < 0. A probe variant drives each surface
   by its own property; at the flight condition (``run_ic``, no trim needed for a sign) each is
   moved by +-0.5 deg and the sign of its moment about its axis gives its gain's sign (so a right
   aileron that the FCS drives opposite to the left one gets the opposite sign). A surface that
   moves no moment about its axis keeps +1 and is named.
4. **Missing inputs.** A property that the model reads but no file defines (an input FlightGear
   provides; JSBSim's ``run_ic`` throws) is set to 0 and named, unless given (``set_props``).
5. **Open loop.** Every FCS component whose output is a driven surface is listed as neutralised:
   the overwrite channel of the open-loop variant replaces its output (the FCS channels that feed
   the surfaces are cut there). Its pilot-command part (``fcs/aileron-cmd-norm`` + roll trim, ...)
   stays, times the surface's half range, so that ``do_trim`` trims through it.

The adapter is written as an ordinary adapter file, so the open-loop root, the import and the
``jsbsim_native`` simulator use it as they use the shipped ones, and a user can edit a copy into
an override (patches of model defects, feedback details, authority extension as an experiment).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from ..core.errors import PssError
from ..paths import atomic_write_text
from . import native as nv
from .common import quiet_jsbsim
from .xml_safety import CheckedAircraft, check_aircraft

#: Which pss control a surface name drives (first match; checked after :data:`NOT_DRIVEN`).
KEYWORDS = (("da", ("aileron", "flaperon")), ("de", ("elevator", "stabilator", "canard")), ("dr", ("rudder",)))
#: Names of surfaces that are never driven (JSBSim's magnitudes of driven surfaces, and flaps/brakes).
NOT_DRIVEN = ("mag-", "flap", "speedbrake", "spoiler", "lef-", "tvc", "gear", "throttle", "slat")
#: The pilot commands that ``do_trim`` moves, per control (as in the shipped adapters).
TRIM_COMMANDS = {"da": ["fcs/aileron-cmd-norm", "fcs/roll-trim-cmd-norm"],
                 "de": ["fcs/elevator-cmd-norm", "fcs/pitch-trim-cmd-norm"],
                 "dr": ["fcs/rudder-cmd-norm", "fcs/yaw-trim-cmd-norm"]}
#: Half range assumed for a -pos-rad or -pos-deg surface whose range no FCS states (rad): only the
#: trim command's scale, no stop is imposed.
DEFAULT_HALF_RANGE_RAD = math.radians(20.0)
#: The probe's deflection (rad) and the axis (0 roll, 1 pitch, 2 yaw) and wanted sign per control.
PROBE_STEP = math.radians(0.5)
AXIS = {"da": (0, +1.0), "de": (1, -1.0), "dr": (2, -1.0)}
#: How often a missing input property is filled in before the import gives up.
MAX_MISSING = 12
_MOMENTS = ("moments/l-aero-lbsft", "moments/m-aero-lbsft", "moments/n-aero-lbsft")


class SurfaceError(PssError, ValueError):
    """An aircraft whose surfaces pss cannot find or scale; the message says what to give."""


@dataclass
class Found:
    """One surface the aerodynamics read."""

    prop: str
    control: str | None  # da/de/dr, or None (left to the shipped FCS)
    unit: str  # rad, deg, norm
    range_native: tuple[float, float] | None = None  # the FCS stop, in the surface's own unit
    range_rad: tuple[float, float] | None = None  # the deflection in rad (norm: the rad of -1 .. 1)
    range_source: str = ""
    writers: list[str] = field(default_factory=list)  # FCS components whose output it is
    sign: float = 1.0
    note: str = ""
    derived: str = ""  # how the FCS computes it, for a surface read through a component

    @property
    def per_rad(self) -> float:
        """Surface units per rad of deflection."""
        if self.unit == "rad":
            return 1.0
        if self.unit == "deg":
            return 180.0 / math.pi
        lo, hi = self.range_rad
        return 2.0 / (hi - lo)

    @property
    def half_range(self) -> float:
        """Surface units per unit pilot command (the trim part)."""
        if self.unit == "norm":
            return 1.0
        if self.range_native is not None:
            return (self.range_native[1] - self.range_native[0]) / 2.0
        return DEFAULT_HALF_RANGE_RAD * self.per_rad


def _num(el) -> float | None:
    try:
        return float(el.text.strip())
    except (AttributeError, ValueError):
        return None  # a property name, or empty


_POS = re.compile(r"fcs/[A-Za-z0-9_\-\[\]]+-pos-(rad|deg|norm)")
#: How many FCS components back a derived surface is traced to the positions it is made of.
DERIVED_DEPTH = 6


def _aero_reads(checked: CheckedAircraft) -> list[str]:
    """Every ``fcs/*`` property the aerodynamics read, in order of first use."""
    seen: dict[str, None] = {}
    for aero in checked.elements("aerodynamics"):
        for el in aero.iter():
            if el.tag in ("property", "independentVar") and el.text:
                t = el.text.strip().lstrip("-")
                if t.startswith("fcs/"):
                    seen.setdefault(t, None)
    return list(seen)


def aero_surfaces(checked: CheckedAircraft) -> list[str]:
    """Every ``fcs/*-pos-{rad,deg,norm}`` property the aerodynamics read, in order of first use."""
    return [t for t in _aero_reads(checked) if _POS.fullmatch(t)]


def _own_property(comp) -> str | None:
    """The property JSBSim gives an FCS component of its name (``fcs/<name>`` unless it names a path)."""
    name = (comp.get("name") or "").strip()
    if not name:
        return None
    return name if "/" in name else "fcs/" + name.lower().replace(" ", "-")


def derived_surfaces(checked: CheckedAircraft, missing: set[str]) -> dict[str, tuple[str, list[str], list]]:
    """Surfaces the aerodynamics read through an FCS component, for the controls in ``missing``.

    A property the aerodynamics read that is no surface position but whose name drives a control
    (c172x: ``fcs/effective-aileron-pos``, half the difference of the left and right aileron
    positions) and that an FCS component computes from surface positions in rad or deg (traced
    back through the components' inputs, :data:`DERIVED_DEPTH` deep) is driven itself, in the
    unit of those positions. Returns property -> (unit, the positions it is made of, its writers).
    """
    outputs = _writers(checked)
    named: dict[str, list] = {}
    for tag in ("flight_control", "system", "autopilot"):
        for fc in checked.elements(tag):
            for comp in fc.iter():
                own = _own_property(comp) if comp.find("input") is not None else None
                if own:
                    named.setdefault(own, []).append(comp)

    def sources(prop: str, depth: int) -> list[str]:
        found = []
        for comp in outputs.get(prop, []) + named.get(prop, []):
            for inp in comp.findall("input"):
                t = (inp.text or "").strip().lstrip("-")
                if _POS.fullmatch(t):
                    found.append(t)
                elif t.startswith("fcs/") and depth > 1:
                    found += sources(t, depth - 1)
        return found

    out = {}
    for prop in _aero_reads(checked):
        ctl = classify(prop)
        if _POS.fullmatch(prop) or ctl is None or ctl not in missing:
            continue
        srcs = list(dict.fromkeys(sources(prop, DERIVED_DEPTH)))
        units = {x.rsplit("-pos-", 1)[1] for x in srcs}
        if srcs and len(units) == 1 and units <= {"rad", "deg"}:
            out[prop] = (units.pop(), srcs, outputs.get(prop, []) + named.get(prop, []))
    return out


def aero_axes(checked: CheckedAircraft) -> set[str]:
    """The axis names (``LIFT``, ``ROLL``, ...) the aerodynamics define with at least one function."""
    out = set()
    for aero in checked.elements("aerodynamics"):
        for ax in aero.iter("axis"):
            if any(True for _ in ax.iter("function")):
                out.add((ax.get("name") or "").upper())
    return out


def _writers(checked: CheckedAircraft) -> dict[str, list]:
    """Output property -> FCS components (elements with an ``<output>``) that write it."""
    out: dict[str, list] = {}
    for tag in ("flight_control", "system", "autopilot"):
        for fc in checked.elements(tag):
            for comp in fc.iter():
                for o in comp.findall("output"):
                    if o.text:
                        out.setdefault(o.text.strip(), []).append(comp)
    return out


def _range_of(comp, what: str) -> tuple[float, float] | None:
    el = comp.find(what)
    if el is None:
        return None
    lo, hi = _num(el.find("min")), _num(el.find("max"))
    return (lo, hi) if lo is not None and hi is not None and hi > lo else None


def classify(prop: str) -> str | None:
    name = prop.split("/", 1)[1].lower()
    if any(k in name for k in NOT_DRIVEN):
        return None
    for ctl, words in KEYWORDS:
        if any(w in name for w in words):
            return ctl
    return None


def find_surfaces(checked: CheckedAircraft, surface_deg: dict | None = None) -> list[Found]:
    """The surfaces of :func:`aero_surfaces`, classified and scaled (steps 1 and 2 of the module docstring)."""
    surface_deg = dict(surface_deg or {})
    writers = _writers(checked)
    out = []
    props = {p: (p.rsplit("-pos-", 1)[1], writers.get(p, []), "") for p in aero_surfaces(checked)}
    missing = {"da", "de", "dr"} - {classify(p) for p in props}
    for p, (unit, srcs, comps) in derived_surfaces(checked, missing).items():
        props[p] = (unit, comps, f"derived: the FCS computes it from {', '.join(srcs)}; driven itself")
    for prop, (unit, comps, derived) in props.items():
        f = Found(prop, classify(prop), unit, derived=derived)
        f.writers = [f"{c.tag} {c.get('name', '')!r}".strip() for c in comps]
        for c in comps:  # the stop, in the surface's own unit
            r = _range_of(c, "range") if c.tag == "aerosurface_scale" else None
            r = r or _range_of(c, "clipto")
            if r:
                f.range_native, f.range_source = r, f"{c.tag} {c.get('name', '')!r}"
                break
        if prop in surface_deg:
            lo, hi = surface_deg.pop(prop)
            f.range_rad = (math.radians(lo), math.radians(hi))
            f.range_source = "the command line (--surface-deg)"
            if unit != "norm":
                f.range_native = (f.range_rad[0] * f.per_rad, f.range_rad[1] * f.per_rad)
        elif unit == "rad" and f.range_native:
            f.range_rad = f.range_native
        elif unit == "deg" and f.range_native:
            f.range_rad = tuple(math.radians(x) for x in f.range_native)
        elif unit == "norm":
            stem = prop[: -len("-pos-norm")]
            for c in writers.get(stem + "-pos-rad", []):  # the rad sibling's stop
                r = (_range_of(c, "range") if c.tag == "aerosurface_scale" else None) or _range_of(c, "clipto")
                if r:
                    f.range_rad, f.range_source = r, f"{c.tag} {c.get('name', '')!r} (output {stem}-pos-rad)"
                    break
            if f.range_rad is None:
                for c in comps:  # a normalisation that maps a domain in rad onto the norm
                    d = _range_of(c, "domain")
                    if d and c.tag == "aerosurface_scale":
                        f.range_rad, f.range_source = d, f"{c.tag} {c.get('name', '')!r} (domain)"
                        break
        out.append(f)
    if surface_deg:
        raise SurfaceError(f"--surface-deg {', '.join(surface_deg)}: not a surface position that the "
                           f"aerodynamics of {checked.aircraft} read (they read: "
                           f"{', '.join(f.prop for f in out) or 'none'})")
    return out


def _probe_adapter(aircraft: str, root: Path, driven: list[Found], init: dict) -> nv.Adapter:
    """Each driven surface = its trim part + its own property ``pss/probe/<i>`` (surface units)."""
    surfaces = []
    for i, f in enumerate(driven):
        surfaces.append(nv.Surface(f.prop, tuple(TRIM_COMMANDS[f.control]), f.half_range,
                                   {f"pss/probe/s{i}": 1.0}))
    return nv.Adapter(aircraft=aircraft, title=f"{aircraft} (surface probe)", source=f"<probe of {aircraft}>",
                      surfaces=tuple(surfaces), neutralised={}, patches={}, extend_authority=(), experiment="",
                      limits_rad={}, init_properties=dict(init), jsbsim_root=str(root))


def probe_signs(aircraft: str, root: Path, driven: list[Found], altitude_ft: float, mach: float,
                set_props: dict, work_dir: Path) -> dict[str, float]:
    """Step 3 and 4 of the module docstring: the sign of each driven surface, and the inputs filled in.

    Returns the init properties (given and filled in); sets ``Found.sign`` and ``Found.note``.
    """
    import jsbsim

    init = dict(set_props)
    filled = []
    for _ in range(MAX_MISSING + 1):
        ad = _probe_adapter(aircraft, root, driven, init)
        proot = nv.write_private_root(ad, work_dir)
        with quiet_jsbsim() as log:
            fdm = nv.build_native_fdm(ad, proot, log=log)
            for i in range(len(driven)):
                fdm[f"pss/probe/s{i}"] = 0.0
            fdm["ic/h-sl-ft"] = altitude_ft
            fdm["ic/mach"] = mach
            fdm["ic/alpha-deg"] = 2.0
            fdm["ic/beta-deg"] = 0.0
            try:
                fdm.run_ic()
            except jsbsim.BaseError as err:
                miss = nv.missing_property(err)
                if miss is None or miss in init or len(filled) >= MAX_MISSING:
                    raise SurfaceError(f"{aircraft}: JSBSim's run_ic failed at {altitude_ft:g} ft, Mach {mach:g}: "
                                       f"{str(err).strip()}") from None
                init[miss] = 0.0
                filled.append(miss)
                continue
            J = nv.inertia_tensor(fdm)
            base = [fdm[m] for m in _MOMENTS]
            if not all(math.isfinite(x) for x in base):
                raise SurfaceError(f"{aircraft}: the aerodynamic moments at {altitude_ft:g} ft, Mach {mach:g} are not "
                                   f"finite ({base}); a property the model reads may need a value (--set PROP=VALUE)"
                                   + (f"; filled in with 0: {', '.join(filled)}" if filled else ""))
            moved = []
            for i, f in enumerate(driven):
                axis, want = AXIS[f.control]
                d = []
                for s in (+1.0, -1.0):
                    fdm[f"pss/probe/s{i}"] = s * PROBE_STEP * f.per_rad
                    fdm.run_ic()
                    d.append(fdm[_MOMENTS[axis]])
                fdm[f"pss/probe/s{i}"] = 0.0
                moved.append((d[0] - d[1]) / (2 * PROBE_STEP))
            del fdm
        break
    for f in driven:
        f.note = ""
    for ctl in ("da", "de", "dr"):
        idx = [i for i, f in enumerate(driven) if f.control == ctl]
        if not idx:
            continue
        axis, want = AXIS[ctl]
        big = max(abs(moved[i]) for i in idx)
        for i in idx:
            f = driven[i]
            if big > 0 and abs(moved[i]) > 1e-3 * big:
                f.sign = want * math.copysign(1.0, moved[i])
            else:
                f.sign = 1.0
                f.note = "moves no moment about its axis at the probe; driven with +1"
    return {"init": init, "filled": filled, "J": J}


#: JSBSim's other names of the force axes.
_AXIS_NAMES = {"X": "DRAG", "Y": "SIDE", "Z": "LIFT", "AXIAL": "DRAG", "NORMAL": "LIFT"}


def require_axes(aircraft: str, root: str | Path | None = None) -> CheckedAircraft:
    """The checked XML of ``aircraft``, refused unless its aerodynamics define all six axes."""
    jroot = Path(root).resolve() if root is not None else nv.shipped_root()
    checked = check_aircraft(jroot, aircraft)
    need = {"LIFT", "DRAG", "SIDE", "ROLL", "PITCH", "YAW"}
    have = {_AXIS_NAMES.get(a, a) for a in aero_axes(checked)}
    if not need <= have:
        raise SurfaceError(f"{aircraft}: its aerodynamics define no {', '.join(sorted(need - have))} axis; pss needs "
                           "all three forces and all three moments")
    return checked


def generic_adapter(aircraft: str, altitude_ft: float, mach: float, work_dir: str | Path, *,
                    root: str | Path | None = None, surface_deg: dict | None = None,
                    set_props: dict | None = None) -> tuple[Path, list[str], np.ndarray]:
    """Write the generic adapter of ``aircraft`` (module docstring).

    Returns (its path, warnings, the inertia tensor after ``run_ic`` in slug ft^2, body axes).

    Parameters
    ----------
    aircraft : the aircraft folder name under ``root/aircraft``.
    altitude_ft, mach : the condition of the sign probe.
    work_dir : the folder of the import's private JSBSim root (``work_dir/jsbsim_root``); the
        adapter goes to ``work_dir/jsbsim_root/adapters/<aircraft>.yaml``.
    root : the JSBSim root (default: the wheel's).
    surface_deg : property -> (min, max) deflection in deg, for surfaces whose range no FCS states.
    set_props : property -> value, set after loading (inputs that FlightGear would provide).
    """
    jroot = Path(root).resolve() if root is not None else nv.shipped_root()
    checked = require_axes(aircraft, jroot)
    found = find_surfaces(checked, surface_deg)
    driven = [f for f in found if f.control]
    for ctl, word in (("da", "aileron"), ("de", "elevator"), ("dr", "rudder")):
        if not any(f.control == ctl for f in driven):
            raise SurfaceError(f"{aircraft}: its aerodynamics read no {word} position (fcs/*{word}*-pos-rad, -deg or "
                               f"-norm; they read: {', '.join(f.prop for f in found) or 'no surface at all'}); "
                               "write an adapter (see pss/jsbsim_bridge/adapters/f16.yaml) and pass --adapter")
    for f in driven:
        if f.unit == "norm" and f.range_rad is None:
            raise SurfaceError(f"{aircraft}: the aerodynamics read {f.prop}, whose deflection in rad no FCS element "
                               f"states; give it with --surface-deg {f.prop}=MIN:MAX (deg)")
    work_dir = Path(work_dir)
    res = probe_signs(aircraft, jroot, driven, altitude_ft, mach, dict(set_props or {}), work_dir)
    warns = []
    # the speed hold of the open-loop variant reads forces/fb?-prop-lbs, which a model without
    # engines (a glider) never defines: 0 is their value there, and the model reads none of them
    named = [p for p in res["filled"] if not re.fullmatch(r"forces/fb[xyz]-prop-lbs", p)]
    if named:
        warns.append(f"{aircraft} reads properties that none of its files defines (inputs FlightGear provides), set "
                     f"to 0: {', '.join(named)}; give other values with --set PROP=VALUE")
    held = [f.prop for f in found if not f.control]
    surfaces = {}
    for f in driven:
        spec = {"trim": {"property": list(TRIM_COMMANDS[f.control]), "gain": f.sign * f.half_range},
                f.control: f.sign * f.per_rad}
        if f.unit == "rad" and f.range_native is not None:
            spec["clip_rad"] = [float(f.range_native[0]), float(f.range_native[1])]
        bits = [f"{f.unit} surface", f"sign {f.sign:+g} from the probe"]
        if f.range_rad is not None:
            bits.append(f"deflection {math.degrees(f.range_rad[0]):.4g} .. {math.degrees(f.range_rad[1]):.4g} deg "
                        f"from {f.range_source}")
        else:
            bits.append(f"no range stated in the FCS: the trim command scaled by "
                        f"{math.degrees(DEFAULT_HALF_RANGE_RAD):g} deg per unit, no stop")
            warns.append(f"{f.prop}: no deflection range in the FCS, so no stop is imposed (the trim command is "
                         f"scaled by {math.degrees(DEFAULT_HALF_RANGE_RAD):g} deg per unit)")
        if f.unit == "norm":
            bits.append("units per rad = 2/(max - min), the mean of an asymmetric range")
        if f.derived:
            bits.append(f.derived)
        if f.note:
            bits.append(f.note)
            warns.append(f"{f.prop}: {f.note}")
        spec["note"] = "; ".join(bits)
        surfaces[f.prop] = spec
    neutralised = {}
    for f in driven:
        for w in f.writers:
            neutralised.setdefault(f"{f.prop} <- {w}", "output overwritten by the open-loop channel")
    if held:
        neutralised["(not driven)"] = ("left where the shipped FCS puts them: " + ", ".join(held))
    d = {"aircraft": aircraft,
         "title": f"{aircraft} (JSBSim), open loop through its generic adapter (surfaces found from its aerodynamics)",
         "surfaces": surfaces, "neutralised": neutralised}
    if root is not None:
        d["jsbsim_root"] = str(jroot)
    if res["init"]:
        d["init_properties"] = {k: float(v) for k, v in res["init"].items()}
    path = work_dir / "jsbsim_root" / "adapters" / f"{aircraft}.yaml"
    path.parent.mkdir(parents=True, exist_ok=True)
    text = (f"# Generic adapter of {aircraft}, written by pss import-jsbsim from the properties its aerodynamics\n"
            "# read (pss/jsbsim_bridge/surfaces.py). Copy and edit it into an override (--adapter FILE).\n"
            + yaml.safe_dump(d, sort_keys=False, allow_unicode=True, width=120))
    atomic_write_text(path, text)
    return path, warns, res["J"]


def afterburner_throttle(aircraft: str, root: str | Path | None = None) -> float:
    """The throttle setting of full afterburner: 2 when an engine uses ``augmethod`` 2 (throttle 1 .. 2
    is its afterburner range), else 1 (``augmethod`` 1 engages above 0.99 and 97 % N2).

    Refused without an afterburner, and when every afterburner uses ``augmethod`` 0 (the default:
    lit by an augmentation command that JSBSim 1.3 binds to no property, so no throttle lights it).

    Parameters
    ----------
    aircraft : the aircraft folder name.
    root : the JSBSim root (default: the wheel's).

    Returns
    -------
    The throttle (1.0 or 2.0) to fix with ``TrimOptions(throttle=...)``.
    """
    jroot = Path(root).resolve() if root is not None else nv.shipped_root()
    checked = check_aircraft(jroot, aircraft)
    methods = []
    for eng in checked.elements("turbine_engine"):
        aug, meth = _num(eng.find("augmented")), _num(eng.find("augmethod"))
        if aug:
            methods.append(int(meth or 0))
    if not methods:
        raise SurfaceError(f"{aircraft}: no engine of it has an afterburner (<augmented> 1 in a turbine_engine); "
                           "use --throttle")
    if not {1, 2} & set(methods):
        raise SurfaceError(f"{aircraft}: its afterburners use augmethod 0, lit by an augmentation command that "
                           "JSBSim 1.3 gives no property for, so no throttle setting lights them; try --throttle 1 "
                           "(full dry thrust; the speed hold carries the rest)")
    return 2.0 if 2 in methods else 1.0
