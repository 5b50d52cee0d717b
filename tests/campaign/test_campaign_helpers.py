"""Tiny campaigns for the campaign, recording and report tests (airplane T1, two integrators, short runs)."""

from __future__ import annotations

from pathlib import Path

import yaml

T1 = str(Path(__file__).resolve().parents[1] / "data" / "fighter_test.yaml")


def tiny_campaign(path: Path, *, n_cases: int = 2, t_end_s: float = 4.0, critical: bool = True,
                  name: str = "tiny", extra_study: dict | None = None) -> Path:
    """Write a small campaign for T1 (explicit cases between 10 and 38 deg, plus one onset search)."""
    das = [round(10 + 28 * i / max(n_cases - 1, 1), 3) for i in range(n_cases)]
    study = {"name": "t1", "airplane": T1, "de_deg": 0, "da_range_deg": [0, 40], "cases_da_deg": das,
             "critical": critical, **(extra_study or {})}
    data = {"name": name, "title": "tiny test campaign",
            "settings": {"checks": ["appendix_a", "gravity_free"], "t_end_s": t_end_s, "dt_out_s": 0.02,
                         "bisection_tol_deg": 0.5, "scan_step_deg": 5.0},  # a coarse scan: few sims
            "studies": [study]}
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def test_tiny_campaign_is_valid(tmp_path):
    """The helper's campaign passes the schema (so the engine/report tests fail only for their own reasons)."""
    from pss.campaign import load_campaign

    lc = load_campaign(tiny_campaign(tmp_path / "c.yaml", n_cases=3))
    assert lc.campaign.studies[0].cases_da_deg == (10.0, 24.0, 38.0)


def test_code_fingerprint_covers_files_that_exist():
    """Every source a cached case depends on is in the fingerprint: a renamed module must fail here,
    not silently drop out (pss/simulate.py was renamed pss/simulation.py once)."""
    from pathlib import Path

    from pss.campaign import jobs

    root = Path(jobs.__file__).resolve().parents[1]
    assert all((root / name).exists() for name in jobs._CODE_FILES)
    jobs.code_fingerprint.cache_clear()
    assert len(jobs.code_fingerprint()) > 8


def planted_run(ap, t, x=None):
    """A stand-in simulation: zero states at times ``t`` (or the given (7, nt) states ``x``)."""
    import numpy as np

    from pss.core.simulate.integrate import Trajectory
    from pss.simulation import SimulationResult

    x = np.zeros((7, len(t))) if x is None else x
    return SimulationResult(ap, Trajectory(np.asarray(t, float), x))


def planted_verdict(jumped: bool, onset_s: float = 0.5):
    """A stand-in verdict: a jump at ``onset_s`` inside the window, or no jump."""
    import math

    from pss.core.simulate.jump import Outcome, Verdict

    return Verdict(Outcome.JUMP if jumped else Outcome.NO_JUMP, onset_s if jumped else math.nan, math.nan,
                   1.0, math.nan, "", "", False, "")


def planted_da_deg(schedule) -> float:
    """The aileron (deg) of a constant stand-in schedule."""
    import math

    return round(math.degrees(float(schedule.controls(0.0)[0])), 9)
