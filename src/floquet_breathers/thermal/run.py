"""Thermalization runs and noisy systems: the :class:`ThermalRun` result object.

A run (paper App. ``app:numericaldispersion_obtention``) starts from a random or given
state, evolves for ``t_therm`` (the path to equilibrium, sampled for P(t)), then records
``t_record`` more with sampling interval ``sample_dt``.  The record gives the energy
density e_n(t), the local-energy distribution, and the XTDFT (numerical dispersion
relation).  With a breather core (noisy system, paper App. ``app:thermal``) the
diagnostics are also taken on the sites outside the core.
"""

from __future__ import annotations

import math
import os
import time as _time
from collections.abc import Iterator
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from floquet_breathers._repr import Displayed, number
from floquet_breathers.integrators import (
    DEFAULT_SCHEME,
    K_ERROR_LIMIT,
    IntegrationBlowUp,
    get_scheme,
    integrate_stream,
)
from floquet_breathers.integrators.langevin import Thermostat
from floquet_breathers.integrators.lattice_model import sampled_local_energies
from floquet_breathers.io import ResultFileError, read_result, write_result
from floquet_breathers.io.hdf5 import StoredRows, iterate_rows
from floquet_breathers.model.params import LatticeParams, ParameterError
from floquet_breathers.progress import Progress, task
from floquet_breathers.spectral.xtdft import (
    DispersionMap,
    XtdftAccumulator,
    site_summed_spectrum,
    xtdft,
)
from floquet_breathers.thermal.initial import (
    InitialRecord,
    noisy_breather_state,
    random_state,
)
from floquet_breathers.thermal.observables import (
    EnergyHistogram,
    ExponentialTest,
    decorrelation_lag,
    energy_histogram,
    exponential_test,
    exponential_test_of_samples,
    participation,
    temperature,
)

KIND = "ThermalRun"
#: Records larger than this stay in their file when loaded (analysed by chunks).
RECORD_IN_MEMORY_BYTES = 512 * 2**20
#: Rows per chunk of the analysis: about this many bytes of u and p.
CHUNK_BYTES = 32 * 2**20
#: Local energies from which the decorrelation lags of a large record are measured.
LAG_WINDOW_BYTES = 16 * 2**20
#: Most samples of the exponential test of a large record.
MAX_TEST_SAMPLES = 2**22


#: Kinds of thermal run: microcanonical, or in contact with a Langevin heat bath.
THERMOSTATS = ("none", "langevin")
#: Relative K error of a Langevin run above which it is "inaccurate".  The energy balance
#: of the second-order BAOAB splitting (the bath's heat booked in E) errs by about
#: (omega dt)^2 / 8 of the energy exchanged, the order of the splitting's bias of the
#: energy averages; 1e-3 keeps that bias below the resolution of the local-energy tests.
LANGEVIN_K_ERROR_LIMIT = 1e-3


class ThermalSetupError(ValueError):
    """Inconsistent run times or steps; the message names the field and the fix."""


