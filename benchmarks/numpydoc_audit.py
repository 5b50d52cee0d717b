"""Public functions without numpydoc ``Parameters`` / ``Returns`` sections.

Public = every name ``pss`` exports (``pss.__all__``) and every ``pss.NAME(...)`` or
``pss.module.NAME(...)`` call the README shows. A function (or a class's constructor, documented in
the class docstring) needs ``Parameters`` when its signature takes any argument, and ``Returns`` (or
``Yields``) unless it is annotated ``-> None``; a class needs ``Parameters`` or, for a dataclass or
named tuple whose fields are its arguments, ``Attributes``; and that section has an entry (``name : type``,
or ``a, b : type``) for each argument of the signature. Prints one line per gap with the file that
defines the name; exits 0 either way (``--strict`` exits 1 when there is a gap). ``--module M`` audits
instead every public function and class defined in module M (repeatable).

    python benchmarks/numpydoc_audit.py [--readme README.md] [--module pss.core.model.stability ...] [--strict]
"""

from __future__ import annotations

import argparse
import importlib
import inspect
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
_SECTION = r"^\s*{}\s*\n\s*-{{3,}}\s*$"


def has_section(doc: str, name: str) -> bool:
    """Whether a docstring holds a numpydoc section ``name`` (its title underlined by dashes)."""
    return re.search(_SECTION.format(re.escape(name)), doc or "", re.M) is not None


def section_names(doc: str, name: str) -> set[str]:
    """The entry names of a numpydoc section (``a, b : type`` lines at the section's indentation),
    without leading ``*``; empty when there is no such section."""
    lines = (doc or "").splitlines()
    rule = re.compile(r"\s*-{3,}\s*")
    out: set[str] = set()
    for i in range(len(lines) - 1):
        if lines[i].strip() == name and rule.fullmatch(lines[i + 1]):
            indent = len(lines[i]) - len(lines[i].lstrip())
            body = [ln for ln in lines[i + 2:] if ln.strip()]
            for k, line in enumerate(body):
                ind = len(line) - len(line.lstrip())
                if ind < indent or (k + 1 < len(body) and rule.fullmatch(body[k + 1])):
                    break  # dedented, or the title of the next section
                if ind == indent:
                    head = line.split(" : ")[0]
                    out.update(n.strip().replace("\\", "").lstrip("*") for n in head.split(","))
            break
    return out


def _arguments(sig: inspect.Signature) -> list[str]:
    return [p.name for p in sig.parameters.values() if p.name not in ("self", "cls")]


def _unnamed(doc: str, sig: inspect.Signature, sections: tuple[str, ...]) -> list[str]:
    """Arguments of ``sig`` with no entry in any of ``sections`` of ``doc``."""
    named = set().union(*(section_names(doc, s) for s in sections))
    return [a for a in _arguments(sig) if a not in named]


def public_names(readme: Path) -> list[str]:
    """Dotted names: ``pss.X`` for every X of ``pss.__all__``, then the README's ``pss.a.b(`` calls."""
    import pss

    names = [f"pss.{n}" for n in pss.__all__ if n != "__version__"]
    text = readme.read_text(encoding="utf-8") if readme.is_file() else ""
    for m in re.finditer(r"\b(pss(?:\.[A-Za-z_]\w*)+)\(", text):
        if m.group(1) not in names:
            names.append(m.group(1))
    return names


def resolve(dotted: str):
    """The object a dotted name names (the longest importable module prefix, then attributes)."""
    parts = dotted.split(".")
    for k in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:k]))
        except ImportError:
            continue
        for p in parts[k:]:
            obj = getattr(obj, p)
        return obj
    raise ImportError(dotted)


def gaps(obj) -> list[str]:
    """The missing sections of one public function or class (empty when it is documented)."""
    doc = inspect.getdoc(obj) or ""
    if inspect.isclass(obj):
        try:
            params = [p for p in inspect.signature(obj).parameters.values()]
        except (TypeError, ValueError):
            params = []
        documented = has_section(doc, "Parameters") or has_section(doc, "Attributes")
        if params and not documented:
            return ["Parameters"]
        unnamed = _unnamed(doc, inspect.signature(obj), ("Parameters", "Attributes")) if params else []
        return [f"Parameters ({', '.join(unnamed)})"] if unnamed else []
    if not callable(obj):
        return []
    try:
        sig = inspect.signature(obj)
    except (TypeError, ValueError):
        return []
    out = []
    if _arguments(sig) and not has_section(doc, "Parameters"):
        out.append("Parameters")
    elif unnamed := _unnamed(doc, sig, ("Parameters",)):
        out.append(f"Parameters ({', '.join(unnamed)})")
    returns_none = sig.return_annotation in (None, "None")
    if not returns_none and not (has_section(doc, "Returns") or has_section(doc, "Yields")):
        out.append("Returns")
    return out


def module_names(modules) -> list[str]:
    """Dotted names of the public functions and classes defined in each module (not imported into it)."""
    out = []
    for m in modules:
        mod = importlib.import_module(m)
        for n, obj in vars(mod).items():
            if not n.startswith("_") and (inspect.isfunction(obj) or inspect.isclass(obj)) \
                    and getattr(obj, "__module__", None) == m:
                out.append(f"{m}.{n}")
    return out


def audit(readme: Path = ROOT / "README.md", modules=()) -> list[tuple[str, str, list[str]]]:
    """(dotted name, defining file relative to the repository, missing sections) for every gap."""
    rows = []
    for name in (module_names(modules) if modules else public_names(readme)):
        try:
            obj = resolve(name)
        except (ImportError, AttributeError):
            rows.append((name, "?", ["not found"]))
            continue
        missing = gaps(obj)
        if missing:
            try:
                f = Path(inspect.getsourcefile(obj)).resolve()
                where = str(f.relative_to(ROOT)) if f.is_relative_to(ROOT) else str(f)
            except (TypeError, OSError):
                where = "?"
            rows.append((name, where, missing))
    return rows


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--readme", default=str(ROOT / "README.md"))
    ap.add_argument("--module", action="append", default=[])
    ap.add_argument("--strict", action="store_true")
    a = ap.parse_args(argv)
    rows = audit(Path(a.readme), a.module)
    n = len(module_names(a.module) if a.module else public_names(Path(a.readme)))
    print(f"{n} public names, {len(rows)} without every numpydoc section they need")
    for name, where, missing in rows:
        print(f"  {name:40s} {where:32s} missing: {', '.join(missing)}")
    return 1 if a.strict and rows else 0


if __name__ == "__main__":
    sys.exit(main())
