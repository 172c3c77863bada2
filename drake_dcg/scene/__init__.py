"""scene layer of drake_dcg."""
