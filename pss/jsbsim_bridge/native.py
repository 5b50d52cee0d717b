"""JSBSim aircraft (the wheel's f16, f104, F4N, f15, ... or a user's own) run open loop through an adapter.

An *adapter* (one small YAML file per aircraft, :data:`ADAPTER_DIR`) says which surface
properties the shipped aerodynamics read and how the pss controls drive them::

    surface = trim part + da_gain * da + de_gain * de + dr_gain * dr        (rad)

with da, de, dr in rad from trim and pss's signs (da > 0 gives a positive rolling moment,
de > 0 is pitch-down). The *open-loop variant* of the shipped model is the shipped XML with
four additive changes, written to a private JSBSim root (the shipped files are never edited):

1. a last channel (inside ``<flight_control>`` and again as a last ``<system>``, since the load
   order of the two differs between files): one ``fcs_function`` per adapter surface
   that overwrites the value the shipped FCS computed, so every feedback loop of the shipped FCS
   (roll-rate PID, yaw damper, pitch/g loop) still runs but drives nothing: its outputs are
   overwritten before the aerodynamics read them. The trim part is the pilot command property
   (``fcs/elevator-cmd-norm`` ...) times the adapter's ``trim_gain``, so that ``do_trim`` can
   still trim through it. Patches (the f16 flaperon sum) are surfaces with a fixed value.
   Position limits are kept (``<clipto>``) unless the adapter extends the authority, which is
   flagged as an experiment in the adapter and in every result;
2. the non-rotating spherical planet of the generated models (:mod:`pss.jsbsim_bridge.export`);
3. the speed hold of the generated models: an external force along the velocity that cancels
   the aerodynamic, propulsive and gravity forces along it (so V-dot = 0), times
   ``pss/speed-hold`` (0 while trimming), applied at the centre of gravity (:func:`hold_at_cg`);
4. ``aero/alphadot-rad_sec`` inside ``<aerodynamics>`` replaced by ``pss/alphadot-rad_sec`` =
   gain * aero/alphadot-rad_sec + bias (gain 1, bias 0 in a run: the shipped model unchanged;
   gain 0 for the importer, which sets the bias to difference the alpha-dot terms on their own).

The variant is written from the shipped text with its comments and its ``<output>`` directives
dropped (JSBSim opens an output's file or socket when it loads the model), and an
``<aerodynamics file=...>`` include inlined; before any of it, the aircraft's XML is checked by
:mod:`pss.jsbsim_bridge.xml_safety`. Adapters are shipped (f16, f104, F4N, f15), given, or
written by :mod:`pss.jsbsim_bridge.surfaces` (the generic adapter); ``jsbsim_root`` names the
JSBSim root of an aircraft that is not the wheel's.

Trim: ``ic/h-sl-ft``, ``ic/mach``, ``ic/gamma-deg`` = 0, engines running, gear up, ``run_ic``,
``do_trim(1)`` (full trim), speed hold off; the hold is switched on for the run.
:class:`TrimOptions` change the flight-path angle, fix the throttle (the speed hold then carries
the thrust excess or deficit during the trim too), and set fuel and point masses; a failure
raises :class:`TrimError` naming the axis that failed and what may help. JSBSim turboprops deliver
no power at a zero time step (trim, ``run_ic``): the trim takes their torque reaction from the
engines settled at the trimmed state (:func:`settle_engines`) as a body moment held at zero time
steps (``pss/engine-torque-*-lbsft``, the fourth addition of the variant beside the speed hold)
and trims again; a run zeroes it and settles the engines before its first step.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import re
import shutil
import tempfile
import warnings
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any
from xml.sax.saxutils import escape

import numpy as np

from ..core.errors import PssError
from ..core.simulate.integrate import DIVERGENCE_BOUND
from ..yaml_io import load_yaml
from .common import (DEFAULT_INTEGRATOR, DEFAULT_RATE_HZ, INTEGRATOR_CODES, PLANET_GM_FT3_S2, PLANET_RADIUS_FT,
                     WIND_FORWARD_X, JSBSimError, quiet_jsbsim)
from .common import fmt_float as _f
from .run import jsbsim_frame, sample_run
from .xml_safety import check_aircraft, outside_root_entries, resolve_include

#: Declared pss control properties of the open-loop variant (rad, from trim).
NATIVE_CONTROL_PROPS = {"da": "pss/da-rad", "de": "pss/de-rad", "dr": "pss/dr-rad"}
SPEED_HOLD_PROP = "pss/speed-hold"
ALPHADOT_GAIN_PROP = "pss/alphadot-gain"
ALPHADOT_BIAS_PROP = "pss/alphadot-bias-rad_sec"
ALPHADOT_PROP = "pss/alphadot-rad_sec"
#: A fixed throttle (TrimOptions.throttle): while THROTTLE_FIX_PROP is 1, every engine's
#: fcs/throttle-pos-norm[i] is overwritten with THROTTLE_FIXED_PROP, so that do_trim, which
#: moves the throttle commands on its udot axis whatever was asked, cannot move it.
THROTTLE_FIX_PROP = "pss/throttle-fix"
THROTTLE_FIXED_PROP = "pss/throttle-fixed-norm"
VARIANT_SUFFIX = "_pss_openloop"
#: Body moment (ft lb) standing in, while the model is evaluated at a zero time step (trim, probes),
#: for the turboprops' torque, which JSBSim computes only when it steps (:func:`trim_native`).
ENGINE_TORQUE_PROPS = tuple(f"pss/engine-torque-{ax}-lbsft" for ax in "lmn")


class AdapterError(PssError, ValueError):
    """An adapter file that cannot be used; the message names the file, the key and the value."""


def adapter_dir() -> Path:
    return Path(str(resources.files("pss.jsbsim_bridge") / "adapters"))


def adapter_names() -> list[str]:
    return sorted(p.stem for p in adapter_dir().glob("*.yaml"))


@dataclass(frozen=True)
class Surface:
    prop: str
    trim_props: tuple[str, ...] = ()
    trim_gain: float = 0.0
    gains: dict[str, float] = field(default_factory=dict)  # da/de/dr -> rad per rad
    value: float | None = None  # a patch: fixed value
    abs_of: str | None = None  # derived: |other surface|
    scale_of: tuple[str, float] | None = None  # derived: gain * other surface
    clip: tuple[float, float] | None = None
    note: str = ""


@dataclass(frozen=True)
class Adapter:
    aircraft: str
    title: str
    source: str
    surfaces: tuple[Surface, ...]
    neutralised: dict[str, str]
    patches: dict[str, str]
    extend_authority: tuple[str, ...]
    experiment: str
    limits_rad: dict[str, tuple[float, float]]  # control -> (lo, hi) of the primary surface
    engines_running: bool = True
    init_properties: dict[str, float] = field(default_factory=dict)  # set after loading (missing inputs)
    jsbsim_root: str | None = None  # the aircraft's JSBSim root (None: the wheel's own)

    @property
    def root(self) -> Path:
        """The JSBSim root that holds ``aircraft/<aircraft>/``, ``engine/`` and ``systems/``."""
        return Path(self.jsbsim_root) if self.jsbsim_root else shipped_root()

    @property
    def is_experiment(self) -> bool:
        return bool(self.extend_authority)

    def primary(self, control: str) -> Surface:
        for s in self.surfaces:
            if s.gains.get(control):
                return s
        raise AdapterError(f"{self.source}: no surface is driven by {control}")


def _yaml_load(path: Path) -> Any:
    """The one place this module reads YAML: the project's safe reader (pss.yaml_io)."""
    return load_yaml(path, what="adapter file", error=AdapterError)


