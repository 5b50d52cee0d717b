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
    for path in sorted(core.rglob("*.py")):
        depth = len(path.relative_to(core).parts) - 1  # 0 at pss/core, 1 in pss/core/<folder>
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                if node.level > depth + 1:  # from ...x import y: reaching out of pss/core
                    offenders.append(f"{path.relative_to(core)}: from {'.' * node.level}{node.module or ''}")
                    continue
                names = [node.module] if node.level == 0 and node.module else []
            else:
                continue
            offenders += [f"{path.relative_to(core)}: import {n}" for n in names if n.split(".")[0] in FORBIDDEN]
    assert offenders == []


def _core_parts():
    """The core's parts: each folder of pss/core, and each module at its root."""
    core = Path(pss.core.__file__).parent
    edges = {}
    for path in sorted(core.rglob("*.py")):
        rel = path.relative_to(core).parts
        part = rel[0] if len(rel) == 2 else path.stem
        depth = len(rel) - 1
        out = edges.setdefault(part, set())
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.level >= 1 and node.module:
                if node.level == depth + 1:  # relative to pss/core itself
                    target = node.module.split(".")[0]
                elif depth == 1 and node.level == 1:
                    continue  # a neighbour in the same folder
                else:
                    continue
                if target != part:
                    out.add(target)
    return edges


def test_the_cores_folders_import_one_way():
    """The folders of the core (model, polynomial, appendix_b, certify, cycles, simulate) and its root
    modules form no circle: each part imports only parts below it."""
    edges = _core_parts()
    assert {"model", "polynomial", "appendix_b", "certify", "cycles", "simulate"} <= set(edges)
    state, circle = {}, []

    def visit(n, stack):
        state[n] = 1
        for m in sorted(edges.get(n, ())):
            if state.get(m) == 1:
                circle.append(stack[stack.index(m):] + [m] if m in stack else [n, m])
            elif m not in state:
                visit(m, stack + [m])
        state[n] = 2

    for n in sorted(edges):
        if n not in state:
            visit(n, [n])
    assert circle == []
