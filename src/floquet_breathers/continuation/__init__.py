"""continuation layer (see DESIGN.md)."""
