"""``pss simulate --model jsbsim_native``: accepted by the parser and run on an imported airplane."""

from __future__ import annotations

from pss.cli import main


def test_simulate_jsbsim_native_on_an_imported_airplane(tmp_path, capsys):
    out = tmp_path / "f16" / "f16.yaml"
    assert main(["import-jsbsim", "f16", "--altitude-ft", "20000", "--mach", "0.8", "--out", str(out),
                 "--no-step-check"]) == 0
    capsys.readouterr()
    assert main(["simulate", str(out), "--model", "jsbsim_native", "--da", "2", "--t-end", "1"]) == 0
    text = capsys.readouterr().out
    assert "model jsbsim_native" in text and "t_end 1.00 s" in text
    assert "no jump" in text or "JUMP" in text  # a verdict, whichever it is
