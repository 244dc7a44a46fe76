"""comparison: the reduced chain-link model against immersed-body CFD for the same gaits (issue 5)."""
