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

from tests.campaign.test_campaign_helpers import T1

DEG_PER_RAD = 180.0 / math.pi  # recordings show rates in deg/s, as the paper plots them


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
            # rates are logged in deg/s: the same float64 product as the writer's, so still exact
            np.testing.assert_array_equal(got, df[col].to_numpy() * (DEG_PER_RAD if var in ("p", "q", "r") else 1.0))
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
        assert vals == [row["p"] * DEG_PER_RAD] * 2
        names = ref["SeriesLines:names"].dropna().iloc[0]
        assert str(row["branch"]) in str(names[0])


def test_recording_without_pss_and_with_empty_history(tmp_path):
    ap = load_airplane(T1)
    path = recording.write_case(tmp_path / "x.rrd", ap, {"jsbsim": _history(1.0).iloc[:0]}, None)
    data = recording.read_recording(path)
    assert not any(k.startswith("/plots/p/") for k in data)


def _first(df, col):
    return df[col].dropna().iloc[0]


def test_recording_inputs_events_verdict_and_branch_colours(tmp_path):
    """Controls as series, bank marks and onset as timeline events, the verdict as text, one colour per
    branch. Expected values: the pulse we ask for (5 deg for 1 s, then 0), the bank times of phi = 45 t
    deg (90 deg at 2 s, closed form), the onset time we pass in."""
    ap = load_airplane(T1)
    h = _history(1.0)
    pss_states = pd.DataFrame({"p": [0.5, 3.1, 2.0], "q": 0.0, "r": 0.0, "alpha_deg": 4.0, "beta_deg": 0.0,
                               "stable": [True, False, True], "attractor": False,
                               "branch": ["I", "II", "III"], "at": "held"})
    path = recording.write_case(tmp_path / "c.rrd", ap, {"appendix_a": h}, pss_states, title="t",
                                controls={"da_deg": 5.0, "de_deg": 1.0, "dr_deg": 0.0, "pulse_s": 1.0},
                                verdicts={"appendix_a": {"text": "jump at 1.50 s -> III", "onset_s": 1.5}})
    data = recording.read_recording(path)
    da = data["/plots/controls/da"].dropna(subset=["time"]).sort_values("time", kind="stable")
    vals = [v[0] for v in da["Scalars:scalars"]]
    t = da["time"].to_numpy()
    assert vals[0] == 5.0 and vals[-1] == 0.0  # held, then centred
    assert all(v == 5.0 for tt, v in zip(t, vals) if tt < 1.0) and all(v == 0.0 for tt, v in zip(t, vals) if tt > 1.0 + 1e-3)
    de = [v[0] for v in data["/plots/controls/de"]["Scalars:scalars"].dropna()]
    assert de == [1.0, 1.0]

    ev = data["/events/appendix_a"].dropna(subset=["time"]).sort_values("time")
    texts = [x[0] for x in ev["TextLog:text"]]
    assert any("bank 90 deg" in x for x in texts) and any("onset" in x for x in texts)
    t90 = ev["time"].to_numpy()[[i for i, x in enumerate(texts) if "bank 90 deg" in x][0]]
    np.testing.assert_allclose(t90, 2.0, atol=1e-9)  # phi = 45 t deg reaches 90 deg at t = 2 s
    t_on = ev["time"].to_numpy()[[i for i, x in enumerate(texts) if "onset" in x][0]]
    assert t_on == 1.5
    assert "/plots/p/events/appendix_a" in data  # the same events as points on the p plot

    verdict = _first(data["/verdict"], "TextDocument:text")[0]
    assert "jump at 1.50 s -> III" in verdict and "pulse 1 s" in verdict

    colors = [int(_first(data[f"/plots/p/pss/{i}"], "SeriesLines:colors")[0]) for i in range(3)]
    assert len(set(colors)) == 3  # I, II and III are told apart


def test_camera_frames_every_airframe():
    """The default eye looks at the middle of the row of airframes from outside all of them."""
    span = 40.0
    cam = recording.camera(3, span)
    ys = [1.6 * span * k for k in range(3)]
    assert cam["look_target"][1] == (ys[0] + ys[-1]) / 2
    eye = np.array(cam["position"])
    L = 1.3 * span
    for y in ys:  # farther from every airframe's centre than the airframe's own size
        assert np.linalg.norm(eye - np.array([0.0, y, 0.0])) > 2 * L


def test_campaign_recording_has_one_tab_per_case(tmp_path):
    ap = load_airplane(T1)
    items = [{"name": f"case{k}", "ap": ap, "histories": {"appendix_a": _history(1.0 + k)}, "pss_states": None,
              "title": f"case {k}", "controls": {"da_deg": float(k), "de_deg": 0.0, "dr_deg": 0.0, "pulse_s": None},
              "verdicts": {}} for k in range(2)]
    path = recording.write_campaign(tmp_path / "campaign.rrd", items)
    data = recording.read_recording(path)
    for k in range(2):
        got = [v[0] for v in data[f"/cases/case{k}/plots/p/appendix_a"].dropna(subset=["time"])
               .sort_values("time")["Scalars:scalars"]]
        np.testing.assert_array_equal(got, _history(1.0 + k)["p"].to_numpy() * DEG_PER_RAD)
        assert [v[0] for v in data[f"/cases/case{k}/plots/controls/da"]["Scalars:scalars"].dropna()] == [k, k]
    assert recording.blueprint_count(path) == 1
