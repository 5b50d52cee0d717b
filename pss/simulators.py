"""The simulators pss can check a prediction against: one registry, read by every room that names them.

Each simulator is one frozen :class:`Simulator`: its name (the ``model=`` of
:func:`pss.simulation.run`, a campaign's ``checks:`` entry, ``pss simulate --model``), its label in
words, the runner :func:`pss.simulation.run` dispatches to, whether the vectorised integrator can run
it in batches, what it needs (jsbsim, an airplane imported from a JSBSim aircraft), and its line styles
in the report's figures (matplotlib) and in the recordings (rerun). The campaign schema's ``Check``,
the default checks, the recording colours, the report styles and the ``--model`` choices are derived
from :data:`SIMULATORS`.

Each entry is a :class:`typing.NamedTuple` (immutable, like a frozen dataclass) because the command
line reads this module to build ``pss simulate --model``: :mod:`dataclasses` would add its import of
:mod:`inspect` (~40 ms, a quarter of ``pss --help``) to every start-up.

The integrator's own switch between the two Appendix-A variants stays in
:data:`pss.core.simulate.integrate.MODELS` (the core imports nothing from above); the entries whose runner is
``"integrator"`` are exactly its keys, with ``with_weight`` equal to its value (checked by
``tests/test_simulators.py``). This module imports nothing heavy, so that the campaign schema and the
command line can read it at start-up.
"""

from __future__ import annotations

from typing import NamedTuple

from .core.errors import PssError

#: the runners :func:`pss.simulation.run` knows
RUNNERS = ("integrator", "jsbsim", "jsbsim_native")


class Simulator(NamedTuple):
    """One simulator and how it is run and drawn.

    Attributes
    ----------
    name : the model name (``"appendix_a"``).
    label : the name in words, for tables and the summary (``"Appendix A"``).
    runner : one of :data:`RUNNERS`: ``"integrator"`` (:func:`pss.core.simulate.integrate.integrate`, the
        name passed on as its ``model``), ``"jsbsim"`` (:mod:`pss.jsbsim_bridge.run`) or
        ``"jsbsim_native"`` (:mod:`pss.jsbsim_bridge.native`).
    batchable : runs many cases at once (:func:`pss.simulation.simulate_batch`).
    with_weight : the equations carry the weight (g/V) terms.
    needs_jsbsim : needs the jsbsim package.
    needs_native : needs an airplane imported from a shipped JSBSim aircraft (its original is run).
    default_check : one of the checks a campaign study runs when it names none, and a choice of
        ``pss simulate --model``.
    rgb : line colour of the figures (0-255 per channel).
    legend : legend text of the figures.
    mpl_lw : matplotlib line width, points.
    mpl_ls : matplotlib line style (``"-"``, ``"-."`` or an on-off dash tuple).
    zorder : matplotlib drawing order (higher on top).
    rerun_width : line width of the recordings, px.
    rerun_rgb : line colour of the recordings (0-255), when it differs from ``rgb``.
    """

    name: str
    label: str
    runner: str
    batchable: bool
    with_weight: bool
    needs_jsbsim: bool
    needs_native: bool
    default_check: bool
    rgb: tuple[int, int, int]
    legend: str
    mpl_lw: float
    mpl_ls: str | tuple
    zorder: int
    rerun_width: float
    rerun_rgb: tuple[int, int, int] | None = None

    @property
    def hex(self) -> str:
        """``rgb`` as a ``#rrggbb`` string (what matplotlib is given)."""
        return "#{:02x}{:02x}{:02x}".format(*self.rgb)

    @property
    def recording_rgb(self) -> tuple[int, int, int]:
        """Line colour of the recordings (0-255 per channel)."""
        return self.rerun_rgb if self.rerun_rgb is not None else self.rgb

    def mpl_style(self) -> dict:
        """Keyword arguments of ``Axes.plot`` for this simulator's lines."""
        return dict(color=self.hex, label=self.legend, lw=self.mpl_lw, ls=self.mpl_ls, zorder=self.zorder)


