"""Shared fixtures and hypothesis strategies: random *physical* airplanes; one coarse run of the paper campaign."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from hypothesis import settings
from hypothesis import strategies as st

from pss.airplane_file import load_airplane
from pss.core.model.airplane import Airplane, Derivatives

DATA = Path(__file__).parent / "data"

# Reproducible property tests: the same examples on every run (CI included), no example database.
settings.register_profile("pss", derandomize=True, database=None, deadline=None)
settings.load_profile("pss")


@pytest.fixture(scope="session")
def paper_run_coarse(tmp_path_factory):
    """The paper campaign (campaigns/schy_hannah_1977.yaml) restricted to the two fast integrators, the
    studies that simulate (the PSS-only diagrams of Figs. 6 and 10 have no verdicts) and a coarse scan
    (4-deg grid, 0.5-deg tolerance), run once per session with its report and no recordings.

    Read, never written, by tests/campaign/test_campaign_paper.py (tables and manifest) and
    tests/report/test_report_words.py (the report against the tables). Returns (run folder, manifest).
    """
    from pss.campaign.runner import restrict, run_campaign
    from pss.campaign.schema import load_campaign

    lc = load_campaign(Path(__file__).resolve().parents[1] / "campaigns" / "schy_hannah_1977.yaml")
    simulating = [s.name for s in lc.campaign.studies if s.critical or s.cases_da_deg]
    lc = restrict(lc, checks=["appendix_a", "gravity_free"], studies=simulating)
    camp = lc.campaign
    coarse = camp.settings.model_copy(update={"scan_step_deg": 4.0, "bisection_tol_deg": 0.5})
    lc.campaign = camp.model_copy(update={"settings": coarse})
    out = tmp_path_factory.mktemp("paper_coarse")
    man = run_campaign(lc, out, recordings=False)
    return out, man


@pytest.fixture(scope="session")
def t1() -> Airplane:
    """The hand-made test fighter of tests/data/fighter_test.yaml."""
    return load_airplane(DATA / "fighter_test.yaml")


def _u(lo, hi):
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False)


@st.composite
def airplanes(draw, cross: bool = True) -> Airplane:
    """Random airplanes with physical inertias and class-typical signs of the derivatives.

    Ranges span small jets to heavy fighters (dimensional, per rad, s). ``cross`` adds the
    cross derivatives L_q, N_q and M_alphadot that the paper does not have.
    """
    Ix = draw(_u(1.5e3, 2.0e4))
    Iy = Ix * draw(_u(2.0, 12.0))
    Iz = Iy + Ix * draw(_u(0.2, 0.98))  # keeps Ix + Iy > Iz and Iz > Iy > Ix
    d = dict(
        y_beta=draw(_u(-0.5, -0.05)), y_da=draw(_u(-0.02, 0.02)), y_dr=draw(_u(0.0, 0.05)),
        z_alpha=draw(_u(-2.0, -0.2)), z_de=draw(_u(-0.2, 0.0)),
        L_beta=draw(_u(-40.0, -1.0)), L_p=draw(_u(-5.0, -0.4)), L_r=draw(_u(-0.5, 2.0)),
        L_da=draw(_u(2.0, 30.0)), L_dr=draw(_u(0.0, 5.0)),
        M_alpha=draw(_u(-20.0, -1.0)), M_q=draw(_u(-3.0, -0.1)), M_de=draw(_u(-20.0, -1.0)),
        N_beta=draw(_u(0.3, 10.0)), N_p=draw(_u(-0.4, -0.005)), N_r=draw(_u(-1.5, -0.05)),
        N_da=draw(_u(-1.0, 1.0)), N_dr=draw(_u(-3.0, -0.2)),
    )
    if cross:
        d.update(L_q=draw(_u(-0.3, 0.3)), N_q=draw(_u(-0.2, 0.2)), M_alphadot=draw(_u(-0.6, 0.0)))
    # alpha0 > 0 and N_p != 0: with both zero the roll-rate vector b of Eq. (8) vanishes and every
    # root of Q becomes a solution at zero input, a structural degeneracy no airplane has
    alpha0 = math.radians(draw(_u(1.0, 12.0)))
    return Airplane(name="H", speed_fps=draw(_u(250.0, 900.0)), qbar_psf=draw(_u(60.0, 400.0)),
                    alpha0=alpha0, theta0=alpha0, Ix=Ix, Iy=Iy, Iz=Iz, derivatives=Derivatives(**d))
