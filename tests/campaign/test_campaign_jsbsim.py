"""A campaign study that names one of JSBSim's own aircraft (issue 13): imported once into the run's
folder, checked in the original model (jsbsim_native) with the same onset search and verdicts as the
other simulators; a bad ``jsbsim:`` key exits 2 naming file, key and value, with nothing written."""

from __future__ import annotations

import json

import pandas as pd
import pytest
import yaml

pytest.importorskip("jsbsim")

from pss.campaign.runner import run_campaign  # noqa: E402
from pss.cli import main  # noqa: E402

# f104 at 20,000 ft, Mach 0.8, a 7-point alpha grid; one side scanned on a 10 deg grid refined to 2 deg
# and one explicit case: a few dozen short runs (about 20 s alone on this machine).
TINY = {"name": "tiny_jsbsim",
        "settings": {"checks": ["appendix_a", "gravity_free", "jsbsim_native"], "t_end_s": 6.0,
                     "scan_step_deg": 10.0, "bisection_tol_deg": 2.0},
        "studies": [{"name": "f104", "jsbsim": {"aircraft": "f104", "altitude_ft": 20000, "mach": 0.8,
                                                 "alpha_deg": "-4:20:4"},
                     "da_range_deg": [0, 20], "cases_da_deg": [10]}]}


def _write(tmp_path, data, name="c.yaml"):
    p = tmp_path / name
    p.write_text(yaml.safe_dump(data))
    return p


def _run_cli(argv) -> int:
    try:
        return main(argv)
    except SystemExit as stop:
        return stop.code


def test_jsbsim_study_end_to_end_imports_once(tmp_path, monkeypatch):
    path = _write(tmp_path, TINY)
    out = tmp_path / "out"
    man = run_campaign(path, out, workers=1, report=False, recordings=False)
    imported = out / "imported"
    files = sorted(p.name for p in imported.glob("*.yaml"))
    assert len(files) == 1 and files[0].startswith("jsbsim_f104_h20000_M0p8"), files
    assert (imported / "jsbsim_root" / "aircraft").is_dir()  # the private open-loop root lives there
    meta = json.loads(next(imported.glob("*.import.json")).read_text())
    assert meta["key"]["aircraft"] == "f104" and meta["key"]["alpha_deg"] == "-4:20:4"
    assert "jsbsim_native" in man["models"]
    # the import's self-check warnings are the run's notes
    assert all(any(w in n for n in man["notes"]) for w in meta["warnings"])

    agr = pd.read_parquet(out / "tables" / "agreement.parquet")
    assert len(agr) == 1
    assert agr.loc[0, "jsbsim_native_status"] in ("ok", "no jump")  # a verdict, not a failure
    assert "gravity_dominated" in agr and isinstance(agr.loc[0, "gravity_reason"], str)
    cases = pd.read_parquet(out / "tables" / "cases.parquet")
    native = cases[cases["model"] == "jsbsim_native"]
    assert len(native) >= 3 and (native["status"] != "diverged").all()
    assert set(native["verdict"]) <= {"jump", "jump_after_window", "no_jump"} and native["verdict"].ne("").all()
    # the native scan evaluated the same |da| values as the integrators (one onset search)
    da = lambda m: sorted(cases.loc[(cases["model"] == m) & (cases["role"] != "case"), "da_deg"].abs())
    assert da("jsbsim_native") == da("appendix_a")

    # second run: no new import (the importer would fail if called), the same file untouched
    stamp = {p: p.stat().st_mtime_ns for p in imported.glob("*.*")}

    def no_import(*a, **k):
        raise AssertionError("import_jsbsim called again on a cached import")

    monkeypatch.setattr("pss.jsbsim_bridge.importer.import_jsbsim", no_import)
    man2 = run_campaign(path, out, workers=1, report=False, recordings=False)
    assert {p: p.stat().st_mtime_ns for p in imported.glob("*.*")} == stamp
    assert man2["stats"]["ran"] == 0  # every simulation came from the store


