"""Initial states of numerical experiments: random positions or velocities, embedded breathers.

Paper App. ``app:thermal`` and ``app:numericaldispersion_obtention``: random positions
``u_n`` uniform in ``[-a, a]`` (momenta at rest), or random velocities (coordinates at
rest) of a chosen amplitude or mean kinetic energy per site; for a *noisy system*, a
breather from a small lattice is embedded at the centre of a larger one and the sites
outside its core get random velocities.  Every random state comes from a seeded
:class:`numpy.random.Generator` whose seed is recorded with the state.
"""

from __future__ import annotations

import math
import os
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from floquet_breathers.io import ResultFileError, read_result
from floquet_breathers.model.params import LatticeParams, ParameterError

INIT_KINDS = ("random-positions", "random-velocities")


class InitialStateError(ValueError):
    """An initial state that cannot be built; the message says which input to change."""


@dataclass(frozen=True)
class InitialRecord:
    """How an initial state was made (saved with every run).

    Attributes
    ----------
    kind : str
        ``"random-positions"``, ``"random-velocities"``, ``"given"`` or
        ``"breather+random-velocities"``.
    amplitude : float
        Half width ``a`` of the uniform draw in ``[-a, a]`` (after rescaling when
        ``kinetic_energy`` is set: the largest ``|value|`` drawn).
    kinetic_energy : float
        Mean kinetic energy per randomized site, ``<p_n^2/2>`` (NaN when not imposed).
    seed : int
        Seed of :func:`numpy.random.default_rng` (-1 when nothing random was drawn).
    core_center, core_size : int
        Breather centre and number of core sites left without noise (-1, 0 without core).
    source : str
        File the breather came from, if any.
    """

    kind: str
    amplitude: float = math.nan
    kinetic_energy: float = math.nan
    seed: int = -1
    core_center: int = -1
    core_size: int = 0
    source: str = ""

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> InitialRecord:
        return cls(**{k: data[k] for k in cls.__dataclass_fields__ if k in data})


def resolve_seed(seed: int | None) -> int:
    """The seed to use and record: ``seed`` itself, or fresh OS entropy when None."""
    if seed is None:
        return int(np.random.SeedSequence().entropy % (2**63))
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise InitialStateError(f"seed must be a non-negative integer, got {seed!r}")
    return int(seed)


def _random_values(rng: np.random.Generator, n: int, amplitude: float | None,
                   kinetic_energy: float | None) -> tuple[np.ndarray, float, float]:
    """Uniform values in [-a, a]; rescaled to mean x^2/2 = kinetic_energy when that is given."""
    if kinetic_energy is not None:
        if not (math.isfinite(kinetic_energy) and kinetic_energy > 0):
            raise InitialStateError(f"kinetic_energy must be > 0, got {kinetic_energy!r}")
        x = rng.uniform(-1.0, 1.0, n)
        x *= math.sqrt(2 * kinetic_energy / np.mean(x * x))
        return x, float(np.max(np.abs(x))), float(kinetic_energy)
    if amplitude is None or not (math.isfinite(amplitude) and amplitude > 0):
        raise InitialStateError(
            f"amplitude must be > 0 (or give kinetic_energy), got {amplitude!r}")
    x = rng.uniform(-amplitude, amplitude, n)
    return x, float(amplitude), math.nan


def random_state(N: int, kind: str = "random-velocities", *, amplitude: float | None = 0.5,
                 kinetic_energy: float | None = None, seed: int | None = 0
                 ) -> tuple[np.ndarray, np.ndarray, InitialRecord]:
    """Random positions (momenta zero) or random velocities (positions zero).

    Parameters
    ----------
    N : int
        Number of sites.
    kind : {"random-positions", "random-velocities"}
    amplitude : float
        Values uniform in ``[-amplitude, amplitude]``.
    kinetic_energy : float, optional
        For velocities: rescale the draw so that ``mean(p_n^2 / 2)`` equals it exactly
        (``amplitude`` is then ignored).
    seed : int or None
        Seed of the generator (None: fresh entropy, recorded).

    Returns
    -------
    u0, p0 : (N,) arrays
    record : InitialRecord
    """
    if kind not in INIT_KINDS:
        raise InitialStateError(f"kind must be one of {INIT_KINDS}, got {kind!r}")
    if kind == "random-positions" and kinetic_energy is not None:
        raise InitialStateError("kinetic_energy applies to random velocities; for random "
                                "positions give amplitude")
    seed = resolve_seed(seed)
    rng = np.random.default_rng(seed)
    x, amp, ke = _random_values(rng, int(N), amplitude, kinetic_energy)
    zeros = np.zeros(int(N))
    u0, p0 = (x, zeros) if kind == "random-positions" else (zeros, x)
    return u0, p0, InitialRecord(kind, amp, ke, seed)


def breather_center(u0: np.ndarray, p0: np.ndarray) -> int:
    """Site of largest ``u_n^2 + p_n^2`` (the breather centre)."""
    return int(np.argmax(np.asarray(u0) ** 2 + np.asarray(p0) ** 2))


