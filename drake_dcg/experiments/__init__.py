"""experiments layer of drake_dcg."""
