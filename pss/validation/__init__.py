"""Validation against Schy & Hannah (1977): the paper's time-history cases as data (:mod:`.paper_cases`)."""
