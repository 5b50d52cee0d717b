"""One error hierarchy at the command line: a PssError is bad input (one line, exit 2); anything else is
an internal error (exit 1, one line, the traceback in a log file whose path is printed)."""

from __future__ import annotations

import importlib
import inspect
import re
import typing
from pathlib import Path

import pytest

from pss.cli import COMMANDS, build_parser, main
from pss.core.errors import NotSupported, PssError

#: every typed error of bad input in pss: (module, class name)
TYPED = [("pss.airplane_file", "AirplaneFileError"), ("pss.campaign.schema", "CampaignError"),
         ("pss.yaml_io", "YamlError"), ("pss.cli.common", "UsageError"), ("pss.paths", "UnsafePathError"),
         ("pss.prior_file", "PriorError"), ("pss.jsbsim_bridge.native", "AdapterError"),
         ("pss.jsbsim_bridge.export", "ExportError"), ("pss.jsbsim_bridge.importer", "ImportCheckError"),
         ("pss.campaign.store", "StoreError"), ("pss.core.certify.certificate", "NotCertifiable"),
         ("pss.api", "LinearOnlyError"), ("pss.campaign.diff", "DiffError")]
#: errors that callers caught as ValueError before they became PssErrors (the new ones are not)
NEW = {"UsageError", "DiffError"}


