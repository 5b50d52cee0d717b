"""What the JSBSim bridge's modules share: JSBSim's log collector, its error, and the constants
of the generated and open-loop models (planet, speed hold, control properties, integrators).

It imports nothing of pss beyond :mod:`pss.core`, so :mod:`~pss.jsbsim_bridge.export`,
:mod:`~pss.jsbsim_bridge.run`, :mod:`~pss.jsbsim_bridge.native` and the importer all import it
and none of them needs another to reach these.
"""

from __future__ import annotations

import contextlib

from ..core.model.airplane import G_FPS2

#: Planet: WGS84 equatorial radius, ft; GM so that sea-level gravity is g0.
PLANET_RADIUS_FT = 20925646.32546
PLANET_GM_FT3_S2 = G_FPS2 * PLANET_RADIUS_FT ** 2

#: Declared control properties of the generated models (rad).
CONTROL_PROPS = {"da": "fcs/pss-da-rad", "de": "fcs/pss-de-rad", "dr": "fcs/pss-dr-rad"}
#: The speed hold's switch (1 on, 0 off), in generated models and open-loop variants alike.
SPEED_HOLD_PROP = "pss/speed-hold"
#: The trim condition stored in a generated model as ``pss/trim/<name>``.
TRIM_PROPS = ("h-sl-ft", "vt-fps", "alpha-rad", "theta-rad", "qbar-psf", "gravity-ft_sec2")

#: x component, in JSBSim's external-force WIND frame, of the unit vector along the velocity.
#: In JSBSim 1.3 the WIND frame of an external force is the standard wind frame (x forward along
#: the velocity, transformed with Tw2b), whatever older header comments say; so forward is +1
#: (checked by tests/test_jsbsim_run.py::test_speed_hold_force_cancels_drag_at_trim).
WIND_FORWARD_X = 1.0

#: JSBSim integrator codes (simulation/integrator/...): 1 rect. Euler, 2 trapezoidal, 3 AB2, 4 AB3, 5 AB4.
INTEGRATOR_CODES = {"euler": 1, "trapezoidal": 2, "ab2": 3, "ab3": 4, "ab4": 5}
DEFAULT_RATE_HZ = 200.0
DEFAULT_INTEGRATOR = "ab3"


def fmt_float(x: float) -> str:
    """Stable float text: shortest string that reads back as the same double."""
    x = float(x)
    if x == 0.0:
        return "0.0"  # also folds -0.0, so the text never depends on a sign of zero
    return repr(x)


class JSBSimError(RuntimeError):
    """JSBSim refused the model or the run; the message carries JSBSim's own log."""


try:  # the logger class needs jsbsim; importing this module must not fail without it
    import jsbsim as _jsbsim

    class _CollectingLogger(_jsbsim.FGLogger):
        """Collects JSBSim log records instead of printing them."""

        def __init__(self):
            super().__init__()
            self.records: list[tuple[int, str]] = []
            self._parts: list[str] = []
            self._level = 0

        def set_level(self, level):
            self._level = int(level)
            self._parts = []

        def file_location(self, filename, line):
            self._parts.append(f"[{filename}:{line}] ")

        def message(self, message):
            self._parts.append(message)

        def format(self, format):
            pass

        def flush(self):
            text = "".join(self._parts).strip()
            if text:
                self.records.append((self._level, text))
            self._parts = []

        def errors(self) -> str:
            return "\n".join(m for lvl, m in self.records if lvl >= int(_jsbsim.LogLevel.WARN))
except ImportError:  # pragma: no cover
    _jsbsim = None


@contextlib.contextmanager
def quiet_jsbsim():
    """Route JSBSim's log to a collector and set its debug level to 0 for the block.

    Yields the collector (``.records``, ``.errors()``); the previous logger is restored after.
    """
    import jsbsim

    previous = jsbsim.get_logger()
    log = _CollectingLogger()
    jsbsim.set_logger(log)
    base = jsbsim.FGJSBBase()
    old_level = base.debug_lvl
    base.debug_lvl = 0  # also silences the start-up banner of FGFDMExec
    try:
        yield log
    finally:
        base.debug_lvl = old_level
        jsbsim.set_logger(previous)
