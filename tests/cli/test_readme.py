"""The README's command table and the parser agree: every command is in the table, and every option the
table shows for a command exists."""

from __future__ import annotations

import re
from pathlib import Path

from pss.cli import build_parser

README = Path(__file__).resolve().parents[2] / "README.md"


def _rows() -> dict[str, str]:
    rows = {}
    for line in README.read_text().splitlines():
        m = re.match(r"\| `pss ([a-z-]+)(.*?)` \|", line)
        if m and not m.group(1).startswith("-"):
            rows[m.group(1)] = m.group(2)
    return rows


def test_every_command_is_in_the_readme_table_with_real_options():
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    rows = _rows()
    assert set(sub.choices) <= set(rows), set(sub.choices) - set(rows)
    for name, text in rows.items():
        known = {s for a in sub.choices[name]._actions for s in a.option_strings}
        shown = set(re.findall(r"(--[a-z][a-z-]*)", text))
        assert shown <= known, (name, shown - known)