@dataclass(frozen=True)
class ThermalSetup:
    """Times and steps of a thermalization run.

    Attributes
    ----------
    t_therm : float
        Thermalization time before the record (>= 0).
    t_record : float
        Length of the record (> 0).
    sample_dt : float
        Sampling interval of the record; a multiple of the step actually used.
    dt : float
        Largest integration step; the step used is ``sample_dt / ceil(sample_dt / dt)``.
    therm_sample_dt : float
        Sampling interval of P(t) during thermalization.
    scheme : str
        Integrator scheme (see :mod:`floquet_breathers.integrators.schemes`); a Langevin
        run uses the BAOAB splitting instead.
    thermostat : {"none", "langevin"}
        ``"none"``: a microcanonical run; ``"langevin"``: in contact with a heat bath
        (:mod:`floquet_breathers.integrators.langevin`).
    temperature, friction : float
        The bath's ``T > 0`` and ``gamma > 0`` (Langevin only; 0 otherwise).
    noise_seed : int
        Seed of the bath's noise (counter based: reproducible, resumable).
    """

    t_therm: float = 5000.0
    t_record: float = 5000.0
    sample_dt: float = 0.5
    dt: float = 0.1
    therm_sample_dt: float = 1.0
    scheme: str = DEFAULT_SCHEME
    thermostat: str = "none"
    temperature: float = 0.0
    friction: float = 0.0
    noise_seed: int = 0

    def __post_init__(self) -> None:
        self._check_bath()
        for name in ("t_therm", "t_record", "sample_dt", "dt", "therm_sample_dt"):
            value = getattr(self, name)
            if not (isinstance(value, int | float | np.floating) and math.isfinite(value)):
                raise ThermalSetupError(f"{name} must be a finite number, got {value!r}")
            object.__setattr__(self, name, float(value))
        if self.t_therm < 0:
            raise ThermalSetupError(f"t_therm must be >= 0, got {self.t_therm}")
        for name in ("t_record", "sample_dt", "dt", "therm_sample_dt"):
            if getattr(self, name) <= 0:
                raise ThermalSetupError(f"{name} must be > 0, got {getattr(self, name)}")
        if self.n_record < 2:
            raise ThermalSetupError(f"t_record = {self.t_record} holds fewer than 2 samples "
                                    f"of sample_dt = {self.sample_dt}; record longer")
        get_scheme(self.scheme)

    def _check_bath(self) -> None:
        if self.thermostat not in THERMOSTATS:
            raise ThermalSetupError(f"thermostat must be one of {', '.join(THERMOSTATS)}, got "
                                    f"{self.thermostat!r}")
        if self.thermostat == "none":
            if self.temperature or self.friction:
                raise ThermalSetupError("temperature and friction belong to a heat bath: give "
                                        "thermostat='langevin' (or leave them 0)")
            return
        try:
            bath = Thermostat(self.temperature, self.friction, self.noise_seed)
        except ParameterError as exc:
            raise ThermalSetupError(str(exc)) from None
        for name in ("temperature", "friction", "noise_seed"):
            object.__setattr__(self, name, getattr(bath, name if name != "noise_seed"
                                                   else "seed"))

    def bath(self, stream: int) -> Thermostat | None:
        """The heat bath of phase ``stream`` (0 thermalization, 1 record), or None."""
        if self.thermostat == "none":
            return None
        return Thermostat(self.temperature, self.friction, self.noise_seed, stream)

    @property
    def k_error_limit(self) -> float:
        """The relative K error above which a phase is "inaccurate": the Hamiltonian
        limit, or :data:`LANGEVIN_K_ERROR_LIMIT` for the second-order BAOAB splitting."""
        return K_ERROR_LIMIT if self.thermostat == "none" else LANGEVIN_K_ERROR_LIMIT

    @property
    def n_record(self) -> int:
        """Record samples used by the transforms: enough to span at least ``t_record``."""
        return int(math.ceil(self.t_record / self.sample_dt - 1e-9))

    def steps_per_sample(self, sample_dt: float) -> tuple[int, float]:
        """(steps per sample, step used) for a sampling interval, the step <= dt."""
        every = max(1, math.ceil(sample_dt / self.dt - 1e-9))
        return every, sample_dt / every

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


