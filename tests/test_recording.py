"""Rerun recordings: written with send_columns, read back with rerun's own chunk reader.

Expected values are the synthetic inputs we log (exact float64 round trip) and closed-form attitude
quaternions (roll of 90 deg about x: (sin 45, 0, 0, cos 45)).
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from pss import recording
from pss.airplane_file import load_airplane

from tests.test_campaign_helpers import T1


def _history(scale: float) -> pd.DataFrame:
    t = np.round(np.arange(0.0, 2.0 + 1e-9, 0.05), 10)
    return pd.DataFrame({"t": t, "p": scale * np.sin(t), "q": 0.1 * t, "r": -0.2 * t,
                         "alpha_deg": 4 + t, "beta_deg": -t, "phi_deg": 45.0 * t, "theta_deg": 0.0 * t})


def test_recording_round_trip(tmp_path):
    ap = load_airplane(T1)
    hist = {"appendix_a": _history(1.0), "gravity_free": _history(2.0)}
    pss_states = pd.DataFrame({"p": [0.5, 3.1], "q": [0.0, 0.1], "r": [0.0, 0.2], "alpha_deg": [4.0, -10.0],
                               "beta_deg": [0.1, 6.0], "stable": [True, False], "attractor": [False, False],
                               "branch": ["I", "II"], "at": ["held", "held"]})
    path = recording.write_case(tmp_path / "case.rrd", ap, hist, pss_states, title="test")
    assert path.exists() and not list(tmp_path.glob("*.tmp.rrd"))
    data = recording.read_recording(path)
    assert recording.blueprint_count(path) == 1  # the default layout travels with the file

    for sim, df in hist.items():
        for var, col in recording.VARS.items():
            ent = data[f"/plots/{var}/{sim}"]
            series = ent.dropna(subset=["time"]).sort_values("time")
            np.testing.assert_array_equal(series["time"].to_numpy(), df["t"].to_numpy())
            got = np.array([v[0] for v in series["Scalars:scalars"]])
            np.testing.assert_array_equal(got, df[col].to_numpy())  # exact: float64 in, float64 out
        q = data[f"/attitude/{sim}/airframe"].dropna(subset=["time"]).sort_values("time")
        quat = np.vstack(q["Transform3D:quaternion"].map(lambda v: np.asarray(v[0], float)).to_list())
        assert quat.shape == (len(df), 4)
        i = int(np.argmin(abs(df["t"].to_numpy() - 2.0)))  # phi = 90 deg, theta = 0 at t = 2 s
        # rerun stores quaternions as float32: 1e-6 is a few float32 ulps at 0.7
        np.testing.assert_allclose(quat[i], [math.sin(math.pi / 4), 0, 0, math.cos(math.pi / 4)], atol=1e-6)
        assert f"/attitude/{sim}/airframe/body" in data

    # PSS reference lines: one entity per solution and variable, constant at the solution's value
    for i, row in pss_states.iterrows():
        ref = data[f"/plots/p/pss/{i}"]
        vals = [v[0] for v in ref["Scalars:scalars"].dropna()]
        assert vals == [row["p"], row["p"]]
        names = ref["SeriesLines:names"].dropna().iloc[0]
        assert str(row["branch"]) in str(names[0])


def test_recording_without_pss_and_with_empty_history(tmp_path):
    ap = load_airplane(T1)
    path = recording.write_case(tmp_path / "x.rrd", ap, {"jsbsim": _history(1.0).iloc[:0]}, None)
    data = recording.read_recording(path)
    assert not any(k.startswith("/plots/p/") for k in data)
