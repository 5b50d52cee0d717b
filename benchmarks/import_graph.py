"""The import graph of ``pss/``: circles, imports inside functions, and dispatch on the aerodynamics type.

Reads the source with ``ast`` (nothing is imported or run), so an import hidden inside a function
counts like any other. A *circle* is a strongly connected component of more than one module of the
graph of ``pss`` module -> ``pss`` module imports (``from . import x`` resolved to the module ``x``
where it is one). At folder level every module is replaced by its *unit*, the folder or top-level
module right under ``pss/`` that holds it (``pss.campaign``, ``pss.simulation``); a *folder circle* is a
strongly connected component of units. In a drawing of the folders in floors, an import between two
units of one folder circle must run upward somewhere (at least one per circle), and one that is on no
folder circle never has to: 0 folder circles is 0 upward imports. Prints one table; ``--json`` prints
the same figures as JSON.

    python benchmarks/import_graph.py [--root pss] [--json]
"""

from __future__ import annotations

import argparse
import ast
import json
import sys
from pathlib import Path


def _module_name(path: Path, root: Path) -> str:
    rel = path.relative_to(root.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def _resolve(mod: str, is_pkg: bool, node: ast.ImportFrom) -> str:
    if node.level == 0:
        return node.module or ""
    base = mod.split(".") if is_pkg else mod.split(".")[:-1]
    base = base[: len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def graph(root: Path):
    """Edges (importer -> imported, pss modules only), imports inside functions, is_linear users."""
    files = sorted(p for p in root.rglob("*.py") if "__pycache__" not in p.parts)
    modules = {_module_name(p, root): p for p in files}
    edges: set[tuple[str, str]] = set()
    inside = {"all": 0, "pss": 0}
    dispatch = []
    for mod, path in modules.items():
        text = path.read_text(encoding="utf-8")
        tree = ast.parse(text)
        if ".is_linear" in text:
            dispatch.append(mod)
        is_pkg = path.name == "__init__.py"
        func_nodes = set()
        for fn in ast.walk(tree):
            if isinstance(fn, (ast.FunctionDef, ast.AsyncFunctionDef)):
                for n in ast.walk(fn):
                    if isinstance(n, (ast.Import, ast.ImportFrom)):
                        func_nodes.add(id(n))
        for node in ast.walk(tree):
            targets = []
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                target = _resolve(mod, is_pkg, node)
                targets = [target]
                # from pkg import submodule
                targets += [f"{target}.{a.name}" for a in node.names if f"{target}.{a.name}" in modules]
            else:
                continue
            ours = [t for t in targets if t.split(".")[0] == root.name]
            if id(node) in func_nodes:
                inside["all"] += 1
                inside["pss"] += bool(ours)
            for t in ours:
                while t and t not in modules:
                    t = t.rpartition(".")[0]
                if t and t != mod and not mod.startswith(t + ".") and t != root.name:
                    edges.add((mod, t))
    return modules, edges, inside, sorted(dispatch)


def circles(nodes, edges) -> list[list[str]]:
    """Strongly connected components of more than one node (Tarjan, iterative)."""
    succ: dict[str, list[str]] = {n: [] for n in nodes}
    for a, b in edges:
        succ[a].append(b)
    index, low, on, stack, out, counter = {}, {}, set(), [], [], [0]
    for start in nodes:
        if start in index:
            continue
        work = [(start, iter(succ[start]))]
        index[start] = low[start] = counter[0]
        counter[0] += 1
        stack.append(start)
        on.add(start)
        while work:
            v, it = work[-1]
            w = next(it, None)
            if w is None:
                work.pop()
                if work:
                    low[work[-1][0]] = min(low[work[-1][0]], low[v])
                if low[v] == index[v]:
                    comp = []
                    while True:
                        x = stack.pop()
                        on.discard(x)
                        comp.append(x)
                        if x == v:
                            break
                    if len(comp) > 1:
                        out.append(sorted(comp))
            elif w not in index:
                index[w] = low[w] = counter[0]
                counter[0] += 1
                stack.append(w)
                on.add(w)
                work.append((w, iter(succ[w])))
            elif w in on:
                low[v] = min(low[v], index[w])
    return sorted(out)


def unit(module: str) -> str:
    """The folder or top-level module right under the root package that holds ``module``."""
    return ".".join(module.split(".")[:2])


def folder_graph(modules, edges):
    """Units, the unit -> unit edges, and for each such edge the module imports that make it."""
    by_pair: dict[tuple[str, str], list[tuple[str, str]]] = {}
    root = next(iter(modules)).split(".")[0] if modules else ""
    for a, b in sorted(edges):
        ua, ub = unit(a), unit(b)
        if ua != ub and ub != root and ua != root:  # the package face hands names on; it is no floor
            by_pair.setdefault((ua, ub), []).append((a, b))
    units = sorted({unit(m) for m in modules if unit(m) != root})
    return units, by_pair


def folder_circles(modules, edges):
    """Folder circles, each with the module imports that run between its units."""
    units, by_pair = folder_graph(modules, edges)
    out = []
    for c in circles(units, set(by_pair)):
        members = set(c)
        out.append((c, [e for (ua, ub), es in sorted(by_pair.items()) if ua in members and ub in members for e in es]))
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--root", default=str(Path(__file__).resolve().parents[1] / "pss"))
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args(argv)
    root = Path(a.root).resolve()
    modules, edges, inside, dispatch = graph(root)
    circ = circles(sorted(modules), edges)
    fcirc = folder_circles(modules, edges)
    units, by_pair = folder_graph(modules, edges)
    figures = {"modules": len(modules), "imports between pss modules": len(edges), "circles": len(circ),
               "modules in circles": sum(map(len, circ)), "folders and top modules": len(units),
               "imports between them": len(by_pair), "folder circles": len(fcirc),
               "imports within folder circles": sum(len(es) for _, es in fcirc),
               "imports inside functions": inside["all"],
               "of them of pss modules": inside["pss"], "modules testing is_linear": len(dispatch)}
    if a.json:
        print(json.dumps({**figures, "circle members": circ, "folder circles": [
            {"units": c, "imports": es} for c, es in fcirc], "is_linear": dispatch}, indent=1))
        return 0
    for k, v in figures.items():
        print(f"{k:32s} {v}")
    for c in circ:
        print("circle:", ", ".join(c))
    for c, es in fcirc:
        print("folder circle:", ", ".join(c), "--", "; ".join(f"{a} -> {b}" for a, b in es))
    print("is_linear tested in:", ", ".join(dispatch) or "-")
    return 0


if __name__ == "__main__":
    sys.exit(main())
