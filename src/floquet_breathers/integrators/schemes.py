"""Registry of symplectic splitting schemes for H = T(p) + V(u, t).

Time is treated in the extended phase space: the coordinate ``t`` with conjugate
momentum ``E`` and ``K = H(u, p, t) + E``.  ``K`` splits into

* ``A = p^2/2 + E``  (drift: ``u += c p dt``, ``t += c dt``), and
* ``B = V(u, t)``    (kick: ``p -= c dV/du dt``, ``E -= c dV/dt dt``),

both exactly solvable.  ``A`` is quadratic in the momenta and ``B`` depends on the
coordinates only, so ``{B, {B, {B, A}}} = 0`` and the Runge-Kutta-Nystrom (RKN)
order conditions of each scheme hold unchanged with the explicit time dependence.
``K`` is conserved by the exact flow and is our accuracy check.

A step of size ``dt`` is the composition (applied left to right)::

    kick(k_0 dt) drift(d_0 dt) kick(k_1 dt) drift(d_1 dt) ... kick(k_s dt) drift(d_s dt)

with zero coefficients skipped.  Coefficients are the published ones (Blanes & Moan,
J. Comput. Appl. Math. 142, 313 (2002); Forest & Ruth / Yoshida for the triple jump).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Scheme:
    """A symplectic splitting scheme.

    Attributes
    ----------
    name : str
        Registry key.
    order : int
        Declared order of accuracy (tests fit the observed order against it).
    kick, drift : tuple of float
        Coefficients of the composition in the module docstring.
    description : str
        Where the scheme comes from.
    """

    name: str
    order: int
    kick: tuple[float, ...]
    drift: tuple[float, ...]
    description: str

    def __post_init__(self) -> None:
        if len(self.kick) != len(self.drift):
            raise ValueError(f"scheme {self.name}: kick and drift need the same length")
        for label, coefficients in (("kick", self.kick), ("drift", self.drift)):
            if abs(sum(coefficients) - 1.0) > 1e-14:
                raise ValueError(f"scheme {self.name}: {label} coefficients must sum to 1")

    @property
    def force_evaluations(self) -> int:
        """Force evaluations per step, counting the merge of last and first kick (FSAL)."""
        kicks = sum(1 for k in self.kick if k != 0.0)
        return kicks - 1 if self.first_same_as_last else kicks

    @property
    def first_same_as_last(self) -> bool:
        """True when a step starts and ends with a kick, so consecutive kicks merge."""
        return self.kick[0] != 0.0 and self.drift[-1] == 0.0

    @property
    def stability_limit(self) -> float:
        """Largest ``z = omega dt`` below which the scheme is stable on ``u'' = -omega^2 u``.

        The step maps ``(u, p)`` by the product of the kicks ``[[1, 0], [-k_i z^2, 1]]``
        and drifts ``[[1, d_i], [0, 1]]`` (``dt = 1``, ``omega = z``); with determinant 1
        it is stable while ``|trace| < 2``.  The first ``z`` where ``|trace|`` reaches 2
        (2 for leapfrog) is found by a scan and bisection.
        """
        return _stability_limit(self.kick, self.drift)

    def arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(kick, drift, stage_time) arrays; stage_time[i] = sum(drift[:i]) (time of kick i)."""
        kick = np.asarray(self.kick, dtype=np.float64)
        drift = np.asarray(self.drift, dtype=np.float64)
        stage_time = np.concatenate(([0.0], np.cumsum(drift)[:-1]))
        return kick, drift, stage_time


def _step_trace(kick: tuple[float, ...], drift: tuple[float, ...], z: float) -> float:
    matrix = np.eye(2)
    for k, d in zip(kick, drift, strict=True):
        matrix = np.array([[1.0, 0.0], [-k * z * z, 1.0]]) @ matrix
        matrix = np.array([[1.0, d], [0.0, 1.0]]) @ matrix
    return float(np.trace(matrix))


