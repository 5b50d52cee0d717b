"""Blocks of a campaign file that a package above the campaign runs: the ``ensemble:`` block.

An ensemble runs its chunks on the campaign's engine and store and reads the campaign's schema, so
:mod:`pss.ensemble` stands above this package and :mod:`pss.campaign.runner` cannot import it.
Instead the package registers how its block is checked and run when it is imported
(:mod:`pss.ensemble.campaign`), ``pss run`` imports it, and the runner asks :func:`block` for it. A
campaign that declares a block whose package was not imported is refused with the name of the module
to import, before anything is written.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from .schema import CampaignError

#: the campaign file's key of each block -> the module that registers it (named in the error)
PROVIDERS = {"ensemble": "pss.ensemble.campaign"}


@dataclass(frozen=True)
class Block:
    """How one block of a campaign file is checked and run.

    Attributes
    ----------
    key : the campaign file's key (``"ensemble"``), one of :data:`PROVIDERS`.
    check : ``check(lc, out)``, before anything is written: raises ``ValueError`` for a block that
        cannot run into ``out`` (a folder holding another ensemble).
    run : ``run(lc, out, *, workers, scheduler, console)``: runs the block into ``out``, returns one
        summary per entry for the run's manifest.
    """

    key: str
    check: Callable
    run: Callable


_BLOCKS: dict[str, Block] = {}


def register(b: Block) -> None:
    """Register the runner of one block (called by the providing module when it is imported).

    Parameters
    ----------
    b : Block
        The block; its key must be one of :data:`PROVIDERS`.

    Returns
    -------
    None
    """
    if b.key not in PROVIDERS:
        raise ValueError(f"unknown campaign block {b.key!r} (known: {', '.join(PROVIDERS)})")
    _BLOCKS[b.key] = b


def block(key: str, source) -> Block:
    """The registered runner of a block that a campaign declares.

    Parameters
    ----------
    key : str
        The campaign file's key (``"ensemble"``).
    source : str or Path
        The campaign file, named in the error.

    Returns
    -------
    Block
        The registered block.

    Raises
    ------
    CampaignError
        If no module has registered the block (its module was not imported).
    """
    try:
        return _BLOCKS[key]
    except KeyError:
        raise CampaignError(f"{source}: {key}: this block is run by {PROVIDERS[key]}, which is not loaded; "
                            f"import it before run_campaign (pss run does)") from None
