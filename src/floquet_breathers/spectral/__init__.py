"""spectral layer (see DESIGN.md)."""