def _num(v, where: str) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise AdapterError(f"{where}: must be a finite number, got {v!r}")
    return float(v)


def load_adapter(name_or_path: str | Path) -> Adapter:
    """An adapter by aircraft name (shipped: ``f16``, ``f104``, ``F4N``, ``f15``) or by path."""
    s = str(name_or_path)
    path = adapter_dir() / f"{s}.yaml" if s in adapter_names() else Path(s)
    if not path.is_file():
        raise AdapterError(f"{s}: no such adapter file, and no shipped adapter of that name "
                           f"(shipped: {', '.join(adapter_names())})")
    d = _yaml_load(path)
    src = str(path)
    if not isinstance(d, dict):
        raise AdapterError(f"{src}: an adapter must be a mapping, got {type(d).__name__}")
    allowed = {"aircraft", "title", "surfaces", "neutralised", "patches", "experiment", "engines_running",
               "init_properties", "jsbsim_root", "generated"}
    for k in d:
        if k not in allowed:
            raise AdapterError(f"{src}: key '{k}': unknown key (allowed: {', '.join(sorted(allowed))})")
    if not isinstance(d.get("aircraft"), str) or not re.fullmatch(r"[A-Za-z0-9_\-.]+", d["aircraft"]) \
            or d["aircraft"] in (".", ".."):
        raise AdapterError(f"{src}: key 'aircraft': must be a JSBSim aircraft name, got {d.get('aircraft')!r}")
    jroot = d.get("jsbsim_root")
    if jroot is not None and (not isinstance(jroot, str) or not Path(jroot).is_dir()):
        raise AdapterError(f"{src}: key 'jsbsim_root': must be an existing JSBSim root folder, got {jroot!r}")
    surfaces = []
    sd = d.get("surfaces")
    if not isinstance(sd, dict) or not sd:
        raise AdapterError(f"{src}: key 'surfaces': must be a non-empty mapping, got {sd!r}")
    skeys = {"trim", "da", "de", "dr", "value", "abs_of", "scale_of", "clip_rad", "note"}
    limits: dict[str, tuple[float, float]] = {}
    for prop, spec in sd.items():
        where = f"{src}: key 'surfaces.{prop}'"
        if not re.fullmatch(r"[A-Za-z0-9_\-/\[\]]+", str(prop)):
            raise AdapterError(f"{where}: not a property name")
        if not isinstance(spec, dict):
            raise AdapterError(f"{where}: must be a mapping, got {spec!r}")
        for k in spec:
            if k not in skeys:
                raise AdapterError(f"{where}.{k}: unknown key (allowed: {', '.join(sorted(skeys))})")
        trim = spec.get("trim")
        tp, tg = (), 0.0
        if trim is not None:
            if not isinstance(trim, dict) or set(trim) != {"property", "gain"}:
                raise AdapterError(f"{where}.trim: must be {{property: ..., gain: ...}}, got {trim!r}")
            tp = trim["property"]
            tp = tuple(str(x) for x in (tp if isinstance(tp, list) else [tp]))
            tg = _num(trim["gain"], f"{where}.trim.gain")
        gains = {c: _num(spec[c], f"{where}.{c}") for c in ("da", "de", "dr") if c in spec}
        clip = None
        if "clip_rad" in spec:
            c = spec["clip_rad"]
            if not isinstance(c, list) or len(c) != 2:
                raise AdapterError(f"{where}.clip_rad: must be [min, max], got {c!r}")
            clip = (_num(c[0], f"{where}.clip_rad[0]"), _num(c[1], f"{where}.clip_rad[1]"))
            if not clip[0] < clip[1]:
                raise AdapterError(f"{where}.clip_rad: min must be below max, got {c!r}")
        scale = None
        if "scale_of" in spec:
            so = spec["scale_of"]
            if not isinstance(so, dict) or set(so) != {"property", "gain"}:
                raise AdapterError(f"{where}.scale_of: must be {{property: ..., gain: ...}}, got {so!r}")
            scale = (str(so["property"]), _num(so["gain"], f"{where}.scale_of.gain"))
        value = _num(spec["value"], f"{where}.value") if "value" in spec else None
        kinds = sum(x is not None and x != {} for x in (gains or None, value, spec.get("abs_of"), scale))
        if kinds != 1:
            raise AdapterError(f"{where}: give exactly one of da/de/dr gains, value, abs_of, scale_of")
        s = Surface(str(prop), tp, tg, gains, value, spec.get("abs_of"), scale, clip, str(spec.get("note", "")))
        surfaces.append(s)
        for ctl, g in gains.items():
            if g and clip is not None and ctl not in limits:
                limits[ctl] = tuple(sorted((clip[0] / g, clip[1] / g)))
    for ctl in ("da", "de", "dr"):
        if not any(s.gains.get(ctl) for s in surfaces):
            raise AdapterError(f"{src}: key 'surfaces': no surface is driven by {ctl}")
    exp = d.get("experiment") or {}
    if not isinstance(exp, dict) or set(exp) - {"extend_authority", "why"}:
        raise AdapterError(f"{src}: key 'experiment': must be {{extend_authority: [surface, ...], why: text}}, "
                           f"got {exp!r}")
    ext = tuple(str(x) for x in exp.get("extend_authority", []) or [])
    for x in ext:
        if x not in sd:
            raise AdapterError(f"{src}: key 'experiment.extend_authority': {x!r} is not a surface of this adapter")
    if ext and not exp.get("why"):
        raise AdapterError(f"{src}: key 'experiment.why': an authority extension must say why (it is an experiment)")
    return Adapter(aircraft=d["aircraft"], title=str(d.get("title", d["aircraft"])), source=src,
                   surfaces=tuple(surfaces), neutralised=dict(d.get("neutralised") or {}),
                   patches=dict(d.get("patches") or {}), extend_authority=ext,
                   experiment=str(exp.get("why", "")), limits_rad=limits,
                   engines_running=bool(d.get("engines_running", True)),
                   init_properties={str(k): _num(v, f"{src}: key 'init_properties.{k}'")
                                    for k, v in (d.get("init_properties") or {}).items()},
                   jsbsim_root=jroot)


# --- the open-loop variant ----------------------------------------------------------------------
def shipped_root() -> Path:
    import jsbsim

    return Path(jsbsim.get_default_root_dir())


def _surface_xml(s: Surface, extend: bool) -> list[str]:
    name = s.prop
    lines = [f'      <fcs_function name="pss/openloop/{name.replace("/", "-")}">']
    if s.note:
        lines.append(f"        <!-- {escape(s.note).replace('--', '- -')} -->")  # '--' ends no comment
    lines.append("        <function>")
    if s.value is not None:
        lines.append(f"          <value>{_f(s.value)}</value>")
    elif s.abs_of is not None:
        lines.append(f"          <abs><property>{s.abs_of}</property></abs>")
    elif s.scale_of is not None:
        lines.append(f"          <product><property>{s.scale_of[0]}</property><value>{_f(s.scale_of[1])}</value></product>")
    else:
        lines.append("          <sum>")
        for tp in s.trim_props:
            lines.append(f"            <product><property>{tp}</property><value>{_f(s.trim_gain)}</value></product>")
        for ctl, g in s.gains.items():
            prop = NATIVE_CONTROL_PROPS.get(ctl, ctl)  # a pss control, or a probe's own property
            lines.append(f"            <product><property>{prop}</property><value>{_f(g)}</value></product>")
        lines.append("            <value>0.0</value>")
        lines.append("          </sum>")
    lines.append("        </function>")
    if s.clip is not None and not extend:
        lines.append(f"        <clipto><min>{_f(s.clip[0])}</min><max>{_f(s.clip[1])}</max></clipto>")
    lines.append(f"        <output>{name}</output>")
    lines.append("      </fcs_function>")
    return lines


