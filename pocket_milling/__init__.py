"""Pocket milling of the eight-pocket L-profile (thesis §5.2.2, paper D.1)."""
