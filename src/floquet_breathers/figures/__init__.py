"""One module per paper figure (compute -> data, plot(data) -> Figure) and ``reproduce``."""