_HOLD_XML = """
 <external_reactions>
  <property value="0.0">{hold}</property>
{torque_props}
  <!-- pss speed hold: along the velocity, cancels aerodynamic + propulsive + gravity forces along it -->
  <force name="pss-speed-hold" frame="WIND">
   <function>
    <product>
     <property>{hold}</property>
     <value>-1.0</value>
     <sum>
      <!-- (F_aero + F_prop) . v_hat, body axes, v_hat = (cos a cos b, sin b, sin a cos b) -->
      <product><sum><property>forces/fbx-aero-lbs</property><property>forces/fbx-prop-lbs</property></sum>
       <cos><property>aero/alpha-rad</property></cos><cos><property>aero/beta-rad</property></cos></product>
      <product><sum><property>forces/fby-aero-lbs</property><property>forces/fby-prop-lbs</property></sum>
       <sin><property>aero/beta-rad</property></sin></product>
      <product><sum><property>forces/fbz-aero-lbs</property><property>forces/fbz-prop-lbs</property></sum>
       <sin><property>aero/alpha-rad</property></sin><cos><property>aero/beta-rad</property></cos></product>
      <!-- m g . v_hat -->
      <product>
       <property>inertia/mass-slugs</property>
       <property>accelerations/gravity-ft_sec2</property>
       <sum>
        <product><value>-1.0</value><sin><property>attitude/theta-rad</property></sin><cos><property>aero/alpha-rad</property></cos><cos><property>aero/beta-rad</property></cos></product>
        <product><cos><property>attitude/theta-rad</property></cos><sin><property>attitude/phi-rad</property></sin><sin><property>aero/beta-rad</property></sin></product>
        <product><cos><property>attitude/theta-rad</property></cos><cos><property>attitude/phi-rad</property></cos><sin><property>aero/alpha-rad</property></sin><cos><property>aero/beta-rad</property></cos></product>
       </sum>
      </product>
     </sum>
    </product>
   </function>
   <location unit="IN"><x>0.0</x><y>0.0</y><z>0.0</z></location>
   <direction><x>{fwd}</x><y>0.0</y><z>0.0</z></direction>
  </force>
  <!-- pss engine torque at a zero time step: the body moment a turboprop delivers when stepped and
       not when JSBSim trims (settle_engines, trim_native); 0 whenever the model is stepped -->
{torque}
 </external_reactions>
"""

_PLANET_XML = f"""
 <planet name="pss-nonrotating-sphere">
  <equatorial_radius unit="FT">{_f(PLANET_RADIUS_FT)}</equatorial_radius>
  <polar_radius unit="FT">{_f(PLANET_RADIUS_FT)}</polar_radius>
  <rotation_rate unit="RAD/SEC">0.0</rotation_rate>
  <GM unit="FT3/SEC2">{_f(PLANET_GM_FT3_S2)}</GM>
  <J2>0.0</J2>
 </planet>
"""


def openloop_xml(adapter: Adapter, shipped_text: str) -> str:
    """The open-loop variant of a shipped aircraft file (see the module docstring).

    The shipped file's comments are dropped first: the edits below find elements by their tags,
    and a commented-out element (the F4N keeps an old ``<flight_control>`` in a comment) must not
    be taken for a live one.
    """
    t = re.sub(r"<!--.*?-->", "", shipped_text, flags=re.S)
    # no <output> of the shipped file: JSBSim opens (creates, truncates) its file at load time,
    # and a user's aircraft file may name any path; the variant's runs are read through properties
    # (the output directive has attributes; an FCS component's <output> has none and stays)
    t = re.sub(r"<output\s[^>]*/>|<output\s[^>]*[^/]>.*?</output>", "", t, flags=re.S)
    if "<planet" in t:
        raise AdapterError(f"{adapter.source}: aircraft {adapter.aircraft!r} defines its own planet")
    m = re.search(r"<fdm_config[^>]*>", t)
    if not m:
        raise AdapterError(f"{adapter.source}: the aircraft file of {adapter.aircraft!r} has no <fdm_config>")
    name = adapter.aircraft + VARIANT_SUFFIX
    head = re.sub(r'name="[^"]*"', f'name="{name}"', m.group(0), count=1)
    hold = _HOLD_XML.format(hold=SPEED_HOLD_PROP, fwd=_f(WIND_FORWARD_X), torque_props="\n".join(
        f'  <property value="0.0">{p}</property>' for p in ENGINE_TORQUE_PROPS), torque="\n".join(
        f'  <moment name="pss-engine-torque-{ax}" frame="BODY"><function><property>{p}</property></function>'
        f'<direction><x>{int(ax == "l")}</x><y>{int(ax == "m")}</y><z>{int(ax == "n")}</z></direction></moment>'
        for ax, p in zip("lmn", ENGINE_TORQUE_PROPS)))
    er = re.search(r"<external_reactions\s*>", t)
    if er:  # merge the speed hold into the shipped external reactions (f16: pushback, hook)
        inner = hold.split("<external_reactions>", 1)[1].rsplit("</external_reactions>", 1)[0]
        t = t[:er.end()] + inner + t[er.end():]
        hold = ""
    elif re.search(r"<external_reactions\s*/>", t):
        t = re.sub(r"<external_reactions\s*/>", "", t, count=1)
    t = t[:m.start()] + head + _PLANET_XML + hold + t[m.end():]
    # 1. overwrite channel
    lines = ['  <channel name="pss open loop (overwrites the shipped surface commands)">']
    for s in adapter.surfaces:
        lines += _surface_xml(s, s.prop in adapter.extend_authority)
    n_engines = len(re.findall(r"<engine\b", t))
    for i in range(n_engines):
        pos = f"fcs/throttle-pos-norm[{i}]"
        lines += [f'      <fcs_function name="pss/openloop/throttle-{i}">',
                  "        <function><sum>",
                  f"          <product><property>{pos}</property><difference><value>1.0</value>"
                  f"<property>{THROTTLE_FIX_PROP}</property></difference></product>",
                  f"          <product><property>{THROTTLE_FIXED_PROP}</property><property>{THROTTLE_FIX_PROP}</property>"
                  "</product>",
                  "        </sum></function>",
                  f"        <output>{pos}</output>",
                  "      </fcs_function>"]
    lines.append("  </channel>")
    decl = "".join(f'\n  <property value="0.0">{p}</property>' for p in
                   (*NATIVE_CONTROL_PROPS.values(), THROTTLE_FIX_PROP, THROTTLE_FIXED_PROP))
    block = decl + "\n" + "\n".join(lines) + "\n"
    # JSBSim runs the FCS channels in load order, which differs between aircraft files (the f104
    # and F4N keep their FCS in <system> files, the f16 and f15 in <flight_control>): the same
    # overwrite channel is written twice, last inside <flight_control> and as a last <system>,
    # so that whichever runs last writes the same values
    fc = list(re.finditer(r"<flight_control\b[^>]*?(/?)>", t))
    if len(fc) > 1:
        raise AdapterError(f"{adapter.source}: expected at most one <flight_control> in {adapter.aircraft!r}, "
                           f"found {len(fc)}")
    second = block.replace("pss/openloop/", "pss/openloop2/").replace(decl, "")
    if fc and fc[0].group(1):  # <flight_control .../>
        t = t[:fc[0].start()] + fc[0].group(0)[:-2] + ">" + second + "</flight_control>" + t[fc[0].end():]
    elif fc:
        end = t.index("</flight_control>", fc[0].end())
        t = t[:end] + second + t[end:]
    end = t.rindex("</fdm_config>")
    t = t[:end] + ' <system name="pss-open-loop">' + block + " </system>\n" + t[end:]
    # 4. alpha-dot through a property the importer can set
    a0 = t.index("<aerodynamics")
    a0e = t.index(">", a0) + 1
    a1 = t.index("</aerodynamics>")
    aero = t[a0e:a1].replace("aero/alphadot-rad_sec", ALPHADOT_PROP)
    pre = (f'\n  <property value="1.0">{ALPHADOT_GAIN_PROP}</property>'
           f'\n  <property value="0.0">{ALPHADOT_BIAS_PROP}</property>'
           f'\n  <function name="{ALPHADOT_PROP}">'
           f"\n   <sum><product><property>aero/alphadot-rad_sec</property><property>{ALPHADOT_GAIN_PROP}</property></product>"
           f"<property>{ALPHADOT_BIAS_PROP}</property></sum>\n  </function>\n")
    t = t[:a0e] + pre + aero + t[a1:]
    return t