@dataclass(frozen=True, repr=False)
class ThermalRun(Displayed):
    """A thermalization run (or noisy system) and its record.

    Attributes
    ----------
    params : LatticeParams
    setup : ThermalSetup
    initial : InitialRecord
        How the initial state was made (seed included).
    u0, p0 : (N,) arrays
        Initial state at t = 0.
    core : (N,) bool array
        Breather core sites (all False without a breather).
    therm_times, therm_participation, therm_participation_outside : (T,) arrays
        P(t) during thermalization, whole lattice and outside the core (all sites
        without a core, so both agree then).
    times : (S,) array
        Record sample times, from ``t_therm``.
    u, p : (S, N) arrays
        Record samples (or, for a large record loaded from its file,
        :class:`~floquet_breathers.io.hdf5.StoredRows` that read rows when sliced).
    max_relative_k_error : float
        Largest relative error of the conserved K = H + E over both phases.
    wall_time : float
    status : str
        ``"ok"`` or what went wrong.
    """

    params: LatticeParams
    setup: ThermalSetup
    initial: InitialRecord
    u0: np.ndarray
    p0: np.ndarray
    core: np.ndarray
    therm_times: np.ndarray
    therm_participation: np.ndarray
    therm_participation_outside: np.ndarray
    times: np.ndarray
    u: np.ndarray | StoredRows
    p: np.ndarray | StoredRows
    max_relative_k_error: float
    wall_time: float = 0.0
    status: str = "ok"
    metadata: dict = field(default_factory=dict)
    # mu and P(t) of the record, kept once computed: each is a pass over the record, read
    # from the file when the record stays on disk, and the analyses ask for them repeatedly
    _memo: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    # -- derived quantities ------------------------------------------------------------------
    @property
    def has_core(self) -> bool:
        return bool(self.core.any())

    @property
    def outside(self) -> np.ndarray:
        """Mask of the sites outside the core (all sites without a breather)."""
        return ~self.core

    # the record is read in chunks of rows, so a run recorded on disk (ThermalRun.load of
    # a record larger than RECORD_IN_MEMORY_BYTES) is analysed in bounded memory
    def _rows_per_chunk(self) -> int:
        return max(1, CHUNK_BYTES // (16 * self.params.N))

    def _chunks(self, stop: int | None = None
                ) -> Iterator[tuple[int, np.ndarray, np.ndarray, np.ndarray]]:
        """``(first row, times, u, p)`` of the record (up to row ``stop``) by chunks."""
        for a, (times, u, p) in iterate_rows([self.times, self.u, self.p],
                                             self._rows_per_chunk(), stop):
            yield a, times, u, p

    def _energy_chunks(self, outside_core: bool, stop: int | None = None
                       ) -> Iterator[tuple[int, np.ndarray]]:
        select = self._select(outside_core)
        for a, times, u, p in self._chunks(stop):
            yield a, sampled_local_energies(self.params, times, u, p)[0][:, select]

    @property
    def record_on_disk(self) -> bool:
        """Whether u and p stay in the run's file (read by chunks when needed)."""
        return isinstance(self.u, StoredRows)

    def local_energies(self) -> np.ndarray:
        """e_n(t) over the record, shape (S, N) (all of it in memory)."""
        parts = [e for _, e in self._energy_chunks(False)]
        return np.concatenate(parts) if parts else np.zeros((0, self.params.N))

    def energy_rows(self, max_rows: int = 1500, max_sites: int = 2000
                    ) -> tuple[np.ndarray, np.ndarray, int]:
        """``(times, e, sites_per_column)``: e_n(t) at about ``max_rows`` evenly strided
        samples, averaged over groups of ``sites_per_column`` neighbouring sites when N
        exceeds ``max_sites`` (the last ``N mod sites_per_column`` sites left out): for
        pictures of records of any size."""
        stride = max(1, self.times.size // max_rows)
        group = max(1, -(-self.params.N // max_sites))
        columns = self.params.N // group
        times, rows = [], []
        for a, t, u, p in self._chunks():
            keep = np.arange((-a) % stride, t.size, stride)
            if keep.size:
                e = sampled_local_energies(self.params, t[keep], u[keep], p[keep])[0]
                times.append(t[keep])
                rows.append(e[:, :columns * group].reshape(keep.size, columns, group)
                            .mean(axis=2))
        if not rows:
            return np.zeros(0), np.zeros((0, columns)), group
        return np.concatenate(times), np.concatenate(rows), group

    def _select(self, outside_core: bool) -> np.ndarray:
        return self.outside if outside_core else np.ones(self.params.N, dtype=bool)

    def participation(self, outside_core: bool = False) -> np.ndarray:
        """P(t) over the record (on the sites outside the core when asked)."""
        key = ("participation", bool(outside_core))
        if key not in self._memo:
            parts = [participation(e) for _, e in self._energy_chunks(outside_core)]
            self._memo[key] = np.concatenate(parts) if parts else np.zeros(0)
        return self._memo[key].copy()

    def participation_path(self, outside_core: bool = False) -> tuple[np.ndarray, np.ndarray]:
        """(t, P(t)) from t = 0 through thermalization and record."""
        therm = self.therm_participation_outside if outside_core else self.therm_participation
        return (np.concatenate([self.therm_times, self.times]),
                np.concatenate([therm, self.participation(outside_core)]))

    def equilibrium_participation(self, outside_core: bool = False) -> float:
        """N_sites / 2 of the sites considered."""
        return 0.5 * float(self._select(outside_core).sum())

    def mu(self, outside_core: bool = False) -> float:
        """mu = <p_n^2> over the record (twice the mean kinetic energy)."""
        key = ("mu", bool(outside_core))
        if key not in self._memo:
            self._memo[key] = self._mean_square_momentum(outside_core)
        return self._memo[key]

    def mean_energy_per_site(self, outside_core: bool = False) -> float:
        """``<e_n>`` over the record and the sites (outside the core when asked); with a
        heat bath at temperature ``T`` the harmonic limit's equipartition gives ``T``."""
        key = ("mean_energy", bool(outside_core))
        if key not in self._memo:
            total, count = 0.0, 0
            for _, e in self._energy_chunks(outside_core):
                total += float(np.sum(e))
                count += e.size
            self._memo[key] = total / max(count, 1)
        return self._memo[key]

    def _mean_square_momentum(self, outside_core: bool) -> float:
        select = self._select(outside_core)
        if self.times.size <= self._rows_per_chunk():  # one chunk: numpy's mean
            return temperature(np.asarray(self.p)[:, select])
        total, count = 0.0, 0
        for _, _, _, p in self._chunks():
            total += float(np.sum(p[:, select] ** 2))
            count += p.shape[0] * int(select.sum())
        return total / count

    def energy_histogram(self, outside_core: bool = False, bins: int = 40,
                         e_max: float | None = None) -> EnergyHistogram:
        """Histogram of e_n over the record against exp(-e/mu)/mu, first bin discarded."""
        return energy_histogram((e for _, e in self._energy_chunks(outside_core)),
                                self.mu(outside_core), bins=bins, e_max=e_max)

    def exponential_test(self, outside_core: bool = False, method: str = "ks",
                         mu: float | None = None, bins: int = 40,
                         thin_time: int | None = None,
                         thin_sites: int | None = None) -> ExponentialTest:
        """Goodness of fit above the first histogram bin (see :func:`exponential_test`).

        The default thinning strides are the decorrelation lags of the record's first
        :data:`LAG_WINDOW_BYTES` of local energies (the whole record unless it is larger);
        a record larger than that is tested on at most :data:`MAX_TEST_SAMPLES` samples
        (the time stride lengthened where needed), read by chunks.
        """
        mu_run = self.mu(outside_core)
        hist_cut = 6 * mu_run / bins
        mu = mu_run if mu is None else mu
        window = max(2, LAG_WINDOW_BYTES // (8 * self.params.N))
        if self.times.size <= window:  # the whole record at once
            e = np.concatenate([e for _, e in self._energy_chunks(outside_core)])
            return exponential_test(e, mu, e_cut=hist_cut, thin_time=thin_time,
                                    thin_sites=thin_sites, method=method)
        if thin_time is None or thin_sites is None:
            first = np.concatenate([e for _, e in self._energy_chunks(outside_core, window)])
            thin_time = decorrelation_lag(first, axis=0) if thin_time is None else thin_time
            thin_sites = decorrelation_lag(first, axis=1) if thin_sites is None else thin_sites
        if thin_time < 1 or thin_sites < 1:
            raise ValueError("thinning strides must be >= 1")
        # at most MAX_TEST_SAMPLES samples (a longer time stride where needed)
        columns = -(-int(self._select(outside_core).sum()) // thin_sites)
        thin_time = max(int(thin_time), -(-columns * self.times.size // MAX_TEST_SAMPLES))
        samples = [e[(-a) % thin_time::thin_time, ::thin_sites].ravel()
                   for a, e in self._energy_chunks(outside_core)]
        return exponential_test_of_samples(np.concatenate(samples), mu, e_cut=hist_cut,
                                           thin_time=int(thin_time),
                                           thin_sites=int(thin_sites), method=method)

    def record_samples(self) -> int:
        """Samples entering the transforms: ``round(t_record / sample_dt)``."""
        return min(self.times.size, self.setup.n_record)

    def dispersion(self, window: str | None = None) -> DispersionMap:
        """XTDFT of the record (paper eq. ``XTDFTdef``)."""
        n = self.record_samples()
        metadata = {"seed": self.initial.seed, "init": self.initial.kind,
                    "t_therm": self.setup.t_therm}
        if not self.record_on_disk:
            return xtdft(self.u[:n], self.setup.sample_dt, params=self.params, window=window,
                         metadata=metadata)
        accumulator = XtdftAccumulator(self.params.N, n, self.setup.sample_dt, window=window)
        for a, _, u, _ in self._chunks(n):
            accumulator.add(a, u)
        return accumulator.result(params=self.params, metadata=metadata)

    def site_summed_spectrum(self, window: str | None = None) -> tuple[np.ndarray, np.ndarray]:
        """(w, S(w)): time spectra added over sites (:func:`site_summed_spectrum`); a
        record on disk is read in blocks of sites (S is a sum over sites)."""
        n = self.record_samples()
        blocks = 1
        if self.record_on_disk:  # blocks of >= 2 sites (the transform's smallest input)
            blocks = min(self.params.N // 2, -(-self.params.N * 8 * n // CHUNK_BYTES))
        edges = np.linspace(0, self.params.N, max(1, blocks) + 1).astype(int)
        w, total = np.zeros(0), None
        for a, b in zip(edges[:-1], edges[1:], strict=True):
            w, power = site_summed_spectrum(np.asarray(self.u[:n, a:b]), self.setup.sample_dt,
                                            params=self.params, window=window)
            total = power if total is None else total + power
        assert total is not None
        return w, total

    def diagnose(self, outside_core: bool | None = None) -> ThermalDiagnosis:
        """Is the record (outside the core) near thermal equilibrium?"""
        outside_core = self.has_core if outside_core is None else outside_core
        target = self.equilibrium_participation(outside_core)
        mean_p = float(np.mean(self.participation(outside_core)))
        try:
            test = self.exponential_test(outside_core)
        except ValueError as exc:
            test = None
            test_note = str(exc)
        else:
            test_note = ""
        return ThermalDiagnosis.build(mean_p, target, test, self.max_relative_k_error,
                                      self.status, test_note)

    def _display(self) -> tuple[list[tuple[str, Any]], list[tuple[str, Any]]]:
        # only stored numbers: no pass over the record for a repr
        fields: list[tuple[str, Any]] = [
            ("N", self.params.N), ("core_sites", int(np.sum(self.core))),
            ("init", repr(self.initial.kind)), ("t_therm", number(self.setup.t_therm)),
            ("t_record", number(self.setup.t_record)), ("samples", int(np.size(self.times))),
            ("K_error", number(self.max_relative_k_error, 2)), ("status", repr(self.status))]
        rows = [("seed", self.initial.seed), ("sample dt, dt", f"{number(self.setup.sample_dt)}"
                                                               f", {number(self.setup.dt)}"),
                ("record", "on disk" if self.record_on_disk else "in memory"),
                ("wall time (s)", number(self.wall_time, 3))]
        return fields, rows

    def to_dict(self) -> dict[str, Any]:
        """The run and its diagnosis as a JSON-able record (what ``thermalize --json``
        prints; a pass over the record)."""
        diagnosis = self.diagnose()
        return {"N": self.params.N, "core_sites": int(self.core.sum()),
                "seed": self.initial.seed, "init": self.initial.kind,
                "t_therm": self.setup.t_therm, "t_record": self.setup.t_record,
                "sample_dt": self.setup.sample_dt, "mu": self.mu(self.has_core),
                "thermostat": self.setup.thermostat,
                # a heat bath's check (another pass over the record: Langevin runs only)
                **({"temperature": self.setup.temperature, "friction": self.setup.friction,
                    "mean_energy_per_site": self.mean_energy_per_site(self.has_core)}
                   if self.setup.thermostat != "none" else {}),
                "wall_time_s": self.wall_time, **diagnosis.summary()}

    # -- files -------------------------------------------------------------------------------
    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write the run (initial state, P(t) path, record) atomically to HDF5."""
        return write_result(
            path, KIND,
            arrays={"u0": self.u0, "p0": self.p0, "core": self.core.astype(np.int8),
                    "therm_times": self.therm_times,
                    "therm_participation": self.therm_participation,
                    "therm_participation_outside": self.therm_participation_outside,
                    "times": self.times, "u": self.u, "p": self.p},
            parameters=self.params.to_dict(),
            extra_attrs={**{f"setup_{k}": v for k, v in self.setup.to_dict().items()},
                         **{f"init_{k}": v for k, v in self.initial.to_dict().items()},
                         "max_relative_k_error": self.max_relative_k_error,
                         "wall_time": self.wall_time, "status": self.status,
                         **{f"meta_{k}": v for k, v in self.metadata.items()}})

    @classmethod
    def load(cls, path: str | os.PathLike[str], in_memory: bool | None = None) -> ThermalRun:
        """The run of a file.  The record's u and p are read into memory when
        ``in_memory`` (default: when they take at most :data:`RECORD_IN_MEMORY_BYTES`);
        otherwise they stay in the file (:class:`~floquet_breathers.io.hdf5.StoredRows`)
        and every analysis reads them by chunks, in bounded memory."""
        arrays, parameters, attrs = read_result(path, KIND, lazy=("u", "p"))
        if "u" not in arrays or "p" not in arrays:  # streamed with --save/--observables
            raise ResultFileError(
                f"{path}: a thermal record without the states u, p (saved with --save/"
                "--observables); open it with floquet_breathers.open_dataset")
        stored = arrays["u"].nbytes + arrays["p"].nbytes
        if in_memory or (in_memory is None and stored <= RECORD_IN_MEMORY_BYTES):
            arrays["u"], arrays["p"] = np.asarray(arrays["u"]), np.asarray(arrays["p"])

        def group(prefix: str) -> dict[str, Any]:
            out = {k[len(prefix):]: v for k, v in attrs.items() if k.startswith(prefix)}
            return {k: (v.item() if isinstance(v, np.generic) else v) for k, v in out.items()}

        setup = ThermalSetup(**group("setup_"))
        initial = InitialRecord.from_dict(group("init_"))
        return cls(LatticeParams.from_dict(parameters), setup, initial, arrays["u0"],
                   arrays["p0"], arrays["core"].astype(bool), arrays["therm_times"],
                   arrays["therm_participation"], arrays["therm_participation_outside"],
                   arrays["times"], arrays["u"], arrays["p"],
                   float(attrs["max_relative_k_error"]), float(attrs["wall_time"]),
                   str(attrs["status"]), group("meta_"))


@dataclass(frozen=True)
class ThermalDiagnosis:
    """Verdict on approximate equilibrium, with what to try when it is not reached.

    ``thermalized`` requires the mean P within ``P_TOLERANCE`` (10 %) of N/2 and the
    Kolmogorov-Smirnov distance of the thinned energies to the exponential law at most
    ``KS_DISTANCE_TOLERANCE`` (0.05).  The distance, not the p-value, decides because the
    exponential law is itself approximate for coupled sites (``e_n`` holds half of two bond
    energies): in the canonical ensemble of the harmonic chain with omega0 = 1 the exact
    local-energy law is a generalized chi-square whose KS distance to the exponential is
    about 0.002, 0.019 and 0.032 for kappa = 0.0052, 0.05 and 0.1, so a long enough record
    always "rejects" it.  The p-value is reported alongside.
    """

    mean_participation: float
    target: float
    relative_deviation: float
    test: ExponentialTest | None
    max_relative_k_error: float
    thermalized: bool
    message: str

    P_TOLERANCE = 0.1
    KS_DISTANCE_TOLERANCE = 0.05

    @classmethod
    def build(cls, mean_p: float, target: float, test: ExponentialTest | None,
              k_error: float, status: str, test_note: str = "") -> ThermalDiagnosis:
        deviation = mean_p / target - 1
        p_ok = abs(deviation) <= cls.P_TOLERANCE
        fit_ok = (test is not None and test.method == "ks"
                  and test.statistic <= cls.KS_DISTANCE_TOLERANCE)
        problems, notes = [], []
        if status != "ok":
            problems.append(status)
        if not p_ok:
            problems.append(f"mean P = {mean_p:.4g} is {100 * deviation:+.1f} % from N/2 = "
                            f"{target:g}; thermalize longer (t_therm) or record longer")
        if test is None:
            problems.append(f"no distribution test: {test_note}")
        elif not fit_ok:
            problems.append(f"local energies far from the exponential law (KS distance "
                            f"{test.statistic:.3f}, p = {test.p_value:.2g}): increase t_therm, "
                            "or for a nearly integrable (linear, weakly coupled) lattice "
                            "start from random velocities")
        elif test.rejected(0.01):
            notes.append(f"KS p = {test.p_value:.2g} with {test.n_samples} samples, but the "
                         f"distance {test.statistic:.3f} is within the deviation expected from "
                         "the bond energies")
        message = "; ".join(problems) if problems else "; ".join(
            ["near thermal equilibrium", *notes])
        return cls(mean_p, target, deviation, test, k_error, p_ok and fit_ok and status == "ok",
                   message)

    def summary(self) -> dict[str, Any]:
        return {"mean_participation": self.mean_participation,
                "equilibrium_participation": self.target,
                "participation_relative_deviation": self.relative_deviation,
                "exponential_test": self.test.summary() if self.test else None,
                "max_relative_K_error": self.max_relative_k_error,
                "thermalized": self.thermalized, "message": self.message}


# -- running -----------------------------------------------------------------------------------
@dataclass(frozen=True)
class Phase:
    """One integration of a thermal run: from ``t0`` to ``t_end`` with step ``dt``,
    sampled every ``every`` steps (``samples`` after the initial one)."""

    t0: float
    t_end: float
    dt: float
    every: int

    @property
    def samples(self) -> int:
        """Samples after the initial one (those of :func:`integrate`)."""
        return max(1, round((self.t_end - self.t0) / self.dt)) // self.every


def thermal_phases(setup: ThermalSetup) -> tuple[Phase | None, Phase]:
    """(thermalization or None, record) of a run.

    ``t_therm`` is a whole number of (adjusted) sampling intervals, so the last sample of
    the thermalization is the state at ``t_therm`` where the record starts (the clock runs
    on, so the modulation phase is continuous).
    """
    therm = None
    if setup.t_therm > 0:
        interval = setup.t_therm / max(1, round(setup.t_therm / setup.therm_sample_dt))
        every, dt = setup.steps_per_sample(interval)
        therm = Phase(0.0, setup.t_therm, dt, every)
    every, dt = setup.steps_per_sample(setup.sample_dt)
    record = Phase(setup.t_therm, setup.t_therm + setup.n_record * setup.sample_dt, dt, every)
    return therm, record


class ParticipationPath:
    """Sink of the thermalization phase: P(t) of all sites and of the sites outside the
    core at every sample but the last (the record's first), handed to ``keep(rows, state,
    time)``.  Without a core every site is outside it (as in :attr:`ThermalRun.outside`)."""

    def __init__(self, params: LatticeParams, core: np.ndarray, samples: int,
                 keep: Any):
        self.params, self.outside, self.samples, self.keep = params, ~core, samples, keep

    def write(self, block: Any, state: Any) -> None:
        count = max(0, min(block.times.size, self.samples - block.first))
        e, _ = sampled_local_energies(self.params, block.times[:count], block.u[:count],
                                      block.p[:count])
        rows = {"therm_times": block.times[:count],
                "therm_participation": participation(e) if count else np.zeros(0),
                "therm_participation_outside": (participation(e[:, self.outside]) if count
                                                else np.zeros(0))}
        self.keep(rows, state, float(block.times[-1]))


class _Collect:
    """In-memory sink: the record's times, u and p."""

    def __init__(self) -> None:
        self.parts: dict[str, list[np.ndarray]] = {"times": [], "u": [], "p": []}

    def write(self, block: Any, state: Any) -> None:
        for name in self.parts:
            self.parts[name].append(np.array(getattr(block, name), copy=True))

    def arrays(self) -> dict[str, np.ndarray]:
        return {k: np.concatenate(v) for k, v in self.parts.items()}


def run_phases(params: LatticeParams, u0: np.ndarray, p0: np.ndarray, setup: ThermalSetup,
               core: np.ndarray, therm_sink: Any, record_sink: Any, *,
               progress: Progress | bool | None = False, resume: tuple[str, Any] | None = None,
               ) -> tuple[Any, Any]:
    """Integrate the thermalization (into ``therm_sink``, e.g. a
    :class:`ParticipationPath`) and the record (into ``record_sink``) with
    :func:`~floquet_breathers.integrators.integrate_stream`: the samples of
    :func:`~floquet_breathers.integrators.integrate`, in bounded memory.

    ``resume = (phase, RunState)`` continues a run cut in ``"therm"`` or ``"record"``.
    Returns the two :class:`~floquet_breathers.integrators.StreamSummary` (the first None
    without thermalization or when resumed in the record); the second is None when the
    thermalization ended early (a blow-up: its status says so).
    """
    therm, record = thermal_phases(setup)
    in_therm = resume is None or resume[0] == "therm"
    run_therm = therm is not None and in_therm
    # one task over the phases, each phase's samples counted inside it
    with task(progress, 2 if run_therm else 1,
              "thermalization" if run_therm else "record") as bar:
        first = None
        start_u, start_p = u0, p0
        if therm is not None and in_therm:
            first = integrate_stream(params, u0, p0, therm.t_end, therm.dt, therm_sink,
                                     scheme=setup.scheme, sample_every=therm.every,
                                     progress=bar,
                                     resume=resume[1] if resume is not None else None,
                                     thermostat=setup.bath(0),
                                     k_error_limit=setup.k_error_limit)
            if first.status.startswith("blow-up"):
                return first, None
            start_u, start_p = first.state.u, first.state.p
            bar.advance(1)
            bar.relabel("record")
        second = integrate_stream(params, start_u, start_p, record.t_end, record.dt,
                                  record_sink, scheme=setup.scheme, sample_every=record.every,
                                  t0=record.t0, progress=bar,
                                  resume=resume[1] if resume is not None and
                                  resume[0] == "record" else None, thermostat=setup.bath(1),
                                  k_error_limit=setup.k_error_limit)
        bar.advance(1)
    return first, second


def check_core(n: int, core: Any) -> np.ndarray:
    """The core mask of ``n`` sites (none by default), refused when it covers them all."""
    core = np.zeros(n, dtype=bool) if core is None else np.asarray(core, dtype=bool)
    if core.shape != (n,):
        raise ThermalSetupError(f"core mask must have N = {n} entries, got {core.shape}")
    if core.all():
        raise ThermalSetupError("the core covers every site; leave sites outside it")
    return core


def run_from_state(params: LatticeParams, u0: Any, p0: Any, setup: ThermalSetup, *,
                   initial: InitialRecord | None = None, core: Any = None,
                   progress: Progress | bool | None = False) -> ThermalRun:
    """Thermalize from ``(u0, p0)`` at t = 0 for ``t_therm``, then record ``t_record``.

    The phases of :func:`thermal_phases` through :func:`run_phases` (the samples of
    :func:`floquet_breathers.integrators.integrate`), the record kept in memory.  ``core``
    is a boolean mask of breather sites left out of the "outside the core" diagnostics.
    A blow-up raises :class:`~floquet_breathers.integrators.IntegrationBlowUp`.
    """
    wall = _time.perf_counter()
    n = params.N
    u0 = np.asarray(u0, dtype=float).reshape(-1)
    p0 = np.asarray(p0, dtype=float).reshape(-1)
    core = check_core(n, core)
    initial = initial or InitialRecord("given")
    therm, _ = thermal_phases(setup)
    path: dict[str, list[np.ndarray]] = {"therm_times": [], "therm_participation": [],
                                         "therm_participation_outside": []}

    def keep(rows: dict[str, np.ndarray], state: Any, time: float) -> None:
        for name, values in rows.items():
            path[name].append(np.array(values, copy=True))

    collect = _Collect()
    first, second = run_phases(params, u0, p0, setup, core,
                               ParticipationPath(params, core, therm.samples if therm else 0,
                                                 keep), collect, progress=progress)
    for done in (first, second):
        if done is not None and done.status.startswith("blow-up"):
            raise IntegrationBlowUp(done.status, done.t_final)
    assert second is not None
    k_errors = [d.max_relative_k_error for d in (first, second) if d is not None]
    arrays = {k: (np.concatenate(v) if v else np.zeros(0)) for k, v in path.items()}
    record = collect.arrays()
    return ThermalRun(params, setup, initial, u0, p0, core, arrays["therm_times"],
                      arrays["therm_participation"], arrays["therm_participation_outside"],
                      record["times"], record["u"], record["p"], float(max(k_errors)),
                      _time.perf_counter() - wall, second.status)


def thermalize(params: LatticeParams, setup: ThermalSetup | None = None, *,
               init: str = "random-velocities", amplitude: float | None = 0.5,
               kinetic_energy: float | None = None, seed: int | None = 0,
               progress: Progress | bool | None = False) -> ThermalRun:
    """A thermalization run from random positions or velocities (:func:`random_state`).

    For the linear lattice (``potential="linear"``) or a small-amplitude nonlinear one.
    """
    setup = setup or ThermalSetup()
    u0, p0, record = random_state(params.N, init, amplitude=amplitude,
                                  kinetic_energy=kinetic_energy, seed=seed)
    return run_from_state(params, u0, p0, setup, initial=record, progress=progress)


def noisy_breather(params: LatticeParams, u_breather: Any, p_breather: Any,
                   setup: ThermalSetup | None = None, *, core: int = 11,
                   kinetic_energy: float | None = None, amplitude: float | None = None,
                   seed: int | None = 0, source: str = "", progress: Progress | bool | None = False
                   ) -> ThermalRun:
    """A breather embedded at the centre of ``params.N`` sites in a noisy lattice.

    The breather state (of a smaller lattice) is embedded by
    :func:`floquet_breathers.thermal.initial.noisy_breather_state`, with random velocities
    of mean kinetic energy ``kinetic_energy`` per site (or uniform in ``[-amplitude,
    amplitude]``) outside the ``core`` sites.  ``params`` are those of the large lattice.
    """
    setup = setup or ThermalSetup()
    u0, p0, mask, record = noisy_breather_state(
        u_breather, p_breather, params.N, core=core, kinetic_energy=kinetic_energy,
        amplitude=amplitude, seed=seed, source=source)
    return run_from_state(params, u0, p0, setup, initial=record, core=mask, progress=progress)
