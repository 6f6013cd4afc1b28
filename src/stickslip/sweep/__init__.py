"""Sweeps: many parameter points through the compiled batch kernel (one runner under all analyses)."""