def inline_aerodynamics(text: str, aircraft_dir: Path, root: Path) -> str:
    """``text`` with an ``<aerodynamics file="..."/>`` include replaced by the included file's element.

    The open-loop variant rewrites the alpha-dot property inside ``<aerodynamics>``, so it must
    hold it inline (Short_S23 keeps its aerodynamics in ``Systems/datcom_aero.xml``). The file is
    resolved and confined as JSBSim would resolve it (:func:`~pss.jsbsim_bridge.xml_safety.resolve_include`;
    :func:`write_private_root` has checked it before).
    """
    m = re.search(r"<aerodynamics\b[^>]*\bfile\s*=\s*\"([^\"]*)\"[^>]*/>", re.sub(r"<!--.*?-->", "", text, flags=re.S))
    if not m:
        return text
    path = resolve_include("aerodynamics", m.group(1), Path(aircraft_dir).resolve(), Path(root).resolve(),
                           f"aircraft/{Path(aircraft_dir).name}")
    inner = path.read_text(encoding="utf-8", errors="replace")
    inner = re.sub(r"<\?xml[^>]*\?>", "", re.sub(r"<\?xml-stylesheet[^>]*\?>", "", inner), count=1)
    inner = re.sub(r"<!--.*?-->", "", inner, flags=re.S).strip()
    if not inner.startswith("<aerodynamics"):
        raise AdapterError(f"{path}: an <aerodynamics file=...> include must hold an <aerodynamics> element")
    text = re.sub(r"<!--.*?-->", "", text, flags=re.S)
    return text[:m.start()] + inner + text[m.end():]


def write_private_root(adapter: Adapter, out_dir: str | Path) -> Path:
    """Write the open-loop variant into ``out_dir/jsbsim_root`` (a private JSBSim root) and return it.

    The shipped aircraft folder is copied beside it (its Systems, Engines), so the variant finds
    the same files; engines and shared systems are read from the shipped root. Idempotent.
    """
    src_dir = adapter.root / "aircraft" / adapter.aircraft
    src = src_dir / f"{adapter.aircraft}.xml"
    if not src.is_file():
        raise AdapterError(f"{adapter.source}: no aircraft {adapter.aircraft!r} in the JSBSim root {adapter.root} "
                           f"({src})")
    check_aircraft(adapter.root, adapter.aircraft)  # before JSBSim or the copy reads any of it
    root = Path(out_dir) / "jsbsim_root"
    name = adapter.aircraft + VARIANT_SUFFIX
    folder = root / "aircraft" / name
    text = openloop_xml(adapter, inline_aerodynamics(src.read_text(encoding="utf-8", errors="replace"), src_dir,
                                                     adapter.root))
    target = folder / f"{name}.xml"
    try:
        if target.read_text(encoding="utf-8") == text:
            return root  # already there (campaign workers call this for every run)
    except OSError:
        pass

    (root / "aircraft").mkdir(parents=True, exist_ok=True)
    build = Path(tempfile.mkdtemp(prefix=f".{name}-", dir=root / "aircraft"))
    shutil.copytree(src_dir, build, dirs_exist_ok=True, ignore=outside_root_entries(adapter.root))
    (build / f"{adapter.aircraft}.xml").unlink()
    (build / f"{name}.xml").write_text(text, encoding="utf-8")
    trash = None
    if folder.exists():
        trash = Path(tempfile.mkdtemp(prefix=f".{name}-old-", dir=root / "aircraft"))
        folder.replace(trash / "old")
    try:
        build.replace(folder)
    except OSError:  # another process put it there first; it is the same text or the next call fixes it
        shutil.rmtree(build, ignore_errors=True)
    if trash is not None:
        shutil.rmtree(trash, ignore_errors=True)
    return root


def build_native_fdm(adapter: Adapter, root: Path, rate_hz: float = DEFAULT_RATE_HZ,
                     integrator: str = DEFAULT_INTEGRATOR, log=None):
    """Load the open-loop variant from ``root`` (inside :func:`quiet_jsbsim`)."""
    import jsbsim

    fdm = jsbsim.FGFDMExec(str(root))
    fdm.set_debug_level(0)
    fdm.set_engine_path(str(adapter.root / "engine"))
    fdm.set_systems_path(str(adapter.root / "systems"))
    name = adapter.aircraft + VARIANT_SUFFIX
    try:
        ok = fdm.load_model(name)
    except jsbsim.BaseError as err:
        raise JSBSimError(f"JSBSim could not load {name}: {err}") from None
    if not ok:
        raise JSBSimError(f"JSBSim could not load {name}:\n{log.errors() if log else ''}")
    fdm.set_dt(1.0 / rate_hz)
    code = INTEGRATOR_CODES[integrator]
    for prop in ("rate/rotational", "rate/translational", "position/rotational", "position/translational"):
        fdm[f"simulation/integrator/{prop}"] = code
    for k, v in adapter.init_properties.items():
        fdm[k] = v
    return fdm


@dataclass
class NativeTrim:
    """Level-flight trim of the open-loop variant (JSBSim body axes, not principal)."""

    altitude_ft: float
    mach: float
    ic: dict[str, float]  # the ic/* values that reproduce the trimmed state
    commands: dict[str, float]  # fcs/*-cmd-norm, throttle
    surfaces: dict[str, float]
    alpha_body_rad: float
    theta_rad: float
    vt_fps: float
    qbar_psf: float
    weight_lb: float
    udot: float
    wdot: float
    pdot: float
    qdot: float
    rdot: float
    options: TrimOptions = field(default_factory=lambda: TrimOptions())
    #: body moment (l, m, n ft lb) standing in for the turboprops' torque at a zero time step
    engine_torque_lbsft: tuple[float, float, float] = (0.0, 0.0, 0.0)
    #: turboprop index -> thrust (lb) at the first trim, after settling at it, and at the final trim
    engines_settled: dict = field(default_factory=dict)


