"""The simulator registry (pss.simulators) and the rooms derived from it."""

import typing

import matplotlib.colors as mcolors
import pytest
from pydantic import ValidationError

from pss import cli, recording, simulators
from pss.campaign import schema
from pss.core.simulate import integrate
from pss.core.errors import PssError
from pss.report import figures, summary
from pss.simulators import SIMULATORS


def test_entries_are_immutable():
    with pytest.raises(AttributeError):
        SIMULATORS[0].rgb = (0, 0, 0)


def test_integrator_entries_are_the_integrators_own_switch():
    # the core keeps its own appendix_a/gravity_free switch; the registry must agree with it exactly
    ours = {s.name: s.with_weight for s in SIMULATORS if s.runner == "integrator"}
    assert ours == integrate.MODELS
    assert set(simulators.BATCHABLE) == set(integrate.MODELS)
    assert simulators.GRAVITY_PAIR == ("gravity_free", "appendix_a")


def test_names_are_unique_and_every_runner_known():
    assert len(simulators.NAMES) == len(SIMULATORS)
    assert {s.runner for s in SIMULATORS} <= set(simulators.RUNNERS)
    bad = SIMULATORS[0]._replace(name="x", runner="nonsense")
    with pytest.raises(ValueError, match="runner must be one of"):
        simulators.checked(bad)
    with pytest.raises(ValueError, match="registered twice"):
        simulators.checked(SIMULATORS[0], SIMULATORS[0])


def test_unknown_name_is_bad_input_naming_the_choices():
    with pytest.raises(PssError, match="jsbsim_native.*got 'appendix-a'"):
        simulators.get("appendix-a")


def test_figure_colours_are_matplotlib_tab10():
    # the figures drew the simulators in tab:blue/green/red/purple before the registry: the same RGB
    expect = {"appendix_a": "tab:blue", "gravity_free": "tab:green", "jsbsim": "tab:red",
              "jsbsim_native": "tab:purple"}
    for s in SIMULATORS:
        assert mcolors.to_rgb(s.hex) == mcolors.to_rgb(expect[s.name]), s.name


def test_schema_recording_report_and_cli_read_the_registry():
    assert typing.get_args(schema.Check) == simulators.NAMES
    assert schema.MODELS == ("appendix_a", "gravity_free", "jsbsim")
    assert set(figures.SIM_STYLE) == set(summary.MODEL_NAMES) == set(recording.COLORS) == set(simulators.NAMES)
    # the recordings' colours and widths as they were: JSBSim and its native original in red, narrow
    assert recording._color("appendix_a_onset") == (31, 119, 180) and recording._width("appendix_a") == 3.5
    assert recording._color("gravity_free") == (44, 160, 44) and recording._width("gravity_free") == 2.0
    assert recording._color("jsbsim_native") == (214, 39, 40) and recording._width("jsbsim_native") == 1.2
    assert recording._color("other") == (127, 127, 127) and recording._width("other") == 2.0
    # a series named after a simulator keeps its colour in the figures, with the suffix in its label
    st = figures.sim_style("jsbsim_native_onset")
    assert st["color"] == "#9467bd" and st["label"].endswith("onset")
    choices = next(a.choices for a in cli.build_parser()._subparsers._group_actions[0].choices["simulate"]._actions
                   if "--model" in a.option_strings)
    assert tuple(choices) == simulators.NAMES  # every simulator, jsbsim_native included (issue 24)


def test_campaign_refuses_an_unknown_check():
    assert schema.Settings(checks=("jsbsim_native", "gravity_free")).checks == ("jsbsim_native", "gravity_free")
    with pytest.raises(ValidationError, match="checks"):
        schema.Settings(checks=("appendix_b",))
