"""Architecture: the numerical core imports nothing of I/O, and nothing outside itself.

STYLE.md: "Arrows point inward, towards the numerical core. The core never imports jsbsim, rerun,
yaml or the report." Checked on the source (ast), so an import hidden inside a function counts too.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pss.core

FORBIDDEN = {"yaml", "pandas", "jsbsim", "rerun", "pydantic", "matplotlib", "rich", "dask", "pyarrow",
             "playwright", "pss"}


def test_core_modules_import_no_io_and_nothing_outside_the_core():
    core = Path(pss.core.__file__).parent
    offenders = []
    for path in sorted(core.glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                if node.level >= 2:  # from .. import x: reaching out of pss/core
                    offenders.append(f"{path.name}: from {'.' * node.level}{node.module or ''}")
                    continue
                names = [node.module] if node.level == 0 and node.module else []
            else:
                continue
            offenders += [f"{path.name}: import {n}" for n in names if n.split(".")[0] in FORBIDDEN]
    assert offenders == []