@dataclass(frozen=True)
class TrimOptions:
    """What the trim of the open-loop variant may change beyond altitude and Mach (defaults: as before).

    gamma_deg : flight-path angle, deg (negative: descending, e.g. a glider).
    throttle : None lets ``do_trim`` find the throttle (level flight needs thrust = drag). A number
        (0 .. 2; above 1 is the afterburner range of JSBSim's ``augmethod`` 2 engines, and 1 engages
        an ``augmethod`` 1 afterburner) fixes every engine's throttle and trims with the speed hold
        on, so that the hold carries the thrust excess or deficit along the flight path, as it does
        in every pss run of the model.
    fuel_pct : every tank filled to this percentage of its capacity (None: the model's own contents).
    pointmass_lb : point mass index -> weight, lb (payload, pilot, stores).
    """

    gamma_deg: float = 0.0
    throttle: float | None = None
    fuel_pct: float | None = None
    pointmass_lb: tuple[tuple[int, float], ...] = ()

    def __post_init__(self):
        g = self.gamma_deg
        if isinstance(g, bool) or not isinstance(g, (int, float)) or not -30.0 <= g <= 30.0:
            raise AdapterError(f"trim option gamma_deg: must be a flight-path angle within +-30 deg, got {g!r}")
        t = self.throttle
        if t is not None and (isinstance(t, bool) or not isinstance(t, (int, float)) or not 0.0 <= t <= 2.0):
            raise AdapterError(f"trim option throttle: must be between 0 and 2, got {t!r}")
        f = self.fuel_pct
        if f is not None and (isinstance(f, bool) or not isinstance(f, (int, float)) or not 0.0 <= f <= 100.0):
            raise AdapterError(f"trim option fuel_pct: must be a percentage 0 .. 100, got {f!r}")
        for i, w in self.pointmass_lb:
            if not (isinstance(i, int) and 0 <= i < 1000 and isinstance(w, (int, float)) and 0 <= w < 1e7):
                raise AdapterError(f"trim option pointmass_lb: index {i!r} must be 0 .. 999 and weight {w!r} "
                                   "0 .. 1e7 lb")

    @property
    def is_default(self) -> bool:
        return self == TrimOptions()

    def to_dict(self) -> dict:
        """The non-default options (recorded in an imported file's provenance)."""
        d = {}
        if self.gamma_deg != 0.0:
            d["gamma_deg"] = float(self.gamma_deg)
        if self.throttle is not None:
            d["throttle"] = float(self.throttle)
        if self.fuel_pct is not None:
            d["fuel_pct"] = float(self.fuel_pct)
        if self.pointmass_lb:
            d["pointmass_lb"] = [[int(i), float(w)] for i, w in self.pointmass_lb]
        return d

    @classmethod
    def from_dict(cls, d: dict | None) -> "TrimOptions":
        d = d or {}
        return cls(gamma_deg=d.get("gamma_deg", 0.0), throttle=d.get("throttle"), fuel_pct=d.get("fuel_pct"),
                   pointmass_lb=tuple((int(i), float(w)) for i, w in d.get("pointmass_lb", ())))

    def describe(self) -> str:
        """Words for the provenance's trim line."""
        parts = [f"flight-path angle {self.gamma_deg:g} deg" if self.gamma_deg else "level flight"]
        parts.append("throttle trimmed, speed hold off" if self.throttle is None else
                     f"throttle fixed at {self.throttle:g}, speed hold on (it carries the thrust excess or deficit)")
        if self.fuel_pct is not None:
            parts.append(f"every tank {self.fuel_pct:g} % full")
        for i, w in self.pointmass_lb:
            parts.append(f"point mass {i} {w:g} lb")
        return ", ".join(parts)


class TrimError(PssError, JSBSimError):
    """The open-loop variant does not trim at the condition; the message says which axis and what may help."""


#: The trim's axes: acceleration property, tolerance, what it balances, and what would help.
TRIM_AXES = (
    ("accelerations/udot-ft_sec2", 0.01, "thrust (throttle)",
     "the engines cannot balance the drag: try --throttle 1 or --afterburner (the speed hold then carries the "
     "rest, as in every pss run), a lower Mach number, or a descending --gamma-deg"),
    ("accelerations/wdot-ft_sec2", 0.01, "lift (angle of attack)",
     "lift cannot carry the weight here: try a higher Mach number, a lower altitude, less fuel (--fuel-pct), "
     "or a descending --gamma-deg (gliders)"),
    ("accelerations/qdot-rad_sec2", 1e-4, "pitching moment (elevator)",
     "the elevator cannot balance the pitching moment: check its deflection range (--surface-deg) or the "
     "centre of gravity (--fuel-pct, --pointmass-lb)"),
    ("accelerations/vdot-ft_sec2", 0.01, "side force (bank)", "the model is asymmetric at this condition "
     "(engine or propeller torque): try a lower --throttle or check the rudder's range"),
    ("accelerations/pdot-rad_sec2", 1e-4, "rolling moment (aileron)", "the ailerons cannot balance the rolling "
     "moment: check their deflection range (--surface-deg)"),
    ("accelerations/rdot-rad_sec2", 1e-4, "yawing moment (rudder)", "the rudder cannot balance the yawing "
     "moment: check its deflection range (--surface-deg) or lower --throttle"),
)


def trim_failure(fdm, aircraft: str, altitude_ft: float, mach: float, options: TrimOptions, why: str) -> TrimError:
    """A :class:`TrimError` naming every axis whose acceleration JSBSim's trim left above tolerance."""
    bad = []
    for prop, tol, what, help_ in TRIM_AXES:
        try:
            v = float(fdm[prop])
        except Exception:  # noqa: BLE001 - a model without the property: that axis cannot be judged
            continue
        if not (abs(v) <= tol):
            bad.append((abs(v) / tol if v == v else float("inf"), prop, v, what, help_))
    bad.sort(reverse=True)
    # JSBSim's trim says in its log when a control does not move its axis at all ("udot doesn't
    # appear to be trimmable": the throttle changes no thrust); that axis is then the cause
    said = " ".join(m for _, m in getattr(jsbsim_logger(), "records", ()))
    stuck = re.findall(r"(\w+) doesn't appear to be trimmable", said)
    for name in stuck:
        hit = [b for b in bad if b[1].split("/")[-1].startswith(name)]
        if hit:
            bad.remove(hit[0])
            bad.insert(0, hit[0][:2] + (f"{hit[0][2]:.3g}, and its control does not move it at all",) + hit[0][3:])
    cond = f"{altitude_ft:g} ft, Mach {mach:g} ({options.describe()})"
    nan = [b[1].split("/")[-1] for b in bad if isinstance(b[2], float) and b[2] != b[2]]
    if nan:
        return TrimError(f"{aircraft}: JSBSim could not trim at {cond}: the model computes NaN ({', '.join(nan)}); "
                         "a property it reads may need a value other than 0 (see the filled-in inputs, and give "
                         "them with --set PROP=VALUE)")
    if not bad:
        return TrimError(f"{aircraft}: JSBSim could not trim at {cond}: {why}")
    worst = bad[0]
    others = "; also " + ", ".join(f"{b[3]} ({b[1].split('/')[-1]} {b[2]:.3g})" for b in bad[1:]) if bad[1:] else ""
    val = worst[2] if isinstance(worst[2], str) else f"{worst[2]:.3g}"
    return TrimError(f"{aircraft}: JSBSim could not trim at {cond}: the {worst[3]} axis failed "
                     f"({worst[1].split('/')[-1]} {val}){others}; {worst[4]}")


