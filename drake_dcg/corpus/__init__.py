"""corpus layer of drake_dcg."""
