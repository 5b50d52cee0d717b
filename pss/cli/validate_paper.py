"""``pss validate-paper``: an alias of ``pss run`` on the paper campaign (one code path, one set of numbers),
its checks and studies restricted by ``--models`` and ``--cases``."""

from __future__ import annotations

from .common import output_folder, run_console


def add_arguments(p) -> None:
    p.add_argument("--out", default="paper_validation", help="output folder of the run")
    p.add_argument("--cases", default=None, help="comma-separated study names of the paper campaign "
                                                 "(default: all)")
    p.add_argument("--models", default=None, help="comma-separated checks (default: the campaign's: "
                                                  "appendix_a,gravity_free,jsbsim)")


def _names(text: str | None) -> list[str] | None:
    return None if not text else [s.strip() for s in text.split(",") if s.strip()]


def run(args) -> None:
    output_folder(args.out)
    from ..campaign.runner import find_default_campaign, restrict, run_campaign
    from ..campaign.schema import load_campaign

    lc = restrict(load_campaign(find_default_campaign()), _names(args.models), _names(args.cases))
    run_campaign(lc, args.out, console=run_console())