def jsbsim_logger():
    """JSBSim's current logger (the collector of :func:`~pss.jsbsim_bridge.common.quiet_jsbsim` inside it)."""
    import jsbsim

    return jsbsim.get_logger()


def missing_property(err) -> str | None:
    """The property a JSBSim ``LogExceptionError`` says does not exist (an input FlightGear provides)."""
    m = re.search(r"The property (\S+) does not exist", str(err))
    return m.group(1) if m else None


def _run_ic(fdm, aircraft: str) -> None:
    """``run_ic`` with JSBSim's exceptions (a property no file defines, ...) as a :class:`JSBSimError`."""
    import jsbsim

    try:
        fdm.run_ic()
    except jsbsim.BaseError as err:
        miss = missing_property(err)
        if miss:
            raise TrimError(f"{aircraft}: the model reads the property {miss}, which none of its files defines "
                            f"(an input FlightGear provides); give it a value with --set {miss}=VALUE") from None
        raise TrimError(f"{aircraft}: JSBSim's run_ic failed: {str(err).strip()}") from None


def apply_loading(fdm, options: TrimOptions) -> None:
    """Fuel and point masses of ``options`` (before ``run_ic``)."""
    if options.fuel_pct is not None:
        for i in range(1000):
            prop = f"propulsion/tank[{i}]/contents-lbs"
            if not fdm.get_property_manager().hasNode(prop):
                break
            fdm[prop] = 1e12  # JSBSim clamps the contents to the capacity: this reads the capacity back
            fdm[prop] = fdm[prop] * options.fuel_pct / 100.0
            i += 1
    for i, w in options.pointmass_lb:
        prop = f"inertia/pointmass-weight-lbs[{i}]"
        if not fdm.get_property_manager().hasNode(prop):
            raise AdapterError(f"trim option pointmass_lb: the model has no point mass {i} ({prop})")
        fdm[prop] = w


_CMD = ("fcs/elevator-cmd-norm", "fcs/aileron-cmd-norm", "fcs/rudder-cmd-norm",
        "fcs/pitch-trim-cmd-norm", "fcs/roll-trim-cmd-norm", "fcs/yaw-trim-cmd-norm")


def trim_native(fdm, adapter: Adapter, altitude_ft: float, mach: float,
                options: TrimOptions | None = None) -> NativeTrim:
    """Full trim (``do_trim(1)``) at ``altitude_ft`` and ``mach``: level flight, speed hold off, unless
    ``options`` (:class:`TrimOptions`) say otherwise. A failure raises :class:`TrimError` naming the axis."""
    import jsbsim

    options = options or TrimOptions()
    fdm[SPEED_HOLD_PROP] = 0.0
    apply_loading(fdm, options)
    fdm["ic/h-sl-ft"] = altitude_ft
    fdm["ic/mach"] = mach
    fdm["ic/gamma-deg"] = float(options.gamma_deg)
    fdm["ic/phi-deg"] = 0.0
    fdm["ic/beta-deg"] = 0.0
    fdm["ic/psi-true-deg"] = 0.0
    fdm["ic/lat-gc-rad"] = 0.0
    fdm["ic/long-gc-rad"] = 0.0
    fdm["gear/gear-cmd-norm"] = 0.0
    fdm["gear/gear-pos-norm"] = 0.0
    _run_ic(fdm, adapter.aircraft)
    if adapter.engines_running:
        fdm["propulsion/set-running"] = -1
    n_eng = fdm.get_propulsion().get_num_engines()
    fix = options.throttle is not None
    fdm[THROTTLE_FIX_PROP] = 1.0 if fix else 0.0
    fdm[THROTTLE_FIXED_PROP] = float(options.throttle) if fix else 0.0
    if not fix:
        fdm["fcs/throttle-cmd-norm"] = 0.8
    else:
        for i in range(max(n_eng, 1)):
            fdm[f"fcs/throttle-cmd-norm[{i}]"] = float(options.throttle)
        fdm[SPEED_HOLD_PROP] = 1.0
    for p in ENGINE_TORQUE_PROPS:
        fdm[p] = 0.0
    _run_ic(fdm, adapter.aircraft)
    hold_at_cg(fdm)

    def do_trim():
        try:
            fdm.do_trim(1)
        except jsbsim.TrimFailureError as err:
            raise trim_failure(fdm, adapter.aircraft, altitude_ft, mach, options, str(err).strip()) from None
        except jsbsim.BaseError as err:
            miss = missing_property(err)
            raise TrimError(f"{adapter.aircraft}: JSBSim's trim failed at {altitude_ft:g} ft, Mach {mach:g}: "
                            + (f"the model reads the property {miss}, which none of its files defines; give it a "
                               f"value with --set {miss}=VALUE" if miss else str(err).strip())) from None

    hold = fdm[SPEED_HOLD_PROP]
    torque = (0.0, 0.0, 0.0)
    settled: dict = {}
    try:
        do_trim()
        if turboprop_engines(fdm):
            # a turboprop delivers no power at a zero time step (FGTurboProp's trim phase), so the
            # trim sees the propeller's thrust but not its torque reaction: settle the engines at
            # the trimmed state, take the propulsion moment they then deliver, less the one the
            # trim saw, as a body moment held while the model is evaluated at a zero time step,
            # and trim again
            m0 = np.array([fdm[f"moments/{ax}-prop-lbsft"] for ax in "lmn"])
            settled = settle_engines(fdm)
            m1 = np.array([fdm[f"moments/{ax}-prop-lbsft"] for ax in "lmn"])
            torque = tuple(float(x) for x in m1 - m0)
            for p, v in zip(ENGINE_TORQUE_PROPS, torque):
                fdm[p] = v
            fdm[SPEED_HOLD_PROP] = hold
            _run_ic(fdm, adapter.aircraft)
            do_trim()
    finally:
        fdm[SPEED_HOLD_PROP] = 0.0
    ic = {"ic/h-sl-ft": fdm["position/h-sl-ft"], "ic/u-fps": fdm["velocities/u-fps"],
          "ic/v-fps": fdm["velocities/v-fps"], "ic/w-fps": fdm["velocities/w-fps"],
          "ic/p-rad_sec": fdm["velocities/p-rad_sec"], "ic/q-rad_sec": fdm["velocities/q-rad_sec"],
          "ic/r-rad_sec": fdm["velocities/r-rad_sec"], "ic/phi-rad": fdm["attitude/phi-rad"],
          "ic/theta-rad": fdm["attitude/theta-rad"], "ic/psi-true-rad": fdm["attitude/psi-rad"],
          "ic/lat-gc-rad": 0.0, "ic/long-gc-rad": 0.0}
    cmds = {p: fdm[p] for p in _CMD}
    for i in range(n_eng):
        cmds[f"fcs/throttle-cmd-norm[{i}]"] = fdm[f"fcs/throttle-cmd-norm[{i}]"]
    cmds[THROTTLE_FIX_PROP] = fdm[THROTTLE_FIX_PROP]
    cmds[THROTTLE_FIXED_PROP] = fdm[THROTTLE_FIXED_PROP]
    return NativeTrim(
        altitude_ft=altitude_ft, mach=mach, ic=ic, commands=cmds,
        surfaces={s.prop: fdm[s.prop] for s in adapter.surfaces},
        alpha_body_rad=fdm["aero/alpha-rad"], theta_rad=fdm["attitude/theta-rad"],
        vt_fps=fdm["velocities/vt-fps"], qbar_psf=fdm["aero/qbar-psf"],
        weight_lb=fdm["inertia/weight-lbs"],
        udot=fdm["accelerations/udot-ft_sec2"], wdot=fdm["accelerations/wdot-ft_sec2"],
        pdot=fdm["accelerations/pdot-rad_sec2"], qdot=fdm["accelerations/qdot-rad_sec2"],
        rdot=fdm["accelerations/rdot-rad_sec2"], options=options, engine_torque_lbsft=torque,
        engines_settled={i: (a, b, fdm[f"propulsion/engine[{i}]/thrust-lbs"]) for i, (a, b) in settled.items()})


