"""Campaigns: a YAML file in; agreement tables, rerun recordings and an HTML report out.

    from pss.campaign import load_campaign
    from pss.campaign.runner import run_campaign
    run_campaign("campaigns/example_elevator_sweep.yaml", workers=2)

This package's namespace holds the campaign file's schema only: the runner sits above the ensembles and
the report it calls, while they use the campaign's engine and schema, so importing a module of this
package must not import the runner.
"""

from .schema import Campaign, CampaignError, LoadedCampaign, load_campaign, parse_campaign

__all__ = ["Campaign", "CampaignError", "LoadedCampaign", "load_campaign", "parse_campaign"]
