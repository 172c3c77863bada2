"""data layer of drake_dcg."""