#: The airframe's integrators: 0 (JSBSim's ``eNone``) freezes the state while every model, the
#: engines among them, goes on being computed with the time step.
_INTEGRATOR_PROPS = tuple(f"simulation/integrator/{p}" for p in
                          ("rate/rotational", "rate/translational", "position/rotational", "position/translational"))
#: Seconds of engine time at the frozen trim state before a run (:func:`settle_engines`).
SETTLE_S = 3.0


def turboprop_engines(fdm) -> list[int]:
    """Indices of the engines that are JSBSim turboprops (``FGTurboProp`` binds ``ielu_intervent``)."""
    pm = fdm.get_property_manager()
    return [i for i in range(fdm.get_propulsion().get_num_engines())
            if pm.hasNode(f"propulsion/engine[{i}]/ielu_intervent")]


def settle_engines(fdm, seconds: float = SETTLE_S) -> dict[int, tuple[float, float]]:
    """Carry JSBSim turboprops from the trim into time stepping at their trimmed spool speed.

    At the first time step after a trim or ``run_ic`` (both evaluate the model with a zero time
    step), JSBSim 1.3's ``FGTurboProp`` leaves its trim phase by setting N1 to idle, whatever the
    throttle: at throttle 1 the DHC6's thrust falls from 840 to 295 lb within 1.2 s while N1 spools
    back up, and the airplane pitches and slows. Here the airframe is frozen (integrators off,
    the time step kept), one step is taken, N1 is set back to its trimmed value, and the engines
    run ``seconds`` more at the frozen trim state, so that the propeller settles at the engine's
    own steady state there; then the integrators are restored. No-op without turboprops. Call it
    after the last ``run_ic`` and before the first step of a run.

    Parameters
    ----------
    fdm : jsbsim.FGFDMExec after ``run_ic`` at the state the run starts from.
    seconds : engine time after the first step, s.

    Returns
    -------
    dict
        engine index -> (thrust at the trim, thrust after settling), lb.
    """
    engines = turboprop_engines(fdm)
    if not engines:
        return {}
    n1 = {i: fdm[f"propulsion/engine[{i}]/n1"] for i in engines}
    thrust0 = {i: fdm[f"propulsion/engine[{i}]/thrust-lbs"] for i in engines}
    saved = [fdm[p] for p in _INTEGRATOR_PROPS]
    trim_status = fdm.get_trim_status()
    fdm.set_trim_status(False)
    try:
        for p in _INTEGRATOR_PROPS:
            fdm[p] = 0
        fdm.run()
        for i in engines:
            fdm[f"propulsion/engine[{i}]/n1"] = n1[i]
        for _ in range(int(round(seconds / fdm.get_delta_t()))):
            fdm.run()
    finally:
        for p, v in zip(_INTEGRATOR_PROPS, saved):
            fdm[p] = v
        fdm.set_trim_status(trim_status)
    return {i: (thrust0[i], fdm[f"propulsion/engine[{i}]/thrust-lbs"]) for i in engines}


