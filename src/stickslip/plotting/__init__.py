"""Plotting: thin functions over result datasets (matplotlib imported inside them)."""
