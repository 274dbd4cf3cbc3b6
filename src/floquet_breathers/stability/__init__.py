"""stability layer (see DESIGN.md)."""
