"""Plotting layer: every matplotlib call of the package lives here (numerics never import it).

* :mod:`.style` - the one publication style (3.4 / 7 in widths, 8-9 pt mathtext, the
  Okabe-Ito palette, Krein and stability-class markers, panel letters, the quick-run
  tag, PDF + 300 dpi PNG saving), used by every figure;
* :mod:`.floquet` - multipliers on the unit circle and along a parameter, Krein-coloured;
* :mod:`.breather` - the one-figure summary of a breather (``breather --plot``);
* :mod:`.continuation` - multiplier evolution along a branch, stability strips and
  legends, panoramas over the band replicas;
* :mod:`.dispersion` - XTDFT contour maps with band overlays (broken at gaps), the q
  convention note and its mirror, site spectra;
* :mod:`.bands` - first-order and exact Floquet-Bloch bands with visibility shading;
* :mod:`.thermal` - P(t), local-energy histograms, energy density;
* :mod:`.chirp` - a chirped-drive run: drive frequency over the energy density.

The panels specific to the paper's figures are in :mod:`floquet_breathers.paper.plots`.

Conventions (Krein colours, stability classes, sign of q) are in the documentation's
conventions page.
"""
