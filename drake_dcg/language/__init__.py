"""language layer of drake_dcg."""
