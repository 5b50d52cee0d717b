"""JSBSim bridge: export airplane files as JSBSim models and run them.

- :func:`export_jsbsim` writes ``<root>/aircraft/<name>/<name>.xml``;
- :func:`simulate_jsbsim` runs a model through a :class:`pss.core.model.inputs.Schedule` and returns
  the integrators' DataFrame columns plus ``V_fps`` and ``h_ft``.
"""

from .export import coefficients, dimensional_from_coefficients, export_jsbsim, trim_condition
from .run import simulate_jsbsim

__all__ = ["export_jsbsim", "simulate_jsbsim", "coefficients", "dimensional_from_coefficients",
           "trim_condition"]