@pytest.mark.parametrize("jsb, key_path, value", [
    ({"aircraft": "f104", "altitude_ft": "20000", "mach": 0.8}, "studies[0].jsbsim.altitude_ft", "'20000'"),
    ({"aircraft": "f104", "altitude_ft": 20000, "mach": 7}, "studies[0].jsbsim.mach", "7"),
    ({"aircraft": "f104", "altitude_ft": 20000, "mach": 0.8, "alt": 1}, "studies[0].jsbsim.alt", "1"),
    ({"aircraft": "f104", "altitude_ft": 20000, "mach": 0.8, "alpha_deg": "0:40"},
     "studies[0].jsbsim.alpha_deg", "0:40"),
    ({"aircraft": "T99", "altitude_ft": 20000, "mach": 0.8}, "studies[0].jsbsim", "T99"),
    ({"aircraft": "f104", "altitude_ft": 20000, "mach": 0.8, "adapter": "no_such_adapter.yaml"},
     "studies[0].jsbsim.adapter", "no_such_adapter.yaml"),
    ({"aircraft": "f104", "altitude_ft": 20000, "mach": 0.8, "adapter": "f16"},
     "studies[0].jsbsim.adapter", "f16"),
])
def test_bad_jsbsim_key_exits_2_naming_file_key_value_nothing_written(tmp_path, capsys, jsb, key_path, value):
    """The expected key path and value are the ones planted in the file."""
    data = {**TINY, "studies": [{**TINY["studies"][0], "jsbsim": jsb}]}
    path = _write(tmp_path, data)
    out = tmp_path / "out"
    assert _run_cli(["run", str(path), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert str(path) in err and key_path in err and value in err, err
    assert not out.exists()


def test_airplane_and_jsbsim_exclusive_and_native_needs_a_jsbsim_source(tmp_path, capsys):
    both = {**TINY, "studies": [{**TINY["studies"][0], "airplane": "A"}]}
    out = tmp_path / "out"
    assert _run_cli(["run", str(_write(tmp_path, both)), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "studies[0]" in err and "not both" in err, err
    native_on_a = {"name": "n", "settings": {"checks": ["appendix_a", "jsbsim_native"]},
                   "studies": [{"name": "s", "airplane": "A", "cases_da_deg": [5]}]}
    assert _run_cli(["run", str(_write(tmp_path, native_on_a, "n.yaml")), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "studies[0].checks" in err and "jsbsim_native" in err and "'A'" in err, err
    assert not out.exists()


def test_gravity_flag_from_stored_runs():
    """Planted runs: the gravity-free and Appendix-A ends differ (p 1 vs 2 rad/s, above the 0.2 rad/s
    floor and 25 %) only at |da| = 8; they count below the PSS jump region (limit) and not above it."""
    import math

    import numpy as np

    from pss.campaign.gravity import gravity_flag, limit_deg

    t = np.linspace(0, 3, 31)

    def run(p):
        return pd.DataFrame({"t": t, "p": p, "q": 0.0, "r": 0.0, "alpha_deg": 1.0, "beta_deg": 0.0})

    hist = {"g4": run(0.5), "a4": run(0.5), "g8": run(1.0), "a8": run(2.0)}

    class Store:
        def histories(self, key):
            return {"case": hist[key]}

    def res(prefix):
        return {"iterates": [{"spec": {"da_deg": d}, "status": "ok", "key": f"{prefix}{d}"} for d in (4, 8)]}

    hit = gravity_flag(Store(), res("g"), res("a"), limit_deg=10.0)
    assert hit["gravity_dominated"] is True and hit["gravity_da_deg"] == 8
    assert "p 1 (gravity-free) vs 2 (Appendix A)" in hit["gravity_reason"]
    below = gravity_flag(Store(), res("g"), res("a"), limit_deg=6.0)  # 8 deg is inside the jump region
    assert below["gravity_dominated"] is False
    assert gravity_flag(Store(), None, res("a"), 10.0)["gravity_dominated"] is None
    # the limit: the first other stable branch or the fold, whichever is smaller, minus the tolerance
    assert limit_deg(30.0, 25.0, False, 40.0, 2.0) == 23.0
    assert limit_deg(math.nan, math.nan, False, 40.0, 2.0) == 40.0
    assert limit_deg(30.0, math.nan, True, 40.0, 2.0) == -2.0
