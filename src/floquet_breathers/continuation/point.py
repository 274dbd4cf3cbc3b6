"""One orbit of a branch with its Floquet spectrum: :class:`BranchPoint`.

A leaf of the continuation layer: the families (:mod:`.family`) build points, the branch
(:mod:`.branch`) stacks them into its file, the events (:mod:`.events`) read them; this
module imports none of them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from floquet_breathers._repr import Displayed, number
from floquet_breathers.orbits.protocol import ContextMembers, OrbitContext


@dataclass(frozen=True, eq=False, repr=False)
class BranchPoint(ContextMembers, Displayed):
    """One breather of a branch and its Floquet spectrum.

    Attributes
    ----------
    value : float
        Continuation parameter.
    wb, Omega, period : float
        Breather and modulation frequency, common period ``T = 2 pi m_b / wb``.
    n_steps : int
        Integration steps per ``T`` (the orbit is periodic on that grid).
    u0, p0 : (N,) arrays
        State at ``t = 0``.
    iterations, jacobian_evaluations : int
        Newton updates and tangent-map integrations of this point's solve.
    residual, periodicity_error : float
        ``max |R|`` of Newton and ``max |x(T) - x(0)|``.
    status : str
        Newton's reason and the point's flags (band, replica).
    step : float
        Signed step from the previous point (0 for the first point).
    multipliers : (2N,) complex
        Eigenvalues of the monodromy over ``T`` (empty without spectrum).
    krein : (2N,) int
        Krein signature of each multiplier (+1, -1, 0).
    mu : (N,) complex
        ``lambda + 1/lambda = 2 (1 + mu)`` of the reversible reduction (empty otherwise).
    stability : str
        Class (``stability.STABILITY_CLASSES``) or ``""`` without spectrum.
    max_abs, tolerance : float
        ``max |lambda|`` and the resolution of the verdict.
    spectrum_message : str
        The verdict in words with its resolution and warnings.
    background : float
        Far-site amplitude relative to the core (:meth:`Breather.background`).
    in_band, in_replica : bool
        ``wb`` inside the unmodulated phonon band / one of its replicas.
    wall_time : float
        Seconds spent on this point (Newton and spectrum).
    core_amplitude : float
        Traveling breathers: ``max |u|`` over one ``T_F`` (NaN for stationary ones).
    singular_values : array
        Traveling breathers: the smallest singular values of ``S_s M - I``.
    null_vectors : (k, 2N) array
        Traveling breathers: the free directions, used as phase conditions by the next
        step.
    arclength : float
        Position along the branch (the branch's order; negative on the "down" side).
        Natural steps add the parameter step, arclength steps the weighted length of
        :mod:`.bordered`; NaN in files written before it existed (then ``value - origin``).
    tangent : (n + 1,) array
        Arclength points: the unit tangent ``(dx, ds)`` of the curve, oriented towards
        increasing :attr:`arclength` (empty for natural steps).
    internal_angles, band_angles : arrays
        Arguments in ``[0, pi]`` of the localized (internal) modes on the unit circle (with
        events on) and of the multipliers of the lattice at rest (the phonon band and its
        replicas; empty unless given: the event search computes them where it needs them).
    context : OrbitContext, optional
        The lattice at this point (the continuation parameter changes it along the
        branch), scheme, reversor, centre and shift: with it the point is a
        :class:`~floquet_breathers.orbits.protocol.PeriodicOrbit` (``params``,
        ``scheme``, ``symmetry``, ``center``, ``shift`` read from it), so
        ``floquet_spectrum(point)`` works.  The families set it on the points they build
        and :meth:`.Branch.load` on the points it reads (it is not stored in the file).
        Without one the members raise ``AttributeError`` and the point is not a
        ``PeriodicOrbit``; give it one with
        ``dataclasses.replace(point, context=OrbitContext(...))``.

    For a traveling breather ``wb`` holds ``omega_i``, ``period`` the fundamental time
    ``T_F`` and ``background`` the relative wing amplitude.
    """

    value: float
    wb: float
    Omega: float
    period: float
    n_steps: int
    u0: np.ndarray
    p0: np.ndarray
    iterations: int
    jacobian_evaluations: int
    residual: float
    periodicity_error: float
    status: str
    step: float = 0.0
    multipliers: np.ndarray = field(default_factory=lambda: np.zeros(0, complex))
    krein: np.ndarray = field(default_factory=lambda: np.zeros(0, int))
    mu: np.ndarray = field(default_factory=lambda: np.zeros(0, complex))
    stability: str = ""
    max_abs: float = math.nan
    tolerance: float = math.nan
    spectrum_message: str = ""
    background: float = 0.0
    in_band: bool = False
    in_replica: bool = False
    wall_time: float = 0.0
    core_amplitude: float = math.nan
    singular_values: np.ndarray = field(default_factory=lambda: np.zeros(0))
    null_vectors: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    arclength: float = math.nan
    tangent: np.ndarray = field(default_factory=lambda: np.zeros(0))
    internal_angles: np.ndarray = field(default_factory=lambda: np.zeros(0))
    band_angles: np.ndarray = field(default_factory=lambda: np.zeros(0))
    resolution: float = 0.0
    context: OrbitContext | None = None

    @property
    def verdict(self) -> str:
        """The class, qualified when it rests on a pair within its own uncertainty of +-1:
        ``"stable within resolution 1.4e-06"`` (as :attr:`.FloquetSpectrum.verdict`)."""
        if self.stability == "stable" and self.resolution > 0:
            return f"stable within resolution {self.resolution:.2g}"
        return self.stability

    def _display(self) -> tuple[list[tuple[str, Any]], list[tuple[str, Any]]]:
        fields: list[tuple[str, Any]] = [
            ("value", number(self.value, 10)), ("wb", number(self.wb, 10)),
            ("stability", repr(self.stability or "no spectrum")),
            ("max_abs", number(self.max_abs, 10)), ("residual", number(self.residual, 2)),
            ("status", repr(self.status))]
        rows = [("Omega, T", f"{number(self.Omega)}, {number(self.period)}"),
                ("Newton updates", self.iterations), ("steps per T", self.n_steps),
                ("|x(T) - x(0)|", number(self.periodicity_error, 2)),
                ("multipliers", int(np.size(self.multipliers))),
                ("resolution", number(self.resolution, 2))]
        return fields, rows

    def position(self, origin: float) -> float:
        """Place along the branch: :attr:`arclength`, or ``value - origin`` for points of
        files that predate it."""
        return self.arclength if math.isfinite(self.arclength) else self.value - origin


__all__ = ["BranchPoint"]
