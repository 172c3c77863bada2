"""planning layer of drake_dcg."""
