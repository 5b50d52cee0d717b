"""Architecture: the imports of ``pss/`` run one way, with no circle between modules and none between the
folders right under ``pss/`` (imports inside functions count).

The graph is read from the source by ``benchmarks/import_graph.py`` (ast; nothing is imported), the
same script whose figures the notes quote; a circle is a strongly connected component of modules.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _graph_module():
    spec = importlib.util.spec_from_file_location("import_graph", ROOT / "benchmarks" / "import_graph.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def pss_graph():
    """The script and the graph of ``pss/`` (read once: parsing the tree takes a second)."""
    g = _graph_module()
    modules, edges, _, _ = g.graph(ROOT / "pss")
    return g, modules, edges


def test_no_import_circle_in_pss(pss_graph):
    g, modules, edges = pss_graph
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


def test_campaign_ensemble_and_validation_are_on_no_folder_circle(pss_graph):
    # the runner runs the ensemble: block through pss.campaign.blocks, which pss.ensemble fills; the
    # prior files are read by pss.prior_file below both
    g, modules, edges = pss_graph
    on_circles = {u for c, _ in g.folder_circles(modules, edges) for u in c}
    assert not on_circles & {"pss.campaign", "pss.ensemble", "pss.validation"}


def test_no_folder_circle_in_pss(pss_graph):
    g, modules, edges = pss_graph
    assert g.folder_circles(modules, edges) == []


def test_the_folder_circle_finder_finds_a_planted_one(tmp_path):
    # two folders whose modules import each other one way each (no module circle) are a folder circle
    pkg = tmp_path / "pss"
    for d in ("low", "high"):
        (pkg / d).mkdir(parents=True)
        (pkg / d / "__init__.py").write_text("")
    (pkg / "__init__.py").write_text("")
    (pkg / "high" / "a.py").write_text("from ..low import b\n")
    (pkg / "low" / "b.py").write_text("x = 1\n")
    (pkg / "low" / "c.py").write_text("def f():\n    from ..high.a import b\n")
    (pkg / "top.py").write_text("from .high import a\n")
    g = _graph_module()
    modules, edges, _, _ = g.graph(pkg)
    assert g.circles(sorted(modules), edges) == []
    assert g.folder_circles(modules, edges) == [(["pss.high", "pss.low"],
                                                 [("pss.high.a", "pss.low"), ("pss.high.a", "pss.low.b"),
                                                  ("pss.low.c", "pss.high.a")])]