def core_mask(N: int, center: int, core: int) -> np.ndarray:
    """Boolean mask of the ``core`` sites centred on ``center`` (ring distance <= core // 2).

    An even ``core`` takes one more site on the right of the centre.
    """
    if not (isinstance(core, int | np.integer) and 0 <= core <= N - 2):
        raise InitialStateError(f"core must be an integer in [0, N - 2] = [0, {N - 2}], "
                                f"got {core!r}; leave sites outside the core")
    offsets = np.arange(core) - (core - 1) // 2
    mask = np.zeros(N, dtype=bool)
    mask[(center + offsets) % N] = True
    return mask


def embed_state(u_small: Any, p_small: Any, N: int) -> tuple[np.ndarray, np.ndarray, int]:
    """Place a small-lattice state with its centre at site ``N // 2`` of an N-site ring.

    The small ring is unrolled around its centre (:func:`breather_center`); sites of
    the large ring not covered are at rest.  Returns ``(u0, p0, center)``.
    """
    u_small = np.asarray(u_small, dtype=float).reshape(-1)
    p_small = np.asarray(p_small, dtype=float).reshape(-1)
    n_small = u_small.size
    if p_small.size != n_small:
        raise InitialStateError(f"u0 and p0 of the breather differ in size: {n_small} and "
                                f"{p_small.size}")
    if not (np.all(np.isfinite(u_small)) and np.all(np.isfinite(p_small))):
        raise InitialStateError("the breather state has non-finite values")
    if N < n_small:
        raise InitialStateError(f"the large lattice (N = {N}) must have at least the "
                                f"{n_small} sites of the breather lattice")
    c_small = breather_center(u_small, p_small)
    center = N // 2
    offsets = np.arange(n_small) - n_small // 2
    u0, p0 = np.zeros(N), np.zeros(N)
    u0[center + offsets] = u_small[(c_small + offsets) % n_small]
    p0[center + offsets] = p_small[(c_small + offsets) % n_small]
    return u0, p0, center


def noisy_breather_state(u_small: Any, p_small: Any, N: int, *, core: int = 11,
                         kinetic_energy: float | None = None, amplitude: float | None = None,
                         seed: int | None = 0, source: str = ""
                         ) -> tuple[np.ndarray, np.ndarray, np.ndarray, InitialRecord]:
    """A breather embedded in an N-site ring with random velocities outside its core.

    Paper App. ``app:thermal`` (noisy systems): the breather coordinates (and momenta)
    are kept, and every site outside the ``core`` sites around the centre gets a
    velocity drawn as in :func:`random_state` (added to the embedded one, which is
    negligible there for a localized breather).

    Returns ``(u0, p0, core_mask, record)``.
    """
    u0, p0, center = embed_state(u_small, p_small, N)
    mask = core_mask(N, center, core)
    seed = resolve_seed(seed)
    rng = np.random.default_rng(seed)
    if kinetic_energy is None and amplitude is None:
        raise InitialStateError("give the noise as kinetic_energy (mean p^2/2 per site) or "
                                "amplitude (velocities uniform in [-a, a])")
    x, amp, ke = _random_values(rng, int((~mask).sum()), amplitude, kinetic_energy)
    p0[~mask] += x
    record = InitialRecord("breather+random-velocities", amp, ke, seed, center, int(core), source)
    return u0, p0, mask, record


@dataclass(frozen=True)
class BreatherState:
    """Initial state of a breather read from a result file."""

    u0: np.ndarray
    p0: np.ndarray
    params: LatticeParams | None
    attrs: dict


def load_breather_state(path: str | os.PathLike[str]) -> BreatherState:
    """Read ``u0``, ``p0`` and the lattice parameters of a breather file.

    Any result file written by :func:`floquet_breathers.io.write_result` with datasets
    ``u0`` and ``p0`` works (e.g. ``Breather.save``); the parameters are read as a
    :class:`LatticeParams` when they hold its fields.
    """
    try:
        arrays, parameters, attrs = read_result(path)
    except ResultFileError as exc:
        raise InitialStateError(str(exc)) from exc
    if "u0" not in arrays or "p0" not in arrays:
        raise InitialStateError(f"{path}: holds no u0 / p0 datasets; pass a breather file "
                                f"(found {sorted(arrays)})")
    kind = attrs.get("kind", "result")
    for name in ("u0", "p0"):
        if np.ndim(arrays[name]) != 1:
            raise InitialStateError(
                f"{path}: a {kind!r} file whose {name} holds {np.shape(arrays[name])[0]} states "
                f"(shape {np.shape(arrays[name])}), not one breather; pass a breather file "
                "(e.g. from `floquet-breathers breather --out`)")
    params = None
    nested = parameters.get("params") if isinstance(parameters.get("params"), dict) else None
    for candidate in (parameters, nested):
        if candidate and "N" in candidate:
            try:
                params = LatticeParams.from_dict(candidate)
                break
            except (ParameterError, TypeError):
                params = None
    u0 = np.asarray(arrays["u0"], dtype=float).reshape(-1)
    p0 = np.asarray(arrays["p0"], dtype=float).reshape(-1)
    return BreatherState(u0, p0, params, {**attrs, "parameters": parameters})
