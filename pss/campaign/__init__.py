"""Campaigns: a YAML file in; agreement tables, rerun recordings and an HTML report out.

    from pss.campaign import load_campaign, run_campaign
    run_campaign("campaigns/example_elevator_sweep.yaml", workers=2)
"""

from .schema import Campaign, CampaignError, LoadedCampaign, load_campaign, parse_campaign
from .runner import find_default_campaign, run_campaign

__all__ = ["Campaign", "CampaignError", "LoadedCampaign", "load_campaign", "parse_campaign",
           "run_campaign", "find_default_campaign"]
