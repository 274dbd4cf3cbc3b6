"""thermal layer (see DESIGN.md)."""
