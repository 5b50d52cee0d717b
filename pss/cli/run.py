"""``pss run [FILE] [--out DIR] [--workers N] [--scheduler ADDR]``: a campaign, end to end."""

from __future__ import annotations

from .common import output_folder, run_console


def add_arguments(p) -> None:
    p.add_argument("file", nargs="?", default=None,
                   help="campaign YAML (default: campaigns/schy_hannah_1977.yaml in the current directory, "
                        "else in the repository)")
    p.add_argument("--out", default=None, help="output folder (default: the campaign's output, else "
                                               "reports/<campaign name>)")
    p.add_argument("--workers", type=int, default=None, help="local worker processes (default: all cores)")
    p.add_argument("--scheduler", default=None, help="Dask scheduler address, e.g. tcp://HOST:8786")


def run(args) -> None:
    output_folder(args.out)
    from pathlib import Path

    from ..campaign.runner import find_default_campaign, run_campaign
    from ..campaign.schema import load_campaign
    from ..ensemble import campaign as _ensemble_block  # noqa: F401 (registers the ensemble: block)

    path = Path(args.file) if args.file else find_default_campaign()
    run_campaign(load_campaign(path), args.out, workers=args.workers, scheduler=args.scheduler,
                 console=run_console())
