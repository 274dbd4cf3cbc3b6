"""Event kinds as data: what an event along a branch is, apart from how it is located.

An event kind (the :class:`EventKind` protocol) has a ``name``, the event ``types`` it
can produce, whether it ``needs_spectrum`` (the Floquet spectrum of the orbits it is
tested on; a kind that does not need it is located without computing any), a ``direction``
(``+1``: only where its test grows along the branch, in the order the branch is
computed; ``-1``: falls; ``0``: both) and ``terminal`` (the branch ends at the point
past the event, with the stop code ``"event"`` and a reason naming it).  It is one of

* :class:`ValueEvent` - a continuous test function ``g(point) -> float``; the event is
  where ``g`` changes sign between two neighbouring points, located by the root finder
  of :mod:`.events` (Brent on the bordered planes of the segment between them, exact
  through folds) to ``ContinuationOptions.event_tol`` in the continuation parameter;
* :class:`CountEvent` - an integer census ``count(point)`` (e.g. the number of
  multipliers off the unit circle) whose change between two points triggers the kind's
  own ``search`` of the segment (which uses the same root finder with its own tests).

The built-in kinds of :mod:`.events` are registered instances (:data:`BUILTIN_NAMES`;
``fold``, ``real``, ``period-doubling``, ``krein`` - Krein collisions and
restabilizations -, ``band`` - band entries and exits -, ``delocalized``, and for damped
orbits ``neimark-sacker`` and ``attractor``, with ``real`` and ``period-doubling`` read
against the unit circle (:mod:`.dissipative_census`); each event type name is an alias of
its kind).  :func:`level` makes the common user event "a quantity
of the orbit reaches a value" (the energy ``H(0)``, the centre amplitude, ``max |u0|``
or ``max |lambda|``), e.g.::

    stop = level("energy", 1.2, terminal=True)
    options = ContinuationOptions(events=(*BUILTIN_NAMES, stop))

The test functions read an event point (:class:`.events.EventPoint`: ``value``,
``u0``, ``p0``, ``problem``, ``energy``, ``amplitude``, ``max_u``, ``multipliers``,
``max_abs``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

#: The built-in kinds, in the order they are looked for between two points.
BUILTIN_NAMES = ("fold", "real", "period-doubling", "krein", "band", "delocalized",
                 "neimark-sacker", "attractor")
#: Event type names that select the built-in kind producing them.
ALIASES = {"krein-collision": "krein", "restabilization": "krein", "band-entry": "band",
           "band-exit": "band"}
#: Built-in kinds that read the Floquet spectrum.
SPECTRAL_BUILTINS = frozenset({"real", "period-doubling", "krein", "band", "neimark-sacker",
                               "attractor"})
#: Quantities :func:`level` knows, and whether each needs the Floquet spectrum.
LEVEL_QUANTITIES = {"energy": False, "amplitude": False, "max_u": False, "max_abs": True}


class EventError(ValueError):
    """A badly made event kind; the message names the field and the fix."""


@runtime_checkable
class EventKind(Protocol):
    """What every event kind has (module docstring)."""

    @property
    def name(self) -> str: ...

    @property
    def needs_spectrum(self) -> bool: ...

    @property
    def direction(self) -> int: ...

    @property
    def terminal(self) -> bool: ...

    @property
    def types(self) -> tuple[str, ...]: ...


def _check_common(name: Any, direction: Any, builtin: bool = False) -> None:
    """A non-empty name (not a built-in one unless ``builtin``) and a direction."""
    if not isinstance(name, str) or not name.strip():
        raise EventError(f"an event kind needs a non-empty name, got {name!r}")
    if not builtin and (name in BUILTIN_NAMES or name in ALIASES):
        raise EventError(f"the name {name!r} is a built-in event kind; give your own name")
    if direction not in (-1, 0, 1):
        raise EventError(f"direction must be -1, 0 or +1, got {direction!r}")


@dataclass(frozen=True)
class ValueEvent:
    """An event where the test function ``g`` changes sign.

    Parameters
    ----------
    name : str
        The event's type in ``Branch.events``, the file and ``--json``.
    function : callable
        ``g(point) -> float`` of an event point (:class:`.events.EventPoint`); the event
        is located where ``g = 0`` (to ``event_tol`` in the continuation parameter).
    needs_spectrum : bool
        ``function`` reads ``multipliers`` or ``max_abs`` (default False: no spectrum is
        computed to locate it).
    direction : {-1, 0, 1}
        Only sign changes of ``g`` going down / either / up along the branch (in the order
        the branch is computed).
    terminal : bool
        End the branch at the point past the event.
    detail : str
        Words stored with the event.
    """

    name: str
    function: Callable[[Any], float]
    needs_spectrum: bool = False
    direction: int = 0
    terminal: bool = False
    detail: str = ""

    def __post_init__(self) -> None:
        _check_common(self.name, self.direction)
        if not callable(self.function):
            raise EventError(f"the function of event {self.name!r} must be callable "
                             "g(point) -> float")

    @property
    def types(self) -> tuple[str, ...]:
        return (self.name,)


@dataclass(frozen=True)
class CountEvent:
    """An event where an integer census changes between two points.

    Parameters
    ----------
    name : str
        The kind's name.
    types : tuple of str
        The event types its ``search`` produces.
    count : callable
        ``count(branch_point) -> int`` (None where it does not apply, e.g. a fold count
        on points without tangent).
    search : callable
        ``search(segment, count_a, count_b) -> list[BranchEvent]``: the events of the
        segment (:class:`.events.Segment`) between two points whose counts differ, each
        located by :func:`.events.find_root`.
    needs_spectrum, direction, terminal
        As for :class:`ValueEvent` (``direction``: the sign of ``count_b - count_a``).
    """

    name: str
    event_types: tuple[str, ...]
    count: Callable[[Any], int | None]
    search: Callable[[Any, int, int], list[Any]]
    needs_spectrum: bool = False
    direction: int = 0
    terminal: bool = False

    def __post_init__(self) -> None:
        _check_common(self.name, self.direction, builtin=True)
        if not (callable(self.count) and callable(self.search)):
            raise EventError(f"count and search of event {self.name!r} must be callable")

    @property
    def types(self) -> tuple[str, ...]:
        return self.event_types


def _level_test(quantity: str, target: float) -> Callable[[Any], float]:
    def g(point: Any) -> float:
        return float(getattr(point, quantity)) - target

    return g


def level(quantity: str, target: float | str, direction: int = 0, terminal: bool = False,
          name: str | None = None) -> ValueEvent:
    """The event ``quantity(point) = target`` (a :class:`ValueEvent` with ``g = quantity -
    target``).

    ``quantity`` is one of :data:`LEVEL_QUANTITIES`: ``energy`` (``H(u0, p0, 0)``),
    ``amplitude`` (centre amplitude ``sqrt(u_c^2 + (p_c/wb)^2)``, as in
    ``BranchEvent.amplitude``), ``max_u`` (``max |u0|``) or ``max_abs`` (``max |lambda|``,
    needs the spectrum).  The default name is ``"<quantity>=<target>"``.
    """
    if quantity not in LEVEL_QUANTITIES:
        raise EventError(f"unknown level quantity {quantity!r}; use one of "
                         f"{', '.join(LEVEL_QUANTITIES)}")
    try:
        value = float(target)
    except (TypeError, ValueError):
        raise EventError(f"the level of {quantity} must be a number, got {target!r}") from None
    if value != value or value in (float("inf"), float("-inf")):
        raise EventError(f"the level of {quantity} must be finite, got {target!r}")
    return ValueEvent(name or f"{quantity}={value:g}", _level_test(quantity, value),
                      LEVEL_QUANTITIES[quantity], direction, terminal,
                      f"{quantity} reaches {value:g}")


def kinds_of(events: bool | tuple[Any, ...]) -> tuple[Any, ...]:
    """``ContinuationOptions.events`` as the tuple it is after construction."""
    return events if isinstance(events, tuple) else canonical(events)


def canonical(events: Any) -> tuple[Any, ...]:
    """``ContinuationOptions.events`` normalized: ``True`` is every built-in kind,
    ``False`` none; a tuple keeps its kind objects and turns names (built-in or alias)
    into the built-in kind's name, without repeats."""
    if events is True:
        return BUILTIN_NAMES
    if events is False or events is None:
        return ()
    if isinstance(events, str) or isinstance(events, EventKind):
        events = (events,)
    try:
        items = tuple(events)
    except TypeError:
        raise EventError(f"events must be True, False or a tuple of event kinds or names, "
                         f"got {events!r}") from None
    out: list[Any] = []
    for item in items:
        if isinstance(item, str):
            key = ALIASES.get(item, item)
            if key not in BUILTIN_NAMES:
                raise EventError(f"unknown event kind {item!r}; use one of "
                                 f"{', '.join(BUILTIN_NAMES)} or an event object "
                                 "(ValueEvent, level(...))")
            item = key
        elif not isinstance(item, EventKind):
            raise EventError(f"events must hold event kinds or names, got {item!r}")
        if all(item is not o and item != o for o in out):
            out.append(item)
    names = [k if isinstance(k, str) else k.name for k in out]
    if len(set(names)) != len(names):
        raise EventError(f"two event kinds share a name in {names}; give each its own")
    return tuple(out)


def needs_spectrum(item: Any) -> bool:
    """Whether a kind (or a built-in name) reads the Floquet spectrum."""
    return item in SPECTRAL_BUILTINS if isinstance(item, str) else bool(item.needs_spectrum)


__all__ = ["ALIASES", "BUILTIN_NAMES", "LEVEL_QUANTITIES", "SPECTRAL_BUILTINS", "CountEvent",
           "EventError", "EventKind", "ValueEvent", "canonical", "kinds_of", "level",
           "needs_spectrum"]
