"""Shipped trained grounding models (shipped as drake_dcg.models)."""
