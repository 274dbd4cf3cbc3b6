"""Numerical dispersion experiment: thermalize, record, XTDFT, compare with the bands.

Paper App. ``app:numericaldispersion_obtention`` (and Sec. ``sec:dispersionrelation``):
a lattice with random initial positions (or velocities) evolves for ``t_therm``; the
record of ``t_record`` more gives the XTDFT map, compared with the first-order bands
``w_m(q) = -m Omega + sqrt(w0^2 + 2 kappa (1 - cos(q + m h)))`` or the exact
Floquet-Bloch (Hill) bands of :mod:`floquet_breathers.spectral`.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np

from floquet_breathers._repr import Displayed, number
from floquet_breathers.model.params import LatticeParams
from floquet_breathers.progress import Progress
from floquet_breathers.spectral.bands import first_order_bands
from floquet_breathers.spectral.hill import floquet_bloch_bands
from floquet_breathers.spectral.xtdft import (
    BandAgreement,
    DispersionMap,
    band_agreement,
    check_sampling,
)
from floquet_breathers.thermal.initial import InitialRecord
from floquet_breathers.thermal.run import ThermalRun, ThermalSetup, thermalize

THEORIES = ("first-order", "exact", "none")
DEFAULT_ORDERS = tuple(range(-3, 4))


def default_w_range(params: LatticeParams, orders: Iterable[int] = DEFAULT_ORDERS,
                    margin: float = 0.05) -> tuple[float, float]:
    """Frequencies holding the band and its replicas ``m`` in ``orders`` (plus a margin)."""
    low, top = params.band_edges
    if params.is_modulated and params.Omega > 0:
        ms = list(orders)
        low -= max(ms) * params.Omega
        top -= min(ms) * params.Omega
    return max(0.0, low - margin), top + margin


def theory_bands(params: LatticeParams, q: np.ndarray, theory: str = "first-order",
                 orders: Iterable[int] = DEFAULT_ORDERS) -> tuple[np.ndarray, np.ndarray]:
    """(orders, curves (n, len(q))) of the chosen theory; empty for ``"none"``.

    ``first-order``: :func:`floquet_breathers.spectral.bands.first_order_bands`;
    ``exact``: the positive branch of
    :func:`floquet_breathers.spectral.hill.floquet_bloch_bands` (for ``Omega = 0`` the
    static Bloch bands, which need ``h = 2 pi j / L``).  Without modulation both give the
    single band ``m = 0``.  The lattice's linearization about u = 0 sets ``delta``,
    ``epsilon`` (stiffness modulation) and the on-site frequency.
    """
    if theory not in THEORIES:
        raise ValueError(f"theory must be one of {THEORIES}, got {theory!r}")
    q = np.asarray(q, dtype=float)
    if theory == "none":
        return np.zeros(0, dtype=int), np.zeros((0, q.size))
    delta = params.modulation_depth
    modulated = params.is_modulated
    ms = list(orders) if modulated else [0]
    w_lin = params.linear_frequency
    if theory == "first-order" or not modulated:
        omega = params.Omega if modulated else 0.0
        h = params.h if modulated else 0.0
        bands = first_order_bands(q, params.kappa, omega, h, orders=ms, omega0=w_lin)
    else:
        exact = floquet_bloch_bands(q, params.kappa, delta, params.Omega, params.h,
                                    n_harmonics=max(8, max(abs(m) for m in ms) + 5)
                                    if params.Omega > 0 else None,
                                    omega0=w_lin, phi=params.phi,
                                    epsilon=params.coupling_epsilon)
        available = set(int(m) for m in exact.harmonics)
        ms = [m for m in ms if m in available]
        bands = exact.bands(ms)
    return np.asarray(ms, dtype=int), np.vstack([bands[m] for m in ms])


@dataclass(frozen=True)
class RecordInfo:
    """What a dispersion experiment needs of a run whose record was not kept (a streamed
    run with the XTDFT accumulated on the fly): the fields of :class:`ThermalRun` its
    summary reads."""

    params: LatticeParams
    setup: ThermalSetup
    initial: InitialRecord
    max_relative_k_error: float
    wall_time: float
    status: str = "ok"


@dataclass(frozen=True, repr=False)
class DispersionExperiment(Displayed):
    """A thermal run, its XTDFT map, the theory curves and their agreement.

    Attributes
    ----------
    run : ThermalRun or RecordInfo
    map : DispersionMap
    theory : str
    orders : (n,) int array
        Replica orders of the curves.
    bands : (n, N) array
        Theory curves on ``map.q``.
    w_range : (float, float)
        Frequencies shown and used by the agreement metric.
    agreement : BandAgreement or None
        Weight fraction within 2 bins of the curves (None for ``theory="none"``).
    """

    run: ThermalRun | RecordInfo
    map: DispersionMap
    theory: str
    orders: np.ndarray
    bands: np.ndarray
    w_range: tuple[float, float]
    agreement: BandAgreement | None

    def _display(self) -> tuple[list[tuple[str, Any]], list[tuple[str, Any]]]:
        p = self.run.params
        fields: list[tuple[str, Any]] = [
            ("N", p.N), ("kappa", number(p.kappa)), ("Omega", number(p.Omega)),
            ("theory", repr(self.theory)), ("t_record", number(self.map.t_record))]
        if self.agreement is not None:
            fields.append(("agreement", number(self.agreement.fraction, 3)))
        fields.append(("status", repr(self.run.status)))
        rows = [("map", repr(self.map)), ("w range", f"{number(self.w_range[0])} .. "
                                                    f"{number(self.w_range[1])}"),
                ("K error", number(self.run.max_relative_k_error, 2))]
        return fields, rows

    def to_dict(self) -> dict[str, Any]:
        """The experiment's numbers as a JSON-able record (what ``dispersion --json``
        prints)."""
        p = self.run.params
        out = {"N": p.N, "kappa": p.kappa, "delta": p.modulation_depth, "Omega": p.Omega,
               "h": p.h, "potential": p.potential, "seed": self.run.initial.seed,
               "init": self.run.initial.kind, "t_therm": self.run.setup.t_therm,
               "t_record": self.map.t_record, "sample_dt": self.map.sample_dt,
               "frequency_resolution": self.map.resolution, "nyquist": self.map.nyquist,
               "theory": self.theory, "orders": self.orders.tolist(),
               "w_range": list(self.w_range),
               "max_relative_K_error": self.run.max_relative_k_error,
               "wall_time_s": self.run.wall_time}
        if self.agreement is not None:
            out.update(self.agreement.summary())
        return out

    def figure_data(self, prefix: str = "") -> dict[str, Any]:
        """Arrays and scalars for a figure: the map cropped to ``w_range``, the curves."""
        w, intensity = self.map.cropped(self.w_range)
        data: dict[str, Any] = {"q": self.map.q, "w": w, "intensity": intensity,
                                "band_orders": self.orders, "bands": self.bands,
                                "w_lo": float(self.w_range[0]), "w_hi": float(self.w_range[1]),
                                "resolution": self.map.resolution, "theory": self.theory,
                                "seed": int(self.run.initial.seed)}
        if self.agreement is not None:
            data["band_weight_fraction"] = self.agreement.fraction
            data["control_weight_fraction"] = self.agreement.control_fraction
            data["band_coverage"] = self.agreement.coverage
        return {f"{prefix}{k}": v for k, v in data.items()}


def dispersion_experiment(params: LatticeParams, setup: ThermalSetup | None = None, *,
                          init: str = "random-positions", amplitude: float | None = 0.5,
                          kinetic_energy: float | None = None, seed: int | None = 0,
                          theory: str = "first-order",
                          orders: Iterable[int] = DEFAULT_ORDERS,
                          w_range: tuple[float, float] | None = None,
                          window: str | None = None, progress: Progress | bool | None = False,
                          run: ThermalRun | None = None) -> DispersionExperiment:
    """Run (or reuse ``run``) a thermalization, take the XTDFT, compare with the theory.

    Defaults follow the paper: random positions in ``[-0.5, 0.5]``, ``t_therm = t_record
    = 5000``.  The agreement is :func:`band_agreement` with 2 bins over ``w_range``
    (default :func:`default_w_range`).

    Parameters beyond ten: keyword-only settings of the thermal initial state and of the
    theory compared with, each defaulted.
    """
    if theory not in THEORIES:
        raise ValueError(f"theory must be one of {THEORIES}, got {theory!r}")
    if run is None:
        setup = setup or ThermalSetup()
        # refuse an aliasing sampling or a too short record before the run, not after
        check_sampling(setup.sample_dt, setup.n_record, params=params)
        run = thermalize(params, setup, init=init, amplitude=amplitude,
                         kinetic_energy=kinetic_energy, seed=seed, progress=progress)
    return compare_with_theory(run, run.dispersion(window=window), theory, orders, w_range)


def compare_with_theory(run: ThermalRun | RecordInfo, dmap: DispersionMap,
                        theory: str = "first-order", orders: Iterable[int] = DEFAULT_ORDERS,
                        w_range: tuple[float, float] | None = None) -> DispersionExperiment:
    """The experiment of a map (from :meth:`ThermalRun.dispersion` or an
    :class:`~floquet_breathers.spectral.xtdft.XtdftAccumulator`): the theory curves and
    the agreement of :func:`dispersion_experiment`."""
    if theory not in THEORIES:
        raise ValueError(f"theory must be one of {THEORIES}, got {theory!r}")
    orders = tuple(orders)
    lo, hi = default_w_range(run.params, orders) if w_range is None else w_range
    window = (float(lo), float(hi))
    ms, bands = theory_bands(run.params, dmap.q, theory, orders)
    agreement = band_agreement(dmap, bands, w_range=window) if bands.size else None
    return DispersionExperiment(run, dmap, theory, ms, bands, window, agreement)
