"""inference layer of drake_dcg."""
