"""Robot, object and scene files (shipped as drake_dcg.sdf)."""