def inertia_tensor(fdm) -> np.ndarray:
    """The inertia tensor (slug ft^2, JSBSim body axes) as a plain array (jsbsim returns np.matrix)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PendingDeprecationWarning)
        return np.array(np.asarray(fdm.get_mass_balance().get_J()).tolist(), dtype=float)


def hold_at_cg(fdm) -> None:
    """Put the speed-hold force at the current centre of gravity (no moment about it).

    The shipped models' CG is not at the structural origin (f104: x 327 in, z -37 in); a force at
    the origin would pitch the airplane whenever the hold acts.
    """
    for ax in "xyz":
        fdm[f"external_reactions/pss-speed-hold/location-{ax}-in"] = fdm[f"inertia/cg-{ax}-in"]


def restore_trim(fdm, trim: NativeTrim, controls=(0.0, 0.0, 0.0), state: dict | None = None) -> None:
    """Set the trimmed state (or ``state``: ic/* overrides) and controls, and ``run_ic``."""
    hold_at_cg(fdm)
    for k, v in trim.commands.items():
        fdm[k] = v
    for k, v in trim.ic.items():
        fdm[k] = v
    if state:
        for k, v in state.items():
            fdm[k] = v
    for prop, v in zip(NATIVE_CONTROL_PROPS.values(), controls):
        fdm[prop] = v
    for prop, v in zip(ENGINE_TORQUE_PROPS, trim.engine_torque_lbsft):
        fdm[prop] = v
    fdm.run_ic()


# --- the jsbsim_native simulator -------------------------------------------------------------------
_RUN_PROPS = ("velocities/p-rad_sec", "velocities/q-rad_sec", "velocities/r-rad_sec",
              "velocities/u-aero-fps", "velocities/v-aero-fps", "velocities/w-aero-fps",
              "attitude/phi-rad", "attitude/theta-rad", "attitude/psi-rad",
              "velocities/vt-fps", "position/h-sl-ft")
NATIVE_COLUMNS = ("t", "p", "q", "r", "alpha_deg", "beta_deg", "phi_deg", "theta_deg", "V_fps", "h_ft")


def _dcm(phi, theta, psi):
    """Local-to-body direction cosine matrices (n, 3, 3) of 3-2-1 Euler angles."""
    cf, sf, ct, st, cp, sp = np.cos(phi), np.sin(phi), np.cos(theta), np.sin(theta), np.cos(psi), np.sin(psi)
    D = np.empty(np.shape(phi) + (3, 3))
    D[..., 0, 0] = ct * cp
    D[..., 0, 1] = ct * sp
    D[..., 0, 2] = -st
    D[..., 1, 0] = sf * st * cp - cf * sp
    D[..., 1, 1] = sf * st * sp + cf * cp
    D[..., 1, 2] = sf * ct
    D[..., 2, 0] = cf * st * cp + sf * sp
    D[..., 2, 1] = cf * st * sp - sf * cp
    D[..., 2, 2] = cf * ct
    return D


def to_principal(raw: np.ndarray, T: np.ndarray) -> np.ndarray:
    """Body-axis samples (n, 12: t + :data:`_RUN_PROPS`) -> (n, 10) :data:`NATIVE_COLUMNS` in principal axes.

    Rates and the velocity are rotated with ``T``; alpha, beta from the principal velocity;
    phi, theta are the Euler angles of the principal frame (``T`` times the body DCM), in rad here.
    """
    t = raw[:, 0]
    w = raw[:, 1:4] @ T.T
    v = raw[:, 4:7] @ T.T
    V = np.linalg.norm(v, axis=1)
    alpha = np.arctan2(v[:, 2], v[:, 0])
    beta = np.arcsin(np.clip(v[:, 1] / np.where(V > 0, V, 1.0), -1, 1))
    D = T @ _dcm(raw[:, 7], raw[:, 8], raw[:, 9])
    phi = np.arctan2(D[:, 1, 2], D[:, 2, 2])
    theta = -np.arcsin(np.clip(D[:, 0, 2], -1, 1))
    return np.column_stack([t, w, alpha, beta, phi, theta, raw[:, 10], raw[:, 11]])


_FROM_AIRPLANE: dict = {}


@dataclass
class NativeModel:
    """One shipped aircraft at one flight condition, open loop through its adapter (``jsbsim_native``)."""

    adapter: Adapter
    root: Path
    altitude_ft: float
    mach: float
    T: np.ndarray
    trim: NativeTrim | None = None
    airplane: Any = None  # the imported Airplane (for the detector), if known
    trim_options: TrimOptions | None = None

    @classmethod
    def from_import(cls, res) -> "NativeModel":
        return cls(res.adapter, res.root, res.trim.altitude_ft, res.trim.mach, res.T, res.trim, res.airplane,
                   res.trim.options)

    @classmethod
    def from_airplane(cls, ap, root_dir: str | Path | None = None) -> "NativeModel":
        """The original model of an imported airplane (its provenance names aircraft, condition, adapter).

        Cached per process (airplane provenance and root folder), so that repeated runs of one
        airplane (an onset search, a campaign worker) write and load its private root once.
        """
        key = (getattr(ap, "provenance", ""), getattr(ap, "source", ""), str(root_dir))
        hit = _FROM_AIRPLANE.get(key)
        if hit is None:
            hit = _FROM_AIRPLANE[key] = cls._from_airplane(ap, root_dir)
        return hit

    @classmethod
    def _from_airplane(cls, ap, root_dir):
        prov = getattr(ap, "provenance", "") or ""
        if "jsbsim-source: " not in prov:
            raise ValueError(f"airplane {ap.name!r} ({ap.source or 'no file'}) was not imported from a JSBSim "
                             "aircraft (no 'jsbsim-source:' line in its provenance), so it has no jsbsim_native model")
        src = json.loads(prov.split("jsbsim-source: ", 1)[1].splitlines()[0])
        ad = load_adapter(src["adapter"] if Path(src["adapter"]).is_file() else src["aircraft"])
        want = src.get("adapter_sha256")
        if want and hashlib.sha256(Path(ad.source).read_bytes()).hexdigest()[:16] != want:
            # never run the original model through another adapter than the import's (a relative path read
            # from another folder, an edited file): its surfaces, stops and experiments may differ
            raise AdapterError(f"{ap.source or ap.name}: imported through the adapter {src['adapter']} (sha256 {want}); "
                               f"{'that file differs now' if Path(src['adapter']).is_file() else 'no such file from ' + os.getcwd()}"
                               f" and {ad.source} is another adapter: import the aircraft again (pss import-jsbsim)")
        if root_dir is None:
            root_dir = Path(ap.source).resolve().parent if ap.source and Path(ap.source).is_file() else \
                Path(tempfile.mkdtemp(prefix="pss-native-"))
        root = write_private_root(ad, root_dir)
        return cls(ad, root, src["altitude_ft"], src["mach"], np.array(src["T"]), None, ap,
                   TrimOptions.from_dict(src.get("trim")))

    def _fdm(self, rate_hz, integrator, log):
        fdm = build_native_fdm(self.adapter, self.root, rate_hz, integrator, log)
        tr = trim_native(fdm, self.adapter, self.altitude_ft, self.mach, self.trim_options)
        if self.trim is None:
            self.trim = tr
        return fdm, tr

    def simulate(self, schedule, t_end: float, dt_out: float = 0.01, speed_hold: bool = True,
                 rate_hz: float = DEFAULT_RATE_HZ, integrator: str = DEFAULT_INTEGRATOR):
        """Time history under ``schedule`` (rad from trim), columns :data:`NATIVE_COLUMNS` (principal axes)."""
        data, t_div = self.run(schedule, t_end, dt_out, speed_hold, rate_hz, integrator)
        ap = self.airplane
        df = jsbsim_frame(data, ap.name if ap is not None else self.adapter.aircraft, ap, "jsbsim_native",
                          schedule, t_div, speed_hold)
        df.attrs.update(self.attrs())
        return df

    def attrs(self) -> dict:
        """What a run of this model records beside its states (experiment, adapter source)."""
        return {"experiment": self.adapter.experiment if self.adapter.is_experiment else "",
                "adapter": self.adapter.source}

    def run(self, schedule, t_end: float, dt_out: float = 0.01, speed_hold: bool = True,
            rate_hz: float = DEFAULT_RATE_HZ, integrator: str = DEFAULT_INTEGRATOR):
        """The run of :meth:`simulate` as rows (t s, p, q, r rad/s, alpha, beta, phi, theta rad in
        principal axes, phi wrapped, V ft/s, h ft) and the divergence time (s, NaN if none)."""
        k = int(round(dt_out * rate_hz))
        if k < 1 or abs(dt_out * rate_hz - k) > 1e-9:
            raise ValueError(f"dt_out ({dt_out!r} s) must be a whole number of JSBSim steps (rate {rate_hz!r} Hz)")
        if not t_end > 0:
            raise ValueError(f"t_end must be positive, got {t_end!r}")
        with quiet_jsbsim() as log:
            fdm, tr = self._fdm(rate_hz, integrator, log)
            da0, de0, dr0 = (float(x) for x in schedule.controls(0.0))
            restore_trim(fdm, tr, (da0, de0, dr0))
            fdm.set_trim_status(False)
            fdm[SPEED_HOLD_PROP] = 1.0 if speed_hold else 0.0
            fdm[ALPHADOT_GAIN_PROP] = 1.0
            fdm[ALPHADOT_BIAS_PROP] = 0.0
            for p in ENGINE_TORQUE_PROPS:  # stepped, the engines deliver their torque themselves
                fdm[p] = 0.0
            fdm.run_ic()
            settle_engines(fdm)
            n_out = int(round(t_end / dt_out))
            n_steps = n_out * k
            ts = np.arange(n_steps) / rate_hz
            ctl = schedule.controls(ts)
            pm = fdm.get_property_manager()
            setters, values = [], []
            for prop, vals in zip(NATIVE_CONTROL_PROPS.values(), ctl):
                vals = np.broadcast_to(np.asarray(vals, float), ts.shape)
                if np.any(vals != vals[0]) or vals[0] != 0.0:
                    setters.append(pm.get_node(prop).set_double_value)
                    values.append(vals.tolist())
            getters = [pm.get_node(p).get_double_value for p in _RUN_PROPS]
            b = DIVERGENCE_BOUND  # rates bounded and finite, airspeed (vt-fps, index 9) positive
            out, t_div = sample_run(fdm, setters, values, getters, n_out, k, dt_out,
                                    lambda v: abs(v[0]) < b and abs(v[1]) < b and abs(v[2]) < b and v[9] > 0.0)
            del fdm
        return to_principal(out, self.T), t_div
