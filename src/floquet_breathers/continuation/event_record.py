"""The record of a located event along a branch (:class:`BranchEvent`) and its storage.

An event is a place along a branch where the family turns back in its parameter
(``fold``) or its Floquet spectrum changes kind: a pair through +1 (``real``), through -1
(``period-doubling``), a collision of opposite Krein signatures leaving the unit circle
(``krein-collision``) or its reverse (``restabilization``), a localized mode entering
(``band-entry``) or leaving (``band-exit``) the phonon band and its replicas, and the
orbit delocalizing (``delocalized``); on a damped branch (:mod:`.dissipative_census`) a
complex pair through the unit circle (``neimark-sacker``) and the orbit's attractor
verdict changing (``attractor``).  :mod:`.events` finds and locates them; this module
only holds the record and its file layout (datasets ``event_u0``, ``event_p0``
(k, N), ``event_vectors`` (k, 2, 2N) complex; the rest in the ``events_json``
attribute), so old branch files without events load with none.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from floquet_breathers._repr import Displayed, number

#: Event types, in the order they are described in the module docstring.
EVENT_TYPES = ("fold", "real", "period-doubling", "krein-collision", "restabilization",
               "band-entry", "band-exit", "delocalized", "neimark-sacker", "attractor")
#: The event types that start or end each unstable class (a stability interval's boundary
#: is the event of its own mechanism, not a band entry between the same two points).
CAUSES = {"real instability": ("real",), "period-doubling instability": ("period-doubling",),
          "oscillatory instability": ("krein-collision", "restabilization", "neimark-sacker")}
#: Eigenvectors stored per event (a collision involves two).
MAX_VECTORS = 2


@dataclass(frozen=True, eq=False, repr=False)
class BranchEvent(Displayed):
    """One located event.

    Attributes
    ----------
    type : str
        One of :data:`EVENT_TYPES`.
    parameter : str
        The continuation parameter.
    value : float
        Its value at the event (located to ``ContinuationOptions.event_tol``).
    arclength : float
        Position along the branch (between the bracketing points).
    multipliers : (k,) complex
        The multipliers involved, at the located point (k = 1 or 2; for a fold or a +1
        event the one nearest +1, for a collision the two colliding ones).
    eigenvectors : (2N, k) complex
        Their eigenvectors (unit columns; for a fold the null vector of the shooting
        matrix in the state ``(u0, p0)``).
    krein : (k,) int
        Krein signatures of the multipliers involved, taken on the side where they are on
        the unit circle (for a collision: the two signatures before it).
    u0, p0 : (N,) arrays
        The orbit at the event.
    amplitude : float
        Its centre amplitude ``sqrt(u_c^2 + (p_c / wb)^2)`` at ``t = 0`` (largest site).
    detail : str
        E.g. ``"symmetry-breaking"`` / ``"symmetric"`` for a +1 event (the eigenvector
        odd / even under the reflection about the breather centre), ``"onset"`` or
        ``"end"`` of an instability, the test function used.
    stability_below, stability_above : str
        Stability classes on the two sides (below and above in the parameter).
    bracket : (2,) float
        Parameter values of the two branch points around the event.
    test : float
        The test function's value at the located point.
    evaluations : int
        Orbit solves the location took.
    n_steps : int
        Time grid of the located orbit.
    residual : float
        ``max |R|`` of the located orbit.
    """

    type: str
    parameter: str
    value: float
    arclength: float
    multipliers: np.ndarray
    eigenvectors: np.ndarray
    krein: np.ndarray
    u0: np.ndarray
    p0: np.ndarray
    amplitude: float
    detail: str = ""
    stability_below: str = ""
    stability_above: str = ""
    bracket: tuple[float, float] = (math.nan, math.nan)
    test: float = math.nan
    evaluations: int = 0
    n_steps: int = 0
    residual: float = math.nan
    extra: dict[str, Any] = field(default_factory=dict)

    def to_dict(self, states: bool = False) -> dict[str, Any]:
        """JSON-able record (``states=True`` adds u0, p0 and the eigenvectors)."""
        out: dict[str, Any] = {
            "type": self.type, "parameter": self.parameter, "value": float(self.value),
            "arclength": float(self.arclength),
            "multipliers": [[float(z.real), float(z.imag)] for z in
                            np.asarray(self.multipliers, complex)],
            "krein": [int(k) for k in np.asarray(self.krein).reshape(-1)],
            "amplitude": float(self.amplitude), "detail": self.detail,
            "stability_below": self.stability_below, "stability_above": self.stability_above,
            "bracket": [float(b) for b in self.bracket], "test": float(self.test),
            "evaluations": int(self.evaluations), "n_steps": int(self.n_steps),
            "residual": float(self.residual), **self.extra,
        }
        if states:
            out["u0"] = np.asarray(self.u0, float).tolist()
            out["p0"] = np.asarray(self.p0, float).tolist()
            vec = np.asarray(self.eigenvectors, complex)
            out["eigenvectors"] = [[[float(z.real), float(z.imag)] for z in col]
                                   for col in vec.T]
        return out

    def _display(self) -> tuple[list[tuple[str, Any]], list[tuple[str, Any]]]:
        located = "located" if math.isfinite(self.residual) else "residual not recorded"
        fields: list[tuple[str, Any]] = [
            ("", self.type), (self.parameter, number(self.value, 10)),
            ("amplitude", number(self.amplitude, 4))]
        if len(self.multipliers):
            lam = np.asarray(self.multipliers, complex)[0]
            fields.append(("lambda", f"{number(abs(lam))}*exp(i{number(np.angle(lam), 4)})"))
        fields += [("detail", repr(self.detail)), ("status", located)]
        rows = [("stability below / above", f"{self.stability_below or '-'} / "
                                            f"{self.stability_above or '-'}"),
                ("bracket", f"{number(self.bracket[0], 10)} .. {number(self.bracket[1], 10)}"),
                ("residual", number(self.residual, 2)), ("orbit solves", self.evaluations)]
        return fields, rows

    def describe(self) -> str:
        """One line, e.g. ``krein-collision at wb = 0.967812345 (amplitude 1.8; Krein +1/-1)``."""
        bits = [f"amplitude {self.amplitude:.4g}"]
        if len(self.multipliers):
            lam = np.asarray(self.multipliers, complex)[0]
            bits.append(f"|lambda| = {abs(lam):.6g}, arg = {np.angle(lam):.6g}")
        if self.type in ("krein-collision", "restabilization") and len(self.krein) == 2:
            bits.append("Krein " + "/".join(f"{int(k):+d}" for k in self.krein))
        if self.detail:
            bits.append(self.detail)
        return f"{self.type} at {self.parameter} = {self.value:.10g} ({'; '.join(bits)})"


def events_arrays(events: tuple[BranchEvent, ...], n_sites: int) -> dict[str, np.ndarray]:
    """The event datasets of a branch file (module docstring)."""
    k = len(events)
    u0 = np.zeros((k, n_sites))
    p0 = np.zeros((k, n_sites))
    vectors = np.zeros((k, MAX_VECTORS, 2 * n_sites), complex)
    for i, e in enumerate(events):
        u0[i] = e.u0
        p0[i] = e.p0
        vec = np.asarray(e.eigenvectors, complex).reshape(2 * n_sites, -1)[:, :MAX_VECTORS]
        vectors[i, :vec.shape[1]] = vec.T
    return {"event_u0": u0, "event_p0": p0, "event_vectors": vectors}


def events_from(records: list[dict[str, Any]], arrays: dict[str, np.ndarray]
                ) -> tuple[BranchEvent, ...]:
    """Events of a branch file (none in files that predate them)."""
    out = []
    known = {"type", "parameter", "value", "arclength", "multipliers", "krein", "amplitude",
             "detail", "stability_below", "stability_above", "bracket", "test",
             "evaluations", "n_steps", "residual"}
    for i, r in enumerate(records):
        lam = np.array([complex(a, b) for a, b in r.get("multipliers", [])], complex)
        count = lam.size
        vec = np.asarray(arrays["event_vectors"][i], complex)[:count].T if count else (
            np.zeros((2 * np.asarray(arrays["event_u0"][i]).size, 0), complex))
        out.append(BranchEvent(
            str(r["type"]), str(r["parameter"]), float(r["value"]), float(r["arclength"]),
            lam, vec, np.asarray(r.get("krein", []), int),
            np.array(arrays["event_u0"][i], float), np.array(arrays["event_p0"][i], float),
            float(r["amplitude"]), str(r.get("detail", "")), str(r.get("stability_below", "")),
            str(r.get("stability_above", "")), tuple(float(b) for b in r.get("bracket",
                                                                                (math.nan,) * 2)),
            float(r.get("test", math.nan)), int(r.get("evaluations", 0)),
            int(r.get("n_steps", 0)), float(r.get("residual", math.nan)),
            {k: v for k, v in r.items() if k not in known}))
    return tuple(out)


__all__ = ["CAUSES", "EVENT_TYPES", "MAX_VECTORS", "BranchEvent", "events_arrays", "events_from"]