# Appendix A and JSBSim often lie on top of each other: Appendix A is drawn wide and solid beneath,
# JSBSim dashed and thinner above it, so that where the two coincide both stay visible (blue with red
# dashes) and the legend says so; gravity-free dash-dotted. The colours are matplotlib's tab10.
def checked(*simulators: Simulator) -> tuple[Simulator, ...]:
    """The registry's entries, each with a known runner and a unique name; ValueError otherwise."""
    seen = set()
    for s in simulators:
        if s.runner not in RUNNERS:
            raise ValueError(f"simulator {s.name!r}: runner must be one of {RUNNERS}, got {s.runner!r}")
        if s.name in seen:
            raise ValueError(f"simulator {s.name!r} is registered twice")
        seen.add(s.name)
    return tuple(simulators)


SIMULATORS: tuple[Simulator, ...] = checked(
    Simulator("appendix_a", "Appendix A", "integrator", batchable=True, with_weight=True, needs_jsbsim=False,
              needs_native=False, default_check=True, rgb=(31, 119, 180),
              legend="Appendix A (gravity; wide solid, beneath)", mpl_lw=2.6, mpl_ls="-", zorder=3,
              rerun_width=3.5),
    Simulator("gravity_free", "gravity-free", "integrator", batchable=True, with_weight=False, needs_jsbsim=False,
              needs_native=False, default_check=True, rgb=(44, 160, 44), legend="gravity-free", mpl_lw=1.3,
              mpl_ls="-.", zorder=4, rerun_width=2.0),
    Simulator("jsbsim", "JSBSim", "jsbsim", batchable=False, with_weight=True, needs_jsbsim=True,
              needs_native=False, default_check=True, rgb=(214, 39, 40), legend="JSBSim 6-DOF (dashed, on top)",
              mpl_lw=1.3, mpl_ls=(0, (5, 3)), zorder=5, rerun_width=1.2),
    # the recordings draw the original JSBSim aircraft in JSBSim's red, the figures in purple
    Simulator("jsbsim_native", "JSBSim native", "jsbsim_native", batchable=False, with_weight=True,
              needs_jsbsim=True, needs_native=True, default_check=False, rgb=(148, 103, 189),
              legend="JSBSim native (dotted, on top)", mpl_lw=1.5, mpl_ls=(0, (1.5, 1.5)), zorder=6,
              rerun_width=1.2, rerun_rgb=(214, 39, 40)),
)

BY_NAME: dict[str, Simulator] = {s.name: s for s in SIMULATORS}
#: every simulator name, in registry order
NAMES: tuple[str, ...] = tuple(BY_NAME)
#: the checks a campaign study runs when it names none; also the ``pss simulate --model`` choices
DEFAULT_CHECKS: tuple[str, ...] = tuple(s.name for s in SIMULATORS if s.default_check)
#: the simulators the vectorised integrator runs (the paper cases, the ensemble's claims)
BATCHABLE: tuple[str, ...] = tuple(s.name for s in SIMULATORS if s.batchable)
#: the integrator without and with the weight terms, whose end states flag gravity dominance
GRAVITY_PAIR: tuple[str, str] = (
    next(s.name for s in SIMULATORS if s.runner == "integrator" and not s.with_weight),
    next(s.name for s in SIMULATORS if s.runner == "integrator" and s.with_weight),
)


class UnknownSimulator(PssError, ValueError):
    """A model name that is not in :data:`SIMULATORS`."""


def get(name: str) -> Simulator:
    """The simulator called ``name``; :class:`UnknownSimulator` naming the choices otherwise."""
    try:
        return BY_NAME[name]
    except (KeyError, TypeError):
        raise UnknownSimulator(f"model must be one of {NAMES}, got {name!r}") from None


def base_of(name: str, sep: str = "_") -> Simulator | None:
    """The simulator a series name belongs to: its own name, or the longest simulator name it starts
    with followed by ``sep`` (``"appendix_a_onset"`` -> Appendix A); None for any other name."""
    for s in sorted(SIMULATORS, key=lambda s: len(s.name), reverse=True):
        if name == s.name or name.startswith(s.name + sep):
            return s
    return None
