"""The four symmetric breather families at ``Omega = n wb`` and the rule we found for them.

Shared by the claims data producer (:mod:`floquet_breathers.paper.figures.claims_data`),
its summary figure and the claims evaluation: a leaf of the paper application.
"""

from __future__ import annotations

import math

#: The breather frequency of the claims tables (and where the panorama is read).
WB = 0.98
#: Symmetric families: (family, modulation phase phi, name).
FAMILY_KEYS = (("in", 0.0, "in_max"), ("in", math.pi, "in_min"), ("quad", 0.0, "quad_max"),
               ("quad", math.pi, "quad_min"))
FAMILY_NAMES = {"in_max": "in phase, t = 0 at a modulation maximum",
                "in_min": "in phase, t = 0 at a modulation minimum",
                "quad_max": "in quadrature, t = 0 at a maximum",
                "quad_min": "in quadrature, t = 0 at a minimum"}
#: Largest n of Omega = n wb in the family table.
FAMILY_N = 12


def predicted_family(n: int) -> str:
    """The stable family the rule predicts for ``Omega = n wb``: quadrature for odd n, in
    phase (modulation maximum at t = 0) for n = 2 mod 4, in phase at the minimum for
    n = 0 mod 4."""
    if n % 2:
        return "quad_max"
    return "in_max" if n % 4 == 2 else "in_min"


__all__ = ["FAMILY_KEYS", "FAMILY_N", "FAMILY_NAMES", "WB", "predicted_family"]