@functools.lru_cache(maxsize=64)
def _stability_limit(kick: tuple[float, ...], drift: tuple[float, ...]) -> float:
    # computed once per scheme (every run checks its dt against it)
    previous = 0.0
    for z in np.arange(0.01, 20.0, 0.01):
        if abs(_step_trace(kick, drift, z)) >= 2.0:
            low, high = previous, float(z)
            for _ in range(60):
                mid = 0.5 * (low + high)
                if abs(_step_trace(kick, drift, mid)) >= 2.0:
                    high = mid
                else:
                    low = mid
            return low
        previous = float(z)
    return 20.0


def _triple_jump() -> Scheme:
    w1 = 1.0 / (2.0 - 2.0 ** (1.0 / 3.0))
    w0 = 1.0 - 2.0 * w1
    return Scheme(
        name="forest-ruth",
        order=4,
        kick=(0.0, w1, w0, w1),
        drift=(w1 / 2, (w0 + w1) / 2, (w0 + w1) / 2, w1 / 2),
        description="Forest-Ruth / Yoshida triple jump of position Verlet (3 forces/step)",
    )


_SRKN6B_DRIFT = (0.245298957184271, 0.604872665711080, -0.350171622895351)
_SRKN6B_KICK = (0.0829844064174052, 0.396309801498368, -0.0390563049223486)
_SRKN14A_DRIFT = (
    0.0378593198406116, 0.102635633102435, -0.0258678882665587, 0.314241403071447,
    -0.130144459517415, 0.106417700369543, -0.00879424312851058,
)
_SRKN14A_KICK = (
    0.09171915262446165, 0.183983170005006, -0.05653436583288827, 0.004914688774712854,
    0.143761127168358, 0.328567693746804,
)


def _srkn6b() -> Scheme:
    middle_kick = 1.0 - 2.0 * sum(_SRKN6B_KICK)
    kick = _SRKN6B_KICK + (middle_kick,) + _SRKN6B_KICK[::-1]
    # Drifts d0 d1 d2 d2 d1 d0' 0 with d0' = 1 - (the other five), so they sum to one exactly.
    five = _SRKN6B_DRIFT + _SRKN6B_DRIFT[:0:-1]
    drift = five + (1.0 - sum(five), 0.0)
    return Scheme("srkn6b", 4, kick, drift,
                  "Blanes-Moan 2002 SRKN_6^b, order 4, kick first (6 forces/step)")


def _srkn14a() -> Scheme:
    middle_drift = 1.0 - 2.0 * sum(_SRKN14A_DRIFT)
    drift = _SRKN14A_DRIFT + (middle_drift,) + _SRKN14A_DRIFT[::-1]
    last_kick = 0.5 - sum(_SRKN14A_KICK)
    kick_half = _SRKN14A_KICK + (last_kick,)
    kick = (0.0,) + kick_half + kick_half[::-1]
    return Scheme("srkn14a", 6, kick, drift,
                  "Blanes-Moan 2002 SRKN_14^a, order 6, drift first (14 forces/step)")


SCHEMES: dict[str, Scheme] = {
    s.name: s
    for s in (
        Scheme("leapfrog", 2, (0.5, 0.5), (1.0, 0.0),
               "Stormer-Verlet, kick-drift-kick (1 force/step)"),
        _triple_jump(),
        _srkn6b(),
        _srkn14a(),
    )
}

#: Default scheme for trajectories and monodromy matrices.
DEFAULT_SCHEME = "srkn14a"


def get_scheme(name: str | Scheme) -> Scheme:
    """Look up a scheme by name; a clear error lists the registered ones."""
    if isinstance(name, Scheme):
        return name
    try:
        return SCHEMES[name]
    except KeyError:
        raise ValueError(
            f"unknown integration scheme {name!r}; choose one of {sorted(SCHEMES)}"
        ) from None
