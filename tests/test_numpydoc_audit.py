"""The numpydoc audit of the public API (``benchmarks/numpydoc_audit.py``) finds what it claims to find."""

from __future__ import annotations

import importlib.util
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _audit_module():
    spec = importlib.util.spec_from_file_location("numpydoc_audit", ROOT / "benchmarks" / "numpydoc_audit.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def documented(x: float) -> float:
    """Twice x.

    Parameters
    ----------
    x : float
        A number.

    Returns
    -------
    float
        2 x.
    """
    return 2 * x


def undocumented(x: float) -> float:
    """Twice x; returns a float (words, not a section)."""
    return 2 * x


def no_result(x: float) -> None:
    """Nothing back.

    Parameters
    ----------
    x : float
        Ignored.
    """


@dataclass(frozen=True)
class Fields:
    """A record.

    Attributes
    ----------
    a : int
    """

    a: int


@dataclass(frozen=True)
class Bare:
    """A record without its fields described."""

    a: int


def test_gaps_of_planted_functions_and_classes():
    g = _audit_module()
    assert g.gaps(documented) == []
    assert g.gaps(undocumented) == ["Parameters", "Returns"]
    assert g.gaps(no_result) == []  # annotated -> None: no Returns needed
    assert g.gaps(Fields) == []
    assert g.gaps(Bare) == ["Parameters"]


def test_public_names_include_the_exports_and_the_readme_calls(tmp_path):
    g = _audit_module()
    readme = tmp_path / "README.md"
    readme.write_text("Call `pss.gravity_dominance.gravity_dominance(run)` and `pss.solve(ap, 3)`.\n")
    names = g.public_names(readme)
    assert "pss.solve" in names and "pss.load_airplane" in names
    assert names.count("pss.solve") == 1
    assert "pss.gravity_dominance.gravity_dominance" in names


def partly_documented(x: float, y: float = 1.0, *args, **kw) -> float:
    """x times y.

    Parameters
    ----------
    x : float
        A number.
    \\*args, \\*\\*kw
        Ignored.

    Returns
    -------
    y : float
        Named like the missing argument: a Returns entry does not document it.
    """
    return x * y


@dataclass(frozen=True)
class HalfFields:
    """A record with one field described.

    Attributes
    ----------
    a : int
        Described.
    """

    a: int
    b: int


def test_every_argument_needs_its_own_entry():
    g = _audit_module()
    assert g.gaps(partly_documented) == ["Parameters (y)"]
    assert g.gaps(HalfFields) == ["Parameters (b)"]
    assert g.section_names(partly_documented.__doc__, "Parameters") == {"x", "args", "kw"}
    assert g.section_names(partly_documented.__doc__, "Returns") == {"y"}
    assert g.section_names(partly_documented.__doc__, "Raises") == set()


# The one module whose docstrings belong to another piece of work: its gaps are reported by the
# audit but not held against the rest of the public API here.
EXEMPT_MODULES: set[str] = set()


def test_the_public_api_is_documented():
    """Every name ``pss`` exports or the README calls has Parameters (an entry per argument) and
    Returns, except those defined in EXEMPT_MODULES."""
    import pss

    g = _audit_module()
    names = g.public_names(ROOT / "README.md")
    assert len(names) >= len(pss.__all__) - 1  # the audit looked at every export (not a vacuous pass)
    rows = [(name, where, missing) for name, where, missing in g.audit(ROOT / "README.md")
            if missing == ["not found"] or getattr(g.resolve(name), "__module__", None) not in EXEMPT_MODULES]
    assert rows == [], "\n".join(f"{n} ({w}): missing {', '.join(m)}" for n, w, m in rows)


#: Modules whose every public function and class (not only the exported ones) is documented.
FULLY_DOCUMENTED = ("pss.api", "pss.results", "pss.predictors", "pss.gravity_dominance")


def test_the_api_modules_are_documented_throughout():
    g = _audit_module()
    assert len(g.module_names(FULLY_DOCUMENTED)) >= 20  # the classes and functions of four modules
    rows = g.audit(modules=FULLY_DOCUMENTED)
    assert rows == [], "\n".join(f"{n} ({w}): missing {', '.join(m)}" for n, w, m in rows)
