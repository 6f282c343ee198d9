"""Symbolic derivation of the Roller Racer's equations (SymPy; never imported at package import)."""
