"""Start-up of the command line: what ``import pss`` and ``pss --help`` load, ``--version``, and
``--da -30:30`` written without ``=``. No timings here (benchmarks/bench_startup.py measures them)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from pss import cli

ROOT = Path(__file__).resolve().parents[2]
HEAVY = ("scipy", "pandas", "pydantic", "matplotlib", "rerun", "jsbsim")


def _loaded_after(code: str) -> list[str]:
    probe = f"import sys\n{code}\nprint('LOADED:' + ','.join(m for m in {HEAVY!r} if m in sys.modules))"
    r = subprocess.run([sys.executable, "-c", probe], cwd=ROOT, capture_output=True, text=True, check=True)
    line = [x for x in r.stdout.splitlines() if x.startswith("LOADED:")][-1]
    return [m for m in line[len("LOADED:"):].split(",") if m]


def test_import_and_help_load_no_heavy_module():
    assert _loaded_after("import pss") == []
    assert _loaded_after("import sys; sys.argv=['pss','--help']\nfrom pss import cli\ntry:\n cli.main()\n"
                         "except SystemExit:\n pass") == []
    assert _loaded_after("import pss; pss.solve") != []  # the lazy name really imports the API


def test_version(capsys):
    import pss

    with pytest.raises(SystemExit) as ei:
        cli.main(["--version"])
    assert ei.value.code == 0
    assert capsys.readouterr().out.strip() == f"pss {pss.__version__}"
    assert pss.__version__ and pss.__version__[0].isdigit()


def test_negative_range_without_equals_sign():
    assert cli.join_negative_ranges(["folds", "A", "--da", "-30:30"]) == ["folds", "A", "--da=-30:30"]
    assert cli.join_negative_ranges(["solve", "A", "--da", "-6"]) == ["solve", "A", "--da", "-6"]
    assert cli.join_negative_ranges(["folds", "A", "--da=-3:3"]) == ["folds", "A", "--da=-3:3"]
    args = cli.build_parser().parse_args(cli.join_negative_ranges(["folds", "A", "--da", "-30:30"]))
    assert cli.parse_range(args.da) == (-30.0, 30.0)
