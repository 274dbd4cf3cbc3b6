"""Options of a breather continuation (step control, predictor, stop conditions).

Kept apart from the problem (:class:`~floquet_breathers.orbits.BreatherProblem`) and the
result (:class:`~floquet_breathers.continuation.branch.Branch`), as in BifurcationKit.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, fields, replace
from typing import Any, Literal

from floquet_breathers.continuation.event_kinds import (
    BUILTIN_NAMES,
    EventError,
    canonical,
    kinds_of,
    needs_spectrum,
)
from floquet_breathers.orbits import ShootingOptions

PREDICTORS = ("secant", "natural", "arclength")
#: ``stop_at_band`` choices: which phonon coincidences of wb end the branch.
BAND_STOPS = ("never", "band", "replica", "any")
#: ``event_scope`` choices.
EVENT_SCOPES = ("all", "changes")

Predictor = Literal["secant", "natural", "arclength"]
BandStop = Literal["never", "band", "replica", "any"]


class ContinuationError(ValueError):
    """Bad continuation input; the message names the input and the fix."""


def _positive(name: str, value: Any) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ContinuationError(f"{name} must be a positive number, got {value!r}") from None
    if not (math.isfinite(number) and number > 0):
        raise ContinuationError(f"{name} must be a positive number, got {value!r}")
    return number


@dataclass(frozen=True)
class ContinuationOptions:
    """How to step along a branch and when to stop.

    Attributes
    ----------
    step : float
        First step in the continuation parameter (its size; the sign follows from
        ``stop - start``).
    min_step : float or None
        Smallest step; a step that fails at this size ends the branch.  Default
        ``step / 64`` (six halvings).
    max_step : float or None
        Largest step reached by growth after easy steps.  Default ``step`` (steps grow
        back to the first size after halvings, so plots keep an even spacing).
    grow : float
        Factor applied to the step after an easy success (``>= 1``).
    easy_iterations : int
        A Newton solve with at most this many updates counts as easy.
    predictor : {"secant", "natural", "arclength"}
        ``natural``: start Newton from the last state; ``secant``: from the linear
        extrapolation of the last two states (both at the next parameter value, see
        :mod:`.engine`); ``arclength``: pseudo-arclength continuation, tangent predictor
        and bordered Newton corrector with the parameter as an unknown
        (:mod:`.arclength`), which goes round folds; ``step``, ``min_step`` and
        ``max_step`` are then arclength steps in the weighted norm of :mod:`.bordered`.
    norm_weight : float
        ``w`` of the arclength norm ``ds^2 + (w^2/n) ||dx||^2`` (arclength only).
    max_turn : float
        Largest angle (radians, in the weighted norm) between the tangents of two
        neighbouring arclength points; a sharper turn refuses the step (it may have
        jumped to another family).
    events : bool or tuple of event kinds / names
        The events located between neighbouring points (:mod:`.events`): a tuple of
        built-in kind names (:data:`.event_kinds.BUILTIN_NAMES`: ``fold``, ``real``,
        ``period-doubling``, ``krein`` - Krein collisions and restabilizations -,
        ``band`` - band entries and exits -, ``delocalized``, and for damped orbits
        ``neimark-sacker`` and ``attractor``; an event type name selects its kind) and your
        own kinds (:class:`.event_kinds.ValueEvent`,
        :func:`.event_kinds.level`).  ``True`` (the default) is every built-in kind,
        ``False`` none.  Stored normalized (a tuple of names and kind objects); a saved
        branch keeps the built-in names (your own kinds' functions are not saved: pass
        them again to resume with them).
    event_tol : float
        Tolerance of an event's location in the parameter.
    event_scope : {"all", "changes"}
        ``all``: every event; ``changes``: only where the stability class changes between
        neighbouring points (and folds, delocalization) - e.g. not the further phonon pairs
        through +1 inside a region that is already real-unstable.
    max_points : int
        Largest number of points of a branch (including earlier runs when resuming).
    stop_at_band : {"never", "band", "replica", "any"}
        Stop before ``wb`` enters the unmodulated phonon band (``band``), one of its
        replicas ``|omega_q + m Omega|, m != 0`` (``replica``) or either (``any``).
    max_background : float
        A point whose far-site amplitude exceeds this fraction of the core amplitude
        (:meth:`Breather.background`) is a delocalized orbit, not a breather: the step
        is refused and, at the smallest step, the branch ends.
    max_jump : float
        Largest change of the coded sites' amplitudes between neighbouring points,
        relative to the largest of them; a larger change means Newton jumped to another
        branch (the step is refused).
    spectrum : bool
        Compute the Floquet spectrum at every point.
    spectrum_method : {"auto", "dense", "krylov"}
        How (:func:`~floquet_breathers.stability.floquet_spectrum`): the dense monodromy,
        matrix-free Krylov (the ``multipliers`` of largest modulus, those nearest +1 and
        -1, the localized modes) or by N (auto).  Events need every multiplier, so with
        ``events`` that read the spectrum (every built-in kind but ``fold`` and
        ``delocalized``) the points and events use the dense path ("krylov" is refused).
    multipliers : int
        Multipliers of largest modulus the Krylov method computes.
    form : {"auto", "reduced", "full"}
        Shooting form (auto: the reduced symmetric form for reversible problems).
    shooting : ShootingOptions
        Time step, tolerances and scheme of every Newton solve.
    """

    step: float = 0.0025
    min_step: float | None = None
    max_step: float | None = None
    grow: float = 1.5
    easy_iterations: int = 4
    predictor: Predictor = "secant"
    max_points: int = 2000
    stop_at_band: BandStop = "never"
    max_background: float = 0.3
    max_jump: float = 0.5
    norm_weight: float = 1.0
    max_turn: float = 0.5
    events: bool | tuple[Any, ...] = True
    event_tol: float = 1e-9
    event_scope: str = "all"
    spectrum: bool = True
    spectrum_method: str = "auto"
    multipliers: int = 20
    form: str = "auto"
    shooting: ShootingOptions = field(default_factory=ShootingOptions)

    def __post_init__(self) -> None:
        step = _positive("step", self.step)
        object.__setattr__(self, "step", step)
        min_step = step / 64.0 if self.min_step is None else _positive("min_step", self.min_step)
        max_step = step if self.max_step is None else _positive("max_step", self.max_step)
        if min_step > step:
            raise ContinuationError(f"min_step = {min_step:g} is larger than step = {step:g}; "
                                    "give min_step <= step")
        if max_step < step:
            raise ContinuationError(f"max_step = {max_step:g} is smaller than step = {step:g}; "
                                    "give max_step >= step")
        object.__setattr__(self, "min_step", min_step)
        object.__setattr__(self, "max_step", max_step)
        if not (isinstance(self.grow, int | float) and math.isfinite(self.grow)
                and self.grow >= 1):
            raise ContinuationError(f"grow must be a number >= 1, got {self.grow!r}")
        for name in ("easy_iterations", "max_points"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise ContinuationError(f"{name} must be a positive integer, got {value!r}")
        if self.predictor not in PREDICTORS:
            raise ContinuationError(f"unknown predictor {self.predictor!r}; use one of "
                                    f"{', '.join(PREDICTORS)}")
        if self.stop_at_band not in BAND_STOPS:
            raise ContinuationError(f"unknown stop_at_band {self.stop_at_band!r}; use one of "
                                    f"{', '.join(BAND_STOPS)}")
        _positive("max_background", self.max_background)
        _positive("max_jump", self.max_jump)
        _positive("norm_weight", self.norm_weight)
        _positive("max_turn", self.max_turn)
        _positive("event_tol", self.event_tol)
        if self.event_scope not in EVENT_SCOPES:
            raise ContinuationError(f"unknown event_scope {self.event_scope!r}; use one of "
                                    f"{', '.join(EVENT_SCOPES)}")
        if self.spectrum_method not in ("auto", "dense", "krylov"):
            raise ContinuationError(f"unknown spectrum_method {self.spectrum_method!r}; use "
                                    "auto, dense or krylov")
        try:
            object.__setattr__(self, "events", canonical(self.events))
        except EventError as exc:
            raise ContinuationError(f"events: {exc}") from None
        if self.spectrum_method == "krylov" and self.spectral_events:
            raise ContinuationError("events need every Floquet multiplier (the band, Krein "
                                    "collisions), which the krylov method does not give; turn "
                                    "events off or use the dense method")
        if isinstance(self.multipliers, bool) or not isinstance(self.multipliers, int) or \
                self.multipliers < 1:
            raise ContinuationError(f"multipliers must be a positive integer, got "
                                    f"{self.multipliers!r}")
        if self.form not in ("auto", "reduced", "full"):
            raise ContinuationError(f"unknown form {self.form!r}; use auto, reduced or full")
        if not isinstance(self.shooting, ShootingOptions):
            raise ContinuationError("shooting must be a ShootingOptions")

    @property
    def spectral_events(self) -> bool:
        """Whether a kind of ``events`` reads the Floquet spectrum (then every point's
        spectrum is dense: the built-in kinds need every multiplier)."""
        return any(needs_spectrum(k) for k in kinds_of(self.events))

    @property
    def step_range(self) -> tuple[float, float]:
        """``(min_step, max_step)`` as resolved at construction (never ``None``)."""
        assert self.min_step is not None and self.max_step is not None
        return self.min_step, self.max_step

    def with_(self, **changes: Any) -> ContinuationOptions:
        """A copy with some fields changed (``min_step``/``max_step`` follow a new
        ``step`` unless given)."""
        if "step" in changes:
            changes.setdefault("min_step", None)
            changes.setdefault("max_step", None)
        return replace(self, **changes)

    def to_dict(self) -> dict[str, Any]:
        out = {f.name: getattr(self, f.name) for f in fields(self) if f.name != "shooting"}
        out["shooting"] = asdict(self.shooting)
        # the built-in kinds by name (True: all); your own kinds' names for the record
        kinds = kinds_of(self.events)
        names = [k for k in kinds if isinstance(k, str)]
        out["events"] = True if set(names) == set(BUILTIN_NAMES) else names
        users = [k.name for k in kinds if not isinstance(k, str)]
        if users:
            out["user_events"] = users
        return out

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> ContinuationOptions:
        values = {f.name: data[f.name] for f in fields(cls) if f.name in data}
        shoot = dict(values.pop("shooting", {}) or {})
        if shoot.get("steps_per_period") in ("None", None):
            shoot["steps_per_period"] = None
        values["shooting"] = ShootingOptions(**shoot)
        for name in ("easy_iterations", "max_points", "multipliers"):
            if name in values:
                values[name] = int(values[name])
        values["spectrum"] = bool(values.get("spectrum", True))
        # files written before events existed: no event location on resume either
        stored = values.get("events", False)
        values["events"] = (tuple(str(k) for k in stored) if isinstance(stored, list | tuple)
                            else bool(stored))
        return cls(**values)


__all__ = ["BAND_STOPS", "EVENT_SCOPES", "PREDICTORS", "ContinuationError", "ContinuationOptions"]