@pytest.fixture(autouse=True)
def _cache(tmp_path, monkeypatch):
    """Logs of these tests go to a temporary cache folder, never the user's."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    monkeypatch.delenv("PSS_TRACEBACK", raising=False)
    monkeypatch.chdir(tmp_path)


@pytest.mark.parametrize("module,name", TYPED)
def test_every_typed_error_is_a_pss_error_and_still_a_value_error(module, name):
    cls = getattr(importlib.import_module(module), name)
    assert issubclass(cls, PssError)
    assert issubclass(cls, ValueError) or name in NEW  # callers that catch ValueError keep working


def test_optional_capabilities_are_not_supported_errors():
    from pss.api import LinearOnlyError
    from pss.core.certify.certificate import NotCertifiable

    for cls in (LinearOnlyError, NotCertifiable):
        assert issubclass(cls, NotSupported) and issubclass(cls, NotImplementedError)


def _log_path(err: str) -> Path:
    m = re.search(r"the traceback is in (\S+\.log)", err)
    assert m, err
    return Path(m.group(1))


def test_a_bug_is_an_internal_error_not_a_user_error(monkeypatch, capsys, tmp_path):
    import pss.api

    def broken(*a, **k):
        raise ValueError("a bug deep in the core")  # a plain ValueError is not bad input

    monkeypatch.setattr(pss.api, "solve", broken)
    assert main(["solve", "A", "--da", "6"]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "internal error (ValueError: a bug deep in the core)" in err
    assert "Traceback" not in err
    log = _log_path(err)
    assert log.parent == tmp_path / "cache" / "pss" / "logs"
    text = log.read_text()
    assert "Traceback" in text and "a bug deep in the core" in text and "in broken" in text


def test_the_log_goes_into_the_named_output_folder_when_it_exists(monkeypatch, capsys, tmp_path):
    import pss.jsbsim_bridge.export as export

    def broken(out, names):
        raise ZeroDivisionError("boom")

    monkeypatch.setattr(export, "export_builtin_airplanes", broken)
    (tmp_path / "models").mkdir()
    assert main(["export-jsbsim", "A", "--out", "models"]) == 1
    log = _log_path(capsys.readouterr().err)
    assert log.parent.resolve() == (tmp_path / "models").resolve()
    # a folder that does not exist is not created for the log: the cache folder takes it
    assert main(["export-jsbsim", "A", "--out", "absent"]) == 1
    assert _log_path(capsys.readouterr().err).parent == tmp_path / "cache" / "pss" / "logs"
    assert not (tmp_path / "absent").exists()


def test_pss_traceback_shows_the_traceback(monkeypatch):
    import pss.api

    monkeypatch.setattr(pss.api, "solve", lambda *a, **k: 1 / 0)
    monkeypatch.setenv("PSS_TRACEBACK", "1")
    with pytest.raises(ZeroDivisionError):
        main(["solve", "A"])


def test_bad_input_is_one_line_and_exit_2(capsys):
    assert main(["solve", "no-such-airplane"]) == 2
    assert main(["critical", "A", "--da=5:1"]) == 2
    assert main(["certify", "A", "--de=1:x"]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 3 and all(line.startswith("pss ") for line in err)
    assert not list(Path("cache").glob("**/*.log"))  # bad input writes no log


def test_every_command_has_a_module_with_help_arguments_and_run():
    for name, (module, help_) in COMMANDS.items():
        mod = importlib.import_module(f"pss.cli.{module}")
        assert help_ and mod.__doc__ and callable(mod.add_arguments)
        assert list(inspect.signature(mod.run).parameters) == ["args"]
    sub = next(a for a in build_parser()._actions if a.dest == "command")
    assert set(sub.choices) == set(COMMANDS)


def test_no_domain_module_takes_an_argparse_namespace():
    root = Path(importlib.import_module("pss").__file__).parent
    offenders = [str(p.relative_to(root)) for p in root.rglob("*.py")
                 if "cli" not in p.relative_to(root).parts and re.search(r"^def cli_\w+\(args", p.read_text(), re.M)]
    assert offenders == []


def test_imports_run_one_way_no_domain_module_imports_the_cli():
    root = Path(importlib.import_module("pss").__file__).parent
    pattern = re.compile(r"^\s*(from\s+(\.+cli|pss\.cli)\b|import\s+pss\.cli\b)", re.M)
    offenders = [str(p.relative_to(root)) for p in root.rglob("*.py")
                 if "cli" not in p.relative_to(root).parts and pattern.search(p.read_text())]
    assert offenders == []


def test_simulate_model_choices_are_the_campaign_checks(capsys):
    from pss.campaign.schema import Check

    p = build_parser()
    args = p.parse_args(["simulate", "A", "--model", "jsbsim_native"])
    assert args.model == "jsbsim_native"
    sim = next(a for a in p._subparsers._group_actions[0].choices["simulate"]._actions if a.dest == "model")
    assert tuple(sim.choices) == typing.get_args(Check)
    # a built-in airplane has no original JSBSim model: a clear message, exit 2
    assert main(["simulate", "A", "--model", "jsbsim_native"]) == 2
    assert "pss import-jsbsim" in capsys.readouterr().err


@pytest.mark.parametrize("argv,expect", [
    (["--altitude-ft", "1e7", "--mach", "0.8"], "altitude_ft must be a number of feet between -1000 and 100000"),
    (["--altitude-ft", "1000", "--mach", "6"], "mach must be from 0.01 to below 5"),
    (["--altitude-ft", "1000", "--mach", "0.8", "--alpha-deg", "5:1:1"], "alpha grid must have LO < HI"),
    (["--altitude-ft", "1000", "--mach", "0.8", "--alpha-deg=-10:40:0.01"], "5001 points"),
])
def test_import_jsbsim_bad_condition_is_bad_input(argv, expect, capsys, tmp_path):
    # the importer's own checks (ImportRefused), before anything is written
    assert main(["import-jsbsim", "f16", *argv, "--out", str(tmp_path / "x" / "f.yaml")]) == 2
    assert expect in capsys.readouterr().err
    assert not (tmp_path / "x").exists()


def test_ensemble_into_a_folder_of_another_ensemble_is_bad_input(capsys, tmp_path):
    import json

    out = tmp_path / "ens"
    out.mkdir()
    (out / "ensemble.json").write_text(json.dumps({"identity": {"airplane": "A", "seed": 7}}))
    assert main(["ensemble", "D", "--n", "2", "--out", str(out)]) == 2
    assert "holds a different ensemble" in capsys.readouterr().err
    assert sorted(p.name for p in out.iterdir()) == ["ensemble.json"]  # nothing run, nothing written


def test_only_the_command_being_run_has_its_module_imported():
    import subprocess
    import sys

    probe = ("import sys\nfrom pss.cli import main\nfor argv in ({argv!r},):\n    try:\n        main(argv)\n"
             "    except SystemExit:\n        pass\nprint(sorted(m for m in sys.modules if m.startswith('pss.cli.')))")

    def loaded(argv):
        r = subprocess.run([sys.executable, "-c", probe.format(argv=argv)], capture_output=True, text=True,
                           check=True, cwd=Path(__file__).resolve().parents[2])
        return r.stdout.strip().splitlines()[-1]

    assert loaded(["--help"]) == "['pss.cli.common']"
    assert loaded(["folds", "--help"]) == "['pss.cli.common', 'pss.cli.folds']"
