"""plotting layer (see DESIGN.md)."""
