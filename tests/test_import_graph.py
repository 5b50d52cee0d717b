"""Architecture: the imports of ``pss/`` run one way, with no circle (imports inside functions count).

The graph is read from the source by ``benchmarks/import_graph.py`` (ast; nothing is imported), the
same script whose figures the notes quote; a circle is a strongly connected component of modules.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _graph_module():
    spec = importlib.util.spec_from_file_location("import_graph", ROOT / "benchmarks" / "import_graph.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_no_import_circle_in_pss():
    g = _graph_module()
    modules, edges, _, _ = g.graph(ROOT / "pss")
    assert g.circles(sorted(modules), edges) == []


def test_the_circle_finder_finds_a_planted_circle(tmp_path):
    # the check above can fail: two modules importing each other (one inside a function) are a circle
    pkg = tmp_path / "pss"
    (pkg / "core").mkdir(parents=True)
    for f in ("__init__.py", "core/__init__.py"):
        (pkg / f).write_text("")
    (pkg / "core" / "a.py").write_text("from . import b\n")
    (pkg / "core" / "b.py").write_text("def f():\n    from .a import x\n")
    g = _graph_module()
    modules, edges, inside, _ = g.graph(pkg)
    assert g.circles(sorted(modules), edges) == [["pss.core.a", "pss.core.b"]]
    assert inside == {"all": 1, "pss": 1}
