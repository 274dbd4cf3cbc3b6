"""orbits layer (see DESIGN.md)."""
