"""Control input schedules shared by every simulator (Appendix A, gravity-free, JSBSim).

A schedule gives (da, de, dr) in radians as a function of time in seconds. Schedules are plain
frozen dataclasses, so they pickle (for process pools and Dask) and compare equal by value.

Shapes:
- constant from t = 0 (Figs. 3, 7, 12 of the paper);
- rectangular pulse: held for ``duration`` seconds from ``start``, then centred (Fig. 1);
- step at ``start``; ramp from ``start`` reaching full value after ``duration`` seconds.
Several :class:`Channel` objects combine additively in one :class:`Schedule`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from ..errors import ArgumentError

CONTROLS = ("da", "de", "dr")
SHAPES = ("constant", "step", "pulse", "ramp")


@dataclass(frozen=True)
class Channel:
    """One input on one control surface.

    Parameters
    ----------
    control : "da", "de" or "dr".
    amplitude : rad.
    shape : "constant" (from t=0), "step" (from ``start``), "pulse" (from ``start`` for ``duration``),
        "ramp" (linear from ``start`` to full amplitude at ``start + duration``, then held).
    start, duration : s.
    """

    control: str
    amplitude: float
    shape: str = "constant"
    start: float = 0.0
    duration: float = 0.0

    def __post_init__(self):
        if self.control not in CONTROLS:
            raise ArgumentError(f"control must be one of {CONTROLS}, got {self.control!r}")
        if self.shape not in SHAPES:
            raise ArgumentError(f"shape must be one of {SHAPES}, got {self.shape!r}")
        if self.shape in ("pulse", "ramp") and not self.duration > 0:
            raise ArgumentError(f"a {self.shape} needs a positive duration, got {self.duration!r}")

    def value(self, t):
        """Deflection (rad) at time(s) ``t``; vectorised over ``t``."""
        t = np.asarray(t, dtype=float)
        a = self.amplitude
        if self.shape == "constant":
            return np.full_like(t, a)
        if self.shape == "step":
            return np.where(t >= self.start, a, 0.0)
        if self.shape == "pulse":
            return np.where((t >= self.start) & (t < self.start + self.duration), a, 0.0)
        return a * np.clip((t - self.start) / self.duration, 0.0, 1.0)  # ramp

    def breakpoints(self) -> tuple[float, ...]:
        """Times where the input is not smooth (an integrator should stop there)."""
        if self.shape == "constant":
            return ()
        if self.shape == "step":
            return (self.start,)
        return (self.start, self.start + self.duration)


@dataclass(frozen=True)
class Schedule:
    """Sum of channels; ``controls(t)`` returns (da, de, dr) in rad."""

    channels: tuple[Channel, ...] = field(default_factory=tuple)

    @classmethod
    def from_deg(cls, da_deg: float = 0.0, de_deg: float = 0.0, dr_deg: float = 0.0,
                 pulse_s: float | None = None) -> "Schedule":
        """The paper's inputs: constant elevator and rudder; aileron constant, or a pulse of ``pulse_s``."""
        chans = []
        if de_deg:
            chans.append(Channel("de", np.radians(de_deg)))
        if dr_deg:
            chans.append(Channel("dr", np.radians(dr_deg)))
        if da_deg:
            if pulse_s is None:
                chans.append(Channel("da", np.radians(da_deg)))
            else:
                chans.append(Channel("da", np.radians(da_deg), "pulse", 0.0, pulse_s))
        return cls(tuple(chans))

    def controls(self, t):
        """(da, de, dr) in rad at time(s) ``t``."""
        t = np.asarray(t, dtype=float)
        out = {c: np.zeros_like(t) for c in CONTROLS}
        for ch in self.channels:
            out[ch.control] = out[ch.control] + ch.value(t)
        return out["da"], out["de"], out["dr"]

    def breakpoints(self) -> tuple[float, ...]:
        return tuple(sorted({b for ch in self.channels for b in ch.breakpoints() if b > 0}))

    def final(self) -> tuple[float, float, float]:
        """Controls after the last breakpoint (what the airplane is left with)."""
        t = (self.breakpoints()[-1] if self.breakpoints() else 0.0) + 1e9
        da, de, dr = self.controls(t)
        return float(da), float(de), float(dr)
